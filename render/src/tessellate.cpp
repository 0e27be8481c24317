#include "roadloop/render/tessellate.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace roadloop::render::detail {

namespace {

bool finite(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

void packColor(const Color& c, std::uint8_t out[4]) {
  const std::array<std::uint8_t, 4> rgba = toRgba8(c);
  std::copy(rgba.begin(), rgba.end(), out);
}

}  // namespace

bool simplifyPolyline(const Polyline& line, double unitsPerPixel, std::vector<glm::vec2>& out) {
  // A ring of 10^6 vertices becomes what the screen can show.
  out.clear();
  const double minStep = 0.5 * unitsPerPixel;
  for (const glm::vec2& p : line.points) {
    if (!finite(p)) continue;
    if (!out.empty() && glm::distance(glm::dvec2(out.back()), glm::dvec2(p)) < minStep) continue;
    out.push_back(p);
  }
  if (!line.points.empty() && finite(line.points.back()) && !out.empty() &&
      out.back() != line.points.back() && out.size() >= 2)
    out.back() = line.points.back();
  const bool closed = line.closed && out.size() >= 3;
  if (closed && out.front() == out.back()) out.pop_back();
  return closed;
}

void tessellatePolyline(const Polyline& line, double unitsPerPixel,
                        std::vector<ShapeVertex>& vertices, std::vector<std::uint32_t>& indices,
                        PolylineScratch& scratch, const WorldRect* cull) {
  if (!std::isfinite(line.widthPx)) return;
  std::vector<glm::vec2>& points = scratch.points;
  const bool closed = simplifyPolyline(line, unitsPerPixel, points);
  if (points.size() < 2) return;
  const std::size_t n = points.size();
  const float half = std::max(0.5f * line.widthPx, 0.5f * kMinLineWidthPx);
  const float reach = half + kFeatherPx;

  ShapeVertex v{};
  packColor(line.color, v.color);
  v.line[1] = half;
  const auto direction = [&](std::size_t from, std::size_t to) {
    const glm::vec2 d = points[to % n] - points[from % n];
    const float length = glm::length(d);
    return length > 0.0f ? d / length : glm::vec2(1.0f, 0.0f);
  };
  // Arc length along the line, in world units, for the dash pattern.
  std::vector<float>& arcs = scratch.arcs;
  if (line.dashed) {
    arcs.assign(n + 1, 0.0f);
    for (std::size_t i = 1; i <= n; ++i)
      arcs[i] = arcs[i - 1] + glm::length(points[i % n] - points[i - 1]);
  }

  const std::size_t count = closed ? n + 1 : n;  // a closed line repeats point 0 at its end
  // The two vertices of point i < count.
  const auto emit = [&](std::size_t i) {
    const std::size_t at = i % n;
    glm::vec2 in, out;
    if (closed) {
      in = direction(at + n - 1, at);
      out = direction(at, at + 1);
    } else {
      in = i == 0 ? direction(0, 1) : direction(i - 1, i);
      out = i + 1 == n ? in : direction(i, i + 1);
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
    v.line[2] = line.dashed ? arcs[i] : -1.0f;
    for (const float side : {1.0f, -1.0f}) {
      v.offset[0] = side * miter.x * scale * reach;
      v.offset[1] = side * miter.y * scale * reach;
      v.line[0] = side * reach;
      vertices.push_back(v);
    }
  };
  // Points first..last as one strip: their vertices, then two triangles per segment.
  const auto strip = [&](std::size_t first, std::size_t last) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (std::size_t i = first; i <= last; ++i) emit(i);
    for (std::uint32_t s = 0; s < last - first; ++s) {
      const std::uint32_t a = base + 2 * s;
      for (std::uint32_t k : {a, a + 1, a + 2, a + 1, a + 3, a + 2}) indices.push_back(k);
    }
  };
  if (cull == nullptr) {
    strip(0, count - 1);
    return;
  }
  // A quad reaches at most kMaxMiter * reach pixels from its segment; one more for the
  // rasteriser's rounding.
  const double margin = (static_cast<double>(kMaxMiter * reach) + 1.0) * unitsPerPixel;
  const double loX = cull->lo.x - margin, loY = cull->lo.y - margin;
  const double hiX = cull->hi.x + margin, hiY = cull->hi.y + margin;
  const auto shown = [&](std::size_t s) {
    const glm::vec2 a = points[s % n], b = points[(s + 1) % n];
    return std::max<double>(a.x, b.x) >= loX && std::min<double>(a.x, b.x) <= hiX &&
           std::max<double>(a.y, b.y) >= loY && std::min<double>(a.y, b.y) <= hiY;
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

FillMesh fillMesh(const TriangleBatch& batch, std::vector<std::uint32_t>& scratch,
                  const WorldRect* cull, double margin) {
  const std::vector<glm::vec2>& v = batch.vertices;
  FillMesh mesh;
  mesh.vertices = v;
  const bool allFinite = std::all_of(v.begin(), v.end(), [](glm::vec2 p) { return finite(p); });
  const std::size_t n = batch.triangleCount();
  const auto meetsCull = [&](glm::vec2 a, glm::vec2 b, glm::vec2 c) {
    if (cull == nullptr) return true;
    return std::max({a.x, b.x, c.x}) >= cull->lo.x - margin &&
           std::min({a.x, b.x, c.x}) <= cull->hi.x + margin &&
           std::max({a.y, b.y, c.y}) >= cull->lo.y - margin &&
           std::min({a.y, b.y, c.y}) <= cull->hi.y + margin;
  };
  if (batch.indices.empty()) {
    const auto drawn = [&](std::size_t i) {
      return finite(v[i]) && finite(v[i + 1]) && finite(v[i + 2]) &&
             meetsCull(v[i], v[i + 1], v[i + 2]);
    };
    mesh.arrays = true;
    mesh.triangles = n;
    if (allFinite && cull == nullptr) return mesh;
    std::size_t t = 0;
    while (t < n && drawn(3 * t)) ++t;
    if (t == n) return mesh;
    mesh.arrays = false;
    scratch.clear();
    for (std::uint32_t i = 0; i < 3 * n; i += 3)
      if (drawn(i)) scratch.insert(scratch.end(), {i, i + 1, i + 2});
  } else {
    const std::vector<std::uint32_t>& index = batch.indices;
    const auto drawn = [&](std::size_t t) {
      for (std::size_t k = 3 * t; k < 3 * t + 3; ++k)
        if (index[k] >= v.size() || (!allFinite && !finite(v[index[k]]))) return false;
      return meetsCull(v[index[3 * t]], v[index[3 * t + 1]], v[index[3 * t + 2]]);
    };
    std::size_t t = 0;
    while (t < n && drawn(t)) ++t;
    if (t == n) {
      mesh.indices = std::span<const std::uint32_t>(index.data(), 3 * n);
      mesh.triangles = n;
      return mesh;
    }
    scratch.assign(index.begin(), index.begin() + static_cast<std::ptrdiff_t>(3 * t));
    for (++t; t < n; ++t)
      if (drawn(t))
        scratch.insert(scratch.end(), index.begin() + static_cast<std::ptrdiff_t>(3 * t),
                       index.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
  }
  mesh.indices = scratch;
  mesh.triangles = scratch.size() / 3;
  return mesh;
}

}  // namespace roadloop::render::detail
