#include "roadloop/render/draw_list.hpp"

#include "roadloop/geometry/grow.hpp"
#include "roadloop/geometry/live.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>
#include <type_traits>

namespace roadloop::render {

namespace {

constexpr Color kSelection{0.05f, 0.05f, 0.05f, 1.0f};

constexpr std::size_t kMaxVertexMarkers = 20000;
constexpr float kKeyframeAlpha = 0.35f;
constexpr float kTrajectoryAlpha = 0.45f;

glm::vec2 toFloat(glm::dvec2 p) {
  return {static_cast<float>(p.x), static_cast<float>(p.y)};
}
glm::vec2 toFloat(glm::vec2 p) {
  return p;
}

bool finite(glm::dvec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}
bool finite(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// Calls f with the preview `derived` holds: in floats when it has one (the viewer's,
/// LiveOptions::previewInFloat; the points the list draws, as toFloat rounds the doubles),
/// else in doubles (possibly no rings).
template <class F>
decltype(auto) withPreview(const Derived& derived, F&& f) {
  return derived.floatPreview.rings.empty() ? f(derived.preview) : f(derived.floatPreview);
}

Color withAlpha(Color c, float alpha) {
  return {c.r, c.g, c.b, c.a * alpha};
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Radians of an unwrapped heading in degrees, reduced first so large turns keep float precision.
float headingRadians(double degrees) {
  return static_cast<float>(std::remainder(degrees, 360.0) * (std::numbers::pi / 180.0));
}

Color carColor(const scene::Car& car, std::size_t index) {
  const Color fallback = paletteColor(index);
  return car.color ? parseColor(*car.color, fallback) : fallback;
}

template <class Points>
void ringPolyline(const Points& ring, float widthPx, Color color, bool dashed, Part part,
                  Polyline& line) {
  line.points.clear();
  geometry::reserveWithRoom(line.points, ring.size());
  for (const auto& p : ring)
    if (finite(p)) line.points.push_back(toFloat(p));
  line.closed = true;
  line.widthPx = widthPx;
  line.color = color;
  line.dashed = dashed;
  line.part = part;
}

/// The number of the fill's vertices: its own, or (LiveOptions::fillVertices off) the road's,
/// which its triangles then index ring by ring.
std::size_t fillVertexCount(const geometry::Triangulation& tri, const geometry::Road& road) {
  return tri.vertices.empty() ? road.vertexCount() : tri.vertices.size();
}

/// The fill's indices: the triangles whose corners are all vertices (none left out from
/// LiveRoad or triangulate(); a defensive skip). With `share`, when none is left out, the
/// triangles themselves (TriangleBatch::shared), the batch's own storage let go.
void fillIndices(const geometry::Triangulation& tri, std::size_t vertexCount, TriangleBatch& fill,
                 bool share) {
  if (share && !tri.triangles.empty()) {
    std::uint32_t largest = 0;
    for (const auto& t : tri.triangles) largest = std::max({largest, t[0], t[1], t[2]});
    if (largest < vertexCount) {
      std::vector<std::uint32_t>().swap(fill.indices);
      fill.shared = &tri.triangles;
      return;
    }
  }
  fill.shared = nullptr;
  geometry::reserveWithRoom(fill.indices, 3 * tri.triangles.size());
  // Copied whole with the largest index found on the way (a loop the compiler vectorises),
  // and again leaving out the triangles with an index out of range when there are any.
  fill.indices.resize(3 * tri.triangles.size());
  std::uint32_t* out = fill.indices.data();
  std::uint32_t largest = 0;
  for (const auto& t : tri.triangles) {
    for (std::size_t c = 0; c < 3; ++c) {
      out[c] = t[c];
      largest = std::max(largest, t[c]);
    }
    out += 3;
  }
  if (tri.triangles.empty() || largest < vertexCount) return;
  fill.indices.clear();
  for (const auto& t : tri.triangles) {
    if (t[0] >= vertexCount || t[1] >= vertexCount || t[2] >= vertexCount) continue;
    fill.indices.insert(fill.indices.end(), t.begin(), t.end());
  }
}

/// Writes primitives into a DrawList whose vectors are reused: elements beyond those written
/// are dropped at the end, the rest keep their storage (no allocation per frame).
class Writer {
 public:
  explicit Writer(DrawList& out) : out_(out) {
    out_.cars.clear();
    out_.markers.clear();
  }
  ~Writer() {
    out_.triangles.resize(batches_);
    out_.polylines.resize(lines_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  TriangleBatch& batch() {
    if (batches_ == out_.triangles.size()) out_.triangles.emplace_back();
    TriangleBatch& b = out_.triangles[batches_++];
    b.vertices.clear();
    b.indices.clear();
    b.shared = nullptr;
    b.part = Part::Other;
    return b;
  }
  /// A polyline reset to the defaults, its points' storage kept.
  Polyline& line() {
    if (lines_ == out_.polylines.size()) out_.polylines.emplace_back();
    Polyline& l = out_.polylines[lines_++];
    l.points.clear();
    l.shared = nullptr;
    l.closed = false;
    l.widthPx = 1.0f;
    l.color = Color{1.0f};
    l.dashed = false;
    l.part = Part::Other;
    return l;
  }
  DrawList& list() { return out_; }

 private:
  DrawList& out_;
  std::size_t batches_ = 0, lines_ = 0;
};

void addProblem(const geometry::Road& road, const geometry::Problem& p, Writer& w) {
  DrawList& list = w.list();
  using geometry::ProblemKind;
  const auto ringAt = [&](int r) -> const geometry::Ring* {
    if (r < 0 || static_cast<std::size_t>(r) >= road.rings.size()) return nullptr;
    return &road.rings[static_cast<std::size_t>(r)];
  };
  const bool edgesNamed = p.kind == ProblemKind::SelfIntersection ||
                          p.kind == ProblemKind::HoleCrossesLoop ||
                          p.kind == ProblemKind::HolesIntersect;
  if (edgesNamed && !p.rings.empty()) {
    for (std::size_t k = 0; k < 2 && k < p.indices.size(); ++k) {
      const geometry::Ring* ring = ringAt(p.rings.size() >= 2 ? p.rings[k] : p.rings[0]);
      const int i = p.indices[k];
      if (!ring || ring->size() < 2 || i < 0 || static_cast<std::size_t>(i) >= ring->size())
        continue;
      const glm::dvec2 a = (*ring)[static_cast<std::size_t>(i)];
      const glm::dvec2 b = (*ring)[(static_cast<std::size_t>(i) + 1) % ring->size()];
      if (!finite(a) || !finite(b)) continue;
      Polyline& edge = w.line();
      edge.points.push_back(toFloat(a));
      edge.points.push_back(toFloat(b));
      edge.widthPx = 4.0f;
      edge.color = kProblemColor;
      edge.part = Part::Problem;
    }
  }
  if (p.kind == ProblemKind::HoleOutside && !p.rings.empty())
    if (const geometry::Ring* ring = ringAt(p.rings[0]))
      ringPolyline(*ring, 3.0f, kProblemColor, false, Part::Problem, w.line());
  if (p.kind != ProblemKind::NonFinite && finite(p.point)) {
    Marker m;
    m.position = toFloat(p.point);
    m.sizePx = 18.0f;
    m.shape = Marker::Shape::Ring;
    m.color = kProblemColor;
    m.part = Part::Problem;
    list.markers.push_back(m);
    // A dot on the point itself, over any vertex marker there.
    list.markers.push_back({m.position, 5.0f, Marker::Shape::Disc, kProblemColor, Part::Problem});
  }
}

// Signed curvature of the circle through a, b, c (positive turning left); 0 when degenerate.
double curvatureThrough(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const glm::dvec2 u = b - a, v = c - b, w = c - a;
  const double denominator = glm::length(u) * glm::length(v) * glm::length(w);
  if (!(denominator > 0.0) || !std::isfinite(denominator)) return 0.0;
  return 2.0 * (u.x * v.y - u.y * v.x) / denominator;
}

// The curvature comb: at every preview point (at most kMaxCombTeeth of them per ring, evenly
// picked) a tooth pointing away from the centre of curvature, its length the curvature times
// one scale for the whole road (the 95th percentile of |curvature| reaches 6 % of the road's
// diagonal), and the line through the teeth's tips.
template <class Point>
void addCurvatureComb(const geometry::BasicPreview<Point>& preview, const geometry::Bounds& bounds,
                      Writer& w) {
  constexpr std::size_t kMaxCombTeeth = 4000;
  const double diagonal = bounds.empty() ? 0.0 : glm::length(bounds.max - bounds.min);
  if (!(diagonal > 0.0) || !std::isfinite(diagonal)) return;
  // Each tooth's curvature, computed once: for the percentile, then for the teeth, which
  // walk the rings in the same order.
  std::vector<double> curvatures;
  for (const auto& ring : preview.rings) {
    const std::size_t n = ring.size();
    if (n < 3) continue;
    const std::size_t step = (n + kMaxCombTeeth - 1) / kMaxCombTeeth;
    for (std::size_t i = 0; i < n; i += step)
      curvatures.push_back(curvatureThrough(glm::dvec2(ring[(i + n - 1) % n]), glm::dvec2(ring[i]),
                                            glm::dvec2(ring[(i + 1) % n])));
  }
  if (curvatures.empty()) return;
  std::vector<double> magnitudes(curvatures.size());
  std::transform(curvatures.begin(), curvatures.end(), magnitudes.begin(),
                 [](double k) { return std::abs(k); });
  const auto p95 = magnitudes.begin() + static_cast<std::ptrdiff_t>(magnitudes.size() * 95 / 100);
  std::nth_element(magnitudes.begin(), p95, magnitudes.end());
  if (!(*p95 > 0.0)) return;
  const double scale = 0.06 * diagonal / *p95;
  auto curvature = curvatures.begin();
  for (const auto& ring : preview.rings) {
    const std::size_t n = ring.size();
    if (n < 3) continue;
    const std::size_t step = (n + kMaxCombTeeth - 1) / kMaxCombTeeth;
    // The tips' line is written after the teeth: line() may move the polylines it handed out.
    std::vector<glm::vec2> tips;
    tips.reserve(n / step + 1);
    for (std::size_t i = 0; i < n; i += step) {
      const double through = *curvature++;
      const glm::dvec2 a(ring[(i + n - 1) % n]), b(ring[i]), c(ring[(i + 1) % n]);
      const glm::dvec2 chord = c - a;
      const double length = glm::length(chord);
      if (!(length > 0.0) || !finite(b)) continue;
      const glm::dvec2 left{-chord.y / length, chord.x / length};
      // Clamp: a corner's tooth would otherwise run off the picture.
      const double k = std::clamp(through * scale, -0.25 * diagonal, 0.25 * diagonal);
      const glm::dvec2 tip = b - k * left;
      if (!finite(tip)) continue;
      Polyline& tooth = w.line();
      tooth.points = {toFloat(b), toFloat(tip)};
      tooth.widthPx = 1.0f;
      tooth.color = kCombColor;
      tooth.part = Part::Comb;
      tips.push_back(toFloat(tip));
    }
    Polyline& line = w.line();
    line.points.assign(tips.begin(), tips.end());
    line.closed = true;
    line.widthPx = 1.0f;
    line.color = kCombColor;
    line.part = Part::Comb;
  }
}

}  // namespace

Color parseColor(const std::string& text, Color fallback) {
  if ((text.size() != 7 && text.size() != 4) || text[0] != '#') return fallback;
  std::array<int, 6> d{};
  const std::size_t n = text.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = hexDigit(text[i + 1]);
    if (d[i] < 0) return fallback;
  }
  const auto channel = [&](std::size_t c) {
    const int v = n == 6 ? d[2 * c] * 16 + d[2 * c + 1] : d[c] * 17;
    return static_cast<float>(v) / 255.0f;
  };
  return {channel(0), channel(1), channel(2), 1.0f};
}

Color paletteColor(std::size_t i) {
  static constexpr std::array<Color, 6> kPalette{{
      {0.816f, 0.188f, 0.188f, 1.0f},  // #d03030, the SVG export's default
      {0.184f, 0.435f, 0.847f, 1.0f},  // #2f6fd8
      {0.184f, 0.659f, 0.310f, 1.0f},  // #2fa84f
      {0.878f, 0.482f, 0.102f, 1.0f},  // #e07b1a
      {0.541f, 0.247f, 0.816f, 1.0f},  // #8a3fd0
      {0.102f, 0.639f, 0.639f, 1.0f},  // #1aa3a3
  }};
  return kPalette[i % kPalette.size()];
}

std::array<std::uint8_t, 4> toRgba8(const Color& color) {
  std::array<std::uint8_t, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const float v = std::isfinite(color[i]) ? std::clamp(color[i], 0.0f, 1.0f) : 0.0f;
    out[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

std::optional<std::array<glm::vec2, 3>> TriangleBatch::triangle(std::size_t t) const {
  std::array<glm::vec2, 3> corners;
  const std::span<const std::uint32_t> listed = indexList();
  const bool indexed = shared || !indices.empty();
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t i = indexed ? listed[3 * t + k] : 3 * t + k;
    if (i >= vertices.size()) return std::nullopt;
    corners[k] = vertices[i];
  }
  return corners;
}

std::size_t DrawList::primitiveCount() const {
  std::size_t n = cars.size() + markers.size();
  for (const TriangleBatch& b : triangles) n += b.triangleCount();
  for (const Polyline& l : polylines) n += l.pointList().size();
  return n;
}

void ownArrays(DrawList& list) {
  for (Polyline& l : list.polylines) {
    if (!l.shared) continue;
    l.points = *l.shared;
    l.shared = nullptr;
  }
  for (TriangleBatch& b : list.triangles) {
    if (!b.shared) continue;
    const std::span<const std::uint32_t> listed = b.indexList();
    b.indices.assign(listed.begin(), listed.end());
    b.shared = nullptr;
  }
}

Camera Camera::fit(const geometry::Bounds& bounds, int width, int height, double margin) {
  const double w = std::max(width, 1), h = std::max(height, 1);
  const double m = std::isfinite(margin) ? std::clamp(margin, 0.0, 0.45) : 0.0;
  Camera camera;
  if (bounds.empty() || !finite(bounds.min) || !finite(bounds.max)) {
    camera.unitsPerPixel = 1.0 / (std::min(w, h) * (1.0 - 2.0 * m));
    camera.centre = {0.5, 0.5};
    return camera;
  }
  const glm::dvec2 size = bounds.max - bounds.min;
  camera.centre = bounds.min + 0.5 * size;
  double upp = std::max(size.x / (w * (1.0 - 2.0 * m)), size.y / (h * (1.0 - 2.0 * m)));
  if (!(upp > 0.0) || !std::isfinite(upp)) upp = 1.0 / (std::min(w, h) * (1.0 - 2.0 * m));
  camera.unitsPerPixel = upp;
  return camera;
}

glm::dvec2 Camera::toWorld(glm::dvec2 pixel, int width, int height) const {
  return {centre.x + (pixel.x - 0.5 * width) * unitsPerPixel,
          centre.y - (pixel.y - 0.5 * height) * unitsPerPixel};
}

glm::dvec2 Camera::toPixel(glm::dvec2 world, int width, int height) const {
  return {0.5 * width + (world.x - centre.x) / unitsPerPixel,
          0.5 * height - (world.y - centre.y) / unitsPerPixel};
}

geometry::Bounds sceneBounds(const scene::Scene& scene) {
  geometry::Bounds b;
  const auto add = [&b](glm::dvec2 p) {
    if (!finite(p)) return;
    if (b.empty()) {
      b.min = b.max = p;
    } else {
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
    }
  };
  for (const geometry::Ring& ring : scene.road.rings)
    for (const glm::dvec2& p : ring) add(p);
  const std::size_t shown = scene::carsShown(scene);
  const glm::dvec2 defaultSize = scene::defaultCarSize(scene);
  double reach = 0.0;
  for (std::size_t i = 0; i < shown; ++i) {
    const scene::Car& car = scene.cars[i];
    if (car.track.keyframes.empty()) continue;
    const glm::dvec2 size = scene::carSize(car, defaultSize);
    if (finite(size)) reach = std::max(reach, 0.5 * std::max(size.x, size.y));
    for (const anim::Keyframe& k : car.track.keyframes) add(k.position);
  }
  if (!b.empty() && std::isfinite(reach) && reach > 0.0) {
    b.min -= glm::dvec2(reach);
    b.max += glm::dvec2(reach);
  }
  return b;
}

DrawList buildDrawList(const scene::Scene& scene, const Derived& derived,
                       const DrawOptions& options) {
  DrawList list;
  buildDrawList(scene, derived, options, list);
  return list;
}

void buildDrawList(const scene::Scene& scene, const Derived& derived, const DrawOptions& options,
                   DrawList& out, Layers layers) {
  Writer w(out);
  DrawList& list = out;
  const geometry::Road& road = scene.road;
  const std::size_t shown = scene::carsShown(scene);
  const glm::dvec2 defaultSize =
      options.defaultCarSize ? *options.defaultCarSize : scene::defaultCarSize(scene);
  if (layers != Layers::Cars) {
    // The filled road.
    const geometry::Triangulation& tri = derived.triangulation;
    if (!tri.triangles.empty()) {
      TriangleBatch& fill = w.batch();
      fill.color = kRoadColor;
      fill.part = Part::Road;
      // Indexed: each vertex once, shared by its triangles (about 20 bytes a road vertex, not
      // 24), and the GL backend uploads these arrays as they are, with no 32-byte vertex per
      // corner of its own.
      const std::size_t count = fillVertexCount(tri, road);
      geometry::reserveWithRoom(fill.vertices, count);
      fill.vertices.resize(count);
      const auto toFloats = [&](const std::vector<glm::dvec2>& from, glm::vec2* to) {
        std::transform(from.begin(), from.end(), to, [](glm::dvec2 p) { return toFloat(p); });
      };
      if (!tri.vertices.empty()) {
        toFloats(tri.vertices, fill.vertices.data());
      } else {
        glm::vec2* to = fill.vertices.data();
        for (const geometry::Ring& ring : road.rings) {
          toFloats(ring, to);
          to += ring.size();
        }
      }
      fillIndices(tri, count, fill, options.shareDerived);
    }

    // Trajectories under the road's lines: thin, in the car's colour.
    if (options.showTrajectories) {
      for (std::size_t i = 0; i < shown && i < derived.trajectories.size(); ++i) {
        const auto& path = derived.trajectories[i];
        if (path.size() < 2) continue;
        Polyline& line = w.line();
        line.widthPx = 1.5f;
        line.color = withAlpha(carColor(scene.cars[i], i), kTrajectoryAlpha);
        line.part = Part::Trajectory;
        line.points.reserve(path.size());
        for (const glm::dvec2& p : path)
          if (finite(p)) line.points.push_back(toFloat(p));
      }
    }

    // Control rings, then the smooth preview over them.
    for (const geometry::Ring& ring : road.rings)
      ringPolyline(ring, 1.5f, kControlColor, false, Part::Control, w.line());
    if (options.showPreview)
      withPreview(derived, [&](const auto& smooth) {
        for (const auto& ring : smooth.rings) {
          if (ring.size() < 2) continue;
          Polyline& line = w.line();
          // Shown from the ring itself where the line would be a copy of it (all finite), its
          // own storage let go.
          if constexpr (std::is_same_v<std::decay_t<decltype(ring)>, std::vector<glm::vec2>>) {
            if (options.shareDerived &&
                std::all_of(ring.begin(), ring.end(), [](glm::vec2 p) { return finite(p); })) {
              ringPolyline(std::vector<glm::vec2>{}, 2.0f, kPreviewColor, true, Part::Preview,
                           line);
              std::vector<glm::vec2>().swap(line.points);
              line.shared = &ring;
              continue;
            }
          }
          ringPolyline(ring, 2.0f, kPreviewColor, true, Part::Preview, line);
        }
        if (options.showCurvatureComb) addCurvatureComb(smooth, geometry::bounds(road), w);
      });

    if (options.showVertices && road.vertexCount() <= kMaxVertexMarkers) {
      list.markers.reserve(road.vertexCount());
      // A corner (sharpness > 0) is a square, larger as it gets sharper; road.corners is
      // sorted by ring and vertex, so one pass walks it beside the rings.
      auto corner = road.corners.begin();
      for (std::size_t r = 0; r < road.rings.size(); ++r) {
        const geometry::Ring& ring = road.rings[r];
        for (std::size_t i = 0; i < ring.size(); ++i) {
          while (corner != road.corners.end() &&
                 (corner->ring < r || (corner->ring == r && corner->vertex < i)))
            ++corner;
          if (!finite(ring[i])) continue;
          const bool sharp = corner != road.corners.end() && corner->ring == r &&
                             corner->vertex == i && corner->sharpness > 0.0;
          if (sharp) {
            const float size = 6.0f + 0.4f * static_cast<float>(std::min(corner->sharpness, 10.0));
            list.markers.push_back(
                {toFloat(ring[i]), size, Marker::Shape::Square, kControlColor, Part::Vertex});
          } else {
            list.markers.push_back(
                {toFloat(ring[i]), 5.0f, Marker::Shape::Disc, kControlColor, Part::Vertex});
          }
        }
      }
    }

    // Keyframes as pale copies of their car; the selected car's keyframes marked.
    for (std::size_t i = 0; i < shown; ++i) {
      const scene::Car& car = scene.cars[i];
      const Color color = carColor(car, i);
      const glm::dvec2 size = scene::carSize(car, defaultSize);
      const bool selected =
          options.selectedCar >= 0 && static_cast<std::size_t>(options.selectedCar) == i;
      for (std::size_t k = 0; k < car.track.keyframes.size(); ++k) {
        const anim::Keyframe& kf = car.track.keyframes[k];
        if (!finite(kf.position) || !std::isfinite(kf.headingDeg)) continue;
        if (options.showKeyframes || selected) {
          list.cars.push_back({toFloat(kf.position), headingRadians(kf.headingDeg), toFloat(size),
                               withAlpha(color, kKeyframeAlpha), false, Part::Keyframe});
        }
        if (!selected) continue;
        // Keyframe 0 is a square, the others rings: with the trajectory this reads as an order.
        list.markers.push_back({toFloat(kf.position), 12.0f,
                                k == 0 ? Marker::Shape::Square : Marker::Shape::Ring, color,
                                Part::Selection});
        if (options.selectedKeyframe >= 0 &&
            static_cast<std::size_t>(options.selectedKeyframe) == k) {
          list.markers.push_back(
              {toFloat(kf.position), 22.0f, Marker::Shape::Ring, kSelection, Part::Selection});
          const double a = kf.headingDeg * std::numbers::pi / 180.0;
          const glm::dvec2 tip = kf.position + 1.2 * size.x * glm::dvec2(std::cos(a), std::sin(a));
          if (finite(tip)) {
            Polyline& handle = w.line();
            handle.points.push_back(toFloat(kf.position));
            handle.points.push_back(toFloat(tip));
            handle.widthPx = 2.0f;
            handle.color = kSelection;
            handle.part = Part::Selection;
            list.markers.push_back(
                {toFloat(tip), 8.0f, Marker::Shape::Disc, kSelection, Part::Selection});
          }
        }
      }
    }

    // The road checks' marks: each ring's least radius of curvature, the shown cars' least
    // clearance (its boundary point).
    if (options.checks) {
      for (const scene::RingRadius& r : options.checks->rings)
        if (finite(r.point))
          list.markers.push_back(
              {toFloat(r.point), 14.0f, Marker::Shape::Cross, kCheckColor, Part::Check});
      const scene::Clearance* least = nullptr;
      for (const scene::Clearance& c : options.checks->cars)
        if (c.car < shown && c.distance && (!least || *c.distance < *least->distance)) least = &c;
      if (least && finite(least->point))
        list.markers.push_back(
            {toFloat(least->point), 14.0f, Marker::Shape::Ring, kCheckColor, Part::Check});
    }

    // Problems last among lines and markers, so nothing hides them.
    for (const geometry::Problem& p : derived.validation.problems) addProblem(road, p, w);
  }
  if (layers == Layers::Scene) return;

  // The cars themselves, posed at options.time.
  const bool precomputed = derived.timelines.size() == scene.cars.size();
  list.cars.reserve(list.cars.size() + shown);
  for (std::size_t i = 0; i < shown; ++i) {
    const scene::Car& car = scene.cars[i];
    std::optional<anim::Timeline> local;
    if (!precomputed) local = scene::timelineOf(car);
    const std::optional<anim::Timeline>& timeline = precomputed ? derived.timelines[i] : local;
    if (!timeline) continue;
    const anim::Pose pose =
        options.poses.size() == shown ? options.poses[i] : timeline->at(options.time).pose;
    if (!finite(pose.position) || !std::isfinite(pose.headingDeg)) continue;
    const bool offRoad = i < options.offRoad.size() && options.offRoad[i];
    list.cars.push_back({toFloat(pose.position), headingRadians(pose.headingDeg),
                         toFloat(scene::carSize(car, defaultSize)), carColor(car, i), offRoad,
                         Part::Car});
  }
}

namespace {

/// The pieces of a Layers::Scene list that a one-vertex change rewrites: found and checked
/// against the new road and derived data before anything is written. The list was built for
/// the road before the change, whose ring `r` had `delta` fewer vertices (1: one was
/// inserted; -1: deleted; 0: moved).
struct PatchTargets {
  TriangleBatch* fill = nullptr;
  Polyline* control = nullptr;
  Polyline* preview = nullptr;
  bool withPreview = false;
  std::size_t flat = 0;        // the vertex's index in the fill's vertices
  std::size_t perSpan = 0;     // preview points per span (0: no preview)
  std::size_t spanVertex = 0;  // the vertex whose four spans of the preview changed
};

/// Calls f(j) for the preview points of the spans vertex v of an n-vertex ring weighs on:
/// v - 2 .. v + 1 (all of a ring of fewer than 4 vertices), as PreviewEvaluator::updateVertex
/// re-evaluates them.
template <class F>
void forEachSpanPoint(std::size_t v, std::size_t n, std::size_t perSpan, F&& f) {
  const std::size_t spans = std::min<std::size_t>(4, n);
  for (std::size_t c = 0, span = (v + n - 2) % n; c < spans;
       ++c, span = span + 1 == n ? 0 : span + 1)
    for (std::size_t j = span * perSpan; j < (span + 1) * perSpan; ++j) f(j);
}

std::optional<PatchTargets> patchTargets(const scene::Scene& scene, const Derived& derived,
                                         const DrawOptions& options, std::size_t r, std::size_t i,
                                         std::ptrdiff_t delta, DrawList& list) {
  const geometry::Road& road = scene.road;
  if (r >= road.rings.size()) return std::nullopt;
  const geometry::Ring& ring = road.rings[r];
  const std::size_t n = ring.size();
  // A moved or inserted vertex is vertex i now; a deleted one was vertex i (0..n).
  if (delta >= 0 ? i >= n || !finite(ring[i]) : i > n || n < 3) return std::nullopt;
  // What buildDrawList would draw differently beyond the fill, the ring and its preview (the
  // vertex markers are of small roads, whose layer is built again in no time).
  if (options.showVertices && road.vertexCount() <= kMaxVertexMarkers) return std::nullopt;
  if (options.showPreview && options.showCurvatureComb) return std::nullopt;
  if (!derived.validation.problems.empty()) return std::nullopt;
  const auto before = [delta](std::size_t size) {
    return static_cast<std::size_t>(static_cast<std::ptrdiff_t>(size) - delta);
  };

  PatchTargets t;
  for (TriangleBatch& b : list.triangles)
    if (b.part == Part::Road) {
      if (t.fill) return std::nullopt;
      t.fill = &b;
    }
  const geometry::Triangulation& tri = derived.triangulation;
  if ((t.fill != nullptr) != !tri.triangles.empty()) return std::nullopt;
  // A fill sharing its triangles (DrawOptions::shareDerived) shows them as they are now.
  if (t.fill && t.fill->shared && t.fill->shared != &tri.triangles) return std::nullopt;
  t.flat = i;
  for (std::size_t k = 0; k < r; ++k) t.flat += road.rings[k].size();
  if (t.fill && (t.fill->vertices.size() != before(fillVertexCount(tri, road)) ||
                 fillVertexCount(tri, road) != road.vertexCount() ||
                 (delta >= 0 && !tri.vertices.empty() && tri.vertices[t.flat] != ring[i])))
    return std::nullopt;
  std::size_t controls = 0, previews = 0;
  for (Polyline& line : list.polylines) {
    if (line.part == Part::Problem) return std::nullopt;
    if (line.part == Part::Control && controls++ == r) t.control = &line;
    if (line.part == Part::Preview && previews++ == r) t.preview = &line;
  }
  if (controls != road.rings.size() || !t.control || t.control->points.size() != before(n))
    return std::nullopt;
  // A moved or inserted vertex's spans, or those of the vertex after a deleted one: finite.
  t.spanVertex = delta >= 0 ? i : i % n;
  const bool previewFits = withPreview(derived, [&](const auto& smooth) {
    t.withPreview = options.showPreview && !smooth.rings.empty();
    if (!t.withPreview) return previews == 0;
    // One preview line per ring (rings of fewer than 2 points have none, shifting the rest).
    if (smooth.rings.size() != road.rings.size() || previews != smooth.rings.size() || !t.preview)
      return false;
    for (const auto& p : smooth.rings)
      if (p.size() < 2) return false;
    if (smooth.rings[r].size() % n != 0) return false;
    t.perSpan = smooth.rings[r].size() / n;
    // A line sharing its ring (DrawOptions::shareDerived) shows it as it is now, changed in
    // place; a line of its own holds the ring as it was.
    if (t.preview->shared) {
      if constexpr (std::is_same_v<std::decay_t<decltype(smooth)>, geometry::FloatPreview>) {
        if (t.preview->shared != &smooth.rings[r]) return false;
      } else {
        return false;
      }
    } else if (t.preview->points.size() != before(n) * t.perSpan) {
      return false;
    }
    bool finitePreview = true;
    forEachSpanPoint(t.spanVertex, n, t.perSpan,
                     [&](std::size_t j) { finitePreview &= finite(smooth.rings[r][j]); });
    return finitePreview;
  });
  if (!previewFits) return std::nullopt;
  return t;
}

}  // namespace

bool patchMovedVertex(const scene::Scene& scene, const Derived& derived, const DrawOptions& options,
                      int ring, int index, DrawList& list,
                      const std::vector<std::uint32_t>* changedTriangles,
                      std::vector<LineChange>* changedLines, FillChange* changedFill) {
  if (changedLines) changedLines->clear();
  if (changedFill) {
    changedFill->named = false;
    changedFill->vertices.clear();
    changedFill->triangles.clear();
  }
  if (ring < 0 || index < 0) return false;
  const auto r = static_cast<std::size_t>(ring), i = static_cast<std::size_t>(index);
  const std::optional<PatchTargets> t = patchTargets(scene, derived, options, r, i, 0, list);
  if (!t) return false;
  const geometry::Ring& moved = scene.road.rings[r];
  const std::size_t n = moved.size();

  // The patch.
  // Only the changed triangles, where the list holds every triangle at its place (none of
  // them left out) and the changed ones have their corners in range.
  const geometry::Triangulation& tri = derived.triangulation;
  const std::size_t vertexCount = fillVertexCount(tri, scene.road);
  TriangleBatch* fill = t->fill;
  bool onlyChanged =
      fill && changedTriangles && fill->indexList().size() == 3 * tri.triangles.size();
  if (onlyChanged)
    for (const std::uint32_t c : *changedTriangles)
      onlyChanged &= c < tri.triangles.size() && tri.triangles[c][0] < vertexCount &&
                     tri.triangles[c][1] < vertexCount && tri.triangles[c][2] < vertexCount;
  if (fill) fill->vertices[t->flat] = toFloat(moved[i]);  // the fill's vertex (patchTargets)
  if (onlyChanged) {
    if (!fill->shared)  // shared ones are changed already
      for (const std::uint32_t c : *changedTriangles)
        std::copy(tri.triangles[c].begin(), tri.triangles[c].end(),
                  fill->indices.begin() + 3 * static_cast<std::ptrdiff_t>(c));
    if (changedFill && list.triangles.size() == 1) {
      changedFill->named = true;
      changedFill->vertices.push_back(static_cast<std::uint32_t>(t->flat));
      changedFill->triangles = *changedTriangles;
    }
  } else if (fill) {
    fillIndices(tri, vertexCount, *fill, options.shareDerived);
  }
  t->control->points[i] = toFloat(moved[i]);
  if (t->withPreview && !t->preview->shared)
    withPreview(derived, [&](const auto& smooth) {
      forEachSpanPoint(t->spanVertex, n, t->perSpan,
                       [&](std::size_t j) { t->preview->points[j] = toFloat(smooth.rings[r][j]); });
    });
  if (changedLines) {
    const auto lineOf = [&](const Polyline* line) {
      return static_cast<std::uint32_t>(line - list.polylines.data());
    };
    const auto i32 = static_cast<std::uint32_t>(i);
    changedLines->push_back({lineOf(t->control), i32, i32});
    // The spans' points, in runs of consecutive ones (they wrap round the ring's end).
    if (t->withPreview)
      forEachSpanPoint(t->spanVertex, n, t->perSpan, [&](std::size_t j) {
        const auto j32 = static_cast<std::uint32_t>(j);
        LineChange* back = changedLines->size() > 1 ? &changedLines->back() : nullptr;
        if (back && back->last + 1 == j32) {
          back->last = j32;
        } else {
          changedLines->push_back({lineOf(t->preview), j32, j32});
        }
      });
  }
  return true;
}

bool patchVertexPresence(const scene::Scene& scene, const Derived& derived,
                         const DrawOptions& options, int ring, int index, bool inserted,
                         DrawList& list, std::vector<LineChange>* changedLines) {
  if (changedLines) changedLines->clear();
  if (ring < 0 || index < 0) return false;
  const auto r = static_cast<std::size_t>(ring), i = static_cast<std::size_t>(index);
  const std::optional<PatchTargets> t =
      patchTargets(scene, derived, options, r, i, inserted ? 1 : -1, list);
  if (!t) return false;
  const geometry::Ring& now = scene.road.rings[r];
  const std::size_t n = now.size();

  // The patch: the vertex in or out of the fill, the control line and the preview (its span's
  // points), then the fill's indices (every one after the vertex moved) and the preview's
  // spans around the vertex.
  const auto at = [](auto& vec, std::size_t k) {
    return vec.begin() + static_cast<std::ptrdiff_t>(k);
  };
  if (TriangleBatch* fill = t->fill) {
    if (inserted) {
      geometry::roomFor(fill->vertices, 1);
      fill->vertices.insert(at(fill->vertices, t->flat),
                            toFloat(now[i]));  // the fill's vertex (patchTargets)
    } else {
      fill->vertices.erase(at(fill->vertices, t->flat));
    }
    fillIndices(derived.triangulation, fillVertexCount(derived.triangulation, scene.road), *fill,
                options.shareDerived);
  }
  std::vector<glm::vec2>& control = t->control->points;
  if (inserted) {
    geometry::roomFor(control, 1);
    control.insert(at(control, i), toFloat(now[i]));
  } else {
    control.erase(at(control, i));
  }
  if (t->withPreview && !t->preview->shared) {  // a shared ring is changed already
    std::vector<glm::vec2>& points = t->preview->points;
    const std::size_t span = t->perSpan;
    if (inserted) {
      geometry::roomFor(points, span);
      points.insert(at(points, i * span), span, glm::vec2{0.0f});
    } else {
      points.erase(at(points, i * span), at(points, (i + 1) * span));
    }
    withPreview(derived, [&](const auto& smooth) {
      forEachSpanPoint(t->spanVertex, n, span,
                       [&](std::size_t j) { points[j] = toFloat(smooth.rings[r][j]); });
    });
  }
  if (changedLines) {
    // Each line from its first point that differs to its end (every later point moved).
    const auto resized = [&](const Polyline& line, std::size_t first) {
      const auto size = static_cast<std::uint32_t>(line.pointList().size());
      changedLines->push_back({static_cast<std::uint32_t>(&line - list.polylines.data()),
                               static_cast<std::uint32_t>(first), size - 1, size});
    };
    resized(*t->control, i);
    if (t->withPreview) {
      std::size_t first = i * t->perSpan;  // the span's points in or out
      forEachSpanPoint(t->spanVertex, n, t->perSpan,
                       [&](std::size_t j) { first = std::min(first, j); });
      resized(*t->preview, first);
    }
  }
  return true;
}

}  // namespace roadloop::render
