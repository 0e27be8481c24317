// roadloop check SCENE [--json] [--rate HZ] [--until T] [--level K]: SPEC section 7's road
// checks: bodies off the road, collisions, clearance per car, least radius per preview ring.
#include "common.hpp"

#include "roadloop/scene/report.hpp"

#include <cerrno>
#include <cstdlib>
#include <iostream>

namespace roadloop::cli {
namespace {

// A number option given as text: the whole text must be a number (strtod), else exit 2.
double parseNumber(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw Failure(kBadInput, option + " " + text + ": not a number");
  }
  return v;
}

}  // namespace

Command addCheck(CLI::App& app) {
  struct Args {
    std::string scene, rate, until;
    bool json = false;
    std::optional<int> level;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "check", "Check car bodies against the road and each other, clearance and curvature");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  sub->add_flag("--json", args->json, "print one JSON object");
  sub->add_option("--rate", args->rate, "samples per second (default 60, at most 10000)");
  sub->add_option("--until", args->until, "horizon in seconds (default: the longest car run)");
  addLevelOption(*sub, args->level);
  return [args]() {
    scene::CheckOptions options;
    if (!args->rate.empty()) options.rateHz = parseNumber("--rate", args->rate);
    if (!args->until.empty()) options.until = parseNumber("--until", args->until);
    const scene::Scene s = load(args->scene);
    chooseLevel(s, args->level);  // the limit curve is the same at every level; K is checked
    try {
      scene::checkSamples(s, options, nullptr);
    } catch (const scene::CheckError& e) {
      throw Failure(kBadInput, e.what());
    }
    options.progress = [](std::uint64_t done, std::uint64_t total) {
      printProgress("check: " + std::to_string(done) + " of " + std::to_string(total) +
                    " body samples");
    };
    const scene::CheckResult r = timed("check", [&] { return scene::checkRoad(s, options); });
    const auto carName = [&](std::size_t c) {
      return s.cars[c].name.value_or("car " + std::to_string(c));
    };
    if (args->json) {
      std::cout << scene::checkJson(r).dump(2) << '\n';
    } else {
      std::cout << args->scene << ": " << (r.validation.valid ? "valid" : "INVALID") << " road, "
                << s.cars.size() << (s.cars.size() == 1 ? " car, " : " cars, ") << r.samplesPerCar
                << " samples each over " << formatNumber(r.horizon) << " s, " << r.findings.size()
                << (r.findings.size() == 1 ? " finding" : " findings") << '\n';
      for (const geometry::Problem& p : r.validation.problems)
        std::cout << "  " << geometry::kindName(p.kind) << ": " << p.message << '\n';
      for (const scene::Finding& f : r.findings) {
        std::cout << "  " << scene::kindName(f.kind) << ": " << carName(f.car);
        if (f.kind == scene::Finding::Kind::Collision) std::cout << " and " << carName(f.other);
        for (const auto& [t0, t1] : f.intervals)
          std::cout << " [" << formatNumber(t0) << " s, " << formatNumber(t1) << " s]";
        std::cout << '\n';
      }
      for (const scene::Clearance& c : r.cars) {
        std::cout << "  " << carName(c.car) << ": ";
        if (c.distance) {
          std::cout << "least clearance " << formatNumber(*c.distance) << " at "
                    << formatNumber(c.time) << " s, to (" << formatNumber(c.point.x) << ", "
                    << formatNumber(c.point.y) << ")\n";
        } else {
          std::cout << "never wholly on the road\n";
        }
      }
      for (const scene::RingRadius& ring : r.rings) {
        std::cout << "  "
                  << (ring.ring == 0 ? std::string("loop")
                                     : "hole " + std::to_string(ring.ring - 1))
                  << ": least radius of curvature " << formatNumber(ring.radius) << " at ("
                  << formatNumber(ring.point.x) << ", " << formatNumber(ring.point.y) << ")\n";
      }
    }
    return r.validation.valid && r.findings.empty() ? kDone : kInvalidRoad;
  };
}

}  // namespace roadloop::cli
