#version 330 core
// One capsule (spherocylinder) per instance: a quad around its axis, a pixel larger
// than the capsule so the anti-aliased edge fits inside.
layout(location = 0) in vec4 axis;    // from.xy, to.xy in the plane
layout(location = 1) in float radius;
layout(location = 2) in vec4 color;

uniform vec2 plane_scale;     // clip = plane * plane_scale + plane_offset
uniform vec2 plane_offset;
uniform float pixel_size;     // one pixel in plane units

out vec2 plane_position;
flat out vec4 capsule_axis;
flat out float capsule_radius;
flat out vec4 capsule_color;

void main() {
    vec2 from = axis.xy;
    vec2 to = axis.zw;
    vec2 along = to - from;
    float length_along = length(along);
    vec2 tangent = length_along > 0.0 ? along / length_along : vec2(1.0, 0.0);
    vec2 normal = vec2(-tangent.y, tangent.x);
    float reach = radius + pixel_size;
    // Triangle strip corners: (-1,-1), (1,-1), (-1,1), (1,1).
    vec2 corner = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, (gl_VertexID & 2) == 0 ? -1.0 : 1.0);
    vec2 center = 0.5 * (from + to);
    plane_position = center + tangent * corner.x * (0.5 * length_along + reach)
                            + normal * corner.y * reach;
    capsule_axis = axis;
    capsule_radius = radius;
    capsule_color = color;
    gl_Position = vec4(plane_position * plane_scale + plane_offset, 0.0, 1.0);
}
