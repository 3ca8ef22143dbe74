//! The whole post chain (bloom → scattering → flare → tone mapping) on extreme inputs: HDR values
//! of 1e5, beyond the fp16 maximum, Inf and NaN; exposure 1e-4 and 1e4; targets of 1x1 and
//! 4096x2160; resizing to 0x0 and back. No NaN or Inf may come out, and no GL error.

use gfx_core::Camera;
use gfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glam::Vec3;
use glfx_tests::with_gl;

use effects::bloom::{Bloom, BloomSettings};
use effects::common::sun::sun_screen;
use effects::flare::{Flare, FlareSettings};
use effects::hdr::{HdrFormat, HdrTarget};
use effects::scattering::{Scattering, ScatteringSettings};
use effects::tonemap::{Tonemap, TonemapSettings};

struct Chain {
    hdr: HdrTarget,
    ping: [Framebuffer; 2],
    bloom: Bloom,
    scattering: Scattering,
    flare: Flare,
    tonemap: Tonemap,
    out: Framebuffer,
}

fn float_target(ctx: &Context, size: (u32, u32), format: TextureFormat, label: &str) -> Framebuffer {
    Framebuffer::color_target(ctx, size.0.max(1), size.1.max(1), format, label).unwrap()
}

impl Chain {
    fn new(ctx: &Context, size: (u32, u32), exposure: f32) -> Chain {
        Chain {
            hdr: HdrTarget::new(ctx, size, HdrFormat::Rgba16f).unwrap(),
            ping: [
                float_target(ctx, size, TextureFormat::Rgba16f, "ping0"),
                float_target(ctx, size, TextureFormat::Rgba16f, "ping1"),
            ],
            bloom: Bloom::new(ctx, size, BloomSettings::HIGH).unwrap(),
            scattering: Scattering::new(ctx, size, ScatteringSettings::MEDIUM).unwrap(),
            flare: Flare::new(ctx, size, FlareSettings::HIGH).unwrap(),
            tonemap: Tonemap::new(ctx, size, TonemapSettings { exposure, ..TonemapSettings::FILMIC }).unwrap(),
            out: float_target(ctx, size, TextureFormat::Rgba32f, "out"),
        }
    }

    /// Fills the HDR target's colour with `pattern` (RGBA32F values written through an upload
    /// to a float texture, then copied by the first effect) and runs every effect.
    fn run(&mut self, ctx: &Context, input: &Texture2D) -> Vec<f32> {
        let camera = Camera::looking_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.5, 0.0), 1.0, 1.0, 0.1, 100.0);
        let sun = sun_screen(camera.view_projection(), camera.position, Vec3::new(0.0, -0.2, 1.0).normalize());
        self.hdr.clear();
        self.bloom.apply(input, &self.ping[0]);
        self.scattering.apply(self.ping[0].color(0), self.hdr.depth(), &sun, Vec3::splat(1e5), &self.ping[1]);
        self.flare.query_visibility(self.hdr.framebuffer(), &sun);
        self.flare.finish_queries();
        self.flare.apply(self.ping[1].color(0), &sun, Vec3::splat(1e5), &self.ping[0]);
        self.tonemap.apply(self.ping[0].color(0), &self.out);
        ctx.assert_no_gl_errors();
        self.out.read_rgba_f32(0)
    }
}

/// An RGBA32F texture holding huge, non-finite and ordinary values.
fn hostile_input(ctx: &Context, size: (u32, u32)) -> Texture2D {
    let (w, h) = size;
    let specials = [1e5f32, 65504.0, 1e30, f32::INFINITY, f32::NAN, -f32::INFINITY, -5.0, 0.5];
    let mut px = Vec::with_capacity((w * h * 4) as usize);
    for i in 0..(w * h) as usize {
        let v = if i % 7 == 0 { specials[(i / 7) % specials.len()] } else { 0.25 };
        px.extend_from_slice(&[v, v * 0.5, v, 1.0]);
    }
    let t = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba32f, "hostile")).unwrap();
    t.upload_f32(0, &px);
    t
}

fn assert_finite_unit(px: &[f32], what: &str) {
    let bad = px.iter().filter(|v| !v.is_finite() || **v < 0.0 || **v > 1.0).count();
    assert_eq!(bad, 0, "{what}: {bad} output values are NaN, Inf or outside [0,1]");
}

#[test]
fn hostile_inputs_and_exposure_extremes_stay_finite() {
    with_gl(|ctx| {
        let size = (96, 64);
        let input = hostile_input(ctx, size);
        for exposure in [1e-4, 1.0, 1e4] {
            let mut chain = Chain::new(ctx, size, exposure);
            let out = chain.run(ctx, &input);
            assert_finite_unit(&out, &format!("exposure {exposure}"));
            if exposure == 1e4 {
                assert!(out.iter().any(|v| *v > 0.9), "a huge exposure must saturate something");
            }
        }
    });
}

#[test]
fn one_by_one_and_4096x2160_targets_work() {
    with_gl(|ctx| {
        for size in [(1, 1), (4096, 2160)] {
            let input = hostile_input(ctx, size);
            let mut chain = Chain::new(ctx, size, 1.0);
            let out = chain.run(ctx, &input);
            assert_eq!(out.len(), (size.0 * size.1 * 4) as usize);
            assert_finite_unit(&out, &format!("{size:?}"));
        }
    });
}

#[test]
fn resizing_to_zero_and_back_keeps_working() {
    with_gl(|ctx| {
        let mut chain = Chain::new(ctx, (64, 48), 1.0);
        for size in [(0, 0), (0, 48), (64, 0)] {
            chain.hdr.resize(size).unwrap();
            chain.bloom.resize(size).unwrap();
            chain.scattering.resize(size).unwrap();
            chain.flare.resize(size).unwrap();
            chain.tonemap.resize(size).unwrap();
            let input = hostile_input(ctx, (1, 1));
            // Zero-sized effects do nothing; nothing may crash or raise a GL error.
            chain.bloom.apply(&input, &chain.ping[0]);
            chain.tonemap.apply(&input, &chain.out);
            ctx.assert_no_gl_errors();
        }
        let size = (80, 40);
        chain.hdr.resize(size).unwrap();
        chain.bloom.resize(size).unwrap();
        chain.scattering.resize(size).unwrap();
        chain.flare.resize(size).unwrap();
        chain.tonemap.resize(size).unwrap();
        chain.ping = [
            float_target(ctx, size, TextureFormat::Rgba16f, "ping0"),
            float_target(ctx, size, TextureFormat::Rgba16f, "ping1"),
        ];
        chain.out = float_target(ctx, size, TextureFormat::Rgba32f, "out");
        let out = chain.run(ctx, &hostile_input(ctx, size));
        assert_eq!(out.len(), 80 * 40 * 4);
        assert_finite_unit(&out, "after resizing back");
    });
}
