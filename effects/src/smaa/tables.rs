//! SMAA's two lookup textures, generated from their definitions (Jimenez et al. 2012, §2-3),
//! with CPU tests against brute force.
//!
//! **Edge lines.** An edge line runs along the boundary between the current pixels' row (or
//! column) and the other one. It spans `n = d_neg + d_pos + 1` pixels, from `0` to `n` along
//! it; the pixel judged covers `[d_neg, d_neg + 1]`. At each end a *crossing edge* may cut the
//! current side (index 3), the other side (index 1), both (4) or neither (0): the indices are
//! `round(4 e)` of the bilinear fetch that weighs the current side 3/4 and the other side 1/4.
//!
//! **Area texture.** The revectorized silhouette goes from height ∓½ at an end whose crossing
//! edge cuts one side (−½: into the current side) to height 0 at the line's middle; an end
//! with no crossing edge, or with both, stays at 0 (a straight edge meeting a real one is not
//! a staircase). The area between that silhouette and the edge, inside the judged pixel, is
//! what each side takes from the other: R (the current pixel's share that is the other side's
//! colour), G (the other pixel's share that is the current one's). The texture holds 5×5 tiles
//! of 16×16 texels, tile `(e1, e2)` and texel `(√d_neg, √d_pos)`: distances are stored
//! quadratically, since the area changes fast near the pixel and slowly far from it.
//!
//! **Search texture.** The edge search fetches the edge texture between two pixels along the
//! line and a quarter-pixel off it, so one bilinear fetch returns four edges of each channel
//! weighted 21/32 (near pixel, current side), 7/32 (far pixel), 3/32 and 1/32 (the same on the
//! other side): `round(32 e)` names the four. The search stops once the line's edge is missing
//! at either pixel or any crossing edge is present; the texture turns that last fetch into the
//! number of pixels (0, 1 or 2, stored as n/2) by which the search overshot the line's last
//! pixel. One half serves searches toward −x/−y, the other toward +x/+y.

/// Texels per tile side of the area texture: distances up to 15² pixels.
pub const AREA_TILE: usize = 16;
/// The area texture's side: 5 tiles.
pub const AREA_SIZE: usize = 5 * AREA_TILE;
/// The search texture's size: two halves of 33×33 (`round(32 e)` for the crossing channel, the
/// line channel).
pub const SEARCH_SIZE: (usize, usize) = (66, 33);

/// The silhouette's height at a line end, by crossing index: −½ into the current side, +½
/// into the other, 0 for none or both.
pub fn end_height(crossing: usize) -> f64 {
    match crossing {
        1 => 0.5,
        3 => -0.5,
        _ => 0.0,
    }
}

/// The silhouette's height at `x` along a line of `n` pixels with end heights `h1`, `h2`.
fn silhouette(x: f64, n: f64, h1: f64, h2: f64) -> f64 {
    let mid = n / 2.0;
    if x <= mid {
        h1 * (1.0 - x / mid)
    } else {
        h2 * (x - mid) / mid
    }
}

/// The areas `(current side, other side)` between the silhouette and the edge over the judged
/// pixel, exactly: the silhouette is linear between its breakpoints (the middle and its zero
/// crossings), so each piece is a trapezoid of one sign.
pub fn area(e1: usize, e2: usize, d_neg: f64, d_pos: f64) -> (f64, f64) {
    let n = d_neg + d_pos + 1.0;
    let (h1, h2) = (end_height(e1), end_height(e2));
    let (a, b) = (d_neg, d_neg + 1.0);
    let mut cuts = vec![a, b];
    let mid = n / 2.0;
    if mid > a && mid < b {
        cuts.push(mid);
    }
    // A zero crossing inside the pixel: only where the two halves have opposite signs, at mid.
    cuts.sort_by(|x, y| x.total_cmp(y));
    let (mut current, mut other) = (0.0, 0.0);
    for w in cuts.windows(2) {
        let (u, v) = (w[0], w[1]);
        let (fu, fv) = (silhouette(u, n, h1, h2), silhouette(v, n, h1, h2));
        let piece = 0.5 * (fu + fv) * (v - u);
        if piece < 0.0 {
            current -= piece;
        } else {
            other += piece;
        }
    }
    (current, other)
}

/// The area texture, RG8, `AREA_SIZE`² texels, texel `(x, y)` at `2 (y · AREA_SIZE + x)`
/// (GL's row order). Tiles of crossing index 2 (no fetch returns it) are zero.
pub fn area_texture() -> Vec<u8> {
    let mut out = vec![0u8; AREA_SIZE * AREA_SIZE * 2];
    for e1 in [0, 1, 3, 4] {
        for e2 in [0, 1, 3, 4] {
            for i in 0..AREA_TILE {
                for j in 0..AREA_TILE {
                    let (c, o) = area(e1, e2, (i * i) as f64, (j * j) as f64);
                    let (x, y) = (e1 * AREA_TILE + i, e2 * AREA_TILE + j);
                    let at = 2 * (y * AREA_SIZE + x);
                    out[at] = unorm8(c);
                    out[at + 1] = unorm8(o);
                }
            }
        }
    }
    out
}

fn unorm8(x: f64) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The weights of one search fetch's four edges, in `round(32 e)` units: near pixel on the
/// current side, far pixel, near on the other side, far on the other side.
pub const FETCH_WEIGHTS: [u32; 4] = [21, 7, 3, 1];

/// The four edges a fetch value `k = round(32 e)` names, in [`FETCH_WEIGHTS`] order, or `None`
/// for a value no fetch returns.
pub fn decode_fetch(k: u32) -> Option<[bool; 4]> {
    (0..16u32).map(|m| [m & 1 != 0, m & 2 != 0, m & 4 != 0, m & 8 != 0]).find(|b| {
        b.iter().zip(FETCH_WEIGHTS).map(|(&on, w)| if on { w } else { 0 }).sum::<u32>() == k
    })
}

/// Pixels by which a search overshot the line's last pixel, from its last fetch: `crossing`
/// and `line` are `round(32 e)` of the fetch's crossing-edge and line-edge channels.
/// `toward_positive` is a search toward +x/+y (the near pixel's crossing edge is the boundary
/// before it); toward −x/−y the near pixel's crossing edge is the boundary after it. `None` for
/// values no fetch returns.
pub fn search_overshoot(toward_positive: bool, crossing: u32, line: u32) -> Option<u32> {
    let (c, l) = (decode_fetch(crossing)?, decode_fetch(line)?);
    // The line's edge at the near and far pixels (current side only); a crossing edge on
    // either side cuts the line at that boundary.
    let (line_near, line_far) = (l[0], l[1]);
    let (cross_near, cross_far) = (c[0] || c[2], c[1] || c[3]);
    Some(if toward_positive {
        match () {
            _ if cross_near || !line_near => 0,
            _ if cross_far || !line_far => 1,
            _ => 2,
        }
    } else {
        match () {
            _ if !line_near => 0,
            _ if cross_near || !line_far => 1,
            _ => 2,
        }
    })
}

/// The search texture, R8, `SEARCH_SIZE` texels: texel `(crossing + 33 · positive, line)`
/// holds the overshoot as `n/2` (n = 0, 1, 2); values no fetch returns hold 0.
pub fn search_texture() -> Vec<u8> {
    let (w, h) = SEARCH_SIZE;
    let mut out = vec![0u8; w * h];
    for half in 0..2 {
        for crossing in 0..33u32 {
            for line in 0..33u32 {
                let n = search_overshoot(half == 1, crossing, line).unwrap_or(0);
                out[line as usize * w + half * 33 + crossing as usize] = unorm8(n as f64 / 2.0);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
