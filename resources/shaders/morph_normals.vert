#version 330 core
// Second pass of blend shapes with recomputed normals: the blended positions (written by the first
// pass through transform feedback) are read back from a texture buffer, and each vertex's normal is
// the sum of cross(b - a, c - a) (twice the area times the unit normal) over the faces around it and
// around every vertex at the same base position (UV seams), normalised: the CPU's welded_normals.
// "#define SCALAR_TEXELS" (inserted by the host) reads vec3s / ivec3s as three single-channel texels.

layout(location = 2) in vec2 a_uv;

uniform samplerBuffer u_positions;      // texel v: blended position of vertex v
uniform isamplerBuffer u_faces;         // texel f: the three vertex indices of face f
uniform isamplerBuffer u_ring;          // faces around each group of coincident vertices, group after group
uniform isamplerBuffer u_ring_range;    // texel v: [start, stop) of vertex v's group in u_ring

uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;
uniform mat4 u_projection;

out vec3 v_position_view;
out vec3 v_normal_view;
out vec2 v_uv;
out vec3 f_object_position;
out vec3 f_object_normal;

vec3 position(int i) {
#ifdef SCALAR_TEXELS
    return vec3(texelFetch(u_positions, 3 * i).x, texelFetch(u_positions, 3 * i + 1).x,
                texelFetch(u_positions, 3 * i + 2).x);
#else
    return texelFetch(u_positions, i).xyz;
#endif
}

ivec3 face(int f) {
#ifdef SCALAR_TEXELS
    return ivec3(texelFetch(u_faces, 3 * f).x, texelFetch(u_faces, 3 * f + 1).x, texelFetch(u_faces, 3 * f + 2).x);
#else
    return texelFetch(u_faces, f).xyz;
#endif
}

void main() {
    int v = gl_VertexID;
    vec3 p = position(v);
    vec3 sum = vec3(0.0);
    ivec2 range = texelFetch(u_ring_range, v).xy;
    for (int i = range.x; i < range.y; ++i) {
        ivec3 f = face(texelFetch(u_ring, i).x);
        vec3 a = position(f.x);
        sum += cross(position(f.y) - a, position(f.z) - a);
    }
    float len = length(sum);
    vec3 n = len > 0.0 ? sum / len : vec3(0.0, 1.0, 0.0);
    f_object_position = p;
    f_object_normal = n;
    vec4 position_view = u_model_view * vec4(p, 1.0);
    v_position_view = position_view.xyz;
    v_normal_view = u_normal_matrix * n;
    v_uv = a_uv;
    gl_Position = u_projection * position_view;
}
