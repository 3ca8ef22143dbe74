//! Chromatic aberration as a post-chain stage: an HDR pass before the layers and tone mapping.

use glfx_gl::{Framebuffer, Texture2D};

use super::{ChromaticAberration, ChromaticAberrationSettings};
use crate::post::stage::{Needs, StageFrame, StageInfo};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(ChromaticAberrationSettings);
crate::one_shape!(ChromaticAberration, ChromaticAberrationSettings);

impl Stage for ChromaticAberration {
    fn hdr(&mut self, _frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        self.apply(input, output)
    }
}

impl PostStage for ChromaticAberration {
    const INFO: StageInfo = StageInfo {
        name: "ca",
        about: "lateral chromatic aberration: red and blue parted along the radius, in pixels at the corner",
        slot: Slot::Hdr,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["ca"],
        group: None,
        key: Some('c'),
        label: "chromatic aberration",
        on_by_default: false,
    };
}
