//! glTF `KHR_lights_punctual` semantics on the CPU: the inverse-square falloff with the
//! spec's range window, the spot cone's smooth angular attenuation, and the checks that turn an
//! authored light into one the shaders can evaluate without a NaN.
//!
//! References: the `KHR_lights_punctual` specification (Khronos glTF extensions registry):
//! intensity in candela for point and spot lights, `range` as the distance where the light's
//! contribution is windowed to zero, and the reference cone attenuation
//! `saturate(cos θ · scale + offset)²` with `scale = 1 / max(0.001, cos inner - cos outer)`.

use glam::Vec3;

/// The nearest distance the falloff is evaluated at (metres): a shaded point at the light's
/// position gets `1 / MIN_DISTANCE²` rather than an infinity.
pub const MIN_DISTANCE: f32 = 0.01;

/// The smallest outer cone angle accepted (radians, 0.5°): a zero cone is widened to it.
pub const MIN_CONE: f32 = 0.5 * std::f32::consts::PI / 180.0;

/// The spec's smallest `cos inner - cos outer`: the cone's edge never divides by zero.
pub const MIN_CONE_COS_SPAN: f32 = 0.001;

/// The range window `saturate(1 - (d/r)⁴)²`; 1 everywhere for an unbounded light (`range`
/// infinite), 0 for a non-positive or NaN range.
pub fn range_window(distance: f32, range: f32) -> f32 {
    if range.is_infinite() && range > 0.0 {
        return 1.0;
    }
    if range.is_nan() || range <= 0.0 || distance.is_nan() {
        return 0.0;
    }
    let r = distance.abs() / range;
    let w = (1.0 - r * r * r * r).clamp(0.0, 1.0);
    w * w
}

/// The inverse-square falloff with the range window: `window(d, r) / max(d, MIN_DISTANCE)²`.
pub fn punctual_falloff(distance: f32, range: f32) -> f32 {
    let d = distance.abs().max(MIN_DISTANCE);
    if !d.is_finite() {
        return 0.0;
    }
    range_window(distance, range) / (d * d)
}

/// The cone's `(scale, offset)`: the angular attenuation is `saturate(cos θ · scale + offset)²`.
/// Angles are clamped to `0 ≤ inner < outer ≤ π/2` first.
pub fn cone_scale_offset(inner: f32, outer: f32) -> (f32, f32) {
    let (c_in, c_out) = (inner.cos(), outer.cos());
    let scale = 1.0 / (c_in - c_out).max(MIN_CONE_COS_SPAN);
    (scale, -c_out * scale)
}

/// The angular attenuation of a spot at `cos_angle` from its axis.
pub fn cone_attenuation(cos_angle: f32, inner: f32, outer: f32) -> f32 {
    let (scale, offset) = cone_scale_offset(inner, outer);
    let t = (cos_angle * scale + offset).clamp(0.0, 1.0);
    if t.is_nan() {
        0.0
    } else {
        t * t
    }
}

/// A spot light as glTF authors it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// World position.
    pub position: Vec3,
    /// The direction the light shines, unit length.
    pub direction: Vec3,
    /// Linear colour.
    pub color: Vec3,
    /// Luminous intensity in candela.
    pub intensity: f32,
    /// Distance where the light is windowed to zero; `f32::INFINITY` when unbounded.
    pub range: f32,
    /// Angle from the axis where the falloff starts (radians), `[0, outer)`.
    pub inner_cone: f32,
    /// Angle from the axis where the light ends (radians), `(0, π/2]`.
    pub outer_cone: f32,
}

impl SpotLight {
    /// Radiance-scale of this light at `point`: colour × intensity × falloff × cone.
    pub fn irradiance_scale(&self, point: Vec3) -> Vec3 {
        let d = self.position - point;
        let dist = d.length();
        let to_point = if dist > 0.0 { -d / dist } else { self.direction };
        let cone = cone_attenuation(to_point.dot(self.direction), self.inner_cone, self.outer_cone);
        self.color * self.intensity * punctual_falloff(dist, self.range) * cone
    }

    /// The light as the shaders can evaluate it, with a warning per value changed; `Err` with
    /// the reason when it cannot light anything (skip it). `name` names it in the messages.
    pub fn checked(&self, name: &str) -> Result<(SpotLight, Vec<String>), String> {
        let mut l = *self;
        let mut warnings = Vec::new();
        if !l.position.is_finite() {
            return Err(format!("light '{name}': position {} is not finite", l.position));
        }
        if !(l.range > 0.0) {
            return Err(format!("light '{name}': range {} lights nothing (a range must be > 0)", l.range));
        }
        if !(l.intensity.is_finite() && l.intensity >= 0.0) {
            return Err(format!("light '{name}': intensity {} is not a finite value ≥ 0", l.intensity));
        }
        if !(l.color.is_finite() && l.color.min_element() >= 0.0) {
            let c = Vec3::from_array(l.color.to_array().map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 }));
            warnings.push(format!("light '{name}': colour {} clamped to {c}", l.color));
            l.color = c;
        }
        let dir = l.direction.try_normalize();
        l.direction = dir.unwrap_or(Vec3::NEG_Z);
        if dir.is_none() {
            warnings.push(format!("light '{name}': direction {} has no length; -Z used", self.direction));
        }
        let half_pi = std::f32::consts::FRAC_PI_2;
        let (mut inner, mut outer) = (l.inner_cone, l.outer_cone);
        if !inner.is_finite() || !outer.is_finite() {
            return Err(format!("light '{name}': cone angles {inner}, {outer} are not finite"));
        }
        if inner > outer {
            warnings.push(format!("light '{name}': inner cone {inner} > outer cone {outer}; swapped"));
            std::mem::swap(&mut inner, &mut outer);
        }
        if outer < MIN_CONE {
            warnings.push(format!("light '{name}': outer cone {outer} widened to {MIN_CONE} rad"));
        }
        if outer > half_pi {
            warnings.push(format!("light '{name}': outer cone {outer} clamped to π/2"));
        }
        l.outer_cone = outer.clamp(MIN_CONE, half_pi);
        l.inner_cone = inner.clamp(0.0, l.outer_cone);
        Ok((l, warnings))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f32 = 1e-6;

    #[test]
    fn falloff_is_inverse_square_inside_the_window_and_zero_at_range() {
        for d in [0.5f32, 1.0, 2.0, 7.0] {
            assert!((punctual_falloff(d, f32::INFINITY) - 1.0 / (d * d)).abs() < EPS * 4.0, "{d}");
        }
        assert_eq!(punctual_falloff(10.0, 10.0), 0.0);
        assert_eq!(punctual_falloff(12.0, 10.0), 0.0);
        // Half the range: window (1 - 1/16)² = 0.87890625.
        assert!((punctual_falloff(5.0, 10.0) - 0.878_906_25 / 25.0).abs() < EPS);
    }

    #[test]
    fn a_point_at_the_light_is_finite() {
        let f = punctual_falloff(0.0, 10.0);
        assert!(f.is_finite() && (f - 1.0 / (MIN_DISTANCE * MIN_DISTANCE)).abs() < 1.0);
        assert!(punctual_falloff(f32::NAN, 10.0) == 0.0 && punctual_falloff(1.0, f32::NAN) == 0.0);
        assert_eq!(punctual_falloff(f32::INFINITY, f32::INFINITY), 0.0);
    }

    #[test]
    fn the_cone_is_one_inside_zero_outside_and_smooth_between() {
        let (inner, outer) = (0.3f32, 0.6f32);
        assert_eq!(cone_attenuation(1.0, inner, outer), 1.0);
        assert_eq!(cone_attenuation(inner.cos() + 1e-4, inner, outer), 1.0);
        assert_eq!(cone_attenuation(outer.cos() - 1e-4, inner, outer), 0.0);
        let mid = ((inner.cos() + outer.cos()) / 2.0).clamp(-1.0, 1.0);
        assert!((cone_attenuation(mid, inner, outer) - 0.25).abs() < 1e-4);
        // Monotone across the edge.
        let mut last = 0.0;
        for i in 0..=100 {
            let c = outer.cos() + (inner.cos() - outer.cos()) * i as f32 / 100.0;
            let a = cone_attenuation(c, inner, outer);
            assert!(a >= last - EPS, "{c}: {a} < {last}");
            last = a;
        }
    }

    #[test]
    fn a_zero_cone_is_finite_not_garbage() {
        // bevy#25360: a zero cone angle divided by zero.
        for (inner, outer) in [(0.0, 0.0), (0.2, 0.2), (0.0, 1e-9)] {
            for c in [1.0f32, 0.999_999, 0.5, -1.0] {
                let a = cone_attenuation(c, inner, outer);
                assert!(a.is_finite() && (0.0..=1.0).contains(&a), "{inner} {outer} {c}: {a}");
            }
        }
    }

    fn spot() -> SpotLight {
        SpotLight {
            position: Vec3::new(0.0, 3.0, 0.0),
            direction: Vec3::NEG_Y,
            color: Vec3::ONE,
            intensity: 100.0,
            range: 20.0,
            inner_cone: 0.3,
            outer_cone: 0.6,
        }
    }

    #[test]
    fn bad_lights_are_clamped_with_a_warning_or_skipped_with_the_reason() {
        let ok = spot().checked("lamp").unwrap();
        assert_eq!((ok.0, ok.1.len()), (spot(), 0));
        let w = |l: SpotLight| l.checked("lamp").unwrap();
        let inverted = w(SpotLight { inner_cone: 0.6, outer_cone: 0.3, ..spot() });
        assert_eq!((inverted.0.inner_cone, inverted.0.outer_cone), (0.3, 0.6));
        assert!(inverted.1[0].contains("lamp") && inverted.1[0].contains("swapped"));
        let zero = w(SpotLight { inner_cone: 0.0, outer_cone: 0.0, ..spot() });
        assert!(zero.0.outer_cone >= MIN_CONE && zero.1[0].contains("widened"));
        let wide = w(SpotLight { outer_cone: 3.0, ..spot() });
        assert!((wide.0.outer_cone - std::f32::consts::FRAC_PI_2).abs() < EPS);
        let dir = w(SpotLight { direction: Vec3::ZERO, ..spot() });
        assert_eq!(dir.0.direction, Vec3::NEG_Z);
        let col = w(SpotLight { color: Vec3::new(f32::NAN, -1.0, 2.0), ..spot() });
        assert_eq!(col.0.color, Vec3::new(0.0, 0.0, 2.0));
        for (bad, why) in [
            (SpotLight { range: 0.0, ..spot() }, "range"),
            (SpotLight { range: f32::NAN, ..spot() }, "range"),
            (SpotLight { intensity: -1.0, ..spot() }, "intensity"),
            (SpotLight { intensity: f32::INFINITY, ..spot() }, "intensity"),
            (SpotLight { position: Vec3::new(f32::NAN, 0.0, 0.0), ..spot() }, "position"),
            (SpotLight { outer_cone: f32::NAN, ..spot() }, "cone"),
        ] {
            let e = bad.checked("lamp").unwrap_err();
            assert!(e.contains("lamp") && e.contains(why), "{e}");
        }
    }

    #[test]
    fn the_spot_lights_its_axis_and_not_beyond_its_cone() {
        let l = spot();
        let below = l.irradiance_scale(Vec3::ZERO);
        assert!((below.x - 100.0 * punctual_falloff(3.0, 20.0)).abs() < 1e-4);
        // 45° off the axis is outside the 0.6 rad cone.
        assert_eq!(l.irradiance_scale(Vec3::new(3.0, 0.0, 0.0)), Vec3::ZERO);
        assert!(l.irradiance_scale(l.position).is_finite());
    }
}
