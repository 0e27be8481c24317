#include "keys.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <array>

namespace roadloop::viewer {
namespace {

constexpr KeyMode N = KeyMode::Normal;
constexpr KeyMode Q = KeyMode::QuitDialog;
constexpr KeyMode A = KeyMode::AutosaveDialog;

// The rows, in the order the help and the README show them.
enum Row : int {
  kRowMode,
  kRowRoadEditor,
  kRowCars,
  kRowKeyframes,
  kRowPlay,
  kRowSave,
  kRowLoad,
  kRowReset,
  kRowUndo,
  kRowRedo,
  kRowPreview,
  kRowLevel,
  kRowComparison,
  kRowComb,
  kRowFit,
  kRowHelp,
  kRowEscape,
  kRowScreenshot,
  kRowQuit,
  kRowDelete,
  kRowCorner,
  kRowQuitSave,
  kRowQuitDiscard,
  kRowQuitCancel,
  kRowRestore,
  kRowDiscardAutosave,
  kRowCount
};

constexpr std::array<KeyRow, kRowCount> kRows{{
    {"`0` `1` `2`",
     "interpolation mode linear / Bezier / circular: the selected keyframe, else all", N},
    {"`r`", "road editor on/off (it starts off: the road is locked)", N},
    {"Shift+`1`…`6`", "show 1…6 cars (adds cars when the scene has fewer)", N},
    {"`3` `4` `5` `6`", "use 3…6 keyframes per car", N},
    {"space", "start / stop the animation", N},
    {"`s`, Ctrl+S", "save (atomic, in the file's own format: GeoJSON stays GeoJSON)", N},
    {"`l`", "load the file again", N},
    {"`h`", "reset to the scene as loaded", N},
    {"Ctrl+Z", "undo", N},
    {"Ctrl+Shift+Z, Ctrl+Y", "redo", N},
    {"`p`", "smooth preview on/off", N},
    {"`[` `]`", "preview level down / up (0…6)", N},
    {"`c`", "comparison of control loop and preview", N},
    {"`k`", "curvature comb along the preview on/off (least radius marked with a cross)", N},
    {"`f`", "fit the view to the scene", N},
    {"F1, `?`", "help: every key and mouse action", N},
    {"Esc", "deselect (or close the help)", N},
    {"F12", "screenshot (PNG in $ROADLOOP_VIEW_SCREENSHOT_DIR, else the current folder)", N},
    {"Ctrl+Q", "quit (asks first when there are unsaved changes)", N},
    {"Delete, Backspace", "road editor on: delete the vertex under the cursor", N},
    {"`x`",
     "road editor on: make the vertex under the cursor (else the selected one) a corner "
     "(sharpness 10), or smooth again; the panel's slider sets 0…10",
     N},
    {"`s`, Enter", "in \"Save changes?\": save, then quit", Q},
    {"`d`, `n`", "in \"Save changes?\": discard the changes and quit", Q},
    {"Esc, `c`", "in \"Save changes?\": go back to editing", Q},
    {"`r`, Enter", "in \"Restore unsaved changes?\": restore the autosave (one undo step)", A},
    {"`d`", "in \"Restore unsaved changes?\": discard the autosave (the file is removed)", A},
}};

constexpr int kAnyMods = kShift | kCtrl;

// {key, mods, ignored, mode, command, arg, repeats, always, row}
constexpr KeyBinding kBindingList[] = {
    {GLFW_KEY_0, 0, 0, N, Command::SetMode, 0, false, false, kRowMode},
    {GLFW_KEY_1, 0, 0, N, Command::SetMode, 1, false, false, kRowMode},
    {GLFW_KEY_2, 0, 0, N, Command::SetMode, 2, false, false, kRowMode},
    {GLFW_KEY_KP_0, 0, 0, N, Command::SetMode, 0, false, false, kRowMode},
    {GLFW_KEY_KP_1, 0, 0, N, Command::SetMode, 1, false, false, kRowMode},
    {GLFW_KEY_KP_2, 0, 0, N, Command::SetMode, 2, false, false, kRowMode},
    {GLFW_KEY_R, 0, kShift, N, Command::ToggleRoadEditor, 0, false, false, kRowRoadEditor},
    {GLFW_KEY_1, kShift, 0, N, Command::ShowCars, 1, false, false, kRowCars},
    {GLFW_KEY_2, kShift, 0, N, Command::ShowCars, 2, false, false, kRowCars},
    {GLFW_KEY_3, kShift, 0, N, Command::ShowCars, 3, false, false, kRowCars},
    {GLFW_KEY_4, kShift, 0, N, Command::ShowCars, 4, false, false, kRowCars},
    {GLFW_KEY_5, kShift, 0, N, Command::ShowCars, 5, false, false, kRowCars},
    {GLFW_KEY_6, kShift, 0, N, Command::ShowCars, 6, false, false, kRowCars},
    {GLFW_KEY_KP_1, kShift, 0, N, Command::ShowCars, 1, false, false, kRowCars},
    {GLFW_KEY_KP_2, kShift, 0, N, Command::ShowCars, 2, false, false, kRowCars},
    {GLFW_KEY_KP_3, kShift, 0, N, Command::ShowCars, 3, false, false, kRowCars},
    {GLFW_KEY_KP_4, kShift, 0, N, Command::ShowCars, 4, false, false, kRowCars},
    {GLFW_KEY_KP_5, kShift, 0, N, Command::ShowCars, 5, false, false, kRowCars},
    {GLFW_KEY_KP_6, kShift, 0, N, Command::ShowCars, 6, false, false, kRowCars},
    {GLFW_KEY_3, 0, 0, N, Command::SetKeyframes, 3, false, false, kRowKeyframes},
    {GLFW_KEY_4, 0, 0, N, Command::SetKeyframes, 4, false, false, kRowKeyframes},
    {GLFW_KEY_5, 0, 0, N, Command::SetKeyframes, 5, false, false, kRowKeyframes},
    {GLFW_KEY_6, 0, 0, N, Command::SetKeyframes, 6, false, false, kRowKeyframes},
    {GLFW_KEY_KP_3, 0, 0, N, Command::SetKeyframes, 3, false, false, kRowKeyframes},
    {GLFW_KEY_KP_4, 0, 0, N, Command::SetKeyframes, 4, false, false, kRowKeyframes},
    {GLFW_KEY_KP_5, 0, 0, N, Command::SetKeyframes, 5, false, false, kRowKeyframes},
    {GLFW_KEY_KP_6, 0, 0, N, Command::SetKeyframes, 6, false, false, kRowKeyframes},
    {GLFW_KEY_SPACE, 0, kShift, N, Command::TogglePlay, 0, false, false, kRowPlay},
    {GLFW_KEY_S, 0, kShift, N, Command::Save, 0, false, false, kRowSave},
    {GLFW_KEY_S, kCtrl, kShift, N, Command::Save, 0, false, false, kRowSave},
    {GLFW_KEY_L, 0, kShift, N, Command::Load, 0, false, false, kRowLoad},
    {GLFW_KEY_H, 0, kShift, N, Command::Reset, 0, false, false, kRowReset},
    {GLFW_KEY_Z, kCtrl, 0, N, Command::Undo, 0, true, false, kRowUndo},
    {GLFW_KEY_Z, kCtrl | kShift, 0, N, Command::Redo, 0, true, false, kRowRedo},
    {GLFW_KEY_Y, kCtrl, kShift, N, Command::Redo, 0, true, false, kRowRedo},
    {GLFW_KEY_P, 0, kShift, N, Command::TogglePreview, 0, false, false, kRowPreview},
    {GLFW_KEY_LEFT_BRACKET, 0, kShift, N, Command::PreviewLevel, -1, true, false, kRowLevel},
    {GLFW_KEY_RIGHT_BRACKET, 0, kShift, N, Command::PreviewLevel, +1, true, false, kRowLevel},
    {GLFW_KEY_C, 0, kShift, N, Command::ToggleComparison, 0, false, false, kRowComparison},
    {GLFW_KEY_K, 0, kShift, N, Command::ToggleComb, 0, false, false, kRowComb},
    {GLFW_KEY_F, 0, kShift, N, Command::Fit, 0, false, false, kRowFit},
    {GLFW_KEY_F1, 0, kShift, N, Command::ToggleHelp, 0, false, false, kRowHelp},
    {GLFW_KEY_SLASH, kShift, 0, N, Command::ToggleHelp, 0, false, false, kRowHelp},
    {GLFW_KEY_ESCAPE, 0, kShift, N, Command::Escape, 0, false, false, kRowEscape},
    {GLFW_KEY_F12, 0, kAnyMods, N, Command::Screenshot, 0, false, true, kRowScreenshot},
    {GLFW_KEY_Q, kCtrl, kShift, N, Command::Quit, 0, false, true, kRowQuit},
    {GLFW_KEY_DELETE, 0, kShift, N, Command::DeleteVertex, 0, false, false, kRowDelete},
    {GLFW_KEY_BACKSPACE, 0, kShift, N, Command::DeleteVertex, 0, false, false, kRowDelete},
    {GLFW_KEY_X, 0, kShift, N, Command::ToggleCorner, 0, false, false, kRowCorner},
    // "Save changes?": every key goes to the question.
    {GLFW_KEY_S, 0, kAnyMods, Q, Command::QuitSave, 0, false, false, kRowQuitSave},
    {GLFW_KEY_ENTER, 0, kAnyMods, Q, Command::QuitSave, 0, false, false, kRowQuitSave},
    {GLFW_KEY_KP_ENTER, 0, kAnyMods, Q, Command::QuitSave, 0, false, false, kRowQuitSave},
    {GLFW_KEY_D, 0, kAnyMods, Q, Command::QuitDiscard, 0, false, false, kRowQuitDiscard},
    {GLFW_KEY_N, 0, kAnyMods, Q, Command::QuitDiscard, 0, false, false, kRowQuitDiscard},
    {GLFW_KEY_ESCAPE, 0, kAnyMods, Q, Command::QuitCancel, 0, false, false, kRowQuitCancel},
    {GLFW_KEY_C, 0, kAnyMods, Q, Command::QuitCancel, 0, false, false, kRowQuitCancel},
    // "Restore unsaved changes?": F12 and Ctrl+Q still work (quitting keeps the autosave).
    {GLFW_KEY_R, 0, kAnyMods, A, Command::AutosaveRestore, 0, false, false, kRowRestore},
    {GLFW_KEY_ENTER, 0, kAnyMods, A, Command::AutosaveRestore, 0, false, false, kRowRestore},
    {GLFW_KEY_KP_ENTER, 0, kAnyMods, A, Command::AutosaveRestore, 0, false, false, kRowRestore},
    {GLFW_KEY_D, 0, kAnyMods, A, Command::AutosaveDiscard, 0, false, false, kRowDiscardAutosave},
    {GLFW_KEY_F12, 0, kAnyMods, A, Command::Screenshot, 0, false, true, kRowScreenshot},
    {GLFW_KEY_Q, kCtrl, kShift, A, Command::Quit, 0, false, true, kRowQuit},
};

// The mouse: not keys, but the help lists them too.
constexpr const char* kMouseHelp =
    "road editor on: drag a vertex\tmove it (the filled road follows)\n"
    "road editor on: drag off the window\tdelete the vertex\n"
    "road editor on: click an edge's middle\tinsert a vertex there (and drag it)\n"
    "road editor off: click a car\tedit it (its current pose or keyframe 0)\n"
    "road editor off: drag a keyframe\tmove it (stacked ones: 0 first)\n"
    "road editor off: drag the heading dot\tturn the selected keyframe\n"
    "panel\tspeed, duration, mode of the selected keyframe; speed graph\n"
    "panel, road checks\tclick a finding to jump to its car and time\n"
    "right or middle drag, left drag on empty space\tpan\n"
    "wheel\tzoom around the cursor\n"
    "autosave\t.NAME.autosave beside the scene within 10 s of a change; a newer one is offered "
    "when the scene is opened";

std::string withoutBackticks(const char* text) {
  std::string out;
  for (const char* c = text; *c != '\0'; ++c) {
    if (*c != '`') out += *c;
  }
  return out;
}

}  // namespace

std::span<const KeyBinding> keyBindings() {
  return kBindingList;
}

std::span<const KeyRow> keyRows() {
  return kRows;
}

const KeyBinding* findBinding(int key, int mods, KeyMode mode) {
  int held = 0;
  if ((mods & GLFW_MOD_SHIFT) != 0) held |= kShift;
  if ((mods & (GLFW_MOD_CONTROL | GLFW_MOD_SUPER)) != 0) held |= kCtrl;
  for (const KeyBinding& b : kBindingList) {
    if (b.key == key && b.mode == mode && (held & ~b.ignored) == b.mods) return &b;
  }
  return nullptr;
}

std::string keyTableMarkdown() {
  std::string out = "| key | action |\n|---|---|\n";
  for (const KeyRow& row : kRows) {
    out += "| ";
    out += row.keys;
    out += " | ";
    out += row.help;
    out += " |\n";
  }
  return out;
}

std::string helpText() {
  std::string out;
  for (const KeyRow& row : kRows) {
    out += withoutBackticks(row.keys);
    out += '\t';
    out += row.help;
    out += '\n';
  }
  return out + kMouseHelp;
}

}  // namespace roadloop::viewer
