#version 330 core
// Skinned meshes (and meshes with per-vertex colours), in two programs:
//   LINEAR or DUAL_QUATERNION defined: the skinning pass. Run over the mesh's vertices as points with
//     rasterisation discarded, it writes each skinned vertex (scene space) to f_object_position and
//     f_object_normal by transform feedback, and nothing else (no gl_Position, no varyings).
//   neither: the draw. a_position / a_normal are drawn where they are (the skinning pass's output
//     buffers for a skinned mesh, the mesh's own for a vertex-coloured one); u_model_view moves them.
// Skinning in a pass of its own shades every vertex once: drawn indexed, llvmpipe shades each vertex
// about 4 times (its vertex cache is small: 396,182 invocations for the 99,904 vertices of
// benchmarks/bench_skinning_gpu.py's sphere), so skinning inside the draw cost 4 skins per vertex.
// Equal to core.skeleton.skinning.skin_vertices to float32 precision.
//   LINEAR: linear blending, 3 rows per joint (rows of bone_world @ inverse_bind's 3x4)
//   DUAL_QUATERNION: dual quaternions, 5 rows per joint (real, dual, 3 rows of the scale part);
//     with SCALED (some joint has scale or shear) the blended scale parts are applied first
//   INFLUENCES_8: the second joints/weights pair is read (5..8 influences)
// The host inserts these defines, and "#define VERTEX_COLOR" (per-vertex colours, attribute 7, draw
// only), after the version line: one program per variant, because a software rasteriser (llvmpipe)
// runs both sides of a branch under a mask and pays for every vertex output, so a program holds only
// the code and outputs it uses.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in ivec4 a_joints0;
layout(location = 4) in vec4 a_weights0;
layout(location = 5) in ivec4 a_joints1;
layout(location = 6) in vec4 a_weights1;
layout(location = 7) in vec4 a_color;

// The joint data: a uniform block when it fits (JOINT_BLOCK rows; uniform reads are far cheaper than
// buffer-texture fetches on llvmpipe), else a texture buffer (any number of joints).
#ifdef JOINT_BLOCK
layout(std140) uniform JointBlock { vec4 u_joint_rows[JOINT_BLOCK]; };
#define JOINT(t) u_joint_rows[t]
#else
uniform samplerBuffer u_joints;
#define JOINT(t) texelFetch(u_joints, t)
#endif

#if defined(LINEAR) || defined(DUAL_QUATERNION)
#define SKIN_PASS
out vec3 f_object_position;   // the skinned vertex (scene space), by transform feedback
out vec3 f_object_normal;
#else
uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;
uniform mat4 u_projection;

out vec3 v_position_view;
out vec3 v_normal_view;
out vec2 v_uv;
#ifdef VERTEX_COLOR
out vec4 v_color;
#endif
#endif

vec3 unit_or_zero(vec3 v) {
    float len = length(v);
    return len > 0.0 ? v / len : vec3(0.0);
}

// Apply blended 3x4 rows to p; the normal by the cofactor matrix times the sign of the determinant.
void apply_affine(vec4 r0, vec4 r1, vec4 r2, inout vec3 p, inout vec3 n) {
    vec4 h = vec4(p, 1.0);
    p = vec3(dot(r0, h), dot(r1, h), dot(r2, h));
    vec3 c0 = vec3(r0.x, r1.x, r2.x), c1 = vec3(r0.y, r1.y, r2.y), c2 = vec3(r0.z, r1.z, r2.z);
    vec3 x12 = cross(c1, c2), x20 = cross(c2, c0), x01 = cross(c0, c1);
    float s = dot(c0, x12) < 0.0 ? -1.0 : 1.0;
    n = unit_or_zero((x12 * n.x + x20 * n.y + x01 * n.z) * s);
}

void blend_rows(int joint, float w, int first, int stride, inout vec4 r0, inout vec4 r1, inout vec4 r2) {
    int t = joint * stride + first;
    r0 += w * JOINT(t);
    r1 += w * JOINT(t + 1);
    r2 += w * JOINT(t + 2);
}

#ifdef LINEAR
void linear(inout vec3 p, inout vec3 n) {
    vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
    for (int i = 0; i < 4; ++i) blend_rows(a_joints0[i], a_weights0[i], 0, 3, r0, r1, r2);
#ifdef INFLUENCES_8
    for (int i = 0; i < 4; ++i) blend_rows(a_joints1[i], a_weights1[i], 0, 3, r0, r1, r2);
#endif
    apply_affine(r0, r1, r2, p, n);
}
#endif

#ifdef DUAL_QUATERNION
void dq_add(int joint, float w, vec4 pivot, inout vec4 qr, inout vec4 qd) {
    vec4 real = JOINT(joint * 5);
    float sw = dot(real, pivot) < 0.0 ? -w : w;   // q and -q are one rotation: align with the pivot's
    qr += sw * real;
    qd += sw * JOINT(joint * 5 + 1);
}

void dual_quaternion(inout vec3 p, inout vec3 n) {
#ifdef SCALED
    {
        vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
        float total = 0.0;
        for (int i = 0; i < 4; ++i) { blend_rows(a_joints0[i], a_weights0[i], 2, 5, r0, r1, r2); total += a_weights0[i]; }
#ifdef INFLUENCES_8
        for (int i = 0; i < 4; ++i) { blend_rows(a_joints1[i], a_weights1[i], 2, 5, r0, r1, r2); total += a_weights1[i]; }
#endif
        float inv = total != 0.0 ? 1.0 / total : 1.0;
        apply_affine(r0 * inv, r1 * inv, r2 * inv, p, n);
    }
#endif
    // The pivot: the heaviest influence, the first of equals.
    int pivot_joint = a_joints0[0];
    float heaviest = a_weights0[0];
    for (int i = 1; i < 4; ++i)
        if (a_weights0[i] > heaviest) { heaviest = a_weights0[i]; pivot_joint = a_joints0[i]; }
#ifdef INFLUENCES_8
    for (int i = 0; i < 4; ++i)
        if (a_weights1[i] > heaviest) { heaviest = a_weights1[i]; pivot_joint = a_joints1[i]; }
#endif
    vec4 pivot = JOINT(pivot_joint * 5);
    vec4 qr = vec4(0.0), qd = vec4(0.0);
    for (int i = 0; i < 4; ++i) dq_add(a_joints0[i], a_weights0[i], pivot, qr, qd);
#ifdef INFLUENCES_8
    for (int i = 0; i < 4; ++i) dq_add(a_joints1[i], a_weights1[i], pivot, qr, qd);
#endif
    float w0 = qr.x, we = qd.x;
    vec3 u = qr.yzw, ue = qd.yzw;
    float s = dot(qr, qr);
    s = s > 0.0 ? 2.0 / s : 0.0;   // all weights zero: no movement
    vec3 uxp = cross(u, p);
    p += s * (cross(u, uxp + ue) + uxp * w0 + ue * w0 - u * we);
    vec3 uxn = cross(u, n);
    n = unit_or_zero(n + s * (cross(u, uxn) + uxn * w0));
}
#endif

#ifdef SKIN_PASS
void main() {
    vec3 p = a_position;
    vec3 n = a_normal;
#if defined(LINEAR)
    linear(p, n);
#else
    dual_quaternion(p, n);
#endif
    f_object_position = p;
    f_object_normal = n;
}
#else
void main() {
    vec4 position_view = u_model_view * vec4(a_position, 1.0);
    v_position_view = position_view.xyz;
    v_normal_view = u_normal_matrix * a_normal;
    v_uv = a_uv;
#ifdef VERTEX_COLOR
    v_color = a_color;
#endif
    gl_Position = u_projection * position_view;
}
#endif
