#include "roadloop/geometry/compare.hpp"

#include "roadloop/geometry/validate.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace roadloop::geometry {
namespace {

/// Squared distance from p to the segment ab (a point when a == b).
double segmentDistanceSquared(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a, ap = p - a;
  const double len2 = glm::dot(ab, ab);
  double t = len2 > 0.0 ? glm::dot(ap, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const glm::dvec2 d = ap - t * ab;
  return glm::dot(d, d);
}

/// Nearest-segment queries on one closed polyline: a bounding-volume hierarchy over its edges,
/// split at the median along the wider axis, so any shape and any spread of edge lengths is
/// O(log n) per query (a uniform grid degrades on clustered vertices). Queries take an upper
/// bound on the answer, which callers get from the edges the point is known to lie near;
/// a tight bound prunes almost every box.
///
/// Kept against the libraries (issue 13 item 5, bench/index_bench.cpp BM_Nearest_*, 2026-12-16,
/// CPU time, medians of 3, load 2-6): compare()'s distance step at level 3, builds included.
///                  ours       CGAL 5.5 AABB_tree      Boost 1.74 rtree
///                             (z = 0, hinted)         (rstar<16>, packed, nearest 1)
///   smooth 10^4    20.2 ms    19.2 ms  (0.95x)        30.3 ms  (1.50x)
///   smooth 10^5     266 ms     522 ms  (1.96x)         531 ms  (2.00x)
///   jittered 10^4  69.1 ms     136 ms  (1.97x)        84.4 ms  (1.22x)
///   jittered 10^5  2.60 s     10.4 s   (4.0x)         3.31 s   (1.28x)
/// Only the smallest smooth road is within 1.2x.
class NearestEdge {
 public:
  explicit NearestEdge(const Ring& ring) : ring_(ring) {
    const std::size_t n = ring.size();
    if (n > std::numeric_limits<std::uint32_t>::max() / 2)
      throw std::invalid_argument("compare: ring too large");
    edges_.resize(n);
    for (std::uint32_t e = 0; e < n; ++e) edges_[e] = e;
    // Halving leaves kLeafSize / 2 .. kLeafSize edges per leaf, so this is enough and nodes_
    // never reallocates (fresh pages are slow here, and a regrown vector touches twice as many).
    nodes_.reserve(2 * (n / (kLeafSize / 2)) + 1);
    if (n > 0) {
      nodes_.resize(1);
      build(0, 0, static_cast<std::uint32_t>(n));
    }
  }

  /// Squared distance from p to the polyline, or `bound` if nothing is nearer than it.
  double distanceSquared(glm::dvec2 p, double bound) const {
    if (nodes_.empty() || boxDistanceSquared(nodes_[0], p) >= bound) return bound;
    // Descend into the nearer child, stack the farther one with its box distance, so each box
    // is measured once and a far subtree is dropped as soon as the bound shrinks below it.
    struct Pending {
      std::uint32_t node;
      double distance;
    };
    Pending stack[64];  // one entry per level at most; median splits keep depth under 40
    int top = 0;
    std::uint32_t current = 0;
    while (true) {
      const Node& node = nodes_[current];
      bool descend = false;
      if (node.count > 0) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k)
          bound = std::min(bound, edgeDistanceSquared(p, edges_[k]));
      } else {
        const std::uint32_t l = node.first, r = node.first + 1;
        const double dl = boxDistanceSquared(nodes_[l], p), dr = boxDistanceSquared(nodes_[r], p);
        const bool leftNearer = dl <= dr;
        const double dNear = leftNearer ? dl : dr, dFar = leftNearer ? dr : dl;
        if (dFar < bound) stack[top++] = Pending{leftNearer ? r : l, dFar};
        if (dNear < bound) {
          current = leftNearer ? l : r;
          descend = true;
        }
      }
      if (descend) continue;
      while (top > 0 && stack[top - 1].distance >= bound) --top;
      if (top == 0) return bound;
      current = stack[--top].node;
    }
  }

  /// Squared distance from p to edge e (vertex e to vertex e+1 mod n).
  double edgeDistanceSquared(glm::dvec2 p, std::size_t e) const {
    const std::size_t next = e + 1 == ring_.size() ? 0 : e + 1;
    return segmentDistanceSquared(p, ring_[e], ring_[next]);
  }

 private:
  static constexpr std::uint32_t kLeafSize = 8;

  struct Node {
    glm::dvec2 lo{0.0, 0.0}, hi{0.0, 0.0};
    std::uint32_t first = 0;  // leaf: first slot in edges_; inner: index of the left child
    std::uint32_t count = 0;  // leaf: number of edges; inner: 0
  };

  static double boxDistanceSquared(const Node& node, glm::dvec2 p) {
    const glm::dvec2 d = glm::max(glm::max(node.lo - p, p - node.hi), glm::dvec2(0.0));
    return glm::dot(d, d);
  }

  glm::dvec2 edgeMid(std::uint32_t e) const {
    const std::size_t next = e + 1 == ring_.size() ? 0 : e + 1;
    return ring_[e] + ring_[next];  // twice the midpoint; only compared
  }

  // Recursion depth is log2(n / kLeafSize) (median splits), far below 64. Children are stored
  // side by side; indices, not references, because nodes_ grows during the build.
  void build(std::uint32_t index, std::uint32_t begin, std::uint32_t end) {
    if (end - begin <= kLeafSize) {
      glm::dvec2 lo = ring_[edges_[begin]], hi = lo;
      for (std::uint32_t k = begin; k < end; ++k) {
        const std::uint32_t e = edges_[k];
        const glm::dvec2 a = ring_[e], b = ring_[e + 1 == ring_.size() ? 0 : e + 1];
        lo = glm::min(lo, glm::min(a, b));
        hi = glm::max(hi, glm::max(a, b));
      }
      nodes_[index] = Node{lo, hi, begin, end - begin};
      return;
    }
    glm::dvec2 lo = edgeMid(edges_[begin]), hi = lo;
    for (std::uint32_t k = begin; k < end; ++k) {
      const glm::dvec2 m = edgeMid(edges_[k]);
      lo = glm::min(lo, m);
      hi = glm::max(hi, m);
    }
    const int axis = hi.x - lo.x >= hi.y - lo.y ? 0 : 1;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        edges_.begin() + begin, edges_.begin() + mid, edges_.begin() + end,
        [&](std::uint32_t a, std::uint32_t b) { return edgeMid(a)[axis] < edgeMid(b)[axis]; });
    const std::uint32_t left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.resize(nodes_.size() + 2);
    build(left, begin, mid);
    build(left + 1, mid, end);
    const Node& l = nodes_[left];
    const Node& r = nodes_[left + 1];
    nodes_[index] = Node{glm::min(l.lo, r.lo), glm::max(l.hi, r.hi), left, 0};
  }

  const Ring& ring_;
  std::vector<std::uint32_t> edges_;
  std::vector<Node> nodes_;
};

/// Hausdorff distance and mean preview-to-control distance (the squared distances of the
/// search overflow beyond about 1e154: compare() scales such roads first).
std::pair<double, double> distances(const Road& road, const Preview& preview) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double hausdorff2 = 0.0, distanceSum = 0.0;
  std::size_t pointCount = 0;
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    const Ring& control = road.rings[k];
    const Ring& smooth = preview.rings[k];
    const std::size_t n = control.size(), m = smooth.size();
    // A preview from preview() has perSpan points per control edge: its point j lies near
    // control edges j / perSpan - 1 .. + 1, and control vertex i near its point i * perSpan.
    // That only seeds the bound; the tree still finds the true nearest edge.
    const std::size_t perSpan = m % n == 0 ? m / n : 0;

    const NearestEdge toControl(control);
    for (std::size_t j = 0; j < m; ++j) {
      double bound = kInf;
      if (perSpan > 0) {
        const std::size_t i = j / perSpan;
        for (std::size_t e : {i == 0 ? n - 1 : i - 1, i, i + 1 == n ? 0 : i + 1})
          bound = std::min(bound, toControl.edgeDistanceSquared(smooth[j], e));
      }
      const double d2 = toControl.distanceSquared(smooth[j], bound);
      hausdorff2 = std::max(hausdorff2, d2);
      distanceSum += std::sqrt(d2);
    }
    pointCount += m;

    const NearestEdge toPreview(smooth);
    for (std::size_t i = 0; i < n; ++i) {
      double bound = kInf;
      if (perSpan > 0) {
        const std::size_t j = i * perSpan;
        bound = std::min(toPreview.edgeDistanceSquared(control[i], j),
                         toPreview.edgeDistanceSquared(control[i], j == 0 ? m - 1 : j - 1));
      }
      hausdorff2 = std::max(hausdorff2, toPreview.distanceSquared(control[i], bound));
    }
  }
  return {std::sqrt(hausdorff2),
          pointCount > 0 ? distanceSum / static_cast<double>(pointCount) : 0.0};
}

/// The power of two that brings the largest finite coordinate of both to about 1, or 1 when
/// squares cannot overflow or underflow (|x| within 2^-400..2^400).
double distanceScale(const Road& road, const Preview& preview) {
  double largest = 0.0;
  auto scan = [&](const std::vector<Ring>& rings) {
    for (const Ring& r : rings)
      for (const glm::dvec2& p : r)
        largest = std::max({largest, std::isfinite(p.x) ? std::abs(p.x) : 0.0,
                            std::isfinite(p.y) ? std::abs(p.y) : 0.0});
  };
  scan(road.rings);
  scan(preview.rings);
  if (largest == 0.0 || (largest < 0x1p400 && largest > 0x1p-400)) return 1.0;
  return std::ldexp(1.0, std::clamp(-std::ilogb(largest), -1020, 1020));
}

std::vector<Ring> scaled(const std::vector<Ring>& rings, double s) {
  std::vector<Ring> out = rings;
  for (Ring& r : out)
    for (glm::dvec2& p : r) p *= s;
  return out;
}

}  // namespace

namespace detail {
/// compare()'s distance step alone (Hausdorff, mean): the nearest-edge tree's workload, for
/// bench/index_bench.cpp, which holds it to CGAL's AABB_tree and Boost.Geometry's rtree.
std::pair<double, double> previewDistances(const Road& road, const Preview& preview) {
  return distances(road, preview);
}
}  // namespace detail

Comparison compare(const Road& road, const Preview& preview) {
  if (road.rings.size() != preview.rings.size())
    throw std::invalid_argument("compare: the road has " + std::to_string(road.rings.size()) +
                                " rings, the preview " + std::to_string(preview.rings.size()));
  for (std::size_t k = 0; k < road.rings.size(); ++k)
    if (road.rings[k].empty() || preview.rings[k].empty())
      throw std::invalid_argument("compare: ring " + std::to_string(k) + " is empty");

  Comparison c;
  c.level = preview.level;
  if (const double s = distanceScale(road, preview); s != 1.0) {
    // Power-of-two scaling is exact (but for coordinates it pushes below the normal range).
    const Road roadScaled{scaled(road.rings, s)};
    Preview previewScaled;
    previewScaled.level = preview.level;
    previewScaled.rings = scaled(preview.rings, s);
    const auto [h, mean] = distances(roadScaled, previewScaled);
    c.hausdorff = h / s;
    c.meanDistance = mean / s;
  } else {
    std::tie(c.hausdorff, c.meanDistance) = distances(road, preview);
  }

  const Road previewRoad{preview.rings};
  c.areaControl = area(road);
  c.areaPreview = area(previewRoad);
  c.perimeterControl = perimeter(road);
  c.perimeterPreview = perimeter(previewRoad);
  // One problem settles the verdict; collecting the rest would only cost time.
  ValidateOptions validateOptions;
  validateOptions.maxProblems = 1;
  c.previewSimple = validate(previewRoad, validateOptions).valid;
  return c;
}

}  // namespace roadloop::geometry
