//! FXAA as a post-chain stage: a display pass after tone mapping, one of the anti-aliasing group.


use glfx_gl::{Framebuffer, Texture2D};

use super::{Fxaa, FxaaSettings};
use crate::post::stage::{Needs, StageFrame, StageInfo};
use crate::post::{Group, PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(FxaaSettings);
crate::one_shape!(Fxaa, FxaaSettings);

impl Stage for Fxaa {
    fn display(&mut self, _frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        self.apply(input, output)
    }
}

impl PostStage for Fxaa {
    const INFO: StageInfo = StageInfo {
        name: "fxaa",
        about: "FXAA 3.11 anti-aliasing over the tone-mapped image",
        slot: Slot::Display,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["fxaa"],
        group: Some(Group::AntiAliasing),
        key: None,
        label: "FXAA",
        on_by_default: false,
    };
}
