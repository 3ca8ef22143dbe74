//! CPU-side triangle meshes and the interleaved GPU vertex.

use crate::aabb::Aabb;
use crate::error::CoreError;
use crate::tangents;
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

/// One interleaved vertex as uploaded to the GPU (48 bytes, tightly packed).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Texture coordinate.
    pub uv: [f32; 2],
    /// Unit tangent in xyz; w = ±1 with `B = w * cross(N, T)`.
    pub tangent: [f32; 4],
}

impl Vertex {
    /// Size of one vertex in bytes (48).
    pub const STRIDE: usize = std::mem::size_of::<Vertex>();
    /// Byte offset of `position` (0).
    pub const OFFSET_POSITION: usize = std::mem::offset_of!(Vertex, position);
    /// Byte offset of `normal` (12).
    pub const OFFSET_NORMAL: usize = std::mem::offset_of!(Vertex, normal);
    /// Byte offset of `uv` (24).
    pub const OFFSET_UV: usize = std::mem::offset_of!(Vertex, uv);
    /// Byte offset of `tangent` (32).
    pub const OFFSET_TANGENT: usize = std::mem::offset_of!(Vertex, tangent);
}

const _: () = assert!(Vertex::STRIDE == 48);

/// An indexed triangle list with per-vertex attributes (CCW front faces).
///
/// `normals`, `uvs` and `tangents` are either empty (absent) or exactly as
/// long as `positions`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    /// Texture coordinates.
    pub uvs: Vec<Vec2>,
    /// Unit tangents (xyz) with handedness w = ±1 so that `B = w * cross(N, T)`.
    pub tangents: Vec<Vec4>,
    /// Triangle list indices into the vertex arrays.
    pub indices: Vec<u32>,
}

impl MeshData {
    /// Bounding box of the positions.
    pub fn aabb(&self) -> Aabb {
        Aabb::from_points(self.positions.iter().copied())
    }

    /// Number of whole triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The triangles as index triples (a trailing partial triangle is ignored).
    pub fn triangles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        self.indices.chunks_exact(3).map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
    }

    /// Checks attribute lengths, index count, index range and finiteness.
    pub fn validate(&self) -> Result<(), CoreError> {
        let n = self.positions.len();
        for (what, len) in [("normals", self.normals.len()), ("uvs", self.uvs.len()), ("tangents", self.tangents.len())]
        {
            if len != 0 && len != n {
                return Err(CoreError::mesh(format!("{len} {what} for {n} positions")));
            }
        }
        if self.triangle_count() * 3 != self.indices.len() {
            return Err(CoreError::mesh(format!("{} indices is not a whole number of triangles", self.indices.len())));
        }
        if let Some((i, &bad)) = self.indices.iter().enumerate().find(|(_, &ix)| ix as usize >= n) {
            return Err(CoreError::mesh(format!("index {i} is {bad} but there are only {n} vertices")));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(CoreError::mesh(format!("position {i} is not finite")));
        }
        Ok(())
    }

    /// True when the triangles bound a solid: with vertices welded by position (to 1e-6 of the
    /// mesh's size, so a seam's duplicated vertices weld) and degenerate triangles ignored, every directed edge `a→b` is matched by as many `b→a`. Seen
    /// from any direction, the nearest surface of such a mesh faces the viewer, so a depth-only
    /// pass may cull its back faces and draw the same depth (the shadow pass does). An empty
    /// mesh is not closed; two positions that round apart make it read as open, the safe side.
    pub fn is_closed(&self) -> bool {
        use std::collections::HashMap;
        let cell = (self.aabb().extent().max_element() * 1e-6).max(f32::MIN_POSITIVE);
        let mut weld: HashMap<[i64; 3], u32> = HashMap::new();
        let ids: Vec<u32> = self
            .positions
            .iter()
            .map(|p| {
                let n = weld.len() as u32;
                *weld.entry(p.to_array().map(|c| (c / cell).round() as i64)).or_insert(n)
            })
            .collect();
        let mut balance: HashMap<(u32, u32), i64> = HashMap::new();
        let mut faces = 0;
        for [a, b, c] in self.triangles() {
            let (Some(&a), Some(&b), Some(&c)) = (ids.get(a), ids.get(b), ids.get(c)) else { return false };
            if a == b || b == c || c == a {
                continue;
            }
            faces += 1;
            for (u, v) in [(a, b), (b, c), (c, a)] {
                // +1 for u→v, -1 for v→u, keyed by the unordered pair.
                let (key, d) = if u < v { ((u, v), 1) } else { ((v, u), -1) };
                *balance.entry(key).or_insert(0) += d;
            }
        }
        faces > 0 && balance.values().all(|&d| d == 0)
    }

    /// The plane of a flat mesh: `Some((n, d))` with unit `n` (the front side of its largest
    /// triangle) and `n·p = d` for every vertex a triangle uses, to 1e-5 of the mesh's size;
    /// `None` when a vertex leaves that plane or no triangle has an area. Whatever its winding,
    /// a flat mesh can shadow only what lies behind its plane as the light sees it: the shadow
    /// pass skips it when nothing does (`GpuScene`'s receiver planes).
    pub fn plane(&self) -> Option<(Vec3, f32)> {
        let tri = |[a, b, c]: [usize; 3]| {
            let p = |i: usize| self.positions.get(i).copied();
            Some((p(a)?, (p(b)? - p(a)?).cross(p(c)? - p(a)?)))
        };
        let (origin, largest) =
            self.triangles().filter_map(tri).max_by(|x, y| x.1.length_squared().total_cmp(&y.1.length_squared()))?;
        let n = largest.try_normalize()?;
        let d = n.dot(origin);
        let tol = self.aabb().extent().max_element() * 1e-5;
        let flat =
            self.triangles().flatten().all(|i| self.positions.get(i).is_some_and(|p| (n.dot(*p) - d).abs() <= tol));
        flat.then_some((n, d))
    }

    /// Recomputes `normals` as area-weighted averages of the face normals.
    /// Vertices with no usable face (unreferenced, or only zero-area faces)
    /// get +Y.
    pub fn compute_smooth_normals(&mut self) {
        self.normals = tangents::smooth_normals(&self.positions, &self.indices);
    }

    /// Recomputes `tangents` from the UV derivatives (see [`tangents::compute_tangents`]).
    /// Computes smooth normals first if the normals are missing.
    pub fn compute_tangents(&mut self) {
        if self.normals.len() != self.positions.len() {
            self.compute_smooth_normals();
        }
        self.tangents = tangents::compute_tangents(&self.positions, &self.normals, &self.uvs, &self.indices);
    }

    /// Interleaves the attributes. Missing ones are filled with defaults
    /// (normal +Y, uv 0, tangent +X with w = 1).
    pub fn interleaved(&self) -> Vec<Vertex> {
        (0..self.positions.len())
            .map(|i| Vertex {
                position: self.positions[i].to_array(),
                normal: self.normals.get(i).copied().unwrap_or(Vec3::Y).to_array(),
                uv: self.uvs.get(i).copied().unwrap_or(Vec2::ZERO).to_array(),
                tangent: self.tangents.get(i).copied().unwrap_or(Vec4::new(1.0, 0.0, 0.0, 1.0)).to_array(),
            })
            .collect()
    }

    /// Applies an affine transform: positions by `m`, normals by the cofactor
    /// (inverse-transpose direction, valid even for singular `m`), tangents by
    /// `m`'s 3x3 part, re-orthogonalised. A mirroring transform (negative
    /// determinant) flips tangent w and reverses the winding so front faces
    /// stay CCW.
    pub fn transform(&mut self, m: &Mat4) {
        for p in &mut self.positions {
            *p = m.transform_point3(*p);
        }
        let linear = Mat3::from_mat4(*m);
        let det = linear.determinant();
        let mirrored = det < 0.0;
        let cof = cofactor(linear) * if mirrored { -1.0 } else { 1.0 };
        for n in &mut self.normals {
            *n = tangents::unit_or(cof * *n, Vec3::Y);
        }
        let normals = &self.normals;
        for (i, t) in self.tangents.iter_mut().enumerate() {
            let n = normals.get(i).copied().unwrap_or(Vec3::Y);
            let w = if mirrored { -t.w } else { t.w };
            *t = tangents::orthonormal_tangent(linear * t.truncate(), n, w);
        }
        if mirrored {
            for tri in self.indices.chunks_exact_mut(3) {
                tri.swap(1, 2);
            }
        }
    }
}

/// Cofactor matrix: columns `b×c, c×a, a×b` of `m = [a b c]`, i.e. `det(m)·m⁻ᵀ`.
fn cofactor(m: Mat3) -> Mat3 {
    Mat3::from_cols(m.y_axis.cross(m.z_axis), m.z_axis.cross(m.x_axis), m.x_axis.cross(m.y_axis))
}

#[cfg(test)]
mod tests {
    use crate::primitives;

    #[test]
    fn solids_are_closed_and_open_or_flipped_meshes_are_not() {
        assert!(primitives::cube(1.0).is_closed(), "split normals, welded by position");
        assert!(primitives::uv_sphere(0.5, 64, 32).is_closed(), "seam and degenerate poles");
        assert!(primitives::cylinder(0.5, 1.0, 24).is_closed());
        assert!(!primitives::plane(2.0, 2.0, 2, 1.0).is_closed());
        let mut holed = primitives::cube(1.0);
        holed.indices.truncate(holed.indices.len() - 3);
        assert!(!holed.is_closed(), "one face missing");
        let mut flipped = primitives::cube(1.0);
        flipped.indices.swap(0, 1);
        assert!(!flipped.is_closed(), "one triangle wound the other way");
        assert!(!crate::mesh::MeshData::default().is_closed());
    }

    #[test]
    fn flat_meshes_have_a_plane_and_others_do_not() {
        use glam::{Mat4, Vec3};
        let (n, d) = primitives::plane(20.0, 20.0, 4, 1.0).plane().expect("the ground is flat");
        assert!((n - Vec3::Y).length() < 1e-6 && d.abs() < 1e-6, "{n} {d}");
        let mut tilted = primitives::plane(2.0, 2.0, 3, 1.0);
        tilted.transform(&(Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)) * Mat4::from_rotation_x(0.3)));
        let (n, d) = tilted.plane().expect("a moved plane is flat");
        assert!((n - Vec3::new(0.0, 0.3f32.cos(), 0.3f32.sin())).length() < 1e-5, "{n}");
        assert!((d - 0.3f32.cos()).abs() < 1e-5, "{d}");
        assert!(primitives::cube(1.0).plane().is_none());
        assert!(primitives::uv_sphere(0.5, 16, 8).plane().is_none());
        let mut bent = primitives::plane(2.0, 2.0, 2, 1.0);
        bent.positions[4].y += 1e-3; // the centre vertex of the 3x3 grid
        assert!(bent.plane().is_none(), "one vertex 1e-3 off a 2 m plane");
        assert!(crate::mesh::MeshData::default().plane().is_none());
    }
}
