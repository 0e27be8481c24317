#pragma once
// Control loop against smooth preview: distances, areas, perimeters, and whether the
// preview is itself a valid road (smoothing can make a valid loop self-intersect).

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/road.hpp"

namespace roadloop::geometry {

/// The figures of SPEC section 4 `compare`.
struct Comparison {
  int level = 3;
  double hausdorff = 0.0;       ///< symmetric, vertex-to-polyline, over rings paired by index
  double meanDistance = 0.0;    ///< mean distance of preview points to the control polyline
  double areaControl = 0.0;
  double areaPreview = 0.0;
  double perimeterControl = 0.0;
  double perimeterPreview = 0.0;
  bool previewSimple = false;   ///< the preview rings, as a road, pass validate()
};

/// Compares the road with its preview (rings paired by index; sizes as preview() makes them).
Comparison compare(const Road& road, const Preview& preview);

}  // namespace roadloop::geometry
