//! What the shadow pass draws: [`ShadowCaster`], and the GPU scene as one.

use glam::Mat4;
use glfx_core::Aabb;

use super::settings::ShadowSettings;
use crate::scene::{DepthCulling, GpuScene};

/// Something that can draw shadow-casting geometry with the currently bound program (it binds
/// its own VAO with the object attributes, `common::bind_object_attributes`, and issues the draws).
pub trait ShadowCaster {
    /// Draws every caster with the bound program (`common/object.glsl` inputs).
    fn draw_geometry(&self);
    /// Draws the casters for the depth pass of one cascade whose light box is the clip volume
    /// of `clip_from_world`; the program reads only `a_position` and the object index. `cull`
    /// says what the caster may leave out (each leaves the shadows as they were); it must leave
    /// face culling disabled. The default draws [`draw_geometry`](Self::draw_geometry) whole.
    fn draw_depth(&self, cull: DepthCulling, clip_from_world: &Mat4) {
        let _ = (cull, clip_from_world);
        self.draw_geometry();
    }
    /// World bounds of every caster.
    fn bounds(&self) -> Aabb;
    /// A value that changes whenever the casters' geometry or transforms change, unique across
    /// casters; `None` (the default) means unknown, and the map is redrawn every frame.
    fn revision(&self) -> Option<u64> {
        None
    }
}

// Here rather than in `scene/`, which knows nothing of the shadow settings.
impl DepthCulling {
    /// The culling `settings` allow.
    pub fn of(settings: &ShadowSettings) -> DepthCulling {
        DepthCulling {
            closed_back_faces: settings.cull_closed_back_faces && !settings.cull_front_faces,
            outside_box: settings.cull_casters,
            receiver_planes: settings.cull_receiver_planes,
        }
    }
}

impl ShadowCaster for GpuScene {
    fn draw_geometry(&self) {
        self.draw_all();
    }

    fn draw_depth(&self, cull: DepthCulling, clip_from_world: &Mat4) {
        GpuScene::draw_depth(self, cull, clip_from_world);
    }

    fn bounds(&self) -> Aabb {
        GpuScene::bounds(self)
    }

    fn revision(&self) -> Option<u64> {
        Some(GpuScene::revision(self))
    }
}
