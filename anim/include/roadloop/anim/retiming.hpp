#pragma once
// Speed re-timing of a circular segment (SPEC section 3): distance along the arc is the 1-D cubic
// Bezier 0, a0/3, L - a1/3, L at u, with a0 = v0 T and a1 = v1 T, clamped so it never runs
// backwards. Also the curve s(u) and the speed it gives, for the viewer's speed graph.

#include "roadloop/anim/keyframe.hpp"

#include <cstddef>
#include <vector>

namespace roadloop::anim {

/// The re-timing of one segment: what the Bezier uses after clamping.
struct Retiming {
  double arcLength = 0.0;  ///< L, road units, >= 0
  double duration = 1.0;   ///< T, seconds, > 0
  double a0 = 0.0;         ///< v0 T after clamping, road units
  double a1 = 0.0;         ///< v1 T after clamping, road units
  double factor = 1.0;     ///< 3 L / (v0 T + v1 T) when clamped, else 1
  bool clamped = false;    ///< v0 T + v1 T > 3 L (and L > 0): the `speed_clamped` warning

  bool operator==(const Retiming&) const = default;
};

/// The re-timing of a path of length arcLength (>= 0) driven in duration seconds (> 0) from speed
/// v0 to speed v1 (>= 0, road units per second). When v0 T + v1 T > 3 L both are scaled by
/// 3 L / (v0 T + v1 T); L = 0 never clamps. Preconditions unchecked: NaN in gives NaN fields.
Retiming retiming(double arcLength, double v0, double v1, double duration);

/// The re-timing of the circular segment from k0 to k1 (its arc length, k0.duration, k0.speed,
/// k1.speed), whatever k0.mode is.
Retiming segmentRetiming(const Keyframe& k0, const Keyframe& k1);

/// The arc parameter s = distance / L in [0, 1] at u in [0, 1] (clamped); s = u when L = 0.
/// s(0) = 0 and s(1) = 1 exactly; non-decreasing in u.
double arcParameter(const Retiming& r, double u);

/// The speed along the arc at u, road units per second (v0 at u = 0 and v1 at u = 1 unless
/// clamped); 0 when L = 0.
double arcSpeed(const Retiming& r, double u);

/// One point of the re-timing curve.
struct RetimingSample {
  double u = 0.0;      ///< time fraction t / T
  double s = 0.0;      ///< arc parameter at u
  double speed = 0.0;  ///< road units per second at u
};

/// The curve at u = k / (count - 1), k = 0 .. count - 1 (count = 1 gives u = 0 only; 0 gives
/// nothing). Allocates count samples.
std::vector<RetimingSample> sampleRetiming(const Retiming& r, std::size_t count);

}  // namespace roadloop::anim
