# roadloop::render_core: pure draw lists (document + derived data -> primitives), the GL
# backend's CPU-side tessellation and the SVG backend: no GL, no EGL.
# roadloop::render: that plus the OpenGL 3.3 core backend that draws draw lists, into a
# window's context or a headless EGL surfaceless one. GL and EGL are PRIVATE: no GL type
# appears in a public header.

# 1. targets
add_library(roadloop_render_core STATIC)
add_library(roadloop::render_core ALIAS roadloop_render_core)
add_library(roadloop_render STATIC)
add_library(roadloop::render ALIAS roadloop_render)

# 2. headers
target_include_directories(roadloop_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# 3. sources
target_sources(roadloop_render_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/draw_list.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/svg.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tessellate.cpp)
target_sources(roadloop_render PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/offscreen.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/png.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/renderer.cpp)

# The tessellation's square roots are of sums of squares: no errno to set, so they inline and
# vectorise (the results are the same, correctly rounded).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/tessellate.cpp PROPERTIES
  COMPILE_OPTIONS -fno-math-errno)

# 4. dependencies
target_link_libraries(roadloop_render_core PUBLIC roadloop::scene)
roadloop_target_defaults(roadloop_render_core)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_path(ROADLOOP_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_package(ZLIB REQUIRED)  # PNG's deflate (png.cpp)
target_include_directories(roadloop_render SYSTEM PRIVATE ${ROADLOOP_STB_INCLUDE_DIR})
target_link_libraries(roadloop_render PUBLIC roadloop::render_core
                      PRIVATE PkgConfig::EPOXY PkgConfig::EGL ZLIB::ZLIB)
roadloop_target_defaults(roadloop_render)

# 5. tests: tests/render (draw lists, tessellation and SVG need no GL context)
