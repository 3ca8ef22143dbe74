//! The scene's levels of detail on the GPU: every level of every mesh lives in the shared
//! vertex and index buffers, and an object's draw command points at the level chosen for the
//! camera ([`glfx_core::lod`]). Choosing is per object and per frame on the CPU; the commands
//! are re-uploaded only when a choice changes.

use glam::Mat3;
use glfx_core::lod::choose_level;
use glfx_core::{Aabb, Camera, Scene, Vertex};

use super::draw::DrawCommand;

/// Where one level of a mesh lies in the shared buffers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MeshRange {
    pub first_index: u32,
    pub count: u32,
    pub base_vertex: i32,
}

/// Every mesh's levels (finest first) and their errors.
pub(crate) struct LodTable {
    ranges: Vec<Vec<MeshRange>>,
    errors: Vec<Vec<f32>>,
}

/// Pools every level of every mesh, each reordered for the vertex cache: `(vertices, indices,
/// table)`.
pub(crate) fn pool_meshes(scene: &Scene) -> (Vec<Vertex>, Vec<u32>, LodTable) {
    let (mut vertices, mut indices) = (Vec::new(), Vec::new());
    let mut table = LodTable { ranges: Vec::new(), errors: Vec::new() };
    for (i, m) in scene.meshes.iter().enumerate() {
        let id = glfx_core::MeshId(i as u32);
        let coarser = scene.lods.iter().find(|l| l.mesh == id).map(|l| l.coarser.as_slice()).unwrap_or(&[]);
        let mut ranges = Vec::new();
        for mesh in std::iter::once(m).chain(coarser.iter().map(|c| &c.mesh)) {
            ranges.push(MeshRange {
                first_index: indices.len() as u32,
                count: mesh.indices.len() as u32,
                base_vertex: vertices.len() as i32,
            });
            // The GPU copy in vertex-cache order (glfx_core::vertex_cache): the same triangles.
            let (v, i) = glfx_core::vertex_cache::optimize(&mesh.interleaved(), &mesh.indices);
            vertices.extend(v);
            indices.extend(i);
        }
        table.ranges.push(ranges);
        table.errors.push(scene.lod_errors(id));
    }
    (vertices, indices, table)
}

impl LodTable {
    /// The draw commands of `order` (object → scene item) at `levels` (one per object).
    pub(crate) fn commands(&self, scene: &Scene, order: &[usize], levels: &[u8]) -> Vec<DrawCommand> {
        order
            .iter()
            .zip(levels)
            .enumerate()
            .map(|(object, (&item, &level))| {
                let r = self.ranges[scene.items[item].mesh.0 as usize][level as usize];
                DrawCommand {
                    count: r.count,
                    instance_count: 1,
                    first_index: r.first_index,
                    base_vertex: r.base_vertex,
                    base_instance: object as u32,
                }
            })
            .collect()
    }

    /// Each object's level for `camera` on a viewport `viewport_height` pixels tall: the
    /// coarsest whose error, projected at the nearest point of the object's bounding sphere
    /// (from `object_bounds`, the world bounds by object index), is at most `max_error_px`
    /// (0: full detail everywhere).
    pub(crate) fn choose(
        &self,
        scene: &Scene,
        order: &[usize],
        object_bounds: &[Aabb],
        camera: &Camera,
        viewport_height: u32,
        max_error_px: f32,
    ) -> Vec<u8> {
        order
            .iter()
            .zip(object_bounds)
            .map(|(&item, b)| {
                let it = &scene.items[item];
                let errors = &self.errors[it.mesh.0 as usize];
                if errors.len() < 2 || max_error_px.is_nan() || max_error_px <= 0.0 {
                    return 0;
                }
                let distance = b.center().distance(camera.position) - b.half_extent().length();
                let m = Mat3::from_mat4(it.transform);
                let scale = m.x_axis.length().max(m.y_axis.length()).max(m.z_axis.length());
                choose_level(errors, scale, distance, camera.fov_y, viewport_height, max_error_px) as u8
            })
            .collect()
    }
}
