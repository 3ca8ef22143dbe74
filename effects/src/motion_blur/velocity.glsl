// Motion blur, pass 1 (motion_blur/mod.rs): each pixel's blur vector and linear depth into
// RGBA16F. rg: the half-extent of the pixel's motion during the exposure, in pixels, forward in
// time (the motion from the previous frame to this one times shutter/360 / 2), shortened to
// u_max; b: linear depth. The motion is a moving object's own where the motion texture has one
// (OBJECT_MOTION: rg = uv_prev - uv_curr, a = 1 where written), else the camera's, from the depth
// reprojected into the previous frame. Defines: OBJECT_MOTION, DEPTH_REVERSED.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/linear_depth.glsl"
out vec4 o_velocity;
uniform sampler2D u_depth;   // the scene depth, raw
#ifdef OBJECT_MOTION
uniform sampler2D u_motion;
#endif
uniform mat4 u_reproject;    // this frame's NDC -> the previous frame's clip
uniform vec2 u_scale;        // size * shutter / 360 / 2
uniform float u_max;         // pixels

void main() {
    ivec2 size = textureSize(u_depth, 0);
    ivec2 p = clamp(ivec2(gl_FragCoord.xy), ivec2(0), size - 1);
    float d = texelFetch(u_depth, p, 0).r;
    vec2 uv = (vec2(p) + 0.5) / vec2(size);
    vec2 motion = vec2(0.0);
#ifdef OBJECT_MOTION
    vec4 m = texelFetch(u_motion, p, 0);
    if (m.a > 0.5) {
        motion = m.rg;
    } else
#endif
    {
#if defined(DEPTH_REVERSED)
        float z_ndc = d;
#else
        float z_ndc = 2.0 * d - 1.0;
#endif
        vec4 prev = u_reproject * vec4(uv * 2.0 - 1.0, z_ndc, 1.0);
        // A point behind the previous camera has no motion to show.
        if (prev.w > 1e-6) motion = (prev.xy / prev.w) * 0.5 + 0.5 - uv;
    }
    vec2 v = -motion * u_scale;
    float len = length(v);
    // NaN (a broken matrix) is no motion; a longer one is shortened to the tile's reach.
    v = len < 1e30 ? v * min(1.0, u_max / max(len, 1e-30)) : vec2(0.0);
    o_velocity = vec4(v, min(linear_depth(d), 65504.0), 0.0);
}
