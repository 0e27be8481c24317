#pragma once
// Scenes in one expression for the scene and viewer tests: scene(road, {car({key(...), ...})}).
// key() is the anim tests' one (anim/anim_test_util.hpp): position, heading, speed, mode,
// duration, in the order of Keyframe's fields.

#include "roadloop/scene/io.hpp"
#include "roadloop/scene/scene.hpp"

#include "anim/anim_test_util.hpp"

#include <glm/vec2.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace roadloop::test {

using anim::testing::key;

/// A car through `keys`, the scene's default size.
inline scene::Car car(std::vector<anim::Keyframe> keys, bool closed = true) {
  scene::Car c;
  c.track.keyframes = std::move(keys);
  c.track.closed = closed;
  return c;
}

/// A car through `keys` of `size` [length, width].
inline scene::Car car(std::vector<anim::Keyframe> keys, bool closed, glm::dvec2 size) {
  scene::Car c = car(std::move(keys), closed);
  c.size = size;
  return c;
}

/// A scene of `road` and `cars`, no settings.
inline scene::Scene scene(geometry::Road road, std::vector<scene::Car> cars) {
  scene::Scene s;
  s.road = std::move(road);
  s.cars = std::move(cars);
  return s;
}

/// scenes/NAME, the examples in the source folder.
inline scene::Scene loadExample(const std::string& name) {
  return scene::loadScene(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/" + name);
}

/// GeoJSON text read as the file t.geojson.
inline scene::Scene geo(std::string_view text) {
  return scene::parseScene(text, "t.geojson", scene::InputFormat::GeoJson);
}

}  // namespace roadloop::test
