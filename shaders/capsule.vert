#version 330 core
// One quad per rod, a pixel larger than the rod's capsule (spherocylinder) so the
// anti-aliased edge fits inside: the quads of a staple cover its three rods tightly and
// never the empty inside of the U. Each instance carries all three axes of its body so
// the fragment shader can shade the body as one shape.
layout(location = 0) in vec4 axis0;   // from.xy, to.xy of the body's rods, in the plane
layout(location = 1) in vec4 axis1;
layout(location = 2) in vec4 axis2;
layout(location = 3) in vec3 shape;   // own rod (0..2), outer radius, fill radius
layout(location = 4) in vec4 fill;
layout(location = 5) in vec4 edge;

uniform vec2 plane_scale;     // clip = plane * plane_scale + plane_offset
uniform vec2 plane_offset;
uniform float pixel_size;     // one pixel in plane units

flat out vec4 rod_axis[3];
flat out vec3 rod_shape;
flat out vec4 fill_color;
flat out vec4 edge_color;

void main() {
    int own = int(shape.x + 0.5);
    vec4 axis = own == 0 ? axis0 : (own == 1 ? axis1 : axis2);
    vec2 from = axis.xy;
    vec2 along = axis.zw - from;
    float length_along = length(along);
    vec2 tangent = length_along > 0.0 ? along / length_along : vec2(1.0, 0.0);
    vec2 normal = vec2(-tangent.y, tangent.x);
    float reach = shape.y + pixel_size;
    // Triangle strip corners: (-1,-1), (1,-1), (-1,1), (1,1).
    vec2 corner = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, (gl_VertexID & 2) == 0 ? -1.0 : 1.0);
    vec2 center = 0.5 * (from + axis.zw);
    vec2 plane_position = center + tangent * corner.x * (0.5 * length_along + reach)
                                 + normal * corner.y * reach;
    rod_axis[0] = axis0;
    rod_axis[1] = axis1;
    rod_axis[2] = axis2;
    rod_shape = shape;
    fill_color = fill;
    edge_color = edge;
    gl_Position = vec4(plane_position * plane_scale + plane_offset, 0.0, 1.0);
}
