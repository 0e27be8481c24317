# One GoogleTest executable per library; tests/data holds fixtures, scenes/ the examples.
find_package(GTest REQUIRED)

# roadloop_test_suite(NAME LIBS...) builds tests/NAME/*_test.cpp into NAME_tests.
function(roadloop_test_suite name)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cpp)
  if(NOT _sources)
    return()
  endif()
  add_executable(${name}_tests ${_sources})
  target_link_libraries(${name}_tests PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/
  target_compile_definitions(${name}_tests PRIVATE
    ROADLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROADLOOP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  roadloop_target_defaults(${name}_tests)
  set_target_properties(${name}_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

roadloop_test_suite(geometry roadloop::geometry)
roadloop_test_suite(anim roadloop::anim)
roadloop_test_suite(scene roadloop::scene)
roadloop_test_suite(render roadloop::render)
if(TARGET render_tests)
  add_dependencies(render_tests roadloop)
  target_compile_definitions(render_tests PRIVATE ROADLOOP_EXE="$<TARGET_FILE:roadloop>")
endif()
roadloop_test_suite(cli roadloop::scene)
if(TARGET cli_tests)
  add_dependencies(cli_tests roadloop)
  target_compile_definitions(cli_tests PRIVATE ROADLOOP_EXE="$<TARGET_FILE:roadloop>")
endif()
roadloop_test_suite(hardening roadloop::scene)
if(TARGET hardening_tests)
  add_dependencies(hardening_tests roadloop)
  target_compile_definitions(hardening_tests PRIVATE ROADLOOP_EXE="$<TARGET_FILE:roadloop>")
endif()

# The viewer without a window: keys and mouse -> document edits (tests/viewer/*_test.cpp).
if(TARGET roadloop_viewer_core)
  roadloop_test_suite(viewer roadloop_viewer_core)
endif()

# The viewer in a real window: xvfb-run + xdotool drive roadloop-view (skipped without them).
if(TARGET roadloop-view)
  find_package(Python3 COMPONENTS Interpreter)
  add_test(NAME viewer_window
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/viewer/window_test.sh
                   $<TARGET_FILE:roadloop-view> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/viewer_window)
  set_tests_properties(viewer_window PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS window)
endif()
