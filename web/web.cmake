# The browser build, included by the top-level CMakeLists.txt when configured with
# emcmake (tools/web.sh). The engine's own src/CMakeLists.txt is used unchanged; this file
# gives it what the native build finds with find_package: the header-only libraries as
# imported targets, reached through a folder of links to exactly those of Debian's
# headers (adding /usr/include itself would put the host's C library before
# emscripten's), and the scalar pair kernel (Debian's xsimd has no wasm target).

set(STAPLES_SIMD NONE CACHE STRING "SIMD level of the pair kernel (the web build has only the scalar kernel)" FORCE)
include(${CMAKE_SOURCE_DIR}/cmake/simd.cmake)

# C++ exceptions are how the engine reports bad input: WebAssembly's own (Chromium >= 95).
add_compile_options(-fwasm-exceptions)
add_link_options(-fwasm-exceptions)
# std::from_chars for double, which emscripten 3.1.6's libc++ lacks (web/compat/).
add_compile_options(-include ${CMAKE_SOURCE_DIR}/web/compat/charconv_double.hpp)

set(STAPLES_HOST_HEADERS ${CMAKE_BINARY_DIR}/host-headers)
file(MAKE_DIRECTORY ${STAPLES_HOST_HEADERS}/GL)
foreach(_link
    "Eigen=/usr/include/eigen3/Eigen"
    "toml++=/usr/include/toml++"
    "nlohmann=/usr/include/nlohmann"
    "boost=/usr/include/boost"
    "GL/glcorearb.h=/usr/include/GL/glcorearb.h"
    "stb_truetype.h=/usr/include/stb/stb_truetype.h"
    "stb_rect_pack.h=/usr/include/stb/stb_rect_pack.h")
  string(REPLACE "=" ";" _pair "${_link}")
  list(GET _pair 0 _name)
  list(GET _pair 1 _target)
  if(NOT EXISTS ${_target})
    message(FATAL_ERROR "web build: ${_target} not found (tools/install-deps.sh installs it)")
  endif()
  file(CREATE_LINK ${_target} ${STAPLES_HOST_HEADERS}/${_name} SYMBOLIC)
endforeach()

foreach(_target Eigen3::Eigen tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
  add_library(${_target} INTERFACE IMPORTED GLOBAL)
  if(NOT _target STREQUAL "Threads::Threads")
    set_target_properties(${_target} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${STAPLES_HOST_HEADERS}
                                                INTERFACE_INCLUDE_DIRECTORIES ${STAPLES_HOST_HEADERS})
  endif()
endforeach()

add_library(staples_warnings INTERFACE)
target_compile_options(staples_warnings INTERFACE -Wall -Wextra)

find_package(Git QUIET)

# staples_embed_text: defined by the top-level CMakeLists.txt before it includes this file.

add_subdirectory(src)
add_subdirectory(web)
