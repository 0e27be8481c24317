// Atomic saving (SPEC section 2): temporary file in the target's folder, write all, fsync,
// keep the old file's permissions, rename over the target, fsync the folder. Any failure
// before the rename removes the temporary file and leaves the old file as it was.

#include "roadloop/scene/io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>

namespace roadloop::scene {
namespace {

[[noreturn]] void failWrite(const std::string& path, const std::string& reason) {
  throw FileError(FileError::Kind::Write, path, 0, 0, "", "cannot write: " + reason);
}

[[noreturn]] void failWrite(const std::string& path, int error) {
  failWrite(path, std::strerror(error));
}

std::string dirName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// The file `path` finally names after following symlinks (relative targets are relative to
/// the link's folder). A dangling link gives its target, which the save then creates.
std::string resolveLinks(const std::string& path) {
  std::string p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (hops >= 40) failWrite(path, ELOOP);
    std::string target(256, '\0');
    for (;;) {
      const ssize_t n = ::readlink(p.c_str(), target.data(), target.size());
      if (n < 0) failWrite(path, errno);
      if (static_cast<std::size_t>(n) < target.size()) {
        target.resize(static_cast<std::size_t>(n));
        break;
      }
      target.resize(target.size() * 2);
    }
    p = !target.empty() && target[0] == '/' ? target : dirName(p) + "/" + target;
  }
}

/// Creates `DIR/.BASE.tmp.XXXXXX` exclusively (mode 0644 minus the umask); -1 with errno set
/// on failure.
int createTemporary(const std::string& dir, const std::string& base, std::string& tmpPath) {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t seed =
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
      (static_cast<std::uint64_t>(::getpid()) << 32);
  constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  for (int attempt = 0; attempt < 100; ++attempt) {
    // splitmix64: distinct names for concurrent savers and retries.
    std::uint64_t z = (seed += 0x9E3779B97F4A7C15ULL + counter.fetch_add(1));
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    std::string suffix(6, 'x');
    for (char& c : suffix) {
      c = kAlphabet[z % 62];
      z /= 62;
    }
    tmpPath = dir + "/." + base + ".tmp." + suffix;
    const int fd = ::open(tmpPath.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

/// Writes all bytes, resuming after partial writes and EINTR; false with errno set on failure.
bool writeAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const std::size_t chunk = std::min<std::size_t>(bytes.size(), std::size_t{1} << 30);
    const ssize_t n = ::write(fd, bytes.data(), chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

int fsyncRetrying(int fd) {
  int rc = 0;
  do {
    rc = ::fsync(fd);
  } while (rc != 0 && errno == EINTR);
  return rc;
}

}  // namespace

void saveFileAtomically(const std::string& path, std::string_view bytes) {
  if (path == "-") {
    if (!writeAll(STDOUT_FILENO, bytes)) failWrite("<stdout>", errno);
    return;
  }
  if (path.empty()) failWrite(path, ENOENT);
  const std::string target = resolveLinks(path);
  struct stat old {};
  const bool exists = ::stat(target.c_str(), &old) == 0;
  if (exists && S_ISDIR(old.st_mode)) failWrite(path, EISDIR);
  if (exists && !S_ISREG(old.st_mode)) failWrite(path, "not a regular file");

  const std::string dir = dirName(target);
  std::string tmp;
  int fd = createTemporary(dir, baseName(target), tmp);
  if (fd < 0) failWrite(path, errno);
  auto abandon = [&](int error) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    failWrite(path, error);
  };
  if (!writeAll(fd, bytes)) abandon(errno);
  if (exists) {
    // Owner first (best effort: only root may give a file away), then the mode, which a
    // change of owner may have cleared bits of.
    if (old.st_uid != ::geteuid() || old.st_gid != ::getegid()) {
      [[maybe_unused]] const int ignored = ::fchown(fd, old.st_uid, old.st_gid);
    }
    if (::fchmod(fd, old.st_mode & 07777) != 0) abandon(errno);
  }
  if (fsyncRetrying(fd) != 0) abandon(errno);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon(errno);
  if (::rename(tmp.c_str(), target.c_str()) != 0) abandon(errno);

  // Makes the rename itself durable; file systems that cannot sync a folder say EINVAL.
  const int dirFd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dirFd >= 0) {
    const int rc = fsyncRetrying(dirFd);
    const int error = errno;
    ::close(dirFd);
    if (rc != 0 && error != EINVAL) {
      failWrite(path, std::string(std::strerror(error)) +
                          " (syncing the folder; the file was replaced but may not be durable)");
    }
  }
}

SaveFormat formatFor(const std::string& path, const Scene& scene) {
  if (path == "-") return scene.geojson ? SaveFormat::GeoJson : SaveFormat::SceneV1;
  return isGeoJsonPath(path) ? SaveFormat::GeoJson : SaveFormat::SceneV1;
}

void saveScene(const Scene& scene, const std::string& path) {
  saveScene(scene, path, formatFor(path, scene));
}

void saveScene(const Scene& scene, const std::string& path, SaveFormat format) {
  const bool geojson = format == SaveFormat::GeoJson;
  std::string text;
  try {
    text = geojson ? serializeGeoJson(scene) : serializeScene(scene);
  } catch (const FileError& e) {
    throw FileError(FileError::Kind::Write, path == "-" ? "<stdout>" : path, 0, 0, e.path(),
                    e.message());
  }
  saveFileAtomically(path, text);
}

}  // namespace roadloop::scene
