// roadloop sample SCENE [--car I] [--rate HZ] [--duration S]: CSV poses of the cars.
#include "common.hpp"

#include "roadloop/anim/interpolate.hpp"
#include "roadloop/anim/sampling.hpp"
#include "roadloop/anim/validation.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

namespace roadloop::cli {

namespace {
constexpr std::uint64_t kMaxRows = 10'000'000;
}

Command addSample(CLI::App& app) {
  struct Args {
    std::string scene;
    std::optional<int> car;
    double rate = 60.0;
    std::optional<double> duration;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("sample", "Print the cars' poses as CSV at a fixed rate");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  sub->add_option("--car", args->car, "only this car (0-based index, file order)");
  sub->add_option("--rate", args->rate, "samples per second (default 60)");
  sub->add_option(
      "--duration", args->duration,
      "sample t < S seconds (a closed car repeats, an open one holds); default: one period");
  return [args]() {
    const scene::Scene s = load(args->scene);
    if (!std::isfinite(args->rate) || args->rate <= 0.0 || args->rate > 1e15)
      throw Failure(kBadInput, "--rate " + formatNumber(args->rate) + ": must be > 0 and finite");
    if (args->duration &&
        (!std::isfinite(*args->duration) || *args->duration < 0.0 || *args->duration > 1e15))
      throw Failure(kBadInput,
                    "--duration " + formatNumber(*args->duration) + ": must be >= 0 and finite");
    std::size_t first = 0, last = s.cars.size();
    if (args->car) {
      if (*args->car < 0 || static_cast<std::size_t>(*args->car) >= s.cars.size())
        throw Failure(kBadInput, "--car " + std::to_string(*args->car) + ": the scene has " +
                                     std::to_string(s.cars.size()) + " cars");
      first = static_cast<std::size_t>(*args->car);
      last = first + 1;
    }
    anim::SampleOptions options;
    options.rateHz = args->rate;
    options.durationS = args->duration;
    std::vector<anim::Timeline> timelines;
    std::uint64_t rows = 0;
    for (std::size_t c = first; c < last; ++c) {
      const auto problems = anim::validateTrack(s.cars[c].track);
      if (!problems.empty())
        throw Failure(kBadInput, args->scene + ": cars[" + std::to_string(c) + "]." +
                                     anim::describe(problems.front()));
      timelines.emplace_back(s.cars[c].track);
      const std::uint64_t n = anim::sampleCount(timelines.back(), options);
      rows = n > kMaxRows ? kMaxRows + 1 : std::min(rows + n, kMaxRows + 1);
    }
    if (rows > kMaxRows)
      throw Failure(kBadInput, args->scene + ": more than 10^7 rows; lower --rate or --duration");

    std::string out = "car,time,x,y,heading_deg,segment,mode,u\n";
    auto flush = [&out]() {
      if (std::fwrite(out.data(), 1, out.size(), stdout) != out.size())
        throw Failure(kCannotWrite, "<stdout>: cannot write");
      out.clear();
    };
    for (std::size_t c = first; c < last; ++c) {
      const std::string car = std::to_string(c);
      for (const anim::SampleRow& row : anim::sample(timelines[c - first], options)) {
        out += car;
        out += ',';
        out += formatNumber(row.time);
        out += ',';
        out += formatNumber(row.pose.position.x);
        out += ',';
        out += formatNumber(row.pose.position.y);
        out += ',';
        out += formatNumber(anim::wrapDeg(row.pose.headingDeg));
        out += ',';
        out += std::to_string(row.segment);
        out += ',';
        out += anim::modeName(row.mode);
        out += ',';
        out += formatNumber(row.u);
        out += '\n';
        if (out.size() > (1u << 20)) flush();
      }
    }
    flush();
    if (std::fflush(stdout) != 0) throw Failure(kCannotWrite, "<stdout>: cannot write");
    return kDone;
  };
}

}  // namespace roadloop::cli
