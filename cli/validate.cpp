// roadloop validate SCENE [--json]: the verdict, every problem, and the summary figures.
#include "common.hpp"

#include "roadloop/scene/checks.hpp"

#include <iostream>
#include <optional>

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
    const geometry::Validation v = timed("validate", [&] { return geometry::validate(s.road); });
    // The road was just validated: build the locator only for a valid one, as checkScene asks.
    std::optional<geometry::RoadLocator> locator;
    if (v.valid) locator.emplace(s.road);
    const std::vector<scene::Warning> warnings =
        scene::checkScene(s, locator ? &*locator : nullptr);
    auto warningJson = [](const scene::Warning& w) {
      nlohmann::ordered_json j;
      j["kind"] = std::string(scene::kindName(w.kind));
      j["car"] = w.car;
      if (w.kind == scene::WarningKind::OffRoad) {
        j["intervals"] = nlohmann::ordered_json::array();
        for (const auto& [t0, t1] : w.intervals) j["intervals"].push_back({t0, t1});
      } else {
        j["segment"] = w.segment;
        j["factor"] = w.factor;
      }
      return j;
    };
    if (args->json) {
      nlohmann::ordered_json j;
      j["valid"] = v.valid;
      j["orientation"] = orientationJson(v.orientation);
      j["vertices"] = v.vertices;
      j["area"] = v.area;
      j["perimeter"] = v.perimeter;
      j["problems"] = nlohmann::ordered_json::array();
      for (const geometry::Problem& p : v.problems) j["problems"].push_back(problemJson(p));
      j["warnings"] = nlohmann::ordered_json::array();
      for (const scene::Warning& w : warnings) j["warnings"].push_back(warningJson(w));
      j["rings"] = s.road.rings.size();
      std::cout << j.dump(2) << '\n';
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
