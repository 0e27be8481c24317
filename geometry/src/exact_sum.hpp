#pragma once
// An exact sum of doubles: a fixed-point accumulator over the whole double range (a
// "superaccumulator"), so a sum does not depend on the order of its terms, and taking a term
// out again (adding its negation) restores the previous sum bit for bit. LiveRoad keeps the
// road's area and perimeter this way as vertices move: O(1) per moved vertex, and always equal
// to what area() and perimeter() compute from scratch with the same terms.

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace roadloop::geometry::detail {

__extension__ typedef unsigned __int128 U128;  // GCC and Clang; __extension__: no -Wpedantic

class ExactSum {
 public:
  /// Adds x exactly (a non-finite x makes the sum that value, as double arithmetic would).
  void add(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
    if (biased == 0x7ff) {
      special_ += x;
      return;
    }
    if (biased == 0) {
      if (mantissa == 0) return;  // +-0
    } else {
      mantissa |= std::uint64_t{1} << 52;
    }
    // x = +-mantissa * 2^(e - 1075) for normal numbers, * 2^-1074 for subnormal ones; bit 0 of
    // the mantissa goes to bit (e - 1075 + kBias) of the accumulator, kBias = 1152.
    const auto shift = static_cast<unsigned>((biased == 0 ? 1 : biased) - 1075 + kBias);
    const unsigned limb = shift / 32, offset = shift % 32;
    const U128 wide = static_cast<U128>(mantissa) << offset;
    // Branch-free sign (the error terms' signs are random): (v ^ m) - m is -v when m = -1.
    const auto m = -static_cast<std::int64_t>(bits >> 63);
    const auto signedPart = [&](unsigned k) {
      const auto v =
          static_cast<std::int64_t>(static_cast<std::uint64_t>(wide >> (32 * k)) & 0xffffffffu);
      return (v ^ m) - m;
    };
    limbs_[limb] += signedPart(0);
    limbs_[limb + 1] += signedPart(1);
    limbs_[limb + 2] += signedPart(2);
    // Each limb moves by < 2^32 per add: carry before 2^30 adds could reach 2^62.
    if (++adds_ == kCarryEvery) carry();
  }

  /// Adds a * b: the rounded product and its error, exact unless the product underflows (then
  /// a few units of 2^-1074 are lost, the same ones every time).
  void addProduct(double a, double b) {
    const double p = a * b;
    add(p);
    if (std::isfinite(p)) add(std::fma(a, b, -p));
    // Below 2^-969 the product's error may be below 2^-1074: not a double, and rounded.
    if (std::abs(p) < 0x1p-969 && a != 0.0 && b != 0.0) inexact_ = true;
  }

  /// Whether every term added was exact (no product too small for its error to be a double):
  /// then value()'s sign is the sign of the true sum.
  bool exact() const { return !inexact_; }

  /// Adds sign * cross(a, b) = sign * (a.x b.y - a.y b.x), the shoelace term of the edge a -> b.
  void addCross(const glm::dvec2& a, const glm::dvec2& b, double sign) {
    addProduct(sign * a.x, b.y);
    addProduct(-sign * a.y, b.x);
  }

  /// Adds sign * other (sign +1 or -1), exactly.
  void add(const ExactSum& other, double sign) {
    std::array<std::int64_t, kLimbs> l = other.limbs_;
    normalize(l);
    carry();
    const std::int64_t m = sign < 0 ? -1 : 1;
    for (int k = 0; k < kLimbs; ++k) limbs_[k] += m * l[k];
    special_ += sign * other.special_;
    inexact_ = inexact_ || other.inexact_;
  }

  /// The sum, rounded to nearest (ties to even) once; a subnormal result is rounded twice.
  double value() const {
    if (special_ != 0.0 || std::isnan(special_)) return special_;
    std::array<std::int64_t, kLimbs> l = limbs_;
    normalize(l);
    bool negative = l[kLimbs - 1] < 0;
    if (negative) {
      for (std::int64_t& v : l) v = -v;
      normalize(l);
    }
    int top = kLimbs - 1;
    while (top >= 0 && l[top] == 0) --top;
    if (top < 0) return 0.0;
    // The top three limbs (up to 96 bits), the rest as a sticky bit.
    U128 head = 0;
    for (int k = top; k >= top - 2; --k)
      head = (head << 32) | static_cast<std::uint64_t>(k >= 0 ? l[k] : 0);
    bool sticky = false;
    for (int k = 0; k <= top - 3; ++k) sticky = sticky || l[k] != 0;
    int bitsUsed = 0;
    for (U128 h = head; h != 0; h >>= 1) ++bitsUsed;
    const int drop = bitsUsed > 53 ? bitsUsed - 53 : 0;
    auto mantissa = static_cast<std::uint64_t>(head >> drop);
    if (drop > 0) {
      const U128 rest = head & ((static_cast<U128>(1) << drop) - 1);
      const U128 half = static_cast<U128>(1) << (drop - 1);
      if (rest > half || (rest == half && (sticky || (mantissa & 1) != 0))) ++mantissa;
    }
    const int exponent = drop + 32 * (top - 2) - kBias;
    const double magnitude = std::ldexp(static_cast<double>(mantissa), exponent);
    return negative ? -magnitude : magnitude;
  }

 private:
  static constexpr int kBias = 1152;  // limb 0's unit is 2^-1152 (below 2^-1074 * 2^-52)
  static constexpr int kLimbs = 72;   // 72 * 32 bits: up to 2^1152, room for 2^64 terms
  static constexpr std::uint32_t kCarryEvery = 1u << 30;

  // Carries so that every limb but the top one is in [0, 2^32).
  static void normalize(std::array<std::int64_t, kLimbs>& l) {
    for (int k = 0; k + 1 < kLimbs; ++k) {
      const std::int64_t c = l[k] >> 32;  // floor(l[k] / 2^32)
      l[k] -= c * (std::int64_t{1} << 32);
      l[k + 1] += c;
    }
  }
  void carry() {
    normalize(limbs_);
    adds_ = 0;
  }

  std::array<std::int64_t, kLimbs> limbs_{};
  std::uint32_t adds_ = 0;
  double special_ = 0.0;  // the sum of the non-finite terms (inf, -inf, NaN)
  bool inexact_ = false;
};

/// The length of the edge a -> b, as perimeter() sums it.
inline double edgeLength(const glm::dvec2& a, const glm::dvec2& b) {
  return glm::distance(a, b);
}

}  // namespace roadloop::geometry::detail
