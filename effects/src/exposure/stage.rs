//! Auto exposure as a post-chain stage: a meter, whose exposure the tone mapper applies.

use glfx_gl::Texture2D;

use super::{AutoExposure, ExposureSettings};
use crate::post::stage::{Needs, StageFrame, StageInfo, StageTimer};
use crate::post::{PostStage, Slot, Stage};
use crate::Result;

crate::stage_settings!(ExposureSettings);
crate::one_shape!(AutoExposure, ExposureSettings);

impl Stage for AutoExposure {
    fn meter(&mut self, frame: &StageFrame, timer: &mut StageTimer) -> Result<Option<&Texture2D>> {
        timer.time("auto-exposure", || self.meter(frame.color, frame.frame_time))?;
        Ok(Some(self.state()))
    }

    fn idle(&mut self) {
        // The next frame it meters does not follow this one: it sets the exposure at once.
        self.reset();
    }
}

impl PostStage for AutoExposure {
    const INFO: StageInfo = StageInfo {
        name: "auto-exposure",
        about: "a metered histogram (percentiles, compensation, min/max EV) adapted in time",
        slot: Slot::Meter,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["auto-exposure"],
        group: None,
        key: Some('u'),
        label: "auto exposure",
        on_by_default: false,
    };
}
