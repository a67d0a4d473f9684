#version 330 core
// Blend shapes on the GPU: position = base + Σ w_i·delta_i over the active (non-zero) targets, the
// deltas read from texture buffers, the weights a uniform array: per frame the CPU sends only the
// weights. Normals blend the same way and are renormalised. With no active targets this is the plain
// mesh shader (the CPU path uploads its blended vertices as the "base").
// The host inserts "#define SCALAR_TEXELS" after the version line when RGB32F buffer textures are
// missing (GL 3.3 without ARB_texture_buffer_object_rgb32): then each vec3 is three R32F texels.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;

const int MAX_ACTIVE = 256;
uniform samplerBuffer u_position_deltas;   // texel t·n + v: target t's position delta at vertex v
uniform samplerBuffer u_normal_deltas;     // the same for normals
uniform int u_vertex_count;                // n
uniform int u_active_count;
uniform int u_active_target[MAX_ACTIVE];
uniform float u_active_weight[MAX_ACTIVE];

uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;
uniform mat4 u_projection;

out vec3 v_position_view;
out vec3 v_normal_view;
out vec2 v_uv;
out vec3 f_object_position;   // the blended vertex in object space, for transform feedback
out vec3 f_object_normal;

vec3 fetch3(samplerBuffer s, int i) {
#ifdef SCALAR_TEXELS
    return vec3(texelFetch(s, 3 * i).x, texelFetch(s, 3 * i + 1).x, texelFetch(s, 3 * i + 2).x);
#else
    return texelFetch(s, i).xyz;
#endif
}

void main() {
    vec3 p = a_position;
    vec3 n = a_normal;
    for (int i = 0; i < u_active_count; ++i) {
        int texel = u_active_target[i] * u_vertex_count + gl_VertexID;
        float w = u_active_weight[i];
        p += w * fetch3(u_position_deltas, texel);
        n += w * fetch3(u_normal_deltas, texel);
    }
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
