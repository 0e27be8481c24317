#include "roadloop/geometry/triangulate.hpp"

namespace roadloop::geometry {
Triangulation triangulate(const Road&) { return {}; }
}  // namespace roadloop::geometry
