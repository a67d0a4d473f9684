#version 330 core
// A billboard's texel: flipbook frame pair cross-faded, tinted, premultiplied; optionally lit with
// the quad's own (camera-facing) normal, which is why lighting cannot give it depth.

#include "flipbook_sample.glsl"
#include "lighting.glsl"

in vec2 v_st;
in vec2 v_corner;
in vec3 v_position_view;
flat in vec3 v_frames;
flat in vec4 v_color;
flat in float v_selected;

uniform bool u_lit;
uniform bool u_ortho;
uniform vec3 u_normal_view;

out vec4 frag_color;

void main() {
    vec4 c = flipbook_texel(v_frames, v_st) * vec4(v_color.rgb, 1.0) * v_color.a;
    if (u_lit) {
        vec3 to_eye = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_position_view);
        c.rgb = shade(c.rgb, normalize(u_normal_view), to_eye, c.a);
    }
    if (v_selected > 0.5) {
        // A two-pixel frame of the selection colour round the quad.
        vec2 edge_px = min(v_corner, 1.0 - v_corner) / max(fwidth(v_corner), vec2(1e-6));
        if (min(edge_px.x, edge_px.y) < 2.0) c = vec4(SELECTION, 1.0);
    }
    if (c.a <= 0.0 && max(c.r, max(c.g, c.b)) <= 0.0) discard;  // nothing to add: spare the blend
    frag_color = vec4(clamp(c.rgb, 0.0, 1.0), clamp(c.a, 0.0, 1.0));
}
