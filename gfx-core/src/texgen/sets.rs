//! The five material designs. Each maps a texel centre `(u, v) ∈ [0, 1)²`
//! (image space: `v` grows downward, row 0 at the top) to a [`Texel`].
//! Every pattern has an integer number of repeats per tile and all noise
//! uses wrapping lattices, so the result tiles seamlessly.

use super::noise::{fbm, fract, mix, rand01, scale, smoothstep, wrap_cell, Rgb};
use super::TextureSet;

/// One texel of a material before quantisation.
pub(crate) struct Texel {
    /// sRGB-encoded base colour, `[0, 1]`.
    pub albedo: Rgb,
    /// Linear roughness.
    pub roughness: f32,
    /// Linear metalness.
    pub metallic: f32,
    /// Height in `[0, 1]` (1 = highest).
    pub height: f32,
}

/// Relief depth of each set, in texture-width units: a height-map step from
/// 0 to 1 rises this far relative to a texture that is 1 unit wide.
pub(crate) fn depth(set: TextureSet) -> f32 {
    match set {
        TextureSet::Bricks => 0.012,
        TextureSet::RoofTiles => 0.025,
        TextureSet::Pavement => 0.008,
        TextureSet::Steel => 0.0006,
        TextureSet::SolarPanel => 0.005,
    }
}

/// Samples `set` at `(u, v)`; `px` is the size of one texel in uv units
/// (used to anti-alias thin lines).
pub(crate) fn sample(set: TextureSet, u: f32, v: f32, px: f32) -> Texel {
    match set {
        TextureSet::Bricks => bricks(u, v),
        TextureSet::RoofTiles => roof_tiles(u, v),
        TextureSet::Pavement => pavement(u, v),
        TextureSet::Steel => steel(u, v),
        TextureSet::SolarPanel => solar_panel(u, v, px),
    }
}

fn min4(a: f32, b: f32, c: f32, d: f32) -> f32 {
    a.min(b).min(c.min(d))
}

/// Running bond: 4 bricks per row, 12 rows (3:1 bricks), odd rows shifted
/// by half a brick; recessed mortar joints with a slightly wobbly edge.
fn bricks(u: f32, v: f32) -> Texel {
    const COLS: u32 = 4;
    const ROWS: u32 = 12;
    const SEED: u32 = 0xB41C_0001;
    let ry = v * ROWS as f32;
    let row = wrap_cell(ry, ROWS);
    let fy = fract(ry);
    let rx = u * COLS as f32 + if row % 2 == 1 { 0.5 } else { 0.0 };
    let col = wrap_cell(rx, COLS);
    let fx = fract(rx);
    // Distance to the brick's nearest edge, in texture units.
    let d = (fx.min(1.0 - fx) / COLS as f32).min(fy.min(1.0 - fy) / ROWS as f32);
    let wobble = (fbm(u, v, 32, 32, 3, 0.5, SEED + 1) - 0.5) * 0.004;
    let face = smoothstep(0.0, 0.005, d - 0.0055 + wobble);

    let r1 = rand01(col, row, SEED + 2);
    let r2 = rand01(col, row, SEED + 3);
    let speckle = fbm(u, v, 64, 64, 3, 0.5, SEED + 4);
    let surface = fbm(u, v, 16, 16, 4, 0.5, SEED + 5);
    let mut brick = mix([0.62, 0.28, 0.19], [0.47, 0.21, 0.16], r1);
    brick = scale(brick, 0.82 + 0.3 * r2);
    if rand01(col, row, SEED + 8) < 0.11 {
        brick = scale(brick, 0.7); // an over-fired, darker brick
    }
    brick = scale(brick, 0.82 + 0.3 * speckle);
    let mortar_noise = fbm(u, v, 128, 128, 2, 0.5, SEED + 6);
    let mortar = scale([0.63, 0.61, 0.57], 0.85 + 0.25 * mortar_noise);

    Texel {
        albedo: mix(mortar, brick, face),
        roughness: mix1(0.88, 0.72 + 0.12 * speckle, face),
        metallic: 0.0,
        height: 0.12 * mortar_noise + face * (0.72 + 0.1 * r2 + 0.15 * surface),
    }
}

fn mix1(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// One roof-tile row's tile under `u`: (column, across-tile coordinate in
/// `[-1, 1)`).
fn tile_at(u: f32, row: u32, cols: u32) -> (u32, f32) {
    let rx = u * cols as f32 + if row % 2 == 1 { 0.5 } else { 0.0 };
    (wrap_cell(rx, cols), 2.0 * fract(rx) - 1.0)
}

/// Terracotta tiles: 8 per row, 8 rows, alternate rows offset by half a
/// tile. Each tile is a barrel (curved across), rises towards its lower
/// edge, and its rounded lower edge overlaps the top of the row below.
fn roof_tiles(u: f32, v: f32) -> Texel {
    const COLS: u32 = 8;
    const ROWS: u32 = 8;
    const TONGUE: f32 = 0.28; // overlap, in row heights
    const SEED: u32 = 0x7115_0002;
    let ry = v * ROWS as f32;
    let row = wrap_cell(ry, ROWS);
    let fy = fract(ry);
    let prev = (row + ROWS - 1) % ROWS;

    let (pcol, pc) = tile_at(u, prev, COLS);
    let (ccol, cc) = tile_at(u, row, COLS);
    // How far the row above's rounded tongue reaches down at this u.
    let reach = TONGUE * (1.0 - pc * pc).max(0.0).sqrt();
    let tile_height = |along: f32, c: f32, r: f32| {
        let barrel = 1.0 - c * c;
        0.08 + 0.32 * (along / (1.0 + TONGUE)) + 0.5 * barrel + 0.06 * r
    };
    let cur_r = rand01(ccol, row, SEED + 7);
    let prev_r = rand01(pcol, prev, SEED + 7);
    let h_cur = tile_height(fy, cc, cur_r);
    let h_prev = tile_height(1.0 + fy, pc, prev_r);
    // 1 on the tongue of the row above, 0 on this row, soft over a thin rim.
    let on_prev = smoothstep(0.0, 0.03, reach - fy);
    let (col, trow, c) = if on_prev > 0.5 { (pcol, prev, pc) } else { (ccol, row, cc) };

    let r1 = rand01(col, trow, SEED + 1);
    let r2 = rand01(col, trow, SEED + 2);
    let r3 = rand01(col, trow, SEED + 3);
    let speckle = fbm(u, v, 48, 48, 3, 0.5, SEED + 4);
    let blotch = fbm(u, v, 8, 8, 3, 0.5, SEED + 5);
    let mut clay = mix([0.74, 0.34, 0.19], [0.60, 0.25, 0.14], r1);
    clay = scale(clay, 0.85 + 0.25 * r2);
    clay = mix(clay, [0.47, 0.38, 0.32], 0.35 * r3 * blotch); // weathering
    clay = scale(clay, 0.85 + 0.3 * speckle);
    // Occlusion: valleys between barrels and the shadow under the tongue.
    let valley = 0.72 + 0.28 * (1.0 - c * c);
    let under = mix1(0.55 + 0.45 * smoothstep(0.0, 0.18, fy - reach), 1.0, on_prev);
    Texel {
        albedo: scale(clay, valley * under),
        roughness: 0.57 + 0.16 * speckle,
        metallic: 0.0,
        height: mix1(h_cur, h_prev, on_prev).clamp(0.0, 1.0),
    }
}

/// Grey square paving stones, 4 × 4 per tile, with dark sandy joints.
fn pavement(u: f32, v: f32) -> Texel {
    const N: u32 = 4;
    const SEED: u32 = 0xFA7E_0003;
    let (rx, ry) = (u * N as f32, v * N as f32);
    let (col, row) = (wrap_cell(rx, N), wrap_cell(ry, N));
    let (fx, fy) = (fract(rx), fract(ry));
    let d = min4(fx, 1.0 - fx, fy, 1.0 - fy) / N as f32;
    let wobble = (fbm(u, v, 16, 16, 3, 0.5, SEED + 1) - 0.5) * 0.006;
    let face = smoothstep(0.0, 0.008, d - 0.006 + wobble);

    let r1 = rand01(col, row, SEED + 2);
    let r2 = rand01(col, row, SEED + 3);
    let stone_noise = fbm(u, v, 8, 8, 5, 0.55, SEED + 4);
    let fine = fbm(u, v, 64, 64, 3, 0.5, SEED + 5);
    let g = 0.50 + 0.14 * (r1 - 0.5);
    let stone = scale([g, g * 0.985, g * 0.96], (0.8 + 0.3 * stone_noise) * (0.9 + 0.15 * fine));
    let joint = scale([0.24, 0.22, 0.19], 0.8 + 0.4 * fine);
    Texel {
        albedo: mix(joint, stone, face),
        roughness: mix1(0.94, 0.62 + 0.2 * fine, face),
        metallic: 0.0,
        height: 0.1 * fine + face * (0.68 + 0.1 * r2 + 0.2 * stone_noise),
    }
}

/// Brushed steel: streaks along u (64:1 anisotropic value noise) plus faint
/// large blotches.
fn steel(u: f32, v: f32) -> Texel {
    const SEED: u32 = 0x57EE_0004;
    let streak = fbm(u, v, 2, 128, 3, 0.6, SEED + 1);
    let blotch = fbm(u, v, 4, 4, 3, 0.5, SEED + 2);
    let k = 0.93 + 0.08 * streak - 0.04 * blotch;
    Texel {
        albedo: scale([0.77, 0.78, 0.79], k),
        roughness: 0.25 + 0.15 * (0.65 * streak + 0.35 * blotch),
        metallic: 1.0,
        height: streak,
    }
}

/// Coverage of a line of half-width `hw` whose centre is `dist` away, for
/// a texel of size `px` (box filter: thin lines fade instead of aliasing).
fn line(dist: f32, hw: f32, px: f32) -> f32 {
    let lo = (dist - 0.5 * px).max(-hw);
    let hi = (dist + 0.5 * px).min(hw);
    ((hi - lo) / px).clamp(0.0, 1.0)
}

/// A solar module per tile: aluminium frame, 4 × 4 dark blue mono cells with
/// chamfered corners on a white backsheet, 3 silver busbars and fine
/// fingers per cell.
fn solar_panel(u: f32, v: f32, px: f32) -> Texel {
    const N: u32 = 4;
    const FRAME: f32 = 0.03;
    const SEED: u32 = 0x501A_0005;
    let noise = fbm(u, v, 32, 32, 3, 0.5, SEED + 1);
    let edge = min4(u, 1.0 - u, v, 1.0 - v);
    let frame = 1.0 - smoothstep(FRAME - 0.004, FRAME, edge);

    // Cell grid inside the frame.
    let pitch = (1.0 - 2.0 * FRAME) / N as f32;
    let (gx, gy) = ((u - FRAME) / pitch, (v - FRAME) / pitch);
    let (cx, cy) = (fract(gx) - 0.5, fract(gy) - 0.5); // [-0.5, 0.5)
    let half_gap = 0.004 / pitch;
    let box_d = 0.5 - cx.abs().max(cy.abs()); // to the cell's square edge, cell units
    let chamfer_d = (0.92 - (cx.abs() + cy.abs())) * std::f32::consts::FRAC_1_SQRT_2; // to the cut corner
    let cell = smoothstep(0.0, px / pitch, box_d.min(chamfer_d) - half_gap);

    // Busbars: 3 vertical bars; fingers: 24 thin horizontal lines per cell.
    let bar_dist = ((cx + 0.5) * 3.0 - ((cx + 0.5) * 3.0).floor() - 0.5).abs() / 3.0 * pitch;
    let bar = line(bar_dist, 0.0018, px);
    let fy = (cy + 0.5) * 24.0;
    let finger_dist = (fy - fy.floor() - 0.5).abs() / 24.0 * pitch;
    let finger = 0.5 * line(finger_dist, 0.0005, px);
    let metal_line = bar.max(finger) * cell;

    let blue = scale([0.07, 0.10, 0.25], 0.92 + 0.16 * noise);
    let backsheet = scale([0.83, 0.84, 0.86], 0.95 + 0.05 * noise);
    let silver = [0.76, 0.77, 0.79];
    let aluminium = scale([0.80, 0.81, 0.83], 0.96 + 0.04 * noise);

    let mut albedo = mix(backsheet, blue, cell);
    albedo = mix(albedo, silver, metal_line);
    albedo = mix(albedo, aluminium, frame);
    let mut roughness = mix1(0.6, 0.18 + 0.04 * noise, cell);
    roughness = mix1(roughness, 0.3, metal_line);
    roughness = mix1(roughness, 0.35 + 0.1 * noise, frame);
    let metallic = mix1(metal_line, 1.0, frame);
    let frame_h = 1.0 - 0.1 * smoothstep(0.5 * FRAME, FRAME, edge);
    let inner_h = 0.36 + 0.04 * cell + 0.04 * metal_line;
    Texel { albedo, roughness, metallic, height: mix1(inner_h, frame_h, frame) }
}
