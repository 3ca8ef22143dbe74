//! Spot and point shadows as a scene feature: off (or with no casting light), the lights shade
//! unshadowed.

use glfx_gl::Context;

use super::{LightShadowSettings, LightShadows};
use crate::features::{BenchRow, DeclaredFeature, FeatureInfo, FrameNeeds, SceneFeature, SceneFrame};
use crate::post::stage::{OneShape, StageTimer};
use crate::Result;

crate::stage_settings!(LightShadowSettings);

/// The maps' sizes are settings, not the frame's: nothing to resize.
impl OneShape for LightShadows {
    type Settings = LightShadowSettings;
    fn create(ctx: &Context, _size: (u32, u32), settings: LightShadowSettings) -> Result<Self> {
        LightShadows::new(ctx, settings)
    }
    fn resize_to(&mut self, _size: (u32, u32)) -> Result<()> {
        Ok(())
    }
    fn reconfigure(&mut self, settings: LightShadowSettings) -> Result<()> {
        self.set_settings(settings)
    }
}

impl SceneFeature for LightShadows {
    fn prepare(&mut self, frame: &SceneFrame, timer: &mut StageTimer) -> Result<bool> {
        // A scene with no casting light gets no pass: not even the timer's queries.
        if !frame.scene.punctual_lights().any(|l| l.shadows) {
            return Ok(self.render(frame.gpu, frame.scene, frame.camera));
        }
        Ok(timer.time("light-shadows", || self.render(frame.gpu, frame.scene, frame.camera)))
    }
}

impl DeclaredFeature for LightShadows {
    const INFO: FeatureInfo = FeatureInfo {
        name: "light-shadows",
        about: "shadows of the spot and point lights that cast them (a budget of the most visible)",
        key: Some('k'),
        label: "light shadows",
        on_by_default: true,
        needs: FrameNeeds { depth_prepass: false, sun: false },
        passes: &["light-shadows"],
        bench: BenchRow::Step("+light shadows"),
        debug_view: false,
        pareto: None,
    };
}
