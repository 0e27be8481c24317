#include "roadloop/scene/derived.hpp"

#include "broad_phase.hpp"

#include "roadloop/anim/trajectory.hpp"
#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/scene/checks.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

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
      geometry::Road alone{{ring}};
      for (const geometry::Corner& c : scene.road.corners)
        if (c.ring == r) alone.corners.push_back({0, c.vertex, c.sharpness});
      d.preview.rings[r] = geometry::preview(alone, options).rings.at(0);
    } catch (const std::exception&) {
      // Drawn without its preview (its corners kept, it is the same curve as the valid road's).
    }
  }
}

BodyFlags bodyFlags(const Scene& scene, const Derived& derived,
                    const geometry::RoadLocator* locator, const std::vector<anim::Pose>& poses,
                    glm::dvec2 defaultCarSize) {
  const std::size_t n = std::min(poses.size(), scene.cars.size());
  BodyFlags flags;
  flags.offRoad.assign(n, false);
  flags.colliding.assign(n, false);
  // Called every frame: the scratch is kept between calls (no fresh pages per frame).
  thread_local std::vector<geometry::Quad> bodies;
  thread_local std::vector<std::array<glm::dvec2, 2>> boxes;
  thread_local std::vector<std::uint32_t> drivable;
  thread_local detail::BroadPhaseScratch scratch;
  bodies.resize(n);
  boxes.resize(n);
  drivable.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= derived.timelines.size() || !derived.timelines[i]) continue;
    bodies[i] = geometry::bodyRectangle(poses[i].position, poses[i].headingDeg,
                                        carSize(scene.cars[i], defaultCarSize));
    boxes[i] = geometry::quadBounds(bodies[i]);
    if (locator) flags.offRoad[i] = !locator->containsQuad(bodies[i]);
    if (!std::isfinite(boxes[i][0].x) || !std::isfinite(boxes[i][0].y) ||
        !std::isfinite(boxes[i][1].x) || !std::isfinite(boxes[i][1].y))
      continue;  // meets nothing: a body of non-finite corners has no interior to test
    drivable.push_back(static_cast<std::uint32_t>(i));
  }
  // Only the flags are wanted: a pair of bodies both already colliding needs no test.
  detail::overlappingPairs(
      boxes, drivable, scratch,
      [&](std::uint32_t i, std::uint32_t j) { return flags.colliding[i] && flags.colliding[j]; },
      [&](std::uint32_t i, std::uint32_t j) {
        if (geometry::interiorsIntersect(bodies[i], bodies[j]))
          flags.colliding[i] = flags.colliding[j] = true;
      });
  return flags;
}

std::vector<bool> warningFlagsAt(const Scene& scene, const Derived& derived,
                                 const geometry::RoadLocator* locator, double time,
                                 glm::dvec2 defaultCarSize) {
  const std::size_t shown = std::min(carsShown(scene), scene.cars.size());
  std::vector<anim::Pose> poses(shown);
  for (std::size_t i = 0; i < shown; ++i)
    if (i < derived.timelines.size() && derived.timelines[i])
      poses[i] = derived.timelines[i]->at(time).pose;
  const BodyFlags flags = bodyFlags(scene, derived, locator, poses, defaultCarSize);
  std::vector<bool> out(shown, false);
  if (locator) out = offRoadNow(*locator, poses);
  for (std::size_t i = 0; i < shown; ++i) {
    const bool drivable = i < derived.timelines.size() && derived.timelines[i];
    out[i] = drivable && (out[i] || flags.offRoad[i] || flags.colliding[i]);
  }
  return out;
}

}  // namespace roadloop::scene
