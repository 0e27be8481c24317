#pragma once
// Segments near a query segment, from a uniform grid sized to about one cell per segment
// (validate's exact pass: the edges the sweep flagged, queried with every edge). Each segment
// is walked through the cells its path crosses (not its bounding box), so long thin edges stay
// cheap. Conservative: any two segments that meet share a cell.
// Kept against CGAL's box_self_intersection_d and Boost.Geometry's rtree (bench/index_bench.cpp,
// 2026-12-16, build + queries + exact decisions, CPU at load 2-6): star {10007/11} 3.4 ms
// against 4.9 / 6.1 ms; jittered star 10^5 526 against 721 / 1211 ms (half the candidates:
// the cells a segment crosses, not its box). The libraries come within 1.1-1.2x only on smooth
// stars, where validate does not use the grid (sweep and prune decides them).
// Private to roadloop::geometry.

#include <glm/common.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace roadloop::geometry::detail {

struct GridSegment {
  glm::dvec2 a{0.0, 0.0};
  glm::dvec2 b{0.0, 0.0};
};

/// Uniform grid over segments, stored as cell -> segment ids (CSR). Build once, query pairs.
class SegmentGrid {
 public:
  /// Builds the grid; all coordinates must be finite.
  void build(const std::vector<GridSegment>& segments) {
    const std::size_t n = segments.size();
    offsets_.clear();
    ids_.clear();
    if (n == 0) return;
    glm::dvec2 lo = segments[0].a, hi = segments[0].a;
    double scale = 0.0;
    for (const GridSegment& s : segments) {
      lo = glm::min(lo, glm::min(s.a, s.b));
      hi = glm::max(hi, glm::max(s.a, s.b));
    }
    scale = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(hi.x), std::abs(hi.y), 1e-300});
    const double w = hi.x - lo.x, h = hi.y - lo.y;
    const double count = static_cast<double>(n);
    // About one cell per segment, but never more than ~5n cells: a thin box gets a strip.
    double cell = std::max(std::sqrt(w * h / count), std::max(w, h) / (2.0 * count + 2.0));
    // Never below four times the rounding margin (64 ulps of the largest coordinate): far from
    // the origin a small road's cells would otherwise be far smaller than the margin, and every
    // step of a walk would cover the whole grid (seconds for a thousand edges at 1e14).
    cell = std::max(cell, 256.0 * 2.220446049250313e-16 * scale);
    origin_ = lo;
    if (!std::isnormal(cell) || !std::isnormal(1.0 / cell) || !std::isfinite(w) ||
        !std::isfinite(h)) {
      // Degenerate, subnormal or overflowing bounds: one cell holds everything.
      cell = std::numeric_limits<double>::infinity();
      inv_ = 0.0;
      nx_ = ny_ = 1;
    } else {
      inv_ = 1.0 / cell;
      nx_ = static_cast<std::int64_t>(std::min(std::floor(w * inv_) + 1.0, 65535.0));
      ny_ = static_cast<std::int64_t>(std::min(std::floor(h * inv_) + 1.0, 65535.0));
    }
    // Rounding in the walk's constructed points stays far below this margin.
    margin_ = inv_ > 0.0 ? 1e-9 * cell + 64.0 * 2.220446049250313e-16 * scale : 0.0;

    std::vector<std::uint64_t> entries;  // cell << 32 | segment
    entries.reserve(n * 2);
    std::vector<std::uint32_t> cells;
    for (std::uint32_t id = 0; id < n; ++id) {
      cells.clear();
      cellsOf(segments[id], cells, cell);
      for (std::uint32_t c : cells) entries.push_back(std::uint64_t{c} << 32 | id);
    }
    const std::size_t cellCount = static_cast<std::size_t>(nx_ * ny_);
    offsets_.assign(cellCount + 1, 0);
    for (std::uint64_t e : entries) ++offsets_[(e >> 32) + 1];
    for (std::size_t c = 0; c < cellCount; ++c) offsets_[c + 1] += offsets_[c];
    ids_.resize(entries.size());
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::uint64_t e : entries) ids_[fill[e >> 32]++] = static_cast<std::uint32_t>(e);
  }

  /// Calls f(id) for every grid segment sharing a cell with s (an id may come more than once).
  /// Only the part of s inside the grid's bounds is walked.
  template <class F>
  void forEachNear(const GridSegment& s, F&& f) const {
    if (offsets_.empty()) return;
    // Clip s to the grid's box grown by a margin (Liang-Barsky), then walk the clipped part.
    const glm::dvec2 d = s.b - s.a;
    const glm::dvec2 lo = origin_ - glm::dvec2(2.0 * margin_);
    const glm::dvec2 hi = origin_ +
                          glm::dvec2(static_cast<double>(nx_), static_cast<double>(ny_)) / inv_ +
                          glm::dvec2(2.0 * margin_);
    double t0 = 0.0, t1 = 1.0;
    for (int axis = 0; axis < 2; ++axis) {
      const double p0 = s.a[axis], dp = d[axis];
      if (dp == 0.0) {
        if (p0 < lo[axis] || p0 > hi[axis]) return;
        continue;
      }
      double ta = (lo[axis] - p0) / dp, tb = (hi[axis] - p0) / dp;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return;
    const double len = std::max(std::abs(d.x), std::abs(d.y));
    if (inv_ > 0.0 && len * 0x1p-40 * inv_ > 1.0) {
      // So much longer than a cell that the clip's parameters (2^-53 of len) cannot place the
      // part inside the grid: every cell under the segment's box instead (conservative).
      forEachInBox(glm::min(s.a, s.b), glm::max(s.a, s.b), f);
      return;
    }
    const double slack = len > 0.0 ? 4.0 * margin_ / len : 1.0;
    t0 = std::max(0.0, t0 - slack);
    t1 = std::min(1.0, t1 + slack);
    scratch_.clear();
    const GridSegment part{t0 == 0.0 ? s.a : s.a + t0 * d, t1 == 1.0 ? s.b : s.a + t1 * d};
    cellsOf(part, scratch_, 1.0 / inv_);
    for (std::uint32_t c : scratch_)
      for (std::uint32_t x = offsets_[c]; x < offsets_[c + 1]; ++x) f(ids_[x]);
  }

  /// Calls f(id) for every grid segment in a cell that meets the box [lo, hi] (an id may come
  /// more than once). Parts of the box outside the grid's bounds fold onto its border cells.
  template <class F>
  void forEachInBox(glm::dvec2 lo, glm::dvec2 hi, F&& f) const {
    if (offsets_.empty()) return;
    const std::int64_t x0 = clampX(lo.x - margin_), x1 = clampX(hi.x + margin_);
    const std::int64_t y0 = clampY(lo.y - margin_), y1 = clampY(hi.y + margin_);
    for (std::int64_t y = y0; y <= y1; ++y)
      for (std::int64_t x = x0; x <= x1; ++x) {
        const auto c = static_cast<std::size_t>(y * nx_ + x);
        for (std::uint32_t i = offsets_[c]; i < offsets_[c + 1]; ++i) f(ids_[i]);
      }
  }

  /// Whether build() was given any segment.
  bool empty() const { return offsets_.empty(); }

  /// Every stored segment id becomes f(id) (a segment inserted or deleted before it in the
  /// caller's numbering). O(stored entries).
  template <class F>
  void relabel(F&& f) {
    for (std::uint32_t& id : ids_) id = f(id);
  }

 private:
  std::int64_t clampX(double x) const {
    double c = std::floor((x - origin_.x) * inv_);
    if (!(c >= 0.0)) c = 0.0;  // also NaN
    return static_cast<std::int64_t>(std::clamp(c, 0.0, static_cast<double>(nx_ - 1)));
  }
  std::int64_t clampY(double y) const {
    double c = std::floor((y - origin_.y) * inv_);
    if (!(c >= 0.0)) c = 0.0;  // also NaN
    return static_cast<std::int64_t>(std::clamp(c, 0.0, static_cast<double>(ny_ - 1)));
  }

  void addBox(glm::dvec2 p, glm::dvec2 q, std::vector<std::uint32_t>& out) const {
    const std::int64_t x0 = clampX(std::min(p.x, q.x) - margin_);
    const std::int64_t x1 = clampX(std::max(p.x, q.x) + margin_);
    const std::int64_t y0 = clampY(std::min(p.y, q.y) - margin_);
    const std::int64_t y1 = clampY(std::max(p.y, q.y) + margin_);
    for (std::int64_t y = y0; y <= y1; ++y)
      for (std::int64_t x = x0; x <= x1; ++x)
        out.push_back(static_cast<std::uint32_t>(y * nx_ + x));
  }

  void cellsOf(const GridSegment& s, std::vector<std::uint32_t>& out, double cell) const {
    const glm::dvec2 d = s.b - s.a;
    const double steps = std::ceil(std::max(std::abs(d.x), std::abs(d.y)) / cell);
    // NaN (an edge whose length overflows, in a grid of one infinite cell: inf / inf) takes the
    // whole box like a short edge; casting it to a count would be undefined (finding 12).
    if (!(steps > 1.0)) {
      addBox(s.a, s.b, out);
    } else {
      // More steps than the grid has cells across buy nothing (the boxes are clamped to the
      // grid), and a segment clipped in a frame far larger than the grid may still be huge.
      const double cap = 4.0 * static_cast<double>(nx_ + ny_) + 4.0;
      const auto m = static_cast<std::int64_t>(std::min(steps, cap));
      glm::dvec2 prev = s.a;
      for (std::int64_t k = 1; k <= m; ++k) {
        const glm::dvec2 next =
            k == m ? s.b : s.a + (static_cast<double>(k) / static_cast<double>(m)) * d;
        addBox(prev, next, out);
        prev = next;
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  glm::dvec2 origin_{0.0, 0.0};
  double inv_ = 1.0;
  double margin_ = 0.0;
  std::int64_t nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> ids_;
  mutable std::vector<std::uint32_t> scratch_;
};

}  // namespace roadloop::geometry::detail
