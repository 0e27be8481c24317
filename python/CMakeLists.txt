# roadloop (Python): the pybind11 module of SPEC section 8, built for Debian's /usr/bin/python3
# into ${CMAKE_BINARY_DIR}/python, with its .pyi stub beside it. Skipped, with a message,
# when that interpreter, pybind11 or numpy is missing (scripts/install-deps.sh installs them).

set(ROADLOOP_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Interpreter the Python module is built for (Debian's, where its numpy and shapely are)")
if(NOT EXISTS "${ROADLOOP_PYTHON}")
  message(STATUS "roadloop: ${ROADLOOP_PYTHON} not found: the Python module is not built")
  return()
endif()
# pybind11's classic FindPythonLibsNew reads PYTHON_EXECUTABLE: the interpreter on PATH may be
# another build, whose headers and ABI tag would not match Debian's numpy.
set(PYTHON_EXECUTABLE "${ROADLOOP_PYTHON}" CACHE FILEPATH "" FORCE)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "roadloop: pybind11 not found (Debian pybind11-dev): the Python module is not built")
  return()
endif()
execute_process(COMMAND "${ROADLOOP_PYTHON}" -c "import numpy"
                RESULT_VARIABLE _numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(_numpy_missing)
  message(STATUS "roadloop: numpy does not import under ${ROADLOOP_PYTHON} (Debian python3-numpy): the Python module is not built")
  return()
endif()

# 1. target
pybind11_add_module(roadloop_python MODULE)
set(_python_out ${CMAKE_BINARY_DIR}/python)
set_target_properties(roadloop_python PROPERTIES
  OUTPUT_NAME roadloop
  LIBRARY_OUTPUT_DIRECTORY ${_python_out})
# A shared object takes the static libraries in whole: their code must be position-independent
# (Debian's default -fPIE is not enough for a shared object). Set here, on the libraries the
# module links, so the executables and a build without the module are left as they were.
set_target_properties(roadloop_geometry roadloop_anim roadloop_scene PROPERTIES
  POSITION_INDEPENDENT_CODE ON)

# 2. headers: python/src/*.hpp are private to the module; the stub is its public face, copied
#    beside the .so at build time so editors complete the names.
add_custom_command(
  OUTPUT ${_python_out}/roadloop.pyi
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/roadloop.pyi
          ${_python_out}/roadloop.pyi
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/roadloop.pyi
  COMMENT "roadloop.pyi beside the Python module")
add_custom_target(roadloop_python_stub ALL DEPENDS ${_python_out}/roadloop.pyi)
add_dependencies(roadloop_python roadloop_python_stub)

# 3. sources
file(GLOB _python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
target_sources(roadloop_python PRIVATE ${_python_sources})

# 4. dependencies
find_package(Threads REQUIRED)
target_link_libraries(roadloop_python PRIVATE roadloop::scene roadloop::geometry Threads::Threads)
target_compile_definitions(roadloop_python PRIVATE ROADLOOP_VERSION="${PROJECT_VERSION}")
roadloop_target_defaults(roadloop_python)

# 5. tests: tests/python (pytest under the same interpreter), registered from here because the
#    test needs the module's folder and the interpreter chosen above.
if(ROADLOOP_BUILD_TESTS)
  execute_process(COMMAND "${ROADLOOP_PYTHON}" -c "import pytest, shapely"
                  RESULT_VARIABLE _pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(_pytest_missing)
    message(WARNING "roadloop: pytest or shapely does not import under ${ROADLOOP_PYTHON} (Debian python3-pytest, python3-shapely): the python_module test is not registered")
    return()
  endif()
  # No cache or bytecode written into the shared source tree.
  set(_python_env
    "PYTHONPATH=${_python_out}"
    "PYTHONDONTWRITEBYTECODE=1"
    "ROADLOOP_EXE=$<TARGET_FILE:roadloop>")
  if(ROADLOOP_SANITIZE)
    # The interpreter is not instrumented: the sanitizer runtimes must be loaded first.
    # CPython's own allocations are not freed at exit, so leak detection is off; PYTHONMALLOC
    # sends its objects through malloc so ASan sees them too.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE _libubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _python_env
      "LD_PRELOAD=${_libasan}:${_libubsan}"
      "ASAN_OPTIONS=detect_leaks=0"
      "PYTHONMALLOC=malloc")
  endif()
  add_test(NAME python_module
           COMMAND "${ROADLOOP_PYTHON}" -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${_python_env}" TIMEOUT 900)
endif()
