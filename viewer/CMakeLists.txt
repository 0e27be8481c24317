# roadloop-view: the GLFW window, the frame loop, Dear ImGui panels, mouse/keyboard editing.

# 1. targets: the window-free core (state, input -> edits, picking; tested in tests/viewer)
# and the executable (GLFW, the frame loop, ImGui panels)
add_library(roadloop_viewer_core STATIC)
add_executable(roadloop-view)

# 2. headers: the viewer's own, private to it and its tests
target_include_directories(roadloop_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# 3. sources
target_sources(roadloop_viewer_core PRIVATE app.cpp keys.cpp picking.cpp pipeline.cpp)
target_compile_definitions(roadloop_viewer_core PRIVATE
  ROADLOOP_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scenes/oval.json")
target_sources(roadloop-view PRIVATE main.cpp panels.cpp)
target_compile_definitions(roadloop-view PRIVATE ROADLOOP_VERSION="${PROJECT_VERSION}")

# 4. dependencies. Debian's libimgui.a holds the core and the GLFW / OpenGL 3 backends; its
# headers are included as SYSTEM so our warnings (-Wold-style-cast, ...) stay on our code.
find_package(glfw3 3.3 REQUIRED)
# The core uses GLFW's key codes only (a header), no GLFW function.
target_include_directories(roadloop_viewer_core SYSTEM PRIVATE
  $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(roadloop_viewer_core PUBLIC roadloop::render roadloop::scene)
roadloop_target_defaults(roadloop_viewer_core)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED imgui)
find_library(ROADLOOP_IMGUI_LIBRARY NAMES libimgui.a imgui HINTS ${IMGUI_LIBRARY_DIRS} REQUIRED)
find_library(ROADLOOP_STB_LIBRARY NAMES stb REQUIRED)  # imgui_draw uses stb_rect_pack from it
find_path(ROADLOOP_IMGUI_BACKENDS imgui_impl_glfw.h HINTS ${IMGUI_INCLUDE_DIRS}
          PATH_SUFFIXES backends REQUIRED)
target_include_directories(roadloop-view SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS} ${ROADLOOP_IMGUI_BACKENDS})
target_link_libraries(roadloop-view PRIVATE
  roadloop_viewer_core roadloop::render roadloop::scene ${ROADLOOP_IMGUI_LIBRARY} ${ROADLOOP_STB_LIBRARY} glfw PkgConfig::EPOXY ${CMAKE_DL_LIBS})
roadloop_target_defaults(roadloop-view)

# 5. tests: tests/viewer (a real window under xvfb-run, driven by xdotool)
