#pragma once
// The pure half of rendering: a document plus its derived data becomes a list of plain
// primitives in world coordinates (y up). No GL here: tests check draw lists without a window,
// and the window (roadloop-view), the headless renderer (roadloop render) and the SVG backend
// (svg.hpp, roadloop export) draw them.

#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/live.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/derived.hpp"
#include "roadloop/scene/road_check.hpp"
#include "roadloop/scene/scene.hpp"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace roadloop::render {

/// Straight RGBA, 0..1.
using Color = glm::vec4;

/// The colour of "#rrggbb" (or "#rgb"), opaque; `fallback` when the text is anything else.
Color parseColor(const std::string& text, Color fallback);

/// Car i's colour when the scene gives none: a fixed palette, repeating.
Color paletteColor(std::size_t i);

/// The colour as straight 8-bit RGBA, each channel clamped to 0..1 and rounded (a non-finite
/// channel is 0): what both backends draw.
std::array<std::uint8_t, 4> toRgba8(const Color& color);

/// The colours buildDrawList gives the road, its control rings, its preview, its problems and
/// the road checks' marks.
inline constexpr Color kRoadColor{0.604f, 0.604f, 0.604f, 1.0f};     // #9a9a9a
inline constexpr Color kControlColor{0.169f, 0.169f, 0.169f, 1.0f};  // #2b2b2b
inline constexpr Color kPreviewColor{0.122f, 0.435f, 0.816f, 1.0f};  // #1f6fd0
inline constexpr Color kProblemColor{0.878f, 0.125f, 0.102f, 1.0f};  // #e0201a
inline constexpr Color kCheckColor{0.851f, 0.435f, 0.035f, 1.0f};    // #d96f09
inline constexpr Color kCombColor{0.478f, 0.271f, 0.729f, 0.8f};     // #7a45ba, 80 %

/// A dashed polyline's pattern along its length, in pixels: a dash, then a gap.
inline constexpr float kDashPx = 8.0f;
inline constexpr float kDashGapPx = 5.0f;

/// What a primitive shows, so a backend can name what it draws (the SVG's groups) and tests
/// can find it; drawing ignores it.
enum class Part : std::uint8_t {
  Other,       ///< anything else (the viewer's own overlays)
  Road,        ///< the filled road
  Trajectory,  ///< a car's path
  Control,     ///< a control ring
  Vertex,      ///< a control vertex
  Preview,     ///< a ring of the smooth preview
  Keyframe,    ///< a keyframe's pale copy of its car
  Selection,   ///< the selected car's keyframes, the selected keyframe and its handle
  Problem,     ///< a validation problem: edges, rings, points
  Car,         ///< a car posed at the frame's time
  Comb,        ///< the curvature comb along the preview
  Check,       ///< a road check's mark: least radius of curvature, least clearance
};

/// Filled triangles, one color per batch (the road's fill, problem highlights): `vertices`
/// taken three at a time, or, when `indices` is not empty, the triangles it lists (the road's
/// fill: one vertex per road vertex, not three per triangle).
struct TriangleBatch {
  std::vector<glm::vec2> vertices;  ///< world coordinates
  /// 3 per triangle into `vertices`; empty: not indexed (unless `shared` lists them)
  std::vector<std::uint32_t> indices;
  Color color{1.0f};
  Part part = Part::Other;  ///< default Other
  /// Triangles the batch indexes without owning them, in place of `indices` (which stays
  /// empty; default null; never an empty list): the viewer's fill, held once by its pipeline
  /// (derived.triangulation.triangles, DrawOptions::shareDerived). Valid while those are; their
  /// owner changes them in place, and the list is built or patched after each change.
  const std::vector<std::array<std::uint32_t, 3>>* shared = nullptr;

  /// The batch's indices, 3 per triangle: its own, or the shared triangles' (empty: not
  /// indexed).
  std::span<const std::uint32_t> indexList() const {
    if (!shared) return indices;
    if (shared->empty()) return {};
    static_assert(sizeof(std::array<std::uint32_t, 3>) == 3 * sizeof(std::uint32_t));
    return {shared->front().data(), 3 * shared->size()};
  }
  /// Triangles listed, a trailing incomplete one left out (whether or not they are finite).
  std::size_t triangleCount() const {
    return (shared || !indices.empty() ? indexList().size() : vertices.size()) / 3;
  }
  /// The corners of triangle t < triangleCount(); nullopt when one of its indices is out of
  /// range.
  std::optional<std::array<glm::vec2, 3>> triangle(std::size_t t) const;

  /// Equal batches draw the same triangles the same way, their indices owned or shared.
  bool operator==(const TriangleBatch& o) const {
    const std::span<const std::uint32_t> a = indexList(), b = o.indexList();
    return vertices == o.vertices && std::equal(a.begin(), a.end(), b.begin(), b.end()) &&
           color == o.color && part == o.part;
  }
};

/// A polyline of constant width in pixels (the control loop, the preview, trajectories).
struct Polyline {
  std::vector<glm::vec2> points;  ///< world coordinates (empty when `shared` is set)
  bool closed = false;            ///< the last point joins the first (default false)
  float widthPx = 1.0f;           ///< width in pixels (default 1)
  Color color{1.0f};              ///< default white
  bool dashed = false;            ///< kDashPx dashes, kDashGapPx gaps (default solid)
  Part part = Part::Other;        ///< default Other
  /// Points the line shows without owning them, in place of `points` (default null: its own):
  /// a ring of the viewer's preview in floats, held once by its pipeline
  /// (DrawOptions::shareDerived). Valid while that ring is; its owner changes it in place, and
  /// the list is built or patched after each change. ownArrays() makes a list self-contained.
  const std::vector<glm::vec2>* shared = nullptr;

  /// The points the line shows: its own, or the shared ones.
  const std::vector<glm::vec2>& pointList() const { return shared ? *shared : points; }

  /// Equal lines show the same points the same way, owned or shared.
  bool operator==(const Polyline& o) const {
    return pointList() == o.pointList() && closed == o.closed && widthPx == o.widthPx &&
           color == o.color && dashed == o.dashed && part == o.part;
  }
};

/// A screen-sized marker at a world point (vertices, problem points, handles).
struct Marker {
  /// Filled disc, ring (circle outline), filled square, or an x-shaped cross.
  enum class Shape { Disc, Ring, Square, Cross };
  glm::vec2 position{0.0f};   ///< world coordinates
  float sizePx = 6.0f;        ///< outer diameter (side, for a square) in pixels (default 6)
  Shape shape = Shape::Disc;  ///< default disc
  Color color{1.0f};          ///< default white
  Part part = Part::Other;    ///< default Other

  bool operator==(const Marker&) const = default;
};

/// One car body: a rectangle of `size` (length along the heading, width across) at `position`.
/// Drawn with a darker windscreen towards its front, and never smaller than a few pixels.
struct CarInstance {
  glm::vec2 position{0.0f};    ///< centre, world coordinates
  float headingRad = 0.0f;     ///< direction of the front, radians counter-clockwise from +x
  glm::vec2 size{1.0f, 0.5f};  ///< length, width in world units
  Color color{1.0f};           ///< body colour; its alpha fades the whole car
  bool offRoad = false;        ///< drawn with a warning outline (default false)
  Part part = Part::Other;     ///< default Other

  bool operator==(const CarInstance&) const = default;
};

/// Everything one frame draws, back to front: triangles, polylines, cars, markers.
struct DrawList {
  Color background{0.933f, 0.953f, 0.902f, 1.0f};  ///< default #eef3e6
  std::vector<TriangleBatch> triangles;
  std::vector<Polyline> polylines;
  std::vector<CarInstance> cars;
  std::vector<Marker> markers;

  std::size_t primitiveCount() const;  ///< total triangles, line points, cars and markers

  bool operator==(const DrawList&) const = default;
};

/// The world rectangle shown: centre and world units per pixel (the same on both axes). The
/// pixels are the viewport's logical ones (window coordinates; see Renderer's pixelScale).
struct Camera {
  glm::dvec2 centre{0.0, 0.0};  ///< world point at the viewport's centre
  double unitsPerPixel = 1.0;   ///< world units per pixel, > 0
  /// A camera showing `bounds` with a margin (a fraction of the viewport on each side) in a
  /// viewport of width x height pixels. Empty or non-finite bounds show the unit square
  /// [0, 1]^2; a single point is shown one unit wide.
  static Camera fit(const geometry::Bounds& bounds, int width, int height, double margin = 0.08);
  /// World point of a pixel (origin top-left, y down) in a viewport of width x height.
  glm::dvec2 toWorld(glm::dvec2 pixel, int width, int height) const;
  /// Pixel (origin top-left, y down) of a world point.
  glm::dvec2 toPixel(glm::dvec2 world, int width, int height) const;
};

/// What a picture of the scene should show: the road's bounds grown to hold the keyframes of
/// the first carsShown(scene) cars and half a car length round them. Empty for an empty scene.
geometry::Bounds sceneBounds(const scene::Scene& scene);

/// The derived data a draw list is built from (scene/derived.hpp).
using Derived = scene::Derived;

/// What to draw beyond the document itself.
struct DrawOptions {
  double time = 0.0;             ///< animation time, seconds
  bool showPreview = true;       ///< the smooth preview (default on)
  bool showTrajectories = true;  ///< each car's path (default on)
  bool showKeyframes = true;     ///< keyframes as paler copies of their car (default on)
  bool showVertices = true;      ///< control vertices as markers (default on; skipped above 20 000)
  /// The preview's lines show derived.floatPreview's rings themselves (Polyline::shared) and the
  /// fill indexes derived.triangulation's triangles themselves (TriangleBatch::shared), not
  /// copies (default off; the viewer: each held once). The list is then valid only while the
  /// derived data are, and must be built or patched after each change of them.
  bool shareDerived = false;
  int selectedCar = -1;            ///< highlighted car, -1 for none
  int selectedKeyframe = -1;       ///< highlighted keyframe of the selected car, -1 for none
  std::vector<bool> offRoad;       ///< per car, drawn with a warning outline (empty: none)
  bool showCurvatureComb = false;  ///< teeth along the preview, curvature times a scale
  /// The road checks (SPEC section 7) whose marks to draw: each ring's least radius of
  /// curvature (a cross) and the least clearance of the shown cars (a ring on the boundary
  /// point); null: none.
  const scene::CheckResult* checks = nullptr;
  /// Per shown car, its pose at `time` when the caller has it already (the viewer computes
  /// them for the off-road test); empty: buildDrawList evaluates the timelines.
  std::vector<anim::Pose> poses;
  /// The size of cars without their own (scene::defaultCarSize, O(road) to compute); unset:
  /// computed here.
  std::optional<glm::dvec2> defaultCarSize;
};

/// Builds the draw list of a scene: filled road (from derived.triangulation), control rings,
/// preview, problems (crossing edges in red, points ringed), trajectories, keyframes and the
/// first carsShown(scene) cars posed at options.time. Only those cars' trajectories and
/// keyframes are drawn; a car whose track cannot be driven shows its keyframes only. Every
/// primitive's `part` says which of these it is. Pure; never throws on any scene (except
/// std::bad_alloc).
DrawList buildDrawList(const scene::Scene& scene, const Derived& derived,
                       const DrawOptions& options = {});

/// Which part of the picture to build: everything, everything but the posed cars (it changes
/// only with the document and the options), or the posed cars alone (every frame).
enum class Layers { All, Scene, Cars };

/// The same into `out`, reusing its storage: a caller that keeps its lists between frames
/// allocates nothing at steady state. With Layers::Scene and Layers::Cars, drawing the scene
/// list and then the cars list shows what Layers::All shows, except that problem markers lie
/// under the posed cars.
void buildDrawList(const scene::Scene& scene, const Derived& derived, const DrawOptions& options,
                   DrawList& out, Layers layers = Layers::All);

/// Gives every line and triangle batch of `list` that shares its points or indices
/// (Polyline::shared, TriangleBatch::shared) a copy of its own: the list then outlives the
/// data it was built from.
void ownArrays(DrawList& list);

/// Points first..last (inclusive) of polyline `line` of a list: what a patch changed, so the
/// GL backend measures only their blocks again (DrawParts::changedLines).
struct LineChange {
  std::uint32_t line = 0;
  std::uint32_t first = 0, last = 0;
  /// Nonzero: points were inserted or erased from `first` on (every later point moved, `last`
  /// is the line's last point) and the line is now this long.
  std::uint32_t points = 0;
  bool operator==(const LineChange&) const = default;
};

/// What a patch changed of the road's fill (its TriangleBatch of Part::Road, the list's only
/// triangle batch): the vertices moved and the triangles whose indices were rewritten, so the
/// GL backend writes only those (DrawParts::changedFill). `named` false: not known.
struct FillChange {
  bool named = false;
  std::vector<std::uint32_t> vertices, triangles;
};

/// Brings `list`, a Layers::Scene list built with these options before vertex `index` of ring
/// `ring` moved, up to date for that move alone (the road still valid, its fill and preview
/// updated, nothing else changed): the fill's vertex and triangles, the control point and the
/// preview points near it, in place, with no O(n) pass but the fill's triangle copy. Returns
/// false, changing nothing, where that is not enough (vertex markers or the curvature comb
/// shown, problems, a ring or preview with non-finite points, shapes that do not match): the
/// caller then builds the list again. Afterwards the list equals what buildDrawList gives.
/// `changedTriangles`, when given, are the only triangles of derived.triangulation that differ
/// from those the list was built with (geometry::LiveRoad::changedTriangles): only they are
/// copied; null copies them all. `changedLines`, when given, receives the polylines' points
/// the patch rewrote, and `changedFill` the fill's (named when only the changed triangles were
/// copied and the list holds the one triangle batch); both are cleared first.
bool patchMovedVertex(const scene::Scene& scene, const Derived& derived, const DrawOptions& options,
                      int ring, int index, DrawList& list,
                      const std::vector<std::uint32_t>* changedTriangles = nullptr,
                      std::vector<LineChange>* changedLines = nullptr,
                      FillChange* changedFill = nullptr);

/// The same for vertex `index` of ring `ring` inserted (it is that vertex now) or deleted (it
/// was), the road still valid and its fill and preview updated incrementally, nothing else
/// changed but the corners renumbered with it: the vertex in or out of the fill's vertices and
/// the control line, its span's points in or out of the preview line, the fill's indices
/// copied again (every index after the vertex moved) and the preview's spans around it
/// rewritten. Declines (false, nothing changed) as patchMovedVertex does.
/// `changedLines`, when given, receives the control and preview lines' changes (cleared
/// first): from the first point that differs, with their new sizes (LineChange::points).
bool patchVertexPresence(const scene::Scene& scene, const Derived& derived,
                         const DrawOptions& options, int ring, int index, bool inserted,
                         DrawList& list, std::vector<LineChange>* changedLines = nullptr);

}  // namespace roadloop::render
