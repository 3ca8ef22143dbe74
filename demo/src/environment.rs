//! The scene's environment (`--environment`): what the sky pass draws and what image-based
//! lighting bakes (`glfx_effects::ibl::ImageLighting`). A `.hdr` file is read before the GL
//! context exists (a bad one is a usage error naming the file).

use std::sync::{Arc, OnceLock};

use anyhow::Result;
use glam::Vec3;
use glfx::cli::{Args, EnvironmentArg, UNIFORM_RADIANCE};
use glfx_core::HdrImage;
use glfx_effects::features::Environment;

static LOADED: OnceLock<(std::path::PathBuf, Arc<HdrImage>)> = OnceLock::new();

/// Reads `--environment`'s file, if any (once per process); the error names the file.
pub fn load(args: &Args) -> Result<Environment> {
    Ok(match args.environment() {
        EnvironmentArg::Sky => Environment::Sky,
        EnvironmentArg::None => Environment::None,
        EnvironmentArg::Uniform => Environment::Uniform(Vec3::splat(UNIFORM_RADIANCE)),
        EnvironmentArg::Hdr(path) => {
            if let Some((_, img)) = LOADED.get().filter(|(p, _)| *p == path) {
                return Ok(Environment::Image(img.clone()));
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
            Environment::Image(img)
        }
    })
}
