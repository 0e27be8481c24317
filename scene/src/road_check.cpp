#include "roadloop/scene/road_check.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/curvature.hpp"
#include "roadloop/geometry/locate.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

namespace roadloop::scene {
namespace {

std::string number(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

/// Runs of consecutive sample indices, kept as time intervals.
struct Runs {
  std::vector<std::pair<double, double>> intervals;
  std::uint64_t last = 0;
  bool any = false;

  void add(std::uint64_t k, double t) {
    if (any && last + 1 == k) {
      intervals.back().second = t;
    } else {
      intervals.push_back({t, t});
    }
    any = true;
    last = k;
  }
};

}  // namespace

std::string_view kindName(Finding::Kind kind) {
  return kind == Finding::Kind::BodyOffRoad ? "body_off_road" : "collision";
}

std::uint64_t checkSamples(const Scene& scene, const CheckOptions& options, double* horizonOut) {
  const double rate = options.rateHz;
  if (!std::isfinite(rate) || !(rate > 0.0) || rate > 1e4) {
    throw CheckError("--rate " + number(rate) + ": must be finite, > 0 and at most 10000");
  }
  double horizon = 0.0;
  if (options.until) {
    if (!std::isfinite(*options.until) || !(*options.until > 0.0)) {
      throw CheckError("--until " + number(*options.until) + ": must be finite and > 0");
    }
    horizon = *options.until;
  } else {
    for (const Car& car : scene.cars) {
      if (!anim::validateTrack(car.track).empty()) continue;
      horizon = std::max(horizon, anim::Timeline(car.track).period());
    }
  }
  if (horizonOut != nullptr) *horizonOut = horizon;
  // The k with k / rate < horizon, counted from an estimate and corrected exactly.
  const double estimate = std::floor(horizon * rate);
  const double limit = static_cast<double>(kMaxBodySamples);
  const double cars = static_cast<double>(std::max<std::size_t>(scene.cars.size(), 1));
  if (!(estimate <= limit) || (scene.cars.size() > 0 && estimate * cars > limit + 2.0 * cars)) {
    throw CheckError("the check would take more than 10^9 body samples (" +
                     std::to_string(scene.cars.size()) + " cars x about " + number(estimate) +
                     " samples): lower --rate or --until");
  }
  auto k = static_cast<std::uint64_t>(estimate);
  while (k > 0 && !(static_cast<double>(k - 1) / rate < horizon)) --k;
  while (static_cast<double>(k) / rate < horizon) ++k;
  if (k * scene.cars.size() > kMaxBodySamples) {
    throw CheckError("the check would take more than 10^9 body samples (" +
                     std::to_string(scene.cars.size()) + " cars x " + std::to_string(k) +
                     " samples): lower --rate or --until");
  }
  return k;
}

CheckResult checkRoad(const Scene& scene, const CheckOptions& options) {
  CheckResult result;
  result.samplesPerCar = checkSamples(scene, options, &result.horizon);
  result.validation = geometry::validate(scene.road);
  for (std::size_t r = 0; r < scene.road.rings.size(); ++r) {
    const geometry::Ring& ring = scene.road.rings[r];
    if (ring.size() < 3) continue;
    const geometry::MinRadius m = geometry::minRadiusOfCurvature(scene.road, r);
    result.rings.push_back({r, m.radius, m.point});
  }
  const std::size_t n = scene.cars.size();
  for (std::size_t c = 0; c < n; ++c) result.cars.push_back({c, std::nullopt, 0.0, {0.0, 0.0}});
  if (!result.validation.valid || n == 0) return result;

  const geometry::RoadLocator locator(scene.road);
  const glm::dvec2 defaultSize = defaultCarSize(scene);
  std::vector<anim::Timeline> timelines(n);
  std::vector<std::size_t> active;
  std::vector<glm::dvec2> sizes(n);
  for (std::size_t c = 0; c < n; ++c) {
    if (!anim::validateTrack(scene.cars[c].track).empty()) continue;
    timelines[c] = anim::Timeline(scene.cars[c].track);
    sizes[c] = carSize(scene.cars[c], defaultSize);
    active.push_back(c);
  }
  std::vector<Runs> offRoad(n);
  std::unordered_map<std::uint64_t, Runs> collisions;
  std::vector<geometry::Quad> bodies(n);
  std::vector<std::array<glm::dvec2, 2>> bounds(n);
  std::vector<std::size_t> order;
  order.reserve(active.size());
  const std::uint64_t total = result.samplesPerCar * active.size();
  std::uint64_t done = 0, reported = 0;
  for (std::uint64_t k = 0; k < result.samplesPerCar; ++k) {
    const double t = static_cast<double>(k) / options.rateHz;
    glm::dvec2 lo{0.0}, hi{0.0};
    for (std::size_t idx = 0; idx < active.size(); ++idx) {
      const std::size_t c = active[idx];
      const anim::Pose pose = timelines[c].at(t).pose;
      bodies[c] = geometry::bodyRectangle(pose.position, pose.headingDeg, sizes[c]);
      bounds[c] = geometry::quadBounds(bodies[c]);
      lo = idx == 0 ? pose.position : glm::min(lo, pose.position);
      hi = idx == 0 ? pose.position : glm::max(hi, pose.position);
      if (!locator.containsQuad(bodies[c])) {
        offRoad[c].add(k, t);
        continue;
      }
      const geometry::RoadLocator::Nearest near = locator.nearestBoundary(bodies[c]);
      Clearance& clearance = result.cars[c];
      if (!clearance.distance || near.distance < *clearance.distance) {
        clearance.distance = near.distance;
        clearance.time = t;
        clearance.point = near.point;
      }
    }
    // Broad phase: sweep along the axis the cars spread most along; exact test on the pairs
    // whose boxes overlap.
    const int axis = hi.x - lo.x >= hi.y - lo.y ? 0 : 1;
    order.assign(active.begin(), active.end());
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return bounds[a][0][axis] < bounds[b][0][axis];
    });
    for (std::size_t x = 0; x < order.size(); ++x) {
      const std::size_t a = order[x];
      for (std::size_t y = x + 1; y < order.size(); ++y) {
        const std::size_t b = order[y];
        if (bounds[b][0][axis] > bounds[a][1][axis]) break;
        const int other = 1 - axis;
        if (bounds[b][0][other] > bounds[a][1][other] ||
            bounds[a][0][other] > bounds[b][1][other]) {
          continue;
        }
        if (!geometry::interiorsIntersect(bodies[a], bodies[b])) continue;
        const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) * n + std::max(a, b);
        collisions[key].add(k, t);
      }
    }
    done += active.size();
    if (options.progress && done - reported >= (std::uint64_t{1} << 20)) {
      options.progress(done, total);
      reported = done;
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (!offRoad[c].intervals.empty()) {
      result.findings.push_back(
          {Finding::Kind::BodyOffRoad, c, 0, std::move(offRoad[c].intervals)});
    }
  }
  std::vector<Finding> pairs;
  for (auto& [key, runs] : collisions) {
    pairs.push_back({Finding::Kind::Collision, static_cast<std::size_t>(key / n),
                     static_cast<std::size_t>(key % n), std::move(runs.intervals)});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Finding& a, const Finding& b) {
    return std::pair(a.car, a.other) < std::pair(b.car, b.other);
  });
  result.findings.insert(result.findings.end(), std::make_move_iterator(pairs.begin()),
                         std::make_move_iterator(pairs.end()));
  return result;
}

}  // namespace roadloop::scene
