#pragma once
// What the sub-commands share: loading a scene with the SPEC error line, the exit codes,
// number formatting, JSON for validation results, and the refusal of invalid roads.

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/scene.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace roadloop::cli {

/// SPEC section 5 exit codes.
enum Exit : int { kDone = 0, kInvalidRoad = 1, kBadInput = 2, kCannotWrite = 3 };

/// Thrown by a command to stop with one stderr line and an exit code.
class Failure : public std::runtime_error {
 public:
  Failure(int code, const std::string& line) : std::runtime_error(line), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// A sub-command: registered on the app, run when it was chosen.
using Command = std::function<int()>;

/// Prints `roadloop: LINE` on stderr.
void printError(std::string_view line);

/// Loads a scene; a FileError becomes Failure(kBadInput) with the SPEC line. A file of 16 MiB
/// or more, or a road of 10^6 vertices or more, turns progress lines on.
scene::Scene load(const std::string& path);

/// Whether progress lines are printed (large inputs; SPEC: stderr carries errors and progress).
bool progressOn();
/// Prints `roadloop: progress: TEXT` on stderr when progress is on.
void progress(std::string_view text);
/// Prints `roadloop: progress: TEXT` on stderr whether progress is on or not (render's frames).
void printProgress(std::string_view text);
/// Runs f() and, when progress is on, prints `roadloop: progress: WHAT in S s` after it.
template <class F>
decltype(auto) timed(std::string_view what, F&& f) {
  const auto start = std::chrono::steady_clock::now();
  decltype(auto) result = f();
  if (progressOn()) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char text[64];
    std::snprintf(text, sizeof text, " in %.1f s", s);
    progress(std::string(what) + text);
  }
  return result;
}

/// Writes bytes to a file atomically ("-": standard output); failure is Failure(kCannotWrite).
void writeOutput(const std::string& path, std::string_view bytes);

/// Failure(kBadInput) for `--out -` with `--json`: the OBJ and the JSON would share stdout.
void refuseObjInJson(const std::string& out, bool json);

/// Shortest decimal form that reads back to the same double, independent of locale.
std::string formatNumber(double value);

/// Throws Failure(kInvalidRoad) after printing every problem of an invalid road, one line each.
void requireValidRoad(const std::string& file, const geometry::Validation& validation);

/// Adds `--level K` to a sub-command: K must be an integer 0..6, else parsing fails (exit 2).
CLI::Option* addLevelOption(CLI::App& sub, std::optional<int>& level);

/// The preview level of --level, else the scene's; Failure(kBadInput) outside 0..6.
int chooseLevel(const scene::Scene& scene, std::optional<int> optionLevel);

/// The preview of a valid road at `level`: Failure(kInvalidRoad) for an invalid road,
/// Failure(kBadInput) when it would exceed 10^7 points.
geometry::Preview previewOf(const std::string& file, const scene::Scene& scene, int level);

/// Registration of each sub-command (one file each).
Command addValidate(CLI::App& app);
Command addTriangulate(CLI::App& app);
Command addPreview(CLI::App& app);
Command addCompare(CLI::App& app);
Command addConvert(CLI::App& app);
Command addExport(CLI::App& app);
Command addSample(CLI::App& app);
Command addRender(CLI::App& app);
Command addCheck(CLI::App& app);
Command addBatch(CLI::App& app);

}  // namespace roadloop::cli
