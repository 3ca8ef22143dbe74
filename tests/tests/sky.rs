//! The sky baked into a cube map is the sky the pass draws: every texel of the bake against
//! `glfx_effects::sky::radiance` (the same function on the CPU) at the texel's direction.

use glam::Vec3;
use glfx_core::Sun;
use glfx_effects::sky::{radiance, Sky};
use glfx_gl::{TextureCube, TextureFormat};
use glfx_tests::{cube_texels, with_gl};

#[test]
fn baked_sky_matches_the_cpu_sky() {
    with_gl(|ctx| {
        let n = 32;
        let cube = TextureCube::new(ctx, n, TextureFormat::Rgba16f, 0, "sky-test").unwrap();
        let sky = Sky::new(ctx).unwrap();
        for sun in [
            Some(Sun::from_angles(16f32.to_radians(), 215f32.to_radians(), Vec3::new(1.0, 0.92, 0.8), 4.0)),
            Some(Sun::new(Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, 3.0)), // at the zenith
            Some(Sun::from_angles(-10f32.to_radians(), 0.0, Vec3::ONE, 3.0)), // below the horizon
            Some(Sun::from_angles(3f32.to_radians(), 250f32.to_radians(), Vec3::new(1.0, 0.55, 0.3), 1.2)), // dusk
            None,
        ] {
            sky.bake(&cube, sun).unwrap();
            let mut worst: f32 = 0.0;
            for (dir, got) in cube_texels(&cube, 0) {
                assert!(got.is_finite(), "the texel toward {dir} of {sun:?}");
                let want = radiance(dir, sun, false);
                worst = worst.max(((got - want).abs() / want.max(Vec3::splat(0.05))).max_element());
            }
            // fp16 storage (2^-11 relative) and the GPU's float rounding in the c^1024 glow.
            assert!(worst < 5e-3, "{sun:?}: worst relative difference {worst}");
        }
    });
}
