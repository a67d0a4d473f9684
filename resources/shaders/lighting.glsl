// The scene light of mesh.frag (key, fill, ambient, Blinn-Phong specular in view space), for the
// texture shaders (included, no #version). Keep the constants in step with mesh.frag.

const vec3 KEY_DIR = normalize(vec3(0.35, 0.6, 0.72));
const vec3 FILL_DIR = normalize(vec3(-1.5, 0.3, 1.0));
const float AMBIENT = 0.25;
const float KEY = 0.75;
const float FILL = 0.30;
const float SPECULAR = 0.25;
const float SHININESS = 32.0;
const vec3 SELECTION = vec3(1.0, 0.55, 0.10);

// rgb is premultiplied by coverage (alpha); the highlight is too, so it stays inside the sprite.
vec3 shade(vec3 rgb, vec3 n, vec3 to_eye, float coverage) {
    float key = max(dot(n, KEY_DIR), 0.0);
    float fill = max(dot(n, FILL_DIR), 0.0);
    vec3 half_vector = normalize(KEY_DIR + to_eye);
    float specular = key > 0.0 ? pow(max(dot(n, half_vector), 0.0), SHININESS) : 0.0;
    return rgb * (AMBIENT + KEY * key + FILL * fill) + vec3(SPECULAR * specular * coverage);
}
