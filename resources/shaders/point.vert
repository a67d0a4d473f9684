#version 330 core
// Round screen-space points (keyframe dots, pivots); needs GL_PROGRAM_POINT_SIZE enabled.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;

uniform mat4 u_view_projection;
uniform float u_size_px;

out vec4 f_color;

void main() {
    f_color = a_color;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
    gl_PointSize = u_size_px;
}
