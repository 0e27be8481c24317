// The one key table (keys.hpp): it drives onKey, the help and the README's key table, so the
// README must show exactly its rows; bindings do not clash; SPEC section 6's keys are there.
#include "keys.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

namespace roadloop::viewer {
namespace {

std::string readmeKeyTable() {
  std::ifstream in(std::string(ROADLOOP_SOURCE_DIR) + "/README.md");
  std::string line, table;
  bool inTable = false;
  while (std::getline(in, line)) {
    if (line == "| key | action |") inTable = true;
    if (inTable && line.empty()) break;
    if (inTable) table += line + "\n";
  }
  return table;
}

TEST(Keys, ReadmeTableIsTheKeyTable) {
  EXPECT_EQ(readmeKeyTable(), keyTableMarkdown())
      << "README.md's key table differs from viewer/keys.cpp; it should read:\n"
      << keyTableMarkdown();
}

TEST(Keys, EveryRowHasABindingAndEveryBindingARow) {
  const auto rows = keyRows();
  std::set<int> used;
  for (const KeyBinding& b : keyBindings()) {
    ASSERT_GE(b.row, 0);
    ASSERT_LT(static_cast<std::size_t>(b.row), rows.size());
    // A question's binding has a row of its own, or shares the editor's (F12, Ctrl+Q).
    const KeyMode rowMode = rows[static_cast<std::size_t>(b.row)].mode;
    EXPECT_TRUE(rowMode == b.mode || rowMode == KeyMode::Normal) << rows[b.row].keys;
    used.insert(b.row);
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_TRUE(used.count(static_cast<int>(r))) << "no key for: " << rows[r].keys;
  }
}

TEST(Keys, NoTwoBindingsTakeTheSamePress) {
  // For every key, mode and modifier combination at most one binding matches.
  for (const KeyBinding& b : keyBindings()) {
    for (int held = 0; held < 4; ++held) {
      int mods = 0;
      if (held & kShift) mods |= GLFW_MOD_SHIFT;
      if (held & kCtrl) mods |= GLFW_MOD_CONTROL;
      int matches = 0;
      for (const KeyBinding& other : keyBindings()) {
        if (other.key == b.key && other.mode == b.mode && (held & ~other.ignored) == other.mods) {
          ++matches;
        }
      }
      EXPECT_LE(matches, 1) << "key " << b.key << " mods " << held;
    }
  }
}

TEST(Keys, SpecSectionSixKeysAreBound) {
  const auto command = [](int key, int mods) {
    const KeyBinding* b = findBinding(key, mods, KeyMode::Normal);
    return b ? std::make_pair(b->command, b->arg) : std::make_pair(Command::Fit, -99);
  };
  EXPECT_EQ(command(GLFW_KEY_0, 0), std::make_pair(Command::SetMode, 0));
  EXPECT_EQ(command(GLFW_KEY_1, 0), std::make_pair(Command::SetMode, 1));
  EXPECT_EQ(command(GLFW_KEY_2, 0), std::make_pair(Command::SetMode, 2));
  EXPECT_EQ(command(GLFW_KEY_R, 0).first, Command::ToggleRoadEditor);
  for (int n = 1; n <= 6; ++n) {
    EXPECT_EQ(command(GLFW_KEY_0 + n, GLFW_MOD_SHIFT), std::make_pair(Command::ShowCars, n));
  }
  for (int n = 3; n <= 6; ++n) {
    EXPECT_EQ(command(GLFW_KEY_0 + n, 0), std::make_pair(Command::SetKeyframes, n));
  }
  EXPECT_EQ(command(GLFW_KEY_SPACE, 0).first, Command::TogglePlay);
  EXPECT_EQ(command(GLFW_KEY_S, 0).first, Command::Save);
  EXPECT_EQ(command(GLFW_KEY_S, GLFW_MOD_CONTROL).first, Command::Save);
  EXPECT_EQ(command(GLFW_KEY_L, 0).first, Command::Load);
  EXPECT_EQ(command(GLFW_KEY_H, 0).first, Command::Reset);
  EXPECT_EQ(command(GLFW_KEY_BACKSPACE, 0).first, Command::DeleteVertex);
  EXPECT_EQ(command(GLFW_KEY_Z, GLFW_MOD_CONTROL | GLFW_MOD_SHIFT).first, Command::Redo);
  EXPECT_EQ(command(GLFW_KEY_Z, GLFW_MOD_SUPER).first, Command::Undo);  // Cmd on macOS
  EXPECT_EQ(findBinding(GLFW_KEY_7, 0, KeyMode::Normal), nullptr);
  EXPECT_EQ(findBinding(GLFW_KEY_R, GLFW_MOD_CONTROL, KeyMode::Normal), nullptr);
}

TEST(Keys, HelpListsEveryRow) {
  const std::string help = helpText();
  for (const KeyRow& row : keyRows()) {
    EXPECT_NE(help.find(row.help), std::string::npos) << row.help;
  }
  EXPECT_NE(help.find("s, Ctrl+S\t"), std::string::npos);
  EXPECT_NE(help.find("Delete, Backspace\t"), std::string::npos);
  EXPECT_NE(help.find("wheel\t"), std::string::npos);
}

}  // namespace
}  // namespace roadloop::viewer
