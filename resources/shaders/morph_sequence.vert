#version 330 core
// Keyed mesh states: the previous and the next state arrive as two vertex streams and blend as
// (1 - s)·prev + s·next with s a uniform, as in the lecture's HLSL; normals blend the same way
// and are renormalised. Switching states is a change of attribute offsets, not an upload.

layout(location = 0) in vec3 a_position;        // previous state
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_next_position;   // next state
layout(location = 4) in vec3 a_next_normal;

uniform float u_s;
uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;
uniform mat4 u_projection;

out vec3 v_position_view;
out vec3 v_normal_view;
out vec2 v_uv;
out vec3 f_object_position;
out vec3 f_object_normal;

void main() {
    vec3 p = (1.0 - u_s) * a_position + u_s * a_next_position;
    vec3 n = (1.0 - u_s) * a_normal + u_s * a_next_normal;
    float len = length(n);
    n = len > 0.0 ? n / len : vec3(0.0, 1.0, 0.0);
    f_object_position = p;
    f_object_normal = n;
    vec4 position_view = u_model_view * vec4(p, 1.0);
    v_position_view = position_view.xyz;
    v_normal_view = u_normal_matrix * n;
    v_uv = a_uv;
    gl_Position = u_projection * position_view;
}
