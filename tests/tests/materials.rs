//! glTF's material features in the lit pass: alpha mask (discard below the cutoff) and blend
//! (after the opaque objects, over them), the emissive and occlusion maps with occlusion
//! strength, and `KHR_texture_transform`'s UV transform. Lit by a constant ambient only, so
//! each expected value is exact: `ambient · albedo · occlusion + emissive`.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, AlphaMode, Camera, Material, Scene, TextureDesc, TextureId, TextureSource};
use glfx_tests::quad::lit_frame;
use glfx_tests::with_gl;

const N: u32 = 64;

/// A scene looking straight down at a 6 m plane (UV 0..1 across it) that fills the view.
fn scene() -> Scene {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 3.0, 0.001), Vec3::ZERO, 1.0, 1.0, 0.1, 20.0));
    s.sun = None;
    s.ambient = Vec3::ONE;
    s
}

fn texture(s: &mut Scene, pixels: &[[u8; 4]], srgb: bool) -> TextureId {
    let source = TextureSource::Rgba8 { width: pixels.len() as u32, height: 1, pixels: pixels.concat() };
    s.add_texture(TextureDesc { source, srgb, label: "test".into() })
}

fn plane(s: &mut Scene, m: Material, y: f32) {
    let mesh = s.add_mesh(primitives::plane(6.0, 6.0, 1, 1.0));
    let id = s.add_material(m);
    s.add_draw(mesh, id, Mat4::from_translation(Vec3::new(0.0, y, 0.0)));
}

/// The frame as RGB floats, with and without a depth prepass (both must agree).
fn render(ctx: &glfx_gl::Context, s: &Scene) -> Vec<Vec3> {
    let frames: Vec<Vec<Vec3>> = [false, true]
        .into_iter()
        .map(|prepass| lit_frame(ctx, s, N, prepass).chunks(4).map(|p| Vec3::new(p[0], p[1], p[2])).collect())
        .collect();
    let differ = frames[0].iter().zip(&frames[1]).filter(|(a, b)| (**a - **b).abs().max_element() > 1e-5).count();
    assert_eq!(differ, 0, "the depth prepass changed {differ} pixels");
    frames[1].clone()
}

fn share(px: &[Vec3], f: impl Fn(Vec3) -> bool) -> f32 {
    px.iter().filter(|&&p| f(p)).count() as f32 / px.len() as f32
}

#[test]
fn alpha_mask_discards_below_the_cutoff() {
    with_gl(|ctx| {
        for (mode, want) in [(AlphaMode::Mask { cutoff: 0.5 }, 0.5), (AlphaMode::Opaque, 1.0)] {
            let mut s = scene();
            // Left half transparent, right half opaque.
            let tex = texture(
                &mut s,
                &[[255, 255, 255, 0], [255, 255, 255, 0], [255, 255, 255, 255], [255, 255, 255, 255]],
                true,
            );
            plane(&mut s, Material { albedo_map: Some(tex), alpha_mode: mode, ..Material::default() }, 0.0);
            let px = render(ctx, &s);
            let lit = share(&px, |p| p.x > 0.1);
            println!("{mode:?}: {lit:.3} of the pixels drawn");
            assert!((lit - want).abs() < 0.06, "{mode:?}: {lit} of the pixels drawn, expected about {want}");
        }
    });
}

#[test]
fn alpha_blend_draws_over_the_opaque_after_it() {
    with_gl(|ctx| {
        let mut s = scene();
        // The blended plane is added first and is nearer: it must still draw after the opaque one.
        let red = Material {
            albedo: Vec3::new(1.0, 0.0, 0.0),
            opacity: 0.25,
            alpha_mode: AlphaMode::Blend,
            ..Material::default()
        };
        plane(&mut s, red, 0.5);
        plane(&mut s, Material { albedo: Vec3::new(0.0, 1.0, 0.0), ..Material::default() }, 0.0);
        let px = render(ctx, &s);
        let want = Vec3::new(0.25, 0.75, 0.0);
        let centre = px[(N / 2 * N + N / 2) as usize];
        assert!((centre - want).abs().max_element() < 2e-3, "blended {centre}, expected {want}");
        assert!(share(&px, |p| (p - want).abs().max_element() < 2e-3) > 0.9, "most pixels are the mix");
    });
}

#[test]
fn emissive_and_occlusion_maps_with_strength() {
    with_gl(|ctx| {
        for (strength, occlusion, want) in [(1.0f32, 0u8, 2.0f32), (0.5, 0, 2.25), (1.0, 255, 2.5)] {
            let mut s = scene();
            let white = texture(&mut s, &[[255, 255, 255, 255]], true);
            let occ = texture(&mut s, &[[occlusion, 0, 0, 255]], false);
            let m = Material {
                albedo: Vec3::splat(0.5),
                emissive: Vec3::splat(2.0),
                emissive_map: Some(white),
                occlusion_map: Some(occ),
                occlusion_strength: strength,
                ..Material::default()
            };
            plane(&mut s, m, 0.0);
            let px = render(ctx, &s);
            let c = px[(N / 2 * N + N / 2) as usize];
            // ambient 1 · albedo 0.5 · (1 + strength (occlusion − 1)) + emissive 2.
            assert!((c.x - want).abs() < 2e-3, "strength {strength}, occlusion {occlusion}: {c}, expected {want}");
        }
        // An emissive map of black turns the emission off.
        let mut s = scene();
        let black = texture(&mut s, &[[0, 0, 0, 255]], true);
        plane(
            &mut s,
            Material {
                albedo: Vec3::ZERO,
                emissive: Vec3::splat(2.0),
                emissive_map: Some(black),
                ..Material::default()
            },
            0.0,
        );
        assert!(render(ctx, &s)[(N / 2 * N + N / 2) as usize].max_element() < 1e-4);
    });
}

#[test]
fn uv_transform_moves_every_map() {
    with_gl(|ctx| {
        let red_blue = [[255, 0, 0, 255], [255, 0, 0, 255], [0, 0, 255, 255], [0, 0, 255, 255]];
        let mut shares = Vec::new();
        for transform in [None, Some(glfx_core::gltf_load::uv_transform([0.5, 0.0], 0.0, [0.5, 1.0]))] {
            let mut s = scene();
            let tex = texture(&mut s, &red_blue, true);
            let m =
                Material { albedo: Vec3::ONE, albedo_map: Some(tex), uv_transform: transform, ..Material::default() };
            plane(&mut s, m, 0.0);
            let px = render(ctx, &s);
            shares.push(share(&px, |p| p.z > 0.95 && p.x < 0.05));
        }
        println!("pure blue: {:.3} without the transform, {:.3} with", shares[0], shares[1]);
        // Without: the blue half, less the band blended into red around u = 0.5 (0.297
        // measured). With u' = 0.5 + u/2 the view sees only the blue texels' centres and beyond.
        assert!((0.15..0.45).contains(&shares[0]), "{shares:?}");
        assert!(shares[1] > 0.95, "{shares:?}");
    });
}
