// Flipbook atlas lookup, shared by billboard.frag and textured_mesh.frag (included, no #version).
// The GPU twin of core.uv_transform.wrap_uvs and core.texture.AtlasGrid.frame_rects: frame k sits in
// column k % cols, row k / cols counted from the image's top; the atlas is uploaded bottom row first.
// Texels are premultiplied by alpha (render.gl.textures), so mixing two frames is a plain mix.

uniform sampler2D u_atlas;
uniform ivec2 u_grid;   // (cols, rows)
uniform int u_wrap;     // index into core.texture.WRAP_MODES: 0 repeat, 1 clamp, 2 mirror

vec2 wrap_st(vec2 st) {
    if (u_wrap == 0) return fract(st);
    if (u_wrap == 1) return clamp(st, 0.0, 1.0);
    return 1.0 - abs(mod(st, 2.0) - 1.0);
}

vec4 atlas_texel(float frame, vec2 st) {
    int index = int(frame + 0.5);
    int col = index % u_grid.x;
    int row = index / u_grid.x;
    vec2 cell = 1.0 / vec2(u_grid);
    // Half a texel in from the cell's edges, so linear filtering never reaches the neighbouring frame.
    vec2 inset = min(0.5 / vec2(textureSize(u_atlas, 0)), 0.5 * cell);
    vec2 local = clamp(wrap_st(st) * cell, inset, cell - inset);
    return texture(u_atlas, vec2(float(col), float(u_grid.y - 1 - row)) * cell + local);
}

// frames = (frame a, frame b, blend): cross-fade a -> b by the fractional frame (core.flipbook).
vec4 flipbook_texel(vec3 frames, vec2 st) {
    vec4 a = atlas_texel(frames.x, st);
    if (frames.z <= 0.0) return a;
    return mix(a, atlas_texel(frames.y, st), frames.z);
}
