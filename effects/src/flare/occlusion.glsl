// Lens flare: the occlusion-query square at the sun. Colour writes are off; the depth test
// (when on) compares u_depth against the scene depth. No fragment output.
#VERTEX
uniform vec2 u_center;     // NDC
uniform vec2 u_half_size;  // NDC
uniform float u_depth;     // NDC z, just in front of the far plane
void main() {
    vec2 corner = vec2(gl_VertexID & 1, (gl_VertexID >> 1) & 1) * 2.0 - 1.0;
    gl_Position = vec4(u_center + corner * u_half_size, u_depth, 1.0);
}

#FRAGMENT
void main() {
}
