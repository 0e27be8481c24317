#pragma once
// The broad phase of the body tests (SPEC section 7): which bodies' boxes overlap, found on a
// uniform grid of cells no smaller than the largest box (so a box meets at most 2 x 2 cells)
// and about one cell per body. Each overlapping pair is reported once, in the cell holding the
// lower-left corner of the two boxes' overlap. Used by bodyFlags (every frame) and checkRoad
// (every sample); the scratch is the caller's, kept between calls.
// Kept against CGAL's box_self_intersection_d and Boost.Geometry's rtree (bench/index_bench.cpp
// BM_Bodies_*, 2026-12-16, load 2-6): all overlapping pairs of 10^4 bodies 0.37 ms against
// 3.5 / 4.2 ms.

#include <glm/common.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace roadloop::scene::detail {

/// Reusable storage of overlappingPairs.
struct BroadPhaseScratch {
  std::vector<std::uint32_t> start, next, members;
};

/// Calls f(i, j) (i listed before j in `ids`) for every pair of `ids` whose boxes[id] (closed
/// {min, max}, finite) overlap, each pair once; f returns nothing. `skip(i, j)`, asked before
/// the box test, may drop a pair early. Never allocates once the scratch has grown.
template <class Skip, class F>
void overlappingPairs(const std::vector<std::array<glm::dvec2, 2>>& boxes,
                      const std::vector<std::uint32_t>& ids, BroadPhaseScratch& scratch,
                      Skip&& skip, F&& f) {
  const std::size_t m = ids.size();
  if (m < 2) return;
  glm::dvec2 lo = boxes[ids[0]][0], hi = boxes[ids[0]][1], extent(0.0);
  for (const std::uint32_t i : ids) {
    lo = glm::min(lo, boxes[i][0]);
    hi = glm::max(hi, boxes[i][1]);
    extent = glm::max(extent, boxes[i][1] - boxes[i][0]);
  }
  const glm::dvec2 span = hi - lo;
  double cell = std::max({extent.x, extent.y, std::sqrt(span.x * span.y / static_cast<double>(m))});
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = std::max({span.x, span.y, 1.0});
  const auto cellsAlong = [&](double length) {
    const double c = std::floor(length / cell) + 1.0;
    return static_cast<std::size_t>(std::clamp(c, 1.0, 4096.0));
  };
  const std::size_t nx = cellsAlong(span.x), ny = cellsAlong(span.y);
  // Clamped as doubles: a far-off box over a fine grid is beyond any std::size_t (FUZZING.md
  // finding 28).
  const auto column = [&](double x) {
    return static_cast<std::size_t>(
        std::clamp((x - lo.x) / cell, 0.0, static_cast<double>(nx - 1)));
  };
  const auto row = [&](double y) {
    return static_cast<std::size_t>(
        std::clamp((y - lo.y) / cell, 0.0, static_cast<double>(ny - 1)));
  };
  const auto forCells = [&](std::uint32_t i, auto&& g) {
    const std::size_t j0 = column(boxes[i][0].x), j1 = column(boxes[i][1].x);
    const std::size_t i0 = row(boxes[i][0].y), i1 = row(boxes[i][1].y);
    for (std::size_t r = i0; r <= i1; ++r)
      for (std::size_t c = j0; c <= j1; ++c) g(r * nx + c);
  };
  std::vector<std::uint32_t>& start = scratch.start;
  start.assign(nx * ny + 1, 0);
  for (const std::uint32_t i : ids) forCells(i, [&](std::size_t c) { ++start[c + 1]; });
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  scratch.members.resize(start.back());
  scratch.next.assign(start.begin(), start.end() - 1);  // the next free slot per cell
  for (const std::uint32_t i : ids)
    forCells(i, [&](std::size_t c) { scratch.members[scratch.next[c]++] = i; });
  const std::vector<std::uint32_t>& members = scratch.members;
  for (std::size_t c = 0; c < nx * ny; ++c) {
    for (std::uint32_t x = start[c]; x < start[c + 1]; ++x) {
      const std::uint32_t i = members[x];
      for (std::uint32_t y = x + 1; y < start[c + 1]; ++y) {
        const std::uint32_t j = members[y];
        if (skip(i, j)) continue;
        const auto &a = boxes[i], &b = boxes[j];
        if (b[0].x > a[1].x || a[0].x > b[1].x || b[0].y > a[1].y || a[0].y > b[1].y) continue;
        const double cx = std::max(a[0].x, b[0].x), cy = std::max(a[0].y, b[0].y);
        if (row(cy) * nx + column(cx) != c) continue;  // the pair's own cell reports it
        f(i, j);
      }
    }
  }
}

}  // namespace roadloop::scene::detail
