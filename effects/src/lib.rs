//! # effects
//!
//! Reusable OpenGL 4.3 special-effects passes. Each effect lives in its own module with its GLSL
//! and pass setup, and has one shape:
//!
//! ```text
//! Effect::new(ctx, size, settings) -> Result<Effect>
//! effect.resize(size)
//! effect.apply(input, output)
//! ```
//!
//! The struct owns its framebuffers and programs; `Drop` frees them. Settings are plain structs
//! whose `Default` is a named preset const. Shader variants come from `#define`s, so a disabled
//! feature costs no shader branch. All GLSL is embedded with `include_str!` and registered in the
//! context's [`gfx_gl::ShaderLibrary`]; when this crate's `src/` folder exists at run time the
//! same files are read from disk and hot-reloaded.
#![warn(missing_docs)]

pub mod bloom;
pub mod common;
pub mod debug;
pub mod error;
pub mod flare;
pub mod hdr;
pub mod pbr;
pub mod post;
pub mod scattering;
pub mod shadow;
pub mod tonemap;

pub use error::{EffectError, Result};

use gfx_gl::{Context, Shader};

/// Every module's GLSL files, by logical name (the path under `src/`).
pub const SHADERS: &[&[(&str, &str)]] = &[
    common::SHADERS,
    pbr::SHADERS,
    shadow::SHADERS,
    hdr::SHADERS,
    tonemap::SHADERS,
    bloom::SHADERS,
    scattering::SHADERS,
    flare::SHADERS,
    debug::SHADERS,
];

/// Registers this crate's shaders with the context's library and, when the context allows hot
/// reload (`ContextConfig::hot_reload`, [`gfx_gl::AdoptOptions::hot_reload`]), this crate's source
/// folder as a hot-reload root when it exists. An adopted context without hot reload uses only
/// the embedded sources. Idempotent; every effect calls it from `new`.
pub fn register_shaders(ctx: &Context) {
    let lib = ctx.shaders();
    let mut lib = lib.borrow_mut();
    for files in SHADERS {
        lib.add_embedded(files);
    }
    if ctx.hot_reload() {
        lib.add_root(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/src")));
    }
}

/// Builds `name` with `defines` (name-value pairs) after registering the crate's shaders.
pub fn shader(ctx: &Context, name: &str, defines: &[(&str, String)]) -> Result<Shader> {
    register_shaders(ctx);
    let defines: Vec<(String, String)> = defines.iter().map(|(k, v)| ((*k).to_owned(), v.clone())).collect();
    Ok(Shader::load(ctx, name, &defines)?)
}
