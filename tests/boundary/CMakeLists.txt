# The engine's boundary (issue 12): code outside src/ sees only include/staples/.
#
# boundary_internal_header_refused: a file compiled with the include path every target
#   outside the engine gets (the renderer's, which carries the engine's public one) finds
#   "staples/scene.hpp" but not an internal header (src/checkpoint.hpp).
# boundary_public_headers_alone: every public header compiles with that same path alone,
#   so no public header reaches into src/.
# boundary_includes: app/, render/, ui/, bench/, python/ and fixtures/ name engine headers
#   only as "staples/<name>.hpp" (check_includes.cmake).
set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
file(MAKE_DIRECTORY ${_probe_dir})
# (a public header first: were the path wrong, that one would not be found and the test
# would fail on the message)
file(WRITE ${_probe_dir}/internal_header.cpp
     "#include \"staples/scene.hpp\"\n#include \"checkpoint.hpp\"\nint main() { return 0; }\n")
file(GLOB _public RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/staples/*.hpp)
set(_text "")
foreach(h IN LISTS _public)
  string(APPEND _text "#include \"${h}\"\n")
endforeach()
file(WRITE ${_probe_dir}/public_headers.cpp "${_text}int main() { return 0; }\n")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/staples)

# The include path outside the engine: the public usage requirements of the engine (and of
# the renderer where it is built), as app/, ui/, bench/ and python/ receive them.
if(TARGET staples_render)
  set(_outside staples_render)
else()
  set(_outside staples_engine)
endif()
set(_includes "-I$<JOIN:$<TARGET_PROPERTY:${_outside},INTERFACE_INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>")
add_test(NAME boundary_internal_header_refused
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${_includes} ${_probe_dir}/internal_header.cpp
  COMMAND_EXPAND_LISTS)
set_tests_properties(boundary_internal_header_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "checkpoint\\.hpp: No such file or directory" LABELS boundary)
add_test(NAME boundary_public_headers_alone
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${_includes} ${_probe_dir}/public_headers.cpp
  COMMAND_EXPAND_LISTS)
set_tests_properties(boundary_public_headers_alone PROPERTIES LABELS boundary)
add_test(NAME boundary_includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(boundary_includes PROPERTIES LABELS boundary)
# boundary_rooms: the rooms of src/ are layers (check_rooms.cmake).
add_test(NAME boundary_rooms
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_rooms.cmake)
set_tests_properties(boundary_rooms PROPERTIES LABELS boundary)
