#version 330 core
// Core profiles only guarantee 1-pixel lines (glLineWidth > 1 is deprecated), so each segment
// becomes a quad u_width_px wide on screen.

layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

uniform vec2 u_viewport_px;
uniform float u_width_px;

in vec4 g_color[];
out vec4 f_color;

void main() {
    vec4 p0 = gl_in[0].gl_Position;
    vec4 p1 = gl_in[1].gl_Position;
    vec4 c0 = g_color[0];
    vec4 c1 = g_color[1];
    // Clip against the near plane (z = -w) first: a point behind the eye has w < 0 and would project
    // to the wrong side of the screen.
    float d0 = p0.z + p0.w;
    float d1 = p1.z + p1.w;
    if (d0 < 0.0 && d1 < 0.0) return;
    if (d0 < 0.0) { float t = d0 / (d0 - d1); p0 = mix(p0, p1, t); c0 = mix(c0, c1, t); }
    if (d1 < 0.0) { float t = d1 / (d1 - d0); p1 = mix(p1, p0, t); c1 = mix(c1, c0, t); }

    vec2 s0 = p0.xy / p0.w * u_viewport_px * 0.5;
    vec2 s1 = p1.xy / p1.w * u_viewport_px * 0.5;
    vec2 direction = s1 - s0;
    direction = length(direction) > 1e-6 ? normalize(direction) : vec2(1.0, 0.0);
    // Half the width to each side, converted from pixels back to NDC and then to clip space.
    vec2 offset = vec2(-direction.y, direction.x) * (u_width_px * 0.5) / (u_viewport_px * 0.5);

    f_color = c0; gl_Position = vec4(p0.xy + offset * p0.w, p0.zw); EmitVertex();
    f_color = c0; gl_Position = vec4(p0.xy - offset * p0.w, p0.zw); EmitVertex();
    f_color = c1; gl_Position = vec4(p1.xy + offset * p1.w, p1.zw); EmitVertex();
    f_color = c1; gl_Position = vec4(p1.xy - offset * p1.w, p1.zw); EmitVertex();
    EndPrimitive();
}
