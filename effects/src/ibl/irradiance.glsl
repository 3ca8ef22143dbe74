// One face of the irradiance cube: E(n) / pi, the Lambertian outgoing radiance for albedo 1,
// from cosine-distributed directions read at the source mip their pdf calls for.
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "cube.glsl"
#include "sampling.glsl"
#include "../common/color.glsl"
uniform samplerCube u_env;
uniform float u_env_size;
uniform int u_samples;
out vec4 o_color;

void main() {
    vec3 n = fragment_direction();
    mat3 frame = frame_around(n);
    vec3 sum = vec3(0.0);
    uint count = uint(u_samples);
    for (uint i = 0u; i < count; ++i) {
        vec3 l = sample_cosine(hammersley(i, count));
        float lod = source_lod(l.z / IBL_PI, float(count), u_env_size);
        sum += sanitize_hdr(textureLod(u_env, frame * l, lod).rgb);
    }
    // Monte Carlo with pdf cos / pi: E / pi = mean radiance.
    o_color = vec4(sanitize_hdr(sum / float(count)), 1.0);
}
