//! The per-pixel rotation of the Poisson kernel: the same world point, evaluated at many pixels,
//! gets a different (deterministic) rotation at each.

use glfx_core::glam::Vec3;
use glfx_core::{Camera, Sun};
use glfx_effects::shadow::{PcfKernel, ShadowMap, ShadowSettings};
use glfx_gl::Context;

use crate::gpu::{probe, TestCaster};
use crate::scene::{boxed, ground};

/// Pixels evaluating each point, and the points: `OFFSETS` steps of `STEP_TEXELS` texels
/// across the side edge of a unit box's shadow.
const PIXELS: u32 = 256;
const OFFSETS: i32 = 8;
const STEP_TEXELS: f32 = 0.5;

/// Per point across the edge: (min, max, mean) of the visibility over the pixels.
fn spread_across_the_edge(ctx: &Context, settings: &ShadowSettings) -> Vec<(f32, f32, f32)> {
    let caster = TestCaster::new(ctx, &[ground(20.0), boxed(Vec3::new(0.0, 0.5, 0.0), Vec3::ONE, 0.0)]);
    // The sun travels along +X: the shadow covers x in [0.5, 1.5], |z| <= 0.5 on the ground.
    let e = 45f32.to_radians();
    let sun = Sun::new(Vec3::new(e.cos(), -e.sin(), 0.0), Vec3::ONE, 1.0);
    let camera = Camera::looking_at(Vec3::new(-3.0, 4.0, 6.0), Vec3::new(1.0, 0.0, 0.0), 1.0, 1.0, 0.1, 100.0);
    let mut shadow = ShadowMap::new(ctx, settings.clone()).unwrap();
    assert!(shadow.render(&caster, &sun, &camera));
    let texel = shadow.texel_world_size(0);
    let mut out = Vec::new();
    for k in -OFFSETS..=OFFSETS {
        let p = Vec3::new(1.0, 0.0, 0.5 + k as f32 * STEP_TEXELS * texel);
        let vis = probe(ctx, &shadow, &camera, p, Vec3::ZERO, Vec3::Y, PIXELS);
        assert_eq!(vis, probe(ctx, &shadow, &camera, p, Vec3::ZERO, Vec3::Y, PIXELS), "not deterministic");
        let (lo, hi) = vis.iter().fold((1f32, 0f32), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
        out.push((lo, hi, vis.iter().sum::<f32>() / PIXELS as f32));
    }
    out
}

/// The least spread over the pixels the rotated kernel must show somewhere in the penumbra.
/// Measured 0.048 on llvmpipe (the fixed 3×3 grid: 0). It is small because 16 well-spread taps
/// cover about the same fraction of a straight edge at any angle; the banding the rotation
/// breaks up shows at corners and curved edges.
const MIN_ROTATION_SPREAD: f32 = 0.02;

#[test]
fn poisson_kernel_is_rotated_per_pixel() {
    glfx_tests::with_gl(|ctx| {
        let poisson_settings = ShadowSettings { cascades: 1, pcf: PcfKernel::Poisson16, ..ShadowSettings::HIGH };
        let poisson = spread_across_the_edge(ctx, &poisson_settings);
        let grid = spread_across_the_edge(ctx, &ShadowSettings::MEDIUM);
        let widest = poisson.iter().map(|(lo, hi, _)| hi - lo).fold(0.0, f32::max);
        println!("poisson rotation: per-point (min, max, mean) over {PIXELS} pixels {poisson:.3?}");
        println!("poisson rotation: widest spread {widest:.3}");
        assert!(widest >= MIN_ROTATION_SPREAD, "a spread of {widest:.3}: the kernel is not rotated per pixel");
        assert!(grid.iter().all(|(lo, hi, _)| lo == hi), "the 3x3 grid varies per pixel: {grid:?}");
        // Fully shadowed inside, fully lit outside, whatever the rotation; the mean goes up
        // across the edge.
        let (first, last) = (poisson[0], poisson[poisson.len() - 1]);
        assert_eq!((first.1, last.0), (0.0, 1.0), "the rotation leaks past the kernel radius");
        assert!(poisson.windows(2).all(|w| w[1].2 >= w[0].2 - 0.02), "{poisson:?}");
    });
}
