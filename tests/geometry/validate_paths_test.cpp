// validate()'s pair searches (sweep and prune, the Shamos-Hoey sweep with its exact pass, and
// what validate() picks) against the all-pairs reference: the same problems, in the same order,
// with the same points and messages, on random roads small and large and near-degenerate ones
// (collinear overlaps, vertices on edges, repeated points, holes touching the loop and each
// other, coordinates far from the origin).
#include "../../geometry/src/validate_paths.hpp"
#include "../../geometry/src/area_sum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace roadloop::geometry {
namespace {

using detail::PairSearch;
using detail::validateWith;

/// Checks every search against the reference; returns the reference's problem kinds.
std::set<ProblemKind> expectSameAsReference(const Road& road, const std::string& what) {
  const Validation ref = validateWith(road, {}, PairSearch::AllPairs);
  for (PairSearch search :
       {PairSearch::Auto, PairSearch::Prune, PairSearch::Sweep, PairSearch::Chains}) {
    const Validation v = validateWith(road, {}, search);
    EXPECT_EQ(v.valid, ref.valid) << what << " search " << static_cast<int>(search);
    EXPECT_EQ(v.orientation, ref.orientation) << what;
    EXPECT_EQ(v.problems.size(), ref.problems.size())
        << what << " search " << static_cast<int>(search);
    for (std::size_t k = 0; k < std::min(v.problems.size(), ref.problems.size()); ++k)
      EXPECT_EQ(v.problems[k], ref.problems[k])
          << what << " search " << static_cast<int>(search) << " problem " << k << ": "
          << v.problems[k].message << " vs " << ref.problems[k].message;
    if (::testing::Test::HasFailure()) break;
  }
  // validate() itself is the Auto search.
  EXPECT_EQ(validate(road).problems, ref.problems) << what;
  std::set<ProblemKind> kinds;
  for (const Problem& p : ref.problems) kinds.insert(p.kind);
  return kinds;
}

Ring randomRing(std::mt19937& rng, int grid, int size, glm::dvec2 offset) {
  std::uniform_int_distribution<int> coord(0, grid - 1);
  Ring r(static_cast<std::size_t>(size));
  for (auto& p : r) p = offset + glm::dvec2(coord(rng), coord(rng));
  return r;
}

TEST(ValidatePaths, RandomRoadsOnSmallGridsMatchAllPairs) {
  // Small integer grids make every degeneracy common: collinear overlaps, vertices on edges,
  // repeated vertices, rings touching at points and sharing edges.
  std::mt19937 rng(2026);
  std::set<ProblemKind> seen;
  int valid = 0, total = 0;
  for (int grid : {3, 5, 8, 16}) {
    for (int trial = 0; trial < 600; ++trial) {
      std::uniform_int_distribution<int> size(3, 12), holes(0, 3);
      const glm::dvec2 offset = trial % 3 == 0 ? glm::dvec2(1e15, -1e15) : glm::dvec2(0.0);
      Road road;
      road.rings.push_back(randomRing(rng, grid, size(rng), offset));
      for (int h = holes(rng); h > 0; --h)
        road.rings.push_back(randomRing(rng, grid, size(rng), offset));
      const auto kinds = expectSameAsReference(
          road, "grid " + std::to_string(grid) + " trial " + std::to_string(trial));
      seen.insert(kinds.begin(), kinds.end());
      valid += kinds.empty();
      ++total;
      if (::testing::Test::HasFailure()) return;
    }
  }
  // Holes that are random triangles on the lattice of a square loop: they touch the loop and
  // each other at points (vertices on edges), share edges, and close cycles of touches.
  for (int trial = 0; trial < 1500; ++trial) {
    std::uniform_int_distribution<int> holes(1, 4);
    Road road{{{{0, 0}, {6, 0}, {6, 6}, {0, 6}}}};
    for (int h = holes(rng); h > 0; --h) road.rings.push_back(randomRing(rng, 7, 3, {0.0, 0.0}));
    road.rings.push_back({{0, 3}, {3, 2}, {3, 4}});  // touches the loop's edge at a point
    const auto kinds = expectSameAsReference(road, "lattice holes trial " + std::to_string(trial));
    seen.insert(kinds.begin(), kinds.end());
    valid += kinds.empty();
    ++total;
    if (::testing::Test::HasFailure()) return;
  }
  // The generator must reach both verdicts and every kind the edge searches decide.
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, total);
  for (ProblemKind k :
       {ProblemKind::DuplicateVertex, ProblemKind::SelfIntersection, ProblemKind::HoleOutside,
        ProblemKind::HoleCrossesLoop, ProblemKind::HolesIntersect,
        ProblemKind::DisconnectedInterior, ProblemKind::TooFewVertices})
    EXPECT_TRUE(seen.count(k)) << kindName(k);
}

/// A star of n vertices about the origin, radii jittered by up to `jitter` (relative).
Ring star(std::mt19937& rng, int n, double jitter, double radius = 1000.0) {
  std::uniform_real_distribution<double> f(1.0 - jitter, 1.0 + jitter);
  Ring r;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    const double rad = radius * (1.0 + 0.4 * std::cos(5.0 * t)) * f(rng);
    r.push_back({rad * std::cos(t), rad * std::sin(t)});
  }
  return r;
}

TEST(ValidatePaths, LargeRoadsWithDefectsMatchAllPairs) {
  std::mt19937 rng(99);
  int invalid = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = trial % 2 ? 3000 : 700;
    Road road{{star(rng, n, trial % 3 == 0 ? 0.0 : 0.1)}};
    // Holes: small squares near the centre, one on a lattice so some touch or overlap.
    for (int h = 0; h < trial % 4; ++h) {
      const double x = 40.0 * (h % 2), y = 40.0 * (h / 2);
      road.rings.push_back({{x, y}, {x, y + 40}, {x + 40, y + 40}, {x + 40, y}});
    }
    std::uniform_int_distribution<int> pick(0, n - 1);
    Ring& loop = road.rings[0];
    switch (trial % 6) {
      case 0:
        break;  // valid (unless the holes meet)
      case 1:   // a vertex pushed across the road: crossings with far edges
        loop[static_cast<std::size_t>(pick(rng))] *= -0.5;
        break;
      case 2:  // a repeated vertex, not consecutive
        loop[static_cast<std::size_t>(pick(rng))] = loop[static_cast<std::size_t>(pick(rng))];
        break;
      case 3: {  // a vertex placed exactly on another edge's midpoint (exact: a power of two)
        const auto i = static_cast<std::size_t>(pick(rng));
        loop[i] = 0.5 * (loop[(i + n / 2) % n] + loop[(i + n / 2 + 1) % n]);
        break;
      }
      case 4: {  // a collinear fold back: a vertex on the line of its neighbour, beyond it
        const auto i = static_cast<std::size_t>(pick(rng)) % (n - 2) + 1;
        loop[i + 1] = loop[i - 1] + 0.5 * (loop[i] - loop[i - 1]);
        break;
      }
      case 5:  // a hole touching the loop at the loop's vertex
        road.rings.push_back({loop[0], loop[0] * 0.8 + glm::dvec2(0, 30), loop[0] * 0.8});
        break;
    }
    const auto kinds = expectSameAsReference(road, "trial " + std::to_string(trial));
    invalid += !kinds.empty();
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GE(invalid, 12);
}

TEST(ValidatePaths, ManyLongEdgesSideBySideMatchAllPairs) {
  // A comb of long slanted teeth: each tooth's edges overlap some 150 others' in x, the case
  // where the sweep and prune gives up and the sweep takes over; one tooth leans into the next.
  for (bool lean : {false, true}) {
    Ring comb;
    const int teeth = 400;
    for (int t = 0; t < teeth; ++t) {
      comb.push_back({4.0 * t, 0.0});
      comb.push_back({4.0 * t + 600.0, 1000.0});
      comb.push_back({4.0 * t + 601.0, 1000.0});
      comb.push_back({4.0 * t + 3.0, 0.0});
    }
    comb.push_back({4.0 * teeth, -10.0});
    comb.push_back({0.0, -10.0});
    if (lean) comb[4 * 200 + 1].x += 8.0;
    Road road{{comb}};
    const auto kinds = expectSameAsReference(road, lean ? "leaning comb" : "comb");
    EXPECT_EQ(kinds.empty(), !lean);
  }
}

/// 2m points on a circle visited in swapped pairs (p1, p0, p3, p2, ...): edge 2i+1 runs from
/// p(2i) to p(2i+3) and crosses edge 2i+3 (p(2i+2) to p(2i+5)), and nothing else meets: m
/// crossings, between edges (2i+1, 2i+3) and, around the end, (1, 2m-1).
Ring swappedPairs(int m) {
  Ring r;
  const int n = 2 * m;
  auto p = [&](int k) {
    const double t = 2.0 * M_PI * k / n;
    return glm::dvec2(1e6 * std::cos(t), 1e6 * std::sin(t));
  };
  for (int i = 0; i < m; ++i) {
    r.push_back(p(2 * i + 1));
    r.push_back(p(2 * i));
  }
  return r;
}

std::set<std::pair<int, int>> expectedSwappedPairCrossings(int m) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i + 1 < m; ++i) out.insert({2 * i + 1, 2 * i + 3});
  out.insert({1, 2 * m - 1});
  return out;
}

TEST(ValidatePaths, HundredThousandCrossingsAreAllReported) {
  const int m = 100000;
  const Road road{{swappedPairs(m)}};
  const Validation v = validate(road);
  EXPECT_FALSE(v.valid);
  ASSERT_EQ(v.problems.size(), static_cast<std::size_t>(m));
  std::set<std::pair<int, int>> found;
  for (const Problem& p : v.problems) {
    ASSERT_EQ(p.kind, ProblemKind::SelfIntersection) << p.message;
    found.insert({p.indices[0], p.indices[1]});
  }
  EXPECT_EQ(found, expectedSwappedPairCrossings(m));
  // The small version agrees with the reference, problem for problem.
  expectSameAsReference(Road{{swappedPairs(300)}}, "swapped pairs");
}

TEST(ValidatePaths, MaxProblemsStopsWithThatManyRealProblems) {
  const int m = 100000;
  const Road road{{swappedPairs(m)}};
  const auto expected = expectedSwappedPairCrossings(m);
  for (PairSearch search : {PairSearch::Auto, PairSearch::Sweep}) {
    for (std::size_t cap : {1u, 10u, 1000u}) {
      const Validation v = validateWith(road, {cap}, search);
      EXPECT_FALSE(v.valid);
      ASSERT_EQ(v.problems.size(), cap);
      for (const Problem& p : v.problems) {
        ASSERT_EQ(p.kind, ProblemKind::SelfIntersection);
        EXPECT_TRUE(expected.count({p.indices[0], p.indices[1]})) << p.message;
      }
    }
  }
  // Problems found before the edges (repeated vertices) count toward the cap.
  Ring r = swappedPairs(1000);
  r[10] = r[500];
  r[20] = r[600];
  const Validation v = validate(Road{{r}}, {2});
  ASSERT_EQ(v.problems.size(), 2u);
  EXPECT_EQ(v.problems[0].kind, ProblemKind::DuplicateVertex);
  EXPECT_EQ(v.problems[1].kind, ProblemKind::DuplicateVertex);
  // A cap above the count changes nothing.
  const Road small{{swappedPairs(50)}};
  EXPECT_EQ(validate(small, {1000}).problems, validate(small).problems);
}

/// The reference for the chains: whether any two edges of an integer road meet otherwise than
/// as neighbours at their shared vertex, by all pairs in 64-bit integer arithmetic (coordinates
/// below 2^20), independent of the predicates under test.
bool bruteForceContact(const Road& road) {
  using P = std::pair<std::int64_t, std::int64_t>;
  auto at = [&](std::size_t r, std::size_t i) {
    const glm::dvec2& p = road.rings[r][i % road.rings[r].size()];
    return P{static_cast<std::int64_t>(p.x), static_cast<std::int64_t>(p.y)};
  };
  auto orient = [](P a, P b, P c) {
    const std::int64_t d =
        (b.first - a.first) * (c.second - a.second) - (b.second - a.second) * (c.first - a.first);
    return (d > 0) - (d < 0);
  };
  auto within = [](P a, P b, P c) {  // c, collinear with ab, lies on the closed segment
    return std::min(a.first, b.first) <= c.first && c.first <= std::max(a.first, b.first) &&
           std::min(a.second, b.second) <= c.second && c.second <= std::max(a.second, b.second);
  };
  auto segmentsMeet = [&](P a, P b, P c, P d) {
    const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
              o4 = orient(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) ||
           (o3 == 0 && within(c, d, a)) || (o4 == 0 && within(c, d, b));
  };
  for (std::size_t r = 0; r < road.rings.size(); ++r) {
    const std::size_t n = road.rings[r].size();
    for (std::size_t i = 0; i < n; ++i) {
      const P a = at(r, i), b = at(r, i + 1);
      if (a == b) return true;
      for (std::size_t s = r; s < road.rings.size(); ++s) {
        const std::size_t m = road.rings[s].size();
        for (std::size_t j = s == r ? i + 1 : 0; j < m; ++j) {
          const P c = at(s, j), d = at(s, j + 1);
          if (c == d) return true;
          if (s == r && (j == i + 1 || (i == 0 && j == n - 1))) {
            // Neighbours: the shared vertex v, the others' ends u and w; they meet elsewhere
            // only when u, v, w are collinear with u and w on the same side of v.
            const P v = j == i + 1 ? b : a, u = j == i + 1 ? a : b, w = j == i + 1 ? d : c;
            if (orient(u, v, w) == 0 && (u.first - v.first) * (w.first - v.first) +
                                                (u.second - v.second) * (w.second - v.second) >
                                            0)
              return true;
            continue;
          }
          if (segmentsMeet(a, b, c, d)) return true;
        }
      }
    }
  }
  return false;
}

/// A star-shaped ring about c: m random angles, radii in [rmin, rmax], rounded to integers
/// (neighbouring angles can make it fold or cross after rounding).
Ring integerStar(std::mt19937& rng, int m, glm::dvec2 c, double rmin, double rmax) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), radius(rmin, rmax);
  std::vector<double> t(static_cast<std::size_t>(m));
  for (double& a : t) a = angle(rng);
  std::sort(t.begin(), t.end());
  Ring r;
  for (double a : t) {
    const double rad = radius(rng);
    r.push_back({std::round(c.x + rad * std::cos(a)), std::round(c.y + rad * std::sin(a))});
  }
  return r;
}

TEST(ValidatePaths, ChainsProveNoContactExactlyWhenAllPairsFindNone) {
  // The chains' fast path against an all-pairs integer reference: on random lattice rings
  // (every degeneracy: axis-parallel runs, collinear folds, repeated vertices, touches) and on
  // star-shaped rings with holes, some simple, some crossing or touching after rounding.
  std::mt19937 rng(77);
  int proven = 0, refuted = 0;
  auto check = [&](const Road& road, const std::string& what) {
    const bool contact = bruteForceContact(road);
    EXPECT_EQ(detail::chainsFindNoContact(road), !contact) << what;
    (contact ? refuted : proven) += 1;
    // And validate() with the chains agrees with the reference, problem for problem.
    if ((proven + refuted) % 4 == 0) expectSameAsReference(road, what);
  };
  for (int grid : {3, 5, 8, 16}) {
    for (int trial = 0; trial < 400; ++trial) {
      std::uniform_int_distribution<int> size(3, 10), holes(0, 2);
      Road road;
      road.rings.push_back(randomRing(rng, grid, size(rng), {0.0, 0.0}));
      for (int h = holes(rng); h > 0; --h)
        road.rings.push_back(randomRing(rng, grid, size(rng), {0.0, 0.0}));
      check(road, "grid " + std::to_string(grid) + " trial " + std::to_string(trial));
      if (::testing::Test::HasFailure()) return;
    }
  }
  for (int trial = 0; trial < 600; ++trial) {
    std::uniform_int_distribution<int> size(3, 400), holes(0, 3);
    const double spread = trial % 3 == 0 ? 30.0 : 1000.0;  // small: rounding folds it often
    Road road{{integerStar(rng, size(rng), {5000, 5000}, 0.5 * spread, spread)}};
    for (int h = holes(rng); h > 0; --h) {
      std::uniform_real_distribution<double> off(-0.4 * spread, 0.4 * spread);
      road.rings.push_back(integerStar(rng, size(rng) / 8 + 3, {5000 + off(rng), 5000 + off(rng)},
                                       0.05 * spread, 0.15 * spread));
    }
    if (trial % 5 == 4) {  // a defect: a vertex copied, or moved onto another ring's vertex
      Ring& loop = road.rings[0];
      std::uniform_int_distribution<std::size_t> pick(0, loop.size() - 1);
      loop[pick(rng)] = road.rings.back()[0];
    }
    check(road, "star trial " + std::to_string(trial));
    if (::testing::Test::HasFailure()) return;
  }
  // Both verdicts, often.
  EXPECT_GE(proven, 300);
  EXPECT_GE(refuted, 300);
}

TEST(ValidatePaths, FiguresInFewerPassesAreAreaAndPerimeterBitForBit) {
  // validate()'s area and perimeter come from detail::areaAndPerimeter; they must be area()'s
  // and perimeter()'s to the bit: random rings near and far from the origin, slivers, holes
  // that almost fill the loop, rings of 0, 1, 2 and 3 points, non-finite points.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int cases = 0;
  auto check = [&](const Road& road) {
    double length = -1.0;
    const double a = detail::areaAndPerimeter(road, length);
    const double ra = area(road), rl = perimeter(road);
    EXPECT_TRUE(std::memcmp(&a, &ra, sizeof a) == 0) << a << " vs " << ra;
    EXPECT_TRUE(std::memcmp(&length, &rl, sizeof length) == 0) << length << " vs " << rl;
    const Validation v = validate(road);
    EXPECT_TRUE(std::memcmp(&v.area, &ra, sizeof a) == 0);
    EXPECT_TRUE(std::memcmp(&v.perimeter, &rl, sizeof length) == 0);
    ++cases;
  };
  for (int trial = 0; trial < 400; ++trial) {
    const double scale = std::pow(10.0, std::uniform_int_distribution<int>(-200, 200)(rng) / 10.0);
    const glm::dvec2 offset =
        trial % 4 == 0 ? glm::dvec2(0.0) : glm::dvec2(unit(rng), unit(rng)) * 1e15;
    Road road;
    const int rings = std::uniform_int_distribution<int>(1, 3)(rng);
    for (int k = 0; k < rings; ++k) {
      Ring r;
      if (k == 0 && trial % 3 == 0) {
        // A star (valid unless rounding far out folds it): the chains' path.
        for (const glm::dvec2& p : star(rng, 3000, 0.0)) r.push_back(offset + scale * 1e-3 * p);
      } else {
        const int n = std::uniform_int_distribution<int>(0, trial % 2 ? 8 : 60)(rng);
        for (int i = 0; i < n; ++i) r.push_back(offset + scale * glm::dvec2(unit(rng), unit(rng)));
      }
      road.rings.push_back(r);
    }
    check(road);
  }
  // A sliver far out, a hole almost the loop, non-finite points.
  check(Road{{{{1e15, 1e15}, {1e15 + 1.0, 1e15}, {1e15 + 0.5, 1e15 + 1e-3}}}});
  check(Road{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}},
              {{1e-9, 1e-9}, {1e-9, 10 - 1e-9}, {10 - 1e-9, 10 - 1e-9}, {10 - 1e-9, 1e-9}}}});
  check(Road{{{{0, 0}, {std::numeric_limits<double>::quiet_NaN(), 1}, {1, 1}}}});
  check(Road{{{{0, 0}, {std::numeric_limits<double>::infinity(), 1}, {1, 1}}}});
  check(Road{});
  EXPECT_EQ(cases, 405);
}

TEST(ValidatePaths, EdgesPiledOnAFewPointsFarOutMatchAllPairs) {
  // Near 3e14 a double steps by 1/16: points within 0.13 of each other fall on some 16
  // places, and hundreds of edges pile on the same few segments. The exact pass's grid must
  // neither walk every cell per step (its cells smaller than the rounding margin) nor hand
  // over each pair once per shared cell (a hit each: gigabytes); the answer is the reference's.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Road road;
    for (int k = 0; k < 2; ++k) {
      Ring r;
      for (int i = 0; i < 300; ++i)
        r.push_back(glm::dvec2(-2.9e14, 3.1e14) + 0.126 * glm::dvec2(unit(rng), unit(rng)));
      road.rings.push_back(r);
    }
    const auto kinds = expectSameAsReference(road, "piled trial " + std::to_string(trial));
    EXPECT_TRUE(kinds.count(ProblemKind::DuplicateVertex));
  }
}

TEST(ValidatePaths, LargeJaggedRoadsWithEqualCoordinatesMatchAllPairs) {
  // From 1 024 vertices jagged rings are sorted by radix on x, and runs of equal x by y then
  // ring and index: integer stars whose rounding makes many vertices share an x (and some
  // repeat or fold), and lattice rings, one with -0 beside +0.
  std::mt19937 rng(8);
  for (int trial = 0; trial < 4; ++trial) {
    Road road{{integerStar(rng, 1500, {0, 0}, 40.0 + 100.0 * trial, 60.0 + 100.0 * trial)}};
    if (trial % 2) road.rings.push_back(integerStar(rng, 600, {0, 0}, 5.0, 15.0));
    expectSameAsReference(road, "integer star trial " + std::to_string(trial));
  }
  Road lattice{{randomRing(rng, 40, 1100, {0.0, 0.0})}};
  for (glm::dvec2& p : lattice.rings[0])
    if (p.x == 0.0 && (&p - lattice.rings[0].data()) % 2) p.x = -0.0;
  expectSameAsReference(lattice, "lattice");
}

TEST(ValidatePaths, ThreadsValidatingAtOnceGetTheirOwnResults) {
  // validate() keeps its buffers per thread: four threads on different roads (small ones
  // reusing the buffers, a large one freeing them) must each get the single-threaded answer.
  std::mt19937 rng(5);
  std::vector<Road> roads;
  for (int k = 0; k < 12; ++k) {
    Road road{{star(rng, k == 5 ? 20000 : 20 + 15 * k, k % 2 ? 0.1 : 0.0)}};
    if (k % 3 == 0) road.rings[0][3] = road.rings[0][k + 7];  // invalid: a repeated vertex
    if (k % 4 == 1) road.rings[0][2] *= -1.0;                 // invalid: crossings
    roads.push_back(road);
  }
  std::vector<Validation> expected;
  for (const Road& r : roads) expected.push_back(validate(r));
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 10; ++round)
        for (std::size_t k = 0; k < roads.size(); ++k) {
          const std::size_t i = (k + static_cast<std::size_t>(t * 5 + round)) % roads.size();
          const Validation v = validate(roads[i]);
          mismatches[static_cast<std::size_t>(t)] +=
              v.problems != expected[i].problems || v.valid != expected[i].valid;
        }
    });
  for (std::thread& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
  int invalid = 0;
  for (const Validation& v : expected) invalid += !v.valid;
  EXPECT_GE(invalid, 4);
  EXPECT_LE(invalid, 10);
}

}  // namespace
}  // namespace roadloop::geometry
