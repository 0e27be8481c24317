#pragma once
// A road under edit and what is derived from it (validation, fill, smooth preview), kept
// current as single vertices move, go in or out, or change their corner sharpness. While the
// road stays valid a move costs about the size of the neighbourhood it touches: the two moved
// edges are checked exactly against the edges a spatial index finds near them, the fill is
// re-triangulated around the vertex, and the preview re-applies the stencils of the
// 4 * 2^level points the vertex influences (a new sharpness: those points alone). An insert
// or delete does the same around its vertex, plus a few O(n) moves of plain arrays (later
// indices shift by one). Everything else (the road becomes or was invalid, another edit)
// recomputes from scratch, exactly as validate(), triangulate() and preview() do.

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/road.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace roadloop::geometry {

/// What a LiveRoad keeps current. The caller owns it (and can draw it without copies); only
/// the LiveRoad that last wrote it may update it. Of a valid road with finite figures, the
/// area and perimeter are the exact sums of their terms rounded once (kept by each move's
/// terms), so they may differ from validate()'s compensated sums in the last bits.
struct LiveResults {
  Validation validation;
  /// The filled road; empty when not wanted or the loop cannot be filled. Invalid roads are
  /// filled too (as triangulate() does), so the fill follows a drag that makes the road cross.
  /// Without LiveOptions::fillVertices, a valid road's fill lists no vertices: its triangles
  /// index the road's vertices ring by ring (LiveRoad::road()), which its vertices would be.
  Triangulation triangulation;
  /// Empty rings when not wanted, the road is invalid, or it would exceed maxPreviewPoints;
  /// also when LiveOptions::previewInFloat (then floatPreview holds it).
  Preview preview;
  /// The preview in floats, with LiveOptions::previewInFloat (else empty rings): the same
  /// points rounded to float, for drawing.
  FloatPreview floatPreview;
};

/// What a LiveRoad computes.
struct LiveOptions {
  bool fill = true;  ///< triangulate (default on)
  /// List the fill's vertices in triangulation.vertices (default on). Off: a valid road's fill
  /// leaves them out, its triangles indexing the road's own vertices ring by ring (the viewer:
  /// 16 bytes a vertex less); an invalid road's fill (triangulate()'s) still lists them.
  bool fillVertices = true;
  bool preview = true;                        ///< evaluate the preview (default on)
  int previewLevel = 3;                       ///< 0..kMaxPreviewLevel; others: no preview
  std::size_t maxPreviewPoints = 10'000'000;  ///< larger previews are left empty
  /// Keep the preview in floats (LiveResults::floatPreview), not in doubles (preview): half
  /// its memory, for a caller that only draws it (the viewer: 64 MiB, not 128, at 10^6
  /// vertices and level 3). Default off.
  bool previewInFloat = false;
};

/// How an update was done.
enum class LiveUpdate {
  Full,         ///< from scratch
  Incremental,  ///< around the moved vertex only
};

class LiveRoad {
 public:
  LiveRoad();
  ~LiveRoad();
  LiveRoad(LiveRoad&&) noexcept;
  LiveRoad& operator=(LiveRoad&&) noexcept;

  /// Computes everything for `road` into `out`. Never throws on bad geometry (NaN included;
  /// std::bad_alloc passes).
  void reset(const Road& road, const LiveOptions& options, LiveResults& out);

  /// Vertex `index` of ring `ring` moved to `p`; `out` holds what the last call wrote. The
  /// results equal a reset() of the moved road (the fill as a set of triangles; its vertex
  /// order may differ from triangulate()'s). Indices out of range or a non-finite p change
  /// nothing and return Full. O(1) but for the fill's list of inside triangles.
  LiveUpdate moveVertex(int ring, int index, glm::dvec2 p, LiveResults& out);

  /// Inserts p as vertex `index` of ring `ring` (0..its size; the vertices from index on move
  /// up one), with corner sharpness `sharpness` (0: none); the ring's corner entries from index
  /// on move up one, as Document::insertVertex renumbers them. `out` holds what the last call
  /// wrote. The results equal a reset() of the new road (the fill as a set of triangles).
  /// While the road stays valid this is local but for O(n) moves of plain arrays (the fill's
  /// vertex indices after the new vertex, the grid's edge ids, the rings' storage); an index
  /// out of range, a non-finite p or a sharpness outside 0..10 changes nothing and returns
  /// Full.
  LiveUpdate insertVertex(int ring, int index, glm::dvec2 p, double sharpness, LiveResults& out);

  /// Deletes vertex `index` of ring `ring` (its corner entry goes, later ones move down one).
  /// As insertVertex; refused (nothing changed, Full) for an index out of range or a ring that
  /// would keep fewer than 3 vertices.
  LiveUpdate deleteVertex(int ring, int index, LiveResults& out);

  /// Vertex `index` of ring `ring` gets corner sharpness `sharpness` (SPEC section 7: 0..10;
  /// 0 removes its entry from road().corners, which stay sorted); `out` holds what the last
  /// call wrote. Only the preview depends on corners: validation, fill and figures stay, and
  /// of the preview the spans near the vertex are re-evaluated (PreviewEvaluator::updateVertex).
  /// The results equal a reset() of the road with the new corner. An index out of range or a
  /// sharpness outside 0..10 (NaN included) changes nothing and returns Full; so does nothing
  /// else, except a preview that was wanted but missing (its corners refused before): then the
  /// preview alone is evaluated whole (Full). O(corners) for the entry, O(2^level) the preview.
  LiveUpdate setSharpness(int ring, int index, double sharpness, LiveResults& out);

  /// New options for the same road: only what they change is recomputed (a preview level or
  /// the preview switched on or off re-evaluates the preview alone). `out` holds what the
  /// last call wrote.
  void setOptions(const LiveOptions& options, LiveResults& out);

  /// After a moveVertex() that returned Incremental: the triangles of out.triangulation it
  /// rewrote (indices into its triangles; the others are as the call before left them). Null
  /// after any other call, or when the move listed the fill anew (any triangle may differ).
  const std::vector<std::uint32_t>* changedTriangles() const;

  /// The road as of the last call (empty before the first reset).
  const Road& road() const;
  /// The options of the last reset.
  const LiveOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadloop::geometry
