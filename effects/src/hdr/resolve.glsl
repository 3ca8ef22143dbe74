// MSAA resolve weighted in tone-mapped space (B. Karis, "Tone mapping", 2013): each sample
// weighs 1 / (1 + exposure * max(r, g, b)), so one very bright sample cannot dominate the
// pixel the way it does in a plain average of HDR values (which tone maps to a hard edge).
// The weighted mean is linear HDR again, for the post chain.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2DMS u_input;
uniform float u_exposure;
out vec4 o_color;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 sum = vec3(0.0);
    float wsum = 0.0;
    for (int s = 0; s < SAMPLES; ++s) {
        vec3 c = sanitize_hdr(texelFetch(u_input, p, s).rgb);
        float w = 1.0 / (1.0 + u_exposure * max(c.r, max(c.g, c.b)));
        sum += w * c;
        wsum += w;
    }
    o_color = vec4(sum / wsum, 1.0);
}
