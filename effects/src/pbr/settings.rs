//! Settings of the lit pass.

/// What the lit pass models. Everything off costs nothing: the shader variant lacks the code.
#[derive(Clone, Debug, PartialEq)]
pub struct PbrSettings {
    /// Light the scene. Default true. Off: albedo only (`UNLIT`), the "no effects" baseline.
    pub lighting: bool,
    /// Sample materials' normal maps. Default true. Off: the TBN code is compiled out.
    pub normal_maps: bool,
    /// Shade with the scene's point lights. Default true.
    pub point_lights: bool,
    /// Most point lights shaded (the rest are ignored with a warning). Default 16, range 0..=64.
    pub max_point_lights: usize,
    /// Sample the shadow map when one is given. Default true.
    pub shadows: bool,
}

impl PbrSettings {
    /// Every feature on.
    pub const HIGH: PbrSettings =
        PbrSettings { lighting: true, normal_maps: true, point_lights: true, max_point_lights: 16, shadows: true };
    /// Albedo only: the benchmark's "no effects" row.
    pub const UNLIT: PbrSettings =
        PbrSettings { lighting: false, normal_maps: false, point_lights: false, max_point_lights: 0, shadows: false };
}

impl Default for PbrSettings {
    fn default() -> Self {
        PbrSettings::HIGH
    }
}
