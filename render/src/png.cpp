// PNG encoding through stb_image_write, whose implementation lives in this file alone, with
// zlib's deflate at level 1 in place of stb's own and no row filter: roadloop's pictures are
// flat colours and thin lines, which LZ77 alone packs as well as stb's default does (files
// ~20 % smaller on large_star) in a quarter of the time (issue 10 item 7).
#include "roadloop/render/offscreen.hpp"

#include <zlib.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace {

/// stb's zlib hook: `data` deflated into a malloc'd zlib stream (stb frees it), null on failure.
unsigned char* deflateFast(const unsigned char* data, int length, int* outLength, int /*quality*/) {
  z_stream z{};
  if (deflateInit(&z, 1) != Z_OK) return nullptr;
  const uLong bound = deflateBound(&z, static_cast<uLong>(length));
  auto* out = static_cast<unsigned char*>(std::malloc(bound));
  if (!out) {
    deflateEnd(&z);
    return nullptr;
  }
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = static_cast<uInt>(length);
  z.next_out = out;
  z.avail_out = static_cast<uInt>(bound);
  const int status = deflate(&z, Z_FINISH);
  *outLength = static_cast<int>(z.total_out);
  deflateEnd(&z);
  if (status != Z_STREAM_END) {
    std::free(out);
    return nullptr;
  }
  return out;
}

}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_ZLIB_COMPRESS deflateFast
#define STBIW_CRC32(buffer, length) crc32(0L, buffer, static_cast<uInt>(length))
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace roadloop::render {

std::string encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4)
    throw std::runtime_error("cannot encode PNG: the image is " + std::to_string(image.width) +
                             "x" + std::to_string(image.height) + " with " +
                             std::to_string(image.rgba.size()) + " bytes");
  // Filter type 0 (none) on every row: stb's per-row choice tries all five, a third of its time.
  static const bool noFilter = (stbi_write_force_png_filter = 0, true);
  (void)noFilter;
  std::string png;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(append, &png, image.width, image.height, 4, image.rgba.data(),
                             image.width * 4) == 0)
    throw std::runtime_error("cannot encode PNG (" + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + ")");
  return png;
}

}  // namespace roadloop::render
