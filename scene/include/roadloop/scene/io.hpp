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

  /// what() is built from the parts: the ":LINE:COL" part only when line > 0, the path part
  /// only when not empty, the file part only when not empty.
  FileError(Kind kind, std::string file, int line, int column, std::string path,
            std::string message);

  Kind kind() const { return kind_; }                ///< read, parse or write
  const std::string& file() const { return file_; }  ///< as given; "<stdin>" for "-"
  int line() const { return line_; }                 ///< 1-based; 0 when unknown
  int column() const { return column_; }             ///< 1-based; 0 when unknown
  const std::string& path() const {
    return path_;
  }  ///< e.g. "cars[2].keyframes[0].speed"; may be empty
  const std::string& message() const { return message_; }  ///< what is wrong

 private:
  Kind kind_;
  std::string file_;
  int line_;
  int column_;
  std::string path_;
  std::string message_;
};

/// What parseScene reads the text as.
enum class InputFormat {
  Scene,    ///< scene v1 JSON
  GeoJson,  ///< a GeoJSON Polygon, a Feature holding one, or a FeatureCollection of one such
  Detect,   ///< GeoJSON when the root object has "type" and no "format", else scene v1
};

/// Parses scene text; `name` is the file name used in errors. Scene v1 as SPEC section 2;
/// GeoJSON: ring 0 is the loop, further rings holes, a closing point equal to the first is
/// dropped (an unclosed ring is taken as it is), coordinates beyond x, y are ignored; cars and
/// settings come from the `roadloop` member of the Feature (or of a bare Polygon) and its
/// `corners` become the road's; every other member is kept in Scene::geojson, which makes the
/// scene save as GeoJSON again. A leading UTF-8 BOM is skipped. Errors carry LINE:COL (COL
/// counts code points, 1-based) and the JSON path. Throws FileError(Parse) on the first defect.
Scene parseScene(std::string_view text, std::string_view name, InputFormat format);

/// Reads a scene file ("-" reads standard input, as a scene unless it looks like GeoJSON;
/// errors then name "<stdin>"); a name ending in ".geojson" (any case) is read as GeoJSON.
/// Throws FileError(Read) `FILE: cannot read: REASON` when the file cannot be read, else as
/// parseScene.
Scene loadScene(const std::string& path);

/// Same, reading the text as `format` whatever the name (the viewer's autosave, whose name
/// does not say its format, is read with InputFormat::Detect).
Scene loadScene(const std::string& path, InputFormat format);

/// The scene as scene v1 JSON text: known keys in a stable order, then unknown keys as read
/// (an unknown key spelled like a known one is not written); 2-space indentation, one ring
/// point or keyframe per line, numbers in the shortest form that reads back exactly, a final
/// newline. "cars" is always written; "holes", "settings" and optional car fields only when
/// present. A scene read from GeoJSON is written as scene v1 too (its cars, settings and
/// corners in their scene v1 places; the GeoJSON members are dropped). Throws FileError(Write)
/// without a file name for a non-finite number or a string that is not UTF-8 (neither can be
/// written as JSON).
std::string serializeScene(const Scene& scene);

/// The scene as GeoJSON text in the shape Scene::geojson keeps (a Feature with empty
/// properties when the scene was not read from GeoJSON): the other members in their order,
/// `bbox` recomputed where there was one, the road as the Polygon with each ring's first
/// position repeated at its end, and cars, settings and corners in the `roadloop` member.
/// Same layout and failures as serializeScene.
std::string serializeGeoJson(const Scene& scene);

/// True when `path` ends in ".geojson", any case: such a file is read and written as GeoJSON.
bool isGeoJsonPath(std::string_view path);

/// A scene file format.
enum class SaveFormat { SceneV1, GeoJson };

/// The format a save to `path` keeps, so that loadScene(path) reads back what it wrote:
/// GeoJSON for a name ending in ".geojson" (any case), scene v1 for any other name, and for
/// "-" (standard output) the scene's own (GeoJSON when it was read from GeoJSON).
SaveFormat formatFor(const std::string& path, const Scene& scene);

/// Saves atomically: temporary file `.NAME.tmp.XXXXXX` in the same folder, fsync, rename over
/// the target (the file a symlink points to, even a dangling one, keeping the link), fsync the
/// folder. The file keeps its permissions (a new one gets 0644 minus the umask). "-" writes to
/// standard output instead (not atomic). On failure the old file is intact, the temporary
/// file removed, and FileError(Write) `FILE: cannot write: REASON` thrown.
/// `format` defaults to formatFor(path, scene): saving never changes a file's format.
void saveScene(const Scene& scene, const std::string& path);
/// Same, in the format given (the viewer's autosave keeps the scene file's format under
/// another name; `roadloop convert` writes scene v1).
void saveScene(const Scene& scene, const std::string& path, SaveFormat format);

/// Writes arbitrary bytes with the same atomic protocol as saveScene (used for OBJ, SVG, PNG).
void saveFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace roadloop::scene
