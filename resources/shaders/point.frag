#version 330 core

in vec4 f_color;
out vec4 frag_color;

void main() {
    // Points rasterise as squares; cut them round.
    if (length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
    frag_color = f_color;
}
