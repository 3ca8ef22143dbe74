//! The grid kernels' paired taps (`glfx_effects::shadow::pcf`) give the full grid's visibility: the
//! same texel weights from 4 instead of 9 (3×3) and 9 instead of 25 (5×5) compares.

use glfx_effects::shadow::{PcfKernel, ShadowMap, ShadowSettings};
use glfx_tests::with_gl;

use crate::gpu::{camera_target, render_visibility, TestCaster};
use crate::scene::{accuracy_views, box_scene, box_scene_sun, to_sun};
use crate::SIZE;

/// Measured on llvmpipe: max 3.9e-5 over both views and kernels (the rounding of the tap
/// positions and weights); the bound is 1e-4. Placing each pair's tap on the wrong side
/// (offset b/(a+b) → a/(a+b)) differs by 0.33.
const MAX_DIFFERENCE: f32 = 1e-4;

#[test]
fn paired_taps_match_the_full_grid() {
    with_gl(|ctx| {
        let (scene, sun) = (box_scene(), box_scene_sun());
        let caster = TestCaster::new(ctx, &scene);
        let fb = camera_target(ctx, SIZE, SIZE);
        for pcf in [PcfKernel::Grid3x3, PcfKernel::Grid5x5] {
            for (view, camera) in accuracy_views() {
                let mut shadow = ShadowMap::new(ctx, ShadowSettings { pcf, ..ShadowSettings::MEDIUM }).unwrap();
                assert!(shadow.render(&caster, &sun, &camera));
                let paired = render_visibility(ctx, &shadow, shadow.defines(), &caster, &camera, to_sun(&sun), &fb);
                let mut naive_defines = shadow.defines();
                naive_defines.push(("SHADOW_PCF_GRID_NAIVE", String::new()));
                let naive = render_visibility(ctx, &shadow, naive_defines, &caster, &camera, to_sun(&sun), &fb);
                let (mut max, mut partial) = (0.0f32, 0);
                for (a, b) in paired.chunks(4).zip(naive.chunks(4)) {
                    max = max.max((a[0] - b[0]).abs());
                    partial += usize::from(b[0] > 0.01 && b[0] < 0.99);
                }
                println!("{pcf:?} {view}: max |paired - grid| {max:.2e} over {partial} penumbra pixels");
                assert!(partial > 200, "{pcf:?} {view}: the view has penumbrae to compare ({partial})");
                assert!(max <= MAX_DIFFERENCE, "{pcf:?} {view}: paired taps differ from the grid by {max}");
            }
        }
    });
}
