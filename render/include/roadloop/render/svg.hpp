#pragma once
// The SVG backend: a DrawList seen through a Camera as an SVG document, the picture the GL
// backend draws into a viewport of the same size (the same mapping, colours, widths, dashes
// and shapes). Vector output: strokes and paths instead of the GL backend's quads. No GL.

#include "roadloop/render/draw_list.hpp"

#include <string>

namespace roadloop::render {

/// What the SVG adds to the draw list.
struct SvgOptions {
  std::string title;  ///< a line of text at the top left (default none)
  Color titleColor{0.133f, 0.133f, 0.133f, 1.0f};  ///< default #222222
};

/// The SVG document (UTF-8) of `list` seen through `camera` in a viewport of width x height
/// logical pixels, one SVG unit per pixel, +y of the world up. Back to front as the GL backend
/// draws: triangles, polylines, cars, markers, then the title; each run of primitives of one
/// kind and Part is a group named after it (id "road", "control", "preview", "problems", ...).
/// Non-finite primitives are skipped, a camera whose unitsPerPixel is not positive and finite
/// draws the background alone, and sizes below 1 count as 1. Never throws except
/// std::bad_alloc.
std::string drawListToSvg(const DrawList& list, const Camera& camera, int width, int height,
                          const SvgOptions& options = {});

}  // namespace roadloop::render
