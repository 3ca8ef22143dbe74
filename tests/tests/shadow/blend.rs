//! Cascade blending: the edge of a long wall's shadow runs across a cascade split; the
//! visibility is probed along lines of pixels that follow the edge across the split.

use effects::shadow::{ShadowMap, ShadowSettings};
use gfx_core::glam::Vec3;
use gfx_core::{Camera, Sun};
use gfx_gl::Context;

use crate::gpu::{probe, TestCaster};
use crate::scene::{boxed, ground};

/// Probe points per line, and the line's margin (m) on either side of the blend band.
const SAMPLES: u32 = 512;
const MARGIN: f32 = 0.5;
/// Lines parallel to the edge, `LATERAL_STEP` m apart, centred on it (they span the coarser
/// cascade's penumbra).
const LINES: i32 = 15;
const LATERAL_STEP: f32 = 0.01;
/// The shadow's edge on the ground: the wall's top (y = 2, far face z = 0.05) seen along a
/// 45° sun travelling toward +Z.
const EDGE_Z: f32 = 2.05;

/// The largest visibility change between neighbouring samples, over every line, near split
/// `split` (between cascades `split` and `split + 1`), for `settings`.
pub(crate) fn seam_step(ctx: &Context, settings: &ShadowSettings, split: usize) -> f32 {
    let scene = [ground(80.0), boxed(Vec3::new(10.0, 1.0, 0.0), Vec3::new(60.0, 2.0, 0.1), 0.0)];
    let caster = TestCaster::new(ctx, &scene);
    let e = 45f32.to_radians();
    let sun = Sun::new(Vec3::new(0.0, -e.sin(), e.cos()), Vec3::ONE, 1.0);
    let eye = Vec3::new(-3.0, 4.0, EDGE_Z);
    let camera = Camera::looking_at(eye, Vec3::new(15.0, 0.0, EDGE_Z), 60f32.to_radians(), 1.0, 0.1, 100.0);
    let mut shadow = ShadowMap::new(ctx, settings.clone()).unwrap();
    assert!(shadow.render(&caster, &sun, &camera));
    // The line crosses the band (as wide as the blended presets' band, also without blending)
    // and the split; view depth is linear along world x.
    let c = shadow.cascades()[split];
    let band = 0.1 * (c.split_far - if split == 0 { 0.1 } else { shadow.cascades()[split - 1].split_far });
    let depth = |x: f32| (Vec3::new(x, 0.0, EDGE_Z) - eye).dot(camera.forward());
    let x_at = |d: f32| (d - depth(0.0)) / camera.forward().x;
    let (x0, x1) = (x_at(c.split_far - band) - MARGIN, x_at(c.split_far) + MARGIN);
    let step = (x1 - x0) / SAMPLES as f32;
    let mut worst = 0.0f32;
    for k in -(LINES / 2)..=LINES / 2 {
        let start = Vec3::new(x0, 0.0, EDGE_Z + k as f32 * LATERAL_STEP);
        let vis = probe(ctx, &shadow, &camera, start, Vec3::X * step, Vec3::Y, SAMPLES);
        worst = vis.windows(2).map(|w| (w[1] - w[0]).abs()).fold(worst, f32::max);
    }
    worst
}

/// The largest neighbour-to-neighbour step with blending (ULTRA, `cascade_blend` 0.1), at the
/// first two splits. Measured 0.0023 and 0.0015 on llvmpipe (about 200 samples share the
/// change across the band).
const MAX_BLENDED_STEP: f32 = 0.01;
/// The least step the same probe must show without blending, or it cannot see a seam.
/// Measured 0.466 and 0.355 on llvmpipe.
const MIN_UNBLENDED_STEP: f32 = 0.2;

#[test]
fn blending_removes_the_step_at_a_cascade_split() {
    glfx_tests::with_gl(|ctx| {
        let unblended = ShadowSettings { cascade_blend: 0.0, ..ShadowSettings::ULTRA };
        for split in [0, 1] {
            let blended = seam_step(ctx, &ShadowSettings::ULTRA, split);
            let hard = seam_step(ctx, &unblended, split);
            println!("cascade seam at split {split}: largest step {blended:.4} blended, {hard:.4} without blending");
            assert!(blended <= MAX_BLENDED_STEP, "split {split}: a step of {blended:.4} with blending");
            assert!(hard >= MIN_UNBLENDED_STEP, "split {split}: only {hard:.4} without blending, the check is blind");
        }
    });
}
