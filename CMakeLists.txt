cmake_minimum_required(VERSION 3.25)
project(staples VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STAPLES_RENDER "Build the OpenGL renderer (OSMesa/EGL, FFmpeg)" ON)
option(STAPLES_VIEWER "Build the GLFW + Dear ImGui viewer" ON)
# Tests and benchmarks are built by default when GoogleTest and Google Benchmark are found
# (`bash tools/install-deps.sh --tests` installs them); -DSTAPLES_TESTS=ON asks for them
# whether found or not.
find_package(GTest QUIET)
find_package(benchmark QUIET)
if(GTest_FOUND)
  option(STAPLES_TESTS "Build the tests" ON)
else()
  option(STAPLES_TESTS "Build the tests" OFF)
endif()
if(benchmark_FOUND)
  option(STAPLES_BENCH "Build the benchmarks" ON)
else()
  option(STAPLES_BENCH "Build the benchmarks" OFF)
endif()
if(NOT GTest_FOUND AND NOT STAPLES_TESTS)
  message(STATUS "staples: GoogleTest not found, tests not built (bash tools/install-deps.sh --tests)")
endif()
if(NOT benchmark_FOUND AND NOT STAPLES_BENCH)
  message(STATUS "staples: Google Benchmark not found, benchmarks not built (bash tools/install-deps.sh --tests)")
endif()
option(STAPLES_WERROR "Treat compiler warnings as errors (CI builds with it ON)" OFF)
option(STAPLES_PYTHON "Build the Python module when pybind11 is found" ON)

# Embeds a text file as a C++ string constant (shaders, the built-in demo scene).
function(staples_embed_text out_header symbol input)
  add_custom_command(OUTPUT ${out_header}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${out_header} -DSYMBOL=${symbol}
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${input} ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${input}")
endfunction()

# The browser build (tools/web.sh, docs/web.md): configured with emcmake, it builds the
# engine (scalar kernel, one thread) and the renderer's drawing code for WebGL2 into a
# folder of static files, and nothing else.
if(EMSCRIPTEN)
  include(${CMAKE_SOURCE_DIR}/web/web.cmake)
  return()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Boost.Geometry (header only): the union of a composite's rods for the GSD export.
find_package(Boost 1.71 REQUIRED)
find_package(PkgConfig REQUIRED)
# `cmake --install build --prefix DIR`: bin/staples and the Python package (below).
include(GNUInstallDirs)

include(${CMAKE_SOURCE_DIR}/cmake/simd.cmake)

add_library(staples_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside std::string (GCC bug 105329).
# -Wno-maybe-uninitialized on GCC < 13: with AVX-512 enabled, every _mm512_undefined_pd
# inside Eigen's and xsimd's inlined intrinsics is reported (GCC bug 105593).
target_compile_options(staples_warnings INTERFACE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>)
if(STAPLES_WERROR)
  target_compile_options(staples_warnings INTERFACE -Werror)
endif()

# Version string for provenance: git describe, taken at build time (src/CMakeLists.txt).
find_package(Git QUIET)

add_subdirectory(src)
add_subdirectory(fixtures)
if(STAPLES_RENDER)
  add_subdirectory(render)
endif()
if(STAPLES_VIEWER AND EXISTS ${CMAKE_SOURCE_DIR}/ui/CMakeLists.txt)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(STAPLES_PYTHON)
  # Debian's interpreter first: the project's virtual environment (tools/setup-python.sh)
  # is made from it, and pybind11-dev is built for it.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    add_subdirectory(python)
    target_compile_definitions(staples PRIVATE STAPLES_HAVE_PYTHON=1)  # for --version
  else()
    message(STATUS "staples: pybind11 or the Python headers not found; the Python module is not built")
  endif()
endif()
if(STAPLES_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STAPLES_BENCH)
  add_subdirectory(bench)
endif()
