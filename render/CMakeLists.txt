# roadloop::render: pure draw lists (document + derived data -> primitives) and the OpenGL 3.3
# core backend that draws them, into a window's context or a headless EGL surfaceless one.
# GL and EGL are PRIVATE: no GL type appears in a public header.

# 1. target
add_library(roadloop_render STATIC)
add_library(roadloop::render ALIAS roadloop_render)

# 2. headers
target_include_directories(roadloop_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# 3. sources
file(GLOB _render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
target_sources(roadloop_render PRIVATE ${_render_sources})

# 4. dependencies
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_path(ROADLOOP_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(roadloop_render SYSTEM PRIVATE ${ROADLOOP_STB_INCLUDE_DIR})
target_link_libraries(roadloop_render PUBLIC roadloop::scene PRIVATE PkgConfig::EPOXY PkgConfig::EGL)
roadloop_target_defaults(roadloop_render)

# 5. tests: tests/render
