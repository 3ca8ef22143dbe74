// Light scattering, pass 2: the radial blur toward the sun (Mitchell, GPU Gems 3 ch. 13).
// Sample i (0-based) lies at uv - (i + 0.5) * delta (midpoint rule; Mitchell uses i + 1), delta = (uv - sun) * density / N, and weighs
// decay'^(i + 1/2) (decay' = decay^(100/N)); the sum is scaled by exposure * weight * 100 / N * fade (normalised by N). Samples
// outside the screen count as black. The occlusion buffer holds the lit fraction (one channel),
// so the sum is of scalars and the sun's colour multiplies it once.
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "../common/color.glsl"

uniform sampler2D u_occlusion; // the lit fraction (R16F)
uniform vec3 u_sun_color;       // colour x intensity, sanitised on the CPU
uniform vec2 u_sun_uv;
uniform int u_samples;
uniform float u_density;
uniform float u_step_decay;  // decay^(100 / N)
uniform float u_scale;       // exposure * weight * 100 / N * fade

in vec2 v_uv;
out vec4 o_color;

void main() {
    vec2 delta = (v_uv - u_sun_uv) * (u_density / float(u_samples));
    float sum = 0.0;
    float w = sqrt(u_step_decay);  // sample i weighs decay'^(i + 1/2): the midpoint rule
    for (int i = 0; i < u_samples; ++i) {
        vec2 uv = v_uv - (float(i) + 0.5) * delta;
        vec2 inside = step(vec2(0.0), uv) * step(uv, vec2(1.0));
        sum += texture(u_occlusion, uv).r * (w * inside.x * inside.y);
        w *= u_step_decay;
    }
    o_color = vec4(sanitize_hdr(u_sun_color * (sum * u_scale)), 1.0);
}
