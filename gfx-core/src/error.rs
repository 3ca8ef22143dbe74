//! The crate's single error type.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Every error that `glfx-core` returns.
///
/// Messages that come from a file name the file and, where known, the line
/// (`path:line: message`), so a user can jump straight to the problem.
#[derive(Debug, thiserror::Error)]
pub enum CoreError {
    /// An OBJ (or MTL) file could not be read or parsed.
    #[error("{}", located(path, *line, message))]
    Obj {
        /// The file that failed.
        path: PathBuf,
        /// The 1-based line of the first bad statement, where it could be found.
        line: Option<usize>,
        /// What went wrong.
        message: String,
    },
    /// A glTF file could not be read, parsed or used.
    #[error("{}: {message}", path.display())]
    Gltf {
        /// The file that failed.
        path: PathBuf,
        /// What went wrong (naming the buffer, accessor, image or node).
        message: String,
    },
    /// An image file (an environment `.hdr`) could not be read or decoded.
    #[error("{}: {message}", path.display())]
    Image {
        /// The file that failed.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A [`crate::MeshData`] is inconsistent (attribute lengths, indices out of range, ...).
    #[error("invalid mesh{}: {message}", name_suffix(name))]
    InvalidMesh {
        /// The mesh's name or index, where known (may be empty).
        name: String,
        /// What is wrong with it.
        message: String,
    },
    /// A [`crate::Scene`] refers to a handle that does not exist, or holds bad data.
    #[error("invalid scene: {message}")]
    InvalidScene {
        /// What is wrong with it.
        message: String,
    },
    /// A [`crate::lens::ThinLens`] field is outside its documented range.
    #[error("lens {field} is {value}, expected {range}")]
    InvalidLens {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f32,
        /// The range it must be in.
        range: &'static str,
    },
}

impl CoreError {
    /// Builds a [`CoreError::Obj`] for `path`.
    pub fn obj(path: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        CoreError::Obj { path: path.to_path_buf(), line, message: message.into() }
    }

    /// Builds a [`CoreError::Gltf`] for `path`.
    pub fn gltf(path: &Path, message: impl Into<String>) -> Self {
        CoreError::Gltf { path: path.to_path_buf(), message: message.into() }
    }

    /// Builds an unnamed [`CoreError::InvalidMesh`].
    pub fn mesh(message: impl Into<String>) -> Self {
        CoreError::InvalidMesh { name: String::new(), message: message.into() }
    }

    /// Builds a [`CoreError::InvalidScene`].
    pub fn scene(message: impl Into<String>) -> Self {
        CoreError::InvalidScene { message: message.into() }
    }
}

fn located(path: &Path, line: Option<usize>, message: &str) -> String {
    let mut s = path.display().to_string();
    if let Some(line) = line {
        let _ = write!(s, ":{line}");
    }
    let _ = write!(s, ": {message}");
    s
}

fn name_suffix(name: &str) -> String {
    if name.is_empty() {
        String::new()
    } else {
        format!(" '{name}'")
    }
}
