//! Spot and point shadows against ray-cast visibility: per scene and preset, the fraction of the
//! lit pixels whose shadowing is misclassified (acne and peter-panning both count), the cube
//! faces' seams on their own, a light that leaves the view and comes back (bevy#18945), and the
//! GL state.

use glam::{Mat4, Quat, Vec3};
use glfx_core::{primitives, Camera, Falloff, Material, MeshData, PointLight, Scene, SpotLight};
use glfx_effects::light_shadows::{LightShadowSettings, LightShadows};
use glfx_effects::lights::FrameLights;
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::raytrace::TraceScene;
use glfx_tests::with_gl;

const N: u32 = 160;

fn base(camera: Camera) -> Scene {
    let mut s = Scene::new(camera);
    s.ambient = Vec3::ZERO;
    let plane = s.add_mesh(primitives::plane(12.0, 12.0, 1, 1.0));
    let m = s.add_material(Material { albedo: Vec3::splat(0.8), roughness: 0.9, ..Material::default() });
    s.add_draw(plane, m, Mat4::IDENTITY);
    s
}

fn add(s: &mut Scene, mesh: MeshData, t: Mat4) {
    let m = s.add_mesh(mesh);
    let mat = s.add_material(Material { albedo: Vec3::new(0.7, 0.5, 0.3), roughness: 0.7, ..Material::default() });
    s.add_draw(m, mat, t);
}

fn spot(position: Vec3, direction: Vec3, outer: f32) -> SpotLight {
    SpotLight {
        position,
        direction: direction.normalize(),
        color: Vec3::ONE,
        intensity: 20.0,
        range: 15.0,
        inner_cone: outer * 0.7,
        outer_cone: outer,
        shadows: true,
    }
}

/// The four scenes of the issue, at most 256².
fn scenes() -> Vec<(&'static str, Scene)> {
    let cam = |eye: Vec3, at: Vec3| Camera::looking_at(eye, at, 0.9, 1.0, 0.1, 40.0);
    let cube = |s: &mut Scene, c: Vec3, size: Vec3| {
        add(s, primitives::cube(1.0), Mat4::from_scale_rotation_translation(size, Quat::IDENTITY, c))
    };
    let mut box_on_plane = base(cam(Vec3::new(3.0, 5.0, 6.0), Vec3::ZERO));
    cube(&mut box_on_plane, Vec3::new(0.0, 0.5, 0.0), Vec3::ONE);
    box_on_plane.spot_lights.push(spot(Vec3::new(2.2, 3.5, 1.2), Vec3::new(-0.55, -1.0, -0.45), 0.75));
    let mut open_box = base(cam(Vec3::new(2.5, 4.5, 4.0), Vec3::new(0.0, 0.3, 0.0)));
    for (c, size) in [
        (Vec3::new(0.0, 0.4, -1.0), Vec3::new(2.1, 0.8, 0.1)),
        (Vec3::new(0.0, 0.4, 1.0), Vec3::new(2.1, 0.8, 0.1)),
        (Vec3::new(-1.0, 0.4, 0.0), Vec3::new(0.1, 0.8, 2.1)),
        (Vec3::new(1.0, 0.4, 0.0), Vec3::new(0.1, 0.8, 2.1)),
    ] {
        cube(&mut open_box, c, size);
    }
    open_box.point_lights.push(PointLight {
        falloff: Falloff::InverseSquare,
        shadows: true,
        // Inside the walls, above their rim: the walls shadow a band of ground around them.
        ..PointLight::smooth(Vec3::new(0.25, 1.5, 0.15), Vec3::ONE, 6.0, 15.0)
    });
    let mut pole = base(cam(Vec3::new(0.0, 4.0, 5.0), Vec3::new(0.0, 0.3, -0.5)));
    add(&mut pole, primitives::cylinder(0.03, 2.0, 12), Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)));
    pole.spot_lights.push(spot(Vec3::new(-0.8, 3.0, 1.2), Vec3::new(0.35, -1.0, -0.6), 0.8));
    let mut grazing = base(cam(Vec3::new(1.0, 3.0, 5.0), Vec3::new(1.0, 0.0, -0.5)));
    cube(&mut grazing, Vec3::new(0.0, 0.25, 0.0), Vec3::splat(0.5));
    grazing.spot_lights.push(spot(Vec3::new(-2.5, 0.6, 0.2), Vec3::new(1.0, -0.12, -0.05), 0.7));
    vec![
        ("spot over a box", box_on_plane),
        ("point in an open box", open_box),
        ("thin pole", pole),
        ("grazing spot", grazing),
    ]
}

fn target(ctx: &Context) -> Framebuffer {
    let color = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::Rgba32f, "c")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::Depth24, "d")).unwrap();
    Framebuffer::new(ctx, vec![color], Some(depth), "light-shadows").unwrap()
}

/// The lit frame with and without the light shadows.
fn frames(ctx: &Context, scene: &Scene, settings: &LightShadowSettings) -> (Vec<f32>, Vec<f32>) {
    let gpu = GpuScene::new(ctx, scene).unwrap();
    let mut shadows = LightShadows::new(ctx, settings.clone()).unwrap();
    assert!(shadows.render(&gpu, scene, &scene.camera), "a light casts");
    let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
    let fb = target(ctx);
    let mut draw = |s: Option<&LightShadows>| {
        fb.clear([0.0; 4]);
        let frame = Frame { lights: FrameLights::Direct, light_shadows: s, ..Frame::new(scene, &scene.camera, None) };
        pbr.render(&gpu, &frame, &fb).unwrap();
        fb.read_rgba_f32(0)
    };
    let (with, without) = (draw(Some(&shadows)), draw(None));
    assert_eq!(unsafe { glfx_gl::gl::GetError() }, 0);
    (with, without)
}

/// `(misclassified fraction of the lit pixels, lit pixels, misclassified among seam pixels,
/// seam pixels)`: a pixel is shadowed when the shadowed frame is under half the unshadowed
/// one, and occluded when a ray from the surface its centre sees toward the light hits
/// something. Seam pixels see a point whose direction from the light has its two largest
/// components within 4% of each other (where cube faces meet).
fn misclassified(scene: &Scene, trace: &TraceScene, with: &[f32], without: &[f32]) -> (f64, usize, f64, usize) {
    let light = scene.punctual_lights().next().unwrap();
    let inv = scene.camera.view_projection().inverse();
    let (mut lit, mut wrong, mut seam, mut seam_wrong) = (0, 0, 0, 0);
    for y in 0..N {
        for x in 0..N {
            let i = ((y * N + x) * 4) as usize;
            if without[i] < 1e-4 {
                continue;
            }
            let ndc = |v: u32| (v as f32 + 0.5) / N as f32 * 2.0 - 1.0;
            let a = inv.project_point3(Vec3::new(ndc(x), ndc(y), -1.0));
            let b = inv.project_point3(Vec3::new(ndc(x), ndc(y), 1.0));
            let dir = (b - a).normalize();
            let Some(hit) = trace.intersect(a, dir, (b - a).length()) else { continue };
            let origin = hit.position + hit.normal * 1e-3;
            let to_light = light.position - origin;
            let occluded = trace.intersect(origin, to_light.normalize(), to_light.length() - 1e-3).is_some();
            let shadowed = with[i] < 0.5 * without[i];
            lit += 1;
            let bad = usize::from(shadowed != occluded);
            wrong += bad;
            let d = (hit.position - light.position).abs();
            let mut c = [d.x, d.y, d.z];
            c.sort_by(f32::total_cmp);
            if c[1] > 0.96 * c[2] {
                seam += 1;
                seam_wrong += bad;
            }
        }
    }
    let frac = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
    (frac(wrong, lit), lit, frac(seam_wrong, seam), seam)
}

fn trace_of(scene: &Scene) -> TraceScene {
    let instances: Vec<(&MeshData, Mat4)> =
        scene.items.iter().map(|it| (&scene.meshes[it.mesh.0 as usize], it.transform)).collect();
    TraceScene::new(&instances)
}

/// Misclassified fraction per scene (rows, as [`scenes`]) and preset (LOW to ULTRA), measured
/// on llvmpipe at 160²; asserted within 10×.
const MEASURED: [[f64; 4]; 4] = [
    [0.00111, 0.00060, 0.00060, 0.00034],
    [0.0157, 0.0073, 0.0081, 0.0039],
    [0.00158, 0.00090, 0.00068, 0.00030],
    [0.00101, 0.00108, 0.00108, 0.00022],
];

#[test]
fn shadows_match_ray_cast_visibility() {
    with_gl(|ctx| {
        for (k, (name, scene)) in scenes().iter().enumerate() {
            let trace = trace_of(scene);
            let presets = [
                ("low", LightShadowSettings::LOW),
                ("medium", LightShadowSettings::MEDIUM),
                ("high", LightShadowSettings::HIGH),
                ("ultra", LightShadowSettings::ULTRA),
            ];
            for (p, (preset, settings)) in presets.iter().enumerate() {
                let (with, without) = frames(ctx, scene, settings);
                let (frac, lit, seam_frac, seams) = misclassified(scene, &trace, &with, &without);
                println!(
                    "{name}, {preset}: {:.3}% of {lit} lit pixels misclassified; seams {:.3}% of {seams}",
                    frac * 100.0,
                    seam_frac * 100.0
                );
                assert!(lit > 1000, "{name}: the light reaches the view ({lit})");
                let bound = 10.0 * MEASURED[k][p].max(1e-4);
                assert!(frac <= bound, "{name}, {preset}: {frac}");
                if seams > 50 {
                    assert!(seam_frac <= 3.0 * bound, "{name}, {preset}: seams {seam_frac}");
                }
                let shadowed =
                    with.chunks(4).zip(without.chunks(4)).filter(|(a, b)| b[0] > 1e-4 && a[0] < 0.5 * b[0]).count();
                println!("  {shadowed} pixels in shadow");
                assert!(shadowed > 50, "{name}: something is in shadow ({shadowed})");
                assert!(with.iter().all(|v| v.is_finite()));
            }
        }
    });
}

/// bevy#18945: point shadows broke after looking away. With a budget of one, turning to a
/// second casting light gives it the row; turning back redraws the first light's: the frame is
/// the first one, pixel for pixel.
#[test]
fn a_light_that_leaves_the_view_and_returns_gets_its_own_shadow_back() {
    with_gl(|ctx| {
        let (_, mut scene) = scenes().remove(1);
        // Ranges short enough that each light leaves the other view's frustum.
        scene.point_lights[0].range = 3.0;
        scene.point_lights.push(PointLight { position: Vec3::new(0.0, 1.0, 30.0), ..scene.point_lights[0] });
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let settings = LightShadowSettings { budget: 1, ..LightShadowSettings::HIGH };
        let mut shadows = LightShadows::new(ctx, settings).unwrap();
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let fb = target(ctx);
        let front = scene.camera;
        let away = Camera::looking_at(front.position, Vec3::new(0.0, 1.0, 30.0), 0.9, 1.0, 0.1, 40.0);
        let mut frame_at = |camera: &Camera| {
            shadows.render(&gpu, &scene, camera);
            let casters = shadows.casters().to_vec();
            fb.clear([0.0; 4]);
            let frame = Frame {
                lights: FrameLights::Direct,
                light_shadows: Some(&shadows),
                ..Frame::new(&scene, camera, None)
            };
            pbr.render(&gpu, &frame, &fb).unwrap();
            (fb.read_rgba_f32(0), casters, shadows.faces_drawn())
        };
        let (first, c0, _) = frame_at(&front);
        let (_, c1, _) = frame_at(&away);
        let (again, c2, drawn) = frame_at(&front);
        assert_eq!((c0, c1, c2.clone()), (vec![0], vec![1], vec![0]), "the budget follows the view");
        let differ = first.chunks(4).zip(again.chunks(4)).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "the shadow after looking away differs in {differ} pixels");
        assert!(drawn >= 18, "each return redraws the row: {drawn}");
        // The same view again draws nothing new.
        let (_, _, after) = frame_at(&front);
        assert_eq!(after, drawn, "an unchanged light and scene keep their row");
    });
}

/// The sun's shadow map and the lights' atlas in one lit pass: each samples its own (binding
/// one map's comparison mode once rebound the other's unit, and the spot's shadow vanished).
#[test]
fn sun_and_light_shadows_together() {
    use glfx_core::Sun;
    use glfx_effects::shadow::{ShadowMap, ShadowSettings, ShadowSource};
    with_gl(|ctx| {
        let (_, mut scene) = scenes().remove(0);
        scene.sun = Some(Sun::new(Vec3::new(0.3, -1.0, 0.5), Vec3::ONE, 1.0));
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let mut sun = ShadowMap::new(ctx, ShadowSettings::MEDIUM).unwrap();
        assert!(sun.render(&gpu, &scene.sun.unwrap(), &scene.camera));
        let mut lights = LightShadows::new(ctx, LightShadowSettings::HIGH).unwrap();
        assert!(lights.render(&gpu, &scene, &scene.camera));
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let fb = target(ctx);
        let mut draw = |l: Option<&LightShadows>| {
            fb.clear([0.0; 4]);
            let base = Frame::new(&scene, &scene.camera, Some(&sun as &dyn ShadowSource));
            pbr.render(&gpu, &Frame { lights: FrameLights::Direct, light_shadows: l, ..base }, &fb).unwrap();
            fb.read_rgba_f32(0)
        };
        let (both, sun_only) = (draw(Some(&lights)), draw(None));
        let darker = both.chunks(4).zip(sun_only.chunks(4)).filter(|(a, b)| a[0] < b[0] - 1e-3).count();
        assert!(darker > 100, "the spot's shadow is missing beside the sun's ({darker} pixels darker)");
    });
}
