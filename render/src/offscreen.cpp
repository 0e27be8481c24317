#include "roadloop/render/offscreen.hpp"

#include "roadloop/render/renderer.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace roadloop::render {

namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool startOk = p == list || p[-1] == ' ';
    const bool endOk = p[length] == ' ' || p[length] == '\0';
    if (startOk && endOk) return true;
  }
  return false;
}

std::string eglError(const char* step) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string("cannot render: ") + step + " failed (EGL error " + code + ")";
}

// The surfaceless display is one per process, initialised by the first context and kept
// until exit: contexts then come and go cheaply, and Mesa's eglTerminate leaks a few blocks
// that LeakSanitizer would report.
std::mutex displayMutex;

EGLDisplay acquireDisplay() {
  const std::lock_guard<std::mutex> lock(displayMutex);
  static EGLDisplay initialised = EGL_NO_DISPLAY;
  if (initialised != EGL_NO_DISPLAY) return initialised;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_MESA_platform_surfaceless"))
    throw std::runtime_error(
        "cannot render: EGL has no surfaceless platform (EGL_MESA_platform_surfaceless)");
  // Looked up directly: libepoxy only offers eglGetPlatformDisplay once a display exists.
  EGLDisplay display = EGL_NO_DISPLAY;
  if (const auto get = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYPROC>(
          eglGetProcAddress("eglGetPlatformDisplay"))) {
    display = get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  } else if (const auto getExt = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
                 eglGetProcAddress("eglGetPlatformDisplayEXT"))) {
    display = getExt(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (display == EGL_NO_DISPLAY) throw std::runtime_error(eglError("eglGetPlatformDisplay"));
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE)
    throw std::runtime_error(eglError("eglInitialize"));
  initialised = display;
  return display;
}

}  // namespace

struct OffscreenContext::Impl {
  int width = 0, height = 0;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint framebuffer = 0, colour = 0;
  // The kept scene (keepScene): its picture (the Renderer's), its markers, its camera.
  bool sceneKept = false;
  DrawList sceneMarkers;
  Camera sceneCamera;
  std::unique_ptr<Renderer> renderer;

  Impl(int w, int h) : width(w), height(h) {
    if (w <= 0 || h <= 0)
      throw std::runtime_error("cannot render: image size " + std::to_string(w) + "x" +
                               std::to_string(h) + " is not positive");
    display = acquireDisplay();
    try {
      create();
    } catch (...) {
      destroy();
      throw;
    }
  }

  ~Impl() { destroy(); }

  void create() {
    if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
      throw std::runtime_error("cannot render: EGL lacks EGL_KHR_surfaceless_context");
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE)
      throw std::runtime_error(eglError("eglBindAPI(OpenGL)"));
    // No surface is ever made, so any surface type will do: the FBO is the render target.
    const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0,
                                       EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (eglChooseConfig(display, configAttributes, &config, 1, &configs) != EGL_TRUE || configs < 1)
      throw std::runtime_error(eglError("eglChooseConfig (an OpenGL config)"));
    const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                        3,
                                        EGL_CONTEXT_MINOR_VERSION,
                                        3,
                                        EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                        EGL_NONE};
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttributes);
    if (context == EGL_NO_CONTEXT)
      throw std::runtime_error(eglError("eglCreateContext (OpenGL 3.3 core)"));
    makeCurrent();

    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (width > maxSize || height > maxSize)
      throw std::runtime_error("cannot render: image size " + std::to_string(width) + "x" +
                               std::to_string(height) + " exceeds the GL limit of " +
                               std::to_string(maxSize));
    makeFramebuffer(framebuffer, colour);
    renderer = std::make_unique<Renderer>();
  }

  /// A width x height RGBA8 framebuffer, left bound.
  void makeFramebuffer(GLuint& fbo, GLuint& rbo) {
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &rbo);
    glBindRenderbuffer(GL_RENDERBUFFER, rbo);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(status));
      throw std::runtime_error(std::string("cannot render: framebuffer incomplete (status ") +
                               code + ")");
    }
  }

  void makeCurrent() {
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE)
      throw std::runtime_error(eglError("eglMakeCurrent (surfaceless)"));
  }

  void destroy() {
    if (context != EGL_NO_CONTEXT) {
      if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE) {
        renderer.reset();
        if (colour) glDeleteRenderbuffers(1, &colour);
        if (framebuffer) glDeleteFramebuffers(1, &framebuffer);
      }
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
      context = EGL_NO_CONTEXT;
    }
  }

  Image render(const DrawList& list, const Camera& camera, DrawParts parts) {
    makeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    renderer->draw(list, camera, width, height, 1.0f, true, parts);
    return readBack();
  }

  void keepScene(const DrawList& scene, const Camera& camera, std::uint64_t shapesStamp,
                 std::uint64_t changedSince, std::span<const LineChange> changedLines,
                 const FillChange* changedFill) {
    makeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    sceneKept = false;
    DrawParts parts;
    parts.markers = false;
    parts.shapesStamp = shapesStamp;
    parts.changedSince = changedSince;
    parts.changedLines = changedLines;
    parts.changedFill = changedFill;
    renderer->keep(scene, camera, width, height, 1.0f, parts);
    checkGl();
    sceneMarkers.markers = scene.markers;
    sceneCamera = camera;
    sceneKept = true;
  }

  Image renderOver(const DrawList& overlay) {
    if (!sceneKept) return render(overlay, Camera{}, {});
    makeCurrent();
    // The kept pixels copied exactly: the frame starts where drawing the scene's shapes and
    // cars would have left it.
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    renderer->drawKept(width, height);
    DrawParts shapesAndCars, markers;
    shapesAndCars.markers = false;
    markers.shapes = markers.cars = false;
    renderer->draw(overlay, sceneCamera, width, height, 1.0f, false, shapesAndCars);
    renderer->draw(sceneMarkers, sceneCamera, width, height, 1.0f, false, markers);
    renderer->draw(overlay, sceneCamera, width, height, 1.0f, false, markers);
    return readBack();
  }

  /// Throws "cannot render: drawing failed (GL error ...)" when GL has recorded an error.
  static void checkGl() {
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(error));
      throw std::runtime_error(std::string("cannot render: drawing failed (GL error ") + code +
                               ")");
    }
  }

  /// The bound framebuffer's pixels, row 0 the top one.
  Image readBack() {
    Image image;
    image.width = width;
    image.height = height;
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    image.rgba.resize(row * static_cast<std::size_t>(height));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    checkGl();
    // GL's row 0 is the bottom one; an Image's is the top.
    std::vector<std::uint8_t> swap(row);
    for (int y = 0; y < height / 2; ++y) {
      std::uint8_t* top = image.rgba.data() + static_cast<std::size_t>(y) * row;
      std::uint8_t* bottom = image.rgba.data() + static_cast<std::size_t>(height - 1 - y) * row;
      std::memcpy(swap.data(), top, row);
      std::memcpy(top, bottom, row);
      std::memcpy(bottom, swap.data(), row);
    }
    return image;
  }
};

OffscreenContext::OffscreenContext(int width, int height)
    : impl_(std::make_unique<Impl>(width, height)) {}

OffscreenContext::~OffscreenContext() = default;

Image OffscreenContext::render(const DrawList& list, const Camera& camera, DrawParts parts) {
  return impl_->render(list, camera, parts);
}

void OffscreenContext::keepScene(const DrawList& scene, const Camera& camera,
                                 std::uint64_t shapesStamp, std::uint64_t changedSince,
                                 std::span<const LineChange> changedLines,
                                 const FillChange* changedFill) {
  impl_->keepScene(scene, camera, shapesStamp, changedSince, changedLines, changedFill);
}

Image OffscreenContext::renderOver(const DrawList& overlay) {
  return impl_->renderOver(overlay);
}

}  // namespace roadloop::render
