#pragma once
// How both backends shape what a draw list leaves to them: a car's body, rim, windscreen and
// off-road halo, and the stroke of ring and cross markers. The GL shaders are written with
// these numbers and the SVG backend draws with them, so the two pictures agree.

#include "roadloop/render/draw_list.hpp"

namespace roadloop::render::detail {

/// The smallest half length and half width of a car body, in pixels.
inline constexpr float kCarMinHalfLengthPx = 3.0f;
inline constexpr float kCarMinHalfWidthPx = 1.5f;
/// Corner radius of a car body, as a fraction of its smaller half side.
inline constexpr float kCarCornerRadius = 0.3f;
/// The dark rim: a fraction of the smaller half side, kept within [min, max] pixels, and the
/// shade (a factor on the body colour) it has.
inline constexpr float kCarRimFraction = 0.25f;
inline constexpr float kCarRimMinPx = 0.4f;
inline constexpr float kCarRimMaxPx = 1.2f;
inline constexpr float kCarRimShade = 0.35f;
/// The windscreen, in fractions of the half length (from, to: front is +) and half width, and
/// its shade.
inline constexpr float kWindscreenFrom = 0.2f;
inline constexpr float kWindscreenTo = 0.6f;
inline constexpr float kWindscreenHalfWidth = 0.7f;
inline constexpr float kWindscreenShade = 0.45f;
/// An off-road car's halo: its colour out to kHaloEdgePx beyond the body, then kHaloEdgeColor
/// out to kHaloPx.
inline constexpr Color kHaloColor{1.0f, 0.6f, 0.0f, 1.0f};
inline constexpr Color kHaloEdgeColor{0.15f, 0.05f, 0.0f, 1.0f};
inline constexpr float kHaloEdgePx = 4.0f;
inline constexpr float kHaloPx = 5.0f;

/// The stroke of ring and cross markers: a fraction of the radius, at least kMarkerStrokeMinPx.
inline constexpr float kMarkerStrokeFraction = 0.18f;
inline constexpr float kMarkerStrokeMinPx = 2.0f;

}  // namespace roadloop::render::detail
