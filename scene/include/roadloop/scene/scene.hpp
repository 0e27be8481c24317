#pragma once
// The document: a road, its cars and the viewer settings, as plain copyable values.
// Unknown keys of the file are kept per object (`extra`) so a load/save round trip keeps them.
// Loading and saving live in io.hpp; checks that need road and cars live in checks.hpp.

#include "roadloop/anim/keyframe.hpp"
#include "roadloop/geometry/road.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace roadloop::scene {

/// Unknown keys of one JSON object, in file order (an empty object when none).
using Extra = nlohmann::ordered_json;

/// One car: its track and how it is drawn.
struct Car {
  std::optional<std::string> name;   ///< optional display name
  std::optional<std::string> color;  ///< optional "#rrggbb"
  std::optional<glm::dvec2> size;    ///< optional [length, width]; see carSize()
  anim::Track track;
  Extra extra = Extra::object();
  /// Unknown keys per keyframe: same length as the keyframes, or empty when none has any
  /// (loading makes it empty then, so equal documents compare equal).
  std::vector<Extra> keyframeExtra;

  bool operator==(const Car&) const = default;
};

/// Viewer and render settings; absent values stay absent on save.
struct Settings {
  std::optional<int> carsShown;     ///< `cars_shown`: render and viewer show this many cars
  std::optional<int> previewLevel;  ///< `preview_level`: default preview level (else 3)
  Extra extra = Extra::object();

  bool operator==(const Settings&) const = default;
};

/// How a scene read from GeoJSON was wrapped, so that saving writes the same object back
/// (SPEC section 2: saving never changes a file's format). Each object around the road keeps
/// its members in file order; the members the writer fills in (`type`, `features`,
/// `geometry`, `coordinates`, `bbox`) are null placeholders holding their place; a `bbox` is
/// recomputed from the road on save. The `roadloop` member is not kept here (its cars,
/// settings and corners are the scene's): it is written last in the object that carries it
/// (the Feature, or a bare Polygon) when the scene has any of them, so that a saved file
/// reads back to an equal scene.
struct GeoJsonSource {
  enum class Kind { Polygon, Feature, FeatureCollection };
  Kind kind = Kind::Feature;
  Extra collection = Extra::object();  ///< FeatureCollection members (kind FeatureCollection)
  Extra feature = Extra::object();     ///< Feature members (kind Feature or FeatureCollection)
  Extra polygon = Extra::object();     ///< the Polygon's members
  Extra roadloop = Extra::object();    ///< unknown keys of the `roadloop` member

  bool operator==(const GeoJsonSource&) const = default;
};

/// The whole scene file, version 1.
struct Scene {
  geometry::Road road;
  std::vector<Car> cars;
  std::optional<Settings> settings;   ///< absent when the file has no "settings"
  Extra extra = Extra::object();      ///< unknown top-level keys
  Extra roadExtra = Extra::object();  ///< unknown keys of "road" (its corners are road.corners)
  /// Set when the scene was read from GeoJSON: it is saved as GeoJSON again, in this shape.
  std::optional<GeoJsonSource> geojson;

  bool operator==(const Scene&) const = default;
};

/// The car's [length, width]: its own size, else length 3 % of the road's bounding-box
/// diagonal and width half of that (1 x 0.5 when the road is empty).
glm::dvec2 carSize(const Scene& scene, const Car& car);
/// The size of a car that gives none: length 3 % of the road's bounding-box diagonal, width
/// half of that (1 x 0.5 when the road is empty). O(road vertices): compute it once per pass.
glm::dvec2 defaultCarSize(const Scene& scene);
/// The same, from the road's bounding box.
glm::dvec2 defaultCarSize(const geometry::Bounds& roadBounds);
/// The car's own size, else `defaultSize` (from defaultCarSize()).
inline glm::dvec2 carSize(const Car& car, glm::dvec2 defaultSize) {
  return car.size ? *car.size : defaultSize;
}

/// The preview level to use: settings.preview_level, else 3.
int previewLevel(const Scene& scene);

/// The number of cars to show: settings.cars_shown clamped to [0, cars], else all.
std::size_t carsShown(const Scene& scene);

}  // namespace roadloop::scene
