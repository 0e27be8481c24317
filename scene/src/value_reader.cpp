// The value readers shared by the scene v1 and GeoJSON readers: points and rings, cars,
// keyframes, settings and corners (scene_read.hpp).

#include "scene_read.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <utility>

namespace roadloop::scene::detail {
namespace {

bool isColor(std::string_view s) {
  if (s.size() != 7 || s[0] != '#') return false;
  return std::all_of(s.begin() + 1, s.end(), [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
  });
}

std::string countOf(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " number" : " numbers");
}

}  // namespace

void addExtra(Extra& extra, const std::string& key, Extra value) {
  // Keys are unique (checked by the reader): append without ordered_map's linear search.
  extra.get_ref<Extra::object_t&>().emplace_back(key, std::move(value));
}

const JsonMember* findMember(const std::vector<JsonMember>& members, std::string_view key) {
  const auto it = std::find_if(members.begin(), members.end(),
                               [&](const JsonMember& m) { return m.key == key; });
  return it == members.end() ? nullptr : &*it;
}

void ValueReader::missing(std::size_t objectOffset, const JsonPath& path, std::string_view hint) {
  std::string message = "required key is missing";
  if (!hint.empty()) message += std::string(" (") + std::string(hint) + ")";
  json_.fail(objectOffset, path, message);
}

JsonNumber ValueReader::bounded(const JsonPath& path) {
  const JsonNumber n = json_.number(path);
  if (std::abs(n.value) > kMaxMagnitude) {
    json_.fail(n.offset, path,
               "number out of range: magnitude above 1e15 (got " + std::string(n.text) + ")");
  }
  return n;
}

Integer ValueReader::integer(const JsonPath& path, std::string_view what) {
  if (json_.peek(path) != JsonKind::Number) json_.failKind(path, what);
  const JsonNumber n = json_.number(path);
  if (!n.integer) {
    json_.fail(
        n.offset, path,
        "expected " + std::string(what) + ", got " + std::string(n.text) + " (not an integer)");
  }
  Integer result{0, n.text, n.offset};
  const auto r = std::from_chars(n.text.data(), n.text.data() + n.text.size(), result.value);
  if (r.ec != std::errc()) result.value = n.text[0] == '-' ? LLONG_MIN : LLONG_MAX;
  return result;
}

std::string ValueReader::name(const JsonPath& path, std::string_view what, std::size_t& at) {
  if (json_.peek(path) != JsonKind::String) json_.failKind(path, what);
  at = json_.offset();
  return json_.string(path);
}

glm::dvec2 ValueReader::pair(const JsonPath& path, const PairShape& shape) {
  JsonContainer array = json_.beginArray(path, shape.what);
  const bool exactly = !shape.exactly.empty();
  glm::dvec2 v{0.0, 0.0};
  std::size_t n = 0;
  while (json_.nextElement(array, path)) {
    const JsonPath child = path.index(n);
    if (n >= 2) {
      if (exactly) {
        json_.fail(array.offset, path, std::string(shape.exactly) + ": got more than 2 numbers");
      }
      json_.number(child);  // a GeoJSON altitude and beyond: any number, ignored
    } else {
      const JsonNumber x = bounded(child);
      const std::string_view positive = shape.positive[n];
      if (!positive.empty() && !(x.value > 0.0)) {
        json_.fail(x.offset, child,
                   std::string(positive) + " must be > 0, got " + std::string(x.text));
      }
      v[static_cast<glm::length_t>(n)] = x.value;
    }
    ++n;
  }
  if (exactly && n != 2) {
    json_.fail(array.offset, path, std::string(shape.exactly) + ": got " + countOf(n));
  }
  if (!exactly && n < 2) {
    json_.fail(array.offset, path, std::string(shape.atLeast) + ", got " + std::to_string(n));
  }
  return v;
}

geometry::Ring ValueReader::points(const JsonPath& path, std::string_view what,
                                   const PairShape& shape) {
  JsonContainer array = json_.beginArray(path, what);
  geometry::Ring ring;
  ring.reserve(json_.sizeHint(array.offset));
  // The fast path takes the plain points; an element it leaves is read here (with the message
  // for whatever is wrong with it), then the fast path goes on after it.
  for (;;) {
    json_.appendPoints(array, ring, kMaxMagnitude, /*extraNumbers=*/shape.exactly.empty());
    if (!json_.nextElement(array, path)) break;
    ring.push_back(pair(path.index(array.index), shape));
  }
  // The fast path's estimate of the count counts the text after the array too: give back a
  // large excess (a loop followed by a large hole).
  if (ring.capacity() > 65536 && ring.capacity() - ring.size() > ring.size() / 4) {
    ring.shrink_to_fit();
  }
  return ring;
}

void ValueReader::readCars(const JsonPath& path, std::vector<Car>& cars) {
  JsonContainer array = json_.beginArray(path, "an array of cars");
  while (json_.nextElement(array, path)) cars.push_back(readCar(path.index(array.index)));
}

Car ValueReader::readCar(const JsonPath& path) {
  JsonContainer object = json_.beginObject(path, "a car object");
  Car car;
  bool sawKeyframes = false;
  KeySet keys;
  std::string key;
  while (json_.nextMember(object, key, path, keys)) {
    const JsonPath child = path.key(key);
    if (key == "name") {
      car.name = json_.string(child);
    } else if (key == "color") {
      std::size_t at = 0;
      std::string color = name(child, "a color \"#rrggbb\"", at);
      if (!isColor(color)) {
        json_.fail(at, child, "expected a color \"#rrggbb\", got " + jsonQuote(color));
      }
      car.color = std::move(color);
    } else if (key == "closed") {
      car.track.closed = json_.boolean(child);
    } else if (key == "size") {
      car.size = pair(child, kSize);
    } else if (key == "keyframes") {
      readKeyframes(child, car);
      sawKeyframes = true;
    } else {
      addExtra(car.extra, key, json_.value(child));
    }
  }
  if (!sawKeyframes) missing(object.offset, path.key("keyframes"), "a car has 2 or more keyframes");
  return car;
}

void ValueReader::readKeyframes(const JsonPath& path, Car& car) {
  JsonContainer array = json_.beginArray(path, "an array of keyframes");
  car.track.keyframes.clear();
  car.keyframeExtra.clear();
  bool anyExtra = false;
  while (json_.nextElement(array, path)) {
    Extra extra = Extra::object();
    car.track.keyframes.push_back(readKeyframe(path.index(array.index), extra));
    anyExtra = anyExtra || !extra.empty();
    car.keyframeExtra.push_back(std::move(extra));
  }
  if (!anyExtra) car.keyframeExtra.clear();
  const std::size_t n = car.track.keyframes.size();
  if (n < 2) {
    json_.fail(array.offset, path, "a car needs at least 2 keyframes, got " + std::to_string(n));
  }
}

anim::Keyframe ValueReader::readKeyframe(const JsonPath& path, Extra& extra) {
  JsonContainer object = json_.beginObject(path, "a keyframe object");
  anim::Keyframe keyframe;
  bool sawPosition = false;
  KeySet keys;
  std::string key;
  while (json_.nextMember(object, key, path, keys)) {
    const JsonPath child = path.key(key);
    if (key == "position") {
      keyframe.position = pair(child, kPoint);
      sawPosition = true;
    } else if (key == "heading_deg") {
      // Any finite value (SPEC section 2: the 1e15 limit does not apply to headings).
      keyframe.headingDeg = json_.number(child).value;
    } else if (key == "speed") {
      const JsonNumber v = bounded(child);
      if (v.value < 0.0) {
        json_.fail(v.offset, child, "speed must be >= 0, got " + std::string(v.text));
      }
      keyframe.speed = v.value;
    } else if (key == "mode") {
      std::size_t at = 0;
      const std::string mode = name(child, "\"linear\", \"bezier\" or \"circular\"", at);
      if (mode == "linear") {
        keyframe.mode = anim::Mode::Linear;
      } else if (mode == "bezier") {
        keyframe.mode = anim::Mode::Bezier;
      } else if (mode == "circular") {
        keyframe.mode = anim::Mode::Circular;
      } else {
        json_.fail(at, child,
                   "unknown mode " + jsonQuote(mode) +
                       "; expected \"linear\", \"bezier\" or \"circular\"");
      }
    } else if (key == "duration") {
      const JsonNumber v = bounded(child);
      if (!(v.value > 0.0)) {
        json_.fail(v.offset, child, "duration must be > 0, got " + std::string(v.text));
      }
      keyframe.duration = v.value;
    } else {
      addExtra(extra, key, json_.value(child));
    }
  }
  if (!sawPosition) missing(object.offset, path.key("position"));
  return keyframe;
}

Settings ValueReader::readSettings(const JsonPath& path) {
  JsonContainer object = json_.beginObject(path, "a settings object");
  Settings settings;
  KeySet keys;
  std::string key;
  while (json_.nextMember(object, key, path, keys)) {
    const JsonPath child = path.key(key);
    if (key == "cars_shown") {
      const Integer n = integer(child, "an integer >= 0");
      if (n.value < 0 || n.value > INT_MAX) {
        json_.fail(n.offset, child,
                   "cars_shown must be an integer >= 0, got " + std::string(n.text));
      }
      settings.carsShown = static_cast<int>(n.value);
    } else if (key == "preview_level") {
      const Integer n = integer(child, "an integer from 0 to 6");
      if (n.value < 0 || n.value > 6) {
        json_.fail(n.offset, child,
                   "preview_level must be an integer from 0 to 6, got " + std::string(n.text));
      }
      settings.previewLevel = static_cast<int>(n.value);
    } else {
      addExtra(settings.extra, key, json_.value(child));
    }
  }
  return settings;
}

std::vector<ValueReader::CornerEntry> ValueReader::readCorners(const JsonPath& path) {
  JsonContainer array = json_.beginArray(path, "an array of corners");
  std::vector<CornerEntry> entries;
  while (json_.nextElement(array, path)) {
    const JsonPath entryPath = path.index(array.index);
    JsonContainer object =
        json_.beginObject(entryPath, "a corner {\"ring\": r, \"vertex\": i, \"sharpness\": s}");
    CornerEntry entry;
    entry.entryOffset = object.offset;
    bool sawRing = false, sawVertex = false, sawSharpness = false;
    KeySet keys;
    std::string key;
    while (json_.nextMember(object, key, entryPath, keys)) {
      const JsonPath child = entryPath.key(key);
      if (key == "ring" || key == "vertex") {
        const Integer n = integer(child, "an integer >= 0");
        if (n.value < 0) {
          json_.fail(n.offset, child, key + " must be an integer >= 0, got " + std::string(n.text));
        }
        const auto value = static_cast<std::size_t>(n.value);
        if (key == "ring") {
          entry.corner.ring = value;
          entry.ringOffset = n.offset;
          sawRing = true;
        } else {
          entry.corner.vertex = value;
          entry.vertexOffset = n.offset;
          sawVertex = true;
        }
      } else if (key == "sharpness") {
        if (json_.peek(child) != JsonKind::Number) json_.failKind(child, "a number from 0 to 10");
        const JsonNumber v = json_.number(child);
        if (!(v.value >= 0.0 && v.value <= 10.0)) {
          json_.fail(v.offset, child,
                     "sharpness must be a number from 0 to 10, got " + std::string(v.text));
        }
        entry.corner.sharpness = v.value;
        sawSharpness = true;
      } else {
        // A corner is a typed record of the road that follows its vertex through edits; an
        // unknown key inside one could not follow it, so it is refused rather than lost.
        json_.fail(object.keyOffset, child,
                   "unknown key " + jsonQuote(key) +
                       " in a corner (a corner has \"ring\", \"vertex\" and \"sharpness\")");
      }
    }
    if (!sawRing) missing(object.offset, entryPath.key("ring"));
    if (!sawVertex) missing(object.offset, entryPath.key("vertex"));
    if (!sawSharpness) missing(object.offset, entryPath.key("sharpness"), "0 to 10");
    entries.push_back(entry);
  }
  return entries;
}

void ValueReader::checkCorners(const JsonPath& path, std::vector<CornerEntry> entries,
                               geometry::Road& road) {
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const geometry::Corner& c = entries[e].corner;
    const JsonPath entryPath = path.index(e);
    if (c.ring >= road.rings.size()) {
      const std::size_t holes = road.rings.empty() ? 0 : road.rings.size() - 1;
      json_.fail(entries[e].ringOffset, entryPath.key("ring"),
                 "no ring " + std::to_string(c.ring) + " (the road has the loop, ring 0, and " +
                     std::to_string(holes) + (holes == 1 ? " hole)" : " holes)"));
    }
    const std::size_t n = road.rings[c.ring].size();
    if (c.vertex >= n) {
      json_.fail(entries[e].vertexOffset, entryPath.key("vertex"),
                 "no vertex " + std::to_string(c.vertex) + " in ring " + std::to_string(c.ring) +
                     " (it has " + std::to_string(n) + ")");
    }
  }
  std::vector<std::size_t> order(entries.size());
  for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
  auto place = [&](std::size_t e) {
    return std::make_pair(entries[e].corner.ring, entries[e].corner.vertex);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return place(a) < place(b); });
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (place(order[k]) != place(order[k - 1])) continue;
    const std::size_t first = order[k - 1], second = order[k];
    json_.fail(entries[second].entryOffset, path.index(second),
               "a second corner for vertex " + std::to_string(entries[second].corner.vertex) +
                   " of ring " + std::to_string(entries[second].corner.ring) + " (the first is " +
                   path.index(first).str() + ")");
  }
  road.corners.clear();
  road.corners.reserve(order.size());
  for (std::size_t e : order) road.corners.push_back(entries[e].corner);
}

}  // namespace roadloop::scene::detail
