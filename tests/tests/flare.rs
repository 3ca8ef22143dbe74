//! Render tests of the lens flare: occlusion-query visibility (clear, walled, half covered, off
//! screen), ghost placement on the light–centre line, fp16 safety and the zero size.
//!
//! The tests read query results synchronously with `Flare::finish_queries` (glFinish + poll);
//! the real path only polls `GL_QUERY_RESULT_AVAILABLE`.

use glfx_core::glam::{Mat2, Vec2, Vec3};
use glfx_effects::common::sun::{screen_fade, SunScreen};
use glfx_effects::flare::layout::{GHOSTS, HALO, STARBURST};
use glfx_effects::flare::{Flare, FlareSettings};
use glfx_gl::{gl, Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::half::round_to_f16;
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 240;
const H: u32 = 160;
/// The light at pixel (180, 112) exactly (a pixel corner), NDC (0.5, 0.4).
const SUN_UV: Vec2 = Vec2::new(0.75, 0.7);
const SUN_COLOR: Vec3 = Vec3::new(8.0, 7.5, 7.0);

fn sun_at(uv: Vec2) -> SunScreen {
    SunScreen {
        uv,
        ndc: (uv * 2.0 - Vec2::ONE).extend(1.0),
        in_front: true,
        fade: screen_fade(uv),
        uv_per_radian: Mat2::IDENTITY,
    }
}

/// The scene framebuffer: an HDR colour target and a Depth24 depth cleared to 1 (sky).
fn scene_fb(ctx: &Context) -> Framebuffer {
    let color = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba16f, "scene-color")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Depth24, "scene-depth")).unwrap();
    let fb = Framebuffer::new(ctx, vec![color], Some(depth), "scene").unwrap();
    fb.clear([0.0; 4]);
    fb
}

/// Writes depth 0.5 (a wall) into the pixel rectangle `x0..x1, y0..y1` of `fb`.
fn wall(fb: &Framebuffer, x0: i32, y0: i32, x1: i32, y1: i32) {
    fb.bind();
    unsafe {
        gl::Enable(gl::SCISSOR_TEST);
        gl::Scissor(x0, y0, x1 - x0, y1 - y0);
        gl::DepthMask(gl::TRUE);
        gl::ClearDepth(0.5);
        gl::Clear(gl::DEPTH_BUFFER_BIT);
        gl::ClearDepth(1.0);
        gl::Disable(gl::SCISSOR_TEST);
    }
}

fn input_image() -> Vec<f32> {
    (0..W * H)
        .flat_map(|i| {
            let (x, y) = ((i % W) as f32 / W as f32, (i / W) as f32 / H as f32);
            [0.1 + 0.2 * x, 0.05 + 0.1 * y, 0.2 * x * y, 1.0].map(round_to_f16)
        })
        .collect()
}

fn input_texture(ctx: &Context, px: &[f32]) -> Texture2D {
    let t = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba16f, "flare-input")).unwrap();
    t.upload_f32(0, px);
    t
}

/// Queries visibility against `scene` (synchronously) and renders the flare over `input`.
fn render(ctx: &Context, flare: &mut Flare, scene: &Framebuffer, input: &Texture2D, sun: &SunScreen) -> Vec<f32> {
    flare.query_visibility(scene, sun);
    flare.finish_queries();
    let out = target(ctx, W, H, TextureFormat::Rgba16f);
    flare.apply(input, sun, SUN_COLOR, &out).unwrap();
    out.read_rgba_f32(0)
}

/// Per pixel, the summed RGB of `a - b`.
fn added(a: &[f32], b: &[f32]) -> Vec<f64> {
    a.chunks(4).zip(b.chunks(4)).map(|(p, q)| (0..3).map(|c| (p[c] - q[c]) as f64).sum()).collect()
}

/// Energy and energy-weighted centroid (pixel units, pixel centres at +0.5) of a per-pixel map.
fn centroid(e: &[f64]) -> (f64, Vec2) {
    let (mut sum, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for (i, v) in e.iter().enumerate() {
        let (x, y) = ((i as u32 % W) as f64 + 0.5, (i as u32 / W) as f64 + 0.5);
        sum += v;
        sx += v * x;
        sy += v * y;
    }
    (sum, Vec2::new((sx / sum) as f32, (sy / sum) as f32))
}

fn ndc_to_px(p: Vec2) -> Vec2 {
    (p * 0.5 + Vec2::splat(0.5)) * Vec2::new(W as f32, H as f32)
}

fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

/// A clear sky gives visibility 1 and a visible flare; a wall over the query square gives
/// visibility 0 and an output equal to the input within 1e-6 (zero flare energy).
#[test]
fn a_wall_in_front_of_the_sun_leaves_no_flare() {
    with_gl(|ctx| {
        let sun = sun_at(SUN_UV);
        let input_px = input_image();
        let input = input_texture(ctx, &input_px);
        let mut flare = Flare::new(ctx, (W, H), FlareSettings::default()).unwrap();
        let scene = scene_fb(ctx);
        let clear = render(ctx, &mut flare, &scene, &input, &sun);
        assert_eq!(flare.visibility(), 1.0);
        let energy: f64 = added(&clear, &input_px).iter().sum();
        assert!(energy > 50.0, "flare energy {energy}");
        wall(&scene, 150, 90, 210, 140);
        let walled = render(ctx, &mut flare, &scene, &input, &sun);
        assert_eq!(flare.visibility(), 0.0);
        assert!(!flare.is_visible(&sun));
        let d = max_abs_diff(&walled, &input_px);
        assert!(d <= 1e-6, "a hidden sun still adds {d}");
    });
}

/// A wall over the left half of the 16x16 query square: visibility 0.5 ± 0.05, and the flare's
/// energy half the unoccluded one ± 10%.
#[test]
fn a_half_covered_sun_gives_half_the_flare() {
    with_gl(|ctx| {
        let sun = sun_at(SUN_UV);
        let input_px = input_image();
        let input = input_texture(ctx, &input_px);
        let mut flare = Flare::new(ctx, (W, H), FlareSettings::default()).unwrap();
        let scene = scene_fb(ctx);
        let full: f64 = added(&render(ctx, &mut flare, &scene, &input, &sun), &input_px).iter().sum();
        wall(&scene, 0, 0, 180, H as i32);
        let half: f64 = added(&render(ctx, &mut flare, &scene, &input, &sun), &input_px).iter().sum();
        let v = flare.visibility();
        println!("half covered: visibility {v}, flare energy {half:.2} of {full:.2} ({:.4})", half / full);
        assert!((v - 0.5).abs() <= 0.05, "visibility {v}");
        assert!((half / full - 0.5).abs() <= 0.05, "energy {half} of {full}");
    });
}

/// Largest perpendicular distance, in pixels, of a sprite's centroid from the L–O line. Measured
/// 0.121 px (ghost 2, the faintest); the other sprites are ≤ 0.042 px and all of them together
/// 0.000 px. Moving every sprite 0.4 px up (0.35 px across the line) fails it; the old bound,
/// 0.75 px, let that pass.
const MAX_PERPENDICULAR_PX: f32 = 0.25;

/// Each sprite, isolated as the difference of renders with and without it, is a blob whose
/// energy-weighted centroid lies on the L–O line (perpendicular distance ≤
/// [`MAX_PERPENDICULAR_PX`]) at its `t` (± 0.02, about 1.5 px here) and within 1 px of its
/// predicted centre; all sprites together have their centroid as close to the line.
#[test]
fn ghosts_lie_on_the_light_centre_line() {
    with_gl(|ctx| {
        let sun = sun_at(SUN_UV);
        let input_px = vec![0.0f32; (W * H * 4) as usize];
        let input = input_texture(ctx, &input_px);
        let scene = scene_fb(ctx);
        let l = ndc_to_px(SUN_UV * 2.0 - Vec2::ONE);
        let o = Vec2::new(W as f32, H as f32) * 0.5;
        let dir = (o - l).normalize();
        let check = |name: &str, e: &[f64], t: f32| {
            let (energy, c) = centroid(e);
            assert!(energy > 1.0, "{name}: energy {energy}");
            let perp = (c - l).perp_dot(dir).abs();
            let along = (c - l).dot(o - l) / (o - l).length_squared();
            let expected = l + t * (o - l);
            println!("{name}: energy {energy:.1}, centroid {c:?} (expected {expected:?}), perpendicular {perp:.3} px, t {along:.4} (expected {t})");
            assert!(perp <= MAX_PERPENDICULAR_PX, "{name}: {perp} px off the line (bound {MAX_PERPENDICULAR_PX})");
            assert!((along - t).abs() <= 0.02, "{name}: at t = {along}, expected {t}");
            assert!((c - expected).length() <= 1.0, "{name}: centroid {c:?}, expected {expected:?}");
        };
        let settings = |k: u32, halo: bool, starburst: bool| FlareSettings {
            ghost_count: k,
            halo,
            starburst,
            ..Default::default()
        };
        let mut prev = input_px.clone();
        for (k, g) in GHOSTS.iter().enumerate() {
            let mut flare = Flare::new(ctx, (W, H), settings(k as u32 + 1, false, false)).unwrap();
            let out = render(ctx, &mut flare, &scene, &input, &sun);
            check(&format!("ghost {k}"), &added(&out, &prev), g.t);
            prev = out;
        }
        let mut flare = Flare::new(ctx, (W, H), settings(8, true, false)).unwrap();
        let with_halo = render(ctx, &mut flare, &scene, &input, &sun);
        check("halo", &added(&with_halo, &prev), HALO.t);
        flare.set_settings(settings(8, true, true)).unwrap();
        let all = render(ctx, &mut flare, &scene, &input, &sun);
        check("starburst", &added(&all, &with_halo), STARBURST.t);
        let (_, c) = centroid(&added(&all, &input_px));
        let perp = (c - l).perp_dot(dir).abs();
        println!("all sprites: centroid {c:?}, perpendicular {perp:.3} px");
        assert!(perp <= MAX_PERPENDICULAR_PX, "all sprites' centroid {c:?} is {perp} px off the line");
        assert!(all.iter().all(|v| v.is_finite()));
    });
}

/// A sun behind the camera or off the screen issues no query and has visibility 0 at once, even
/// right after a visible frame; apply then copies.
#[test]
fn off_screen_or_behind_issues_no_query() {
    with_gl(|ctx| {
        let input_px = input_image();
        let input = input_texture(ctx, &input_px);
        let scene = scene_fb(ctx);
        let mut flare = Flare::new(ctx, (W, H), FlareSettings::default()).unwrap();
        for hidden in [SunScreen::HIDDEN, sun_at(Vec2::new(1.3, 0.5)), SunScreen { in_front: false, ..sun_at(SUN_UV) }]
        {
            render(ctx, &mut flare, &scene, &input, &sun_at(SUN_UV));
            assert_eq!(flare.visibility(), 1.0);
            flare.query_visibility(&scene, &sun_at(SUN_UV)); // in flight when the sun leaves
            flare.query_visibility(&scene, &hidden);
            assert_eq!(flare.visibility(), 0.0, "{hidden:?}");
            let before = flare.queries_in_flight();
            flare.query_visibility(&scene, &hidden);
            assert!(flare.queries_in_flight() <= before, "a hidden sun issued a query");
            flare.finish_queries();
            assert_eq!(flare.visibility(), 0.0, "a stale query result came back");
            let out = target(ctx, W, H, TextureFormat::Rgba16f);
            flare.apply(&input, &hidden, SUN_COLOR, &out).unwrap();
            assert!(max_abs_diff(&out.read_rgba_f32(0), &input_px) <= 1e-6);
        }
    });
}

/// The real path never waits: frames issue into a ring of 4 query pairs (a full ring issues
/// nothing), and results land later through polling.
#[test]
fn queries_are_polled_over_a_ring() {
    with_gl(|ctx| {
        let scene = scene_fb(ctx);
        let sun = sun_at(SUN_UV);
        let mut flare = Flare::new(ctx, (W, H), FlareSettings::default()).unwrap();
        assert_eq!(flare.visibility(), 0.0);
        for _ in 0..12 {
            flare.query_visibility(&scene, &sun);
            assert!(flare.queries_in_flight() <= 4);
            let v = flare.visibility();
            assert!(v == 0.0 || v == 1.0, "{v}");
        }
        unsafe { gl::Finish() };
        flare.query_visibility(&scene, &sun); // polls the landed results first
        assert_eq!(flare.visibility(), 1.0);
        assert!(flare.queries_in_flight() <= 1);
    });
}

/// Hostile input (NaN, ±Inf, 65504) and an enormous sun colour: the output is finite and within
/// [0, 65504].
#[test]
fn no_nan_or_overflow() {
    with_gl(|ctx| {
        let specials = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 65504.0, -2.0, 1.0];
        let px: Vec<f32> = (0..W * H * 4).map(|i| specials[(i as usize * 5 / 3) % specials.len()]).collect();
        let input = input_texture(ctx, &px);
        let scene = scene_fb(ctx);
        let sun = sun_at(SUN_UV);
        let mut flare = Flare::new(ctx, (W, H), FlareSettings { intensity: 16.0, ..FlareSettings::ULTRA }).unwrap();
        flare.query_visibility(&scene, &sun);
        flare.finish_queries();
        let out = target(ctx, W, H, TextureFormat::Rgba16f);
        for color in [Vec3::splat(1e30), Vec3::splat(f32::NAN), Vec3::new(f32::INFINITY, 1.0, -1.0)] {
            flare.apply(&input, &sun, color, &out).unwrap();
            for v in out.read_rgba_f32(0) {
                assert!(v.is_finite() && (0.0..=65504.0).contains(&v), "{v}");
            }
        }
    });
}

/// A zero size makes apply a copy; bad settings are errors.
#[test]
fn zero_size_and_bad_settings() {
    with_gl(|ctx| {
        let input_px = input_image();
        let input = input_texture(ctx, &input_px);
        let scene = scene_fb(ctx);
        let sun = sun_at(SUN_UV);
        let mut flare = Flare::new(ctx, (0, 0), FlareSettings::default()).unwrap();
        flare.query_visibility(&scene, &sun);
        flare.finish_queries();
        assert!(!flare.is_visible(&sun));
        let out = target(ctx, W, H, TextureFormat::Rgba16f);
        flare.apply(&input, &sun, SUN_COLOR, &out).unwrap();
        assert!(max_abs_diff(&out.read_rgba_f32(0), &input_px) <= 1e-6);
        flare.resize((W, 0)).unwrap();
        flare.resize((W, H)).unwrap();
        assert!(flare.is_visible(&sun));
        assert!(flare.set_settings(FlareSettings { ghost_count: 99, ..Default::default() }).is_err());
        assert!(Flare::new(ctx, (W, H), FlareSettings { scale: 0.0, ..Default::default() }).is_err());
    });
}

/// Cost at 1280x720 of each preset: the query plus apply (glFinish + wall clock; median and
/// minimum of 20 runs), printed for the docs.
/// `cargo test -p glfx-tests --test flare -- --ignored --nocapture`.
#[test]
#[ignore]
fn cost_at_1280x720() {
    with_gl(|ctx| {
        let (w, h) = (1280u32, 720u32);
        println!("renderer: {}", ctx.info().renderer);
        let color = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba16f, "scene-color")).unwrap();
        let depth = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Depth24, "scene-depth")).unwrap();
        let scene = Framebuffer::new(ctx, vec![color], Some(depth), "scene").unwrap();
        scene.clear([0.1, 0.2, 0.3, 1.0]);
        let out = target(ctx, w, h, TextureFormat::Rgba16f);
        let sun = sun_at(SUN_UV);
        let time = |flare: &mut Flare, sun: &SunScreen| {
            glfx_tests::time_ms(20, || {
                flare.query_visibility(&scene, sun);
                flare.apply(scene.color(0), sun, SUN_COLOR, &out).unwrap();
            })
        };
        for (name, preset) in FlareSettings::PRESETS {
            let mut flare = Flare::new(ctx, (w, h), preset).unwrap();
            flare.query_visibility(&scene, &sun);
            flare.finish_queries();
            let (median, min) = time(&mut flare, &sun);
            println!("{name}: median {median:.2} ms, min {min:.2} ms (visibility {})", flare.visibility());
        }
        let mut flare = Flare::new(ctx, (w, h), FlareSettings::default()).unwrap();
        let (median, min) = time(&mut flare, &SunScreen::HIDDEN);
        println!("hidden (copy only): median {median:.2} ms, min {min:.2} ms");
    });
}
