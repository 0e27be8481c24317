// roadloop-view [SCENE]: edit a road and animate its cars in a window (SPEC section 6).
// The frame loop is here, short and in one place (Dear ImGui's example style); input handling
// lives in app.cpp, panels in panels.cpp, drawing in roadloop::render.

#include "app.hpp"
#include "panels.hpp"

#include "roadloop/render/offscreen.hpp"
#include "roadloop/render/renderer.hpp"
#include "roadloop/scene/io.hpp"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>

namespace {

// SIGTERM / SIGINT / SIGHUP: leave the loop, keeping unsaved changes in the autosave.
volatile std::sig_atomic_t gStopSignal = 0;
extern "C" void onStopSignal(int signal) {
  gStopSignal = signal;
}

using roadloop::viewer::App;

// Frames to draw after an event: ImGui settles within a few (hover, popups opening).
constexpr int kFramesAfterEvent = 4;

// The app of a window, noting that something happened (so the next frames are drawn).
// Frames still to draw after the last event (0: wait for one). One window per process.
int gFramesToDraw = 0;

App& appOf(GLFWwindow* window) {
  gFramesToDraw = kFramesAfterEvent;
  return *static_cast<App*>(glfwGetWindowUserPointer(window));
}

void onChar(GLFWwindow* window, unsigned int /*codepoint*/) {
  appOf(window);
}
void onWindowChange(GLFWwindow* window, int /*a*/, int /*b*/) {
  appOf(window);
}
void onRefresh(GLFWwindow* window) {
  appOf(window);
}
void onFocusOrEnter(GLFWwindow* window, int /*flag*/) {
  appOf(window);
}

// Window coordinates to framebuffer pixels (HiDPI: they differ).
glm::dvec2 toPixels(GLFWwindow* window, double x, double y) {
  int ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetWindowSize(window, &ww, &wh);
  glfwGetFramebufferSize(window, &fw, &fh);
  const double sx = ww > 0 ? static_cast<double>(fw) / ww : 1.0;
  const double sy = wh > 0 ? static_cast<double>(fh) / wh : 1.0;
  return {x * sx, y * sy};
}

void onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  appOf(window).onKey(key, mods, action == GLFW_REPEAT, ImGui::GetIO().WantCaptureKeyboard);
}

void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
  appOf(window).onMouseButton(button, action == GLFW_PRESS, mods, ImGui::GetIO().WantCaptureMouse);
}

void onCursor(GLFWwindow* window, double x, double y) {
  appOf(window).onCursor(toPixels(window, x, y));
}

void onScroll(GLFWwindow* window, double /*dx*/, double dy) {
  appOf(window).onScroll(dy, ImGui::GetIO().WantCaptureMouse);
}

void onClose(GLFWwindow* window) {
  // Intercepted: the app decides (quit now, or ask about unsaved changes first).
  glfwSetWindowShouldClose(window, GLFW_FALSE);
  appOf(window).requestQuit();
}

void onGlfwError(int code, const char* description) {
  std::fprintf(stderr, "roadloop-view: GLFW error %d: %s\n", code, description);
}

// The framebuffer as PNG: ROADLOOP_VIEW_SCREENSHOT_DIR (or the current folder) /
// roadloop-view-screenshot-N.png, N the first free number.
void writeScreenshot(App& app, int width, int height) {
  roadloop::render::Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height / 2; ++y) {  // GL's rows run bottom to top
    std::swap_ranges(
        image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)),
        image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y + 1)),
        image.rgba.begin() +
            static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(height - 1 - y)));
  }
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  const char* env = std::getenv("ROADLOOP_VIEW_SCREENSHOT_DIR");
  const std::filesystem::path dir = env != nullptr && *env != '\0' ? env : ".";
  std::filesystem::path file;
  for (int n = 0;; ++n) {
    file = dir / ("roadloop-view-screenshot-" + std::to_string(n) + ".png");
    if (!std::filesystem::exists(file)) break;
  }
  try {
    roadloop::scene::saveFileAtomically(file.string(), roadloop::render::encodePng(image));
    // The camera too, so a test driving the window can aim at world points.
    std::printf(
        "roadloop-view: screenshot %s (camera centre %.17g %.17g, %.17g units per pixel, %dx%d)\n",
        file.c_str(), app.view().camera.centre.x, app.view().camera.centre.y,
        app.view().camera.unitsPerPixel, width, height);
    std::fflush(stdout);
    app.say("screenshot " + file.string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadloop-view: %s\n", e.what());
    app.say(std::string("cannot write the screenshot: ") + e.what());
  }
}

// The scene layer is drawn once into a kept picture and shown from it each frame, the cars
// drawn over it; the picture is redrawn when the scene layer (App::sceneLayerVersion) or the
// view changes. The version also lets the renderer keep its fill and lines' buffers.
struct KeptScene {
  std::uint64_t version = 0;  // App::sceneLayerVersion of the picture; the shapes stamp
  roadloop::render::Camera camera;
  int width = 0, height = 0;
  double scale = 0.0;
  bool drawn = false;  // the renderer holds the picture of all of the above

  /// Whether the picture must be redrawn for the app as it is now.
  bool stale(App& app) {
    const std::uint64_t now = app.sceneLayerVersion();
    if (now != version) {
      version = now;
      drawn = false;
    }
    const roadloop::render::Camera& c = app.view().camera;
    return !drawn || c.centre != camera.centre || c.unitsPerPixel != camera.unitsPerPixel ||
           app.view().width != width || app.view().height != height || app.pixelScale() != scale;
  }
  void keep(roadloop::render::Renderer& renderer, App& app) {
    camera = app.view().camera;
    width = app.view().width;
    height = app.view().height;
    scale = app.pixelScale();
    renderer.keep(app.sceneLayer(), camera, width, height, static_cast<float>(scale), parts(app));
    drawn = true;
  }
  /// How the scene layer is drawn: stamped with its version and, when it was patched, naming
  /// what changed, so the renderer uploads and measures only that again.
  roadloop::render::DrawParts parts(App& app) const {
    roadloop::render::DrawParts p;
    p.shapesStamp = version;
    const App::SceneLayerChange change = app.sceneLayerChange();
    p.changedSince = change.since;
    p.changedLines = change.lines;
    p.changedFill = change.fill;
    return p;
  }
};

// Whether the window's framebuffer takes a kept picture exactly: 8 bits a colour channel, no
// multisampling (else the scene is drawn into it every frame).
bool windowTakesKeptPictures() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  GLint red = 0, green = 0, blue = 0, sampleBuffers = 0;
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT,
                                        GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE, &red);
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT,
                                        GL_FRAMEBUFFER_ATTACHMENT_GREEN_SIZE, &green);
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT,
                                        GL_FRAMEBUFFER_ATTACHMENT_BLUE_SIZE, &blue);
  glGetIntegerv(GL_SAMPLE_BUFFERS, &sampleBuffers);
  return red == 8 && green == 8 && blue == 8 && sampleBuffers == 0 && glGetError() == GL_NO_ERROR;
}

// Stopped by a signal with unsaved changes: they go to the autosave now (SPEC section 10), to
// be offered on the next open, never to the scene file itself.
void keepUnsavedWork(App& app) {
  if (!app.doc().dirty()) return;
  if (!app.writeAutosaveNow()) {
    std::fprintf(stderr, "roadloop-view: %s\n", app.autosaveError().c_str());
    return;
  }
  std::fprintf(stderr, "roadloop-view: stopped with unsaved changes; they are in %s\n",
               roadloop::scene::autosavePath(app.doc().path()).c_str());
}

int run(const std::string& path) {
  App app;
  app.setBackgroundChecks(true);  // the road checks never hold up a frame
  try {
    app.open(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadloop-view: %s\n", e.what());
    return 2;
  }

  std::signal(SIGTERM, onStopSignal);
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGHUP, onStopSignal);
  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() == GLFW_FALSE) {
    std::fprintf(stderr, "roadloop-view: cannot initialise GLFW (no display?)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(900, 680, app.title().c_str(), nullptr, nullptr);
  if (window == nullptr) {
    std::fprintf(stderr, "roadloop-view: cannot open a window with OpenGL 3.3 core\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window, &app);
  // Ours first: ImGui's backend chains to them from its own callbacks.
  glfwSetKeyCallback(window, onKey);
  glfwSetMouseButtonCallback(window, onMouseButton);
  glfwSetCursorPosCallback(window, onCursor);
  glfwSetScrollCallback(window, onScroll);
  glfwSetWindowCloseCallback(window, onClose);
  glfwSetCharCallback(window, onChar);
  glfwSetFramebufferSizeCallback(window, onWindowChange);
  glfwSetWindowSizeCallback(window, onWindowChange);
  glfwSetWindowRefreshCallback(window, onRefresh);
  glfwSetWindowFocusCallback(window, onFocusOrEnter);
  glfwSetCursorEnterCallback(window, onFocusOrEnter);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui::StyleColorsLight();
  float xscale = 1.0f, yscale = 1.0f;
  glfwGetWindowContentScale(window, &xscale, &yscale);
  if (xscale > 1.0f) ImGui::GetStyle().ScaleAllSizes(xscale);
  ImGui::GetIO().FontGlobalScale = xscale > 1.0f ? xscale : 1.0f;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330");

  int status = 0;
  try {
    roadloop::render::Renderer renderer;
    const bool keepScene = windowTakesKeptPictures();
    KeptScene kept;
    bool fitted = false;  // the first frame frames the scene, once the panel's size is known
    std::string title = app.title();
    double last = glfwGetTime();
    bool statusWasShown = false;
    gFramesToDraw = kFramesAfterEvent;
    while (!app.quit()) {
      // About 60 frames a second while something moves; otherwise frames are drawn only after
      // events (no busy loop where swapping does not wait for the display, as under Xvfb, and
      // no redrawing a large scene for nothing).
      // Checks running on the worker keep the frames coming until their results are shown.
      const bool moving = app.playing() || app.drag().kind != roadloop::viewer::Drag::Kind::None;
      const bool checking = app.pipeline().checksRunning();
      const double budget = moving                          ? 1.0 / 60.0 - (glfwGetTime() - last)
                            : gFramesToDraw > 0 || checking ? 1.0 / 60.0
                                                            : 0.5;
      if (budget > 0.0) {
        glfwWaitEventsTimeout(budget);
      } else {
        glfwPollEvents();
      }
      if (gStopSignal != 0) {
        keepUnsavedWork(app);
        break;
      }
      app.tickAutosave(glfwGetTime());
      const bool statusShown = glfwGetTime() < app.statusUntil();
      if (!moving && !checking && gFramesToDraw == 0 && statusShown == statusWasShown &&
          !app.quit()) {
        last = glfwGetTime();
        continue;
      }
      statusWasShown = statusShown;
      if (gFramesToDraw > 0) --gFramesToDraw;
      const double now = glfwGetTime();
      app.setClock(now);
      app.advance(now - last);
      last = now;

      int fw = 0, fh = 0, ww = 0, wh = 0;
      glfwGetFramebufferSize(window, &fw, &fh);
      glfwGetWindowSize(window, &ww, &wh);
      app.setWindowSize(fw, fh, ww);

      app.clampSelection();
      app.updateDerived();  // only does work when the document's revision changed
      if (app.title() != title) {
        title = app.title();
        glfwSetWindowTitle(window, title.c_str());
      }

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      roadloop::viewer::drawPanels(app);
      ImGui::Render();
      if (!fitted) {
        app.fitView();
        fitted = true;
      }

      if (kept.stale(app) && keepScene) kept.keep(renderer, app);
      if (!keepScene || !renderer.drawKept(app.view().width, app.view().height)) {
        renderer.draw(app.sceneLayer(), app.view().camera, app.view().width, app.view().height,
                      static_cast<float>(app.pixelScale()), /*clear=*/true, kept.parts(app));
      }
      renderer.draw(app.carLayer(), app.view().camera, app.view().width, app.view().height,
                    static_cast<float>(app.pixelScale()), /*clear=*/false);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (app.takeScreenshotRequest()) {
        writeScreenshot(app, app.view().width, app.view().height);
      }
      glfwSwapBuffers(window);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roadloop-view: %s\n", e.what());
    status = 1;
  }

  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::printf("usage: roadloop-view [SCENE]\n\nEdit a road and animate its cars. Keys:\n");
      std::string help = roadloop::viewer::helpText();
      for (char& c : help) {
        if (c == '\t') c = ' ';
      }
      std::printf("%s\n", help.c_str());
      return 0;
    }
    if (arg == "--version") {
      std::printf("roadloop-view %s\n", ROADLOOP_VERSION);
      return 0;
    }
    if (!path.empty() || (arg.size() > 1 && arg[0] == '-')) {
      std::fprintf(stderr, "roadloop-view: usage: roadloop-view [SCENE]\n");
      return 2;
    }
    path = arg;
  }
  return run(path);
}
