// Reading scene files (issue 10 item 1): roadloop's reader against simdjson On-Demand and
// nlohmann::json on the same files, each reading the road into the same vectors of dvec2.
// Files: the smooth star (bench/polygons.hpp) of 10^6 and 10^7 vertices written by our own
// serializer as scene v1 and as GeoJSON, generated on first use into ROADLOOP_READ_BENCH_DIR
// (default /tmp/roadloop-read-bench) and kept there.
//
// Rows: ours/parse (parseScene on the text in memory), ours/load (loadScene: the file read
// included), ours/two_passes (the reader that reports errors, once the only one), simdjson and
// nlohmann on the text in memory (simdjson's padded copy made beforehand), simdjson/load (its
// padded_string::load included). bytes_per_second counts the file's bytes. peak_MiB is how much
// the resident set rises while reading once (VmHWM minus VmRSS at the start, in a forked child),
// peak_x_arrays that rise over the 16 bytes per vertex of the result.
// The peers check nothing our reader checks (duplicate keys, ranges, UTF-8 of keys, ...).

#include "roadloop/scene/io.hpp"
#include "support.hpp"

#if __has_include("../scene/src/scene_read.hpp")
#include "../scene/src/scene_read.hpp"
#define ROADLOOP_READ_BENCH_TWO_PASSES 1
#endif

#include <benchmark/benchmark.h>
#include <simdjson.h>
#include <nlohmann/json.hpp>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using roadloop::geometry::Ring;
namespace scene = roadloop::scene;
using roadloop::bench::statusKb;

/// One benchmark file and its text in memory.
struct Input {
  std::size_t vertices = 0;
  bool geojson = false;
  std::string path;
  std::string text;
  simdjson::padded_string padded;
};

std::string benchDir() {
  const char* dir = std::getenv("ROADLOOP_READ_BENCH_DIR");
  return dir ? dir : "/tmp/roadloop-read-bench";
}

/// The file for (vertices, format), written once; only the latest input stays in memory (a
/// 10^7 one is 0.4 GB of text).
const Input& input(std::size_t vertices, bool geojson) {
  static std::unique_ptr<Input> current;
  if (current && current->vertices == vertices && current->geojson == geojson) return *current;
  current.reset();
  auto in = std::make_unique<Input>();
  in->vertices = vertices;
  in->geojson = geojson;
  std::filesystem::create_directories(benchDir());
  in->path = benchDir() + "/star_" + std::to_string(vertices) + (geojson ? ".geojson" : ".json");
  if (!std::filesystem::exists(in->path)) {
    scene::Scene s;
    s.road.rings.push_back(roadloop::bench::starPolygon(vertices, false));
    const std::string text = geojson ? scene::serializeGeoJson(s) : scene::serializeScene(s);
    const std::string tmp = in->path + ".tmp";
    std::ofstream(tmp, std::ios::binary)
        .write(text.data(), static_cast<std::streamsize>(text.size()));
    std::filesystem::rename(tmp, in->path);
  }
  std::ifstream file(in->path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  in->text = bytes.str();
  in->padded = simdjson::padded_string(in->text);
  current = std::move(in);
  return *current;
}

/// Set in the child that measures memory: the peers then use a fresh parser, so that their
/// buffers count (the timed loop reuses one, as a program reading many files would).
bool gFreshParser = false;

/// The rise of the resident set (KiB) while `read` runs once, in a forked child: the heap the
/// parent freed is given back first (else the child would reuse those resident pages), and
/// the high-water mark is reset (clear_refs 5) to the size it starts from.
long peakRiseKb(const std::function<void()>& read) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    gFreshParser = true;
    ::malloc_trim(0);
    std::ofstream("/proc/self/clear_refs") << "5";
    const long before = statusKb("VmRSS");
    read();
    const long rise = statusKb("VmHWM") - before;
    [[maybe_unused]] const auto n = ::write(fds[1], &rise, sizeof rise);
    ::_exit(0);
  }
  ::close(fds[1]);
  long rise = -1;
  if (::read(fds[0], &rise, sizeof rise) != sizeof rise) rise = -1;
  ::close(fds[0]);
  ::waitpid(pid, nullptr, 0);
  return rise;
}

/// A reader under test: the vertex arrays of the file (ring 0 the loop).
using Reader = std::function<std::vector<Ring>(const Input&)>;

void run(benchmark::State& state, std::size_t vertices, bool geojson, const Reader& reader) {
  const Input& in = input(vertices, geojson);
  const Ring expected = roadloop::bench::starPolygon(vertices, false);
  std::vector<Ring> rings;
  for (auto _ : state) {
    rings = reader(in);
    benchmark::DoNotOptimize(rings.data());
    state.PauseTiming();  // the check and freeing the result are no part of reading
    const bool same = rings.size() == 1 && rings[0] == expected;
    rings.clear();
    state.ResumeTiming();
    if (!same) {
      state.SkipWithError("the rings read differ from the star written");
      return;
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * in.text.size()));
  const long rise = peakRiseKb([&] { benchmark::DoNotOptimize(reader(in).data()); });
  state.counters["MB"] = static_cast<double>(in.text.size()) / 1e6;
  state.counters["peak_MiB"] = static_cast<double>(rise) / 1024.0;
  state.counters["peak_x_arrays"] =
      static_cast<double>(rise) * 1024.0 / (16.0 * static_cast<double>(vertices));
}

// ---- the readers ------------------------------------------------------------------------

std::vector<Ring> oursParse(const Input& in) {
  return scene::parseScene(in.text, in.path,
                           in.geojson ? scene::InputFormat::GeoJson : scene::InputFormat::Scene)
      .road.rings;
}

std::vector<Ring> oursLoad(const Input& in) {
  return scene::loadScene(in.path).road.rings;
}

#ifdef ROADLOOP_READ_BENCH_TWO_PASSES
std::vector<Ring> oursTwoPasses(const Input& in) {
  return scene::detail::parseSceneTwoPasses(
             in.text, in.path, in.geojson ? scene::InputFormat::GeoJson : scene::InputFormat::Scene)
      .road.rings;
}
#endif

/// Scene v1's road.loop, or the GeoJSON Feature's rings without their closing positions.
std::vector<Ring> simdjsonRings(simdjson::ondemand::document& doc, bool geojson) {
  std::vector<Ring> rings;
  auto readRing = [&](simdjson::ondemand::array points) {
    Ring ring;
    for (simdjson::ondemand::array point : points) {
      glm::dvec2 p{0.0, 0.0};
      int k = 0;
      for (double v : point) {
        if (k < 2) p[k] = v;
        ++k;
      }
      ring.push_back(p);
    }
    if (geojson && ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
    rings.push_back(std::move(ring));
  };
  if (geojson) {
    for (simdjson::ondemand::array ring : doc["geometry"]["coordinates"].get_array()) {
      readRing(ring);
    }
  } else {
    readRing(doc["road"]["loop"].get_array());
  }
  return rings;
}

simdjson::ondemand::parser& simdjsonParser() {
  static simdjson::ondemand::parser reused;
  static std::unique_ptr<simdjson::ondemand::parser> fresh;
  if (!gFreshParser) return reused;
  fresh = std::make_unique<simdjson::ondemand::parser>();
  return *fresh;
}

std::vector<Ring> simdjsonParse(const Input& in) {
  simdjson::ondemand::document doc = simdjsonParser().iterate(in.padded);
  return simdjsonRings(doc, in.geojson);
}

std::vector<Ring> simdjsonLoad(const Input& in) {
  const simdjson::padded_string text = simdjson::padded_string::load(in.path);
  simdjson::ondemand::document doc = simdjsonParser().iterate(text);
  return simdjsonRings(doc, in.geojson);
}

std::vector<Ring> nlohmannParse(const Input& in) {
  const nlohmann::json j = nlohmann::json::parse(in.text);
  std::vector<Ring> rings;
  auto readRing = [&](const nlohmann::json& points) {
    Ring ring;
    ring.reserve(points.size());
    for (const nlohmann::json& p : points) ring.push_back({p[0].get<double>(), p[1].get<double>()});
    if (in.geojson && ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
    rings.push_back(std::move(ring));
  };
  if (in.geojson) {
    for (const nlohmann::json& ring : j["geometry"]["coordinates"]) readRing(ring);
  } else {
    readRing(j["road"]["loop"]);
  }
  return rings;
}

void registerAll() {
  struct Row {
    const char* name;
    Reader reader;
  };
  const std::vector<Row> rows = {
      {"ours/parse", oursParse},          {"ours/load", oursLoad},
#ifdef ROADLOOP_READ_BENCH_TWO_PASSES
      {"ours/two_passes", oursTwoPasses},
#endif
      {"simdjson/parse", simdjsonParse},  {"simdjson/load", simdjsonLoad},
      {"nlohmann/parse", nlohmannParse},
  };
  for (const std::size_t vertices : {std::size_t{1000000}, std::size_t{10000000}}) {
    for (const bool geojson : {false, true}) {
      for (const Row& row : rows) {
        const std::string name = std::string(row.name) + "/" + (geojson ? "geojson" : "scene") +
                                 "/" + std::to_string(vertices);
        auto* b = benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
          run(state, vertices, geojson, row.reader);
        });
        b->Unit(benchmark::kMillisecond);
        if (vertices > 1000000) b->Iterations(1);  // 0.4 GB a reading: one is enough
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
