// roadloop compare SCENE [--level K] [--json]: control loop against the smooth preview.
#include "common.hpp"

#include "roadloop/geometry/compare.hpp"

#include <iostream>
#include <optional>

namespace roadloop::cli {

Command addCompare(CLI::App& app) {
  struct Args {
    std::string scene;
    std::optional<int> level;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("compare", "Compare the control loop with its smooth preview");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  addLevelOption(*sub, args->level);
  sub->add_flag("--json", args->json, "print one JSON object");
  return [args]() {
    const scene::Scene s = load(args->scene);
    const int level = chooseLevel(s, args->level);
    const geometry::Preview p = previewOf(args->scene, s, level);
    const geometry::Comparison c = timed("compare", [&] { return geometry::compare(s.road, p); });
    if (args->json) {
      nlohmann::ordered_json j;
      j["level"] = c.level;
      j["hausdorff"] = c.hausdorff;
      j["mean_distance"] = c.meanDistance;
      j["area_control"] = c.areaControl;
      j["area_preview"] = c.areaPreview;
      j["perimeter_control"] = c.perimeterControl;
      j["perimeter_preview"] = c.perimeterPreview;
      j["preview_simple"] = c.previewSimple;
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << args->scene << ": control vs preview level " << c.level << "\n"
                << "  hausdorff       " << formatNumber(c.hausdorff) << "\n"
                << "  mean distance   " << formatNumber(c.meanDistance) << "\n"
                << "  area            " << formatNumber(c.areaControl) << " -> "
                << formatNumber(c.areaPreview) << "\n"
                << "  perimeter       " << formatNumber(c.perimeterControl) << " -> "
                << formatNumber(c.perimeterPreview) << "\n"
                << "  preview simple  " << (c.previewSimple ? "yes" : "NO: smoothing made it cross")
                << "\n";
    }
    return kDone;
  };
}

}  // namespace roadloop::cli
