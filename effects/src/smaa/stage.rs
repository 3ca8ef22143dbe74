//! SMAA as a post-chain stage: a display pass of the anti-aliasing group over the tone-mapped image.


use glfx_gl::{Framebuffer, Texture2D};

use super::{Smaa, SmaaSettings};
use crate::debug::OverlayMode;
use crate::post::stage::{DebugTexture, Needs, StageFrame, StageInfo};
use crate::post::{Group, PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(SmaaSettings);
crate::one_shape!(Smaa, SmaaSettings);

impl Stage for Smaa {
    fn display(&mut self, frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let gamma = frame.encode.gamma();
        self.apply(input, gamma, output)
    }
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let Some((edges, weights)) = self.intermediates() else { return Vec::new() };
        let color = OverlayMode::Color { scale: 1.0 };
        vec![
            DebugTexture { name: "smaa edges", texture: edges, mode: color },
            DebugTexture { name: "smaa weights", texture: weights, mode: color },
        ]
    }
}

impl PostStage for Smaa {
    const INFO: StageInfo = StageInfo {
        name: "smaa",
        about: "SMAA 1x anti-aliasing (edges, pattern weights, blending) over the tone-mapped image",
        slot: Slot::Display,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["smaa"],
        group: Some(Group::AntiAliasing),
        key: None,
        label: "SMAA",
        on_by_default: false,
    };
}
