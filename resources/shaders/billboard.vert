#version 330 core
// Camera-facing quads: one instance per billboard, four strip vertices from gl_VertexID.
// Instance attributes follow render.texture_draw.INSTANCE_FLOATS's layout.

layout(location = 0) in vec3 i_center;
layout(location = 1) in vec2 i_size;      // world width, height
layout(location = 2) in vec3 i_frames;    // frame a, frame b, blend
layout(location = 3) in vec4 i_color;     // tint, opacity
layout(location = 4) in vec3 i_uv_row0;   // the UV matrix's first two rows (core.uv_transform)
layout(location = 5) in vec3 i_uv_row1;
layout(location = 6) in float i_selected;

uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec3 u_right;   // world axes every billboard of the batch shares (core.billboard.billboard_axes)
uniform vec3 u_up;

out vec2 v_st;
out vec2 v_corner;
out vec3 v_position_view;
flat out vec3 v_frames;
flat out vec4 v_color;
flat out float v_selected;

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));  // (0,0) (1,0) (0,1) (1,1)
    vec3 world = i_center + (corner.x - 0.5) * i_size.x * u_right + (corner.y - 0.5) * i_size.y * u_up;
    vec3 uv = vec3(corner, 1.0);
    v_st = vec2(dot(i_uv_row0, uv), dot(i_uv_row1, uv));
    v_corner = corner;
    v_frames = i_frames;
    v_color = i_color;
    v_selected = i_selected;
    vec4 position_view = u_view * vec4(world, 1.0);
    v_position_view = position_view.xyz;
    gl_Position = u_projection * position_view;
}
