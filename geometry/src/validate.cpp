// Validity by exact predicates (CGAL's Epick filtered orientation). Candidate edge pairs come
// from sweep and prune over the edges' x extents (most roads: about linear when few extents
// overlap); where it would give up (long edges side by side), a Shamos-Hoey sweep flags the
// edges that meet others and a uniform grid over those (segment_grid.hpp) finds their
// candidates. Every candidate is then decided exactly (validate_paths.hpp picks a path).
#include "roadloop/geometry/validate.hpp"

#include "area_sum.hpp"
#include "predicates.hpp"
#include "segment_grid.hpp"
#include "validate_paths.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <set>
#include <string>
#include <tuple>

namespace roadloop::geometry {

std::string_view kindName(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::NonFinite:
      return "non_finite";
    case ProblemKind::TooFewVertices:
      return "too_few_vertices";
    case ProblemKind::DuplicateVertex:
      return "duplicate_vertex";
    case ProblemKind::SelfIntersection:
      return "self_intersection";
    case ProblemKind::HoleOutside:
      return "hole_outside";
    case ProblemKind::HoleCrossesLoop:
      return "hole_crosses_loop";
    case ProblemKind::HolesIntersect:
      return "holes_intersect";
    case ProblemKind::DisconnectedInterior:
      return "disconnected_interior";
  }
  return "unknown";
}

namespace detail {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = K::Point_2;

namespace {

/// The cases the static filter cannot certify, decided by CGAL's exact filtered predicate.
[[gnu::noinline]] int orientExact(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return static_cast<int>(CGAL::orientation(P2(a.x, a.y), P2(b.x, b.y), P2(c.x, c.y)));
}

/// orient() with its filter inlined into the callers in this file (the sweep's comparisons
/// and meet() spend most of their time here).
[[gnu::always_inline]] inline int orientFast(const glm::dvec2& a, const glm::dvec2& b,
                                             const glm::dvec2& c) {
  // A point equal to another is collinear, and no filter can certify an exact zero.
  if (a == b || a == c || b == c) return 0;
  constexpr double kEps = 1.1102230246251565e-16;  // 2^-53
  constexpr double kBound = (3.0 + 16.0 * kEps) * kEps;
  const double left = (b.x - a.x) * (c.y - a.y);
  const double right = (b.y - a.y) * (c.x - a.x);
  const double det = left - right;
  const double sum = std::abs(left) + std::abs(right);
  if (sum > 1e-280 && sum < 1e300 && std::abs(det) > kBound * sum) return det > 0 ? 1 : -1;
  return orientExact(a, b, c);
}

}  // namespace

/// Exact orientation of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear.
/// Shewchuk's static filter decides almost every call in double arithmetic; the rest (near
/// collinear, or products near overflow or underflow) go to CGAL's exact filtered predicate.
int orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return orientFast(a, b, c);
}

/// Exact classification of segments ab and cd (both non-degenerate).
Meeting meet(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
  const int o1 = orientFast(a, b, c), o2 = orientFast(a, b, d);
  if (o1 == 0 && o2 == 0) {
    // Collinear: compare the lexicographic intervals along the common line.
    glm::dvec2 lo1 = a, hi1 = b, lo2 = c, hi2 = d;
    if (lexLess(hi1, lo1)) std::swap(lo1, hi1);
    if (lexLess(hi2, lo2)) std::swap(lo2, hi2);
    const glm::dvec2 lo = lexLess(lo1, lo2) ? lo2 : lo1;
    const glm::dvec2 hi = lexLess(hi1, hi2) ? hi1 : hi2;
    if (lexLess(lo, hi)) return {Contact::Overlap, lo};
    if (lo == hi) return {Contact::Touch, lo};
    return {};
  }
  const int o3 = orientFast(c, d, a), o4 = orientFast(c, d, b);
  if (o1 * o2 > 0 || o3 * o4 > 0) return {};
  if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) {
    // Proper crossing; the reported point is a rounded construction.
    const glm::dvec2 r = b - a, s = d - c, e = c - a;
    double t = (e.x * s.y - e.y * s.x) / (r.x * s.y - r.y * s.x);
    if (!std::isfinite(t)) {
      // The products over- or underflowed (coordinates near 1e300 or 1e-300): the same in a
      // frame scaled by a power of two, where they are near 1.
      const double big = std::max({std::abs(r.x), std::abs(r.y), std::abs(s.x), std::abs(s.y),
                                   std::abs(e.x), std::abs(e.y)});
      const double k = big > 0.0 && std::isfinite(big)
                           ? std::ldexp(1.0, std::clamp(-std::ilogb(big), -1020, 1020))
                           : 1.0;
      const glm::dvec2 rs = r * k, ss = s * k, es = e * k;
      t = (es.x * ss.y - es.y * ss.x) / (rs.x * ss.y - rs.y * ss.x);
      if (!std::isfinite(t)) t = 0.5;
    }
    const glm::dvec2 p = a + std::clamp(t, 0.0, 1.0) * r;
    // Differences beyond the double range (r infinite): a point between the segments' ends.
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return {Contact::Cross, 0.5 * a + 0.5 * b};
    return {Contact::Cross, p};
  }
  if (o1 == 0) return {Contact::Touch, c};
  if (o2 == 0) return {Contact::Touch, d};
  if (o3 == 0) return {Contact::Touch, a};
  return {Contact::Touch, b};
}

Orientation simpleRingOrientation(const Ring& ring) {
  const std::size_t n = ring.size();
  const std::size_t m =
      static_cast<std::size_t>(std::min_element(ring.begin(), ring.end(), lexLess) - ring.begin());
  const int o = orient(ring[(m + n - 1) % n], ring[m], ring[(m + 1) % n]);
  return o > 0 ? Orientation::CounterClockwise : Orientation::Clockwise;
}

}  // namespace detail

namespace {

using detail::Contact;
using detail::lexLess;
using detail::meet;
using detail::Meeting;

[[gnu::always_inline]] inline int orient(const glm::dvec2& a, const glm::dvec2& b,
                                         const glm::dvec2& c) {
  return detail::orientFast(a, b, c);
}

std::string pointText(const glm::dvec2& p) {
  return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
}

std::string ringName(int ring) {
  return ring == 0 ? std::string("the loop") : "hole " + std::to_string(ring - 1);
}

/// Whether q lies strictly inside the angular sector swept counter-clockwise from ray v->a1 to
/// ray v->a2. Precondition: q is on neither ray.
bool inSector(const glm::dvec2& v, const glm::dvec2& a1, const glm::dvec2& a2,
              const glm::dvec2& q) {
  const int turn = orient(v, a1, a2);
  const int s1 = orient(v, a1, q), s2 = orient(v, a2, q);
  if (turn > 0) return s1 > 0 && s2 < 0;
  if (turn < 0) return s1 > 0 || s2 < 0;
  return s1 > 0;  // a straight angle: the half-plane left of v->a1
}

/// Exact point-in-ring by crossing number: +1 inside, 0 on the boundary, -1 outside.
int locate(const Ring& ring, const glm::dvec2& p) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2& a = ring[i];
    const glm::dvec2& b = ring[(i + 1) % n];
    if (a == p) return 0;
    const bool aAbove = a.y > p.y, bAbove = b.y > p.y;
    if (aAbove == bAbove) {
      // A horizontal edge through p, or one above/below it: only the first can hold p.
      if (a.y == p.y && b.y == p.y && ((a.x <= p.x && p.x <= b.x) || (b.x <= p.x && p.x <= a.x)))
        return 0;
      continue;
    }
    const int o = orient(a, b, p);
    if (o == 0) return 0;
    if ((b.y > a.y) == (o > 0)) inside = !inside;
  }
  return inside ? 1 : -1;
}

struct Edge {
  int ring = 0;
  int index = 0;  // edge i of its ring: vertex i to vertex i+1 mod n
};

struct VertexRef {
  glm::dvec2 p;
  int ring = 0;
  int index = 0;
};

struct Touch {
  int ringA = 0, ringB = 0;
  glm::dvec2 point{0.0, 0.0};
};

/// A sweep segment: endpoints in lexicographic order.
struct SweepKey {
  glm::dvec2 left{0.0, 0.0}, right{0.0, 0.0};
  std::uint32_t id = ~std::uint32_t{0};  // global edge id
  std::uint32_t ring = 0;
};

/// Whether a lies below b where both are active; sets `clash` when they touch there (the
/// later-starting one's left end lies on the other's line), which the caller treats as a
/// meeting. Exact for segments that do not cross left of the sweep line.
inline bool sweepBelow(const SweepKey& a, const SweepKey& b, bool& clash) {
  int o;
  if (a.left == b.left) {
    o = orient(a.left, b.right, a.right);  // > 0: a turns left of b, above it
  } else if (lexLess(b.left, a.left)) {
    o = orient(b.left, b.right, a.left);
  } else {
    o = -orient(a.left, a.right, b.left);
  }
  if (o == 0) clash = true;
  return o < 0;
}

/// The sweep's status: active segments bottom to top, in blocks of at most kBlock keys so a
/// search touches a few cache lines (a std::set of 10^5 nodes was memory-bound). Each active
/// id knows its block (by a tag that stays with the block while blocks come and go), so an
/// erase finds its key without a search by the order.
class SweepOrder {
 public:
  /// For edge ids below `ids`.
  explicit SweepOrder(std::size_t ids) : tagOf_(ids, kNone) {}

  /// Inserts k; lo and hi get its neighbours below and above (~0 for none). Returns false,
  /// inserting nothing, when k touches an active segment (its id in `clash`).
  bool insert(const SweepKey& k, SweepKey& lo, SweepKey& hi, std::uint32_t& clash) {
    if (blocks_.empty()) {
      insertBlock(0);
      blocks_[0].push_back(k);
      tagOf_[k.id] = tags_[0];
      return true;
    }
    bool touched = false;
    std::size_t b = blockOf(k, touched, &clash);
    std::vector<SweepKey>& blk = blocks_[b];
    std::size_t pos = 0, n = blk.size();
    while (n > 0) {  // upper bound within the block
      const std::size_t half = n / 2;
      const SweepKey& other = blk[pos + half];
      bool t = false;
      const bool below = sweepBelow(k, other, t);
      if (t && !touched) {
        touched = true;
        clash = other.id;
      }
      if (!below) {
        pos += half + 1;
        n -= half + 1;
      } else {
        n = half;
      }
    }
    if (touched) return false;
    blk.insert(blk.begin() + static_cast<std::ptrdiff_t>(pos), k);
    tagOf_[k.id] = tags_[b];
    neighbours(b, pos, lo, hi);
    if (blk.size() > kBlock) split(b);
    return true;
  }

  /// Removes the active key with k's id; lo and hi get the keys that were below and above it.
  /// Returns false when no active key has that id.
  bool erase(const SweepKey& k, SweepKey& lo, SweepKey& hi) {
    if (k.id >= tagOf_.size() || tagOf_[k.id] == kNone) return false;
    const std::size_t b = posOf_[tagOf_[k.id]];
    std::vector<SweepKey>& blk = blocks_[b];
    for (std::size_t pos = 0; pos < blk.size(); ++pos) {
      if (blk[pos].id != k.id) continue;
      neighbours(b, pos, lo, hi);
      blk.erase(blk.begin() + static_cast<std::ptrdiff_t>(pos));
      tagOf_[k.id] = kNone;
      if (blk.empty()) eraseBlock(b);
      return true;
    }
    return false;  // never: an id's tag is its block's
  }

  static constexpr std::size_t kBlock = 64;

  /// Whether a key with this id is active.
  bool has(std::uint32_t id) const { return id < tagOf_.size() && tagOf_[id] != kNone; }

  /// The active key with this id.
  SweepKey keyOf(std::uint32_t id) const {
    if (id >= tagOf_.size() || tagOf_[id] == kNone) return {};
    for (const SweepKey& k : blocks_[posOf_[tagOf_[id]]])
      if (k.id == id) return k;
    return {};
  }

 private:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};

  /// The block whose first key is the last one not above k.
  std::size_t blockOf(const SweepKey& k, bool& touched, std::uint32_t* clash) const {
    std::size_t lo = 0, n = blocks_.size();
    while (n > 0) {
      const std::size_t half = n / 2;
      const SweepKey& first = blocks_[lo + half].front();
      bool t = false;
      const bool below = first.id != k.id && sweepBelow(k, first, t);
      if (t && clash && !touched) {
        touched = true;
        *clash = first.id;
      }
      if (!below) {
        lo += half + 1;
        n -= half + 1;
      } else {
        n = half;
      }
    }
    return lo > 0 ? lo - 1 : 0;
  }

  void neighbours(std::size_t b, std::size_t pos, SweepKey& lo, SweepKey& hi) const {
    const std::vector<SweepKey>& blk = blocks_[b];
    lo = pos > 0 ? blk[pos - 1] : (b > 0 ? blocks_[b - 1].back() : SweepKey{});
    hi = pos + 1 < blk.size() ? blk[pos + 1]
                              : (b + 1 < blocks_.size() ? blocks_[b + 1].front() : SweepKey{});
  }

  void split(std::size_t b) {
    insertBlock(b + 1);
    std::vector<SweepKey>& lower = blocks_[b];
    std::vector<SweepKey>& upper = blocks_[b + 1];
    upper.assign(lower.begin() + kBlock / 2, lower.end());
    lower.resize(kBlock / 2);
    for (const SweepKey& k : upper) tagOf_[k.id] = tags_[b + 1];
  }

  /// A new empty block at position b, with a free tag.
  void insertBlock(std::size_t b) {
    std::uint32_t tag;
    if (!freeTags_.empty()) {
      tag = freeTags_.back();
      freeTags_.pop_back();
    } else {
      tag = static_cast<std::uint32_t>(posOf_.size());
      posOf_.push_back(0);
    }
    blocks_.emplace(blocks_.begin() + static_cast<std::ptrdiff_t>(b));
    tags_.insert(tags_.begin() + static_cast<std::ptrdiff_t>(b), tag);
    renumber(b);
  }

  void eraseBlock(std::size_t b) {
    freeTags_.push_back(tags_[b]);
    blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(b));
    tags_.erase(tags_.begin() + static_cast<std::ptrdiff_t>(b));
    renumber(b);
  }

  /// The positions of the blocks from b on, by their tags.
  void renumber(std::size_t b) {
    for (std::size_t j = b; j < tags_.size(); ++j) posOf_[tags_[j]] = static_cast<std::uint32_t>(j);
  }

  std::vector<std::vector<SweepKey>> blocks_;
  std::vector<std::uint32_t> tags_;      // by position: the block's tag
  std::vector<std::uint32_t> posOf_;     // by tag: the block's position
  std::vector<std::uint32_t> freeTags_;  // tags of blocks erased
  std::vector<std::uint32_t> tagOf_;     // by edge id: its block's tag while active, else kNone
};

struct Hit {
  ProblemKind kind;
  Edge e, f;
  glm::dvec2 point;
};

/// A monotone chain (GEOS's idea): edges first..last of a ring along which x and y each never
/// reverse, so the box of any run of its edges is the box of that run's two end vertices.
struct Chain {
  double x0, y0, x1, y1;  // the box of the whole chain
  int ring, first, last;  // edges first..last (edge i: vertex i to vertex i + 1 mod n)
};

/// The edges active in the sweep-and-prune pass, as columns (the scan over them compares
/// whole columns without branches): each one's x extent's end, y extent and edge.
struct PruneActive {
  std::vector<double> xmax, ymin, ymax;
  std::vector<Edge> edge;
  std::vector<std::uint32_t> hits;  // positions of the edges a new edge's box meets

  std::size_t size() const { return xmax.size(); }
  void clear() { xmax.clear(), ymin.clear(), ymax.clear(), edge.clear(); }
  void push(double x1, double y0, double y1, const Edge& e) {
    xmax.push_back(x1), ymin.push_back(y0), ymax.push_back(y1), edge.push_back(e);
  }
  void resize(std::size_t n) { xmax.resize(n), ymin.resize(n), ymax.resize(n), edge.resize(n); }
  /// The edges whose box meets [x, +inf) x [y0, y1] (their positions into `hits`), and
  /// forgets those left behind, ending before x (every later edge starts at x or right of it).
  void scan(double x, double y0, double y1) {
    const std::size_t n = size();
    hits.resize(n);
    std::size_t kept = 0, found = 0;
    double* xs = xmax.data();
    double* lo = ymin.data();
    double* hi = ymax.data();
    Edge* es = edge.data();
    std::uint32_t* out = hits.data();
    for (std::size_t k = 0; k < n; ++k) {
      const double a = xs[k], b = lo[k], c = hi[k];
      const Edge e = es[k];
      const bool keep = a >= x;
      xs[kept] = a, lo[kept] = b, hi[kept] = c, es[kept] = e;
      out[found] = static_cast<std::uint32_t>(kept);
      found += keep & (c >= y0) & (y1 >= b);
      kept += keep;
    }
    resize(kept);
    hits.resize(found);
  }
};

/// Buffers reused by every validate() on this thread, so a call on a small road allocates
/// nothing beyond its result (validate runs on several threads at once in a batch).
struct Scratch {
  std::vector<VertexRef> sorted, merged;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> radixKeys, radixOther;
  std::vector<std::size_t> runs, nextRuns;
  std::vector<int> ringBase;
  std::vector<char> usable, outside, crossing;
  std::vector<int> distinct;
  std::vector<Hit> hits;
  std::vector<Touch> touches;
  PruneActive active;
  std::vector<std::pair<int, int>> seenAtPoint;
  std::vector<int> parent, ringsHere;
  std::vector<Chain> chains;
  std::vector<std::uint32_t> chainOrder, chainActive;

  /// Frees the buffers a large road grew (a 10^6-vertex road leaves ~50 MB), so a thread
  /// keeps only what roads up to ~2.5 * 10^5 vertices need (at most ~20 MB, about 5 MB at
  /// 10^5): this VM pays ~10 us per fresh 4 KiB page, and a 10^5-vertex road faulting its
  /// buffers in anew on every call took 32 ms instead of 6.
  void trim() {
    auto one = [](auto& v) {
      if (v.capacity() > kKeep) std::remove_reference_t<decltype(v)>().swap(v);
    };
    one(sorted), one(merged), one(runs), one(nextRuns), one(ringBase), one(usable);
    one(outside), one(crossing), one(distinct), one(hits), one(touches), one(active.xmax);
    one(active.ymin), one(active.ymax), one(active.edge), one(active.hits);
    one(seenAtPoint), one(parent), one(ringsHere), one(chains), one(chainOrder);
    one(chainActive), one(radixKeys), one(radixOther);
  }
  static constexpr std::size_t kKeep = std::size_t{1} << 18;  // elements
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

class Checker {
 public:
  Checker(const Road& road, Validation& out, detail::PairSearch search, std::size_t maxProblems)
      : road_(road), out_(out), search_(search), maxProblems_(maxProblems) {
    sorted_.clear();
    ringBase_.clear();
    hits_.clear();
    touches_.clear();
  }

  /// Only the chains' fast path (PairSearch::Chains): whether it proves no edges meet.
  bool chainsOnly() {
    const int ringCount = static_cast<int>(road_.rings.size());
    usable_.assign(ringCount, true);
    crossing_.assign(ringCount, false);
    return tryChains();
  }

  void run() {
    const int ringCount = static_cast<int>(road_.rings.size());
    usable_.assign(ringCount, true);
    crossing_.assign(ringCount, false);
    // The chains read each ring once and check it finite as they go; where they do not
    // prove the road simple, everything is checked from the start.
    if (tryChains()) {
      // No two edges meet but neighbours at their shared vertex: no repeated vertex, no
      // crossing, no touch. Only where the holes lie is left to decide.
      checkContainment();
      return;
    }
    for (int r = 0; r < ringCount; ++r) checkFinite(r);
    sortVertices();
    checkEdges();
    if (enough_) return;  // maxProblems reached: the verdict is known, the rest is not needed
    checkContainment();
    checkConnectivity();
  }

 private:
  void add(ProblemKind kind, std::vector<int> rings, std::vector<int> indices, glm::dvec2 point,
           std::string message) {
    out_.problems.push_back(
        {kind, std::move(rings), std::move(indices), point, std::move(message)});
  }

  const Ring& ring(int r) const { return road_.rings[r]; }
  int size(int r) const { return static_cast<int>(road_.rings[r].size()); }
  const glm::dvec2& vertex(int r, int i) const { return road_.rings[r][i]; }
  const glm::dvec2& edgeStart(const Edge& e) const { return vertex(e.ring, e.index); }
  const glm::dvec2& edgeEnd(const Edge& e) const {
    return vertex(e.ring, e.index + 1 == size(e.ring) ? 0 : e.index + 1);
  }

  /// Non-finite coordinates of ring r make it unusable for every later check.
  void checkFinite(int r) {
    const Ring& pts = ring(r);
    // One branch-free pass first (almost every ring is finite), then the reports.
    bool finite = true;
    constexpr double kMax = std::numeric_limits<double>::max();
    for (const glm::dvec2& p : pts) {
      finite &= std::abs(p.x) <= kMax;
      finite &= std::abs(p.y) <= kMax;
    }
    if (finite) return;
    for (int i = 0; i < size(r); ++i) {
      if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y)) {
        add(ProblemKind::NonFinite, {r}, {i}, {0.0, 0.0},
            "vertex " + std::to_string(i) + " of " + ringName(r) + " has a non-finite coordinate");
        usable_[r] = false;
      }
    }
  }

  /// The fast path for simple roads: whether monotone chains prove that no two edges meet but
  /// neighbours at their shared vertex (then no edge check has anything to report). False
  /// when they find any other contact, or when the road does not suit them (a non-finite or
  /// short ring, jagged rings of short chains, many chains side by side): the pair searches
  /// below then decide and report everything. Nothing of this is kept.
  bool tryChains() {
    const bool forced = search_ == detail::PairSearch::Chains;
    if (!forced && search_ != detail::PairSearch::Auto) return false;
    if (road_.rings.empty()) return false;
    std::size_t vertices = 0;
    for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r) {
      if (size(r) < 3) return false;
      vertices += ring(r).size();
    }
    if (!forced && vertices < kChainMinVertices) return false;
    const std::size_t maxChains = forced ? vertices : vertices / kChainMinLength + 4;
    if (!buildChains(maxChains)) return false;
    proven_ = chainsMeetNowhere(forced ? ~std::size_t{0} : kChainWorkPerEdge * vertices + 4096);
    return proven_;
  }

  /// Cuts every ring into maximal chains monotone in x and in y. False at a zero-length edge
  /// (a repeated vertex) or past `maxChains` chains.
  bool buildChains(std::size_t maxChains) {
    std::vector<Chain>& chains = scratch_.chains;
    chains.clear();
    constexpr double kMax = std::numeric_limits<double>::max();
    for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r) {
      const Ring& pts = ring(r);
      const int n = size(r);
      int first = 0, sx = 0, sy = 0;  // the chain's directions so far (0: not yet known)
      int lowest = 0;                 // the loop's lexicographically smallest vertex
      bool finite = true;
      for (int i = 0; i < n; ++i) {
        const glm::dvec2& a = pts[i];
        const glm::dvec2& b = pts[i + 1 == n ? 0 : i + 1];
        finite &= std::abs(a.x) <= kMax;
        finite &= std::abs(a.y) <= kMax;
        if (r == 0 && lexLess(a, pts[lowest])) lowest = i;
        const int dx = (b.x > a.x) - (b.x < a.x), dy = (b.y > a.y) - (b.y < a.y);
        if ((dx | dy) == 0) return false;
        if ((dx != 0 && sx != 0 && dx != sx) || (dy != 0 && sy != 0 && dy != sy)) {
          if (!pushChain(r, first, i - 1, maxChains)) return false;
          first = i, sx = dx, sy = dy;
        } else {
          sx = sx != 0 ? sx : dx;
          sy = sy != 0 ? sy : dy;
        }
      }
      if (!finite || !pushChain(r, first, n - 1, maxChains)) return false;
      if (r == 0) {
        // A simple ring turns at its smallest vertex the way it runs (what validate() reports,
        // simpleRingOrientation's vertex: no other vertex is equal to it here).
        const int o = orient(pts[lowest == 0 ? n - 1 : lowest - 1], pts[lowest],
                             pts[lowest + 1 == n ? 0 : lowest + 1]);
        loopOrientation_ = o > 0 ? Orientation::CounterClockwise : Orientation::Clockwise;
      }
    }
    return true;
  }

 public:
  /// The loop's orientation where the chains proved the road simple (else unset).
  std::optional<Orientation> loopOrientation() const {
    return proven_ ? loopOrientation_ : std::nullopt;
  }

 private:
  bool pushChain(int r, int first, int last, std::size_t maxChains) {
    std::vector<Chain>& chains = scratch_.chains;
    if (chains.size() >= maxChains) return false;
    const glm::dvec2& a = vertex(r, first);
    const glm::dvec2& b = vertex(r, last + 1 == size(r) ? 0 : last + 1);
    chains.push_back({std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x),
                      std::max(a.y, b.y), r, first, last});
    return true;
  }

  /// Whether no two edges of different chains meet, but neighbours at their shared vertex
  /// (edges of one chain cannot: x and y only advance along it and no edge has length 0).
  /// Chains are paired by a sweep and prune over their x extents; each pair whose boxes meet
  /// is halved while its halves' boxes meet, down to single edges, decided exactly. False at
  /// the first other contact, or past `budget` box comparisons.
  bool chainsMeetNowhere(std::size_t budget) {
    const std::vector<Chain>& chains = scratch_.chains;
    std::vector<std::uint32_t>& order = scratch_.chainOrder;
    std::vector<std::uint32_t>& active = scratch_.chainActive;
    order.resize(chains.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return chains[a].x0 < chains[b].x0; });
    active.clear();
    work_ = 0;
    budget_ = budget;
    for (const std::uint32_t k : order) {
      const Chain& c = chains[k];
      std::size_t kept = 0;
      for (const std::uint32_t a : active) {
        const Chain& o = chains[a];
        if (o.x1 < c.x0) continue;  // ends before every later chain starts
        active[kept++] = a;
        if (o.y1 < c.y0 || c.y1 < o.y0) continue;
        if (!chainsApart(o, o.first, o.last, c, c.first, c.last)) return false;
      }
      active.resize(kept);
      work_ += kept + 1;
      if (work_ > budget_) return false;
      active.push_back(k);
    }
    return true;
  }

  /// Edges s..e of chain c (their box is the box of their end vertices) against edges t..f
  /// of chain d, whose whole boxes meet: false if two of them meet otherwise than as
  /// neighbours at their shared vertex, or past the budget.
  bool chainsApart(const Chain& c, int s, int e, const Chain& d, int t, int f) {
    const Ring& pc = ring(c.ring);
    const Ring& pd = ring(d.ring);
    const int nc = size(c.ring), nd = size(d.ring);
    const glm::dvec2 &a0 = pc[s], &a1 = pc[e + 1 == nc ? 0 : e + 1];
    const glm::dvec2 &b0 = pd[t], &b1 = pd[f + 1 == nd ? 0 : f + 1];
    if (std::max(a0.x, a1.x) < std::min(b0.x, b1.x) ||
        std::max(b0.x, b1.x) < std::min(a0.x, a1.x) ||
        std::max(a0.y, a1.y) < std::min(b0.y, b1.y) || std::max(b0.y, b1.y) < std::min(a0.y, a1.y))
      return true;
    if (++work_ > budget_) return false;
    if (s == e && t == f) {
      if (c.ring == d.ring) {
        const int gap = s - t;
        if (gap == 1 || gap == -1 || gap == nc - 1 || gap == 1 - nc) {
          // Neighbours share a vertex; they meet elsewhere only when collinear and folded.
          if (orient(a0, a1, b0) != 0 || orient(a0, a1, b1) != 0) return true;
          return meet(a0, a1, b0, b1).contact != Contact::Overlap;
        }
      }
      return meet(a0, a1, b0, b1).contact == Contact::None;
    }
    const int sm = s + (e - s) / 2, tm = t + (f - t) / 2;
    if (s == e) return chainsApart(c, s, e, d, t, tm) && chainsApart(c, s, e, d, tm + 1, f);
    if (t == f) return chainsApart(c, s, sm, d, t, f) && chainsApart(c, sm + 1, e, d, t, f);
    return chainsApart(c, s, sm, d, t, tm) && chainsApart(c, s, sm, d, tm + 1, f) &&
           chainsApart(c, sm + 1, e, d, t, tm) && chainsApart(c, sm + 1, e, d, tm + 1, f);
  }

  /// sorted_ into `less`'s order. Large arrays by a radix sort of x (8 passes of 8 bits over
  /// the doubles' bits made monotone), then each run of equal x by `less`: the same order,
  /// without n log n comparisons (the jagged 10^5 star: a fifth of validate in std::sort).
  template <class Less>
  void sortByPoint(const Less& less) {
    const std::size_t n = sorted_.size();
    // Above Scratch::kKeep its buffers are fresh pages every call, which cost more than the
    // comparisons saved (10^6: +8 %).
    if (n < kRadixMinVertices || n > Scratch::kKeep) {
      std::sort(sorted_.begin(), sorted_.end(), less);
      return;
    }
    auto& keys = scratch_.radixKeys;
    auto& other = scratch_.radixOther;
    keys.resize(n);
    other.resize(n);
    std::array<std::array<std::uint32_t, 256>, 8> count{};
    for (std::size_t k = 0; k < n; ++k) {
      const double x = sorted_[k].p.x == 0.0 ? 0.0 : sorted_[k].p.x;  // -0 sorts as +0
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      bits = (bits >> 63) != 0 ? ~bits : bits | (std::uint64_t{1} << 63);
      keys[k] = {bits, static_cast<std::uint32_t>(k)};
      for (int d = 0; d < 8; ++d) ++count[static_cast<std::size_t>(d)][(bits >> (8 * d)) & 0xff];
    }
    for (int d = 0; d < 8; ++d) {
      auto& c = count[static_cast<std::size_t>(d)];
      if (c[(keys[0].first >> (8 * d)) & 0xff] == n) continue;  // one digit for all: no pass
      std::uint32_t sum = 0;
      for (std::uint32_t& v : c) {
        const std::uint32_t here = v;
        v = sum;
        sum += here;
      }
      for (const auto& key : keys) other[c[(key.first >> (8 * d)) & 0xff]++] = key;
      keys.swap(other);
    }
    std::vector<VertexRef>& out = scratch_.merged;
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = sorted_[keys[k].second];
    // Equal x (rare): by y, then ring and index, as `less` orders them.
    for (std::size_t k = 0; k < n;) {
      std::size_t end = k + 1;
      while (end < n && out[end].p.x == out[k].p.x) ++end;
      if (end - k > 1)
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(k),
                  out.begin() + static_cast<std::ptrdiff_t>(end), less);
      k = end;
    }
    std::swap(sorted_, out);
  }

  /// All vertices of usable rings in lexicographic order (ties by ring, then index): it finds
  /// repeated vertices and counts distinct ones, and is the sweep's event queue.
  void sortVertices() {
    // Each ring, read from its smallest vertex on, is a few monotone runs when it is smooth
    // (a star of 10^6 vertices: some twenty): they are reversed where descending and merged,
    // about linear. Many short runs (a jagged ring) go to std::sort instead.
    // Inlined into the sort (a call per comparison was a tenth of a small road's validate).
    auto less = [](const VertexRef& x, const VertexRef& y) __attribute__((always_inline)) {
      if (x.p.x != y.p.x) return x.p.x < y.p.x;
      if (x.p.y != y.p.y) return x.p.y < y.p.y;
      return x.ring < y.ring || (x.ring == y.ring && x.index < y.index);
    };
    std::vector<std::size_t>& runs = scratch_.runs;  // run k is [runs[k], runs[k + 1])
    runs.clear();
    // A quick count of the runs first (turns of the lexicographic direction along each ring),
    // so that a jagged road goes straight to std::sort without being cut into runs.
    std::size_t turns = 0, vertices = 0;
    for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r) {
      const Ring& pts = ring(r);
      if (!usable_[r] || pts.empty()) continue;
      const std::size_t n = pts.size();
      vertices += n;
      bool up = lexLess(pts[n - 1], pts[0]);
      for (std::size_t i = 1; i < n; ++i) {
        const bool next = lexLess(pts[i - 1], pts[i]);
        turns += next != up;
        up = next;
      }
    }
    if (turns > 1 && turns * kRunsPerSortedVertex > vertices) {
      for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r) {
        if (!usable_[r]) continue;
        const Ring& pts = ring(r);
        for (int i = 0; i < size(r); ++i) sorted_.push_back({pts[i], r, i});
      }
      sortByPoint(less);
    } else {
      for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r) {
        if (!usable_[r]) continue;
        const int n = size(r);
        const Ring& pts = ring(r);
        const int m =
            static_cast<int>(std::min_element(pts.begin(), pts.end(), lexLess) - pts.begin());
        const std::size_t begin = sorted_.size();
        for (int k = 0; k < n; ++k) {
          const int i = m + k < n ? m + k : m + k - n;
          sorted_.push_back({pts[i], r, i});
        }
        // Split [begin, end) into maximal runs, each ascending once reversed where needed.
        const std::size_t end = sorted_.size();
        for (std::size_t a = begin; a < end;) {
          std::size_t b = a + 1;
          if (b < end && less(sorted_[b], sorted_[a])) {
            while (b + 1 < end && less(sorted_[b + 1], sorted_[b])) ++b;
            std::reverse(sorted_.begin() + static_cast<std::ptrdiff_t>(a),
                         sorted_.begin() + static_cast<std::ptrdiff_t>(b + 1));
          } else {
            while (b < end && less(sorted_[b - 1], sorted_[b])) ++b;
            --b;
          }
          runs.push_back(a);
          a = b + 1;
        }
      }
      runs.push_back(sorted_.size());
      const std::size_t runCount = runs.size() - 1;
      if (runCount > 1 && runCount * kRunsPerSortedVertex > sorted_.size()) {
        sortByPoint(less);
      } else if (runCount > 1) {
        // Bottom-up pairwise merges, ping-ponging between sorted_ and a second buffer.
        std::vector<VertexRef>& other = scratch_.merged;
        other.resize(sorted_.size());
        std::vector<std::size_t>& next = scratch_.nextRuns;
        while (runs.size() > 2) {
          next.clear();
          for (std::size_t k = 0; k + 1 < runs.size(); k += 2) {
            const auto a = sorted_.begin() + static_cast<std::ptrdiff_t>(runs[k]);
            const auto b = sorted_.begin() + static_cast<std::ptrdiff_t>(runs[k + 1]);
            const auto e = k + 2 < runs.size()
                               ? sorted_.begin() + static_cast<std::ptrdiff_t>(runs[k + 2])
                               : b;
            std::merge(a, b, b, e, other.begin() + static_cast<std::ptrdiff_t>(runs[k]), less);
            next.push_back(runs[k]);
          }
          next.push_back(sorted_.size());
          std::swap(sorted_, other);
          std::swap(runs, next);
        }
      }
    }
    std::vector<int>& distinct = scratch_.distinct;
    distinct.assign(road_.rings.size(), 0);
    for (std::size_t k = 0; k < sorted_.size();) {
      std::size_t end = k + 1;
      while (end < sorted_.size() && sorted_[end].p == sorted_[k].p) ++end;
      for (std::size_t m = k; m < end; ++m) {
        const VertexRef& v = sorted_[m];
        if (m > k && sorted_[m - 1].ring == v.ring) {
          std::size_t first = m - 1;
          while (first > k && sorted_[first - 1].ring == v.ring) --first;
          add(ProblemKind::DuplicateVertex, {v.ring}, {sorted_[first].index, v.index}, v.p,
              "vertices " + std::to_string(sorted_[first].index) + " and " +
                  std::to_string(v.index) + " of " + ringName(v.ring) + " are both at " +
                  pointText(v.p));
        } else {
          ++distinct[v.ring];
        }
      }
      k = end;
    }
    for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r) {
      if (!usable_[r] || distinct[r] >= 3) continue;
      add(ProblemKind::TooFewVertices, {r}, {}, size(r) > 0 ? vertex(r, 0) : glm::dvec2{0.0, 0.0},
          ringName(r) + " has " + std::to_string(distinct[r]) +
              " distinct vertices; a ring needs at least 3");
      usable_[r] = false;
    }
    std::erase_if(sorted_, [&](const VertexRef& v) { return !usable_[v.ring]; });
  }

  bool consecutive(const Edge& e, const Edge& f) const {
    if (e.ring != f.ring) return false;
    const int n = size(e.ring);
    const int d = e.index - f.index;
    return d == 1 || d == -1 || d == n - 1 || d == 1 - n;
  }

  /// Rings cross or share an edge there, unless the touch is a real touch (checked locally).
  bool crossesAtTouch(const Edge& e, const Edge& f, const glm::dvec2& p) const {
    // Let A be the ring whose vertex is at p (prefer one that has a vertex there).
    auto vertexAt = [&](const Edge& g) -> int {
      if (edgeStart(g) == p) return g.index;
      if (edgeEnd(g) == p) return (g.index + 1) % size(g.ring);
      return -1;
    };
    const int ve = vertexAt(e), vf = vertexAt(f);
    auto neighbours = [&](int r, int v) {
      const int n = size(r);
      return std::pair{vertex(r, (v + n - 1) % n), vertex(r, (v + 1) % n)};
    };
    if (ve >= 0 && vf >= 0) {
      const auto [a1, a2] = neighbours(e.ring, ve);
      const auto [b1, b2] = neighbours(f.ring, vf);
      // A neighbour on the other ring's ray means a shared edge, reported as an overlap.
      if (orient(p, a1, b1) == 0 || orient(p, a1, b2) == 0 || orient(p, a2, b1) == 0 ||
          orient(p, a2, b2) == 0)
        return false;
      return inSector(p, a1, a2, b1) != inSector(p, a1, a2, b2);
    }
    const Edge& withVertex = ve >= 0 ? e : f;
    const Edge& other = ve >= 0 ? f : e;
    const int v = ve >= 0 ? ve : vf;
    const auto [a1, a2] = neighbours(withVertex.ring, v);
    const int s1 = orient(edgeStart(other), edgeEnd(other), a1);
    const int s2 = orient(edgeStart(other), edgeEnd(other), a2);
    return s1 * s2 < 0;
  }

  /// Decides one candidate pair exactly and records what it finds.
  void decide(const Edge& e, const Edge& f) {
    const glm::dvec2 &a = edgeStart(e), &b = edgeEnd(e), &c = edgeStart(f), &d = edgeEnd(f);
    // Neighbours share a vertex, which is not a problem; they can only overlap, all four
    // points collinear (one orientation settles the common case, a turn).
    if (consecutive(e, f) && (orient(a, b, c) != 0 || orient(a, b, d) != 0)) return;
    const Meeting m = meet(a, b, c, d);
    if (m.contact == Contact::None) return;
    if (e.ring == f.ring) {
      if (consecutive(e, f) && m.contact != Contact::Overlap) return;
      // Two edges meeting only at a repeated vertex: reported as duplicate_vertex already.
      if (m.contact == Contact::Touch && (m.point == a || m.point == b) &&
          (m.point == c || m.point == d))
        return;
      hits_.push_back({ProblemKind::SelfIntersection, e, f, m.point});
      noteHit();
      return;
    }
    if (m.contact == Contact::Touch && !crossesAtTouch(e, f, m.point)) {
      touches_.push_back({e.ring, f.ring, m.point});
      return;
    }
    hits_.push_back(
        {e.ring == 0 ? ProblemKind::HoleCrossesLoop : ProblemKind::HolesIntersect, e, f, m.point});
    noteHit();
  }

  /// With maxProblems set, whether the distinct hits and the problems so far reach it (checked
  /// when the hits double, so it costs O(h log h) in all).
  void noteHit() {
    if (maxProblems_ == 0 || hits_.size() < nextCheck_) return;
    dedupeHits();
    if (out_.problems.size() + hits_.size() >= maxProblems_) enough_ = true;
    nextCheck_ = 2 * hits_.size();
  }

  /// Sorts the hits and keeps one per defect: the same kind, rings and point are one defect
  /// (the one with the smallest edge indices).
  void dedupeHits() {
    std::sort(hits_.begin(), hits_.end(), [](const Hit& x, const Hit& y) {
      return std::tie(x.kind, x.e.ring, x.f.ring, x.point.x, x.point.y, x.e.index, x.f.index) <
             std::tie(y.kind, y.e.ring, y.f.ring, y.point.x, y.point.y, y.e.index, y.f.index);
    });
    hits_.erase(std::unique(hits_.begin(), hits_.end(),
                            [](const Hit& x, const Hit& y) {
                              return x.kind == y.kind && x.e.ring == y.e.ring &&
                                     x.f.ring == y.f.ring && x.point == y.point;
                            }),
                hits_.end());
  }

  /// Shamos-Hoey sweep over all edges that marks `bad` every edge meeting another edge in a
  /// way simple, disjoint rings never do; a meeting pair leaves the sweep at once, so the order
  /// stays exact and every meeting pair has at least one bad edge. O(n log n). Edge ids are
  /// global: ringBase_[r] + i. Each event reads its vertex's two neighbours and nothing else
  /// of the input, and the status holds the endpoints, so the sweep stays in cache.
  void sweep(std::vector<char>& bad) {
    constexpr std::uint32_t none = ~std::uint32_t{0};
    SweepOrder active(bad.size());
    std::vector<std::pair<SweepKey, SweepKey>> pending;

    auto meets = [&](const SweepKey& a, const SweepKey& b) {
      const Meeting m = meet(a.left, a.right, b.left, b.right);
      if (m.contact == Contact::None) return false;
      if (a.ring == b.ring && m.contact != Contact::Overlap) {
        const std::uint32_t n = static_cast<std::uint32_t>(size(a.ring));
        const std::uint32_t d = a.id > b.id ? a.id - b.id : b.id - a.id;
        if (d == 1 || d == n - 1) return false;  // neighbours meeting at their shared vertex
      }
      return true;
    };
    auto erase = [&](const SweepKey& k) {
      SweepKey lo, hi;
      if (!active.erase(k, lo, hi)) return;  // not active
      if (lo.id != none && hi.id != none) pending.emplace_back(lo, hi);
    };
    auto settle = [&]() {
      while (!pending.empty()) {
        const auto [a, b] = pending.back();
        pending.pop_back();
        if (!active.has(a.id) || !active.has(b.id) || !meets(a, b)) continue;
        bad[a.id] = bad[b.id] = 1;
        erase(a);
        erase(b);
      }
    };

    // A point shared by two vertices (a repeated vertex, or rings meeting at a vertex)
    // sends its edges straight to the exact pass.
    for (std::size_t k = 0; k + 1 < sorted_.size(); ++k) {
      if (sorted_[k].p != sorted_[k + 1].p) continue;
      for (const VertexRef& v : {sorted_[k], sorted_[k + 1]}) {
        const int n = size(v.ring);
        bad[ringBase_[v.ring] + (v.index + n - 1) % n] = 1;
        bad[ringBase_[v.ring] + v.index] = 1;
      }
    }
    for (const VertexRef& vr : sorted_) {
      const glm::dvec2& v = vr.p;
      const int n = size(vr.ring);
      const int prevIndex = vr.index == 0 ? n - 1 : vr.index - 1;
      const glm::dvec2& prev = vertex(vr.ring, prevIndex);
      const glm::dvec2& next = vertex(vr.ring, vr.index + 1 == n ? 0 : vr.index + 1);
      const auto ein = static_cast<std::uint32_t>(ringBase_[vr.ring] + prevIndex);
      const auto eout = static_cast<std::uint32_t>(ringBase_[vr.ring] + vr.index);
      const auto r = static_cast<std::uint32_t>(vr.ring);
      // Removals first (edges ending here), then insertions (edges starting here).
      if (lexLess(prev, v)) {
        erase({prev, v, ein, r});
        settle();
      }
      if (lexLess(next, v)) {
        erase({next, v, eout, r});
        settle();
      }
      for (const SweepKey& k : {SweepKey{v, prev, ein, r}, SweepKey{v, next, eout, r}}) {
        if (!lexLess(v, k.right) || bad[k.id]) continue;
        SweepKey lo, hi;
        std::uint32_t clash = none;
        if (!active.insert(k, lo, hi, clash)) {
          bad[k.id] = bad[clash] = 1;
          if (active.has(clash)) erase(active.keyOf(clash));
        } else {
          if (lo.id != none) pending.emplace_back(lo, k);
          if (hi.id != none) pending.emplace_back(k, hi);
        }
        settle();
      }
    }
  }

  /// Decides in place every pair of edges whose bounding boxes meet, found by a sweep over
  /// the edges' x extents in the order of sorted_ (sweep and prune): no spatial structure, no
  /// allocation, about linear when few edges overlap any vertical line. Gives up, returning
  /// false, after `budget` box comparisons (many long edges side by side).
  bool pruneAndDecide(std::size_t budget) {
    PruneActive& active = scratch_.active;
    active.clear();
    std::size_t work = 0, edges = 0;
    const bool bounded = budget != ~std::size_t{0};
    const auto decideOrdered = [&](const Edge& e, const Edge& f) {
      if (e.ring < f.ring || (e.ring == f.ring && e.index < f.index))
        decide(e, f);
      else
        decide(f, e);
    };
    for (const VertexRef& vr : sorted_) {
      const glm::dvec2& v = vr.p;
      const int n = size(vr.ring);
      const int prevIndex = vr.index == 0 ? n - 1 : vr.index - 1;
      const int nextIndex = vr.index + 1 == n ? 0 : vr.index + 1;
      // The edges whose lexicographically smaller end is v (zero-length ones take no part).
      for (const auto& [edgeIndex, other] : {std::pair{prevIndex, vertex(vr.ring, prevIndex)},
                                             std::pair{vr.index, vertex(vr.ring, nextIndex)}}) {
        if (!lexLess(v, other)) continue;
        const Edge f{vr.ring, edgeIndex};
        const double ymin = std::min(v.y, other.y), ymax = std::max(v.y, other.y);
        work += active.size() + 1;
        active.scan(v.x, ymin, ymax);
        work += kDecideWork * active.hits.size();
        const glm::dvec2 &c = v, &d = other;
        for (const std::uint32_t k : active.hits) {
          const Edge& e = active.edge[k];
          // A neighbour (most hits) shares a vertex with f and can meet it nowhere else
          // unless all four points are collinear: decide()'s first test, without the call.
          if (e.ring == f.ring) {
            const int gap = e.index - f.index;
            if ((gap == 1 || gap == -1 || gap == n - 1 || gap == 1 - n) &&
                (orient(edgeStart(e), edgeEnd(e), c) != 0 ||
                 orient(edgeStart(e), edgeEnd(e), d) != 0))
              continue;
          }
          decideOrdered(e, f);
          if (enough_) return true;
        }
        ++edges;
        // Over budget, or already spending at that rate well before the end (many long edges
        // side by side: the sweep is faster there, and every comparison made here is lost).
        if (work > budget || (bounded && work > kPruneWorkPerEdge * edges + kPruneSlack))
          return false;
        active.push(other.x, ymin, ymax, f);  // the next edge from v meets it there
      }
    }
    return true;
  }

  void checkEdges() {
    const int ringCount = static_cast<int>(road_.rings.size());
    for (int r = 0; r < ringCount; ++r) {
      ringBase_.push_back(total_);
      total_ += size(r);
    }
    // Sweep and prune first; where it would take too long, the Shamos-Hoey sweep and the
    // exact pass over the edges it flags. Both decide every pair that can meet.
    const auto edges = static_cast<std::size_t>(total_);
    using detail::PairSearch;
    if (maxProblems_ > 0) {
      nextCheck_ = 1;
      enough_ = out_.problems.size() >= maxProblems_;
      if (enough_) return;
    }
    if (search_ == PairSearch::AllPairs) {
      allPairs();
    } else if (search_ == PairSearch::Sweep ||
               !pruneAndDecide(search_ == PairSearch::Prune ? ~std::size_t{0}
                                                            : kPruneWorkPerEdge * edges + 4096)) {
      hits_.clear();
      touches_.clear();
      nextCheck_ = 1;
      sweepAndDecide();
    }
    report();
  }

  /// The chains' fast path: from this many vertices (below, the sweep and prune is as fast),
  /// with chains of this many edges on average at least, and this many box comparisons per
  /// edge at most.
  static constexpr std::size_t kChainMinVertices = 256;
  static constexpr std::size_t kChainMinLength = 6;
  static constexpr std::size_t kChainWorkPerEdge = 16;

  /// From this many vertices (up to Scratch::kKeep), sortByPoint sorts by radix.
  static constexpr std::size_t kRadixMinVertices = 1024;

  /// Above one monotone run per this many vertices, sorting beats merging the runs.
  static constexpr std::size_t kRunsPerSortedVertex = 8;

  /// An exact decision costs about this many box comparisons in the sweep and prune's budget.
  static constexpr std::size_t kDecideWork = 8;

  /// Box comparisons per edge the sweep and prune may spend before giving up.
  static constexpr std::size_t kPruneWorkPerEdge = 64;
  /// The box comparisons the sweep and prune may run ahead of that rate.
  static constexpr std::size_t kPruneSlack = 16384;

  /// Every pair of usable edges with meeting boxes, decided: the reference for the others.
  void allPairs() {
    for (int r = 0; r < static_cast<int>(road_.rings.size()); ++r)
      for (int i = 0; i < size(r); ++i)
        for (int s = r; s < static_cast<int>(road_.rings.size()); ++s)
          for (int j = s == r ? i + 1 : 0; j < size(s); ++j) {
            const Edge e{r, i}, f{s, j};
            if (!usable_[r] || !usable_[s] || edgeStart(e) == edgeEnd(e) ||
                edgeStart(f) == edgeEnd(f))
              continue;
            const glm::dvec2 &a = edgeStart(e), &b = edgeEnd(e), &c = edgeStart(f), &d = edgeEnd(f);
            if (std::max(a.x, b.x) < std::min(c.x, d.x) ||
                std::max(c.x, d.x) < std::min(a.x, b.x) ||
                std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y))
              continue;
            decide(e, f);
            if (enough_) return;
          }
  }

  void sweepAndDecide() {
    const int ringCount = static_cast<int>(road_.rings.size());
    // Zero-length edges (repeated vertices, already reported) and unusable rings take no part.
    std::vector<char> bad(static_cast<std::size_t>(total_), 0);
    sweep(bad);

    // Exact pass: every bad edge against every edge near it, through a grid over the bad ones.
    auto edgeAt = [&](std::uint32_t g) {
      const int r = static_cast<int>(
          std::upper_bound(ringBase_.begin(), ringBase_.end(), static_cast<int>(g)) -
          ringBase_.begin() - 1);
      return Edge{r, static_cast<int>(g) - ringBase_[r]};
    };
    auto usableEdge = [&](const Edge& e) { return usable_[e.ring] && edgeStart(e) != edgeEnd(e); };
    std::vector<std::uint32_t> badIds;
    std::vector<detail::GridSegment> badSegments;
    for (std::uint32_t g = 0; g < bad.size(); ++g) {
      if (!bad[g]) continue;
      const Edge e = edgeAt(g);
      if (!usableEdge(e)) continue;
      badIds.push_back(g);
      badSegments.push_back({edgeStart(e), edgeEnd(e)});
    }
    if (!badIds.empty()) {
      detail::SegmentGrid grid;
      grid.build(badSegments);
      std::vector<std::uint32_t> seenBy(badIds.size(), ~std::uint32_t{0});  // by bad edge: query
      for (int r = 0; r < ringCount; ++r) {
        if (!usable_[r]) continue;
        for (int i = 0; i < size(r); ++i) {
          const Edge f{r, i};
          if (edgeStart(f) == edgeEnd(f)) continue;
          const auto j = static_cast<std::uint32_t>(ringBase_[r] + i);
          if (enough_) return;
          // The grid names an edge once per cell the two share: each once (edges piled on a
          // few points share dozens of cells, and every repeat would be another hit).
          grid.forEachNear({edgeStart(f), edgeEnd(f)}, [&](std::uint32_t k) {
            if (seenBy[k] == j) return;
            seenBy[k] = j;
            const std::uint32_t g = badIds[k];
            if (enough_) return;
            if (g == j || (bad[j] && j > g)) return;
            const Edge e = edgeAt(g);
            // Bounding boxes first: exact double comparisons, cheaper than orientations.
            const glm::dvec2 &a = edgeStart(e), &b = edgeEnd(e), &c = edgeStart(f), &d = edgeEnd(f);
            if (std::max(a.x, b.x) < std::min(c.x, d.x) ||
                std::max(c.x, d.x) < std::min(a.x, b.x) ||
                std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y))
              return;
            if (e.ring < f.ring || (e.ring == f.ring && e.index < f.index))
              decide(e, f);
            else
              decide(f, e);
          });
        }
      }
    }
  }

  void report() {
    dedupeHits();
    for (const Hit& h : hits_) {
      crossing_[h.e.ring] = crossing_[h.f.ring] = true;
      if (h.kind == ProblemKind::SelfIntersection) {
        add(h.kind, {h.e.ring}, {h.e.index, h.f.index}, h.point,
            "edges " + std::to_string(h.e.index) + " and " + std::to_string(h.f.index) + " of " +
                ringName(h.e.ring) + " meet at " + pointText(h.point));
      } else {
        add(h.kind, {h.e.ring, h.f.ring}, {h.e.index, h.f.index}, h.point,
            ringName(h.e.ring) + " (edge " + std::to_string(h.e.index) + ") and " +
                ringName(h.f.ring) + " (edge " + std::to_string(h.f.index) +
                ") cross or share an edge at " + pointText(h.point));
      }
    }
  }

  /// A point of hole r off every other ring's boundary, to decide where the hole lies.
  bool probe(int r, glm::dvec2& out) const {
    auto onOtherBoundary = [&](const glm::dvec2& p) {
      for (const Touch& t : touches_)
        if ((t.ringA == r || t.ringB == r) && t.point == p) return true;
      return false;
    };
    for (const glm::dvec2& p : ring(r))
      if (!onOtherBoundary(p)) return out = p, true;
    const int n = size(r);
    for (int i = 0; i < n; ++i) {
      const glm::dvec2 mid = 0.5 * (vertex(r, i) + vertex(r, (i + 1) % n));
      if (!onOtherBoundary(mid)) return out = mid, true;
    }
    return false;
  }

  void checkContainment() {
    const int ringCount = static_cast<int>(road_.rings.size());
    outside_.assign(ringCount, false);
    if (ringCount < 2 || !usable_[0]) return;
    for (int r = 1; r < ringCount; ++r) {
      if (!usable_[r] || crossing_[r]) continue;
      glm::dvec2 p;
      if (!probe(r, p)) continue;
      if (locate(ring(0), p) < 0) {
        outside_[r] = true;
        add(ProblemKind::HoleOutside, {r}, {}, p, ringName(r) + " is not inside the loop");
        continue;
      }
      for (int s = 1; s < ringCount; ++s) {
        if (s == r || !usable_[s] || crossing_[s]) continue;
        if (locate(ring(s), p) > 0) {
          outside_[r] = true;
          add(ProblemKind::HoleOutside, {r}, {}, p,
              ringName(r) + " lies inside " + ringName(s) + ", outside the road");
          break;
        }
      }
    }
  }

  void checkConnectivity() {
    // Rings touching in a cycle (two rings at two points, or three in a chain around) cut
    // the interior; each touch point that closes a cycle is reported.
    std::sort(touches_.begin(), touches_.end(), [](const Touch& x, const Touch& y) {
      return std::tie(x.point.x, x.point.y, x.ringA, x.ringB) <
             std::tie(y.point.x, y.point.y, y.ringA, y.ringB);
    });
    std::vector<int>& parent = scratch_.parent;
    parent.resize(road_.rings.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    std::vector<std::pair<int, int>>& seenAtPoint = scratch_.seenAtPoint;
    for (std::size_t k = 0; k < touches_.size();) {
      std::size_t end = k;
      seenAtPoint.clear();
      while (end < touches_.size() && touches_[end].point == touches_[k].point) {
        seenAtPoint.emplace_back(touches_[end].ringA, touches_[end].ringB);
        ++end;
      }
      std::sort(seenAtPoint.begin(), seenAtPoint.end());
      seenAtPoint.erase(std::unique(seenAtPoint.begin(), seenAtPoint.end()), seenAtPoint.end());
      // At one point, rings meeting there form one junction: join them to the first ring.
      bool cycle = false;
      std::vector<int>& ringsHere = scratch_.ringsHere;
      ringsHere.clear();
      for (auto [a, b] : seenAtPoint) {
        if (outside_[a] || outside_[b] || crossing_[a] || crossing_[b]) continue;
        ringsHere.push_back(a);
        ringsHere.push_back(b);
      }
      std::sort(ringsHere.begin(), ringsHere.end());
      ringsHere.erase(std::unique(ringsHere.begin(), ringsHere.end()), ringsHere.end());
      for (std::size_t m = 1; m < ringsHere.size(); ++m) {
        const int x = find(ringsHere[0]), y = find(ringsHere[m]);
        if (x == y)
          cycle = true;
        else
          parent[y] = x;
      }
      if (cycle)
        add(ProblemKind::DisconnectedInterior, {}, {}, touches_[k].point,
            "rings touch in a cycle at " + pointText(touches_[k].point) +
                ", cutting the road's interior in two");
      k = end;
    }
  }

  const Road& road_;
  Validation& out_;
  detail::PairSearch search_;
  std::size_t maxProblems_ = 0;        // 0: every problem
  std::size_t nextCheck_ = 0;          // hits_.size() at which noteHit() counts again
  bool enough_ = false;                // maxProblems reached: stop looking
  std::size_t work_ = 0, budget_ = 0;  // the chains' box comparisons so far, and their limit
  bool proven_ = false;                // the chains proved the road simple
  std::optional<Orientation> loopOrientation_;
  Scratch& scratch_ = scratch();
  std::vector<VertexRef>& sorted_ = scratch_.sorted;
  std::vector<int>& ringBase_ = scratch_.ringBase;  // global edge id of each ring's edge 0
  int total_ = 0;
  // By ring: finite and with 3 distinct vertices (its edges are checked); a hole found
  // outside; in a self-intersection or a crossing.
  std::vector<char>& usable_ = scratch_.usable;
  std::vector<char>& outside_ = scratch_.outside;
  std::vector<char>& crossing_ = scratch_.crossing;
  std::vector<Hit>& hits_ = scratch_.hits;
  std::vector<Touch>& touches_ = scratch_.touches;
};

}  // namespace

Validation validate(const Road& road, const ValidateOptions& options) {
  return detail::validateWith(road, options, detail::PairSearch::Auto);
}

namespace detail {

Validation validateWith(const Road& road, const ValidateOptions& options, PairSearch search) {
  Validation v;
  v.vertices = road.vertexCount();
  v.area = detail::areaAndPerimeter(road, v.perimeter);
  if (road.rings.empty()) {
    v.problems.push_back(
        {ProblemKind::TooFewVertices, {0}, {}, {0.0, 0.0}, "the road has no loop"});
    return v;
  }
  Checker checker(road, v, search, options.maxProblems);
  checker.run();
  const std::optional<Orientation> provenOrientation = checker.loopOrientation();
  scratch().trim();
  std::stable_sort(v.problems.begin(), v.problems.end(), [](const Problem& a, const Problem& b) {
    return std::tie(a.kind, a.rings, a.indices) < std::tie(b.kind, b.rings, b.indices);
  });
  v.valid = v.problems.empty();

  const Ring& loop = road.rings[0];
  const bool loopSimple = std::none_of(v.problems.begin(), v.problems.end(), [](const Problem& p) {
    const bool ringLocal =
        p.kind == ProblemKind::NonFinite || p.kind == ProblemKind::TooFewVertices ||
        p.kind == ProblemKind::DuplicateVertex || p.kind == ProblemKind::SelfIntersection;
    return ringLocal && p.rings[0] == 0;
  });
  if (provenOrientation) {
    v.orientation = *provenOrientation;
  } else if (loopSimple && loop.size() >= 3) {
    // At the lexicographically smallest vertex of a simple ring the turn is strictly convex.
    v.orientation = detail::simpleRingOrientation(loop);
  } else {
    v.orientation = orientation(loop);
  }
  if (options.maxProblems > 0 && v.problems.size() > options.maxProblems)
    v.problems.resize(options.maxProblems);
  return v;
}

bool chainsFindNoContact(const Road& road) {
  Validation v;
  const bool simple = Checker(road, v, PairSearch::Chains, 0).chainsOnly();
  scratch().trim();
  return simple;
}

}  // namespace detail

}  // namespace roadloop::geometry
