#version 330 core
// Blinn-Phong with a key light, a fill light and ambient, or the plain colour when unlit.

in vec3 v_position_view;
in vec3 v_normal_view;
in vec2 v_uv;

uniform vec4 u_color;
uniform bool u_lit;
uniform bool u_flat;       // face normals from screen-space derivatives: no per-face vertex copies needed
uniform bool u_selected;
uniform bool u_ortho;      // orthographic views look along -Z everywhere
#ifdef VERTEX_COLOR
in vec4 v_color;           // per-vertex RGBA (skinned_mesh.vert): the weight view, bones
uniform bool u_vertex_color;
#endif

out vec4 frag_color;

// View-space light directions (toward the light): key from the upper right, slightly in front so a
// surface facing the camera shows about its base colour; fill from the left.
const vec3 KEY_DIR = normalize(vec3(0.35, 0.6, 0.72));
const vec3 FILL_DIR = normalize(vec3(-1.5, 0.3, 1.0));
const float AMBIENT = 0.25;
const float KEY = 0.75;
const float FILL = 0.30;
const float SPECULAR = 0.25;
const float SHININESS = 32.0;
const vec3 SELECTION = vec3(1.0, 0.55, 0.10);

void main() {
    vec3 to_eye = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_position_view);
    vec3 n;
    if (u_flat) {
        n = normalize(cross(dFdx(v_position_view), dFdy(v_position_view)));
    } else {
        n = normalize(v_normal_view);
        // Two-sided: the back of an open surface (a plane seen from below) is lit like its front.
        if (!gl_FrontFacing) n = -n;
    }
    vec3 rgb = u_color.rgb;
#ifdef VERTEX_COLOR
    if (u_vertex_color) rgb = v_color.rgb;
#endif
    if (u_lit) {
        float key = max(dot(n, KEY_DIR), 0.0);
        float fill = max(dot(n, FILL_DIR), 0.0);
        vec3 half_vector = normalize(KEY_DIR + to_eye);
        float specular = key > 0.0 ? pow(max(dot(n, half_vector), 0.0), SHININESS) : 0.0;
        rgb = rgb * (AMBIENT + KEY * key + FILL * fill) + vec3(SPECULAR * specular);
    }
    if (u_selected) {
        // A rim of the selection colour: strongest where the surface turns away from the viewer.
        float rim = 1.0 - abs(dot(n, to_eye));
        rgb = mix(rgb, SELECTION, 0.2 + 0.7 * rim * rim);
    }
    frag_color = vec4(clamp(rgb, 0.0, 1.0), u_color.a);
}
