#pragma once
// The viewer's one key table: every binding (key, modifiers, the dialog it belongs to, the
// command, its help row). App::onKey looks keys up here; the help overlay, `--help` and the
// README's key table are written from it (a test compares the README with keyTableMarkdown()).
// Key codes and modifier bits are GLFW's, as plain ints; no GLFW function is used.

#include <span>
#include <string>

namespace roadloop::viewer {

/// What a key does; App::run(Command, arg) carries it out.
enum class Command {
  SetMode,           ///< arg: 0 linear, 1 bezier, 2 circular
  ToggleRoadEditor,  ///< `r`
  ShowCars,          ///< arg: 1..6
  SetKeyframes,      ///< arg: 3..6
  TogglePlay,
  Save,
  Load,
  Reset,
  Undo,
  Redo,
  TogglePreview,
  PreviewLevel,  ///< arg: -1 or +1
  ToggleComparison,
  ToggleComb,  ///< `k`: the curvature comb
  Fit,
  ToggleHelp,
  Escape,  ///< close the help, else deselect
  Screenshot,
  Quit,
  DeleteVertex,  ///< road editor on: the vertex under the cursor
  ToggleCorner,  ///< `x`: the vertex under the cursor (else the selected one) sharp 10 / smooth
  QuitSave,      ///< in "Save changes?"
  QuitDiscard,
  QuitCancel,
  AutosaveRestore,  ///< in "Restore unsaved changes?"
  AutosaveDiscard,
  Rewind,     ///< panel: time 0
  RunChecks,  ///< panel: the road checks now, however big
};

/// Where a binding applies: the editor, or one of the two questions (which take every key).
enum class KeyMode { Normal, QuitDialog, AutosaveDialog };

/// Modifier bits, GLFW's values (Super counts as Ctrl, for macOS's Cmd).
inline constexpr int kShift = 0x1;
inline constexpr int kCtrl = 0x2;

/// One key of the table.
struct KeyBinding {
  int key = 0;      ///< GLFW key code (its US-layout position)
  int mods = 0;     ///< kShift / kCtrl that must be held
  int ignored = 0;  ///< modifier bits not compared (the rest must equal `mods`)
  KeyMode mode = KeyMode::Normal;
  Command command = Command::Fit;
  int arg = 0;           ///< the command's argument (see Command)
  bool repeats = false;  ///< a held key runs it again
  bool always = false;   ///< also while a text field has the keyboard
  int row = 0;           ///< its line in keyRows()
};

/// One line of the help and of the README's table: the keys as shown and what they do.
struct KeyRow {
  const char* keys;  ///< Markdown: `s`, Ctrl+S
  const char* help;
  KeyMode mode;
};

/// Every binding.
std::span<const KeyBinding> keyBindings();
/// The help lines, in order.
std::span<const KeyRow> keyRows();
/// The binding a press of `key` with `mods` (GLFW bits) runs in `mode`, or nullptr.
const KeyBinding* findBinding(int key, int mods, KeyMode mode);
/// The README's key table (Markdown, a final newline): "| key | action |", then a line per row.
std::string keyTableMarkdown();
/// The help overlay's text: a line per row, keys and help separated by a tab, then the mouse.
std::string helpText();

}  // namespace roadloop::viewer
