//! `KHR_lights_punctual`: a node's light, placed by the node's world transform (its position,
//! and its -Z axis as the direction; the node's scale does not change the light), checked as
//! glfx's own lights are ([`crate::PointLight::checked`], [`crate::SpotLight::checked`]), with
//! each warning naming the file and the light.
//!
//! Units as the spec gives them: point and spot intensity in candela with the inverse-square
//! falloff ([`crate::Falloff::InverseSquare`]), a missing range unbounded; directional in lux,
//! on the scale of [`crate::Sun::intensity`]. The extension has no shadow flag: every point and
//! spot light casts (the light shadows' budget bounds the cost).

use std::path::Path;

use glam::{Mat4, Vec3};
use gltf::khr_lights_punctual::{Kind, Light};

use super::GltfModel;
use crate::punctual::{Falloff, PointLight, SpotLight};
use crate::scene::Sun;

/// Adds `light`, on a node at `world`, to `model`: checked, clamped with a warning, or skipped
/// with one.
pub(super) fn add(model: &mut GltfModel, light: &Light, world: &Mat4, path: &Path) {
    let name = match light.name() {
        Some(n) => format!("{}: light {} '{n}'", path.display(), light.index()),
        None => format!("{}: light {}", path.display(), light.index()),
    };
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
    let color = Vec3::from_array(light.color());
    let intensity = light.intensity();
    let range = light.range().unwrap_or(f32::INFINITY);
    let warnings = &mut model.warnings;
    let mut keep = |r: Result<(_, Vec<String>), String>| match r {
        Ok((l, w)) => {
            warnings.extend(w);
            Some(l)
        }
        Err(e) => {
            warnings.push(format!("{e}; skipped"));
            None
        }
    };
    match light.kind() {
        Kind::Point => {
            let l = PointLight { position, color, intensity, range, falloff: Falloff::InverseSquare, shadows: true };
            if let Some(l) = keep(l.checked(&name).map(|(l, w)| (Light3::Point(l), w))) {
                l.push(model);
            }
        }
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            let l = SpotLight {
                position,
                direction,
                color,
                intensity,
                range,
                inner_cone: inner_cone_angle,
                outer_cone: outer_cone_angle,
                shadows: true,
            };
            if let Some(l) = keep(l.checked(&name).map(|(l, w)| (Light3::Spot(l), w))) {
                l.push(model);
            }
        }
        Kind::Directional => match sun(&name, direction, color, intensity) {
            Ok(s) => model.suns.push(s),
            Err(e) => model.warnings.push(format!("{e}; skipped")),
        },
    }
}

/// A checked light of either kind.
enum Light3 {
    Point(PointLight),
    Spot(SpotLight),
}

impl Light3 {
    fn push(self, model: &mut GltfModel) {
        match self {
            Light3::Point(l) => model.point_lights.push(l),
            Light3::Spot(l) => model.spot_lights.push(l),
        }
    }
}

/// A directional light as the sun: `Err` when it cannot light anything.
fn sun(name: &str, direction: Vec3, color: Vec3, intensity: f32) -> Result<Sun, String> {
    if direction == Vec3::ZERO || !direction.is_finite() {
        return Err(format!("{name}: its node's transform gives no direction"));
    }
    if !(intensity.is_finite() && intensity >= 0.0) {
        return Err(format!("{name}: intensity {intensity} is not a finite value ≥ 0"));
    }
    if !(color.is_finite() && color.min_element() >= 0.0) {
        return Err(format!("{name}: colour {color} is not finite and ≥ 0"));
    }
    Ok(Sun::new(direction, color, intensity))
}
