// SMAA pass 2, blending weights (Jimenez et al. 2012, §2.2, orthogonal patterns): for each
// edge of a pixel p, search both ways along the edge line for its ends, read the crossing
// edges there, and look up the coverage of the revectorized silhouette in the area texture.
// Output: rg for the edge between p and p - (0, 1) (r: what p takes from p - (0, 1), g: what
// p - (0, 1) takes from p), ba the same for the edge between p and p - (1, 0).
// The searches fetch the edge texture bilinearly between two pixels and a quarter pixel off
// the line, so one fetch reads 2 pixels' edges on both sides (smaa/tables.rs); the search
// texture turns the last fetch into the overshoot. Coordinates are in pixels until sampled.
// Defines: CORNERS (corner detection: where a crossing edge goes on past the line's two rows,
// the end is a real corner, and the rounding toward it is scaled by u_corner_rounding).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
uniform sampler2D u_edges;  // rg edges, bilinear, clamp to edge
uniform sampler2D u_area;   // smaa/tables.rs area_texture, bilinear
uniform sampler2D u_search; // smaa/tables.rs search_texture, read with texelFetch
uniform int u_max_steps;
uniform float u_corner_rounding; // CORNERS: the share of the rounding kept at a real corner
out vec4 o_weights;

const float AREA_TILE = 16.0, AREA_SIZE = 80.0;

vec2 edges_at(vec2 pixel) { return textureLod(u_edges, pixel / vec2(textureSize(u_edges, 0)), 0.0).rg; }

// The crossing edge (across a line along x: r; along y: g) of the pixel containing `pixel`.
float crossing_at(vec2 pixel, bool horizontal) {
    ivec2 p = clamp(ivec2(floor(pixel)), ivec2(0), textureSize(u_edges, 0) - 1);
    vec2 e = texelFetch(u_edges, p, 0).rg;
    return horizontal ? e.r : e.g;
}

// The overshoot (0, 1 or 2 pixels) of a search whose last fetch gave e (x: the crossing
// channel, y: the line channel), toward +x/+y when positive.
float overshoot(vec2 e, bool positive) {
    ivec2 t = ivec2(round(32.0 * e)) + ivec2(positive ? 33 : 0, 0);
    return round(2.0 * texelFetch(u_search, t, 0).r);
}

// A search goes on while both pixels of the fetch have the line's edge and no crossing edge
// cuts it (e = (crossing, line); 0.8281 lies between 25/32 and 28/32).
bool go_on(vec2 e) { return e.y > 0.8281 && e.x == 0.0; }

// The centre of the line's last pixel toward -axis, from the pixel centre c: the first fetch
// sits between c and c - axis, a quarter pixel toward -axis and an eighth across (-side).
float search_back(vec2 c, vec2 axis, vec2 side, bool horizontal) {
    vec2 s = c - 0.25 * axis - 0.125 * side;
    vec2 e = vec2(0.0, 1.0);
    for (int i = 0; i < u_max_steps && go_on(e); ++i) {
        e = edges_at(s);
        e = horizontal ? e : e.yx;
        s -= 2.0 * axis;
    }
    return dot(s, axis) + 3.25 - overshoot(e, false);
}

float search_ahead(vec2 c, vec2 axis, vec2 side, bool horizontal) {
    vec2 s = c + 1.25 * axis - 0.125 * side;
    vec2 e = vec2(0.0, 1.0);
    for (int i = 0; i < u_max_steps && go_on(e); ++i) {
        e = edges_at(s);
        e = horizontal ? e : e.yx;
        s += 2.0 * axis;
    }
    return dot(s, axis) - 3.25 + overshoot(e, true);
}

// The areas (current side, other side) for a line through the pixel at centre c running
// along `axis`; the line's edge lies between c and c - side.
vec2 line_weights(vec2 c, vec2 axis, vec2 side, bool horizontal, float extent) {
    float along = dot(c, axis);
    float first = max(search_back(c, axis, side, horizontal), 0.5);
    float last = min(search_ahead(c, axis, side, horizontal), extent - 0.5);
    vec2 d = abs(round(vec2(along - first, last - along)));
    // Crossing edges at both ends, a quarter pixel toward the other side: 3/4 current, 1/4 other.
    float across = dot(c, side) - 0.25;
    vec2 at1 = axis * first + side * across, at2 = axis * (last + 1.0) + side * across;
    float e1 = horizontal ? edges_at(at1).r : edges_at(at1).g;
    float e2 = horizontal ? edges_at(at2).r : edges_at(at2).g;
    vec2 t = AREA_TILE * round(4.0 * vec2(e1, e2)) + sqrt(d) + 0.5;
    vec2 w = textureLod(u_area, t / AREA_SIZE, 0.0).rg;
#if defined(CORNERS)
    // The nearer end decides (both halve it when equally far); its crossing edge one row past
    // the line's current row scales the current side's weight, two rows past the other's.
    vec2 near = step(d, d.yx);
    vec2 rounding = (1.0 - u_corner_rounding) * near / (near.x + near.y);
    float current = dot(c, side) + 1.0, other = dot(c, side) - 2.0;
    vec2 end1 = axis * first, end2 = axis * (last + 1.0);
    vec2 beyond_current = vec2(crossing_at(end1 + side * current, horizontal), crossing_at(end2 + side * current, horizontal));
    vec2 beyond_other = vec2(crossing_at(end1 + side * other, horizontal), crossing_at(end2 + side * other, horizontal));
    w *= clamp(1.0 - vec2(dot(rounding, beyond_current), dot(rounding, beyond_other)), 0.0, 1.0);
#endif
    return w;
}

void main() {
    vec2 c = gl_FragCoord.xy;
    vec2 e = texelFetch(u_edges, ivec2(c), 0).rg;
    vec2 size = vec2(textureSize(u_edges, 0));
    vec4 w = vec4(0.0);
    if (e.g > 0.0) { // the edge between p and p - (0, 1): a line along x
        w.rg = line_weights(c, vec2(1.0, 0.0), vec2(0.0, 1.0), true, size.x);
    }
    if (e.r > 0.0) { // the edge between p and p - (1, 0): a line along y
        w.ba = line_weights(c, vec2(0.0, 1.0), vec2(1.0, 0.0), false, size.y);
    }
    o_weights = w;
}
