#include "roadloop/scene/derived.hpp"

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
  thread_local std::vector<std::uint32_t> drivable, cellOf, start, members;
  bodies.resize(n);
  boxes.resize(n);
  drivable.clear();
  glm::dvec2 lo(0.0), hi(0.0), extent(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= derived.timelines.size() || !derived.timelines[i]) continue;
    bodies[i] = geometry::bodyRectangle(poses[i].position, poses[i].headingDeg,
                                        carSize(scene.cars[i], defaultCarSize));
    boxes[i] = geometry::quadBounds(bodies[i]);
    if (locator) flags.offRoad[i] = !locator->containsQuad(bodies[i]);
    if (!std::isfinite(boxes[i][0].x) || !std::isfinite(boxes[i][0].y) ||
        !std::isfinite(boxes[i][1].x) || !std::isfinite(boxes[i][1].y))
      continue;  // meets nothing: a body of non-finite corners has no interior to test
    lo = drivable.empty() ? boxes[i][0] : glm::min(lo, boxes[i][0]);
    hi = drivable.empty() ? boxes[i][1] : glm::max(hi, boxes[i][1]);
    extent = glm::max(extent, boxes[i][1] - boxes[i][0]);
    drivable.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t m = drivable.size();
  if (m < 2) return flags;
  // Broad phase: a uniform grid of cells no smaller than the largest body (so each body's box
  // meets at most 2 x 2 cells) and about one cell per body. A pair is tested in the one cell
  // holding the lower-left corner of its boxes' overlap, so never twice; a pair of bodies
  // both already colliding needs no test (only the flags are wanted).
  const glm::dvec2 span = hi - lo;
  double cell = std::max({extent.x, extent.y, std::sqrt(span.x * span.y / static_cast<double>(m))});
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = std::max(span.x, span.y);
  const auto cellsAlong = [&](double length) {
    const double c = std::floor(length / cell) + 1.0;
    return static_cast<std::size_t>(std::clamp(c, 1.0, 4096.0));
  };
  const std::size_t nx = cellsAlong(span.x), ny = cellsAlong(span.y);
  const auto column = [&](double x) {
    return std::min(nx - 1, static_cast<std::size_t>(std::max(0.0, (x - lo.x) / cell)));
  };
  const auto row = [&](double y) {
    return std::min(ny - 1, static_cast<std::size_t>(std::max(0.0, (y - lo.y) / cell)));
  };
  start.assign(nx * ny + 1, 0);
  const auto forCells = [&](std::uint32_t i, auto&& f) {
    const std::size_t j0 = column(boxes[i][0].x), j1 = column(boxes[i][1].x);
    const std::size_t i0 = row(boxes[i][0].y), i1 = row(boxes[i][1].y);
    for (std::size_t r = i0; r <= i1; ++r)
      for (std::size_t c = j0; c <= j1; ++c) f(r * nx + c);
  };
  for (const std::uint32_t i : drivable) forCells(i, [&](std::size_t c) { ++start[c + 1]; });
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  members.resize(start.back());
  cellOf.assign(start.begin(), start.end() - 1);  // the next free slot per cell
  for (const std::uint32_t i : drivable)
    forCells(i, [&](std::size_t c) { members[cellOf[c]++] = i; });
  for (std::size_t c = 0; c < nx * ny; ++c) {
    for (std::uint32_t x = start[c]; x < start[c + 1]; ++x) {
      const std::uint32_t i = members[x];
      for (std::uint32_t y = x + 1; y < start[c + 1]; ++y) {
        const std::uint32_t j = members[y];
        if (flags.colliding[i] && flags.colliding[j]) continue;
        const auto &a = boxes[i], &b = boxes[j];
        if (b[0].x > a[1].x || a[0].x > b[1].x || b[0].y > a[1].y || a[0].y > b[1].y) continue;
        const double cx = std::max(a[0].x, b[0].x), cy = std::max(a[0].y, b[0].y);
        if (row(cy) * nx + column(cx) != c) continue;  // the pair's own cell tests it
        if (geometry::interiorsIntersect(bodies[i], bodies[j]))
          flags.colliding[i] = flags.colliding[j] = true;
      }
    }
  }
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
