// Writing scene v1 and GeoJSON text. The JSON text is written here directly rather than by
// nlohmann::json::dump so that ring points and keyframes sit one per line (large roads stay
// readable and diff cleanly) and known keys come in a fixed order before the unknown ones.
// GeoJSON is written in the shape it was read in (GeoJsonSource), members in their order.

#include "roadloop/scene/io.hpp"

#include "json_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>

namespace roadloop::scene {
namespace {

using detail::JsonPath;

bool isScalar(const Extra& v) {
  return !v.is_object() && !v.is_array();
}

class Writer {
 public:
  std::string take() { return std::move(out_); }
  void reserve(std::size_t bytes) { out_.reserve(bytes); }

  void scene(const Scene& scene) {
    const JsonPath root;
    out_ += '{';
    Members top(*this, 0, false);
    top.key("format");
    out_ += "\"roadloop-scene\"";
    top.key("version");
    out_ += '1';
    top.key("road");
    road(scene, 1, root.key("road"));
    top.key("cars");
    cars(scene.cars, 1, root.key("cars"));
    if (scene.settings) {
      top.key("settings");
      settings(*scene.settings, 1, root.key("settings"));
    }
    extras(scene.extra, {"format", "version", "road", "cars", "settings"}, top, 0, root);
    top.close();
    out_ += '\n';
  }

  void geojson(const Scene& scene) {
    const GeoJsonSource source = scene.geojson ? *scene.geojson : defaultSource();
    const JsonPath root;
    const Extra* members = &source.polygon;
    if (source.kind == GeoJsonSource::Kind::Feature) members = &source.feature;
    if (source.kind == GeoJsonSource::Kind::FeatureCollection) members = &source.collection;
    geoObject(scene, source, source.kind, *members, 0, root);
    out_ += '\n';
  }

 private:
  /// The members of one object being written, multi-line at `level` or on one line.
  class Members {
   public:
    Members(Writer& writer, int level, bool oneLine)
        : writer_(writer), level_(level), oneLine_(oneLine) {}

    /// Starts member `name`: separator, indentation and the quoted key with ": ".
    void key(std::string_view name) {
      std::string& out = writer_.out_;
      if (oneLine_) {
        if (!first_) out += ", ";
      } else {
        if (!first_) out += ',';
        writer_.newline(level_ + 1);
      }
      first_ = false;
      detail::appendQuoted(out, name);
      out += ": ";
    }
    /// Writes the closing brace.
    void close() {
      if (!oneLine_ && !first_) writer_.newline(level_);
      writer_.out_ += '}';
    }

   private:
    Writer& writer_;
    int level_;
    bool oneLine_;
    bool first_ = true;
  };

  /// A Feature with empty properties, for a scene that was not read from GeoJSON.
  static GeoJsonSource defaultSource() {
    GeoJsonSource source;
    source.kind = GeoJsonSource::Kind::Feature;
    source.feature = {{"type", nullptr}, {"properties", Extra::object()}, {"geometry", nullptr}};
    source.polygon = {{"type", nullptr}, {"coordinates", nullptr}};
    return source;
  }

  /// One GeoJSON object of the kind `kind` (the FeatureCollection, the Feature or the
  /// Polygon), its members in their kept order; type, the child and the roadloop member are
  /// added when the kept members lack them.
  void geoObject(const Scene& scene, const GeoJsonSource& source, GeoJsonSource::Kind kind,
                 const Extra& kept, int level, const JsonPath& path) {
    using Kind = GeoJsonSource::Kind;
    const char* type = kind == Kind::FeatureCollection ? "FeatureCollection"
                       : kind == Kind::Feature         ? "Feature"
                                                       : "Polygon";
    const std::string_view child = kind == Kind::FeatureCollection ? "features"
                                   : kind == Kind::Feature         ? "geometry"
                                                                   : "coordinates";
    const bool carrier = kind == Kind::Feature || source.kind == Kind::Polygon;
    const bool wantsRoadloop = !scene.cars.empty() || scene.settings.has_value() ||
                               !scene.road.corners.empty() || !source.roadloop.empty();
    std::vector<std::string_view> keys;
    if (kept.is_object()) {
      for (const auto& item : kept.items()) keys.push_back(item.key());
    }
    auto has = [&](std::string_view key) {
      return std::find(keys.begin(), keys.end(), key) != keys.end();
    };
    if (!has("type")) keys.insert(keys.begin(), "type");
    if (!has(child)) keys.insert(keys.begin() + 1, child);
    if (carrier) std::erase(keys, std::string_view("roadloop"));  // not kept; in case
    if (carrier && wantsRoadloop) keys.push_back("roadloop");

    out_ += '{';
    Members m(*this, level, false);
    for (const std::string_view key : keys) {
      const JsonPath member = path.key(key);
      if (key == "type") {
        m.key(key);
        detail::appendQuoted(out_, type);
      } else if (key == child) {
        m.key(key);
        if (kind == Kind::FeatureCollection) {
          out_ += '[';
          newline(level + 2);
          geoObject(scene, source, Kind::Feature, source.feature, level + 2, member.index(0));
          newline(level + 1);
          out_ += ']';
        } else if (kind == Kind::Feature) {
          geoObject(scene, source, Kind::Polygon, source.polygon, level + 1, member);
        } else {
          coordinates(scene.road, level + 1, member);
        }
      } else if (key == "bbox") {
        const geometry::Bounds b = geometry::bounds(scene.road);
        if (b.empty()) continue;  // no points, no box
        m.key(key);
        out_ += '[';
        number(b.min.x, member.index(0));
        out_ += ", ";
        number(b.min.y, member.index(1));
        out_ += ", ";
        number(b.max.x, member.index(2));
        out_ += ", ";
        number(b.max.y, member.index(3));
        out_ += ']';
      } else if (key == "roadloop" && carrier) {
        m.key(key);
        roadloopMember(scene, source, level + 1, member);
      } else {
        if (!detail::isValidUtf8(key)) fail(member, "key not valid UTF-8");
        m.key(key);
        value(kept.at(std::string(key)), level + 1, false, member);
      }
    }
    m.close();
  }

  /// A Polygon's coordinates: each ring closed by repeating its first position.
  void coordinates(const geometry::Road& road, int level, const JsonPath& path) {
    out_ += '[';
    for (std::size_t k = 0; k < road.rings.size(); ++k) {
      const geometry::Ring& ring = road.rings[k];
      const JsonPath ringPath = path.index(k);
      if (k > 0) out_ += ',';
      newline(level + 1);
      out_ += '[';
      for (std::size_t i = 0; i <= ring.size() && !ring.empty(); ++i) {
        if (i > 0) out_ += ',';
        newline(level + 2);
        point(ring[i % ring.size()], ringPath.index(i));
      }
      if (!ring.empty()) newline(level + 1);
      out_ += ']';
    }
    if (!road.rings.empty()) newline(level);
    out_ += ']';
  }

  /// The `roadloop` foreign member: cars, settings and corners, then its unknown keys.
  void roadloopMember(const Scene& scene, const GeoJsonSource& source, int level,
                      const JsonPath& path) {
    out_ += '{';
    Members m(*this, level, false);
    m.key("cars");
    cars(scene.cars, level + 1, path.key("cars"));
    if (scene.settings) {
      m.key("settings");
      settings(*scene.settings, level + 1, path.key("settings"));
    }
    if (!scene.road.corners.empty()) {
      m.key("corners");
      corners(scene.road.corners, level + 1, path.key("corners"));
    }
    extras(source.roadloop, {"cars", "settings", "corners"}, m, level, path);
    m.close();
  }

  void newline(int level) {
    out_ += '\n';
    out_.append(static_cast<std::size_t>(2 * level), ' ');
  }

  [[noreturn]] static void fail(const JsonPath& path, const std::string& message) {
    throw FileError(FileError::Kind::Write, "", 0, 0, path.str(), "cannot write: " + message);
  }

  void number(double v, const JsonPath& path) {
    if (!std::isfinite(v)) fail(path, "not a finite number");
    detail::appendNumber(out_, v);
  }

  void string(std::string_view s, const JsonPath& path) {
    if (!detail::isValidUtf8(s)) fail(path, "not valid UTF-8");
    detail::appendQuoted(out_, s);
  }

  void point(glm::dvec2 p, const JsonPath& path) {
    out_ += '[';
    number(p.x, path.index(0));
    out_ += ", ";
    number(p.y, path.index(1));
    out_ += ']';
  }

  void ring(const geometry::Ring& ring, int level, const JsonPath& path) {
    out_ += '[';
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (i > 0) out_ += ',';
      newline(level + 1);
      point(ring[i], path.index(i));
    }
    if (!ring.empty()) newline(level);
    out_ += ']';
  }

  void road(const Scene& scene, int level, const JsonPath& path) {
    out_ += '{';
    Members m(*this, level, false);
    m.key("loop");
    if (scene.road.rings.empty()) {
      out_ += "[]";
    } else {
      ring(scene.road.rings[0], level + 1, path.key("loop"));
    }
    if (scene.road.holeCount() > 0) {
      m.key("holes");
      const JsonPath holes = path.key("holes");
      out_ += '[';
      for (std::size_t k = 1; k < scene.road.rings.size(); ++k) {
        if (k > 1) out_ += ',';
        newline(level + 2);
        ring(scene.road.rings[k], level + 2, holes.index(k - 1));
      }
      newline(level + 1);
      out_ += ']';
    }
    if (!scene.road.corners.empty()) {
      m.key("corners");
      corners(scene.road.corners, level + 1, path.key("corners"));
    }
    extras(scene.roadExtra, {"loop", "holes", "corners"}, m, level, path);
    m.close();
  }

  /// The road's corners, one {"ring", "vertex", "sharpness"} per line, in the road's order.
  void corners(const std::vector<geometry::Corner>& corners, int level, const JsonPath& path) {
    out_ += '[';
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const geometry::Corner& c = corners[i];
      if (i > 0) out_ += ',';
      newline(level + 1);
      out_ += "{\"ring\": " + std::to_string(c.ring) + ", \"vertex\": " + std::to_string(c.vertex) +
              ", \"sharpness\": ";
      number(c.sharpness, path.index(i).key("sharpness"));
      out_ += '}';
    }
    if (!corners.empty()) newline(level);
    out_ += ']';
  }

  void cars(const std::vector<Car>& cars, int level, const JsonPath& path) {
    out_ += '[';
    for (std::size_t i = 0; i < cars.size(); ++i) {
      if (i > 0) out_ += ',';
      newline(level + 1);
      car(cars[i], level + 1, path.index(i));
    }
    if (!cars.empty()) newline(level);
    out_ += ']';
  }

  void car(const Car& car, int level, const JsonPath& path) {
    out_ += '{';
    Members m(*this, level, false);
    if (car.name) {
      m.key("name");
      string(*car.name, path.key("name"));
    }
    if (car.color) {
      m.key("color");
      string(*car.color, path.key("color"));
    }
    m.key("closed");
    out_ += car.track.closed ? "true" : "false";
    if (car.size) {
      m.key("size");
      point(*car.size, path.key("size"));
    }
    m.key("keyframes");
    const JsonPath keyframes = path.key("keyframes");
    out_ += '[';
    const auto& list = car.track.keyframes;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (i > 0) out_ += ',';
      newline(level + 2);
      static const Extra kNone = Extra::object();
      keyframe(list[i], i < car.keyframeExtra.size() ? car.keyframeExtra[i] : kNone, level + 2,
               keyframes.index(i));
    }
    if (!list.empty()) newline(level + 1);
    out_ += ']';
    extras(car.extra, {"name", "color", "closed", "size", "keyframes"}, m, level, path);
    m.close();
  }

  void keyframe(const anim::Keyframe& k, const Extra& extra, int level, const JsonPath& path) {
    // One line per keyframe; a keyframe with unknown keys gets a block so they stay readable.
    const bool oneLine = !extra.is_object() || extra.empty();
    out_ += '{';
    Members m(*this, level, oneLine);
    m.key("position");
    point(k.position, path.key("position"));
    m.key("heading_deg");
    number(k.headingDeg, path.key("heading_deg"));
    m.key("speed");
    number(k.speed, path.key("speed"));
    m.key("mode");
    detail::appendQuoted(out_, anim::modeName(k.mode));
    m.key("duration");
    number(k.duration, path.key("duration"));
    extras(extra, {"position", "heading_deg", "speed", "mode", "duration"}, m, level, path);
    m.close();
  }

  void settings(const Settings& s, int level, const JsonPath& path) {
    out_ += '{';
    Members m(*this, level, false);
    if (s.carsShown) {
      m.key("cars_shown");
      out_ += std::to_string(*s.carsShown);
    }
    if (s.previewLevel) {
      m.key("preview_level");
      out_ += std::to_string(*s.previewLevel);
    }
    extras(s.extra, {"cars_shown", "preview_level"}, m, level, path);
    m.close();
  }

  void extras(const Extra& extra, std::initializer_list<std::string_view> known, Members& m,
              int level, const JsonPath& path) {
    if (!extra.is_object()) return;
    for (const auto& [key, v] : extra.items()) {
      bool isKnown = false;
      for (std::string_view k : known) isKnown = isKnown || k == key;
      if (isKnown) continue;
      const JsonPath child = path.key(key);
      if (!detail::isValidUtf8(key)) fail(child, "key not valid UTF-8");
      m.key(key);
      value(v, level + 1, false, child);
    }
  }

  void value(const Extra& v, int level, bool oneLine, const JsonPath& path) {
    switch (v.type()) {
      case Extra::value_t::null:
        out_ += "null";
        return;
      case Extra::value_t::boolean:
        out_ += v.get<bool>() ? "true" : "false";
        return;
      case Extra::value_t::number_integer:
        out_ += std::to_string(v.get<std::int64_t>());
        return;
      case Extra::value_t::number_unsigned:
        out_ += std::to_string(v.get<std::uint64_t>());
        return;
      case Extra::value_t::number_float: {
        const std::size_t start = out_.size();
        number(v.get<double>(), path);
        // "3.0", not "3": a float read back stays a float.
        if (out_.find_first_of(".eE", start) == std::string::npos) out_ += ".0";
        return;
      }
      case Extra::value_t::string:
        string(v.get_ref<const std::string&>(), path);
        return;
      case Extra::value_t::array: {
        if (v.empty()) {
          out_ += "[]";
          return;
        }
        const bool flat = oneLine || std::all_of(v.begin(), v.end(), isScalar);
        out_ += '[';
        std::size_t i = 0;
        for (const Extra& element : v) {
          if (i > 0) out_ += flat ? ", " : ",";
          if (!flat) newline(level + 1);
          value(element, level + 1, flat, path.index(i));
          ++i;
        }
        if (!flat) newline(level);
        out_ += ']';
        return;
      }
      case Extra::value_t::object: {
        out_ += '{';
        Members m(*this, level, oneLine);
        for (const auto& [key, member] : v.items()) {
          const JsonPath child = path.key(key);
          if (!detail::isValidUtf8(key)) fail(child, "key not valid UTF-8");
          m.key(key);
          value(member, level + 1, oneLine, child);
        }
        m.close();
        return;
      }
      case Extra::value_t::binary:
      case Extra::value_t::discarded:
        break;
    }
    fail(path, "binary or discarded values have no JSON form");
  }

  std::string out_;
};

}  // namespace

std::string serializeScene(const Scene& scene) {
  Writer writer;
  // Room for every ring point up front (about 50 bytes each): growing a string of hundreds of
  // megabytes by doubling copies it again and again. Pages reserved but not written cost no
  // memory.
  writer.reserve(64 * scene.road.vertexCount() + (1 << 16));
  writer.scene(scene);
  return writer.take();
}

std::string serializeGeoJson(const Scene& scene) {
  Writer writer;
  writer.reserve(64 * scene.road.vertexCount() + (1 << 16));
  writer.geojson(scene);
  return writer.take();
}

}  // namespace roadloop::scene
