#pragma once
// What the harnesses share: a reader that turns fuzzer bytes into values (zero once the bytes
// run out, so every input means something) and a check that aborts with file:line.
// No libFuzzer header: the same code builds under g++ with replay_main.cpp.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

/// Aborts with file:line and the failed condition: libFuzzer records the input as a crash,
/// the replay ctest fails.
#define ROADLOOP_FUZZ_CHECK(cond)                                                        \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)

namespace roadloop::fuzz {

/// Consumes the fuzzer's bytes front to back; reads past the end give zeros.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// Whether every byte has been consumed.
  bool empty() const { return pos_ >= size_; }

  /// The next byte, 0 when exhausted.
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }

  /// A small integer in [-range, range].
  int small(int range) { return static_cast<int>(byte() % (2 * range + 1)) - range; }

  /// The next 8 bytes as a double's bit pattern (any value, NaN and infinities included).
  double raw() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = (bits << 8) | byte();
    double d = 0.0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Steps d by `steps` ulps towards +infinity (negative steps: towards -infinity).
inline double ulps(double d, int steps) {
  for (; steps > 0; --steps) d = std::nextafter(d, INFINITY);
  for (; steps < 0; ++steps) d = std::nextafter(d, -INFINITY);
  return d;
}

}  // namespace roadloop::fuzz
