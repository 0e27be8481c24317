// Issue 10 items 5 and 6: what the viewer's state costs in memory, part by part, measured (not
// estimated) on the frame_bench scene: a smooth star of n vertices (default 10^6) with a hole of
// n / 20, three cars. A plain program printing Markdown tables (a memory figure is one
// measurement, not a timing loop):
//  1. the viewer opening the scene (App's document, pipeline and layers, without a window):
//     the heap in use (glibc mallinfo2) and the resident set (VmRSS, VmHWM from
//     /proc/self/status) after each stage; then the GL side, the scene layer drawn offscreen;
//  2. each part alone, in the order the viewer builds them: the heap it keeps and the rise of
//     the resident set while it is built (freed heap trimmed and VmHWM reset first);
//  3. 1 000 single-vertex moveVertex edits, each its own undo step and followed by the
//     pipeline's update, then undo and redo of one, then an insertVertex: time and bytes;
//  4. the same road without cars (the pipeline then keeps no locator).
// Usage: memory_bench [n]
#include "support.hpp"

#include "pipeline.hpp"

#include "roadloop/render/draw_list.hpp"
#include "roadloop/render/offscreen.hpp"
#include "roadloop/scene/document.hpp"

#include <glm/geometric.hpp>

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace roadloop::bench {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

/// Bytes the program holds from malloc now (arena chunks in use plus mmapped blocks).
double heapBytes() {
  const struct mallinfo2 m = ::mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

/// Gives freed heap back to the system and resets the resident set's high-water mark to the
/// current resident set, so the next VmHWM is the peak of what follows.
void resetPeak() {
  ::malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// The viewer's state as viewer::App keeps it (viewer/app.hpp), without the window and without
/// App itself (whose interface is not this benchmark's concern): the document, the pipeline and
/// the two draw-list layers, updated as App::updateDerived, sceneLayer and carLayer do, seen
/// through the camera App::fitView gives a 1280 x 800 window.
struct Viewer {
  scene::Document doc;
  viewer::Pipeline pipeline;
  render::DrawList scene, cars;
  render::Camera camera;
  bool showPreview = true;

  explicit Viewer(scene::Scene s) : doc(std::move(s)) {
    pipeline.setBackgroundChecks(true);  // as viewer/main.cpp
    camera = render::Camera::fit(render::sceneBounds(doc.scene()), 1280, 800);
  }
  /// App::updateDerived; `dragging`: a vertex drag is under way (large roads then keep their
  /// locator and warnings for its release). Then waits for what the pipeline builds on a
  /// worker (a large road's locator and warnings), so that each stage holds what it made.
  void updateDerived(bool dragging = false) {
    viewer::PipelineInputs in;
    in.showPreview = showPreview;
    in.draggingVertex = dragging;
    in.movedVertex = doc.movedVertex();
    in.presenceChange = doc.presenceChange();
    pipeline.update(doc.scene(), doc.revision(), in);
    while (pipeline.checksRunning()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      pipeline.update(doc.scene(), doc.revision(), in);
    }
  }
  /// App::sceneLayer with the road editor on (its cache left out: every call rebuilds).
  const render::DrawList& sceneLayer() {
    render::buildDrawList(doc.scene(), pipeline.derived(), layerOptions(), scene,
                          render::Layers::Scene);
    return scene;
  }
  /// App::carLayer at time 0 (the cars posed by buildDrawList, not by App; no overlays).
  const render::DrawList& carLayer() {
    render::buildDrawList(doc.scene(), pipeline.derived(), layerOptions(), cars,
                          render::Layers::Cars);
    return cars;
  }
  render::DrawOptions layerOptions() const {
    render::DrawOptions o;
    o.defaultCarSize = pipeline.defaultCarSize();
    o.showPreview = showPreview;
    o.showVertices = true;
    o.shareDerived = true;  // as App::sceneLayerOptions: the pipeline's preview, held once
    if (pipeline.checks()) o.checks = &*pipeline.checks();
    return o;
  }
};

/// One part alone: runs `build` (which keeps what it builds alive until `release` frees it)
/// and reports the heap it keeps, the resident set's rise while building, and the time.
struct PartRow {
  std::string part;
  double kept = 0.0;  // bytes still held after build
  double peak = 0.0;  // rise of VmHWM over VmRSS before, bytes
  double sec = 0.0;
  std::string note;
};

PartRow measurePart(std::string name, const std::function<void()>& build, std::string note = {}) {
  resetPeak();
  const long rss0 = statusKb("VmRSS");
  const double heap0 = heapBytes();
  const auto start = std::chrono::steady_clock::now();
  build();
  PartRow row;
  row.sec = seconds(start);
  row.kept = heapBytes() - heap0;
  row.peak = 1024.0 * static_cast<double>(statusKb("VmHWM") - rss0);
  row.part = std::move(name);
  row.note = std::move(note);
  return row;
}

}  // namespace
}  // namespace roadloop::bench

int main(int argc, char** argv) {
  using namespace roadloop;
  using namespace roadloop::bench;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  const std::size_t n = argc > 1 ? static_cast<std::size_t>(std::atoll(argv[1])) : 1000000;
  const std::size_t holeN = std::max<std::size_t>(8, n / 20);
  const double vertices = static_cast<double>(n + holeN);
  std::printf(
      "# memory_bench: smooth star of %zu vertices + hole of %zu, 3 cars, preview level 3\n", n,
      holeN);

  // --- 1. the viewer as it opens the scene -------------------------------------------------
  struct StageRow {
    std::string stage;
    double heap, added, rss, hwm, sec;
  };
  std::vector<StageRow> stages;
  resetPeak();
  double lastHeap = heapBytes();
  auto stage = [&](std::string name, std::chrono::steady_clock::time_point start) {
    const double sec = seconds(start);
    const double heap = heapBytes();
    stages.push_back({std::move(name), heap, heap - lastHeap,
                      1024.0 * static_cast<double>(statusKb("VmRSS")),
                      1024.0 * static_cast<double>(statusKb("VmHWM")), sec});
    lastHeap = heap;
  };
  stage("start", std::chrono::steady_clock::now());
  auto t = std::chrono::steady_clock::now();
  scene::Scene scene = roadScene(n, false);
  stage("scene built (the file's arrays)", t);
  t = std::chrono::steady_clock::now();
  auto app = std::make_unique<Viewer>(std::move(scene));
  stage("Document (the scene, with room in its rings)", t);
  t = std::chrono::steady_clock::now();
  app->updateDerived();
  stage("Pipeline::update (LiveRoad, derived, locator, warnings)", t);
  t = std::chrono::steady_clock::now();
  app->sceneLayer();
  stage("scene layer (draw list)", t);
  t = std::chrono::steady_clock::now();
  app->carLayer();
  stage("car layer (draw list)", t);
  const double viewerHeap = stages.back().heap - stages.front().heap;
  const double viewerPeak = stages.back().hwm;
  // The GL side, which the viewer adds: the scene layer drawn once in an offscreen context
  // (the Renderer's tessellation and the driver's copy of the buffers; Mesa here, not a GPU).
  std::string glNote;
  try {
    t = std::chrono::steady_clock::now();
    render::OffscreenContext gl(1280, 800);
    gl.render(app->sceneLayer(), app->camera);
    stage("+ GL: the scene layer drawn once (offscreen EGL, then freed)", t);
  } catch (const std::exception& e) {
    glNote = std::string("GL not measured: ") + e.what();
  }

  std::printf("\n## The viewer opening the scene (one process, stages in order)\n\n");
  std::printf("| stage | heap added MiB | heap in use MiB | VmRSS MiB | VmHWM (peak) MiB | s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (const StageRow& r : stages)
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.2f |\n", r.stage.c_str(), r.added / kMiB,
                r.heap / kMiB, r.rss / kMiB, r.hwm / kMiB, r.sec);
  if (!glNote.empty()) std::printf("\n%s\n", glNote.c_str());
  std::printf(
      "\nviewer state without GL: %.1f MiB of heap (%.0f B a vertex), peak resident %.1f MiB\n",
      viewerHeap / kMiB, viewerHeap / vertices, viewerPeak / kMiB);

  // --- 2. each part alone ------------------------------------------------------------------
  const scene::Scene& doc = app->doc.scene();
  const geometry::LiveOptions options = app->pipeline.liveOptions();
  std::vector<PartRow> parts;
  {
    scene::Scene copy;
    parts.push_back(measurePart(
        "a copy of the road (Scene)", [&] { copy = doc; },
        "what the document's scene and LiveRoad's road each hold"));
  }
  {
    scene::Document d;
    parts.push_back(measurePart(
        "Document(scene)", [&] { d = scene::Document(doc); },
        "the scene (the argument's copy freed; the as-loaded scene is reached through "
        "the history)"));
  }
  {
    geometry::LiveRoad live;
    geometry::LiveResults out;
    geometry::LiveOptions o = options;
    o.fill = false;
    o.preview = false;
    parts.push_back(measurePart(
        "LiveRoad: validate only", [&] { live.reset(doc.road, o, out); },
        "its road copy, the segment grid, edge ids, exact sums"));
  }
  const double validateKept = parts.back().kept;
  double fillKept = 0.0, triangulationBytes = 0.0;
  {
    geometry::LiveRoad live;
    geometry::LiveResults out;
    geometry::LiveOptions o = options;
    o.preview = false;
    parts.push_back(measurePart(
        "LiveRoad: + fill", [&] { live.reset(doc.road, o, out); },
        "+ the CDT (LiveFill) and the triangulation it lists"));
    fillKept = parts.back().kept;
    const double before = heapBytes();
    out.triangulation = {};
    triangulationBytes = before - heapBytes();
  }
  double previewBytes = 0.0;
  {
    geometry::LiveRoad live;
    geometry::LiveResults out;
    parts.push_back(measurePart(
        "LiveRoad: + fill + preview (the viewer's)", [&] { live.reset(doc.road, options, out); },
        "+ the preview rings (in floats, as the viewer keeps them) and the evaluator"));
    const double before = heapBytes();
    out.preview = {};
    out.floatPreview = {};  // the viewer's (LiveOptions::previewInFloat)
    previewBytes = before - heapBytes();
  }
  {
    std::optional<geometry::RoadLocator> locator;
    parts.push_back(measurePart(
        "RoadLocator", [&] { locator.emplace(doc.road); }, "grid, edges, box tree"));
  }
  {
    render::DrawList list;
    const render::DrawOptions o = app->layerOptions();
    parts.push_back(measurePart(
        "scene layer (DrawList)",
        [&] {
          render::buildDrawList(doc, app->pipeline.derived(), o, list, render::Layers::Scene);
        },
        "the fill (one float vertex per road vertex, uint32 triangles), control and preview "
        "polylines"));
    // The GL side of that layer, by kind of primitive: each drawn once into a new offscreen
    // context (kept until the row is measured), after an empty list for the context itself.
    render::DrawList triangles, polylines, empty;
    triangles.triangles = list.triangles;
    polylines.polylines = list.polylines;
    const auto drawn = [&](const char* name, const render::DrawList& what, const char* note) {
      try {
        std::optional<render::OffscreenContext> gl;
        parts.push_back(measurePart(
            name,
            [&] {
              gl.emplace(1280, 800);
              gl->render(what, app->camera);
            },
            note));
      } catch (const std::exception& e) {
        parts.push_back({name, 0.0, 0.0, 0.0, std::string("not measured: ") + e.what()});
      }
    };
    drawn("GL: a context, an empty list drawn", empty, "EGL + Mesa, the Renderer's shaders");
    drawn("GL: the layer's fill triangles drawn", triangles,
          "the context + the Renderer's buffers + the driver's copy");
    drawn("GL: the layer's polylines drawn", polylines,
          "the same for the control and preview polylines (tessellated to triangles)");
  }
  std::printf(
      "\n## Each part alone (heap kept: mallinfo2 after - before; RSS rise: VmHWM - VmRSS "
      "before, freed heap trimmed first)\n\n");
  std::printf("| part | heap kept MiB | B/vertex | RSS rise while built MiB | build s | holds |\n");
  std::printf("|---|---:|---:|---:|---:|---|\n");
  for (const PartRow& r : parts)
    std::printf("| %s | %.1f | %.0f | %.1f | %.2f | %s |\n", r.part.c_str(), r.kept / kMiB,
                r.kept / vertices, r.peak / kMiB, r.sec, r.note.c_str());
  std::printf(
      "\nof LiveRoad + fill: the triangulation (LiveResults) %.1f MiB, so CDT + index "
      "%.1f MiB (less the validate-only part); of the viewer's LiveRoad: the preview rings "
      "%.1f MiB\n",
      triangulationBytes / kMiB, (fillKept - validateKept - triangulationBytes) / kMiB,
      previewBytes / kMiB);

  // --- 3. undo: 1 000 single-vertex edits --------------------------------------------------
  // Every edit moves a different vertex of the loop outwards by a tenth of its edge (the road
  // stays valid), each its own undo step (no gesture). The pipeline follows each edit as during
  // a vertex drag (validity, fill and preview; on a road this large the locator and warnings
  // wait for the release, kLargeRoadVertices), then once as after a release. A few edits are
  // then timed as the viewer does them outside a drag (each rebuilds the locator: O(n)).
  Viewer& a = *app;
  const geometry::Ring& loop = a.doc.scene().road.rings[0];
  auto edit = [&](int e) {
    const std::size_t i = (static_cast<std::size_t>(e) * 997 + 13) % n;
    const glm::dvec2 v = loop[i];
    const double edge = glm::length(loop[(i + 1) % n] - v);
    if (a.doc.moveVertex(0, static_cast<int>(i), v + 0.1 * edge * glm::normalize(v))) return true;
    std::fprintf(stderr, "memory_bench: edit %d refused\n", e);
    return false;
  };
  auto followAsDrag = [&] {
    a.updateDerived(true);
    return a.pipeline.lastUpdate() == geometry::LiveUpdate::Incremental;
  };
  constexpr int kEdits = 1000;
  const double heap0 = heapBytes();
  const std::size_t history0 = a.doc.historyBytes();
  int incremental = 0;
  double docSec = 0.0;
  t = std::chrono::steady_clock::now();
  for (int e = 0; e < kEdits; ++e) {
    const auto s = std::chrono::steady_clock::now();
    if (!edit(e)) return 1;
    docSec += seconds(s);
    if (followAsDrag()) ++incremental;
  }
  const double editSec = seconds(t);
  const double editHeap = heapBytes() - heap0;
  const std::size_t history = a.doc.historyBytes() - history0;
  t = std::chrono::steady_clock::now();
  a.updateDerived();
  a.sceneLayer();
  a.carLayer();
  const double releaseSec = seconds(t);
  const double releaseHeap = heapBytes() - heap0 - editHeap;
  if (!a.pipeline.derived().validation.valid) {
    std::fprintf(stderr, "memory_bench: the edits made the road invalid\n");
    return 1;
  }
  constexpr int kViewerEdits = 5;
  t = std::chrono::steady_clock::now();
  for (int e = kEdits; e < kEdits + kViewerEdits; ++e) {
    if (!edit(e)) return 1;
    a.updateDerived();
    a.sceneLayer();
    a.carLayer();
  }
  const double viewerEditSec = seconds(t) / kViewerEdits;
  std::printf("\n## Undo (SPEC section 10; Document::kMaxUndoSteps = %zu, older steps dropped)\n\n",
              scene::Document::kMaxUndoSteps);
  std::printf("| what | time | heap | history (historyBytes) |\n|---|---:|---:|---:|\n");
  std::printf(
      "| %d single-vertex moveVertex edits, each its own step, each followed by "
      "Pipeline::update as in a drag (%d/%d incremental) | %.3f ms an edit (document "
      "%.2f us) | %+.2f MiB | %+.1f KiB |\n",
      kEdits, incremental, kEdits, 1e3 * editSec / kEdits, 1e6 * docSec / kEdits, editHeap / kMiB,
      static_cast<double>(history) / 1024.0);
  std::printf(
      "| then the release: Pipeline::update (locator, warnings) and both layers | %.0f ms "
      "| %+.2f MiB | |\n",
      1e3 * releaseSec, releaseHeap / kMiB);
  std::printf(
      "| an edit as the viewer does it outside a drag (update + both layers; mean of %d) "
      "| %.0f ms | | |\n",
      kViewerEdits, 1e3 * viewerEditSec);

  auto step = [&](bool undo) {
    const double h = heapBytes();
    const auto s = std::chrono::steady_clock::now();
    const bool done = undo ? a.doc.undo() : a.doc.redo();
    const double stepSec = seconds(s);
    const bool inc = followAsDrag();
    const double pipeSec = seconds(s) - stepSec;
    std::printf(
        "| %s of one edit: document, then Pipeline::update as in a drag (%s) | %.3f ms "
        "+ %.2f ms | %+.1f KiB | %s |\n",
        undo ? "undo" : "redo", inc ? "incremental" : "FULL", 1e3 * stepSec, 1e3 * pipeSec,
        (heapBytes() - h) / 1024.0, done ? "" : "REFUSED");
  };
  step(true);
  step(false);
  // A vertex inserted mid-edge: the road's part follows it incrementally
  // (LiveRoad::insertVertex), the locator is rebuilt on a worker; the layers are built again
  // (this Viewer keeps no layer cache to patch; frame_bench times the viewer's own path).
  const PartRow insert = measurePart("", [&] {
    const std::size_t i = n / 3;
    a.doc.insertVertex(0, static_cast<int>(i), 0.5 * (loop[i] + loop[i + 1]));
    a.updateDerived();
    a.sceneLayer();
    a.carLayer();
  });
  std::printf(
      "| an insertVertex as the viewer does it (the road's part incremental) | %.0f ms | "
      "%+.2f MiB kept, resident set %+.1f MiB at its peak | |\n",
      1e3 * insert.sec, insert.kept / kMiB, insert.peak / kMiB);
  const double insertPeak = static_cast<double>(statusKb("VmHWM")) / 1024.0;
  // `h` after all of these: the document keeps no copy of the loaded scene, it walks the
  // history back to it (the steps dropped beyond kMaxUndoSteps kept aside for that).
  const std::size_t wayBack = a.doc.historyBytes();
  const PartRow reset = measurePart("", [&] {
    if (!a.doc.resetToLoaded()) std::fprintf(stderr, "memory_bench: reset changed nothing\n");
  });
  std::printf(
      "| then `h` (resetToLoaded) after those %d edits: the history walked back (%.0f KiB with "
      "the dropped steps), the step keeps the scene before it | %.0f ms | %+.2f MiB kept, "
      "resident set %+.1f MiB at its peak | |\n",
      kEdits + kViewerEdits + 3, static_cast<double>(wayBack) / 1024.0, 1e3 * reset.sec,
      reset.kept / kMiB, reset.peak / kMiB);
  std::printf("\nprocess peak resident during the insertVertex (everything alive): %.1f MiB\n",
              insertPeak);

  // --- 4. the same road without cars --------------------------------------------------------
  app.reset();
  {
    scene::Scene bare = roadScene(n, false);
    bare.cars.clear();
    Viewer b(std::move(bare));
    const PartRow row = measurePart("", [&] { b.updateDerived(); });
    std::printf(
        "\nthe same road without cars: Pipeline::update keeps %.1f MiB (%.0f B a vertex; "
        "locator %s)\n",
        row.kept / kMiB, row.kept / vertices, b.pipeline.locator() ? "built" : "none");
  }
  return 0;
}
