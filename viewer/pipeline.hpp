#pragma once
// The viewer's derived data, in one place that knows what depends on what:
//   road  -> validation, fill, preview (geometry::LiveRoad, incremental for one vertex moved,
//            inserted or deleted, or given a new corner sharpness)
//         -> locator -> warnings, road checks;  preview -> comparison
//   cars  -> timelines, trajectories -> warnings, road checks
// update() recomputes only what the document's change makes stale. No GL, no ImGui: the
// panels and the draw lists read it; nothing outside writes it.

#include "roadloop/geometry/compare.hpp"
#include "roadloop/geometry/live.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/scene/checks.hpp"
#include "roadloop/scene/derived.hpp"
#include "roadloop/scene/document.hpp"
#include "roadloop/scene/road_check.hpp"
#include "roadloop/scene/scene.hpp"

#include <array>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace roadloop::viewer {

/// Roads above this many vertices keep their warnings, comparison and road checks for the
/// release of a vertex drag (validity, fill and preview follow every step).
inline constexpr std::size_t kLargeRoadVertices = 20000;

/// The most body samples (cars x samples) the viewer checks by itself after each change;
/// beyond it (or above kLargeRoadVertices) the checks run when asked (Pipeline::requestChecks).
inline constexpr std::uint64_t kAutoCheckBodySamples = 200000;

/// What the pipeline derives besides the document.
struct PipelineInputs {
  bool showPreview = true;      ///< evaluate the preview (default on)
  bool showComparison = false;  ///< compare the preview with the control rings (default off)
  /// The curvature comb is drawn (default off): the preview is then kept in doubles, from
  /// which its teeth are measured; else in floats (LiveOptions::previewInFloat), which is all
  /// drawing needs and half the memory. The comparison evaluates its own, in doubles.
  bool showCurvatureComb = false;
  bool draggingVertex = false;  ///< a vertex drag is under way (large roads wait for its end)
  /// The document's movedVertex() at the revision given to update(): when the revision is the
  /// next after the last one seen, the road's rings are taken to differ in that vertex alone
  /// (no comparison of the roads); its corners are compared (O(corners)), and one changed
  /// entry is followed incrementally with or without it.
  std::optional<std::array<int, 2>> movedVertex;
  /// The document's presenceChange() at that revision: when it is the next after the last one
  /// seen, the road is taken to differ by that vertex alone (inserted or deleted; the ring
  /// sizes are checked, its corners compared), followed incrementally
  /// (LiveRoad::insertVertex and deleteVertex).
  std::optional<scene::Document::VertexPresenceChange> presenceChange;
};

/// Derived data of the viewer's document, kept current by update().
class Pipeline {
 public:
  /// Forgets everything (a new document): the next update() recomputes all of it.
  void reset();

  /// Brings everything up to date with `scene` at document revision `revision`; does nothing
  /// when neither the revision nor the inputs changed. Never throws (except std::bad_alloc).
  void update(const scene::Scene& scene, std::uint64_t revision, const PipelineInputs& inputs);

  /// Runs the road checks at the next update() even when they are too big to run by themselves.
  void requestChecks();

  /// Whether update() runs the road checks on a worker thread (the viewer: checks never hold
  /// up a frame; the last results stay shown until the new ones arrive) or in the call itself
  /// (the default: tests and headless renders see them at once). With it, on a road above
  /// kLargeRoadVertices the point locator and the cars' warnings are rebuilt on a worker too
  /// (an O(n) build: about half a second at 10^6 vertices); until they arrive, locator() and
  /// warnings() are those of the road before the change.
  void setBackgroundChecks(bool on) { background_ = on; }
  /// Whether checks, or a large road's locator and warnings, are being computed on a worker:
  /// keep calling update() to collect them.
  bool checksRunning() const { return job_.valid() || locatorJob_.valid(); }
  /// Whether locator() and warnings() are of an older road (their worker is running).
  bool warningsPending() const { return warningsStale_ || locatorJob_.valid(); }

  /// Validation, fill, preview, timelines and trajectories.
  const scene::Derived& derived() const { return derived_; }
  /// The point locator of a valid road with cars (only cars ask where the road is), else null.
  const geometry::RoadLocator* locator() const { return locator_ ? &*locator_ : nullptr; }
  /// off_road and speed_clamped warnings of the cars (SPEC section 4).
  const std::vector<scene::Warning>& warnings() const { return warnings_; }
  /// The comparison of preview and control rings, when shown and a preview exists.
  const std::optional<geometry::Comparison>& comparison() const { return comparison_; }
  /// Why there is no comparison while one is shown (empty otherwise).
  const std::string& comparisonError() const { return comparisonError_; }
  /// The road checks of SPEC section 7 for the current document, when they have run.
  const std::optional<scene::CheckResult>& checks() const { return checks_; }
  /// Why there are no checks (too big to run by themselves, or what checkRoad refused).
  const std::string& checksNote() const { return checksNote_; }
  /// The size of cars without their own (scene::defaultCarSize of the current road).
  glm::dvec2 defaultCarSize() const { return defaultCarSize_; }
  /// How the road's part last updated (Full, or incrementally for one moved vertex and/or one
  /// changed corner, or one inserted or deleted vertex).
  geometry::LiveUpdate lastUpdate() const { return lastUpdate_; }
  /// How many updates compared the whole roads (O(n)) to find what changed, because the
  /// document named no vertex for the revision (or revisions were skipped).
  std::uint64_t roadComparisons() const { return roadComparisons_; }
  /// Milliseconds the last recomputation of the road and cars took.
  double lastUpdateMs() const { return updateMs_; }
  /// Increases whenever anything derived changes.
  std::uint64_t version() const { return version_; }
  /// Increases whenever what the scene layer draws may change (the road's derived data, the
  /// cars' trajectories, the checks, the default car size), not for the warnings or the
  /// locator alone: the scene layer's cache key.
  std::uint64_t sceneVersion() const { return sceneVersion_; }

  /// A change from scene version `before` to `after` that moved, inserted or deleted one
  /// vertex and changed nothing else the scene layer draws: the road still valid and updated
  /// incrementally (fill and preview near the vertex), the cars and default car size as they
  /// were, the corners as they were (a move) or renumbered with the vertex. A layer built at
  /// `before` can be patched there (render::patchMovedVertex, render::patchVertexPresence)
  /// instead of built again.
  struct VertexPatch {
    std::uint64_t before = 0, after = 0;
    int ring = -1;
    int index = -1;  ///< a deleted vertex's index before the change
    enum class Kind { Moved, Inserted, Deleted } kind = Kind::Moved;
  };
  /// The last update's, when it was such a change (none once anything else changed since).
  const std::optional<VertexPatch>& vertexPatch() const { return vertexPatch_; }
  /// With a vertexPatch() of a move: the fill's triangles that change rewrote, or null (any
  /// may have).
  const std::vector<std::uint32_t>* changedTriangles() const {
    return vertexPatch_ ? live_.changedTriangles() : nullptr;
  }
  /// The options the road's part was derived with.
  const geometry::LiveOptions& liveOptions() const { return live_.options(); }

 private:
  /// Returns the change as a VertexPatch (its versions unset) when it is one.
  std::optional<VertexPatch> updateRoadAndCars(const scene::Scene& scene, std::uint64_t revision,
                                               const PipelineInputs& inputs);
  void updateChecks(const scene::Scene& scene);
  void collectChecks();
  void updateWarnings(const scene::Scene& scene);
  void collectLocator();

  /// What one run of the checks gives: the result, or why there is none.
  struct ChecksOutcome {
    std::optional<scene::CheckResult> result;
    std::string note;
  };

  scene::Derived derived_;
  geometry::LiveRoad live_;
  bool liveReady_ = false;
  geometry::LiveUpdate lastUpdate_ = geometry::LiveUpdate::Full;
  std::uint64_t roadComparisons_ = 0;
  std::vector<scene::Car> cars_;  ///< the cars derived_ was computed for
  std::size_t carsShown_ = 0;
  bool carsValid_ = false;
  std::uint64_t revision_ = ~std::uint64_t{0};
  bool withPreview_ = true;
  std::uint64_t version_ = 0;
  std::uint64_t sceneVersion_ = 0;
  std::optional<VertexPatch> vertexPatch_;
  double updateMs_ = 0.0;
  glm::dvec2 defaultCarSize_{1.0, 0.5};
  geometry::Bounds roadBounds_;  ///< of the road defaultCarSize_ was computed for

  std::optional<geometry::RoadLocator> locator_;
  bool locatorStale_ = true;
  std::vector<scene::Warning> warnings_;
  bool warningsStale_ = true;
  std::optional<geometry::Comparison> comparison_;
  std::string comparisonError_;
  std::optional<scene::CheckResult> checks_;
  std::string checksNote_;
  bool checksStale_ = true;
  bool checksRequested_ = false;
  bool background_ = false;
  std::future<ChecksOutcome> job_;  ///< checks running on the worker, if any
  /// A large road's locator and warnings built on a worker, from locatorScene_ (reused: its
  /// rings keep their storage, so the copy costs no fresh pages; written only while no job
  /// runs; shared with the job, so that it outlives a moved or destroyed pipeline's worker).
  struct LocatorOutcome {
    std::optional<geometry::RoadLocator> locator;
    std::vector<scene::Warning> warnings;
  };
  std::shared_ptr<scene::Scene> locatorScene_ = std::make_shared<scene::Scene>();
  std::future<LocatorOutcome> locatorJob_;
};

using scene::BodyFlags;
using scene::bodyFlags;

}  // namespace roadloop::viewer
