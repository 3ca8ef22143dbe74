//! Depth of field as a post-chain stage: an HDR pass, before the layers and tone mapping, that
//! needs the scene depth.

use glfx_gl::{Framebuffer, Texture2D};

use super::{Dof, DofInput, DofSettings};
use crate::post::stage::{Needs, StageFrame, StageInfo};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(DofSettings);
crate::one_shape!(Dof, DofSettings);

impl Stage for Dof {
    fn hdr(&mut self, frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        // The chain runs a stage that needs depth only on a frame that has it.
        let Some(depth) = frame.depth else { return Ok(()) };
        self.apply(&DofInput { color: input, depth, view_projection: frame.view_projection }, output)
    }
}

impl PostStage for Dof {
    const INFO: StageInfo = StageInfo {
        name: "dof",
        about: "depth of field from a thin lens (focal length, f-number, focus distance, sensor)",
        slot: Slot::Hdr,
        needs: Needs { depth: true, depth_target: false, history: false },
        passes: &["dof"],
        group: None,
        key: Some('o'),
        label: "depth of field",
        on_by_default: false,
    };
}
