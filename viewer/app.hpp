#pragma once
// The viewer's state and its reactions to input: keys and mouse become document commands,
// camera moves and selection changes. No GL and no ImGui here (panels.hpp draws the panels);
// key codes and modifier bits are GLFW's, passed as plain ints.

#include "keys.hpp"
#include "picking.hpp"
#include "pipeline.hpp"

#include "roadloop/render/draw_list.hpp"
#include "roadloop/scene/autosave.hpp"
#include "roadloop/scene/checks.hpp"
#include "roadloop/scene/document.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace roadloop::viewer {

/// What the left mouse button is doing.
struct Drag {
  enum class Kind { None, Vertex, Keyframe, Heading, Pan };
  Kind kind = Kind::None;
  int ring = -1;         ///< Vertex: the ring
  int index = -1;        ///< Vertex: the vertex; Keyframe/Heading: the keyframe
  glm::dvec2 lastPixel;  ///< Pan: where the cursor was
  /// Keyframe: world offset from the cursor to the keyframe; Vertex: the vertex's start.
  glm::dvec2 grabOffset{0.0};
};

/// The whole viewer: the document, its derived data, the view, the selection and the toggles,
/// and the input handling that turns events into commands. Its state is read through the
/// accessors below and changed only through its methods: the document by its own commands
/// (edit()), everything else by run() (the key table's commands), the input handlers and the
/// setters here. The pipeline sees a document change by its revision.
class App {
 public:
  // --- state, read-only ------------------------------------------------------------------
  const scene::Document& doc() const { return doc_; }
  /// The document's commands (moveVertex, setHeading, undo, ...): Document has no other way
  /// in, and each change bumps its revision, which updateDerived() follows.
  scene::Document& edit() { return doc_; }
  const View& view() const { return view_; }
  /// Derived data (validation, fill, preview, timelines, warnings, comparison, road checks),
  /// kept current by updateDerived().
  const Pipeline& pipeline() const { return pipeline_; }

  // Selection: a car of the scene and one of its keyframes, -1 for none.
  int selectedCar() const { return selectedCar_; }
  int selectedKeyframe() const { return selectedKeyframe_; }
  const std::optional<VertexHit>& hoverVertex() const { return hoverVertex_; }
  /// Road editor: the vertex last pressed or inserted (its sharpness is in the panel).
  const std::optional<VertexHit>& selectedVertex() const { return selectedVertex_; }
  const std::optional<VertexHit>& hoverEdge() const { return hoverEdge_; }

  // Toggles (run() flips them: ToggleRoadEditor, TogglePlay, TogglePreview, ...).
  bool roadEditor() const { return roadEditor_; }          ///< `r`: off = the road is locked
  bool playing() const { return playing_; }                ///< space
  bool showPreview() const { return showPreview_; }        ///< `p`
  bool showComparison() const { return showComparison_; }  ///< `c`
  bool showComb() const { return showComb_; }  ///< `k`: the curvature comb along the preview
  bool showHelp() const { return showHelp_; }  ///< F1 or `?`
  double time() const { return time_; }        ///< animation time, seconds
  double playbackSpeed() const { return playbackSpeed_; }

  // Quitting with unsaved changes asks first.
  bool askingToQuit() const { return askingToQuit_; }  ///< the "Save changes?" modal is open
  bool quit() const { return quit_; }                  ///< leave the frame loop now

  const Drag& drag() const { return drag_; }
  glm::dvec2 cursor() const { return cursor_; }  ///< last cursor position, framebuffer pixels
  const std::string& status() const { return status_; }  ///< the status bar's line
  double statusUntil() const { return statusUntil_; }    ///< clock() until which it shows

  /// Replaces the document (a scene built in memory, no file to look for an autosave of):
  /// as open() does, selection, time and derived data start over.
  void setDocument(scene::Document doc);
  /// Whether the road checks run on a worker thread (the window) or at once (tests).
  void setBackgroundChecks(bool on) { pipeline_.setBackgroundChecks(on); }
  /// The frame loop stays after all: quit() is false again (a test carrying on after one).
  void keepRunning() { quit_ = false; }
  /// Starts or stops playback (TogglePlay flips it).
  void setPlaying(bool on) { playing_ = on; }
  /// Writes the autosave now, whatever its timer says (the frame loop on a signal); false and
  /// autosaveError() when that failed.
  bool writeAutosaveNow();
  const std::string& autosaveError() const { return autosaver_.lastError(); }

  /// Loads `path` (empty: the built-in default scene, unsaved) and looks for an autosave to
  /// offer. Throws scene::FileError.
  void open(const std::string& path);
  /// Frames the road and the keyframes of every car in the current viewport.
  void fitView();
  /// Recomputes derived data when the document changed since the last call.
  void updateDerived();
  /// Advances the animation clock by dt seconds of real time when playing.
  void advance(double dt);
  /// The longest period of the shown cars (the timeline's length), seconds; 0 without cars.
  double period() const;
  /// The picture without the posed cars: rebuilt only when derived data or what it shows
  /// changed (kept between frames, so a still scene costs nothing to rebuild). Its preview lines
  /// and fill show the pipeline's preview rings and triangles themselves
  /// (DrawOptions::shareDerived): valid until the next updateDerived().
  const render::DrawList& sceneLayer();
  /// The options sceneLayer() builds its list with.
  render::DrawOptions sceneLayerOptions() const;
  /// How many times sceneLayer() patched its list for one moved vertex instead of building it.
  std::uint64_t sceneLayerPatches() const { return sceneLayerPatches_; }
  /// Increases whenever sceneLayer() rebuilds or patches its list: what a kept picture of it
  /// (the frame loop's, the renderer's uploaded shapes) compares against. Brings the layer up
  /// to date first.
  std::uint64_t sceneLayerVersion() {
    sceneLayer();
    return sceneLayerVersion_;
  }
  /// The layer's last change, for the renderer (render::DrawParts::changedSince, changedLines,
  /// changedFill): when sceneLayer() last patched a moved, inserted or deleted vertex, the
  /// version it patched, the polylines' points it rewrote and, of a moved vertex, the fill's
  /// vertices and triangles; otherwise since = 0.
  /// Brings the layer up to date first.
  struct SceneLayerChange {
    std::uint64_t since = 0;
    std::span<const render::LineChange> lines;
    const render::FillChange* fill = nullptr;
  };
  SceneLayerChange sceneLayerChange() {
    sceneLayer();
    return {sceneLayerChangedSince_, sceneLayerLines_, &sceneLayerFill_};
  }
  /// The posed cars at `time` and the viewer's overlays (hover, edit marks), drawn over the
  /// scene layer; rebuilt every frame into reused storage.
  const render::DrawList& carLayer();
  /// Both layers as one list, owning all its points (for tests and screenshots).
  render::DrawList drawList();
  /// The point of segment a-b nearest to the cursor, world units.
  glm::dvec2 cursorWorldOn(glm::dvec2 a, glm::dvec2 b) const;
  /// Selection kept within the document after undo, reload, fewer cars…
  void clampSelection();
  /// Sets the animation time (seconds; wrapped into the period like playing does).
  void setTime(double seconds);
  /// Sets the playback speed (0..4, times real time).
  void setPlaybackSpeed(double speed);
  /// Selects car `car` (-1: none) and, when it changes, no keyframe.
  void selectCar(int car);
  /// Selects keyframe `keyframe` of the selected car (-1: none).
  void selectKeyframe(int keyframe);
  /// Centres the view on a world point (a problem, a check's mark).
  void centreOn(glm::dvec2 world) { view_.camera.centre = world; }
  /// Centres the view on a world point at a zoom (world units per framebuffer pixel, > 0).
  void zoomTo(glm::dvec2 world, double unitsPerPixel) {
    view_.camera.centre = world;
    if (unitsPerPixel > 0.0 && std::isfinite(unitsPerPixel))
      view_.camera.unitsPerPixel = unitsPerPixel;
  }
  /// Keeps selectedVertex on its vertex after vertex `index` of `ring` was deleted.
  void forgetDeletedVertex(int ring, int index);
  /// Sets the corner sharpness (0..10) of the selected vertex; inside a gesture (a slider drag)
  /// the changes are one undo step.
  void setSelectedSharpness(double sharpness);
  /// Jumps to a road check's finding: selects `car` (when shown), pauses, time `seconds`.
  void showFinding(std::size_t car, double seconds);
  /// Writes the document to its file and removes the autosave; the result goes to the status
  /// line (and stderr).
  void save();
  /// The window title: "roadloop — FILE" and " *" when unsaved.
  std::string title() const;
  /// Sets the status line for a few seconds.
  void say(std::string text);

  // Input. key/mods are GLFW's; pixel positions are framebuffer pixels, origin top-left.
  /// A key press (or repeat), looked up in the key table (keys.hpp) for the open question or
  /// the editor. uiWantsKeyboard: ImGui has the keyboard (typing in a field).
  void onKey(int key, int mods, bool repeat, bool uiWantsKeyboard);
  /// Carries out a command of the key table with its argument (panels call it too).
  void run(Command command, int arg = 0);
  /// A mouse button press (pressed) or release at the cursor; uiWantsMouse: over a panel.
  void onMouseButton(int button, bool pressed, int mods, bool uiWantsMouse);
  /// The cursor moved; inside: within the window.
  void onCursor(glm::dvec2 pixel);
  /// The wheel turned by `steps` notches at the cursor (positive: zoom in).
  void onScroll(double steps, bool uiWantsMouse);
  /// The user asked to close the window: quits, or asks first when there are unsaved changes.
  void requestQuit();
  /// The answer of the "Save changes?" question: save (then quit if it worked), discard, cancel.
  enum class QuitAnswer { Save, Discard, Cancel };
  void answerQuit(QuitAnswer answer);

  // Autosave (SPEC section 10): `.NAME.autosave` beside the scene, kept current by
  // tickAutosave; an autosave newer than the file found on opening is offered, never applied
  // or deleted without an answer (the "Restore unsaved changes?" modal; edits wait for it).
  /// The autosave to offer, until answered.
  const std::optional<std::string>& autosaveOffer() const { return autosaveOffer_; }
  /// Writes or removes the autosave as the document needs; `now` in seconds (the frame
  /// loop's clock). Does nothing while an offer is open. A failure goes to the status line.
  void tickAutosave(double now);
  /// The answer to the offer: restore it (one undo step; the document is then unsaved) or
  /// discard it (the autosave file is removed).
  enum class AutosaveAnswer { Restore, Discard };
  void answerAutosave(AutosaveAnswer answer);

 private:
  scene::Document doc_;
  View view_;
  Pipeline pipeline_;
  int selectedCar_ = -1;
  int selectedKeyframe_ = -1;
  std::optional<VertexHit> hoverVertex_;
  std::optional<VertexHit> selectedVertex_;
  std::optional<VertexHit> hoverEdge_;
  bool roadEditor_ = false;
  bool playing_ = false;
  bool showPreview_ = true;
  bool showComparison_ = false;
  bool showComb_ = false;
  bool showHelp_ = false;
  double time_ = 0.0;
  double playbackSpeed_ = 1.0;
  bool askingToQuit_ = false;
  bool quit_ = false;
  Drag drag_;
  glm::dvec2 cursor_{0.0};
  std::string status_;
  double statusUntil_ = 0.0;
  scene::Autosaver autosaver_;
  std::optional<std::string> autosaveOffer_;

  struct SceneLayerKey {
    std::uint64_t version;
    bool preview, vertices, comb;
    int car, keyframe;
    bool operator==(const SceneLayerKey&) const = default;
  };
  std::optional<SceneLayerKey> sceneLayerKey_;
  std::uint64_t sceneLayerVersion_ = 0, sceneLayerPatches_ = 0;
  std::uint64_t sceneLayerChangedSince_ = 0;         // see sceneLayerChange
  std::vector<render::LineChange> sceneLayerLines_;  // see sceneLayerChange
  render::FillChange sceneLayerFill_;                // see sceneLayerChange
  render::DrawList sceneLayer_, carLayer_;
  std::vector<anim::Pose> poses_;

 public:
  /// The shown cars' body flags at the last carLayer() (the frame's time).
  const BodyFlags& bodyFlagsNow() const { return bodyFlags_; }

 private:
  BodyFlags bodyFlags_;

 public:
  // The window the frame loop reports (sizes, clock); the rest of App reads them.
  /// The framebuffer's size (the view's) and the window's width in window coordinates; their
  /// ratio is the pixel scale (HiDPI, the same on both axes).
  void setWindowSize(int framebufferWidth, int framebufferHeight, int windowWidth);
  /// Framebuffer pixels per window coordinate (1 unless HiDPI).
  double pixelScale() const { return pixelScale_; }
  /// The width the main panel covers at the left, framebuffer pixels (fitView frames the rest).
  void setPanelWidth(double px) { panelWidthPx_ = px; }
  /// Seconds since start (glfwGetTime), for status timeouts; set once per frame.
  void setClock(double seconds) { clock_ = seconds; }
  double clock() const { return clock_; }
  /// Whether F12 asked for a screenshot since the last call (the frame loop writes it).
  bool takeScreenshotRequest() { return std::exchange(screenshotRequested_, false); }

 private:
  double pixelScale_ = 1.0;
  double panelWidthPx_ = 0.0;
  double clock_ = 0.0;
  bool screenshotRequested_ = false;
};

}  // namespace roadloop::viewer
