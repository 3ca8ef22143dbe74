//! Point and spot lights in the lit pass: the radiance from one light against the
//! `KHR_lights_punctual` formula across the range and the cone's edge, the three paths (direct,
//! buffer, clustered) against each other, bad lights, and the GL calls per frame.

use glam::{Mat4, Vec3, Vec4};
use glfx_core::brdf::evaluate_vectors;
use glfx_core::{primitives, Camera, Falloff, Material, PointLight, Scene, SpotLight};
use glfx_effects::lights::{FrameLights, LightBuffer, LightSettings};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_gl::counters;
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

const N: u32 = 128;
const ALBEDO: Vec3 = Vec3::new(0.8, 0.8, 0.8);
const ROUGHNESS: f32 = 0.7;

/// Largest relative error of a lit pixel against the formula (values under 1% of the frame's
/// brightest compared in absolute terms). What remains is f32 rounding and the interpolated
/// world position: measured 1.5e-4 on llvmpipe.
const MAX_RELATIVE_ERROR: f32 = 1e-3;

fn ground(lights: impl FnOnce(&mut Scene)) -> Scene {
    let cam = Camera::looking_at(Vec3::new(0.0, 5.0, 3.5), Vec3::new(0.0, 0.0, 0.3), 1.0, 1.0, 0.1, 50.0);
    let mut s = Scene::new(cam);
    s.ambient = Vec3::ZERO;
    let plane = s.add_mesh(primitives::plane(12.0, 12.0, 1, 1.0));
    let m = s.add_material(Material { albedo: ALBEDO, roughness: ROUGHNESS, metallic: 0.0, ..Material::default() });
    s.add_draw(plane, m, Mat4::IDENTITY);
    lights(&mut s);
    s
}

/// An `n`² colour target of `format` with a Depth24 buffer, for the lit pass.
fn lit_target(ctx: &Context, n: u32, format: TextureFormat, label: &str) -> Framebuffer {
    let color = Texture2D::new(ctx, &TextureDesc::target(n, n, format, "c")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(n, n, TextureFormat::Depth24, "d")).unwrap();
    Framebuffer::new(ctx, vec![color], Some(depth), label).unwrap()
}

/// The lit frame, RGBA32F, bottom row first.
fn render(ctx: &Context, scene: &Scene, settings: PbrSettings, lights: FrameLights) -> Vec<f32> {
    let fb = lit_target(ctx, N, TextureFormat::Rgba32f, "lights");
    fb.clear([0.0; 4]);
    let gpu = GpuScene::new(ctx, scene).unwrap();
    let mut pbr = Pbr::new(ctx, settings).unwrap();
    let frame = Frame { lights, ..Frame::new(scene, &scene.camera, None) };
    pbr.render(&gpu, &frame, &fb).unwrap();
    assert_eq!(unsafe { glfx_gl::gl::GetError() }, 0);
    fb.read_rgba_f32(0)
}

/// The formula's radiance at pixel (x, y): the ground point its centre sees, lit by every
/// light of `scene` with its falloff and cone, through the CPU BRDF.
fn expected(scene: &Scene, x: u32, y: u32) -> Option<Vec3> {
    let p = ground_point(&scene.camera, x, y)?;
    let v = scene.camera.position - p;
    let sum = scene.punctual_lights().map(|l| {
        let brdf = evaluate_vectors(Vec3::Y, v, l.to_light(p, Vec3::Y), ROUGHNESS, 0.0, ALBEDO);
        l.radiance * l.attenuation(p) * brdf
    });
    Some(sum.sum())
}

/// The ground point pixel (x, y)'s centre sees.
fn ground_point(camera: &Camera, x: u32, y: u32) -> Option<Vec3> {
    let inv = camera.view_projection().inverse();
    let ndc = |v: u32| (v as f32 + 0.5) / N as f32 * 2.0 - 1.0;
    let near = inv.project_point3(Vec3::new(ndc(x), ndc(y), -1.0));
    let far = inv.project_point3(Vec3::new(ndc(x), ndc(y), 1.0));
    let t = near.y / (near.y - far.y);
    let p = near + (far - near) * t;
    ((0.0..=1.0).contains(&t) && p.x.abs() < 5.9 && p.z.abs() < 5.9).then_some(p)
}

/// `(worst relative error, lit pixels, dark pixels)` of `frame` against the formula.
fn compare(scene: &Scene, frame: &[f32], what: &str) -> (f32, usize, usize) {
    let peak = frame.chunks(4).map(|p| p[0]).fold(0.0f32, f32::max);
    let (mut worst, mut lit, mut dark) = (0f32, 0, 0);
    for y in 0..N {
        for x in 0..N {
            let i = ((y * N + x) * 4) as usize;
            let got = Vec3::from_slice(&frame[i..i + 3]);
            assert!(got.is_finite(), "{what}: pixel ({x},{y}) is {got}");
            let Some(e) = expected(scene, x, y) else { continue };
            let err = ((got - e).abs() / e.max(Vec3::splat(0.01 * peak))).max_element();
            worst = worst.max(err);
            if e.x > 0.01 * peak {
                lit += 1;
            } else if e.x == 0.0 {
                dark += 1;
            }
        }
    }
    (worst, lit, dark)
}

fn spot(position: Vec3, range: f32, inner: f32, outer: f32) -> SpotLight {
    SpotLight {
        position,
        direction: Vec3::NEG_Y,
        color: Vec3::new(1.0, 0.9, 0.7),
        intensity: 8.0,
        range,
        inner_cone: inner,
        outer_cone: outer,
        shadows: false,
    }
}

#[test]
fn one_light_matches_the_formula_across_its_range_and_its_cone() {
    with_gl(|ctx| {
        // A light 4 mm above the point pixel (64, 64) sees: the falloff's 1 cm floor applies.
        let centre = ground_point(&ground(|_| ()).camera, N / 2, N / 2).unwrap();
        let khr = |p: Vec3, range: f32| PointLight {
            falloff: Falloff::InverseSquare,
            ..PointLight::smooth(p, Vec3::ONE, 3.0, range)
        };
        let cases: Vec<(&str, Scene)> = vec![
            (
                "spot, cone edge on the ground",
                ground(|s| s.spot_lights.push(spot(Vec3::new(0.0, 2.0, 0.0), 6.0, 0.3, 0.5))),
            ),
            (
                "spot, unbounded range",
                ground(|s| s.spot_lights.push(spot(Vec3::new(0.5, 1.5, 0.0), f32::INFINITY, 0.1, 0.7))),
            ),
            ("point (KHR), range on the ground", ground(|s| s.point_lights.push(khr(Vec3::new(1.0, 0.5, 0.0), 2.0)))),
            (
                "point (smooth)",
                ground(|s| s.point_lights.push(PointLight::smooth(Vec3::new(-1.0, 1.0, 0.0), Vec3::ONE, 3.0, 3.0))),
            ),
            ("point nearer than MIN_DISTANCE", ground(|s| s.point_lights.push(khr(centre + Vec3::Y * 0.004, 4.0)))),
        ];
        for (what, scene) in &cases {
            let frame = render(ctx, scene, PbrSettings::HIGH, FrameLights::Direct);
            let (worst, lit, dark) = compare(scene, &frame, what);
            println!("{what}: worst relative error {worst:.2e}, {lit} lit and {dark} dark pixels");
            assert!(worst <= MAX_RELATIVE_ERROR, "{what}: {worst:e}");
            if what.contains("MIN_DISTANCE") {
                let i = ((N / 2 * N + N / 2) * 4) as usize;
                // 3 cd / MIN_DISTANCE² · albedo/π ≈ 7,600: finite, not 3 / (4 mm)².
                assert!((5e3..1e4).contains(&frame[i]), "1/MIN_DISTANCE² at the light: {}", frame[i]);
                continue;
            }
            assert!(lit > 500, "{what}: the light reaches the ground ({lit})");
            if !what.contains("unbounded") && !what.contains("smooth") {
                assert!(dark > 500, "{what}: the ground beyond the range or cone is dark ({dark})");
            }
        }
    });
}

/// 300 small lights (a third spots) over the ground, in cubes' company.
fn field() -> Scene {
    let mut s = ground(|_| ());
    let cube = s.add_mesh(primitives::cube(1.0));
    let m = s.add_material(Material { albedo: Vec3::new(0.6, 0.3, 0.2), roughness: 0.3, ..Material::default() });
    for i in 0..5 {
        s.add_draw(cube, m, Mat4::from_translation(Vec3::new(i as f32 * 1.8 - 3.6, 0.5, -1.0)));
    }
    let mut seed = 5u32;
    let mut rnd = || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    for i in 0..300 {
        let p = Vec3::new(rnd() * 11.0 - 5.5, 0.1 + rnd() * 1.5, rnd() * 11.0 - 5.5);
        let c = Vec3::new(rnd(), rnd(), rnd());
        let range = 0.4 + rnd() * 1.6;
        if i % 3 == 0 {
            let direction = Vec3::new(rnd() - 0.5, -1.0, rnd() - 0.5).normalize();
            s.spot_lights.push(SpotLight {
                position: p,
                direction,
                color: c,
                intensity: 2.0,
                range,
                inner_cone: 0.2,
                outer_cone: 0.2 + rnd(),
                shadows: false,
            });
        } else {
            let falloff = if i % 3 == 1 { Falloff::Smooth } else { Falloff::InverseSquare };
            s.point_lights.push(PointLight { falloff, ..PointLight::smooth(p, c, 1.0, range) });
        }
    }
    s
}

fn differing(a: &[f32], b: &[f32]) -> usize {
    a.chunks(4)
        .zip(b.chunks(4))
        .filter(|(p, q)| (0..3).any(|c| (p[c] - q[c]).abs() > 1e-5 * p[c].abs().max(1e-3)))
        .count()
}

/// bevy#24721 on the GPU: culling must not drop a light from a pixel it reaches. The clustered
/// frame equals the full loop's; listing each light in the clusters of a sphere 20% too small
/// changes pixels and fails.
#[test]
fn culled_unculled_and_direct_lights_give_the_same_frame() {
    with_gl(|ctx| {
        let scene = field();
        let settings = LightSettings { tile_px: 16, ..LightSettings::HIGH };
        let mut buffer = LightBuffer::new(ctx);
        buffer.update(&scene, &scene.camera, (N, N), &settings, false);
        let full = render(ctx, &scene, PbrSettings::HIGH, FrameLights::Buffer(&buffer));
        buffer.update(&scene, &scene.camera, (N, N), &settings, true);
        let culled = render(ctx, &scene, PbrSettings::HIGH, FrameLights::Buffer(&buffer));
        let per = buffer.max_per_cluster();
        let lit = full.chunks(4).filter(|p| p[0] > 0.05).count();
        println!("300 lights: {lit} lit pixels, the longest cluster list {per}");
        assert!(lit > (N * N / 2) as usize && per < 100, "{lit} {per}");
        assert_eq!(differing(&full, &culled), 0, "culling changed pixels");
        // The first 64 from uniforms against the same 64 from the buffer.
        let mut first = scene.clone();
        first.spot_lights.truncate(21);
        first.point_lights.truncate(43);
        let direct =
            render(ctx, &first, PbrSettings { max_point_lights: 64, ..PbrSettings::HIGH }, FrameLights::Direct);
        buffer.update(&first, &first.camera, (N, N), &settings, true);
        let buffered = render(ctx, &first, PbrSettings::HIGH, FrameLights::Buffer(&buffer));
        assert_eq!(differing(&direct, &buffered), 0, "uniforms and buffer differ");
        let none = render(ctx, &scene, PbrSettings::HIGH, FrameLights::None);
        assert!(none.chunks(4).all(|p| p[0] == 0.0), "FrameLights::None shades no light");
    });
}

/// bevy#25360 (a zero cone angle drew garbage) and bad input in general: a zero, an inverted
/// and a NaN cone, NaN and negative intensities and a zero range light nothing wrong. The
/// zero cone lights a small disc; nothing is NaN.
#[test]
fn bad_lights_draw_no_garbage() {
    with_gl(|ctx| {
        let mut scene = ground(|s| {
            s.spot_lights.push(spot(Vec3::new(-2.0, 2.0, 0.0), 6.0, 0.0, 0.0));
            s.spot_lights.push(spot(Vec3::new(2.0, 2.0, 0.0), 6.0, 0.6, 0.2));
            s.spot_lights.push(spot(Vec3::new(0.0, 2.0, 0.0), 6.0, 0.2, f32::NAN));
            s.point_lights.push(PointLight::smooth(Vec3::ZERO, Vec3::ONE, f32::NAN, 3.0));
            s.point_lights.push(PointLight::smooth(Vec3::ZERO, Vec3::ONE, -4.0, 3.0));
            s.point_lights.push(PointLight::smooth(Vec3::ZERO, Vec3::ONE, 4.0, 0.0));
            s.point_lights.push(PointLight::smooth(Vec3::ZERO, Vec3::splat(f32::INFINITY), 4.0, 2.0));
        });
        let frame = render(ctx, &scene, PbrSettings::HIGH, FrameLights::Direct);
        assert!(frame.iter().all(|v| v.is_finite()), "a NaN or Inf reached the frame");
        let mut buffer = LightBuffer::new(ctx);
        buffer.update(&scene, &scene.camera, (N, N), &LightSettings::HIGH, true);
        let frame = render(ctx, &scene, PbrSettings::HIGH, FrameLights::Buffer(&buffer));
        assert!(frame.iter().all(|v| v.is_finite()), "a NaN or Inf reached the frame (buffer)");
        let warnings = scene.check_lights();
        println!("{warnings:#?}");
        assert_eq!(warnings.len(), 7, "{warnings:?}");
        assert_eq!((scene.spot_lights.len(), scene.point_lights.len()), (2, 1));
        // The zero cone, widened to 0.5°, lights a disc of about 2 tan(0.5°) = 1.7 cm radius.
        let below = ground_point(&scene.camera, N / 2, N / 2).unwrap();
        let zero = ground(|s| s.spot_lights.push(spot(below + Vec3::Y * 2.0, 6.0, 0.0, 0.0)));
        let frame = render(ctx, &zero, PbrSettings::HIGH, FrameLights::Direct);
        let lit = frame.chunks(4).filter(|p| p[0] > 0.0).count();
        assert!((1..=16).contains(&lit), "a 0.5° cone lights a few pixels, not {lit}");
        let (worst, _, _) = compare(&zero, &frame, "zero cone");
        assert!(worst <= MAX_RELATIVE_ERROR, "zero cone: {worst:e}");
    });
}

/// P3 for lights: the lit pass's GL calls per frame do not grow with the number of lights
/// (one upload of the list and one of the cluster lists).
#[test]
fn gl_calls_do_not_grow_with_the_lights() {
    with_gl(|ctx| {
        let counts = |n: usize| {
            let mut scene = field();
            scene.point_lights.truncate(n);
            scene.spot_lights.clear();
            let gpu = GpuScene::new(ctx, &scene).unwrap();
            let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
            let fb = lit_target(ctx, 64, TextureFormat::Rgba16f, "calls");
            let mut buffer = LightBuffer::new(ctx);
            let mut frame = || {
                buffer.update(&scene, &scene.camera, (64, 64), &LightSettings::HIGH, true);
                let f = Frame { lights: FrameLights::Buffer(&buffer), ..Frame::new(&scene, &scene.camera, None) };
                pbr.render(&gpu, &f, &fb).unwrap();
            };
            frame();
            counters::reset();
            frame();
            counters::get().unwrap()
        };
        let (few, many) = (counts(17), counts(200));
        println!("lit pass + light upload per frame: 17 lights {few:?}, 200 lights {many:?}");
        // 620 measured on llvmpipe (the lit pass and its state guard): within 10×.
        assert!((62..6200).contains(&few.calls), "{few:?}");
        assert_eq!(few.calls, many.calls, "calls grow with the lights");
        assert!(many.upload_bytes > few.upload_bytes, "the list grows, not the calls");
    });
}

#[test]
fn the_packed_form_is_what_the_shader_reads() {
    let l = spot(Vec3::new(1.0, 2.0, 3.0), 4.0, 0.3, 0.5).punctual();
    let p = glfx_effects::lights::pack(&[l, PointLight::smooth(Vec3::ONE, Vec3::ONE, 2.0, 5.0).punctual()]);
    assert_eq!(p.len(), 6);
    assert_eq!(p[0], Vec4::new(1.0, 2.0, 3.0, 0.25));
    assert_eq!(p[1].w, 0.0, "the inverse square has no +1");
    assert_eq!(p[4].w, 1.0, "the smooth falloff has its +1");
    assert_eq!(p[5], Vec4::W, "a point light's cone term is 1");
    let casting = glfx_effects::lights::pack(&[PointLight {
        shadows: true,
        ..PointLight::smooth(Vec3::ONE, Vec3::ONE, 2.0, 5.0)
    }
    .punctual()]);
    assert_eq!(casting[0].w, -0.2, "a caster's 1/range is negated");
    let c = l.cone.unwrap();
    assert!((p[2].truncate() - Vec3::NEG_Y * c.scale).length() < 1e-6 && p[2].w == c.offset);
}

/// A glTF file's `KHR_lights_punctual` spot lights the model, alone: the viewer adds no
/// default sun, and the pixels under the cone are the lit ones.
#[test]
fn a_gltf_files_lights_light_it() {
    use glfx_tests::gltf_write::{GltfWriter, WMaterial};
    let mut w = GltfWriter::default();
    let m = w.material(&WMaterial {
        name: "floor".into(),
        base_color: [0.8, 0.8, 0.8, 1.0],
        roughness: 0.8,
        ..WMaterial::default()
    });
    let floor = primitives::plane(4.0, 4.0, 1, 1.0);
    w.mesh(&floor.positions, &floor.normals, None, &floor.indices, m, Vec3::ZERO);
    let spot = r#"{"type":"spot","name":"lamp","intensity":30.0,"range":10.0,"spot":{"innerConeAngle":0.2,"outerConeAngle":0.4}}"#;
    w.light(
        spot,
        Vec3::new(1.0, 2.0, 0.0),
        [-std::f32::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f32::consts::FRAC_1_SQRT_2],
    );
    let path = std::path::Path::new("lamp.gltf");
    let model = glfx_core::gltf_load::parse_gltf(w.finish("glfx-tests").as_bytes(), path).unwrap();
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    let mut scene = glfx_core::viewer::gltf_scene(model, path, 1.0).unwrap();
    assert!(scene.sun.is_none() && scene.point_lights.is_empty(), "the viewer's default lights were added");
    assert_eq!(scene.spot_lights.len(), 1);
    let lamp = scene.spot_lights[0];
    assert!(
        (lamp.direction - Vec3::NEG_Y).length() < 1e-5 && (lamp.position - Vec3::new(1.0, 2.0, 0.0)).length() < 1e-5
    );
    scene.ambient = Vec3::ZERO;
    with_gl(|ctx| {
        let frame = render(ctx, &scene, PbrSettings::HIGH, FrameLights::Direct);
        let (mut lit, mut on_axis) = (0, false);
        let below = glfx_effects::lights::clusters::pixel_of(&scene.camera, (N, N), Vec3::new(1.0, 0.0, 0.0)).unwrap();
        for (i, p) in frame.chunks(4).enumerate() {
            if p[0] > 0.0 {
                lit += 1;
                let (x, y) = ((i as u32 % N) as f32 + 0.5, (i as u32 / N) as f32 + 0.5);
                on_axis |= (x - below.0).abs() < 2.0 && (y - below.1).abs() < 2.0;
            }
        }
        // The cone's 0.4 rad edge at 2 m is a disc of 0.85 m radius: a part of the 4 m floor.
        assert!(lit > 50 && lit < (N * N / 3) as usize && on_axis, "{lit} lit pixels, the axis lit: {on_axis}");
    });
}

/// Model only what a scene requires: on a scene with no point or spot light (`spheres`), the
/// lights and light-shadows features issue no GL call and time no pass, so the frame is the
/// same work with them on as off.
#[test]
fn a_scene_without_lights_pays_nothing_for_them() {
    use glfx_effects::features::{Environment, FeatureSet, SceneFeatures, SceneFrame, SceneSettings};
    use glfx_effects::post::Quality;
    use glfx_effects::sky::Sky;
    use glfx_gl::{PassTimer, TimingMode};
    with_gl(|ctx| {
        let scene = glfx_core::viewer::spheres(1.0);
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let sky = Sky::new(ctx).unwrap();
        let fb = lit_target(ctx, 64, TextureFormat::Rgba16f, "no-lights");
        let run = |on: SceneFeatures| {
            let mut set = FeatureSet::new(ctx, (64, 64));
            set.begin(on, &SceneSettings::preset(Quality::High)).unwrap();
            let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
            let mut timer = PassTimer::new(ctx, TimingMode::Sync);
            let mut frame = |timer: &mut PassTimer| {
                let sf = SceneFrame {
                    gpu: &gpu,
                    scene: &scene,
                    camera: &scene.camera,
                    jittered: &scene.camera,
                    sun: scene.sun,
                    depth: None,
                    sky: &sky,
                    environment: &Environment::Sky,
                };
                set.prepare(&sf, Some(timer)).unwrap();
                pbr.render(&gpu, &Frame::new(&scene, &scene.camera, None).with_features(&set), &fb).unwrap();
                timer.end_frame();
            };
            frame(&mut timer);
            counters::reset();
            frame(&mut timer);
            let names: Vec<String> = timer.latest().iter().map(|p| p.name.clone()).collect();
            (counters::get().unwrap(), names)
        };
        let all = SceneFeatures::defaults();
        let without = all.set("lights", false).unwrap().set("light-shadows", false).unwrap();
        let ((with_calls, with_passes), (without_calls, _)) = (run(all), run(without));
        println!("spheres, lights features on: {with_calls:?} {with_passes:?}; off: {without_calls:?}");
        assert_eq!(with_calls, without_calls, "the lights features cost GL calls on a scene without lights");
        assert!(!with_passes.iter().any(|n| n.starts_with("light")), "{with_passes:?}");
    });
}
