#pragma once
// Shared helpers for the anim tests (and the scene and viewer tests, through
// support/scenes.hpp): a keyframe in one call, seeded random keyframes, angle comparison.

#include "roadloop/anim/interpolate.hpp"
#include "roadloop/anim/keyframe.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstddef>
#include <random>

namespace roadloop::anim::testing {

/// A keyframe, the arguments in the order of Keyframe's fields: position, heading (degrees),
/// speed, mode, duration.
inline Keyframe key(glm::dvec2 p, double heading = 0.0, double speed = 0.0,
                    Mode mode = Mode::Linear, double duration = 1.0) {
  return Keyframe{p, heading, speed, mode, duration};
}

/// |a - b| modulo 360, in [0, 180].
inline double angleGap(double a, double b) {
  return std::abs(wrapDeg(a - b));
}

/// The heading of a vector, degrees in (-180, 180].
inline double headingOf(const glm::dvec2& v) {
  return std::atan2(v.y, v.x) * 180.0 / 3.14159265358979323846;
}

/// Random keyframes: positions in [-100, 100]^2, headings in [-720, 720], speeds in [0, 20],
/// durations in [0.1, 5], the given mode.
class KeyframeSource {
 public:
  explicit KeyframeSource(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  Keyframe next(Mode mode) {
    Keyframe k;
    k.position = {uniform(-100.0, 100.0), uniform(-100.0, 100.0)};
    k.headingDeg = uniform(-720.0, 720.0);
    k.speed = uniform(0.0, 20.0);
    k.mode = mode;
    k.duration = uniform(0.1, 5.0);
    return k;
  }

  Track track(std::size_t count, bool closed) {
    Track t;
    t.closed = closed;
    for (std::size_t i = 0; i < count; ++i) t.keyframes.push_back(next(randomMode()));
    return t;
  }

  Mode randomMode() { return static_cast<Mode>(std::uniform_int_distribution<int>(0, 2)(rng_)); }

 private:
  std::mt19937 rng_;
};

}  // namespace roadloop::anim::testing
