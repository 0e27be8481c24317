#pragma once
// The OpenGL 3.3 core backend: draws a DrawList with a Camera into the current GL context
// (a GLFW window's, or the headless EGL one of offscreen.hpp). GL is loaded by libepoxy.
// Keeps its buffers between frames; uploading reuses them (no allocation per frame at steady
// state). Triangle batches are uploaded from the list's own arrays (no CPU copy) and
// polylines become mitred quads on the CPU (tessellate.hpp: points under half a pixel apart
// merged first), both culled to what the viewport can show; cars and markers are instanced quads
// shaped in the fragment shader (shapes.hpp has the numbers, which the SVG backend shares). A
// picture can be kept and shown again (keep, drawKept), so a scene that does not change is drawn
// once, not every frame.

#include "roadloop/render/draw_list.hpp"

#include <cstdint>
#include <memory>
#include <span>

namespace roadloop::render {

/// Which kinds of a list's primitives Renderer::draw draws, so a caller can draw one list in
/// parts (the scene's shapes and cars once into a kept picture, its markers every frame over
/// the cars) and still get the picture of drawing it whole.
struct DrawParts {
  bool shapes = true;   ///< triangles and polylines (default on)
  bool cars = true;     ///< car instances (default on)
  bool markers = true;  ///< markers (default on)
  /// Names the list's triangles and polylines: a caller that changes it whenever they change
  /// (the scene layer's version, say) lets later draws skip uploading them. 0 (default): they
  /// are uploaded at every draw. An upload holds only what can reach into the viewport and a
  /// quarter of a viewport round it (a long line seen close up costs its part in view). A draw
  /// whose stamp is not 0 and equals the last stamped draw's, and whose viewport lies within
  /// what that upload held, draws the triangles uploaded then, and its polylines too when the
  /// camera's unitsPerPixel is also the same, without reading the list's. Stamped and
  /// unstamped draws keep separate buffers: drawing other lists unstamped in between changes
  /// nothing.
  std::uint64_t shapesStamp = 0;
  /// With a shapesStamp: the list is the one of the draw stamped `changedSince` but for the
  /// polylines' points named in `changedLines` (a patch's, render::patchMovedVertex), so only
  /// their blocks are measured again (a long line's boxes and lengths, which the cull reads).
  /// 0 (default), or another stamp than the last stamped draw's: everything is measured.
  std::uint64_t changedSince = 0;
  std::span<const LineChange> changedLines;
  /// With changedSince: what changed of the list's one triangle batch (null or not named:
  /// unknown), so only those vertices and triangles are written into the uploaded buffers
  /// (glBufferSubData), while the view stays within the upload and the moved vertices stay on
  /// the same sides of it; else the fill is culled and uploaded again.
  const FillChange* changedFill = nullptr;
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

  /// Draws the list as draw() does (cleared first) into a picture the Renderer keeps, of the
  /// given size, replacing the one kept before; the bound framebuffers stay bound. A zero-sized
  /// viewport keeps nothing. Throws std::runtime_error when GL cannot make the picture's
  /// framebuffer.
  void keep(const DrawList& list, const Camera& camera, int framebufferWidth, int framebufferHeight,
            float pixelScale = 1.0f, DrawParts parts = {});

  /// Copies the kept picture into the bound draw framebuffer, pixel for pixel: one of 8 bits
  /// a channel then holds exactly what keep() drew, as if the list had been drawn into it.
  /// Returns false, copying nothing, when no picture of this size is kept.
  bool drawKept(int framebufferWidth, int framebufferHeight);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadloop::render
