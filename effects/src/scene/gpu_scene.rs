//! [`GpuScene`]: a [`Scene`] uploaded for batched drawing, and the draws every pass issues from
//! it (see the module docs of [`crate::scene`]).

use glam::Mat4;
use glfx_core::{Aabb, Scene, TextureId};
use glfx_gl::{gl, Buffer, BufferTarget, BufferUsage, Context, Texture2D, VertexArray};

use super::culling::draw_group_in;
use super::depth_stream::{depth_order, DepthCulling, DepthStream};
use super::draw::{multi_draw, DrawCommand, DrawGroup};
use super::groups::{front_to_back, group_bounds, group_commands, object_bounds, sorted_items, union};
use super::lod::{pool_meshes, LodTable};
use super::receiver_planes::{mesh_planes, receiver_planes, skippable, to_light, MeshPlane};
use super::upload::{object_data, set_layout, upload_textures};
use crate::Result;

/// The scene's geometry, textures and per-object data on the GPU.
pub struct GpuScene {
    ctx: Context,
    vao: VertexArray,
    _vertices: Buffer,
    _indices: Buffer,
    _instance_ids: Buffer,
    objects: Buffer,
    indirect: Buffer,
    commands: Vec<DrawCommand>,
    /// Scene item index of each object, in draw order.
    order: Vec<usize>,
    groups: Vec<DrawGroup>,
    /// World bounds of each group's objects (front-to-back order).
    group_bounds: Vec<Aabb>,
    /// World bounds of each object, by object index (shadow caster culling).
    object_bounds: Vec<Aabb>,
    /// Each object's receiver plane (flat, everything else on one side), by object index.
    receiver_planes: Vec<Option<glam::Vec3>>,
    /// The plane of each flat mesh without levels of detail (found once: it reads every vertex).
    mesh_planes: Vec<MeshPlane>,
    /// Object-space bounds of each mesh.
    mesh_bounds: Vec<Aabb>,
    /// Whether each mesh is closed (its back faces may be culled in depth passes).
    closed_meshes: Vec<bool>,
    depth: DepthStream,
    textures: Vec<Texture2D>,
    bounds: Aabb,
    triangles: usize,
    /// Changes on every transform update and level change (shadow caching).
    revision: u64,
    lod: LodTable,
    /// Each object's level of detail (0 = full).
    levels: Vec<u8>,
}

impl GpuScene {
    /// Uploads every mesh, texture and item of `scene`. A texture file that cannot be read falls
    /// back to a 1-pixel default with a warning naming the file.
    pub fn new(ctx: &Context, scene: &Scene) -> Result<GpuScene> {
        let _state = ctx.guard();
        scene.validate().map_err(|e| glfx_gl::GlError::Invalid { what: "scene".into(), message: e.to_string() })?;
        let (vertices, indices, lod) = pool_meshes(scene);
        let textures = upload_textures(ctx, scene)?;
        let mesh_bounds: Vec<Aabb> = scene.meshes.iter().map(|m| m.aabb()).collect();
        let item_bounds = object_bounds(scene, &(0..scene.items.len()).collect::<Vec<_>>(), &mesh_bounds);
        let order = sorted_items(scene, &item_bounds);
        let levels = vec![0u8; order.len()];
        let commands = lod.commands(scene, &order, &levels);
        let groups = group_commands(scene, &order);
        let vao = VertexArray::new(ctx, "scene");
        let vb = Buffer::with_data(ctx, BufferTarget::Vertex, &vertices, BufferUsage::Static, "scene-vertices");
        let ib = Buffer::with_data(ctx, BufferTarget::Index, &indices, BufferUsage::Static, "scene-indices");
        let ids: Vec<u32> = (0..order.len().max(1) as u32).collect();
        let idb = Buffer::with_data(ctx, BufferTarget::Vertex, &ids, BufferUsage::Static, "scene-object-ids");
        let objects = Buffer::with_data(
            ctx,
            BufferTarget::Storage,
            &object_data(scene, &order),
            BufferUsage::Dynamic,
            "scene-objects",
        );
        set_layout(&vao, &vb, &ib, &idb, &objects);
        // Closed at every level of detail.
        let closed_meshes: Vec<bool> = (0..scene.meshes.len())
            .map(|i| {
                let coarser = scene.lods.iter().filter(|l| l.mesh.0 as usize == i).flat_map(|l| &l.coarser);
                scene.meshes[i].is_closed() && coarser.into_iter().all(|c| c.mesh.is_closed())
            })
            .collect();
        let depth_commands = depth_order(scene, &order, &commands, &closed_meshes);
        let depth = DepthStream::new(ctx, &vertices, &ib, (&idb, &objects), depth_commands);
        let indirect =
            Buffer::with_data(ctx, BufferTarget::DrawIndirect, &commands, BufferUsage::Dynamic, "scene-commands");
        let triangles = commands.iter().map(|c| c.count as usize / 3).sum();
        let object_bounds: Vec<Aabb> = order.iter().map(|&i| item_bounds[i]).collect();
        let group_bounds = group_bounds(&groups, &object_bounds);
        let mesh_planes = mesh_planes(scene);
        let receiver_planes = receiver_planes(scene, &order, &object_bounds, &mesh_planes);
        let bounds = union(&object_bounds);
        Ok(GpuScene {
            ctx: ctx.clone(),
            vao,
            _vertices: vb,
            _indices: ib,
            _instance_ids: idb,
            objects,
            indirect,
            commands,
            order,
            groups,
            group_bounds,
            object_bounds,
            receiver_planes,
            mesh_planes,
            mesh_bounds,
            closed_meshes,
            depth,
            textures,
            bounds,
            triangles,
            revision: next_revision(),
            lod,
            levels,
        })
    }

    /// Re-uploads every object's matrices (one buffer write) after transforms changed.
    pub fn update_transforms(&mut self, scene: &Scene) {
        let _state = self.ctx.guard();
        self.revision = next_revision();
        self.objects.update(0, &object_data(scene, &self.order));
        self.object_bounds = object_bounds(scene, &self.order, &self.mesh_bounds);
        self.bounds = union(&self.object_bounds);
        self.group_bounds = group_bounds(&self.groups, &self.object_bounds);
        self.receiver_planes = receiver_planes(scene, &self.order, &self.object_bounds, &self.mesh_planes);
        self.depth.set_order(depth_order(scene, &self.order, &self.commands, &self.closed_meshes));
    }

    /// Chooses every object's level of detail for `camera` on a viewport `viewport_height`
    /// pixels tall: the coarsest level whose geometric error, projected at the object's
    /// nearest point, is at most `max_error_px` pixels (0: full detail). Meshes without levels
    /// ([`Scene::lods`](glfx_core::Scene)) stay full. When a choice changes, the draw commands
    /// are re-uploaded (20 bytes an object) and the revision moves, so a cached shadow map is
    /// redrawn; returns whether one did.
    pub fn select_lod(
        &mut self,
        scene: &Scene,
        camera: &glfx_core::Camera,
        viewport_height: u32,
        max_error_px: f32,
    ) -> bool {
        let levels = self.lod.choose(scene, &self.order, &self.object_bounds, camera, viewport_height, max_error_px);
        if levels == self.levels {
            return false;
        }
        let _state = self.ctx.guard();
        self.commands = self.lod.commands(scene, &self.order, &levels);
        self.levels = levels;
        self.indirect.update(0, &self.commands);
        self.depth.set_order(depth_order(scene, &self.order, &self.commands, &self.closed_meshes));
        self.triangles = self.commands.iter().map(|c| c.count as usize / 3).sum();
        self.revision = next_revision();
        true
    }

    /// Objects whose back faces a depth pass may cull: closed meshes with unmirrored transforms.
    pub fn closed_object_count(&self) -> usize {
        self.depth.closed_count()
    }

    /// Draws the objects for a depth-only pass into the clip volume of `clip_from_world` (a
    /// shadow cascade's orthographic light box) with the bound program, from the
    /// position-only stream (the program may read only `a_position` and the object attributes).
    /// `cull` may leave out back faces of closed objects, objects wholly to one side of the
    /// box or beyond its far plane (those in front of its near plane are kept: the pass clamps
    /// their depth) and receiver planes (`scene/receiver_planes.rs`). One multi-draw per run of
    /// kept commands; nothing is uploaded. Leaves face culling disabled.
    pub fn draw_depth(&self, cull: DepthCulling, clip_from_world: &glam::Mat4) {
        let (bounds, planes) = (&self.object_bounds, &self.receiver_planes);
        let light = to_light(clip_from_world);
        let keep = |object: usize| {
            let outside = cull.outside_box && bounds[object].outside_clip(clip_from_world, false);
            let plane = cull.receiver_planes && skippable(planes[object], light);
            !(outside || plane)
        };
        self.depth.draw_kept(cull.closed_back_faces, keep);
    }

    /// Objects the last depth draw drew (all of them after [`GpuScene::draw_depth`]).
    pub fn depth_objects_drawn(&self) -> usize {
        self.depth.drawn()
    }

    /// The groups' indices in draw order for a camera at `eye`: by features (one program per
    /// run), then front to back, so the depth test rejects hidden fragments before they are
    /// shaded. See [`front_to_back`].
    pub fn draw_order(&self, eye: glam::Vec3) -> Vec<usize> {
        front_to_back(&self.groups, &self.group_bounds, eye)
    }

    /// The draw groups, sorted by features then material.
    pub fn groups(&self) -> &[DrawGroup] {
        &self.groups
    }

    /// The uploaded texture for `id`.
    pub fn texture(&self, id: TextureId) -> Option<&Texture2D> {
        self.textures.get(id.0 as usize)
    }

    /// World bounds of all items.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// A value that changes on every transform update and level change, unique across scenes:
    /// what a cached shadow map was drawn for.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Triangles drawn per frame.
    pub fn triangle_count(&self) -> usize {
        self.triangles
    }

    /// Number of objects (items).
    pub fn object_count(&self) -> usize {
        self.commands.len()
    }

    /// The context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// Binds the VAO (with the object attributes) and the indirect buffer.
    pub fn bind(&self) {
        self.vao.bind();
        self.indirect.bind();
    }

    /// Draws `group` with the bound program (call [`GpuScene::bind`] first).
    pub fn draw_group(&self, group: &DrawGroup) {
        self.draw_commands(group.first, group.count);
    }

    /// [`GpuScene::draw_group`] of the group's objects whose bounds reach the clip volume of
    /// `clip_from_world` (the camera's view-projection; `scene/culling.rs`). Returns how many
    /// objects it drew.
    pub fn draw_group_in(&self, group: &DrawGroup, clip_from_world: &Mat4) -> usize {
        draw_group_in(group, &self.object_bounds, clip_from_world)
    }

    /// Draws every object with the bound program in one call (depth and debug passes).
    pub fn draw_all(&self) {
        self.bind();
        self.draw_commands(0, self.commands.len());
    }

    fn draw_commands(&self, first: usize, count: usize) {
        multi_draw(first, count);
    }

    /// Draws the items for which `per_item(item)` (which sets that item's uniforms) returns
    /// true, one `glUniform` of the object index and one draw call per item; the others are
    /// skipped. The program must be built with `NAIVE_DRAW` (it declares `uniform uint u_object`
    /// and reads the object buffer as the SSBO at binding 0).
    pub fn draw_items(&self, program: &glfx_gl::Program, mut per_item: impl FnMut(usize) -> bool) {
        self.bind();
        self.objects.bind_base(0);
        let loc = program.location("u_object");
        for (c, &item) in self.commands.iter().zip(&self.order) {
            if !per_item(item) {
                continue;
            }
            unsafe {
                gl::Uniform1ui(loc, c.base_instance);
                gl::DrawElementsBaseVertex(
                    gl::TRIANGLES,
                    c.count as i32,
                    gl::UNSIGNED_INT,
                    (c.first_index as usize * 4) as *const _,
                    c.base_vertex,
                );
            }
        }
    }
}

/// Source of [`GpuScene`] revisions: unique across scenes, new on every transform update.
static REVISIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

fn next_revision() -> u64 {
    REVISIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}
