// Cube-face passes: a full-screen triangle over one face of one level, and the direction each
// fragment stands for (GL's cube map layout, glfx_gl::texture_cube::face_direction).
uniform int u_face; // 0..6: +X, -X, +Y, -Y, +Z, -Z
uniform float u_face_size; // the face level's edge in texels

vec3 cube_face_direction(int face, vec2 st) {
    if (face == 0) return vec3(1.0, -st.y, -st.x);
    if (face == 1) return vec3(-1.0, -st.y, st.x);
    if (face == 2) return vec3(st.x, 1.0, st.y);
    if (face == 3) return vec3(st.x, -1.0, -st.y);
    if (face == 4) return vec3(st.x, -st.y, 1.0);
    return vec3(-st.x, -st.y, -1.0);
}

// The unit direction through this fragment's texel centre.
vec3 fragment_direction() {
    return normalize(cube_face_direction(u_face, gl_FragCoord.xy / u_face_size * 2.0 - 1.0));
}
