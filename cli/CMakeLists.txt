# roadloop: the headless command, one file per sub-command.

# 1. target
add_executable(roadloop)

# 2. headers: cli/*.hpp are private to the command

# 3. sources
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(roadloop PRIVATE ${_cli_sources})

# 4. dependencies
find_package(CLI11 REQUIRED)
target_link_libraries(roadloop PRIVATE roadloop::render roadloop::scene roadloop::geometry roadloop::anim CLI11::CLI11)
target_compile_definitions(roadloop PRIVATE ROADLOOP_VERSION="${PROJECT_VERSION}")
roadloop_target_defaults(roadloop)
# CLI11 2.1 defines its validators as objects in every translation unit that includes it
# (~10 s of -O2 code generation each): the sub-commands compile as two unity files.
set_target_properties(roadloop PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)

# 5. tests: tests/cli runs this executable as a process
