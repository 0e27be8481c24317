// Atomic saving: content replaced whole, permissions kept, symlinks followed and kept, and
// every failure leaving the old file intact with no temporary file behind.

#include "roadloop/scene/io.hpp"

#include "support/files.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

using roadloop::test::dataPath;
using roadloop::test::readFile;
using roadloop::test::writeFile;

namespace fs = std::filesystem;

mode_t modeOf(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return st.st_mode & 07777;
}

/// A fresh folder under /tmp per test, removed afterwards.
class SaveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/roadloop-save-test-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    scene_ = loadScene(dataPath("full_scene.json"));
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ignored);
    fs::remove_all(dir_, ignored);
  }
  std::string path(std::string_view name) const { return dir_ + "/" + std::string(name); }
  /// Names in a folder, sorted: shows any temporary file left behind.
  std::vector<std::string> entries(const std::string& folder = {}) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(folder.empty() ? dir_ : folder)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  /// The FileError saving `bytes` to `target` throws.
  FileError saveError(const std::string& target, std::string_view bytes = "new") {
    try {
      saveFileAtomically(target, bytes);
    } catch (const FileError& e) {
      return e;
    }
    ADD_FAILURE() << "no FileError saving " << target;
    return FileError(FileError::Kind::Parse, "", 0, 0, "", "");
  }

  std::string dir_;
  Scene scene_;
};

using Names = std::vector<std::string>;

TEST_F(SaveTest, CreatesAndReplacesContent) {
  const std::string file = path("scene.json");
  saveScene(scene_, file);
  EXPECT_EQ(loadScene(file), scene_);
  EXPECT_EQ(readFile(file), serializeScene(scene_));
  EXPECT_EQ(
      modeOf(file), 0644 & ~[] {
        const mode_t m = ::umask(0);
        ::umask(m);
        return m;
      }());

  Scene smaller = loadScene(dataPath("minimal.json"));
  saveScene(smaller, file);
  EXPECT_EQ(loadScene(file), smaller);
  EXPECT_EQ(entries(), Names{"scene.json"});
}

TEST_F(SaveTest, WritesArbitraryBytesExactly) {
  const std::string file = path("blob.bin");
  std::string bytes(3 << 20, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7919 % 251);
  saveFileAtomically(file, bytes);
  EXPECT_EQ(readFile(file), bytes);
  saveFileAtomically(file, "");
  EXPECT_EQ(readFile(file), "");
  EXPECT_EQ(entries(), Names{"blob.bin"});
}

TEST_F(SaveTest, KeepsPermissions) {
  const std::string file = path("private.json");
  writeFile(file, "old");
  ASSERT_EQ(::chmod(file.c_str(), 0600), 0);
  saveScene(scene_, file);
  EXPECT_EQ(modeOf(file), 0600u);
  ASSERT_EQ(::chmod(file.c_str(), 0751), 0);
  saveScene(scene_, file);
  EXPECT_EQ(modeOf(file), 0751u);
  EXPECT_EQ(loadScene(file), scene_);
}

TEST_F(SaveTest, NewFileHonoursTheUmask) {
  const mode_t old = ::umask(077);
  saveFileAtomically(path("a.txt"), "a");
  ::umask(old);
  EXPECT_EQ(modeOf(path("a.txt")), 0600u);
}

TEST_F(SaveTest, ThroughAbsoluteSymlinkKeepsTheLink) {
  const std::string target = path("real.json");
  const std::string link = path("link.json");
  writeFile(target, "old");
  ASSERT_EQ(::chmod(target.c_str(), 0640), 0);
  fs::create_symlink(target, link);
  saveScene(scene_, link);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), target);
  EXPECT_EQ(loadScene(target), scene_);
  EXPECT_EQ(modeOf(target), 0640u);
  EXPECT_EQ((Names{"link.json", "real.json"}), entries());
}

TEST_F(SaveTest, ThroughRelativeSymlinkInAnotherFolder) {
  fs::create_directories(path("data"));
  fs::create_directories(path("links/deeper"));
  writeFile(path("data/real.json"), "old");
  // Relative to the link's own folder, not to the working directory.
  fs::create_symlink("../../data/real.json", path("links/deeper/link.json"));
  saveScene(scene_, path("links/deeper/link.json"));
  EXPECT_TRUE(fs::is_symlink(path("links/deeper/link.json")));
  EXPECT_EQ(loadScene(path("data/real.json")), scene_);
  EXPECT_EQ(entries(path("data")), Names{"real.json"});
  EXPECT_EQ(entries(path("links/deeper")), Names{"link.json"});
}

TEST_F(SaveTest, ThroughChainOfSymlinks) {
  writeFile(path("real.json"), "old");
  fs::create_symlink("real.json", path("one"));
  fs::create_symlink("one", path("two"));
  saveFileAtomically(path("two"), "new");
  EXPECT_EQ(readFile(path("real.json")), "new");
  EXPECT_TRUE(fs::is_symlink(path("one")));
  EXPECT_TRUE(fs::is_symlink(path("two")));
}

TEST_F(SaveTest, DanglingSymlinkCreatesItsTarget) {
  fs::create_directories(path("out"));
  fs::create_symlink("out/new.json", path("link.json"));
  saveScene(scene_, path("link.json"));
  EXPECT_TRUE(fs::is_symlink(path("link.json")));
  EXPECT_EQ(loadScene(path("out/new.json")), scene_);
  EXPECT_EQ(entries(path("out")), Names{"new.json"});
}

TEST_F(SaveTest, SymlinkLoopFails) {
  fs::create_symlink("b", path("a"));
  fs::create_symlink("a", path("b"));
  const FileError e = saveError(path("a"));
  EXPECT_EQ(e.kind(), FileError::Kind::Write);
  EXPECT_EQ(std::string(e.what()), path("a") + ": cannot write: Too many levels of symbolic links");
  EXPECT_EQ((Names{"a", "b"}), entries());
}

TEST_F(SaveTest, MissingFolderFailsWithoutLeftovers) {
  const std::string file = path("missing/scene.json");
  try {
    saveScene(scene_, file);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.kind(), FileError::Kind::Write);
    EXPECT_EQ(std::string(e.what()), file + ": cannot write: No such file or directory");
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(SaveTest, OverADirectoryFailsCleanly) {
  fs::create_directories(path("taken"));
  writeFile(path("taken/inside"), "x");
  const FileError e = saveError(path("taken"));
  EXPECT_EQ(e.kind(), FileError::Kind::Write);
  EXPECT_EQ(std::string(e.what()), path("taken") + ": cannot write: Is a directory");
  EXPECT_EQ(entries(), Names{"taken"});
  EXPECT_EQ(entries(path("taken")), Names{"inside"});
  // A trailing slash names the folder too.
  EXPECT_EQ(saveError(path("taken") + "/").kind(), FileError::Kind::Write);
  EXPECT_EQ(entries(), Names{"taken"});
}

TEST_F(SaveTest, OverADeviceIsRefused) {
  const FileError e = saveError("/dev/null");
  EXPECT_NE(e.message().find("not a regular file"), std::string::npos) << e.what();
}

// Root writes into read-only folders, so as root the save runs in a child as nobody, who owns
// the folder and the file as a user owns theirs (CI runs as root).
TEST_F(SaveTest, ReadOnlyFolderFailsAndKeepsTheOldFile) {
  const std::string file = path("scene.json");
  writeFile(file, "old");
  ASSERT_EQ(::chmod(dir_.c_str(), 0555), 0);
  const test::Unprivileged r = test::runUnprivileged({dir_, file}, [&]() -> std::string {
    // The file must be reachable: the save has to fail at writing, not at finding it.
    if (readFile(file) != "old") return "cannot read " + file + " before saving";
    try {
      saveFileAtomically(file, "new");
    } catch (const FileError& e) {
      return std::string(e.kind() == FileError::Kind::Write ? "" : "(not a write error) ") +
             e.what();
    }
    return "no FileError";
  });
  ASSERT_EQ(::chmod(dir_.c_str(), 0755), 0);
  if (!r.ran) ROADLOOP_SKIP_OR_FAIL_IN_CI("cannot drop root's privileges: " + r.why);
  EXPECT_EQ(r.result, file + ": cannot write: Permission denied");
  EXPECT_EQ(readFile(file), "old");
  EXPECT_EQ(entries(), Names{"scene.json"});
}

// A write that fails half way (here: the file size limit, as a full disk would) must leave
// the old file whole and remove the temporary file. Run in a child: the limit is per process.
TEST_F(SaveTest, FailedWriteLeavesOldFileIntactAndNoTemporary) {
  const std::string file = path("scene.json");
  writeFile(file, "old content");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit limit {};
    limit.rlim_cur = limit.rlim_max = 4096;
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
    try {
      saveFileAtomically(file, std::string(1 << 20, 'x'));
    } catch (const FileError& e) {
      const std::string expected = file + ": cannot write: File too large";
      ::_exit(e.kind() == FileError::Kind::Write && expected == e.what() ? 0 : 11);
    }
    ::_exit(12);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(readFile(file), "old content");
  EXPECT_EQ(entries(), Names{"scene.json"});
}

TEST_F(SaveTest, UnwritableSceneLeavesTheFileAlone) {
  const std::string file = path("scene.json");
  writeFile(file, "old");
  scene_.road.rings[0][1].x = std::numeric_limits<double>::infinity();
  try {
    saveScene(scene_, file);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.kind(), FileError::Kind::Write);
    EXPECT_EQ(std::string(e.what()), file + ": road.loop[1][0]: cannot write: not a finite number");
  }
  EXPECT_EQ(readFile(file), "old");
  EXPECT_EQ(entries(), Names{"scene.json"});
}

TEST_F(SaveTest, DotFileAndRelativePath) {
  const std::string cwd = fs::current_path();
  fs::current_path(dir_);
  saveFileAtomically(".hidden", "h");
  saveFileAtomically("plain", "p");
  fs::current_path(cwd);
  EXPECT_EQ(readFile(path(".hidden")), "h");
  EXPECT_EQ(readFile(path("plain")), "p");
  EXPECT_EQ((Names{".hidden", "plain"}), entries());
}

}  // namespace
}  // namespace roadloop::scene
