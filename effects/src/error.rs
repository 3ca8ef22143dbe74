//! The one error type of the glfx-effects crate.

/// Errors from building or running an effect. Messages name the file and carry the driver log.
#[derive(Debug, thiserror::Error)]
pub enum EffectError {
    /// A GL-level failure (shader compile with `file:line`, incomplete framebuffer, ...).
    #[error(transparent)]
    Gl(#[from] glfx_gl::GlError),
    /// A setting is out of its documented range.
    #[error("{effect}: setting `{field}` = {value} is outside {range}")]
    Setting {
        /// The effect.
        effect: &'static str,
        /// The field.
        field: &'static str,
        /// The value given.
        value: String,
        /// The documented range.
        range: &'static str,
    },
}

/// `Ok` when `ok`; otherwise [`EffectError::Setting`] for `effect`'s `field` set to `value`,
/// outside `range`. Every settings struct's `validate` goes through this one check.
pub(crate) fn check_setting(
    effect: &'static str,
    field: &'static str,
    value: impl std::fmt::Display,
    ok: bool,
    range: &'static str,
) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(EffectError::Setting { effect, field, value: value.to_string(), range })
    }
}

/// Shorthand result type.
pub type Result<T, E = EffectError> = std::result::Result<T, E>;
