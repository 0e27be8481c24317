// Saving under real faults, through `roadloop convert` as a process: a full disk and a
// read-only file system (a small tmpfs mounted inside `unshare -m`, so nothing outside the
// test sees it), a missing folder, symlinks, and SIGKILL in the middle of a save. The old file
// must stay intact and complete, a failure is exit code 3 with one stderr line, and no
// temporary file may remain except after a kill. No test ever aims a save at /dev/full (the
// rename of an atomic save would replace the device node).
#include "support/process.hpp"

#include "roadloop/scene/io.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using roadloop::test::freshDir;
using roadloop::test::oneErrorLine;
using roadloop::test::Outcome;
using roadloop::test::roadloop;
using roadloop::test::run;
using roadloop::test::slurp;
using roadloop::test::spit;

const std::string kSource = ROADLOOP_SOURCE_DIR;

/// A valid scene file of `vertices` loop vertices (a regular polygon, about 40 bytes each).
std::string bigScene(int vertices) {
  roadloop::scene::Scene s;
  roadloop::geometry::Ring ring;
  for (int i = 0; i < vertices; ++i) {
    const double a = 2.0 * M_PI * i / vertices;
    ring.push_back({1000.0 * std::cos(a), 1000.0 * std::sin(a)});
  }
  s.road.rings.push_back(ring);
  return roadloop::scene::serializeScene(s);
}

/// Names in dir that look like a temporary file of an atomic save.
std::vector<std::string> temporaries(const std::string& listing) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < listing.size()) {
    const std::size_t end = listing.find('\n', start);
    const std::string name = listing.substr(start, end - start);
    if (name.find(".tmp.") != std::string::npos) out.push_back(name);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::string listDir(const std::string& dir) {
  std::string out;
  for (const auto& e : fs::directory_iterator(dir)) out += e.path().filename().string() + "\n";
  return out;
}

/// Runs `script` with `sh -c` inside a new mount namespace, $1 = dir, $2 = roadloop; the
/// script writes its findings into dir (outside any mount it makes) and touches dir/done at
/// the end. Returns an empty string when it ran, else why not (the namespace or the mount is
/// not permitted: the script exits 200 when its mount fails), for ROADLOOP_SKIP_OR_FAIL_IN_CI.
std::string inMountNamespace(const std::string& dir, const std::string& script) {
  const Outcome r = run({"/usr/bin/unshare", "-m", "--propagation", "private", "/bin/sh", "-c",
                         script, "sh", dir, ROADLOOP_EXE},
                        dir);
  if (r.code == 0 && fs::exists(dir + "/done")) return "";
  return "unshare -m and mount -t tmpfs are needed (exit " + std::to_string(r.code) + "): " + r.err;
}

/// The outcome the script recorded: code, stderr.
Outcome recorded(const std::string& dir, const std::string& stem) {
  Outcome r;
  r.code = std::stoi(slurp(dir + "/" + stem + ".code"));
  r.err = slurp(dir + "/" + stem + ".err");
  return r;
}

TEST(SaveFaults, FullDiskExitsThreeAndKeepsTheOldFile) {
  const std::string dir = freshDir("full");
  ASSERT_FALSE(dir.empty());
  const std::string old = slurp(kSource + "/scenes/oval.json");
  spit(dir + "/old.json", old);
  spit(dir + "/big.json", bigScene(4000));  // about 160 KB: more than the 64 KiB tmpfs holds
  ASSERT_GT(fs::file_size(dir + "/big.json"), 100000u);
  const std::string why = inMountNamespace(dir, R"(
    mkdir -p "$1/mnt" && mount -t tmpfs -o size=64k tmpfs "$1/mnt" || exit 200
    cp "$1/old.json" "$1/mnt/scene.json"
    ln -s mnt/scene.json "$1/link.json"
    "$2" convert "$1/big.json" --out "$1/mnt/scene.json" 2>"$1/direct.err"; echo $? >"$1/direct.code"
    "$2" convert "$1/big.json" --out "$1/link.json" 2>"$1/link.err"; echo $? >"$1/link.code"
    "$2" convert "$1/big.json" --out "$1/mnt/new.json" 2>"$1/new.err"; echo $? >"$1/new.code"
    ls -A "$1/mnt" >"$1/listing"
    cp "$1/mnt/scene.json" "$1/after.json"
    touch "$1/done"
  )");
  if (!why.empty()) ROADLOOP_SKIP_OR_FAIL_IN_CI(why);
  for (const char* stem : {"direct", "link", "new"}) {
    const Outcome r = recorded(dir, stem);
    EXPECT_EQ(r.code, 3) << stem << ": " << r.err;
    EXPECT_TRUE(oneErrorLine(r)) << stem;
    EXPECT_NE(r.err.find("cannot write"), std::string::npos) << stem << ": " << r.err;
  }
  EXPECT_EQ(slurp(dir + "/after.json"), old);
  EXPECT_NO_THROW(roadloop::scene::loadScene(dir + "/after.json"));
  const std::string listing = slurp(dir + "/listing");
  EXPECT_EQ(listing, "scene.json\n") << "left in the full file system:\n" << listing;
  EXPECT_TRUE(fs::is_symlink(dir + "/link.json"));
}

TEST(SaveFaults, ReadOnlyFileSystemExitsThreeAndKeepsTheOldFile) {
  const std::string dir = freshDir("ro");
  ASSERT_FALSE(dir.empty());
  const std::string old = slurp(kSource + "/scenes/oval.json");
  spit(dir + "/old.json", old);
  spit(dir + "/in.json", slurp(kSource + "/scenes/ring_road.json"));
  const std::string why = inMountNamespace(dir, R"(
    mkdir -p "$1/mnt" && mount -t tmpfs -o size=1m tmpfs "$1/mnt" || exit 200
    cp "$1/old.json" "$1/mnt/scene.json"
    mount -o remount,ro "$1/mnt" || exit 200
    "$2" convert "$1/in.json" --out "$1/mnt/scene.json" 2>"$1/direct.err"; echo $? >"$1/direct.code"
    "$2" convert "$1/in.json" --out "$1/mnt/new.json" 2>"$1/new.err"; echo $? >"$1/new.code"
    ls -A "$1/mnt" >"$1/listing"
    cp "$1/mnt/scene.json" "$1/after.json"
    touch "$1/done"
  )");
  if (!why.empty()) ROADLOOP_SKIP_OR_FAIL_IN_CI(why);
  for (const char* stem : {"direct", "new"}) {
    const Outcome r = recorded(dir, stem);
    EXPECT_EQ(r.code, 3) << stem << ": " << r.err;
    EXPECT_TRUE(oneErrorLine(r)) << stem;
  }
  EXPECT_EQ(slurp(dir + "/after.json"), old);
  EXPECT_EQ(slurp(dir + "/listing"), "scene.json\n");
}

TEST(SaveFaults, MissingFolderExitsThree) {
  const std::string dir = freshDir("missing");
  ASSERT_FALSE(dir.empty());
  for (const std::string out : {"missing/scene.json", "missing/deeper/scene.json"}) {
    const Outcome r = roadloop({"convert", kSource + "/scenes/oval.json", "--out", out}, dir);
    EXPECT_EQ(r.code, 3) << out << ": " << r.err;
    EXPECT_TRUE(oneErrorLine(r)) << out;
    EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/missing"));
  // A file where a folder should be.
  spit(dir + "/file", "x");
  const Outcome r =
      roadloop({"convert", kSource + "/scenes/oval.json", "--out", "file/s.json"}, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(oneErrorLine(r));
  EXPECT_EQ(slurp(dir + "/file"), "x");
}

TEST(SaveFaults, ThroughASymlinkTheLinkStaysAndTheTargetGetsTheContent) {
  const std::string dir = freshDir("link");
  ASSERT_FALSE(dir.empty());
  fs::create_directory(dir + "/real");
  spit(dir + "/real/target.json", "old");
  ASSERT_EQ(chmod((dir + "/real/target.json").c_str(), 0600), 0);
  fs::create_symlink("real/target.json", dir + "/link.json");
  fs::create_symlink("link.json", dir + "/chain.json");  // a link to a link
  fs::create_symlink("real/fresh.json", dir + "/dangling.json");
  const std::string input = kSource + "/scenes/ring_road.json";
  const std::string expected = roadloop::scene::serializeScene(roadloop::scene::loadScene(input));

  for (const std::string out : {"link.json", "chain.json", "dangling.json"}) {
    spit(dir + "/real/target.json", "old");
    const Outcome r = roadloop({"convert", input, "--out", out}, dir);
    EXPECT_EQ(r.code, 0) << out << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_TRUE(fs::is_symlink(dir + "/" + out)) << out << " is no longer a link";
    const std::string written = out == "dangling.json" ? "/real/fresh.json" : "/real/target.json";
    EXPECT_EQ(slurp(dir + written), expected) << "saved through " << out;
  }
  EXPECT_EQ(fs::read_symlink(dir + "/link.json"), "real/target.json");
  EXPECT_EQ(fs::read_symlink(dir + "/chain.json"), "link.json");
  EXPECT_EQ(fs::read_symlink(dir + "/dangling.json"), "real/fresh.json");
  EXPECT_EQ(slurp(dir + "/real/target.json"), "old");  // the dangling link's save left it alone
  struct stat st {};
  ASSERT_EQ(stat((dir + "/real/target.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u) << "the target keeps its permissions";
  EXPECT_EQ(listDir(dir + "/real").find(".tmp."), std::string::npos) << listDir(dir + "/real");
  EXPECT_EQ(listDir(dir).find(".tmp."), std::string::npos) << listDir(dir);
}

TEST(SaveFaults, KilledMidSaveLeavesTheOldFileOrTheNewOneComplete) {
  const std::string dir = freshDir("kill");
  ASSERT_FALSE(dir.empty());
  const std::string oldText = slurp(kSource + "/scenes/oval.json");
  const auto oldScene =
      roadloop::scene::parseScene(oldText, "old", roadloop::scene::InputFormat::Scene);
  spit(dir + "/big.json", bigScene(300000));  // about 12 MB: saving takes a while
  const auto newScene = roadloop::scene::loadScene(dir + "/big.json");

  // One undisturbed run gives the time T a save takes; the kills then land at fractions of T,
  // most of them near the end where the temporary file is written and renamed.
  spit(dir + "/scene.json", oldText);
  const Outcome full = roadloop({"convert", dir + "/big.json", "--out", dir + "/scene.json"}, dir);
  ASSERT_EQ(full.code, 0) << full.err;
  ASSERT_TRUE(temporaries(listDir(dir)).empty());
  const double total = full.seconds;

  int killedWhileWriting = 0, replaced = 0, tries = 0;
  for (const double fraction :
       {0.2, 0.4, 0.6, 0.7, 0.8, 0.85, 0.9, 0.92, 0.94, 0.96, 0.98, 1.0, 1.02, 1.1}) {
    const auto delay = std::chrono::microseconds(static_cast<long>(fraction * total * 1e6));
    spit(dir + "/scene.json", oldText);
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string exe = ROADLOOP_EXE;
      const std::string in = dir + "/big.json", out = dir + "/scene.json";
      execl(exe.c_str(), exe.c_str(), "convert", in.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(delay);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ++tries;

    // Whatever happened, scene.json is complete: the old scene or the new one.
    roadloop::scene::Scene now;
    ASSERT_NO_THROW(now = roadloop::scene::loadScene(dir + "/scene.json"))
        << "after a kill at " << fraction << " T";
    const bool isOld = now == oldScene, isNew = now == newScene;
    EXPECT_TRUE(isOld || isNew) << "after a kill at " << fraction << " T";
    replaced += isNew ? 1 : 0;
    const auto temps = temporaries(listDir(dir));
    if (!temps.empty()) ++killedWhileWriting;
    EXPECT_LE(temps.size(), 1u);
    if (WIFEXITED(status)) {
      EXPECT_TRUE(temps.empty()) << "a finished save left " << temps[0];
    }
    for (const auto& t : temps) fs::remove(dir + "/" + t);
  }
  std::printf("kill mid-save: T = %.3f s, %d tries, %d killed while writing, %d replaced\n", total,
              tries, killedWhileWriting, replaced);
}

}  // namespace
