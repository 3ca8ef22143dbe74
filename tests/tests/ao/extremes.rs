//! The AO's guards: no NaN, no Inf and no black blocks from degenerate depth buffers, tiny
//! targets, the sky, the far plane and grazing angles, in both depth conventions.

use glfx_effects::ao::{Ao, AoResolution, AoSettings};
use glfx_effects::post::SceneDepth;
use glfx_gl::{Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

use super::{ao_of, projection};

/// A depth texture holding `values` (bottom row first).
fn depth_texture(ctx: &glfx_gl::Context, w: u32, h: u32, values: &[f32]) -> Texture2D {
    let desc = TextureDesc {
        filter: glfx_gl::Filter::Nearest,
        ..TextureDesc::target(w, h, TextureFormat::Depth32f, "ao-test-depth")
    };
    let t = Texture2D::new(ctx, &desc).unwrap();
    t.upload_f32(0, values);
    t
}

fn all_presets() -> Vec<AoSettings> {
    let mut p = vec![AoSettings::LOW, AoSettings::MEDIUM, AoSettings::HIGH, AoSettings::ULTRA];
    p.push(AoSettings { falloff: 0.0, radius: 100.0, ..AoSettings::ULTRA });
    p
}

/// Every value finite and in [0, 1]; returns the darkest.
fn check(name: &str, ao: &[f32]) -> f32 {
    assert!(
        ao.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
        "{name}: a value outside [0, 1] or not finite"
    );
    ao.iter().copied().fold(1.0, f32::min)
}

#[test]
fn degenerate_depth_buffers_give_finite_ao_and_no_black_blocks() {
    with_gl(|ctx| {
        let (w, h) = (64u32, 48u32);
        let n = (w * h) as usize;
        let checker: Vec<f32> = (0..n)
            .map(|i| if (i % w as usize / 8 + i / w as usize / 8).is_multiple_of(2) { 0.0 } else { 1.0 })
            .collect();
        let cases: [(&str, Vec<f32>); 5] = [
            ("all sky", vec![1.0; n]),
            ("all at the near plane", vec![0.0; n]),
            ("0 and 1 only", checker),
            ("just before the far plane", vec![0.999_999; n]),
            ("noise", (0..n).map(|i| ((i * 2_654_435_761) % 1000) as f32 / 1000.0).collect()),
        ];
        for (name, values) in cases {
            for reversed in [false, true] {
                let tex = depth_texture(ctx, w, h, &values);
                let depth = if reversed { SceneDepth::reversed(&tex) } else { SceneDepth::standard(&tex) };
                for s in all_presets() {
                    let ao = ao_of(ctx, (w, h), s.clone(), depth, projection(w as f32 / h as f32, reversed), None);
                    let darkest = check(&format!("{name}, reversed {reversed}, {s:?}"), &ao);
                    if name != "noise" {
                        // Flat fields facing the camera, and blocks of them against the sky:
                        // nothing occludes them, so no pixel, and no block, goes dark.
                        assert!(darkest > 0.9, "{name} {s:?}: darkest {darkest}");
                    }
                }
            }
        }
    });
}

#[test]
fn tiny_targets_work_at_every_resolution() {
    with_gl(|ctx| {
        for (w, h) in [(1u32, 1u32), (3, 2), (2, 3), (1, 7)] {
            let values: Vec<f32> = (0..w * h).map(|i| 0.5 + 0.1 * (i % 3) as f32).collect();
            let tex = depth_texture(ctx, w, h, &values);
            for resolution in [AoResolution::Full, AoResolution::Half] {
                let s = AoSettings { resolution, ..AoSettings::ULTRA };
                let ao =
                    ao_of(ctx, (w, h), s, SceneDepth::standard(&tex), projection(w as f32 / h as f32, false), None);
                assert_eq!(ao.len(), (w * h) as usize);
                // Depth steps of a tenth of the range at most: no pixel goes black.
                let darkest = check(&format!("{w}x{h} {resolution:?}"), &ao);
                assert!(darkest > 0.5, "{w}x{h} {resolution:?}: darkest {darkest}");
            }
        }
    });
}

#[test]
fn a_plane_at_grazing_angles_stays_finite_and_unoccluded() {
    with_gl(|ctx| {
        // A floor seen from 1 cm above it, and a wall seen edge-on: depth rises steeply
        // across the frame.
        let (w, h) = (64u32, 64u32);
        let p = projection(1.0, false);
        let floor: Vec<f32> = (0..w * h)
            .map(|i| {
                let y = (i / w) as f32 + 0.5;
                let ndc_y = 2.0 * y / h as f32 - 1.0;
                // The floor 0.01 below the eye: view depth z = 0.01 · p11 / -ndc_y below the horizon.
                if ndc_y >= -1e-3 {
                    1.0
                } else {
                    let z = 0.01 * p.y_axis.y / -ndc_y;
                    let clip = p * glam::Vec4::new(0.0, 0.0, -z, 1.0);
                    (clip.z / clip.w) * 0.5 + 0.5
                }
            })
            .collect();
        let tex = depth_texture(ctx, w, h, &floor);
        for s in all_presets() {
            let ao = ao_of(ctx, (w, h), s.clone(), SceneDepth::standard(&tex), p, None);
            let darkest = check(&format!("grazing floor {s:?}"), &ao);
            assert!(darkest > 0.8, "a bare floor is not occluded, even at grazing angles: {darkest} ({s:?})");
        }
    });
}

#[test]
fn an_invalid_setting_is_refused() {
    with_gl(|ctx| {
        let bad = AoSettings { radius: -1.0, ..AoSettings::HIGH };
        assert!(Ao::new(ctx, (8, 8), bad).is_err());
        let mut ao = Ao::new(ctx, (8, 8), AoSettings::HIGH).unwrap();
        assert!(ao.set_settings(AoSettings { slices: 0, ..AoSettings::HIGH }).is_err());
        assert_eq!(ao.settings(), &AoSettings::HIGH, "nothing changed");
    });
}

#[test]
fn a_reversed_depth_buffer_gives_the_same_ao() {
    use glfx_tests::ao_reference::ao_scenes;
    with_gl(|ctx| {
        // The bunny scene's depth, standard; the same points written as reverse-Z depth (near
        // 1, far 0, GL_ZERO_TO_ONE) for the reversed projection of the same frustum.
        let s = ao_scenes().into_iter().find(|s| s.name == "bunny on plane").unwrap();
        let (n, f) = (s.near, s.far);
        let (w, h) = (96u32, 96u32);
        let standard = super::scene_projection(&s, 1.0, false);
        let reversed = super::scene_projection(&s, 1.0, true);
        let r = super::scene::render(ctx, &s.instances, super::scene_view(&s), standard, (w, h));
        let d = r.depth().read_rgba_f32(0);
        let rev: Vec<f32> = d
            .chunks(4)
            .map(|p| {
                if p[0] >= 1.0 {
                    return 0.0;
                }
                let z = glfx_effects::ao::math::linear_depth(2.0 * p[0] - 1.0, standard.z_axis.z, standard.w_axis.z);
                // Reverse-Z with ZERO_TO_ONE: z_ndc = (n/(f-n) * -z + f n/(f-n)) / z.
                (n * f / (f - n) - n / (f - n) * z) / z
            })
            .collect();
        let rev_tex = depth_texture(ctx, w, h, &rev);
        for settings in all_presets() {
            let settings = AoSettings { radius: s.radius, ..settings };
            let a = ao_of(ctx, (w, h), settings.clone(), SceneDepth::standard(r.depth()), standard, None);
            let b = ao_of(ctx, (w, h), settings.clone(), SceneDepth::reversed(&rev_tex), reversed, None);
            let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
            let differ = a.iter().zip(&b).filter(|(x, y)| (*x - *y).abs() > 1.0 / 255.0).count();
            println!(
                "reversed vs standard depth, {} x {}: {differ} pixels over 1/255, worst {worst:.4}",
                settings.slices, settings.steps
            );
            assert!(differ == 0 && worst < 0.01, "{settings:?}: {differ} pixels differ, by up to {worst}");
        }
        // Read as standard, the reversed buffer is wrong (the test can tell them apart).
        let wrong = ao_of(ctx, (w, h), AoSettings::HIGH, SceneDepth::standard(&rev_tex), reversed, None);
        let right = ao_of(ctx, (w, h), AoSettings::HIGH, SceneDepth::reversed(&rev_tex), reversed, None);
        assert!(wrong.iter().zip(&right).filter(|(x, y)| (*x - *y).abs() > 0.05).count() > 100);
    });
}
