#include "picking.hpp"

#include "roadloop/anim/interpolate.hpp"
#include "roadloop/anim/timeline.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

namespace roadloop::viewer {
namespace {

// Whether pixel lies in the car body at pose, grown by slackPx.
bool inBody(const View& view, glm::dvec2 size, const anim::Pose& pose, glm::dvec2 pixel,
            double slackPx) {
  const glm::dvec2 world = view.toWorld(pixel);
  const glm::dvec2 d = world - pose.position;
  const glm::dvec2 along = anim::direction(pose.headingDeg);
  const glm::dvec2 across{-along.y, along.x};
  const double slack = slackPx * view.camera.unitsPerPixel;
  return std::abs(glm::dot(d, along)) <= 0.5 * size.x + slack &&
         std::abs(glm::dot(d, across)) <= 0.5 * size.y + slack;
}

}  // namespace

std::optional<VertexHit> pickVertex(const scene::Scene& scene, const View& view, glm::dvec2 pixel,
                                    double radiusPx) {
  // Compare in world units: one conversion instead of one per vertex.
  const glm::dvec2 world = view.toWorld(pixel);
  const double radius = radiusPx * view.camera.unitsPerPixel;
  std::optional<VertexHit> best;
  double bestDistance = radius;
  for (std::size_t r = 0; r < scene.road.rings.size(); ++r) {
    const geometry::Ring& ring = scene.road.rings[r];
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const double d = glm::distance(ring[i], world);
      if (d < bestDistance || (!best && d <= bestDistance)) {
        bestDistance = d;
        best = VertexHit{static_cast<int>(r), static_cast<int>(i), d / view.camera.unitsPerPixel};
      }
    }
  }
  return best;
}

std::optional<VertexHit> pickEdgeMiddle(const scene::Scene& scene, const View& view,
                                        glm::dvec2 pixel, double radiusPx) {
  std::optional<VertexHit> best;
  double bestDistance = radiusPx;
  for (std::size_t r = 0; r < scene.road.rings.size(); ++r) {
    const geometry::Ring& ring = scene.road.rings[r];
    const std::size_t n = ring.size();
    if (n < 2) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec2 a = view.toPixel(ring[i]);
      const glm::dvec2 b = view.toPixel(ring[(i + 1) % n]);
      const glm::dvec2 ab = b - a;
      const double length2 = glm::dot(ab, ab);
      if (!(length2 > 0.0)) continue;
      const double t = glm::dot(pixel - a, ab) / length2;
      if (t < 0.25 || t > 0.75) continue;
      const double d = glm::distance(a + t * ab, pixel);
      if (d <= bestDistance) {
        bestDistance = d;
        best = VertexHit{static_cast<int>(r), static_cast<int>(i), d};
      }
    }
  }
  return best;
}

int pickCar(const scene::Scene& scene, const View& view, glm::dvec2 pixel, double time,
            double slackPx) {
  const std::size_t shown = scene::carsShown(scene);
  const glm::dvec2 defaultSize = scene::defaultCarSize(scene);
  for (std::size_t i = 0; i < shown; ++i) {
    const scene::Car& car = scene.cars[i];
    if (car.track.keyframes.empty()) continue;
    const glm::dvec2 size = scene::carSize(car, defaultSize);
    const anim::Pose now = anim::evaluateTrack(car.track, time).pose;
    const anim::Keyframe& k0 = car.track.keyframes.front();
    if (inBody(view, size, now, pixel, slackPx) ||
        inBody(view, size, {k0.position, k0.headingDeg}, pixel, slackPx)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

int pickKeyframe(const scene::Scene& scene, const View& view, int car, glm::dvec2 pixel,
                 double radiusPx) {
  if (car < 0 || static_cast<std::size_t>(car) >= scene.cars.size()) return -1;
  const scene::Car& c = scene.cars[static_cast<std::size_t>(car)];
  const glm::dvec2 size = scene::carSize(scene, c);
  const glm::dvec2 world = view.toWorld(pixel);
  int best = -1;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < c.track.keyframes.size(); ++k) {
    const anim::Keyframe& key = c.track.keyframes[k];
    const double d = glm::distance(key.position, world);
    const bool near = d <= radiusPx * view.camera.unitsPerPixel ||
                      inBody(view, size, {key.position, key.headingDeg}, pixel, 2.0);
    if (near && d < bestDistance) {
      bestDistance = d;
      best = static_cast<int>(k);
    }
  }
  return best;
}

glm::dvec2 headingHandle(const scene::Scene& scene, int car, int keyframe) {
  const scene::Car& c = scene.cars[static_cast<std::size_t>(car)];
  const anim::Keyframe& k = c.track.keyframes[static_cast<std::size_t>(keyframe)];
  return k.position + 1.2 * scene::carSize(scene, c).x * anim::direction(k.headingDeg);
}

}  // namespace roadloop::viewer
