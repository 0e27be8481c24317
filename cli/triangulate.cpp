// roadloop triangulate SCENE [--json] [--out FILE.obj]: the filled road as CGAL triangles.
#include "common.hpp"

#include "roadloop/geometry/triangulate.hpp"

#include <iostream>

namespace roadloop::cli {

Command addTriangulate(CLI::App& app) {
  struct Args {
    std::string scene, out;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub =
      app.add_subcommand("triangulate", "Fill the road: constrained Delaunay triangles");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  sub->add_flag("--json", args->json, "print one JSON object");
  sub->add_option("--out", args->out, "write the triangles as Wavefront OBJ");
  return [args]() {
    refuseObjInJson(args->out, args->json);
    const scene::Scene s = load(args->scene);
    requireValidRoad(args->scene, timed("validate", [&] { return geometry::validate(s.road); }));
    const geometry::Triangulation t =
        timed("triangulate", [&] { return geometry::triangulate(s.road); });
    if (!args->out.empty()) {
      std::string obj = "# roadloop triangulate " + args->scene + "\n";
      obj.reserve(obj.size() + t.vertices.size() * 40 + t.triangles.size() * 24);
      for (const glm::dvec2& v : t.vertices)
        obj += "v " + formatNumber(v.x) + " " + formatNumber(v.y) + " 0\n";
      for (const auto& f : t.triangles)
        obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
               std::to_string(f[2] + 1) + "\n";
      writeOutput(args->out, obj);
    }
    if (args->json) {
      nlohmann::ordered_json j;
      j["triangles"] = t.triangles.size();
      j["area"] = t.area;
      j["vertices"] = t.vertices.size();
      std::cout << j.dump(2) << '\n';
    } else if (args->out != "-") {
      std::cout << args->scene << ": " << t.triangles.size() << " triangles over "
                << t.vertices.size() << " vertices, area " << formatNumber(t.area) << '\n';
    }
    return kDone;
  };
}

}  // namespace roadloop::cli
