//! Settings of the lit pass.

/// What the lit pass models. Everything off costs nothing: the shader variant lacks the code.
#[derive(Clone, Debug, PartialEq)]
pub struct PbrSettings {
    /// Light the scene. Default true. Off: albedo only (`UNLIT`), the "no effects" baseline.
    pub lighting: bool,
    /// Sample materials' normal maps. Default true. Off: the TBN code is compiled out.
    pub normal_maps: bool,
    /// Shade with the scene's point and spot lights. Default true.
    pub point_lights: bool,
    /// Most point and spot lights shaded from uniforms ([`crate::lights::FrameLights::Direct`];
    /// the rest are ignored). Default 16, range 0..=64. Above it, hand the lit pass a
    /// [`crate::lights::LightBuffer`] (the lights feature does).
    pub max_point_lights: usize,
    /// Sample the shadow map when one is given. Default true.
    pub shadows: bool,
    /// Skip the objects whose world bounds lie wholly outside the camera's view frustum
    /// (`scene/culling.rs`): the image is the same. Per material group the kept objects are
    /// drawn as at most 8 runs of the stored commands (more gaps: the group is drawn whole), so
    /// the GL calls stay bounded and nothing is uploaded. Default true.
    pub cull_objects: bool,
}

impl PbrSettings {
    /// Every feature on.
    pub const HIGH: PbrSettings = PbrSettings {
        lighting: true,
        normal_maps: true,
        point_lights: true,
        max_point_lights: 16,
        shadows: true,
        cull_objects: true,
    };
    /// Albedo only: the benchmark's "no effects" row.
    pub const UNLIT: PbrSettings = PbrSettings {
        lighting: false,
        normal_maps: false,
        point_lights: false,
        shadows: false,
        max_point_lights: 0,
        ..Self::HIGH
    };
}

impl PbrSettings {
    /// Checks every field against its documented range (only `max_point_lights` has one).
    pub fn validate(&self) -> crate::Result<()> {
        let n = self.max_point_lights;
        crate::error::check_setting("pbr", "max_point_lights", n, n <= MAX_POINT_LIGHTS, "0..=64")
    }
}

/// The most point lights a program variant can shade.
pub const MAX_POINT_LIGHTS: usize = crate::lights::MAX_DIRECT_LIGHTS;

impl Default for PbrSettings {
    fn default() -> Self {
        PbrSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_rejects_more_point_lights_than_a_variant_holds() {
        assert!(PbrSettings::HIGH.validate().is_ok());
        assert!(PbrSettings { max_point_lights: 64, ..PbrSettings::HIGH }.validate().is_ok());
        let e = PbrSettings { max_point_lights: 65, ..PbrSettings::HIGH }.validate().unwrap_err();
        assert!(e.to_string().contains("max_point_lights` = 65 is outside 0..=64"), "{e}");
    }
}
