#pragma once
// Private to roadloop::geometry: the limit curve of one span of a ring near its corners, as
// OpenSubdiv's semi-sharp rules make it (built in preview.cpp from OpenSubdiv's limit stencils,
// used by curvature.cpp). Not the sampled preview: the curve itself, piece by piece.

#include <array>
#include <memory>
#include <vector>

namespace roadloop::geometry::detail {

/// One cubic piece of span i's limit curve (span parameter u in [u0, u1]; u = 0 at vertex i,
/// 1 at vertex i + 1) as the four control points of a uniform cubic B-spline segment over the
/// piece, each a weighting of vertices i-1, i, i+1, i+2: control[j][c] weighs vertex i-1+c.
struct SpanPiece {
  double u0 = 0.0;
  double u1 = 1.0;
  std::array<std::array<double, 4>, 4> control{};
};

/// The pieces, in order, of the limit curve of a span whose vertices have sharpness a (vertex i)
/// and b (vertex i+1), both in 0..10 (10 and above infinite): one piece when both are 0 or
/// infinite, else the pieces between the parameters 2^-k (and 1 - 2^-k) where Sdc's semi-sharp
/// rule of level k stops. Built on first use by OpenSubdiv and cached (thread-safe). Throws
/// std::runtime_error if OpenSubdiv fails.
std::shared_ptr<const std::vector<SpanPiece>> spanPieces(double a, double b);

/// Whether sharpness s is infinite for OpenSubdiv (s >= 10): the curve turns a corner there.
bool infinitelySharp(double s);

}  // namespace roadloop::geometry::detail
