#pragma once
// A car's timeline over its track (SPEC section 3): segment starts as prefix sums of the
// durations, a closed track looping with its period, an open one holding its last pose.
// Checking a track's values is validation.hpp's job; this file assumes a valid track.

#include "roadloop/anim/interpolate.hpp"
#include "roadloop/anim/keyframe.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace roadloop::anim {

/// Where a car is at one time, and which part of its track drives it.
struct TrackState {
  Pose pose;                 ///< position and unwrapped heading (wrapDeg it to print)
  std::size_t segment = 0;   ///< segment i runs from keyframe i to keyframe i + 1 (mod n)
  Mode mode = Mode::Linear;  ///< that segment's mode
  double u = 0.0;            ///< t / T within the segment, in [0, 1]

  bool operator==(const TrackState&) const = default;
};

/// A segment whose circular re-timing was clamped: the `speed_clamped` warning's data.
struct SpeedClamp {
  std::size_t segment = 0;  ///< segment index
  double factor = 1.0;      ///< 3 L / (v0 T + v1 T), in (0, 1)

  bool operator==(const SpeedClamp&) const = default;
};

/// A track precomputed for evaluation at many times: starts and per-segment constants.
/// Evaluation neither allocates nor throws.
class Timeline {
 public:
  /// An empty timeline: no segments, at() gives the default pose.
  Timeline() = default;

  /// Precomputes track. Precondition: validateTrack(track) is empty. Otherwise it still builds:
  /// with fewer than 2 keyframes there are no segments and at() gives keyframe 0's pose (or the
  /// default pose); bad numbers give unspecified poses, never undefined behaviour.
  explicit Timeline(const Track& track);

  /// The state at time t, seconds. Closed: t is taken as fmod(t, period), plus the period
  /// when negative. Open: before 0 it holds keyframe 0 (segment 0, u = 0); from the end on it
  /// holds the last pose (segment n - 2, u = 1). At a segment start the pose is that keyframe's
  /// own position and heading, bit for bit. Non-finite t counts as 0 (closed) or holds the
  /// nearer end (open; NaN counts as 0).
  TrackState at(double t) const;

  /// Closed: the sum of all n durations; open: of the first n - 1; 0 without segments.
  double period() const { return segments_.empty() ? 0.0 : starts()[segments_.size()]; }

  /// Number of segments: n (closed) or n - 1 (open); 0 with fewer than 2 keyframes.
  std::size_t segmentCount() const { return segments_.size(); }

  /// Start time of segment i (i == segmentCount() gives the period). Precondition: i in range.
  double segmentStart(std::size_t i) const { return starts()[i]; }

  /// Segment i's precomputed curve. Precondition: i < segmentCount().
  const SegmentCurve& segment(std::size_t i) const { return segments_[i]; }

  bool closed() const { return closed_; }  ///< the track's closed flag

  /// The circular segments whose re-timing was clamped, in segment order.
  std::vector<SpeedClamp> speedClamps() const;

 private:
  // Starts of up to kInlineSegments segments live in the object itself, saving a cache miss
  // per evaluation when many cars are evaluated in a row; longer tracks use the vector.
  static constexpr std::size_t kInlineSegments = 8;
  const double* starts() const {
    return longStarts_.empty() ? shortStarts_.data() : longStarts_.data();
  }

  std::array<double, kInlineSegments + 1> shortStarts_{};  // segmentCount() + 1 entries used
  std::vector<double> longStarts_;
  std::vector<SegmentCurve> segments_;
  Pose rest_;  // pose when there are no segments
  bool closed_ = true;
};

/// The state of track at time t: one-off form of Timeline(track).at(t) (allocates).
TrackState evaluateTrack(const Track& track, double t);

/// The clamped circular segments of track: one-off form of Timeline(track).speedClamps().
std::vector<SpeedClamp> speedClamps(const Track& track);

}  // namespace roadloop::anim
