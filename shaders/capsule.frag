#version 330 core
// Exact distance to the capsule's axis segment; a one-pixel smoothstep gives the
// anti-aliased edge (no multisampling needed).
in vec2 plane_position;
flat in vec4 capsule_axis;
flat in float capsule_radius;
flat in vec4 capsule_color;

uniform float pixel_size;

out vec4 fragment_color;

void main() {
    vec2 from = capsule_axis.xy;
    vec2 along = capsule_axis.zw - from;
    float t = clamp(dot(plane_position - from, along) / max(dot(along, along), 1e-12), 0.0, 1.0);
    float distance_to_axis = length(plane_position - (from + t * along));
    float coverage = 1.0 - smoothstep(capsule_radius - 0.5 * pixel_size,
                                      capsule_radius + 0.5 * pixel_size, distance_to_axis);
    if (coverage <= 0.0) discard;
    fragment_color = vec4(capsule_color.rgb, capsule_color.a * coverage);
}
