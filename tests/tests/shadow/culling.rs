//! The depth pass culls the back faces of closed meshes (`cull_closed_back_faces`): the map is
//! the one the unculled pass draws but at silhouette texels, where an edge-on back face with a
//! smaller slope-scaled bias than the edge-on front face had won the depth test; there the
//! culled map is farther (by the front face's larger bias). Open meshes (the ground) and
//! mirrored objects are drawn double-sided. The image-level effect is in the ray-traced
//! accuracy test (`LOW` against `LOW+no_cull`, `MEDIUM` against `MEDIUM+no_cull`).

use glfx_core::glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::scene::{DepthCulling, GpuScene};
use glfx_effects::shadow::{ShadowMap, ShadowSettings};
use glfx_tests::with_gl;

use crate::gpu::{camera_target, render_visibility};

/// Spheres, cubes and a cylinder (closed), one mirrored cube, on a single-sided ground.
fn scene() -> Scene {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 4.0, 9.0), Vec3::ZERO, 1.0, 1.0, 0.1, 60.0));
    let sphere = s.add_mesh(primitives::uv_sphere(0.4, 64, 32));
    let cube = s.add_mesh(primitives::cube(0.7));
    let cylinder = s.add_mesh(primitives::cylinder(0.3, 1.2, 24));
    let ground = s.add_mesh(primitives::plane(10.0, 10.0, 1, 1.0));
    let m = s.add_material(Material::default());
    for i in 0..9 {
        let p = Vec3::new((i % 3) as f32 * 1.3 - 1.3, 0.4, (i / 3) as f32 * 1.3 - 1.3);
        let mesh = [sphere, cube, cylinder][i % 3];
        s.add_draw(mesh, m, Mat4::from_translation(p) * Mat4::from_rotation_y(i as f32 * 0.4));
    }
    s.add_draw(cube, m, Mat4::from_translation(Vec3::new(2.5, 0.4, 0.0)) * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
    s.add_draw(ground, m, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.5, -1.0, -0.3), Vec3::ONE, 3.0));
    s
}

/// Changed texels as a fraction of the covered ones. Measured on llvmpipe: 0.046% (MEDIUM),
/// 0.046% (HIGH); the bound is 0.1%. Culling front instead of back faces changes 6.2%.
const MAX_CHANGED: f64 = 1e-3;

#[test]
fn culling_closed_back_faces_changes_only_silhouette_texels() {
    with_gl(|ctx| {
        let s = scene();
        let gpu = GpuScene::new(ctx, &s).unwrap();
        assert_eq!(gpu.closed_object_count(), 9, "the 9 closed solids; not the mirrored cube or the ground");
        let sun = s.sun.unwrap();
        for settings in [ShadowSettings::MEDIUM, ShadowSettings::HIGH] {
            let maps: Vec<Vec<f32>> = [true, false]
                .into_iter()
                .map(|cull| {
                    let settings = ShadowSettings { cull_closed_back_faces: cull, ..settings.clone() };
                    let mut map = ShadowMap::new(ctx, settings).unwrap();
                    assert!(map.render(&gpu, &sun, &s.camera));
                    map.depth_texture().read_rgba_f32(0)
                })
                .collect();
            let texels = maps[0].len() / 4;
            let changed = maps[0].chunks(4).zip(maps[1].chunks(4)).filter(|(a, b)| a[0] != b[0]).count();
            let nearer = maps[0].chunks(4).zip(maps[1].chunks(4)).filter(|(a, b)| a[0] < b[0]).count();
            let covered = maps[1].chunks(4).filter(|t| t[0] < 1.0).count();
            let frac = changed as f64 / covered.max(1) as f64;
            println!(
                "{} cascades: {changed} texels differ, {:.3}% of {covered} covered",
                settings.cascades,
                frac * 100.0
            );
            assert!(covered > texels / 10, "the casters cover the map ({covered})");
            assert_eq!(nearer, 0, "culling removes candidates: no texel can get nearer");
            assert!(frac <= MAX_CHANGED, "{:.3}% of the covered texels changed by culling", frac * 100.0);
        }
    });
}

/// A 60 m field of cubes seen from one corner.
fn field() -> Scene {
    let mut s = Scene::new(Camera::looking_at(
        Vec3::new(-28.0, 3.0, -28.0),
        Vec3::new(-20.0, 0.0, -20.0),
        1.0,
        1.0,
        0.1,
        200.0,
    ));
    let cube = s.add_mesh(primitives::cube(1.0));
    let ground = s.add_mesh(primitives::plane(60.0, 60.0, 1, 1.0));
    let m = s.add_material(Material::default());
    for i in 0..144 {
        let p = Vec3::new((i % 12) as f32 * 5.0 - 27.5, 0.5, (i / 12) as f32 * 5.0 - 27.5);
        s.add_draw(cube, m, Mat4::from_translation(p));
    }
    s.add_draw(ground, m, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.4, -1.0, -0.2), Vec3::ONE, 3.0));
    s
}

/// Per-cascade caster culling (`cull_casters`) skips the objects outside a cascade's light box
/// and draws the same map: bit-identical with it off (measured: identical; the near cascade
/// draws 4 of 145 objects: 4 cubes, the ground being a receiver plane). Culling the left half of each box by mistake (x < 0 instead of
/// x < -w) changes the map and fails.
#[test]
fn culling_casters_per_cascade_draws_the_same_map_with_fewer_objects() {
    with_gl(|ctx| {
        let s = field();
        let gpu = GpuScene::new(ctx, &s).unwrap();
        let sun = s.sun.unwrap();
        let maps: Vec<Vec<f32>> = [true, false]
            .into_iter()
            .map(|cull_casters| {
                let mut map = ShadowMap::new(ctx, ShadowSettings { cull_casters, ..ShadowSettings::ULTRA }).unwrap();
                assert!(map.render(&gpu, &sun, &s.camera));
                map.depth_texture().read_rgba_f32(0)
            })
            .collect();
        assert!(maps[0] == maps[1], "culled casters changed the map");
        let mut map = ShadowMap::new(ctx, ShadowSettings::ULTRA).unwrap();
        assert!(map.render(&gpu, &sun, &s.camera));
        let near = map.cascades()[0].matrices.view_projection;
        gpu.draw_depth(DepthCulling::of(&ShadowSettings::ULTRA), &near);
        let drawn = gpu.depth_objects_drawn();
        println!("near cascade draws {drawn} of {} objects", gpu.object_count());
        assert!(drawn >= 1 && drawn * 4 < gpu.object_count(), "the near cascade skips most casters ({drawn})");
        unsafe { glfx_tests::quad::gl::BindFramebuffer(glfx_tests::quad::gl::FRAMEBUFFER, 0) };
    });
}

/// Skipping receiver planes (`cull_receiver_planes`): the ground, which every solid stands on,
/// is left out of the map (not while the cylinders sink into it: the plane could shadow them
/// there), while a roof floating over some of them is drawn (it shadows them),
/// and every pixel's visibility stays the same. Measured on llvmpipe: 0 of 65,536 pixels
/// differ; 91.5% of MEDIUM's map stays at the far depth instead of 22.3%. Skipping the roof
/// too (any flat mesh the sun is not edge-on to) changes 522 pixels (0.8%) and fails.
#[test]
fn receiver_planes_are_left_out_of_the_map_and_the_shadows_stay() {
    with_gl(|ctx| {
        let mut s = scene();
        // Stand the cylinders (1.2 tall, centred at y = 0.4) on the ground instead of in it.
        for item in s.items.iter_mut().skip(2).step_by(3).take(3) {
            item.transform = Mat4::from_translation(Vec3::Y * 0.2) * item.transform;
        }
        let roof = s.add_mesh(primitives::plane(2.0, 2.0, 1, 1.0));
        let m = s.add_material(Material::default());
        s.add_draw(roof, m, Mat4::from_translation(Vec3::new(-1.3, 2.0, -1.3)));
        let gpu = GpuScene::new(ctx, &s).unwrap();
        let sun = s.sun.unwrap();
        let to_sun = -sun.direction.normalize();
        let fb = camera_target(ctx, 256, 256);
        let runs: Vec<(Vec<f32>, usize)> = [true, false]
            .into_iter()
            .map(|skip| {
                let settings = ShadowSettings { cull_receiver_planes: skip, ..ShadowSettings::MEDIUM };
                let mut map = ShadowMap::new(ctx, settings).unwrap();
                assert!(map.render(&gpu, &sun, &s.camera));
                let far = map.depth_texture().read_rgba_f32(0).chunks(4).filter(|t| t[0] >= 1.0).count();
                (render_visibility(ctx, &map, map.defines(), &gpu, &s.camera, to_sun, &fb), far)
            })
            .collect();
        let texels = (ShadowSettings::MEDIUM.map_size as usize).pow(2);
        let differ = runs[0].0.chunks(4).zip(runs[1].0.chunks(4)).filter(|(a, b)| a[0] != b[0]).count();
        let covered = runs[0].0.chunks(4).filter(|p| p[1] > 0.0).count();
        println!(
            "receiver planes: {differ} of {} pixels differ; far texels {:.1}% skipped, {:.1}% drawn",
            runs[0].0.len() / 4,
            runs[0].1 as f64 * 100.0 / texels as f64,
            runs[1].1 as f64 * 100.0 / texels as f64
        );
        assert!(covered > 20000, "the scene covers the view ({covered})");
        assert!(runs[0].1 > runs[1].1 + texels / 10, "the ground left the map");
        assert_eq!(differ, 0, "skipping receiver planes changed the shadows");
    });
}
