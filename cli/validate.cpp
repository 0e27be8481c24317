// roadloop validate SCENE [--json]: the verdict, every problem, and the summary figures.
#include "common.hpp"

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
    const geometry::Validation v = geometry::validate(s.road);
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
    }
    return v.valid ? kDone : kInvalidRoad;
  };
}

}  // namespace roadloop::cli
