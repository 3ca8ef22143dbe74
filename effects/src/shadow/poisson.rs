//! The fixed Poisson-disk PCF kernel.
//!
//! Points come from Mitchell's best-candidate algorithm (each new point is the candidate
//! farthest from the points so far) with a fixed seed, so every build gets the same kernel.
//! The set is then centred on the origin (a kernel whose mean is off-centre would shift every
//! shadow edge) and scaled so its farthest point lies on the unit circle.
//!
//! The shader rotates the disk per pixel by `2π ×` [`interleaved_gradient_noise`] of the pixel
//! centre (Jimenez 2014, "Next Generation Post Processing in Call of Duty: Advanced Warfare"):
//! a fixed kernel gives every pixel the same sampling pattern, which shows as bands along soft
//! edges; the rotation turns them into fine, deterministic per-pixel noise.

use glam::Vec2;

/// Candidates tried per point.
const CANDIDATES: usize = 64;

/// A small deterministic generator (xorshift32); `seed` 0 is replaced by 1.
struct XorShift(u32);

impl XorShift {
    fn next_f32(&mut self) -> f32 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.0 = x;
        (x >> 8) as f32 / (1u32 << 24) as f32
    }

    /// A uniform point in the unit disk (rejection sampling).
    fn in_disk(&mut self) -> Vec2 {
        loop {
            let p = Vec2::new(self.next_f32(), self.next_f32()) * 2.0 - Vec2::ONE;
            if p.length_squared() <= 1.0 {
                return p;
            }
        }
    }
}

/// `count` well-spread points in the unit disk, centred (mean 0) with the farthest at radius 1.
pub fn poisson_disk(count: usize, seed: u32) -> Vec<Vec2> {
    let mut rng = XorShift(seed.max(1));
    let mut points: Vec<Vec2> = Vec::with_capacity(count);
    for _ in 0..count {
        let mut best = (f32::NEG_INFINITY, Vec2::ZERO);
        for _ in 0..CANDIDATES {
            let c = rng.in_disk();
            let d = points.iter().map(|p| p.distance_squared(c)).fold(f32::INFINITY, f32::min);
            if d > best.0 {
                best = (d, c);
            }
        }
        points.push(best.1);
    }
    if points.is_empty() {
        return points;
    }
    let mean = points.iter().copied().sum::<Vec2>() / points.len() as f32;
    let centred: Vec<Vec2> = points.iter().map(|p| *p - mean).collect();
    let r = centred.iter().map(|p| p.length()).fold(0.0, f32::max);
    let scale = if r > 1e-6 { 1.0 / r } else { 1.0 };
    centred.into_iter().map(|p| p * scale).collect()
}

/// `2 × pairs` well-spread points in the unit disk in antipodal pairs (`p` and `-p`), the
/// farthest at radius 1: best-candidate as [`poisson_disk`], each candidate scored against
/// the points so far, their mirrors and its own mirror. Point-symmetric, so the mean is exactly
/// 0 and, under any rotation, a straight edge through the centre splits the taps in half.
pub fn symmetric_poisson_disk(pairs: usize, seed: u32) -> Vec<Vec2> {
    let mut rng = XorShift(seed.max(1));
    let mut points: Vec<Vec2> = Vec::with_capacity(2 * pairs);
    for _ in 0..pairs {
        let mut best = (f32::NEG_INFINITY, Vec2::ZERO);
        for _ in 0..CANDIDATES {
            let c = rng.in_disk();
            let own = (2.0 * c).length_squared();
            let d = points.iter().map(|p| p.distance_squared(c)).fold(own, f32::min);
            if d > best.0 {
                best = (d, c);
            }
        }
        points.push(best.1);
        points.push(-best.1);
    }
    let r = points.iter().map(|p| p.length()).fold(0.0, f32::max);
    let scale = if r > 1e-6 { 1.0 / r } else { 1.0 };
    points.into_iter().map(|p| p * scale).collect()
}

/// The 16-tap kernel the shader uses: 8 antipodal pairs (seed fixed at 1). The symmetry keeps
/// the per-pixel rotation from moving the 0.5 crossing of a straight shadow edge.
pub fn kernel16() -> Vec<Vec2> {
    symmetric_poisson_disk(8, 1)
}

/// Interleaved gradient noise (Jimenez 2014) at pixel centre `(x, y)` (`gl_FragCoord.xy`), in
/// [0, 1): `fract(52.9829189 · fract(0.06711056 x + 0.00583715 y))`. The CPU twin of
/// `shadow_poisson_rotation()` in `shadow_sample.glsl`, whose angle is `2π ×` this.
pub fn interleaved_gradient_noise(x: f32, y: f32) -> f32 {
    let f = (0.067_110_56 * x + 0.005_837_15 * y).fract();
    (52.982_918 * f).fract()
}

/// `vec2(x, y), ...` for a GLSL array constructor.
pub fn glsl_list(points: &[Vec2]) -> String {
    let items: Vec<String> = points.iter().map(|p| format!("vec2({:.6}, {:.6})", p.x, p.y)).collect();
    items.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn min_distance(points: &[Vec2]) -> f32 {
        let mut m = f32::INFINITY;
        for (i, a) in points.iter().enumerate() {
            for b in &points[i + 1..] {
                m = m.min(a.distance(*b));
            }
        }
        m
    }

    #[test]
    fn kernel_is_centred_inside_the_unit_disk_and_well_spread() {
        let k = kernel16();
        assert_eq!(k.len(), 16);
        let mean = k.iter().copied().sum::<Vec2>() / 16.0;
        assert!(mean.length() < 1e-5, "mean {mean}");
        let rmax = k.iter().map(|p| p.length()).fold(0.0, f32::max);
        assert!((rmax - 1.0).abs() < 1e-5, "max radius {rmax}");
        // 16 points packed in a unit disk are at most ~0.5 apart; uniform random points are
        // often < 0.05 apart. Best-candidate gives 0.3-0.4.
        let d = min_distance(&k);
        assert!(d > 0.3, "closest pair {d}");
    }

    #[test]
    fn kernel_is_deterministic_and_seed_dependent() {
        assert_eq!(kernel16(), kernel16());
        assert_ne!(poisson_disk(16, 1), poisson_disk(16, 2));
        assert!(poisson_disk(0, 1).is_empty());
        assert_eq!(poisson_disk(1, 7), vec![Vec2::ZERO]);
    }

    #[test]
    fn interleaved_gradient_noise_spreads_the_angles_evenly() {
        // Over a 64x64 block every sixteenth of the circle gets about its share of the pixels,
        // and horizontally adjacent pixels rarely get similar angles.
        let mut bins = [0u32; 16];
        let mut close = 0;
        for y in 0..64 {
            for x in 0..64 {
                let n = interleaved_gradient_noise(x as f32 + 0.5, y as f32 + 0.5);
                assert!((0.0..1.0).contains(&n), "{n} at {x},{y}");
                bins[(n * 16.0) as usize] += 1;
                let right = interleaved_gradient_noise(x as f32 + 1.5, y as f32 + 0.5);
                let d = (n - right).abs();
                close += (d.min(1.0 - d) < 1.0 / 32.0) as u32;
            }
        }
        assert!(bins.iter().all(|&b| (192..=320).contains(&b)), "{bins:?}");
        assert!(close < 64 * 64 / 16, "{close} neighbours within 1/32 turn");
    }

    #[test]
    fn glsl_list_has_one_constructor_per_point() {
        let s = glsl_list(&[Vec2::new(0.5, -0.25), Vec2::new(1.0, 0.0)]);
        assert_eq!(s, "vec2(0.500000, -0.250000), vec2(1.000000, 0.000000)");
    }
}
