// Auto exposure, pass 2, into a 1x1 RGBA32F ping-pong: the mean EV between the two percentiles
// of the histogram (a bin split where a percentile falls inside it, each at its centre), then
// one frame of adaptation from the previous state. metering.rs computes the same
// (histogram_mean, adapt_ev, log2_exposure). State: r = log2 of the exposure the tone mapper
// multiplies by, g = the adapted EV, b = this frame's metered EV, a = 1 once metered (a
// cleared state, or u_reset, adopts the metered EV at once). An empty histogram keeps the state.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
layout(std430, binding = 0) readonly buffer Histogram { uint bins[BINS]; };
out vec4 o_state;
uniform sampler2D u_previous;
uniform vec2 u_ev_range;      // min, max EV
uniform vec2 u_percentiles;   // low, high
uniform vec2 u_speeds;        // brighten, darken (EV/s)
uniform float u_transition;   // EV
uniform float u_dt;           // s
uniform float u_log2_key;     // log2(key) + 3 + compensation
uniform int u_reset;

float adapt_ev(float previous, float target) {
    float d = target - previous;
    float speed = d > 0.0 ? u_speeds.x : u_speeds.y;
    float a = abs(d);
    float linear_time = max(a - u_transition, 0.0) / speed;
    if (u_dt <= linear_time) return previous + sign(d) * speed * u_dt;
    float left = min(a, u_transition) * exp(-(speed / u_transition) * (u_dt - linear_time));
    return target - sign(d) * left;
}

void main() {
    vec4 previous = texelFetch(u_previous, ivec2(0), 0);
    float total = 0.0;
    for (int i = 0; i < BINS; i++) total += float(bins[i]);
    if (total < 0.5) {
        o_state = previous;
        return;
    }
    float lo = u_percentiles.x * total, hi = u_percentiles.y * total;
    float below = 0.0, sum = 0.0, weight = 0.0;
    float width = (u_ev_range.y - u_ev_range.x) / float(BINS);
    for (int i = 0; i < BINS; i++) {
        float n = float(bins[i]);
        float overlap = max(min(below + n, hi) - max(below, lo), 0.0);
        sum += overlap * (u_ev_range.x + (float(i) + 0.5) * width);
        weight += overlap;
        below += n;
    }
    float metered = clamp(sum / max(weight, 1e-30), u_ev_range.x, u_ev_range.y);
    bool fresh = u_reset != 0 || previous.a < 0.5 || isnan(previous.g) || isinf(previous.g);
    float ev = fresh ? metered : clamp(adapt_ev(previous.g, metered), u_ev_range.x, u_ev_range.y);
    o_state = vec4(u_log2_key - ev, ev, metered, 1.0);
}
