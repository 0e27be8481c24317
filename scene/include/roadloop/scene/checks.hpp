#pragma once
// The warnings of SPEC section 4 that need both road and cars: `off_road` (a car's centre
// leaves the filled road) and `speed_clamped` (a circular segment's speeds were scaled down).
// Road problems are validate's (geometry/validate.hpp); formatting as JSON is the CLI's job.

#include "roadloop/anim/keyframe.hpp"
#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/scene/scene.hpp"

#include <cstddef>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace roadloop::scene {

/// Which warning.
enum class WarningKind {
  OffRoad,       ///< `off_road`: intervals of time the car's centre is off the road
  SpeedClamped,  ///< `speed_clamped`: a clamped circular segment and its factor
};

/// "off_road" or "speed_clamped".
std::string_view kindName(WarningKind kind);

/// One warning; fields that do not apply to the kind keep their defaults.
struct Warning {
  WarningKind kind = WarningKind::OffRoad;
  std::size_t car = 0;  ///< 0-based car index, file order
  /// OffRoad: intervals [t0, t1] of sample times k / 60 s within one period (closed track) or
  /// the whole run (open track), in time order, disjoint, t0 <= t1 (see offRoadIntervals).
  std::vector<std::pair<double, double>> intervals;
  std::size_t segment = 0;  ///< SpeedClamped: the segment index (keyframe i to i + 1)
  double factor = 1.0;      ///< SpeedClamped: 3 L / (v0 T + v1 T), in (0, 1)

  bool operator==(const Warning&) const = default;
};

/// The rate off_road samples a car's centre at, per second (SPEC: 60 Hz).
inline constexpr double kOffRoadRateHz = 60.0;

/// Most samples taken for one car; a longer run is sampled at this many evenly spaced times
/// instead of at kOffRoadRateHz (10^7, i.e. beyond about 46 hours of driving).
inline constexpr std::size_t kMaxOffRoadSamples = 10'000'000;

/// Where the car of `timeline` is off road (SPEC section 4). Samples t = k / 60 s, k = 0, 1, ...:
/// while t < period for a closed track, while t <= end for an open one (beyond
/// kMaxOffRoadSamples, that many evenly spaced times instead). Each run of consecutive off-road
/// samples is one interval [t0, t1], its first and last sample times (no refinement between
/// samples: a car leaving and re-entering between two samples is missed). Deterministic,
/// never fails; empty when the timeline has no segments.
std::vector<std::pair<double, double>> offRoadIntervals(const geometry::RoadLocator& locator,
                                                        const anim::Timeline& timeline);

/// The warnings of scene, ordered by car, then kind (off_road first), then segment. off_road is
/// skipped entirely when the road is invalid (geometry::validate); cars whose tracks fail
/// anim::validateTrack get no warnings (the reader refuses them). Validates the road and builds
/// a locator: O(n log n) for n road vertices, plus O(samples) per car. Never throws except
/// std::bad_alloc.
std::vector<Warning> checkScene(const Scene& scene);

/// Same, reusing the caller's road state (the viewer's, rebuilt when the road changes):
/// `locator` must be RoadLocator(scene.road) when the road is valid and nullptr when it is not
/// (off_road is then skipped).
std::vector<Warning> checkScene(const Scene& scene, const geometry::RoadLocator* locator);

/// Per frame, for the viewer: result[i] is true when poses[i].position is off road (the boundary
/// counting as road). Allocates the result only.
std::vector<bool> offRoadNow(const geometry::RoadLocator& locator,
                             std::span<const anim::Pose> poses);

}  // namespace roadloop::scene
