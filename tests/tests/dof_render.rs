//! Depth of field on a scene glfx renders, against glfx's own accumulation: the average of 144
//! lit-pass renders from stratified points of the lens's aperture (`Camera::through_lens`, each
//! pinhole's projection sheared so that the focus plane stays put), as `tests/tests/dof.rs`
//! does with a CPU ray caster on three planes. Here the scene is lit and shaded: a paved-grey
//! ground, a cube in focus at 2 m, a pillar at 0.9 m in front of it and boxes at 5.6 m behind,
//! through a 50 mm f/1 lens on a 24 mm sensor, 256×144. The pass reads the centre pinhole's
//! colour and depth.

use glam::{Mat4, Quat, Vec3};
use glfx_core::lens::{aperture_samples, ThinLens};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::dof::{Dof, DofInput, DofSettings};
use glfx_effects::post::SceneDepth;
use glfx_gl::TextureFormat;
use glfx_tests::accumulate::{relative_error, strip, LitFrames};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 256;
const H: u32 = 144;
const LENS: ThinLens = ThinLens { focal_length: 0.05, f_number: 1.0, focus_distance: 2.0, sensor_height: 0.024 };
/// The cube's item index in [`scene`].
const CUBE: usize = 1;

/// The camera 2 m in front of the cube's face, framed through the lens.
fn camera() -> Camera {
    let eye = Vec3::new(0.0, 0.9, 2.5);
    Camera::looking_at(eye, eye - Vec3::new(0.0, 0.15, 2.0), LENS.fov_y(), W as f32 / H as f32, 0.05, 50.0)
}

/// The accumulation over `n × n` points of `lens`'s aperture.
fn accumulated(r: &mut LitFrames, s: &Scene, lens: &ThinLens, n: u32) -> Vec<Vec3> {
    let cameras: Vec<Camera> = aperture_samples(n, lens.aperture())
        .into_iter()
        .map(|o| s.camera.through_lens(o, lens.focus_distance))
        .collect();
    r.average(cameras.into_iter().map(|c| (s, c)))
}

/// Depth of field at `settings` on the frame `r` holds (its colour and depth).
fn blurred(ctx: &glfx_gl::Context, r: &LitFrames, s: &Scene, settings: DofSettings) -> Vec<Vec3> {
    let out = target(ctx, W, H, TextureFormat::Rgba32f);
    let mut dof = Dof::new(ctx, (W, H), settings).unwrap();
    let depth = SceneDepth::standard(r.fb.depth().unwrap());
    dof.apply(&DofInput { color: r.fb.color(0), depth, view_projection: s.camera.view_projection() }, &out).unwrap();
    out.read_rgba_f32(0).chunks(4).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}

fn scene() -> Scene {
    let mut s = Scene::new(camera());
    let (plane, cube) = (s.add_mesh(primitives::plane(20.0, 20.0, 1, 1.0)), s.add_mesh(primitives::cube(1.0)));
    let mut material = |albedo: Vec3| s.add_material(Material { albedo, roughness: 0.6, ..Material::default() });
    let (grey, orange, blue) =
        (material(Vec3::splat(0.5)), material(Vec3::new(0.9, 0.4, 0.1)), material(Vec3::new(0.1, 0.2, 0.8)));
    let boxes: Vec<_> = (0..4).map(|i| material(Vec3::new(0.2 + 0.2 * i as f32, 0.8 - 0.15 * i as f32, 0.3))).collect();
    s.add_draw(plane, grey, Mat4::IDENTITY);
    s.add_draw(cube, orange, Mat4::from_rotation_translation(Quat::from_rotation_y(0.3), Vec3::new(0.1, 0.5, 0.0)));
    let pillar =
        Mat4::from_scale_rotation_translation(Vec3::new(0.06, 1.6, 0.06), Quat::IDENTITY, Vec3::new(-0.2, 0.8, 1.6));
    s.add_draw(cube, blue, pillar);
    for (i, x) in [-2.0f32, -0.8, 0.7, 2.1].into_iter().enumerate() {
        let t =
            Mat4::from_scale_rotation_translation(Vec3::new(0.6, 1.2, 0.6), Quat::IDENTITY, Vec3::new(x, 0.6, -3.1));
        s.add_draw(cube, boxes[i], t);
    }
    s.sun = Some(Sun::new(Vec3::new(-0.4, -1.0, -0.5).normalize(), Vec3::ONE, 3.0));
    s.ambient = Vec3::splat(0.15);
    s
}

/// Each preset and its error (all pixels, the blurred ones, the in-focus cube's silhouette) as
/// docs/effects/dof.md quotes it; the test allows 15% more.
const PRESETS: [(&str, DofSettings, [f32; 3]); 4] = [
    ("low", DofSettings::LOW, [0.0208, 0.2188, 0.0624]),
    ("medium", DofSettings::MEDIUM, [0.0169, 0.1767, 0.0675]),
    ("high", DofSettings::HIGH, [0.0127, 0.1291, 0.0600]),
    ("ultra", DofSettings::ULTRA, [0.0112, 0.1149, 0.0632]),
];

#[test]
fn depth_of_field_on_a_rendered_scene_is_near_its_accumulated_lens() {
    with_gl(|ctx| {
        let s = scene();
        let mut r = LitFrames::new(ctx, &s, W, H);
        let through = |n: u32| -> Vec<Camera> {
            aperture_samples(n, LENS.aperture())
                .into_iter()
                .map(|o| s.camera.through_lens(o, LENS.focus_distance))
                .collect()
        };
        let coarse = r.average(through(8).into_iter().map(|c| (&s, c)));
        let truth = r.average(through(12).into_iter().map(|c| (&s, c)));
        // The cube's pixels, and those of them within 2 px of something else: its silhouette.
        let mut alone = scene();
        alone.items = vec![alone.items[CUBE]];
        let cube: Vec<bool> = LitFrames::new(ctx, &alone, W, H)
            .render(&alone, &alone.camera)
            .iter()
            .map(|c| c.max_element() > 0.0)
            .collect();
        let near_other = |i: usize| {
            let (x, y) = ((i as u32 % W) as i32, (i as u32 / W) as i32);
            (-2..=2).any(|dy| {
                (-2..=2).any(|dx| {
                    let (u, v) = ((x + dx).clamp(0, W as i32 - 1), (y + dy).clamp(0, H as i32 - 1));
                    !cube[(v as u32 * W + u as u32) as usize]
                })
            })
        };
        let edge: Vec<usize> = (0..cube.len()).filter(|&i| cube[i] && near_other(i)).collect();
        let pinhole = r.render(&s, &s.camera);
        let all: Vec<usize> = (0..pinhole.len()).collect();
        let blurred: Vec<usize> =
            all.iter().copied().filter(|&i| (truth[i] - pinhole[i]).abs().max_element() > 0.02).collect();
        let report = |name: &str, got: &[Vec3]| -> [f32; 3] {
            let e = [
                relative_error(got, &truth, &all),
                relative_error(got, &truth, &blurred),
                relative_error(got, &truth, &edge),
            ];
            println!("{name}: all {:.4}, blurred {:.4}, the in-focus cube's silhouette {:.4}", e[0], e[1], e[2]);
            e
        };
        println!("{} blurred pixels, {} on the cube's silhouette", blurred.len(), edge.len());
        let own = report("the truth's own convergence (64 against 144 renders)", &coarse);
        let none = report("pinhole", &pinhole);
        assert!(own[1] < 0.03, "the truth has not converged: {own:?}");
        let depth = r.fb.depth().unwrap();
        let out = target(ctx, W, H, TextureFormat::Rgba32f);
        for (preset, settings, quoted) in PRESETS.iter() {
            let mut dof = Dof::new(ctx, (W, H), DofSettings { lens: LENS, ..settings.clone() }).unwrap();
            let input = DofInput {
                color: r.fb.color(0),
                depth: SceneDepth::standard(depth),
                view_projection: s.camera.view_projection(),
            };
            dof.apply(&input, &out).unwrap();
            let got: Vec<Vec3> = out.read_rgba_f32(0).chunks(4).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
            let e = report(preset, &got);
            if *preset == "high" {
                strip(&[&pinhole, &got, &truth], W, H, &glfx_tests::output_dir().join("dof-render-strip.png"));
            }
            for k in 0..3 {
                assert!(
                    e[k] <= quoted[k] * 1.15 && e[k] < none[k],
                    "{preset}: {e:?}, quoted {quoted:?}, pinhole {none:?}"
                );
            }
        }
    });
}

#[test]
fn circles_of_one_pixel_blur_too() {
    with_gl(|ctx| {
        // At f/3.2 the boxes' circles are 0.8 px in radius and the pillar's 1.5 px: under the
        // gather's tile bound they are blurred, not copied as in focus.
        let lens = ThinLens { f_number: 3.2, ..LENS };
        let s = scene();
        let mut r = LitFrames::new(ctx, &s, W, H);
        let truth = accumulated(&mut r, &s, &lens, 12);
        let pinhole = r.render(&s, &s.camera);
        let blurred_px: Vec<usize> =
            (0..pinhole.len()).filter(|&i| (truth[i] - pinhole[i]).abs().max_element() > 0.02).collect();
        let got = blurred(ctx, &r, &s, DofSettings { lens, ..DofSettings::HIGH });
        let (none, high) = (relative_error(&pinhole, &truth, &blurred_px), relative_error(&got, &truth, &blurred_px));
        println!("f/3.2: {} blurred pixels; pinhole {none:.4}, high {high:.4}", blurred_px.len());
        assert!(blurred_px.len() > 300 && high < 0.8 * none, "{high} against the pinhole's {none}");
    });
}
