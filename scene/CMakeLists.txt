# roadloop::scene: the document, JSON/GeoJSON load and save, and road+car checks (off_road).

# 1. target
add_library(roadloop_scene STATIC)
add_library(roadloop::scene ALIAS roadloop_scene)

# 2. headers
target_include_directories(roadloop_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# 3. sources
file(GLOB _scene_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
target_sources(roadloop_scene PRIVATE ${_scene_sources})

# 4. dependencies
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(roadloop_scene PUBLIC roadloop::geometry roadloop::anim nlohmann_json::nlohmann_json)
roadloop_target_defaults(roadloop_scene)

# 5. tests: tests/scene
