#include "panels.hpp"

#include "roadloop/anim/retiming.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/scene/road_check.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace roadloop::viewer {
namespace {

constexpr const char* kQuitPopup = "Save changes?";
constexpr const char* kAutosavePopup = "Restore unsaved changes?";

// Begin/end the document gesture around the last ImGui item, so dragging a field is one undo.
void beginIfActivated(App& app) {
  if (ImGui::IsItemActivated()) app.edit().beginGesture();
}
void endIfDeactivated(App& app) {
  if (ImGui::IsItemDeactivated()) app.edit().endGesture();
}

bool dragDouble(App& app, const char* label, double* value, float speed, double min, double max,
                const char* format) {
  const bool changed =
      ImGui::DragScalar(label, ImGuiDataType_Double, value, speed, &min, &max, format);
  beginIfActivated(app);
  return changed;
}

void problemsSection(App& app) {
  const geometry::Validation& v = app.pipeline().derived().validation;
  if (v.valid) {
    ImGui::TextColored(ImVec4(0.2f, 0.6f, 0.2f, 1.0f), "valid road");
  } else {
    ImGui::TextColored(ImVec4(0.85f, 0.15f, 0.1f, 1.0f), "INVALID road: %zu problem%s",
                       v.problems.size(), v.problems.size() == 1 ? "" : "s");
  }
  ImGui::Text("%zu vertices, area %.6g, perimeter %.6g", v.vertices, v.area, v.perimeter);
  // A large road's warnings are worked out on a worker (or wait for a drag's end): until
  // then the ones shown are of the road before the change.
  if (!app.doc().scene().cars.empty() && app.pipeline().warningsPending())
    ImGui::TextDisabled("cars' warnings: updating...");
  for (const scene::Warning& w : app.pipeline().warnings()) {
    const std::string name = std::string(scene::kindName(w.kind));
    if (w.kind == scene::WarningKind::SpeedClamped) {
      ImGui::TextColored(ImVec4(0.8f, 0.45f, 0.05f, 1.0f), "%s: car %zu segment %zu, factor %.3g",
                         name.c_str(), w.car, w.segment, w.factor);
    } else {
      double total = 0.0;
      for (const auto& interval : w.intervals) total += interval.second - interval.first;
      ImGui::TextColored(ImVec4(0.8f, 0.45f, 0.05f, 1.0f), "%s: car %zu, %zu time%s, %.3g s in all",
                         name.c_str(), w.car, w.intervals.size(),
                         w.intervals.size() == 1 ? "" : "s", total);
    }
  }
  if (v.problems.empty()) return;
  ImGui::TextDisabled("click a problem to centre the view on it");
  ImGui::BeginChild(
      "problems", ImVec2(0, std::min(160.0f, 22.0f * static_cast<float>(v.problems.size()) + 8.0f)),
      true);
  for (std::size_t i = 0; i < v.problems.size(); ++i) {
    const geometry::Problem& p = v.problems[i];
    const std::string label =
        std::string(geometry::kindName(p.kind)) + ": " + p.message + "##" + std::to_string(i);
    if (ImGui::Selectable(label.c_str())) app.centreOn(p.point);
  }
  ImGui::EndChild();
}

// Finding intervals as bars under the time slider: red for the selected car's (or, with none
// selected, every car's) body off the road or colliding.
void timelineMarks(const App& app, double period) {
  const auto& checks = app.pipeline().checks();
  if (!checks || checks->findings.empty() || !(period > 0.0)) return;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::CalcItemWidth();
  constexpr float kHeight = 5.0f;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + kHeight),
                      IM_COL32(200, 200, 200, 255));
  const int selected = app.selectedCar();
  for (const scene::Finding& f : checks->findings) {
    const bool mine = selected < 0 || f.car == static_cast<std::size_t>(selected) ||
                      (f.kind == scene::Finding::Kind::Collision &&
                       f.other == static_cast<std::size_t>(selected));
    if (!mine) continue;
    const ImU32 color = f.kind == scene::Finding::Kind::Collision ? IM_COL32(224, 32, 26, 255)
                                                                  : IM_COL32(217, 111, 9, 255);
    for (const auto& [t0, t1] : f.intervals) {
      const float x0 = origin.x + width * static_cast<float>(std::clamp(t0 / period, 0.0, 1.0));
      const float x1 = origin.x + width * static_cast<float>(std::clamp(t1 / period, 0.0, 1.0));
      draw->AddRectFilled(ImVec2(x0, origin.y), ImVec2(std::max(x1, x0 + 2.0f), origin.y + kHeight),
                          color);
    }
  }
  ImGui::Dummy(ImVec2(width, kHeight));
}

void timelineSection(App& app) {
  if (ImGui::Button(app.playing() ? "Pause" : "Play")) app.run(Command::TogglePlay);
  ImGui::SameLine();
  if (ImGui::Button("Rewind")) app.run(Command::Rewind);
  ImGui::SameLine();
  ImGui::TextDisabled("(space)");
  const double period = app.period();
  double t = app.time();
  const double zero = 0.0;
  const double end = std::max(period, 1e-9);
  if (ImGui::SliderScalar("time (s)", ImGuiDataType_Double, &t, &zero, &end, "%.3f")) {
    app.setTime(t);
  }
  timelineMarks(app, period);
  float speed = static_cast<float>(app.playbackSpeed());
  if (ImGui::SliderFloat("playback", &speed, 0.0f, 4.0f, "%.2fx")) app.setPlaybackSpeed(speed);
}

// SPEC section 7 in the panel: the findings (click one to jump to its car and first time), the
// bodies flagged now, each car's least clearance and each ring's least radius of curvature.
void checksSection(App& app) {
  const auto& checks = app.pipeline().checks();
  const scene::Scene& s = app.doc().scene();
  const auto carName = [&](std::size_t c) {
    return c < s.cars.size() ? s.cars[c].name.value_or("car " + std::to_string(c))
                             : "car " + std::to_string(c);
  };
  if (!checks) {
    const std::string& note = app.pipeline().checksNote();
    ImGui::TextDisabled("%s", note.empty() ? "no road checks yet" : note.c_str());
    if (ImGui::Button("Run checks")) app.run(Command::RunChecks);
    return;
  }
  const BodyFlags& now = app.bodyFlagsNow();
  for (std::size_t i = 0; i < now.offRoad.size(); ++i) {
    if (now.offRoad[i] || now.colliding[i])
      ImGui::TextColored(ImVec4(0.85f, 0.15f, 0.1f, 1.0f), "now: %s %s", carName(i).c_str(),
                         now.colliding[i] ? "collides" : "leaves the road");
  }
  // An invalid road has no findings and no clearances (SPEC section 7): say so, rather than
  // "no findings" and "never wholly on the road" for every car.
  const bool roadValid = checks->validation.valid;
  if (!roadValid) {
    ImGui::TextColored(ImVec4(0.85f, 0.15f, 0.1f, 1.0f), "invalid road: cars not checked");
  } else if (checks->findings.empty()) {
    ImGui::TextColored(ImVec4(0.2f, 0.6f, 0.2f, 1.0f), "no findings over %.3g s (%llu samples)",
                       checks->horizon, static_cast<unsigned long long>(checks->samplesPerCar));
  } else {
    ImGui::TextColored(ImVec4(0.85f, 0.15f, 0.1f, 1.0f), "%zu finding%s (click to jump)",
                       checks->findings.size(), checks->findings.size() == 1 ? "" : "s");
    ImGui::BeginChild(
        "findings",
        ImVec2(0, std::min(160.0f, 22.0f * static_cast<float>(checks->findings.size()) + 8.0f)),
        true);
    for (std::size_t i = 0; i < checks->findings.size(); ++i) {
      const scene::Finding& f = checks->findings[i];
      std::string label = std::string(scene::kindName(f.kind)) + ": " + carName(f.car);
      if (f.kind == scene::Finding::Kind::Collision) {
        // Two cars of one name (a copy keeps its original's) are told apart by their numbers.
        const bool same = carName(f.car) == carName(f.other);
        if (same) label += " (car " + std::to_string(f.car) + ")";
        label += " and " + carName(f.other);
        if (same) label += " (car " + std::to_string(f.other) + ")";
      }
      char times[64];
      std::snprintf(times, sizeof times, ", %zu time%s from %.3f s", f.intervals.size(),
                    f.intervals.size() == 1 ? "" : "s", f.intervals.front().first);
      label += times;
      label += "##finding" + std::to_string(i);
      if (ImGui::Selectable(label.c_str())) app.showFinding(f.car, f.intervals.front().first);
    }
    ImGui::EndChild();
  }
  for (const scene::Clearance& c : checks->cars) {
    if (!roadValid) break;
    if (c.car >= scene::carsShown(s)) continue;
    if (c.distance) {
      char figure[48];
      std::snprintf(figure, sizeof figure, ": least clearance %.4g at %.3f s", *c.distance, c.time);
      const std::string label = carName(c.car) + figure + "##clear" + std::to_string(c.car);
      if (ImGui::Selectable(label.c_str())) app.showFinding(c.car, c.time);
    } else {
      ImGui::TextDisabled("%s: never wholly on the road", carName(c.car).c_str());
    }
  }
  for (const scene::RingRadius& r : checks->rings) {
    const std::string ring =
        r.ring == 0 ? std::string("loop") : "hole " + std::to_string(r.ring - 1);
    char figure[64];
    std::snprintf(figure, sizeof figure, ": least radius of curvature %.4g##radius", r.radius);
    if (ImGui::Selectable((ring + figure + std::to_string(r.ring)).c_str())) app.centreOn(r.point);
  }
}

void carSection(App& app) {
  const scene::Scene& s = app.doc().scene();
  const std::size_t shown = scene::carsShown(s);
  ImGui::Text("%zu of %zu cars shown (Shift+1..6)", shown, s.cars.size());
  for (std::size_t i = 0; i < shown; ++i) {
    const scene::Car& car = s.cars[i];
    const std::string label = car.name.value_or("car " + std::to_string(i)) + " (" +
                              std::to_string(car.track.keyframes.size()) + " keyframes)##car" +
                              std::to_string(i);
    if (ImGui::Selectable(label.c_str(), app.selectedCar() == static_cast<int>(i)))
      app.selectCar(static_cast<int>(i));
  }
  if (app.selectedCar() < 0) {
    ImGui::TextDisabled(app.roadEditor() ? "pick a car above (r locks the road: then click one)"
                                         : "click a car to edit it");
    return;
  }
  const int c = app.selectedCar();
  const scene::Car& car = s.cars[static_cast<std::size_t>(c)];
  ImGui::Separator();
  ImGui::Text("keyframe:");
  for (std::size_t k = 0; k < car.track.keyframes.size(); ++k) {
    ImGui::SameLine();
    const std::string label = std::to_string(k) + "##kf";
    const bool selected = app.selectedKeyframe() == static_cast<int>(k);
    if (selected)
      ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::SmallButton(label.c_str())) app.selectKeyframe(static_cast<int>(k));
    if (selected) ImGui::PopStyleColor();
  }
  const int k = app.selectedKeyframe();
  if (k < 0) {
    ImGui::TextDisabled("drag a keyframe (0 first) or pick one above");
    return;
  }
  const anim::Keyframe key = car.track.keyframes[static_cast<std::size_t>(k)];
  int mode = static_cast<int>(key.mode);
  const std::array<const char*, 3> modes{"linear (0)", "bezier (1)", "circular (2)"};
  if (ImGui::Combo("mode", &mode, modes.data(), static_cast<int>(modes.size()))) {
    app.edit().setMode(c, k, static_cast<anim::Mode>(mode));
  }
  double heading = key.headingDeg;
  if (dragDouble(app, "heading (deg)", &heading, 0.5f, -1e6, 1e6, "%.2f")) {
    app.edit().setHeading(c, k, heading);
  }
  endIfDeactivated(app);
  double speed = key.speed;
  if (dragDouble(app, "speed (units/s)", &speed, 0.1f, 0.0, 1e6, "%.3f")) {
    app.edit().setSpeed(c, k, std::max(0.0, speed));
  }
  endIfDeactivated(app);
  double duration = key.duration;
  if (dragDouble(app, "duration (s)", &duration, 0.01f, 0.01, 1e6, "%.3f")) {
    app.edit().setDuration(c, k, std::max(0.01, duration));
  }
  endIfDeactivated(app);
  ImGui::Text("position (%.4g, %.4g)", key.position.x, key.position.y);
}

void speedGraphSection(App& app) {
  const scene::Scene& s = app.doc().scene();
  if (app.selectedCar() < 0 || app.selectedKeyframe() < 0) {
    ImGui::TextDisabled("select a keyframe: the graph shows its segment");
    return;
  }
  const scene::Car& car = s.cars[static_cast<std::size_t>(app.selectedCar())];
  const std::size_t n = car.track.keyframes.size();
  const auto k = static_cast<std::size_t>(app.selectedKeyframe());
  if (n < 2 || (!car.track.closed && k + 1 >= n)) {
    ImGui::TextDisabled("the last keyframe of an open car starts no segment");
    return;
  }
  const anim::Keyframe& k0 = car.track.keyframes[k];
  const anim::Keyframe& k1 = car.track.keyframes[(k + 1) % n];
  const anim::Retiming r = anim::segmentRetiming(k0, k1);
  const std::vector<anim::RetimingSample> samples = anim::sampleRetiming(r, 64);
  std::vector<float> arc;
  std::vector<float> speed;
  float top = 0.0f;
  for (const anim::RetimingSample& sample : samples) {
    arc.push_back(static_cast<float>(sample.s));
    speed.push_back(static_cast<float>(sample.speed));
    top = std::max(top, static_cast<float>(sample.speed));
  }
  ImGui::Text("segment %zu -> %zu (%s), arc length %.4g", k, (k + 1) % n,
              std::string(anim::modeName(k0.mode)).c_str(), r.arcLength);
  if (k0.mode != anim::Mode::Circular) {
    ImGui::TextDisabled("re-timing applies when the mode is circular (2)");
  }
  ImGui::PlotLines("s(u)", arc.data(), static_cast<int>(arc.size()), 0, "arc parameter s vs u",
                   0.0f, 1.0f, ImVec2(0, 70));
  ImGui::PlotLines("speed", speed.data(), static_cast<int>(speed.size()), 0, "speed vs u", 0.0f,
                   std::max(top * 1.1f, 1e-6f), ImVec2(0, 50));
  if (r.clamped) {
    ImGui::TextColored(ImVec4(0.85f, 0.45f, 0.1f, 1.0f), "speed_clamped: factor %.4g", r.factor);
  }
}

/// The figures of SPEC section 4 `compare`, one per line.
void comparisonFigures(const geometry::Comparison& c) {
  ImGui::Text("hausdorff       %.6g", c.hausdorff);
  ImGui::Text("mean distance   %.6g", c.meanDistance);
  ImGui::Text("area            %.6g -> %.6g", c.areaControl, c.areaPreview);
  ImGui::Text("perimeter       %.6g -> %.6g", c.perimeterControl, c.perimeterPreview);
  ImGui::Text("preview simple  %s", c.previewSimple ? "yes" : "NO");
}

void previewSection(App& app) {
  bool preview = app.showPreview();
  if (ImGui::Checkbox("smooth preview (p)", &preview)) app.run(Command::TogglePreview);
  int level = scene::previewLevel(app.doc().scene());
  if (ImGui::SliderInt("level ([ ])", &level, 0, geometry::kMaxPreviewLevel)) {
    app.edit().setPreviewLevel(level);
  }
  bool comparison = app.showComparison();
  if (ImGui::Checkbox("compare with the control loop (c)", &comparison))
    app.run(Command::ToggleComparison);
  bool comb = app.showComb();
  if (ImGui::Checkbox("curvature comb (k)", &comb)) app.run(Command::ToggleComb);
  if (app.roadEditor() && app.selectedVertex()) {
    const VertexHit& v = *app.selectedVertex();
    float sharpness = static_cast<float>(app.doc().sharpness(v.ring, v.index));
    const std::string label = "sharpness of vertex " + std::to_string(v.index) +
                              (v.ring == 0 ? "" : " (hole " + std::to_string(v.ring - 1) + ")") +
                              " (x)";
    const bool changed = ImGui::SliderFloat(label.c_str(), &sharpness, 0.0f, 10.0f, "%.2f");
    beginIfActivated(app);  // one undo step for the whole slider drag
    if (changed) app.setSelectedSharpness(sharpness);
    endIfDeactivated(app);
  } else {
    ImGui::TextDisabled("road editor on: press a vertex to set its sharpness");
  }
  if (!app.showComparison()) return;
  if (app.pipeline().comparison()) {
    comparisonFigures(*app.pipeline().comparison());
  } else if (!app.pipeline().comparisonError().empty()) {
    ImGui::TextDisabled("%s", app.pipeline().comparisonError().c_str());
  }
}

void mainPanel(App& app) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  // As tall as its content, up to the window's height (then it scrolls).
  const float width = 330.0f * ImGui::GetIO().FontGlobalScale;
  const float tallest = std::max(100.0f, ImGui::GetMainViewport()->WorkSize.y - 60.0f);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0.0f), ImVec2(width, tallest));
  ImGui::SetNextWindowCollapsed(false, ImGuiCond_FirstUseEver);
  const bool open = ImGui::Begin("roadloop", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  // What the panel covers, in framebuffer pixels (ImGui works in window coordinates).
  app.setPanelWidth(open ? (ImGui::GetWindowPos().x + ImGui::GetWindowWidth()) * app.pixelScale()
                         : 0.0);
  if (!open) {
    ImGui::End();
    return;
  }
  ImGui::Text("road editor: %s (r)", app.roadEditor() ? "ON" : "off, road locked");
  ImGui::SameLine();
  ImGui::TextDisabled("F1: help");
  if (ImGui::Button("Undo")) app.edit().undo();
  ImGui::SameLine();
  if (ImGui::Button("Redo")) app.edit().redo();
  ImGui::SameLine();
  if (ImGui::Button("Save")) app.save();
  ImGui::SameLine();
  if (ImGui::Button("Fit")) app.fitView();
  if (ImGui::CollapsingHeader("Road", ImGuiTreeNodeFlags_DefaultOpen)) problemsSection(app);
  if (ImGui::CollapsingHeader("Road checks", ImGuiTreeNodeFlags_DefaultOpen)) checksSection(app);
  if (ImGui::CollapsingHeader("Timeline", ImGuiTreeNodeFlags_DefaultOpen)) timelineSection(app);
  if (ImGui::CollapsingHeader("Cars", ImGuiTreeNodeFlags_DefaultOpen)) carSection(app);
  if (ImGui::CollapsingHeader("Speed graph")) speedGraphSection(app);
  if (ImGui::CollapsingHeader("Preview", app.roadEditor() ? ImGuiTreeNodeFlags_DefaultOpen : 0))
    previewSection(app);
  ImGui::End();
  app.clampSelection();
}

void comparisonOverlay(App& app) {
  if (!app.showComparison()) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 8, vp->WorkPos.y + 8),
                          ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.8f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (ImGui::Begin("comparison", nullptr, flags)) {
    ImGui::Text("control vs preview, level %d (c)", scene::previewLevel(app.doc().scene()));
    ImGui::Separator();
    if (app.pipeline().comparison()) {
      comparisonFigures(*app.pipeline().comparison());
    } else {
      ImGui::TextDisabled("%s", app.pipeline().comparisonError().c_str());
    }
  }
  ImGui::End();
}

void helpOverlay(App& app) {
  if (!app.showHelp()) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(
      ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
      ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  bool open = true;
  if (ImGui::Begin("Help (F1 or ? to close)", &open,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
      const std::string text = helpText();
      std::size_t start = 0;
      while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        const std::size_t tab = line.find('\t');
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(line.substr(0, tab).c_str());
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(tab == std::string::npos ? "" : line.substr(tab + 1).c_str());
        start = end + 1;
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
  if (!open) app.run(Command::ToggleHelp);  // its close button
}

void statusBar(App& app) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + 8, vp->WorkPos.y + vp->WorkSize.y - 8),
                          ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowBgAlpha(0.7f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_NoInputs;
  if (ImGui::Begin("status", nullptr, flags)) {
    ImGui::Text("%s | t = %.2f s %s | %s%s", app.roadEditor() ? "road editor ON" : "road locked",
                app.time(), app.playing() ? "playing" : "paused",
                app.doc().dirty() ? "unsaved changes" : "saved",
                app.clock() < app.statusUntil() ? (" | " + app.status()).c_str() : "");
  }
  ImGui::End();
}

void autosaveModal(App& app) {
  if (app.autosaveOffer() && !ImGui::IsPopupOpen(kAutosavePopup)) ImGui::OpenPopup(kAutosavePopup);
  if (!ImGui::BeginPopupModal(kAutosavePopup, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  if (!app.autosaveOffer()) {
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  const std::string scene = app.doc().path().empty()
                                ? std::string("The untitled scene")
                                : std::filesystem::path(app.doc().path()).filename().string();
  ImGui::Text("%s has unsaved changes from an earlier session", scene.c_str());
  ImGui::Text("(in %s, newer than the file).", app.autosaveOffer()->c_str());
  ImGui::Text("Restore them, or discard the autosave?");
  if (ImGui::Button("Restore (R)")) app.answerAutosave(App::AutosaveAnswer::Restore);
  ImGui::SameLine();
  if (ImGui::Button("Discard (D)")) app.answerAutosave(App::AutosaveAnswer::Discard);
  if (!app.autosaveOffer()) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void quitModal(App& app) {
  if (app.askingToQuit() && !ImGui::IsPopupOpen(kQuitPopup)) ImGui::OpenPopup(kQuitPopup);
  if (!ImGui::BeginPopupModal(kQuitPopup, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  if (!app.askingToQuit()) {
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  ImGui::Text("%s has unsaved changes.",
              app.doc().path().empty() ? "The scene" : app.doc().path().c_str());
  ImGui::Spacing();
  if (ImGui::Button("Save (S)")) app.answerQuit(App::QuitAnswer::Save);
  ImGui::SameLine();
  if (ImGui::Button("Discard (D)")) app.answerQuit(App::QuitAnswer::Discard);
  ImGui::SameLine();
  if (ImGui::Button("Cancel (Esc)")) app.answerQuit(App::QuitAnswer::Cancel);
  if (!app.askingToQuit()) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

}  // namespace

void drawPanels(App& app) {
  mainPanel(app);
  comparisonOverlay(app);
  helpOverlay(app);
  statusBar(app);
  autosaveModal(app);
  quitModal(app);
}

}  // namespace roadloop::viewer
