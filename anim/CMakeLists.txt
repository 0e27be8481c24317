# roadloop::anim: poses, keyframes, the three interpolation modes, re-timing, sampling. GLM only.

# 1. target
add_library(roadloop_anim STATIC)
add_library(roadloop::anim ALIAS roadloop_anim)

# 2. headers
target_include_directories(roadloop_anim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# 3. sources
file(GLOB _anim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
target_sources(roadloop_anim PRIVATE ${_anim_sources})

# 4. dependencies
find_package(glm REQUIRED)
target_link_libraries(roadloop_anim PUBLIC glm::glm)
roadloop_target_defaults(roadloop_anim)

# 5. tests: tests/anim
