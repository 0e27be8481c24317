#pragma once
// Files for the tests: the fixtures under tests/data (ROADLOOP_TEST_DATA), whole-file reads and
// writes, and a fresh folder under /tmp removed when the test ends.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <system_error>

namespace roadloop::test {

/// tests/data/scene/NAME.
inline std::string dataPath(std::string_view name) {
  return std::string(ROADLOOP_TEST_DATA) + "/scene/" + std::string(name);
}

/// The whole file as bytes ("" when it cannot be opened).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Replaces the file with `bytes`.
inline void writeFile(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A fresh folder /tmp/roadloop-STEM-XXXXXX, removed (with what is in it) by the destructor.
class TempDir {
 public:
  explicit TempDir(std::string_view stem = "test") {
    std::string pattern = "/tmp/roadloop-" + std::string(stem) + "-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    dir_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(std::string_view name) const { return dir_ + "/" + std::string(name); }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

}  // namespace roadloop::test
