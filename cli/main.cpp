// roadloop: the headless command. One file per sub-command; this one parses and dispatches,
// and turns every failure into one stderr line and the SPEC exit code.
#include "common.hpp"

#include <clocale>
#include <exception>
#include <iostream>
#include <new>

int main(int argc, char** argv) {
  using namespace roadloop::cli;
  std::setlocale(LC_ALL, "C");
  CLI::App app{"roadloop: check, fill, smooth and animate roads drawn as polygon loops"};
  app.set_version_flag("--version", std::string("roadloop ") + ROADLOOP_VERSION);
  app.require_subcommand(1);
  const std::vector<std::pair<CLI::App*, Command>> commands = [&] {
    std::vector<std::pair<CLI::App*, Command>> list;
    for (auto add : {addValidate, addTriangulate, addPreview, addCompare, addExport, addConvert,
                     addSample, addRender, addCheck, addBatch}) {
      Command run = add(app);
      list.emplace_back(app.get_subcommands({}).back(), std::move(run));
    }
    return list;
  }();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    printError(what + " (see roadloop --help)");
    return kBadInput;
  }
  try {
    for (const auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const Failure& f) {
    printError(f.what());
    return f.code();
  } catch (const std::bad_alloc&) {
    printError("out of memory");
    return kBadInput;
  } catch (const std::exception& e) {
    printError(e.what());
    return kBadInput;
  }
  return kBadInput;
}
