#version 300 es
// The web build's preamble (web/embed_shader.cmake), in place of the desktop's
// "#version 330 core": the shaders of shaders/ are GLSL ES 3.00 with it.
precision highp float;
precision highp int;
precision highp sampler2D;
