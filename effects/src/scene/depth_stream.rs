//! The scene as depth-only passes (the shadow pass) draw it: positions only, from a tightly
//! packed stream of their own (12 bytes a vertex instead of the lit pass's 48), and the draw
//! commands reordered so that closed, unmirrored meshes come first. Their back faces may be
//! culled: the nearest surface of a closed mesh, seen from any direction, faces the viewer
//! ([`MeshData::is_closed`](glfx_core::MeshData::is_closed)), so the depth is the same.

use glam::Mat3;
use glfx_core::{Scene, Vertex};
use glfx_gl::{gl, Buffer, BufferTarget, BufferUsage, Context, VertexArray};

use super::culling::runs;
use super::draw::{multi_draw, DrawCommand};

/// What a depth pass may leave out: work that changes no shadow (the shadow settings' `cull_*`
/// fields decide, [`DepthCulling::of`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DepthCulling {
    /// Cull the back faces of closed meshes: seen from the light, a closed mesh's nearest
    /// surface faces it, so the depth is the same.
    pub closed_back_faces: bool,
    /// Skip objects wholly outside the light box's sides or beyond its far plane; those in
    /// front of its near plane must still be drawn (the pass clamps their depth).
    pub outside_box: bool,
    /// Skip flat casters that every other caster lies in front of, as the light sees them:
    /// they can shadow nothing, and their own surface faces the light, so it compares lit
    /// against the cleared far depth as it did against its own.
    pub receiver_planes: bool,
}

/// Positions, the shared indices and object ids, and the depth pass's command order.
pub(crate) struct DepthStream {
    vao: VertexArray,
    _positions: Buffer,
    indirect: Buffer,
    commands: Vec<DrawCommand>,
    /// The first `closed` commands may be drawn with back faces culled.
    closed: usize,
    /// Objects drawn by the last draw (diagnostics and tests).
    drawn: std::cell::Cell<usize>,
}

/// `commands` (in object order) with the cullable ones first, and their count.
pub(crate) fn depth_order(
    scene: &Scene,
    order: &[usize],
    commands: &[DrawCommand],
    closed_meshes: &[bool],
) -> (Vec<DrawCommand>, usize) {
    let cullable = |object: usize| {
        let item = &scene.items[order[object]];
        closed_meshes[item.mesh.0 as usize] && Mat3::from_mat4(item.transform).determinant() > 0.0
    };
    let (mut first, rest): (Vec<DrawCommand>, Vec<DrawCommand>) =
        commands.iter().partition(|c| cullable(c.base_instance as usize));
    let closed = first.len();
    first.extend(rest);
    (first, closed)
}

impl DepthStream {
    /// Uploads the positions of `vertices` and the depth command list.
    pub(crate) fn new(
        ctx: &Context,
        vertices: &[Vertex],
        indices: &Buffer,
        (ids, objects): (&Buffer, &Buffer),
        (commands, closed): (Vec<DrawCommand>, usize),
    ) -> DepthStream {
        let positions: Vec<[f32; 3]> = vertices.iter().map(|v| v.position).collect();
        let positions =
            Buffer::with_data(ctx, BufferTarget::Vertex, &positions, BufferUsage::Static, "scene-positions");
        let vao = VertexArray::new(ctx, "scene-depth");
        vao.attrib_f32(&positions, 0, 3, 12, 0);
        crate::common::bind_object_attributes(ids, objects);
        vao.set_index_buffer(indices);
        let indirect =
            Buffer::with_data(ctx, BufferTarget::DrawIndirect, &commands, BufferUsage::Dynamic, "scene-depth-commands");
        DepthStream { vao, _positions: positions, indirect, commands, closed, drawn: Default::default() }
    }

    /// Replaces the command order (after transforms changed which objects are mirrored);
    /// uploads only when it changed.
    pub(crate) fn set_order(&mut self, (commands, closed): (Vec<DrawCommand>, usize)) {
        if commands != self.commands {
            self.indirect.update(0, &commands);
            self.commands = commands;
        }
        self.closed = closed;
    }

    /// Commands whose back faces may be culled.
    pub(crate) fn closed_count(&self) -> usize {
        self.closed
    }

    /// Draws every object with the bound program; with `cull_closed`, the closed ones with back
    /// faces culled (face culling is left disabled).
    pub(crate) fn draw(&self, cull_closed: bool) {
        self.vao.bind();
        self.indirect.bind();
        split_draw(if cull_closed { self.closed } else { 0 }, self.commands.len());
        self.drawn.set(self.commands.len());
    }

    /// [`DepthStream::draw`] of the objects `keep` accepts (by object index), as one multi-draw
    /// per run of consecutive kept commands of the stored list: nothing is uploaded, so the
    /// driver never waits for a buffer the previous cascade's draws still read.
    pub(crate) fn draw_kept(&self, cull_closed: bool, keep: impl Fn(usize) -> bool) {
        let kept: Vec<bool> = self.commands.iter().map(|c| keep(c.base_instance as usize)).collect();
        if kept.iter().all(|&k| k) {
            return self.draw(cull_closed);
        }
        self.vao.bind();
        self.indirect.bind();
        let split = if cull_closed { self.closed } else { 0 };
        if split > 0 {
            unsafe {
                gl::Enable(gl::CULL_FACE);
                gl::CullFace(gl::BACK);
            }
            draw_runs(&kept[..split], 0);
            unsafe { gl::Disable(gl::CULL_FACE) };
        }
        draw_runs(&kept[split..], split);
        self.drawn.set(kept.iter().filter(|&&k| k).count());
    }

    /// Objects the last draw drew.
    pub(crate) fn drawn(&self) -> usize {
        self.drawn.get()
    }
}

/// One multi-draw per run of `true` in `kept`, whose first entry is command `first`.
fn draw_runs(kept: &[bool], first: usize) {
    for (start, count) in runs(kept) {
        multi_draw(first + start, count);
    }
}

/// The bound indirect buffer's first `split` commands with back faces culled, then the rest up to
/// `count` unculled.
fn split_draw(split: usize, count: usize) {
    if split > 0 {
        unsafe {
            gl::Enable(gl::CULL_FACE);
            gl::CullFace(gl::BACK);
        }
        multi_draw(0, split);
        unsafe { gl::Disable(gl::CULL_FACE) };
    }
    multi_draw(split, count - split);
}
