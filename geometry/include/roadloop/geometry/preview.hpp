#pragma once
// The smooth preview: OpenSubdiv's limit of each ring, the closed uniform cubic B-spline of
// its vertices, sampled n * 2^level times. OpenSubdiv computes the limit stencils once per
// level; moving vertices then costs one stencil application (PreviewEvaluator). Comparing the
// preview with the control rings is compare.hpp's job, not this file's.

#include "roadloop/geometry/road.hpp"

#include <memory>
#include <vector>

namespace roadloop::geometry {

/// Highest subdivision level preview() accepts.
inline constexpr int kMaxPreviewLevel = 6;

/// Options for preview().
struct PreviewOptions {
  int level = 3;  ///< subdivision level, 0..kMaxPreviewLevel (default 3)
};

/// Preview rings paired with the road's rings by index.
struct Preview {
  int level = 3;            ///< the level the rings were evaluated at (default 3)
  std::vector<Ring> rings;  ///< ring k has road.rings[k].size() * 2^level points

  bool operator==(const Preview&) const = default;
};

/// Computes the preview: point m of ring k is the B-spline at parameter m / 2^level counted
/// from vertex 0 in the ring's own order (so point m * 2^level is the limit position of vertex
/// m). Throws std::invalid_argument for a level outside 0..6 or a ring with fewer than 3
/// vertices, std::runtime_error if OpenSubdiv reports an error.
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

  /// Evaluates the preview of the road into `out`, reusing its storage (no allocation when the
  /// ring sizes are unchanged). Throws std::invalid_argument for a ring with fewer than 3
  /// vertices, leaving `out` unchanged.
  void evaluate(const Road& road, Preview& out) const;

  /// Re-evaluates only the 4 * 2^level preview points of ring `ring` whose parameter is within
  /// 2 of vertex `vertex`, after that vertex moved; `out` must hold the last evaluate() of a road
  /// with the same ring sizes at this level. Throws std::invalid_argument (leaving `out`
  /// unchanged) for an index out of range or an `out` of the wrong shape.
  void updateVertex(const Road& road, int ring, int vertex, Preview& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace detail {

/// Reference for tests: the preview of one ring from OpenSubdiv's limit stencils on a ribbon of
/// quads built along the whole ring (no per-span reuse). Slow and memory-hungry (a dense stencil
/// per point); same failures as preview().
Ring previewRingOnFullRibbon(const Ring& ring, int level);

}  // namespace detail

}  // namespace roadloop::geometry
