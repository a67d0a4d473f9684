#version 330 core
// Lines: world points to clip space; line.geom widens each segment into a screen-space quad.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;

uniform mat4 u_view_projection;

out vec4 g_color;

void main() {
    g_color = a_color;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
