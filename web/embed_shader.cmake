# Embeds a shader of shaders/ for WebGL2: its first line, "#version 330 core", is
# replaced by PREAMBLE (GLSL ES 3.00 and default precisions); the rest is unchanged.
file(READ ${INPUT} source)
file(READ ${PREAMBLE} preamble)
string(REGEX REPLACE "^#version 330 core\r?\n" "" body "${source}")
if(body STREQUAL source)
  message(FATAL_ERROR "${INPUT}: the first line is not #version 330 core")
endif()
file(WRITE ${OUTPUT}.glsl "${preamble}${body}")
set(INPUT ${OUTPUT}.glsl)
include(${EMBED})
