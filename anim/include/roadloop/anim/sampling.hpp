#pragma once
// Poses at a fixed rate, t = k / HZ, for `roadloop sample` (SPEC section 5). The data only:
// the CSV, its number format and the 10^7-row limit are the CLI's.

#include "roadloop/anim/keyframe.hpp"
#include "roadloop/anim/timeline.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace roadloop::anim {

/// Which times to sample.
struct SampleOptions {
  double rateHz = 60.0;             ///< samples per second, finite and > 0 (default 60)
  std::optional<double> durationS;  ///< sample t < durationS instead of t < period (default none)
};

/// One sample.
struct SampleRow {
  double time = 0.0;         ///< k / rateHz, seconds (a division, never accumulated)
  Pose pose;                 ///< unwrapped heading: wrapDeg it to print
  std::size_t segment = 0;   ///< as TrackState::segment
  Mode mode = Mode::Linear;  ///< that segment's mode
  double u = 0.0;            ///< as TrackState::u

  bool operator==(const SampleRow&) const = default;
};

/// How many rows sample() gives: the number of k >= 0 with k / rateHz < the limit (durationS,
/// else the period). 0 when rateHz is not finite and > 0, or the limit is not > 0 or is NaN;
/// approximate above 2^53 and saturating at UINT64_MAX. Cheap: call it before sample().
std::uint64_t sampleCount(const Timeline& timeline, const SampleOptions& options = {});

/// The rows at t = k / rateHz, k = 0 .. sampleCount() - 1; a closed track repeats past its
/// period and an open one holds. Allocates all rows: check sampleCount() first.
std::vector<SampleRow> sample(const Timeline& timeline, const SampleOptions& options = {});

/// One-off form of sample(Timeline(track), options). Precondition as for Timeline(track).
std::vector<SampleRow> sample(const Track& track, const SampleOptions& options = {});

}  // namespace roadloop::anim
