// Road-check harness (SPEC section 7, `roadloop check`): bytes become a small scene (1-3
// rings of at most 32 points in all, free points or rectangles or star-shaped rings, whose
// coordinates mix small integers, so bodies touch edges and each other exactly, with quarters,
// huge, tiny and raw values; valid corners; 0-6 cars of 2-5 keyframes in every mode, sizes
// absent, small, tiny, huge or zero) and check options (rate and horizon, also values
// CheckError must refuse), then checkRoad. Oracle:
// - it throws CheckError exactly for the documented conditions (computed here: the sample
//   count K by bisection on k / rate < H), else nothing (std::bad_alloc aside);
// - horizon, K, one clearance per car, one radius per ring of >= 3 vertices; findings sorted
//   (kind, cars), intervals of sample times k / HZ with k < K, disjoint, increasing, maximal;
// - on up to ~48 sample times (all when few), each body's corners are recomputed (Timeline,
//   bodyRectangle) and body-in-road and every pair's interior overlap are decided by this
//   file's own exact geometry (no CGAL, no RoadLocator: orientation from quad-precision
//   products summed exactly, a crossing-number test, other criteria than the library's
//   separating axes, see FUZZING.md), which must agree with what the findings claim or deny;
// - a clearance is absent exactly when every sample is off road, else >= 0 at a sample on
//   the road, no more than this file's own distance at any sampled time on the road, and
//   reached there (its point on the boundary).
// Each input stays cheap: at most kBudget body samples (a larger check gets a shorter
// --until).
#include "fuzz_util.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/scene/road_check.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <new>
#include <numbers>
#include <optional>
#include <vector>

namespace {

using roadloop::fuzz::Bytes;
using roadloop::geometry::Quad;
using roadloop::geometry::Ring;
using roadloop::geometry::Road;
namespace anim = roadloop::anim;
namespace scene = roadloop::scene;

constexpr double kMax = 1e15;
constexpr std::size_t kMaxPoints = 32;
constexpr std::uint64_t kBudget = 1000;  // body samples per input

bool printing() {
  static const bool on = [] {
    const char* p = std::getenv("ROADLOOP_FUZZ_PRINT");
    return p && p[0] == '1';
  }();
  return on;
}

// ---------------------------------------------------------------------------------------
// Exact arithmetic. A product of two doubles is exact in __float128 (106 <= 113 bits, and its
// exponent range holds any product of finite doubles); Shewchuk's grow-expansion with
// two-sum, exact in any binary floating point without overflow, sums such products exactly.

__extension__ typedef __float128 F128;

/// An exact sum of __float128 terms; only its sign is read.
class Expansion {
 public:
  void add(F128 q) {
    int k = 0;
    for (int i = 0; i < n_; ++i) {
      const F128 e = parts_[i];
      const F128 s = q + e, bb = s - q, err = (q - (s - bb)) + (e - bb);
      if (err != 0) parts_[k++] = err;
      q = s;
    }
    n_ = k;
    if (q != 0) {
      ROADLOOP_FUZZ_CHECK(n_ < kCapacity);
      parts_[n_++] = q;
    }
  }
  void product(double a, double b, double scale = 1.0) { add(F128(a) * F128(b) * F128(scale)); }
  /// Components are non-overlapping in increasing magnitude: the last one has the sum's sign.
  int sign() const { return n_ == 0 ? 0 : parts_[n_ - 1] > 0 ? 1 : -1; }

 private:
  static constexpr int kCapacity = 48;
  F128 parts_[kCapacity];
  int n_ = 0;
};

using P = glm::dvec2;

int sgn(double v) {
  return v > 0 ? 1 : v < 0 ? -1 : 0;
}

/// Exact sign of a x b + b x c + c x a (twice the signed area of a, b, c): 1 left turn.
int orientExact(const P& a, const P& b, const P& c) {
  Expansion e;
  e.product(a.x, b.y);
  e.product(-a.y, b.x);
  e.product(b.x, c.y);
  e.product(-b.y, c.x);
  e.product(c.x, a.y);
  e.product(-c.y, a.x);
  return e.sign();
}

/// The same, decided in doubles when Shewchuk's first error bound allows (no overflow, no
/// underflow), else exactly.
int orient(const P& a, const P& b, const P& c) {
  const double l = (a.x - c.x) * (b.y - c.y), r = (a.y - c.y) * (b.x - c.x);
  const double det = l - r, sum = std::fabs(l) + std::fabs(r);
  if (std::isfinite(sum) && sum > 1e-280 && std::fabs(det) >= 3.3306690738754716e-16 * sum)
    return sgn(det);
  return orientExact(a, b, c);
}

/// A point (sum of parts) / w, w a power of two: a quad's centroid or a midpoint, exactly.
struct RPoint {
  std::array<P, 4> parts{};
  int m = 1;
  double w = 1.0;

  static RPoint of(P p) { return RPoint{{p}, 1, 1.0}; }
  P approx() const {
    P s{0.0, 0.0};
    for (int i = 0; i < m; ++i) s += parts[static_cast<std::size_t>(i)];
    return s / w;
  }
  /// A bound on |approx() - exact| per coordinate.
  P slack() const {
    P s{0.0, 0.0};
    for (int i = 0; i < m; ++i) s += glm::abs(parts[static_cast<std::size_t>(i)]);
    return s * (8.0 * std::numeric_limits<double>::epsilon() / w) + P{1e-300, 1e-300};
  }
};

/// Exact sign of c.y - y (axis 1) or c.x - x (axis 0).
int compare(const RPoint& c, double v, int axis) {
  // A rounded difference of doubles has the exact difference's sign.
  if (c.m == 1 && c.w == 1.0) return sgn(c.parts[0][axis] - v);
  const double a = c.approx()[axis], s = c.slack()[axis];
  if (std::isfinite(a) &&
      std::fabs(a - v) > 2.0 * s + 4.0 * std::numeric_limits<double>::epsilon() * std::fabs(v))
    return sgn(a - v);
  Expansion e;
  for (int i = 0; i < c.m; ++i) e.add(F128(c.parts[static_cast<std::size_t>(i)][axis]));
  e.add(-F128(v) * F128(c.w));
  return e.sign();
}

/// Exact orientation of (a, b, c) for a rational c.
int orient(const P& a, const P& b, const RPoint& c) {
  if (c.m == 1 && c.w == 1.0) return orient(a, b, c.parts[0]);
  const P ca = c.approx(), s = c.slack();
  const double l = (a.x - ca.x) * (b.y - ca.y), r = (a.y - ca.y) * (b.x - ca.x);
  const double det = l - r;
  // det is affine in c: moving c by (dx, dy) moves it by dx (a.y - b.y) + dy (b.x - a.x).
  const double bound = 3.3306690738754716e-16 * (std::fabs(l) + std::fabs(r)) +
                       s.x * std::fabs(a.y - b.y) + s.y * std::fabs(b.x - a.x);
  if (std::isfinite(det) && std::isfinite(bound) && std::fabs(det) > 2.0 * bound + 1e-280)
    return sgn(det);
  // w (a x b) + sum over parts p of (b x p + p x a)
  Expansion e;
  e.product(a.x, b.y, c.w);
  e.product(-a.y, b.x, c.w);
  for (int i = 0; i < c.m; ++i) {
    const P& p = c.parts[static_cast<std::size_t>(i)];
    e.product(b.x, p.y);
    e.product(-b.y, p.x);
    e.product(p.x, a.y);
    e.product(-p.y, a.x);
  }
  return e.sign();
}

// ---------------------------------------------------------------------------------------
// The oracle's geometry.

enum class Loc { Out, On, In };

/// Where c lies against the road: crossing number over all rings' edges (even-odd, which for
/// a valid road is loop minus holes), the boundary found on the way.
Loc locate(const Road& road, const RPoint& c) {
  bool inside = false;
  for (const Ring& ring : road.rings) {
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++) {
      P a = ring[prev], b = ring[i];
      if (b.y < a.y) std::swap(a, b);
      const int sa = compare(c, a.y, 1), sb = compare(c, b.y, 1);
      if (sa < 0 || sb > 0) continue;
      if (a.y == b.y) {  // horizontal (or a repeated vertex): on it when within its x range
        if (compare(c, std::min(a.x, b.x), 0) >= 0 && compare(c, std::max(a.x, b.x), 0) <= 0)
          return Loc::On;
        continue;
      }
      const int o = orient(a, b, c);
      if (o == 0) return Loc::On;
      if (sb < 0 && o > 0) inside = !inside;
    }
  }
  return inside ? Loc::In : Loc::Out;
}

bool oracleOnRoad(const Road& road, const P& p) {
  return locate(road, RPoint::of(p)) != Loc::Out;
}

/// A body as this file sees it: its distinct corners in order and what shape they make.
struct Shape {
  enum class Kind { Point, Segment, Convex, Unknown };
  Kind kind = Kind::Unknown;
  std::vector<P> v;  // Convex: distinct corners, counter-clockwise; Segment: its two ends
};

bool between(const P& a, const P& b, const P& p) {  // p on line ab: within the box
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

Shape shapeOf(const Quad& q) {
  Shape s;
  for (const P& p : q)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return s;  // Unknown
  for (const P& p : q)
    if (s.v.empty() || s.v.back() != p) s.v.push_back(p);
  while (s.v.size() > 1 && s.v.back() == s.v.front()) s.v.pop_back();
  const std::size_t m = s.v.size();
  if (m == 1) {
    s.kind = Shape::Kind::Point;
    return s;
  }
  // Convex: every turn left or flat (the middle corner between its neighbours, not a fold),
  // one at least left; 4 corners cannot wind twice. All flat: a segment.
  bool left = false, fold = false;
  for (std::size_t i = 0; i < m; ++i) {
    const P& a = s.v[i];
    const P& b = s.v[(i + 1) % m];
    const P& c = s.v[(i + 2) % m];
    const int o = orient(a, b, c);
    if (o < 0) return Shape{};  // rounding made it non-convex (or it is clockwise)
    left = left || o > 0;
    fold = fold || (o == 0 && !between(a, c, b));
  }
  if (!left) {  // all collinear: the segment between the extreme corners
    P lo = s.v[0], hi = s.v[0];
    for (const P& p : s.v) {
      if (p.x < lo.x || (p.x == lo.x && p.y < lo.y)) lo = p;
      if (p.x > hi.x || (p.x == hi.x && p.y > hi.y)) hi = p;
    }
    s.v = {lo, hi};
    s.kind = Shape::Kind::Segment;
    return s;
  }
  if (fold) return Shape{};
  s.kind = Shape::Kind::Convex;
  return s;
}

/// Whether segment ab meets the interior of the convex shape (its edges' lines or ab's own
/// line weakly separating them otherwise).
bool meetsInterior(const P& a, const P& b, const Shape& s) {
  const std::size_t n = s.v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const P& u = s.v[i];
    const P& v = s.v[(i + 1) % n];
    if (orient(u, v, a) <= 0 && orient(u, v, b) <= 0) return false;
  }
  if (a != b) {
    bool left = false, right = false;
    for (const P& c : s.v) {
      const int o = orient(a, b, c);
      left = left || o > 0;
      right = right || o < 0;
    }
    if (!left || !right) return false;
  }
  return true;
}

bool properlyCross(const P& a, const P& b, const P& c, const P& d) {
  return orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0;
}

/// Whether the closed segment ab lies on the road (a valid road): its ends on the road, no
/// edge crossing it properly, and between the road's vertices on it each piece's midpoint on
/// the road (a piece holds no vertex and crosses no edge, so it is all in, on or out).
bool segmentOnRoad(const Road& road, const P& a, const P& b) {
  if (!oracleOnRoad(road, a) || !oracleOnRoad(road, b)) return false;
  std::vector<P> stops = {a, b};
  for (const Ring& ring : road.rings) {
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++) {
      if (properlyCross(a, b, ring[prev], ring[i])) return false;
      if (orient(a, b, ring[i]) == 0 && between(a, b, ring[i])) stops.push_back(ring[i]);
    }
  }
  const int axis = std::fabs(b.x - a.x) >= std::fabs(b.y - a.y) ? 0 : 1;
  std::sort(stops.begin(), stops.end(), [&](const P& p, const P& q) {
    return p[axis] < q[axis] || (p[axis] == q[axis] && p[1 - axis] < q[1 - axis]);
  });
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
    if (stops[i] == stops[i + 1]) continue;
    if (locate(road, RPoint{{stops[i], stops[i + 1]}, 2, 2.0}) == Loc::Out) return false;
  }
  return true;
}

/// The oracle's verdict on a body: on the road (closed body within the closed road), off, or
/// undecided (corners non-finite or made non-convex by rounding).
std::optional<bool> bodyOnRoad(const Road& road, const Quad& q) {
  const Shape s = shapeOf(q);
  switch (s.kind) {
    case Shape::Kind::Unknown:
      return std::nullopt;
    case Shape::Kind::Point:
      return oracleOnRoad(road, s.v[0]);
    case Shape::Kind::Segment:
      return segmentOnRoad(road, s.v[0], s.v[1]);
    case Shape::Kind::Convex:
      break;
  }
  // No edge meeting the interior: the interior is connected and misses the boundary, so it is
  // all inside or all outside; a corner strictly inside, or else the centroid, tells which.
  bool strict = false;
  for (const P& c : s.v) {
    const Loc l = locate(road, RPoint::of(c));
    if (l == Loc::Out) return false;
    strict = strict || l == Loc::In;
  }
  for (const Ring& ring : road.rings)
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++)
      if (meetsInterior(ring[prev], ring[i], s)) return false;
  if (strict) return true;
  // The mean of q's four corners: all distinct corners weigh > 0, so it is interior.
  RPoint centroid{{q[0], q[1], q[2], q[3]}, 4, 4.0};
  return locate(road, centroid) == Loc::In;
}

/// Whether the interiors of two bodies meet, by other criteria than the library's separating
/// axes: two convex polygons with interiors overlap iff an edge of one crosses an edge of the
/// other properly, or a corner of one is strictly inside the other, or else the corners of
/// each lying in the other (the corners of their intersection, then) are not all collinear.
/// A body without interior meets nothing; undecided for non-convex (rounded) corners.
std::optional<bool> interiorsMeet(const Quad& qa, const Quad& qb) {
  const Shape a = shapeOf(qa), b = shapeOf(qb);
  if (a.kind == Shape::Kind::Unknown || b.kind == Shape::Kind::Unknown) return std::nullopt;
  if (a.kind != Shape::Kind::Convex || b.kind != Shape::Kind::Convex) return false;
  const std::size_t na = a.v.size(), nb = b.v.size();
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j)
      if (properlyCross(a.v[i], a.v[(i + 1) % na], b.v[j], b.v[(j + 1) % nb])) return true;
  // side(p, s): 1 strictly inside s, 0 on its boundary, -1 outside.
  const auto side = [](const P& p, const Shape& s) {
    int least = 1;
    for (std::size_t i = 0; i < s.v.size(); ++i)
      least = std::min(least, orient(s.v[i], s.v[(i + 1) % s.v.size()], p));
    return least;
  };
  std::vector<P> shared;
  for (const P& p : a.v) {
    const int in = side(p, b);
    if (in > 0) return true;
    if (in == 0) shared.push_back(p);
  }
  for (const P& p : b.v) {
    const int in = side(p, a);
    if (in > 0) return true;
    if (in == 0) shared.push_back(p);
  }
  for (std::size_t i = 0; i < shared.size(); ++i)
    for (std::size_t j = i + 1; j < shared.size(); ++j)
      for (std::size_t k = j + 1; k < shared.size(); ++k)
        if (orient(shared[i], shared[j], shared[k]) != 0) return true;
  return false;
}

// Distances in long double (measurements: compared with a tolerance).
long double pointSegment(const P& p, const P& a, const P& b) {
  using LD = long double;
  const LD dx = LD(b.x) - a.x, dy = LD(b.y) - a.y;
  const LD px = LD(p.x) - a.x, py = LD(p.y) - a.y;
  const long double len2 = dx * dx + dy * dy;
  long double t = len2 > 0 ? (px * dx + py * dy) / len2 : 0;
  t = std::clamp(t, LD(0), LD(1));
  return std::hypot(px - t * dx, py - t * dy);
}

bool segmentsMeet(const P& a, const P& b, const P& c, const P& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && between(a, b, c)) || (o2 == 0 && between(a, b, d)) ||
         (o3 == 0 && between(c, d, a)) || (o4 == 0 && between(c, d, b));
}

/// Distance from a body (its closed quad) to the road's boundary.
long double boundaryDistance(const Road& road, const Quad& q) {
  long double best = std::numeric_limits<long double>::infinity();
  const Shape s = shapeOf(q);
  for (const Ring& ring : road.rings) {
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++) {
      const P& a = ring[prev];
      const P& b = ring[i];
      for (std::size_t k = 0; k < 4; ++k) {
        const P& u = q[k];
        const P& v = q[(k + 1) % 4];
        if (segmentsMeet(a, b, u, v)) return 0;
        best = std::min({best, pointSegment(u, a, b), pointSegment(a, u, v)});
      }
      if (s.kind == Shape::Kind::Convex) {  // an edge wholly inside the body
        bool inside = true;
        for (std::size_t k = 0; k < s.v.size(); ++k)
          inside = inside && orient(s.v[k], s.v[(k + 1) % s.v.size()], a) >= 0;
        if (inside) return 0;
      }
    }
  }
  return best;
}

long double pointBoundary(const Road& road, const P& p) {
  long double best = std::numeric_limits<long double>::infinity();
  for (const Ring& ring : road.rings)
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++)
      best = std::min(best, pointSegment(p, ring[prev], ring[i]));
  return best;
}

long double pointQuad(const Quad& q, const P& p) {
  const Shape s = shapeOf(q);
  if (s.kind == Shape::Kind::Convex) {
    bool inside = true;
    for (std::size_t k = 0; k < s.v.size(); ++k)
      inside = inside && orient(s.v[k], s.v[(k + 1) % s.v.size()], p) >= 0;
    if (inside) return 0;
  }
  long double best = std::numeric_limits<long double>::infinity();
  for (std::size_t k = 0; k < 4; ++k) best = std::min(best, pointSegment(p, q[k], q[(k + 1) % 4]));
  return best;
}

// ---------------------------------------------------------------------------------------
// Input.

double clampFinite(double v) {
  if (!std::isfinite(v)) return 0.0;
  return std::fabs(v) > kMax ? std::fmod(v, kMax) : v;
}

P point(Bytes& in, const Ring& ring, const Road& road) {
  switch (in.byte() % 10) {
    case 0:
    case 1:
    case 2:
      return {in.small(8), in.small(8)};
    case 3:
      return {in.small(32) / 4.0, in.small(32) / 4.0};
    case 4:
      return {kMax / 8.0 * in.small(8), kMax / 8.0 * in.small(8)};
    case 5:
      return {1e-300 * in.small(8), 1e-300 * in.small(8)};
    case 6: {  // ulps from the previous point
      const P p = ring.empty() ? P{0.0, 0.0} : ring.back();
      return {roadloop::fuzz::ulps(p.x, in.small(2)), roadloop::fuzz::ulps(p.y, in.small(2))};
    }
    case 7: {  // on (rounded) an edge between two earlier points
      if (ring.size() < 2) return {in.small(8), in.small(8)};
      const P a = ring[in.byte() % ring.size()], b = ring[in.byte() % ring.size()];
      return a + (in.byte() / 255.0) * (b - a);
    }
    case 8: {  // a repeat of an earlier point, of this ring or an earlier one
      const Ring& from = road.rings.empty() || in.byte() % 2 ? ring : road.rings.back();
      if (from.empty()) return {0.0, 0.0};
      return from[in.byte() % from.size()];
    }
    default:
      return {clampFinite(in.raw()), clampFinite(in.raw())};
  }
}

Ring makeRing(Bytes& in, const Road& road, std::size_t room) {
  Ring ring;
  const std::uint8_t kind = in.byte();
  if (kind % 4 == 2 && room >= 4) {  // an axis-aligned rectangle of small integers (or quarters)
    const double unit = kind & 0x10 ? 0.25 : 1.0;
    double x0 = unit * in.small(8), x1 = unit * in.small(8);
    double y0 = unit * in.small(8), y1 = unit * in.small(8);
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    if (x0 == x1) x1 += unit;
    if (y0 == y1) y1 += unit;
    ring = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  } else if (kind % 4 == 3 && room >= 3) {  // star-shaped around a centre: simple
    const std::size_t n = 3 + in.byte() % std::min<std::size_t>(10, room - 2);
    const P centre{in.small(4), in.small(4)};
    const bool integral = kind & 0x10;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = 1.0 + in.byte() % 8;
      const double angle = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      P p = centre + r * P{std::cos(angle), std::sin(angle)};
      if (integral) p = glm::round(p);
      ring.push_back(p);
    }
  } else {
    const std::size_t n = in.byte() % (room + 1);
    for (std::size_t i = 0; i < n; ++i) ring.push_back(point(in, ring, road));
  }
  if (kind & 0x20) std::reverse(ring.begin(), ring.end());
  return ring;
}

double keyValue(Bytes& in, const Road& road) {  // a coordinate of a keyframe
  switch (in.byte() % 8) {
    case 0:
    case 1:
    case 2:
      return in.small(8);
    case 3:
      return in.small(32) / 4.0;
    case 4: {  // a road vertex's coordinate
      const std::uint8_t r = in.byte(), i = in.byte(), axis = in.byte();
      if (road.rings.empty()) return 0.0;
      const Ring& ring = road.rings[r % road.rings.size()];
      return ring.empty() ? 0.0 : ring[i % ring.size()][static_cast<int>(axis % 2)];
    }
    case 5:
      return in.byte() % 4 == 0 ? roadloop::fuzz::ulps(kMax, 1) : kMax / 8.0 * in.small(8);
    case 6:
      return in.small(8) / 3.0;
    default:
      return in.raw();
  }
}

double heading(Bytes& in) {
  switch (in.byte() % 8) {
    case 0:
    case 1:
    case 2:
      return 90.0 * in.small(8);
    case 3:
      return 45.0 * in.small(8);
    case 4:
      return in.small(90);
    case 5: {
      if (in.byte() % 2) return 1e300 * in.small(2);
      const double quarter = 90.0 * in.small(4);  // two reads: sequenced
      return quarter + in.small(2) * 1e-9;
    }
    default:
      return in.raw();
  }
}

double nonNegative(Bytes& in) {  // speeds
  switch (in.byte() % 6) {
    case 0:
    case 1:
      return in.byte() % 5;
    case 2:
      return in.byte() % 16 / 4.0;
    case 3:
      return 0.0;
    case 4:
      return in.byte() % 8 == 0 ? -1.0 : 1e15 * (in.byte() / 255.0);
    default:
      return in.raw();
  }
}

double duration(Bytes& in) {
  switch (in.byte() % 8) {
    case 0:
    case 1:
    case 2:
      return 0.25 * (1 + in.byte() % 12);
    case 3:
      return 1.0 + in.byte() % 4;
    case 4:
      return 1.0 / (1 + in.byte() % 8);
    case 5:
      return in.byte() % 4 == 0 ? 0.0 : 1e-300 * (1 + in.byte() % 4);
    case 6:
      return in.byte() % 2 ? 1e15 : 1e6 * (1 + in.byte() % 4);
    default:
      return in.raw();
  }
}

std::optional<glm::dvec2> carSize(Bytes& in, bool api) {
  const auto one = [&]() -> double {
    switch (in.byte() % 8) {
      case 0:
      case 1:
      case 2:
        return 1.0 + in.byte() % 6;
      case 3:
        return (1 + in.byte() % 16) / 4.0;
      case 4:
        return in.byte() % 2 ? 1e-300 : 1e-20;
      case 5:
        return in.byte() % 2 ? 1e15 : (api ? 1e300 : 1e9);
      case 6:
        return api ? 0.0 : 1.0;
      default: {
        const double v = std::fabs(clampFinite(in.raw()));
        return v > 0.0 ? v : 1.0;
      }
    }
  };
  if (in.byte() % 4 == 0) return std::nullopt;
  const double length = one();
  return glm::dvec2{length, one()};
}

double rate(Bytes& in) {
  constexpr double kRates[] = {60.0, 1.0, 2.0, 4.0, 8.0, 0.5, 10.0, 1e4, 0.1, 3.0, 7.5, 1e-300};
  const std::uint8_t b = in.byte();
  if (b < 200) return kRates[b % std::size(kRates)];
  switch (b % 8) {
    case 0:
      return 0.0;
    case 1:
      return -1.0;
    case 2:
      return std::numeric_limits<double>::quiet_NaN();
    case 3:
      return std::numeric_limits<double>::infinity();
    case 4:
      return roadloop::fuzz::ulps(1e4, 1);
    case 5:
      return -0.0;
    default:
      return in.raw();
  }
}

std::optional<double> until(Bytes& in) {
  const std::uint8_t b = in.byte();
  switch (b % 10) {
    case 0:
    case 1:
    case 2:
    case 3:
      return std::nullopt;
    case 4:
    case 5:
      return in.small(16) / 4.0;  // 0 and negatives are refused
    case 6:
      return in.byte() % 2 ? 1e-300 : 1e15;
    case 7: {
      constexpr double kBad[] = {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity(), -0.0, 1e300};
      return kBad[in.byte() % 5];
    }
    default:
      return in.raw();
  }
}

scene::Scene makeScene(Bytes& in, bool api) {
  scene::Scene s;
  const int rings = 1 + in.byte() % 3;
  std::size_t used = 0;
  for (int r = 0; r < rings; ++r) {
    Ring ring = makeRing(in, s.road, kMaxPoints - used);
    used += ring.size();
    s.road.rings.push_back(std::move(ring));
  }
  // Corners: valid ones (the readers refuse others), sharpness from a few values so the
  // library's per-sharpness caches stay small.
  constexpr double kSharp[] = {10.0, 0.0, 1.0, 2.5, 0.5, 9.75, 3.0, 10.0};
  const int corners = in.byte() % 4;
  for (int k = 0; k < corners; ++k) {
    const std::size_t r = in.byte() % s.road.rings.size();
    const std::uint8_t v = in.byte(), sharp = in.byte();
    if (s.road.rings[r].empty()) continue;
    s.road.corners.push_back({r, v % s.road.rings[r].size(), kSharp[sharp % 8]});
  }
  std::sort(s.road.corners.begin(), s.road.corners.end(), [](const auto& a, const auto& b) {
    return std::pair(a.ring, a.vertex) < std::pair(b.ring, b.vertex);
  });
  s.road.corners.erase(std::unique(s.road.corners.begin(), s.road.corners.end(),
                                   [](const auto& a, const auto& b) {
                                     return a.ring == b.ring && a.vertex == b.vertex;
                                   }),
                       s.road.corners.end());
  const int cars = in.byte() % 7;
  for (int c = 0; c < cars; ++c) {
    scene::Car car;
    const std::uint8_t head = in.byte();
    car.track.closed = (head & 1) != 0;
    const int n = 2 + (head >> 1) % 4;
    car.size = carSize(in, api);
    for (int i = 0; i < n; ++i) {
      anim::Keyframe k;
      k.position = {keyValue(in, s.road), keyValue(in, s.road)};
      k.headingDeg = heading(in);
      k.speed = nonNegative(in);
      const std::uint8_t mode = in.byte();
      k.mode = static_cast<anim::Mode>(mode % 32 < 31 ? mode % 3 : 3 + mode % 5);
      k.duration = duration(in);
      car.track.keyframes.push_back(k);
    }
    s.cars.push_back(std::move(car));
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// The expected sampling.

bool finiteWithin(double v) {
  return std::isfinite(v) && std::fabs(v) <= kMax;
}

/// SPEC section 2's track rules, written out again.
bool trackValid(const anim::Track& t) {
  if (t.keyframes.size() < 2) return false;
  for (const anim::Keyframe& k : t.keyframes) {
    if (!finiteWithin(k.position.x) || !finiteWithin(k.position.y)) return false;
    if (!std::isfinite(k.headingDeg)) return false;
    if (!finiteWithin(k.speed) || k.speed < 0.0) return false;
    if (!finiteWithin(k.duration) || !(k.duration > 0.0)) return false;
    const int m = static_cast<int>(k.mode);
    if (m < 0 || m > 2) return false;
  }
  return true;
}

/// The car's run: closed, all n durations; open, the first n - 1; added left to right.
double run(const anim::Track& t) {
  double sum = 0.0;
  const std::size_t n = t.closed ? t.keyframes.size() : t.keyframes.size() - 1;
  for (std::size_t i = 0; i < n; ++i) sum += t.keyframes[i].duration;
  return sum;
}

struct Expected {
  bool error = false;  // CheckError must come
  double horizon = 0.0;
  std::uint64_t samples = 0;
  bool huge = false;  // K beyond 2^62
};

Expected expect(const scene::Scene& s, const scene::CheckOptions& o) {
  Expected e;
  const double r = o.rateHz;
  if (!std::isfinite(r) || !(r > 0.0) || r > 1e4) {
    e.error = true;
    return e;
  }
  if (o.until) {
    if (!std::isfinite(*o.until) || !(*o.until > 0.0)) {
      e.error = true;
      return e;
    }
    e.horizon = *o.until;
  } else {
    for (const scene::Car& car : s.cars)
      if (trackValid(car.track)) e.horizon = std::max(e.horizon, run(car.track));
  }
  // K = the least k with k / r >= H (k / r is monotone in k); bisection.
  const std::uint64_t top = std::uint64_t{1} << 62;
  if (!(static_cast<double>(top) / r >= e.horizon)) {
    e.huge = true;
  } else {
    std::uint64_t lo = 0, hi = top;  // predicate false below lo, true at hi
    while (lo < hi) {
      const std::uint64_t mid = lo + (hi - lo) / 2;
      if (static_cast<double>(mid) / r >= e.horizon) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    e.samples = lo;
  }
  // No car: nothing is sampled (K = 0) and nothing refused, whatever the horizon (SPEC
  // section 7 refuses more than 10^9 cars x samples; FUZZING.md finding 22).
  if (s.cars.empty()) {
    e.samples = 0;
    e.huge = false;
    return e;
  }
  const std::uint64_t limit = scene::kMaxBodySamples;
  e.error = e.huge || e.samples > limit || e.samples * s.cars.size() > limit;
  return e;
}

// ---------------------------------------------------------------------------------------

/// The sample index k of time t = k / rate (k < K), or abort.
std::uint64_t sampleOf(double t, double rate, std::uint64_t samples) {
  ROADLOOP_FUZZ_CHECK(std::isfinite(t) && t >= 0.0);
  const double guess = std::round(t * rate);
  ROADLOOP_FUZZ_CHECK(guess >= 0.0 && guess < 1.9e19);
  const auto g = static_cast<std::uint64_t>(guess);
  for (std::uint64_t k = g > 2 ? g - 2 : 0; k <= g + 2; ++k)
    if (static_cast<double>(k) / rate == t) {
      ROADLOOP_FUZZ_CHECK(k < samples);
      return k;
    }
  std::fprintf(stderr, "interval time %.17g is no sample time k / %.17g\n", t, rate);
  std::abort();
}

/// The sample runs of one finding: sorted [k0, k1], disjoint, not adjacent (maximal runs).
std::vector<std::pair<std::uint64_t, std::uint64_t>> runsOf(const scene::Finding& f, double rate,
                                                            std::uint64_t samples) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  ROADLOOP_FUZZ_CHECK(!f.intervals.empty());
  for (const auto& [t0, t1] : f.intervals) {
    const std::uint64_t k0 = sampleOf(t0, rate, samples), k1 = sampleOf(t1, rate, samples);
    ROADLOOP_FUZZ_CHECK(k0 <= k1);
    if (!out.empty()) ROADLOOP_FUZZ_CHECK(out.back().second + 1 < k0);
    out.push_back({k0, k1});
  }
  return out;
}

bool holds(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& runs, std::uint64_t k) {
  for (const auto& [k0, k1] : runs)
    if (k0 <= k && k <= k1) return true;
  return false;
}

void print(const scene::Scene& s, const scene::CheckOptions& o) {
  std::fprintf(stderr, "road:");
  for (const Ring& ring : s.road.rings) {
    std::fprintf(stderr, "\n  ring:");
    for (const P& p : ring) std::fprintf(stderr, " (%.17g, %.17g)", p.x, p.y);
  }
  for (const auto& c : s.road.corners)
    std::fprintf(stderr, "\n  corner ring %zu vertex %zu sharpness %g", c.ring, c.vertex,
                 c.sharpness);
  for (std::size_t c = 0; c < s.cars.size(); ++c) {
    const scene::Car& car = s.cars[c];
    std::fprintf(stderr, "\ncar %zu: %s", c, car.track.closed ? "closed" : "open");
    if (car.size) std::fprintf(stderr, " size %.17g x %.17g", car.size->x, car.size->y);
    for (const anim::Keyframe& k : car.track.keyframes)
      std::fprintf(stderr, "\n  (%.17g, %.17g) heading %.17g speed %.17g mode %d duration %.17g",
                   k.position.x, k.position.y, k.headingDeg, k.speed, static_cast<int>(k.mode),
                   k.duration);
  }
  std::fprintf(stderr, "\nrate %.17g until %s%.17g\n", o.rateHz, o.until ? "" : "(none) ",
               o.until.value_or(0.0));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t head = in.byte();
  const bool api = (head & 0x80) != 0;  // values only the API allows (zero and 1e300 sizes)
  scene::CheckOptions options;
  options.rateHz = rate(in);
  options.until = until(in);
  const scene::Scene s = makeScene(in, api);
  const std::size_t n = s.cars.size();
  std::vector<std::size_t> active;
  for (std::size_t c = 0; c < n; ++c) {
    const bool valid = trackValid(s.cars[c].track);
    ROADLOOP_FUZZ_CHECK(valid == anim::validateTrack(s.cars[c].track).empty());
    if (valid) active.push_back(c);
  }

  Expected e = expect(s, options);
  // Too many body samples for a fuzz input: a shorter horizon.
  // (With every track invalid the library still loops over the samples: 1 per sample.)
  const std::uint64_t perSample = std::max<std::size_t>(active.size(), 1);
  if (!e.error && n > 0 && e.samples * perSample > kBudget) {
    options.until = static_cast<double>(kBudget / perSample) / options.rateHz;
    e = expect(s, options);
    ROADLOOP_FUZZ_CHECK(!e.error && e.samples * perSample <= kBudget);
  }
  if (printing()) {
    print(s, options);
    std::fprintf(stderr, "expected: error %d horizon %.17g samples %llu\n", e.error, e.horizon,
                 static_cast<unsigned long long>(e.samples));
  }

  // checkSamples and checkRoad agree with the expectation.
  bool refused = false;
  double horizon = -1.0;
  std::uint64_t samples = 0;
  try {
    samples = scene::checkSamples(s, options, &horizon);
  } catch (const scene::CheckError& err) {
    refused = true;
    if (printing()) std::fprintf(stderr, "CheckError: %s\n", err.what());
  }
  ROADLOOP_FUZZ_CHECK(refused == e.error);
  if (refused) {
    bool again = false;
    try {
      scene::checkRoad(s, options);
    } catch (const scene::CheckError&) {
      again = true;
    }
    ROADLOOP_FUZZ_CHECK(again);
    return 0;
  }
  ROADLOOP_FUZZ_CHECK(horizon == e.horizon);
  ROADLOOP_FUZZ_CHECK(samples == e.samples);

  scene::CheckResult result;
  try {
    result = scene::checkRoad(s, options);
  } catch (const std::bad_alloc&) {
    return 0;
  }
  ROADLOOP_FUZZ_CHECK(result.horizon == e.horizon);
  ROADLOOP_FUZZ_CHECK(result.samplesPerCar == e.samples);
  const std::uint64_t K = e.samples;
  const double rateHz = options.rateHz;

  // Rings: one per ring of 3 or more vertices, in order.
  {
    std::size_t next = 0;
    for (std::size_t r = 0; r < s.road.rings.size(); ++r) {
      if (s.road.rings[r].size() < 3) continue;
      ROADLOOP_FUZZ_CHECK(next < result.rings.size());
      ROADLOOP_FUZZ_CHECK(result.rings[next].ring == r);
      ROADLOOP_FUZZ_CHECK(result.rings[next].radius >= 0.0);  // NaN fails too
      ++next;
    }
    ROADLOOP_FUZZ_CHECK(next == result.rings.size());
  }
  ROADLOOP_FUZZ_CHECK(result.cars.size() == n);
  for (std::size_t c = 0; c < n; ++c) ROADLOOP_FUZZ_CHECK(result.cars[c].car == c);
  const bool valid = result.validation.valid;
  if (!valid || active.empty()) {
    ROADLOOP_FUZZ_CHECK(result.findings.empty());
    for (const scene::Clearance& c : result.cars) ROADLOOP_FUZZ_CHECK(!c.distance);
    return 0;
  }

  // Findings: sorted, of active cars, intervals of sample times as maximal runs.
  std::vector<char> isActive(n, 0);
  for (std::size_t c : active) isActive[c] = 1;
  using Runs = std::vector<std::pair<std::uint64_t, std::uint64_t>>;
  std::vector<Runs> off(n);
  std::vector<std::vector<Runs>> hit(n, std::vector<Runs>(n));
  bool seenCollision = false;
  std::size_t lastCar = 0, lastOther = 0;
  bool first = true;
  for (const scene::Finding& f : result.findings) {
    const bool collision = f.kind == scene::Finding::Kind::Collision;
    ROADLOOP_FUZZ_CHECK(collision || f.kind == scene::Finding::Kind::BodyOffRoad);
    ROADLOOP_FUZZ_CHECK(f.car < n && isActive[f.car]);
    if (collision) {
      ROADLOOP_FUZZ_CHECK(f.other < n && isActive[f.other] && f.car < f.other);
      ROADLOOP_FUZZ_CHECK(!seenCollision ||
                          std::pair(lastCar, lastOther) < std::pair(f.car, f.other));
      hit[f.car][f.other] = runsOf(f, rateHz, K);
    } else {
      ROADLOOP_FUZZ_CHECK(!seenCollision);
      ROADLOOP_FUZZ_CHECK(first || f.car > lastCar);
      off[f.car] = runsOf(f, rateHz, K);
    }
    seenCollision = seenCollision || collision;
    lastCar = f.car;
    lastOther = f.other;
    first = false;
  }

  // Clearances: absent exactly when every sample is off road.
  for (std::size_t c = 0; c < n; ++c) {
    const scene::Clearance& cl = result.cars[c];
    const bool everOn = isActive[c] && K > 0 &&
                        !(off[c].size() == 1 && off[c][0].first == 0 && off[c][0].second == K - 1);
    ROADLOOP_FUZZ_CHECK(cl.distance.has_value() == everOn);
    if (!cl.distance) continue;
    ROADLOOP_FUZZ_CHECK(*cl.distance >= 0.0);  // NaN fails
    ROADLOOP_FUZZ_CHECK(!holds(off[c], sampleOf(cl.time, rateHz, K)));
  }

  // The samples the oracle decides: all when few, else the ends, the middle, each run's ends
  // and their neighbours, the clearances' times and a few the input picks.
  std::vector<std::uint64_t> picks;
  if (K * active.size() <= 240) {
    for (std::uint64_t k = 0; k < K; ++k) picks.push_back(k);
  } else {
    picks = {0, 1, K / 2, K - 2, K - 1};
    const auto around = [&](const Runs& runs) {
      for (std::size_t i = 0; i < runs.size() && i < 3; ++i) {
        const auto [k0, k1] = runs[i];
        for (std::uint64_t k : {k0 - 1, k0, k1, k1 + 1})
          if (k < K) picks.push_back(k);
      }
    };
    for (std::size_t c = 0; c < n; ++c) {
      around(off[c]);
      for (std::size_t d = c + 1; d < n; ++d) around(hit[c][d]);
      if (result.cars[c].distance) picks.push_back(sampleOf(result.cars[c].time, rateHz, K));
    }
    for (int i = 0; i < 8; ++i) {
      const unsigned high = in.byte();
      picks.push_back((high * 256u + in.byte()) % K);
    }
    std::sort(picks.begin(), picks.end());
    picks.erase(std::unique(picks.begin(), picks.end()), picks.end());
    if (picks.size() > 64) picks.resize(64);
  }

  std::vector<anim::Timeline> timelines(n);
  std::vector<glm::dvec2> sizes(n);
  const glm::dvec2 fallback = scene::defaultCarSize(s);
  for (std::size_t c : active) {
    timelines[c] = anim::Timeline(s.cars[c].track);
    sizes[c] = s.cars[c].size.value_or(fallback);
  }
  const roadloop::geometry::RoadLocator locator(s.road);
  double scale = 1e-300;
  for (const Ring& ring : s.road.rings)
    for (const P& p : ring) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
  std::vector<Quad> bodies(n);
  for (const std::uint64_t k : picks) {
    const double t = static_cast<double>(k) / rateHz;
    for (std::size_t c : active) {
      const anim::Pose pose = timelines[c].at(t).pose;
      bodies[c] = roadloop::geometry::bodyRectangle(pose.position, pose.headingDeg, sizes[c]);
      const std::optional<bool> on = bodyOnRoad(s.road, bodies[c]);
      if (printing())
        std::fprintf(stderr, "k %llu car %zu: oracle %s, claimed %s\n",
                     static_cast<unsigned long long>(k), c,
                     !on   ? "?"
                     : *on ? "on road"
                           : "off road",
                     holds(off[c], k) ? "off" : "on");
      if (on) ROADLOOP_FUZZ_CHECK(*on != holds(off[c], k));
      const scene::Clearance& cl = result.cars[c];
      if (!on || !*on || !cl.distance) continue;
      double local = 1e-300;
      for (const P& p : bodies[c]) local = std::max({local, std::fabs(p.x), std::fabs(p.y)});
      const long double tol = 1e-9L * std::max(scale, local);
      const long double mine = boundaryDistance(s.road, bodies[c]);
      if (printing())
        std::fprintf(stderr, "  clearance %.17g at %.17g (%.17g, %.17g); here: %.17Lg\n",
                     *cl.distance, cl.time, cl.point.x, cl.point.y, mine);
      ROADLOOP_FUZZ_CHECK(mine >= static_cast<long double>(*cl.distance) - tol);
      const double theirs = locator.nearestBoundary(bodies[c]).distance;
      ROADLOOP_FUZZ_CHECK(std::fabs(mine - static_cast<long double>(theirs)) <= tol);
      if (t < cl.time) ROADLOOP_FUZZ_CHECK(theirs > *cl.distance);  // the first sample
      if (t == cl.time) {
        ROADLOOP_FUZZ_CHECK(theirs == *cl.distance);
        ROADLOOP_FUZZ_CHECK(std::fabs(mine - static_cast<long double>(*cl.distance)) <= tol);
        ROADLOOP_FUZZ_CHECK(pointBoundary(s.road, cl.point) <= tol);
        ROADLOOP_FUZZ_CHECK(std::fabs(pointQuad(bodies[c], cl.point) -
                                      static_cast<long double>(*cl.distance)) <= tol);
      }
    }
    for (std::size_t x = 0; x < active.size(); ++x)
      for (std::size_t y = x + 1; y < active.size(); ++y) {
        const std::size_t a = active[x], b = active[y];
        const std::optional<bool> meet = interiorsMeet(bodies[a], bodies[b]);
        if (printing())
          std::fprintf(stderr, "k %llu cars %zu %zu: oracle %s, claimed %s\n",
                       static_cast<unsigned long long>(k), a, b,
                       !meet   ? "?"
                       : *meet ? "meet"
                               : "apart",
                       holds(hit[a][b], k) ? "meet" : "apart");
        if (meet) ROADLOOP_FUZZ_CHECK(*meet == holds(hit[a][b], k));
      }
  }
  return 0;
}
