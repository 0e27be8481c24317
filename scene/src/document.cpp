#include "roadloop/scene/document.hpp"

#include "roadloop/anim/interpolate.hpp"
#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/grow.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/scene/io.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <utility>

namespace roadloop::scene {
namespace {

struct PaletteEntry {
  std::string_view name;
  std::string_view color;
};

// Colours for cars the viewer adds; the first one not already used is taken.
constexpr std::array<PaletteEntry, 6> kPalette{{{"red", "#d03030"},
                                                {"blue", "#3060d0"},
                                                {"green", "#30a040"},
                                                {"amber", "#e0a020"},
                                                {"purple", "#9040c0"},
                                                {"teal", "#20a0b0"}}};

bool finite(glm::dvec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

PaletteEntry freeColour(const std::vector<Car>& cars) {
  for (const PaletteEntry& entry : kPalette) {
    const bool used = std::any_of(cars.begin(), cars.end(), [&](const Car& car) {
      return car.color && lower(*car.color) == entry.color;
    });
    if (!used) return entry;
  }
  return kPalette[cars.size() % kPalette.size()];
}

double meanSpeed(const anim::Track& track) {
  if (track.keyframes.empty()) return 0.0;
  double sum = 0.0;
  for (const anim::Keyframe& k : track.keyframes) sum += k.speed;
  return sum / static_cast<double>(track.keyframes.size());
}

// The direction of motion at t as a heading near `near` (degrees), or `near` when standing.
double motionHeading(const anim::Timeline& timeline, double t, double dt, double near) {
  const glm::dvec2 a = timeline.at(t - dt).pose.position;
  const glm::dvec2 b = timeline.at(t + dt).pose.position;
  const glm::dvec2 d = b - a;
  if (!(std::hypot(d.x, d.y) > 0.0)) return near;
  const double angle = std::atan2(d.y, d.x) * 180.0 / std::numbers::pi;
  return near + anim::wrapDeg(angle - near);
}

// A car driving round the loop in four bezier segments of 2 s, a little inside it.
Car carAroundLoop(const Scene& scene) {
  Car car;
  car.track.closed = true;
  const PaletteEntry colour = freeColour(scene.cars);
  car.name = std::string(colour.name);
  car.color = std::string(colour.color);
  const geometry::Ring* loop = nullptr;
  if (!scene.road.rings.empty() && scene.road.rings.front().size() >= 3) {
    loop = &scene.road.rings.front();
  }
  const double loopLength =
      geometry::perimeter(scene.road.rings.empty() ? geometry::Ring{} : scene.road.rings.front());
  if (loop == nullptr || !(loopLength > 0.0) || !std::isfinite(loopLength)) {
    // No usable loop: a small square round the origin.
    const std::array<glm::dvec2, 4> square{{{5, 0}, {0, 5}, {-5, 0}, {0, -5}}};
    for (std::size_t j = 0; j < square.size(); ++j) {
      anim::Keyframe k;
      k.position = square[j];
      k.headingDeg = 90.0 + 90.0 * static_cast<double>(j);
      k.speed = 5.0;
      k.mode = anim::Mode::Circular;
      k.duration = 1.5;
      car.track.keyframes.push_back(k);
    }
    return car;
  }
  const double side = geometry::signedArea(*loop) >= 0.0 ? 1.0 : -1.0;
  const double inset = carSize(scene, car).x;
  const std::size_t n = loop->size();
  double previous = 0.0;
  for (int j = 0; j < 4; ++j) {
    double target = loopLength * (j + 0.5) / 4.0;  // mid-edge on a square, not a corner
    std::size_t e = 0;
    for (; e < n; ++e) {
      const double edge = glm::length((*loop)[(e + 1) % n] - (*loop)[e]);
      if (target <= edge || e + 1 == n) break;
      target -= edge;
    }
    const glm::dvec2 a = (*loop)[e];
    const glm::dvec2 b = (*loop)[(e + 1) % n];
    const double edge = glm::length(b - a);
    const glm::dvec2 d = edge > 0.0 ? (b - a) / edge : glm::dvec2{1.0, 0.0};
    const glm::dvec2 inward = side * glm::dvec2{-d.y, d.x};
    anim::Keyframe k;
    k.position = a + std::min(target, edge) * d + inset * inward;
    const double angle = std::atan2(d.y, d.x) * 180.0 / std::numbers::pi;
    k.headingDeg = j == 0 ? angle : previous + anim::wrapDeg(angle - previous);
    previous = k.headingDeg;
    k.speed = loopLength / 8.0;
    k.mode = anim::Mode::Bezier;
    k.duration = 2.0;
    car.track.keyframes.push_back(k);
  }
  return car;
}

// A copy of `car` that starts `shift` keyframes later (closed tracks: the same path).
Car shiftedCopy(const Car& car, std::size_t shift, const std::vector<Car>& cars) {
  Car copy = car;
  const std::size_t n = copy.track.keyframes.size();
  if (copy.track.closed && n > 0) {
    const auto by = static_cast<std::ptrdiff_t>(shift % n);
    std::rotate(copy.track.keyframes.begin(), copy.track.keyframes.begin() + by,
                copy.track.keyframes.end());
    if (copy.keyframeExtra.size() == n) {
      std::rotate(copy.keyframeExtra.begin(), copy.keyframeExtra.begin() + by,
                  copy.keyframeExtra.end());
    }
  }
  const PaletteEntry colour = freeColour(cars);
  copy.name = std::string(colour.name);
  copy.color = std::string(colour.color);
  return copy;
}

// road.corners is sorted by (ring, vertex): the first entry at or after (ring, i).
template <typename Corners>
auto cornerFrom(Corners& corners, std::size_t ring, std::size_t i) {
  return std::lower_bound(
      corners.begin(), corners.end(), std::make_pair(ring, i),
      [](const geometry::Corner& c, const std::pair<std::size_t, std::size_t>& k) {
        return std::make_pair(c.ring, c.vertex) < k;
      });
}

// The road's corner entry of vertex i of ring, and the edits that keep road.corners sorted and
// on their vertices: a vertex in or out of a ring renumbers the entries after it.
std::optional<double> cornerAt(const geometry::Road& road, int ring, int i) {
  const std::vector<geometry::Corner>& corners = road.corners;
  const auto it = cornerFrom(corners, static_cast<std::size_t>(ring), static_cast<std::size_t>(i));
  if (it == corners.end() || it->ring != static_cast<std::size_t>(ring) ||
      it->vertex != static_cast<std::size_t>(i)) {
    return std::nullopt;
  }
  return it->sharpness;
}

void setCornerAt(geometry::Road& road, int ring, int i, std::optional<double> sharpness) {
  std::vector<geometry::Corner>& corners = road.corners;
  const auto r = static_cast<std::size_t>(ring), v = static_cast<std::size_t>(i);
  const auto it = cornerFrom(corners, r, v);
  const bool has = it != corners.end() && it->ring == r && it->vertex == v;
  if (!sharpness) {
    if (has) corners.erase(it);
  } else if (has) {
    it->sharpness = *sharpness;
  } else {
    corners.insert(it, geometry::Corner{r, v, *sharpness});
  }
}

void insertVertexAt(geometry::Road& road, int ring, int i, glm::dvec2 p,
                    std::optional<double> sharpness) {
  geometry::Ring& r = road.rings[static_cast<std::size_t>(ring)];
  // A full ring grows by a sixty-fourth, not twofold (16 MB unused at 10^6 vertices): the copy
  // every n/64 inserts adds about 64 element moves an insert to the n/2 the insertion makes.
  geometry::roomFor(r, 1);
  r.insert(r.begin() + i, p);
  std::vector<geometry::Corner>& corners = road.corners;
  for (auto it = cornerFrom(corners, static_cast<std::size_t>(ring), static_cast<std::size_t>(i));
       it != corners.end() && it->ring == static_cast<std::size_t>(ring); ++it) {
    ++it->vertex;
  }
  if (sharpness) setCornerAt(road, ring, i, sharpness);
}

std::pair<glm::dvec2, std::optional<double>> eraseVertexAt(geometry::Road& road, int ring, int i) {
  geometry::Ring& r = road.rings[static_cast<std::size_t>(ring)];
  const glm::dvec2 p = r[static_cast<std::size_t>(i)];
  r.erase(r.begin() + i);
  const std::optional<double> sharpness = cornerAt(road, ring, i);
  setCornerAt(road, ring, i, std::nullopt);
  std::vector<geometry::Corner>& corners = road.corners;
  for (auto it = cornerFrom(corners, static_cast<std::size_t>(ring), static_cast<std::size_t>(i));
       it != corners.end() && it->ring == static_cast<std::size_t>(ring); ++it) {
    --it->vertex;
  }
  return {p, sharpness};
}

}  // namespace

Car withKeyframeCount(const Car& car, int n) {
  const std::vector<anim::Keyframe>& keys = car.track.keyframes;
  const std::size_t have = keys.size();
  if (n < 2 || have < 2 || static_cast<std::size_t>(n) == have) return car;
  Car out = car;
  const auto want = static_cast<std::size_t>(n);
  if (want < have) {
    out.track.keyframes.resize(want);
    if (!out.keyframeExtra.empty()) out.keyframeExtra.resize(want);
    return out;
  }
  const anim::Timeline timeline(car.track);
  const std::size_t split = car.track.closed ? have - 1 : have - 2;
  const std::size_t added = want - have;
  const double start = timeline.segmentStart(split);
  const double duration = keys[split].duration;
  const double step = duration / static_cast<double>(added + 1);
  const double speed = meanSpeed(car.track);
  std::vector<anim::Keyframe> fresh;
  for (std::size_t j = 1; j <= added; ++j) {
    const double t = start + step * static_cast<double>(j);
    const anim::TrackState state = timeline.at(t);
    anim::Keyframe k;
    k.position = state.pose.position;
    k.headingDeg = motionHeading(timeline, t, step * 1e-3, state.pose.headingDeg);
    k.speed = speed;
    k.mode = keys[split].mode;
    k.duration = step;
    fresh.push_back(k);
  }
  out.track.keyframes[split].duration = step;
  const auto at = static_cast<std::ptrdiff_t>(split + 1);
  out.track.keyframes.insert(out.track.keyframes.begin() + at, fresh.begin(), fresh.end());
  if (!out.keyframeExtra.empty()) {
    out.keyframeExtra.insert(out.keyframeExtra.begin() + at, added, Extra::object());
  }
  return out;
}

Document::Document(Scene scene, std::string path) : path_(std::move(path)) {
  // The scene that is edited keeps room in each ring for a sixty-fourth more vertices: the
  // first insert then moves the ring's tail instead of copying it to fresh pages (40 ms for
  // a 10^6-vertex ring here). The argument's rings are freed: the as-loaded scene is this one
  // until it changes, and then reached through the history (asLoaded()).
  std::vector<geometry::Ring> rings = std::move(scene.road.rings);
  scene_ = std::move(scene);  // all but the rings
  scene_.road.rings.resize(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    geometry::Ring& r = scene_.road.rings[k];
    geometry::reserveWithRoom(r, rings[k].size());
    r.assign(rings[k].begin(), rings[k].end());
    geometry::Ring().swap(rings[k]);
  }
}

Document Document::load(const std::string& path) {
  return Document(loadScene(path), path);
}

bool Document::undo() {
  if (inGesture_) endGesture();
  if (undo_.empty()) return false;
  roomForOneMore(redo_);  // before anything changes: the step cannot be lost once applied
  Step step = std::move(undo_.back());
  undo_.pop_back();
  for (auto it = step.exchanges.rbegin(); it != step.exchanges.rend(); ++it) apply(*it);
  std::swap(stateId_, step.stateId);
  ++revision_;
  ++loadedSteps_;
  noteVertex(step, /*forwards=*/false);
  redo_.push_back(std::move(step));
  return true;
}

bool Document::redo() {
  if (inGesture_) endGesture();
  if (redo_.empty()) return false;
  roomForOneMore(undo_);
  Step step = std::move(redo_.back());
  redo_.pop_back();
  for (Exchange& exchange : step.exchanges) apply(exchange);
  std::swap(stateId_, step.stateId);
  ++revision_;
  --loadedSteps_;
  noteVertex(step, /*forwards=*/true);
  undo_.push_back(std::move(step));
  return true;
}

void Document::apply(Exchange& e) {
  swapInto(scene_, e);
}

void Document::swapInto(Scene& s, Exchange& e) {
  using Kind = Exchange::Kind;
  switch (e.kind) {
    case Kind::Vertex:
      std::swap(s.road.rings[static_cast<std::size_t>(e.ring)][static_cast<std::size_t>(e.index)],
                e.point);
      return;
    case Kind::VertexPresence: {
      if (e.present) {
        std::tie(e.point, e.sharpness) = eraseVertexAt(s.road, e.ring, e.index);
      } else {
        insertVertexAt(s.road, e.ring, e.index, e.point, e.sharpness);
        e.sharpness.reset();
      }
      e.present = !e.present;
      return;
    }
    case Kind::Sharpness: {
      const std::optional<double> now = cornerAt(s.road, e.ring, e.index);
      setCornerAt(s.road, e.ring, e.index, e.sharpness);
      e.sharpness = now;
      return;
    }
    case Kind::Cars:
      std::swap(s.cars, e.cars);
      return;
    case Kind::Settings:
      std::swap(s.settings, e.settings);
      return;
    case Kind::Scene:
      std::swap(s, *e.scene);
      return;
  }
}

bool Document::isNoChange(const Exchange& e) const {
  using Kind = Exchange::Kind;
  switch (e.kind) {
    case Kind::Vertex:
      return scene_.road
                 .rings[static_cast<std::size_t>(e.ring)][static_cast<std::size_t>(e.index)] ==
             e.point;
    case Kind::VertexPresence:
      return false;
    case Kind::Sharpness:
      return cornerAt(scene_.road, e.ring, e.index) == e.sharpness;
    case Kind::Cars:
      return scene_.cars == e.cars;
    case Kind::Settings:
      return scene_.settings == e.settings;
    case Kind::Scene:
      return scene_ == *e.scene;
  }
  return false;
}

namespace {

std::size_t carBytes(const std::vector<Car>& cars) {
  std::size_t n = cars.size() * sizeof(Car);
  for (const Car& car : cars) n += car.track.keyframes.size() * sizeof(anim::Keyframe);
  return n;
}

std::size_t sceneBytes(const Scene& scene) {
  return sizeof(Scene) + carBytes(scene.cars) + scene.road.vertexCount() * sizeof(glm::dvec2) +
         scene.road.corners.size() * sizeof(geometry::Corner);
}

}  // namespace

std::size_t Document::stepBytes(const Step& step) {
  std::size_t bytes = sizeof(Step) + step.exchanges.size() * sizeof(Exchange);
  for (const Exchange& e : step.exchanges) {
    bytes += carBytes(e.cars);
    if (e.scene) bytes += sceneBytes(*e.scene);
  }
  return bytes;
}

std::size_t Document::historyBytes() const {
  std::size_t bytes = 0;
  for (const std::vector<Step>* steps : {&undo_, &redo_, &beforeHistory_}) {
    for (const Step& step : *steps) bytes += stepBytes(step);
  }
  return bytes;
}

std::size_t Document::loadedCopyBytes() const {
  return asLoaded_ ? sceneBytes(*asLoaded_) : 0;
}

Scene Document::asLoaded() const {
  return loadedScene(inGesture_ ? &gesture_ : nullptr);
}

Scene Document::loadedScene(const Step* pending) const {
  if (asLoaded_) return *asLoaded_;
  // Walks from a copy of the scene: each exchange on the way is applied to the copy as the
  // history holds it (a copy of it swapped in, the history left as it is).
  Scene s = scene_;
  const auto cross = [&s](const Exchange& e) {
    if (e.kind == Exchange::Kind::Scene) {
      s = *e.scene;
      return;
    }
    Exchange c = e;
    swapInto(s, c);
  };
  const auto back = [&](const Step& step) {
    for (auto it = step.exchanges.rbegin(); it != step.exchanges.rend(); ++it) cross(*it);
  };
  if (pending != nullptr) back(*pending);
  if (loadedSteps_ > 0) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(loadedSteps_); ++k) {
      for (const Exchange& e : redo_[redo_.size() - 1 - k].exchanges) cross(e);
    }
  } else {
    const auto depth = static_cast<std::size_t>(-loadedSteps_);
    for (std::size_t k = 0; k < depth; ++k) {
      back(k < undo_.size() ? undo_[undo_.size() - 1 - k]
                            : beforeHistory_[beforeHistory_.size() - 1 - (k - undo_.size())]);
    }
  }
  return s;
}

void Document::keepLoaded(const Step* pending) {
  if (asLoaded_) return;
  asLoaded_ = loadedScene(pending);
  std::vector<Step>().swap(beforeHistory_);
  beforeHistoryBytes_ = 0;
}

void Document::loadedIsCurrent() {
  asLoaded_.reset();
  std::vector<Step>().swap(beforeHistory_);
  beforeHistoryBytes_ = 0;
  loadedSteps_ = 0;
}

void Document::roomForOneMore(std::vector<Step>& steps) {
  if (steps.size() == steps.capacity()) steps.reserve(std::max<std::size_t>(8, 2 * steps.size()));
}

Document::Step& Document::pushStep(Step&& step) {
  // What may throw (bad_alloc) comes before anything changes. A new step clears redo: an
  // as-loaded scene ahead in it (after a reload or a reset was undone) is kept as a copy
  // first, while the way to it is still there. The step's own exchanges (a gesture's) are
  // already applied.
  if (!asLoaded_ && loadedSteps_ > 0) keepLoaded(&step);
  roomForOneMore(undo_);
  roomForOneMore(beforeHistory_);
  undo_.push_back(std::move(step));
  --loadedSteps_;
  redo_.clear();
  if (undo_.size() > kMaxUndoSteps) {
    // The oldest step goes. When the as-loaded scene lies before it, the step is kept aside
    // as the way back to it, until that way holds more than a copy of the scene would.
    if (!asLoaded_ && static_cast<std::size_t>(-loadedSteps_) >= undo_.size()) {
      beforeHistoryBytes_ += stepBytes(undo_.front());
      beforeHistory_.push_back(std::move(undo_.front()));
    }
    undo_.erase(undo_.begin());
    if (beforeHistoryBytes_ > sceneBytes(scene_)) {
      try {
        keepLoaded(nullptr);
      } catch (const std::bad_alloc&) {
        // Without room for the copy the way back stays, longer than a copy.
      }
    }
  }
  return undo_.back();
}

void Document::beginGesture() {
  if (inGesture_) return;
  inGesture_ = true;
  gestureChanged_ = false;
  gesture_ = Step{{}, stateId_};
}

void Document::endGesture() {
  if (!inGesture_) return;
  inGesture_ = false;
  if (!gestureChanged_) return;
  // Did the gesture end where it started? Moves, cars and settings compare in place; with an
  // inserted or deleted vertex (indices shift) or a whole scene, the start is rebuilt by
  // undoing the exchanges on the scene and compared with a copy of the end.
  const bool simple =
      std::none_of(gesture_.exchanges.begin(), gesture_.exchanges.end(), [](const Exchange& e) {
        return e.kind == Exchange::Kind::VertexPresence || e.kind == Exchange::Kind::Scene;
      });
  bool back = false;
  if (simple) {
    back = std::all_of(gesture_.exchanges.begin(), gesture_.exchanges.end(),
                       [&](const Exchange& e) { return isNoChange(e); });
  } else {
    const Scene end = scene_;
    for (auto it = gesture_.exchanges.rbegin(); it != gesture_.exchanges.rend(); ++it) apply(*it);
    back = scene_ == end;
    for (Exchange& e : gesture_.exchanges) apply(e);
  }
  if (back) {
    // Dragged back to where it started: no step, and the state is the old one again.
    stateId_ = gesture_.stateId;
    ++revision_;
    noteVertex(gesture_, true);  // nothing changed at all: the road differs in no vertex
  } else {
    try {
      pushStep(std::move(gesture_));
    } catch (...) {
      inGesture_ = true;  // nothing was taken from the gesture: it stays open
      throw;
    }
  }
  gesture_ = {};
}

Document::Step& Document::willChange() {
  if (inGesture_) {
    gestureChanged_ = true;
    return gesture_;
  }
  return pushStep(Step{{}, stateId_});
}

void Document::recordVertex(Step& step, int ring, int i) {
  // A drag moves the same vertex again and again: the first exchange already holds where it
  // started, which is all undo needs.
  if (!step.exchanges.empty()) {
    const Exchange& last = step.exchanges.back();
    if (last.kind == Exchange::Kind::Vertex && last.ring == ring && last.index == i) return;
  }
  Exchange e;
  e.kind = Exchange::Kind::Vertex;
  e.ring = ring;
  e.index = i;
  e.point = scene_.road.rings[static_cast<std::size_t>(ring)][static_cast<std::size_t>(i)];
  step.exchanges.push_back(std::move(e));
}

void Document::recordPresence(Step& step, int ring, int i, bool presentAfter) {
  Exchange e;
  e.kind = Exchange::Kind::VertexPresence;
  e.ring = ring;
  e.index = i;
  e.present = presentAfter;
  if (!presentAfter) {
    e.point = scene_.road.rings[static_cast<std::size_t>(ring)][static_cast<std::size_t>(i)];
    e.sharpness = cornerAt(scene_.road, ring, i);
  }
  step.exchanges.push_back(std::move(e));
}

void Document::recordSharpness(Step& step, int ring, int i) {
  // A slider drag sets the same vertex again and again: the first exchange holds the start.
  if (!step.exchanges.empty()) {
    const Exchange& last = step.exchanges.back();
    if (last.kind == Exchange::Kind::Sharpness && last.ring == ring && last.index == i) return;
  }
  Exchange e;
  e.kind = Exchange::Kind::Sharpness;
  e.ring = ring;
  e.index = i;
  e.sharpness = cornerAt(scene_.road, ring, i);
  step.exchanges.push_back(std::move(e));
}

// The cars (settings) as they were before the step: once per step, unless a whole-scene
// exchange came after the one recorded.
void Document::recordCars(Step& step) {
  for (auto it = step.exchanges.rbegin(); it != step.exchanges.rend(); ++it) {
    if (it->kind == Exchange::Kind::Scene) break;
    if (it->kind == Exchange::Kind::Cars) return;
  }
  Exchange e;
  e.kind = Exchange::Kind::Cars;
  e.cars = scene_.cars;
  step.exchanges.push_back(std::move(e));
}

void Document::recordSettings(Step& step) {
  for (auto it = step.exchanges.rbegin(); it != step.exchanges.rend(); ++it) {
    if (it->kind == Exchange::Kind::Scene) break;
    if (it->kind == Exchange::Kind::Settings) return;
  }
  Exchange e;
  e.kind = Exchange::Kind::Settings;
  e.settings = scene_.settings;
  step.exchanges.push_back(std::move(e));
}

void Document::recordScene(Step& step) {
  Exchange e;
  e.kind = Exchange::Kind::Scene;
  e.scene = scene_;
  step.exchanges.push_back(std::move(e));
}

void Document::changed() {
  ++revision_;
  stateId_ = nextStateId_++;
}

void Document::noteVertex(const Step& step, bool forwards) {
  // A step whose road exchanges are one VertexPresence and, of that vertex while it is in the
  // ring, Vertex and Sharpness exchanges: after an insert (a click on an edge and the drag of
  // the new vertex), before a delete (a vertex dragged off the window). The road then differs
  // by that vertex alone, where it ended up (cars and settings are not the road's).
  const Exchange* presence = nullptr;
  std::size_t presences = 0;
  for (const Exchange& e : step.exchanges)
    if (e.kind == Exchange::Kind::VertexPresence) presence = &e, ++presences;
  if (presences == 1) {
    // Applied: `present` says whether the vertex is in the ring now; in the step's own order
    // the presence inserted it when it is present after a redo or absent after an undo.
    const bool insertsForwards = forwards == presence->present;
    bool after = false;  // past the presence in the list
    for (const Exchange& e : step.exchanges) {
      if (&e == presence) {
        after = true;
        continue;
      }
      if (e.kind == Exchange::Kind::Cars || e.kind == Exchange::Kind::Settings) continue;
      const bool sameVertex =
          (e.kind == Exchange::Kind::Vertex || e.kind == Exchange::Kind::Sharpness) &&
          e.ring == presence->ring && e.index == presence->index;
      if (!sameVertex || after != insertsForwards) return;
    }
    presence_ = {revision_, {presence->ring, presence->index, presence->present}};
    return;
  }
  if (presences > 1) return;
  // The road's exchanges of a step made of moveVertex and setSharpness of one vertex: Vertex
  // and Sharpness of that vertex only.
  std::optional<std::array<int, 2>> vertex;
  for (const Exchange& e : step.exchanges) {
    if (e.kind == Exchange::Kind::Cars || e.kind == Exchange::Kind::Settings) continue;
    const bool one = e.kind == Exchange::Kind::Vertex || e.kind == Exchange::Kind::Sharpness;
    if (!one || (vertex && *vertex != std::array<int, 2>{e.ring, e.index})) return;
    vertex = std::array<int, 2>{e.ring, e.index};
  }
  if (vertex) moved_ = {revision_, (*vertex)[0], (*vertex)[1]};
}

Car* Document::carAt(int car) {
  if (car < 0 || static_cast<std::size_t>(car) >= scene_.cars.size()) return nullptr;
  return &scene_.cars[static_cast<std::size_t>(car)];
}

anim::Keyframe* Document::keyframeAt(int car, int k) {
  Car* c = carAt(car);
  if (c == nullptr || k < 0 || static_cast<std::size_t>(k) >= c->track.keyframes.size()) {
    return nullptr;
  }
  return &c->track.keyframes[static_cast<std::size_t>(k)];
}

bool Document::moveVertex(int ring, int i, glm::dvec2 p) {
  if (ring < 0 || static_cast<std::size_t>(ring) >= scene_.road.rings.size() || !finite(p)) {
    return false;
  }
  geometry::Ring& r = scene_.road.rings[static_cast<std::size_t>(ring)];
  if (i < 0 || static_cast<std::size_t>(i) >= r.size() || r[static_cast<std::size_t>(i)] == p) {
    return false;
  }
  recordVertex(willChange(), ring, i);
  r[static_cast<std::size_t>(i)] = p;
  changed();
  moved_ = {revision_, ring, i};
  return true;
}

bool Document::insertVertex(int ring, int edge, glm::dvec2 p) {
  if (ring < 0 || static_cast<std::size_t>(ring) >= scene_.road.rings.size() || !finite(p)) {
    return false;
  }
  geometry::Ring& r = scene_.road.rings[static_cast<std::size_t>(ring)];
  if (edge < 0 || static_cast<std::size_t>(edge) >= r.size()) return false;
  recordPresence(willChange(), ring, edge + 1, /*presentAfter=*/true);
  insertVertexAt(scene_.road, ring, edge + 1, p, std::nullopt);
  changed();
  presence_ = {revision_, {ring, edge + 1, true}};
  return true;
}

bool Document::deleteVertex(int ring, int i) {
  if (ring < 0 || static_cast<std::size_t>(ring) >= scene_.road.rings.size()) return false;
  geometry::Ring& r = scene_.road.rings[static_cast<std::size_t>(ring)];
  if (i < 0 || static_cast<std::size_t>(i) >= r.size() || r.size() <= 3) return false;
  recordPresence(willChange(), ring, i, /*presentAfter=*/false);
  eraseVertexAt(scene_.road, ring, i);
  changed();
  presence_ = {revision_, {ring, i, false}};
  return true;
}

bool Document::setSharpness(int ring, int i, double sharpness) {
  if (ring < 0 || static_cast<std::size_t>(ring) >= scene_.road.rings.size()) return false;
  const geometry::Ring& r = scene_.road.rings[static_cast<std::size_t>(ring)];
  if (i < 0 || static_cast<std::size_t>(i) >= r.size()) return false;
  if (!(sharpness >= 0.0 && sharpness <= 10.0)) return false;
  const std::optional<double> want =
      sharpness == 0.0 ? std::nullopt : std::optional<double>(sharpness);
  if (cornerAt(scene_.road, ring, i) == want) return false;
  recordSharpness(willChange(), ring, i);
  setCornerAt(scene_.road, ring, i, want);
  changed();
  moved_ = {revision_, ring, i};
  return true;
}

double Document::sharpness(int ring, int i) const {
  if (ring < 0 || static_cast<std::size_t>(ring) >= scene_.road.rings.size() || i < 0) return 0.0;
  return cornerAt(scene_.road, ring, i).value_or(0.0);
}

bool Document::moveKeyframe(int car, int k, glm::dvec2 p) {
  anim::Keyframe* key = keyframeAt(car, k);
  if (key == nullptr || !finite(p) || key->position == p) return false;
  recordCars(willChange());
  keyframeAt(car, k)->position = p;
  changed();
  return true;
}

bool Document::setHeading(int car, int k, double headingDeg) {
  anim::Keyframe* key = keyframeAt(car, k);
  if (key == nullptr || !std::isfinite(headingDeg) || key->headingDeg == headingDeg) return false;
  recordCars(willChange());
  keyframeAt(car, k)->headingDeg = headingDeg;
  changed();
  return true;
}

bool Document::setSpeed(int car, int k, double speed) {
  anim::Keyframe* key = keyframeAt(car, k);
  if (key == nullptr || !std::isfinite(speed) || speed < 0.0 || key->speed == speed) return false;
  recordCars(willChange());
  keyframeAt(car, k)->speed = speed;
  changed();
  return true;
}

bool Document::setDuration(int car, int k, double seconds) {
  anim::Keyframe* key = keyframeAt(car, k);
  if (key == nullptr || !std::isfinite(seconds) || !(seconds > 0.0) || key->duration == seconds) {
    return false;
  }
  recordCars(willChange());
  keyframeAt(car, k)->duration = seconds;
  changed();
  return true;
}

bool Document::setMode(int car, int k, anim::Mode mode) {
  // Collect the keyframes first so that nothing is recorded when nothing changes.
  std::vector<std::pair<std::size_t, std::size_t>> targets;
  for (std::size_t c = 0; c < scene_.cars.size(); ++c) {
    if (car >= 0 && c != static_cast<std::size_t>(car)) continue;
    const auto& keys = scene_.cars[c].track.keyframes;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (k >= 0 && i != static_cast<std::size_t>(k)) continue;
      if (keys[i].mode != mode) targets.emplace_back(c, i);
    }
  }
  if (targets.empty()) return false;
  recordCars(willChange());
  for (const auto& [c, i] : targets) scene_.cars[c].track.keyframes[i].mode = mode;
  changed();
  return true;
}

bool Document::setCarsShown(int n) {
  if (n < 1 || n > kMaxCarsShown) return false;
  const auto want = static_cast<std::size_t>(n);
  const bool same = scene_.settings && scene_.settings->carsShown == n;
  if (same && scene_.cars.size() >= want) return false;
  Step& step = willChange();
  recordSettings(step);
  recordCars(step);
  if (!scene_.settings) scene_.settings = Settings{};
  scene_.settings->carsShown = n;
  if (scene_.cars.empty()) scene_.cars.push_back(carAroundLoop(scene_));
  const std::size_t existing = scene_.cars.size();
  for (std::size_t i = existing; i < want; ++i) {
    const std::size_t round = i / existing;
    scene_.cars.push_back(shiftedCopy(scene_.cars[i % existing], round, scene_.cars));
  }
  changed();
  return true;
}

bool Document::setKeyframeCount(int n) {
  if (n < kMinKeyframesPerCar || n > kMaxKeyframesPerCar) return false;
  std::vector<Car> cars;
  cars.reserve(scene_.cars.size());
  for (const Car& car : scene_.cars) cars.push_back(withKeyframeCount(car, n));
  if (cars == scene_.cars) return false;
  recordCars(willChange());
  scene_.cars = std::move(cars);
  changed();
  return true;
}

bool Document::setPreviewLevel(int level) {
  if (level < 0 || level > geometry::kMaxPreviewLevel) return false;
  if (scene_.settings && scene_.settings->previewLevel == level) return false;
  recordSettings(willChange());
  if (!scene_.settings) scene_.settings = Settings{};
  scene_.settings->previewLevel = level;
  changed();
  return true;
}

void Document::save() {
  if (path_.empty()) throw std::logic_error("the document has no file to save to");
  // SPEC section 6: `s` writes settings.cars_shown and settings.preview_level always. They get
  // the values in effect, so the scene means the same: no undo step, no new revision. That
  // change is in no step, so a way back to the as-loaded scene through it would keep it: the
  // as-loaded scene is kept as a copy first.
  const bool fills =
      !scene_.settings || !scene_.settings->carsShown || !scene_.settings->previewLevel;
  if (fills && !asLoaded_) keepLoaded(inGesture_ ? &gesture_ : nullptr);
  if (!scene_.settings) scene_.settings = Settings{};
  if (!scene_.settings->carsShown) scene_.settings->carsShown = static_cast<int>(carsShown(scene_));
  if (!scene_.settings->previewLevel) scene_.settings->previewLevel = previewLevel(scene_);
  saveScene(scene_, path_);
  savedStateId_ = stateId_;
}

void Document::reload() {
  if (path_.empty()) throw std::logic_error("the document has no file to load");
  Scene loaded = loadScene(path_);
  if (inGesture_) endGesture();
  recordScene(willChange());
  scene_ = std::move(loaded);
  loadedIsCurrent();
  changed();
  savedStateId_ = stateId_;
  loadedStateId_ = stateId_;
}

bool Document::resetToLoaded() {
  if (inGesture_) endGesture();
  Scene loaded = loadedScene(nullptr);
  if (scene_ == loaded) return false;
  // Held as the copy while the step is made: the way to it is not walked again, and it stays
  // reachable if that throws.
  asLoaded_ = std::move(loaded);
  recordScene(willChange());
  scene_ = std::move(*asLoaded_);
  loadedIsCurrent();
  ++revision_;
  stateId_ = loadedStateId_;
  return true;
}

bool Document::replaceScene(Scene scene) {
  if (scene == scene_) return false;
  recordScene(willChange());
  scene_ = std::move(scene);
  changed();
  return true;
}

}  // namespace roadloop::scene
