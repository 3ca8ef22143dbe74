//! The one error type of gfx-gl.

use crate::preprocess::PreprocessError;

/// Everything that can go wrong in gfx-gl. Messages name the file and carry the driver log.
#[derive(Debug, thiserror::Error)]
pub enum GlError {
    /// SDL could not be initialised or the window could not be created. Says which video
    /// drivers were tried.
    #[error("SDL: {0}")]
    Sdl(String),
    /// A GL 4.3 core context could not be had; says what was obtained.
    #[error("OpenGL 4.3 or newer (core profile; a host's compatibility profile is accepted) required, but the driver gave {obtained}")]
    Version {
        /// What the driver reported (version, profile, renderer).
        obtained: String,
    },
    /// Preprocessing a `.glsl` file failed (include not found, bad section, cycle).
    #[error(transparent)]
    Preprocess(#[from] PreprocessError),
    /// A shader stage failed to compile. The log is mapped back to `file:line`.
    #[error("{file}: {stage} shader failed to compile:\n{log}")]
    Compile {
        /// The top-level `.glsl` file.
        file: String,
        /// The stage name.
        stage: &'static str,
        /// The driver log, with locations rewritten to the original files.
        log: String,
    },
    /// A program failed to link.
    #[error("{file}: program failed to link:\n{log}")]
    Link {
        /// The top-level `.glsl` file.
        file: String,
        /// The driver log.
        log: String,
    },
    /// A framebuffer is not complete.
    #[error("framebuffer '{label}' is incomplete: {status}")]
    IncompleteFramebuffer {
        /// The framebuffer's label.
        label: String,
        /// The completeness status name.
        status: String,
    },
    /// An image file could not be read or decoded.
    #[error("{path}: {message}")]
    Image {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// An argument was out of range (for example a zero-sized texture).
    #[error("{what}: {message}")]
    Invalid {
        /// The object or call.
        what: String,
        /// What is wrong.
        message: String,
    },
}

/// Shorthand result type.
pub type Result<T, E = GlError> = std::result::Result<T, E>;
