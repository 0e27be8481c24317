#pragma once
// The smooth preview: OpenSubdiv's limit of each ring, the closed uniform cubic B-spline of
// its vertices, sampled n * 2^level times. Topology and limit stencils are built once per
// ring size and level, so moving vertices costs one stencil application (PreviewEvaluator).

#include "roadloop/geometry/road.hpp"

#include <memory>
#include <vector>

namespace roadloop::geometry {

/// Options for preview().
struct PreviewOptions {
  int level = 3;  ///< subdivision level, 0..6 (default 3)
};

/// Preview rings paired with the road's rings by index.
struct Preview {
  int level = 3;
  std::vector<Ring> rings;  ///< ring k has road.rings[k].size() * 2^level points

  bool operator==(const Preview&) const = default;
};

/// Computes the preview: point m of ring k is the B-spline at parameter m / 2^level counted
/// from vertex 0. Throws std::invalid_argument for a level outside 0..6 or a ring with fewer
/// than 3 vertices.
Preview preview(const Road& road, const PreviewOptions& options = {});

/// Reusable preview state: keeps stencils per ring size, so re-evaluating after vertices
/// move (same ring sizes) applies stencils only.
class PreviewEvaluator {
 public:
  explicit PreviewEvaluator(const PreviewOptions& options = {});
  ~PreviewEvaluator();
  PreviewEvaluator(PreviewEvaluator&&) noexcept;
  PreviewEvaluator& operator=(PreviewEvaluator&&) noexcept;

  /// Evaluates the preview of the road into `out` (reusing its storage). Same failures as preview().
  void evaluate(const Road& road, Preview& out);

  /// Re-evaluates only the preview points of ring `ring` that depend on vertex `vertex`, after
  /// that vertex moved; `out` must hold the last evaluate() of a road with the same ring sizes.
  void updateVertex(const Road& road, int ring, int vertex, Preview& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadloop::geometry
