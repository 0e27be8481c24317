#pragma once
// The JSON reports of SPEC sections 4 and 7, built once for every front end: `roadloop
// validate --json` and `check --json`, each line of `roadloop batch`, and the dicts the Python
// module returns. Key order is the CLI's.

#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/checks.hpp"
#include "roadloop/scene/road_check.hpp"
#include "roadloop/scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace roadloop::scene {

/// The JSON object of one problem (SPEC section 4 keys).
nlohmann::ordered_json problemJson(const geometry::Problem& problem);

/// "ccw", "cw" or null.
nlohmann::ordered_json orientationJson(geometry::Orientation orientation);

/// What `roadloop validate` finds: the road's validation and the cars' warnings.
struct ValidateResult {
  geometry::Validation validation;
  std::vector<Warning> warnings;  ///< empty for a scene without cars
};

/// Validates the scene's road and checks its cars (a point locator is built only for a valid
/// road with cars, so a bare road costs validate() alone).
ValidateResult validateScene(const Scene& scene);

/// `roadloop validate --json`'s object: valid, orientation, vertices, area, perimeter,
/// problems, warnings, rings.
nlohmann::ordered_json validateJson(const Scene& scene, const ValidateResult& result);

/// When the road has no problems and no warnings (most roads of a batch): appends the members
/// of validateJson(scene, result) to `out` exactly as its dump() writes them, without the
/// braces (`"valid":true,"orientation":"ccw",...,"rings":1`), and returns true. Otherwise
/// leaves `out` as it is and returns false. It builds no JSON value: a batch's fast path.
bool appendCleanValidateJson(std::string& out, const Scene& scene, const ValidateResult& result);

/// The JSON object of one warning (off_road intervals, speed_clamped segment and factor).
nlohmann::ordered_json warningJson(const Warning& warning);

/// `roadloop check --json`'s object (SPEC section 7) with horizon and samples_per_car.
nlohmann::ordered_json checkJson(const CheckResult& result);

}  // namespace roadloop::scene
