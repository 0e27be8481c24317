#pragma once
// Headless rendering: an EGL surfaceless context (EGL_PLATFORM_SURFACELESS_MESA, no display
// needed) with a framebuffer object, read back as RGBA pixels and written as PNG.

#include "roadloop/render/draw_list.hpp"
#include "roadloop/render/renderer.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace roadloop::render {

/// An RGBA8 image, rows top to bottom.
struct Image {
  int width = 0;                   ///< pixels
  int height = 0;                  ///< pixels
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes
};

/// An offscreen GL 3.3 core context of a fixed size with its own Renderer. Several may live
/// at once; render() makes its context current on the calling thread and leaves it so.
class OffscreenContext {
 public:
  /// Creates the EGL surfaceless context and a width x height RGBA8 framebuffer. Throws
  /// std::runtime_error "cannot render: ..." naming the EGL/GL step that failed (no surfaceless
  /// platform, no GL 3.3 core context, a size that is not positive or above the GL limit,
  /// incomplete framebuffer, shader errors).
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// Makes the context current, draws one frame and reads it back (row 0 the top one); `parts`
  /// as Renderer::draw's. Throws std::runtime_error when EGL cannot make the context current
  /// or GL reports an error.
  Image render(const DrawList& list, const Camera& camera, DrawParts parts = {});

  /// Draws `scene`'s triangles, polylines and cars over its background into a kept picture
  /// and keeps a copy of its markers and the camera, for renderOver: a frame sequence whose
  /// scene layer (buildDrawList with Layers::Scene) does not change draws it once. Replaces
  /// what was kept. `shapesStamp`, `changedSince`, `changedLines`, `changedFill` as DrawParts' (the
  /// viewer's scene layer version and its last patch): a scene kept again with the same stamp
  /// reuses the shapes uploaded then. Throws as render().
  void keepScene(const DrawList& scene, const Camera& camera, std::uint64_t shapesStamp = 0,
                 std::uint64_t changedSince = 0, std::span<const LineChange> changedLines = {},
                 const FillChange* changedFill = nullptr);

  /// One frame over the kept scene, read back as by render(): the kept picture, then
  /// `overlay`'s triangles, polylines and cars, then the kept markers, then `overlay`'s,
  /// seen through the kept camera. For the Layers::Cars list of the same document and options
  /// this is, pixel for pixel, render() of the Layers::All list. Without keepScene, render()
  /// of `overlay` with a default Camera. Throws as render().
  Image renderOver(const DrawList& overlay);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The image as PNG bytes (stb_image_write, RGBA). Throws std::runtime_error when the image's
/// size and bytes disagree or encoding fails.
std::string encodePng(const Image& image);

}  // namespace roadloop::render
