// roadloop validate SCENE [--json]: the verdict, every problem, and the summary figures.
#include "common.hpp"

#include "roadloop/scene/report.hpp"

#include <iostream>

namespace roadloop::cli {

Command addValidate(CLI::App& app) {
  struct Args {
    std::string scene;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("validate", "Check the road: every problem, exactly");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  sub->add_flag("--json", args->json, "print one JSON object");
  return [args]() {
    const scene::Scene s = load(args->scene);
    const scene::ValidateResult result = timed("validate", [&] { return scene::validateScene(s); });
    const geometry::Validation& v = result.validation;
    const std::vector<scene::Warning>& warnings = result.warnings;
    if (args->json) {
      std::cout << scene::validateJson(s, result).dump(2) << '\n';
    } else {
      const char* orient = v.orientation == geometry::Orientation::CounterClockwise ? "ccw"
                           : v.orientation == geometry::Orientation::Clockwise      ? "cw"
                                                                               : "no orientation";
      std::cout << args->scene << ": " << (v.valid ? "valid" : "INVALID") << " road, "
                << s.road.rings.size() << (s.road.rings.size() == 1 ? " ring, " : " rings, ")
                << v.vertices << " vertices, " << orient << ", area " << formatNumber(v.area)
                << ", perimeter " << formatNumber(v.perimeter) << '\n';
      for (const geometry::Problem& p : v.problems)
        std::cout << "  " << geometry::kindName(p.kind) << ": " << p.message << '\n';
      for (const scene::Warning& w : warnings) {
        const std::string car = s.cars[w.car].name.value_or("car " + std::to_string(w.car));
        if (w.kind == scene::WarningKind::OffRoad) {
          std::cout << "  warning: off_road: " << car << " leaves the road";
          for (const auto& [t0, t1] : w.intervals)
            std::cout << " [" << formatNumber(t0) << " s, " << formatNumber(t1) << " s]";
          std::cout << '\n';
        } else {
          std::cout << "  warning: speed_clamped: " << car << ", segment " << w.segment
                    << ": speeds scaled by " << formatNumber(w.factor) << '\n';
        }
      }
    }
    return v.valid ? kDone : kInvalidRoad;
  };
}

}  // namespace roadloop::cli
