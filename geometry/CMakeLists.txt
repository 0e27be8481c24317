# roadloop::geometry: road polygons, validity, triangulation, smooth preview, comparison.
# CGAL and OpenSubdiv are PRIVATE: none of their types appear in a public header.

# 1. target
add_library(roadloop_geometry STATIC)
add_library(roadloop::geometry ALIAS roadloop_geometry)

# 2. headers
target_include_directories(roadloop_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# 3. sources
file(GLOB _geometry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
target_sources(roadloop_geometry PRIVATE ${_geometry_sources})

# 4. dependencies
find_package(glm REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenSubdiv REQUIRED)
target_link_libraries(roadloop_geometry PUBLIC glm::glm PRIVATE CGAL::CGAL OpenSubdiv::osdCPU)
roadloop_target_defaults(roadloop_geometry)

# 5. tests: tests/geometry
