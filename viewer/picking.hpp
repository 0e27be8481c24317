#pragma once
// What is under the cursor: road vertices, edge middles, cars, keyframes and heading handles,
// all measured in framebuffer pixels through the camera. Pure (no GL, no window).

#include "roadloop/render/draw_list.hpp"
#include "roadloop/scene/scene.hpp"

#include <optional>

namespace roadloop::viewer {

/// A viewport: camera plus framebuffer size in pixels.
struct View {
  render::Camera camera;
  int width = 1;
  int height = 1;

  glm::dvec2 toWorld(glm::dvec2 pixel) const { return camera.toWorld(pixel, width, height); }
  glm::dvec2 toPixel(glm::dvec2 world) const { return camera.toPixel(world, width, height); }
};

/// A vertex of a ring.
struct VertexHit {
  int ring = 0;
  int index = 0;
  double distancePx = 0.0;
};

/// The vertex nearest to `pixel` within radiusPx (ties: the first in ring order), or none.
std::optional<VertexHit> pickVertex(const scene::Scene& scene, const View& view, glm::dvec2 pixel,
                                    double radiusPx);

/// An edge whose middle part (the middle half of its length) passes within radiusPx of pixel:
/// `index` is the edge (from vertex index to index + 1). The nearest such edge, or none.
std::optional<VertexHit> pickEdgeMiddle(const scene::Scene& scene, const View& view,
                                        glm::dvec2 pixel, double radiusPx);

/// The first shown car whose body, at its pose at `time` or at keyframe 0, lies under pixel
/// (the body grown by slackPx on every side). -1 when none.
int pickCar(const scene::Scene& scene, const View& view, glm::dvec2 pixel, double time,
            double slackPx);

/// The keyframe of `car` nearest to pixel within its body (or radiusPx of its centre, whichever
/// is larger); ties go to the lower index, so stacked keyframes come out 0 first. -1 when none.
int pickKeyframe(const scene::Scene& scene, const View& view, int car, glm::dvec2 pixel,
                 double radiusPx);

/// Where the heading handle of a keyframe is drawn (render draws it there): ahead of the
/// keyframe by 1.2 car lengths.
glm::dvec2 headingHandle(const scene::Scene& scene, int car, int keyframe);

}  // namespace roadloop::viewer
