#pragma once
// Control loop against smooth preview: distances, areas, perimeters, and whether the
// preview is itself a valid road (smoothing can make a valid loop self-intersect).
// Distances are exact point-to-polyline distances found with a spatial index, not sampled.

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/road.hpp"

namespace roadloop::geometry {

/// The figures of SPEC section 4 `compare`; lengths in the road's units, areas in units².
struct Comparison {
  int level = 3;                  ///< the preview's level (default 3)
  double hausdorff = 0.0;         ///< symmetric, vertex-to-closed-polyline, rings paired by index
  double meanDistance = 0.0;      ///< mean distance of preview points to their control polyline
  double areaControl = 0.0;       ///< |loop| - sum |holes| of the road
  double areaPreview = 0.0;       ///< the same for the preview rings as a road
  double perimeterControl = 0.0;  ///< over all rings of the road
  double perimeterPreview = 0.0;  ///< over all preview rings
  bool previewSimple = false;     ///< the preview rings, as a road, pass validate()

  bool operator==(const Comparison&) const = default;
};

/// Compares the road with its preview, rings paired by index. Any preview rings work; those
/// preview() makes are fastest. O((n + m) log(n + m)) for n control and m preview points, plus
/// validate(). Throws std::invalid_argument when the ring counts differ or a ring is empty.
Comparison compare(const Road& road, const Preview& preview);

}  // namespace roadloop::geometry
