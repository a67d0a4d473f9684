#version 330 core
// Meshes. Lighting happens in view space, so the lights stay put relative to the camera.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;

uniform mat4 u_model_view;     // object -> view, multiplied in float64 on the CPU
uniform mat3 u_normal_matrix;  // inverse transpose of u_model_view's 3x3 (correct under non-uniform scale)
uniform mat4 u_projection;

out vec3 v_position_view;
out vec3 v_normal_view;
out vec2 v_uv;

void main() {
    vec4 position_view = u_model_view * vec4(a_position, 1.0);
    v_position_view = position_view.xyz;
    v_normal_view = u_normal_matrix * a_normal;
    v_uv = a_uv;
    gl_Position = u_projection * position_view;
}
