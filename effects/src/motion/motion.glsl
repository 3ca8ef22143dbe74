// Screen motion of moving objects for TAA: rg = uv_prev - uv_curr (both unjittered), a = 1.
// Drawn over the scene's own depth (GL_LEQUAL, pulled slightly forward), so only each moving
// object's visible pixels are written. Built with NAIVE_DRAW: the object's current matrix
// comes from the object buffer at u_object, its previous one from u_prev_model.
#VERTEX
#include "../common/object.glsl"
uniform mat4 u_jittered_view_projection; // the pass's raster, matching the scene's depth
uniform mat4 u_view_projection;          // this frame, unjittered
uniform mat4 u_prev_view_projection;     // the previous frame, unjittered
uniform mat4 u_prev_model;
out vec4 v_curr;
out vec4 v_prev;
void main() {
    vec4 world = object_model() * vec4(a_position, 1.0);
    gl_Position = u_jittered_view_projection * world;
    v_curr = u_view_projection * world;
    v_prev = u_prev_view_projection * (u_prev_model * vec4(a_position, 1.0));
}
#FRAGMENT
in vec4 v_curr;
in vec4 v_prev;
out vec4 o_motion;
void main() {
    // Both positions are in front of their cameras here (w > 0: the pixel is drawn); a previous
    // position behind the previous camera gives no usable history, so no motion is written.
    if (v_prev.w <= 1e-6 || v_curr.w <= 1e-6) {
        o_motion = vec4(0.0);
        return;
    }
    vec2 curr = v_curr.xy / v_curr.w * 0.5 + 0.5;
    vec2 prev = v_prev.xy / v_prev.w * 0.5 + 0.5;
    o_motion = vec4(prev - curr, 0.0, 1.0);
}
