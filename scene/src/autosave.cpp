#include "roadloop/scene/autosave.hpp"

#include "roadloop/scene/io.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace roadloop::scene {
namespace {

namespace fs = std::filesystem;

std::string sceneFileOf(const Document& doc) {
  return doc.path().empty() ? std::string(kUntitledScene) : doc.path();
}

bool newer(const struct stat& a, const struct stat& b) {
  if (a.st_mtim.tv_sec != b.st_mtim.tv_sec) return a.st_mtim.tv_sec > b.st_mtim.tv_sec;
  return a.st_mtim.tv_nsec > b.st_mtim.tv_nsec;
}

}  // namespace

std::string autosavePath(const std::string& scenePath) {
  const fs::path scene(scenePath.empty() ? std::string(kUntitledScene) : scenePath);
  const std::string name = "." + scene.filename().string() + ".autosave";
  return scene.has_parent_path() ? (scene.parent_path() / name).string() : name;
}

std::optional<std::string> autosaveToOffer(const std::string& scenePath) {
  const std::string autosave = autosavePath(scenePath);
  struct stat a {};
  if (::stat(autosave.c_str(), &a) != 0 || !S_ISREG(a.st_mode)) return std::nullopt;
  struct stat s {};
  const std::string scene = scenePath.empty() ? std::string(kUntitledScene) : scenePath;
  if (::stat(scene.c_str(), &s) != 0 || newer(a, s)) return autosave;
  return std::nullopt;
}

Scene loadAutosave(const std::string& autosave) {
  return loadScene(autosave, InputFormat::Detect);
}

bool Autosaver::tick(const Document& doc, double now) {
  if (!doc.dirty()) {
    if (!written_.empty()) remove(doc);
    pendingSince_.reset();
    return false;
  }
  if (writtenRevision_ == doc.revision()) return false;
  if (!pendingSince_) pendingSince_ = now;
  double due = *pendingSince_ + kSettleSeconds;
  if (lastWrite_) due = std::max(due, *lastWrite_ + kIntervalSeconds);
  if (now < due) return false;
  return write(doc, now);
}

bool Autosaver::writeNow(const Document& doc) {
  if (!doc.dirty() || writtenRevision_ == doc.revision()) return false;
  return write(doc, lastWrite_.value_or(0.0));
}

bool Autosaver::write(const Document& doc, double now) {
  const std::string scene = sceneFileOf(doc);
  const std::string path = autosavePath(doc.path());
  lastWrite_ = now;
  try {
    saveScene(doc.scene(), path, formatFor(scene, doc.scene()));
  } catch (const FileError& e) {
    lastError_ = e.what();
    return false;
  }
  // No more readable than the scene itself (a new file would get 0644 minus the umask).
  struct stat st {};
  if (::stat(scene.c_str(), &st) == 0) {
    std::error_code ignored;
    fs::permissions(path, static_cast<fs::perms>(st.st_mode & 0777), fs::perm_options::replace,
                    ignored);
  }
  lastError_.clear();
  written_ = path;
  writtenRevision_ = doc.revision();
  pendingSince_.reset();
  return true;
}

bool Autosaver::remove(const Document& doc) {
  const std::string path = autosavePath(doc.path());
  std::error_code error;
  const bool removed = fs::remove(path, error);
  if (error) lastError_ = path + ": cannot remove: " + error.message();
  if (!written_.empty() && written_ != path) fs::remove(written_, error);
  written_.clear();
  writtenRevision_.reset();
  pendingSince_.reset();
  return removed;
}

}  // namespace roadloop::scene
