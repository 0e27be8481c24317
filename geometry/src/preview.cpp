#include "roadloop/geometry/preview.hpp"

#include "limit_spans.hpp"

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefiner.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace roadloop::geometry {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// Why a ribbon and why one span: a lone n-gon face stops at 65 535 vertices, so each ring becomes
// the outer boundary of a closed strip of quads, three rows of n vertices (row 0 = the ring,
// row 1 = interior, row 2 = the far boundary). Every vertex is regular (interior valence 4,
// boundary valence 3), so every face is a regular bicubic B-spline patch, and on a boundary edge
// Catmull-Clark with EDGE_ONLY uses the cubic B-spline curve rules: the limit of row 0 is exactly
// the closed uniform cubic B-spline of the ring's vertices, with zero weight on rows 1 and 2.
// That limit is shift-invariant: the point at parameter i + j / 2^level is the same four weights
// applied to vertices i-1..i+2 for every i and every ring size. So OpenSubdiv builds the limit
// stencils of a small reference ribbon once per level, we check that they have exactly that
// structure, and apply them cyclically; the tests compare against OpenSubdiv's stencils on the
// full ribbon of the real ring (detail::previewRingOnFullRibbon), including rings beyond 65 535.
//
// Corners (SPEC section 7) are OpenSubdiv vertex sharpness on the ring's vertices of row 0: a
// boundary vertex with sharpness gets Sdc's Corner rule (blended with the Crease rule by the
// fractional sharpness, one less per level). Row 0's curve depends on row 0 alone either way
// (its boundary edges are infinitely sharp), so no sharpness is needed on rows 1 and 2. A
// corner's rule changes the refined vertex at the corner only, whose limit reaches less than
// one span each way: the points of span i (parameters i..i+1) depend on the sharpness of
// vertices i and i+1 alone, still through the four weights of vertices i-1..i+2. So the
// stencils of a span are keyed by (level, sharpness of i, sharpness of i+1), built by
// OpenSubdiv on the reference ribbon with those two sharp vertices, and checked there: all the
// other spans of that ribbon must equal the smooth ones. Sharpness is OpenSubdiv's float, and
// 10 (Sdc::Crease::SHARPNESS_INFINITE) and above is infinite.

/// Vertices of the reference ring: large enough that the 4-vertex support of a span never wraps.
constexpr int kReferenceRing = 8;
/// Stencil weights below this are OpenSubdiv's rounding of an exact zero.
constexpr double kZeroWeight = 1e-12;

using Weights = std::array<double, 4>;  // of vertices i-1, i, i+1, i+2 for a point of span i

/// The limit weights of one span: weights[j] gives the point at parameter i + j / 2^level.
struct SpanStencil {
  std::vector<Weights> weights;
};

[[noreturn]] void onOpenSubdivError(Far::ErrorType, const char* message) {
  throw std::runtime_error(std::string("OpenSubdiv: ") + message);
}

// A warning about a topology we built ourselves is a bug in this file; surface it, do not print.
[[noreturn]] void onOpenSubdivWarning(const char* message) {
  throw std::runtime_error(std::string("OpenSubdiv warning: ") + message);
}

void installOpenSubdivCallbacks() {
  static std::once_flag once;
  std::call_once(once, [] {
    Far::SetErrorCallback(&onOpenSubdivError);
    Far::SetWarningCallback(&onOpenSubdivWarning);
  });
}

void checkLevel(int level) {
  if (level < 0 || level > kMaxPreviewLevel)
    throw std::invalid_argument("preview level " + std::to_string(level) + " is outside 0.." +
                                std::to_string(kMaxPreviewLevel));
}

void checkRings(const Road& road) {
  for (std::size_t k = 0; k < road.rings.size(); ++k)
    if (road.rings[k].size() < 3)
      throw std::invalid_argument("ring " + std::to_string(k) + " has " +
                                  std::to_string(road.rings[k].size()) +
                                  " vertices; the preview needs at least 3");
}

/// The ribbon of quads along a ring of n vertices; face i joins rows 0 and 1, face n + i rows 1
/// and 2, all with the same orientation, so face i's (u, 0) edge runs from vertex i to i + 1.
struct Ribbon {
  int vertexCount = 0;
  std::vector<int> faceSizes;
  std::vector<int> faceVertices;
};

Ribbon makeRibbon(int n) {
  if (n < 3 || n > std::numeric_limits<int>::max() / 3)
    throw std::invalid_argument("a preview ribbon needs 3.." +
                                std::to_string(std::numeric_limits<int>::max() / 3) +
                                " vertices per row, not " + std::to_string(n));
  Ribbon r;
  r.vertexCount = 3 * n;
  r.faceSizes.assign(static_cast<std::size_t>(2 * n), 4);
  r.faceVertices.reserve(static_cast<std::size_t>(8 * n));
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i < n; ++i) {
      const int next = i + 1 == n ? 0 : i + 1;
      const int a = row * n, b = (row + 1) * n;
      r.faceVertices.insert(r.faceVertices.end(), {a + i, a + next, b + next, b + i});
    }
  return r;
}

// OpenSubdiv trusts the indices it is given; check them before it sees them.
void checkRibbon(const Ribbon& r) {
  std::size_t at = 0;
  for (int size : r.faceSizes) {
    if (size != 4 || at + 4 > r.faceVertices.size())
      throw std::logic_error("preview ribbon: malformed face list");
    for (std::size_t c = at; c < at + 4; ++c) {
      const int v = r.faceVertices[c];
      if (v < 0 || v >= r.vertexCount)
        throw std::logic_error("preview ribbon: vertex index " + std::to_string(v) +
                               " out of range");
      for (std::size_t d = at; d < c; ++d)
        if (r.faceVertices[d] == v)
          throw std::logic_error("preview ribbon: face repeats vertex " + std::to_string(v));
    }
    at += 4;
  }
  if (at != r.faceVertices.size()) throw std::logic_error("preview ribbon: malformed face list");
}

using LimitStencils = Far::LimitStencilTableReal<double>;

/// The Sdc sharpness of a vertex as OpenSubdiv holds it: a float, 10 and above infinite.
float sdcSharpness(double s) {
  return s >= double(Sdc::Crease::SHARPNESS_INFINITE) ? Sdc::Crease::SHARPNESS_INFINITE
                                                      : static_cast<float>(s);
}

/// The levels Sdc applies a semi-sharp vertex's rule at: ceil of its sharpness (0 when smooth,
/// 1 when infinite: infinitely sharp patches stop isolating there).
int sharpLevels(float s) {
  if (s >= Sdc::Crease::SHARPNESS_INFINITE) return 1;
  return static_cast<int>(std::ceil(s));
}

/// The refiner of the ribbon of an n-ring whose row-0 vertex v has Sdc sharpness sharpness[v]
/// (none: all smooth), adaptively refined until every semi-sharp rule has been applied.
std::unique_ptr<Far::TopologyRefiner> ribbonRefiner(int n, const std::vector<float>& sharpness) {
  installOpenSubdivCallbacks();
  const Ribbon ribbon = makeRibbon(n);
  checkRibbon(ribbon);

  Far::TopologyDescriptor desc;
  desc.numVertices = ribbon.vertexCount;
  desc.numFaces = static_cast<int>(ribbon.faceSizes.size());
  desc.numVertsPerFace = ribbon.faceSizes.data();
  desc.vertIndicesPerFace = ribbon.faceVertices.data();
  std::vector<int> cornerVertices;
  std::vector<float> cornerWeights;
  int isolation = 1;
  for (std::size_t v = 0; v < sharpness.size(); ++v)
    if (sharpness[v] > 0.0f) {
      cornerVertices.push_back(static_cast<int>(v));
      cornerWeights.push_back(sharpness[v]);
      isolation = std::max(isolation, sharpLevels(sharpness[v]));
    }
  desc.numCorners = static_cast<int>(cornerVertices.size());
  desc.cornerVertexIndices = cornerVertices.data();
  desc.cornerWeights = cornerWeights.data();

  Sdc::Options sdc;
  // The SPEC's rule. On this ribbon EDGE_AND_CORNER would agree (no boundary vertex has a lone
  // face), but EDGE_ONLY states the intent: no vertex of the ring is ever pinned.
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  Factory::Options options(Sdc::SCHEME_CATMARK, sdc);
  options.validateFullTopology = true;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, options));
  if (!refiner) throw std::runtime_error("OpenSubdiv rejected the preview ribbon");
  // Limit stencils need an adaptive refiner (uniform gives bilinear ones). Smooth, every face is
  // regular, so nothing is isolated and each face stays one B-spline patch. A semi-sharp vertex
  // is isolated down to the level where its sharpness is spent (then it is a regular boundary
  // vertex again, and its patches are exact); an infinitely sharp one is drawn by OpenSubdiv's
  // infinitely sharp patches, exact too (the Gregory end caps used without them are not).
  Far::TopologyRefiner::AdaptiveOptions adaptive(isolation);
  adaptive.useInfSharpPatch = true;
  refiner->RefineAdaptive(adaptive);
  return refiner;
}

/// OpenSubdiv's limit stencils (positions only) on row 0 of a ribbon: for each (face i < n,
/// parameters), the points at i + u for every u of the parameters (0 <= u <= 1), in order.
std::unique_ptr<const LimitStencils> rowLimitStencils(
    const Far::TopologyRefiner& refiner, int n,
    const std::vector<std::pair<int, std::vector<double>>>& params) {
  using LimitFactory = Far::LimitStencilTableFactoryReal<double>;
  LimitFactory::LocationArrayVec locations(params.size());
  std::vector<std::vector<double>> ts(params.size());
  std::size_t count = 0;
  for (std::size_t k = 0; k < params.size(); ++k) {
    const auto& [face, us] = params[k];
    if (face < 0 || face >= n) throw std::logic_error("preview ribbon: no such face");
    ts[k].assign(us.size(), 0.0);
    LimitFactory::LocationArray& a = locations[k];
    a.ptexIdx = face;  // all-quad mesh: ptex face i is face i
    a.numLocations = static_cast<int>(us.size());
    a.s = us.data();
    a.t = ts[k].data();
    count += us.size();
  }
  LimitFactory::Options limitOptions;
  limitOptions.generate1stDerivatives = false;
  std::unique_ptr<const LimitStencils> table(
      LimitFactory::Create(refiner, locations, nullptr, nullptr, limitOptions));
  if (!table || table->GetNumStencils() != static_cast<int>(count))
    throw std::runtime_error("OpenSubdiv returned no limit stencils for the preview ribbon");
  return table;
}

/// OpenSubdiv's limit stencils of the points of `level` on row 0 of the ribbon of an n-ring whose
/// row-0 vertices have the Sdc sharpness given (empty: all smooth): stencil i * 2^level + j is the
/// point at parameter i + j / 2^level.
std::unique_ptr<const LimitStencils> ribbonLimitStencils(int n, int level,
                                                         const std::vector<float>& sharpness = {}) {
  const std::unique_ptr<Far::TopologyRefiner> refiner = ribbonRefiner(n, sharpness);
  const int perSpan = 1 << level;
  std::vector<double> params(static_cast<std::size_t>(perSpan));
  for (int j = 0; j < perSpan; ++j) params[static_cast<std::size_t>(j)] = j / double(perSpan);
  std::vector<std::pair<int, std::vector<double>>> faces;
  for (int i = 0; i < n; ++i) faces.emplace_back(i, params);
  return rowLimitStencils(*refiner, n, faces);
}

/// Stencil `st` of `table` as the weights of vertices i-1..i+2 of row 0 of an n-ring's ribbon;
/// throws std::logic_error if OpenSubdiv put weight on any other vertex.
Weights spanWeights(const LimitStencils& table, int st, int i, int n) {
  const std::vector<int>& sizes = table.GetSizes();
  const std::vector<int>& offsets = table.GetOffsets();
  const std::vector<int>& indices = table.GetControlIndices();
  const std::vector<double>& weights = table.GetWeights();
  Weights w{};
  for (int e = 0; e < sizes[static_cast<std::size_t>(st)]; ++e) {
    const std::size_t at = static_cast<std::size_t>(offsets[static_cast<std::size_t>(st)] + e);
    const int v = indices[at];
    const int offset = v < n ? ((v - i + n + 1) % n) - 1 : -2;  // -1..n-2 on row 0
    if (offset >= -1 && offset <= 2)
      w[static_cast<std::size_t>(offset + 1)] += weights[at];
    else if (std::abs(weights[at]) > kZeroWeight)
      throw std::logic_error("OpenSubdiv's boundary limit depends on vertex " + std::to_string(v) +
                             " of the preview ribbon");
  }
  return w;
}

bool sameWeights(const Weights& a, const Weights& b) {
  for (std::size_t c = 0; c < 4; ++c)
    if (std::abs(a[c] - b[c]) > kZeroWeight) return false;
  return true;
}

/// The span stencil from OpenSubdiv's reference ribbon, after checking that every span of it
/// carries the same four weights on vertices i-1..i+2 and nothing else.
SpanStencil buildSpanStencil(int level) {
  const int n = kReferenceRing, perSpan = 1 << level;
  const std::unique_ptr<const LimitStencils> table = ribbonLimitStencils(n, level);
  SpanStencil result;
  result.weights.assign(static_cast<std::size_t>(perSpan), Weights{});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < perSpan; ++j) {
      const Weights w = spanWeights(*table, i * perSpan + j, i, n);
      Weights& ref = result.weights[static_cast<std::size_t>(j)];
      if (i == 0) {
        ref = w;
        const double sum = w[0] + w[1] + w[2] + w[3];
        if (std::abs(sum - 1.0) > kZeroWeight)
          throw std::logic_error("OpenSubdiv's boundary limit weights do not sum to 1");
      } else if (!sameWeights(w, ref)) {
        throw std::logic_error("OpenSubdiv's boundary limit is not the same on every span");
      }
    }
  return result;
}

/// The span stencil of a level, built on first use and shared by every evaluator.
const SpanStencil& spanStencil(int level) {
  checkLevel(level);
  static std::mutex mutex;
  static std::array<std::unique_ptr<const SpanStencil>, kMaxPreviewLevel + 1> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[static_cast<std::size_t>(level)];
  if (!slot) slot = std::make_unique<const SpanStencil>(buildSpanStencil(level));
  return *slot;
}

/// The vertices of the reference ribbon that carry a span's two sharp vertices.
constexpr int kSharpSpan = 3;

/// The stencil of a span whose vertices i and i+1 have Sdc sharpness a and b (not both 0), from
/// OpenSubdiv's reference ribbon with vertices kSharpSpan and kSharpSpan + 1 that sharp, after
/// checking that the spans beyond the one before and the one after are the smooth ones.
SpanStencil buildSharpSpanStencil(int level, float a, float b) {
  const int n = kReferenceRing, perSpan = 1 << level;
  std::vector<float> sharpness(static_cast<std::size_t>(n), 0.0f);
  sharpness[kSharpSpan] = a;
  sharpness[kSharpSpan + 1] = b;
  const std::unique_ptr<const LimitStencils> table = ribbonLimitStencils(n, level, sharpness);
  const SpanStencil& smooth = spanStencil(level);
  SpanStencil result;
  result.weights.assign(static_cast<std::size_t>(perSpan), Weights{});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < perSpan; ++j) {
      const Weights w = spanWeights(*table, i * perSpan + j, i, n);
      if (i == kSharpSpan) {
        // Where the corner does not reach (its span's far end) OpenSubdiv's weights equal the
        // smooth ones but for rounding: take the smooth ones, so that the preview is the same
        // there to the bit.
        const Weights& same = smooth.weights[static_cast<std::size_t>(j)];
        result.weights[static_cast<std::size_t>(j)] = sameWeights(w, same) ? same : w;
      } else if ((i < kSharpSpan - 1 || i > kSharpSpan + 1) &&
                 !sameWeights(w, smooth.weights[static_cast<std::size_t>(j)])) {
        throw std::logic_error("a corner of the preview ribbon reaches beyond its two spans");
      }
    }
  return result;
}

/// Span stencils of sharp spans, keyed by level and the bits of the two sharpness values; built
/// on first use, shared by every evaluator. Emptied when it holds kMaxSharpStencils (a slider
/// sweeping the sharpness makes a new key per value); holders keep theirs alive.
constexpr std::size_t kMaxSharpStencils = 4096;

std::uint32_t floatBits(float f) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

std::shared_ptr<const SpanStencil> sharpSpanStencil(int level, float a, float b) {
  static std::mutex mutex;
  static std::map<std::tuple<int, std::uint32_t, std::uint32_t>, std::shared_ptr<const SpanStencil>>
      cache;
  const auto key = std::make_tuple(level, floatBits(a), floatBits(b));
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  // Built outside the lock (it takes the smooth stencil's lock, and may take a while).
  auto built = std::make_shared<const SpanStencil>(buildSharpSpanStencil(level, a, b));
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= kMaxSharpStencils) cache.clear();
  return cache.emplace(key, std::move(built)).first->second;
}

/// The Sdc sharpness of each vertex of one ring: the ring's corners (a sorted slice of
/// road.corners) looked up by binary search.
class RingSharpness {
 public:
  RingSharpness(const std::vector<Corner>& corners, std::size_t ring) {
    const auto lo = std::lower_bound(corners.begin(), corners.end(), ring,
                                     [](const Corner& c, std::size_t r) { return c.ring < r; });
    const auto hi = std::upper_bound(lo, corners.end(), ring,
                                     [](std::size_t r, const Corner& c) { return r < c.ring; });
    begin_ = corners.data() + (lo - corners.begin());
    end_ = corners.data() + (hi - corners.begin());
  }
  const Corner* begin() const { return begin_; }
  const Corner* end() const { return end_; }
  bool smooth() const {
    return std::all_of(begin_, end_, [](const Corner& c) { return !(c.sharpness > 0.0); });
  }
  float at(std::size_t vertex) const {
    const Corner* it = std::lower_bound(
        begin_, end_, vertex, [](const Corner& c, std::size_t v) { return c.vertex < v; });
    return it != end_ && it->vertex == vertex ? sdcSharpness(it->sharpness) : 0.0f;
  }

 private:
  const Corner* begin_ = nullptr;
  const Corner* end_ = nullptr;
};

/// The pieces of a span's limit curve with Sdc sharpness a and b at its ends (detail::spanPieces):
/// OpenSubdiv's limit positions at four parameters of each piece of the reference ribbon, turned
/// into the piece's B-spline control points (the four points determine the cubic).
std::vector<detail::SpanPiece> buildSpanPieces(float a, float b) {
  std::vector<double> cuts{0.0, 1.0};
  const auto addCuts = [&](float s, bool fromEnd) {
    if (!(s > 0.0f) || s >= Sdc::Crease::SHARPNESS_INFINITE) return;
    for (int k = 1; k <= sharpLevels(s); ++k)
      cuts.push_back(fromEnd ? 1.0 - std::ldexp(1.0, -k) : std::ldexp(1.0, -k));
  };
  addCuts(a, false);
  addCuts(b, true);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  const int n = kReferenceRing;
  std::vector<float> sharpness(static_cast<std::size_t>(n), 0.0f);
  sharpness[kSharpSpan] = a;
  sharpness[kSharpSpan + 1] = b;
  const std::unique_ptr<Far::TopologyRefiner> refiner = ribbonRefiner(n, sharpness);
  // Piece p's samples at w = 0, 1/3, 2/3, 1 of it; u = 1 is taken as the next face's u = 0.
  std::vector<double> us;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
    for (int r = 0; r < 4; ++r) {
      const double u = cuts[p] + (cuts[p + 1] - cuts[p]) * r / 3.0;
      if (u < 1.0) us.push_back(u);
    }
  const std::unique_ptr<const LimitStencils> table =
      rowLimitStencils(*refiner, n, {{kSharpSpan, us}, {kSharpSpan + 1, {0.0}}});

  // The uniform cubic B-spline segment's basis at w = 0, 1/3, 2/3, 1, inverted once by
  // Gauss-Jordan: control points = inverse * samples.
  std::array<std::array<double, 8>, 4> m{};
  for (std::size_t r = 0; r < 4; ++r) {
    const double w = static_cast<double>(r) / 3.0, v = 1.0 - w;
    m[r][0] = v * v * v / 6.0;
    m[r][1] = (3.0 * w * w * w - 6.0 * w * w + 4.0) / 6.0;
    m[r][2] = (-3.0 * w * w * w + 3.0 * w * w + 3.0 * w + 1.0) / 6.0;
    m[r][3] = w * w * w / 6.0;
    m[r][4 + r] = 1.0;
  }
  for (std::size_t c = 0; c < 4; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < 4; ++r)
      if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
    std::swap(m[c], m[pivot]);
    const double d = m[c][c];
    for (double& x : m[c]) x /= d;
    for (std::size_t r = 0; r < 4; ++r)
      if (r != c) {
        const double f = m[r][c];
        for (std::size_t k = 0; k < 8; ++k) m[r][k] -= f * m[c][k];
      }
  }

  std::vector<detail::SpanPiece> pieces;
  int st = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    std::array<Weights, 4> samples{};
    for (std::size_t r = 0; r < 4; ++r) {
      const bool last = p + 2 == cuts.size() && r == 3;
      samples[r] = spanWeights(*table, last ? static_cast<int>(us.size()) : st++, kSharpSpan, n);
    }
    detail::SpanPiece piece;
    piece.u0 = cuts[p];
    piece.u1 = cuts[p + 1];
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t r = 0; r < 4; ++r)
        for (std::size_t c = 0; c < 4; ++c) piece.control[j][c] += m[j][4 + r] * samples[r][c];
    pieces.push_back(piece);
  }
  return pieces;
}

/// Writes the points of span i of `ring` with `stencil` into `out`, which holds ring.size() *
/// weights.size() points. The one code path for evaluate() and updateVertex(), so both give
/// bit-identical points.
template <class Point>
void evaluateSpan(const Ring& ring, const SpanStencil& stencil, std::size_t i, Point* out) {
  const std::size_t n = ring.size(), perSpan = stencil.weights.size();
  const Weights* w = stencil.weights.data();
  const std::size_t prev = i == 0 ? n - 1 : i - 1;
  const std::size_t next = i + 1 == n ? 0 : i + 1;
  const std::size_t next2 = next + 1 == n ? 0 : next + 1;
  const glm::dvec2 p0 = ring[prev], p1 = ring[i], p2 = ring[next], p3 = ring[next2];
  Point* o = out + i * perSpan;
  for (std::size_t j = 0; j < perSpan; ++j)
    o[j] = Point(w[j][0] * p0 + w[j][1] * p1 + w[j][2] * p2 + w[j][3] * p3);
}

/// Span i with the stencil its two vertices' sharpness selects.
template <class Point>
void evaluateSpan(const Ring& ring, const RingSharpness& sharp, int level,
                  const SpanStencil& smooth, std::size_t i, Point* out) {
  const std::size_t next = i + 1 == ring.size() ? 0 : i + 1;
  const float a = sharp.at(i), b = sharp.at(next);
  if (a == 0.0f && b == 0.0f)
    evaluateSpan(ring, smooth, i, out);
  else
    evaluateSpan(ring, *sharpSpanStencil(level, a, b), i, out);
}

}  // namespace

struct PreviewEvaluator::Impl {
  int level = 3;
  const SpanStencil* stencil = nullptr;  // immutable, owned by the process-wide cache
};

PreviewEvaluator::PreviewEvaluator(const PreviewOptions& options)
    : impl_(std::make_unique<Impl>(Impl{options.level, &spanStencil(options.level)})) {}

PreviewEvaluator::~PreviewEvaluator() = default;
PreviewEvaluator::PreviewEvaluator(PreviewEvaluator&&) noexcept = default;
PreviewEvaluator& PreviewEvaluator::operator=(PreviewEvaluator&&) noexcept = default;

int PreviewEvaluator::level() const {
  return impl_->level;
}

template <class Point>
void PreviewEvaluator::evaluateInto(const Road& road, BasicPreview<Point>& out) const {
  checkRings(road);
  if (const std::string problem = cornersProblem(road); !problem.empty())
    throw std::invalid_argument("preview: " + problem);
  const SpanStencil& smooth = *impl_->stencil;
  const std::size_t perSpan = smooth.weights.size();
  out.level = impl_->level;
  out.rings.resize(road.rings.size());
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    const Ring& ring = road.rings[k];
    const std::size_t n = ring.size();
    out.rings[k].resize(n * perSpan);
    Point* o = out.rings[k].data();
    for (std::size_t i = 0; i < n; ++i) evaluateSpan(ring, smooth, i, o);
    // Then the spans on either side of each sharp vertex, with their own stencils (a span
    // between two corners is written twice, the same way).
    const RingSharpness sharp(road.corners, k);
    for (const Corner& c : sharp) {
      if (!(c.sharpness > 0.0)) continue;
      evaluateSpan(ring, sharp, impl_->level, smooth, (c.vertex + n - 1) % n, o);
      evaluateSpan(ring, sharp, impl_->level, smooth, c.vertex, o);
    }
  }
}

template <class Point>
void PreviewEvaluator::updateInto(const Road& road, int ring, int vertex,
                                  BasicPreview<Point>& out) const {
  if (ring < 0 || static_cast<std::size_t>(ring) >= road.rings.size())
    throw std::invalid_argument("updateVertex: ring " + std::to_string(ring) + " out of range");
  const Ring& r = road.rings[static_cast<std::size_t>(ring)];
  const std::size_t n = r.size(), perSpan = impl_->stencil->weights.size();
  if (vertex < 0 || static_cast<std::size_t>(vertex) >= n)
    throw std::invalid_argument("updateVertex: vertex " + std::to_string(vertex) +
                                " out of range in ring " + std::to_string(ring));
  if (n < 3) checkRings(road);
  if (out.level != impl_->level || out.rings.size() != road.rings.size() ||
      out.rings[static_cast<std::size_t>(ring)].size() != n * perSpan)
    throw std::invalid_argument("updateVertex: the preview does not match the road's ring sizes");
  const RingSharpness sharp(road.corners, static_cast<std::size_t>(ring));
  for (const Corner& c : sharp)
    if (c.vertex >= n || !(c.sharpness >= 0.0 && c.sharpness <= 10.0))
      throw std::invalid_argument("updateVertex: " + cornersProblem(road));
  // Vertex v weighs on spans v-2..v+1 (parameters within 2 of v), with or without corners (a
  // corner's rule reaches less far than that); fewer spans when n < 4. A sharpness changed at v
  // reaches spans v-1 and v only, so this also updates the preview after that.
  const std::size_t v = static_cast<std::size_t>(vertex);
  Point* o = out.rings[static_cast<std::size_t>(ring)].data();
  std::size_t i = (v + n - 2) % n;
  for (std::size_t c = 0; c < std::min<std::size_t>(4, n); ++c) {
    evaluateSpan(r, sharp, impl_->level, *impl_->stencil, i, o);
    i = i + 1 == n ? 0 : i + 1;
  }
}

void PreviewEvaluator::evaluate(const Road& road, Preview& out) const {
  evaluateInto(road, out);
}
void PreviewEvaluator::evaluate(const Road& road, FloatPreview& out) const {
  evaluateInto(road, out);
}
void PreviewEvaluator::updateVertex(const Road& road, int ring, int vertex, Preview& out) const {
  updateInto(road, ring, vertex, out);
}
void PreviewEvaluator::updateVertex(const Road& road, int ring, int vertex,
                                    FloatPreview& out) const {
  updateInto(road, ring, vertex, out);
}

Preview preview(const Road& road, const PreviewOptions& options) {
  const PreviewEvaluator evaluator(options);
  Preview out;
  evaluator.evaluate(road, out);
  return out;
}

namespace detail {

bool infinitelySharp(double s) {
  return s >= double(Sdc::Crease::SHARPNESS_INFINITE);
}

std::shared_ptr<const std::vector<SpanPiece>> spanPieces(double a, double b) {
  if (!(a >= 0.0 && a <= 10.0 && b >= 0.0 && b <= 10.0))
    throw std::invalid_argument("spanPieces: sharpness outside 0..10");
  static std::mutex mutex;
  static std::map<std::pair<std::uint32_t, std::uint32_t>,
                  std::shared_ptr<const std::vector<SpanPiece>>>
      cache;
  const float fa = sdcSharpness(a), fb = sdcSharpness(b);
  const auto key = std::make_pair(floatBits(fa), floatBits(fb));
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  auto built = std::make_shared<const std::vector<SpanPiece>>(buildSpanPieces(fa, fb));
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= kMaxSharpStencils) cache.clear();
  return cache.emplace(key, std::move(built)).first->second;
}

Ring previewRingOnFullRibbon(const Ring& ring, int level) {
  return previewRingOnFullRibbon(ring, level, {});
}

Ring previewRingOnFullRibbon(const Ring& ring, int level, const std::vector<double>& sharpness) {
  checkLevel(level);
  checkRings(Road{{ring}});
  if (ring.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3))
    throw std::invalid_argument("previewRingOnFullRibbon: ring too large");
  if (!sharpness.empty() && sharpness.size() != ring.size())
    throw std::invalid_argument("previewRingOnFullRibbon: one sharpness per vertex");
  std::vector<float> sdc;
  for (double s : sharpness) {
    if (!(s >= 0.0 && s <= 10.0))
      throw std::invalid_argument("previewRingOnFullRibbon: sharpness outside 0..10");
    sdc.push_back(sdcSharpness(s));
  }
  const int n = static_cast<int>(ring.size());
  const std::unique_ptr<const LimitStencils> table = ribbonLimitStencils(n, level, sdc);

  // Rows 1 and 2 are copies shrunk towards the centroid: a real ribbon, and any weight OpenSubdiv
  // put on them would show up as a difference from the B-spline.
  glm::dvec2 centroid{0.0, 0.0};
  for (const glm::dvec2& p : ring) centroid += p;
  centroid /= double(n);
  std::vector<glm::dvec2> control(static_cast<std::size_t>(3 * n));
  for (std::size_t i = 0; i < ring.size(); ++i) {
    control[i] = ring[i];
    control[ring.size() + i] = centroid + 0.6 * (ring[i] - centroid);
    control[2 * ring.size() + i] = centroid + 0.3 * (ring[i] - centroid);
  }

  const std::vector<int>& sizes = table->GetSizes();
  const std::vector<int>& offsets = table->GetOffsets();
  const std::vector<int>& indices = table->GetControlIndices();
  const std::vector<double>& weights = table->GetWeights();
  Ring out(sizes.size(), glm::dvec2{0.0, 0.0});
  for (std::size_t st = 0; st < sizes.size(); ++st)
    for (int e = 0; e < sizes[st]; ++e) {
      const std::size_t at = static_cast<std::size_t>(offsets[st] + e);
      out[st] += weights[at] * control[static_cast<std::size_t>(indices[at])];
    }
  return out;
}

}  // namespace detail

}  // namespace roadloop::geometry
