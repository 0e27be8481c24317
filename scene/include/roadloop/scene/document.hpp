#pragma once
// The viewer's document: a scene plus its edit commands, undo/redo of what each one changed, the
// file it came from, and the way back to the "as loaded" scene that `h` returns to. Pure: no GL, no
// window; the viewer turns input into these commands and redraws when revision() changes.

#include "roadloop/anim/keyframe.hpp"
#include "roadloop/scene/scene.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace roadloop::scene {

/// Presets of the viewer's `3`..`6` keys and `Shift+1`..`6` keys.
inline constexpr int kMinKeyframesPerCar = 3;
inline constexpr int kMaxKeyframesPerCar = 6;
inline constexpr int kMaxCarsShown = 6;

/// A scene being edited. Every command returns whether it changed the scene; a command that
/// changes nothing (same value, index out of range, refused) leaves undo and revision alone.
/// Outside a gesture each change is one undo step; inside beginGesture()/endGesture() all
/// changes together are one step (a mouse drag, a slider drag).
class Document {
 public:
  /// An empty document (no road, no cars, no file).
  Document() = default;
  /// A document holding `scene`, read from (and saved to) `path` (may be empty: no file).
  explicit Document(Scene scene, std::string path = {});

  /// Reads `path` with loadScene. Throws FileError as loadScene does.
  static Document load(const std::string& path);

  const Scene& scene() const { return scene_; }  ///< the scene as it is now
  /// The scene as last loaded (or reset to), made now: a copy. The document keeps no copy of
  /// it while the history leads back to it in fewer bytes than a copy: through the undo steps,
  /// the steps dropped from undo beyond kMaxUndoSteps, or the redo steps.
  Scene asLoaded() const;
  const std::string& path() const { return path_; }  ///< the file; empty when none
  /// Increases on every change (edits, undo, redo, load, reset): recompute derived data when it
  /// differs from the one last seen.
  std::uint64_t revision() const { return revision_; }
  /// The vertex {ring, index} that the change to this revision changed, when the road differs
  /// from the previous revision's in that vertex alone: its position, its corner sharpness or
  /// both; the ring sizes and every other vertex and corner entry as they were (so derived data
  /// can follow it without comparing the roads). That is a moveVertex, a setSharpness, and the
  /// undo or redo of a step made of those on one vertex (a drag, a slider drag; its cars and
  /// settings may have changed too); none after any other change.
  std::optional<std::array<int, 2>> movedVertex() const {
    if (moved_.revision != revision_ || revision_ == 0) return std::nullopt;
    return std::array<int, 2>{moved_.ring, moved_.index};
  }
  /// A vertex that went into or out of a ring.
  struct VertexPresenceChange {
    int ring = -1;
    int index = -1;         ///< inserted: its index now; deleted: its index before
    bool inserted = false;  ///< inserted, or deleted
  };
  /// The vertex that the change to this revision inserted or deleted, when the road differs
  /// from the previous revision's in that alone: the ring's later vertices and corner entries
  /// moved by one as insertVertex and deleteVertex describe (the vertex's own entry gone with
  /// it, or back with it), everything else of the road as it was. That is an insertVertex, a
  /// deleteVertex, and the undo or redo of one, also of a gesture that inserted a vertex and
  /// then moved it or gave it a corner (a click on an edge and a drag), or did those to a
  /// vertex and then deleted it (a drag off the window); its cars and settings may have
  /// changed too. None after any other change.
  std::optional<VertexPresenceChange> presenceChange() const {
    if (presence_.revision != revision_ || revision_ == 0) return std::nullopt;
    return presence_.change;
  }
  /// The scene differs from what was last loaded or saved (undoing back to it makes it clean).
  bool dirty() const { return stateId_ != savedStateId_; }

  // --- undo -----------------------------------------------------------------------------
  bool canUndo() const { return !undo_.empty(); }  ///< there is a step to undo
  bool canRedo() const { return !redo_.empty(); }  ///< there is a step to redo
  /// Returns to the scene before the last step (ends an open gesture first). False when none.
  bool undo();
  /// Re-applies the last undone step. False when none.
  bool redo();
  /// Starts coalescing changes into one undo step (nesting is not counted: a second begin is
  /// ignored).
  void beginGesture();
  /// Ends the gesture: one undo step when the scene changed during it, none otherwise.
  void endGesture();
  bool inGesture() const { return inGesture_; }  ///< between beginGesture and endGesture
  /// Most undo steps kept (default 200); older ones are dropped.
  static constexpr std::size_t kMaxUndoSteps = 200;
  /// About how many bytes the undo and redo history hold, with the dropped steps kept as the way
  /// back to the as-loaded scene. Each step keeps only what it changed (SPEC section 10): a
  /// moved, inserted or deleted vertex, the cars or the settings it edited; the whole scene
  /// only for reload, reset and replaceScene.
  std::size_t historyBytes() const;
  /// About how many bytes the copy of the as-loaded scene holds: 0 while the history leads
  /// back to it (asLoaded()).
  std::size_t loadedCopyBytes() const;

  // --- road edits (ring 0 is the loop, ring k hole k-1) ----------------------------------
  /// Moves vertex i of ring to p. False for an index out of range or a non-finite p.
  bool moveVertex(int ring, int i, glm::dvec2 p);
  /// Inserts p as a new vertex after vertex `edge` (on edge `edge`, which runs from vertex edge
  /// to edge+1 mod n); it becomes vertex edge+1. False for an index out of range.
  bool insertVertex(int ring, int edge, glm::dvec2 p);
  /// Deletes vertex i of ring. Refused (false) when the ring would keep fewer than 3 vertices.
  /// Corners follow their vertices (SPEC section 2): inserting or deleting renumbers the entries
  /// after the vertex, deleting a cornered vertex drops its entry, undo brings it back.
  bool deleteVertex(int ring, int i);
  /// Sets the corner sharpness of vertex i of ring (SPEC section 7: finite, 0..10; 0 removes its
  /// entry from road.corners). False for an index out of range, a value outside 0..10 or no
  /// change. One undo step; inside beginGesture()/endGesture() (a slider drag) every change to
  /// the same vertex is one step, and dragging back to the start makes none.
  bool setSharpness(int ring, int i, double sharpness);
  /// The corner sharpness of vertex i of ring: its entry's, 0 when it has none or the index is
  /// out of range.
  double sharpness(int ring, int i) const;

  // --- car edits (car index in file order, k keyframe index) -----------------------------
  /// Moves keyframe k of car to p. False for indices out of range or a non-finite p.
  bool moveKeyframe(int car, int k, glm::dvec2 p);
  /// Sets keyframe k's heading, degrees counter-clockwise from +x (any finite value).
  bool setHeading(int car, int k, double headingDeg);
  /// Sets keyframe k's speed, road units per second; negative or non-finite is refused.
  bool setSpeed(int car, int k, double speed);
  /// Sets keyframe k's segment duration, seconds; <= 0 or non-finite is refused.
  bool setDuration(int car, int k, double seconds);
  /// Sets the mode of keyframe k of car; k = -1: every keyframe of car; car = -1: every car.
  bool setMode(int car, int k, anim::Mode mode);
  /// settings.cars_shown = n (1..kMaxCarsShown). When the scene has fewer than n cars, new ones
  /// are added: a copy of an existing car started one keyframe later (so it drives the same
  /// path elsewhere) in a new colour, or, without cars, one driving round the loop.
  bool setCarsShown(int n);
  /// Gives every car n keyframes (kMinKeyframesPerCar..kMaxKeyframesPerCar). Growing splits
  /// the car's last segment (last keyframe back to the first; for an open car the one into
  /// the last keyframe) at equal times: the new keyframes lie on the current path, face along
  /// the motion, take the car's mean speed and the split segment's mode, and the period stays.
  /// Shrinking keeps the first n keyframes.
  bool setKeyframeCount(int n);
  /// settings.preview_level = level (0..6).
  bool setPreviewLevel(int level);

  // --- file ------------------------------------------------------------------------------
  /// Sets the file that save() and reload() use (a "save as"); the scene is unchanged.
  void setPath(std::string path) { path_ = std::move(path); }
  /// Saves to path() atomically (saveScene, in the file's own format) and marks the document
  /// clean. settings.cars_shown and settings.preview_level are always written: absent ones
  /// are first set to the values in effect (no undo step). Throws FileError
  /// (the document stays dirty) or std::logic_error when there is no path.
  void save();
  /// Re-reads path(): the file's scene becomes the current one (one undo step) and the new
  /// "as loaded" copy; the document is clean. Throws FileError, leaving the document as it was.
  void reload();
  /// Returns to the scene as loaded (one undo step). False when it is already that scene.
  bool resetToLoaded();
  /// Replaces the whole scene (one undo step); for callers with an edit the commands lack.
  bool replaceScene(Scene scene);

 private:
  // One part of the scene that a step changed, holding the value it has on the other side of
  // the step: applying it swaps the two, so a step's exchanges applied backwards undo it and
  // applied forwards redo it.
  struct Exchange {
    enum class Kind { Vertex, VertexPresence, Sharpness, Cars, Settings, Scene };
    Kind kind = Kind::Vertex;
    int ring = 0;
    int index = 0;
    glm::dvec2 point{0.0};  // Vertex: the other position; VertexPresence: the vertex
    bool present = false;   // VertexPresence: the vertex is in the ring now
    // VertexPresence: the vertex's corner sharpness while it is out of the ring (none: no
    // entry); Sharpness: the entry on the other side of the step (none: no entry).
    std::optional<double> sharpness;
    std::vector<Car> cars;
    std::optional<Settings> settings;
    std::optional<Scene> scene;
  };
  struct Step {
    std::vector<Exchange> exchanges;
    std::uint64_t stateId = 0;  // the state on the other side of the step
  };
  void apply(Exchange& exchange);
  // Applies `exchange` to `s`: the two swap what the exchange holds.
  static void swapInto(Scene& s, Exchange& exchange);
  static std::size_t stepBytes(const Step& step);
  // The as-loaded scene, walked to from a copy of scene_ (`pending`: applied exchanges that are
  // not a step yet, undone first), or asLoaded_ when kept.
  Scene loadedScene(const Step* pending) const;
  // Keeps the as-loaded scene as a copy (asLoaded_) instead of the way to it.
  void keepLoaded(const Step* pending);
  // The scene now is the as-loaded one (a load, a reset).
  void loadedIsCurrent();
  // Pushes a new undo step (clearing redo, dropping the oldest step beyond kMaxUndoSteps).
  // Throws (bad_alloc) only before anything changed.
  Step& pushStep(Step&& step);
  // Grows `steps` (twofold) when full, so that the next push_back cannot throw.
  static void roomForOneMore(std::vector<Step>& steps);
  bool isNoChange(const Exchange& exchange) const;
  Car* carAt(int car);
  anim::Keyframe* keyframeAt(int car, int k);
  // Call before mutating scene_: the step the change belongs to (a new undo step outside a
  // gesture, the gesture's inside one); then record what will change in it.
  Step& willChange();
  void recordVertex(Step& step, int ring, int i);
  void recordPresence(Step& step, int ring, int i, bool presentAfter);
  void recordSharpness(Step& step, int ring, int i);
  void recordCars(Step& step);
  void recordSettings(Step& step);
  void recordScene(Step& step);
  // Call after mutating scene_: a new revision and a new state.
  void changed();
  // Call after a new revision that applied `step` (forwards: a redo; else an undo):
  // movedVertex() names its vertex when the step changed the road in one vertex only,
  // presenceChange() when it inserted or deleted one vertex and changed nothing else of the
  // road.
  void noteVertex(const Step& step, bool forwards);

  Scene scene_;
  // The as-loaded scene: kept as a copy, or (none) where the history leads to it:
  // loadedSteps_ undo steps back from the state before an open gesture when negative (through
  // undo_ from its back, then beforeHistory_ from its back), that many redo steps ahead (redo_
  // from its back) when positive, that state itself at 0.
  std::optional<Scene> asLoaded_;
  std::int64_t loadedSteps_ = 0;
  std::vector<Step> beforeHistory_;  // steps dropped from undo_ on the way back, oldest first
  std::size_t beforeHistoryBytes_ = 0;
  std::string path_;
  std::uint64_t revision_ = 0;
  struct Moved {
    std::uint64_t revision = 0;  // the revision that changed this vertex alone (0: none)
    int ring = -1, index = -1;
  } moved_;
  struct Presence {
    std::uint64_t revision = 0;  // the revision that inserted or deleted this vertex alone
    VertexPresenceChange change;
  } presence_;
  std::uint64_t stateId_ = 0;
  std::uint64_t savedStateId_ = 0;
  std::uint64_t loadedStateId_ = 0;
  std::uint64_t nextStateId_ = 1;
  std::vector<Step> undo_;
  std::vector<Step> redo_;
  bool inGesture_ = false;
  bool gestureChanged_ = false;
  Step gesture_;
};

/// The car's keyframes grown or shrunk to n (n >= 2) as Document::setKeyframeCount describes;
/// keyframeExtra follows. Unchanged when it already has n or fewer than 2 keyframes.
Car withKeyframeCount(const Car& car, int n);

}  // namespace roadloop::scene
