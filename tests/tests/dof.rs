//! Depth of field against its truth: the average of pinhole renders over the lens's aperture
//! (`Camera::through_lens` at stratified aperture points, each pinhole's projection sheared so
//! that the focus plane stays put). The scene is three planes facing the camera, ray cast on
//! the CPU: a checkered background at 3 m, a checkered card in focus at 1 m and a bright bar
//! at 0.5 m, through a 50 mm f/1.4 lens focused at 1 m. The pass reads the centre pinhole's
//! colour and depth.

use glam::{Vec2, Vec3, Vec4};
use glfx_core::lens::{aperture_samples, ThinLens};
use glfx_core::Camera;
use glfx_effects::dof::{Dof, DofInput, DofSettings};
use glfx_effects::post::SceneDepth;
use glfx_gl::{Filter, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 160;
const H: u32 = 120;
/// Each preset's error (all pixels, the in-focus card's edge, around the blurred bar), as
/// docs/effects/dof.md quotes it; the test allows 20% more.
const QUOTED: [(&str, [f32; 3]); 4] = [
    ("low", [0.1042, 0.0471, 0.1121]),
    ("medium", [0.0621, 0.0400, 0.0939]),
    ("high", [0.0511, 0.0482, 0.0915]),
    ("ultra", [0.0515, 0.0357, 0.0895]),
];
const LENS: ThinLens = ThinLens { focal_length: 0.05, f_number: 1.4, focus_distance: 1.0, sensor_height: 0.024 };

fn camera() -> Camera {
    Camera::new(Vec3::ZERO, 0.0, 0.0, LENS.fov_y(), W as f32 / H as f32, 0.05, 100.0)
}

fn checker(p: Vec2, size: f32, a: Vec3, b: Vec3) -> Vec3 {
    if ((p.x / size).floor() + (p.y / size).floor()) as i64 % 2 == 0 {
        a
    } else {
        b
    }
}

/// The radiance and view depth of the first surface along a ray.
fn trace(o: Vec3, d: Vec3) -> (Vec3, f32) {
    let at = |depth: f32| {
        let t = (-depth - o.z) / d.z;
        let p = o + t * d;
        (t > 0.0).then_some(Vec2::new(p.x, p.y))
    };
    if at(0.5).is_some_and(|p| (0.01..0.03).contains(&p.x) && p.y.abs() < 0.1) {
        return (Vec3::splat(3.0), 0.5);
    }
    if let Some(p) = at(1.0).filter(|p| (-0.15..0.0).contains(&p.x) && p.y.abs() < 0.08) {
        return (checker(p, 0.02, Vec3::new(2.0, 1.6, 0.4), Vec3::new(0.3, 0.3, 0.35)), 1.0);
    }
    let p = at(3.0).expect("the background fills the view");
    (checker(p, 0.06, Vec3::new(1.0, 0.45, 0.2), Vec3::new(0.15, 0.35, 0.9)), 3.0)
}

/// Camera `cam`'s image: each pixel the mean of 2x2 rays, and the view depth at its centre.
fn render(cam: &Camera) -> (Vec<Vec3>, Vec<f32>) {
    let inv = cam.view_projection().inverse();
    let ray = |ndc: Vec2| {
        let a = inv * Vec4::new(ndc.x, ndc.y, -1.0, 1.0);
        let b = inv * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
        (a, (b - a).normalize())
    };
    let ndc = |x: f32, y: f32| Vec2::new(2.0 * x / W as f32 - 1.0, 2.0 * y / H as f32 - 1.0);
    let mut colour = Vec::with_capacity((W * H) as usize);
    let mut depth = Vec::with_capacity((W * H) as usize);
    for y in 0..H {
        for x in 0..W {
            let mut c = Vec3::ZERO;
            for s in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                let (o, d) = ray(ndc(x as f32 + s.0, y as f32 + s.1));
                c += trace(o, d).0 / 4.0;
            }
            let (o, d) = ray(ndc(x as f32 + 0.5, y as f32 + 0.5));
            colour.push(c);
            depth.push(trace(o, d).1);
        }
    }
    (colour, depth)
}

/// The accumulation truth over `n × n` aperture points.
fn truth(n: u32) -> Vec<Vec3> {
    let mut sum = vec![Vec3::ZERO; (W * H) as usize];
    let points = aperture_samples(n, LENS.aperture());
    for &o in &points {
        let (c, _) = render(&camera().through_lens(o, LENS.focus_distance));
        for (s, c) in sum.iter_mut().zip(c) {
            *s += c;
        }
    }
    sum.iter().map(|s| *s / points.len() as f32).collect()
}

fn dof(ctx: &glfx_gl::Context, colour: &[Vec3], depth: &[f32], settings: DofSettings) -> Vec<Vec3> {
    let cam = camera();
    let p = cam.projection();
    let rgba: Vec<f32> = colour.iter().flat_map(|c| [c.x, c.y, c.z, 1.0]).collect();
    // The depth buffer's value of each view depth: (z_ndc + 1) / 2.
    let buffer: Vec<f32> = depth.iter().map(|&d| 0.5 * ((p.z_axis.z * -d + p.w_axis.z) / d) + 0.5).collect();
    let c = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba32f, "dof-colour")).unwrap();
    c.upload_f32(0, &rgba);
    let desc =
        TextureDesc { filter: Filter::Nearest, ..TextureDesc::target(W, H, TextureFormat::Depth32f, "dof-depth") };
    let z = Texture2D::new(ctx, &desc).unwrap();
    z.upload_f32(0, &buffer);
    let out = target(ctx, W, H, TextureFormat::Rgba32f);
    let mut d = Dof::new(ctx, (W, H), settings).unwrap();
    let input = DofInput { color: &c, depth: SceneDepth::standard(&z), view_projection: cam.view_projection() };
    d.apply(&input, &out).unwrap();
    out.read_rgba_f32(0).chunks(4).map(|v| Vec3::new(v[0], v[1], v[2])).collect()
}

/// The mean absolute error over `pixels`, relative to the truth's mean there.
fn error(got: &[Vec3], truth: &[Vec3], pixels: &[usize]) -> f32 {
    let e: f32 = pixels.iter().map(|&i| (got[i] - truth[i]).abs().element_sum()).sum();
    let t: f32 = pixels.iter().map(|&i| truth[i].element_sum()).sum();
    e / t
}

#[test]
fn depth_of_field_is_near_the_accumulated_truth() {
    let (colour, depth) = render(&camera());
    let coarse = truth(8);
    let truth = truth(12);
    let all: Vec<usize> = (0..(W * H) as usize).collect();
    // Where the in-focus card's right edge meets the blurred background (x = 80 px), and around
    // the blurred bar in front of both (x 85-96 px).
    let near = |x0: u32, x1: u32, y0: u32, y1: u32| -> Vec<usize> {
        (y0..y1).flat_map(|y| (x0..x1).map(move |x| (y * W + x) as usize)).collect()
    };
    let card_edge = near(74, 84, 45, 75);
    let bar = near(78, 104, 10, 110);
    println!("truth: 144 against 64 aperture points differ by {:.4} (all pixels)", error(&coarse, &truth, &all));
    let pinhole = [error(&colour, &truth, &all), error(&colour, &truth, &card_edge), error(&colour, &truth, &bar)];
    println!("pinhole (no depth of field): all {:.4}, card edge {:.4}, bar {:.4}", pinhole[0], pinhole[1], pinhole[2]);
    with_gl(|ctx| {
        let presets = [DofSettings::LOW, DofSettings::MEDIUM, DofSettings::HIGH, DofSettings::ULTRA];
        for ((name, quoted), s) in QUOTED.into_iter().zip(presets) {
            let got = dof(ctx, &colour, &depth, DofSettings { lens: LENS, max_blur_px: 6.0, ..s });
            assert!(got.iter().all(|c| c.is_finite()));
            // DOF_STRIP=1: the pinhole input, high's result and the truth, top to bottom.
            if std::env::var("DOF_STRIP").is_ok() && name == "high" {
                let enc = |v: f32| (255.0 * (v / (1.0 + v)).clamp(0.0, 1.0).powf(1.0 / 2.2)) as u8;
                let mut img = image::RgbImage::new(W, 3 * H);
                for (k, frame) in [&colour, &got, &truth].iter().enumerate() {
                    for (i, c) in frame.iter().enumerate() {
                        let (x, y) = (i as u32 % W, H - 1 - i as u32 / W + k as u32 * H);
                        img.put_pixel(x, y, image::Rgb([enc(c.x), enc(c.y), enc(c.z)]));
                    }
                }
                img.save(glfx_tests::output_dir().join("dof-strip.png")).unwrap();
            }
            // The in-focus card keeps every value inside it (away from the bar's blur): no
            // blurred background bleeds over an in-focus silhouette, at any resolution (the
            // halos of filament PR #3918, the quarter-resolution aliasing of filament#3221).
            let inside = near(43, 72, 42, 78);
            let moved = inside
                .iter()
                .filter(|&&i| (got[i] - colour[i]).abs().max_element() > 1e-3 * colour[i].max_element())
                .count();
            assert_eq!(moved, 0, "{name}: {moved} of the in-focus card's inner pixels changed");
            let e = [error(&got, &truth, &all), error(&got, &truth, &card_edge), error(&got, &truth, &bar)];
            println!("dof {name}: all {:.4}, card edge {:.4}, bar {:.4}", e[0], e[1], e[2]);
            for k in 0..3 {
                assert!(e[k] <= 1.2 * quoted[k], "{name}: {e:?} against the quoted {quoted:?}");
                assert!(e[k] < 0.6 * pinhole[k], "{name}: {e:?} against the pinhole's {pinhole:?}");
            }
        }
    });
}
