#include "roadloop/anim/validation.hpp"

#include <cmath>

namespace roadloop::anim {

namespace {

// Appends a problem for a finite, bounded value; returns whether the value passed.
bool checkNumber(std::vector<TrackProblem>& out, const std::string& path, double value) {
  if (!std::isfinite(value)) {
    out.push_back({path, "must be a finite number"});
    return false;
  }
  if (std::abs(value) > kMaxMagnitude) {
    out.push_back({path, "must be at most 1e15 in magnitude"});
    return false;
  }
  return true;
}

}  // namespace

std::vector<TrackProblem> validateTrack(const Track& track) {
  std::vector<TrackProblem> out;
  if (track.keyframes.size() < 2) {
    out.push_back({"keyframes", "a car needs at least 2 keyframes, has " +
                                    std::to_string(track.keyframes.size())});
  }
  for (std::size_t i = 0; i < track.keyframes.size(); ++i) {
    const Keyframe& k = track.keyframes[i];
    const std::string base = "keyframes[" + std::to_string(i) + "].";
    checkNumber(out, base + "position[0]", k.position.x);
    checkNumber(out, base + "position[1]", k.position.y);
    if (!std::isfinite(k.headingDeg))
      out.push_back({base + "heading_deg", "must be a finite number"});
    if (checkNumber(out, base + "speed", k.speed) && k.speed < 0.0) {
      out.push_back({base + "speed", "must be >= 0"});
    }
    if (checkNumber(out, base + "duration", k.duration) && !(k.duration > 0.0)) {
      out.push_back({base + "duration", "must be > 0"});
    }
    if (k.mode != Mode::Linear && k.mode != Mode::Bezier && k.mode != Mode::Circular) {
      out.push_back({base + "mode", "must be \"linear\", \"bezier\" or \"circular\""});
    }
  }
  return out;
}

std::string describe(const TrackProblem& problem) {
  return problem.path + ": " + problem.message;
}

}  // namespace roadloop::anim
