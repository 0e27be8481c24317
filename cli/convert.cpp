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
    const scene::Scene s = load(args->scene);
    try {
      scene::saveScene(s, args->out);
    } catch (const scene::FileError& e) {
      throw Failure(kCannotWrite, e.what());
    }
    return kDone;
  };
}

}  // namespace roadloop::cli
