//! (being written)

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[];
