#version 330 core
// Textured meshes (drawn with mesh.vert): the flipbook texel at the UV-transformed coordinate,
// tinted by the object's colour, then lit like mesh.frag. Output is premultiplied by alpha.

#include "flipbook_sample.glsl"
#include "lighting.glsl"

in vec3 v_position_view;
in vec3 v_normal_view;
in vec2 v_uv;

uniform vec4 u_color;
uniform bool u_lit;
uniform bool u_flat;
uniform bool u_selected;
uniform bool u_ortho;
uniform mat3 u_uv_matrix;   // mesh uv -> lookup coordinates (core.uv_transform.uv_matrices)
uniform vec3 u_frames;      // frame a, frame b, blend

out vec4 frag_color;

void main() {
    vec3 to_eye = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_position_view);
    vec3 n;
    if (u_flat) {
        n = normalize(cross(dFdx(v_position_view), dFdy(v_position_view)));
    } else {
        n = normalize(v_normal_view);
        if (!gl_FrontFacing) n = -n;
    }
    vec2 st = (u_uv_matrix * vec3(v_uv, 1.0)).xy;
    vec4 c = flipbook_texel(u_frames, st) * vec4(u_color.rgb, 1.0) * u_color.a;
    if (u_lit) c.rgb = shade(c.rgb, n, to_eye, c.a);
    if (u_selected) {
        float rim = 1.0 - abs(dot(n, to_eye));
        c.rgb = mix(c.rgb, SELECTION * c.a, 0.2 + 0.7 * rim * rim);
    }
    frag_color = vec4(clamp(c.rgb, 0.0, 1.0), clamp(c.a, 0.0, 1.0));
}
