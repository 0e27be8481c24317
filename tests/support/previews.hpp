#pragma once
// The viewer keeps its preview in floats (LiveOptions::previewInFloat): tests compare it with a
// fresh preview in doubles, rounded here point by point as the evaluator rounds it.
#include "roadloop/geometry/preview.hpp"

#include <glm/vec2.hpp>

namespace roadloop::test {

/// `p` with every point rounded to float.
inline geometry::FloatPreview inFloat(const geometry::Preview& p) {
  geometry::FloatPreview out;
  out.level = p.level;
  out.rings.resize(p.rings.size());
  for (std::size_t k = 0; k < p.rings.size(); ++k) {
    out.rings[k].reserve(p.rings[k].size());
    for (const glm::dvec2& q : p.rings[k]) out.rings[k].push_back(glm::vec2(q));
  }
  return out;
}

}  // namespace roadloop::test
