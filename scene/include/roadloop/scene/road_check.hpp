#pragma once
// `roadloop check` (SPEC section 7): every car's body sampled at k / HZ over the horizon,
// exactly tested against the filled road (body_off_road) and against the other bodies
// (collision, after a sweep-and-prune broad phase); per car the least clearance to the
// boundary while on the road; per ring of the preview the least radius of curvature.
// Formatting is the CLI's job.

#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace roadloop::scene {

/// What checkRoad samples.
struct CheckOptions {
  double rateHz = 60.0;         ///< samples per second: finite, > 0, <= 10^4 (default 60)
  std::optional<double> until;  ///< horizon, seconds: finite, > 0 (default: the longest car run)
  /// Called now and then, from the calling thread, with the body samples done and the total
  /// (a long check's progress).
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  /// Worker threads (the calling one included); 0: one per core. The result does not depend
  /// on it.
  unsigned threads = 0;
};

/// Most body samples (cars x samples) a check takes; more is refused.
inline constexpr std::uint64_t kMaxBodySamples = 1'000'000'000;

/// One finding of section 7.
struct Finding {
  enum class Kind { BodyOffRoad, Collision };
  Kind kind = Kind::BodyOffRoad;
  std::size_t car = 0;    ///< BodyOffRoad: the car; Collision: the lower index i
  std::size_t other = 0;  ///< Collision: the higher index j
  /// First and last sample times of each run of consecutive samples where it holds.
  std::vector<std::pair<double, double>> intervals;

  bool operator==(const Finding&) const = default;
};

/// "body_off_road" or "collision".
std::string_view kindName(Finding::Kind kind);

/// A car's least distance from its body to the road's boundary over the samples where the
/// body is on the road.
struct Clearance {
  std::size_t car = 0;
  std::optional<double> distance;  ///< absent when the body is never on the road
  double time = 0.0;               ///< the first sample reaching it
  glm::dvec2 point{0.0, 0.0};      ///< the nearest boundary point

  bool operator==(const Clearance&) const = default;
};

/// A preview ring's least radius of curvature (section 7, with the road's corners).
struct RingRadius {
  std::size_t ring = 0;
  double radius = 0.0;
  glm::dvec2 point{0.0, 0.0};

  bool operator==(const RingRadius&) const = default;
};

/// What checkRoad found.
struct CheckResult {
  geometry::Validation validation;  ///< the road's (findings and clearances need it valid)
  std::vector<Finding> findings;    ///< sorted by kind, then car indices, then t0
  std::vector<Clearance> cars;      ///< one per car, file order
  std::vector<RingRadius> rings;    ///< one per ring of 3 or more vertices
  double horizon = 0.0;             ///< H, seconds
  std::uint64_t samplesPerCar = 0;  ///< k = 0, 1, ... while k / HZ < H
};

/// Bad options or too much work: what() says what to change (the CLI's exit 2).
class CheckError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The number of samples per car: k / rateHz < horizon (0 for a scene without cars: nothing
/// is sampled). Throws CheckError for bad options or when cars x samples exceeds
/// kMaxBodySamples (never without cars).
std::uint64_t checkSamples(const Scene& scene, const CheckOptions& options, double* horizon);

/// Runs the checks of section 7 on every car of the scene (not only the shown ones). The road
/// invalid: no findings and no clearances (distance absent), the rings still measured. Cars
/// whose tracks are invalid are skipped (the reader refuses them). Throws CheckError as
/// checkSamples does; otherwise only std::bad_alloc.
CheckResult checkRoad(const Scene& scene, const CheckOptions& options = {});

}  // namespace roadloop::scene
