#include "roadloop/anim/sampling.hpp"

#include <cmath>
#include <limits>

namespace roadloop::anim {

std::uint64_t sampleCount(const Timeline& timeline, const SampleOptions& options) {
  const double rate = options.rateHz;
  const double limit = options.durationS ? *options.durationS : timeline.period();
  if (!(std::isfinite(rate) && rate > 0.0) || !(limit > 0.0)) return 0;
  const double estimate = std::ceil(limit * rate);
  constexpr double kExact = 9007199254740992.0;  // 2^53: beyond it k / rate is not exact
  if (!(estimate <= kExact)) {
    constexpr double kMax = static_cast<double>(std::numeric_limits<std::uint64_t>::max());
    return estimate >= kMax ? std::numeric_limits<std::uint64_t>::max()
                            : static_cast<std::uint64_t>(estimate);
  }
  // The product rounds: settle the count on the same division sample() uses.
  auto k = static_cast<std::uint64_t>(estimate);
  while (k > 0 && !(static_cast<double>(k - 1) / rate < limit)) --k;
  while (static_cast<double>(k) / rate < limit) ++k;
  return k;
}

std::vector<SampleRow> sample(const Timeline& timeline, const SampleOptions& options) {
  const std::uint64_t count = sampleCount(timeline, options);
  std::vector<SampleRow> rows;
  rows.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / options.rateHz;
    const TrackState state = timeline.at(t);
    rows.push_back({t, state.pose, state.segment, state.mode, state.u});
  }
  return rows;
}

std::vector<SampleRow> sample(const Track& track, const SampleOptions& options) {
  return sample(Timeline(track), options);
}

}  // namespace roadloop::anim
