#include "roadloop/scene/road_check.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/curvature.hpp"
#include "roadloop/geometry/locate.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>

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
  const std::uint64_t samples = result.samplesPerCar;
  const std::uint64_t total = samples * active.size();
  const auto at = [&](std::size_t c, std::uint64_t k) {
    const anim::Pose pose = timelines[c].at(static_cast<double>(k) / options.rateHz).pose;
    return geometry::bodyRectangle(pose.position, pose.headingDeg, sizes[c]);
  };
  // Work is split over threads in two passes, each thread writing only its own share, so the
  // result does not depend on the thread count. The calling thread is worker 0 and the only
  // one that reports progress.
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(
             options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency()),
             (active.size() + 63) / 64));
  std::atomic<std::uint64_t> done{0};
  std::uint64_t reported = 0;
  const auto report = [&](std::size_t worker) {
    if (worker != 0 || !options.progress) return;
    const std::uint64_t now = done.load(std::memory_order_relaxed);
    if (now - reported >= (std::uint64_t{1} << 20)) {
      options.progress(now / 2, total);  // two passes over the samples
      reported = now;
    }
  };
  const auto parallel = [&](auto&& work) {
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex failureLock;
    const auto guarded = [&](std::size_t worker) {
      try {
        work(worker);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failureLock);
        if (!failure) failure = std::current_exception();
      }
    };
    for (std::size_t w = 1; w < threads; ++w) pool.emplace_back(guarded, w);
    guarded(0);
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  };

  // Pass 1, per car (cars split in contiguous shares): body on the road, clearance.
  parallel([&](std::size_t worker) {
    const std::size_t begin = active.size() * worker / threads;
    const std::size_t end = active.size() * (worker + 1) / threads;
    for (std::size_t idx = begin; idx < end; ++idx) {
      const std::size_t c = active[idx];
      Clearance& clearance = result.cars[c];
      // The distance from a body to the boundary moves by at most the most any corner moved
      // (a body is the convex hull of its corners). The car keeps an anchor: the body of its
      // last search and a lower bound of that body's distance. A sample whose distance cannot
      // fall below the car's least so far skips the search (the slack absorbs rounding).
      geometry::Quad anchor{};
      double anchorBound = 0.0;
      for (std::uint64_t k = 0; k < samples; ++k) {
        const geometry::Quad body = at(c, k);
        const double t = static_cast<double>(k) / options.rateHz;
        if (!locator.containsQuad(body)) {
          offRoad[c].add(k, t);
          continue;
        }
        if (clearance.distance) {
          double moved = 0.0;
          for (std::size_t i = 0; i < 4; ++i)
            moved = std::max(moved, glm::length(body[i] - anchor[i]));
          const double least = *clearance.distance;
          if (anchorBound - moved > least + 1e-9 * std::max(1.0, least)) continue;
        }
        // Only a point nearer than the least so far matters, but a search a little beyond it
        // gives an anchor that lets the next samples skip: cut off at least + slack, the slack
        // the car's length plus width or 5 % of the distance. Finding nothing there proves the
        // cutoff a lower bound.
        const double cutoff = clearance.distance
                                  ? *clearance.distance + std::max(sizes[c].x + sizes[c].y,
                                                                   0.05 * *clearance.distance)
                                  : std::numeric_limits<double>::infinity();
        const geometry::RoadLocator::Nearest near = locator.nearestBoundary(body, cutoff);
        anchor = body;
        anchorBound = std::isinf(near.distance) ? cutoff : near.distance;
        if (std::isinf(near.distance)) continue;
        if (!clearance.distance || near.distance < *clearance.distance) {
          clearance.distance = near.distance;
          clearance.time = t;
          clearance.point = near.point;
        }
      }
      done.fetch_add(samples, std::memory_order_relaxed);
      report(worker);
    }
  });

  // Pass 2, per sample (samples split in contiguous shares): collisions. Broad phase: a sweep
  // along the axis the cars spread most along; exact test on the pairs whose boxes overlap.
  // Each worker lists (pair, sample) events; sorted, they give the runs.
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> events(threads);
  parallel([&](std::size_t worker) {
    const std::uint64_t begin = samples * worker / threads;
    const std::uint64_t end = samples * (worker + 1) / threads;
    std::vector<geometry::Quad> bodies(n);
    std::vector<std::array<glm::dvec2, 2>> bounds(n);
    std::vector<std::size_t> order;
    order.reserve(active.size());
    for (std::uint64_t k = begin; k < end; ++k) {
      glm::dvec2 lo{0.0}, hi{0.0};
      for (std::size_t idx = 0; idx < active.size(); ++idx) {
        const std::size_t c = active[idx];
        bodies[c] = at(c, k);
        bounds[c] = geometry::quadBounds(bodies[c]);
        const glm::dvec2 centre = 0.5 * (bounds[c][0] + bounds[c][1]);
        lo = idx == 0 ? centre : glm::min(lo, centre);
        hi = idx == 0 ? centre : glm::max(hi, centre);
      }
      const int axis = hi.x - lo.x >= hi.y - lo.y ? 0 : 1;
      const int other = 1 - axis;
      order.assign(active.begin(), active.end());
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return bounds[a][0][axis] < bounds[b][0][axis];
      });
      for (std::size_t x = 0; x < order.size(); ++x) {
        const std::size_t a = order[x];
        for (std::size_t y = x + 1; y < order.size(); ++y) {
          const std::size_t b = order[y];
          if (bounds[b][0][axis] > bounds[a][1][axis]) break;
          if (bounds[b][0][other] > bounds[a][1][other] ||
              bounds[a][0][other] > bounds[b][1][other]) {
            continue;
          }
          if (!geometry::interiorsIntersect(bodies[a], bodies[b])) continue;
          events[worker].push_back(
              {static_cast<std::uint64_t>(std::min(a, b)) * n + std::max(a, b), k});
        }
      }
      done.fetch_add(active.size(), std::memory_order_relaxed);
      report(worker);
    }
  });
  std::vector<std::pair<std::uint64_t, std::uint64_t>> all;
  for (auto& e : events) all.insert(all.end(), e.begin(), e.end());
  events.clear();
  std::sort(all.begin(), all.end());
  std::vector<Finding> pairs;
  Runs runs;
  for (std::size_t i = 0; i < all.size(); ++i) {
    runs.add(all[i].second, static_cast<double>(all[i].second) / options.rateHz);
    if (i + 1 == all.size() || all[i + 1].first != all[i].first) {
      pairs.push_back({Finding::Kind::Collision, static_cast<std::size_t>(all[i].first / n),
                       static_cast<std::size_t>(all[i].first % n), std::move(runs.intervals)});
      runs = Runs{};
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (!offRoad[c].intervals.empty()) {
      result.findings.push_back(
          {Finding::Kind::BodyOffRoad, c, 0, std::move(offRoad[c].intervals)});
    }
  }
  result.findings.insert(result.findings.end(), std::make_move_iterator(pairs.begin()),
                         std::make_move_iterator(pairs.end()));
  return result;
}

}  // namespace roadloop::scene
