// roadloop export SCENE --svg FILE.svg [--level K]: a picture readable at a glance: the filled
// road, the control loop, the smooth preview, the cars' keyframes, and problems in red.
// An invalid road is still drawn (exit code 1 says it is invalid).
#include "common.hpp"

#include "roadloop/anim/keyframe.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace roadloop::cli {

namespace {

/// Maps world coordinates (y up) to SVG pixels (y down).
struct View {
  geometry::Bounds bounds;
  double scale = 1.0, pad = 40.0, width = 1000.0, height = 1000.0;

  explicit View(const geometry::Bounds& b) : bounds(b) {
    const glm::dvec2 size = glm::max(b.max - b.min, glm::dvec2(1e-300));
    const double fit = 1000.0;
    scale = fit / std::max(size.x, size.y);
    if (!std::isfinite(scale) || scale <= 0.0) scale = 1.0;
    width = size.x * scale + 2 * pad;
    height = size.y * scale + 2 * pad + 30.0;
  }
  glm::dvec2 map(glm::dvec2 p) const {
    return {(p.x - bounds.min.x) * scale + pad, (bounds.max.y - p.y) * scale + pad + 30.0};
  }
};

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string ringPath(const View& view, const geometry::Ring& ring) {
  std::string d;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const glm::dvec2 p = view.map(ring[i]);
    d += (i ? "L" : "M") + num(p.x) + " " + num(p.y);
  }
  return d + "Z";
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

Command addExport(CLI::App& app) {
  struct Args {
    std::string scene, svg;
    std::optional<int> level;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub =
      app.add_subcommand("export", "Draw the road, its preview and its problems as SVG");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  sub->add_option("--svg", args->svg, "SVG file to write (- for stdout)")->required();
  addLevelOption(*sub, args->level);
  return [args]() {
    const scene::Scene s = load(args->scene);
    const int level = chooseLevel(s, args->level);
    const geometry::Validation v = timed("validate", [&] { return geometry::validate(s.road); });
    geometry::Bounds b = geometry::bounds(s.road);
    if (b.empty()) b = {{0.0, 0.0}, {1.0, 1.0}};
    const View view(b);

    std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(view.width) + "\" height=\"" +
           num(view.height) + "\" viewBox=\"0 0 " + num(view.width) + " " + num(view.height) +
           "\">\n";
    svg += "<rect width=\"100%\" height=\"100%\" fill=\"#eef3e6\"/>\n";
    std::string road;
    for (const geometry::Ring& ring : s.road.rings) road += ringPath(view, ring);
    svg += "<g id=\"road\"><path d=\"" + road +
           "\" fill=\"#9a9a9a\" fill-rule=\"evenodd\" stroke=\"none\"/></g>\n";
    svg += "<g id=\"control\" fill=\"none\" stroke=\"#2b2b2b\" stroke-width=\"1.5\"><path d=\"" +
           road + "\"/></g>\n";
    if (s.road.vertexCount() <= 5000) {
      svg += "<g id=\"vertices\" fill=\"#2b2b2b\">";
      for (const geometry::Ring& ring : s.road.rings)
        for (const glm::dvec2& p : ring) {
          const glm::dvec2 q = view.map(p);
          svg += "<circle cx=\"" + num(q.x) + "\" cy=\"" + num(q.y) + "\" r=\"2.5\"/>";
        }
      svg += "</g>\n";
    }
    // The preview of each ring that can be smoothed, even when the road is invalid.
    const double points = static_cast<double>(s.road.vertexCount()) * (1 << level);
    if (points <= 1e7) {
      std::string d;
      for (const geometry::Ring& ring : s.road.rings) {
        if (ring.size() < 3) continue;
        try {
          geometry::PreviewOptions options;
          options.level = level;
          const geometry::Preview p = geometry::preview(geometry::Road{{ring}}, options);
          d += ringPath(view, p.rings.at(0));
        } catch (const std::exception&) {
          // A ring OpenSubdiv cannot take is drawn without its preview.
        }
      }
      svg +=
          "<g id=\"preview\" fill=\"none\" stroke=\"#1f6fd0\" stroke-width=\"2\" "
          "stroke-dasharray=\"6 3\"><path d=\"" +
          d + "\"/></g>\n";
    }
    // Cars: each keyframe as a pale copy, keyframe 0 solid.
    svg += "<g id=\"cars\">";
    const glm::dvec2 defaultSize = scene::defaultCarSize(s);
    for (const scene::Car& car : s.cars) {
      const glm::dvec2 size = scene::carSize(car, defaultSize) * view.scale;
      const std::string color = car.color.value_or("#d03030");
      for (std::size_t k = 0; k < car.track.keyframes.size(); ++k) {
        const anim::Keyframe& kf = car.track.keyframes[k];
        const glm::dvec2 c = view.map(kf.position);
        svg += "<rect x=\"" + num(-size.x / 2) + "\" y=\"" + num(-size.y / 2) + "\" width=\"" +
               num(size.x) + "\" height=\"" + num(size.y) + "\" fill=\"" + escape(color) +
               "\" fill-opacity=\"" + (k == 0 ? "1" : "0.35") +
               "\" stroke=\"#000\" "
               "stroke-width=\"0.5\" transform=\"translate(" +
               num(c.x) + " " + num(c.y) + ") rotate(" + num(-kf.headingDeg) + ")\"/>";
      }
    }
    svg += "</g>\n";
    // Problems: the edges they name in red, the point circled.
    svg += "<g id=\"problems\" stroke=\"#e0201a\" fill=\"none\" stroke-width=\"3\">";
    for (const geometry::Problem& p : v.problems) {
      const bool twoRings = p.rings.size() == 2;
      const bool edgesNamed = p.kind == geometry::ProblemKind::SelfIntersection ||
                              p.kind == geometry::ProblemKind::HoleCrossesLoop ||
                              p.kind == geometry::ProblemKind::HolesIntersect;
      if (edgesNamed) {
        for (std::size_t k = 0; k < 2 && k < p.indices.size(); ++k) {
          const int r = twoRings ? p.rings[k] : p.rings[0];
          const geometry::Ring& ring = s.road.rings[static_cast<std::size_t>(r)];
          const std::size_t i = static_cast<std::size_t>(p.indices[k]);
          const glm::dvec2 a = view.map(ring[i]), c = view.map(ring[(i + 1) % ring.size()]);
          svg += "<line x1=\"" + num(a.x) + "\" y1=\"" + num(a.y) + "\" x2=\"" + num(c.x) +
                 "\" y2=\"" + num(c.y) + "\"/>";
        }
      }
      if (p.kind == geometry::ProblemKind::HoleOutside) {
        svg += "<path d=\"" + ringPath(view, s.road.rings[static_cast<std::size_t>(p.rings[0])]) +
               "\"/>";
      }
      if (p.kind != geometry::ProblemKind::NonFinite) {
        const glm::dvec2 q = view.map(p.point);
        svg += "<circle cx=\"" + num(q.x) + "\" cy=\"" + num(q.y) + "\" r=\"8\"><title>" +
               escape(p.message) + "</title></circle>";
      }
    }
    svg += "</g>\n";
    const std::string title =
        args->scene + ": " +
        (v.valid ? "valid road"
                 : "INVALID road, " + std::to_string(v.problems.size()) +
                       (v.problems.size() == 1 ? " problem" : " problems") + " (red)") +
        ", " + std::to_string(v.vertices) + " vertices, preview level " + std::to_string(level);
    svg += "<text x=\"" + num(view.pad) +
           "\" y=\"24\" font-family=\"sans-serif\" font-size=\"16\" fill=\"" +
           std::string(v.valid ? "#222" : "#c01010") + "\">" + escape(title) + "</text>\n";
    svg += "</svg>\n";
    writeOutput(args->svg, svg);
    return v.valid ? kDone : kInvalidRoad;
  };
}

}  // namespace roadloop::cli
