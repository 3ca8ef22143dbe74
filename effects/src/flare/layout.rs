//! Where the flare's sprites go (pure maths).
//!
//! The light's screen position `L` and the screen centre `O` are in normalised device
//! coordinates (`O = 0`). Sprite `k` is centred at `L + t_k·(O − L) = (1 − t_k)·L`, so the spacing
//! between sprites grows with the distance from the light to the centre, and sprites with `t > 1`
//! pass the centre to the opposite side. Sizes follow the same distance: with
//! `d = |(L.x·aspect, L.y)|` (the distance in units of the half screen height), a sprite's half
//! height in NDC is `size_k · scale · (0.5 + 0.5·min(d, 2))`, its half width that over `aspect`
//! (square on screen). The starburst sits on the light (`t = 0`), the halo on the centre (`t = 1`).

use glfx_core::glam::{Vec2, Vec3};

/// A sprite of the atlas (the channel it lives in).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Soft ring (red channel).
    Ring,
    /// Aperture hexagon (green channel).
    Hexagon,
    /// Thin halo ring (blue channel).
    Halo,
    /// Starburst (alpha channel).
    Starburst,
}

impl Shape {
    /// The atlas channel index.
    pub fn channel(self) -> u32 {
        match self {
            Shape::Ring => 0,
            Shape::Hexagon => 1,
            Shape::Halo => 2,
            Shape::Starburst => 3,
        }
    }
}

/// One sprite of the flare.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GhostSpec {
    /// Position along L→O: 0 at the light, 1 at the centre.
    pub t: f32,
    /// Half height in NDC at `d = 1` (see the module doc).
    pub size: f32,
    /// Sprite.
    pub shape: Shape,
    /// Colour relative to the sun's.
    pub tint: Vec3,
}

const fn ghost(t: f32, size: f32, shape: Shape, r: f32, g: f32, b: f32) -> GhostSpec {
    GhostSpec { t, size, shape, tint: Vec3::new(r, g, b) }
}

/// The ghosts, in the order `ghost_count` takes them.
pub const GHOSTS: [GhostSpec; 8] = [
    ghost(0.55, 0.09, Shape::Hexagon, 0.10, 0.16, 0.30),
    ghost(1.45, 0.12, Shape::Ring, 0.26, 0.16, 0.08),
    ghost(0.30, 0.04, Shape::Hexagon, 0.25, 0.25, 0.18),
    ghost(1.80, 0.07, Shape::Hexagon, 0.10, 0.25, 0.12),
    ghost(0.80, 0.06, Shape::Ring, 0.18, 0.10, 0.26),
    ghost(1.20, 0.05, Shape::Hexagon, 0.22, 0.16, 0.10),
    ghost(2.05, 0.14, Shape::Ring, 0.08, 0.12, 0.22),
    ghost(1.00, 0.22, Shape::Ring, 0.05, 0.07, 0.10),
];
/// The halo, around the centre.
pub const HALO: GhostSpec = ghost(1.0, 0.6, Shape::Halo, 0.08, 0.07, 0.06);
/// The starburst, on the light.
pub const STARBURST: GhostSpec = ghost(0.0, 0.3, Shape::Starburst, 0.6, 0.55, 0.5);
/// Most sprites one flare draws: every ghost, the halo and the starburst.
pub const MAX_SPRITES: usize = GHOSTS.len() + 2;
/// Bound on the flare's total added value per channel (the sum of the sprites' brightest
/// channels); the input copy is clamped to `65504 - FLARE_MAX` so the additive blend can never
/// overflow fp16.
pub const FLARE_MAX: f32 = 1024.0;

/// A placed sprite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sprite {
    /// Centre in NDC.
    pub center: Vec2,
    /// Half extent in NDC (x, y).
    pub half_size: Vec2,
    /// Sprite.
    pub shape: Shape,
    /// Linear colour added at the sprite's brightest texel.
    pub color: Vec3,
}

/// The size law: `0.5 + 0.5·min(d, 2)` for the aspect-corrected distance `d` from the light to
/// the centre.
pub fn size_factor(light_ndc: Vec2, aspect: f32) -> f32 {
    let d = Vec2::new(light_ndc.x * aspect, light_ndc.y).length();
    0.5 + 0.5 * d.min(2.0)
}

/// The sprites for a light at `light_ndc` (on a screen of `aspect` = width/height) with
/// `color` = sun colour × intensity × visibility × fade: the first `ghost_count` ghosts, then the
/// halo and the starburst when enabled. Colours are non-negative, finite and bounded: if their
/// brightest channels sum above [`FLARE_MAX`], all are scaled down together.
pub fn layout(
    light_ndc: Vec2,
    aspect: f32,
    color: Vec3,
    ghost_count: u32,
    halo: bool,
    starburst: bool,
    scale: f32,
) -> Vec<Sprite> {
    let aspect = if aspect.is_finite() && aspect > 1e-6 { aspect } else { 1.0 };
    let light = if light_ndc.is_finite() { light_ndc } else { Vec2::ZERO };
    let color = Vec3::new(finite_pos(color.x), finite_pos(color.y), finite_pos(color.z));
    let k = size_factor(light, aspect) * scale;
    let specs =
        GHOSTS.iter().take(ghost_count as usize).chain(halo.then_some(&HALO)).chain(starburst.then_some(&STARBURST));
    let mut sprites: Vec<Sprite> = specs
        .map(|g| Sprite {
            center: light * (1.0 - g.t),
            half_size: Vec2::new(g.size * k / aspect, g.size * k),
            shape: g.shape,
            color: color * g.tint,
        })
        .collect();
    let total: f32 = sprites.iter().map(|s| s.color.max_element()).sum();
    if total > FLARE_MAX {
        let f = FLARE_MAX / total;
        for s in &mut sprites {
            s.color *= f;
        }
    }
    sprites
}

fn finite_pos(x: f32) -> f32 {
    if x.is_finite() {
        x.clamp(0.0, glfx_core::brdf::FP16_MAX)
    } else if x == f32::INFINITY {
        glfx_core::brdf::FP16_MAX
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sprites_lie_on_the_line_through_the_centre() {
        let l = Vec2::new(0.5, 0.4);
        let s = layout(l, 1.5, Vec3::ONE, 8, true, true, 1.0);
        assert_eq!(s.len(), MAX_SPRITES);
        for (sprite, spec) in s.iter().zip(GHOSTS.iter().chain([&HALO, &STARBURST])) {
            // On the line: the cross product with L vanishes; and at parameter t.
            assert!(sprite.center.perp_dot(l).abs() < 1e-6);
            assert!((sprite.center - (l + spec.t * (Vec2::ZERO - l))).length() < 1e-6);
            assert!((sprite.half_size.x * 1.5 - sprite.half_size.y).abs() < 1e-6);
        }
        // The halo is at the centre and the starburst on the light.
        assert_eq!(s[8].center, Vec2::ZERO);
        assert_eq!(s[9].center, l);
        assert!(GHOSTS.iter().any(|g| g.t > 1.0));
    }

    #[test]
    fn spacing_and_size_follow_the_distance() {
        let near = layout(Vec2::new(0.1, 0.0), 1.0, Vec3::ONE, 2, false, false, 1.0);
        let far = layout(Vec2::new(0.8, 0.0), 1.0, Vec3::ONE, 2, false, false, 1.0);
        let gap = |s: &[Sprite]| (s[0].center - s[1].center).length();
        assert!((gap(&far) / gap(&near) - 8.0).abs() < 1e-4);
        assert!((far[0].half_size.y / near[0].half_size.y - 0.9 / 0.55).abs() < 1e-4);
        assert_eq!(size_factor(Vec2::ZERO, 1.0), 0.5);
        assert_eq!(size_factor(Vec2::new(5.0, 0.0), 1.0), 1.5);
    }

    #[test]
    fn colours_are_bounded_and_finite() {
        for c in [Vec3::splat(1e9), Vec3::splat(f32::INFINITY), Vec3::splat(f32::NAN), Vec3::splat(-3.0)] {
            let s = layout(Vec2::new(0.3, 0.2), 1.0, c, 8, true, true, 1.0);
            let total: f32 = s.iter().map(|s| s.color.max_element()).sum();
            assert!(total.is_finite() && total <= FLARE_MAX * 1.0001, "{c:?}: {total}");
            assert!(s.iter().all(|s| s.color.min_element() >= 0.0));
        }
        let s = layout(Vec2::splat(f32::NAN), f32::NAN, Vec3::ONE, 3, false, false, 1.0);
        assert!(s.iter().all(|s| s.center.is_finite() && s.half_size.is_finite()));
    }
}
