//! The grid kernels' tap layout: a `(2R+1)²` grid of hardware 2×2 compares one texel apart,
//! drawn with `(R+1)²` hardware compares instead (Castaño 2013, "Shadow Mapping Summary",
//! optimised PCF).
//!
//! Along one axis, with the lookup at texel coordinate `t = s - 0.5 = i + f`, the grid's taps
//! weigh the `2R+2` texels `i-R ..= i+R+1` by `(1-f, 1, …, 1, f)`. Each pair of neighbours
//! `(j, j+1)` with weights `(a, b)` is one bilinear compare placed `b / (a+b)` of a texel past
//! `j`, weighted `a+b`: the same texel weights, so the same result, from half the taps per
//! axis. `shadow/shadow_sample.glsl`'s `shadow_grid_pair` mirrors [`grid_pair`].

/// Pair `k` (`0..=radius`) of one axis at sub-texel position `f` (`0 <= f < 1`):
/// `(weight, offset)`, the tap landing `offset` texels past texel `i - radius + 2k`.
pub fn grid_pair(radius: u32, k: u32, f: f32) -> (f32, f32) {
    let a = if k == 0 { 1.0 - f } else { 1.0 };
    let b = if k == radius { f } else { 1.0 };
    let w = a + b;
    (w, b / w)
}

/// The texel weights of one axis, `2R+2` of them starting at texel `i - R`, that the pairs
/// reproduce (each bilinear tap splits its weight `1 - offset`, `offset`).
pub fn pair_texel_weights(radius: u32, f: f32) -> Vec<f32> {
    let mut w = vec![0.0; 2 * radius as usize + 2];
    for k in 0..=radius {
        let (weight, offset) = grid_pair(radius, k, f);
        w[2 * k as usize] += weight * (1.0 - offset);
        w[2 * k as usize + 1] += weight * offset;
    }
    w
}

/// The same weights from the full grid: taps at `t + x`, `x = -R ..= R`.
pub fn grid_texel_weights(radius: u32, f: f32) -> Vec<f32> {
    let mut w = vec![0.0; 2 * radius as usize + 2];
    for x in 0..=2 * radius as usize {
        w[x] += 1.0 - f;
        w[x + 1] += f;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_weigh_every_texel_as_the_full_grid_does() {
        for radius in [1, 2, 3] {
            for i in 0..=64 {
                let f = i as f32 / 64.0 * 0.999_999;
                let (p, g) = (pair_texel_weights(radius, f), grid_texel_weights(radius, f));
                for (a, b) in p.iter().zip(&g) {
                    assert!((a - b).abs() < 1e-6, "radius {radius} f {f}: {p:?} vs {g:?}");
                }
                assert!((g.iter().sum::<f32>() - (2 * radius + 1) as f32).abs() < 1e-5);
                for k in 0..=radius {
                    let (w, o) = grid_pair(radius, k, f);
                    assert!(w >= 1.0 && (0.0..=1.0).contains(&o), "finite, inside the pair");
                }
            }
        }
    }
}
