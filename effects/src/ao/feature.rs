//! Ambient occlusion as a scene feature: GTAO of the depth prepass, for the lit pass's ambient
//! term.


use glfx_gl::Texture2D;

use super::{Ao, AoInput, AoSettings};
use crate::features::{BenchRow, DeclaredFeature, FeatureInfo, FrameNeeds, SceneFeature, SceneFrame};
use crate::post::stage::StageTimer;
use crate::Result;

crate::stage_settings!(AoSettings);
crate::one_shape!(Ao, AoSettings);

impl SceneFeature for Ao {
    fn prepare(&mut self, frame: &SceneFrame, timer: &mut StageTimer) -> Result<bool> {
        let Some(depth) = frame.depth else { return Ok(false) };
        let input = AoInput { depth, projection: frame.jittered.projection(), normals: None };
        Ok(timer.time("ao", || self.render(&input))?.is_some())
    }
    fn debug_view(&self) -> Option<&Texture2D> {
        self.texture()
    }
}

impl DeclaredFeature for Ao {
    const INFO: FeatureInfo = FeatureInfo {
        name: "ao",
        about: "ambient occlusion (GTAO from a depth prepass) on the ambient term",
        key: None,
        label: "ambient occlusion",
        on_by_default: false,
        needs: FrameNeeds { depth_prepass: true, sun: false },
        passes: &["ao"],
        bench: BenchRow::OnPost,
        debug_view: true,
        pareto: Some(&["depth-prepass", "ao"]),
    };
}
