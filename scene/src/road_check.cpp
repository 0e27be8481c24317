#include "roadloop/scene/road_check.hpp"

#include "broad_phase.hpp"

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
  // No car: no body sample at all, so nothing to refuse (SPEC section 7 counts cars x samples)
  // and nothing to count (a horizon of 1e300 s has no 64-bit sample count).
  if (scene.cars.empty()) return 0;
  // The k with k / rate < horizon, counted from an estimate and corrected exactly.
  const double estimate = std::floor(horizon * rate);
  const double limit = static_cast<double>(kMaxBodySamples);
  const double cars = static_cast<double>(scene.cars.size());
  if (!(estimate <= limit) || estimate * cars > limit + 2.0 * cars) {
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

  // Pass 1, per car (the workers take cars in chunks as they finish, since cars cost very
  // differently): body on the road, clearance.
  //
  // The distance from a body to the boundary moves by at most the most any corner moved (a
  // body is the convex hull of its corners), so a body searched once bounds the distance of
  // every other body of the car from below. The search runs coarse to fine: first every
  // kStride-th sample (so the least is near its final value early), then the others, each
  // skipped when its bound from the probes on both sides and from the last search cannot beat
  // the least so far (the slack absorbs rounding). A search only looks a little beyond the
  // least (the car's length plus width, or 5 % of the distance): finding nothing there proves
  // that cutoff a lower bound. Ties go to the earliest sample, as in sample order.
  constexpr std::uint64_t kStride = 16;
  constexpr std::size_t kCarChunk = 16;
  std::atomic<std::size_t> nextCar{0};
  parallel([&](std::size_t worker) {
    struct Probe {
      geometry::Quad body{};
      bool onRoad = false;
      double bound = -std::numeric_limits<double>::infinity();  // of the distance
    };
    std::vector<Probe> probes;
    for (;;) {
      const std::size_t first = nextCar.fetch_add(kCarChunk, std::memory_order_relaxed);
      if (first >= active.size()) break;
      for (std::size_t idx = first; idx < std::min(first + kCarChunk, active.size()); ++idx) {
        const std::size_t c = active[idx];
        Clearance& clearance = result.cars[c];
        std::uint64_t leastK = 0;
        const auto search = [&](const geometry::Quad& body, std::uint64_t k) {
          // The cutoff must exceed the least, or an earlier tie is never found (a car of size
          // 0 at distance 0: the slack was 0).
          const double cutoff =
              clearance.distance
                  ? *clearance.distance +
                        std::max({sizes[c].x + sizes[c].y, 0.05 * *clearance.distance,
                                  std::numeric_limits<double>::min()})
                  : std::numeric_limits<double>::infinity();
          const geometry::RoadLocator::Nearest near = locator.nearestBoundary(body, cutoff);
          if (std::isinf(near.distance)) return cutoff;
          if (!clearance.distance || near.distance < *clearance.distance ||
              (near.distance == *clearance.distance && k < leastK)) {
            clearance.distance = near.distance;
            clearance.time = static_cast<double>(k) / options.rateHz;
            clearance.point = near.point;
            leastK = k;
          }
          return near.distance;
        };
        const auto bound = [](const geometry::Quad& from, double distance,
                              const geometry::Quad& body) {
          double moved = 0.0;
          for (std::size_t i = 0; i < 4; ++i)
            moved = std::max(moved, glm::length(body[i] - from[i]));
          return distance - moved;
        };
        // A probe is searched too only when its bound from the last one searched could beat
        // the least so far; otherwise that bound is its own.
        const auto beats = [&](double lower) {
          const double least = *clearance.distance;
          return !(lower > least + 1e-9 * std::max(1.0, least));
        };
        geometry::Quad anchor{};
        double anchorBound = -std::numeric_limits<double>::infinity();
        probes.assign((samples + kStride - 1) / kStride, Probe{});
        for (std::size_t j = 0; j < probes.size(); ++j) {
          Probe& p = probes[j];
          p.body = at(c, j * kStride);
          p.onRoad = locator.containsQuad(p.body);
          if (!p.onRoad) continue;
          if (clearance.distance) {
            const double lower = bound(anchor, anchorBound, p.body);
            if (!beats(lower)) {
              p.bound = lower;
              continue;
            }
          }
          p.bound = anchorBound = search(p.body, j * kStride);
          anchor = p.body;
        }
        anchorBound = -std::numeric_limits<double>::infinity();
        for (std::uint64_t k = 0; k < samples; ++k) {
          const double t = static_cast<double>(k) / options.rateHz;
          const std::size_t j = static_cast<std::size_t>(k / kStride);
          if (k % kStride == 0) {
            if (!probes[j].onRoad) offRoad[c].add(k, t);
            continue;
          }
          const geometry::Quad body = at(c, k);
          if (!locator.containsQuad(body)) {
            offRoad[c].add(k, t);
            continue;
          }
          if (clearance.distance) {
            double lower = bound(anchor, anchorBound, body);
            lower = std::max(lower, bound(probes[j].body, probes[j].bound, body));
            if (j + 1 < probes.size())
              lower = std::max(lower, bound(probes[j + 1].body, probes[j + 1].bound, body));
            if (!beats(lower)) continue;
          }
          anchorBound = search(body, k);
          anchor = body;
        }
        done.fetch_add(samples, std::memory_order_relaxed);
        report(worker);
      }
    }
  });

  // Pass 2, per sample (samples split in contiguous shares): collisions, the exact test on
  // the pairs whose boxes overlap (broad_phase.hpp). Each worker lists (pair, sample) events;
  // sorted, they give the runs. The bodies are posed a block of samples at a time car by car,
  // so each car's timeline is read once a block, not once a sample (10^4 timelines do not
  // stay in the cache).
  constexpr std::uint64_t kBlock = 16;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> events(threads);
  parallel([&](std::size_t worker) {
    const std::uint64_t begin = samples * worker / threads;
    const std::uint64_t end = samples * (worker + 1) / threads;
    std::vector<geometry::Quad> block(kBlock * n);  // the body of car c at sample s: s * n + c
    std::vector<std::array<glm::dvec2, 2>> bounds(n);
    std::vector<std::uint32_t> ids;
    ids.reserve(active.size());
    detail::BroadPhaseScratch scratch;
    for (std::uint64_t first = begin; first < end; first += kBlock) {
      const std::uint64_t count = std::min(kBlock, end - first);
      for (const std::size_t c : active)
        for (std::uint64_t s = 0; s < count; ++s) block[s * n + c] = at(c, first + s);
      for (std::uint64_t s = 0; s < count; ++s) {
        const std::uint64_t k = first + s;
        const geometry::Quad* bodies = block.data() + s * n;
        ids.clear();
        for (const std::size_t c : active) {
          bounds[c] = geometry::quadBounds(bodies[c]);
          const auto& b = bounds[c];
          if (std::isfinite(b[0].x) && std::isfinite(b[0].y) && std::isfinite(b[1].x) &&
              std::isfinite(b[1].y))
            ids.push_back(static_cast<std::uint32_t>(c));  // else no interior: meets nothing
        }
        detail::overlappingPairs(
            bounds, ids, scratch, [](std::uint32_t, std::uint32_t) { return false; },
            [&](std::uint32_t a, std::uint32_t b) {
              if (!geometry::interiorsIntersect(bodies[a], bodies[b])) return;
              events[worker].push_back(
                  {static_cast<std::uint64_t>(std::min(a, b)) * n + std::max(a, b), k});
            });
        done.fetch_add(active.size(), std::memory_order_relaxed);
        report(worker);
      }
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
