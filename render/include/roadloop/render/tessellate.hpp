#pragma once
// The CPU half of the GL backend: polylines become quads with mitred joins, in the layout the
// shape shader reads, and triangle batches lose the triangles that cannot be drawn. Pure and
// GL-free, so it is tested without a context; the shader's half (edge coverage, dashes) is
// stated here too.

#include "roadloop/render/draw_list.hpp"

#include <glm/ext/vector_double2.hpp>
#include <glm/vec2.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace roadloop::render::detail {

/// The narrowest line drawn, in pixels: thinner lines are drawn this wide.
inline constexpr float kMinLineWidthPx = 0.5f;
/// Pixels of feathering beyond a line's edge: the quads reach half the width plus this.
inline constexpr float kFeatherPx = 1.0f;
/// The longest mitre, in half widths: sharper joins are cut to it.
inline constexpr float kMaxMiter = 3.0f;

/// One vertex of the shape program: a world point pushed out by an offset in logical pixels.
/// `line` is (signed distance from the centre line in px, half width in px, arc length from
/// the line's start in world units or -1 when solid); the shader covers a fragment fully
/// up to half - 0.5 px from the centre line, half at `half`, none beyond half + 0.5, and drops
/// it where (arc / unitsPerPixel) mod (kDashPx + kDashGapPx) > kDashPx. Triangles carry
/// half = 1e9 (no edge) and arc -1. Colour: straight RGBA8.
struct ShapeVertex {
  float world[2];
  float offset[2];
  float line[3];
  std::uint8_t color[4];
};

/// Points a block of simplifyPolyline: the first finite point of each block of this many is
/// always kept, so what a block keeps depends on it alone (a view of part of a long line works
/// out the blocks it can show, not the whole line).
inline constexpr std::size_t kSimplifyBlock = 1024;

/// The points a polyline is drawn through at `unitsPerPixel`: its finite points, in blocks of
/// kSimplifyBlock; each block keeps its first one, then those at least half a pixel from the
/// last one kept. The line's own last point is kept, replacing the last one kept; a closed
/// line of 3 or more points loses a last point equal to its first. Returns whether it is drawn
/// closed; `out` holds fewer than 2 points when nothing is drawn.
bool simplifyPolyline(const Polyline& line, double unitsPerPixel, std::vector<glm::vec2>& out);

/// Scratch storage of tessellatePolyline: a caller that keeps it allocates nothing at steady
/// state.
struct PolylineScratch {
  std::vector<glm::vec2> points;      ///< the points drawn through
  std::vector<float> arcs;            ///< their arc lengths (dashed lines)
  std::vector<std::uint32_t> blocks;  ///< their blocks
  std::vector<float> blockArcs;       ///< each block's first point's arc length
  std::vector<std::uint8_t> needed;   ///< per block, whether it is worked out
  std::vector<glm::vec2> finite;      ///< a line's finite points, when some are not
  float closeArc = 0.0f;              ///< a closed line's arc length back at its start
};

/// What tessellatePolyline keeps of a long line between calls, when given one: each block's
/// box and length (functions of its points alone), so a caller that names the points changed
/// since (markChanged) has only their blocks measured again. Valid for a line of the size it
/// was measured at; any other size measures all.
struct LineBlocks {
  std::size_t points = 0;  ///< the line's size when measured; 0: nothing measured
  std::vector<std::array<float, 4>> boxes;
  std::vector<float> lengths;
  std::vector<std::uint8_t> stale;  ///< per block, to be measured again
  /// Points first..last (inclusive) of the line changed: the blocks whose box or length they
  /// enter are measured again at the next call.
  void markChanged(std::size_t first, std::size_t last);
  /// Points were inserted or erased from `first` on and the line is now `points` long (every
  /// later point moved: a vertex inserted or deleted): the blocks wholly before `first` keep
  /// their measures, the others are measured again at the next call.
  void markResized(std::size_t first, std::size_t points);
  /// Everything is measured again at the next call.
  void forget() { points = 0; }
};

/// A world rectangle, lo <= hi on both axes: the part of the world a draw can show.
struct WorldRect {
  glm::dvec2 lo{0.0}, hi{0.0};
  bool contains(const WorldRect& r) const {
    return lo.x <= r.lo.x && lo.y <= r.lo.y && r.hi.x <= hi.x && r.hi.y <= hi.y;
  }
};

/// Appends `line` as a strip of quads: two vertices per point (a closed line repeats its first
/// point at the end), on the mitre through the point at half the width plus kFeatherPx on each
/// side (the mitre at most kMaxMiter times that; a hairpin or a zero-length segment gets the
/// incoming normal), and two triangles per segment into `indices`, which count from the start
/// of `vertices`. Appends nothing when fewer than 2 points remain (simplifyPolyline) or the
/// width is not finite.
///
/// The dashes' arc lengths are measured along the line's finite points, all of them.
///
/// With `cull`, only the segments whose quads can reach into it are appended, each run of them
/// as a strip of its own whose vertices are those the whole line would have (the joins still
/// see the segments left out, and the dashes' arc lengths count them): drawn, they cover
/// exactly the pixels inside `cull` that the whole line covers. Only the blocks that can reach
/// into it are simplified, so a view of a small part of a long line costs a pass over its
/// points' boxes and lengths plus that part.
///
/// `measures`, with `cull`, keeps the blocks' measures for the next call on this line (see
/// LineBlocks); the result is the same with or without it.
void tessellatePolyline(const Polyline& line, double unitsPerPixel,
                        std::vector<ShapeVertex>& vertices, std::vector<std::uint32_t>& indices,
                        PolylineScratch& scratch, const WorldRect* cull = nullptr,
                        LineBlocks* measures = nullptr);

/// What the GL backend draws of a triangle batch, viewing the batch's own arrays (uploaded as
/// they are, no copy) unless some triangle must be left out.
struct FillMesh {
  std::span<const glm::vec2> vertices;     ///< the batch's vertices
  std::span<const std::uint32_t> indices;  ///< 3 per triangle into `vertices`; empty: arrays
  std::size_t triangles = 0;               ///< triangles drawn
  /// Not indexed: `vertices` taken three at a time, the first 3 * triangles of them.
  bool arrays = false;
};

/// The triangles of `batch` whose three corners are finite and whose indices are in range, in
/// order; a trailing incomplete triangle is ignored. When every triangle qualifies, the mesh
/// views the batch's arrays; otherwise `scratch` receives the indices of those that do (into
/// the batch's vertices) and the mesh's indices view it. With `cull`, a triangle also
/// qualifies only when its box meets `cull` grown by `margin` world units. `codes`, when given,
/// is scratch storage for a byte a vertex (kept by a caller that calls again).
/// `keptTriangles`, when given, receives the numbers of the triangles the mesh lists when it
/// does not view the batch's own indices (empty when it does: every triangle at its place).
FillMesh fillMesh(const TriangleBatch& batch, std::vector<std::uint32_t>& scratch,
                  const WorldRect* cull = nullptr, double margin = 0.0,
                  std::vector<std::uint8_t>* codes = nullptr,
                  std::vector<std::uint32_t>* keptTriangles = nullptr);

/// A fill vertex's code as fillMesh works it out for an indexed batch culled to `cull` grown
/// by `margin`: kFillNotFinite, or its sides of the rectangle (1 left, 2 right, 4 below, 8
/// above). A triangle is drawn when its indices are in range, none of its corners has
/// kFillNotFinite and its three codes share no side.
inline constexpr std::uint8_t kFillNotFinite = 16;
std::uint8_t fillCode(glm::vec2 p, const WorldRect& cull, double margin);
/// fillCode of each of the points into `codes` (as many as both hold), the same codes, four
/// points at a time where the machine has SSE2.
void fillCodes(std::span<const glm::vec2> points, const WorldRect& cull, double margin,
               std::span<std::uint8_t> codes);
/// Whether the triangle of corners a, b, c is drawn, by its corners' codes (fillCode):
/// its indices in range of `codes`, its corners finite and not all on one side.
bool fillDrawn(std::span<const std::uint8_t> codes, std::uint32_t a, std::uint32_t b,
               std::uint32_t c);

}  // namespace roadloop::render::detail
