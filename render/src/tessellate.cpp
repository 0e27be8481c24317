#include "roadloop/render/tessellate.hpp"

#include "roadloop/geometry/float_bounds.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace roadloop::render::detail {

namespace {

bool finite(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

void packColor(const Color& c, std::uint8_t out[4]) {
  const std::array<std::uint8_t, 4> rgba = toRgba8(c);
  std::copy(rgba.begin(), rgba.end(), out);
}

/// Whether a coordinate is not finite: its exponent bits are all set (integer ops, which the
/// compiler vectorises).
std::uint32_t notFinite(float x) {
  constexpr std::uint32_t kExponent = 0x7f800000u;
  return static_cast<std::uint32_t>((std::bit_cast<std::uint32_t>(x) & kExponent) == kExponent);
}

/// The line's finite points: its own array when all are, else a copy of them in `copy`.
std::span<const glm::vec2> finitePoints(const Polyline& line, std::vector<glm::vec2>& copy) {
  const std::vector<glm::vec2>& p = line.pointList();
  std::uint32_t bad = 0;
  for (const glm::vec2& q : p) bad |= notFinite(q.x) | notFinite(q.y);
  if (bad == 0) return p;
  copy.clear();
  std::copy_if(p.begin(), p.end(), std::back_inserter(copy), [](glm::vec2 q) { return finite(q); });
  return copy;
}

// pathLength and box read a line's points as floats, x and y in turn. With SSE2 (every x86-64)
// they work four floats at a time, in the same order as the scalar loops beside them, so the
// bits are the same either way (each sum in the same lanes and order, the square roots and
// minima exact or correctly rounded); the scalar loops are left for other machines. Measured
// on 8.4 M points (a 10^6-vertex road's preview) in blocks of kSimplifyBlock: box 11.4 -> 2.9 ms,
// pathLength 6.6 -> 3.2 ms (GCC 12 -O3 had kept the scalar box's lanes on the stack); a dashed
// line's box and length then in one pass over its points (which come from memory), so an
// insert + delete at 10^6 with GL went 119 -> 85 -> 78 ms (gl_frame_bench).
#if defined(__SSE2__)
/// pathLength's step: adds the lengths of the eight segments from the point whose floats start
/// at p, segment k into lane k of `low` (k < 4) or k - 4 of `high`.
inline void addLengths(const float* p, __m128& low, __m128& high) {
  // Segments k and k + 1 as {dx, dy, dx, dy}, squared.
  __m128 d01 = _mm_sub_ps(_mm_loadu_ps(p + 2), _mm_loadu_ps(p));
  __m128 d23 = _mm_sub_ps(_mm_loadu_ps(p + 6), _mm_loadu_ps(p + 4));
  __m128 d45 = _mm_sub_ps(_mm_loadu_ps(p + 10), _mm_loadu_ps(p + 8));
  __m128 d67 = _mm_sub_ps(_mm_loadu_ps(p + 14), _mm_loadu_ps(p + 12));
  d01 = _mm_mul_ps(d01, d01), d23 = _mm_mul_ps(d23, d23);
  d45 = _mm_mul_ps(d45, d45), d67 = _mm_mul_ps(d67, d67);
  // dx * dx + dy * dy of four segments at once.
  const __m128 s0 = _mm_add_ps(_mm_shuffle_ps(d01, d23, _MM_SHUFFLE(2, 0, 2, 0)),
                               _mm_shuffle_ps(d01, d23, _MM_SHUFFLE(3, 1, 3, 1)));
  const __m128 s1 = _mm_add_ps(_mm_shuffle_ps(d45, d67, _MM_SHUFFLE(2, 0, 2, 0)),
                               _mm_shuffle_ps(d45, d67, _MM_SHUFFLE(3, 1, 3, 1)));
  low = _mm_add_ps(low, _mm_sqrt_ps(s0));
  high = _mm_add_ps(high, _mm_sqrt_ps(s1));
}
#endif

static_assert(sizeof(glm::vec2) == 2 * sizeof(float), "points read as x, y, x, y floats");

/// The eight sums' total and the tail's: segments i .. last - 1 after the lanes' loop.
float lengthTotal(const std::array<float, 8>& sums, std::span<const glm::vec2> q, std::size_t i,
                  std::size_t last) {
  float tail = 0.0f;
  for (; i < last; ++i) tail += glm::length(q[i + 1] - q[i]);
  return ((sums[0] + sums[1]) + (sums[2] + sums[3])) + ((sums[4] + sums[5]) + (sums[6] + sums[7])) +
         tail;
}

#if defined(__SSE2__)
/// lengthTotal of the sums in two lanes of four.
float lengthFrom(std::span<const glm::vec2> q, std::size_t i, std::size_t last, __m128 low,
                 __m128 high) {
  std::array<float, 8> sums;
  _mm_storeu_ps(sums.data(), low);
  _mm_storeu_ps(sums.data() + 4, high);
  return lengthTotal(sums, q, i, last);
}
#endif

/// The length of q[first] .. q[last] (finite points), summed in eight interleaved sums (segment
/// first + 8m + k into sums[k]): a fixed order, so every call gives the same bits.
float pathLength(std::span<const glm::vec2> q, std::size_t first, std::size_t last) {
  std::size_t i = first;
#if defined(__SSE2__)
  const float* f = reinterpret_cast<const float*>(q.data());
  __m128 low = _mm_setzero_ps(), high = _mm_setzero_ps();  // sums[0..3], sums[4..7]
  for (; i + 8 <= last; i += 8) addLengths(f + 2 * i, low, high);
  return lengthFrom(q, i, last, low, high);
#else
  std::array<float, 8> sums{};
  for (; i + 8 <= last; i += 8)
    for (std::size_t k = 0; k < 8; ++k) {
      const glm::vec2 d = q[i + k + 1] - q[i + k];
      sums[k] += std::sqrt(d.x * d.x + d.y * d.y);
    }
  return lengthTotal(sums, q, i, last);
#endif
}

/// The box of q[first] .. q[last] as {loX, loY, hiX, hiY}, in four interleaved minima and
/// maxima (which point goes to which lane changes no minimum); `bad` gains 1 when one of the points
/// is not finite (the box then means nothing): p - p is 0 for a finite p and NaN otherwise. With
/// `length`, also pathLength(q, first, last) into it, in the same pass over the points (the same
/// bits): a long line's points are read from memory once, not twice.
std::array<float, 4> box(std::span<const glm::vec2> q, std::size_t first, std::size_t last,
                         std::uint32_t& bad, float* length = nullptr) {
  std::array<glm::vec2, 4> lo, hi, zero;
  lo.fill(q[first]);
  hi.fill(q[first]);
  zero.fill(glm::vec2(0.0f));
  std::size_t i = first;
#if defined(__SSE2__)
  {
    const float* f = reinterpret_cast<const float*>(q.data());
    const __m128 start = _mm_setr_ps(q[first].x, q[first].y, q[first].x, q[first].y);
    __m128 lo01 = start, lo23 = start, hi01 = start, hi23 = start;  // lanes 0, 1 and 2, 3
    __m128 zero01 = _mm_setzero_ps(), zero23 = _mm_setzero_ps();
    // Four points, as two pairs; minps(p, lo) is p < lo ? p : lo, as the scalar loop's.
    const auto take = [&](const float* p) {
      const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4);
      zero01 = _mm_add_ps(zero01, _mm_sub_ps(a, a));
      zero23 = _mm_add_ps(zero23, _mm_sub_ps(b, b));
      lo01 = _mm_min_ps(a, lo01), lo23 = _mm_min_ps(b, lo23);
      hi01 = _mm_max_ps(a, hi01), hi23 = _mm_max_ps(b, hi23);
    };
    if (length != nullptr) {
      // Eight points and the eight segments from them at a time, while pathLength's loop
      // would run; the box's own loop and the length's tail then finish each.
      __m128 low = _mm_setzero_ps(), high = _mm_setzero_ps();
      for (; i + 8 <= last; i += 8) {
        const float* p = f + 2 * i;
        addLengths(p, low, high);
        take(p);
        take(p + 8);
      }
      *length = lengthFrom(q, i, last, low, high);
    }
    for (; i + 4 <= last + 1; i += 4) take(f + 2 * i);
    _mm_storeu_ps(&lo[0].x, lo01), _mm_storeu_ps(&lo[2].x, lo23);
    _mm_storeu_ps(&hi[0].x, hi01), _mm_storeu_ps(&hi[2].x, hi23);
    _mm_storeu_ps(&zero[0].x, zero01), _mm_storeu_ps(&zero[2].x, zero23);
  }
#else
  if (length != nullptr) *length = pathLength(q, first, last);
  for (; i + 4 <= last + 1; i += 4)
    for (std::size_t k = 0; k < 4; ++k) {
      const glm::vec2 p = q[i + k];
      zero[k] += p - p;
      lo[k].x = p.x < lo[k].x ? p.x : lo[k].x;
      lo[k].y = p.y < lo[k].y ? p.y : lo[k].y;
      hi[k].x = p.x > hi[k].x ? p.x : hi[k].x;
      hi[k].y = p.y > hi[k].y ? p.y : hi[k].y;
    }
#endif
  for (; i <= last; ++i) {
    zero[0] += q[i] - q[i];
    lo[0] = glm::min(lo[0], q[i]);
    hi[0] = glm::max(hi[0], q[i]);
  }
  const glm::vec2 z = (zero[0] + zero[1]) + (zero[2] + zero[3]);
  if (!(z.x == 0.0f && z.y == 0.0f)) bad |= 1;
  const glm::vec2 l = glm::min(glm::min(lo[0], lo[1]), glm::min(lo[2], lo[3]));
  const glm::vec2 h = glm::max(glm::max(hi[0], hi[1]), glm::max(hi[2], hi[3]));
  return {l.x, l.y, h.x, h.y};
}

/// Whether the box [loX, hiX] x [loY, hiY] meets `r`.
bool meets(const WorldRect& r, float loX, float loY, float hiX, float hiY) {
  return hiX >= r.lo.x && loX <= r.hi.x && hiY >= r.lo.y && loY <= r.hi.y;
}

/// keptPoints' pass over the blocks of the line's points q: each one's length (its segments,
/// up to the next block's first point) for the dashes' arc lengths into scratch.blockArcs, and,
/// when `skipping`, whether its segments (the last block of a closed line also closes it) can
/// reach into `cull`, for which blocks are worked out (scratch.needed). Returns false, when
/// skipping, if one of the points is not finite.
bool blocksPassOne(const Polyline& line, std::span<const glm::vec2> q, std::size_t blockCount,
                   bool skipping, const WorldRect* cull, PolylineScratch& scratch,
                   LineBlocks* cache) {
  const std::size_t n = q.size();
  const bool dashed = line.dashed;
  std::uint32_t bad = 0;
  std::vector<float>& blockArcs = scratch.blockArcs;
  std::vector<std::uint8_t>& needed = scratch.needed;
  if (dashed) blockArcs.assign(blockCount, 0.0f);
  needed.assign(blockCount, skipping ? 0 : 1);
  // The kept measures, when they are of this line (all its points finite) and skipping.
  const bool kept =
      skipping && cache != nullptr && cache->points == n && q.data() == line.pointList().data();
  if (skipping && cache != nullptr && !kept) {
    cache->points = 0;
    cache->boxes.resize(blockCount);
    cache->lengths.resize(blockCount);
    cache->stale.assign(blockCount, 1);
  }
  for (std::size_t b = 0; b < blockCount; ++b) {
    const std::size_t first = b * kSimplifyBlock;
    const std::size_t last = std::min(first + kSimplifyBlock, n - 1);  // the next block's first
    if (!skipping) {
      if (dashed) blockArcs[b] = pathLength(q, first, last);
      continue;
    }
    std::array<float, 4> measured;
    if (cache != nullptr && !cache->stale[b]) {
      measured = cache->boxes[b];
      if (dashed) blockArcs[b] = cache->lengths[b];
    } else {
      float length = 0.0f;
      measured = box(q, first, last, bad, dashed ? &length : nullptr);
      if (dashed) blockArcs[b] = length;
      if (cache != nullptr) {
        cache->boxes[b] = measured;
        cache->lengths[b] = length;
        cache->stale[b] = 0;
      }
    }
    auto [loX, loY, hiX, hiY] = measured;
    if (line.closed && b + 1 == blockCount) {
      loX = std::min(loX, q[0].x);
      hiX = std::max(hiX, q[0].x);
      loY = std::min(loY, q[0].y);
      hiY = std::max(hiY, q[0].y);
    }
    if (!meets(*cull, loX, loY, hiX, hiY)) continue;
    // The block, the one before (the join at its first point) and the two after (the join at
    // the next block's first point, whose next point may be the one after's first).
    for (std::ptrdiff_t d = -1; d <= 2; ++d) {
      std::ptrdiff_t c = static_cast<std::ptrdiff_t>(b) + d;
      const auto blocksIn = static_cast<std::ptrdiff_t>(blockCount);
      if (line.closed) {
        c = (c + blocksIn) % blocksIn;
      } else if (c < 0 || c >= blocksIn) {
        continue;
      }
      needed[static_cast<std::size_t>(c)] = 1;
    }
  }
  if (skipping) {
    needed[0] = needed[1] = 1;
    needed[blockCount - 2] = needed[blockCount - 1] = 1;
  }
  if (cache != nullptr && skipping) {
    // Measures of a line with points that are not finite, or of the copy of its finite ones,
    // are not kept.
    cache->points = bad == 0 && q.data() == line.pointList().data() ? n : 0;
  }
  return bad == 0;
}

/// The points of `line` drawn at `unitsPerPixel` (simplifyPolyline's rule) into
/// scratch.points, with their block numbers in scratch.blocks and, for a dashed line, their
/// arc lengths in scratch.arcs (scratch.closeArc: the closing point's, a closed line's). With
/// `cull` (already grown by the quads' reach), only the blocks that can show a segment in it,
/// the blocks next to those (their joins) and the first and last two blocks are worked out:
/// what is listed of each such block is what the whole line lists. Returns whether the line is
/// drawn closed.
bool keptPoints(const Polyline& line, double unitsPerPixel, const WorldRect* cull,
                PolylineScratch& scratch, LineBlocks* cache) {
  std::vector<glm::vec2>& out = scratch.points;
  std::vector<float>& arcs = scratch.arcs;
  std::vector<std::uint32_t>& blocks = scratch.blocks;
  out.clear();
  arcs.clear();
  blocks.clear();
  // A long line seen in part is checked finite by the pass over its blocks' boxes (which reads
  // every point anyway); others first, in a pass of their own. Either way, a line with points
  // that are not finite is worked out on a copy of its finite ones.
  const bool mayCull = cull != nullptr && line.pointList().size() >= 4 * kSimplifyBlock;
  std::span<const glm::vec2> q =
      mayCull ? std::span<const glm::vec2>(line.pointList()) : finitePoints(line, scratch.finite);
  const bool dashed = line.dashed;
  std::size_t n = 0, blockCount = 0;
  for (;;) {
    n = q.size();
    if (n == 0) return false;
    blockCount = (n + kSimplifyBlock - 1) / kSimplifyBlock;
    const bool skipping = cull != nullptr && blockCount >= 4;
    if (blocksPassOne(line, q, blockCount, skipping, cull, scratch, cache)) break;
    q = finitePoints(line, scratch.finite);  // met a point that is not finite: start again
  }

  std::vector<float>& blockArcs = scratch.blockArcs;
  const std::vector<std::uint8_t>& needed = scratch.needed;
  // Where each block's arc length starts: the sum of the lengths before it.
  if (dashed) {
    float start = 0.0f;
    for (float& a : blockArcs) start += std::exchange(a, start);
  }

  // Each block keeps its first point, then every point at least half a pixel from the last
  // one kept.
  const double minStep = 0.5 * unitsPerPixel;
  const double minStep2 = minStep * minStep;
  float lastArc = 0.0f;  // the line's last point's
  for (std::size_t b = 0; b < blockCount; ++b) {
    if (!needed[b]) continue;
    const std::size_t first = b * kSimplifyBlock;
    const std::size_t end = std::min(first + kSimplifyBlock, n);
    const float start = dashed ? blockArcs[b] : 0.0f;
    float local = 0.0f;
    glm::dvec2 kept = q[first];
    out.push_back(q[first]);
    blocks.push_back(static_cast<std::uint32_t>(b));
    if (dashed) arcs.push_back(start);
    for (std::size_t i = first + 1; i < end; ++i) {
      if (dashed) local += glm::length(q[i] - q[i - 1]);
      const glm::dvec2 p = q[i];
      const glm::dvec2 d = p - kept;
      if (d.x * d.x + d.y * d.y < minStep2) continue;
      kept = p;
      out.push_back(q[i]);
      blocks.push_back(static_cast<std::uint32_t>(b));
      if (dashed) arcs.push_back(start + local);
    }
    if (b + 1 == blockCount) lastArc = start + local;
  }
  scratch.closeArc = lastArc + glm::length(q[0] - q[n - 1]);
  // The line's own last point ends it, in place of the last one kept (when it is finite).
  const glm::vec2 lastPoint = q[n - 1];
  if (!line.pointList().empty() && finite(line.pointList().back()) && out.back() != lastPoint &&
      out.size() >= 2) {
    out.back() = lastPoint;
    if (dashed) arcs.back() = lastArc;
  }
  const bool closed = line.closed && out.size() >= 3;
  if (closed && out.front() == out.back()) {
    out.pop_back();
    blocks.pop_back();
    if (dashed) arcs.pop_back();
  }
  return closed;
}

}  // namespace

void LineBlocks::markChanged(std::size_t first, std::size_t last) {
  if (points == 0) return;
  if (last >= points) last = points - 1;
  if (first > last) return;
  // Point p enters the box of its block and, as the next block's first point, the one before;
  // the segments p - 1 -> p and p -> p + 1 enter the lengths of the blocks of p - 1 and p. (A
  // closed line's closing segment is measured at each call, not kept.)
  const std::size_t from = (first == 0 ? 0 : first - 1) / kSimplifyBlock;
  const std::size_t to = std::min(last / kSimplifyBlock, stale.size() - 1);
  for (std::size_t b = from; b <= to; ++b) stale[b] = 1;
}

void LineBlocks::markResized(std::size_t first, std::size_t newPoints) {
  if (points == 0) return;
  if (newPoints == 0) {
    points = 0;
    return;
  }
  // Block b's measures are of points b * kSimplifyBlock .. (b + 1) * kSimplifyBlock: those of a
  // block before `from` all lie before `first`, at the same places in the line as before.
  const std::size_t blocks = (newPoints + kSimplifyBlock - 1) / kSimplifyBlock;
  const std::size_t from = std::min((first == 0 ? 0 : first - 1) / kSimplifyBlock, blocks);
  boxes.resize(blocks);
  lengths.resize(blocks);
  stale.resize(blocks);
  std::fill(stale.begin() + static_cast<std::ptrdiff_t>(from), stale.end(), std::uint8_t{1});
  points = newPoints;
}

bool simplifyPolyline(const Polyline& line, double unitsPerPixel, std::vector<glm::vec2>& out) {
  // A ring of 10^6 vertices becomes what the screen can show.
  PolylineScratch scratch;
  scratch.points.swap(out);
  const bool closed = keptPoints(line, unitsPerPixel, nullptr, scratch, nullptr);
  scratch.points.swap(out);
  return closed;
}

void tessellatePolyline(const Polyline& line, double unitsPerPixel,
                        std::vector<ShapeVertex>& vertices, std::vector<std::uint32_t>& indices,
                        PolylineScratch& scratch, const WorldRect* cull, LineBlocks* measures) {
  if (!std::isfinite(line.widthPx)) return;
  const float half = std::max(0.5f * line.widthPx, 0.5f * kMinLineWidthPx);
  const float reach = half + kFeatherPx;
  // A quad reaches at most kMaxMiter * reach pixels from its segment; one more for the
  // rasteriser's rounding.
  WorldRect grown;
  if (cull != nullptr) {
    const double margin = (static_cast<double>(kMaxMiter * reach) + 1.0) * unitsPerPixel;
    grown = {cull->lo - glm::dvec2(margin), cull->hi + glm::dvec2(margin)};
  }
  const bool closed = keptPoints(line, unitsPerPixel, cull ? &grown : nullptr, scratch, measures);
  const std::vector<glm::vec2>& points = scratch.points;
  const std::vector<std::uint32_t>& blocks = scratch.blocks;
  if (points.size() < 2) return;
  const std::size_t n = points.size();

  ShapeVertex v{};
  packColor(line.color, v.color);
  v.line[1] = half;
  const auto direction = [&](std::size_t from, std::size_t to) {
    const glm::vec2 d = points[to] - points[from];
    const float length = glm::length(d);
    return length > 0.0f ? d / length : glm::vec2(1.0f, 0.0f);
  };
  // Whether points k and k + 1 < n are neighbours on the line (no block left out between).
  const auto joined = [&](std::size_t k) { return blocks[k + 1] - blocks[k] <= 1; };

  const std::size_t count = closed ? n + 1 : n;  // a closed line repeats point 0 at its end
  // The two vertices of slot i < count (point i % n).
  const auto emit = [&](std::size_t i) {
    const std::size_t at = i % n;
    glm::vec2 in, out;
    if (closed) {
      in = direction(at == 0 ? n - 1 : at - 1, at);
      out = direction(at, at + 1 == n ? 0 : at + 1);
    } else {
      in = at == 0 ? direction(0, 1) : direction(at - 1, at);
      out = at + 1 == n ? in : direction(at, at + 1);
    }
    const glm::vec2 nIn{-in.y, in.x}, nOut{-out.y, out.x};
    glm::vec2 miter = nIn + nOut;
    const float m = glm::length(miter);
    float scale = 1.0f;
    if (m > 1e-3f) {
      miter /= m;
      scale = std::min(1.0f / std::max(glm::dot(miter, nIn), 1e-3f), kMaxMiter);
    } else {
      miter = nIn;
    }
    v.world[0] = points[at].x;
    v.world[1] = points[at].y;
    v.line[2] = !line.dashed ? -1.0f : i < n ? scratch.arcs[i] : scratch.closeArc;
    for (const float side : {1.0f, -1.0f}) {
      v.offset[0] = side * miter.x * scale * reach;
      v.offset[1] = side * miter.y * scale * reach;
      v.line[0] = side * reach;
      vertices.push_back(v);
    }
  };
  // Slots first..last as one strip: their vertices, then two triangles per segment.
  const auto strip = [&](std::size_t first, std::size_t last) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (std::size_t i = first; i <= last; ++i) emit(i);
    for (std::uint32_t s = 0; s < last - first; ++s) {
      const std::uint32_t a = base + 2 * s;
      for (std::uint32_t k : {a, a + 1, a + 2, a + 1, a + 3, a + 2}) indices.push_back(k);
    }
  };
  // Segment s (slot s to slot s + 1): drawn when its ends are neighbours and, when culling,
  // its box meets the grown rectangle.
  const auto shown = [&](std::size_t s) {
    if (s + 1 < n && !joined(s)) return false;
    if (cull == nullptr) return true;
    const glm::vec2 a = points[s], b = points[(s + 1) % n];
    return meets(grown, std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x),
                 std::max(a.y, b.y));
  };
  std::size_t s = 0;
  while (s + 1 < count) {
    if (!shown(s)) {
      ++s;
      continue;
    }
    const std::size_t first = s;
    while (s + 1 < count && shown(s)) ++s;
    strip(first, s);
  }
}

std::uint8_t fillCode(glm::vec2 v, const WorldRect& cull, double margin) {
  if (!finite(v)) return kFillNotFinite;
  const glm::dvec2 p = v;
  return static_cast<std::uint8_t>(
      (p.x < cull.lo.x - margin ? 1 : 0) | (p.x > cull.hi.x + margin ? 2 : 0) |
      (p.y < cull.lo.y - margin ? 4 : 0) | (p.y > cull.hi.y + margin ? 8 : 0));
}

void fillCodes(std::span<const glm::vec2> v, const WorldRect& cull, double margin,
               std::span<std::uint8_t> codes) {
  const std::size_t n = std::min(v.size(), codes.size());
  std::size_t i = 0;
#if defined(__SSE2__)
  // fillCode's sides compared in float: each bound rounded outwards to a float compares with a
  // float coordinate as the double bound does (a NaN bound compares false either way).
  const float loX = geometry::floatAtLeast(cull.lo.x - margin);
  const float loY = geometry::floatAtLeast(cull.lo.y - margin);
  const float hiX = geometry::floatAtMost(cull.hi.x + margin);
  const float hiY = geometry::floatAtMost(cull.hi.y + margin);
  // Four points at a time: their eight floats' comparisons as bit masks (x0 y0 x1 y1 for each
  // pair of points), two points' codes looked up at once from the masks of a pair. 2.2 ->
  // 0.55 ms for the 1.05 M vertices of a 10^6-vertex road's fill.
  static const std::array<std::uint16_t, 256> pairCodes = [] {
    std::array<std::uint16_t, 256> t{};
    for (unsigned m = 0; m < 256; ++m) {
      const unsigned below = m & 15u, above = m >> 4;
      const auto code = [&](unsigned k) {
        const unsigned x = 2 * k, y = 2 * k + 1;
        return ((below >> x) & 1u) | ((above >> x) & 1u) << 1 | ((below >> y) & 1u) << 2 |
               ((above >> y) & 1u) << 3;
      };
      t[m] = static_cast<std::uint16_t>(code(0) | code(1) << 8);
    }
    return t;
  }();
  const float* f = reinterpret_cast<const float*>(v.data());
  const __m128 lo = _mm_setr_ps(loX, loY, loX, loY), hi = _mm_setr_ps(hiX, hiY, hiX, hiY);
  const __m128i exponent = _mm_set1_epi32(0x7f800000);
  const auto notFiniteMask = [&](__m128 a) {
    const __m128i e = _mm_and_si128(_mm_castps_si128(a), exponent);
    return _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(e, exponent)));
  };
  for (; i + 4 <= n; i += 4) {
    const __m128 a = _mm_loadu_ps(f + 2 * i), b = _mm_loadu_ps(f + 2 * i + 4);
    if ((notFiniteMask(a) | notFiniteMask(b)) != 0) {
      for (std::size_t k = i; k < i + 4; ++k) codes[k] = fillCode(v[k], cull, margin);
      continue;
    }
    const auto pair = [&](__m128 p) {
      const int below = _mm_movemask_ps(_mm_cmplt_ps(p, lo));
      const int above = _mm_movemask_ps(_mm_cmpgt_ps(p, hi));
      return pairCodes[static_cast<std::size_t>(below | above << 4)];
    };
    const std::uint16_t first = pair(a), second = pair(b);
    codes[i] = static_cast<std::uint8_t>(first & 0xff);
    codes[i + 1] = static_cast<std::uint8_t>(first >> 8);
    codes[i + 2] = static_cast<std::uint8_t>(second & 0xff);
    codes[i + 3] = static_cast<std::uint8_t>(second >> 8);
  }
#endif
  for (; i < n; ++i) codes[i] = fillCode(v[i], cull, margin);
}

bool fillDrawn(std::span<const std::uint8_t> codes, std::uint32_t a, std::uint32_t b,
               std::uint32_t c) {
  if (a >= codes.size() || b >= codes.size() || c >= codes.size()) return false;
  return ((codes[a] | codes[b] | codes[c]) & kFillNotFinite) == 0 &&
         (codes[a] & codes[b] & codes[c]) == 0;
}

FillMesh fillMesh(const TriangleBatch& batch, std::vector<std::uint32_t>& scratch,
                  const WorldRect* cull, double margin, std::vector<std::uint8_t>* codes,
                  std::vector<std::uint32_t>* keptTriangles) {
  if (keptTriangles) keptTriangles->clear();
  const std::vector<glm::vec2>& v = batch.vertices;
  FillMesh mesh;
  mesh.vertices = v;
  const std::size_t n = batch.triangleCount();
  const double inf = std::numeric_limits<double>::infinity();
  const WorldRect everywhere{glm::dvec2(-inf), glm::dvec2(inf)};
  const WorldRect& r = cull ? *cull : everywhere;
  // Without a rectangle, a batch whose vertices are all finite draws every triangle it can
  // index; otherwise each vertex gets its code (fillCode) first.
  const bool coded =
      cull != nullptr || !std::all_of(v.begin(), v.end(), [](glm::vec2 p) { return finite(p); });
  if (!batch.shared && batch.indices.empty()) {
    const auto drawn = [&](std::uint32_t i) {
      const std::array<std::uint8_t, 3> corners{
          fillCode(v[i], r, margin), fillCode(v[i + 1], r, margin), fillCode(v[i + 2], r, margin)};
      return fillDrawn(corners, 0, 1, 2);
    };
    mesh.arrays = true;
    mesh.triangles = n;
    if (!coded) return mesh;
    std::uint32_t t = 0;
    while (t < n && drawn(3 * t)) ++t;
    if (t == n) return mesh;
    mesh.arrays = false;
    scratch.clear();
    for (std::uint32_t i = 0; i < 3 * n; i += 3)
      if (drawn(i)) scratch.insert(scratch.end(), {i, i + 1, i + 2});
  } else {
    const std::span<const std::uint32_t> index = batch.indexList();
    // Each vertex's side of the grown rectangle (Cohen and Sutherland's out codes) and whether
    // it is finite, in one pass: the triangles then read a byte a corner, not a point.
    std::vector<std::uint8_t> ownCodes;
    std::vector<std::uint8_t>& code = codes != nullptr ? *codes : ownCodes;
    code.resize(coded ? v.size() : 0);
    if (coded) fillCodes(v, r, margin, code);
    const auto drawn = [&](std::size_t t) {
      const std::uint32_t a = index[3 * t], b = index[3 * t + 1], c = index[3 * t + 2];
      if (!coded) return a < v.size() && b < v.size() && c < v.size();
      return fillDrawn(code, a, b, c);
    };
    std::size_t t = 0;
    while (t < n && drawn(t)) ++t;
    if (t == n) {
      mesh.indices = std::span<const std::uint32_t>(index.data(), 3 * n);
      mesh.triangles = n;
      return mesh;
    }
    scratch.assign(index.begin(), index.begin() + static_cast<std::ptrdiff_t>(3 * t));
    if (keptTriangles)
      for (std::uint32_t k = 0; k < t; ++k) keptTriangles->push_back(k);
    for (++t; t < n; ++t)
      if (drawn(t)) {
        scratch.insert(scratch.end(), index.begin() + static_cast<std::ptrdiff_t>(3 * t),
                       index.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
        if (keptTriangles) keptTriangles->push_back(static_cast<std::uint32_t>(t));
      }
  }
  mesh.indices = scratch;
  mesh.triangles = scratch.size() / 3;
  return mesh;
}

}  // namespace roadloop::render::detail
