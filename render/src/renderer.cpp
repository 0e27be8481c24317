#include "roadloop/render/renderer.hpp"

#include "roadloop/render/shapes.hpp"
#include "roadloop/render/tessellate.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace roadloop::render {

namespace {

// Everything is positioned as world point + offset in logical pixels, so one uniform set maps
// all three programs: clip = (world - centre) * worldToClip + offsetPx * pxToClip.
constexpr const char* kCommonVertex = R"(#version 330 core
uniform vec2 uCentre;
uniform vec2 uWorldToClip;
uniform vec2 uPxToClip;
uniform float uUnitsPerPixel;
vec4 place(vec2 world, vec2 offsetPx) {
  return vec4((world - uCentre) * uWorldToClip + offsetPx * uPxToClip, 0.0, 1.0);
}
)";

// Filled triangles and polylines expanded to quads (detail::ShapeVertex, tessellate.hpp).
constexpr const char* kShapeVertex = R"(
layout(location = 0) in vec2 aWorld;
layout(location = 1) in vec2 aOffset;
layout(location = 2) in vec3 aLine;
layout(location = 3) in vec4 aColor;
out vec4 vColor;
out vec3 vLine;
void main() {
  gl_Position = place(aWorld, aOffset);
  vColor = aColor;
  vLine = aLine;
}
)";

constexpr const char* kShapeFragment = R"(
uniform float uUnitsPerPixel;
in vec4 vColor;
in vec3 vLine;
out vec4 fragColor;
void main() {
  float cover = clamp(vLine.y + 0.5 - abs(vLine.x), 0.0, 1.0);
  if (vLine.z >= 0.0 && mod(vLine.z / uUnitsPerPixel, kDashPx + kDashGapPx) > kDashPx) discard;
  fragColor = vec4(vColor.rgb, vColor.a * cover);
}
)";

// Cars: one unit quad, instanced; the body is a rounded rectangle measured in pixels.
constexpr const char* kCarVertex = R"(
layout(location = 0) in vec2 aCorner;
layout(location = 1) in vec2 iPosition;
layout(location = 2) in float iHeading;
layout(location = 3) in vec2 iSize;
layout(location = 4) in float iOffRoad;
layout(location = 5) in vec4 iColor;
out vec2 vLocal;
out vec2 vHalf;
out vec4 vColor;
out float vOffRoad;
void main() {
  vec2 halfPx = max(0.5 * iSize / uUnitsPerPixel, vec2(kCarMinHalfLengthPx, kCarMinHalfWidthPx));
  float margin = iOffRoad > 0.5 ? kHaloPx + 1.0 : 1.5;
  vec2 local = aCorner * (halfPx + margin);
  vec2 dir = vec2(cos(iHeading), sin(iHeading));
  vec2 turned = vec2(local.x * dir.x - local.y * dir.y, local.x * dir.y + local.y * dir.x);
  gl_Position = place(iPosition, turned);
  vLocal = local;
  vHalf = halfPx;
  vColor = iColor;
  vOffRoad = iOffRoad;
}
)";

constexpr const char* kCarFragment = R"(
in vec2 vLocal;
in vec2 vHalf;
in vec4 vColor;
in float vOffRoad;
out vec4 fragColor;
float box(vec2 p, vec2 halfSize, float radius) {
  vec2 q = abs(p) - (halfSize - radius);
  return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0) - radius;
}
void main() {
  float radius = kCarCornerRadius * min(vHalf.x, vHalf.y);
  float d = box(vLocal, vHalf, radius);
  vec3 body = vColor.rgb;
  // A darker windscreen in the front third shows where the car is heading.
  vec2 u = vLocal / vHalf;
  if (u.x > kWindscreenFrom && u.x < kWindscreenTo && abs(u.y) < kWindscreenHalfWidth)
    body *= kWindscreenShade;
  // A dark rim, thinner on cars only a few pixels across so their colour still shows.
  float rim = clamp(kCarRimFraction * min(vHalf.x, vHalf.y), kCarRimMinPx, kCarRimMaxPx);
  body = mix(body, body * kCarRimShade, clamp(d + rim + 0.5, 0.0, 1.0));
  float a = clamp(0.5 - d, 0.0, 1.0);
  vec3 rgb = body;
  if (vOffRoad > 0.5) {
    // Warning halo: orange, with a dark rim so it reads on grey road and pale grass alike.
    float h = clamp(kHaloPx + 0.5 - d, 0.0, 1.0);
    vec3 halo = mix(kHaloColor, kHaloEdgeColor, clamp(d - (kHaloEdgePx - 0.5), 0.0, 1.0));
    float outA = a + h * (1.0 - a);
    rgb = outA > 0.0 ? (body * a + halo * h * (1.0 - a)) / outA : body;
    a = outA;
  }
  if (a <= 0.0) discard;
  fragColor = vec4(rgb, a * vColor.a);
}
)";

// Markers: one unit quad, instanced; the shape is cut out in the fragment shader.
constexpr const char* kMarkerVertex = R"(
layout(location = 0) in vec2 aCorner;
layout(location = 1) in vec2 iPosition;
layout(location = 2) in float iSize;
layout(location = 3) in float iShape;
layout(location = 4) in vec4 iColor;
out vec2 vLocal;
flat out float vRadius;
flat out int vShape;
out vec4 vColor;
void main() {
  vRadius = 0.5 * iSize;
  vLocal = aCorner * (vRadius + 1.0);
  gl_Position = place(iPosition, vLocal);
  vShape = int(iShape + 0.5);
  vColor = iColor;
}
)";

constexpr const char* kMarkerFragment = R"(
in vec2 vLocal;
flat in float vRadius;
flat in int vShape;
in vec4 vColor;
out vec4 fragColor;
void main() {
  float r = vRadius;
  float t = max(kMarkerStrokeMinPx, kMarkerStrokeFraction * r);
  float d;
  if (vShape == 0) {
    d = length(vLocal) - r;
  } else if (vShape == 1) {
    d = abs(length(vLocal) - (r - 0.5 * t)) - 0.5 * t;
  } else if (vShape == 2) {
    d = max(abs(vLocal.x), abs(vLocal.y)) - r;
  } else {
    float line = min(abs(vLocal.x - vLocal.y), abs(vLocal.x + vLocal.y)) * 0.70710678 - 0.5 * t;
    d = max(line, max(abs(vLocal.x), abs(vLocal.y)) - r * 0.70710678);
  }
  float a = clamp(0.5 - d, 0.0, 1.0);
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}
)";

// The numbers the shaders share with the SVG backend (draw_list.hpp, shapes.hpp), as GLSL
// constants ahead of each shader's body.
std::string glslConstants() {
  std::string out;
  const auto number = [&](const char* name, float v) {
    out += std::string("const float ") + name + " = " + std::to_string(v) + ";\n";
  };
  const auto colour = [&](const char* name, const Color& c) {
    out += std::string("const vec3 ") + name + " = vec3(" + std::to_string(c.r) + ", " +
           std::to_string(c.g) + ", " + std::to_string(c.b) + ");\n";
  };
  number("kDashPx", kDashPx);
  number("kDashGapPx", kDashGapPx);
  number("kCarMinHalfLengthPx", detail::kCarMinHalfLengthPx);
  number("kCarMinHalfWidthPx", detail::kCarMinHalfWidthPx);
  number("kCarCornerRadius", detail::kCarCornerRadius);
  number("kCarRimFraction", detail::kCarRimFraction);
  number("kCarRimMinPx", detail::kCarRimMinPx);
  number("kCarRimMaxPx", detail::kCarRimMaxPx);
  number("kCarRimShade", detail::kCarRimShade);
  number("kWindscreenFrom", detail::kWindscreenFrom);
  number("kWindscreenTo", detail::kWindscreenTo);
  number("kWindscreenHalfWidth", detail::kWindscreenHalfWidth);
  number("kWindscreenShade", detail::kWindscreenShade);
  colour("kHaloColor", detail::kHaloColor);
  colour("kHaloEdgeColor", detail::kHaloEdgeColor);
  number("kHaloEdgePx", detail::kHaloEdgePx);
  number("kHaloPx", detail::kHaloPx);
  number("kMarkerStrokeFraction", detail::kMarkerStrokeFraction);
  number("kMarkerStrokeMinPx", detail::kMarkerStrokeMinPx);
  return out;
}

using detail::ShapeVertex;

struct CarVertex {
  float position[2];
  float heading;
  float size[2];
  float offRoad;
  std::uint8_t color[4];
};

struct MarkerVertex {
  float position[2];
  float size;
  float shape;
  std::uint8_t color[4];
};

void packColor(const Color& c, std::uint8_t out[4]) {
  const std::array<std::uint8_t, 4> rgba = toRgba8(c);
  std::copy(rgba.begin(), rgba.end(), out);
}

bool finite(glm::vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// Throws "cannot VERB the NAME shader: LOG" (after deleting the object) unless the shader
/// or program `object` reports `status` true; `get`, `getLog`, `remove` are the GL functions
/// of its kind (glGetShaderiv, glGetShaderInfoLog, glDeleteShader or the program ones).
template <class Get, class GetLog, class Remove>
void failUnless(GLuint object, GLenum status, Get get, GetLog getLog, Remove remove,
                const char* verb, const char* name) {
  GLint ok = GL_FALSE;
  get(object, status, &ok);
  if (ok == GL_TRUE) return;
  GLint length = 0;
  get(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  getLog(object, length, nullptr, log.data());
  remove(object);
  throw std::runtime_error(std::string("cannot ") + verb + " the " + name +
                           " shader: " + log.c_str());
}

GLuint compile(GLenum type, const std::string& source, const char* name) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  failUnless(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
             "compile", name);
  return shader;
}

GLuint link(const char* vertexBody, const char* fragmentBody, const char* name) {
  const std::string constants = glslConstants();
  const GLuint vs = compile(GL_VERTEX_SHADER, kCommonVertex + constants + vertexBody, name);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, "#version 330 core\n" + constants + fragmentBody, name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  failUnless(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram, "link",
             name);
  return program;
}

/// CPU staging kept between uploads up to this size (a big road seen close up lets go of it).
constexpr std::size_t kKeepStagingBytes = std::size_t{16} << 20;

/// A GL buffer that keeps its storage: it grows (glBufferData) only when the data outgrows it,
/// and shrinks to fit when a large one is used under a quarter.
struct Buffer {
  GLuint id = 0;
  GLenum target = GL_ARRAY_BUFFER;
  std::size_t capacity = 0;

  /// Room for `bytes`, contents undefined; the buffer is left bound.
  void reserve(std::size_t bytes) {
    constexpr std::size_t kShrinkAbove = std::size_t{1} << 20;
    glBindBuffer(target, id);
    if (bytes > capacity || (capacity > kShrinkAbove && bytes < capacity / 4)) {
      capacity = bytes > capacity ? std::max(bytes, capacity + capacity / 2) : bytes;
      glBufferData(target, static_cast<GLsizeiptr>(capacity), nullptr, GL_DYNAMIC_DRAW);
    }
  }
  /// Writes `bytes` at byte `at` (within the reserved room).
  void write(std::size_t at, const void* data, std::size_t bytes) {
    if (bytes == 0) return;
    glBindBuffer(target, id);
    glBufferSubData(target, static_cast<GLintptr>(at), static_cast<GLsizeiptr>(bytes), data);
  }
  void upload(const void* data, std::size_t bytes) {
    reserve(bytes);
    write(0, data, bytes);
  }
};

void attribute(GLuint index, GLint count, GLenum type, bool normalized, GLsizei stride,
               std::size_t offset, GLuint divisor) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, count, type, normalized ? GL_TRUE : GL_FALSE, stride,
                        reinterpret_cast<const void*>(offset));
  glVertexAttribDivisor(index, divisor);
}

struct Uniforms {
  GLint centre = -1, worldToClip = -1, pxToClip = -1, unitsPerPixel = -1;

  explicit Uniforms(GLuint program = 0) {
    if (program == 0) return;
    centre = glGetUniformLocation(program, "uCentre");
    worldToClip = glGetUniformLocation(program, "uWorldToClip");
    pxToClip = glGetUniformLocation(program, "uPxToClip");
    unitsPerPixel = glGetUniformLocation(program, "uUnitsPerPixel");
  }
};

/// One triangle batch's draw call within a slot's fill buffers.
struct FillDraw {
  GLint baseVertex = 0;         ///< first vertex in the vertex buffer
  GLsizei count = 0;            ///< vertices (arrays) or indices drawn
  std::size_t indexOffset = 0;  ///< bytes into the index buffer (indexed)
  bool arrays = false;          ///< glDrawArrays, not glDrawElements
};

/// The GL side of a list's triangles and polylines: the fill (positions, indices, one
/// constant ShapeVertex per batch for its colour) and the polylines' quads, with what they
/// were uploaded for.
struct ShapeSlot {
  GLuint fillVao = 0, lineVao = 0;
  Buffer fillVertices, fillIndices, fillConstants, lineVertices, lineIndices;
  std::vector<FillDraw> fills;
  GLsizei lineIndexCount = 0;
  std::uint64_t stamp = 0;  ///< DrawParts::shapesStamp of the upload, 0: none
  double unitsPerPixel = std::numeric_limits<double>::quiet_NaN();  ///< of the polylines
  /// The world the upload holds the triangles and polylines of (the rest were culled).
  detail::WorldRect region;
  /// Per polyline of the stamped list, its blocks' measures (kept while its points are).
  std::vector<detail::LineBlocks> lineBlocks;
  /// The stamped list's fill as uploaded, when it is one indexed batch, for a named change:
  /// its vertices' codes against the region, each triangle's place in the upload (-1: culled,
  /// empty: every triangle at its own place), its sizes.
  bool fillPatchable = false;
  std::vector<std::uint8_t> fillCodes;
  std::vector<std::int32_t> fillPlace;
  std::size_t fillVertexCount = 0, fillTriangleCount = 0;
  double fillUnitsPerPixel = 0.0;  ///< the margin the codes were worked out with

  void create() {
    GLuint buffers[5];
    glGenBuffers(5, buffers);
    fillVertices.id = buffers[0];
    fillIndices.id = buffers[1];
    fillIndices.target = GL_ELEMENT_ARRAY_BUFFER;
    fillConstants.id = buffers[2];
    lineVertices.id = buffers[3];
    lineIndices.id = buffers[4];
    lineIndices.target = GL_ELEMENT_ARRAY_BUFFER;
    GLuint vaos[2];
    glGenVertexArrays(2, vaos);
    fillVao = vaos[0];
    lineVao = vaos[1];

    constexpr GLsizei kShape = sizeof(ShapeVertex);
    glBindVertexArray(lineVao);
    glBindBuffer(GL_ARRAY_BUFFER, lineVertices.id);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, lineIndices.id);
    attribute(0, 2, GL_FLOAT, false, kShape, offsetof(ShapeVertex, world), 0);
    attribute(1, 2, GL_FLOAT, false, kShape, offsetof(ShapeVertex, offset), 0);
    attribute(2, 3, GL_FLOAT, false, kShape, offsetof(ShapeVertex, line), 0);
    attribute(3, 4, GL_UNSIGNED_BYTE, true, kShape, offsetof(ShapeVertex, color), 0);

    // The fill's positions are plain vec2s; the rest of the shape program's input comes from
    // the batch's constant vertex, read with divisor 1 (a draw that is not instanced is
    // instance 0: every vertex reads element 0), so it passes through the same attribute
    // formats as the polylines' vertices.
    glBindVertexArray(fillVao);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, fillIndices.id);
    glBindBuffer(GL_ARRAY_BUFFER, fillVertices.id);
    attribute(0, 2, GL_FLOAT, false, sizeof(glm::vec2), 0, 0);
    pointFillConstants(0);
    glBindVertexArray(0);
  }

  /// The fill VAO's constant attributes at batch `k`'s constant vertex (the VAO bound).
  void pointFillConstants(std::size_t k) {
    constexpr GLsizei kShape = sizeof(ShapeVertex);
    const std::size_t at = k * sizeof(ShapeVertex);
    glBindBuffer(GL_ARRAY_BUFFER, fillConstants.id);
    attribute(1, 2, GL_FLOAT, false, kShape, at + offsetof(ShapeVertex, offset), 1);
    attribute(2, 3, GL_FLOAT, false, kShape, at + offsetof(ShapeVertex, line), 1);
    attribute(3, 4, GL_UNSIGNED_BYTE, true, kShape, at + offsetof(ShapeVertex, color), 1);
  }

  void release() {
    const GLuint vaos[2] = {fillVao, lineVao};
    if (fillVao) glDeleteVertexArrays(2, vaos);
    const GLuint buffers[5] = {fillVertices.id, fillIndices.id, fillConstants.id, lineVertices.id,
                               lineIndices.id};
    if (fillVertices.id) glDeleteBuffers(5, buffers);
    fillVao = lineVao = 0;
    fillVertices.id = fillIndices.id = fillConstants.id = lineVertices.id = lineIndices.id = 0;
  }
};

}  // namespace

struct Renderer::Impl {
  GLuint shapeProgram = 0, carProgram = 0, markerProgram = 0;
  Uniforms shapeUniforms, carUniforms, markerUniforms;
  GLuint carVao = 0, markerVao = 0;
  Buffer carInstances, markerInstances, quad;
  // Stamped draws' shapes (kept for the next draw of the same stamp) and the others'.
  ShapeSlot stamped, unstamped;
  // The kept picture (keep, drawKept).
  GLuint pictureFramebuffer = 0, pictureColour = 0;
  int pictureWidth = 0, pictureHeight = 0;
  bool pictureKept = false;
  // CPU staging, kept between frames so a steady scene allocates nothing; the polylines' is
  // let go after an upload when it grew large (a big road seen close up).
  std::vector<ShapeVertex> shapes;
  std::vector<std::uint32_t> indices;
  std::vector<ShapeVertex> fillConstants;
  std::vector<detail::FillMesh> fillMeshes;
  std::vector<std::vector<std::uint32_t>> fillScratch;
  std::vector<std::uint8_t> fillCodes;
  std::vector<std::uint32_t> fillKept;
  std::vector<CarVertex> cars;
  std::vector<MarkerVertex> markers;
  detail::PolylineScratch scratch;

  Impl() {
    if (!epoxy_is_desktop_gl() || epoxy_gl_version() < 33)
      throw std::runtime_error("the current GL context is not OpenGL 3.3 or later (version " +
                               std::to_string(epoxy_gl_version()) + ")");
    try {
      shapeProgram = link(kShapeVertex, kShapeFragment, "shape");
      carProgram = link(kCarVertex, kCarFragment, "car");
      markerProgram = link(kMarkerVertex, kMarkerFragment, "marker");
    } catch (...) {
      release();
      throw;
    }
    shapeUniforms = Uniforms(shapeProgram);
    carUniforms = Uniforms(carProgram);
    markerUniforms = Uniforms(markerProgram);

    stamped.create();
    unstamped.create();
    GLuint buffers[3];
    glGenBuffers(3, buffers);
    carInstances.id = buffers[0];
    markerInstances.id = buffers[1];
    quad.id = buffers[2];
    GLuint vaos[2];
    glGenVertexArrays(2, vaos);
    carVao = vaos[0];
    markerVao = vaos[1];

    const float corners[8] = {-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 1.0f, 1.0f, 1.0f};
    quad.upload(corners, sizeof corners);

    glBindVertexArray(carVao);
    glBindBuffer(GL_ARRAY_BUFFER, quad.id);
    attribute(0, 2, GL_FLOAT, false, 2 * sizeof(float), 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, carInstances.id);
    constexpr GLsizei kCar = sizeof(CarVertex);
    attribute(1, 2, GL_FLOAT, false, kCar, offsetof(CarVertex, position), 1);
    attribute(2, 1, GL_FLOAT, false, kCar, offsetof(CarVertex, heading), 1);
    attribute(3, 2, GL_FLOAT, false, kCar, offsetof(CarVertex, size), 1);
    attribute(4, 1, GL_FLOAT, false, kCar, offsetof(CarVertex, offRoad), 1);
    attribute(5, 4, GL_UNSIGNED_BYTE, true, kCar, offsetof(CarVertex, color), 1);

    glBindVertexArray(markerVao);
    glBindBuffer(GL_ARRAY_BUFFER, quad.id);
    attribute(0, 2, GL_FLOAT, false, 2 * sizeof(float), 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, markerInstances.id);
    constexpr GLsizei kMarker = sizeof(MarkerVertex);
    attribute(1, 2, GL_FLOAT, false, kMarker, offsetof(MarkerVertex, position), 1);
    attribute(2, 1, GL_FLOAT, false, kMarker, offsetof(MarkerVertex, size), 1);
    attribute(3, 1, GL_FLOAT, false, kMarker, offsetof(MarkerVertex, shape), 1);
    attribute(4, 4, GL_UNSIGNED_BYTE, true, kMarker, offsetof(MarkerVertex, color), 1);
    glBindVertexArray(0);
  }

  ~Impl() { release(); }

  void release() {
    stamped.release();
    unstamped.release();
    const GLuint vaos[2] = {carVao, markerVao};
    if (carVao) glDeleteVertexArrays(2, vaos);
    const GLuint buffers[3] = {carInstances.id, markerInstances.id, quad.id};
    if (quad.id) glDeleteBuffers(3, buffers);
    for (GLuint p : {shapeProgram, carProgram, markerProgram})
      if (p) glDeleteProgram(p);
    if (pictureColour) glDeleteRenderbuffers(1, &pictureColour);
    if (pictureFramebuffer) glDeleteFramebuffers(1, &pictureFramebuffer);
    carVao = markerVao = 0;
    carInstances.id = markerInstances.id = quad.id = 0;
    shapeProgram = carProgram = markerProgram = 0;
    pictureColour = pictureFramebuffer = 0;
  }

  void setUniforms(const Uniforms& u, const Camera& camera, int width, int height, float scale) {
    const double logicalW = width / static_cast<double>(scale);
    const double logicalH = height / static_cast<double>(scale);
    glUniform2f(u.centre, static_cast<float>(camera.centre.x), static_cast<float>(camera.centre.y));
    glUniform2f(u.worldToClip, static_cast<float>(2.0 / (camera.unitsPerPixel * logicalW)),
                static_cast<float>(2.0 / (camera.unitsPerPixel * logicalH)));
    glUniform2f(u.pxToClip, static_cast<float>(2.0 / logicalW), static_cast<float>(2.0 / logicalH));
    glUniform1f(u.unitsPerPixel, static_cast<float>(camera.unitsPerPixel));
  }

  void draw(const DrawList& list, const Camera& camera, int width, int height, float scale,
            bool clear, DrawParts parts) {
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    if (clear) {
      glClearColor(list.background.r, list.background.g, list.background.b, list.background.a);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    if (!(camera.unitsPerPixel > 0.0) || !std::isfinite(camera.unitsPerPixel) ||
        !std::isfinite(camera.centre.x) || !std::isfinite(camera.centre.y))
      return;
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

    if (parts.shapes) drawShapes(list, camera, width, height, scale, parts);
    if (parts.cars) drawCars(list, camera, width, height, scale);
    if (parts.markers) drawMarkers(list, camera, width, height, scale);
    glBindVertexArray(0);
    glUseProgram(0);
  }

  /// The list's triangle batches that meet the slot's region into its fill buffers, straight
  /// from the batches' arrays (detail::fillMesh copies only the indices of batches that lose
  /// triangles).
  void uploadFill(const DrawList& list, double unitsPerPixel, ShapeSlot& slot) {
    // The stamped slot keeps what a named change needs to patch its one indexed batch.
    const bool keepForPatches =
        &slot == &stamped && list.triangles.size() == 1 && !list.triangles[0].indexList().empty();
    slot.fillPatchable = false;
    slot.fills.clear();
    fillConstants.clear();
    fillMeshes.clear();
    fillScratch.resize(list.triangles.size());
    std::size_t vertexCount = 0, indexCount = 0;
    for (std::size_t k = 0; k < list.triangles.size(); ++k) {
      const TriangleBatch& batch = list.triangles[k];
      const detail::FillMesh mesh = detail::fillMesh(
          batch, fillScratch[k], &slot.region, unitsPerPixel,
          keepForPatches ? &slot.fillCodes : &fillCodes, keepForPatches ? &fillKept : nullptr);
      if (keepForPatches) {
        slot.fillVertexCount = batch.vertices.size();
        slot.fillUnitsPerPixel = unitsPerPixel;
        slot.fillTriangleCount = batch.triangleCount();
        slot.fillPlace.clear();
        if (mesh.indices.data() != batch.indexList().data()) {
          slot.fillPlace.assign(slot.fillTriangleCount, -1);
          for (std::size_t p = 0; p < fillKept.size(); ++p)
            slot.fillPlace[fillKept[p]] = static_cast<std::int32_t>(p);
        }
        slot.fillPatchable = slot.fillCodes.size() == slot.fillVertexCount;
      }
      if (mesh.triangles == 0) continue;
      FillDraw d;
      d.baseVertex = static_cast<GLint>(vertexCount);
      d.arrays = mesh.arrays;
      d.count = static_cast<GLsizei>(mesh.arrays ? 3 * mesh.triangles : mesh.indices.size());
      d.indexOffset = indexCount * sizeof(std::uint32_t);
      vertexCount += mesh.arrays ? 3 * mesh.triangles : mesh.vertices.size();
      indexCount += mesh.indices.size();
      slot.fills.push_back(d);
      fillMeshes.push_back(mesh);
      ShapeVertex constant{};
      constant.line[1] = 1e9f;  // no edge: fully covered everywhere
      constant.line[2] = -1.0f;
      packColor(batch.color, constant.color);
      fillConstants.push_back(constant);
    }
    glBindVertexArray(slot.fillVao);  // the index buffer's binding is the VAO's
    slot.fillVertices.reserve(vertexCount * sizeof(glm::vec2));
    // Room for triangles a named change brings into view (patchFill appends them).
    const std::size_t room = keepForPatches ? indexCount / 64 + 96 : 0;
    slot.fillIndices.reserve((indexCount + room) * sizeof(std::uint32_t));
    for (std::size_t k = 0; k < fillMeshes.size(); ++k) {
      const detail::FillMesh& mesh = fillMeshes[k];
      const FillDraw& d = slot.fills[k];
      const std::size_t vertices = mesh.arrays ? 3 * mesh.triangles : mesh.vertices.size();
      slot.fillVertices.write(static_cast<std::size_t>(d.baseVertex) * sizeof(glm::vec2),
                              mesh.vertices.data(), vertices * sizeof(glm::vec2));
      slot.fillIndices.write(d.indexOffset, mesh.indices.data(),
                             mesh.indices.size() * sizeof(std::uint32_t));
    }
    slot.fillConstants.upload(fillConstants.data(), fillConstants.size() * sizeof(ShapeVertex));
    fillMeshes.clear();
    // Only batches that lost triangles used theirs; kept for the next upload unless large.
    std::size_t kept = 0;
    for (const std::vector<std::uint32_t>& v : fillScratch) kept += v.capacity();
    if (kept * sizeof(std::uint32_t) > kKeepStagingBytes) fillScratch.clear();
  }

  /// The list's polylines as quads at `unitsPerPixel` into the slot's line buffers, those parts
  /// of them that can reach into the slot's region.
  void uploadLines(const DrawList& list, double unitsPerPixel, ShapeSlot& slot) {
    shapes.clear();
    indices.clear();
    const bool measured = slot.lineBlocks.size() == list.polylines.size();
    for (std::size_t k = 0; k < list.polylines.size(); ++k)
      detail::tessellatePolyline(list.polylines[k], unitsPerPixel, shapes, indices, scratch,
                                 &slot.region, measured ? &slot.lineBlocks[k] : nullptr);
    glBindVertexArray(slot.lineVao);
    slot.lineVertices.upload(shapes.data(), shapes.size() * sizeof(ShapeVertex));
    slot.lineIndices.upload(indices.data(), indices.size() * sizeof(std::uint32_t));
    slot.lineIndexCount = static_cast<GLsizei>(indices.size());
    if (shapes.capacity() * sizeof(ShapeVertex) + indices.capacity() * sizeof(std::uint32_t) >
        kKeepStagingBytes) {
      shapes = {};
      indices = {};
    }
  }

  /// Writes a named change of the stamped list's fill into the buffers uploaded for the draw it
  /// changes (the moved vertices, the rewritten triangles: in their places, as degenerate ones
  /// when culled now, appended when newly in view), with no pass over the rest. Declines
  /// (false, nothing written) where that cannot be exact: not one indexed batch, other sizes,
  /// a moved vertex on another side of the region than before, no room to append.
  bool patchFill(const DrawList& list, const FillChange& change, ShapeSlot& slot) {
    if (!change.named || !slot.fillPatchable || list.triangles.size() != 1 || slot.fills.size() > 1)
      return false;
    const TriangleBatch& batch = list.triangles[0];
    const std::size_t vertexCount = batch.vertices.size();
    if (batch.indexList().empty() || vertexCount != slot.fillVertexCount ||
        batch.triangleCount() != slot.fillTriangleCount)
      return false;
    for (const std::uint32_t v : change.vertices)
      if (v >= vertexCount || detail::fillCode(batch.vertices[v], slot.region,
                                               slot.fillUnitsPerPixel) != slot.fillCodes[v])
        return false;
    const std::span<const std::uint32_t> index = batch.indexList();
    const auto drawn = [&](std::size_t t) {
      return detail::fillDrawn(slot.fillCodes, index[3 * t], index[3 * t + 1], index[3 * t + 2]);
    };
    const auto placeOf = [&](std::size_t t) -> std::int64_t {
      return slot.fillPlace.empty() ? static_cast<std::int64_t>(t) : slot.fillPlace[t];
    };
    if (slot.fills.empty()) return false;  // nothing was in view: upload again
    FillDraw& d = slot.fills[0];
    if (d.arrays) return false;
    std::size_t appended = 0;
    for (const std::uint32_t t : change.triangles) {
      if (t >= slot.fillTriangleCount) return false;
      if (placeOf(t) < 0 && drawn(t)) ++appended;
    }
    if (d.indexOffset + (static_cast<std::size_t>(d.count) + 3 * appended) * sizeof(std::uint32_t) >
        slot.fillIndices.capacity)
      return false;
    glBindVertexArray(slot.fillVao);
    for (const std::uint32_t v : change.vertices)
      slot.fillVertices.write((static_cast<std::size_t>(d.baseVertex) + v) * sizeof(glm::vec2),
                              &batch.vertices[v], sizeof(glm::vec2));
    for (const std::uint32_t t : change.triangles) {
      const bool in = drawn(t);
      std::array<std::uint32_t, 3> corners{0, 0, 0};  // degenerate: draws nothing
      if (in) corners = {index[3 * t], index[3 * t + 1], index[3 * t + 2]};
      std::int64_t place = placeOf(t);
      if (place < 0) {
        if (!in) continue;
        place = d.count / 3;
        slot.fillPlace[t] = static_cast<std::int32_t>(place);
        d.count += 3;
      }
      slot.fillIndices.write(d.indexOffset + static_cast<std::size_t>(place) * sizeof(corners),
                             corners.data(), sizeof(corners));
    }
    return true;
  }

  /// The lines' measures for a draw of `list` stamped `stamp` (the slot's stamped one): kept
  /// for the same list, brought up to date for a list named as a change of it, else forgotten.
  void keepMeasures(const DrawList& list, std::uint64_t stamp, const DrawParts& parts,
                    ShapeSlot& slot) {
    if (slot.stamp == stamp) return;
    const bool changeOfIt = parts.changedSince != 0 && parts.changedSince == slot.stamp &&
                            slot.lineBlocks.size() == list.polylines.size();
    if (changeOfIt) {
      for (const LineChange& c : parts.changedLines) {
        if (c.line >= slot.lineBlocks.size()) continue;
        if (c.points != 0) {
          slot.lineBlocks[c.line].markResized(c.first, c.points);
        } else {
          slot.lineBlocks[c.line].markChanged(c.first, c.last);
        }
      }
      return;
    }
    slot.lineBlocks.resize(list.polylines.size());
    for (detail::LineBlocks& b : slot.lineBlocks) b.forget();
  }

  void drawShapes(const DrawList& list, const Camera& camera, int width, int height, float scale,
                  const DrawParts& parts) {
    const std::uint64_t stamp = parts.shapesStamp;
    ShapeSlot& slot = stamp != 0 ? stamped : unstamped;
    // What the viewport shows. The upload holds a quarter of a view more on each side, so a
    // stamped list panned a little is drawn from the buffers it has.
    const double halfW = 0.5 * width / scale * camera.unitsPerPixel;
    const double halfH = 0.5 * height / scale * camera.unitsPerPixel;
    const detail::WorldRect view{camera.centre - glm::dvec2(halfW, halfH),
                                 camera.centre + glm::dvec2(halfW, halfH)};
    const bool inRegion = slot.region.contains(view);
    const bool same = stamp != 0 && slot.stamp == stamp && inRegion;
    if (stamp == 0) {
      slot.lineBlocks.clear();  // unstamped lists are not measured for later draws
    } else {
      keepMeasures(list, stamp, parts, slot);
    }
    if (!same) {
      // A named change of the list drawn last, seen within its upload, is written in place.
      const bool patched = stamp != 0 && parts.changedFill != nullptr && parts.changedSince != 0 &&
                           parts.changedSince == slot.stamp && inRegion &&
                           patchFill(list, *parts.changedFill, slot);
      if (!patched) {
        slot.region = {view.lo - 0.5 * glm::dvec2(halfW, halfH),
                       view.hi + 0.5 * glm::dvec2(halfW, halfH)};
        uploadFill(list, camera.unitsPerPixel, slot);
      }
    }
    if (!same || slot.unitsPerPixel != camera.unitsPerPixel)
      uploadLines(list, camera.unitsPerPixel, slot);
    slot.stamp = stamp;
    slot.unitsPerPixel = camera.unitsPerPixel;
    if (slot.fills.empty() && slot.lineIndexCount == 0) return;
    glUseProgram(shapeProgram);
    setUniforms(shapeUniforms, camera, width, height, scale);
    if (!slot.fills.empty()) {
      glBindVertexArray(slot.fillVao);
      for (std::size_t k = 0; k < slot.fills.size(); ++k) {
        const FillDraw& d = slot.fills[k];
        slot.pointFillConstants(k);
        if (d.arrays) {
          glDrawArrays(GL_TRIANGLES, d.baseVertex, d.count);
        } else {
          glDrawElementsBaseVertex(GL_TRIANGLES, d.count, GL_UNSIGNED_INT,
                                   reinterpret_cast<const void*>(d.indexOffset), d.baseVertex);
        }
      }
    }
    if (slot.lineIndexCount > 0) {
      glBindVertexArray(slot.lineVao);
      glDrawElements(GL_TRIANGLES, slot.lineIndexCount, GL_UNSIGNED_INT, nullptr);
    }
  }

  void drawCars(const DrawList& list, const Camera& camera, int width, int height, float scale) {
    cars.clear();
    for (const CarInstance& c : list.cars) {
      if (!finite(c.position) || !std::isfinite(c.headingRad) || !finite(c.size)) continue;
      CarVertex v{};
      v.position[0] = c.position.x;
      v.position[1] = c.position.y;
      v.heading = c.headingRad;
      v.size[0] = c.size.x;
      v.size[1] = c.size.y;
      v.offRoad = c.offRoad ? 1.0f : 0.0f;
      packColor(c.color, v.color);
      cars.push_back(v);
    }
    if (!cars.empty()) {
      glUseProgram(carProgram);
      setUniforms(carUniforms, camera, width, height, scale);
      glBindVertexArray(carVao);
      carInstances.upload(cars.data(), cars.size() * sizeof(CarVertex));
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(cars.size()));
    }
  }

  void drawMarkers(const DrawList& list, const Camera& camera, int width, int height, float scale) {
    markers.clear();
    for (const Marker& m : list.markers) {
      if (!finite(m.position) || !std::isfinite(m.sizePx)) continue;
      MarkerVertex v{};
      v.position[0] = m.position.x;
      v.position[1] = m.position.y;
      v.size = std::max(m.sizePx, 0.0f);
      v.shape = static_cast<float>(static_cast<int>(m.shape));
      packColor(m.color, v.color);
      markers.push_back(v);
    }
    if (!markers.empty()) {
      glUseProgram(markerProgram);
      setUniforms(markerUniforms, camera, width, height, scale);
      glBindVertexArray(markerVao);
      markerInstances.upload(markers.data(), markers.size() * sizeof(MarkerVertex));
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(markers.size()));
    }
  }

  /// The kept picture's framebuffer at width x height (made or resized as needed), bound for
  /// drawing.
  void bindPicture(int width, int height) {
    if (!pictureFramebuffer) {
      glGenFramebuffers(1, &pictureFramebuffer);
      glGenRenderbuffers(1, &pictureColour);
    }
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, pictureFramebuffer);
    if (width == pictureWidth && height == pictureHeight) return;
    pictureKept = false;
    glBindRenderbuffer(GL_RENDERBUFFER, pictureColour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              pictureColour);
    const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      pictureWidth = pictureHeight = 0;
      char code[16];
      std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(status));
      throw std::runtime_error(
          std::string("cannot keep the picture: its framebuffer is incomplete (status ") + code +
          ")");
    }
    pictureWidth = width;
    pictureHeight = height;
  }

  void keep(const DrawList& list, const Camera& camera, int width, int height, float scale,
            DrawParts parts) {
    GLint previous = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
    try {
      bindPicture(width, height);
    } catch (...) {
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous));
      throw;
    }
    draw(list, camera, width, height, scale, true, parts);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous));
    pictureKept = true;
  }

  bool drawKept(int width, int height) {
    if (!pictureKept || width != pictureWidth || height != pictureHeight) return false;
    GLint previous = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, pictureFramebuffer);
    glDisable(GL_SCISSOR_TEST);  // the blit would honour it
    // Same size, nearest: an exact copy.
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
    return true;
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}

Renderer::~Renderer() = default;

namespace {

float validScale(float pixelScale) {
  return std::isfinite(pixelScale) && pixelScale > 0.0f ? pixelScale : 1.0f;
}

}  // namespace

void Renderer::draw(const DrawList& list, const Camera& camera, int framebufferWidth,
                    int framebufferHeight, float pixelScale, bool clear, DrawParts parts) {
  if (framebufferWidth <= 0 || framebufferHeight <= 0) return;
  impl_->draw(list, camera, framebufferWidth, framebufferHeight, validScale(pixelScale), clear,
              parts);
}

void Renderer::keep(const DrawList& list, const Camera& camera, int framebufferWidth,
                    int framebufferHeight, float pixelScale, DrawParts parts) {
  if (framebufferWidth <= 0 || framebufferHeight <= 0) {
    impl_->pictureKept = false;
    return;
  }
  impl_->keep(list, camera, framebufferWidth, framebufferHeight, validScale(pixelScale), parts);
}

bool Renderer::drawKept(int framebufferWidth, int framebufferHeight) {
  return impl_->drawKept(framebufferWidth, framebufferHeight);
}

}  // namespace roadloop::render
