//! Shared support for the glfx render tests.
//!
//! - [`with_gl`] runs a test body with a headless GL 4.3 context (SDL's `offscreen` driver) under
//!   a process-wide lock, so plain `cargo test` with its parallel harness works. No context is a
//!   test failure that says why, never a skip. After the body it asserts that no GL error was
//!   reported.
//! - [`compare`] checks pixels against a reference with explicit tolerances and, on failure,
//!   writes `NAME-actual.png` and `NAME-diff.png` and prints their paths.
#![warn(missing_docs)]

pub mod accumulate;
pub mod ao_reference;
pub mod compare;
pub mod flat_maps;
pub mod gltf_write;
pub mod half;
pub mod ibl_reference;
pub mod light_grid;
pub mod path_tracer;
pub mod quad;
pub mod raytrace;
pub mod test_models;

use std::sync::Mutex;

use glfx_gl::{Context, ContextConfig};

pub use compare::{assert_close, assert_golden, compare, Tolerance};

static GL_LOCK: Mutex<()> = Mutex::new(());

/// Runs `f` with a fresh headless context of `width` x `height`, then asserts no GL errors.
pub fn with_gl_sized<R>(width: u32, height: u32, f: impl FnOnce(&Context) -> R) -> R {
    let _guard = GL_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let ctx = match Context::new(&ContextConfig { debug: true, ..ContextConfig::headless(width, height) }) {
        Ok(c) => c,
        Err(e) => panic!(
            "no headless OpenGL 4.3 context: {e}\n\
             The render tests need Mesa (llvmpipe) and SDL2: apt-get install libsdl2-dev libgl1-mesa-dri libegl-mesa0"
        ),
    };
    assert!(ctx.debug().enabled(), "render tests run with KHR_debug on");
    let r = f(&ctx);
    ctx.assert_no_gl_errors();
    r
}

/// [`with_gl_sized`] with a 64x64 window (tests render into their own FBOs).
pub fn with_gl<R>(f: impl FnOnce(&Context) -> R) -> R {
    with_gl_sized(64, 64, f)
}

/// Every texel of `level` of `cube` as (the unit direction through its centre, its RGB), face
/// by face in GL order, rows bottom first.
pub fn cube_texels(cube: &glfx_gl::TextureCube, level: u32) -> Vec<(glam::Vec3, glam::Vec3)> {
    let n = cube.level_size(level);
    let mut out = Vec::with_capacity((6 * n * n) as usize);
    for face in 0..6 {
        let px = cube.read_face_rgba_f32(face, level).expect("a face of the cube");
        for j in 0..n {
            for i in 0..n {
                let k = ((j * n + i) * 4) as usize;
                let dir = glfx_effects::ibl::sh::texel_direction(face, i, j, n);
                out.push((dir, glam::Vec3::new(px[k], px[k + 1], px[k + 2])));
            }
        }
    }
    out
}

/// Where tests write their output images: `$GLFX_TEST_OUTPUT` when set, else the source tree's
/// `target/test-output/` (a path fixed at build time), else, for a test binary run away from its
/// checkout, `glfx-test-output/` in the system's temporary folder.
pub fn output_dir() -> std::path::PathBuf {
    let source_tree = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = match std::env::var_os("GLFX_TEST_OUTPUT") {
        Some(d) => std::path::PathBuf::from(d),
        None if source_tree.is_dir() => source_tree.join("../target/test-output"),
        None => std::env::temp_dir().join("glfx-test-output"),
    };
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// Median and minimum of `runs` timings of `f` (at least one), each between two `glFinish`
/// calls, wall clock, in ms: the way the cost tests time a pass on llvmpipe, whose timer queries
/// read near zero. The median of an even count is the mean of the middle two; with `runs == 1`
/// both are that one timing.
pub fn time_ms(runs: usize, f: impl FnMut()) -> (f64, f64) {
    time_ms_warm(0, runs, f)
}

/// [`time_ms`] after `warm_up` untimed calls of `f`, so that first-use work (llvmpipe compiles a
/// shader variant on its first draw) is not timed.
pub fn time_ms_warm(warm_up: usize, runs: usize, mut f: impl FnMut()) -> (f64, f64) {
    for _ in 0..warm_up {
        f();
    }
    let mut t: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            unsafe { glfx_gl::gl::Finish() };
            let start = std::time::Instant::now();
            f();
            unsafe { glfx_gl::gl::Finish() };
            start.elapsed().as_secs_f64() * 1000.0
        })
        .collect();
    t.sort_by(f64::total_cmp);
    let n = t.len();
    let median = if n.is_multiple_of(2) { (t[n / 2 - 1] + t[n / 2]) / 2.0 } else { t[n / 2] };
    (median, t[0])
}
