// The camera depth prepass (Pbr::render_depth): each object's depth only, the position
// computed exactly as the lit pass computes it (invariant), so the lit pass can test GL_LEQUAL
// against it and shade each pixel once.
#include "../common/object.glsl"
uniform mat4 u_view_proj;

#VERTEX
invariant gl_Position;
void main() {
    vec4 world = object_model() * vec4(a_position, 1.0);
    gl_Position = u_view_proj * world;
}

#FRAGMENT
void main() {
}
