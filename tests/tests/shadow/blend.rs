//! Cascade blending: the edge of a long wall's shadow runs across a cascade split; the
//! visibility is probed along lines of pixels that follow the edge across the split.

use glfx_core::glam::Vec3;
use glfx_core::{Camera, Sun};
use glfx_effects::shadow::{ShadowMap, ShadowSettings};
use glfx_gl::Context;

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

/// The visibility along every line near split `split` (between cascades `split` and
/// `split + 1`) for `settings`, and the range of sample indices inside the blend band.
pub(crate) fn probe_lines(ctx: &Context, settings: &ShadowSettings, split: usize) -> (Vec<Vec<f32>>, (usize, usize)) {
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
    let lines = (-(LINES / 2)..=LINES / 2)
        .map(|k| {
            let start = Vec3::new(x0, 0.0, EDGE_Z + k as f32 * LATERAL_STEP);
            probe(ctx, &shadow, &camera, start, Vec3::X * step, Vec3::Y, SAMPLES)
        })
        .collect();
    (lines, ((MARGIN / step) as usize, ((x1 - x0 - MARGIN) / step) as usize))
}

/// The largest visibility change between neighbouring samples, over every line, near split
/// `split`, for `settings`.
pub(crate) fn seam_step(ctx: &Context, settings: &ShadowSettings, split: usize) -> f32 {
    let (lines, _) = probe_lines(ctx, settings, split);
    lines.iter().flat_map(|v| v.windows(2).map(|w| (w[1] - w[0]).abs())).fold(0.0, f32::max)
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

/// Samples per window of the dither check: a window's mean is what a viewer sees of the dither.
const WINDOW: usize = 32;
/// The largest difference between the dithered and the mixed visibility's mean over any
/// `WINDOW` neighbouring samples, at the first two splits of ULTRA's cascades. Measured on
/// llvmpipe: 0.034 and 0.028 (0.056 / 0.018 over 16 / 64 samples: the noise's mean converges
/// about as 1/n). Choosing the next cascade with probability 1 - t instead of t gives 0.40
/// and fails.
const MAX_DITHER_WINDOW_ERROR: f32 = 0.05;

/// Dithered blending (`dither_cascade_blend`, on in HIGH) looks up one cascade per pixel,
/// the next with the blend weight as probability: outside the band it is the mixed blend,
/// bit for bit, and inside it the dither's local mean follows the mix.
#[test]
fn dithered_blending_follows_the_mix_and_only_in_the_band() {
    glfx_tests::with_gl(|ctx| {
        let dithered = ShadowSettings { dither_cascade_blend: true, ..ShadowSettings::ULTRA };
        for split in [0, 1] {
            let (mixed, (b0, b1)) = probe_lines(ctx, &ShadowSettings::ULTRA, split);
            let (dith, _) = probe_lines(ctx, &dithered, split);
            let (mut worst, mut outside, mut differ) = (0.0f32, 0usize, 0usize);
            for (m, d) in mixed.iter().zip(&dith) {
                for i in 0..m.len() {
                    if m[i] != d[i] {
                        differ += 1;
                        if i + 1 < b0 || i > b1 + 1 {
                            outside += 1;
                        }
                    }
                }
                for i in 0..=m.len() - WINDOW {
                    let mean = |v: &[f32]| v[i..i + WINDOW].iter().sum::<f32>() / WINDOW as f32;
                    worst = worst.max((mean(m) - mean(d)).abs());
                }
            }
            println!(
                "dithered blend at split {split}: {differ} samples differ (band {b0}..{b1} of {SAMPLES}), \
                 {outside} outside it; window-mean error {worst:.4}"
            );
            assert_eq!(outside, 0, "split {split}: dithering changed samples outside the band");
            assert!(differ > 0, "split {split}: the dither changed nothing; the check is blind");
            assert!(worst <= MAX_DITHER_WINDOW_ERROR, "split {split}: window mean off by {worst:.4}");
        }
    });
}
