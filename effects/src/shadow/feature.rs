//! The sun's shadow maps as a scene feature: drawn before the lit pass while the sun is up.

use glfx_gl::Context;

use super::{ShadowMap, ShadowSettings};
use crate::debug::OverlayMode;
use crate::features::{BenchRow, DeclaredFeature, FeatureInfo, FrameNeeds, SceneFeature, SceneFrame};
use crate::post::stage::{DebugTexture, OneShape, StageTimer};
use crate::Result;

crate::stage_settings!(ShadowSettings);

/// The map's resolution is a setting, not the frame's size: nothing to resize.
impl OneShape for ShadowMap {
    type Settings = ShadowSettings;
    fn create(ctx: &Context, _size: (u32, u32), settings: ShadowSettings) -> Result<Self> {
        ShadowMap::new(ctx, settings)
    }
    fn resize_to(&mut self, _size: (u32, u32)) -> Result<()> {
        Ok(())
    }
    fn reconfigure(&mut self, settings: ShadowSettings) -> Result<()> {
        self.set_settings(settings)
    }
}

impl SceneFeature for ShadowMap {
    fn prepare(&mut self, frame: &SceneFrame, timer: &mut StageTimer) -> Result<bool> {
        let Some(sun) = frame.sun else { return Ok(false) };
        Ok(timer.time("shadow", || self.render(frame.gpu, &sun, frame.camera)))
    }
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let mode = OverlayMode::Depth { power: 1.0 };
        vec![DebugTexture { name: "shadow depth", texture: self.depth_texture(), mode }]
    }
}

impl DeclaredFeature for ShadowMap {
    const INFO: FeatureInfo = FeatureInfo {
        name: "shadows",
        about: "the sun's cascaded shadow maps",
        key: Some('h'),
        label: "shadows",
        on_by_default: true,
        needs: FrameNeeds { depth_prepass: false, sun: true },
        passes: &["shadow"],
        bench: BenchRow::Step("+shadows"),
        debug_view: false,
        pareto: Some(&["shadow", "lit"]),
    };
}
