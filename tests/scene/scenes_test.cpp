// Every example in scenes/ is loaded, validated, saved and re-loaded to an equal document.
#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

namespace roadloop::scene {
namespace {

namespace fs = std::filesystem;

TEST(Scenes, EveryExampleRoundTrips) {
  const fs::path dir = fs::path(ROADLOOP_SOURCE_DIR) / "scenes";
  const fs::path tmp = fs::path(::testing::TempDir()) / "roadloop_scenes_roundtrip";
  fs::create_directories(tmp);
  std::set<std::string> seen;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const Scene loaded = loadScene(entry.path().string());
    const geometry::Validation v = geometry::validate(loaded.road);
    // The figure-eight is the one example that is meant to be invalid.
    EXPECT_EQ(v.valid, name != "figure_eight.json");
    // Saved under its own name: a GeoJSON example stays GeoJSON.
    const fs::path copy = tmp / name;
    saveScene(loaded, copy.string());
    EXPECT_EQ(loadScene(copy.string()), loaded);
    EXPECT_EQ(loaded.geojson.has_value(), name.ends_with(".geojson"));
    seen.insert(name);
  }
  for (const char* required :
       {"oval.json", "ring_road.json", "figure_eight.json", "plaza.geojson", "large_star.json"})
    EXPECT_TRUE(seen.count(required)) << required;
}

TEST(Scenes, DefaultSceneHasACarPerMode) {
  const Scene s = loadScene(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/oval.json");
  std::set<anim::Mode> modes;
  for (const Car& car : s.cars)
    for (const anim::Keyframe& k : car.track.keyframes) modes.insert(k.mode);
  EXPECT_EQ(modes.size(), 3u);
  EXPECT_GE(s.cars.size(), 3u);
}

}  // namespace
}  // namespace roadloop::scene
