//! Motion blur against an accumulation: the truth is the average of 64 glfx renders at
//! stratified instants over the shutter interval, with the camera and the spinning cube moved to
//! each instant (Haeberli and Akeley's accumulation buffer). The stage sees the frame at the
//! shutter's centre, its depth, the previous frame's camera and the cube's motion vectors. Two
//! views: a spinning cube seen from a still camera, and a camera pan over still objects. Then
//! McGuire's rule that a still object in front of a moving one stays sharp, and the extremes
//! (no motion, one pixel, a whole screen a frame, the fp16 maximum, NaN, 1×1).

use glam::{Mat4, Quat, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::motion::{MotionCameras, MotionVectors};
use glfx_effects::motion_blur::{MotionBlur, MotionBlurInput, MotionBlurSettings};
use glfx_effects::post::SceneDepth;
use glfx_gl::{Context, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::accumulate::{relative_error, strip, LitFrames};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 160;
const H: u32 = 90;
/// The truth's sub-frames.
const N: usize = 64;
/// The cube's item index in [`scene`].
const CUBE: usize = 1;
/// The still pillar's item index, in front of the cube.
const PILLAR: usize = 2;

/// A view: the cube's spin and the camera's sideways motion, per frame.
#[derive(Clone, Copy)]
struct Motion {
    spin: f32,
    pan: f32,
}

const SPIN: Motion = Motion { spin: 0.35, pan: 0.0 };
const PAN: Motion = Motion { spin: 0.0, pan: 0.12 };

fn material(s: &mut Scene, albedo: Vec3) -> glfx_core::MaterialId {
    s.add_material(Material { albedo, roughness: 0.6, ..Material::default() })
}

/// Ground, the cube (spinning about y) and a pillar in front of its left side, boxes behind;
/// at time `t` frames.
fn scene(m: Motion, t: f32) -> Scene {
    let eye = Vec3::new(m.pan * t, 1.2, 3.2);
    let camera =
        Camera::looking_at(eye, eye + Vec3::new(0.0, -0.25, -3.2), 40f32.to_radians(), W as f32 / H as f32, 0.1, 50.0);
    let mut s = Scene::new(camera);
    let (plane, cube) = (s.add_mesh(primitives::plane(20.0, 20.0, 1, 1.0)), s.add_mesh(primitives::cube(1.0)));
    let grey = material(&mut s, Vec3::splat(0.5));
    s.add_draw(plane, grey, Mat4::IDENTITY);
    let orange = material(&mut s, Vec3::new(0.9, 0.4, 0.1));
    let spin = Mat4::from_rotation_translation(Quat::from_rotation_y(0.3 + m.spin * t), Vec3::new(0.0, 0.6, 0.0));
    s.add_draw(cube, orange, spin);
    let blue = material(&mut s, Vec3::new(0.1, 0.2, 0.8));
    s.add_draw(
        cube,
        blue,
        Mat4::from_scale_rotation_translation(Vec3::new(0.2, 1.6, 0.2), Quat::IDENTITY, Vec3::new(-0.35, 0.8, 1.1)),
    );
    for (i, x) in [-2.0f32, -0.8, 0.7, 2.1].into_iter().enumerate() {
        let c = material(&mut s, Vec3::new(0.2 + 0.2 * i as f32, 0.8 - 0.15 * i as f32, 0.3));
        s.add_draw(
            cube,
            c,
            Mat4::from_scale_rotation_translation(Vec3::new(0.6, 1.2, 0.6), Quat::IDENTITY, Vec3::new(x, 0.6, -2.5)),
        );
    }
    s.sun = Some(Sun::new(Vec3::new(-0.4, -1.0, -0.5).normalize(), Vec3::ONE, 3.0));
    s.ambient = Vec3::splat(0.15);
    s
}

/// The average of `n` renders at stratified instants over a `shutter` (a fraction of the frame)
/// centred on time 0.
fn truth(r: &mut LitFrames, m: Motion, shutter: f32, n: usize) -> Vec<Vec3> {
    let scenes: Vec<Scene> = (0..n).map(|i| scene(m, ((i as f32 + 0.5) / n as f32 - 0.5) * shutter)).collect();
    r.average(scenes.iter().map(|s| (s, s.camera)))
}

/// The frame at time 0 and the stage's result on it, with the previous frame at time -1.
fn blurred(ctx: &Context, r: &mut LitFrames, m: Motion, settings: &MotionBlurSettings) -> (Vec<Vec3>, Vec<Vec3>) {
    let (now, before) = (scene(m, 0.0), scene(m, -1.0));
    let sharp = r.render(&now, &now.camera);
    let depth = r.fb.depth().unwrap();
    let mut vectors = MotionVectors::new(ctx, (W, H)).unwrap();
    let cameras = MotionCameras {
        jittered: now.camera.view_projection(),
        current: now.camera.view_projection(),
        previous: before.camera.view_projection(),
    };
    let moved = if m.spin != 0.0 { vec![(CUBE, before.items[CUBE].transform)] } else { vec![] };
    let motion = vectors.render(&r.gpu, depth, &cameras, &moved).unwrap();
    let out = target(ctx, W, H, TextureFormat::Rgba32f);
    let mut mb = MotionBlur::new(ctx, (W, H), settings.clone()).unwrap();
    let input = MotionBlurInput {
        color: r.fb.color(0),
        depth: SceneDepth::standard(depth),
        motion,
        view_projection: now.camera.view_projection(),
        jitter: glam::Vec2::ZERO,
        previous: Some(before.camera.view_projection()),
    };
    mb.apply(&input, &out).unwrap();
    (sharp, out.read_rgba_f32(0).chunks(4).map(|c| Vec3::new(c[0], c[1], c[2])).collect())
}

const PRESETS: [(&str, MotionBlurSettings); 4] = [
    ("low", MotionBlurSettings::LOW),
    ("medium", MotionBlurSettings::MEDIUM),
    ("high", MotionBlurSettings::HIGH),
    ("ultra", MotionBlurSettings::ULTRA),
];

#[test]
fn motion_blur_is_near_the_accumulated_shutter() {
    with_gl(|ctx| {
        // Per view: the largest error allowed on the moving pixels at low, medium, high, ultra.
        for (name, m, bounds) in
            [("spinning cube", SPIN, [0.15f32, 0.14, 0.14, 0.14]), ("camera pan", PAN, [0.125, 0.11, 0.10, 0.10])]
        {
            let mut r = LitFrames::new(ctx, &scene(m, 0.0), W, H);
            // A 360° shutter: the blur spans the whole motion from one frame to the next.
            let settings = |s: &MotionBlurSettings| MotionBlurSettings { shutter_angle: 360.0, ..s.clone() };
            let coarse = truth(&mut r, m, 1.0, N / 2);
            let truth = truth(&mut r, m, 1.0, N);
            let (sharp, _) = blurred(ctx, &mut r, m, &settings(&MotionBlurSettings::HIGH));
            let all: Vec<usize> = (0..(W * H) as usize).collect();
            // Where the motion shows: the truth differs from the still frame.
            let moving: Vec<usize> =
                all.iter().copied().filter(|&i| (truth[i] - sharp[i]).abs().max_element() > 0.02).collect();
            let (none_all, none_moving) =
                (relative_error(&sharp, &truth, &all), relative_error(&sharp, &truth, &moving));
            println!(
                "{name}: {} moving pixels; the truth's own convergence (32 vs 64 renders) {:.4} / {:.4}; no blur {none_all:.4} / {none_moving:.4}",
                moving.len(),
                relative_error(&coarse, &truth, &all),
                relative_error(&coarse, &truth, &moving),
            );
            assert!(relative_error(&coarse, &truth, &moving) < 0.02);
            for ((preset, s), bound) in PRESETS.iter().zip(bounds) {
                let (_, got) = blurred(ctx, &mut r, m, &settings(s));
                let (e_all, e_moving) = (relative_error(&got, &truth, &all), relative_error(&got, &truth, &moving));
                println!("  {preset}: all {e_all:.4}, moving {e_moving:.4}");
                assert!(
                    e_moving < bound && e_all < none_all,
                    "{name} {preset}: {e_moving} (bound {bound}), all {e_all}"
                );
                if *preset == "high" {
                    let file = format!("motion-blur-{}.png", name.replace(' ', "-"));
                    strip(&[&sharp, &got, &truth], W, H, &glfx_tests::output_dir().join(file));
                }
            }
        }
    });
}

#[test]
fn a_still_pillar_in_front_of_the_spinning_cube_stays_sharp() {
    with_gl(|ctx| {
        let mut r = LitFrames::new(ctx, &scene(SPIN, 0.0), W, H);
        // The pillar's pixels: where the scene with the pillar alone has it.
        let mut alone = scene(SPIN, 0.0);
        alone.items = vec![alone.items[PILLAR]];
        let mut solo = LitFrames::new(ctx, &alone, W, H);
        let pillar: Vec<bool> = solo.render(&alone, &alone.camera).iter().map(|c| c.max_element() > 0.0).collect();
        let (sharp, got) =
            blurred(ctx, &mut r, SPIN, &MotionBlurSettings { shutter_angle: 360.0, ..MotionBlurSettings::HIGH });
        let on: Vec<usize> = (0..pillar.len()).filter(|&i| pillar[i]).collect();
        let changed = on
            .iter()
            .filter(|&&i| (got[i] - sharp[i]).abs().max_element() > 1e-6 * sharp[i].max_element().max(1.0))
            .count();
        // The cube behind it does blur: next to the pillar's right edge, over the cube.
        let moved = (0..got.len()).filter(|&i| !pillar[i] && (got[i] - sharp[i]).abs().max_element() > 0.02).count();
        println!("pillar: {} pixels, {changed} changed; {moved} pixels elsewhere blurred", on.len());
        assert!(on.len() > 500 && changed == 0, "{changed} of {} pillar pixels changed", on.len());
        assert!(moved > 100, "{moved}");
    });
}

/// An `n`² synthetic frame: `colour(i)` at pixel `i`, depth 0.5, and an object motion of `uv`
/// everywhere (or none); the stage's result.
fn synthetic(
    ctx: &Context,
    n: u32,
    colour: impl Fn(usize) -> [f32; 4],
    uv: Option<[f32; 2]>,
    s: &MotionBlurSettings,
) -> Vec<[f32; 4]> {
    let c = Texture2D::new(ctx, &TextureDesc::target(n, n, TextureFormat::Rgba32f, "mb-colour")).unwrap();
    c.upload_f32(0, &(0..(n * n) as usize).flat_map(&colour).collect::<Vec<f32>>());
    let z = Texture2D::new(ctx, &TextureDesc::target(n, n, TextureFormat::Depth32f, "mb-depth")).unwrap();
    z.upload_f32(0, &vec![0.5; (n * n) as usize]);
    let m = Texture2D::new(ctx, &TextureDesc::target(n, n, TextureFormat::Rgba32f, "mb-motion")).unwrap();
    if let Some([u, v]) = uv {
        m.upload_f32(0, &(0..n * n).flat_map(|_| [u, v, 0.0, 1.0]).collect::<Vec<f32>>());
    }
    let camera = Camera::looking_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 1.0, 1.0, 0.1, 50.0);
    let out = target(ctx, n, n, TextureFormat::Rgba32f);
    let mut mb = MotionBlur::new(ctx, (n, n), s.clone()).unwrap();
    let vp = camera.view_projection();
    let input = MotionBlurInput {
        color: &c,
        depth: SceneDepth::standard(&z),
        motion: uv.map(|_| &m),
        view_projection: vp,
        jitter: glam::Vec2::ZERO,
        previous: Some(vp),
    };
    mb.apply(&input, &out).unwrap();
    out.read_rgba_f32(0).chunks(4).map(|v| [v[0], v[1], v[2], v[3]]).collect()
}

#[test]
fn no_motion_one_pixel_a_whole_screen_fp16_max_nan_and_one_pixel_frames_stay_finite() {
    with_gl(|ctx| {
        let h = MotionBlurSettings::HIGH;
        let ramp = |i: usize| [(i % 32) as f32 / 8.0, (i / 32) as f32 / 16.0, 0.5, 1.0];
        let same = |a: &[[f32; 4]]| (0..a.len()).all(|i| a[i] == ramp(i));
        // No motion at all, and a motion texture of zeros: the colour as it was, bit for bit.
        assert!(same(&synthetic(ctx, 32, ramp, None, &h)), "no motion");
        assert!(same(&synthetic(ctx, 32, ramp, Some([0.0, 0.0]), &h)), "zero motion vectors");
        assert!(
            same(&synthetic(ctx, 32, ramp, Some([0.3, 0.0]), &MotionBlurSettings { shutter_angle: 0.0, ..h.clone() })),
            "shutter 0"
        );
        // One pixel a frame: a little blur along x, none along y.
        let one = synthetic(ctx, 32, ramp, Some([-1.0 / 32.0, 0.0]), &h);
        let off = (0..one.len()).map(|i| (one[i][0] - ramp(i)[0]).abs()).fold(0.0f32, f32::max);
        assert!(off < 0.2 && (0..one.len()).all(|i| (one[i][1] - ramp(i)[1]).abs() < 1e-5), "one pixel: {off}");
        // A whole screen a frame, on a flat colour: shortened to the tile's reach, and renormalised
        // (no dark or black block).
        for uv in [[1.0, 0.0], [-1.0, 1.0], [100.0, -3.0]] {
            let flat = synthetic(ctx, 32, |_| [2.0, 1.0, 0.5, 1.0], Some(uv), &h);
            let worst = flat.iter().map(|c| (c[0] - 2.0).abs().max((c[1] - 1.0).abs())).fold(0.0f32, f32::max);
            assert!(worst < 1e-4, "{uv:?}: {worst}");
        }
        // Across a step along x, ten screens a frame blur no farther than max_blur_px (16 px)
        // either side of it: pixels 18 px or more away keep their value.
        let step = |i: usize| if i % 96 < 48 { [1.0, 0.0, 0.0, 1.0] } else { [0.0, 0.0, 0.0, 1.0] };
        let across = synthetic(ctx, 96, step, Some([10.0, 0.0]), &h);
        let far = |i: &usize| (i % 96).abs_diff(48) >= 18;
        let reach = (0..across.len()).filter(far).map(|i| (across[i][0] - step(i)[0]).abs()).fold(0.0f32, f32::max);
        assert!(reach < 1e-6, "a pixel 18 px from the step moved by {reach}");
        // The fp16 maximum, and NaN and Inf pixels among ordinary ones.
        let max = synthetic(ctx, 32, |_| [65504.0; 4], Some([0.3, 0.1]), &h);
        assert!(max.iter().all(|c| c[..3].iter().all(|v| v.is_finite() && *v <= 65504.0 && *v > 60000.0)));
        let bad = [f32::NAN, f32::INFINITY, -f32::INFINITY, 1.0];
        let mixed = synthetic(ctx, 32, |i| [bad[i % 4], 1.0, bad[(i / 3) % 4], 1.0], Some([0.2, 0.0]), &h);
        assert!(mixed.iter().all(|c| c[..3].iter().all(|v| v.is_finite() && *v >= 0.0)), "NaN/Inf");
        // A 1×1 frame.
        let tiny = synthetic(ctx, 1, |_| [0.5, 0.5, 0.5, 1.0], Some([0.5, 0.5]), &h);
        assert!(tiny[0][..3].iter().all(|v| (*v - 0.5).abs() < 1e-6), "{tiny:?}");
    });
}
