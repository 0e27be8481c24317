// Exact point-in-road location on a uniform grid (CGAL's Epick filtered orientation).
//
// Crossing number: N(x) counts the edges whose half-open y-range [ymin, ymax) holds x.y and
// that pass strictly right of x; x off the boundary is on road iff N(x) is odd. For a query p in
// cell C with reference point r = (X, yr) on C's right border, follow p -> q = (X, p.y) -> r,
// a path inside C. Edges not meeting C do not meet the path, so on p -> q they change nothing,
// and on q -> r they only enter or leave the half-open y-range at a vertex v right of X with
// v.y in the band (min(p.y, yr), max(p.y, yr)]. Each vertex has two edges, so such a vertex
// changes the parity once per edge of it that does meet C. Hence, with E(C) the edges meeting C:
//   N(p) = N(r) + sum over E(C) of [crosses(p)] + [crosses(r)] + #(ends right of X in the band)
// (mod 2). Per cell the grid stores N(r) + sum over E(C) of [crosses(r)] (Cell::base; a
// scanline pass gives N(r) for every cell at once) and the y of the ends right of X, less pairs
// of equal y (they cancel). Only edges whose y-range holds p.y can cross or hold p, so a query
// visits a cell's tall edges and, by binary search, the short edges that may reach p.y.
#include "roadloop/geometry/locate.hpp"

#include "roadloop/geometry/float_bounds.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace roadloop::geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// Exact sign of the turn a -> b -> c: 1 left, -1 right, 0 collinear.
int orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return static_cast<int>(
      CGAL::orientation(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y), K::Point_2(c.x, c.y)));
}

/// Whether the edge lower -> upper crosses the rightward ray from p (half-open in y).
bool crosses(const glm::dvec2& lower, const glm::dvec2& upper, const glm::dvec2& p) {
  return lower.y <= p.y && p.y < upper.y && orient(lower, upper, p) > 0;
}

/// One edge's part of a query (a the lower end): true when p is on the edge; otherwise flips
/// inside when the edge crosses p's rightward ray.
bool visit(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p, bool& inside) {
  if (p.y < a.y || p.y > b.y) return false;
  if (p.y < b.y) {
    const int o = orient(a, b, p);
    if (o == 0) return true;  // collinear within the edge's y-range: on the edge
    inside ^= o > 0;
    return false;
  }
  if (a.y == b.y) return p.x >= std::min(a.x, b.x) && p.x <= std::max(a.x, b.x);  // horizontal
  return p.x == b.x;  // the upper end itself
}

/// The most grid cells containsQuad scans for the edges under a body; beyond, it asks the tree.
constexpr std::size_t kGridCells = 6;

/// Edges per leaf of nearestBoundary's tree.
constexpr std::uint32_t kLeafEdges = 8;

/// |(dx, dy)|: a square root of the sum of squares, hypot only where that would overflow or
/// lose the low bits (a few ulps from hypot; these are measurements, not verdicts).
double length(double dx, double dy) {
  const double s = dx * dx + dy * dy;
  return s < 1e300 && s > 1e-290 ? std::sqrt(s) : std::hypot(dx, dy);
}

double dot(glm::dvec2 a, glm::dvec2 b) {
  return a.x * b.x + a.y * b.y;
}

// The point of segment ab nearest to p.
glm::dvec2 nearestOnSegment(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
  const glm::dvec2 d = b - a;
  const double len2 = dot(d, d);
  if (!(len2 > 0.0)) return a;
  const double t = std::clamp(dot(p - a, d) / len2, 0.0, 1.0);
  return a + t * d;
}

/// The distance from p to segment ab.
double segmentDistance(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
  const glm::dvec2 d = p - nearestOnSegment(a, b, p);
  return length(d.x, d.y);
}

/// The distance between the rectangle [ulo, uhi] x [vlo, vhi] and segment pq (0 when they
/// meet): by the separating axes of a box and a segment (the box's two and the segment's
/// normal), else the least of the ends' distances to the box and the corners' to the segment.
/// Squares compare, one root: for coordinates below 1e150 (the caller's), squares cannot
/// overflow, and one that underflows only makes the distance smaller.
double rectangleSegmentDistance(double ulo, double uhi, double vlo, double vhi, glm::dvec2 p,
                                glm::dvec2 q) {
  const glm::dvec2 d = q - p;
  if (std::min(p.x, q.x) <= uhi && std::max(p.x, q.x) >= ulo && std::min(p.y, q.y) <= vhi &&
      std::max(p.y, q.y) >= vlo) {
    // The boxes meet: they meet unless the segment's line leaves every corner on one side.
    const double s1 = d.x * (vlo - p.y) - d.y * (ulo - p.x);
    const double s2 = d.x * (vlo - p.y) - d.y * (uhi - p.x);
    const double s3 = d.x * (vhi - p.y) - d.y * (uhi - p.x);
    const double s4 = d.x * (vhi - p.y) - d.y * (ulo - p.x);
    const bool below = s1 <= 0.0 || s2 <= 0.0 || s3 <= 0.0 || s4 <= 0.0;
    const bool above = s1 >= 0.0 || s2 >= 0.0 || s3 >= 0.0 || s4 >= 0.0;
    if (below && above) return 0.0;
  }
  const auto toBox = [&](glm::dvec2 a) {
    const double dx = std::max({0.0, ulo - a.x, a.x - uhi});
    const double dy = std::max({0.0, vlo - a.y, a.y - vhi});
    return dx * dx + dy * dy;
  };
  double best = std::min(toBox(p), toBox(q));
  const double len2 = d.x * d.x + d.y * d.y;
  const double inv = len2 > 0.0 ? 1.0 / len2 : 0.0;
  const auto toSegment = [&](double cx, double cy) {
    const double t = std::clamp(((cx - p.x) * d.x + (cy - p.y) * d.y) * inv, 0.0, 1.0);
    const double ex = cx - (p.x + t * d.x), ey = cy - (p.y + t * d.y);
    return ex * ex + ey * ey;
  };
  best = std::min(
      {best, toSegment(ulo, vlo), toSegment(uhi, vlo), toSegment(uhi, vhi), toSegment(ulo, vhi)});
  return std::sqrt(best);
}

/// The distance between the boxes [alo, ahi] and [blo, bhi] (0 when they meet).
double boxDistance(glm::dvec2 alo, glm::dvec2 ahi, glm::dvec2 blo, glm::dvec2 bhi) {
  const double dx = std::max({0.0, blo.x - ahi.x, alo.x - bhi.x});
  const double dy = std::max({0.0, blo.y - ahi.y, alo.y - bhi.y});
  return length(dx, dy);
}

bool finiteRoad(const Road& road) {
  for (const Ring& ring : road.rings)
    for (const glm::dvec2& v : ring)
      if (!std::isfinite(v.x) || !std::isfinite(v.y)) return false;
  return true;
}

/// Calls f(lower, upper) for every edge of every ring (in no particular order).
template <class F>
void forEachEdge(const Road& road, F&& f) {
  for (const Ring& ring : road.rings) {
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++) {
      const glm::dvec2& a = ring[prev];
      const glm::dvec2& b = ring[i];
      a.y <= b.y ? f(a, b) : f(b, a);
    }
  }
}

/// The number of nodes RoadLocator::buildTree makes over `count` edges (halved until at most
/// kLeafEdges), so the tree is reserved exactly. O(nodes), a small part of the build.
std::size_t treeNodes(std::uint32_t count) {
  if (count <= kLeafEdges) return 1;
  return 1 + treeNodes(count / 2) + treeNodes(count - count / 2);
}

/// Whether the ring turns counter-clockwise: the exact turn at its lowest-leftmost vertex
/// (between the nearest distinct neighbours), or the sign of its area where that turn is
/// straight (a degenerate ring).
bool counterClockwise(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 3) return true;
  const auto less = [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  };
  std::size_t m = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (less(ring[i], ring[m])) m = i;
  std::size_t prev = (m + n - 1) % n, next = (m + 1) % n;
  for (std::size_t k = 0; k < n && ring[prev] == ring[m]; ++k) prev = (prev + n - 1) % n;
  for (std::size_t k = 0; k < n && ring[next] == ring[m]; ++k) next = (next + 1) % n;
  const int turn = orient(ring[prev], ring[m], ring[next]);
  if (turn != 0) return turn > 0;
  long double area = 0.0L;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    area += static_cast<long double>(ring[j].x) * ring[i].y -
            static_cast<long double>(ring[i].x) * ring[j].y;
  return area >= 0.0L;
}

}  // namespace

RoadLocator::RoadLocator(const Road& road) {
  if (!finiteRoad(road)) return;
  // Exactly one edge per vertex (no doubling's slack), in forEachEdge's order.
  points_.reserve(road.vertexCount());
  edgeBits_.reserve(road.vertexCount());
  ringStarts_.reserve(road.rings.size() + 1);
  for (std::size_t r = 0; r < road.rings.size(); ++r) {
    const Ring& ring = road.rings[r];
    ringStarts_.push_back(static_cast<std::uint32_t>(points_.size()));
    points_.insert(points_.end(), ring.begin(), ring.end());
    // The side the road lies on: left of each ring's own direction when the loop turns
    // counter-clockwise and the holes clockwise (a valid road).
    const bool left = counterClockwise(ring) == (r == 0);
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++)
      edgeBits_.push_back(static_cast<std::uint8_t>(
          ((ring[prev].y <= ring[i].y) == left ? kLeftIn : 0) | (i == 0 ? kFirstOfRing : 0)));
  }
  ringStarts_.push_back(static_cast<std::uint32_t>(points_.size()));
  if (points_.empty()) return;
  lo_ = hi_ = points_[0];
  for (const glm::dvec2& p : points_) {
    lo_ = glm::min(lo_, p);
    hi_ = glm::max(hi_, p);
  }
  // About one cell per edge, never more columns or rows than edges (a thin road stays O(n)).
  const double n = static_cast<double>(edgeCount());
  const double w = hi_.x - lo_.x, h = hi_.y - lo_.y;
  double cell = std::max(std::sqrt(w * h / n), std::max(w, h) / n);
  // A subnormal cell (a road of about 1e-308 and less) would have an infinite 1 / cell, and
  // infinitely many rows: one cell of 1 then.
  if (!(cell > 0.0) || !std::isfinite(cell) || !std::isfinite(1.0 / cell)) cell = 1.0;
  setGrid(cell);
  // Entries are counted in 32 bits: coarsen in the (pathological) case that they would overflow.
  while (countEntries() > std::numeric_limits<std::uint32_t>::max()) setGrid(cell *= 2.0);
  build();
  const double extent = std::max(hi_.x - lo_.x, hi_.y - lo_.y);
  const double far = std::max({std::abs(lo_.x), std::abs(lo_.y), std::abs(hi_.x), std::abs(hi_.y)});
  squares_ = extent > 1e-100 && far < 1e100;
  far_ = far;
  tree_.reserve(treeNodes(static_cast<std::uint32_t>(edgeCount())));
  buildTree(0, static_cast<std::uint32_t>(edgeCount()));
}

std::uint32_t RoadLocator::lastOfRing(std::uint32_t first) const {
  return *std::upper_bound(ringStarts_.begin(), ringStarts_.end(), first) - 1;
}

std::uint32_t RoadLocator::buildTree(std::uint32_t begin, std::uint32_t end) {
  const auto k = static_cast<std::uint32_t>(tree_.size());
  tree_.push_back({edge(begin).a, edge(begin).a, 0.0, begin, end, 0, 0});
  {
    const Edge first = edge(begin), last = edge(end - 1);
    double farthest = -1.0;
    for (std::uint8_t ends = 0; ends < 4; ++ends) {
      const glm::dvec2 d = (ends & 2 ? last.b : last.a) - (ends & 1 ? first.b : first.a);
      if (dot(d, d) > farthest) {
        farthest = dot(d, d);
        tree_[k].chordEnds = ends;
      }
    }
  }
  const auto [ca, cb] = chord(tree_[k]);
  // The distance to the chord is convex, so over an edge it is largest at an end: the ends'
  // distances bound the edges', and a child's chord ends' bound its chord's.
  if (end - begin <= kLeafEdges) {
    Node& leaf = tree_[k];
    for (std::uint32_t id = begin; id < end; ++id) {
      const Edge e = edge(id);
      leaf.lo = glm::min(leaf.lo, glm::min(e.a, e.b));
      leaf.hi = glm::max(leaf.hi, glm::max(e.a, e.b));
      leaf.deviation =
          std::max({leaf.deviation, segmentDistance(ca, cb, e.a), segmentDistance(ca, cb, e.b)});
    }
    return k;
  }
  const std::uint32_t mid = begin + (end - begin) / 2;
  buildTree(begin, mid);
  const std::uint32_t right = buildTree(mid, end);
  Node& node = tree_[k];
  node.right = right;
  node.lo = glm::min(tree_[k + 1].lo, tree_[right].lo);
  node.hi = glm::max(tree_[k + 1].hi, tree_[right].hi);
  for (const Node* child : {&tree_[k + 1], &tree_[right]}) {
    const auto [a, b] = chord(*child);
    node.deviation = std::max(
        node.deviation,
        child->deviation + std::max(segmentDistance(ca, cb, a), segmentDistance(ca, cb, b)));
  }
  return k;
}

std::size_t RoadLocator::column(double x) const {
  const double estimate = std::floor((x - lo_.x) * inv_);
  std::size_t j = static_cast<std::size_t>(std::clamp(estimate, 0.0, static_cast<double>(nx_ - 1)));
  while (j > 0 && x < xs_[j]) --j;
  while (j + 1 < nx_ && x > xs_[j + 1]) ++j;
  return j;
}

std::size_t RoadLocator::row(double y) const {
  const double estimate = std::floor((y - lo_.y) * inv_);
  std::size_t i = static_cast<std::size_t>(std::clamp(estimate, 0.0, static_cast<double>(ny_ - 1)));
  while (i > 0 && y < ys_[i]) --i;
  while (i + 1 < ny_ && y > ys_[i + 1]) ++i;
  return i;
}

void RoadLocator::setGrid(double cell) {
  const double w = hi_.x - lo_.x, h = hi_.y - lo_.y;
  cell_ = cell;
  inv_ = 1.0 / cell;
  nx_ = static_cast<std::size_t>(std::floor(w * inv_)) + 1;
  ny_ = static_cast<std::size_t>(std::floor(h * inv_)) + 1;
  const double scale =
      std::max({std::abs(lo_.x), std::abs(lo_.y), std::abs(hi_.x), std::abs(hi_.y), 1e-300});
  // Rounding in the clipped edge ends, cell indices and heights stays far below this margin;
  // the margin only adds candidates, which never changes a verdict.
  margin_ = 1e-9 * cell + 64.0 * std::numeric_limits<double>::epsilon() * scale;
  xs_.resize(nx_ + 1);
  ys_.resize(ny_ + 1);
  for (std::size_t j = 0; j <= nx_; ++j) xs_[j] = lo_.x + static_cast<double>(j) * cell;
  for (std::size_t i = 0; i <= ny_; ++i) ys_[i] = lo_.y + static_cast<double>(i) * cell;
  xs_[nx_] = std::max(xs_[nx_], hi_.x);
  ys_[ny_] = std::max(ys_[ny_], hi_.y);
  ymid_.resize(ny_);
  for (std::size_t i = 0; i < ny_; ++i) ymid_[i] = 0.5 * (ys_[i] + ys_[i + 1]);
}

// Calls f(cell index) for each cell the edge meets, grown by the margin, row by row.
template <class F>
void RoadLocator::forEachCell(const Edge& e, F&& f) const {
  const double m = margin_;
  const std::size_t i0 = row(e.a.y - m), i1 = row(e.b.y + m);
  for (std::size_t i = i0; i <= i1; ++i) {
    const double y0 = std::max(e.a.y, ys_[i] - m), y1 = std::min(e.b.y, ys_[i + 1] + m);
    if (y0 > y1) continue;
    // At the edge's own ends exactly (this also covers a horizontal edge), else interpolated.
    const auto xAt = [&](double y) {
      return e.a.x + (y - e.a.y) / (e.b.y - e.a.y) * (e.b.x - e.a.x);
    };
    const double xa = y0 == e.a.y ? e.a.x : xAt(y0), xb = y1 == e.b.y ? e.b.x : xAt(y1);
    const std::size_t j0 = column(std::min(xa, xb) - m), j1 = column(std::max(xa, xb) + m);
    for (std::size_t j = j0; j <= j1; ++j) f(i * nx_ + j);
  }
}

std::uint64_t RoadLocator::countEntries() const {
  std::uint64_t count = 0;
  for (std::uint32_t id = 0; id < edgeCount(); ++id)
    forEachCell(edge(id), [&](std::size_t) { ++count; });
  return count;
}

void RoadLocator::build() {
  const std::size_t cellCount = nx_ * ny_;
  std::vector<std::uint64_t> offsets(cellCount + 1, 0);
  for (std::uint32_t id = 0; id < edgeCount(); ++id)
    forEachCell(edge(id), [&](std::size_t c) { ++offsets[c + 1]; });
  for (std::size_t c = 0; c < cellCount; ++c) offsets[c + 1] += offsets[c];
  std::vector<std::uint32_t> ids(offsets[cellCount]);
  {
    std::vector<std::uint64_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t id = 0; id < edgeCount(); ++id)
      forEachCell(edge(id), [&](std::size_t c) { ids[fill[c]++] = id; });
  }
  cells_.assign(cellCount + 1, Cell{});
  base_.assign(cellCount + 1, 0);
  for (std::size_t c = 0; c <= cellCount; ++c)
    cells_[c].first = static_cast<std::uint32_t>(offsets[c]);

  // Scanline: N(r) at every reference point r = (xs_[j + 1], ymid_[i]). An edge crossing row i's
  // line counts for the cells j < k whose r lies strictly left of it; toggle a difference row.
  std::vector<std::vector<std::uint32_t>> rowEdges(ny_);
  for (std::uint32_t id = 0; id < edgeCount(); ++id) {
    const Edge e = edge(id);
    std::size_t i = row(e.a.y);
    while (i > 0 && ymid_[i - 1] >= e.a.y) --i;
    while (i < ny_ && ymid_[i] < e.a.y) ++i;
    for (; i < ny_ && ymid_[i] < e.b.y; ++i) rowEdges[i].push_back(id);
  }
  std::vector<std::uint8_t> diff(nx_ + 1);
  for (std::size_t i = 0; i < ny_; ++i) {
    std::fill(diff.begin(), diff.end(), std::uint8_t{0});
    const double y = ymid_[i];
    for (std::uint32_t id : rowEdges[i]) {
      const Edge e = edge(id);
      const auto left = [&](std::size_t j) { return orient(e.a, e.b, {xs_[j + 1], y}) > 0; };
      const double x = e.a.x + (y - e.a.y) / (e.b.y - e.a.y) * (e.b.x - e.a.x);
      const double estimate = std::floor((x - lo_.x) * inv_);
      std::size_t k = static_cast<std::size_t>(std::clamp(estimate, 0.0, static_cast<double>(nx_)));
      while (k > 0 && !left(k - 1)) --k;
      while (k < nx_ && left(k)) ++k;
      diff[0] ^= 1;
      diff[k] ^= 1;
    }
    std::vector<std::uint32_t>().swap(rowEdges[i]);
    std::uint8_t parity = 0;
    for (std::size_t j = 0; j < nx_; ++j) {
      parity ^= diff[j];
      base_[i * nx_ + j] = parity;
    }
  }

  lowY_.resize(ids.size());
  oddY_.clear();
  std::vector<double> scratch;
  for (std::size_t i = 0; i < ny_; ++i)
    for (std::size_t j = 0; j < nx_; ++j) finishCell(i, j, ids, scratch);
  cells_[cellCount].oddFirst = static_cast<std::uint32_t>(oddY_.size());
  ids_ = std::move(ids);
}

void RoadLocator::finishCell(std::size_t i, std::size_t j, std::vector<std::uint32_t>& ids,
                             std::vector<double>& right) {
  Cell& cell = cells_[i * nx_ + j];
  const std::uint32_t end = cells_[i * nx_ + j + 1].first;
  const glm::dvec2 r{xs_[j + 1], ymid_[i]};
  // Take out the cell's own edges' crossings at r, which the query adds back for p.
  right.clear();
  for (std::uint32_t k = cell.first; k < end; ++k) {
    const Edge e = edge(ids[k]);
    if (crosses(e.a, e.b, r)) base_[i * nx_ + j] ^= 1;
    if (e.a.x > r.x) right.push_back(e.a.y);
    if (e.b.x > r.x) right.push_back(e.b.y);
  }
  // Endpoints right of r with y in the query's band each flip the parity; only y matters, so
  // equal y values cancel in pairs (a vertex both of whose edges meet the cell among them).
  std::sort(right.begin(), right.end());
  cell.oddFirst = static_cast<std::uint32_t>(oddY_.size());
  for (std::size_t k = 0; k < right.size(); ++k) {
    if (k + 1 < right.size() && right[k] == right[k + 1]) {
      ++k;
    } else {
      oddY_.push_back(right[k]);
    }
  }
  // Tall edges first, scanned in full; short ones by lower y, so a query scans only those
  // whose y-range may hold its y.
  const double tall = 0.25 * cell_;
  const auto isTall = [&](std::uint32_t id) {
    const Edge e = edge(id);
    return e.b.y - e.a.y > tall;
  };
  const auto mid = std::partition(ids.begin() + cell.first, ids.begin() + end, isTall);
  std::sort(mid, ids.begin() + end,
            [&](std::uint32_t x, std::uint32_t y) { return edge(x).a.y < edge(y).a.y; });
  cell.shortFirst = static_cast<std::uint32_t>(mid - ids.begin());
  double height = 0.0;
  for (std::uint32_t k = cell.first; k < end; ++k) {
    const Edge e = edge(ids[k]);
    lowY_[k] = e.a.y;
    if (k >= cell.shortFirst) height = std::max(height, e.b.y - e.a.y);
  }
  cell.shortHeight = floatAtLeast(height + margin_);  // rounded up: still a bound
}

bool RoadLocator::onRoad(glm::dvec2 p) const {
  return where(p) != Where::Off;
}

RoadLocator::Where RoadLocator::where(glm::dvec2 p) const {
  if (!(p.x >= lo_.x && p.x <= hi_.x && p.y >= lo_.y && p.y <= hi_.y)) return Where::Off;
  const std::size_t j = column(p.x), i = row(p.y);
  const Cell& cell = cells_[i * nx_ + j];
  const Cell& next = cells_[i * nx_ + j + 1];
  const double bandLo = std::min(p.y, ymid_[i]), bandHi = std::max(p.y, ymid_[i]);
  bool inside = base_[i * nx_ + j] != 0;
  for (std::uint32_t k = cell.oddFirst; k < next.oddFirst; ++k)
    inside ^= oddY_[k] > bandLo && oddY_[k] <= bandHi;
  for (std::uint32_t k = cell.first; k < cell.shortFirst; ++k) {
    const Edge e = edge(ids_[k]);
    if (visit(e.a, e.b, p, inside)) return Where::Boundary;
  }
  // Short edges with lower y <= p.y, down to those too low to reach p.y.
  const double* begin = lowY_.data() + cell.shortFirst;
  const double* it = std::upper_bound(begin, lowY_.data() + next.first, p.y);
  const double stop = p.y - static_cast<double>(cell.shortHeight);
  while (it != begin && *--it >= stop) {
    const Edge e = edge(ids_[static_cast<std::size_t>(it - lowY_.data())]);
    if (visit(e.a, e.b, p, inside)) return Where::Boundary;
  }
  return inside ? Where::Inside : Where::Off;
}

namespace {

// Whether the closed segment ab meets the interior of the counter-clockwise quad q: no line
// through an edge of q or through ab weakly separates them (separating axes, exact).
bool meetsInterior(const glm::dvec2& a, const glm::dvec2& b, const Quad& q) {
  for (std::size_t i = 0; i < 4; ++i) {
    const glm::dvec2& u = q[i];
    const glm::dvec2& v = q[(i + 1) % 4];
    // A corner repeated by rounding makes an edge of no length, which lies on no line.
    if (u != v && orient(u, v, a) <= 0 && orient(u, v, b) <= 0) return false;
  }
  if (a != b) {
    int left = 0, right = 0;
    for (const glm::dvec2& c : q) {
      const int o = orient(a, b, c);
      left += o > 0;
      right += o < 0;
    }
    if (left == 0 || right == 0) return false;
  }
  return true;
}

// Whether p lies strictly inside the counter-clockwise quad q (left of every edge of length).
bool strictlyInside(const Quad& q, const glm::dvec2& p) {
  bool any = false;
  for (std::size_t i = 0; i < 4; ++i) {
    const glm::dvec2& u = q[i];
    const glm::dvec2& v = q[(i + 1) % 4];
    if (u == v) continue;
    if (orient(u, v, p) <= 0) return false;
    any = true;
  }
  return any;
}

// Whether closed segments ab and cd meet (exact).
bool segmentsMeet(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  const auto within = [](glm::dvec2 p, glm::dvec2 q, glm::dvec2 r) {  // r on line pq: in the box
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) ||
         (o3 == 0 && within(c, d, a)) || (o4 == 0 && within(c, d, b));
}

}  // namespace

bool RoadLocator::containsQuad(const Quad& q) const {
  const auto [lo, hi] = quadBounds(q);
  // A corner beyond the road's bounds is off it (and so is a NaN one; an empty locator's bounds
  // hold nothing).
  if (!(lo.x >= lo_.x && hi.x <= hi_.x && lo.y >= lo_.y && hi.y <= hi_.y)) return false;
  const double m = margin_;
  const std::size_t i0 = row(lo.y - m), i1 = row(hi.y + m);
  const std::size_t j0 = column(lo.x - m), j1 = column(hi.x + m);
  // No edge in the cells under the body's bounds (a row's cells are consecutive entries):
  // the body lies in one face, so one corner tells. Most bodies on a road are there.
  if (i1 - i0 < 16) {
    bool empty = true;
    for (std::size_t i = i0; i <= i1 && empty; ++i)
      empty = cells_[i * nx_ + j0].first == cells_[i * nx_ + j1 + 1].first;
    if (empty) return where(q[0]) == Where::Inside;
  }
  bool cornerInside = false;  // a corner strictly inside the road
  for (const glm::dvec2& c : q) {
    const Where w = where(c);
    if (w == Where::Off) return false;
    cornerInside = cornerInside || w == Where::Inside;
  }
  // A flat body (width 0, or rounded to a segment) has no interior: the segment between its
  // extreme corners is tested piece by piece.
  const auto less = [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  };
  glm::dvec2 first = q[0], last = q[0];
  for (const glm::dvec2& c : q) {
    if (less(c, first)) first = c;
    if (less(last, c)) last = c;
  }
  if (first == last) return true;  // a point, on the road
  if (std::all_of(q.begin(), q.end(),
                  [&](const glm::dvec2& c) { return orient(first, last, c) == 0; }))
    return segmentOnRoad(first, last);
  if ((i1 - i0 + 1) * (j1 - j0 + 1) <= kGridCells) {
    for (std::size_t i = i0; i <= i1; ++i) {
      for (std::size_t j = j0; j <= j1; ++j) {
        const std::size_t c = i * nx_ + j;
        for (std::uint32_t k = cells_[c].first; k < cells_[c + 1].first; ++k) {
          const Edge e = edge(ids_[k]);
          if (meetsInterior(e.a, e.b, q)) return false;
        }
      }
    }
  } else {
    // A body over many cells (a large car on a fine grid): the edge tree finds the few edges
    // under it without visiting every empty cell (its boxes are the edges' exact bounds).
    std::uint32_t stack[64];
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const std::uint32_t k = stack[--top];
      const Node& node = tree_[k];
      if (node.hi.x < lo.x || node.lo.x > hi.x || node.hi.y < lo.y || node.lo.y > hi.y) continue;
      if (node.right == 0) {
        for (std::uint32_t id = node.begin; id < node.end; ++id) {
          const Edge e = edge(id);
          if (meetsInterior(e.a, e.b, q)) return false;
        }
        continue;
      }
      stack[top++] = node.right;
      stack[top++] = k + 1;
    }
  }
  // The interior meets no boundary, so it is all on or all off the road: a corner strictly
  // inside says on. With every corner on the boundary (a body covering a hole exactly, or
  // inscribed in one) the side of the road a diagonal leaves its corner to tells: the open
  // diagonal q[s] -> q[s + 2] lies in the interior when both triangles beside it turn left.
  if (cornerInside) return true;
  for (std::size_t s = 0; s < 4; ++s) {
    const glm::dvec2 &a = q[s], &b = q[(s + 1) % 4], &c = q[(s + 2) % 4], &d = q[(s + 3) % 4];
    if (orient(a, b, c) > 0 && orient(c, d, a) > 0) {
      if (const std::optional<bool> on = toward(a, c)) return *on;
      break;
    }
  }
  // An invalid road (even-odd rule): a point inside the quad, where a double one exists.
  for (const glm::dvec2& p :
       {0.5 * (q[0] + q[2]), 0.5 * (q[1] + q[3]), 0.25 * (q[0] + q[1] + q[2] + q[3])}) {
    if (strictlyInside(q, p)) return onRoad(p);
  }
  return true;
}

std::optional<bool> RoadLocator::toward(glm::dvec2 p, glm::dvec2 q) const {
  // The edges holding p are in p's cell (the cells take every edge meeting them, with margin).
  const std::size_t c = row(p.y) * nx_ + column(p.x);
  int in = 0, out = 0;  // edges ending at p and starting at p, in the road's direction
  glm::dvec2 from = p, to = p;
  bool held = false, on = true;
  for (std::uint32_t k = cells_[c].first; k < cells_[c + 1].first; ++k) {
    const std::uint32_t id = ids_[k];
    const Edge e = edge(id);
    if (e.a == e.b || p.y < e.a.y || p.y > e.b.y || p.x < std::min(e.a.x, e.b.x) ||
        p.x > std::max(e.a.x, e.b.x) || orient(e.a, e.b, p) != 0)
      continue;
    const bool left = (edgeBits_[id] & kLeftIn) != 0;
    const glm::dvec2 s = left ? e.a : e.b, t = left ? e.b : e.a;  // road on the left
    if (p == t) {
      from = s;
      ++in;
    } else if (p == s) {
      to = t;
      ++out;
    } else {  // p inside the edge: the road is its left side, the edge itself included
      held = true;
      on = on && orient(s, t, q) >= 0;
    }
  }
  if (in != out || in > 1) return std::nullopt;  // rings meeting at p: not a valid road
  if (in == 1) {
    // The vertex from -> p -> to, the road on the left of both edges: within the wedge
    // between them (convex) or not beyond both (reflex); the edges themselves are road.
    // orient(from, p, q) is the side of p -> q against from -> p exactly (p is on that line).
    held = true;
    const int s1 = orient(from, p, q), s2 = orient(p, to, q);
    on = on && (orient(from, p, to) < 0 ? s1 >= 0 || s2 >= 0 : s1 >= 0 && s2 >= 0);
  }
  if (!held) return std::nullopt;
  return on;
}

bool RoadLocator::segmentOnRoad(glm::dvec2 a, glm::dvec2 b) const {
  // Where no edge crosses ab properly, the boundary meets ab only at its ends and at the road
  // vertices on it (and along edges lying on it), so each open piece between two of those
  // points is all inside, all outside, or on an edge: a piece from a point strictly inside
  // is inside; otherwise the side the piece leaves its first end to tells (exact, no point
  // of the piece is needed: its midpoint is no double in general).
  std::vector<glm::dvec2> stops{a, b};
  const glm::dvec2 lo = glm::min(a, b), hi = glm::max(a, b);
  const double m = margin_;
  const std::size_t i0 = row(lo.y - m), i1 = row(hi.y + m);
  const std::size_t j0 = column(lo.x - m), j1 = column(hi.x + m);
  const auto between = [&](const glm::dvec2& v) {
    return v != a && v != b && v.x >= lo.x && v.x <= hi.x && v.y >= lo.y && v.y <= hi.y &&
           orient(a, b, v) == 0;
  };
  for (std::size_t i = i0; i <= i1; ++i) {
    for (std::size_t j = j0; j <= j1; ++j) {
      const std::size_t c = i * nx_ + j;
      for (std::uint32_t k = cells_[c].first; k < cells_[c + 1].first; ++k) {
        const Edge e = edge(ids_[k]);
        const int oa = orient(e.a, e.b, a), ob = orient(e.a, e.b, b);
        if (oa * ob < 0 && orient(a, b, e.a) * orient(a, b, e.b) < 0) return false;
        if (between(e.a)) stops.push_back(e.a);
        if (between(e.b)) stops.push_back(e.b);
      }
    }
  }
  // Along a -> b (a is the lexicographically smaller end: the order of the points on it).
  std::sort(stops.begin(), stops.end(), [](const glm::dvec2& u, const glm::dvec2& v) {
    return u.x < v.x || (u.x == v.x && u.y < v.y);
  });
  stops.erase(std::unique(stops.begin(), stops.end()), stops.end());
  Where here = where(stops[0]);
  for (std::size_t s = 0; s + 1 < stops.size(); ++s) {
    const Where next = where(stops[s + 1]);
    if (here == Where::Off || next == Where::Off) return false;
    if (here != Where::Inside && next != Where::Inside) {
      std::optional<bool> on = toward(stops[s], stops[s + 1]);
      if (!on) on = onRoad(0.5 * (stops[s] + stops[s + 1]));  // an invalid road: near enough
      if (!*on) return false;
    }
    here = next;
  }
  return true;
}

RoadLocator::Nearest RoadLocator::nearestBoundary(const Quad& q, double cutoff) const {
  // Squared distances compare faster, but below ~1e-145 they underflow (ties where there are
  // none, a tiny cutoff squared to 0): such a search is made again with hypot.
  constexpr double kTiny = 1e-140;
  const Nearest fast = nearestBoundary(q, cutoff, squares_);
  if (squares_ && (fast.distance < kTiny || cutoff < kTiny))
    return nearestBoundary(q, cutoff, false);
  return fast;
}

RoadLocator::Nearest RoadLocator::nearestBoundary(const Quad& q, double cutoff,
                                                  bool squares) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (tree_.empty() || !(cutoff > 0.0)) return {inf, {0.0, 0.0}};
  Nearest best{cutoff, {0.0, 0.0}};
  bool found = false;
  // Copies, not a structured binding: clang 14 cannot capture bindings in the lambdas below.
  const std::array<glm::dvec2, 2> bounds = quadBounds(q);
  const glm::dvec2 lo = bounds[0], hi = bounds[1];
  // Within q: left of or on every side, and within its bounds (which is what keeps a point
  // out when q has no interior: on a flat body's line but beyond its ends).
  const auto inQuad = [&](glm::dvec2 p) {
    if (!(p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y)) return false;
    for (std::size_t s = 0; s < 4; ++s)
      if (orient(q[s], q[(s + 1) % 4], p) < 0) return false;
    return true;
  };
  // Lower bounds of the distance from q: from q's bounds (x and y), and from q's bounds in its
  // own frame (u along its first side, v across), which for a car's rectangle is the body
  // itself. A box or edge whose bound exceeds the best so far is skipped; the slack covers the
  // rounding of the projections (relative to the coordinates' size) and of the distances.
  glm::dvec2 ax = q[1] - q[0];
  const double side = length(ax.x, ax.y);
  ax = side > 0.0 && std::isfinite(side) ? ax / side : glm::dvec2(1.0, 0.0);
  const glm::dvec2 ay(-ax.y, ax.x);
  double umin = dot(q[0], ax), umax = umin, vmin = dot(q[0], ay), vmax = vmin, scale = 0.0;
  for (const glm::dvec2& c : q) {
    umin = std::min(umin, dot(c, ax));
    umax = std::max(umax, dot(c, ax));
    vmin = std::min(vmin, dot(c, ay));
    vmax = std::max(vmax, dot(c, ay));
    scale = std::max({scale, std::abs(c.x), std::abs(c.y)});
  }
  const double tolerance = 1e-13 * std::max(scale, far_);
  const bool frame = std::max(scale, far_) < 1e150;  // projections cannot overflow
  const auto gap = [](double lo1, double hi1, double lo2, double hi2) {
    return std::max({0.0, lo2 - hi1, lo1 - hi2});
  };
  const auto skip = [&](double bound) { return bound > best.distance * (1.0 + 1e-12) + tolerance; };
  // A lower bound of the distance from q to a node's edges: its box's distance, in x and y
  // and in q's frame, and its chord's in q's frame less its deviation.
  // (A bound that already skips the node is returned without the dearer ones.)
  const auto nodeBound = [&](const Node& node) {
    const double box = boxDistance(lo, hi, node.lo, node.hi);
    if (!frame || skip(box)) return box;
    const glm::dvec2 c = 0.5 * (node.lo + node.hi), h = 0.5 * (node.hi - node.lo);
    const double cu = dot(c, ax), ru = std::abs(ax.x) * h.x + std::abs(ax.y) * h.y;
    const double cv = dot(c, ay), rv = std::abs(ay.x) * h.x + std::abs(ay.y) * h.y;
    const double inFrame =
        length(gap(umin, umax, cu - ru, cu + ru), gap(vmin, vmax, cv - rv, cv + rv));
    if (skip(inFrame)) return inFrame;
    const auto [a, b] = chord(node);
    const double near = rectangleSegmentDistance(umin, umax, vmin, vmax, {dot(a, ax), dot(a, ay)},
                                                 {dot(b, ax), dot(b, ay)}) -
                        node.deviation;
    return std::max({box, inFrame, near});
  };
  const auto edgeFarther = [&](const glm::dvec2& a, const glm::dvec2& b) {
    if (!frame) return false;
    const double au = dot(a, ax), bu = dot(b, ax), av = dot(a, ay), bv = dot(b, ay);
    return skip(length(gap(umin, umax, std::min(au, bu), std::max(au, bu)),
                       gap(vmin, vmax, std::min(av, bv), std::max(av, bv))));
  };
  // Candidates compare by squared distance where squares neither overflow nor underflow.
  const auto measure = [&](glm::dvec2 a, glm::dvec2 b) {
    const double dx = a.x - b.x, dy = a.y - b.y;
    return squares ? dx * dx + dy * dy : std::hypot(dx, dy);
  };
  double bestMeasure = squares ? cutoff * cutoff : cutoff;
  const auto take = [&](glm::dvec2 from, glm::dvec2 to) {
    const double m = measure(from, to);
    if (!(m < bestMeasure)) return;
    bestMeasure = m;
    best = {length(to.x - from.x, to.y - from.y), to};
    found = true;
  };
  const auto consider = [&](const Edge& e) {
    const glm::dvec2 elo = glm::min(e.a, e.b), ehi = glm::max(e.a, e.b);
    if (skip(boxDistance(lo, hi, elo, ehi)) || edgeFarther(e.a, e.b)) return;
    // The boundary meets q: distance 0, at an end of the edge inside q or where it crosses.
    // Only an edge whose box meets q's can.
    const bool boxesMeet = elo.x <= hi.x && lo.x <= ehi.x && elo.y <= hi.y && lo.y <= ehi.y;
    if (boxesMeet && (inQuad(e.a) || inQuad(e.b))) {
      best = {0.0, inQuad(e.a) ? e.a : e.b};
      found = true;
      return;
    }
    for (std::size_t s = 0; boxesMeet && s < 4; ++s) {
      const glm::dvec2 u = q[s], v = q[(s + 1) % 4];
      if (segmentsMeet(u, v, e.a, e.b)) {
        const glm::dvec2 d = e.b - e.a, w = v - u;
        const double den = d.x * w.y - d.y * w.x;
        glm::dvec2 at = e.a;
        if (orient(u, v, e.a) != 0 || orient(u, v, e.b) != 0) {  // a crossing: where
          const double t = ((u - e.a).x * w.y - (u - e.a).y * w.x) / den;
          at = e.a + std::clamp(t, 0.0, 1.0) * d;
        } else {  // collinear, overlapping: an end of one lying on the other
          const auto on = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
            return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
                   std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
          };
          at = on(u, v, e.a) ? e.a : on(u, v, e.b) ? e.b : on(e.a, e.b, u) ? u : v;
        }
        best = {0.0, at};
        found = true;
        return;
      }
    }
    for (std::size_t s = 0; s < 4; ++s) {
      const glm::dvec2 u = q[s], v = q[(s + 1) % 4];
      take(u, nearestOnSegment(e.a, e.b, u));
      take(nearestOnSegment(u, v, e.a), e.a);
      take(nearestOnSegment(u, v, e.b), e.b);
    }
  };
  // Depth-first, the child of the lesser bound first; a balanced tree of < 2^32 edges is < 64
  // deep (so the stack holds < 128 nodes).
  struct Entry {
    std::uint32_t node;
    double bound;
  };
  Entry stack[128];
  std::size_t top = 0;
  stack[top++] = {0, nodeBound(tree_[0])};
  while (top > 0 && best.distance > 0.0) {
    const Entry entry = stack[--top];
    if (skip(entry.bound)) continue;
    const Node& node = tree_[entry.node];
    if (node.right == 0) {
      for (std::uint32_t e = node.begin; e < node.end && best.distance > 0.0; ++e)
        consider(edge(e));
      continue;
    }
    const Entry a{entry.node + 1, nodeBound(tree_[entry.node + 1])};
    const Entry b{node.right, nodeBound(tree_[node.right])};
    const bool aFirst = a.bound <= b.bound;
    stack[top++] = aFirst ? b : a;
    stack[top++] = aFirst ? a : b;
  }
  if (!found) return {inf, {0.0, 0.0}};
  return best;
}

bool onRoad(const Road& road, glm::dvec2 p) {
  if (!finiteRoad(road) || !std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  bool inside = false, boundary = false;
  forEachEdge(road, [&](const glm::dvec2& a, const glm::dvec2& b) {
    boundary = boundary || visit(a, b, p, inside);
  });
  return boundary || inside;
}

}  // namespace roadloop::geometry
