// roadloop preview SCENE [--level K] [--json] [--out FILE.obj]: the OpenSubdiv smooth preview.
#include "common.hpp"

#include "roadloop/geometry/preview.hpp"

#include <iostream>
#include <optional>

namespace roadloop::cli {

namespace {
constexpr double kMaxPreviewPoints = 1e7;
}

/// The preview of a valid road at the chosen level, refusing outputs over 10^7 points.
geometry::Preview previewOf(const std::string& file, const scene::Scene& s, int level) {
  requireValidRoad(file, timed("validate", [&] { return geometry::validate(s.road); }));
  const double points = static_cast<double>(s.road.vertexCount()) * static_cast<double>(1 << level);
  if (points > kMaxPreviewPoints)
    throw Failure(kBadInput, file + ": --level " + std::to_string(level) + " gives " +
                                 formatNumber(points) +
                                 " preview points, more than 10^7: lower the level");
  geometry::PreviewOptions options;
  options.level = level;
  return timed("preview", [&] { return geometry::preview(s.road, options); });
}

Command addPreview(CLI::App& app) {
  struct Args {
    std::string scene, out;
    std::optional<int> level;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("preview", "Smooth the road: OpenSubdiv limit boundaries");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  addLevelOption(*sub, args->level);
  sub->add_flag("--json", args->json, "print one JSON object");
  sub->add_option("--out", args->out, "write the preview rings as Wavefront OBJ polylines");
  return [args]() {
    refuseObjInJson(args->out, args->json);
    const scene::Scene s = load(args->scene);
    const int level = chooseLevel(s, args->level);
    const geometry::Preview p = previewOf(args->scene, s, level);
    if (!args->out.empty()) {
      std::string obj =
          "# roadloop preview " + args->scene + " level " + std::to_string(level) + "\n";
      for (const geometry::Ring& ring : p.rings)
        for (const glm::dvec2& v : ring)
          obj += "v " + formatNumber(v.x) + " " + formatNumber(v.y) + " 0\n";
      std::size_t base = 1;
      for (const geometry::Ring& ring : p.rings) {
        obj += "l";
        for (std::size_t i = 0; i <= ring.size(); ++i)
          obj += " " + std::to_string(base + i % ring.size());
        obj += "\n";
        base += ring.size();
      }
      writeOutput(args->out, obj);
    }
    if (args->json) {
      // Written by hand: a million-point preview would be a large nlohmann tree.
      std::string text = "{\"level\": " + std::to_string(level) + ", \"boundaries\": [";
      for (std::size_t k = 0; k < p.rings.size(); ++k) {
        text += k ? ", [" : "[";
        for (std::size_t i = 0; i < p.rings[k].size(); ++i) {
          if (i) text += ", ";
          text += "[" + formatNumber(p.rings[k][i].x) + ", " + formatNumber(p.rings[k][i].y) + "]";
        }
        text += "]";
      }
      text += "]}\n";
      std::cout << text;
    } else if (args->out != "-") {
      std::size_t points = 0;
      for (const geometry::Ring& ring : p.rings) points += ring.size();
      std::cout << args->scene << ": preview level " << level << ", " << p.rings.size()
                << (p.rings.size() == 1 ? " ring, " : " rings, ") << points << " points\n";
    }
    return kDone;
  };
}

}  // namespace roadloop::cli
