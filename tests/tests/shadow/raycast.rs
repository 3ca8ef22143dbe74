//! The CPU reference: camera rays and sun rays against the same objects, analytically, and the
//! comparison of GPU visibility images against it.

use glfx_core::glam::{Vec3, Vec4};
use glfx_core::Camera;

use crate::scene::{Object, Shape};

/// Nearest hit `(t, world normal)` of the ray `o + t d` (t > `t_min`) with one object.
pub(crate) fn hit_object(obj: &Object, o: Vec3, d: Vec3, t_min: f32) -> Option<(f32, Vec3)> {
    let inv = obj.model.inverse();
    let (lo, ld) = (inv.transform_point3(o), inv.transform_vector3(d));
    let (t, local_n) = match obj.shape {
        Shape::Plane(size) => {
            if ld.y.abs() < 1e-12 {
                return None;
            }
            let t = -lo.y / ld.y;
            let p = lo + ld * t;
            if p.x.abs() > size * 0.5 || p.z.abs() > size * 0.5 {
                return None;
            }
            (t, Vec3::Y)
        }
        Shape::Box => slab(lo, ld)?,
        Shape::Sphere => {
            // |lo + t ld| = 0.5
            let (a, b, c) = (ld.dot(ld), lo.dot(ld), lo.dot(lo) - 0.25);
            let disc = b * b - a * c;
            if disc < 0.0 {
                return None;
            }
            let t = (-b - disc.sqrt()) / a;
            let t = if t > t_min { t } else { (-b + disc.sqrt()) / a };
            (t, (lo + ld * t).normalize())
        }
    };
    if t <= t_min {
        return None;
    }
    let n = (inv.transpose().transform_vector3(local_n)).normalize();
    Some((t, n))
}

/// Ray against the unit cube [-0.5, 0.5]^3: entry distance and outward normal (the exit when
/// the origin is inside).
pub(crate) fn slab(o: Vec3, d: Vec3) -> Option<(f32, Vec3)> {
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    let (mut n0, mut n1) = (Vec3::ZERO, Vec3::ZERO);
    for a in 0..3 {
        let inv = 1.0 / d[a];
        let (mut ta, mut tb) = ((-0.5 - o[a]) * inv, (0.5 - o[a]) * inv);
        let mut axis = Vec3::ZERO;
        axis[a] = 1.0;
        let (mut na, mut nb) = (-axis, axis);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
            std::mem::swap(&mut na, &mut nb);
        }
        if ta > t0 {
            (t0, n0) = (ta, na);
        }
        if tb < t1 {
            (t1, n1) = (tb, nb);
        }
    }
    if t0 > t1 || t1 < 0.0 {
        return None;
    }
    Some(if t0 > 0.0 { (t0, n0) } else { (t1, n1) })
}

/// Nearest hit: `(t, world normal, object index)`.
pub(crate) fn trace(scene: &[Object], o: Vec3, d: Vec3, t_min: f32) -> Option<(f32, Vec3, usize)> {
    scene
        .iter()
        .enumerate()
        .filter_map(|(i, obj)| hit_object(obj, o, d, t_min).map(|(t, n)| (t, n, i)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// Per pixel (bottom row first): `None` for background, else the visible object and whether
/// the visible point is lit by the sun (faces it and nothing blocks the ray toward it).
pub(crate) fn reference(scene: &[Object], camera: &Camera, to_sun: Vec3, w: u32, h: u32) -> Vec<Option<(usize, bool)>> {
    let inv = camera.view_projection().inverse();
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let ndc = (Vec3::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32, 0.0) * 2.0 - 1.0).truncate();
            let a = inv * Vec4::new(ndc.x, ndc.y, -1.0, 1.0);
            let b = inv * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
            let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
            let d = (b - a).normalize();
            out.push(trace(scene, a, d, 0.0).map(|(t, n, i)| {
                let p = a + d * t;
                (i, n.dot(to_sun) > 0.0 && trace(scene, p + n * 1e-4, to_sun, 0.0).is_none())
            }));
        }
    }
    out
}

/// The reference's lit/shadowed classification where the GPU shows the same object as the
/// reference (`None` for background and for the silhouette pixels where rasterisation and the
/// ray tracer disagree on the object). Asserts those are under 2% of the covered pixels.
pub(crate) fn matched(gpu: &[f32], cpu: &[Option<(usize, bool)>]) -> Vec<Option<bool>> {
    let out: Vec<Option<bool>> = gpu
        .chunks(4)
        .zip(cpu)
        .map(|(px, r)| r.filter(|(i, _)| (px[1] - (*i as f32 + 1.0)).abs() < 0.25).map(|(_, lit)| lit))
        .collect();
    let covered = cpu.iter().filter(|r| r.is_some()).count();
    let kept = out.iter().filter(|r| r.is_some()).count();
    assert!(covered - kept <= covered / 50, "{} of {covered} pixels show another object", covered - kept);
    out
}

/// Misclassified fraction of the pixels covered in both images, and the covered count.
pub(crate) fn misclassified(gpu: &[f32], cpu: &[Option<bool>]) -> (f64, usize) {
    let (mut bad, mut covered) = (0usize, 0usize);
    for (px, r) in gpu.chunks(4).zip(cpu) {
        if let (Some(lit), true) = (r, px[1] > 0.5) {
            covered += 1;
            bad += ((px[0] > 0.5) != *lit) as usize;
        }
    }
    (bad as f64 / covered.max(1) as f64, covered)
}

/// Writes the classification image of a `size` x `size` render (see `save_classification`).
pub(crate) fn save_classification_sized(
    name: &str,
    gpu: &[f32],
    cpu: &[Option<bool>],
    size: u32,
) -> std::path::PathBuf {
    let mut img = Vec::with_capacity(gpu.len());
    for (px, r) in gpu.chunks(4).zip(cpu) {
        let v = (px[0].clamp(0.0, 1.0) * 200.0) as u8 + 30 * (px[1] > 0.5) as u8;
        img.extend_from_slice(&match (px[0] > 0.5, r) {
            (true, Some(false)) => [255, 0, 0, 255],
            (false, Some(true)) => [0, 0, 255, 255],
            _ => [v, v, v, 255],
        });
    }
    let path = glfx_tests::output_dir().join(format!("shadow-{name}-actual.png"));
    glfx_tests::compare::save_png(&path, &img, size, size);
    path
}
