// detail::ExactSum, the exact accumulator under area(), perimeter() and LiveRoad's figures:
// against a 2400-bit binary float (Boost.Multiprecision, exact for any sum of doubles here)
// rounded to double, over terms from the whole double range; order independence; a term taken
// out restores the sum bit for bit.
#include "../../geometry/src/exact_sum.hpp"

#include "roadloop/geometry/road.hpp"

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace roadloop::geometry::detail {
namespace {

using Wide = boost::multiprecision::number<
    boost::multiprecision::cpp_bin_float<2400, boost::multiprecision::digit_base_2>>;

/// Random doubles: normal of any exponent, subnormal, near-cancelling pairs, powers of two.
std::vector<double> terms(std::mt19937_64& rng, int count, int minExp, int maxExp) {
  std::uniform_int_distribution<int> exponent(minExp, maxExp), kind(0, 4);
  std::uniform_real_distribution<double> unit(0.5, 1.0);
  std::vector<double> out;
  for (int i = 0; i < count; ++i) {
    const double sign = rng() % 2 ? 1.0 : -1.0;
    switch (kind(rng)) {
      case 0:
        out.push_back(sign * std::ldexp(1.0, exponent(rng)));
        break;
      case 1:
        out.push_back(sign * std::numeric_limits<double>::denorm_min() *
                      static_cast<double>(rng() % 1000 + 1));
        break;
      case 2: {  // x and -(x + 1 ulp): most bits cancel
        const double x = std::ldexp(unit(rng), exponent(rng));
        out.push_back(x);
        out.push_back(-std::nextafter(x, 2 * x));
        break;
      }
      default:
        out.push_back(sign * std::ldexp(unit(rng), exponent(rng)));
    }
  }
  return out;
}

double oracle(const std::vector<double>& xs) {
  Wide sum = 0;
  for (double x : xs) sum += Wide(x);
  return sum.convert_to<double>();
}

TEST(ExactSum, EqualsTheCorrectlyRoundedSumOverTheDoubleRange) {
  std::mt19937_64 rng(5);
  for (int round = 0; round < 300; ++round) {
    // Mostly ranges whose sums are normal (a subnormal result is rounded twice by design).
    const int lo = round % 3 == 0 ? -1000 : -60, hi = round % 3 == 0 ? 1000 : 60;
    const std::vector<double> xs = terms(rng, 1 + round % 40, lo, hi);
    ExactSum s;
    for (double x : xs) s.add(x);
    const double expected = oracle(xs);
    if (std::abs(expected) < std::numeric_limits<double>::min() && expected != 0.0) continue;
    EXPECT_EQ(s.value(), expected) << "round " << round;
  }
}

TEST(ExactSum, DoesNotDependOnOrderAndATermTakenOutRestoresTheSum) {
  std::mt19937_64 rng(6);
  for (int round = 0; round < 100; ++round) {
    std::vector<double> xs = terms(rng, 50, -1070, 1020);
    ExactSum forward, shuffled;
    for (double x : xs) forward.add(x);
    std::shuffle(xs.begin(), xs.end(), rng);
    for (double x : xs) shuffled.add(x);
    EXPECT_EQ(forward.value(), shuffled.value());
    const double before = forward.value();
    const std::vector<double> extra = terms(rng, 7, -1070, 1020);
    for (double x : extra) forward.add(x);
    for (double x : extra) forward.add(-x);
    EXPECT_EQ(forward.value(), before);
  }
}

TEST(ExactSum, ZeroCancellationAndNonFiniteTerms) {
  ExactSum s;
  EXPECT_EQ(s.value(), 0.0);
  s.add(1e300);
  s.add(1.0);
  s.add(-1e300);
  EXPECT_EQ(s.value(), 1.0);  // doubles would give 0
  s.add(-1.0);
  EXPECT_EQ(s.value(), 0.0);
  s.add(std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.value(), std::numeric_limits<double>::infinity());
  ExactSum n;
  n.add(std::nan(""));
  EXPECT_TRUE(std::isnan(n.value()));
}

TEST(ExactSum, MergingSumsIsExact) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 50; ++round) {
    const std::vector<double> xs = terms(rng, 30, -1000, 1000), ys = terms(rng, 30, -1000, 1000);
    ExactSum a, b, both;
    for (double x : xs) a.add(x), both.add(x);
    for (double y : ys) b.add(y), both.add(-y);
    a.add(b, -1.0);
    EXPECT_EQ(a.value(), both.value());
  }
}

// FUZZING.md finding 27: a hole that almost fills the loop. The rings' areas (about 5e29) were
// rounded before they were subtracted, and the road's 6.000000000000053e15 came out as
// 5.98e15; the exact value comes from Python's fractions.
TEST(ExactSum, AreaOfAHoleThatAlmostFillsTheLoop) {
  const Road road{{{{0, 0}, {-6, -8}, {1e15, 1e15}, {-1e15, 0}},
                   {{-1e15, 0},
                    {999999999999976, 999999999999983},
                    {999999999999985, 999999999999985},
                    {0, 2.9956404425523739e-202}}}};
  EXPECT_EQ(area(road), 6000000000000053.0);
}

TEST(ExactSum, CrossProductsAreExact) {
  // (1 + 2^-30)(1 - 2^-30) - 1 = -2^-60: lost entirely in doubles, kept here.
  ExactSum s;
  const double a = 1.0 + std::ldexp(1.0, -30), b = 1.0 - std::ldexp(1.0, -30);
  s.addProduct(a, b);
  s.add(-1.0);
  EXPECT_EQ(s.value(), -std::ldexp(1.0, -60));
  // The shoelace of a sliver far from the origin: exactly twice its area.
  ExactSum twice;
  const glm::dvec2 p{1e15, 1e15}, q{1e15 + 2, 1e15}, r{1e15, 1e15 + 1};
  twice.addCross(p, q, 1.0);
  twice.addCross(q, r, 1.0);
  twice.addCross(r, p, 1.0);
  EXPECT_EQ(twice.value(), 2.0);
}

}  // namespace
}  // namespace roadloop::geometry::detail
