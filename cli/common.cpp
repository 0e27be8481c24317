#include "common.hpp"

#include "roadloop/scene/io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace roadloop::cli {

void printError(std::string_view line) {
  std::string text = "roadloop: ";
  text += line;
  text += '\n';
  std::fwrite(text.data(), 1, text.size(), stderr);
}

namespace {
bool progressFlag = false;
constexpr std::uintmax_t kLargeFileBytes = 16u << 20;
constexpr std::size_t kLargeRoadVertices = 1000000;
}  // namespace

bool progressOn() {
  return progressFlag;
}

void progress(std::string_view text) {
  if (progressFlag) printProgress(text);
}

void printProgress(std::string_view text) {
  std::string line = "roadloop: progress: ";
  line += text;
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

scene::Scene load(const std::string& path) {
  if (path != "-") {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes >= kLargeFileBytes) {
      progressFlag = true;
      progress("reading " + path + " (" + std::to_string(bytes >> 20) + " MiB)");
    }
  }
  try {
    scene::Scene s = timed("read", [&] { return scene::loadScene(path); });
    const std::size_t n = s.road.vertexCount();
    if (n >= kLargeRoadVertices) progressFlag = true;
    progress("the road has " + std::to_string(n) + " vertices in " +
             std::to_string(s.road.rings.size()) + " rings");
    return s;
  } catch (const scene::FileError& e) {
    throw Failure(kBadInput, e.what());
  }
}

void writeOutput(const std::string& path, std::string_view bytes) {
  if (path == "-") {
    std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout) throw Failure(kCannotWrite, "<stdout>: cannot write");
    return;
  }
  try {
    scene::saveFileAtomically(path, bytes);
  } catch (const scene::FileError& e) {
    throw Failure(kCannotWrite, e.what());
  }
}

void refuseObjInJson(const std::string& out, bool json) {
  if (json && out == "-")
    throw Failure(kBadInput,
                  "--out - with --json would mix OBJ into the JSON on stdout; give a file name");
}

std::string formatNumber(double value) {
  if (value == 0.0) return "0";  // also -0: one spelling
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

void requireValidRoad(const std::string& file, const geometry::Validation& validation) {
  if (validation.valid) return;
  for (const geometry::Problem& p : validation.problems)
    printError(file + ": invalid road: " + std::string(geometry::kindName(p.kind)) + ": " +
               p.message);
  throw Failure(kInvalidRoad, file + ": the road is invalid (" +
                                  std::to_string(validation.problems.size()) +
                                  " problems); run `roadloop validate` for details");
}

CLI::Option* addLevelOption(CLI::App& sub, std::optional<int>& level) {
  // Checked on the text, before conversion: "abc", "2147483648" and "-1" get the same answer,
  // and before the scene is read.
  const CLI::Validator levelRange(
      [](std::string& text) -> std::string {
        int value = -1;
        const char* last = text.data() + text.size();
        const auto [end, error] = std::from_chars(text.data(), last, value);
        if (error == std::errc() && end == last && value >= 0 && value <= 6) return "";
        return text + " is not a level: must be an integer 0..6";
      },
      "0..6");
  return sub.add_option("--level", level, "preview level 0..6 (default: the scene's, else 3)")
      ->check(levelRange);
}

int chooseLevel(const scene::Scene& scene, std::optional<int> optionLevel) {
  const int level = optionLevel ? *optionLevel : scene::previewLevel(scene);
  if (level < 0 || level > 6)
    throw Failure(kBadInput, "--level " + std::to_string(level) + ": must be 0..6");
  return level;
}

}  // namespace roadloop::cli
