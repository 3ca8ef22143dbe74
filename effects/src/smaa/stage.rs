//! SMAA as a post-chain stage: a display pass of the "aa" group over the tone-mapped image.

use std::any::Any;

use glfx_gl::{Context, Framebuffer, Texture2D};

use super::{Smaa, SmaaSettings};
use crate::debug::OverlayMode;
use crate::post::stage::{settings_of, DebugTexture, Needs, StageFrame, StageInfo};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(SmaaSettings);

impl Stage for Smaa {
    fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        Smaa::resize(self, size)
    }
    fn update(&mut self, settings: &dyn Any) -> Result<()> {
        self.set_settings(settings_of(Self::INFO.name, settings)?)
    }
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
    type Settings = SmaaSettings;
    const INFO: StageInfo = StageInfo {
        name: "smaa",
        about: "SMAA 1x anti-aliasing (edges, pattern weights, blending) over the tone-mapped image",
        slot: Slot::Display,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["smaa"],
        group: Some("aa"),
        key: None,
        label: "SMAA",
        on_by_default: false,
    };
    fn create(ctx: &Context, size: (u32, u32), settings: SmaaSettings) -> Result<Self> {
        Smaa::new(ctx, size, settings)
    }
}
