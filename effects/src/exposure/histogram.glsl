// Auto exposure, pass 1: a histogram of the HDR frame's EV100 (log2 luminance + 3) over
// [min, max] EV in BINS bins, one pixel per sample_step x sample_step block (its top-left, so a
// 1x1 frame has one sample). Each 16x16 group bins into shared memory, then adds its non-empty
// bins to the buffer (cleared before the dispatch). NaN reads as black and Inf as the fp16
// maximum (sanitize_hdr); values outside the range count in the end bins. metering.rs: bin_of.
#COMPUTE
layout(local_size_x = 16, local_size_y = 16) in;
#include "../common/color.glsl"
uniform sampler2D u_input;
uniform int u_step;
uniform vec2 u_ev_range;
layout(std430, binding = 0) buffer Histogram { uint bins[BINS]; };
shared uint local_bins[BINS];

void main() {
    uint i = gl_LocalInvocationIndex;
    for (uint b = i; b < uint(BINS); b += 256u) local_bins[b] = 0u;
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy) * u_step;
    if (all(lessThan(p, textureSize(u_input, 0)))) {
        float l = luminance(sanitize_hdr(texelFetch(u_input, p, 0).rgb));
        float ev = log2(max(l, 1e-30)) + 3.0;
        float t = (ev - u_ev_range.x) / (u_ev_range.y - u_ev_range.x) * float(BINS);
        atomicAdd(local_bins[clamp(int(floor(t)), 0, BINS - 1)], 1u);
    }
    barrier();
    for (uint b = i; b < uint(BINS); b += 256u) {
        if (local_bins[b] != 0u) atomicAdd(bins[b], local_bins[b]);
    }
}
