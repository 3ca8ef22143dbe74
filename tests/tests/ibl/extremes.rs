//! IBL at the extremes: no NaN or Inf from roughness 0 and 1 or grazing views, from zero and
//! fp16-maximum environments; one hot pixel (a sun of 65504) makes no firefly in the
//! prefiltered levels above the bound docs/effects/ibl.md states; and the white furnace on the
//! shading functions themselves.

use glam::Vec3;
use glfx_effects::ibl::{environment, math, Ibl, IblSettings};
use glfx_tests::with_gl;

use super::{probe, Input, Probe};

/// Inputs over roughness 0..1, n·v from grazing to facing, metallic 0 and 1.
fn grid() -> Vec<Input> {
    let mut v = Vec::new();
    for r in [0.0f32, 0.045, 0.3, 0.7, 1.0] {
        for nv in [0.0f32, 1e-4, 0.02, 0.3, 1.0] {
            for metallic in [0.0f32, 1.0] {
                let view = Vec3::new((1.0 - nv * nv).sqrt(), 0.0, nv);
                v.push(Input { n: Vec3::Z, v: view, roughness: r, metallic });
            }
        }
    }
    v
}

#[test]
fn extreme_environments_and_inputs_stay_finite() {
    with_gl(|ctx| {
        for (name, radiance) in [("zeros", 0.0f32), ("fp16 maximum", 65504.0)] {
            let env = environment::uniform(ctx, Vec3::splat(radiance)).unwrap();
            let mut ibl = Ibl::new(ctx, IblSettings::LOW).unwrap();
            ibl.bake(&env).unwrap();
            for what in [Probe::Diffuse, Probe::Prefiltered, Probe::Dfg, Probe::Lighting] {
                let out = probe(ctx, &ibl, what, &grid(), Vec3::ONE);
                assert!(out.iter().all(|c| c.is_finite()), "{name}, {what:?}: {out:?}");
                assert!(out.iter().all(|c| c.max_element() <= 65504.0), "{name}, {what:?}: above fp16");
            }
        }
    });
}

#[test]
fn white_furnace_on_the_shading_functions() {
    // A uniform environment of 1 with albedo 1: compensated, every roughness and view angle
    // returns 1 within 2.5% (dielectrics gain up to F0·E(1/E_ss − 1) from compensating their
    // specular lobe); uncompensated, rough metals fall to their single-scattering albedo.
    with_gl(|ctx| {
        let env = environment::uniform(ctx, Vec3::ONE).unwrap();
        let inputs: Vec<Input> = grid().into_iter().filter(|q| q.v.z >= 0.02).collect();
        let mut worst = [0.0f32; 2];
        for (i, multi) in [true, false].into_iter().enumerate() {
            let mut ibl = Ibl::new(ctx, IblSettings { multi_scatter: multi, ..IblSettings::HIGH }).unwrap();
            ibl.bake(&env).unwrap();
            let out = probe(ctx, &ibl, Probe::Lighting, &inputs, Vec3::ONE);
            worst[i] = out.iter().map(|c| (c.x - 1.0).abs()).fold(0.0, f32::max);
        }
        println!("furnace: worst |L - 1| with compensation {:.4}, without {:.4}", worst[0], worst[1]);
        assert!(worst[0] < 0.025, "compensated furnace off by {}", worst[0]);
        assert!(worst[1] > 0.3, "uncompensated rough metals should lose over 30%: {}", worst[1]);
    });
}

/// docs/effects/ibl.md: the brightest prefiltered texel of the rough levels over the ideal
/// lobe's peak for one hot pixel, at the high preset. Without the PDF-based source mips it is
/// 22 (level 3), which the bound below fails.
const HOT_PIXEL_PEAK_RATIO: f32 = 2.43;

#[test]
fn one_hot_pixel_makes_no_firefly() {
    with_gl(|ctx| {
        let size = 64;
        // The texel whose centre is nearest the sun holds 65504; every other one is 0.
        let hot = glfx_effects::ibl::sh::texel_direction(2, 40, 52, size);
        let env = environment::from_fn(ctx, size, "hot-pixel", |d| {
            if d.dot(hot) > 0.99999 {
                Vec3::splat(65504.0)
            } else {
                Vec3::ZERO
            }
        })
        .unwrap();
        let settings = IblSettings::HIGH;
        let mut ibl = Ibl::new(ctx, settings.clone()).unwrap();
        ibl.bake(&env).unwrap();
        let flux = 65504.0 * glfx_effects::ibl::sh::texel_solid_angle(40, 52, size);
        let levels = settings.specular_levels;
        let mut worst: f32 = 0.0;
        for level in 1..levels {
            let r = math::level_roughness(level, levels);
            let a = math::alpha(r);
            // The ideal prefiltered peak: the flux times the normalised lobe at its centre,
            // D(1) / ∫ D(h) n·l dl, the integral by GGX sampling (pdf D/4 with n = v).
            let n = 4096;
            let mean_nl: f32 = (0..n)
                .map(|i| {
                    let h = math::sample_ggx(math::hammersley(i, n), a);
                    (2.0 * h.z * h.z - 1.0).max(0.0)
                })
                .sum::<f32>()
                / n as f32;
            let ideal = flux * glfx_core::brdf::d_ggx(1.0, a) / (4.0 * mean_nl);
            let max = (0..6).flat_map(|f| ibl.specular().read_face_rgba_f32(f, level).unwrap()).fold(0.0f32, |m, v| {
                if v.is_finite() {
                    m.max(v)
                } else {
                    f32::INFINITY
                }
            });
            assert!(max.is_finite(), "level {level}: a non-finite texel");
            println!("level {level} (r {r:.2}): brightest {max:.4}, ideal peak {ideal:.4}, ratio {:.3}", max / ideal);
            worst = worst.max(max / ideal);
        }
        assert!(worst < 3.5, "a firefly {worst:.2}x the ideal peak (quoted {HOT_PIXEL_PEAK_RATIO})");
    });
}

#[test]
fn an_equirect_image_becomes_the_cube_of_the_same_directions() {
    // A smooth function of direction written into a 256 × 128 equirect image (pixel centres at
    // `ibl::environment::equirect_uv`'s coordinates), resampled into a 32² cube: every texel
    // holds the function at its own direction within the bilinear interpolation's error.
    with_gl(|ctx| {
        let f = |d: Vec3| Vec3::new(0.5 + 0.4 * d.x, 0.5 + 0.4 * d.y, 0.5 + 0.4 * d.z);
        let (w, h) = (256u32, 128u32);
        let mut rgb = Vec::with_capacity((w * h * 3) as usize);
        for j in 0..h {
            for i in 0..w {
                let (u, v) = ((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32);
                // The inverse of equirect_uv: azimuth from -Z toward +X, polar angle from +Y.
                let (phi, theta) = ((u - 0.5) * std::f32::consts::TAU, v * std::f32::consts::PI);
                let d = Vec3::new(theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos());
                let (uu, vv) = environment::equirect_uv(d);
                assert!((uu - u).abs() < 1e-4 && (vv - v).abs() < 1e-4, "the inverse is exact");
                rgb.extend(f(d).to_array());
            }
        }
        let image = glfx_core::HdrImage { width: w, height: h, rgb, replaced: 0 };
        let n = 32;
        let cube = environment::from_equirect(ctx, &image, n).unwrap();
        let worst = glfx_tests::cube_texels(&cube, 0)
            .into_iter()
            .map(|(dir, got)| (got - f(dir)).abs().max_element())
            .fold(0.0f32, f32::max);
        println!("equirect to cube: worst {worst:.4}");
        assert!(worst < 0.005, "a cube texel is {worst} off the function at its direction (measured 0.0012)");
    });
}
