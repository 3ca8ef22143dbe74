//! # gfx-gl
//!
//! The thin OpenGL 4.3 core layer of glfx:
//! - [`Context`]: a handle to a GL 4.3 context current on this thread, either adopted from a host
//!   ([`Context::from_loader`]) or created with its own SDL2 window or headless surface
//!   (`Context::new`, cargo feature `sdl`, on by default); KHR_debug on in debug builds;
//! - [`state`]: the one save/restore guard behind the effects' GL state contract;
//! - RAII wrappers ([`Buffer`], [`VertexArray`], [`Texture2D`], [`Framebuffer`], [`Program`],
//!   [`Query`]) that delete their GL object in `Drop` and hold an `Rc` of the context, so none can
//!   outlive it;
//! - the shader [`preprocess`]or (sections, includes, defines, line mapping) and the hot-reloading
//!   [`ShaderLibrary`];
//! - per-pass CPU/GPU [`timing`].
//!
//! Only the GL 4.3 core API is used; `tests/tests/gl43_only.rs` enforces it.
#![warn(missing_docs)]

pub mod buffer;
pub mod context;
pub mod counters;
pub mod debug;
pub mod error;
pub mod framebuffer;
pub mod mesh;
pub mod preprocess;
pub mod program;
pub mod query;
pub mod sampler;
pub mod shader_lib;
pub mod state;
pub mod texture;
pub mod texture_cube;
pub mod timing;
pub mod vertex_array;
#[cfg(feature = "sdl")]
pub mod window;

pub use buffer::{storage_barrier, Buffer, BufferTarget, BufferUsage, Pod};
pub use context::{AdoptOptions, Context, GlInfo};
pub use debug::DebugGroup;
pub use error::{GlError, Result};
pub use framebuffer::Framebuffer;
pub use mesh::GpuMesh;
pub use program::Program;
pub use query::{Query, QueryKind};
pub use sampler::Sampler;
pub use shader_lib::{Shader, ShaderLibrary};
pub use state::StateGuard;
pub use texture::{Filter, Texture2D, TextureDesc, TextureFormat, Wrap};
pub use texture_cube::TextureCube;
pub use timing::{PassTimer, TimingMode};
pub use vertex_array::VertexArray;
#[cfg(feature = "sdl")]
pub use window::{ContextConfig, SdlWindow};

/// The `gl` crate; with the `counting` feature, its functions glfx calls are counted.
#[cfg(not(feature = "counting"))]
pub use ::gl;
#[cfg(feature = "counting")]
pub mod gl;
