//! # gfx-gl
//!
//! The thin OpenGL 4.3 core layer of glfx:
//! - [`Context`]: an SDL2 window (or a headless one through SDL's `offscreen` driver) with a GL 4.3
//!   core context, KHR_debug on in debug builds;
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
pub mod debug;
pub mod error;
pub mod framebuffer;
pub mod mesh;
pub mod preprocess;
pub mod program;
pub mod query;
pub mod sampler;
pub mod shader_lib;
pub mod texture;
pub mod timing;
pub mod vertex_array;

pub use buffer::{Buffer, BufferTarget, BufferUsage, Pod};
pub use context::{Context, ContextConfig, GlInfo};
pub use debug::DebugGroup;
pub use error::{GlError, Result};
pub use framebuffer::Framebuffer;
pub use mesh::GpuMesh;
pub use program::Program;
pub use query::{Query, QueryKind};
pub use sampler::Sampler;
pub use shader_lib::{Shader, ShaderLibrary};
pub use texture::{Filter, Texture2D, TextureDesc, TextureFormat, Wrap};
pub use timing::{PassTimer, TimingMode};
pub use vertex_array::VertexArray;

pub use gl;
