//! The vignette as a post-chain stage: an HDR pass before the layers and tone mapping.

use glfx_gl::{Framebuffer, Texture2D};

use super::{tan_half_fov, Vignette, VignetteSettings};
use crate::post::stage::{Needs, StageFrame, StageInfo};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(VignetteSettings);
crate::one_shape!(Vignette, VignetteSettings);

impl Stage for Vignette {
    fn hdr(&mut self, frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        self.set_lens(tan_half_fov(frame.view_projection));
        self.apply(input, output)
    }
}

impl PostStage for Vignette {
    const INFO: StageInfo = StageInfo {
        name: "vignette",
        about: "the cos⁴ falloff of natural vignetting, from the camera's field of view",
        slot: Slot::Hdr,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["vignette"],
        group: None,
        key: Some('e'),
        label: "vignette",
        on_by_default: false,
    };
}
