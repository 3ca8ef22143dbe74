//! The scene's environment (`--environment`): what the sky pass draws and what image-based
//! lighting bakes. A `.hdr` file is read before the GL context exists (a bad one is a usage
//! error naming the file); the baked sky is re-baked only when the sun changes.

use std::sync::{Arc, OnceLock};

use anyhow::Result;
use glam::Vec3;
use glfx::cli::{Args, EnvironmentArg, UNIFORM_RADIANCE};
use glfx_core::{HdrImage, Sun};
use glfx_effects::ibl::{environment, Ibl, IblSettings};
use glfx_effects::sky::{Sky, SkySource};
use glfx_gl::{Context, TextureCube, TextureFormat};

/// The face edge of a loaded `.hdr`'s cube (it is also the skybox).
const IMAGE_CUBE_SIZE: u32 = 512;

/// The environment a renderer lights with.
#[derive(Clone, Debug)]
pub enum EnvSource {
    /// The sky pass, baked.
    Sky,
    /// No IBL: the scene's constant ambient.
    None,
    /// A constant radiance.
    Uniform(Vec3),
    /// An equirect image.
    Image(Arc<HdrImage>),
}

static LOADED: OnceLock<(std::path::PathBuf, Arc<HdrImage>)> = OnceLock::new();

/// Reads `--environment`'s file, if any (once per process); the error names the file.
pub fn load(args: &Args) -> Result<EnvSource> {
    Ok(match args.environment() {
        EnvironmentArg::Sky => EnvSource::Sky,
        EnvironmentArg::None => EnvSource::None,
        EnvironmentArg::Uniform => EnvSource::Uniform(Vec3::splat(UNIFORM_RADIANCE)),
        EnvironmentArg::Hdr(path) => {
            if let Some((_, img)) = LOADED.get().filter(|(p, _)| *p == path) {
                return Ok(EnvSource::Image(img.clone()));
            }
            let img = glfx_core::load_hdr(&path).map_err(|e| anyhow::anyhow!("--environment {e}"))?;
            if img.replaced > 0 {
                eprintln!(
                    "warning: --environment {}: {} values were NaN, negative or above 65504 and were replaced",
                    path.display(),
                    img.replaced
                );
            }
            let img = Arc::new(img);
            let _ = LOADED.set((path, img.clone()));
            EnvSource::Image(img)
        }
    })
}

/// What a bake depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum BakeKey {
    Sun(Option<(Vec3, Vec3)>),
    Fixed,
}

/// The environment cube, its IBL maps, and what they were baked for.
pub struct Lighting {
    source: EnvSource,
    cube: Option<TextureCube>,
    ibl: Option<Ibl>,
    baked: Option<BakeKey>,
}

impl Lighting {
    /// Allocates nothing yet: the maps are made on the first [`Lighting::update`].
    pub fn new(source: EnvSource) -> Lighting {
        Lighting { source, cube: None, ibl: None, baked: None }
    }

    /// Makes or re-bakes the maps for `settings` and `sun` when needed.
    pub fn update(&mut self, ctx: &Context, sky: &Sky, settings: &IblSettings, sun: Option<Sun>) -> Result<()> {
        if matches!(self.source, EnvSource::None) {
            return Ok(());
        }
        if self.ibl.as_ref().is_none_or(|i| i.settings() != settings) {
            self.ibl = Some(Ibl::new(ctx, settings.clone())?);
            self.baked = None;
        }
        let key = match self.source {
            EnvSource::Sky => BakeKey::Sun(sun.map(|s| (s.direction, s.color * s.intensity))),
            _ => BakeKey::Fixed,
        };
        if self.baked == Some(key) {
            return Ok(());
        }
        if self.cube.is_none() {
            self.cube = Some(match &self.source {
                EnvSource::Sky => TextureCube::new(ctx, settings.specular_size, TextureFormat::Rgba16f, 0, "env-sky")?,
                EnvSource::Uniform(c) => environment::uniform(ctx, *c)?,
                EnvSource::Image(img) => environment::from_equirect(ctx, img, IMAGE_CUBE_SIZE)?,
                EnvSource::None => unreachable!("returned above"),
            });
        }
        let cube = self.cube.as_ref().expect("made above");
        if let EnvSource::Sky = self.source {
            sky.bake(cube, sun)?;
        }
        self.ibl.as_mut().expect("made above").bake(cube)?;
        self.baked = Some(key);
        Ok(())
    }

    /// The maps for the lit pass, once baked.
    pub fn ibl(&self) -> Option<&Ibl> {
        self.ibl.as_ref().filter(|_| self.baked.is_some())
    }

    /// What the sky pass draws: the environment itself when it is an image or a constant.
    pub fn sky_source(&self, sun: Option<Sun>) -> SkySource<'_> {
        match (&self.source, &self.cube) {
            (EnvSource::Uniform(_) | EnvSource::Image(_), Some(cube)) => SkySource::Environment(cube, 1.0),
            _ => SkySource::Gradient(sun),
        }
    }
}
