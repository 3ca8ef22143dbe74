//! The scene's point and spot lights as a scene feature: off, the lit pass shades none; on, it
//! shades every one, directly or from the culled buffer.

use glfx_gl::Context;

use super::{FrameLights, LightBuffer, LightSettings};
use crate::features::{BenchRow, DeclaredFeature, FeatureInfo, FrameNeeds, SceneFeature, SceneFrame};
use crate::post::stage::{OneShape, StageTimer};
use crate::Result;

crate::stage_settings!(LightSettings);

/// What the last [`SceneFeature::prepare`] decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Path {
    None,
    Direct,
    Buffer,
}

/// The point and spot lights of the frame's scene, made ready for the lit pass.
pub struct SceneLights {
    ctx: Context,
    settings: LightSettings,
    size: (u32, u32),
    buffer: Option<LightBuffer>,
    path: Path,
}

impl SceneLights {
    /// Validates `settings`; the buffer is made when a scene first has more than
    /// [`LightSettings::direct_up_to`] lights.
    pub fn new(ctx: &Context, size: (u32, u32), settings: LightSettings) -> Result<SceneLights> {
        settings.validate()?;
        Ok(SceneLights { ctx: ctx.clone(), settings, size, buffer: None, path: Path::None })
    }

    /// How the lit pass gets the lights this frame.
    pub fn frame_lights(&self) -> FrameLights<'_> {
        match (self.path, &self.buffer) {
            (Path::Direct, _) => FrameLights::Direct,
            (Path::Buffer, Some(b)) => FrameLights::Buffer(b),
            _ => FrameLights::None,
        }
    }

    /// The buffer, once a scene needed one.
    pub fn buffer(&self) -> Option<&LightBuffer> {
        self.buffer.as_ref()
    }
}

impl OneShape for SceneLights {
    type Settings = LightSettings;
    fn create(ctx: &Context, size: (u32, u32), settings: LightSettings) -> Result<Self> {
        SceneLights::new(ctx, size, settings)
    }
    fn resize_to(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        Ok(())
    }
    fn reconfigure(&mut self, settings: LightSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }
}

impl SceneFeature for SceneLights {
    /// Times one CPU step, `light-list`: the scene's lights checked and counted and, above
    /// [`LightSettings::direct_up_to`], packed, culled and uploaded.
    fn prepare(&mut self, frame: &SceneFrame, timer: &mut StageTimer) -> Result<bool> {
        // A scene with no light gets no pass: not even the timer's queries.
        if frame.scene.punctual_lights().next().is_none() {
            self.path = Path::None;
            return Ok(false);
        }
        let (ctx, settings, size) = (&self.ctx, &self.settings, self.size);
        let (buffer, path) = (&mut self.buffer, &mut self.path);
        timer.time("light-list", || {
            *path = match frame.scene.punctual_lights().count() {
                0 => Path::None,
                n if n <= settings.direct_up_to => Path::Direct,
                _ => Path::Buffer,
            };
            if *path == Path::Buffer {
                let buffer = buffer.get_or_insert_with(|| LightBuffer::new(ctx));
                buffer.update(frame.scene, frame.camera, size, settings, settings.culling);
            }
        });
        Ok(self.path != Path::None)
    }
}

impl DeclaredFeature for SceneLights {
    const INFO: FeatureInfo = FeatureInfo {
        name: "lights",
        about: "the scene's point and spot lights, culled per cluster above a few (off: sun and ambient only)",
        key: Some('l'),
        label: "point and spot lights",
        on_by_default: true,
        needs: FrameNeeds { depth_prepass: false, sun: false },
        passes: &["light-list"],
        bench: BenchRow::Step("+lights"),
        debug_view: false,
        pareto: None,
    };
}
