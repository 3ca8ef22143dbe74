//! What the cascaded presets buy: on a large scene (a 60 m ground with 160 casters) a single
//! map fitted to the casters has ~3 cm texels, while the first cascade of HIGH and ULTRA has a
//! fraction of that near the camera. Seen close up, the single map misclassifies more pixels.

use glfx_core::glam::Vec3;
use glfx_core::Camera;
use glfx_effects::shadow::ShadowSettings;
use glfx_tests::with_gl;

use crate::cost::cost_scene;
use crate::gpu::{assert_finite_unit, shadowed_image};
use crate::raycast::{matched, misclassified, reference};
use crate::scene::{box_scene_sun, to_sun};
use crate::SIZE;

/// Measured on llvmpipe (close-up of the central box, 256²): LOW 0.154%, MEDIUM 0.126%,
/// HIGH 0.057%, ULTRA 0.057%. Asserted: MEDIUM at most 0.9x LOW, each cascaded preset at most
/// 0.6x MEDIUM. A single 4096² map (HIGH with one cascade, twice HIGH's memory) also gives
/// 0.057%: here HIGH's two 2048² cascades buy a 4096² map's accuracy at half its memory.
#[test]
fn cascades_beat_a_single_map_on_a_large_scene() {
    with_gl(|ctx| {
        let (scene, sun) = (cost_scene(), box_scene_sun());
        let camera = Camera::looking_at(
            Vec3::new(1.0, 2.5, 1.5),
            Vec3::new(-2.5, 0.3, -2.5),
            50f32.to_radians(),
            1.0,
            0.1,
            200.0,
        );
        let cpu = reference(&scene, &camera, to_sun(&sun), SIZE, SIZE);
        let shadowed = cpu.iter().filter(|r| matches!(r, Some((_, false)))).count();
        println!("large scene close-up: {shadowed} shadowed pixels in the reference");
        assert!(shadowed > 4000, "the view shows shadows ({shadowed})");
        let mut frac = Vec::new();
        for (name, settings) in ShadowSettings::PRESETS {
            let gpu = shadowed_image(ctx, &settings, &scene, &sun, &camera, SIZE);
            assert_finite_unit(name, &gpu);
            let (f, covered) = misclassified(&gpu, &matched(&gpu, &cpu));
            println!("large scene close-up {name}: {:.3}% of {covered} pixels misclassified", f * 100.0);
            assert!(covered > 30000, "{name}: {covered} covered pixels");
            frac.push(f);
        }
        let [low, medium, high, ultra] = [frac[0], frac[1], frac[2], frac[3]];
        assert!(medium <= 0.9 * low, "MEDIUM {medium} against LOW {low}");
        assert!(high <= 0.6 * medium && ultra <= 0.6 * medium, "HIGH {high} / ULTRA {ultra} against MEDIUM {medium}");
    });
}
