#include "roadloop/scene/derived.hpp"

#include "roadloop/anim/trajectory.hpp"
#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/preview.hpp"

#include <exception>

namespace roadloop::scene {

std::optional<anim::Timeline> timelineOf(const Car& car) {
  if (!anim::validateTrack(car.track).empty()) return std::nullopt;
  return anim::Timeline(car.track);
}

void deriveCars(const Scene& scene, Derived& d) {
  const std::size_t shown = carsShown(scene);
  d.timelines.clear();
  d.timelines.reserve(scene.cars.size());
  d.trajectories.resize(scene.cars.size());
  for (std::size_t i = 0; i < scene.cars.size(); ++i) {
    d.timelines.push_back(timelineOf(scene.cars[i]));
    if (i < shown && d.timelines.back())
      d.trajectories[i] = anim::trajectory(*d.timelines.back()).points;
    else
      d.trajectories[i].clear();
  }
}

geometry::LiveOptions liveOptions(int previewLevel, bool withPreview) {
  geometry::LiveOptions o;
  o.fill = true;
  o.preview = withPreview;
  o.previewLevel = previewLevel;
  o.maxPreviewPoints = kMaxDerivedPreviewPoints;
  return o;
}

Derived derive(const Scene& scene, int previewLevel, bool withPreview) {
  Derived d;
  geometry::LiveRoad live;
  live.reset(scene.road, liveOptions(previewLevel, withPreview), d);
  deriveCars(scene, d);
  return d;
}

void previewEachRing(const Scene& scene, int previewLevel, Derived& d) {
  const double points = static_cast<double>(scene.road.vertexCount()) * (1 << previewLevel);
  if (points > static_cast<double>(kMaxDerivedPreviewPoints)) return;
  d.preview.level = previewLevel;
  d.preview.rings.assign(scene.road.rings.size(), {});
  for (std::size_t r = 0; r < scene.road.rings.size(); ++r) {
    const geometry::Ring& ring = scene.road.rings[r];
    if (ring.size() < 3) continue;
    try {
      geometry::PreviewOptions options;
      options.level = previewLevel;
      d.preview.rings[r] = geometry::preview(geometry::Road{{ring}}, options).rings.at(0);
    } catch (const std::exception&) {
      // Drawn without its preview.
    }
  }
}

}  // namespace roadloop::scene
