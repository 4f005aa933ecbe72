# staples_viewer: `staples view`, the interactive GLFW + Dear ImGui front end. Defined
# only when both are found, so that the rest builds without them (and `staples view`
# then says it was not built).
#
# No GL library is linked here either: GLFW and ImGui's OpenGL3 backend dlopen libGL
# when the window opens, and the scene renderer loads its entry points through
# glfwGetProcAddress. So `staples run` never loads libGL and OSMesa keeps working in
# the same executable (TOOLCHAIN.md's trap; check with `ldd staples`).
find_package(glfw3 QUIET)
find_package(Threads REQUIRED)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
if(NOT glfw3_FOUND OR NOT IMGUI_FOUND OR NOT TARGET staples_render)
  message(STATUS "staples view: not built (needs GLFW, Dear ImGui and the renderer)")
  return()
endif()

add_library(staples_viewer STATIC
  glfw_context.cpp
  physics_thread.cpp
  plots.cpp
  layout.cpp
  presets.cpp
  record_cadence.cpp
  scene_export.cpp
  view_script.cpp
  viewer.cpp
  viewer_canvas.cpp
  viewer_panels.cpp)
target_include_directories(staples_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE /usr/include/imgui/backends)
target_compile_definitions(staples_viewer PRIVATE
  STAPLES_SCENES_DIR="${PROJECT_SOURCE_DIR}/assets/scenes"
  STAPLES_UI_FONT_FILE="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
target_link_libraries(staples_viewer
  PUBLIC staples_engine staples_render CLI11::CLI11
  PRIVATE staples_warnings glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} Threads::Threads)
