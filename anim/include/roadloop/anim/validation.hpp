#pragma once
// Checks that a track can be driven: the keyframe rules of SPEC section 2. Reading files and
// their JSON paths above the track (cars[i]) is the scene layer's job.

#include "roadloop/anim/keyframe.hpp"

#include <string>
#include <vector>

namespace roadloop::anim {

/// One thing wrong with a track, located by a path relative to the car.
struct TrackProblem {
  std::string path;     ///< e.g. "keyframes[2].duration", or "keyframes" for the count
  std::string message;  ///< e.g. "must be > 0"

  bool operator==(const TrackProblem&) const = default;
};

/// Largest magnitude allowed for coordinates, speeds and durations (SPEC section 2).
inline constexpr double kMaxMagnitude = 1e15;

/// Every problem of track, in keyframe order: fewer than 2 keyframes; a position, speed or
/// duration that is not finite or exceeds kMaxMagnitude in magnitude; a non-finite heading (any
/// finite heading is fine); speed < 0; duration <= 0; a mode outside the enum. All keyframes'
/// durations are checked, also the unused last one of an open track. Empty means valid.
std::vector<TrackProblem> validateTrack(const Track& track);

/// "path: message", the form the CLI prints after its "roadloop: FILE: cars[i]." prefix.
std::string describe(const TrackProblem& problem);

}  // namespace roadloop::anim
