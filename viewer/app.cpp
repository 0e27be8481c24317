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
    doc_ = scene::Document::load(path);
  } else if (std::filesystem::exists(kDefaultScene)) {
    doc_ = scene::Document(scene::loadScene(kDefaultScene));
  } else {
    doc_ = scene::Document();
  }
  autosaver_ = {};
  autosaveOffer_ = scene::autosaveToOffer(doc_.path());
  selectedCar_ = -1;
  selectedKeyframe_ = -1;
  time_ = 0.0;
  pipeline_.reset();
  sceneLayerKey_.reset();
}

void App::setDocument(scene::Document doc) {
  doc_ = std::move(doc);
  autosaver_ = {};
  autosaveOffer_.reset();
  selectedCar_ = -1;
  selectedKeyframe_ = -1;
  selectedVertex_.reset();
  time_ = 0.0;
  pipeline_.reset();
  sceneLayerKey_.reset();
}

bool App::writeAutosaveNow() {
  return autosaver_.writeNow(doc_);
}

void App::fitView() {
  geometry::Bounds b = render::sceneBounds(doc_.scene());
  if (b.empty()) b = {{-10.0, -10.0}, {10.0, 10.0}};
  // Frame the part of the window the panel leaves free, when enough of it is left.
  const int panel = static_cast<int>(panelWidthPx_);
  const int free = view_.width - panel;
  if (panel > 0 && free >= view_.width / 2) {
    view_.camera = render::Camera::fit(b, free, view_.height);
    view_.camera.centre.x -= 0.5 * panel * view_.camera.unitsPerPixel;
  } else {
    view_.camera = render::Camera::fit(b, view_.width, view_.height);
  }
}

void App::updateDerived() {
  PipelineInputs inputs;
  inputs.showPreview = showPreview_;
  inputs.showComparison = showComparison_;
  inputs.showCurvatureComb = showComb_ && showPreview_;
  inputs.draggingVertex = drag_.kind == Drag::Kind::Vertex;
  inputs.movedVertex = doc_.movedVertex();
  inputs.presenceChange = doc_.presenceChange();
  pipeline_.update(doc_.scene(), doc_.revision(), inputs);
}

void App::setTime(double seconds) {
  if (!std::isfinite(seconds)) return;
  const double p = period();
  time_ = p > 0.0 && seconds >= p ? std::fmod(seconds, p) : std::max(seconds, 0.0);
}

void App::setPlaybackSpeed(double speed) {
  if (std::isfinite(speed)) playbackSpeed_ = std::clamp(speed, 0.0, 4.0);
}

void App::selectCar(int car) {
  const int cars = static_cast<int>(scene::carsShown(doc_.scene()));
  if (car < -1 || car >= cars) return;
  if (car != selectedCar_) selectedKeyframe_ = -1;
  selectedCar_ = car;
}

void App::selectKeyframe(int keyframe) {
  if (selectedCar_ < 0) return;
  const auto& car = doc_.scene().cars[static_cast<std::size_t>(selectedCar_)];
  if (keyframe < -1 || keyframe >= static_cast<int>(car.track.keyframes.size())) return;
  selectedKeyframe_ = keyframe;
}

void App::forgetDeletedVertex(int ring, int index) {
  if (!selectedVertex_ || selectedVertex_->ring != ring) return;
  if (selectedVertex_->index == index)
    selectedVertex_.reset();
  else if (selectedVertex_->index > index)
    --selectedVertex_->index;
}

void App::setSelectedSharpness(double sharpness) {
  if (!selectedVertex_ || !std::isfinite(sharpness)) return;
  doc_.setSharpness(selectedVertex_->ring, selectedVertex_->index,
                    std::clamp(sharpness, 0.0, 10.0));
}

void App::showFinding(std::size_t car, double seconds) {
  playing_ = false;
  if (car < scene::carsShown(doc_.scene())) selectCar(static_cast<int>(car));
  setTime(seconds);
  char text[64];
  std::snprintf(text, sizeof text, " at %.3f s", time_);
  say("car " + std::to_string(car) + text);
}

void App::advance(double dt) {
  if (!playing_) return;
  time_ += dt * playbackSpeed_;
  const double p = period();
  // Keep the clock within a period so the slider stays meaningful; cars loop by themselves.
  if (p > 0.0 && time_ >= p) time_ = std::fmod(time_, p);
}

double App::period() const {
  double longest = 0.0;
  const std::size_t shown = scene::carsShown(doc_.scene());
  const scene::Derived& derived = pipeline_.derived();
  for (std::size_t i = 0; i < shown && i < derived.timelines.size(); ++i) {
    if (derived.timelines[i]) longest = std::max(longest, derived.timelines[i]->period());
  }
  return longest;
}

render::DrawOptions App::sceneLayerOptions() const {
  render::DrawOptions options;
  options.defaultCarSize = pipeline_.defaultCarSize();
  options.showPreview = showPreview_;
  options.showVertices = roadEditor_;
  options.selectedCar = selectedCar_;
  options.selectedKeyframe = selectedKeyframe_;
  options.showCurvatureComb = showComb_;
  options.shareDerived = true;  // the pipeline's preview (in floats) and fill, held once
  if (pipeline_.checks()) options.checks = &*pipeline_.checks();
  return options;
}

const render::DrawList& App::sceneLayer() {
  const SceneLayerKey key{
      pipeline_.sceneVersion(), showPreview_, roadEditor_, showComb_, selectedCar_,
      selectedKeyframe_};
  if (!sceneLayerKey_ || !(*sceneLayerKey_ == key)) {
    // One vertex moved, inserted or deleted since the layer was built, and nothing else:
    // patched in place (a drag step or a click on a big road), else built again.
    const auto& patch = pipeline_.vertexPatch();
    SceneLayerKey before = key;
    if (patch) before.version = patch->before;
    const bool patchable =
        sceneLayerKey_ && patch && patch->after == key.version && *sceneLayerKey_ == before;
    const render::DrawOptions options = sceneLayerOptions();
    using Kind = Pipeline::VertexPatch::Kind;
    const auto patched = [&] {
      if (patch->kind == Kind::Moved)
        return render::patchMovedVertex(doc_.scene(), pipeline_.derived(), options, patch->ring,
                                        patch->index, sceneLayer_, pipeline_.changedTriangles(),
                                        &sceneLayerLines_, &sceneLayerFill_);
      return render::patchVertexPresence(doc_.scene(), pipeline_.derived(), options, patch->ring,
                                         patch->index, patch->kind == Kind::Inserted, sceneLayer_,
                                         &sceneLayerLines_);
    };
    // What the renderer is told changed (sceneLayerChange): a patch's lines, and a moved
    // vertex's fill (an inserted or deleted one moves every later index: not named).
    sceneLayerLines_.clear();
    sceneLayerFill_.named = false;
    sceneLayerChangedSince_ = 0;
    if (patchable && patched()) {
      ++sceneLayerPatches_;
      sceneLayerChangedSince_ = sceneLayerVersion_;
    } else {
      render::buildDrawList(doc_.scene(), pipeline_.derived(), options, sceneLayer_,
                            render::Layers::Scene);
    }
    sceneLayerKey_ = key;
    ++sceneLayerVersion_;
  }
  return sceneLayer_;
}

const render::DrawList& App::carLayer() {
  const scene::Derived& derived = pipeline_.derived();
  render::DrawOptions options;
  options.time = time_;
  options.selectedCar = selectedCar_;
  options.selectedKeyframe = selectedKeyframe_;
  options.defaultCarSize = pipeline_.defaultCarSize();
  poses_.clear();
  for (std::size_t i = 0; i < scene::carsShown(doc_.scene()); ++i) {
    const bool drivable = i < derived.timelines.size() && derived.timelines[i];
    // A car that cannot be driven is not drawn posed; its dummy pose is never looked at.
    poses_.push_back(drivable ? derived.timelines[i]->at(time_).pose : anim::Pose{});
  }
  // The warning outline: the car's point off the road (off_road), its body leaving the road
  // or meeting another body (SPEC section 7), decided at this frame's time_.
  bodyFlags_ =
      bodyFlags(doc_.scene(), derived, pipeline_.locator(), poses_, *options.defaultCarSize);
  options.offRoad.assign(poses_.size(), false);
  if (const geometry::RoadLocator* locator = pipeline_.locator())
    options.offRoad = scene::offRoadNow(*locator, poses_);
  for (std::size_t i = 0; i < poses_.size(); ++i)
    options.offRoad[i] = options.offRoad[i] || bodyFlags_.offRoad[i] || bodyFlags_.colliding[i];
  options.poses.swap(poses_);  // evaluated once per frame; swapped back below
  render::DrawList& list = carLayer_;
  render::buildDrawList(doc_.scene(), derived, options, list, render::Layers::Cars);
  poses_.swap(options.poses);
  list.background = sceneLayer_.background;
  if (roadEditor_) {
    const auto& rings = doc_.scene().road.rings;
    auto point = [&](const VertexHit& h, int offset) {
      const geometry::Ring& ring = rings[static_cast<std::size_t>(h.ring)];
      const std::size_t i =
          (static_cast<std::size_t>(h.index) + static_cast<std::size_t>(offset)) % ring.size();
      return ring[i];
    };
    if (drag_.kind == Drag::Kind::Vertex) {
      const glm::dvec2 p = point({drag_.ring, drag_.index, 0.0}, 0);
      const bool off =
          cursor_.x < 0 || cursor_.y < 0 || cursor_.x >= view_.width || cursor_.y >= view_.height;
      list.markers.push_back({glm::vec2(p), 16.0f,
                              off ? render::Marker::Shape::Cross : render::Marker::Shape::Ring,
                              kHover});
    } else if (hoverVertex_ && static_cast<std::size_t>(hoverVertex_->ring) < rings.size() &&
               static_cast<std::size_t>(hoverVertex_->index) <
                   rings[static_cast<std::size_t>(hoverVertex_->ring)].size()) {
      list.markers.push_back(
          {glm::vec2(point(*hoverVertex_, 0)), 14.0f, render::Marker::Shape::Ring, kHover});
    } else if (hoverEdge_ && static_cast<std::size_t>(hoverEdge_->ring) < rings.size() &&
               static_cast<std::size_t>(hoverEdge_->index) <
                   rings[static_cast<std::size_t>(hoverEdge_->ring)].size()) {
      const glm::dvec2 a = point(*hoverEdge_, 0);
      const glm::dvec2 b = point(*hoverEdge_, 1);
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
  render::ownArrays(list);  // a copy that outlives the pipeline's preview and fill
  const render::DrawList& cars = carLayer();
  list.polylines.insert(list.polylines.end(), cars.polylines.begin(), cars.polylines.end());
  list.cars.insert(list.cars.end(), cars.cars.begin(), cars.cars.end());
  list.markers.insert(list.markers.end(), cars.markers.begin(), cars.markers.end());
  return list;
}

glm::dvec2 App::cursorWorldOn(glm::dvec2 a, glm::dvec2 b) const {
  const glm::dvec2 p = view_.toWorld(cursor_);
  const glm::dvec2 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  if (!(length2 > 0.0)) return a;
  const double t = std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

void App::clampSelection() {
  const auto& cars = doc_.scene().cars;
  if (selectedCar_ >= static_cast<int>(scene::carsShown(doc_.scene())) ||
      selectedCar_ >= static_cast<int>(cars.size())) {
    selectedCar_ = -1;
  }
  if (selectedCar_ < 0) {
    selectedKeyframe_ = -1;
  } else if (selectedKeyframe_ >=
             static_cast<int>(
                 cars[static_cast<std::size_t>(selectedCar_)].track.keyframes.size())) {
    selectedKeyframe_ = -1;
  }
  const auto& rings = doc_.scene().road.rings;
  auto valid = [&](const std::optional<VertexHit>& h) {
    return h && static_cast<std::size_t>(h->ring) < rings.size() &&
           static_cast<std::size_t>(h->index) < rings[static_cast<std::size_t>(h->ring)].size();
  };
  if (!valid(hoverVertex_)) hoverVertex_.reset();
  if (!valid(hoverEdge_)) hoverEdge_.reset();
  if (!valid(selectedVertex_)) selectedVertex_.reset();
}

void App::tickAutosave(double now) {
  if (autosaveOffer_) return;
  const std::string before = autosaver_.lastError();
  autosaver_.tick(doc_, now);
  const std::string& error = autosaver_.lastError();
  if (!error.empty() && error != before) {
    say("cannot autosave: " + error);
    std::fprintf(stderr, "roadloop-view_: autosave: %s\n", error.c_str());
  }
}

void App::answerAutosave(AutosaveAnswer answer) {
  if (!autosaveOffer_) return;
  const std::string file = *autosaveOffer_;
  autosaveOffer_.reset();
  if (answer == AutosaveAnswer::Restore) {
    try {
      doc_.replaceScene(scene::loadAutosave(file));
      say("restored the unsaved changes (s saves them, Ctrl+Z undoes)");
    } catch (const std::exception& e) {
      // Kept: it is offered again next time_.
      say(std::string("cannot restore: ") + e.what());
      std::fprintf(stderr, "roadloop-view_: %s\n", e.what());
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
    if (doc_.path().empty()) doc_.setPath(scene::kUntitledScene);
    doc_.save();
    autosaver_.remove(doc_);
    say("saved " + doc_.path());
  } catch (const std::exception& e) {
    say(std::string("cannot save: ") + e.what());
    std::fprintf(stderr, "roadloop-view_: %s\n", e.what());
  }
}

std::string App::title() const {
  std::string t = "roadloop \xE2\x80\x94 ";
  t += doc_.path().empty() ? "(untitled)" : std::filesystem::path(doc_.path()).filename().string();
  if (doc_.dirty()) t += " *";
  return t;
}

void App::say(std::string text) {
  status_ = std::move(text);
  statusUntil_ = clock_ + kStatusSeconds;
}

void App::onKey(int key, int mods, bool repeat, bool uiWantsKeyboard) {
  const KeyMode mode = autosaveOffer_  ? KeyMode::AutosaveDialog
                       : askingToQuit_ ? KeyMode::QuitDialog
                                       : KeyMode::Normal;
  const KeyBinding* binding = findBinding(key, mods, mode);
  if (binding == nullptr || (repeat && !binding->repeats)) return;
  if (mode == KeyMode::Normal && !binding->always) {
    if (uiWantsKeyboard) return;  // typing in a field
    // A key ends a drag_ of the document first, so undo, reset or load never race with it.
    if (drag_.kind != Drag::Kind::None && drag_.kind != Drag::Kind::Pan) {
      doc_.endGesture();
      drag_ = {};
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
      if (selectedCar_ >= 0 && selectedKeyframe_ >= 0) {
        doc_.setMode(selectedCar_, selectedKeyframe_, m);
        say("keyframe " + std::to_string(selectedKeyframe_) + ": " + name);
      } else {
        doc_.setMode(-1, -1, m);
        say("every keyframe: " + name);
      }
      break;
    }
    case Command::ToggleRoadEditor:
      roadEditor_ = !roadEditor_;
      hoverVertex_.reset();
      hoverEdge_.reset();
      say(roadEditor_ ? "road editor on" : "road editor off (road locked)");
      break;
    case Command::ShowCars:
      doc_.setCarsShown(arg);
      say("showing " + std::to_string(arg) + (arg == 1 ? " car" : " cars"));
      clampSelection();
      break;
    case Command::SetKeyframes:
      doc_.setKeyframeCount(arg);
      say(std::to_string(arg) + " keyframes per car");
      clampSelection();
      break;
    case Command::TogglePlay:
      playing_ = !playing_;
      say(playing_ ? "playing_" : "paused");
      break;
    case Command::Save:
      save();
      break;
    case Command::Load:
      if (doc_.path().empty()) {
        say("no file to load: the scene was never saved");
        break;
      }
      try {
        doc_.reload();
        say("loaded " + doc_.path());
      } catch (const std::exception& e) {
        say(std::string("cannot load: ") + e.what());
        std::fprintf(stderr, "roadloop-view_: %s\n", e.what());
      }
      clampSelection();
      break;
    case Command::Reset:
      doc_.resetToLoaded();
      time_ = 0.0;
      say("reset to the scene as loaded");
      clampSelection();
      break;
    case Command::Undo:
      say(doc_.undo() ? "undo" : "nothing to undo");
      clampSelection();
      break;
    case Command::Redo:
      say(doc_.redo() ? "redo" : "nothing to redo");
      clampSelection();
      break;
    case Command::TogglePreview:
      showPreview_ = !showPreview_;
      say(showPreview_ ? "preview on" : "preview off");
      break;
    case Command::PreviewLevel: {
      const int level = scene::previewLevel(doc_.scene()) + arg;
      if (doc_.setPreviewLevel(level)) say("preview level " + std::to_string(level));
      break;
    }
    case Command::ToggleComparison:
      showComparison_ = !showComparison_;
      if (showComparison_ && !showPreview_) showPreview_ = true;
      break;
    case Command::ToggleCorner: {
      std::optional<VertexHit> v = roadEditor_ && hoverVertex_ ? hoverVertex_ : selectedVertex_;
      if (!roadEditor_ || !v) {
        say("road editor on (r), then point at a vertex to make it a corner");
        break;
      }
      selectedVertex_ = v;
      const bool sharp = doc_.sharpness(v->ring, v->index) > 0.0;
      doc_.setSharpness(v->ring, v->index, sharp ? 0.0 : 10.0);
      say("vertex " + std::to_string(v->index) +
          (v->ring == 0 ? "" : " of hole " + std::to_string(v->ring - 1)) +
          (sharp ? ": smooth" : ": corner (sharpness 10)"));
      break;
    }
    case Command::ToggleComb:
      showComb_ = !showComb_;
      if (showComb_ && !showPreview_) showPreview_ = true;
      say(showComb_ ? "curvature comb on" : "curvature comb off");
      break;
    case Command::Rewind:
      time_ = 0.0;
      break;
    case Command::RunChecks:
      pipeline_.requestChecks();
      say("running the road checks");
      break;
    case Command::Fit:
      fitView();
      break;
    case Command::ToggleHelp:
      showHelp_ = !showHelp_;
      break;
    case Command::Escape:
      if (showHelp_) {
        showHelp_ = false;
      } else {
        selectedCar_ = -1;
        selectedKeyframe_ = -1;
      }
      break;
    case Command::Screenshot:
      screenshotRequested_ = true;
      break;
    case Command::Quit:
      requestQuit();  // with an autosave on offer, it stays to be offered next time_
      break;
    case Command::DeleteVertex:
      if (roadEditor_ && hoverVertex_ && drag_.kind == Drag::Kind::None) {
        if (!doc_.deleteVertex(hoverVertex_->ring, hoverVertex_->index)) {
          say("a ring keeps at least 3 vertices");
        } else {
          forgetDeletedVertex(hoverVertex_->ring, hoverVertex_->index);
        }
        hoverVertex_.reset();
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
    if (drag_.kind == Drag::Kind::Vertex) {
      const bool off =
          cursor_.x < 0 || cursor_.y < 0 || cursor_.x >= view_.width || cursor_.y >= view_.height;
      if (off) {
        if (doc_.deleteVertex(drag_.ring, drag_.index)) {
          forgetDeletedVertex(drag_.ring, drag_.index);
          say("vertex deleted");
        } else {
          doc_.moveVertex(drag_.ring, drag_.index, drag_.grabOffset);  // back where it was
          say("a ring keeps at least 3 vertices");
        }
      }
    }
    if (drag_.kind != Drag::Kind::None) doc_.endGesture();
    drag_ = {};
    clampSelection();
    return;
  }
  if (askingToQuit_ || autosaveOffer_ || uiWantsMouse || drag_.kind != Drag::Kind::None) return;
  const glm::dvec2 world = view_.toWorld(cursor_);
  if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) {
    drag_.kind = Drag::Kind::Pan;
    drag_.lastPixel = cursor_;
    return;
  }
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  const double pick = kPickRadiusPx * pixelScale_;
  const scene::Scene& s = doc_.scene();
  if (roadEditor_) {
    if (auto v = pickVertex(s, view_, cursor_, pick)) {
      doc_.beginGesture();
      selectedVertex_ = *v;
      drag_.kind = Drag::Kind::Vertex;
      drag_.ring = v->ring;
      drag_.index = v->index;
      // For a vertex drag_, grabOffset keeps the vertex's start (to put it back when refused).
      drag_.grabOffset =
          s.road.rings[static_cast<std::size_t>(v->ring)][static_cast<std::size_t>(v->index)];
      return;
    }
    if (auto e = pickEdgeMiddle(s, view_, cursor_, pick)) {
      const geometry::Ring& ring = s.road.rings[static_cast<std::size_t>(e->ring)];
      const glm::dvec2 a = ring[static_cast<std::size_t>(e->index)];
      const glm::dvec2 b = ring[(static_cast<std::size_t>(e->index) + 1) % ring.size()];
      const glm::dvec2 p = cursorWorldOn(a, b);
      doc_.beginGesture();
      if (doc_.insertVertex(e->ring, e->index, p)) {
        selectedVertex_ = VertexHit{e->ring, e->index + 1, 0.0};
        drag_.kind = Drag::Kind::Vertex;
        drag_.ring = e->ring;
        drag_.index = e->index + 1;
        drag_.grabOffset = p;
        hoverEdge_.reset();
        say("vertex inserted");
      } else {
        doc_.endGesture();
      }
      return;
    }
  } else {
    const double handle = kHandleRadiusPx * pixelScale_;
    if (selectedCar_ >= 0 && selectedKeyframe_ >= 0) {
      const glm::dvec2 tip = view_.toPixel(headingHandle(s, selectedCar_, selectedKeyframe_));
      if (glm::distance(tip, cursor_) <= handle) {
        doc_.beginGesture();
        drag_.kind = Drag::Kind::Heading;
        drag_.index = selectedKeyframe_;
        return;
      }
    }
    if (selectedCar_ >= 0) {
      const int k = pickKeyframe(s, view_, selectedCar_, cursor_, handle);
      if (k >= 0) {
        selectedKeyframe_ = k;
        doc_.beginGesture();
        drag_.kind = Drag::Kind::Keyframe;
        drag_.index = k;
        const auto& key = s.cars[static_cast<std::size_t>(selectedCar_)]
                              .track.keyframes[static_cast<std::size_t>(k)];
        drag_.grabOffset = key.position - world;
        return;
      }
    }
    const int car = pickCar(s, view_, cursor_, time_, 3.0 * pixelScale_);
    if (car >= 0) {
      if (car != selectedCar_) selectedKeyframe_ = -1;
      selectedCar_ = car;
      const std::string name =
          s.cars[static_cast<std::size_t>(car)].name.value_or("car " + std::to_string(car));
      say("editing " + name + ": drag_ its keyframes (0 first)");
      return;
    }
    selectedCar_ = -1;
    selectedKeyframe_ = -1;
  }
  // Nothing under the cursor_: the left button pans too.
  drag_.kind = Drag::Kind::Pan;
  drag_.lastPixel = cursor_;
}

void App::onCursor(glm::dvec2 pixel) {
  cursor_ = pixel;
  const glm::dvec2 world = view_.toWorld(pixel);
  switch (drag_.kind) {
    case Drag::Kind::Vertex:
      doc_.moveVertex(drag_.ring, drag_.index, world);
      return;
    case Drag::Kind::Keyframe:
      doc_.moveKeyframe(selectedCar_, drag_.index, world + drag_.grabOffset);
      return;
    case Drag::Kind::Heading: {
      const auto& key = doc_.scene()
                            .cars[static_cast<std::size_t>(selectedCar_)]
                            .track.keyframes[static_cast<std::size_t>(drag_.index)];
      doc_.setHeading(selectedCar_, drag_.index,
                      headingTowards(key.position, world, key.headingDeg));
      return;
    }
    case Drag::Kind::Pan: {
      const glm::dvec2 d = pixel - drag_.lastPixel;
      view_.camera.centre += glm::dvec2(-d.x, d.y) * view_.camera.unitsPerPixel;
      drag_.lastPixel = pixel;
      return;
    }
    case Drag::Kind::None:
      break;
  }
  if (roadEditor_) {
    const double pick = kPickRadiusPx * pixelScale_;
    hoverVertex_ = pickVertex(doc_.scene(), view_, pixel, pick);
    hoverEdge_ = hoverVertex_ ? std::nullopt : pickEdgeMiddle(doc_.scene(), view_, pixel, pick);
  }
}

void App::onScroll(double steps, bool uiWantsMouse) {
  if (uiWantsMouse || steps == 0.0) return;
  const glm::dvec2 before = view_.toWorld(cursor_);
  view_.camera.unitsPerPixel /= std::pow(kZoomPerNotch, steps);
  view_.camera.unitsPerPixel = std::clamp(view_.camera.unitsPerPixel, 1e-9, 1e12);
  view_.camera.centre += before - view_.toWorld(cursor_);
}

void App::requestQuit() {
  if (drag_.kind != Drag::Kind::None) {
    doc_.endGesture();
    drag_ = {};
  }
  if (doc_.dirty()) {
    askingToQuit_ = true;
  } else {
    // Nothing unsaved: no autosave is needed (but an unanswered offer stays for next time_).
    if (!autosaveOffer_) autosaver_.remove(doc_);
    quit_ = true;
  }
}

void App::answerQuit(QuitAnswer answer) {
  askingToQuit_ = false;
  switch (answer) {
    case QuitAnswer::Save:
      save();
      quit_ = !doc_.dirty();
      break;
    case QuitAnswer::Discard:
      autosaver_.remove(doc_);  // the user let the changes go: nothing to offer next time_
      quit_ = true;
      break;
    case QuitAnswer::Cancel:
      break;
  }
}

}  // namespace roadloop::viewer

namespace roadloop::viewer {

void App::setWindowSize(int framebufferWidth, int framebufferHeight, int windowWidth) {
  view_.width = std::max(framebufferWidth, 1);
  view_.height = std::max(framebufferHeight, 1);
  pixelScale_ = windowWidth > 0 ? static_cast<double>(framebufferWidth) / windowWidth : 1.0;
}

}  // namespace roadloop::viewer
