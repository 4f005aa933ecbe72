#version 330 core
in vec2 glyph_uv;
in vec4 overlay_color;

uniform sampler2D glyph_atlas;   // single channel: glyph coverage

out vec4 fragment_color;

void main() {
    float coverage = glyph_uv.x < 0.0 ? 1.0 : texture(glyph_atlas, glyph_uv).r;
    fragment_color = vec4(overlay_color.rgb, overlay_color.a * coverage);
}
