#include "app.hpp"

#include "keys.hpp"

#include "roadloop/anim/interpolate.hpp"
#include "roadloop/anim/timeline.hpp"
#include "roadloop/scene/io.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>

namespace roadloop::viewer {
namespace {

constexpr double kPickRadiusPx = 8.0;     // vertices, edge middles (window pixels)
constexpr double kHandleRadiusPx = 10.0;  // heading handle, keyframes
constexpr double kZoomPerNotch = 1.2;
constexpr double kStatusSeconds = 4.0;
constexpr render::Color kHover{1.0f, 0.55f, 0.0f, 1.0f};

#ifdef ROADLOOP_DEFAULT_SCENE
constexpr const char* kDefaultScene = ROADLOOP_DEFAULT_SCENE;
#else
constexpr const char* kDefaultScene = "";
#endif

// A heading (degrees) pointing from `from` to `to`, the turn nearest to `near`.
double headingTowards(glm::dvec2 from, glm::dvec2 to, double near) {
  const glm::dvec2 d = to - from;
  if (!(glm::length(d) > 0.0)) return near;
  const double angle = std::atan2(d.y, d.x) * 180.0 / std::numbers::pi;
  return near + anim::wrapDeg(angle - near);
}

}  // namespace

void App::open(const std::string& path) {
  if (!path.empty()) {
    doc = scene::Document::load(path);
  } else if (std::filesystem::exists(kDefaultScene)) {
    doc = scene::Document(scene::loadScene(kDefaultScene));
  } else {
    doc = scene::Document();
  }
  autosaver = {};
  autosaveOffer = scene::autosaveToOffer(doc.path());
  selectedCar = -1;
  selectedKeyframe = -1;
  time = 0.0;
  pipeline.reset();
  sceneLayerKey_.reset();
}

void App::fitView() {
  geometry::Bounds b = render::sceneBounds(doc.scene());
  if (b.empty()) b = {{-10.0, -10.0}, {10.0, 10.0}};
  // Frame the part of the window the panel leaves free, when enough of it is left.
  const int panel = static_cast<int>(panelWidthPx_);
  const int free = view.width - panel;
  if (panel > 0 && free >= view.width / 2) {
    view.camera = render::Camera::fit(b, free, view.height);
    view.camera.centre.x -= 0.5 * panel * view.camera.unitsPerPixel;
  } else {
    view.camera = render::Camera::fit(b, view.width, view.height);
  }
}

void App::updateDerived() {
  PipelineInputs inputs;
  inputs.showPreview = showPreview;
  inputs.showComparison = showComparison;
  inputs.draggingVertex = drag.kind == Drag::Kind::Vertex;
  inputs.movedVertex = doc.movedVertex();
  pipeline.update(doc.scene(), doc.revision(), inputs);
}

void App::setTime(double seconds) {
  if (!std::isfinite(seconds)) return;
  const double p = period();
  time = p > 0.0 && seconds >= p ? std::fmod(seconds, p) : std::max(seconds, 0.0);
}

void App::setPlaybackSpeed(double speed) {
  if (std::isfinite(speed)) playbackSpeed = std::clamp(speed, 0.0, 4.0);
}

void App::selectCar(int car) {
  const int cars = static_cast<int>(scene::carsShown(doc.scene()));
  if (car < -1 || car >= cars) return;
  if (car != selectedCar) selectedKeyframe = -1;
  selectedCar = car;
}

void App::selectKeyframe(int keyframe) {
  if (selectedCar < 0) return;
  const auto& car = doc.scene().cars[static_cast<std::size_t>(selectedCar)];
  if (keyframe < -1 || keyframe >= static_cast<int>(car.track.keyframes.size())) return;
  selectedKeyframe = keyframe;
}

void App::forgetDeletedVertex(int ring, int index) {
  if (!selectedVertex || selectedVertex->ring != ring) return;
  if (selectedVertex->index == index)
    selectedVertex.reset();
  else if (selectedVertex->index > index)
    --selectedVertex->index;
}

void App::setSelectedSharpness(double sharpness) {
  if (!selectedVertex || !std::isfinite(sharpness)) return;
  doc.setSharpness(selectedVertex->ring, selectedVertex->index, std::clamp(sharpness, 0.0, 10.0));
}

void App::showFinding(std::size_t car, double seconds) {
  playing = false;
  if (car < scene::carsShown(doc.scene())) selectCar(static_cast<int>(car));
  setTime(seconds);
  char text[64];
  std::snprintf(text, sizeof text, " at %.3f s", time);
  say("car " + std::to_string(car) + text);
}

void App::advance(double dt) {
  if (!playing) return;
  time += dt * playbackSpeed;
  const double p = period();
  // Keep the clock within a period so the slider stays meaningful; cars loop by themselves.
  if (p > 0.0 && time >= p) time = std::fmod(time, p);
}

double App::period() const {
  double longest = 0.0;
  const std::size_t shown = scene::carsShown(doc.scene());
  const scene::Derived& derived = pipeline.derived();
  for (std::size_t i = 0; i < shown && i < derived.timelines.size(); ++i) {
    if (derived.timelines[i]) longest = std::max(longest, derived.timelines[i]->period());
  }
  return longest;
}

const render::DrawList& App::sceneLayer() {
  const SceneLayerKey key{pipeline.version(), showPreview, roadEditor,
                          showComb,           selectedCar, selectedKeyframe};
  if (!sceneLayerKey_ || !(*sceneLayerKey_ == key)) {
    render::DrawOptions options;
    options.defaultCarSize = pipeline.defaultCarSize();
    options.showPreview = showPreview;
    options.showVertices = roadEditor;
    options.selectedCar = selectedCar;
    options.selectedKeyframe = selectedKeyframe;
    options.showCurvatureComb = showComb;
    if (pipeline.checks()) options.checks = &*pipeline.checks();
    render::buildDrawList(doc.scene(), pipeline.derived(), options, sceneLayer_,
                          render::Layers::Scene);
    sceneLayerKey_ = key;
  }
  return sceneLayer_;
}

const render::DrawList& App::carLayer() {
  const scene::Derived& derived = pipeline.derived();
  render::DrawOptions options;
  options.time = time;
  options.selectedCar = selectedCar;
  options.selectedKeyframe = selectedKeyframe;
  options.defaultCarSize = pipeline.defaultCarSize();
  poses_.clear();
  for (std::size_t i = 0; i < scene::carsShown(doc.scene()); ++i) {
    const bool drivable = i < derived.timelines.size() && derived.timelines[i];
    // A car that cannot be driven is not drawn posed; its dummy pose is never looked at.
    poses_.push_back(drivable ? derived.timelines[i]->at(time).pose : anim::Pose{});
  }
  // The warning outline: the car's point off the road (off_road), its body leaving the road
  // or meeting another body (SPEC section 7), decided at this frame's time.
  bodyFlags_ = bodyFlags(doc.scene(), derived, pipeline.locator(), poses_, *options.defaultCarSize);
  options.offRoad.assign(poses_.size(), false);
  if (const geometry::RoadLocator* locator = pipeline.locator())
    options.offRoad = scene::offRoadNow(*locator, poses_);
  for (std::size_t i = 0; i < poses_.size(); ++i)
    options.offRoad[i] = options.offRoad[i] || bodyFlags_.offRoad[i] || bodyFlags_.colliding[i];
  options.poses.swap(poses_);  // evaluated once per frame; swapped back below
  render::DrawList& list = carLayer_;
  render::buildDrawList(doc.scene(), derived, options, list, render::Layers::Cars);
  poses_.swap(options.poses);
  list.background = sceneLayer_.background;
  if (roadEditor) {
    const auto& rings = doc.scene().road.rings;
    auto point = [&](const VertexHit& h, int offset) {
      const geometry::Ring& ring = rings[static_cast<std::size_t>(h.ring)];
      const std::size_t i =
          (static_cast<std::size_t>(h.index) + static_cast<std::size_t>(offset)) % ring.size();
      return ring[i];
    };
    if (drag.kind == Drag::Kind::Vertex) {
      const glm::dvec2 p = point({drag.ring, drag.index, 0.0}, 0);
      const bool off =
          cursor.x < 0 || cursor.y < 0 || cursor.x >= view.width || cursor.y >= view.height;
      list.markers.push_back({glm::vec2(p), 16.0f,
                              off ? render::Marker::Shape::Cross : render::Marker::Shape::Ring,
                              kHover});
    } else if (hoverVertex && static_cast<std::size_t>(hoverVertex->ring) < rings.size() &&
               static_cast<std::size_t>(hoverVertex->index) <
                   rings[static_cast<std::size_t>(hoverVertex->ring)].size()) {
      list.markers.push_back(
          {glm::vec2(point(*hoverVertex, 0)), 14.0f, render::Marker::Shape::Ring, kHover});
    } else if (hoverEdge && static_cast<std::size_t>(hoverEdge->ring) < rings.size() &&
               static_cast<std::size_t>(hoverEdge->index) <
                   rings[static_cast<std::size_t>(hoverEdge->ring)].size()) {
      const glm::dvec2 a = point(*hoverEdge, 0);
      const glm::dvec2 b = point(*hoverEdge, 1);
      render::Polyline edge;
      edge.points = {glm::vec2(a), glm::vec2(b)};
      edge.widthPx = 3.0f;
      edge.color = kHover;
      list.polylines.push_back(edge);
      list.markers.push_back(
          {glm::vec2(cursorWorldOn(a, b)), 9.0f, render::Marker::Shape::Disc, kHover});
    }
  }
  return list;
}

render::DrawList App::drawList() {
  render::DrawList list = sceneLayer();
  const render::DrawList& cars = carLayer();
  list.polylines.insert(list.polylines.end(), cars.polylines.begin(), cars.polylines.end());
  list.cars.insert(list.cars.end(), cars.cars.begin(), cars.cars.end());
  list.markers.insert(list.markers.end(), cars.markers.begin(), cars.markers.end());
  return list;
}

glm::dvec2 App::cursorWorldOn(glm::dvec2 a, glm::dvec2 b) const {
  const glm::dvec2 p = view.toWorld(cursor);
  const glm::dvec2 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  if (!(length2 > 0.0)) return a;
  const double t = std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

void App::clampSelection() {
  const auto& cars = doc.scene().cars;
  if (selectedCar >= static_cast<int>(scene::carsShown(doc.scene())) ||
      selectedCar >= static_cast<int>(cars.size())) {
    selectedCar = -1;
  }
  if (selectedCar < 0) {
    selectedKeyframe = -1;
  } else if (selectedKeyframe >=
             static_cast<int>(cars[static_cast<std::size_t>(selectedCar)].track.keyframes.size())) {
    selectedKeyframe = -1;
  }
  const auto& rings = doc.scene().road.rings;
  auto valid = [&](const std::optional<VertexHit>& h) {
    return h && static_cast<std::size_t>(h->ring) < rings.size() &&
           static_cast<std::size_t>(h->index) < rings[static_cast<std::size_t>(h->ring)].size();
  };
  if (!valid(hoverVertex)) hoverVertex.reset();
  if (!valid(hoverEdge)) hoverEdge.reset();
  if (!valid(selectedVertex)) selectedVertex.reset();
}

void App::tickAutosave(double now) {
  if (autosaveOffer) return;
  const std::string before = autosaver.lastError();
  autosaver.tick(doc, now);
  const std::string& error = autosaver.lastError();
  if (!error.empty() && error != before) {
    say("cannot autosave: " + error);
    std::fprintf(stderr, "roadloop-view: autosave: %s\n", error.c_str());
  }
}

void App::answerAutosave(AutosaveAnswer answer) {
  if (!autosaveOffer) return;
  const std::string file = *autosaveOffer;
  autosaveOffer.reset();
  if (answer == AutosaveAnswer::Restore) {
    try {
      doc.replaceScene(scene::loadAutosave(file));
      say("restored the unsaved changes (s saves them, Ctrl+Z undoes)");
    } catch (const std::exception& e) {
      // Kept: it is offered again next time.
      say(std::string("cannot restore: ") + e.what());
      std::fprintf(stderr, "roadloop-view: %s\n", e.what());
    }
    clampSelection();
    return;
  }
  std::error_code error;
  std::filesystem::remove(file, error);
  say(error ? "cannot remove " + file + ": " + error.message() : "autosave discarded");
}

void App::save() {
  try {
    if (doc.path().empty()) doc.setPath(scene::kUntitledScene);
    doc.save();
    autosaver.remove(doc);
    say("saved " + doc.path());
  } catch (const std::exception& e) {
    say(std::string("cannot save: ") + e.what());
    std::fprintf(stderr, "roadloop-view: %s\n", e.what());
  }
}

std::string App::title() const {
  std::string t = "roadloop \xE2\x80\x94 ";
  t += doc.path().empty() ? "(untitled)" : std::filesystem::path(doc.path()).filename().string();
  if (doc.dirty()) t += " *";
  return t;
}

void App::say(std::string text) {
  status = std::move(text);
  statusUntil = clock_ + kStatusSeconds;
}

void App::onKey(int key, int mods, bool repeat, bool uiWantsKeyboard) {
  const KeyMode mode = autosaveOffer  ? KeyMode::AutosaveDialog
                       : askingToQuit ? KeyMode::QuitDialog
                                      : KeyMode::Normal;
  const KeyBinding* binding = findBinding(key, mods, mode);
  if (binding == nullptr || (repeat && !binding->repeats)) return;
  if (mode == KeyMode::Normal && !binding->always) {
    if (uiWantsKeyboard) return;  // typing in a field
    // A key ends a drag of the document first, so undo, reset or load never race with it.
    if (drag.kind != Drag::Kind::None && drag.kind != Drag::Kind::Pan) {
      doc.endGesture();
      drag = {};
    }
  }
  run(binding->command, binding->arg);
}

void App::run(Command command, int arg) {
  switch (command) {
    case Command::SetMode: {
      const anim::Mode m = arg == 0   ? anim::Mode::Linear
                           : arg == 1 ? anim::Mode::Bezier
                                      : anim::Mode::Circular;
      const std::string name(anim::modeName(m));
      if (selectedCar >= 0 && selectedKeyframe >= 0) {
        doc.setMode(selectedCar, selectedKeyframe, m);
        say("keyframe " + std::to_string(selectedKeyframe) + ": " + name);
      } else {
        doc.setMode(-1, -1, m);
        say("every keyframe: " + name);
      }
      break;
    }
    case Command::ToggleRoadEditor:
      roadEditor = !roadEditor;
      hoverVertex.reset();
      hoverEdge.reset();
      say(roadEditor ? "road editor on" : "road editor off (road locked)");
      break;
    case Command::ShowCars:
      doc.setCarsShown(arg);
      say("showing " + std::to_string(arg) + (arg == 1 ? " car" : " cars"));
      clampSelection();
      break;
    case Command::SetKeyframes:
      doc.setKeyframeCount(arg);
      say(std::to_string(arg) + " keyframes per car");
      clampSelection();
      break;
    case Command::TogglePlay:
      playing = !playing;
      say(playing ? "playing" : "paused");
      break;
    case Command::Save:
      save();
      break;
    case Command::Load:
      if (doc.path().empty()) {
        say("no file to load: the scene was never saved");
        break;
      }
      try {
        doc.reload();
        say("loaded " + doc.path());
      } catch (const std::exception& e) {
        say(std::string("cannot load: ") + e.what());
        std::fprintf(stderr, "roadloop-view: %s\n", e.what());
      }
      clampSelection();
      break;
    case Command::Reset:
      doc.resetToLoaded();
      time = 0.0;
      say("reset to the scene as loaded");
      clampSelection();
      break;
    case Command::Undo:
      say(doc.undo() ? "undo" : "nothing to undo");
      clampSelection();
      break;
    case Command::Redo:
      say(doc.redo() ? "redo" : "nothing to redo");
      clampSelection();
      break;
    case Command::TogglePreview:
      showPreview = !showPreview;
      say(showPreview ? "preview on" : "preview off");
      break;
    case Command::PreviewLevel: {
      const int level = scene::previewLevel(doc.scene()) + arg;
      if (doc.setPreviewLevel(level)) say("preview level " + std::to_string(level));
      break;
    }
    case Command::ToggleComparison:
      showComparison = !showComparison;
      if (showComparison && !showPreview) showPreview = true;
      break;
    case Command::ToggleCorner: {
      std::optional<VertexHit> v = roadEditor && hoverVertex ? hoverVertex : selectedVertex;
      if (!roadEditor || !v) {
        say("road editor on (r), then point at a vertex to make it a corner");
        break;
      }
      selectedVertex = v;
      const bool sharp = doc.sharpness(v->ring, v->index) > 0.0;
      doc.setSharpness(v->ring, v->index, sharp ? 0.0 : 10.0);
      say("vertex " + std::to_string(v->index) +
          (v->ring == 0 ? "" : " of hole " + std::to_string(v->ring - 1)) +
          (sharp ? ": smooth" : ": corner (sharpness 10)"));
      break;
    }
    case Command::ToggleComb:
      showComb = !showComb;
      if (showComb && !showPreview) showPreview = true;
      say(showComb ? "curvature comb on" : "curvature comb off");
      break;
    case Command::Rewind:
      time = 0.0;
      break;
    case Command::RunChecks:
      pipeline.requestChecks();
      say("running the road checks");
      break;
    case Command::Fit:
      fitView();
      break;
    case Command::ToggleHelp:
      showHelp = !showHelp;
      break;
    case Command::Escape:
      if (showHelp) {
        showHelp = false;
      } else {
        selectedCar = -1;
        selectedKeyframe = -1;
      }
      break;
    case Command::Screenshot:
      screenshotRequested_ = true;
      break;
    case Command::Quit:
      requestQuit();  // with an autosave on offer, it stays to be offered next time
      break;
    case Command::DeleteVertex:
      if (roadEditor && hoverVertex && drag.kind == Drag::Kind::None) {
        if (!doc.deleteVertex(hoverVertex->ring, hoverVertex->index)) {
          say("a ring keeps at least 3 vertices");
        } else {
          forgetDeletedVertex(hoverVertex->ring, hoverVertex->index);
        }
        hoverVertex.reset();
        clampSelection();
      }
      break;
    case Command::QuitSave:
      answerQuit(QuitAnswer::Save);
      break;
    case Command::QuitDiscard:
      answerQuit(QuitAnswer::Discard);
      break;
    case Command::QuitCancel:
      answerQuit(QuitAnswer::Cancel);
      break;
    case Command::AutosaveRestore:
      answerAutosave(AutosaveAnswer::Restore);
      break;
    case Command::AutosaveDiscard:
      answerAutosave(AutosaveAnswer::Discard);
      break;
  }
}

void App::onMouseButton(int button, bool pressed, int /*mods*/, bool uiWantsMouse) {
  if (!pressed) {
    if (drag.kind == Drag::Kind::Vertex) {
      const bool off =
          cursor.x < 0 || cursor.y < 0 || cursor.x >= view.width || cursor.y >= view.height;
      if (off) {
        if (doc.deleteVertex(drag.ring, drag.index)) {
          forgetDeletedVertex(drag.ring, drag.index);
          say("vertex deleted");
        } else {
          doc.moveVertex(drag.ring, drag.index, drag.grabOffset);  // back where it was
          say("a ring keeps at least 3 vertices");
        }
      }
    }
    if (drag.kind != Drag::Kind::None) doc.endGesture();
    drag = {};
    clampSelection();
    return;
  }
  if (askingToQuit || autosaveOffer || uiWantsMouse || drag.kind != Drag::Kind::None) return;
  const glm::dvec2 world = view.toWorld(cursor);
  if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) {
    drag.kind = Drag::Kind::Pan;
    drag.lastPixel = cursor;
    return;
  }
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  const double pick = kPickRadiusPx * pixelScale_;
  const scene::Scene& s = doc.scene();
  if (roadEditor) {
    if (auto v = pickVertex(s, view, cursor, pick)) {
      doc.beginGesture();
      selectedVertex = *v;
      drag.kind = Drag::Kind::Vertex;
      drag.ring = v->ring;
      drag.index = v->index;
      // For a vertex drag, grabOffset keeps the vertex's start (to put it back when refused).
      drag.grabOffset =
          s.road.rings[static_cast<std::size_t>(v->ring)][static_cast<std::size_t>(v->index)];
      return;
    }
    if (auto e = pickEdgeMiddle(s, view, cursor, pick)) {
      const geometry::Ring& ring = s.road.rings[static_cast<std::size_t>(e->ring)];
      const glm::dvec2 a = ring[static_cast<std::size_t>(e->index)];
      const glm::dvec2 b = ring[(static_cast<std::size_t>(e->index) + 1) % ring.size()];
      const glm::dvec2 p = cursorWorldOn(a, b);
      doc.beginGesture();
      if (doc.insertVertex(e->ring, e->index, p)) {
        selectedVertex = VertexHit{e->ring, e->index + 1, 0.0};
        drag.kind = Drag::Kind::Vertex;
        drag.ring = e->ring;
        drag.index = e->index + 1;
        drag.grabOffset = p;
        hoverEdge.reset();
        say("vertex inserted");
      } else {
        doc.endGesture();
      }
      return;
    }
  } else {
    const double handle = kHandleRadiusPx * pixelScale_;
    if (selectedCar >= 0 && selectedKeyframe >= 0) {
      const glm::dvec2 tip = view.toPixel(headingHandle(s, selectedCar, selectedKeyframe));
      if (glm::distance(tip, cursor) <= handle) {
        doc.beginGesture();
        drag.kind = Drag::Kind::Heading;
        drag.index = selectedKeyframe;
        return;
      }
    }
    if (selectedCar >= 0) {
      const int k = pickKeyframe(s, view, selectedCar, cursor, handle);
      if (k >= 0) {
        selectedKeyframe = k;
        doc.beginGesture();
        drag.kind = Drag::Kind::Keyframe;
        drag.index = k;
        const auto& key = s.cars[static_cast<std::size_t>(selectedCar)]
                              .track.keyframes[static_cast<std::size_t>(k)];
        drag.grabOffset = key.position - world;
        return;
      }
    }
    const int car = pickCar(s, view, cursor, time, 3.0 * pixelScale_);
    if (car >= 0) {
      if (car != selectedCar) selectedKeyframe = -1;
      selectedCar = car;
      const std::string name =
          s.cars[static_cast<std::size_t>(car)].name.value_or("car " + std::to_string(car));
      say("editing " + name + ": drag its keyframes (0 first)");
      return;
    }
    selectedCar = -1;
    selectedKeyframe = -1;
  }
  // Nothing under the cursor: the left button pans too.
  drag.kind = Drag::Kind::Pan;
  drag.lastPixel = cursor;
}

void App::onCursor(glm::dvec2 pixel) {
  cursor = pixel;
  const glm::dvec2 world = view.toWorld(pixel);
  switch (drag.kind) {
    case Drag::Kind::Vertex:
      doc.moveVertex(drag.ring, drag.index, world);
      return;
    case Drag::Kind::Keyframe:
      doc.moveKeyframe(selectedCar, drag.index, world + drag.grabOffset);
      return;
    case Drag::Kind::Heading: {
      const auto& key = doc.scene()
                            .cars[static_cast<std::size_t>(selectedCar)]
                            .track.keyframes[static_cast<std::size_t>(drag.index)];
      doc.setHeading(selectedCar, drag.index, headingTowards(key.position, world, key.headingDeg));
      return;
    }
    case Drag::Kind::Pan: {
      const glm::dvec2 d = pixel - drag.lastPixel;
      view.camera.centre += glm::dvec2(-d.x, d.y) * view.camera.unitsPerPixel;
      drag.lastPixel = pixel;
      return;
    }
    case Drag::Kind::None:
      break;
  }
  if (roadEditor) {
    const double pick = kPickRadiusPx * pixelScale_;
    hoverVertex = pickVertex(doc.scene(), view, pixel, pick);
    hoverEdge = hoverVertex ? std::nullopt : pickEdgeMiddle(doc.scene(), view, pixel, pick);
  }
}

void App::onScroll(double steps, bool uiWantsMouse) {
  if (uiWantsMouse || steps == 0.0) return;
  const glm::dvec2 before = view.toWorld(cursor);
  view.camera.unitsPerPixel /= std::pow(kZoomPerNotch, steps);
  view.camera.unitsPerPixel = std::clamp(view.camera.unitsPerPixel, 1e-9, 1e12);
  view.camera.centre += before - view.toWorld(cursor);
}

void App::requestQuit() {
  if (drag.kind != Drag::Kind::None) {
    doc.endGesture();
    drag = {};
  }
  if (doc.dirty()) {
    askingToQuit = true;
  } else {
    // Nothing unsaved: no autosave is needed (but an unanswered offer stays for next time).
    if (!autosaveOffer) autosaver.remove(doc);
    quit = true;
  }
}

void App::answerQuit(QuitAnswer answer) {
  askingToQuit = false;
  switch (answer) {
    case QuitAnswer::Save:
      save();
      quit = !doc.dirty();
      break;
    case QuitAnswer::Discard:
      autosaver.remove(doc);  // the user let the changes go: nothing to offer next time
      quit = true;
      break;
    case QuitAnswer::Cancel:
      break;
  }
}

}  // namespace roadloop::viewer

namespace roadloop::viewer {

void App::setWindowSize(int framebufferWidth, int framebufferHeight, int windowWidth) {
  view.width = std::max(framebufferWidth, 1);
  view.height = std::max(framebufferHeight, 1);
  pixelScale_ = windowWidth > 0 ? static_cast<double>(framebufferWidth) / windowWidth : 1.0;
}

}  // namespace roadloop::viewer
