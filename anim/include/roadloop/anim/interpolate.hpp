#pragma once
// One segment between two keyframes, driven in one of the three modes of SPEC section 3
// (linear, bezier, circular "twist"), plus the angle helpers they share.
// Time along the whole track (prefix sums, looping, holding) is timeline.hpp's job.

#include "roadloop/anim/keyframe.hpp"
#include "roadloop/anim/retiming.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <variant>

namespace roadloop::anim {

/// An angle in degrees wrapped into (-180, 180]: SPEC's wrap(d) = d - 360 ceil((d - 180) / 360),
/// evaluated without rounding (fmod, then at most one exact +-360), so any finite d lands in
/// range; also what the CLI uses to print headings. NaN stays NaN, +-inf gives NaN.
double wrapDeg(double deg);

/// The unit vector dir(h) = (cos h, sin h) of a heading in degrees (any finite value; 730, 10
/// and -350 give the same vector bit for bit). Non-finite input gives NaN components.
glm::dvec2 direction(double headingDeg);

/// The turn of a segment, wrap(h1 - h0), in degrees in (-180, 180] (SPEC: on the stored values).
double turnDeg(const Keyframe& k0, const Keyframe& k1);

/// B0..B3 of the bezier segment from k0 to k1 (duration and speed from k0 / k1 as in SPEC):
/// B1 = p0 + (v0 T / 3) dir(h0), B2 = p1 - (v1 T / 3) dir(h1). Defined for any mode.
std::array<glm::dvec2, 4> bezierControls(const Keyframe& k0, const Keyframe& k1);

/// The circular ("twist") geometry of a segment: the rigid rotation taking pose k0 to pose k1.
struct CircularArc {
  bool translation = true;      ///< true when the turn is 0: a straight move, no fixed point
  glm::dvec2 centre{0.0, 0.0};  ///< the rotation's fixed point (undefined when translation)
  double radius = 0.0;          ///< |p0 - centre| = |p1 - p0| / (2 |sin(b/2)|); 0 when translation
  double turnRad = 0.0;         ///< b = wrap(h1 - h0) in radians, in (-pi, pi]
  double length = 0.0;          ///< arc length L, road units; |p1 - p0| when translation
};

/// The circular arc between two keyframes (whatever k0.mode is). A turn below 1e-200 rad is
/// treated as 0. Precondition: finite positions and headings; otherwise fields are NaN.
CircularArc circularArc(const Keyframe& k0, const Keyframe& k1);

/// A segment's per-segment constants, precomputed once so evaluation is cheap and allocation-free.
/// The mode and duration are k0's (SPEC: keyframe i's mode governs segment i).
class alignas(64) SegmentCurve {
 public:
  /// A degenerate linear segment at the origin (for containers).
  SegmentCurve() = default;

  /// Precomputes the segment from k0 to k1. Precondition: both pass validateTrack's checks;
  /// with non-finite values evaluation returns NaN rather than failing.
  SegmentCurve(const Keyframe& k0, const Keyframe& k1);

  /// The pose at u = t / T in [0, 1] (clamped; NaN counts as 0). At u = 0 it is k0's position
  /// and heading exactly; at u = 1 the position is p1 exactly and the heading is
  /// h0 + wrap(h1 - h0) (equal to h1 modulo 360). Headings are unwrapped, not reduced.
  Pose at(double u) const;

  /// The position at the path's own parameter w in [0, 1]: the arc parameter s for circular,
  /// u otherwise (no re-timing). For drawing evenly along an arc.
  glm::dvec2 pathPosition(double w) const;

  /// The arc parameter s at u: re-timed for circular (retiming.hpp), s = u for other modes.
  double arcParameter(double u) const;

  Mode mode() const { return mode_; }            ///< k0.mode
  double duration() const { return duration_; }  ///< k0.duration, seconds
  double turnDeg() const { return turnDeg_; }    ///< wrap(h1 - h0), degrees
  const Pose& start() const { return start_; }   ///< k0's pose, exactly
  Retiming retiming() const;                     ///< circular re-timing (any mode)
  CircularArc arc() const;                       ///< circular geometry (any mode)

 private:
  // Bezier: D0 = B1 - B0 and D2 = B3 - B2 straight from speed and heading (D1 is formed from
  // them when needed), so a short tangent survives large coordinates; h0 reduced to (-180, 180].
  struct BezierData {
    glm::dvec2 d0{0.0, 0.0};
    glm::dvec2 d2{0.0, 0.0};
    double h0Reduced = 0.0;
  };
  // Circular: b / 2 (0 for a translation), K = (p1 - p0) e^{-ib/2} / sin(b/2) as a complex
  // number, and the re-timing's L, a0, a1.
  struct CircularData {
    double halfTurn = 0.0;
    glm::dvec2 k{0.0, 0.0};
    double arcLength = 0.0;
    double a0 = 0.0;
    double a1 = 0.0;
  };

  // Laid out for at() over 10^4 cars a frame: one cache line serves every mode, the next
  // holds the mode's own data; the re-timing report is cold.
  Pose start_;
  glm::dvec2 p1_{0.0, 0.0};
  double turnDeg_ = 0.0;
  double duration_ = 1.0;
  Mode mode_ = Mode::Linear;
  alignas(64) std::variant<std::monostate, BezierData, CircularData> data_;
  Retiming retiming_;
};

/// The pose of the segment from k0 to k1 at u in [0, 1]: one-off form of SegmentCurve::at.
Pose evaluateSegment(const Keyframe& k0, const Keyframe& k1, double u);

}  // namespace roadloop::anim
