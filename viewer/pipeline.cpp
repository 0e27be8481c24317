#include "pipeline.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <new>
#include <numeric>

namespace roadloop::viewer {
namespace {

/// How road b differs from road a: not at all, in one vertex (ring, index), or otherwise.
struct RoadChange {
  enum class Kind { None, OneVertex, Other } kind = Kind::Other;
  int ring = -1, index = -1;
};

RoadChange roadChange(const geometry::Road& a, const geometry::Road& b) {
  RoadChange c;
  if (a.rings.size() != b.rings.size()) return c;
  int found = 0;
  for (std::size_t k = 0; k < a.rings.size(); ++k) {
    const geometry::Ring &ra = a.rings[k], &rb = b.rings[k];
    if (ra.size() != rb.size()) return c;
    // Compare in blocks: a drag changes one vertex, so almost every block is equal.
    constexpr std::size_t kBlock = 256;
    for (std::size_t i = 0; i < ra.size(); i += kBlock) {
      const std::size_t n = std::min(kBlock, ra.size() - i);
      if (std::equal(ra.begin() + static_cast<std::ptrdiff_t>(i),
                     ra.begin() + static_cast<std::ptrdiff_t>(i + n),
                     rb.begin() + static_cast<std::ptrdiff_t>(i)))
        continue;
      for (std::size_t j = i; j < i + n; ++j) {
        if (ra[j] == rb[j]) continue;
        if (++found > 1) return c;
        c.ring = static_cast<int>(k);
        c.index = static_cast<int>(j);
      }
    }
  }
  c.kind = found == 0 ? RoadChange::Kind::None : RoadChange::Kind::OneVertex;
  return c;
}

/// How corners b differ from corners a (both sorted by ring and vertex, as Road keeps them):
/// not at all, in the entry of one vertex (added, removed or changed; `sharpness` is b's, 0
/// for none), or otherwise. O(corners).
struct CornerChange {
  enum class Kind { None, OneVertex, Other } kind = Kind::None;
  std::size_t ring = 0, vertex = 0;
  double sharpness = 0.0;
};

CornerChange cornerChange(const std::vector<geometry::Corner>& a,
                          const std::vector<geometry::Corner>& b) {
  CornerChange c;
  using Key = std::pair<std::size_t, std::size_t>;
  constexpr Key kEnd{~std::size_t{0}, ~std::size_t{0}};
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (i < a.size() && j < b.size() && a[i] == b[j]) {
      ++i, ++j;
      continue;
    }
    const Key ka = i < a.size() ? Key{a[i].ring, a[i].vertex} : kEnd;
    const Key kb = j < b.size() ? Key{b[j].ring, b[j].vertex} : kEnd;
    const Key k = std::min(ka, kb);
    if (c.kind != CornerChange::Kind::None) return {CornerChange::Kind::Other};
    c = {CornerChange::Kind::OneVertex, k.first, k.second, kb == k ? b[j].sharpness : 0.0};
    if (ka == k) ++i;
    if (kb == k) ++j;
  }
  return c;
}

}  // namespace

void Pipeline::reset() {
  if (job_.valid()) job_.wait();  // its result is of the old document
  job_ = {};
  if (locatorJob_.valid()) locatorJob_.wait();
  locatorJob_ = {};
  revision_ = ~std::uint64_t{0};
  liveReady_ = false;
  carsValid_ = false;
  checks_.reset();
  checksNote_.clear();
  checksStale_ = true;
  checksRequested_ = false;
  vertexPatch_.reset();
  ++version_, ++sceneVersion_;
}

void Pipeline::requestChecks() {
  checksRequested_ = true;
  checksStale_ = true;
}

std::optional<Pipeline::VertexPatch> Pipeline::updateRoadAndCars(const scene::Scene& s,
                                                                 std::uint64_t revision,
                                                                 const PipelineInputs& inputs) {
  const auto start = std::chrono::steady_clock::now();
  geometry::LiveOptions options = scene::liveOptions(scene::previewLevel(s), inputs.showPreview);
  options.previewInFloat = !inputs.showCurvatureComb;
  options.fillVertices = false;  // the scene layer draws the fill's vertices from the road
  const bool sameOptions = liveReady_ && live_.options().preview == options.preview &&
                           live_.options().previewLevel == options.previewLevel &&
                           live_.options().previewInFloat == options.previewInFloat;
  // A sharpness change moves no vertex and changes the preview alone, near its vertex: one
  // changed corner entry is followed like a moved vertex (LiveRoad::setSharpness); more than
  // one, and anything else, redo the road whole.
  // A vertex inserted or deleted, as the document says: the ring one longer or shorter there.
  const auto& pc = inputs.presenceChange;
  const bool presence = [&] {
    if (!liveReady_ || !sameOptions || !pc || revision != revision_ + 1 || pc->ring < 0 ||
        static_cast<std::size_t>(pc->ring) >= s.road.rings.size() ||
        live_.road().rings.size() != s.road.rings.size() || pc->index < 0)
      return false;
    const std::size_t before = live_.road().rings[static_cast<std::size_t>(pc->ring)].size();
    const std::size_t after = s.road.rings[static_cast<std::size_t>(pc->ring)].size();
    const auto index = static_cast<std::size_t>(pc->index);
    return pc->inserted ? after == before + 1 && index < after
                        : after + 1 == before && index < before;
  }();
  const CornerChange corner = presence     ? CornerChange{}
                              : liveReady_ ? cornerChange(live_.road().corners, s.road.corners)
                                           : CornerChange{CornerChange::Kind::Other};
  RoadChange change;
  if (!presence && liveReady_ && corner.kind != CornerChange::Kind::Other) {
    // The document says which vertex its last change moved or re-cornered: no need to
    // compare the roads.
    const auto& m = inputs.movedVertex;
    const geometry::Road& before = live_.road();
    if (m && revision == revision_ + 1 && (*m)[0] >= 0 &&
        static_cast<std::size_t>((*m)[0]) < s.road.rings.size() &&
        before.rings.size() == s.road.rings.size() &&
        before.rings[static_cast<std::size_t>((*m)[0])].size() ==
            s.road.rings[static_cast<std::size_t>((*m)[0])].size() &&
        (*m)[1] >= 0 &&
        static_cast<std::size_t>((*m)[1]) <
            s.road.rings[static_cast<std::size_t>((*m)[0])].size()) {
      change = {RoadChange::Kind::OneVertex, (*m)[0], (*m)[1]};
    } else {
      change = roadChange(before, s.road);
      ++roadComparisons_;
    }
  }
  const bool cornerChanged = corner.kind == CornerChange::Kind::OneVertex;
  const bool sameRoad = change.kind == RoadChange::Kind::None && !cornerChanged;
  // What changed of the road's rings: nothing, the vertex `change` names (it was at moved0),
  // or possibly all of it.
  enum class Rings { Same, OneVertex, Whole } rings = Rings::Same;
  glm::dvec2 moved0{0.0, 0.0};
  glm::dvec2 presencePoint{0.0, 0.0};  // the inserted or deleted vertex
  if (presence) {
    const auto ring = static_cast<std::size_t>(pc->ring);
    const auto index = static_cast<std::size_t>(pc->index);
    presencePoint = pc->inserted ? s.road.rings[ring][index] : live_.road().rings[ring][index];
    if (pc->inserted) {
      double sharpness = 0.0;
      for (const geometry::Corner& c : s.road.corners)  // O(corners)
        if (c.ring == ring && c.vertex == index) sharpness = c.sharpness;
      lastUpdate_ =
          live_.insertVertex(pc->ring, pc->index, s.road.rings[ring][index], sharpness, derived_);
    } else {
      lastUpdate_ = live_.deleteVertex(pc->ring, pc->index, derived_);
    }
    // The ring as the document has it there (LiveRoad refuses a non-finite point, as an undone
    // delete of a NaN vertex would insert) and the corners after the vertex renumbered as the
    // document did; else the road whole.
    const geometry::Ring& mine = live_.road().rings[ring];
    const bool same = mine.size() == s.road.rings[ring].size() &&
                      (!pc->inserted || mine[index] == s.road.rings[ring][index]);
    if (!same || live_.road().corners != s.road.corners) {
      live_.reset(s.road, options, derived_);
      lastUpdate_ = geometry::LiveUpdate::Full;
    }
    rings = Rings::Whole;
  } else if (sameRoad) {
    if (!sameOptions) {
      // The preview switched, changed level or went to doubles for the comb (or back to
      // floats) on the same road: re-evaluate it alone (the comparison, made from the
      // preview, goes too).
      live_.setOptions(options, derived_);
      lastUpdate_ = geometry::LiveUpdate::Full;
      comparison_.reset();
      comparisonError_.clear();
    }
  } else if (!sameOptions || change.kind == RoadChange::Kind::Other) {
    live_.reset(s.road, options, derived_);
    liveReady_ = true;
    lastUpdate_ = geometry::LiveUpdate::Full;
    rings = Rings::Whole;
  } else {
    const auto full = [](geometry::LiveUpdate a, geometry::LiveUpdate b) {
      return a == geometry::LiveUpdate::Full ? a : b;
    };
    lastUpdate_ = geometry::LiveUpdate::Incremental;
    if (cornerChanged)
      lastUpdate_ = live_.setSharpness(static_cast<int>(corner.ring),
                                       static_cast<int>(corner.vertex), corner.sharpness, derived_);
    if (change.kind == RoadChange::Kind::OneVertex) {
      const auto ring = static_cast<std::size_t>(change.ring);
      const auto index = static_cast<std::size_t>(change.index);
      moved0 = live_.road().rings[ring][index];
      const glm::dvec2 p = s.road.rings[ring][index];
      if (moved0 != p) rings = Rings::OneVertex;
      lastUpdate_ = full(lastUpdate_, live_.moveVertex(change.ring, change.index, p, derived_));
    }
    // Corners that break Road's invariant (a vertex that does not exist, unsorted) are not
    // followed entry by entry: the road is redone whole, as a reset reports them.
    if (live_.road().corners != s.road.corners) {
      live_.reset(s.road, options, derived_);
      lastUpdate_ = geometry::LiveUpdate::Full;
      rings = Rings::Whole;
    }
  }
  const std::size_t shown = scene::carsShown(s);
  const bool carsChanged = !carsValid_ || s.cars != cars_ || shown != carsShown_;
  const glm::dvec2 carSizeBefore = defaultCarSize_;
  if (carsChanged) {
    scene::deriveCars(s, derived_);
    cars_ = s.cars;
    carsShown_ = shown;
    carsValid_ = true;
  }
  if (rings != Rings::Same) {
    // The bounds stay unless the moved or deleted vertex was on them (then they are found
    // again) or the moved or inserted one went beyond them.
    const geometry::Bounds& b = roadBounds_;
    const auto within = [&](glm::dvec2 p) {
      return !b.empty() && p.x > b.min.x && p.x < b.max.x && p.y > b.min.y && p.y < b.max.y;
    };
    const bool inside = (rings == Rings::OneVertex && within(moved0)) ||
                        (presence && !b.empty() && (pc->inserted || within(presencePoint)));
    if (inside) {
      const glm::dvec2 p = presence ? presencePoint
                                    : s.road.rings[static_cast<std::size_t>(change.ring)]
                                                  [static_cast<std::size_t>(change.index)];
      roadBounds_.min = glm::min(b.min, p);
      roadBounds_.max = glm::max(b.max, p);
    } else {
      roadBounds_ = geometry::bounds(s.road);
    }
    defaultCarSize_ = scene::defaultCarSize(roadBounds_);
    locatorStale_ = true;
  }
  if (rings != Rings::Same || cornerChanged) {
    // The preview changed: the comparison made from it goes, and the checks (curvature) are
    // stale. Corners alone leave the locator and the cars' warnings as they are.
    comparison_.reset();
    comparisonError_.clear();
    checksStale_ = true;
  }
  if (rings != Rings::Same || carsChanged) {
    warningsStale_ = true;
    checksStale_ = true;
  }
  updateMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (rings == Rings::OneVertex && !cornerChanged && !carsChanged &&
      lastUpdate_ == geometry::LiveUpdate::Incremental && defaultCarSize_ == carSizeBefore)
    return VertexPatch{0, 0, change.ring, change.index, VertexPatch::Kind::Moved};
  if (presence && !carsChanged && lastUpdate_ == geometry::LiveUpdate::Incremental &&
      defaultCarSize_ == carSizeBefore)
    return VertexPatch{0, 0, pc->ring, pc->index,
                       pc->inserted ? VertexPatch::Kind::Inserted : VertexPatch::Kind::Deleted};
  return std::nullopt;
}

void Pipeline::updateChecks(const scene::Scene& s) {
  checksStale_ = false;
  if (s.cars.empty() && s.road.rings.empty()) {
    checks_.reset();
    checksNote_.clear();
    return;
  }
  scene::CheckOptions options;
  std::uint64_t samples = 0;
  try {
    samples = scene::checkSamples(s, options, nullptr);
  } catch (const scene::CheckError& e) {
    checks_.reset();
    checksNote_ = e.what();
    return;
  }
  const std::uint64_t bodySamples = samples * s.cars.size();
  if (!checksRequested_ &&
      (bodySamples > kAutoCheckBodySamples || s.road.vertexCount() > kLargeRoadVertices)) {
    checks_.reset();
    checksNote_ = std::to_string(bodySamples) +
                  " body samples: too many to check after every edit (press Run checks)";
    return;
  }
  checksRequested_ = false;
  const auto run = [options](const scene::Scene& scene) {
    ChecksOutcome out;
    try {
      out.result = scene::checkRoad(scene, options);
    } catch (const std::bad_alloc&) {
      out.note = "out of memory while checking";
    } catch (const std::exception& e) {
      // CheckError, and what the curvature refuses (corners that break Road's invariant).
      out.note = e.what();
    }
    return out;
  };
  if (!background_) {
    ChecksOutcome out = run(s);
    checks_ = std::move(out.result);
    checksNote_ = std::move(out.note);
    return;
  }
  // The worker gets its own copy of the document: the user may edit on meanwhile.
  checksNote_ = "checking...";
  job_ = std::async(std::launch::async, [run, snapshot = std::make_shared<const scene::Scene>(s)] {
    return run(*snapshot);
  });
}

void Pipeline::collectChecks() {
  if (!job_.valid()) return;
  if (job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  ChecksOutcome out = job_.get();
  if (checksStale_) return;  // the document changed meanwhile: these are of an older one
  checks_ = std::move(out.result);
  checksNote_ = std::move(out.note);
  ++version_;
}

void Pipeline::updateWarnings(const scene::Scene& s) {
  // Only cars ask where the road is (their warnings, body flags and outlines): a road without
  // cars keeps no locator (about 76 bytes a vertex) and gets one when a car comes, whose
  // change makes the warnings stale.
  const bool wanted = derived_.validation.valid && !s.cars.empty();
  if (locatorStale_ && wanted && background_ && s.road.vertexCount() > kLargeRoadVertices) {
    // Built on a worker from a copy of the road and cars into storage kept from the last one.
    scene::Scene& copy = *locatorScene_;
    copy.cars = s.cars;
    copy.settings = s.settings;
    copy.road.corners = s.road.corners;
    copy.road.rings.resize(s.road.rings.size());
    for (std::size_t k = 0; k < s.road.rings.size(); ++k)
      copy.road.rings[k].assign(s.road.rings[k].begin(), s.road.rings[k].end());
    warningsStale_ = false;
    locatorJob_ = std::async(std::launch::async, [snapshot = locatorScene_] {
      LocatorOutcome out;
      out.locator.emplace(snapshot->road);
      out.warnings = scene::checkScene(*snapshot, &*out.locator);
      return out;
    });
    return;
  }
  if (locatorStale_) {
    locator_.reset();
    if (wanted) locator_.emplace(s.road);
    locatorStale_ = derived_.validation.valid && !wanted;
  }
  warnings_ = scene::checkScene(s, locator());
  warningsStale_ = false;
  ++version_;
}

void Pipeline::collectLocator() {
  if (!locatorJob_.valid()) return;
  if (locatorJob_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  LocatorOutcome out = locatorJob_.get();
  if (warningsStale_) return;  // the document changed meanwhile: of an older road (again)
  locator_ = std::move(out.locator);
  warnings_ = std::move(out.warnings);
  locatorStale_ = false;
  ++version_, ++sceneVersion_;
}

void Pipeline::update(const scene::Scene& s, std::uint64_t revision, const PipelineInputs& inputs) {
  const bool big = s.road.vertexCount() > kLargeRoadVertices;
  const bool waiting = big && inputs.draggingVertex;
  const bool stale = revision != revision_ || inputs.showPreview != withPreview_ ||
                     inputs.showCurvatureComb == live_.options().previewInFloat ||
                     scene::previewLevel(s) != live_.options().previewLevel;
  if (stale) {
    const std::uint64_t before = sceneVersion_;
    vertexPatch_ = updateRoadAndCars(s, revision, inputs);
    revision_ = revision;
    withPreview_ = inputs.showPreview;
    ++version_, ++sceneVersion_;
    if (vertexPatch_) vertexPatch_->before = before, vertexPatch_->after = sceneVersion_;
  }
  collectLocator();
  if (warningsStale_ && !waiting && !locatorJob_.valid()) updateWarnings(s);
  collectChecks();
  if (checksStale_ && !waiting && !job_.valid()) {
    const bool hadChecks = checks_.has_value();
    updateChecks(s);
    ++version_;
    if (hadChecks || checks_) ++sceneVersion_;  // the scene layer draws the checks, not a note
  }
  if (inputs.showComparison && !comparison_ && comparisonError_.empty() && !waiting) {
    // Of the preview shown; in doubles, evaluated here when the shown one is in floats.
    const auto ready = [&](const auto& preview) {
      return !preview.rings.empty() && preview.rings.size() == s.road.rings.size() &&
             std::all_of(preview.rings.begin(), preview.rings.end(),
                         [](const auto& r) { return !r.empty(); });
    };
    if (!ready(derived_.preview) && !ready(derived_.floatPreview)) {
      comparisonError_ = derived_.validation.valid ? "no preview (press p to show it)"
                                                   : "the road is invalid: no preview to compare";
    } else {
      try {
        if (ready(derived_.preview)) {
          comparison_ = geometry::compare(s.road, derived_.preview);
        } else {
          geometry::PreviewOptions po;
          po.level = derived_.floatPreview.level;
          comparison_ = geometry::compare(s.road, geometry::preview(s.road, po));
        }
      } catch (const std::exception& e) {
        comparisonError_ = e.what();
      }
    }
  }
}

}  // namespace roadloop::viewer
