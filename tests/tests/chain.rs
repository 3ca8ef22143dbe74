//! The whole post chain (the HDR stages, bloom, scattering, the flare, tone mapping) on extreme
//! inputs: HDR values of 1e5, beyond the fp16 maximum, Inf and NaN; exposure 1e-4 and 1e4;
//! targets of 1x1 and 4096x2160; resizing to 0x0 and back. No NaN or Inf may come out of any
//! stage, and no GL error. This runs the library's own chain
//! ([`glfx_effects::post::PostChain`]), as the demo does.

use glam::Vec3;
use glfx_core::{Camera, Sun};
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::post::{PostChain, PostFeatures, PostInput, PostSettings, SceneDepth, Slot, STAGES};
use glfx_effects::scattering::ScatteringSettings;
use glfx_effects::tonemap::{TonemapSettings, View};

/// The library's chain with its scene depth (cleared to the far plane, so the sun is visible),
/// every effect on, and an RGBA32F output.
struct Chain {
    hdr: HdrTarget,
    post: PostChain,
    out: Framebuffer,
}

fn float_target(ctx: &Context, size: (u32, u32), format: TextureFormat, label: &str) -> Framebuffer {
    Framebuffer::color_target(ctx, size.0.max(1), size.1.max(1), format, label).unwrap()
}

/// The camera `Chain::run` renders with (and a stage applied by hand must use).
fn camera() -> Camera {
    Camera::looking_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.5, 0.0), 1.0, 1.0, 0.1, 100.0)
}

/// An RGBA32F texture of `size` whose pixel (x, y) is `shade(x, y)`, alpha 1.
fn rgba32f(ctx: &Context, size: (u32, u32), label: &str, shade: impl Fn(f32, f32) -> [f32; 3]) -> Texture2D {
    let px: Vec<f32> = (0..size.0 * size.1)
        .flat_map(|i| {
            let [r, g, b] = shade((i % size.0) as f32, (i / size.0) as f32);
            [r, g, b, 1.0]
        })
        .collect();
    let t = Texture2D::new(ctx, &TextureDesc::target(size.0, size.1, TextureFormat::Rgba32f, label)).unwrap();
    t.upload_f32(0, &px);
    t
}

/// How many values of two read-backs differ.
fn differing(a: &[f32], b: &[f32]) -> usize {
    a.iter().zip(b).filter(|(a, b)| a != b).count()
}

fn settings(tonemap: TonemapSettings) -> PostSettings {
    PostSettings { tonemap, ..PostSettings::default() }.with(ScatteringSettings::MEDIUM)
}

impl Chain {
    fn new(ctx: &Context, size: (u32, u32), tonemap: TonemapSettings) -> Chain {
        Chain {
            hdr: HdrTarget::new(ctx, size, HdrFormat::Rgba16f).unwrap(),
            post: PostChain::new(ctx, size, settings(tonemap)).unwrap(),
            out: float_target(ctx, size, TextureFormat::Rgba32f, "out"),
        }
    }

    /// Runs the chain on `input` with the sun in view (radiance 1e5) and reads the output.
    fn run(&mut self, ctx: &Context, input: &Texture2D) -> Vec<f32> {
        let camera = camera();
        let sun = Sun::new(Vec3::new(0.0, -0.2, 1.0), Vec3::ONE, 1e5);
        self.hdr.clear();
        let frame = PostInput {
            color: input,
            depth: Some(SceneDepth::standard(self.hdr.depth())),
            view_projection: camera.view_projection(),
            jitter: glam::Vec2::ZERO,
            motion: None,
            eye: camera.position,
            sun: Some(sun),
        };
        self.post.apply(&frame, &self.out).unwrap();
        // The flare reads its occlusion query frames later: run again once it has landed.
        unsafe { glfx_gl::gl::Finish() };
        self.post.apply(&frame, &self.out).unwrap();
        ctx.assert_no_gl_errors();
        self.out.read_rgba_f32(0)
    }

    fn resize(&mut self, ctx: &Context, size: (u32, u32)) {
        self.hdr.resize(size).unwrap();
        self.post.resize(size).unwrap();
        if size.0 > 0 && size.1 > 0 {
            self.out = float_target(ctx, size, TextureFormat::Rgba32f, "out");
        }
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
            let mut chain = Chain::new(ctx, size, TonemapSettings { exposure, ..TonemapSettings::FILMIC });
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
            let mut chain = Chain::new(ctx, size, TonemapSettings::FILMIC);
            let out = chain.run(ctx, &input);
            assert_eq!(out.len(), (size.0 * size.1 * 4) as usize);
            assert_finite_unit(&out, &format!("{size:?}"));
        }
    });
}

#[test]
fn resizing_to_zero_and_back_keeps_working() {
    with_gl(|ctx| {
        let mut chain = Chain::new(ctx, (64, 48), TonemapSettings::FILMIC);
        for size in [(0, 0), (0, 48), (64, 0)] {
            chain.resize(ctx, size);
            let input = hostile_input(ctx, (1, 1));
            let frame = PostInput {
                color: &input,
                depth: None,
                view_projection: glam::Mat4::IDENTITY,
                jitter: glam::Vec2::ZERO,
                motion: None,
                eye: Vec3::ZERO,
                sun: None,
            };
            // A zero-sized chain does nothing; nothing may crash or raise a GL error.
            chain.post.apply(&frame, &chain.out).unwrap();
            ctx.assert_no_gl_errors();
        }
        let size = (80, 40);
        chain.resize(ctx, size);
        let out = chain.run(ctx, &hostile_input(ctx, size));
        assert_eq!(out.len(), 80 * 40 * 4);
        assert_finite_unit(&out, "after resizing back");
    });
}

/// Every stage's output, not only the tone mapper's (which sanitises its input): with the
/// NaN/Inf view on, a NaN, Inf or > 65504 value reaching the tone mapper shows as a coloured
/// marker; finite input shows as grey. Each non-empty set of effects is run alone, so the last
/// stage of each is checked on its own.
#[test]
fn every_stage_writes_only_finite_values() {
    with_gl(|ctx| {
        let size = (96, 64);
        let input = hostile_input(ctx, size);
        let view = TonemapSettings { view: View::NanInf, ..TonemapSettings::FILMIC };
        let mut chain = Chain::new(ctx, size, view);
        let markers = |px: &[f32]| px.chunks(4).filter(|p| p[0] != p[1] || p[1] != p[2]).count();
        chain.post.set_features(PostFeatures::NONE);
        let raw = markers(&chain.run(ctx, &input));
        assert!(raw > 100, "the hostile input itself must show markers ({raw})");
        // The HDR and layer stages, whose output reaches the tone mapper (a display stage reads
        // its 8-bit output: finite by construction).
        let layers: Vec<&str> =
            STAGES.iter().filter(|e| matches!(e.info.slot, Slot::Layer | Slot::Hdr)).map(|e| e.info.name).collect();
        for bits in 1..1u32 << layers.len() {
            let on = |i: usize| bits >> i & 1 == 1;
            let f = (layers.iter().enumerate()).fold(PostFeatures::NONE, |f, (i, n)| f.set(n, on(i)).unwrap());
            chain.post.set_features(f);
            let n = markers(&chain.run(ctx, &input));
            assert_eq!(n, 0, "{f:?}: {n} pixels reach the tone mapper non-finite or above the fp16 maximum");
        }
    });
}

/// The chain folds bloom's, scattering's and the flare's composites into its tone-mapping pass.
/// The unfolded chain (each effect's own `apply` into RGBA16F ping-pong targets, then the tone
/// mapper) must give the same 8-bit image up to the fp16 rounding of its intermediates.
#[test]
fn folded_chain_matches_the_unfolded_composites() {
    use glfx_effects::bloom::{Bloom, BloomSettings};
    use glfx_effects::common::sun::sun_screen;
    use glfx_effects::flare::{Flare, FlareSettings};
    use glfx_effects::scattering::Scattering;
    use glfx_effects::tonemap::Tonemap;
    with_gl(|ctx| {
        let size = (160, 96);
        let input = rgba32f(ctx, size, "in", |x, y| {
            let (x, y) = (x / size.0 as f32, y / size.1 as f32);
            let hot = if ((x * 10.0) as u32).is_multiple_of(4) { 6.0 } else { 0.2 };
            [hot * x, 0.3 + y, 0.5 * hot * y]
        });
        let s = settings(TonemapSettings::FILMIC);
        let mut folded = Chain::new(ctx, size, s.tonemap.clone());
        let got = folded.run(ctx, &input);

        let camera = camera();
        let sun = Sun::new(Vec3::new(0.0, -0.2, 1.0), Vec3::ONE, 1e5);
        let screen = sun_screen(camera.view_projection(), camera.position, sun.direction);
        let color = sun.color * sun.intensity;
        let ping = [0, 1].map(|i| float_target(ctx, size, TextureFormat::Rgba16f, &format!("ping{i}")));
        let hdr = HdrTarget::new(ctx, size, HdrFormat::Rgba16f).unwrap();
        hdr.clear();
        Bloom::new(ctx, size, s.get::<BloomSettings>().unwrap().clone()).unwrap().apply(&input, &ping[0]).unwrap();
        Scattering::new(ctx, size, s.get::<ScatteringSettings>().unwrap().clone())
            .unwrap()
            .apply(ping[0].color(0), hdr.depth(), &screen, color, &ping[1])
            .unwrap();
        let mut flare = Flare::new(ctx, size, s.get::<FlareSettings>().unwrap().clone()).unwrap();
        flare.query_visibility(hdr.framebuffer(), &screen);
        flare.finish_queries();
        assert!(flare.is_visible(&screen), "the flare has something to draw");
        flare.apply(ping[1].color(0), &screen, color, &ping[0]).unwrap();
        let out = float_target(ctx, size, TextureFormat::Rgba32f, "unfolded");
        Tonemap::new(ctx, size, s.tonemap.clone()).unwrap().apply(ping[0].color(0), &out).unwrap();
        let want = out.read_rgba_f32(0);

        let codes = |v: f32| (v * 255.0).round() as i32;
        let diffs: Vec<i32> = got.iter().zip(&want).map(|(a, b)| (codes(*a) - codes(*b)).abs()).collect();
        let max = diffs.iter().copied().max().unwrap_or(0);
        let differ = diffs.iter().filter(|d| **d > 0).count() as f64 / diffs.len() as f64;
        println!("folded vs unfolded: max {max} code(s), {:.3}% of values differ", differ * 100.0);
        assert!(max <= 1, "folded and unfolded chains differ by {max} codes");
        assert!(differ < 0.01, "{:.3}% of values differ by a code", differ * 100.0);
    });
}

/// An HDR stage's output is the frame's colour for the layers and the tone mapper: the chain
/// with the vignette and bloom gives, bit for bit, what the vignette applied by hand into an
/// RGBA16F target gives through the chain with bloom alone.
#[test]
fn an_hdr_stage_feeds_the_layers_and_the_tone_mapper() {
    use glfx_effects::bloom::Bloom;
    use glfx_effects::vignette::{tan_half_fov, Vignette, VignetteSettings};
    with_gl(|ctx| {
        let size = (96u32, 64u32);
        let input = rgba32f(ctx, size, "smooth", |x, y| {
            let v = if (x - 70.0).abs() < 3.0 && (y - 20.0).abs() < 3.0 { 400.0 } else { 0.02 * x + 0.01 * y };
            [v, 0.7 * v, 0.4 * v]
        });
        let mut chain = Chain::new(ctx, size, TonemapSettings::FILMIC);
        let both = PostFeatures::NONE.with::<Vignette>().with::<Bloom>();
        chain.post.set_features(both);
        let through_chain = chain.run(ctx, &input);
        // The same vignette by hand, with the camera Chain::run renders with.
        let camera = camera();
        let vignetted = float_target(ctx, size, TextureFormat::Rgba16f, "vignetted");
        let mut v = Vignette::new(ctx, size, VignetteSettings::default()).unwrap();
        v.set_lens(tan_half_fov(camera.view_projection()));
        v.apply(&input, &vignetted).unwrap();
        chain.post.set_features(PostFeatures::NONE.with::<Bloom>());
        let by_hand = chain.run(ctx, vignetted.color(0));
        let differ = differing(&through_chain, &by_hand);
        assert_eq!(differ, 0, "values that differ between the chain's vignette and the one by hand");
        // And the vignette did something: without it the corners are brighter.
        chain.post.set_features(PostFeatures::NONE.with::<Bloom>());
        let plain = chain.run(ctx, &input);
        let corner = ((size.1 - 1) * size.0 + size.0 - 1) as usize * 4;
        assert!(plain[corner] > through_chain[corner] + 0.01, "{} against {}", plain[corner], through_chain[corner]);
    });
}

/// Depth of field runs before bloom, so bloom's glow is not blurred by it (the review of bevy PR
/// #13009): the chain with both gives, bit for bit, depth of field applied by hand into an
/// RGBA16F target and then the chain with bloom alone.
#[test]
fn depth_of_field_runs_before_bloom() {
    use glfx_effects::bloom::Bloom;
    use glfx_effects::dof::{Dof, DofInput, DofSettings};
    with_gl(|ctx| {
        let size = (96u32, 64u32);
        let input = rgba32f(ctx, size, "spot", |x, y| {
            [if (x - 30.0).abs() < 2.0 && (y - 30.0).abs() < 2.0 { 2.0 } else { 0.05 }; 3]
        });
        let mut chain = Chain::new(ctx, size, TonemapSettings::FILMIC);
        // Chain::run clears the depth to the far plane: everything is at infinity, blurred by
        // a 50 mm f/1.4 lens focused at 0.5 m into circles about 10 px across.
        let lens = glfx_core::lens::ThinLens { f_number: 1.4, focus_distance: 0.5, ..Default::default() };
        let settings = DofSettings { lens, ..DofSettings::default() };
        chain.post.set_stage_settings(settings.clone()).unwrap();
        chain.post.set_features(PostFeatures::NONE.with::<Dof>().with::<Bloom>());
        let through_chain = chain.run(ctx, &input);
        let camera = camera();
        let blurred = float_target(ctx, size, TextureFormat::Rgba16f, "blurred");
        let mut dof = Dof::new(ctx, size, settings).unwrap();
        let frame = DofInput {
            color: &input,
            depth: SceneDepth::standard(chain.hdr.depth()),
            view_projection: camera.view_projection(),
        };
        dof.apply(&frame, &blurred).unwrap();
        chain.post.set_features(PostFeatures::NONE.with::<Bloom>());
        let by_hand = chain.run(ctx, blurred.color(0));
        let differ = differing(&through_chain, &by_hand);
        assert_eq!(differ, 0, "values that differ between the chain's depth of field and the one by hand");
        chain.post.set_features(PostFeatures::NONE.with::<Bloom>());
        let sharp = chain.run(ctx, &input);
        let spot = (30 * size.0 + 30) as usize * 4;
        assert!(
            sharp[spot] > through_chain[spot] + 0.01,
            "the spot was blurred: {} against {}",
            sharp[spot],
            through_chain[spot]
        );
    });
}
