// One face of one level of the GGX-prefiltered specular cube (split sum, Karis 2013): radiance
// around direction r weighted by the GGX lobe of roughness u_roughness, with n = v = r, from
// GGX-importance-sampled directions each read at the source mip its pdf calls for (Colbert and
// Krivanek 2007), so that few samples do not alias. Level 0 (roughness 0) is the mirror lookup.
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "cube.glsl"
#include "sampling.glsl"
#include "../common/brdf.glsl"
#include "../common/color.glsl"
uniform samplerCube u_env;
uniform float u_env_size;   // the environment's level-0 face edge
uniform float u_roughness;  // perceptual roughness of this level
uniform int u_samples;
out vec4 o_color;

void main() {
    vec3 n = fragment_direction();
    if (u_roughness <= 0.0) {
        o_color = vec4(sanitize_hdr(textureLod(u_env, n, 0.0).rgb), 1.0);
        return;
    }
    float r = clamp(u_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    float a = r * r;
    mat3 frame = frame_around(n);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    uint count = uint(u_samples);
    for (uint i = 0u; i < count; ++i) {
        vec3 h = frame * sample_ggx(hammersley(i, count), a);
        float nh = clamp(dot(n, h), 0.0, 1.0);
        vec3 l = 2.0 * nh * h - n;
        float nl = dot(n, l);
        if (nl > 0.0) {
            // pdf over l = D n.h / (4 v.h), and v.h = n.h with v = n.
            float lod = source_lod(d_ggx(nh, a) * 0.25, float(count), u_env_size);
            sum += sanitize_hdr(textureLod(u_env, l, lod).rgb) * nl;
            weight += nl;
        }
    }
    o_color = vec4(sanitize_hdr(sum / max(weight, 1e-6)), 1.0);
}
