//! The procedural flare sprites, generated on the CPU once and uploaded as one RGBA8 atlas:
//! R = ring, G = hexagon, B = halo, A = starburst. Each shape is a function of the sprite's
//! local coordinates `(x, y)` in `[-1, 1]²`, with values in `[0, 1]`, exactly 0 for `r >= 1`
//! (so quads need no clamping at their edges), and point-symmetric (`f(-x, -y) = f(x, y)`), so a
//! sprite's energy centroid is its centre.

use super::layout::Shape;

/// Side of the atlas in texels.
pub const ATLAS_SIZE: u32 = 128;

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// A soft ring of radius 0.75 with a faint fill.
pub fn ring(x: f32, y: f32) -> f32 {
    let r = (x * x + y * y).sqrt();
    let band = (-((r - 0.75) / 0.1).powi(2)).exp();
    let fill = 0.12 * (1.0 - smoothstep(0.55, 0.75, r));
    ((band + fill) * (1.0 - smoothstep(0.9, 1.0, r))).clamp(0.0, 1.0)
}

/// A filled hexagon (flat top and bottom, inradius 0.75) with a brighter rim, as an aperture
/// ghost looks.
pub fn hexagon(x: f32, y: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let h = (ax * 0.866_025_4 + ay * 0.5).max(ay);
    let inside = 1.0 - smoothstep(0.72, 0.78, h);
    (inside * (0.45 + 0.55 * smoothstep(0.4, 0.75, h))).clamp(0.0, 1.0)
}

/// A thin halo ring of radius 0.88.
pub fn halo(x: f32, y: f32) -> f32 {
    let r = (x * x + y * y).sqrt();
    ((-((r - 0.88) / 0.04).powi(2)).exp() * (1.0 - smoothstep(0.96, 1.0, r))).clamp(0.0, 1.0)
}

/// A starburst: a bright core and 6 main plus 12 thin spikes fading to the edge.
pub fn starburst(x: f32, y: f32) -> f32 {
    let r = (x * x + y * y).sqrt();
    if r >= 1.0 {
        return 0.0;
    }
    let a = y.atan2(x);
    let core = (-r * r / 0.004).exp() + 0.25 * (-r / 0.08).exp();
    let spikes = (3.0 * a).cos().abs().powi(80)
        + 0.4 * (6.0 * a + 0.5).cos().abs().powi(200).max((6.0 * a - 0.5).cos().abs().powi(200));
    let fall = (1.0 - r).powi(2);
    (core + spikes * fall * 0.8).clamp(0.0, 1.0)
}

/// The value of `shape` at local `(x, y)`.
pub fn shape_value(shape: Shape, x: f32, y: f32) -> f32 {
    match shape {
        Shape::Ring => ring(x, y),
        Shape::Hexagon => hexagon(x, y),
        Shape::Halo => halo(x, y),
        Shape::Starburst => starburst(x, y),
    }
}

/// The RGBA8 atlas, `size * size * 4` bytes (texel centres at `((i + 0.5) / size) * 2 - 1`;
/// every shape is point-symmetric, so row order does not matter).
pub fn atlas(size: u32) -> Vec<u8> {
    let mut px = Vec::with_capacity((size * size * 4) as usize);
    for j in 0..size {
        for i in 0..size {
            let x = (i as f32 + 0.5) / size as f32 * 2.0 - 1.0;
            let y = (j as f32 + 0.5) / size as f32 * 2.0 - 1.0;
            for shape in [Shape::Ring, Shape::Hexagon, Shape::Halo, Shape::Starburst] {
                px.push((shape_value(shape, x, y) * 255.0 + 0.5) as u8);
            }
        }
    }
    px
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHAPES: [Shape; 4] = [Shape::Ring, Shape::Hexagon, Shape::Halo, Shape::Starburst];

    #[test]
    fn shapes_are_bounded_zero_outside_and_point_symmetric() {
        for shape in SHAPES {
            let mut peak = 0f32;
            for j in 0..=200 {
                for i in 0..=200 {
                    let (x, y) = (i as f32 / 100.0 - 1.0, j as f32 / 100.0 - 1.0);
                    let v = shape_value(shape, x, y);
                    assert!((0.0..=1.0).contains(&v), "{shape:?} {v} at {x},{y}");
                    if x * x + y * y >= 1.0 {
                        assert!(v < 1e-6, "{shape:?} is {v} outside the unit disk at {x},{y}");
                    }
                    assert!((v - shape_value(shape, -x, -y)).abs() < 1e-5, "{shape:?} not symmetric");
                    peak = peak.max(v);
                }
            }
            assert!(peak > 0.9, "{shape:?} peaks at {peak}");
        }
    }

    #[test]
    fn ring_peaks_at_its_radius_and_hexagon_has_six_fold_symmetry() {
        assert!(ring(0.75, 0.0) > 0.95 && ring(0.0, 0.0) < 0.2);
        assert!(halo(0.0, 0.88) > 0.95 && halo(0.5, 0.0) < 0.01);
        for k in 0..6 {
            let a = k as f32 * std::f32::consts::FRAC_PI_3 + 0.2;
            let b = 0.2f32;
            let r = 0.6;
            assert!((hexagon(r * a.cos(), r * a.sin()) - hexagon(r * b.cos(), r * b.sin())).abs() < 1e-4);
        }
        assert!(starburst(0.0, 0.0) > 0.99 && starburst(0.5, 0.0) > 4.0 * starburst(0.5 * 0.97, 0.5 * 0.26));
    }

    #[test]
    fn atlas_layout() {
        let a = atlas(16);
        assert_eq!(a.len(), 16 * 16 * 4);
        // Corner texels are outside the unit disk: all zero.
        assert_eq!(&a[..4], &[0, 0, 0, 0]);
    }
}
