//! MikkTSpace tangents: the tangent space that baked normal maps assume, and the one glTF 2.0
//! asks for when a mesh has no `TANGENT` ("client implementations SHOULD calculate tangents using
//! default MikkTSpace algorithms").
//!
//! Reference: Morten S. Mikkelsen, *Simulation of Wrinkled Surfaces Revisited*, MSc thesis,
//! University of Copenhagen, 2008; <http://www.mikktspace.com/> and its reference implementation
//! (`mikktspace.c`, shipped with Blender). The algorithm itself is the `mikktspace` crate's
//! translation of that C code, run with its default 180° angular threshold; this module adapts
//! glfx's indexed meshes to it and makes it safe on any input:
//!
//! - input is sanitised first: triangles with an index past the vertices are skipped, and so are
//!   triangles with two equal positions (the reference gives their corners the tangent of a
//!   non-degenerate triangle at the same vertex, which the merge below does too, but finds it by a
//!   linear search per corner: quadratic on a mesh of many such triangles); non-finite positions
//!   and UVs become zero, zero or non-finite normals become +Y, missing UVs are zero;
//! - the reference compares every pair of corners at a welded vertex (same position, normal and
//!   UV) and recurses once per corner there: a fan of 16 000 triangles round one vertex takes 12 s
//!   and, unoptimised, 2 000 overflow a 512 KiB stack. A mesh with a vertex of more than
//!   [`MAX_VALENCE`] corners, or whose squared valences add up to more than
//!   64 per corner plus 2²⁰, gets [`compute_tangents`] (linear) instead;
//! - the reference writes zero tangents for some sliver triangles (gltf-rs/mikktspace#30); those
//!   corners are ignored, and a vertex left with no usable corner gets
//!   [`orthonormal_tangent`]'s fallback ([`any_orthogonal`](crate::tangents::any_orthogonal) of
//!   its normal) with w = +1, so every output is finite, unit, orthogonal to the normal.

use crate::tangents::{compute_tangents, orthonormal_tangent, unit_or};
use glam::{Vec2, Vec3, Vec4};
use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The most triangle corners one welded vertex may have for MikkTSpace to run (see the module
/// docs); a cylinder cap of 512 segments is the largest fan that passes.
pub const MAX_VALENCE: usize = 512;

/// The mesh as the `mikktspace` crate reads it, with one output slot per triangle corner.
struct Corners {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[usize; 3]>,
    /// Unit tangent and w = ±1 per corner (`3 * face + vert`); `None` where the crate gave none or zero.
    out: Vec<Option<Vec4>>,
}

impl Corners {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.triangles[face][vert]
    }

    /// Whether MikkTSpace's cost stays near linear here: counts the corners of each vertex as the
    /// reference welds them (bitwise-equal position, normal and UV; -0 taken as +0).
    fn affordable(&self) -> bool {
        let corners = 3 * self.triangles.len();
        if corners >= i32::MAX as usize {
            return false; // The crate numbers corners with i32.
        }
        let mut valence: HashMap<[u32; 8], usize> = HashMap::with_capacity(corners);
        for &v in self.triangles.iter().flatten() {
            let (p, n, uv) = (self.positions[v] + 0.0, self.normals[v] + 0.0, self.uvs[v] + 0.0);
            let key = [p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y].map(f32::to_bits);
            *valence.entry(key).or_default() += 1;
        }
        let squares: usize = valence.values().map(|&k| k * k).sum();
        valence.values().all(|&k| k <= MAX_VALENCE) && squares <= 64 * corners + (1 << 20)
    }
}

impl ::mikktspace::Geometry for Corners {
    fn num_faces(&self) -> usize {
        self.triangles.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.vertex(face, vert)].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.vertex(face, vert)].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.vertex(face, vert)].to_array()
    }

    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        let t = Vec3::new(tangent[0], tangent[1], tangent[2]);
        let usable = t.is_finite() && t.length_squared() > 0.25;
        if let Some(slot) = self.out.get_mut(3 * face + vert) {
            *slot = usable.then(|| t.normalize().extend(if tangent[3] < 0.0 { -1.0 } else { 1.0 }));
        }
    }
}

/// MikkTSpace tangents, one per vertex: xyz unit and orthogonal to the (fallback) normal, w
/// exactly ±1 with `B = w * cross(N, T)`. Never panics and never returns NaN or Inf.
///
/// MikkTSpace gives one tangent per triangle *corner*. Corners of the same vertex agree except
/// where the vertex joins faces of opposite UV handedness (a mirror seam welded into one vertex)
/// or separate fans; MikkTSpace would split such a vertex, but glfx keeps one tangent per vertex,
/// so the first corner (in index order) fixes the handedness `w`, the corners with that `w` are
/// averaged, and the mean is re-orthonormalised against the vertex normal (the first corner's
/// tangent is kept if the mean vanishes). On unwelded triangle lists, which the glTF spec has in
/// mind, each vertex has one corner and the result is MikkTSpace's exactly.
///
/// Degenerate input gets a per-vertex fallback (see the module docs): a vertex with no usable
/// corner (only zero-area triangles, equal UVs, no triangles at all) gets
/// [`orthonormal_tangent`]`(0, N, +1)`; normals that are zero, NaN or missing count as +Y, missing
/// UVs as zero. A mesh that would make MikkTSpace quadratic (a vertex of more than
/// [`MAX_VALENCE`] corners) gets [`compute_tangents`] instead.
pub fn mikktspace_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec4> {
    let n = positions.len();
    let finite_or_zero = |p: Vec3| if p.is_finite() { p } else { Vec3::ZERO };
    let positions: Vec<Vec3> = positions.iter().copied().map(finite_or_zero).collect();
    let normals: Vec<Vec3> = (0..n).map(|i| unit_or(normals.get(i).copied().unwrap_or(Vec3::Y), Vec3::Y)).collect();
    let uv = |i: usize| uvs.get(i).copied().filter(|uv| uv.is_finite()).unwrap_or(Vec2::ZERO);
    let triangles: Vec<[usize; 3]> = indices
        .chunks_exact(3)
        .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
        .filter(|t| t.iter().all(|&i| i < n))
        .filter(|&[a, b, c]| {
            positions[a] != positions[b] && positions[b] != positions[c] && positions[a] != positions[c]
        })
        .collect();
    let mut mesh =
        Corners { out: vec![None; 3 * triangles.len()], uvs: (0..n).map(uv).collect(), positions, normals, triangles };
    if !mesh.affordable() {
        return compute_tangents(&mesh.positions, &mesh.normals, &mesh.uvs, indices);
    }
    if !mesh.triangles.is_empty() {
        // The crate is translated C with raw pointers: should it ever panic, the fallback stands.
        let ok = catch_unwind(AssertUnwindSafe(|| ::mikktspace::generate_tangents(&mut mesh)));
        if !matches!(ok, Ok(true)) {
            mesh.out.iter_mut().for_each(|t| *t = None);
        }
    }
    // Per vertex: the first usable corner's tangent and w, and the sum of the corners sharing that w.
    let mut first: Vec<Option<Vec4>> = vec![None; n];
    let mut sum = vec![Vec3::ZERO; n];
    for (corner, t) in mesh.out.iter().enumerate() {
        let (Some(t), v) = (*t, mesh.triangles[corner / 3][corner % 3]) else {
            continue;
        };
        let f = *first[v].get_or_insert(t);
        if f.w == t.w {
            sum[v] += t.truncate();
        }
    }
    (0..n)
        .map(|v| match first[v] {
            Some(f) => {
                let t = if sum[v].length_squared() > 1e-12 { sum[v] } else { f.truncate() };
                orthonormal_tangent(t, mesh.normals[v], f.w)
            }
            None => orthonormal_tangent(Vec3::ZERO, mesh.normals[v], 1.0),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;
    use crate::tangents::compute_tangents;

    /// Positions, normals, UVs and triangle indices.
    type Soup = (Vec<Vec3>, Vec<Vec3>, Vec<Vec2>, Vec<u32>);

    /// One tangent a vertex, each finite, unit and orthogonal to its (fallback) normal, w = ±1.
    fn assert_well_formed(what: &str, t: &[Vec4], normals: &[Vec3], n: usize) {
        assert_eq!(t.len(), n, "{what}");
        for (i, t) in t.iter().enumerate() {
            let normal = unit_or(normals.get(i).copied().unwrap_or(Vec3::Y), Vec3::Y);
            let (len, dot) = (t.truncate().length(), t.truncate().dot(normal));
            assert!(t.is_finite(), "{what}, vertex {i}: {t}");
            assert!((len - 1.0).abs() < 1e-5, "{what}, vertex {i}: |t| = {len}");
            assert!(dot.abs() < 1e-4, "{what}, vertex {i}: n·t = {dot}");
            assert!(t.w == 1.0 || t.w == -1.0, "{what}, vertex {i}: w = {}", t.w);
        }
    }

    /// A grid over the parallelogram `P(u, v) = u·a + v·b`, u and v in 0..1, as UVs (u, v).
    fn skewed_grid(a: Vec3, b: Vec3, cells: u32) -> Soup {
        let (mut p, mut uv, mut ix) = (vec![], vec![], vec![]);
        for r in 0..=cells {
            for c in 0..=cells {
                let q = Vec2::new(c as f32, r as f32) / cells as f32;
                p.push(a * q.x + b * q.y);
                uv.push(q);
            }
        }
        for r in 0..cells {
            for c in 0..cells {
                let i = r * (cells + 1) + c;
                ix.extend_from_slice(&[i, i + 1, i + cells + 2, i, i + cells + 2, i + cells + 1]);
            }
        }
        let n = vec![a.cross(b).normalize(); p.len()];
        (p, n, uv, ix)
    }

    #[test]
    fn a_plane_gets_the_analytic_tangent() {
        let m = primitives::plane(2.0, 3.0, 4, 2.0);
        let t = mikktspace_tangents(&m.positions, &m.normals, &m.uvs, &m.indices);
        for (got, want) in t.iter().zip(&m.tangents) {
            assert!((*got - *want).abs().max_element() < 1e-5, "{got} vs {want} (T = +X, w = +1)");
        }
        // A tilted parallelogram with non-orthogonal u and v: T is the direction of dP/du = a.
        let (a, b) = (Vec3::new(2.0, 0.5, -1.0), Vec3::new(0.7, 1.5, 0.4));
        let (p, normals, uv, ix) = skewed_grid(a, b, 3);
        let t = mikktspace_tangents(&p, &normals, &uv, &ix);
        for got in &t {
            let err = (got.truncate() - a.normalize()).abs().max_element();
            assert!(err < 1e-5 && got.w == 1.0, "{got} vs {} (err {err:e})", a.normalize());
        }
    }

    #[test]
    fn a_uv_sphere_is_unit_orthogonal_and_matches_uv_derivative_tangents() {
        let m = primitives::uv_sphere(1.0, 32, 16);
        let t = mikktspace_tangents(&m.positions, &m.normals, &m.uvs, &m.indices);
        assert_well_formed("sphere", &t, &m.normals, m.positions.len());
        let reference = compute_tangents(&m.positions, &m.normals, &m.uvs, &m.indices);
        // The angle between unit vectors, in degrees, from |a × b| (acos loses ~0.02° near 0 in f32).
        let degrees = |a: Vec4, b: Vec4| a.truncate().cross(b.truncate()).length().min(1.0).asin().to_degrees();
        let (mut to_reference, mut to_analytic) = (0.0f32, 0.0f32);
        for i in 0..t.len() {
            // Away from the poles (the pole vertices and the ring next to each) and the seam.
            if m.normals[i].y.abs() > 0.95 || m.uvs[i].x == 0.0 || m.uvs[i].x == 1.0 {
                continue;
            }
            assert_eq!((t[i].w, reference[i].w), (1.0, 1.0), "vertex {i}");
            to_reference = to_reference.max(degrees(t[i], reference[i]));
            to_analytic = to_analytic.max(degrees(t[i], m.tangents[i]));
        }
        // Measured: 0.82° to compute_tangents (its area weighting tilts it toward the poles on the
        // rings at |y| = 0.92; 0.26° at |y| = 0.71, 0 on the equator); 1.3e-5° to the analytic
        // azimuth direction, which MikkTSpace's angle weighting recovers on this symmetric mesh.
        assert!(to_reference < 1.0, "worst angle to compute_tangents {to_reference}°");
        assert!(to_analytic < 0.01, "worst angle to the analytic tangent {to_analytic}°");
    }

    #[test]
    fn mirrored_uvs_give_w_minus_one() {
        let mut m = primitives::plane(2.0, 2.0, 3, 1.0);
        m.uvs.iter_mut().for_each(|uv| uv.x = 1.0 - uv.x);
        let t = mikktspace_tangents(&m.positions, &m.normals, &m.uvs, &m.indices);
        for got in &t {
            assert_eq!(got.w, -1.0, "{got}");
            assert!((got.truncate() + Vec3::X).length() < 1e-5, "T follows increasing u, now -X: {got}");
        }
    }

    #[test]
    fn a_welded_mirror_seam_takes_the_first_corners_handedness() {
        // Two triangles share the edge 1-2; the second has its u mirrored, so w differs there.
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, 0.0, -1.0), Vec3::new(1.0, 0.0, -1.0)];
        let uv = [Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ZERO];
        for (indices, w) in [([0, 1, 2, 2, 1, 3], [1.0, 1.0, 1.0, -1.0]), ([2, 1, 3, 0, 1, 2], [1.0, -1.0, -1.0, -1.0])]
        {
            let t = mikktspace_tangents(&p, &[Vec3::Y; 4], &uv, &indices);
            assert_well_formed("seam", &t, &[Vec3::Y; 4], 4);
            assert_eq!(t.iter().map(|t| t.w).collect::<Vec<_>>(), w, "{indices:?}: {t:?}");
        }
    }

    #[test]
    fn degenerate_input_gets_finite_unit_fallbacks() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Z];
        let uv = [Vec2::ZERO, Vec2::X, Vec2::Y];
        let y3 = [Vec3::Y; 3];
        let nan = Vec3::splat(f32::NAN);
        let cases: Vec<(&str, Soup)> = vec![
            ("coincident corners", (vec![Vec3::ZERO, Vec3::ZERO, Vec3::X], y3.to_vec(), uv.to_vec(), vec![0, 1, 2])),
            ("collinear corners", (vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0], y3.to_vec(), uv.to_vec(), vec![0, 1, 2])),
            ("all UVs equal", (tri.to_vec(), y3.to_vec(), vec![Vec2::splat(0.5); 3], vec![0, 1, 2])),
            ("NaN and zero normals", (tri.to_vec(), vec![nan, Vec3::ZERO, Vec3::Y], uv.to_vec(), vec![0, 1, 2])),
            ("no normals, no UVs", (tri.to_vec(), vec![], vec![], vec![0, 1, 2])),
            (
                "NaN UV and position",
                (vec![nan, Vec3::X, Vec3::Z], y3.to_vec(), vec![Vec2::NAN, uv[1], uv[2]], vec![0, 1, 2]),
            ),
            ("empty indices", (tri.to_vec(), y3.to_vec(), uv.to_vec(), vec![])),
            (
                "indices past the vertices, partial triangle",
                (tri.to_vec(), y3.to_vec(), uv.to_vec(), vec![0, 1, 9, 0, 1]),
            ),
            ("no vertices", (vec![], vec![], vec![], vec![0, 1, 2])),
        ];
        for (name, (p, n, uv, ix)) in cases {
            let t = mikktspace_tangents(&p, &n, &uv, &ix);
            assert_well_formed(name, &t, &n, p.len());
        }
        // A degenerate triangle beside a good one: the shared vertices keep the good tangent.
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, 0.0, -1.0), Vec3::X];
        let t = mikktspace_tangents(&p, &[Vec3::Y; 4], &[uv[0], uv[1], uv[2], uv[1]], &[0, 1, 2, 1, 3, 2]);
        assert!(t.iter().all(|t| (*t - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-5), "{t:?}");
    }

    /// `count` cones side by side, each a fan of `k` triangles round its apex, with polar UVs
    /// (u = azimuth, v = radius) on irregularly spaced rim vertices.
    fn cones(count: u32, k: u32) -> Soup {
        let (mut p, mut uv, mut ix) = (vec![], vec![], vec![]);
        for c in 0..count {
            let base = p.len() as u32;
            p.push(Vec3::new(3.0 * c as f32, 1.0, 0.0));
            uv.push(Vec2::new(0.5, 0.0));
            for j in 0..=k {
                let f = (j as f32 / k as f32).powf(1.5);
                let a = 0.9 * std::f32::consts::TAU * f;
                p.push(Vec3::new(3.0 * c as f32 + a.cos(), 0.0, -a.sin()));
                uv.push(Vec2::new(f, 1.0));
            }
            ix.extend((0..k).flat_map(|j| [base, base + j + 1, base + j + 2]));
        }
        let n = crate::tangents::smooth_normals(&p, &ix);
        (p, n, uv, ix)
    }

    #[test]
    fn a_vertex_of_too_many_corners_gets_uv_derivative_tangents_instead() {
        for (count, k, fallback) in [(1, 400, false), (1, MAX_VALENCE as u32 + 1, true), (8, 500, true)] {
            let (p, n, uv, ix) = cones(count, k);
            let t = mikktspace_tangents(&p, &n, &uv, &ix);
            assert_well_formed("cones", &t, &n, p.len());
            let reference = compute_tangents(&p, &n, &uv, &ix);
            let worst = t.iter().zip(&reference).map(|(a, b)| (*a - *b).abs().max_element()).fold(0.0, f32::max);
            assert_eq!(worst < 1e-6, fallback, "{count} fans of {k}: {worst} off compute_tangents");
        }
    }
}
