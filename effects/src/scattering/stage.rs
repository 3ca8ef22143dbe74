//! Light scattering as a post-chain stage: a layer of rays, added ([`Scattering::LAYER`]).



use super::{Scattering, ScatteringSettings};
use crate::debug::OverlayMode;
use crate::post::stage::{DebugTexture, Needs, StageFrame, StageInfo, StageTimer};
use crate::post::{PostStage, Slot, Stage};
use crate::tonemap::Layer;
use crate::Result;

crate::stage_settings!(ScatteringSettings);
crate::one_shape!(Scattering, ScatteringSettings);

impl Stage for Scattering {
    fn layer(&mut self, frame: &StageFrame, timer: &mut StageTimer) -> Result<Option<Layer<'_>>> {
        let Some(depth) = frame.depth.filter(|_| self.is_visible(&frame.sun)) else { return Ok(None) };
        self.set_depth_convention(depth.convention)?;
        let rays = timer.time("scattering", || self.render_rays(depth.texture, &frame.sun, frame.sun_color));
        Ok(rays.map(|texture| Layer { texture, op: Scattering::LAYER }))
    }
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let shown = self.occlusion_texture().map(|texture| DebugTexture {
            name: "light / occlusion",
            texture,
            mode: OverlayMode::Color { scale: 1.0 },
        });
        shown.into_iter().collect()
    }
}

impl PostStage for Scattering {
    const INFO: StageInfo = StageInfo {
        name: "scattering",
        about: "volumetric light scattering from the sun (needs depth)",
        slot: Slot::Layer,
        needs: Needs { depth: true, depth_target: false, history: false },
        passes: &["scattering"],
        group: None,
        key: Some('v'),
        label: "light scattering",
        on_by_default: true,
    };
}
