#include "roadloop/scene/scene.hpp"

#include <algorithm>

namespace roadloop::scene {

glm::dvec2 defaultCarSize(const Scene& scene) {
  return defaultCarSize(geometry::bounds(scene.road));
}

glm::dvec2 defaultCarSize(const geometry::Bounds& roadBounds) {
  const double diagonal = roadBounds.diagonal();
  const double length = diagonal > 0.0 ? 0.03 * diagonal : 1.0;
  return {length, 0.5 * length};
}

glm::dvec2 carSize(const Scene& scene, const Car& car) {
  return car.size ? *car.size : defaultCarSize(scene);
}

int previewLevel(const Scene& scene) {
  if (scene.settings && scene.settings->previewLevel) return *scene.settings->previewLevel;
  return 3;
}

std::size_t carsShown(const Scene& scene) {
  if (scene.settings && scene.settings->carsShown) {
    const int n = std::max(0, *scene.settings->carsShown);
    return std::min<std::size_t>(static_cast<std::size_t>(n), scene.cars.size());
  }
  return scene.cars.size();
}

}  // namespace roadloop::scene
