// The GeoJSON reader (SPEC section 2): a Polygon, a Feature holding one, or a FeatureCollection
// of exactly one such Feature. The road comes from the Polygon, cars, settings and corners from
// the `roadloop` member of the Feature (or of a bare Polygon); every other member is kept, in
// order, in the scene's GeoJsonSource so that saving writes the same object back.
//
// Two ways to read (scene_read.hpp): after validate(), looking the members up by name (the
// reported errors); and in one pass, which needs each object's "type" as its first member (as
// GeoJSON writers put it) to know what the members after it are.

#include "scene_read.hpp"

#include <utility>

namespace roadloop::scene::detail {
namespace {

enum class Level { Top, InCollection, InFeature };

/// What a GeoJSON object is at its level, by its type name.
enum class ObjectKind { Polygon, Feature, Collection, Unsupported };

ObjectKind objectKind(std::string_view type, Level level) {
  if (type == "Polygon" && level != Level::InCollection) return ObjectKind::Polygon;
  if (type == "Feature" && level != Level::InFeature) return ObjectKind::Feature;
  if (type == "FeatureCollection" && level == Level::Top) return ObjectKind::Collection;
  return ObjectKind::Unsupported;
}

/// The member that holds what an object of `kind` contains (the writer fills it in).
std::string_view childKey(ObjectKind kind) {
  return kind == ObjectKind::Polygon   ? "coordinates"
         : kind == ObjectKind::Feature ? "geometry"
                                       : "features";
}

constexpr std::string_view kRingWhat = "a linear ring (an array of positions)";

class GeoJsonReader : public ValueReader {
 public:
  using ValueReader::ValueReader;

  Scene read(const JsonDocument& doc) {
    const JsonPath root;
    if (doc.kind != JsonKind::Object) {
      json_.fail(doc.offset, root,
                 "expected a GeoJSON object, got " + std::string(kindName(doc.kind)));
    }
    Scene scene;
    GeoJsonSource source;
    readObject(doc.members, doc.offset, root, Level::Top, scene, source);
    forgetBoxOfNoPoints(scene.road, source);
    scene.geojson = std::move(source);
    return scene;
  }

  Scene readOnePass(bool detect) {
    const JsonPath root;
    if (json_.peek(root) != JsonKind::Object) throw NeedsTwoPasses{};
    Scene scene;
    GeoJsonSource source;
    readObjectOnePass(root, Level::Top, detect, scene, source);
    json_.expectEnd();
    forgetBoxOfNoPoints(scene.road, source);
    scene.geojson = std::move(source);
    return scene;
  }

 private:
  /// A road with no points has no box, so the writer writes no `bbox`: keeping a `bbox`'s
  /// place for one would make its saved file read back to a different scene. The place is
  /// dropped on reading instead (a box comes back only once the file is read with points).
  static void forgetBoxOfNoPoints(const geometry::Road& road, GeoJsonSource& source) {
    if (road.vertexCount() != 0) return;
    for (Extra* kept : {&source.collection, &source.feature, &source.polygon}) {
      if (kept->is_object()) kept->erase("bbox");
    }
  }

  // ---- after validate() -------------------------------------------------------------------

  void readObject(const std::vector<JsonMember>& members, std::size_t offset, const JsonPath& path,
                  Level level, Scene& scene, GeoJsonSource& source) {
    const JsonPath typePath = path.key("type");
    const JsonMember* type = findMember(members, "type");
    if (!type) missing(offset, typePath, "a GeoJSON object has a \"type\"");
    seek(*type);
    std::size_t typeAt = 0;
    const std::string typeName = name(typePath, "a GeoJSON type name", typeAt);
    const ObjectKind kind = objectKind(typeName, level);
    if (kind == ObjectKind::Unsupported) {
      const char* expected = level == Level::Top            ? "a Polygon, or a Feature holding one"
                             : level == Level::InCollection ? "a Feature holding a Polygon"
                                                            : "a Polygon";
      json_.fail(typeAt, typePath, jsonQuote(typeName) + " is not supported; expected " + expected);
    }
    const std::string_view child = childKey(kind);
    const JsonPath childPath = path.key(child);
    if (kind == ObjectKind::Collection) {
      source.kind = GeoJsonSource::Kind::FeatureCollection;
      source.collection = keep(members, path, child, /*carriesRoadloop=*/false);
      readCollection(members, offset, path, scene, source);
      return;
    }
    const bool carriesRoadloop = kind == ObjectKind::Feature || level == Level::Top;
    const JsonMember* member = findMember(members, child);
    if (kind == ObjectKind::Polygon) {
      if (level == Level::Top) source.kind = GeoJsonSource::Kind::Polygon;
      source.polygon = keep(members, path, child, carriesRoadloop);
      if (!member) missing(offset, childPath);
      seek(*member);
      scene.road = readPolygon(childPath);
    } else {
      if (level == Level::Top) source.kind = GeoJsonSource::Kind::Feature;
      source.feature = keep(members, path, child, carriesRoadloop);
      if (!member) missing(offset, childPath);
      seek(*member);
      const JsonKind geometryKind = json_.peek(childPath);
      if (geometryKind == JsonKind::Null) {
        json_.fail(json_.offset(), childPath,
                   "the feature has no geometry (null); expected a Polygon");
      }
      if (geometryKind != JsonKind::Object) json_.failKind(childPath, "a Polygon geometry object");
      std::size_t geometryAt = 0;
      const std::vector<JsonMember> geometry = json_.members(childPath, &geometryAt);
      readObject(geometry, geometryAt, childPath, Level::InFeature, scene, source);
    }
    if (carriesRoadloop) {
      if (const JsonMember* roadloop = findMember(members, "roadloop")) {
        seek(*roadloop);
        const JsonPath roadloopPath = path.key("roadloop");
        checkCorners(roadloopPath.key("corners"), readRoadloop(roadloopPath, scene, source),
                     scene.road);
      }
    }
  }

  /// The object's members in order: null placeholders for those the writer fills in (type,
  /// bbox, `child`: features, geometry or coordinates), every other member's value as read,
  /// but not the roadloop member where the object carries it (read into the scene; the
  /// writer puts it last, so a saved file reads back to an equal scene).
  Extra keep(const std::vector<JsonMember>& members, const JsonPath& path, std::string_view child,
             bool carriesRoadloop) {
    Extra kept = Extra::object();
    for (const JsonMember& member : members) {
      const std::string& key = member.key;
      if (carriesRoadloop && key == "roadloop") continue;
      if (isFilledIn(key, child)) {
        addExtra(kept, key, nullptr);
      } else {
        seek(member);
        addExtra(kept, key, json_.value(path.key(key)));
      }
    }
    return kept;
  }

  static bool isFilledIn(std::string_view key, std::string_view child) {
    return key == "type" || key == "bbox" || key == child;
  }

  void readCollection(const std::vector<JsonMember>& members, std::size_t offset,
                      const JsonPath& path, Scene& scene, GeoJsonSource& source) {
    const JsonPath featuresPath = path.key("features");
    const JsonMember* member = findMember(members, "features");
    if (!member) missing(offset, featuresPath);
    seek(*member);
    JsonContainer array = json_.beginArray(featuresPath, "an array of features");
    std::size_t count = 0;
    std::size_t firstAt = 0;
    const int elementDepth = member->depth + 1;
    while (json_.nextElement(array, featuresPath)) {
      const JsonPath element = featuresPath.index(array.index);
      json_.peek(element);
      if (count == 0) firstAt = json_.offset();
      json_.skip(element);
      ++count;
    }
    if (count != 1) {
      json_.fail(array.offset, featuresPath,
                 "a FeatureCollection must hold exactly one Polygon feature, got " +
                     std::to_string(count) + " features");
    }
    json_.seek(firstAt, elementDepth);
    const JsonPath feature = featuresPath.index(0);
    if (json_.peek(feature) != JsonKind::Object) json_.failKind(feature, "a Feature object");
    std::size_t featureAt = 0;
    const std::vector<JsonMember> featureMembers = json_.members(feature, &featureAt);
    readObject(featureMembers, featureAt, feature, Level::InCollection, scene, source);
  }

  // ---- both ---------------------------------------------------------------------------------

  /// The `roadloop` member's object: cars and settings into the scene, unknown keys into the
  /// source; its corner entries, for checkCorners once the Polygon is read.
  std::vector<CornerEntry> readRoadloop(const JsonPath& path, Scene& scene, GeoJsonSource& source) {
    JsonContainer object =
        json_.beginObject(path, "the roadloop member, an object with cars and settings");
    std::vector<CornerEntry> corners;
    KeySet keys;
    std::string key;
    while (json_.nextMember(object, key, path, keys)) {
      const JsonPath child = path.key(key);
      if (key == "cars") {
        readCars(child, scene.cars);
      } else if (key == "settings") {
        scene.settings = readSettings(child);
      } else if (key == "corners") {
        corners = readCorners(child);
      } else {
        addExtra(source.roadloop, key, json_.value(child));
      }
    }
    return corners;
  }

  geometry::Road readPolygon(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "an array of linear rings");
    geometry::Road road;
    while (json_.nextElement(array, path)) {
      geometry::Ring ring = points(path.index(array.index), kRingWhat, kPosition);
      // GeoJSON repeats the first position at the end; a ring that does not is taken as it is.
      if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
      road.rings.push_back(std::move(ring));
    }
    // A scene always has a loop; a Polygon without rings would not read back the same.
    if (road.rings.empty()) road.rings.emplace_back();
    return road;
  }

  // ---- one pass -----------------------------------------------------------------------------

  /// The object here, as readObject() reads it after validate(): the same members kept, the
  /// same scene; anything readObject() would refuse throws (FileError or NeedsTwoPasses).
  void readObjectOnePass(const JsonPath& path, Level level, bool detect, Scene& scene,
                         GeoJsonSource& source) {
    JsonContainer object = json_.beginObject(path);
    KeySet keys;
    std::string key;
    if (!json_.nextMember(object, key, path, keys) || key != "type") throw NeedsTwoPasses{};
    std::size_t typeAt = 0;
    const ObjectKind kind = objectKind(name(path.key(key), "a GeoJSON type name", typeAt), level);
    if (kind == ObjectKind::Unsupported) throw NeedsTwoPasses{};
    const std::string_view child = childKey(kind);
    const bool carriesRoadloop =
        kind == ObjectKind::Feature || (kind == ObjectKind::Polygon && level == Level::Top);
    Extra kept = Extra::object();
    addExtra(kept, key, nullptr);
    bool sawChild = false, sawRoadloop = false;
    std::vector<CornerEntry> corners;
    while (json_.nextMember(object, key, path, keys)) {
      const JsonPath memberPath = path.key(key);
      if (detect && level == Level::Top && key == "format") throw NeedsTwoPasses{};
      if (carriesRoadloop && key == "roadloop") {
        corners = readRoadloop(memberPath, scene, source);
        sawRoadloop = true;
        continue;
      }
      if (!isFilledIn(key, child)) {
        addExtra(kept, key, json_.value(memberPath));
        continue;
      }
      addExtra(kept, key, nullptr);
      if (key != child) {
        json_.skip(memberPath);  // bbox: recomputed by the writer
        continue;
      }
      sawChild = true;
      if (kind == ObjectKind::Polygon) {
        scene.road = readPolygon(memberPath);
      } else if (kind == ObjectKind::Feature) {
        if (json_.peek(memberPath) != JsonKind::Object) throw NeedsTwoPasses{};
        readObjectOnePass(memberPath, Level::InFeature, false, scene, source);
      } else {
        JsonContainer array = json_.beginArray(memberPath, "an array of features");
        if (!json_.nextElement(array, memberPath)) throw NeedsTwoPasses{};
        const JsonPath feature = memberPath.index(0);
        if (json_.peek(feature) != JsonKind::Object) throw NeedsTwoPasses{};
        readObjectOnePass(feature, Level::InCollection, false, scene, source);
        if (json_.nextElement(array, memberPath)) throw NeedsTwoPasses{};  // a second feature
      }
    }
    if (!sawChild) throw NeedsTwoPasses{};
    if (kind == ObjectKind::Polygon) {
      if (level == Level::Top) source.kind = GeoJsonSource::Kind::Polygon;
      source.polygon = std::move(kept);
    } else if (kind == ObjectKind::Feature) {
      if (level == Level::Top) source.kind = GeoJsonSource::Kind::Feature;
      source.feature = std::move(kept);
    } else {
      source.kind = GeoJsonSource::Kind::FeatureCollection;
      source.collection = std::move(kept);
    }
    // The corners are checked against the road, which may come after the roadloop member.
    if (sawRoadloop)
      checkCorners(path.key("roadloop").key("corners"), std::move(corners), scene.road);
  }
};

}  // namespace

Scene readGeoJson(JsonReader& json, const JsonDocument& doc) {
  return GeoJsonReader(json).read(doc);
}

Scene readGeoJsonOnePass(JsonReader& json, bool detect) {
  return GeoJsonReader(json).readOnePass(detect);
}

}  // namespace roadloop::scene::detail
