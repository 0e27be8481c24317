#include "roadloop/scene/report.hpp"

#include "roadloop/geometry/locate.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <string>

namespace roadloop::scene {
namespace {

nlohmann::ordered_json pointJson(glm::dvec2 p) {
  return nlohmann::ordered_json::array({p.x, p.y});
}

}  // namespace

nlohmann::ordered_json orientationJson(geometry::Orientation orientation) {
  switch (orientation) {
    case geometry::Orientation::CounterClockwise:
      return "ccw";
    case geometry::Orientation::Clockwise:
      return "cw";
    case geometry::Orientation::Degenerate:
      break;
  }
  return nullptr;
}

nlohmann::ordered_json problemJson(const geometry::Problem& p) {
  using geometry::ProblemKind;
  nlohmann::ordered_json j;
  j["kind"] = std::string(geometry::kindName(p.kind));
  switch (p.kind) {
    case ProblemKind::NonFinite:
    case ProblemKind::DuplicateVertex:
      j["ring"] = p.rings.at(0);
      j["vertices"] = p.indices;
      break;
    case ProblemKind::TooFewVertices:
    case ProblemKind::HoleOutside:
      j["ring"] = p.rings.at(0);
      break;
    case ProblemKind::SelfIntersection:
      j["ring"] = p.rings.at(0);
      j["edges"] = p.indices;
      break;
    case ProblemKind::HoleCrossesLoop:
    case ProblemKind::HolesIntersect:
      j["rings"] = p.rings;
      j["edges"] = p.indices;
      break;
    case ProblemKind::DisconnectedInterior:
      break;
  }
  if (p.kind != ProblemKind::NonFinite) j["point"] = {p.point.x, p.point.y};
  j["message"] = p.message;
  return j;
}

ValidateResult validateScene(const Scene& scene) {
  ValidateResult result;
  result.validation = geometry::validate(scene.road);
  if (scene.cars.empty()) return result;
  // checkScene needs a locator only for a valid road (an invalid one has no inside).
  std::optional<geometry::RoadLocator> locator;
  if (result.validation.valid) locator.emplace(scene.road);
  result.warnings = checkScene(scene, locator ? &*locator : nullptr);
  return result;
}

nlohmann::ordered_json warningJson(const Warning& w) {
  nlohmann::ordered_json j;
  j["kind"] = std::string(kindName(w.kind));
  j["car"] = w.car;
  if (w.kind == WarningKind::OffRoad) {
    j["intervals"] = nlohmann::ordered_json::array();
    for (const auto& [t0, t1] : w.intervals) j["intervals"].push_back({t0, t1});
  } else {
    j["segment"] = w.segment;
    j["factor"] = w.factor;
  }
  return j;
}

nlohmann::ordered_json validateJson(const Scene& scene, const ValidateResult& result) {
  const geometry::Validation& v = result.validation;
  nlohmann::ordered_json j;
  j["valid"] = v.valid;
  j["orientation"] = orientationJson(v.orientation);
  j["vertices"] = v.vertices;
  j["area"] = v.area;
  j["perimeter"] = v.perimeter;
  j["problems"] = nlohmann::ordered_json::array();
  for (const geometry::Problem& p : v.problems) j["problems"].push_back(problemJson(p));
  j["warnings"] = nlohmann::ordered_json::array();
  for (const Warning& w : result.warnings) j["warnings"].push_back(warningJson(w));
  j["rings"] = scene.road.rings.size();
  return j;
}

bool appendCleanValidateJson(std::string& out, const Scene& scene, const ValidateResult& result) {
  const geometry::Validation& v = result.validation;
  if (!v.problems.empty() || !result.warnings.empty()) return false;
  // Numbers as nlohmann's serializer writes them: integers in decimal, doubles by its
  // shortest round-trip to_chars, non-finite ones as null.
  char number[64];
  const auto integer = [&](std::size_t n) {
    const auto [end, ec] = std::to_chars(number, number + sizeof number, n);
    out.append(number, end);
  };
  const auto real = [&](double x) {
    if (!std::isfinite(x)) {
      out += "null";
      return;
    }
    out.append(number, nlohmann::detail::to_chars(number, number + sizeof number, x));
  };
  out += v.valid ? "\"valid\":true" : "\"valid\":false";
  switch (v.orientation) {
    case geometry::Orientation::CounterClockwise:
      out += ",\"orientation\":\"ccw\"";
      break;
    case geometry::Orientation::Clockwise:
      out += ",\"orientation\":\"cw\"";
      break;
    case geometry::Orientation::Degenerate:
      out += ",\"orientation\":null";
      break;
  }
  out += ",\"vertices\":";
  integer(v.vertices);
  out += ",\"area\":";
  real(v.area);
  out += ",\"perimeter\":";
  real(v.perimeter);
  out += ",\"problems\":[],\"warnings\":[],\"rings\":";
  integer(scene.road.rings.size());
  return true;
}

nlohmann::ordered_json checkJson(const CheckResult& r) {
  nlohmann::ordered_json j;
  j["valid"] = r.validation.valid;
  j["findings"] = nlohmann::ordered_json::array();
  for (const Finding& f : r.findings) {
    nlohmann::ordered_json fj;
    fj["kind"] = std::string(kindName(f.kind));
    if (f.kind == Finding::Kind::BodyOffRoad) {
      fj["car"] = f.car;
    } else {
      fj["cars"] = nlohmann::ordered_json::array({f.car, f.other});
    }
    fj["intervals"] = nlohmann::ordered_json::array();
    for (const auto& [t0, t1] : f.intervals) fj["intervals"].push_back({t0, t1});
    j["findings"].push_back(fj);
  }
  j["cars"] = nlohmann::ordered_json::array();
  for (const Clearance& c : r.cars) {
    nlohmann::ordered_json cj;
    cj["car"] = c.car;
    cj["min_clearance"] = c.distance ? nlohmann::ordered_json(*c.distance) : nullptr;
    cj["time"] = c.distance ? nlohmann::ordered_json(c.time) : nullptr;
    cj["point"] = c.distance ? pointJson(c.point) : nullptr;
    j["cars"].push_back(cj);
  }
  j["rings"] = nlohmann::ordered_json::array();
  for (const RingRadius& ring : r.rings) {
    j["rings"].push_back(
        {{"ring", ring.ring}, {"min_radius", ring.radius}, {"point", pointJson(ring.point)}});
  }
  j["horizon"] = r.horizon;
  j["samples_per_car"] = r.samplesPerCar;
  return j;
}

}  // namespace roadloop::scene
