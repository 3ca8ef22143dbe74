//! Golden images (as in the wgpu examples): a lit, shadowed, tone-mapped frame compared with
//! `tests/golden/*.png` under Filament's tolerance (5/255 per channel, 0.1% of pixels).
//! Regenerate with `GLFX_UPDATE_GOLDEN=1 cargo test -p glfx-tests --test golden` after an
//! intended change, and look at the new image before committing it. Only `1` rewrites (and then
//! prints the difference from the previous golden); unset or `0` compares, any other value is an
//! error.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, PointLight, Scene, Sun};
use glfx_gl::{Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::{assert_golden, with_gl, Tolerance};

use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_effects::shadow::{ShadowMap, ShadowSettings, ShadowSource};
use glfx_effects::tonemap::{Tonemap, TonemapSettings};

const SIZE: u32 = 128;

fn scene() -> Scene {
    let cam = Camera::looking_at(Vec3::new(2.4, 2.0, 3.2), Vec3::new(0.0, 0.3, 0.0), 1.0, 1.0, 0.1, 50.0);
    let mut s = Scene::new(cam);
    let cube = s.add_mesh(primitives::cube(1.0));
    let ground = s.add_mesh(primitives::plane(8.0, 8.0, 1, 1.0));
    let orange = s.add_material(Material { albedo: Vec3::new(0.9, 0.35, 0.1), roughness: 0.35, ..Material::default() });
    let metal = s.add_material(Material {
        albedo: Vec3::new(0.9, 0.9, 0.95),
        roughness: 0.2,
        metallic: 1.0,
        ..Material::default()
    });
    let grey = s.add_material(Material { albedo: Vec3::splat(0.5), roughness: 0.8, ..Material::default() });
    s.add_draw(cube, orange, Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)) * Mat4::from_rotation_y(0.6));
    s.add_draw(cube, metal, Mat4::from_translation(Vec3::new(-1.3, 0.25, 0.8)) * Mat4::from_scale(Vec3::splat(0.5)));
    s.add_draw(ground, grey, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.4, -1.0, -0.6).normalize(), Vec3::ONE, 3.0));
    s.point_lights.push(PointLight {
        position: Vec3::new(1.2, 0.8, 1.2),
        color: Vec3::new(0.3, 0.5, 1.0),
        intensity: 3.0,
        range: 5.0,
        falloff: glfx_core::Falloff::Smooth,
        shadows: false,
    });
    s.ambient = Vec3::splat(0.08);
    s
}

#[test]
fn lit_shadowed_tonemapped_scene_matches_its_golden() {
    with_gl(|ctx| {
        let s = scene();
        let gpu = GpuScene::new(ctx, &s).unwrap();
        let mut shadow = ShadowMap::new(ctx, ShadowSettings::MEDIUM).unwrap();
        assert!(shadow.render(&gpu, &s.sun.unwrap(), &s.camera));
        let hdr = HdrTarget::new(ctx, (SIZE, SIZE), HdrFormat::Rgba16f).unwrap();
        hdr.clear_to([0.3, 0.4, 0.6, 1.0]);
        let frame = Frame::new(&s, &s.camera, Some(&shadow as &dyn ShadowSource));
        Pbr::new(ctx, PbrSettings::HIGH).unwrap().render(&gpu, &frame, hdr.framebuffer()).unwrap();
        let out = Texture2D::new(ctx, &TextureDesc::target(SIZE, SIZE, TextureFormat::Rgba8, "ldr")).unwrap();
        let out = Framebuffer::new(ctx, vec![out], None, "ldr").unwrap();
        Tonemap::new(ctx, (SIZE, SIZE), TonemapSettings::FILMIC).unwrap().apply(hdr.color(), &out).unwrap();
        let px = out.read_rgba8(0);
        let report = assert_golden("lit_scene", &px, SIZE, SIZE, Tolerance::FILAMENT);
        println!("golden lit_scene: max diff {:.4}, {} failing pixels", report.max_diff, report.failing);
    });
}

/// The lit pass writing display colour itself (`Pbr::set_display_output`, a frame with no post
/// effect: no HDR target, no tone-mapping pass) gives the tone-mapping pass's image. Measured on
/// llvmpipe: max 1 code, 3.6% of the pixels differ (the HDR target's fp16 rounding, which the
/// direct path skips). Without the exposure uniform (exposure 0: black) it fails.
/// GL's own sRGB encode (llvmpipe's) against the shader's exact curve.
const MAX_SRGB_TARGET_CODES: u8 = 1;

#[test]
fn display_output_matches_the_tone_mapping_pass() {
    with_gl(|ctx| {
        let s = scene();
        let gpu = GpuScene::new(ctx, &s).unwrap();
        let mut shadow = ShadowMap::new(ctx, ShadowSettings::MEDIUM).unwrap();
        assert!(shadow.render(&gpu, &s.sun.unwrap(), &s.camera));
        let frame = Frame::new(&s, &s.camera, Some(&shadow as &dyn ShadowSource));
        let ldr = |format, label: &str| {
            let c = Texture2D::new(ctx, &TextureDesc::target(SIZE, SIZE, format, label)).unwrap();
            let d =
                Texture2D::new(ctx, &TextureDesc::target(SIZE, SIZE, glfx_effects::hdr::DEPTH_FORMAT, label)).unwrap();
            Framebuffer::new(ctx, vec![c], Some(d), label).unwrap()
        };
        let settings = TonemapSettings::FILMIC;
        // The pass: HDR target, then tone mapping.
        let hdr = HdrTarget::new(ctx, (SIZE, SIZE), HdrFormat::Rgba16f).unwrap();
        hdr.clear_to([0.0, 0.0, 0.0, 1.0]);
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
        let via_pass = ldr(TextureFormat::Rgba8, "via-pass");
        Tonemap::new(ctx, (SIZE, SIZE), settings.clone()).unwrap().apply(hdr.color(), &via_pass).unwrap();
        // Direct.
        let direct = ldr(TextureFormat::Rgba8, "direct");
        direct.clear([0.0, 0.0, 0.0, 1.0]);
        pbr.set_display_output(Some(&settings)).unwrap();
        pbr.render(&gpu, &frame, &direct).unwrap();
        let (a, b) = (via_pass.read_rgba8(0), direct.read_rgba8(0));
        let max = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        let differ = a.chunks(4).zip(b.chunks(4)).filter(|(x, y)| x != y).count();
        let lit = b.chunks(4).filter(|p| p[0] > 20).count();
        println!("display output vs the tone-mapping pass: max {max} codes, {differ} of {} pixels differ", a.len() / 4);
        assert!(lit > (SIZE * SIZE / 4) as usize, "the direct frame is lit ({lit} pixels)");
        assert!(max <= 1, "display output differs from the pass by {max} codes");
        // Into an sRGB target GL encodes (GL_FRAMEBUFFER_SRGB on, the shader skips its pow).
        let srgb = ldr(TextureFormat::Srgb8Alpha8, "srgb");
        srgb.clear([0.0, 0.0, 0.0, 1.0]);
        pbr.render(&gpu, &frame, &srgb).unwrap();
        let c = srgb.read_rgba8(0);
        let max = a.iter().zip(&c).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        let differ = a.chunks(4).zip(c.chunks(4)).filter(|(x, y)| x != y).count();
        println!("display output into an sRGB target vs the pass: max {max} codes, {differ} pixels differ");
        assert!(max <= MAX_SRGB_TARGET_CODES, "GL's encode differs from the pass by {max} codes");
        let auto = TonemapSettings { auto_exposure: Some(Default::default()), ..settings };
        assert!(pbr.set_display_output(Some(&auto)).is_err(), "auto exposure needs the pass");
    });
}
