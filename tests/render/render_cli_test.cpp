// `roadloop render` run as a process: the PNGs it writes, its exit codes and its stderr.
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using roadloop::test::expectOneErrorLine;
using roadloop::test::Outcome;
using roadloop::test::slurp;

std::string tempDir() {
  static const std::string dir = roadloop::test::freshDir("render_cli");
  return dir;
}

/// Runs `roadloop ARGS` (shell text) from the source folder.
Outcome roadloop(const std::string& args) {
  return roadloop::test::roadloopShell(args);
}

/// Every stderr line is a progress line (SPEC section 5: stderr carries errors and progress,
/// and a run that succeeds has no error).
::testing::AssertionResult onlyProgress(const Outcome& r) {
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("roadloop: progress: ", 0) != 0)
      return ::testing::AssertionFailure() << "not a progress line: " << line;
  if (!r.err.empty() && r.err.back() != '\n')
    return ::testing::AssertionFailure() << "stderr does not end a line: " << r.err;
  return ::testing::AssertionSuccess();
}

struct PngSize {
  bool ok = false;
  std::uint32_t width = 0, height = 0;
};

/// Width and height from a PNG's IHDR chunk, which must come first.
PngSize pngSize(const std::string& bytes) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  PngSize s;
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0)
    return s;
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  s.ok = true;
  s.width = be32(16);
  s.height = be32(20);
  return s;
}

TEST(CliRender, WritesPngOfTheRequestedSize) {
  const std::string file = tempDir() + "/oval.png";
  const Outcome r =
      roadloop("render scenes/oval.json --out " + file + " --size 320x200 --time 1.5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(r.out.empty());
  const PngSize s = pngSize(slurp(file));
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.width, 320u);
  EXPECT_EQ(s.height, 200u);
}

TEST(CliRender, DefaultSizeAndStdout) {
  const Outcome r = roadloop("render scenes/ring_road.json --out -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const PngSize s = pngSize(r.out);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.width, 800u);
  EXPECT_EQ(s.height, 600u);
}

TEST(CliRender, FrameSequence) {
  const std::string dir = tempDir() + "/frames";
  std::filesystem::create_directories(dir);
  const Outcome r =
      roadloop("render scenes/oval.json --out-dir " + dir + " --frames 3 --fps 10 --size 64x48");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int i = 0; i < 3; ++i) {
    const PngSize s = pngSize(slurp(dir + "/frame_0000" + std::to_string(i) + ".png"));
    EXPECT_TRUE(s.ok) << i;
    EXPECT_EQ(s.width, 64u);
    EXPECT_EQ(s.height, 48u);
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/frame_00003.png"));
  // Progress only, one line per frame, in the same form as the other commands' progress.
  EXPECT_TRUE(onlyProgress(r));
  EXPECT_EQ(r.err,
            "roadloop: progress: frame 1/3\nroadloop: progress: frame 2/3\n"
            "roadloop: progress: frame 3/3\n");
  // Frames differ: the cars move.
  EXPECT_NE(slurp(dir + "/frame_00000.png"), slurp(dir + "/frame_00002.png"));
}

TEST(CliRender, InvalidRoadIsDrawnWithExitOne) {
  const std::string file = tempDir() + "/eight.png";
  const Outcome r = roadloop("render scenes/figure_eight.json --out " + file + " --size 100x80");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(pngSize(slurp(file)).ok);
  EXPECT_TRUE(r.err.empty()) << r.err;
  // As frames: still progress lines only.
  const std::string dir = tempDir() + "/eight_frames";
  std::filesystem::create_directories(dir);
  const Outcome f =
      roadloop("render scenes/figure_eight.json --out-dir " + dir + " --frames 2 --size 32x24");
  EXPECT_EQ(f.code, 1);
  EXPECT_TRUE(onlyProgress(f));
  EXPECT_EQ(std::count(f.err.begin(), f.err.end(), '\n'), 2) << f.err;
}

TEST(CliRender, BadSizeIsUsageError) {
  for (const char* size :
       {"0x10", "10x0", "abc", "20000x10", "10x16385", "10", "-5x5", "10x10x10"}) {
    const Outcome r = roadloop(std::string("render scenes/oval.json --out ") + tempDir() +
                               "/x.png --size " + size);
    EXPECT_EQ(r.code, 2) << size;
    expectOneErrorLine(r);
  }
}

TEST(CliRender, BadOptionsAreUsageErrors) {
  const std::string dir = tempDir();
  for (const std::string& args :
       std::vector<std::string>{"render scenes/oval.json",
                                "render scenes/oval.json --out " + dir + "/a.png --out-dir " + dir,
                                "render scenes/oval.json --out-dir " + dir,
                                "render scenes/oval.json --out-dir " + dir + " --frames 0",
                                "render scenes/oval.json --out-dir " + dir + " --frames 2 --fps 0",
                                "render scenes/oval.json --out " + dir + "/a.png --time nan",
                                "render scenes/oval.json --out " + dir + "/a.png --level 7",
                                "render scenes/oval.json --out " + dir + "/a.png --level -1",
                                "render scenes/oval.json --out " + dir + "/a.png --level=-3",
                                "render scenes/oval.json --out " + dir + "/a.png --level abc",
                                "render scenes/oval.json --out " + dir + "/a.png --frames 2",
                                "render missing.json --out " + dir + "/a.png"}) {
    const Outcome r = roadloop(args);
    EXPECT_EQ(r.code, 2) << args;
    expectOneErrorLine(r);
  }
}

TEST(CliRender, UnwritableOutputExitsThree) {
  Outcome r =
      roadloop("render scenes/oval.json --out /nonexistent-roadloop-dir/a.png --size 32x32");
  EXPECT_EQ(r.code, 3);
  expectOneErrorLine(r);
  r = roadloop("render scenes/oval.json --out-dir /nonexistent-roadloop-dir --frames 2");
  EXPECT_EQ(r.code, 3);
  expectOneErrorLine(r);
}

TEST(CliRender, HelpNamesTheExitCodes) {
  const Outcome r = roadloop("render --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--out-dir"), std::string::npos);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
}

}  // namespace
