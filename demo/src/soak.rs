//! stub
use anyhow::Result;
use demo::cli::Args;
pub fn run(_args: &Args, _scene: gfx_core::Scene) -> Result<()> {
    Ok(())
}
