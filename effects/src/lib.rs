//! # glfx-effects
//!
//! Reusable OpenGL 4.3 special-effects passes for any GL 4.3 app. A host adopts the context it
//! made, borrows its own images and applies the chain:
//!
//! ```no_run
//! use glfx_effects::post::{PostChain, PostInput, PostSettings};
//! use glfx_gl::{AdoptOptions, Context, Framebuffer, Texture2D, TextureFormat};
//! # fn host(
//! #     get_proc_address: impl Fn(&str) -> *const std::ffi::c_void,
//! #     hdr_texture: u32,
//! #     (w, h): (u32, u32),
//! #     view_projection: glam::Mat4,
//! #     eye: glam::Vec3,
//! # ) -> glfx_effects::Result<()> {
//! // The host's GL 4.3 context is current on this thread: adopt it.
//! let ctx = unsafe { Context::from_loader(|s| get_proc_address(s), AdoptOptions::default())? };
//! // Borrow the host's HDR colour texture and its default framebuffer (never deleted by glfx).
//! let color = Texture2D::borrowed(&ctx, hdr_texture, w, h, TextureFormat::Rgba16f)?;
//! let screen = Framebuffer::borrowed(&ctx, 0, [0, 0, w as i32, h as i32])?;
//! // Bloom, scattering, the flare and tone mapping, in one pass over the host's image.
//! let mut post = PostChain::new(&ctx, (w, h), PostSettings::default())?;
//! post.apply(&PostInput::new(&color, view_projection, eye), &screen)?;
//! # Ok(())
//! # }
//! ```
//!
//! The context is adopted with [`glfx_gl::Context::from_loader`]; textures and framebuffers the
//! host owns are wrapped with [`glfx_gl::Texture2D::borrowed`], [`glfx_gl::Framebuffer::borrowed`]
//! and [`glfx_gl::Framebuffer::current`]; GL state is left as found. `docs/HOST.md` shows it for
//! an SDL host and for egui; [`post::PostChain`] is the assembled chain a host usually wants.
//!
//! ## Public API and versioning
//!
//! The public API is what these docs list: the modules below and their `pub` items, the
//! settings structs and their preset consts, [`EffectError`] and [`SHADERS`]. The GLSL files'
//! contents, uniform names and the exact pixels are not part of it; a change to them that keeps
//! the documented error bounds is not a breaking change. Until 1.0, a breaking change bumps
//! the minor version (0.1 -> 0.2), as Cargo's semver rules read 0.x versions.
//!
//! ## One shape
//!
//! ```text
//! Effect::new(ctx, size, settings) -> Result<Effect>
//! effect.resize(size) -> Result<()>
//! effect.apply(input, output) -> Result<()>
//! ```
//!
//! The struct owns its framebuffers and programs; `Drop` frees them. Settings are plain structs
//! whose `Default` is a named preset const and whose `validate` checks every documented range.
//! Shader variants come from `#define`s, so a disabled feature costs no shader branch. All GLSL
//! is embedded with `include_str!` and registered in the context's [`glfx_gl::ShaderLibrary`];
//! when the context allows hot reload and this crate's `src/` folder exists at run time, the same
//! files are read from disk and hot-reloaded.
//!
//! Every effect's `new`, `resize` and `apply` return `Result` (an invalid setting or a GL
//! failure is an error, never a panic). The post chain's effects are also stages
//! ([`post::Stage`], [`post::PostStage`]), and the scene's are scene features
//! ([`features::SceneFeature`], [`features::DeclaredFeature`]): the registries make, resize and
//! reconfigure both through [`post::stage::OneShape`] (implemented from the inherent `new`,
//! `resize` and `set_settings` by one `one_shape!` line), and a stage adds one of `layer` (a
//! texture folded into tone mapping) or `display` (a pass over the tone-mapped image), a
//! feature its `prepare`. A new one is one folder and one line in this file's `effects!` list
//! (`docs/ADDING_AN_EFFECT.md`).
//!
//! `apply`'s input is one value: the image, or one input struct where the pass reads more than
//! an image ([`ao::Ao::apply`] takes an [`ao::AoInput`]). Where a type whose `new` takes the
//! context departs from the shape, it is listed here with the reason; `effects/tests/one_shape.rs`
//! reads the sources and fails when a type departs without being listed, or is listed but no
//! longer departs.
//! - [`shadow::ShadowMap`] is `new(ctx, settings)` and `render(caster, sun, camera) -> bool`:
//!   the map's resolution is a setting ([`shadow::ShadowSettings::map_size`]), independent of the
//!   screen; it renders the scene rather than filtering an image, and returns whether it redrew.
//! - [`pbr::Pbr`] is `new(ctx, settings)` and `render(scene, frame, target)`: it draws geometry
//!   into the target's own size, so it has nothing to resize.
//! - [`flare::Flare`] needs a per-frame [`flare::Flare::query_visibility`] against the scene
//!   depth before `apply`, which also takes the sun's screen position and colour: the sun's
//!   visibility comes from an occlusion query read frames later.
//! - [`scattering::Scattering::apply`] takes the scene depth and the sun (screen position and
//!   colour) besides input and output; [`post::PostChain::apply`] bundles all of them in one
//!   [`post::PostInput`].
//! - [`smaa::Smaa::apply`] takes the input's display gamma: its blend runs in the linear light
//!   the encoded input decodes to.
//! - [`taa::Taa::apply`] takes a [`taa::TaaFrame`] (jitter, the cameras, motion vectors): the
//!   history is reprojected with them.
//! - [`ibl::Ibl`] and [`ibl::ImageLighting`] are `new(ctx, settings)` and bake on demand: the
//!   cubes' sizes are settings, independent of the screen, and they are baked when the
//!   environment changes, not filtered every frame.
//! - [`sky::Sky`] is `new(ctx)`, `draw(target, camera, source, display)` and `bake(cube, sun)`:
//!   the sky has no settings (the sun and the environment are the scene's) and draws where the
//!   target's depth is still the far plane.
//! - [`motion::MotionVectors`] is `new(ctx, size)` and `render(scene, depth, cameras, moved)`: no
//!   settings; it draws the scene items that moved, not an image.
//! - [`tonemap::LayerFold`] and [`tonemap::Blit`] are `new(ctx)` and one call each
//!   (`apply(input, layers, output)`, `copy(input, output)`): building blocks of the chain's
//!   tone-mapping pass, with no settings and no targets.
//! - [`hdr::HdrTarget`] and [`hdr::MsaaTarget`] are targets, not passes: `new(ctx, size, format)`.
//! - The debug views ([`debug::VertexView`], [`debug::TbnLines`], [`debug::BufferOverlay`],
//!   [`debug::TextOverlay`]) are `new(ctx)` and `draw` into the bound target: overlays with no
//!   settings and no targets.
//! - [`scene::GpuScene`] is `new(ctx, scene)`: the scene's upload, which the passes draw from,
//!   not a pass.
//! - [`light_shadows::LightShadows`] is `new(ctx, settings)` and `render(gpu, scene, camera)`:
//!   the maps' size is a setting, independent of the screen, and it renders the scene from the
//!   lights rather than filtering an image.
//! - [`lights::SceneLights`] is `new(ctx, size, settings)` and, as a scene feature, `prepare`:
//!   it packs and culls the scene's lights on the CPU for the lit pass and filters no image.
//! - [`features::FeatureSet`] is `new(ctx, size)`, then `begin(on, settings)` and
//!   `prepare(frame)` each frame: it holds the scene features, each made with its own settings
//!   on first use, and cannot fail until one is made.
//! - Helpers that cannot fail ([`common::FullscreenTriangle`],
//!   [`flare::visibility::VisibilityRing`], [`lights::LightBuffer`]) are `new(ctx)` and return
//!   their value directly.
//!
//! ## The GL state contract
//!
//! Every public pass and constructor (`new`, `resize`, `set_settings`, `apply`, `render`,
//! `query_visibility`, the chain's `apply`) leaves the GL state exactly as it found it: bindings
//! (framebuffers, program, VAO, buffers including indexed uniform/storage bindings 0-1, the 2-D
//! texture and sampler of units 0-11, unit 0's multisample texture, the active unit), enables (scissor, stencil, blend, depth,
//! cull, depth clamp, polygon offset, logic op, rasterizer discard, primitive restart, alpha to
//! coverage, sample mask, clip distances, `GL_FRAMEBUFFER_SRGB`), funcs and modes (depth, blend,
//! cull, front face, polygon mode and offset), masks, clear values, viewport, scissor box,
//! pixel-store state and, where the context has `glClipControl` (GL 4.5), the clip origin and
//! depth mode. It does not depend on host state either: it starts from a fixed baseline
//! (scissor off, colour mask on, blending off, fill polygons, GL's default clip origin and
//! depth mode, ...). Both halves come from one
//! guard, [`glfx_gl::StateGuard`]; `tests/tests/state_contract` sets about 45 pieces of state,
//! runs every pass, reads each piece back with `glGet*` and compares the output bit for bit.
//!
//! **Cost, and why it is recorded once.** The guard reads the host state with one burst of 89
//! `glGet*`/`glIsEnabled` queries at the start of the outermost public call (87 where the
//! context has no `glClipControl`), sets the baseline and writes the state back at the end: 232
//! GL calls in all (`tests/tests/counters.rs` counts
//! them); nested guards (each effect inside [`post::PostChain::apply`]) cost nothing.
//! On a driver with a command thread the first `glGet` waits for that thread to drain; doing all
//! of them before any glfx command is queued makes that one wait per call, never one between
//! passes. A shadow cache of the state would avoid the wait, but would be wrong as soon as the
//! host changed state behind it. Measured once on llvmpipe: 1.9 µs per outermost guard
//! (`cargo test --release -p glfx-tests --test state_contract -- --ignored --nocapture`), about
//! 0.003% of a 70 ms llvmpipe frame.
#![warn(missing_docs)]

/// Declares the effect modules, [`SHADERS`], the scene features' registry
/// ([`features::SCENE_FEATURES`]) and the post chain's ([`post::STAGES`]) from one list: a
/// scene feature is its folder plus one line under `features`, a post-chain stage its folder
/// plus one line under `stages` (`docs/ADDING_AN_EFFECT.md`).
macro_rules! effects {
    (
        modules: [$($m:ident),* $(,)?],
        features: [$($f:ident :: $ft:ident),* $(,)?],
        stages: [$($s:ident :: $t:ident),* $(,)?] $(,)?
    ) => {
        $(pub mod $m;)*
        $(pub mod $f;)*
        $(pub mod $s;)*

        /// Every module's GLSL files, by logical name (the path under `src/`).
        pub const SHADERS: &[&[(&str, &str)]] = &[$($m::SHADERS,)* $($f::SHADERS,)* $($s::SHADERS,)*];

        /// The scene features in the order their passes run.
        pub(crate) const FEATURE_ENTRIES: &[features::FeatureEntry] = &[$(features::entry::<$f::$ft>(),)*];

        /// The post chain's stages in chain order: layer stages in the order their layers
        /// apply, then display stages in the order they run.
        pub(crate) const STAGE_ENTRIES: &[post::stage::StageEntry] = &[$(post::stage::entry::<$s::$t>(),)*];
    };
}

effects! {
    modules: [common, scene, features, pbr, hdr, tonemap, debug, motion, sky],
    features: [lights::SceneLights, light_shadows::LightShadows, shadow::ShadowMap, ao::Ao, ibl::ImageLighting],
    stages: [
        motion_blur::MotionBlur,
        dof::Dof,
        chromatic_aberration::ChromaticAberration,
        vignette::Vignette,
        exposure::AutoExposure,
        bloom::Bloom,
        scattering::Scattering,
        flare::Flare,
        fxaa::Fxaa,
        smaa::Smaa,
        taa::Taa,
    ],
}

pub mod error;
pub mod post;

pub use error::{EffectError, Result};

use glfx_gl::{Context, Shader};

/// Registers this crate's shaders with the context's library and, when the context allows hot
/// reload (`ContextConfig::hot_reload`, [`glfx_gl::AdoptOptions::hot_reload`]), this crate's source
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
