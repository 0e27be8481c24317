// roadloop convert SCENE --out FILE.json: any readable input to a scene v1, saved atomically.
#include "common.hpp"

#include "roadloop/scene/io.hpp"

namespace roadloop::cli {

Command addConvert(CLI::App& app) {
  struct Args {
    std::string scene, out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("convert", "Write any readable input as a scene v1 file");
  sub->add_option("SCENE", args->scene, "input (.json, .geojson, or - for stdin)")->required();
  sub->add_option("--out", args->out, "scene file to write (- for stdout)")->required();
  return [args]() {
    // A scene v1 file named .geojson would be read back as GeoJSON, and fail.
    if (scene::isGeoJsonPath(args->out)) {
      throw Failure(kBadInput, "--out " + args->out +
                                   ": convert writes scene v1 JSON; a name ending in .geojson "
                                   "is read as GeoJSON (use .json)");
    }
    const scene::Scene s = load(args->scene);
    try {
      scene::saveScene(s, args->out, scene::SaveFormat::SceneV1);
    } catch (const scene::FileError& e) {
      throw Failure(kCannotWrite, e.what());
    }
    return kDone;
  };
}

}  // namespace roadloop::cli
