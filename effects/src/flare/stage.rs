//! The lens flare as a post-chain stage: an occlusion query against the scene depth, then the
//! sprites as a layer added texel for texel ([`Flare::LAYER`]).



use super::{Flare, FlareSettings};
use crate::post::stage::{Needs, StageFrame, StageInfo, StageTimer};
use crate::post::{PostStage, Slot, Stage};
use crate::tonemap::Layer;
use crate::Result;

crate::stage_settings!(FlareSettings);
crate::one_shape!(Flare, FlareSettings);

impl Stage for Flare {
    fn layer(&mut self, frame: &StageFrame, timer: &mut StageTimer) -> Result<Option<Layer<'_>>> {
        let (Some(depth), Some(target)) = (frame.depth, frame.depth_target) else { return Ok(None) };
        self.set_depth_convention(depth.convention);
        timer.time("flare-query", || self.query_visibility(target, &frame.sun));
        if !self.is_visible(&frame.sun) {
            return Ok(None);
        }
        let lens = timer.time("flare", || self.render_lens(&frame.sun, frame.sun_color))?;
        Ok(lens.map(|texture| Layer { texture, op: Flare::LAYER }))
    }
}

impl PostStage for Flare {
    const INFO: StageInfo = StageInfo {
        name: "flare",
        about: "lens flare faded by an occlusion query (needs depth)",
        slot: Slot::Layer,
        needs: Needs { depth: true, depth_target: true, history: false },
        passes: &["flare", "flare-query"],
        group: None,
        key: Some('f'),
        label: "lens flare",
        on_by_default: true,
    };
}
