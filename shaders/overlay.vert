#version 330 core
// Overlay quads (text glyphs, panels, colour bar) in pixel coordinates, origin top left.
layout(location = 0) in vec2 pixel_position;
layout(location = 1) in vec2 atlas_uv;   // negative: no texture, plain colour
layout(location = 2) in vec4 color;

uniform vec2 image_size;

out vec2 glyph_uv;
out vec4 overlay_color;

void main() {
    glyph_uv = atlas_uv;
    overlay_color = color;
    vec2 clip = vec2(2.0 * pixel_position.x / image_size.x - 1.0,
                     1.0 - 2.0 * pixel_position.y / image_size.y);
    gl_Position = vec4(clip, 0.0, 1.0);
}
