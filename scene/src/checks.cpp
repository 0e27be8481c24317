// off_road by sampling each car's centre against a RoadLocator at k / 60 s; speed_clamped
// straight from the anim Timeline.
#include "roadloop/scene/checks.hpp"

#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/validate.hpp"

#include <cmath>

namespace roadloop::scene {

std::string_view kindName(WarningKind kind) {
  switch (kind) {
    case WarningKind::OffRoad:
      return "off_road";
    case WarningKind::SpeedClamped:
      return "speed_clamped";
  }
  return "unknown";
}

namespace {

/// The sample times of one car: time(k) for k < count, increasing.
struct SampleTimes {
  std::size_t count = 0;
  double end = 0.0;  // period (closed) or end time (open)
  bool closed = true;
  bool uniform = false;  // too many 60 Hz samples: evenly spaced instead

  double time(std::size_t k) const {
    if (uniform) {
      return closed ? end * static_cast<double>(k) / static_cast<double>(count)
                    : end * static_cast<double>(k) / static_cast<double>(count - 1);
    }
    return static_cast<double>(k) / kOffRoadRateHz;
  }
};

SampleTimes sampleTimes(const anim::Timeline& timeline) {
  SampleTimes s;
  s.end = timeline.period();
  s.closed = timeline.closed();
  if (timeline.segmentCount() == 0 || !(s.end > 0.0) || !std::isfinite(s.end)) return s;
  const double limit = static_cast<double>(kMaxOffRoadSamples);
  const double estimate = std::floor(s.end * kOffRoadRateHz);
  if (estimate + 2.0 > limit) {
    s.uniform = true;
    s.count = kMaxOffRoadSamples;
    return s;
  }
  // The number of k with k / 60 < end (closed) or <= end (open), from the estimate, exactly.
  auto k = static_cast<std::size_t>(estimate);
  const auto inside = [&](std::size_t i) {
    const double t = static_cast<double>(i) / kOffRoadRateHz;
    return s.closed ? t < s.end : t <= s.end;
  };
  while (k > 0 && !inside(k - 1)) --k;
  while (inside(k)) ++k;
  s.count = k;
  return s;
}

}  // namespace

std::vector<std::pair<double, double>> offRoadIntervals(const geometry::RoadLocator& locator,
                                                        const anim::Timeline& timeline) {
  std::vector<std::pair<double, double>> out;
  const SampleTimes times = sampleTimes(timeline);
  const auto off = [&](double t) { return !locator.onRoad(timeline.at(t).pose.position); };
  bool previousOff = false;
  for (std::size_t k = 0; k < times.count; ++k) {
    const double t = times.time(k);
    const bool now = off(t);
    if (now && !previousOff) out.push_back({t, t});
    if (now) out.back().second = t;
    previousOff = now;
  }
  return out;
}

std::vector<Warning> checkScene(const Scene& scene, const geometry::RoadLocator* locator) {
  std::vector<Warning> out;
  for (std::size_t car = 0; car < scene.cars.size(); ++car) {
    const anim::Track& track = scene.cars[car].track;
    if (!anim::validateTrack(track).empty()) continue;
    const anim::Timeline timeline(track);
    if (locator != nullptr) {
      std::vector<std::pair<double, double>> intervals = offRoadIntervals(*locator, timeline);
      if (!intervals.empty()) {
        Warning w;
        w.kind = WarningKind::OffRoad;
        w.car = car;
        w.intervals = std::move(intervals);
        out.push_back(std::move(w));
      }
    }
    for (const anim::SpeedClamp& clamp : timeline.speedClamps()) {
      Warning w;
      w.kind = WarningKind::SpeedClamped;
      w.car = car;
      w.segment = clamp.segment;
      w.factor = clamp.factor;
      out.push_back(std::move(w));
    }
  }
  return out;
}

std::vector<Warning> checkScene(const Scene& scene) {
  if (scene.cars.empty()) return {};  // nothing to check: spare validating a large road
  if (!geometry::validate(scene.road).valid) return checkScene(scene, nullptr);
  const geometry::RoadLocator locator(scene.road);
  return checkScene(scene, &locator);
}

std::vector<bool> offRoadNow(const geometry::RoadLocator& locator,
                             std::span<const anim::Pose> poses) {
  std::vector<bool> out(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) out[i] = !locator.onRoad(poses[i].position);
  return out;
}

}  // namespace roadloop::scene
