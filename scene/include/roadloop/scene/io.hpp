#pragma once
// Reading and writing scene files: JSON scene v1 and GeoJSON Polygon input (SPEC section 2).
// The reader is hardened (depth limit, duplicate keys, UTF-8, number range) and reports the
// first defect with its place; saving is atomic and keeps symlinks and permissions.

#include "roadloop/scene/scene.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

namespace roadloop::scene {

/// The one exception type of the I/O boundary. what() is the SPEC line without the
/// "roadloop: " prefix: `FILE[:LINE:COL]: JSON.PATH: what is wrong`.
class FileError : public std::runtime_error {
 public:
  /// What went wrong with reading or parsing (exit code 2) or writing (exit code 3).
  enum class Kind { Read, Parse, Write };

  FileError(Kind kind, std::string file, int line, int column, std::string path,
            std::string message);

  Kind kind() const { return kind_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based; 0 when unknown
  int column() const { return column_; }  ///< 1-based; 0 when unknown
  const std::string& path() const { return path_; }  ///< e.g. "cars[2].keyframes[0].speed"; may be empty
  const std::string& message() const { return message_; }

 private:
  Kind kind_;
  std::string file_;
  int line_;
  int column_;
  std::string path_;
  std::string message_;
};

/// Parses scene text. `name` is the file name used in errors; text is a GeoJSON Polygon
/// (or a Feature holding one) when `geojson` is true, else a scene v1. Throws FileError.
Scene parseScene(std::string_view text, std::string_view name, bool geojson);

/// Reads a scene file ("-" reads standard input, as a scene unless it looks like GeoJSON);
/// a name ending in ".geojson" is read as GeoJSON. Throws FileError.
Scene loadScene(const std::string& path);

/// The scene as scene v1 JSON text: known keys in a stable order, then unknown keys as read.
std::string serializeScene(const Scene& scene);

/// Saves atomically: temporary file in the same folder, fsync, rename over the target (the
/// file a symlink points to, keeping the link and the file's permissions), fsync the folder.
/// On failure the old file is intact, the temporary file removed, and FileError(Write) thrown.
void saveScene(const Scene& scene, const std::string& path);

/// Writes arbitrary bytes with the same atomic protocol as saveScene (used for OBJ, SVG, PNG).
void saveFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace roadloop::scene
