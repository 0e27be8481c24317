#pragma once
// A car's path as a polyline for drawing: each segment sampled along its own path parameter
// (evenly along a circular arc, in u along a bezier). Not timed: see sampling.hpp for that.

#include "roadloop/anim/keyframe.hpp"
#include "roadloop/anim/timeline.hpp"

#include <glm/vec2.hpp>

#include <cstddef>
#include <vector>

namespace roadloop::anim {

/// How finely to sample.
struct TrajectoryOptions {
  /// Intervals per bezier or circular segment (default 32; 0 counts as 1). Linear segments and
  /// circular ones without a turn are straight and use 1.
  std::size_t samplesPerSegment = 32;
};

/// A track's path.
struct Trajectory {
  /// The polyline, starting at keyframe 0; a closed track's ends where it starts (the same point
  /// twice), an open one's at the last keyframe. Empty for fewer than 2 keyframes.
  std::vector<glm::dvec2> points;
  /// points[segmentFirst[i]] is segment i's start keyframe; one entry per segment.
  std::vector<std::size_t> segmentFirst;
};

/// The path of a precomputed track. Allocates the result; never fails.
Trajectory trajectory(const Timeline& timeline, const TrajectoryOptions& options = {});

/// The path of track: one-off form. Precondition as for Timeline(track).
Trajectory trajectory(const Track& track, const TrajectoryOptions& options = {});

}  // namespace roadloop::anim
