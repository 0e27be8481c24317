#pragma once
// The animation's plain data: poses, keyframes with their segment modes, and a car's track.
// Evaluation lives in interpolate.hpp and timeline.hpp; this file holds no behaviour.

#include <glm/vec2.hpp>

#include <string_view>
#include <vector>

namespace roadloop::anim {

/// How the segment from keyframe i to keyframe i+1 is driven (SPEC section 3).
enum class Mode { Linear, Bezier, Circular };

/// "linear", "bezier" or "circular".
std::string_view modeName(Mode mode);

/// Where a car is and where it faces: degrees counter-clockwise from +x.
struct Pose {
  glm::dvec2 position{0.0, 0.0};
  double headingDeg = 0.0;

  bool operator==(const Pose&) const = default;
};

/// One keyframe: a pose, the speed there, and the segment that starts here.
struct Keyframe {
  glm::dvec2 position{0.0, 0.0};
  double headingDeg = 0.0;   ///< any finite value; turns use wrap(h1 - h0)
  double speed = 0.0;        ///< road units per second, >= 0 (default 0)
  Mode mode = Mode::Linear;  ///< mode of the segment from this keyframe to the next
  double duration = 1.0;     ///< seconds of that segment, > 0 (default 1)

  bool operator==(const Keyframe&) const = default;
};

/// A car's keyframes; closed tracks drive from the last keyframe back to the first.
struct Track {
  std::vector<Keyframe> keyframes;  ///< 2 or more for a drivable track
  bool closed = true;               ///< default true

  bool operator==(const Track&) const = default;
};

}  // namespace roadloop::anim
