#pragma once
// The viewer's autosave (SPEC section 10): `.NAME.autosave` beside the scene file, written in
// the scene's own format within 10 s of an unsaved change and not more often than every 10 s,
// removed when the document is saved (or clean again), and offered, never applied silently,
// when a scene is opened. Pure file logic: the clock is the caller's, no window here.

#include "roadloop/scene/document.hpp"
#include "roadloop/scene/scene.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace roadloop::scene {

/// The file name the viewer saves an untitled document to (in the current folder).
inline constexpr const char* kUntitledScene = "roadloop-untitled.json";

/// `DIR/.NAME.autosave` for the scene file `DIR/NAME`; for an empty path, the untitled
/// scene's (`.roadloop-untitled.json.autosave` in the current folder).
std::string autosavePath(const std::string& scenePath);

/// The autosave of `scenePath` when one exists that is newer than the file (or the file is
/// gone): the one to offer on opening. Never throws.
std::optional<std::string> autosaveToOffer(const std::string& scenePath);

/// Reads an autosave: its format is the scene file's, whatever its name says (Detect).
/// Throws FileError as loadScene does.
Scene loadAutosave(const std::string& autosave);

/// Keeps one document's autosave current. Call tick() often (every frame, or at least every
/// second); it writes, when the document has unsaved changes not yet in the autosave, at
/// max(first such change + kSettleSeconds, last write + kIntervalSeconds), and removes the
/// autosave it wrote once the document is clean.
class Autosaver {
 public:
  /// Seconds between two writes at least (SPEC: not more often than every 10 s).
  static constexpr double kIntervalSeconds = 10.0;
  /// Changes in a burst (a drag) are let settle this long before the first write.
  static constexpr double kSettleSeconds = 2.0;

  /// Writes, removes or does nothing, as the class comment says; `now` in seconds on any
  /// monotonic clock. True when it wrote. A failed write is reported in lastError() and tried
  /// again kIntervalSeconds later; tick never throws but std::bad_alloc.
  bool tick(const Document& doc, double now);
  /// Writes the autosave now when the document has unsaved changes (a signal stops the
  /// viewer). True when it wrote; never throws but std::bad_alloc.
  bool writeNow(const Document& doc);
  /// Removes the document's autosave (saved, quit, discarded); true when one was removed.
  bool remove(const Document& doc);
  /// The last failure to write or remove, or empty.
  const std::string& lastError() const { return lastError_; }
  /// The file the last write went to, or empty.
  const std::string& written() const { return written_; }

 private:
  bool write(const Document& doc, double now);

  std::optional<std::uint64_t> writtenRevision_;  // the document revision in the autosave
  std::optional<double> pendingSince_;            // first unsaved change not in it
  std::optional<double> lastWrite_;
  std::string written_;
  std::string lastError_;
};

}  // namespace roadloop::scene
