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
  target_compile_definitions(${name}_tests PRIVATE
    ROADLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROADLOOP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  roadloop_target_defaults(${name}_tests)
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

roadloop_test_suite(geometry roadloop::geometry)
roadloop_test_suite(anim roadloop::anim)
roadloop_test_suite(scene roadloop::scene)
roadloop_test_suite(cli roadloop::scene)
if(TARGET cli_tests)
  add_dependencies(cli_tests roadloop)
  target_compile_definitions(cli_tests PRIVATE ROADLOOP_EXE="$<TARGET_FILE:roadloop>")
endif()
