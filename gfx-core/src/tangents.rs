//! Robust smooth normals and UV-derivative tangents.
//!
//! Everything here returns finite unit vectors for any input: zero-area
//! triangles, repeated or missing UVs, zero or NaN normals all fall back to
//! a well-defined direction instead of NaN (see three.js #18871, Bevy #10905).

use glam::{Vec2, Vec3, Vec4};

/// `v` normalised, or `fallback` when `v` is zero, tiny or not finite.
pub fn unit_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let len2 = v.length_squared();
    if len2.is_finite() && len2 > 1e-30 {
        let u = v / len2.sqrt();
        if u.is_finite() {
            return u;
        }
    }
    fallback
}

/// A unit vector orthogonal to unit `n`, chosen from the world axis least
/// aligned with `n` (ties prefer X, then Z). For `n = +Y` this is +X.
pub fn any_orthogonal(n: Vec3) -> Vec3 {
    let n = unit_or(n, Vec3::Y);
    let a = n.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        Vec3::X
    } else if a.z <= a.y {
        Vec3::Z
    } else {
        Vec3::Y
    };
    unit_or(axis - n * n.dot(axis), Vec3::X)
}

/// Gram-Schmidt `t` against normal `n` and pack it with handedness `w`
/// (reduced to exactly ±1; non-finite or zero means +1). Falls back to
/// [`any_orthogonal`] when `t` is (nearly) parallel to `n` or degenerate.
///
/// The projection is applied twice: when `t` is nearly parallel to `n`, one
/// pass leaves `n·t` at about `ε·|t|/|t - n(n·t)|` after normalising (2.5e-6
/// on a vertex of the bunny with top-down UVs); the second brings it back to
/// a few ulps ("twice is enough", Parlett/Kahan).
pub fn orthonormal_tangent(t: Vec3, n: Vec3, w: f32) -> Vec4 {
    let n = unit_or(n, Vec3::Y);
    let t = if t.is_finite() { t } else { Vec3::ZERO };
    let scale = t.length();
    let ortho = t - n * n.dot(t);
    let tangent = if ortho.length() > 1e-6 * scale.max(1e-30) && scale > 1e-30 {
        let once = unit_or(ortho, any_orthogonal(n));
        unit_or(once - n * n.dot(once), once)
    } else {
        any_orthogonal(n)
    };
    let w = if w < 0.0 { -1.0 } else { 1.0 };
    tangent.extend(w)
}

fn fetch(positions: &[Vec3], tri: &[u32]) -> Option<[usize; 3]> {
    let ix = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
    ix.iter().all(|&i| i < positions.len()).then_some(ix)
}

/// Area-weighted smooth normals (the un-normalised face cross product is the
/// weight). Out-of-range triangles are skipped; unreferenced vertices and
/// vertices with only zero-area faces get +Y.
pub fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let Some([a, b, c]) = fetch(positions, tri) else {
            continue;
        };
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        if face.is_finite() {
            for i in [a, b, c] {
                acc[i] += face;
            }
        }
    }
    acc.into_iter().map(|n| unit_or(n, Vec3::Y)).collect()
}

/// Per-triangle tangent (`dP/du`) and bitangent (`dP/dv`) directions, each
/// weighted by the triangle's area, or `None` for a degenerate UV mapping.
fn triangle_frame(p: [Vec3; 3], uv: [Vec2; 3]) -> Option<(Vec3, Vec3)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let r = d1.x * d2.y - d2.x * d1.y;
    let uv_scale = d1.length() * d2.length();
    if !r.is_finite() || r.abs() <= 1e-12 * uv_scale.max(1e-30) || r == 0.0 {
        return None;
    }
    let area = 0.5 * e1.cross(e2).length();
    let t = (e1 * d2.y - e2 * d1.y) * r.signum();
    let b = (e2 * d1.x - e1 * d2.x) * r.signum();
    let (t, b) = (unit_or(t, Vec3::ZERO), unit_or(b, Vec3::ZERO));
    (area.is_finite() && area > 0.0).then_some((t * area, b * area))
}

/// Tangents from UV derivatives, accumulated per vertex (area weighted),
/// Gram-Schmidt orthogonalised against the normal, with `w = ±1` from the
/// sign of the accumulated bitangent against `cross(N, T)`.
///
/// Vertices whose triangles are all degenerate (zero area, zero UV area,
/// duplicate UVs) or with no UVs at all (`uvs` shorter than `positions`) get
/// [`any_orthogonal`]`(N)` and w = +1. Missing normals are treated as +Y.
pub fn compute_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec4> {
    let n = positions.len();
    let mut tan = vec![Vec3::ZERO; n];
    let mut bit = vec![Vec3::ZERO; n];
    if uvs.len() >= n {
        for tri in indices.chunks_exact(3) {
            let Some(ix) = fetch(positions, tri) else {
                continue;
            };
            let p = ix.map(|i| positions[i]);
            let uv = ix.map(|i| uvs[i]);
            if let Some((t, b)) = triangle_frame(p, uv) {
                for i in ix {
                    tan[i] += t;
                    bit[i] += b;
                }
            }
        }
    }
    (0..n)
        .map(|i| {
            let normal = unit_or(normals.get(i).copied().unwrap_or(Vec3::Y), Vec3::Y);
            let t = orthonormal_tangent(tan[i], normal, 1.0);
            let w = if normal.cross(t.truncate()).dot(bit[i]) < 0.0 { -1.0 } else { 1.0 };
            t.truncate().extend(w)
        })
        .collect()
}
