//! P4, the geometry cost: frame time against triangle count on the Stanford dragon, and the
//! slope relative to a depth-only pass of the same geometry.
//!
//! The points are the 11k and 48k dragons, and the 48k dragon drawn 2 and 4 times over itself
//! (the same pixels, more triangles; each copy is rasterised again and rejected by the depth
//! test, so the slope holds the rasteriser's share too). Each point is the configuration of the bench's `+shadows` row (lit, sun
//! shadows, no post), at the chosen preset, and a depth-only pass from the camera.

use std::time::Instant;

use anyhow::{Context as _, Result};
use glfx_core::Scene;
use glfx_gl::{gl, timing::median, Context, Framebuffer, Texture2D, TextureDesc};

use super::{measure, WARMUP};
use crate::renderer::Features;
use glfx::cli::Args;

/// One measured point.
#[derive(Clone, Debug)]
pub struct GeometryRow {
    /// `dragon_48k x2` etc.
    pub name: String,
    /// Triangles drawn per pass.
    pub triangles: usize,
    /// Median frame ms (lit + shadows, no post).
    pub frame_ms: f64,
    /// Median ms of one depth-only pass from the camera.
    pub depth_ms: f64,
}

/// Least-squares line `y = a + b x`: `(a, b, r²)`.
pub fn fit_line(points: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let syy: f64 = points.iter().map(|(_, y)| (y - my) * (y - my)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if sxx > 0.0 && syy > 0.0 { sxy * sxy / (sxx * syy) } else { 1.0 };
    (my - b * mx, b, r2)
}

fn dragon(args: &Args, file: &str, copies: usize) -> Result<Scene> {
    let assets = crate::scenes::assets_dir()?;
    let path = assets.dir.join("models").join(file);
    let mut s = crate::scenes::model(&path, args.width as f32 / args.height as f32)
        .with_context(|| format!("P4 needs {}", path.display()))?;
    let items = s.items.clone();
    for _ in 1..copies {
        for it in &items {
            s.add_draw(it.mesh, it.material, it.transform);
        }
    }
    Ok(s)
}

/// Median ms of a depth-only pass of `scene` from its camera.
fn depth_pass(ctx: &Context, scene: &Scene, size: (u32, u32), frames: usize) -> Result<f64> {
    let gpu = glfx_effects::scene::GpuScene::new(ctx, scene)?;
    let depth = Texture2D::new(ctx, &TextureDesc::target(size.0, size.1, glfx_effects::hdr::DEPTH_FORMAT, "p4-depth"))?;
    let fb = Framebuffer::new(ctx, Vec::new(), Some(depth), "p4-depth")?;
    let shader = glfx_effects::shader(ctx, "shadow/shadow_depth.glsl", &[])?;
    let _state = ctx.guard();
    let mut times = Vec::new();
    for i in 0..WARMUP + frames {
        unsafe { gl::Finish() };
        let t = Instant::now();
        fb.bind();
        unsafe {
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthMask(gl::TRUE);
            gl::Clear(gl::DEPTH_BUFFER_BIT);
        }
        let p = shader.bind();
        p.set_mat4("u_light_view_projection", &scene.camera.view_projection());
        gpu.draw_all();
        unsafe { gl::Finish() };
        if i >= WARMUP {
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok(median(times.into_iter()))
}

/// The P4 points.
pub fn run(ctx: &Context, args: &Args, features: &Features, frames: usize) -> Result<Vec<GeometryRow>> {
    let mut rows = Vec::new();
    for (file, copies) in [("dragon_11k.obj", 1), ("dragon_48k.obj", 1), ("dragon_48k.obj", 2), ("dragon_48k.obj", 4)] {
        let scene = dragon(args, file, copies)?;
        let triangles = scene.items.iter().map(|it| scene.meshes[it.mesh.0 as usize].indices.len() / 3).sum();
        let m = measure(ctx, args, &scene, features.clone(), frames)?;
        let depth_ms = depth_pass(ctx, &scene, (args.width, args.height), frames)?;
        let name = format!("{} x{copies}", file.trim_end_matches(".obj"));
        eprintln!("P4 {name}: {triangles} triangles, frame {:.2} ms, depth {depth_ms:.2} ms", m.frame_ms);
        rows.push(GeometryRow { name, triangles, frame_ms: m.frame_ms, depth_ms });
    }
    Ok(rows)
}

/// The markdown table and the two fitted slopes.
pub fn table(rows: &[GeometryRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "\nP4, geometry: frame (lit + shadows, no post) and a depth-only pass against triangles\n\n\
         | mesh | triangles | frame ms | depth-only ms |\n|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(s, "| {} | {} | {:.2} | {:.2} |", r.name, r.triangles, r.frame_ms, r.depth_ms);
    }
    let pts = |f: fn(&GeometryRow) -> f64| rows.iter().map(|r| (r.triangles as f64 / 1e5, f(r))).collect::<Vec<_>>();
    let (fa, fb, fr2) = fit_line(&pts(|r| r.frame_ms));
    let (da, db, dr2) = fit_line(&pts(|r| r.depth_ms));
    let _ = writeln!(
        s,
        "\nFrame: {fa:.2} ms + {fb:.2} ms per 100k triangles (r² {fr2:.3}); depth-only: {da:.2} ms + {db:.2} ms \
         per 100k triangles (r² {dr2:.3}); frame slope / depth slope = {:.2}.",
        fb / db.max(1e-9)
    );
    s
}

#[cfg(test)]
mod tests {
    use super::fit_line;

    #[test]
    fn the_fit_recovers_a_line_and_flags_a_curve() {
        let (a, b, r2) = fit_line(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0), (4.0, 9.0)]);
        assert!((a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
        let (_, _, r2) = fit_line(&[(0.0, 0.0), (1.0, 1.0), (2.0, 4.0), (4.0, 16.0)]);
        assert!(r2 < 0.97, "a parabola is not linear: r² {r2}");
    }
}
