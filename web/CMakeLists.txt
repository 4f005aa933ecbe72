# The page: the engine (src/, unchanged) and the renderer's drawing code (render/, the
# files that draw a Snapshot; not its contexts, PNG or video writers) with the shaders of
# shaders/ for WebGL2, a little glue exposed to JavaScript with embind, and the page's
# HTML and JavaScript, written into ${CMAKE_BINARY_DIR}/site as plain static files.

# The shaders, each with the GLSL ES 3.00 preamble in place of its #version line.
set(_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/embedded)
set(_shader_headers "")
foreach(_shader capsule.vert capsule.frag overlay.vert overlay.frag)
  string(REPLACE "." "_" _symbol ${_shader})
  set(_header ${_shader_dir}/${_symbol}.hpp)
  add_custom_command(OUTPUT ${_header}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/shaders/${_shader} -DOUTPUT=${_header}
            -DSYMBOL=${_symbol}_source -DPREAMBLE=${CMAKE_CURRENT_SOURCE_DIR}/glsl_es_preamble.glsl
            -DEMBED=${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake
    DEPENDS ${PROJECT_SOURCE_DIR}/shaders/${_shader} ${CMAKE_CURRENT_SOURCE_DIR}/glsl_es_preamble.glsl
            ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${_shader} for WebGL2")
  list(APPEND _shader_headers ${_header})
endforeach()
# The yuv shaders serve only the video read-back, which the page does not have.
file(WRITE ${_shader_dir}/yuv_vert.hpp "#pragma once\ninline constexpr char yuv_vert_source[] = \"\";\n")
file(WRITE ${_shader_dir}/yuv_frag.hpp "#pragma once\ninline constexpr char yuv_frag_source[] = \"\";\n")

# The teaching presets (assets/scenes/viewer/), embedded (web/presets.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/presets.cmake)
staples_web_presets(${CMAKE_CURRENT_BINARY_DIR}/embedded _preset_headers)

add_library(staples_render_web STATIC
  ${PROJECT_SOURCE_DIR}/render/color.cpp
  ${PROJECT_SOURCE_DIR}/render/capsule_instances.cpp
  ${PROJECT_SOURCE_DIR}/render/gl_functions.cpp
  ${PROJECT_SOURCE_DIR}/render/gl_program.cpp
  ${PROJECT_SOURCE_DIR}/render/glyph_atlas.cpp
  ${PROJECT_SOURCE_DIR}/render/overlay_geometry.cpp
  ${PROJECT_SOURCE_DIR}/render/periodic_images.cpp
  ${PROJECT_SOURCE_DIR}/render/scene_renderer.cpp
  ${PROJECT_SOURCE_DIR}/render/scene_style.cpp
  ${PROJECT_SOURCE_DIR}/render/staple_coloring.cpp
  ${PROJECT_SOURCE_DIR}/render/view_transform.cpp
  stb_impl.cpp
  ${_shader_headers})
target_include_directories(staples_render_web PUBLIC ${PROJECT_SOURCE_DIR}/render PRIVATE ${_shader_dir})
# The font is a file of the page's in-memory file system, preloaded (below).
target_compile_definitions(staples_render_web PRIVATE STAPLES_FONT_FILE="/fonts/DejaVuSans.ttf")
target_link_libraries(staples_render_web PUBLIC staples_engine PRIVATE staples_warnings)

set(STAPLES_WEB_FONT /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
set(STAPLES_WEB_SITE ${CMAKE_BINARY_DIR}/site)
add_executable(staples_web session.cpp web_gl.cpp bindings.cpp compat/charconv_double.cpp ${_preset_headers})
target_include_directories(staples_web PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/embedded)
target_link_libraries(staples_web PRIVATE staples_engine staples_render_web staples_warnings nlohmann_json::nlohmann_json)
set_target_properties(staples_web PROPERTIES OUTPUT_NAME staples SUFFIX ".js"
                      RUNTIME_OUTPUT_DIRECTORY ${STAPLES_WEB_SITE})
target_link_options(staples_web PRIVATE
  -lembind
  -sMODULARIZE=1 -sEXPORT_NAME=createStaples
  -sENVIRONMENT=web
  -sALLOW_MEMORY_GROWTH=1
  -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2
  --preload-file ${STAPLES_WEB_FONT}@/fonts/DejaVuSans.ttf)

# The page's own files, and Chart.js from Debian's libjs-chart.js.
set(_page_files index.html page.js style.css)
set(_site_outputs "")
foreach(_file ${_page_files})
  add_custom_command(OUTPUT ${STAPLES_WEB_SITE}/${_file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/site/${_file} ${STAPLES_WEB_SITE}/${_file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/site/${_file})
  list(APPEND _site_outputs ${STAPLES_WEB_SITE}/${_file})
endforeach()
set(STAPLES_CHART_JS /usr/share/javascript/chart.js/chart.min.js)
if(NOT EXISTS ${STAPLES_CHART_JS})
  message(FATAL_ERROR "web build: ${STAPLES_CHART_JS} not found (Debian: libjs-chart.js)")
endif()
add_custom_command(OUTPUT ${STAPLES_WEB_SITE}/chart.min.js
  COMMAND ${CMAKE_COMMAND} -E copy ${STAPLES_CHART_JS} ${STAPLES_WEB_SITE}/chart.min.js
  DEPENDS ${STAPLES_CHART_JS})
add_custom_target(staples_site ALL DEPENDS ${_site_outputs} ${STAPLES_WEB_SITE}/chart.min.js staples_web)
