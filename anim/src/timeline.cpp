#include "roadloop/anim/timeline.hpp"

#include <cmath>

namespace roadloop::anim {

Timeline::Timeline(const Track& track) : closed_(track.closed) {
  const std::vector<Keyframe>& keys = track.keyframes;
  if (!keys.empty()) rest_ = {keys.front().position, keys.front().headingDeg};
  if (keys.size() < 2) return;
  const std::size_t count = track.closed ? keys.size() : keys.size() - 1;
  segments_.reserve(count);
  if (count > kInlineSegments) longStarts_.resize(count + 1);
  double* starts = count > kInlineSegments ? longStarts_.data() : shortStarts_.data();
  starts[0] = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    segments_.emplace_back(keys[i], keys[(i + 1) % keys.size()]);
    starts[i + 1] = starts[i] + keys[i].duration;
  }
}

TrackState Timeline::at(double t) const {
  const std::size_t count = segments_.size();
  if (count == 0) return {rest_, 0, Mode::Linear, 0.0};
  const double* starts = this->starts();
  const double period = starts[count];
  if (closed_) {
    if (!std::isfinite(t)) t = 0.0;
    t = std::fmod(t, period);
    if (t < 0.0) t += period;
    // A negative t within rounding of 0 lands on the period itself: that is time 0.
    if (!(t < period)) t = 0.0;
  } else {
    if (!(t > 0.0)) t = 0.0;
    if (t >= period) {
      const SegmentCurve& last = segments_[count - 1];
      return {last.at(1.0), count - 1, last.mode(), 1.0};
    }
  }
  // The largest i with starts[i] <= t; starts[0] = 0 <= t. Written out rather than
  // std::upper_bound so unsorted starts (invalid durations) stay in range.
  std::size_t lo = 0;
  std::size_t hi = count;
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (starts[mid] <= t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const SegmentCurve& segment = segments_[lo];
  double u = (t - starts[lo]) / segment.duration();
  if (!(u > 0.0)) u = 0.0;
  if (u > 1.0) u = 1.0;
  return {segment.at(u), lo, segment.mode(), u};
}

std::vector<SpeedClamp> Timeline::speedClamps() const {
  std::vector<SpeedClamp> out;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const SegmentCurve& segment = segments_[i];
    if (segment.mode() == Mode::Circular && segment.retiming().clamped) {
      out.push_back({i, segment.retiming().factor});
    }
  }
  return out;
}

TrackState evaluateTrack(const Track& track, double t) {
  return Timeline(track).at(t);
}

std::vector<SpeedClamp> speedClamps(const Track& track) {
  return Timeline(track).speedClamps();
}

}  // namespace roadloop::anim
