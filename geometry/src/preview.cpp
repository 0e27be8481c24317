#include "roadloop/geometry/preview.hpp"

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
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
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

/// OpenSubdiv's limit stencils of the points of `level` on row 0 of the ribbon of an n-ring:
/// stencil i * 2^level + j is the point at parameter i + j / 2^level.
std::unique_ptr<const LimitStencils> ribbonLimitStencils(int n, int level) {
  installOpenSubdivCallbacks();
  const Ribbon ribbon = makeRibbon(n);
  checkRibbon(ribbon);

  Far::TopologyDescriptor desc;
  desc.numVertices = ribbon.vertexCount;
  desc.numFaces = static_cast<int>(ribbon.faceSizes.size());
  desc.numVertsPerFace = ribbon.faceSizes.data();
  desc.vertIndicesPerFace = ribbon.faceVertices.data();

  Sdc::Options sdc;
  // The SPEC's rule. On this ribbon EDGE_AND_CORNER would agree (no boundary vertex has a lone
  // face), but EDGE_ONLY states the intent: no vertex of the ring is ever pinned.
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  Factory::Options options(Sdc::SCHEME_CATMARK, sdc);
  options.validateFullTopology = true;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, options));
  if (!refiner) throw std::runtime_error("OpenSubdiv rejected the preview ribbon");
  // Limit stencils need an adaptive refiner (uniform gives bilinear ones); every face is regular,
  // so nothing is isolated and each face stays one B-spline patch.
  refiner->RefineAdaptive(Far::TopologyRefiner::AdaptiveOptions(1));

  const int perSpan = 1 << level;
  std::vector<double> s(static_cast<std::size_t>(perSpan)), t(s.size(), 0.0);
  for (int j = 0; j < perSpan; ++j) s[static_cast<std::size_t>(j)] = j / double(perSpan);
  using LimitFactory = Far::LimitStencilTableFactoryReal<double>;
  LimitFactory::LocationArrayVec locations(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    LimitFactory::LocationArray& a = locations[static_cast<std::size_t>(i)];
    a.ptexIdx = i;  // all-quad mesh: ptex face i is face i
    a.numLocations = perSpan;
    a.s = s.data();
    a.t = t.data();
  }
  LimitFactory::Options limitOptions;
  limitOptions.generate1stDerivatives = false;
  std::unique_ptr<const LimitStencils> table(
      LimitFactory::Create(*refiner, locations, nullptr, nullptr, limitOptions));
  if (!table || table->GetNumStencils() != n * perSpan)
    throw std::runtime_error("OpenSubdiv returned no limit stencils for the preview ribbon");
  return table;
}

/// The span stencil from OpenSubdiv's reference ribbon, after checking that every span of it
/// carries the same four weights on vertices i-1..i+2 and nothing else.
SpanStencil buildSpanStencil(int level) {
  const int n = kReferenceRing, perSpan = 1 << level;
  const std::unique_ptr<const LimitStencils> table = ribbonLimitStencils(n, level);
  const std::vector<int>& sizes = table->GetSizes();
  const std::vector<int>& offsets = table->GetOffsets();
  const std::vector<int>& indices = table->GetControlIndices();
  const std::vector<double>& weights = table->GetWeights();

  SpanStencil result;
  result.weights.assign(static_cast<std::size_t>(perSpan), Weights{});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < perSpan; ++j) {
      const std::size_t st = static_cast<std::size_t>(i * perSpan + j);
      Weights w{};
      for (int e = 0; e < sizes[st]; ++e) {
        const std::size_t at = static_cast<std::size_t>(offsets[st] + e);
        const int v = indices[at];
        const int offset = v < n ? ((v - i + n + 1) % n) - 1 : -2;  // -1..n-2 on row 0
        if (offset >= -1 && offset <= 2)
          w[static_cast<std::size_t>(offset + 1)] += weights[at];
        else if (std::abs(weights[at]) > kZeroWeight)
          throw std::logic_error("OpenSubdiv's boundary limit depends on vertex " +
                                 std::to_string(v) + " of the preview ribbon");
      }
      Weights& ref = result.weights[static_cast<std::size_t>(j)];
      if (i == 0) {
        ref = w;
        const double sum = w[0] + w[1] + w[2] + w[3];
        if (std::abs(sum - 1.0) > kZeroWeight)
          throw std::logic_error("OpenSubdiv's boundary limit weights do not sum to 1");
      } else {
        for (std::size_t c = 0; c < 4; ++c)
          if (std::abs(w[c] - ref[c]) > kZeroWeight)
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

/// Writes the points of `count` spans starting at span `first` (cyclically) of `ring` into
/// `out`, which holds ring.size() * weights.size() points. The one code path for evaluate() and
/// updateVertex(), so both give bit-identical points.
void evaluateSpans(const Ring& ring, const SpanStencil& stencil, std::size_t first,
                   std::size_t count, glm::dvec2* out) {
  const std::size_t n = ring.size(), perSpan = stencil.weights.size();
  const Weights* w = stencil.weights.data();
  std::size_t i = first;
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t prev = i == 0 ? n - 1 : i - 1;
    const std::size_t next = i + 1 == n ? 0 : i + 1;
    const std::size_t next2 = next + 1 == n ? 0 : next + 1;
    const glm::dvec2 p0 = ring[prev], p1 = ring[i], p2 = ring[next], p3 = ring[next2];
    glm::dvec2* o = out + i * perSpan;
    for (std::size_t j = 0; j < perSpan; ++j)
      o[j] = w[j][0] * p0 + w[j][1] * p1 + w[j][2] * p2 + w[j][3] * p3;
    i = next;
  }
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

void PreviewEvaluator::evaluate(const Road& road, Preview& out) const {
  checkRings(road);
  const std::size_t perSpan = impl_->stencil->weights.size();
  out.level = impl_->level;
  out.rings.resize(road.rings.size());
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    const Ring& ring = road.rings[k];
    out.rings[k].resize(ring.size() * perSpan);
    evaluateSpans(ring, *impl_->stencil, 0, ring.size(), out.rings[k].data());
  }
}

void PreviewEvaluator::updateVertex(const Road& road, int ring, int vertex, Preview& out) const {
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
  // Vertex v weighs on spans v-2..v+1 (parameters within 2 of v); fewer spans when n < 4.
  const std::size_t v = static_cast<std::size_t>(vertex);
  evaluateSpans(r, *impl_->stencil, (v + n - 2) % n, std::min<std::size_t>(4, n),
                out.rings[static_cast<std::size_t>(ring)].data());
}

Preview preview(const Road& road, const PreviewOptions& options) {
  const PreviewEvaluator evaluator(options);
  Preview out;
  evaluator.evaluate(road, out);
  return out;
}

namespace detail {

Ring previewRingOnFullRibbon(const Ring& ring, int level) {
  checkLevel(level);
  checkRings(Road{{ring}});
  if (ring.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3))
    throw std::invalid_argument("previewRingOnFullRibbon: ring too large");
  const int n = static_cast<int>(ring.size());
  const std::unique_ptr<const LimitStencils> table = ribbonLimitStencils(n, level);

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
