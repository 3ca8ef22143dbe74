//! The cost measurement's scene and timers (run with
//! `cargo test -p glfx-tests --test shadow -- --ignored --nocapture`).

use glfx_core::glam::{Mat4, Vec3};

use crate::scene::{boxed, ground, Object, Shape};

/// A moderately complex scene: a 60 m ground, 100 boxes and 60 spheres (about 135k
/// triangles in 161 draws).
pub(crate) fn cost_scene() -> Vec<Object> {
    let mut objs = vec![ground(60.0)];
    for i in 0..100 {
        let (x, z) = ((i % 10) as f32 * 5.0 - 22.5, (i / 10) as f32 * 5.0 - 22.5);
        let h = 0.5 + (i * 7 % 5) as f32 * 0.6;
        objs.push(boxed(Vec3::new(x, h * 0.5, z), Vec3::new(1.2, h, 1.2), (i * 13) as f32));
    }
    for i in 0..60 {
        let (x, z) = ((i % 10) as f32 * 5.0 - 20.0, (i / 10) as f32 * 7.0 - 20.0);
        let r = 0.6 + (i % 3) as f32 * 0.3;
        let model =
            Mat4::from_translation(Vec3::new(x, r + 0.2 * (i % 4) as f32, z)) * Mat4::from_scale(Vec3::splat(2.0 * r));
        objs.push(Object { shape: Shape::Sphere, model });
    }
    objs
}

/// Runs the closures in turn `runs` times (after one warm-up round: llvmpipe compiles shader
/// variants on first use) and returns each one's best time, each run timed by
/// [`glfx_tests::time_ms`] (between two `glFinish`es). Interleaving keeps a load spike from
/// other processes from landing on one closure only.
pub(crate) fn best_interleaved(fs: &mut [&mut dyn FnMut()], runs: usize) -> Vec<f64> {
    for f in fs.iter_mut() {
        f();
    }
    let mut best = vec![f64::INFINITY; fs.len()];
    for _ in 0..runs {
        for (b, f) in best.iter_mut().zip(fs.iter_mut()) {
            *b = b.min(glfx_tests::time_ms(1, &mut **f).1);
        }
    }
    best
}
