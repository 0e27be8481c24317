#pragma once
// What follows from a document and is not drawing: the road's validation, fill and preview
// (geometry::LiveResults) and the cars' timelines and trajectories. The CLI computes it once
// (derive); the viewer keeps it current incrementally (viewer/pipeline.hpp). render/ only
// turns it into draw lists.

#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/live.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/scene/scene.hpp"

#include <optional>
#include <vector>

namespace roadloop::scene {

/// Most preview points derive() and the viewer evaluate (10^7); a larger preview is left empty.
inline constexpr std::size_t kMaxDerivedPreviewPoints = 10'000'000;

/// The derived data of a scene: the road's part kept by a geometry::LiveRoad, the cars' part
/// by deriveCars.
struct Derived : geometry::LiveResults {
  std::vector<std::vector<glm::dvec2>> trajectories;  ///< per car, may be empty
  /// Per car: its precomputed timeline, or nullopt when the track cannot be driven (it is then
  /// not drawn posed). When the size differs from the scene's cars, buildDrawList builds them.
  std::vector<std::optional<anim::Timeline>> timelines;
};

/// The timeline of a car, or nullopt when its track cannot be driven (anim::validateTrack).
std::optional<anim::Timeline> timelineOf(const Car& car);

/// Computes the derived data of a scene (validate, triangulate when valid or when the loop
/// can still be filled, preview at `previewLevel` when valid and `withPreview`, timelines of
/// all cars, trajectories of the first carsShown(scene) cars). A preview that fails or would
/// exceed kMaxDerivedPreviewPoints is left empty. Never throws (except std::bad_alloc).
Derived derive(const Scene& scene, int previewLevel, bool withPreview = true);

/// The LiveRoad options derive() uses (fill on, preview as asked, at most
/// kMaxDerivedPreviewPoints preview points).
geometry::LiveOptions liveOptions(int previewLevel, bool withPreview);

/// Recomputes the cars' part of `d` (timelines of all cars, trajectories of the first
/// carsShown(scene)), leaving the road's part alone.
void deriveCars(const Scene& scene, Derived& d);

/// An invalid road has no preview in derive(): this fills `d.preview` with the preview of each
/// ring that can be smoothed on its own (a ring OpenSubdiv refuses, or a road whose preview
/// would exceed kMaxDerivedPreviewPoints, stays empty), so a picture of a broken road still
/// shows what each ring would smooth to.
void previewEachRing(const Scene& scene, int previewLevel, Derived& d);

/// What a frame at one time shows about the shown cars' bodies (SPEC section 7, decided
/// exactly at that time): whose body is not inside the road, and whose overlaps another's.
struct BodyFlags {
  std::vector<bool> offRoad;    ///< per shown car: the body leaves the filled road
  std::vector<bool> colliding;  ///< per shown car: its body's interior meets another's
};

/// The body flags of the shown cars at their `poses` (one per shown car; a car whose timeline
/// is absent is skipped). Without a locator (an invalid road) no body is off the road. The
/// collision test is exact, after a sweep over the bodies' x extents.
BodyFlags bodyFlags(const Scene& scene, const Derived& derived,
                    const geometry::RoadLocator* locator, const std::vector<anim::Pose>& poses,
                    glm::dvec2 defaultCarSize);

/// Per shown car at `time`: whether it is drawn with the warning outline, its position off
/// the road (off_road), its body leaving the road or meeting another body. `locator` as for
/// checkScene (null for an invalid road). What render, export and the viewer show.
std::vector<bool> warningFlagsAt(const Scene& scene, const Derived& derived,
                                 const geometry::RoadLocator* locator, double time,
                                 glm::dvec2 defaultCarSize);

}  // namespace roadloop::scene
