//! Motion blur as a post-chain stage: an HDR pass, before the layers and tone mapping, that
//! needs the scene depth and the previous frame's camera.

use glfx_gl::{Framebuffer, Texture2D};

use super::{MotionBlur, MotionBlurInput, MotionBlurSettings};
use crate::debug::OverlayMode;
use crate::post::stage::{DebugTexture, Needs, StageFrame, StageInfo};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(MotionBlurSettings);
crate::one_shape!(MotionBlur, MotionBlurSettings);

impl Stage for MotionBlur {
    fn hdr(&mut self, frame: &StageFrame, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        // The chain runs a stage that needs depth only on a frame that has it.
        let Some(depth) = frame.depth else { return Ok(()) };
        let (view_projection, jitter, motion) = (frame.view_projection, frame.jitter, frame.motion);
        self.blur_frame(&MotionBlurInput { color: input, depth, motion, view_projection, jitter, previous: None }, output)
    }
    fn idle(&mut self) {
        self.reset();
    }
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let v = self.velocity_texture();
        v.map(|texture| DebugTexture { name: "motion blur velocity", texture, mode: OverlayMode::Color { scale: 0.0625 } })
            .into_iter()
            .collect()
    }
}

impl PostStage for MotionBlur {
    const INFO: StageInfo = StageInfo {
        name: "motion-blur",
        about: "motion blur over the shutter (McGuire's reconstruction, tile max), camera and objects",
        slot: Slot::Hdr,
        needs: Needs { depth: true, depth_target: false, history: true },
        passes: &["motion-blur"],
        group: None,
        key: Some('m'),
        label: "motion blur",
        on_by_default: false,
    };
}
