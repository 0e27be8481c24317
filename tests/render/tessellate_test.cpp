// The GL backend's CPU half without a GL context: polylines as quads, what is drawn of triangles.
#include "roadloop/render/tessellate.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

namespace render = roadloop::render;
namespace detail = roadloop::render::detail;
using detail::ShapeVertex;
using render::Polyline;

struct Mesh {
  std::vector<ShapeVertex> vertices;
  std::vector<std::uint32_t> indices;
};

Mesh tessellate(const Polyline& line, double unitsPerPixel) {
  Mesh mesh;
  detail::PolylineScratch scratch;
  detail::tessellatePolyline(line, unitsPerPixel, mesh.vertices, mesh.indices, scratch);
  return mesh;
}

Polyline polyline(std::vector<glm::vec2> points, float widthPx, bool closed = false,
                  bool dashed = false) {
  Polyline line;
  line.points = std::move(points);
  line.widthPx = widthPx;
  line.closed = closed;
  line.dashed = dashed;
  return line;
}

glm::vec2 offset(const ShapeVertex& v) {
  return {v.offset[0], v.offset[1]};
}
glm::vec2 world(const ShapeVertex& v) {
  return {v.world[0], v.world[1]};
}

/// The shape shader's coverage of a fragment at signed distance d px from the centre line
/// (tessellate.hpp states the rule; the GLSL is in renderer.cpp).
float coverage(float d, float half) {
  return std::clamp(half + 0.5f - std::abs(d), 0.0f, 1.0f);
}

/// Whether the shader draws the dashed fragment at `arc` world units along the line.
bool dashOn(float arc, double unitsPerPixel) {
  return std::fmod(arc / unitsPerPixel, double{render::kDashPx + render::kDashGapPx}) <=
         render::kDashPx;
}

bool allFinite(const Mesh& mesh) {
  for (const ShapeVertex& v : mesh.vertices)
    for (float f :
         {v.world[0], v.world[1], v.offset[0], v.offset[1], v.line[0], v.line[1], v.line[2]})
      if (!std::isfinite(f)) return false;
  for (std::uint32_t i : mesh.indices)
    if (i >= mesh.vertices.size()) return false;
  return true;
}

TEST(Tessellate, AStraightLineIsAQuadWhoseEdgesLieHalfTheWidthAway) {
  for (const float w : {1.0f, 2.0f, 4.0f, 7.5f}) {
    const Mesh mesh = tessellate(polyline({{0, 0}, {10, 0}}, w), 0.1);
    ASSERT_EQ(mesh.vertices.size(), 4u);
    ASSERT_EQ(mesh.indices.size(), 6u);
    for (const ShapeVertex& v : mesh.vertices) {
      // Across the line only, out to w/2 plus the feathering, the distance in line.x.
      EXPECT_FLOAT_EQ(v.offset[0], 0.0f);
      EXPECT_FLOAT_EQ(std::abs(v.offset[1]), 0.5f * w + detail::kFeatherPx);
      EXPECT_FLOAT_EQ(v.line[0], v.offset[1]);
      EXPECT_FLOAT_EQ(v.line[1], 0.5f * w);
      EXPECT_FLOAT_EQ(v.line[2], -1.0f) << "solid";
    }
    // line.x grows linearly across the quad, so the drawn edge (half coverage) is at w/2.
    const float half = mesh.vertices[0].line[1];
    EXPECT_FLOAT_EQ(coverage(0.5f * w, half), 0.5f);
    EXPECT_FLOAT_EQ(coverage(0.0f, half), std::min(1.0f, 0.5f * w + 0.5f));
    EXPECT_FLOAT_EQ(coverage(0.5f * w + detail::kFeatherPx, half), 0.0f);
    // The two triangles use all four corners and span the whole quad.
    float area = 0.0f;
    for (std::size_t t = 0; t < 6; t += 3) {
      const auto corner = [&](std::size_t k) {
        const ShapeVertex& v = mesh.vertices[mesh.indices[t + k]];
        return world(v) / 0.1f + offset(v);  // pixels, y up
      };
      const glm::vec2 a = corner(0), b = corner(1), c = corner(2);
      area += 0.5f * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
    }
    EXPECT_NEAR(area, 100.0f * (w + 2.0f * detail::kFeatherPx), 1e-2f);
  }
}

TEST(Tessellate, ThinLinesAreDrawnHalfAPixelWide) {
  const Mesh mesh = tessellate(polyline({{0, 0}, {10, 0}}, 0.1f), 0.1);
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_FLOAT_EQ(mesh.vertices[0].line[1], 0.5f * detail::kMinLineWidthPx);
}

// At a join both quads' long sides stay parallel to their segments at the same distance: the
// shared vertex lies on the mitre, at reach from both segments, while the mitre is short.
TEST(Tessellate, MitredJoinsKeepBothSidesAtTheSameDistance) {
  std::mt19937 random(13);
  std::uniform_real_distribution<float> turn(-2.4f, 2.4f);  // under the 3x mitre limit
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<glm::vec2> points{{0, 0}};
    float heading = 0.0f;
    for (int i = 0; i < 6; ++i) {
      heading += turn(random);
      points.push_back(points.back() + 5.0f * glm::vec2(std::cos(heading), std::sin(heading)));
    }
    const float w = 3.0f;
    const Mesh mesh = tessellate(polyline(points, w), 0.05);
    ASSERT_EQ(mesh.vertices.size(), 2 * points.size());
    ASSERT_TRUE(allFinite(mesh));
    const float reach = 0.5f * w + detail::kFeatherPx;
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
      const glm::vec2 in = glm::normalize(points[i] - points[i - 1]);
      const glm::vec2 out = glm::normalize(points[i + 1] - points[i]);
      const glm::vec2 nIn{-in.y, in.x}, nOut{-out.y, out.x};
      for (std::size_t side = 0; side < 2; ++side) {
        const ShapeVertex& v = mesh.vertices[2 * i + side];
        const float sign = side == 0 ? 1.0f : -1.0f;
        EXPECT_NEAR(glm::dot(offset(v), nIn), sign * reach, 1e-3f) << trial << " " << i;
        EXPECT_NEAR(glm::dot(offset(v), nOut), sign * reach, 1e-3f) << trial << " " << i;
      }
    }
  }
}

TEST(Tessellate, ARightAngleMitresByTheSquareRootOfTwo) {
  const Mesh mesh = tessellate(polyline({{0, 0}, {10, 0}, {10, 10}}, 2.0f), 0.1);
  ASSERT_EQ(mesh.vertices.size(), 6u);
  const float reach = 1.0f + detail::kFeatherPx;
  EXPECT_NEAR(mesh.vertices[2].offset[0], -reach, 1e-5f);  // left of a left turn: inside
  EXPECT_NEAR(mesh.vertices[2].offset[1], reach, 1e-5f);
  EXPECT_NEAR(glm::length(offset(mesh.vertices[3])), reach * std::numbers::sqrt2_v<float>, 1e-5f);
}

TEST(Tessellate, SharpJoinsAreCutAtTheMitreLimitAndHairpinsGetNone) {
  // A turn of 170 degrees would mitre 11x: cut to kMaxMiter.
  const float a = 170.0f * std::numbers::pi_v<float> / 180.0f;
  const Mesh sharp =
      tessellate(polyline({{0, 0}, {10, 0}, {10 + 10 * std::cos(a), 10 * std::sin(a)}}, 2.0f), 0.1);
  ASSERT_EQ(sharp.vertices.size(), 6u);
  const float reach = 1.0f + detail::kFeatherPx;
  EXPECT_NEAR(glm::length(offset(sharp.vertices[2])), detail::kMaxMiter * reach, 1e-4f);
  // Straight back: the incoming normal, no NaN.
  const Mesh hairpin = tessellate(polyline({{0, 0}, {10, 0}, {0, 0}}, 2.0f), 0.1);
  ASSERT_EQ(hairpin.vertices.size(), 6u);
  ASSERT_TRUE(allFinite(hairpin));
  EXPECT_NEAR(hairpin.vertices[2].offset[0], 0.0f, 1e-6f);
  EXPECT_NEAR(hairpin.vertices[2].offset[1], reach, 1e-6f);
}

TEST(Tessellate, AClosedLineRepeatsItsFirstPointAndMitresIt) {
  const Mesh mesh = tessellate(polyline({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 2.0f, true), 0.1);
  ASSERT_EQ(mesh.vertices.size(), 10u);  // 4 points + the first again, two vertices each
  EXPECT_EQ(mesh.indices.size(), 4u * 6u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(world(mesh.vertices[k]), world(mesh.vertices[8 + k]));
    EXPECT_EQ(offset(mesh.vertices[k]), offset(mesh.vertices[8 + k]));
  }
  // The corner at point 0 is mitred like the others: left of a ccw ring is inside.
  const float reach = 1.0f + detail::kFeatherPx;
  EXPECT_NEAR(mesh.vertices[0].offset[0], reach, 1e-5f);
  EXPECT_NEAR(mesh.vertices[0].offset[1], reach, 1e-5f);
  // A closing point equal to the first is dropped: the same mesh.
  const Mesh repeated =
      tessellate(polyline({{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}, 2.0f, true), 0.1);
  ASSERT_EQ(repeated.vertices.size(), mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    EXPECT_EQ(offset(repeated.vertices[i]), offset(mesh.vertices[i])) << i;
}

TEST(Tessellate, DashesCover8Of13PixelsAlongTheWholeLine) {
  // 260 px in three segments of unequal length with two corners; 0.2 world units per pixel.
  const double upp = 0.2;
  const std::vector<glm::vec2> points{{0, 0}, {20, 0}, {20, 17}, {5, 17}};  // 52 units
  const Mesh mesh = tessellate(polyline(points, 2.0f, false, true), upp);
  ASSERT_EQ(mesh.vertices.size(), 8u);
  // Arc length runs on across the corners: the pattern does not restart at each segment.
  const std::vector<float> arcs{0.0f, 20.0f, 37.0f, 52.0f};
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    EXPECT_FLOAT_EQ(mesh.vertices[2 * i].line[2], arcs[i]);
    EXPECT_FLOAT_EQ(mesh.vertices[2 * i + 1].line[2], arcs[i]);
  }
  // Sampled evenly along the centre line, arc interpolated between the vertices as the
  // shader's inputs are.
  int on = 0;
  const int samples = 100000;
  for (int k = 0; k < samples; ++k) {
    const float at = arcs.back() * (static_cast<float>(k) + 0.5f) / samples;
    std::size_t s = 0;
    while (at > arcs[s + 1]) ++s;
    const float u = (at - arcs[s]) / (arcs[s + 1] - arcs[s]);
    const float arc =
        mesh.vertices[2 * s].line[2] * (1.0f - u) + mesh.vertices[2 * s + 2].line[2] * u;
    if (dashOn(arc, upp)) ++on;
  }
  EXPECT_NEAR(static_cast<double>(on) / samples, 8.0 / 13.0, 2e-3);
}

// The arc lengths of a long dashed line (blocks of kSimplifyBlock points, whose lengths are
// summed in float lanes) against lengths summed in double: each point's arc within a float's
// rounding of the whole line's, seen whole and seen culled (the measures per block).
TEST(Tessellate, LongDashedLinesCarryTheirArcLengths) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const std::size_t n = 5 * detail::kSimplifyBlock + static_cast<std::size_t>(unit(rng) * 3000);
    std::vector<glm::vec2> points;
    glm::vec2 p{0.0f};
    for (std::size_t i = 0; i < n; ++i) {
      p += glm::vec2(static_cast<float>(unit(rng) * 2.0 - 0.5),
                     static_cast<float>(unit(rng) * 3.0 - 1.5));
      points.push_back(p);
    }
    std::vector<double> arc(n, 0.0);
    for (std::size_t i = 1; i < n; ++i)
      arc[i] = arc[i - 1] + glm::length(glm::dvec2(points[i]) - glm::dvec2(points[i - 1]));
    const Polyline line = polyline(points, 2.0f, false, true);
    const double upp = 1e-4;  // every point kept
    const double tolerance = 1e-5 * arc.back();
    // Whole.
    const Mesh mesh = tessellate(line, upp);
    ASSERT_EQ(mesh.vertices.size(), 2 * n);
    for (std::size_t i = 0; i < n; i += 7)
      ASSERT_NEAR(mesh.vertices[2 * i].line[2], arc[i], tolerance) << "point " << i;
    // Culled to a rectangle around a point of the fourth block, measured twice (the second
    // time from the kept measures).
    const glm::dvec2 at = glm::dvec2(points[3 * detail::kSimplifyBlock + 100]);
    const detail::WorldRect rect{at - glm::dvec2(3.0), at + glm::dvec2(3.0)};
    detail::LineBlocks measures;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<ShapeVertex> vertices;
      std::vector<std::uint32_t> indices;
      detail::PolylineScratch scratch;
      detail::tessellatePolyline(line, upp, vertices, indices, scratch, &rect, &measures);
      ASSERT_FALSE(vertices.empty());
      std::size_t matched = 0;
      for (const ShapeVertex& v : vertices) {
        // The point this vertex lies on: its world position is the point's.
        const glm::vec2 w{v.world[0], v.world[1]};
        for (std::size_t i = 0; i < n; ++i) {
          if (points[i] != w) continue;
          EXPECT_NEAR(v.line[2], arc[i], tolerance) << "point " << i << " pass " << pass;
          ++matched;
          break;
        }
      }
      EXPECT_GT(matched, 10u);
    }
  }
}

TEST(Tessellate, DegenerateInputDrawsNothingOrStaysFinite) {
  const double upp = 0.1;
  EXPECT_TRUE(tessellate(polyline({}, 2.0f), upp).vertices.empty());
  EXPECT_TRUE(tessellate(polyline({{1, 1}}, 2.0f), upp).vertices.empty()) << "one point";
  EXPECT_TRUE(tessellate(polyline({{1, 1}, {1, 1}, {1, 1}}, 2.0f, true), upp).vertices.empty())
      << "one point repeated";
  EXPECT_TRUE(tessellate(polyline({{1, 1}, {1.01f, 1}}, 2.0f), upp).vertices.empty())
      << "under half a pixel long";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(tessellate(polyline({{0, 0}, {10, 0}}, nan), upp).vertices.empty());
  EXPECT_TRUE(tessellate(polyline({{0, 0}, {10, 0}}, inf), upp).vertices.empty());

  // Repeated points and zero-length segments are merged away.
  const Mesh repeated =
      tessellate(polyline({{0, 0}, {0, 0}, {5, 0}, {5, 0}, {5, 0}, {10, 0}, {10, 0}}, 2.0f), upp);
  EXPECT_EQ(repeated.vertices.size(), 6u);
  EXPECT_TRUE(allFinite(repeated));
  // Non-finite points are skipped.
  const Mesh holes = tessellate(polyline({{0, 0}, {nan, 0}, {5, inf}, {10, 0}}, 2.0f), upp);
  EXPECT_EQ(holes.vertices.size(), 4u);
  EXPECT_TRUE(allFinite(holes));
  // With no merging at all (a zero or NaN scale) zero-length segments stay, still finite.
  for (const double scale : {0.0, std::numeric_limits<double>::quiet_NaN()}) {
    const Mesh kept =
        tessellate(polyline({{0, 0}, {0, 0}, {5, 0}, {5, 0}, {5, 5}}, 2.0f, true, true), scale);
    EXPECT_EQ(kept.vertices.size(), 2u * 6u) << scale;
    EXPECT_TRUE(allFinite(kept)) << scale;
  }
  // Negative widths draw the thinnest line.
  const Mesh negative = tessellate(polyline({{0, 0}, {10, 0}}, -3.0f), upp);
  ASSERT_EQ(negative.vertices.size(), 4u);
  EXPECT_FLOAT_EQ(negative.vertices[0].line[1], 0.5f * detail::kMinLineWidthPx);
}

TEST(Tessellate, IndicesCountFromTheStartOfTheVertices) {
  std::vector<ShapeVertex> vertices(7);
  std::vector<std::uint32_t> indices;
  detail::PolylineScratch scratch;
  detail::tessellatePolyline(polyline({{0, 0}, {10, 0}}, 2.0f), 0.1, vertices, indices, scratch);
  ASSERT_EQ(vertices.size(), 11u);
  EXPECT_EQ(*std::min_element(indices.begin(), indices.end()), 7u);
  EXPECT_EQ(*std::max_element(indices.begin(), indices.end()), 10u);
}

TEST(Simplify, MergesPointsUnderHalfAPixelAndKeepsTheLastOne) {
  // Three blocks of kSimplifyBlock points, 0.001 apart.
  Polyline line;
  const int n = 2 * static_cast<int>(detail::kSimplifyBlock) + 1000;
  for (int i = 0; i <= n; ++i) line.points.push_back({0.001f * static_cast<float>(i), 0.0f});
  std::vector<glm::vec2> out;
  EXPECT_FALSE(detail::simplifyPolyline(line, 0.1, out));
  // Each unit at 0.1 units per pixel is 10 px: a point at least every half pixel, about 20 a
  // unit, and each block starts with one of its own.
  const double units = 0.001 * n;
  EXPECT_GE(out.size(), static_cast<std::size_t>(20.0 * units) - 1);
  EXPECT_LE(out.size(), static_cast<std::size_t>(20.0 * units) + 1 + 2);
  EXPECT_EQ(out.front(), line.points.front());
  EXPECT_EQ(out.back(), line.points.back());
  std::size_t starts = 0;
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    const std::size_t at = static_cast<std::size_t>(
        std::find(line.points.begin(), line.points.end(), out[i]) - line.points.begin());
    if (at % detail::kSimplifyBlock == 0) {
      ++starts;
      continue;
    }
    EXPECT_GE(glm::distance(out[i - 1], out[i]), 0.05f - 1e-6f) << i;
  }
  EXPECT_EQ(starts, 2u);
  // Closed needs three points left.
  line.points = {{0, 0}, {1, 0}};
  line.closed = true;
  EXPECT_FALSE(detail::simplifyPolyline(line, 0.1, out));
  line.points = {{0, 0}, {1, 0}, {1, 1}};
  EXPECT_TRUE(detail::simplifyPolyline(line, 0.1, out));
}

// The fill is uploaded from the batch's own arrays when every triangle is drawn.
TEST(FillMesh, ACleanBatchIsViewedNotCopied) {
  render::TriangleBatch indexed;
  indexed.vertices = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  indexed.indices = {0, 1, 2, 2, 1, 3, 0};  // a stray index at the end
  std::vector<std::uint32_t> scratch;
  detail::FillMesh mesh = detail::fillMesh(indexed, scratch);
  EXPECT_FALSE(mesh.arrays);
  EXPECT_EQ(mesh.triangles, 2u);
  EXPECT_EQ(mesh.vertices.data(), indexed.vertices.data());
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.indices.data(), indexed.indices.data());
  EXPECT_EQ(mesh.indices.size(), 6u);
  EXPECT_TRUE(scratch.empty());

  render::TriangleBatch arrays;
  arrays.vertices = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};  // one triangle and a stray vertex
  mesh = detail::fillMesh(arrays, scratch);
  EXPECT_TRUE(mesh.arrays);
  EXPECT_EQ(mesh.triangles, 1u);
  EXPECT_EQ(mesh.vertices.data(), arrays.vertices.data());
  EXPECT_TRUE(mesh.indices.empty());
  EXPECT_TRUE(scratch.empty());

  EXPECT_EQ(detail::fillMesh(render::TriangleBatch{}, scratch).triangles, 0u);
}

// A triangle with a non-finite corner or an index out of range goes; the others stay, in order.
TEST(FillMesh, TrianglesThatCannotBeDrawnAreLeftOut) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  render::TriangleBatch arrays;
  arrays.vertices = {
      {0, 0}, {1, 0}, {0, 1}, {nan, 0}, {1, 1},
      {2, 2}, {3, 3}, {4, 3}, {3, 4},   {9, 9}};  // a NaN triangle and a stray vertex at the end
  std::vector<std::uint32_t> scratch;
  detail::FillMesh mesh = detail::fillMesh(arrays, scratch);
  EXPECT_FALSE(mesh.arrays);
  EXPECT_EQ(mesh.triangles, 2u);
  EXPECT_EQ(mesh.vertices.data(), arrays.vertices.data());
  EXPECT_EQ(std::vector<std::uint32_t>(mesh.indices.begin(), mesh.indices.end()),
            (std::vector<std::uint32_t>{0, 1, 2, 6, 7, 8}));

  render::TriangleBatch indexed;
  const float inf = std::numeric_limits<float>::infinity();
  indexed.vertices = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {inf, 2}};
  indexed.indices = {0, 1, 2, 1, 3, 4, 2, 1, 3, 3, 1, 9, 0, 2, 3};
  mesh = detail::fillMesh(indexed, scratch);
  EXPECT_FALSE(mesh.arrays);
  EXPECT_EQ(mesh.triangles, 3u);
  EXPECT_EQ(mesh.vertices.size(), 5u);
  EXPECT_EQ(std::vector<std::uint32_t>(mesh.indices.begin(), mesh.indices.end()),
            (std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3, 0, 2, 3}));
  EXPECT_EQ(mesh.indices.data(), scratch.data());
  // What the SVG backend and tests read: corners, or none for an index out of range.
  EXPECT_EQ(indexed.triangleCount(), 5u);
  EXPECT_EQ(indexed.triangle(2), (std::array<glm::vec2, 3>{{{0, 1}, {1, 0}, {1, 1}}}));
  EXPECT_FALSE(indexed.triangle(3));
}

}  // namespace

/// A quad of a tessellation: the four vertices its two triangles use, in index order.
using Quad = std::array<ShapeVertex, 6>;

std::vector<Quad> quads(const Mesh& mesh) {
  std::vector<Quad> out;
  for (std::size_t i = 0; i + 6 <= mesh.indices.size(); i += 6) {
    Quad q;
    for (std::size_t k = 0; k < 6; ++k) q[k] = mesh.vertices.at(mesh.indices[i + k]);
    out.push_back(q);
  }
  return out;
}

bool sameVertex(const ShapeVertex& a, const ShapeVertex& b) {
  return std::memcmp(&a, &b, sizeof(ShapeVertex)) == 0;
}
/// The same indices and the same vertices, bit for bit.
bool same(const Mesh& a, const Mesh& b) {
  return a.indices == b.indices && a.vertices.size() == b.vertices.size() &&
         std::equal(a.vertices.begin(), a.vertices.end(), b.vertices.begin(), sameVertex);
}
bool sameQuad(const Quad& a, const Quad& b) {
  for (std::size_t k = 0; k < 6; ++k)
    if (!sameVertex(a[k], b[k])) return false;
  return true;
}

/// Whether the quad's corners, placed as the shader places them (world + offset pixels), have
/// a box that meets the rectangle.
bool reaches(const Quad& q, const detail::WorldRect& r, double unitsPerPixel) {
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const ShapeVertex& v : q) {
    const glm::dvec2 p = glm::dvec2(world(v)) + glm::dvec2(offset(v)) * unitsPerPixel;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return hi.x >= r.lo.x && lo.x <= r.hi.x && hi.y >= r.lo.y && lo.y <= r.hi.y;
}

// Culled to a rectangle, a line keeps, in order and bit for bit, the quads of the whole line
// that can cover a pixel in it, and perhaps a few more next to them: random wiggly lines, open
// and closed, solid and dashed, against random rectangles.
/// Checks that `line` culled to `rect` keeps, in order and bit for bit, a subsequence of the
/// whole line's quads holding every quad that reaches the rectangle; returns how many went.
int checkCulled(const Polyline& line, double upp, const detail::WorldRect& rect,
                const std::string& what) {
  const Mesh whole = tessellate(line, upp);
  Mesh culled;
  detail::PolylineScratch scratch;
  detail::tessellatePolyline(line, upp, culled.vertices, culled.indices, scratch, &rect);
  const std::vector<Quad> all = quads(whole), kept = quads(culled);
  int dropped = 0;
  std::size_t k = 0;
  for (const Quad& q : all) {
    if (k < kept.size() && sameQuad(q, kept[k])) {
      ++k;
      continue;
    }
    EXPECT_FALSE(reaches(q, rect, upp)) << what << ": a quad in view was culled";
    ++dropped;
  }
  EXPECT_EQ(k, kept.size()) << what << ": a culled quad is not one of the line's";
  return dropped;
}

TEST(Tessellate, CulledLinesKeepExactlyTheQuadsThatReachTheRectangle) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int dropped = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<glm::vec2> points;
    // Short lines and lines of many blocks (kSimplifyBlock), whose far blocks are skipped.
    const int n = 2 + static_cast<int>(unit(rng) * (trial % 4 == 0 ? 400 : 12000));
    glm::vec2 p{0.0f};
    for (int i = 0; i < n; ++i) {
      p += glm::vec2(static_cast<float>(unit(rng) * 2.0 - 0.7),
                     static_cast<float>(unit(rng) * 2.0 - 1.0));
      points.push_back(p);
    }
    if (trial % 7 == 0) points.push_back(points[points.size() / 2]);  // a hairpin
    const Polyline line =
        polyline(points, static_cast<float>(0.5 + unit(rng) * 6.0), trial % 2 == 0, trial % 3 == 0);
    const double upp = 0.01 + unit(rng) * 0.3;
    detail::WorldRect rect;
    rect.lo =
        glm::dvec2(p) * unit(rng) + glm::dvec2(unit(rng) * 10.0 - 5.0, unit(rng) * 10.0 - 5.0);
    rect.hi = rect.lo + glm::dvec2(unit(rng) * 20.0, unit(rng) * 20.0);
    dropped += checkCulled(line, upp, rect, "trial " + std::to_string(trial));
  }
  EXPECT_GT(dropped, 10000);  // the rectangles do cut the lines

  // Small rectangles next to where a block of kSimplifyBlock points starts, on lines of long
  // segments: the joins there see the block before, which is worked out though it shows
  // nothing; closed lines whose last block is a last point equal to the first.
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t blocks = 4 + static_cast<std::size_t>(unit(rng) * 4);
    const bool closed = trial % 2 == 0;
    std::vector<glm::vec2> points;
    glm::vec2 p{0.0f};
    for (std::size_t i = 0; i < blocks * detail::kSimplifyBlock; ++i) {
      p += glm::vec2(static_cast<float>(unit(rng) * 8.0 - 2.0),
                     static_cast<float>(unit(rng) * 8.0 - 4.0));
      points.push_back(p);
    }
    if (closed && trial % 4 == 0) points.push_back(points.front());
    if (trial % 5 == 0) {  // points that are not finite: the line is drawn through the others
      const float nan = std::numeric_limits<float>::quiet_NaN();
      points[points.size() / 3] = glm::vec2(nan, 1.0f);
      points[points.size() / 2].y = std::numeric_limits<float>::infinity();
    }
    const Polyline line = polyline(points, 3.0f, closed, trial % 3 != 0);
    const std::size_t start =
        (1 + static_cast<std::size_t>(unit(rng) * static_cast<double>(blocks - 1))) *
        detail::kSimplifyBlock;
    const glm::dvec2 at = glm::dvec2(points[std::min(start, points.size() - 1)]) +
                          glm::dvec2(unit(rng) * 16.0 - 8.0, unit(rng) * 16.0 - 8.0);
    const double size = 0.05 + unit(rng) * 2.0;
    const detail::WorldRect rect{at, at + glm::dvec2(size)};
    dropped += checkCulled(line, 0.05, rect, "block start trial " + std::to_string(trial));
  }
}

// A straight line of six blocks with one spike, seen only where the spike's tip is: the
// tip's block is found by its box, whatever the tip's place among the lanes the box is
// measured in, whichever way it points, and dashed or not (a dashed line's boxes are measured
// with its lengths).
TEST(Tessellate, ASpikeIsFoundByItsBlocksBox) {
  const std::size_t n = 6 * detail::kSimplifyBlock;
  const std::array<glm::vec2, 4> ways{{{-50, 0}, {50, 0}, {0, -50}, {0, 50}}};
  for (std::size_t lane = 0; lane < 8; ++lane) {
    for (const glm::vec2 way : ways) {
      for (const bool dashed : {false, true}) {
        std::vector<glm::vec2> points;
        for (std::size_t i = 0; i < n; ++i) points.emplace_back(static_cast<float>(i), 0.0f);
        const std::size_t tip = 2 * detail::kSimplifyBlock + 300 + lane;
        points[tip] += way;
        const glm::dvec2 at{points[tip]};
        const detail::WorldRect rect{at - glm::dvec2(0.5), at + glm::dvec2(0.5)};
        const int dropped = checkCulled(polyline(points, 1.0f, false, dashed), 0.01, rect,
                                        "lane " + std::to_string(lane));
        EXPECT_GT(dropped, 0);
      }
    }
  }
}

// What a block of kSimplifyBlock points keeps depends on it alone: moving a point changes the
// points kept of its own block only (the line's ends aside), so a view redraws its part of a
// long line without simplifying the rest.
TEST(Simplify, ABlockKeepsWhatItKeepsWhateverTheOthersHold) {
  std::mt19937 rng(5);
  std::normal_distribution<float> step(0.0f, 0.03f);
  Polyline line;
  glm::vec2 p{0.0f};
  for (std::size_t i = 0; i < 10 * detail::kSimplifyBlock; ++i) {
    p += glm::vec2(0.02f + step(rng), step(rng));
    line.points.push_back(p);
  }
  std::vector<glm::vec2> before, after;
  detail::simplifyPolyline(line, 0.1, before);
  const std::vector<glm::vec2> original = line.points;
  const std::size_t moved = 4 * detail::kSimplifyBlock + 17;
  line.points[moved] += glm::vec2(0.3f, -0.2f);
  detail::simplifyPolyline(line, 0.1, after);
  const auto blockOf = [](const std::vector<glm::vec2>& points, glm::vec2 q) {
    const auto at = std::find(points.begin(), points.end(), q) - points.begin();
    return static_cast<std::size_t>(at) / detail::kSimplifyBlock;
  };
  std::vector<glm::vec2> keptBefore, keptAfter;
  for (const glm::vec2& q : before)
    if (blockOf(original, q) != 4) keptBefore.push_back(q);
  for (const glm::vec2& q : after)
    if (blockOf(line.points, q) != 4) keptAfter.push_back(q);
  EXPECT_EQ(keptBefore, keptAfter);
  EXPECT_NE(before, after);
}

// Measures kept between calls (LineBlocks) give what measuring afresh gives, once the points
// changed are named: random changes of runs of points, at block starts and ends, at the ends of
// open and closed lines, solid and dashed; then a change of size, and points that are not
// finite, which are measured afresh.
TEST(Tessellate, KeptMeasuresGiveWhatFreshOnesGive) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int cut = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<glm::vec2> points;
    glm::vec2 p{0.0f};
    const std::size_t n = (4 + static_cast<std::size_t>(unit(rng) * 6)) * detail::kSimplifyBlock +
                          static_cast<std::size_t>(unit(rng) * 50);
    for (std::size_t i = 0; i < n; ++i) {
      p += glm::vec2(static_cast<float>(unit(rng) * 2.0 - 0.5),
                     static_cast<float>(unit(rng) * 2.0 - 1.0));
      points.push_back(p);
    }
    Polyline line = polyline(points, 2.0f, trial % 2 == 0, trial % 3 != 0);
    const double upp = 0.05;
    detail::LineBlocks measures;
    detail::PolylineScratch scratch;
    const auto culled = [&](const detail::WorldRect& rect, detail::LineBlocks* m) {
      Mesh mesh;
      detail::tessellatePolyline(line, upp, mesh.vertices, mesh.indices, scratch, &rect, m);
      return mesh;
    };
    for (int step = 0; step < 12; ++step) {
      // A run of points moved: near a block's start or end, the line's ends, or anywhere.
      const std::size_t block =
          static_cast<std::size_t>(unit(rng) * static_cast<double>(n / detail::kSimplifyBlock));
      std::size_t first =
          step % 4 == 0   ? block * detail::kSimplifyBlock
          : step % 4 == 1 ? block * detail::kSimplifyBlock + detail::kSimplifyBlock - 1
          : step % 4 == 2 ? (step % 8 == 2 ? 0 : n - 1)
                          : static_cast<std::size_t>(unit(rng) * static_cast<double>(n));
      first = std::min(first, n - 1);
      const std::size_t last = std::min(n - 1, first + static_cast<std::size_t>(unit(rng) * 3));
      for (std::size_t j = first; j <= last; ++j)
        line.points[j] += glm::vec2(static_cast<float>(unit(rng) * 6.0 - 3.0),
                                    static_cast<float>(unit(rng) * 6.0 - 3.0));
      measures.markChanged(first, last);
      // A view round the moved points (or elsewhere), so what is drawn depends on them.
      const glm::dvec2 at = glm::dvec2(line.points[step % 3 == 0 ? first : (first * 7) % n]);
      const detail::WorldRect rect{at - glm::dvec2(5.0), at + glm::dvec2(5.0)};
      const Mesh kept = culled(rect, &measures);
      const Mesh fresh = culled(rect, nullptr);
      EXPECT_TRUE(same(kept, fresh)) << "trial " << trial << " step " << step;
      if (fresh.indices.size() < 6 * n / 2) ++cut;
    }
    // Another size, then a point that is not finite: measured afresh, still equal.
    line.points.push_back(line.points.back() + glm::vec2(1.0f));
    const detail::WorldRect rect{glm::dvec2(line.points[n / 2]) - glm::dvec2(5.0),
                                 glm::dvec2(line.points[n / 2]) + glm::dvec2(5.0)};
    EXPECT_TRUE(same(culled(rect, &measures), culled(rect, nullptr))) << trial;
    line.points[n / 3].x = std::numeric_limits<float>::quiet_NaN();
    measures.markChanged(n / 3, n / 3);
    EXPECT_TRUE(same(culled(rect, &measures), culled(rect, nullptr))) << trial;
    line.points[n / 3].x = 0.0f;
    measures.markChanged(n / 3, n / 3);
    EXPECT_TRUE(same(culled(rect, &measures), culled(rect, nullptr))) << trial;
  }
  EXPECT_GT(cut, 300);  // the views do leave most of each line out
}

// fillCodes (four points at a time) gives fillCode's code for every point: points on a
// rectangle's sides, a float's step inside and outside them, bounds between two floats, bounds
// beyond float's range, points that are not finite, every length of the tail.
TEST(FillMesh, FillCodesAreFillCodesCodes) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    detail::WorldRect rect;
    rect.lo = glm::dvec2(unit(rng) * 20.0 - 10.0, unit(rng) * 20.0 - 10.0);
    rect.hi = rect.lo + glm::dvec2(unit(rng) * 10.0, unit(rng) * 10.0);
    if (trial % 5 == 1)
      rect.lo.x = std::nextafter(static_cast<double>(static_cast<float>(rect.lo.x)), 1e9);
    if (trial % 7 == 2) rect = {glm::dvec2(-1e300), glm::dvec2(1e300)};
    if (trial % 11 == 3) rect = {glm::dvec2(1e300), glm::dvec2(-1e300)};
    const double margin = trial % 3 == 0 ? 0.0 : unit(rng) * 0.1;
    const float sides[4] = {
        static_cast<float>(rect.lo.x - margin), static_cast<float>(rect.lo.y - margin),
        static_cast<float>(rect.hi.x + margin), static_cast<float>(rect.hi.y + margin)};
    std::vector<glm::vec2> points(static_cast<std::size_t>(trial % 13 + unit(rng) * 60));
    for (glm::vec2& p : points) {
      for (int axis = 0; axis < 2; ++axis) {
        float c = static_cast<float>(unit(rng) * 30.0 - 15.0);
        const int pick = static_cast<int>(unit(rng) * 10);
        if (pick < 4) c = sides[2 * static_cast<int>(unit(rng) * 2) + axis];  // on a side
        if (pick == 4) c = std::nextafter(c, inf);
        if (pick == 5) c = std::nextafter(c, -inf);
        if (pick == 6 && unit(rng) < 0.2) c = unit(rng) < 0.5 ? nan : -inf;
        p[axis] = c;
      }
    }
    std::vector<std::uint8_t> codes(points.size(), 0xee);
    detail::fillCodes(points, rect, margin, codes);
    for (std::size_t i = 0; i < points.size(); ++i, ++checked)
      ASSERT_EQ(codes[i], detail::fillCode(points[i], rect, margin))
          << "trial " << trial << " point " << i << " (" << points[i].x << ", " << points[i].y
          << ")";
  }
  EXPECT_GT(checked, 10000);
}

// Points inserted or erased (a vertex in or out of a ring, its span of the preview): the
// blocks wholly before the change keep their measures (LineBlocks::markResized), and what is
// drawn is what fresh measures give, at a block's start or end, the line's ends or anywhere.
TEST(Tessellate, KeptMeasuresSurviveInsertsAndErases) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto step = [&] {
    return glm::vec2(static_cast<float>(unit(rng) * 2.0 - 0.5),
                     static_cast<float>(unit(rng) * 2.0 - 1.0));
  };
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<glm::vec2> points;
    glm::vec2 p{0.0f};
    const std::size_t n0 = (4 + static_cast<std::size_t>(unit(rng) * 5)) * detail::kSimplifyBlock;
    for (std::size_t i = 0; i < n0; ++i) points.push_back(p += step());
    Polyline line = polyline(points, 2.0f, trial % 2 == 0, trial % 3 != 0);
    detail::LineBlocks measures;
    detail::PolylineScratch scratch;
    const auto culled = [&](const detail::WorldRect& rect, detail::LineBlocks* m) {
      Mesh mesh;
      detail::tessellatePolyline(line, 0.05, mesh.vertices, mesh.indices, scratch, &rect, m);
      return mesh;
    };
    for (int edit = 0; edit < 16; ++edit) {
      std::vector<glm::vec2>& q = line.points;
      const std::size_t n = q.size();
      const std::size_t block =
          static_cast<std::size_t>(unit(rng) * static_cast<double>(n / detail::kSimplifyBlock));
      std::size_t at = edit % 4 == 0   ? block * detail::kSimplifyBlock
                       : edit % 4 == 1 ? block * detail::kSimplifyBlock + detail::kSimplifyBlock - 1
                       : edit % 4 == 2
                           ? (edit % 8 == 2 ? 0 : n - 1)
                           : static_cast<std::size_t>(unit(rng) * static_cast<double>(n));
      at = std::min(at, n - 1);
      const std::size_t count = 1 + static_cast<std::size_t>(unit(rng) * 9);
      if (edit % 2 == 0) {
        std::vector<glm::vec2> added(count);
        for (glm::vec2& a : added) a = q[at] + step();
        q.insert(q.begin() + static_cast<std::ptrdiff_t>(at), added.begin(), added.end());
      } else {
        q.erase(q.begin() + static_cast<std::ptrdiff_t>(at),
                q.begin() + static_cast<std::ptrdiff_t>(std::min(n, at + count)));
      }
      measures.markResized(at, q.size());
      const glm::dvec2 c = glm::dvec2(q[std::min(at, q.size() - 1)]);
      const detail::WorldRect rect{c - glm::dvec2(5.0), c + glm::dvec2(5.0)};
      const Mesh kept = culled(rect, &measures);
      EXPECT_TRUE(same(kept, culled(rect, nullptr))) << "trial " << trial << " edit " << edit;
      // And a view elsewhere, beyond the change.
      const glm::dvec2 far = glm::dvec2(q[(at + q.size() / 2) % q.size()]);
      const detail::WorldRect there{far - glm::dvec2(5.0), far + glm::dvec2(5.0)};
      EXPECT_TRUE(same(culled(there, &measures), culled(there, nullptr)))
          << "trial " << trial << " edit " << edit << " elsewhere";
    }
  }
}

// Culled to a rectangle, a fill keeps, in order, the triangles whose box meets it grown by the
// margin; the rest go, and a batch left whole is still viewed, not copied.
TEST(FillMesh, CulledTrianglesAreThoseWhoseBoxMeetsTheRectangle) {
  render::TriangleBatch indexed;
  for (int i = 0; i < 20; ++i) {
    indexed.vertices.push_back({static_cast<float>(i), 0.0f});
    indexed.vertices.push_back({static_cast<float>(i), 1.0f});
  }
  for (std::uint32_t i = 0; i + 3 < 40; i += 2)
    indexed.indices.insert(indexed.indices.end(), {i, i + 2, i + 1});
  std::vector<std::uint32_t> scratch;
  const detail::WorldRect rect{{4.5, 0.2}, {7.2, 0.4}};
  detail::FillMesh mesh = detail::fillMesh(indexed, scratch, &rect, 0.25);
  // Triangle t spans x in [t, t + 1]: those meeting [4.25, 7.45] are 4..7.
  std::vector<std::uint32_t> expected;
  for (std::uint32_t t = 4; t <= 7; ++t)
    expected.insert(expected.end(), {2 * t, 2 * t + 2, 2 * t + 1});
  EXPECT_EQ(std::vector<std::uint32_t>(mesh.indices.begin(), mesh.indices.end()), expected);
  EXPECT_EQ(mesh.triangles, 4u);

  const detail::WorldRect everything{{-1.0, -1.0}, {30.0, 2.0}};
  mesh = detail::fillMesh(indexed, scratch, &everything, 0.0);
  EXPECT_EQ(mesh.indices.data(), indexed.indices.data());
  EXPECT_EQ(mesh.triangles, 19u);

  render::TriangleBatch arrays;
  arrays.vertices = {{0, 0}, {1, 0}, {0, 1}, {10, 10}, {11, 10}, {10, 11}};
  mesh = detail::fillMesh(arrays, scratch, &rect, 0.0);
  EXPECT_FALSE(mesh.arrays);
  EXPECT_EQ(std::vector<std::uint32_t>(mesh.indices.begin(), mesh.indices.end()),
            (std::vector<std::uint32_t>{}));
  // Not finite, out of range and out of view all go together.
  render::TriangleBatch mixed = indexed;
  mixed.vertices[11].x = std::numeric_limits<float>::quiet_NaN();  // triangle 5
  mixed.indices[3 * 7 + 1] = 99;                                   // triangle 7
  std::vector<std::uint8_t> codes;
  mesh = detail::fillMesh(mixed, scratch, &rect, 0.25, &codes);
  EXPECT_EQ(std::vector<std::uint32_t>(mesh.indices.begin(), mesh.indices.end()),
            (std::vector<std::uint32_t>{8, 10, 9, 12, 14, 13}));
  EXPECT_EQ(codes.size(), mixed.vertices.size());

  const detail::WorldRect nearTheSecond{{9.0, 9.0}, {9.9, 9.9}};
  mesh = detail::fillMesh(arrays, scratch, &nearTheSecond, 0.2);
  EXPECT_EQ(std::vector<std::uint32_t>(mesh.indices.begin(), mesh.indices.end()),
            (std::vector<std::uint32_t>{3, 4, 5}));
}
