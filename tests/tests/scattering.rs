//! Render tests of the light-scattering effect against a plain CPU implementation of the same
//! occlusion buffer, radial blur and composite (written here, independently of the module).

use glfx_core::camera::Camera;
use glfx_core::glam::{Vec2, Vec3};
use glfx_effects::common::sun::{sun_screen, SunScreen};
use glfx_effects::scattering::{Scattering, ScatteringSettings};
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::half::round_to_f16;
use glfx_tests::quad::target;
use glfx_tests::{assert_close, with_gl, Tolerance};

const SUN_COLOR: Vec3 = Vec3::new(4.0, 3.6, 2.8);

/// A camera at the origin looking down -Z with the sun up and to the right of the centre.
fn sun_for(w: u32, h: u32) -> SunScreen {
    let cam = Camera::looking_at(Vec3::ZERO, Vec3::NEG_Z, 60f32.to_radians(), w as f32 / h as f32, 0.1, 100.0);
    let to_sun = Vec3::new(0.15, 0.2, -1.0).normalize();
    let s = sun_screen(cam.view_projection(), cam.position, -to_sun);
    assert!(s.fade == 1.0 && s.uv.x > 0.55 && s.uv.y > 0.6, "{s:?}");
    s
}

/// Scene depth (bottom row first): sky (1.0) with a ground, two posts in front of the sun and a
/// round occluder, all at depth 0.5.
fn scene_depth(w: u32, h: u32) -> Vec<f32> {
    let mut d = vec![1.0f32; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let u = (x as f32 + 0.5) / w as f32;
            let v = (y as f32 + 0.5) / h as f32;
            let post = (0.55..0.58).contains(&u) || (0.63..0.65).contains(&u);
            let ball = (u - 0.4).powi(2) + (v - 0.68).powi(2) < 0.06f32.powi(2);
            if v < 0.3 || (post && v < 0.9) || ball {
                d[(y * w + x) as usize] = 0.5;
            }
        }
    }
    d
}

fn depth_texture(ctx: &Context, w: u32, h: u32, depth: &[f32]) -> Texture2D {
    let t = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Depth32f, "test-depth")).unwrap();
    t.upload_f32(0, depth);
    t
}

/// A smooth HDR input image (RGBA, alpha 1), already representable in fp16.
fn input_image(w: u32, h: u32) -> Vec<f32> {
    let mut px = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let (u, v) = (x as f32 / w as f32, y as f32 / h as f32);
            px.extend([0.2 + 0.3 * u, 0.1 + 0.5 * v, 0.05 + 0.2 * u * v, 1.0].map(round_to_f16));
        }
    }
    px
}

fn input_texture(ctx: &Context, w: u32, h: u32, px: &[f32]) -> Texture2D {
    let t = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba16f, "test-input")).unwrap();
    t.upload_f32(0, px);
    t
}

// ---- the CPU reference ----------------------------------------------------------------------

/// An RGB image, bottom row first.
struct Img {
    w: usize,
    h: usize,
    px: Vec<Vec3>,
}

impl Img {
    /// GL bilinear filtering with clamp-to-edge at texture coordinate `uv`.
    fn bilinear(&self, uv: Vec2) -> Vec3 {
        let x = uv.x * self.w as f32 - 0.5;
        let y = uv.y * self.h as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let at = |i: f32, j: f32| {
            let i = (i as i64).clamp(0, self.w as i64 - 1) as usize;
            let j = (j as i64).clamp(0, self.h as i64 - 1) as usize;
            self.px[j * self.w + i]
        };
        let bottom = at(x0, y0) * (1.0 - fx) + at(x0 + 1.0, y0) * fx;
        let top = at(x0, y0 + 1.0) * (1.0 - fx) + at(x0 + 1.0, y0 + 1.0) * fx;
        bottom * (1.0 - fy) + top * fy
    }
}

fn f16v(v: Vec3) -> Vec3 {
    Vec3::new(round_to_f16(v.x), round_to_f16(v.y), round_to_f16(v.z))
}

/// The occlusion buffer: each texel averages its d x d block of depth texels, lit (1) where the
/// depth is 1 (sky) and the texel centre is within `radius` radians of the sun; the lit
/// fraction in every channel.
fn cpu_occlusion(depth: &[f32], w: usize, h: usize, d: usize, sun: &SunScreen, radius: f32) -> Img {
    let (ow, oh) = (w.div_ceil(d), h.div_ceil(d));
    let inv = sun.uv_per_radian.inverse();
    let mut px = Vec::with_capacity(ow * oh);
    for y in 0..oh {
        for x in 0..ow {
            let mut lit = 0.0;
            for j in 0..d {
                for i in 0..d {
                    let (tx, ty) = ((x * d + i).min(w - 1), (y * d + j).min(h - 1));
                    let uv = Vec2::new((tx as f32 + 0.5) / w as f32, (ty as f32 + 0.5) / h as f32);
                    let ang = inv * (uv - sun.uv);
                    if depth[ty * w + tx] >= 1.0 && ang.dot(ang) <= radius * radius {
                        lit += 1.0;
                    }
                }
            }
            px.push(f16v(Vec3::splat(lit / (d * d) as f32)));
        }
    }
    Img { w: ow, h: oh, px }
}

/// Mitchell's radial blur, normalised by the sample count: sample i at uv - (i+½)·Δ,
/// Δ = (uv - sun)·density/N, weight decay^(100/N)^(i+½) · exposure · weight · 100/N · fade;
/// samples outside [0,1]² are black; the sum times the sun's `color`.
fn cpu_blur(occ: &Img, sun_uv: Vec2, s: &ScatteringSettings, fade: f32, color: Vec3) -> Img {
    let n = s.samples as usize;
    let step_decay = s.decay.powf(100.0 / n as f32);
    let scale = s.exposure * s.weight * 100.0 / n as f32 * fade;
    let mut px = Vec::with_capacity(occ.w * occ.h);
    for y in 0..occ.h {
        for x in 0..occ.w {
            let uv = Vec2::new((x as f32 + 0.5) / occ.w as f32, (y as f32 + 0.5) / occ.h as f32);
            let delta = (uv - sun_uv) * (s.density / n as f32);
            let (mut sum, mut wgt) = (Vec3::ZERO, step_decay.sqrt());
            for i in 0..n {
                let p = uv - (i as f32 + 0.5) * delta;
                if (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y) {
                    sum += occ.bilinear(p) * wgt;
                }
                wgt *= step_decay;
            }
            px.push(f16v(color * (sum * scale)));
        }
    }
    Img { w: occ.w, h: occ.h, px }
}

/// input + bilinear-upsampled rays, rounded to fp16, RGBA.
fn cpu_composite(input: &[f32], rays: &Img, w: usize, h: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(w * h * 4);
    for y in 0..h {
        for x in 0..w {
            let r = rays.bilinear(Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32));
            let i = (y * w + x) * 4;
            let c = f16v(Vec3::from_slice(&input[i..i + 3]) + r);
            out.extend([c.x, c.y, c.z, input[i + 3]]);
        }
    }
    out
}

// ---- helpers ----------------------------------------------------------------------------------

/// Renders the test scene with `settings` and returns `(output, input)` pixels.
fn render(ctx: &Context, w: u32, h: u32, settings: ScatteringSettings, sun: &SunScreen) -> (Vec<f32>, Vec<f32>) {
    let input_px = input_image(w, h);
    let input = input_texture(ctx, w, h, &input_px);
    let depth = depth_texture(ctx, w, h, &scene_depth(w, h));
    let out = target(ctx, w, h, TextureFormat::Rgba16f);
    let mut fx = Scattering::new(ctx, (w, h), settings).unwrap();
    fx.apply(&input, &depth, sun, SUN_COLOR, &out).unwrap();
    (out.read_rgba_f32(0), input_px)
}

/// Sum over pixels and RGB of output - input.
fn ray_energy(out: &[f32], input: &[f32]) -> f64 {
    out.chunks(4).zip(input.chunks(4)).map(|(o, i)| (0..3).map(|c| (o[c] - i[c]) as f64).sum::<f64>()).sum()
}

fn assert_finite_fp16(name: &str, px: &[f32]) {
    for (i, v) in px.iter().enumerate() {
        assert!(v.is_finite() && (0.0..=65504.0).contains(v), "{name}: value {v} at {i}");
    }
}

fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

// ---- tests -----------------------------------------------------------------------------------

/// The occlusion buffer equals the CPU one, texel by texel (only texels whose depth block
/// straddles the disk edge may differ, by rounding of the disk test: at most 2% of texels).
#[test]
fn occlusion_buffer_matches_cpu() {
    with_gl(|ctx| {
        let (w, h) = (128u32, 96u32);
        let sun = sun_for(w, h);
        for downsample in [2u32, 4] {
            let settings = ScatteringSettings { downsample, sun_radius: 0.12, ..Default::default() };
            let input = input_texture(ctx, w, h, &input_image(w, h));
            let depth_px = scene_depth(w, h);
            let depth = depth_texture(ctx, w, h, &depth_px);
            let out = target(ctx, w, h, TextureFormat::Rgba16f);
            let mut fx = Scattering::new(ctx, (w, h), settings.clone()).unwrap();
            fx.apply(&input, &depth, &sun, SUN_COLOR, &out).unwrap();
            let occ = fx.occlusion_texture().unwrap();
            let d = downsample as usize;
            let cpu = cpu_occlusion(&depth_px, w as usize, h as usize, d, &sun, 0.12);
            assert_eq!(occ.size(), (cpu.w as u32, cpu.h as u32));
            let expected: Vec<f32> = cpu.px.iter().flat_map(|c| [c.x, 0.0, 0.0, 1.0]).collect();
            let lit = cpu.px.iter().filter(|c| c.x > 0.0).count();
            assert!(lit > 20, "the sun disk covers {lit} texels");
            let tol = Tolerance { max_abs: 1e-3, max_fail_fraction: 0.02 };
            assert_close(
                &format!("scattering-occlusion-{downsample}"),
                &occ.read_rgba_f32(0),
                &expected,
                cpu.w as u32,
                cpu.h as u32,
                tol,
            );
        }
    });
}

/// The whole 512-sample GPU result (occlusion, blur, composite) equals the CPU implementation
/// within 0.3% of the brightest ray value per channel (2 to 3 fp16 ulps there), on every pixel.
#[test]
fn rays_512_samples_match_the_cpu_reference() {
    with_gl(|ctx| {
        let (w, h) = (128u32, 96u32);
        let sun = sun_for(w, h);
        let settings = ScatteringSettings { samples: 512, sun_radius: 0.12, ..Default::default() };
        let (out, input) = render(ctx, w, h, settings.clone(), &sun);
        let occ = cpu_occlusion(&scene_depth(w, h), w as usize, h as usize, 2, &sun, 0.12);
        let rays = cpu_blur(&occ, sun.uv, &settings, sun.fade, SUN_COLOR);
        let expected = cpu_composite(&input, &rays, w as usize, h as usize);
        let peak = rays.px.iter().map(|c| c.max_element()).fold(0.0, f32::max);
        assert!(peak > 0.5, "the rays are visible: peak {peak}");
        let tol = Tolerance { max_abs: 0.003 * peak, max_fail_fraction: 0.0 };
        let report = assert_close("scattering-512-vs-cpu", &out, &expected, w, h, tol);
        println!("512 samples vs CPU: max diff {} (peak {peak}), {} failing", report.max_diff, report.failing);
        assert_finite_fp16("scattering-512", &out);
    });
}

/// Brightness is normalised by the sample count: the total ray energy at N = 32 and N = 128
/// agree within 3%, and both within 3% of N = 512.
#[test]
fn brightness_does_not_change_with_the_sample_count() {
    with_gl(|ctx| {
        let (w, h) = (128u32, 96u32);
        let sun = sun_for(w, h);
        let energy = |n| {
            let (out, input) =
                render(ctx, w, h, ScatteringSettings { samples: n, sun_radius: 0.12, ..Default::default() }, &sun);
            ray_energy(&out, &input)
        };
        let (e32, e128, e512) = (energy(32), energy(128), energy(512));
        println!("ray energy: N=32 {e32:.2}, N=128 {e128:.2}, N=512 {e512:.2}");
        assert!(e512 > 100.0, "rays are visible: {e512}");
        assert!((e32 / e128 - 1.0).abs() < 0.03, "N=32 {e32} vs N=128 {e128}");
        assert!((e32 / e512 - 1.0).abs() < 0.03 && (e128 / e512 - 1.0).abs() < 0.03);
    });
}

/// Each preset's error against the 512-sample GPU reference (HIGH with 512 samples, at 1/2
/// resolution; the sun disk 0.12 rad so the posts cut shafts into it), relative to the
/// reference: mean absolute error over the mean ray value, and the 99th percentile and maximum
/// of the per-channel error over the brightest ray value. The figures are the ones in
/// docs/effects/scattering.md; the bounds here are ceilings a little above them (about 1.2-1.7x):
/// measured mean 7.18% / 0.420% / 0.103% / 0.029%, p99 6.70% / 0.205% / 0.046% / 0.013%, max
/// 16.3% / 0.41% / 0.11% / 0.05% (LOW / MEDIUM / HIGH / ULTRA).
#[test]
fn presets_error_against_the_512_sample_reference() {
    with_gl(|ctx| {
        let (w, h) = (256u32, 144u32);
        let sun = sun_for(w, h);
        let scene = |p: ScatteringSettings| ScatteringSettings { sun_radius: 0.12, ..p };
        let (reference, input) =
            render(ctx, w, h, scene(ScatteringSettings { samples: 512, ..ScatteringSettings::HIGH }), &sun);
        let rays: Vec<f32> =
            reference.chunks(4).zip(input.chunks(4)).flat_map(|(r, i)| (0..3).map(move |c| r[c] - i[c])).collect();
        let peak = rays.iter().copied().fold(0.0, f32::max);
        let mean_ray = rays.iter().sum::<f32>() / rays.len() as f32;
        assert!(peak > 1.0 && mean_ray > 0.01, "peak {peak} mean {mean_ray}");
        let mut previous = f32::INFINITY;
        // (name, preset, bounds on mean, p99 and max)
        for (name, preset, bound, p99_bound, max_bound) in [
            ("LOW", ScatteringSettings::LOW, 0.09, 0.08, 0.20),
            ("MEDIUM", ScatteringSettings::MEDIUM, 0.006, 0.003, 0.006),
            ("HIGH", ScatteringSettings::HIGH, 0.0015, 0.0007, 0.0015),
            ("ULTRA", ScatteringSettings::ULTRA, 0.0005, 0.0002, 0.0008),
        ] {
            let (out, _) = render(ctx, w, h, scene(preset), &sun);
            let mut errs: Vec<f32> = out
                .chunks(4)
                .zip(reference.chunks(4))
                .flat_map(|(o, r)| (0..3).map(move |c| (o[c] - r[c]).abs()))
                .collect();
            let mean = errs.iter().sum::<f32>() / errs.len() as f32 / mean_ray;
            errs.sort_by(f32::total_cmp);
            let p99 = errs[errs.len() * 99 / 100] / peak;
            let max = *errs.last().unwrap() / peak;
            println!(
                "{name}: mean |err| / mean ray {:.3}%, p99 {:.3}% and max {:.3}% of peak {peak:.3} (mean ray {mean_ray:.4})",
                100.0 * mean,
                100.0 * p99,
                100.0 * max
            );
            assert!(mean < bound, "{name}: mean relative error {mean} above {bound}");
            assert!(p99 < p99_bound, "{name}: p99 error {p99} of the peak above {p99_bound}");
            assert!(max < max_bound, "{name}: max error {max} of the peak above {max_bound}");
            assert!(mean <= previous * 1.05, "{name} is worse than the cheaper preset");
            previous = mean;
        }
    });
}

/// The rays scale with SunScreen::fade: half the fade, half the ray energy (within 1%).
#[test]
fn rays_scale_with_the_fade() {
    with_gl(|ctx| {
        let (w, h) = (96u32, 64u32);
        let sun = sun_for(w, h);
        let settings = ScatteringSettings { sun_radius: 0.12, ..Default::default() };
        let (full, input) = render(ctx, w, h, settings.clone(), &sun);
        let (half, _) = render(ctx, w, h, settings, &SunScreen { fade: 0.5, ..sun });
        let (ef, eh) = (ray_energy(&full, &input), ray_energy(&half, &input));
        assert!(ef > 10.0 && (eh / ef - 0.5).abs() < 0.01, "{eh} / {ef}");
    });
}

/// A sun off the screen (beyond the fade margin) or behind the camera adds nothing: the effect
/// is not visible and apply's copy gives output == input within 1e-6.
#[test]
fn off_screen_or_behind_adds_nothing() {
    with_gl(|ctx| {
        let (w, h) = (96u32, 64u32);
        let cam = Camera::looking_at(Vec3::ZERO, Vec3::NEG_Z, 60f32.to_radians(), 1.5, 0.1, 100.0);
        let behind = sun_screen(cam.view_projection(), cam.position, Vec3::new(0.1, -0.2, -1.0));
        let off = sun_screen(cam.view_projection(), cam.position, -Vec3::new(1.5, 0.2, -1.0));
        assert!(!behind.in_front && off.in_front && off.uv.x > 1.1);
        let settings = ScatteringSettings { sun_radius: 0.5, ..Default::default() };
        for (name, sun) in [("behind", behind), ("off-screen", off)] {
            let fx = Scattering::new(ctx, (w, h), settings.clone()).unwrap();
            assert!(!fx.is_visible(&sun), "{name}");
            let (out, input) = render(ctx, w, h, settings.clone(), &sun);
            let d = max_abs_diff(&out, &input);
            assert!(d <= 1e-6, "{name}: output differs from input by {d}");
        }
        // Disabled: the same copy.
        let sun = sun_for(w, h);
        let disabled = ScatteringSettings { enabled: false, ..Default::default() };
        assert!(!Scattering::new(ctx, (w, h), disabled.clone()).unwrap().is_visible(&sun));
        let (out, input) = render(ctx, w, h, disabled, &sun);
        assert!(max_abs_diff(&out, &input) <= 1e-6);
    });
}

/// Hostile input (NaN, ±Inf, negative and huge values) and a non-finite sun colour give a
/// finite output within [0, 65504].
#[test]
fn no_nan_or_inf_in_the_output() {
    with_gl(|ctx| {
        let (w, h) = (64u32, 48u32);
        let sun = sun_for(w, h);
        let specials = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -5.0, 65504.0, 1.0];
        let px: Vec<f32> = (0..w * h * 4).map(|i| specials[(i as usize * 7 / 3) % specials.len()]).collect();
        let input = input_texture(ctx, w, h, &px);
        let depth = depth_texture(ctx, w, h, &scene_depth(w, h));
        let out = target(ctx, w, h, TextureFormat::Rgba16f);
        let mut fx =
            Scattering::new(ctx, (w, h), ScatteringSettings { sun_intensity: 65504.0, ..Default::default() }).unwrap();
        for color in [Vec3::splat(f32::NAN), Vec3::splat(1e30), Vec3::new(f32::INFINITY, -1.0, 3.0)] {
            fx.apply(&input, &depth, &sun, color, &out).unwrap();
            assert_finite_fp16("scattering-hostile", &out.read_rgba_f32(0));
        }
    });
}

/// A zero size frees the buffers and apply only copies; resizing back works; bad settings are
/// errors, never panics.
#[test]
fn zero_size_and_bad_settings() {
    with_gl(|ctx| {
        let (w, h) = (32u32, 32u32);
        let sun = sun_for(w, h);
        let mut fx = Scattering::new(ctx, (0, 0), ScatteringSettings::default()).unwrap();
        assert!(fx.occlusion_texture().is_none() && !fx.is_visible(&sun));
        let input_px = input_image(w, h);
        let input = input_texture(ctx, w, h, &input_px);
        let depth = depth_texture(ctx, w, h, &scene_depth(w, h));
        let out: Framebuffer = target(ctx, w, h, TextureFormat::Rgba16f);
        fx.apply(&input, &depth, &sun, SUN_COLOR, &out).unwrap();
        assert!(max_abs_diff(&out.read_rgba_f32(0), &input_px) <= 1e-6);
        fx.resize((0, 7)).unwrap();
        fx.resize((w, h)).unwrap();
        assert!(fx.is_visible(&sun));
        fx.set_settings(ScatteringSettings { downsample: 4, ..Default::default() }).unwrap();
        assert_eq!(fx.occlusion_texture().unwrap().size(), (8, 8));
        fx.apply(&input, &depth, &sun, SUN_COLOR, &out).unwrap();
        assert!(fx.set_settings(ScatteringSettings { samples: 0, ..Default::default() }).is_err());
        assert!(Scattering::new(ctx, (w, h), ScatteringSettings { density: 2.0, ..Default::default() }).is_err());
        assert_eq!(fx.settings().downsample, 4);
    });
}

/// Cost at 1280x720 of each preset (glFinish + wall clock; median and minimum of 15 runs),
/// printed for the docs. Run with
/// `cargo test -p glfx-tests --test scattering -- --ignored --nocapture`.
#[test]
#[ignore]
fn cost_at_1280x720() {
    with_gl(|ctx| {
        let (w, h) = (1280u32, 720u32);
        println!("renderer: {}", ctx.info().renderer);
        let sun = sun_for(w, h);
        let input = input_texture(ctx, w, h, &input_image(w, h));
        let depth = depth_texture(ctx, w, h, &scene_depth(w, h));
        let out = target(ctx, w, h, TextureFormat::Rgba16f);
        for (name, preset) in ScatteringSettings::PRESETS {
            let mut fx = Scattering::new(ctx, (w, h), preset).unwrap();
            fx.apply(&input, &depth, &sun, SUN_COLOR, &out).unwrap();
            let (median, min) = glfx_tests::time_ms(15, || fx.apply(&input, &depth, &sun, SUN_COLOR, &out).unwrap());
            println!("{name}: median {median:.2} ms, min {min:.2} ms");
        }
        let mut fx = Scattering::new(ctx, (w, h), ScatteringSettings::default()).unwrap();
        let (median, min) =
            glfx_tests::time_ms(15, || fx.apply(&input, &depth, &SunScreen::HIDDEN, SUN_COLOR, &out).unwrap());
        println!("hidden (copy only): median {median:.2} ms, min {min:.2} ms");
    });
}
