# Fuzz harnesses, built two ways:
# - from the top-level build (ROADLOOP_BUILD_FUZZ_REPLAY): each harness with replay_main.cpp
#   under the build's compiler, as a ctest fuzz_replay_NAME over fuzz/corpus/NAME;
# - as its own project (`cmake -S fuzz -DCMAKE_CXX_COMPILER=clang++-14`, what fuzz/run.sh
#   does) with ROADLOOP_FUZZ=ON: libFuzzer binaries NAME_fuzz, the three libraries
#   instrumented with -fsanitize=fuzzer-no-link,address,undefined. Only geometry, anim and
#   scene are built there: the harnesses need nothing else.

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(roadloop_fuzz LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
  endif()
  option(ROADLOOP_FUZZ "Build libFuzzer binaries (clang) instead of replay drivers" ON)
  if(ROADLOOP_FUZZ)
    # A build of its own, so instrumenting everything (CGAL's headers too) is the point.
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                        -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  endif()
  list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../cmake)
  include(roadloop_warnings)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../geometry geometry)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../anim anim)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../scene scene)
  enable_testing()

else()
  set(ROADLOOP_FUZZ OFF)
endif()

# roadloop_fuzz_harness(NAME LIB): fuzz/NAME_fuzz.cpp against LIB.
function(roadloop_fuzz_harness name lib)
  if(ROADLOOP_FUZZ)
    add_executable(${name}_fuzz ${name}_fuzz.cpp)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    set(_target ${name}_fuzz)
    set(_replay -runs=0)  # a directory argument alone would start fuzzing
  else()
    add_executable(fuzz_replay_${name} ${name}_fuzz.cpp replay_main.cpp)
    set(_target fuzz_replay_${name})
    set(_replay)
  endif()
  target_link_libraries(${_target} PRIVATE ${lib})
  roadloop_target_defaults(${_target})
  add_test(NAME fuzz_replay_${name}
           COMMAND ${_target} ${_replay} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 600)
endfunction()

roadloop_fuzz_harness(scene_reader roadloop::scene)
roadloop_fuzz_harness(geometry roadloop::geometry)
roadloop_fuzz_harness(anim roadloop::anim)
roadloop_fuzz_harness(batch_reader roadloop::scene)
roadloop_fuzz_harness(check roadloop::scene)
