// Light scattering, pass 3: output = input + rays (bilinear upsample), sanitised.
// Defines: WITH_RAYS (absent: a plain sanitised copy, used when there is nothing to show).
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "../common/color.glsl"

uniform sampler2D u_input;  // same size as the output
#ifdef WITH_RAYS
uniform sampler2D u_rays;
#endif

in vec2 v_uv;
out vec4 o_color;

void main() {
    ivec2 p = min(ivec2(gl_FragCoord.xy), textureSize(u_input, 0) - 1);
    vec4 c = texelFetch(u_input, p, 0);
#ifdef WITH_RAYS
    c.rgb += texture(u_rays, v_uv).rgb;
#endif
    float a = isnan(c.a) ? 1.0 : clamp(c.a, 0.0, 1.0);
    o_color = vec4(sanitize_hdr(c.rgb), a);
}
