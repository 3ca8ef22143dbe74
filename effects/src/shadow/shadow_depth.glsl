// Shadow depth pass: scene geometry seen from the sun into one tile of the depth atlas.
// Depth only (no colour attachment); the slope-scaled and constant biases come from
// glPolygonOffset, and GL_DEPTH_CLAMP keeps casters nearer than the light box's near plane.
#VERTEX
#include "../common/object.glsl"
uniform mat4 u_light_view_projection;
void main() {
    gl_Position = u_light_view_projection * (object_model() * vec4(a_position, 1.0));
}

#FRAGMENT
void main() {
}
