//! Image-based lighting as a scene feature: the frame's environment
//! ([`crate::features::Environment`]) turned into a cube and baked into the lit pass's maps,
//! again only when what it depends on changed (the sun, for a baked sky).


use glam::Vec3;
use glfx_gl::{Context, TextureCube, TextureFormat};

use super::{environment, Ibl, IblSettings};
use crate::features::{BenchRow, DeclaredFeature, Environment, FeatureInfo, FrameNeeds, SceneFeature, SceneFrame};
use crate::post::stage::{OneShape, StageTimer};
use crate::sky::SkySource;
use crate::Result;

crate::stage_settings!(IblSettings);

/// The face edge of an image environment's cube (it is also the skybox).
pub const IMAGE_CUBE_SIZE: u32 = 512;

/// What a bake depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum BakeKey {
    Sun(Option<(Vec3, Vec3)>),
    Fixed,
}

/// The environment cube, its maps, and what they were baked for.
pub struct ImageLighting {
    ctx: Context,
    settings: IblSettings,
    cube: Option<TextureCube>,
    /// The cube holds the environment itself (an image or a constant), not the baked sky.
    cube_is_environment: bool,
    ibl: Option<Ibl>,
    baked: Option<BakeKey>,
}

impl ImageLighting {
    /// Validates `settings`; the cube and the maps are made on the first
    /// [`SceneFeature::prepare`], from the frame's environment.
    pub fn new(ctx: &Context, settings: IblSettings) -> Result<ImageLighting> {
        settings.validate()?;
        Ok(ImageLighting { ctx: ctx.clone(), settings, cube: None, cube_is_environment: false, ibl: None, baked: None })
    }

    /// The maps for the lit pass, once baked.
    pub fn ibl(&self) -> Option<&Ibl> {
        self.ibl.as_ref().filter(|_| self.baked.is_some())
    }

    /// Makes or re-bakes the maps for `env` when needed.
    fn update(&mut self, env: &Environment, frame: &SceneFrame) -> Result<()> {
        if matches!(env, Environment::None) {
            return Ok(());
        }
        if self.ibl.as_ref().is_none_or(|i| i.settings() != &self.settings) {
            self.ibl = Some(Ibl::new(&self.ctx, self.settings.clone())?);
            self.baked = None;
        }
        let sun = frame.scene.sun;
        let key = match env {
            Environment::Sky => BakeKey::Sun(sun.map(|s| (s.direction, s.color * s.intensity))),
            _ => BakeKey::Fixed,
        };
        if self.baked == Some(key) {
            return Ok(());
        }
        if self.cube.is_none() {
            self.cube_is_environment = !matches!(env, Environment::Sky);
            self.cube = Some(match env {
                Environment::Sky => {
                    TextureCube::new(&self.ctx, self.settings.specular_size, TextureFormat::Rgba16f, 0, "env-sky")?
                }
                Environment::Uniform(c) => environment::uniform(&self.ctx, *c)?,
                Environment::Image(img) => environment::from_equirect(&self.ctx, img, IMAGE_CUBE_SIZE)?,
                Environment::None => unreachable!("returned above"),
            });
        }
        let cube = self.cube.as_ref().expect("made above");
        if let Environment::Sky = env {
            frame.sky.bake(cube, sun)?;
        }
        self.ibl.as_mut().expect("made above").bake(cube)?;
        self.baked = Some(key);
        Ok(())
    }
}

/// The maps' sizes are settings, not the frame's: nothing to resize.
impl OneShape for ImageLighting {
    type Settings = IblSettings;
    fn create(ctx: &Context, _size: (u32, u32), settings: IblSettings) -> Result<Self> {
        ImageLighting::new(ctx, settings)
    }
    fn resize_to(&mut self, _size: (u32, u32)) -> Result<()> {
        Ok(())
    }
    fn reconfigure(&mut self, settings: IblSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }
}

impl SceneFeature for ImageLighting {
    fn prepare(&mut self, frame: &SceneFrame, timer: &mut StageTimer) -> Result<bool> {
        timer.time("ibl-bake", || self.update(frame.environment, frame))?;
        Ok(self.ibl().is_some())
    }
    /// An image or constant environment is drawn as the sky.
    fn sky_source(&self, _sun: Option<glfx_core::Sun>) -> Option<SkySource<'_>> {
        let cube = self.cube.as_ref().filter(|_| self.cube_is_environment)?;
        Some(SkySource::Environment(cube, 1.0))
    }
}

impl DeclaredFeature for ImageLighting {
    const INFO: FeatureInfo = FeatureInfo {
        name: "ibl",
        about: "image-based lighting from the environment (off: the scene's constant ambient)",
        key: Some('i'),
        label: "image-based lighting",
        on_by_default: true,
        needs: FrameNeeds { depth_prepass: false, sun: false },
        passes: &["ibl-bake"],
        bench: BenchRow::OnPost,
        debug_view: false,
        pareto: None,
    };
}
