//! What a scene is lit by besides its lights: the frame hands it to the features
//! ([`super::SceneFrame::environment`]); image-based lighting bakes it and the sky pass draws
//! it.

use std::sync::Arc;

use glam::Vec3;
use glfx_core::HdrImage;

/// The scene's environment.
#[derive(Clone, Debug, Default)]
pub enum Environment {
    /// The sky pass, baked into a cube (re-baked when the sun changes). The default.
    #[default]
    Sky,
    /// Nothing: the scene's constant ambient lights it.
    None,
    /// A constant radiance in every direction (the white furnace).
    Uniform(Vec3),
    /// An equirect radiance image, also drawn as the sky.
    Image(Arc<HdrImage>),
}
