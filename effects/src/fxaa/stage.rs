//! FXAA as a post-chain stage: a display pass after tone mapping, one of the "aa" group.

use std::any::Any;

use glfx_gl::{Context, Framebuffer, Texture2D};

use super::{Fxaa, FxaaSettings};
use crate::post::stage::{settings_of, Needs, StageFrame, StageInfo};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(FxaaSettings);

impl Stage for Fxaa {
    fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        Fxaa::resize(self, size)
    }
    fn update(&mut self, settings: &dyn Any) -> Result<()> {
        self.set_settings(settings_of(Self::INFO.name, settings)?)
    }
    fn display(&mut self, _frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        self.apply(input, output)
    }
}

impl PostStage for Fxaa {
    type Settings = FxaaSettings;
    const INFO: StageInfo = StageInfo {
        name: "fxaa",
        about: "FXAA 3.11 anti-aliasing over the tone-mapped image",
        slot: Slot::Display,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["fxaa"],
        group: Some("aa"),
        key: None,
        label: "FXAA",
        on_by_default: false,
    };
    fn create(ctx: &Context, size: (u32, u32), settings: FxaaSettings) -> Result<Self> {
        Fxaa::new(ctx, size, settings)
    }
}
