// Animation harness: bytes become a track of 0-8 keyframes whose numbers mix small integers,
// quarters, huge and tiny magnitudes, the 1e15 limit and one ulp past it, signed zeros and raw
// bit patterns (NaN and infinities included), with modes in and out of the enum. validateTrack
// runs on every track; a Timeline is built and evaluated on every one (no UB whatever the
// values); on a valid track every pose, sample and trajectory point must be finite.
#include "fuzz_util.hpp"

#include "roadloop/anim/sampling.hpp"
#include "roadloop/anim/timeline.hpp"
#include "roadloop/anim/trajectory.hpp"
#include "roadloop/anim/validation.hpp"

#include <cmath>
#include <limits>

namespace {

using roadloop::fuzz::Bytes;
namespace anim = roadloop::anim;

double value(Bytes& in) {
  switch (in.byte() % 10) {
    case 0:
    case 1:
      return in.small(8);
    case 2:
      return in.small(64) / 4.0;
    case 3:
      return 1e15 * (in.small(127) / 127.0);
    case 4:
      return 1e-300 * in.small(8);
    case 5:
      return in.byte() % 2 ? 1e15 : -1e15;
    case 6:  // just past the limit: must be refused
      return roadloop::fuzz::ulps(1e15, 1 + in.byte() % 2);
    case 7:  // headings: multiples of 90 and 360 plus a little, and huge finite ones
      return in.byte() % 4 == 0 ? std::numeric_limits<double>::max() * (in.small(1))
                                : 90.0 * in.small(20) + in.small(2) * 1e-9;
    case 8:
      return in.byte() % 2 ? 0.0 : -0.0;
    default:
      return in.raw();
  }
}

bool finite(const anim::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.headingDeg);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  anim::Track track;
  const std::uint8_t head = in.byte();
  track.closed = (head & 1) != 0;
  const int n = (head >> 1) % 9;
  for (int i = 0; i < n; ++i) {
    anim::Keyframe k;
    k.position = {value(in), value(in)};
    k.headingDeg = value(in);
    k.speed = value(in);
    const std::uint8_t mode = in.byte();
    k.mode = static_cast<anim::Mode>(mode % 16 < 15 ? mode % 3 : mode % 16);
    k.duration = value(in);
    track.keyframes.push_back(k);
  }
  const bool valid = anim::validateTrack(track).empty();

  // Built and evaluated even when invalid: unspecified poses are allowed, UB is not.
  const anim::Timeline timeline(track);
  const double period = timeline.period();
  const double times[] = {0.0,
                          period,
                          -period,
                          0.5 * period,
                          std::nextafter(period, 0.0),
                          1e300,
                          -1e300,
                          1e15 + 0.5,
                          std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::quiet_NaN(),
                          in.raw()};
  for (const double t : times) {
    const anim::TrackState s = timeline.at(t);
    if (!valid) continue;
    ROADLOOP_FUZZ_CHECK(finite(s.pose));
    ROADLOOP_FUZZ_CHECK(s.segment < timeline.segmentCount());
    ROADLOOP_FUZZ_CHECK(s.u >= 0.0 && s.u <= 1.0);
  }
  if (!valid) return 0;
  ROADLOOP_FUZZ_CHECK(std::isfinite(period) && period > 0.0);

  anim::SampleOptions options;
  options.rateHz = 1.0 + in.byte() % 64;
  if (in.byte() % 2) options.durationS = value(in);
  if (anim::sampleCount(timeline, options) <= 512) {
    const auto rows = anim::sample(timeline, options);
    ROADLOOP_FUZZ_CHECK(rows.size() == anim::sampleCount(timeline, options));
    for (const auto& row : rows) ROADLOOP_FUZZ_CHECK(finite(row.pose));
  }

  const auto path = anim::trajectory(timeline, {static_cast<std::size_t>(in.byte() % 8)});
  ROADLOOP_FUZZ_CHECK(path.segmentFirst.size() == timeline.segmentCount());
  for (const auto& p : path.points) ROADLOOP_FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y));
  return 0;
}
