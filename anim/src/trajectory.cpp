#include "roadloop/anim/trajectory.hpp"

#include <algorithm>

namespace roadloop::anim {

Trajectory trajectory(const Timeline& timeline, const TrajectoryOptions& options) {
  Trajectory out;
  const std::size_t count = timeline.segmentCount();
  if (count == 0) return out;
  const std::size_t curved = std::max<std::size_t>(1, options.samplesPerSegment);
  out.segmentFirst.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const SegmentCurve& segment = timeline.segment(i);
    const bool straight = segment.mode() == Mode::Linear ||
                          (segment.mode() == Mode::Circular && segment.arc().translation);
    const std::size_t steps = straight ? 1 : curved;
    out.segmentFirst.push_back(out.points.size());
    for (std::size_t k = 0; k < steps; ++k) {
      out.points.push_back(
          segment.pathPosition(static_cast<double>(k) / static_cast<double>(steps)));
    }
  }
  out.points.push_back(timeline.segment(count - 1).pathPosition(1.0));
  return out;
}

Trajectory trajectory(const Track& track, const TrajectoryOptions& options) {
  return trajectory(Timeline(track), options);
}

}  // namespace roadloop::anim
