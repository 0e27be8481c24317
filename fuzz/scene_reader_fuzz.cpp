// Scene reader harness: byte 0 picks the format (scene v1, GeoJSON, detect), the rest is the
// text. Any input either loads or throws one FileError(Parse) with a one-line message; a loaded
// scene serializes in its own format (scene v1 or GeoJSON), re-parses to an equal scene, and
// serializes again to the same text; a GeoJSON scene also converts to an equal scene v1. The
// text streamed from a file (loadScene's way, in reads as short as a byte) gives the same scene
// or the same message.
#include "fuzz_util.hpp"

#include "../scene/src/scene_read.hpp"
#include "roadloop/scene/io.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <optional>
#include <string>
#include <string_view>

namespace {

/// The text streamed from a file in memory with reads of `chunk` bytes and `slack` bytes of
/// slack: the scene, or the message.
std::optional<roadloop::scene::Scene> streamed(std::string_view text,
                                               roadloop::scene::InputFormat format,
                                               std::size_t chunk, std::size_t slack,
                                               std::string& error) {
  const int fd = ::memfd_create("fuzz", MFD_CLOEXEC);
  ROADLOOP_FUZZ_CHECK(fd >= 0);
  ROADLOOP_FUZZ_CHECK(::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
  ROADLOOP_FUZZ_CHECK(::lseek(fd, 0, SEEK_SET) == 0);
  std::optional<roadloop::scene::Scene> scene;
  try {
    scene = roadloop::scene::detail::loadStreamed(fd, text.size(), "fuzz.json", format,
                                                  {chunk, slack, 4096});
  } catch (const roadloop::scene::FileError& e) {
    error = e.what();
  }
  ::close(fd);
  return scene;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using roadloop::scene::FileError;
  using roadloop::scene::InputFormat;
  if (size == 0) return 0;
  constexpr InputFormat kFormats[] = {InputFormat::Scene, InputFormat::GeoJson,
                                      InputFormat::Detect};
  const InputFormat format = kFormats[data[0] % 3];
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);

  std::string streamError;
  const std::optional<roadloop::scene::Scene> stream =
      streamed(text, format, 1 + data[0] / 3 % 16, data[0] / 48 * 8, streamError);
  roadloop::scene::Scene scene;
  try {
    scene = roadloop::scene::parseScene(text, "fuzz.json", format);
  } catch (const FileError& e) {
    ROADLOOP_FUZZ_CHECK(e.kind() == FileError::Kind::Parse);
    const std::string_view what = e.what();
    ROADLOOP_FUZZ_CHECK(what.rfind("fuzz.json", 0) == 0);
    ROADLOOP_FUZZ_CHECK(what.find('\n') == std::string_view::npos);
    ROADLOOP_FUZZ_CHECK(what.find('\r') == std::string_view::npos);
    ROADLOOP_FUZZ_CHECK(!stream && streamError == what);
    return 0;
  }
  ROADLOOP_FUZZ_CHECK(stream && *stream == scene);

  // A loaded scene holds only finite numbers and UTF-8 strings: serializing cannot fail. It is
  // written in its own format (GeoJSON read saves as GeoJSON) and reads back equal.
  const bool geojson = scene.geojson.has_value();
  const std::string saved =
      geojson ? roadloop::scene::serializeGeoJson(scene) : roadloop::scene::serializeScene(scene);
  roadloop::scene::Scene again;
  bool reparsed = false;
  try {
    again = roadloop::scene::parseScene(saved, "round-trip.json",
                                        geojson ? InputFormat::GeoJson : InputFormat::Scene);
    reparsed = true;
  } catch (const FileError& e) {
    std::fprintf(stderr, "re-parse failed: %s\n%s\n", e.what(), saved.c_str());
  }
  ROADLOOP_FUZZ_CHECK(reparsed);
  ROADLOOP_FUZZ_CHECK(again == scene);
  ROADLOOP_FUZZ_CHECK((geojson ? roadloop::scene::serializeGeoJson(again)
                               : roadloop::scene::serializeScene(again)) == saved);
  if (geojson) {
    // convert: the same road, cars and settings as scene v1.
    const roadloop::scene::Scene v1 = roadloop::scene::parseScene(
        roadloop::scene::serializeScene(scene), "convert.json", InputFormat::Scene);
    ROADLOOP_FUZZ_CHECK(v1.road == scene.road && v1.cars == scene.cars &&
                        v1.settings == scene.settings && v1.roadExtra == scene.roadExtra);
  }
  return 0;
}
