#include "roadloop/render/svg.hpp"

#include "roadloop/render/shapes.hpp"
#include "roadloop/render/tessellate.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace roadloop::render {

namespace {

bool finite(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// Pixel coordinates to 1/100 px: finer than any screen shows, and short.
void appendNumber(std::string& out, double v) {
  std::array<char, 400> buffer;  // fixed notation of the largest double fits
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), v, std::chars_format::fixed, 2);
  if (error != std::errc()) {
    out += '0';
    return;
  }
  std::string_view text(buffer.data(), static_cast<std::size_t>(end - buffer.data()));
  while (text.back() == '0') text.remove_suffix(1);
  if (text.back() == '.') text.remove_suffix(1);
  if (text == "-0") text = "0";
  out += text;
}

std::string number(double v) {
  std::string s;
  appendNumber(s, v);
  return s;
}

void appendColor(std::string& out, const char* attribute, const Color& c) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::array<std::uint8_t, 4> rgba = toRgba8(c);
  out += ' ';
  out += attribute;
  out += "=\"#";
  for (int i = 0; i < 3; ++i) {
    out += kHex[rgba[i] >> 4];
    out += kHex[rgba[i] & 15];
  }
  out += '"';
  if (rgba[3] != 255) {
    out += ' ';
    out += attribute;
    out += "-opacity=\"";
    appendNumber(out, rgba[3] / 255.0);
    out += '"';
  }
}

// Text as XML character data: markup escaped, control characters and bytes that are not UTF-8
// replaced by U+FFFD (XML 1.0 allows neither).
void appendText(std::string& out, std::string_view text) {
  static constexpr std::string_view kReplacement = "\xEF\xBF\xBD";
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '<')
        out += "&lt;";
      else if (c == '>')
        out += "&gt;";
      else if (c == '&')
        out += "&amp;";
      else if (c == '"')
        out += "&quot;";
      else if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
        out += kReplacement;
      else
        out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, continuation bytes 10xxxxxx, no overlong
    // forms, no surrogates, nothing above U+10FFFF.
    const std::size_t length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
    bool ok = length > 0 && c <= 0xF4 && i + length <= text.size();
    std::uint32_t code = length == 4 ? c & 7u : length == 3 ? c & 15u : c & 31u;
    for (std::size_t k = 1; ok && k < length; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      ok = (b & 0xC0) == 0x80;
      code = (code << 6) | (b & 0x3Fu);
    }
    ok = ok && !(length == 3 && code < 0x800) && !(length == 4 && code < 0x10000) &&
         !(code >= 0xD800 && code <= 0xDFFF) && code <= 0x10FFFF && code != 0xFFFE &&
         code != 0xFFFF;
    if (ok) {
      out += text.substr(i, length);
      i += length;
    } else {
      out += kReplacement;
      ++i;
    }
  }
}

std::string_view partName(Part part) {
  switch (part) {
    case Part::Road:
      return "road";
    case Part::Trajectory:
      return "trajectories";
    case Part::Control:
      return "control";
    case Part::Vertex:
      return "vertices";
    case Part::Preview:
      return "preview";
    case Part::Keyframe:
      return "keyframes";
    case Part::Selection:
      return "selection";
    case Part::Problem:
      return "problems";
    case Part::Car:
      return "cars";
    case Part::Comb:
      return "curvature-comb";
    case Part::Check:
      return "checks";
    case Part::Other:
      break;
  }
  return {};
}

/// Writes the document; each run of one kind and Part goes into a <g> with an id of its own.
class Writer {
 public:
  Writer(const Camera& camera, int width, int height, std::string& out)
      : camera_(camera), width_(width), height_(height), out_(out) {}

  void pixel(glm::vec2 world) {
    const glm::dvec2 p = camera_.toPixel(glm::dvec2(world), width_, height_);
    appendNumber(out_, p.x);
    out_ += ' ';
    appendNumber(out_, p.y);
  }
  glm::dvec2 toPixel(glm::vec2 world) const {
    return camera_.toPixel(glm::dvec2(world), width_, height_);
  }
  double pixels(double worldLength) const { return worldLength / camera_.unitsPerPixel; }
  double unitsPerPixel() const { return camera_.unitsPerPixel; }

  /// Opens the group of `part` within `kind` (closing the previous one) unless it is open.
  void group(std::string_view kind, Part part, std::string_view attributes) {
    if (open_ && kind == kind_ && part == part_) return;
    close();
    std::string id(part == Part::Other ? kind : partName(part));
    if (used_[id]++ > 0) {
      id += '-';
      id += kind;
      if (const int n = used_[id]++; n > 0) id += '-' + std::to_string(n + 1);
    }
    out_ += "<g id=\"" + id + "\"";
    if (!attributes.empty()) {
      out_ += ' ';
      out_ += attributes;
    }
    out_ += ">\n";
    open_ = true;
    kind_ = kind;
    part_ = part;
  }
  void close() {
    if (open_) out_ += "</g>\n";
    open_ = false;
  }
  std::string& out() { return out_; }

 private:
  const Camera& camera_;
  int width_, height_;
  std::string& out_;
  std::map<std::string, int, std::less<>> used_;
  bool open_ = false;
  std::string_view kind_;
  Part part_ = Part::Other;
};

// The outline of a batch's triangles as closed loops, each triangle turned counter-clockwise
// first: edges two triangles share cancel, so a filled road of n vertices costs n points
// instead of its 3 (n - 2) corners, and has no seams between triangles. Filled by the nonzero
// rule, the loops cover exactly the triangles' union, what the GL backend fills.
std::vector<std::vector<glm::vec2>> outline(const TriangleBatch& batch) {
  std::vector<glm::vec2> points;
  std::unordered_map<std::uint64_t, std::uint32_t> ids;
  const auto id = [&](glm::vec2 p) {
    p += glm::vec2(0.0f);  // -0 and 0 are one point
    const std::uint64_t key =
        std::uint64_t{std::bit_cast<std::uint32_t>(p.x)} << 32 | std::bit_cast<std::uint32_t>(p.y);
    const auto [at, added] = ids.try_emplace(key, static_cast<std::uint32_t>(points.size()));
    if (added) points.push_back(p);
    return at->second;
  };
  // Directed edges left after cancelling each against its reverse, with multiplicity.
  std::unordered_map<std::uint64_t, std::uint32_t> edges;
  const auto edgeKey = [](std::uint32_t a, std::uint32_t b) { return std::uint64_t{a} << 32 | b; };
  const auto addEdge = [&](std::uint32_t a, std::uint32_t b) {
    const auto reverse = edges.find(edgeKey(b, a));
    if (reverse != edges.end()) {
      if (--reverse->second == 0) edges.erase(reverse);
      return;
    }
    ++edges[edgeKey(a, b)];
  };
  const std::size_t n = batch.triangleCount();
  ids.reserve(!batch.shared && batch.indices.empty() ? 3 * n / 2 : batch.vertices.size());
  edges.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<std::array<glm::vec2, 3>> corners = batch.triangle(i);
    if (!corners) continue;
    const std::array<glm::vec2, 3>& t = *corners;
    if (!finite(t[0]) || !finite(t[1]) || !finite(t[2])) continue;
    const glm::dvec2 u = glm::dvec2(t[1]) - glm::dvec2(t[0]);
    const glm::dvec2 v = glm::dvec2(t[2]) - glm::dvec2(t[0]);
    const double cross = u.x * v.y - u.y * v.x;
    if (!(cross != 0.0)) continue;  // covers nothing
    const std::uint32_t a = id(t[0]);
    std::uint32_t b = id(t[1]), c = id(t[2]);
    if (cross < 0.0) std::swap(b, c);
    addEdge(a, b);
    addEdge(b, c);
    addEdge(c, a);
  }
  // Every point has as many edges in as out: a walk along unused edges from a point can only
  // stop back at it.
  std::vector<std::uint32_t> first(points.size() + 1, 0);
  for (const auto& [key, count] : edges) first[(key >> 32) + 1] += count;
  for (std::size_t i = 1; i < first.size(); ++i) first[i] += first[i - 1];
  std::vector<std::uint32_t> next(first.back());
  std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
  for (const auto& [key, count] : edges)
    for (std::uint32_t k = 0; k < count; ++k)
      next[fill[key >> 32]++] = static_cast<std::uint32_t>(key & 0xffffffffu);
  std::vector<std::uint32_t> used(first.begin(), first.end() - 1);  // next unused edge per point
  std::vector<std::vector<glm::vec2>> loops;
  for (std::uint32_t start = 0; start < points.size(); ++start) {
    while (used[start] < first[start + 1]) {
      std::vector<glm::vec2>& loop = loops.emplace_back();
      std::uint32_t at = start;
      do {
        loop.push_back(points[at]);
        at = next[used[at]++];
      } while (at != start && used[at] < first[at + 1]);
    }
  }
  return loops;
}

void writeTriangles(const TriangleBatch& batch, Writer& w) {
  w.group("triangles", batch.part, "");
  std::string& out = w.out();
  out += "<path";
  appendColor(out, "fill", batch.color);
  out += " fill-rule=\"nonzero\" d=\"";
  for (const std::vector<glm::vec2>& loop : outline(batch)) {
    out += 'M';
    for (std::size_t i = 0; i < loop.size(); ++i) {
      if (i) out += ' ';
      w.pixel(loop[i]);
    }
    out += 'Z';
  }
  out += "\"/>\n";
}

void writePolyline(const Polyline& line, std::vector<glm::vec2>& points, Writer& w) {
  if (!std::isfinite(line.widthPx)) return;
  // The points the GL backend draws through (closer than half a pixel merged), stroked with
  // its width, mitre limit and dash pattern.
  w.group("lines", line.part,
          "fill=\"none\" stroke-linejoin=\"miter\" stroke-miterlimit=\"" +
              number(detail::kMaxMiter) + "\"");
  const bool closed = detail::simplifyPolyline(line, w.unitsPerPixel(), points);
  if (points.size() < 2) return;
  std::string& out = w.out();
  if (points.size() == 2 && !closed) {
    out += "<line x1=\"";
    const glm::dvec2 a = w.toPixel(points[0]), b = w.toPixel(points[1]);
    appendNumber(out, a.x);
    out += "\" y1=\"";
    appendNumber(out, a.y);
    out += "\" x2=\"";
    appendNumber(out, b.x);
    out += "\" y2=\"";
    appendNumber(out, b.y);
    out += '"';
  } else {
    out += "<path d=\"M";
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i) out += ' ';
      w.pixel(points[i]);
    }
    if (closed) out += 'Z';
    out += '"';
  }
  appendColor(out, "stroke", line.color);
  out += " stroke-width=\"";
  appendNumber(out, std::max(line.widthPx, detail::kMinLineWidthPx));
  out += '"';
  if (line.dashed) {
    out += " stroke-dasharray=\"";
    appendNumber(out, kDashPx);
    out += ' ';
    appendNumber(out, kDashGapPx);
    out += '"';
  }
  out += "/>\n";
}

void appendRoundedRect(std::string& out, double halfX, double halfY, double radius,
                       const Color& fill) {
  out += "<rect x=\"";
  appendNumber(out, -halfX);
  out += "\" y=\"";
  appendNumber(out, -halfY);
  out += "\" width=\"";
  appendNumber(out, 2.0 * halfX);
  out += "\" height=\"";
  appendNumber(out, 2.0 * halfY);
  out += '"';
  if (radius > 0.0) {
    out += " rx=\"";
    appendNumber(out, radius);
    out += '"';
  }
  appendColor(out, "fill", fill);
  out += "/>";
}

Color scaled(const Color& c, float factor) {
  return {c.r * factor, c.g * factor, c.b * factor, 1.0f};
}

void writeCar(const CarInstance& car, Writer& w) {
  w.group("cars", car.part, "");
  if (!finite(car.position) || !std::isfinite(car.headingRad) || !finite(car.size)) return;
  // The GL car shader's shape: a rounded rectangle with a dark rim and a darker windscreen
  // towards its front; off road, an orange halo with a dark edge.
  using namespace detail;
  const double hx = std::max(w.pixels(0.5 * car.size.x), double{kCarMinHalfLengthPx});
  const double hy = std::max(w.pixels(0.5 * car.size.y), double{kCarMinHalfWidthPx});
  const double radius = kCarCornerRadius * std::min(hx, hy);
  const double rim =
      std::clamp(kCarRimFraction * std::min(hx, hy), double{kCarRimMinPx}, double{kCarRimMaxPx});
  const Color body{car.color.r, car.color.g, car.color.b, 1.0f};
  std::string& out = w.out();
  const glm::dvec2 c = w.toPixel(car.position);
  out += "<g transform=\"translate(";
  appendNumber(out, c.x);
  out += ' ';
  appendNumber(out, c.y);
  out += ") rotate(";
  // Pixels are y down: a counter-clockwise heading is a negative SVG rotation.
  appendNumber(out, -static_cast<double>(car.headingRad) * 180.0 / std::numbers::pi);
  out += ")\"";
  const std::uint8_t alpha = toRgba8(car.color)[3];
  if (alpha != 255) {
    out += " opacity=\"";
    appendNumber(out, alpha / 255.0);
    out += '"';
  }
  out += '>';
  if (car.offRoad) {
    appendRoundedRect(out, hx + kHaloPx, hy + kHaloPx, radius + kHaloPx, kHaloEdgeColor);
    appendRoundedRect(out, hx + kHaloEdgePx, hy + kHaloEdgePx, radius + kHaloEdgePx, kHaloColor);
  }
  appendRoundedRect(out, hx, hy, radius, scaled(body, kCarRimShade));
  appendRoundedRect(out, hx - rim, hy - rim, std::max(radius - rim, 0.0), body);
  out += "<rect x=\"";
  appendNumber(out, kWindscreenFrom * hx);
  out += "\" y=\"";
  appendNumber(out, -kWindscreenHalfWidth * hy);
  out += "\" width=\"";
  appendNumber(out, (kWindscreenTo - kWindscreenFrom) * hx);
  out += "\" height=\"";
  appendNumber(out, 2.0 * kWindscreenHalfWidth * hy);
  out += '"';
  appendColor(out, "fill", scaled(body, kWindscreenShade));
  out += "/></g>\n";
}

void writeMarker(const Marker& m, Writer& w) {
  w.group("markers", m.part, "");
  if (!finite(m.position) || !std::isfinite(m.sizePx)) return;
  // The GL marker shader's shapes: r the outer radius, t the stroke of rings and crosses.
  const double r = 0.5 * std::max(m.sizePx, 0.0f);
  const double t = std::max(double{detail::kMarkerStrokeMinPx}, detail::kMarkerStrokeFraction * r);
  const glm::dvec2 c = w.toPixel(m.position);
  std::string& out = w.out();
  switch (m.shape) {
    case Marker::Shape::Disc:
    case Marker::Shape::Ring:
      out += "<circle cx=\"";
      appendNumber(out, c.x);
      out += "\" cy=\"";
      appendNumber(out, c.y);
      out += "\" r=\"";
      if (m.shape == Marker::Shape::Disc) {
        appendNumber(out, r);
        out += '"';
        appendColor(out, "fill", m.color);
      } else {
        appendNumber(out, std::max(r - 0.5 * t, 0.0));
        out += "\" fill=\"none\"";
        appendColor(out, "stroke", m.color);
        out += " stroke-width=\"";
        appendNumber(out, t);
        out += '"';
      }
      break;
    case Marker::Shape::Square:
      out += "<rect x=\"";
      appendNumber(out, c.x - r);
      out += "\" y=\"";
      appendNumber(out, c.y - r);
      out += "\" width=\"";
      appendNumber(out, 2.0 * r);
      out += "\" height=\"";
      appendNumber(out, 2.0 * r);
      out += '"';
      appendColor(out, "fill", m.color);
      break;
    case Marker::Shape::Cross: {
      const double a = r * std::numbers::sqrt2 / 2.0;
      // Two strokes, "Mx yLx y" each: the diagonals of the marker's square.
      const auto to = [&](char command, double x, double y) {
        out += command;
        appendNumber(out, x);
        out += ' ';
        appendNumber(out, y);
      };
      out += "<path d=\"";
      to('M', c.x - a, c.y - a);
      to('L', c.x + a, c.y + a);
      to('M', c.x - a, c.y + a);
      to('L', c.x + a, c.y - a);
      out += "\" fill=\"none\"";
      appendColor(out, "stroke", m.color);
      out += " stroke-width=\"";
      appendNumber(out, t);
      out += '"';
      break;
    }
  }
  out += "/>\n";
}

}  // namespace

std::string drawListToSvg(const DrawList& list, const Camera& camera, int width, int height,
                          const SvgOptions& options) {
  width = std::max(width, 1);
  height = std::max(height, 1);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
         "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) +
         " " + std::to_string(height) + "\">\n";
  out += "<rect id=\"background\" width=\"100%\" height=\"100%\"";
  appendColor(out, "fill", list.background);
  out += "/>\n";
  const bool drawable = camera.unitsPerPixel > 0.0 && std::isfinite(camera.unitsPerPixel) &&
                        std::isfinite(camera.centre.x) && std::isfinite(camera.centre.y);
  if (drawable) {
    Writer w(camera, width, height, out);
    for (const TriangleBatch& batch : list.triangles) writeTriangles(batch, w);
    std::vector<glm::vec2> points;
    for (const Polyline& line : list.polylines) writePolyline(line, points, w);
    for (const CarInstance& car : list.cars) writeCar(car, w);
    for (const Marker& m : list.markers) writeMarker(m, w);
    w.close();
  }
  if (!options.title.empty()) {
    out += "<text id=\"title\" x=\"12\" y=\"24\" font-family=\"sans-serif\" font-size=\"16\"";
    appendColor(out, "fill", options.titleColor);
    out += '>';
    appendText(out, options.title);
    out += "</text>\n";
  }
  out += "</svg>\n";
  return out;
}

}  // namespace roadloop::render
