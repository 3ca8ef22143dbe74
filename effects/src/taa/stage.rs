//! TAA as a post-chain stage: a display pass of the anti-aliasing group that needs the depth and the
//! previous frame.


use glam::Vec2;
use glfx_gl::{Framebuffer, Texture2D};

use super::{Taa, TaaFrame, TaaSettings};
use crate::debug::OverlayMode;
use crate::post::stage::{DebugTexture, Needs, StageFrame, StageInfo};
use crate::post::{Group, PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(
    TaaSettings,
    fn jitter(&self, frame: u64) -> Option<Vec2> {
        Some(TaaSettings::jitter(self, frame))
    }
);
crate::one_shape!(Taa, TaaSettings);

impl Stage for Taa {
    fn display(&mut self, frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let Some(depth) = frame.depth else { return Ok(()) };
        let gamma = frame.encode.gamma();
        let (motion, view_projection, jitter) = (frame.motion, frame.view_projection, frame.jitter);
        let taa = TaaFrame { depth, motion, view_projection, jitter, gamma };
        self.apply(input, &taa, output)
    }
    fn idle(&mut self) {
        self.reset();
    }
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let h = self.history_texture().map(|texture| DebugTexture { name: "taa history", texture, mode: OverlayMode::Color { scale: 1.0 } });
        h.into_iter().collect()
    }
}

impl PostStage for Taa {
    const INFO: StageInfo = StageInfo {
        name: "taa",
        about: "temporal anti-aliasing: jittered frames reprojected and accumulated (needs depth)",
        slot: Slot::Display,
        needs: Needs { depth: true, depth_target: false, history: true },
        passes: &["taa"],
        group: Some(Group::AntiAliasing),
        on_by_default: false,
        key: None,
        label: "TAA",
    };
}
