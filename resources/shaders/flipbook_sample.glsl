// Flipbook atlas lookup, shared by billboard.frag and textured_mesh.frag (included, no #version).
// The GPU twin of core.uv_transform.wrap_uvs and core.texture.AtlasGrid.frame_rects: frame k sits in
// column k % cols, row k / cols counted from the image's top; the atlas is uploaded bottom row first.
// Texels are premultiplied by alpha (render.gl.textures), so mixing two frames is a plain mix.
// render.gl.textures.padded_atlas lays the cells out for mipmapping: cell (col, row) holds its
// texels at (col, rows - 1 - row) * u_cell + u_pad, u_content wide, with a border of its own edge
// texels round it; the lookup passes the derivatives of the *unwrapped* coordinate, so the wrap
// seam does not look like a jump across the whole cell (which would pick the smallest mip level).

uniform sampler2D u_atlas;
uniform ivec2 u_grid;    // (cols, rows)
uniform int u_wrap;      // index into core.texture.WRAP_MODES: 0 repeat, 1 clamp, 2 mirror (atlases of several cells)
uniform vec2 u_cell;     // a (padded) cell's size in texture coordinates
uniform vec2 u_content;  // the frame's texels in a cell
uniform vec2 u_pad;      // the border before them

vec2 wrap_st(vec2 st) {
    if (u_wrap == 0) return fract(st);
    if (u_wrap == 1) return clamp(st, 0.0, 1.0);
    return 1.0 - abs(mod(st, 2.0) - 1.0);
}

vec4 atlas_texel(float frame, vec2 st, vec2 dx, vec2 dy) {
    // A single image wraps in the sampler (render.gl.texture_pass sets its wrap mode per draw), so
    // every mip level filters across the seam as the image repeats.
    if (u_grid.x == 1 && u_grid.y == 1) return textureGrad(u_atlas, st, dx, dy);
    int index = int(frame + 0.5);
    int col = index % u_grid.x;
    int row = index / u_grid.x;
    // Half a texel in from the frame's edges, so linear filtering never reaches the neighbouring frame.
    vec2 inset = min(0.5 / vec2(textureSize(u_atlas, 0)), 0.5 * u_content);
    vec2 local = clamp(wrap_st(st) * u_content, inset, u_content - inset);
    return textureGrad(u_atlas, vec2(float(col), float(u_grid.y - 1 - row)) * u_cell + u_pad + local, dx, dy);
}

// frames = (frame a, frame b, blend): cross-fade a -> b by the fractional frame (core.flipbook).
vec4 flipbook_texel(vec3 frames, vec2 st) {
    vec2 dx = dFdx(st) * u_content;   // taken here, outside any branch
    vec2 dy = dFdy(st) * u_content;
    vec4 a = atlas_texel(frames.x, st, dx, dy);
    if (frames.z <= 0.0) return a;
    return mix(a, atlas_texel(frames.y, st, dx, dy), frames.z);
}
