//! Shadow caching: the map is kept while the sun, the casters' revision and the cascade fit are
//! unchanged, and it is then the map a fresh pass draws, texel for texel. Moving the sun,
//! updating transforms, a caster without a revision, or `cache: false` redraw.

use glfx_core::glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::scene::GpuScene;
use glfx_effects::shadow::{ShadowMap, ShadowSettings};
use glfx_tests::with_gl;

use crate::gpu::TestCaster;
use crate::scene::box_scene;

/// A cube on a ground of `ground` x `ground` (a wide ground makes the near cascade smaller than
/// the casters, so its fit follows the camera).
fn scene_with(ground: f32) -> Scene {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 4.0, 8.0), Vec3::ZERO, 1.0, 1.0, 0.1, 60.0));
    let cube = s.add_mesh(primitives::cube(1.0));
    let ground = s.add_mesh(primitives::plane(ground, ground, 1, 1.0));
    let m = s.add_material(Material::default());
    s.add_draw(cube, m, Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)));
    s.add_draw(ground, m, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE, 3.0));
    s
}

fn scene() -> Scene {
    scene_with(10.0)
}

#[test]
fn the_cached_map_is_the_one_a_fresh_pass_draws() {
    with_gl(|ctx| {
        let mut s = scene();
        let mut gpu = GpuScene::new(ctx, &s).unwrap();
        for settings in [ShadowSettings::MEDIUM, ShadowSettings::HIGH] {
            let mut cached = ShadowMap::new(ctx, settings.clone()).unwrap();
            let mut fresh = ShadowMap::new(ctx, ShadowSettings { cache: false, ..settings.clone() }).unwrap();
            let sun = s.sun.unwrap();
            for _ in 0..3 {
                assert!(cached.render(&gpu, &sun, &s.camera));
                assert!(fresh.render(&gpu, &sun, &s.camera));
            }
            assert_eq!(cached.pass_count(), 1, "three renders of an unchanged scene draw once");
            assert_eq!(fresh.pass_count(), 3, "cache: false draws every time");
            let (a, b) = (cached.depth_texture().read_rgba_f32(0), fresh.depth_texture().read_rgba_f32(0));
            assert!(a == b, "the kept map equals a freshly drawn one");

            let moved = Sun::new(Vec3::new(0.5, -1.0, 0.1), Vec3::ONE, 3.0);
            cached.render(&gpu, &moved, &s.camera);
            assert_eq!(cached.pass_count(), 2, "a moved sun redraws");
            s.items[0].transform = Mat4::from_translation(Vec3::new(1.0, 0.5, 0.0));
            gpu.update_transforms(&s);
            cached.render(&gpu, &moved, &s.camera);
            assert_eq!(cached.pass_count(), 3, "updated transforms redraw");
            fresh.render(&gpu, &moved, &s.camera);
            let (a, b) = (cached.depth_texture().read_rgba_f32(0), fresh.depth_texture().read_rgba_f32(0));
            assert!(a == b, "after the moves, the map is again the fresh one");
            s.items[0].transform = Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0));
            gpu.update_transforms(&s);
        }
    });
}

#[test]
fn a_camera_move_that_refits_cascades_redraws_and_casters_without_a_revision_always_do() {
    with_gl(|ctx| {
        let s = scene_with(200.0);
        let gpu = GpuScene::new(ctx, &s).unwrap();
        let sun = s.sun.unwrap();
        let mut map = ShadowMap::new(ctx, ShadowSettings::HIGH).unwrap();
        map.render(&gpu, &sun, &s.camera);
        let before = map.cascades().to_vec();
        let close = Camera::looking_at(Vec3::new(0.0, 0.8, 1.6), Vec3::new(0.0, 0.5, 0.0), 1.0, 1.0, 0.1, 60.0);
        map.render(&gpu, &sun, &close);
        assert_ne!(map.cascades(), &before[..], "the close camera refits the cascades");
        assert_eq!(map.pass_count(), 2, "two cascades follow the camera: a refit redraws");
        map.render(&gpu, &sun, &close);
        assert_eq!(map.pass_count(), 2, "the same camera again keeps the map");

        let objects = box_scene();
        let caster = TestCaster::new(ctx, &objects);
        let mut map = ShadowMap::new(ctx, ShadowSettings::MEDIUM).unwrap();
        for _ in 0..3 {
            map.render(&caster, &sun, &s.camera);
        }
        assert_eq!(map.pass_count(), 3, "a caster that reports no revision is redrawn every frame");
    });
}
