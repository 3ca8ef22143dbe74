//! Bloom as a post-chain stage: a layer, mixed or added by [`Bloom::blend`].



use super::{Bloom, BloomSettings};
use crate::debug::OverlayMode;
use crate::post::stage::{DebugTexture, Needs, StageFrame, StageInfo, StageTimer};
use crate::post::{PostStage, Slot, Stage};
use crate::tonemap::Layer;
use crate::Result;

crate::stage_settings!(BloomSettings);
crate::one_shape!(Bloom, BloomSettings);

impl Stage for Bloom {
    fn layer(&mut self, frame: &StageFrame, timer: &mut StageTimer) -> Result<Option<Layer<'_>>> {
        let op = self.blend();
        Ok(timer.time("bloom", || self.render(frame.color)).map(|texture| Layer { texture, op }))
    }
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let bright = self.bright_texture().map(|t| ("bright pass", t, 1.0));
        let mip = self.mip_textures().get(2).copied().map(|t| ("bloom mip 2", t, 4.0));
        let shown = bright.into_iter().chain(mip);
        shown.map(|(name, texture, scale)| DebugTexture { name, texture, mode: OverlayMode::Color { scale } }).collect()
    }
}

impl PostStage for Bloom {
    const INFO: StageInfo = StageInfo {
        name: "bloom",
        about: "bloom (bright pass or mip chain, folded into tone mapping)",
        slot: Slot::Layer,
        needs: Needs { depth: false, depth_target: false, history: false },
        passes: &["bloom"],
        group: None,
        key: Some('b'),
        label: "bloom",
        on_by_default: true,
    };
}
