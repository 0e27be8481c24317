#pragma once
// The smooth preview: OpenSubdiv's limit of each ring, the closed uniform cubic B-spline of
// its vertices, sampled n * 2^level times; the road's corners (vertex sharpness, SPEC section 7)
// shape it with OpenSubdiv's semi-sharp rules. OpenSubdiv computes the limit stencils once per
// level (and per sharpness pattern of a span near a corner); moving vertices then costs one
// stencil application (PreviewEvaluator). Comparing the preview with the control rings is
// compare.hpp's job, not this file's.

#include "roadloop/geometry/road.hpp"

#include <glm/vec2.hpp>

#include <memory>
#include <vector>

namespace roadloop::geometry {

/// Highest subdivision level preview() accepts.
inline constexpr int kMaxPreviewLevel = 6;

/// Options for preview().
struct PreviewOptions {
  int level = 3;  ///< subdivision level, 0..kMaxPreviewLevel (default 3)
};

/// Preview rings paired with the road's rings by index, of points of type `Point`.
template <class Point>
struct BasicPreview {
  int level = 3;                          ///< the level the rings were evaluated at (default 3)
  std::vector<std::vector<Point>> rings;  ///< ring k has road.rings[k].size() * 2^level points

  bool operator==(const BasicPreview&) const = default;
};

/// The preview in doubles (rings of type Ring): what preview(), compare() and the file formats
/// read.
using Preview = BasicPreview<glm::dvec2>;

/// The preview in floats, for drawing only: half the memory (the viewer's, LiveOptions::
/// previewInFloat). Each point is the double one (as Preview holds it) rounded to float.
using FloatPreview = BasicPreview<glm::vec2>;

/// Computes the preview: point m of ring k is the limit curve at parameter m / 2^level counted
/// from vertex 0 in the ring's own order (so point m * 2^level is the limit position of vertex
/// m). Without corners the curve is the closed uniform cubic B-spline of the ring; a corner of
/// sharpness s at vertex v is OpenSubdiv's vertex sharpness s there (Catmark's semi-sharp rules,
/// s as a float, 10 and above infinite: the limit position of v is v itself and the curve turns
/// a corner there), and changes only the points of parameter within 1 of v (spans v-1 and v).
/// Throws std::invalid_argument for a level outside 0..6, a ring with fewer than 3 vertices or
/// corners that break Road's invariant (cornersProblem), std::runtime_error if OpenSubdiv reports
/// an error.
Preview preview(const Road& road, const PreviewOptions& options = {});

/// Reusable preview state: holds OpenSubdiv's limit stencils for the level, so re-evaluating
/// after vertices move applies stencils only, and moving one vertex updates a few points.
class PreviewEvaluator {
 public:
  /// Builds (or takes from the process-wide cache) the stencils for options.level. Throws
  /// std::invalid_argument for a level outside 0..6, std::runtime_error if OpenSubdiv fails.
  explicit PreviewEvaluator(const PreviewOptions& options = {});
  ~PreviewEvaluator();
  PreviewEvaluator(PreviewEvaluator&&) noexcept;
  PreviewEvaluator& operator=(PreviewEvaluator&&) noexcept;

  /// The level this evaluator evaluates at.
  int level() const;

  /// Evaluates the preview of the road (with its corners) into `out`, reusing its storage (no
  /// allocation when the ring sizes are unchanged). Stencils of a new sharpness pattern are built
  /// by OpenSubdiv on first use (process-wide cache). Throws std::invalid_argument for a ring with
  /// fewer than 3 vertices or bad corners, leaving `out` unchanged.
  void evaluate(const Road& road, Preview& out) const;
  /// The same in floats: each point evaluated in doubles, then rounded.
  void evaluate(const Road& road, FloatPreview& out) const;

  /// Re-evaluates only the 4 * 2^level preview points of ring `ring` whose parameter is within
  /// 2 of vertex `vertex`, after that vertex moved or its sharpness changed (the road's corners
  /// as they are now, near the vertex included); `out` must hold the last evaluate() of a road
  /// with the same ring sizes at this level, and the road's other corners must be unchanged
  /// since. Throws std::invalid_argument (leaving `out` unchanged) for an index out of range, an
  /// `out` of the wrong shape or a corner of that ring outside it or 0..10.
  void updateVertex(const Road& road, int ring, int vertex, Preview& out) const;
  /// The same in floats.
  void updateVertex(const Road& road, int ring, int vertex, FloatPreview& out) const;

 private:
  template <class Point>
  void evaluateInto(const Road& road, BasicPreview<Point>& out) const;
  template <class Point>
  void updateInto(const Road& road, int ring, int vertex, BasicPreview<Point>& out) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace detail {

/// Reference for tests: the preview of one ring from OpenSubdiv's limit stencils on a ribbon of
/// quads built along the whole ring (no per-span reuse). Slow and memory-hungry (a dense stencil
/// per point); same failures as preview().
Ring previewRingOnFullRibbon(const Ring& ring, int level);
/// Same, with vertex v of the ring of sharpness sharpness[v] (one per vertex, 0..10; empty: all
/// 0) on the whole ribbon; throws std::invalid_argument for a wrong count or value.
Ring previewRingOnFullRibbon(const Ring& ring, int level, const std::vector<double>& sharpness);

}  // namespace detail

}  // namespace roadloop::geometry
