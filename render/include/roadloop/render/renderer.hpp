#pragma once
// The OpenGL 3.3 core backend: draws a DrawList with a Camera into the current GL context
// (a GLFW window's, or the headless EGL one of offscreen.hpp). GL is loaded by libepoxy.
// Keeps its buffers between frames; uploading reuses them (no allocation per frame at steady
// state). Polylines become mitred quads on the CPU (tessellate.hpp: points under half a pixel
// apart merged first); cars and markers are instanced quads shaped in the fragment shader
// (shapes.hpp has the numbers, which the SVG backend shares).

#include "roadloop/render/draw_list.hpp"

#include <memory>

namespace roadloop::render {

/// Which kinds of a list's primitives Renderer::draw draws, so a caller can draw one list in
/// parts (the scene's shapes and cars once into a kept picture, its markers every frame over
/// the cars) and still get the picture of drawing it whole.
struct DrawParts {
  bool shapes = true;   ///< triangles and polylines (default on)
  bool cars = true;     ///< car instances (default on)
  bool markers = true;  ///< markers (default on)
};

/// Draws draw lists. Create and use it only while a GL 3.3+ core context is current.
class Renderer {
 public:
  /// Compiles the shaders. Throws std::runtime_error with the GL log when they fail.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Clears the framebuffer-sized viewport (pixels) to the list's background and draws the list
  /// seen through the camera, with alpha blending. `pixelScale` is framebuffer pixels per
  /// logical pixel (2 on a HiDPI window): the camera's unitsPerPixel, widthPx and sizePx are
  /// in logical pixels. Non-finite primitives are skipped; a zero-sized viewport draws nothing.
  /// Changes GL state (viewport, blending, bound program and VAO); never throws except
  /// std::bad_alloc. With `clear` false the list is drawn over what the framebuffer holds (a
  /// second layer, e.g. the posed cars over the scene). `parts` leaves kinds of primitives
  /// out; the rest are drawn exactly as when all are.
  void draw(const DrawList& list, const Camera& camera, int framebufferWidth, int framebufferHeight,
            float pixelScale = 1.0f, bool clear = true, DrawParts parts = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadloop::render
