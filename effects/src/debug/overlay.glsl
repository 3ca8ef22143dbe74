// Shows a texture in a screen rectangle (the viewport): colour scaled by u_scale, or depth
// remapped with u_depth_power (OVERLAY_DEPTH). Non-finite values show magenta.
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_tex;
uniform float u_scale;
uniform float u_depth_power;
void main() {
    vec4 c = texture(u_tex, v_uv);
#ifdef OVERLAY_DEPTH
    vec3 rgb = vec3(pow(clamp(c.r, 0.0, 1.0), u_depth_power));
#else
    vec3 rgb = c.rgb * u_scale;
    rgb = rgb / (1.0 + rgb); // keep HDR buffers readable
#endif
    if (any(isnan(c.rgb)) || any(isinf(c.rgb))) {
        rgb = vec3(1.0, 0.0, 1.0);
    }
    o_color = vec4(rgb, 1.0);
}
