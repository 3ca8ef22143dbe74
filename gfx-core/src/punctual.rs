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

/// How a point light's irradiance falls with distance `d` (both are windowed to 0 at `range`
/// by `saturate(1 - (d/r)⁴)²`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Falloff {
    /// Karis' `window² / (d² + 1)` ([`crate::brdf::point_light_falloff`]): finite at the
    /// light, needs a finite range. glfx's own point lights use it.
    #[default]
    Smooth,
    /// `KHR_lights_punctual`'s inverse square, `window² / max(d, MIN_DISTANCE)²`, intensity in
    /// candela; the range may be infinite. glTF's point lights and every spot light use it.
    InverseSquare,
}

impl Falloff {
    /// The falloff at `distance` for a light of `range`.
    pub fn at(self, distance: f32, range: f32) -> f32 {
        match self {
            Falloff::Smooth => crate::brdf::point_light_falloff(distance, range),
            Falloff::InverseSquare => punctual_falloff(distance, range),
        }
    }

    /// The `c` of the shaders' one form `window² / max(d² + c, MIN_DISTANCE²)`.
    pub fn distance_offset(self) -> f32 {
        match self {
            Falloff::Smooth => 1.0,
            Falloff::InverseSquare => 0.0,
        }
    }
}

/// A point light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// World position.
    pub position: Vec3,
    /// Linear colour.
    pub color: Vec3,
    /// Intensity scale ([`Falloff::InverseSquare`]: candela).
    pub intensity: f32,
    /// Distance at which the light reaches zero; `f32::INFINITY` (unbounded) only with
    /// [`Falloff::InverseSquare`].
    pub range: f32,
    /// How it falls with distance.
    pub falloff: Falloff,
    /// It casts shadows (six faces of a cube, when the light shadows feature gives it a slot).
    pub shadows: bool,
}

impl PointLight {
    /// A light with glfx's [`Falloff::Smooth`], casting no shadow.
    pub fn smooth(position: Vec3, color: Vec3, intensity: f32, range: f32) -> PointLight {
        PointLight { position, color, intensity, range, falloff: Falloff::Smooth, shadows: false }
    }

    /// The light as the shaders can evaluate it, with a warning per value changed; `Err` with
    /// the reason when it cannot light anything (skip it). `name` names it in the messages.
    pub fn checked(&self, name: &str) -> Result<(PointLight, Vec<String>), String> {
        let mut l = *self;
        let mut warnings = Vec::new();
        check_common(name, l.position, l.intensity, l.range, &mut l.color, &mut warnings)?;
        if l.falloff == Falloff::Smooth && l.range.is_infinite() {
            return Err(format!("light '{name}': the smooth falloff needs a finite range, not {}", l.range));
        }
        Ok((l, warnings))
    }

    /// The light in the one form every light takes in the shaders.
    pub fn punctual(&self) -> Punctual {
        Punctual {
            position: self.position,
            radiance: self.color * self.intensity,
            range: self.range,
            falloff: self.falloff,
            cone: None,
            shadows: self.shadows,
        }
    }
}

/// The checks a point and a spot light share: `Err` to skip the light, colour clamped.
fn check_common(
    name: &str,
    position: Vec3,
    intensity: f32,
    range: f32,
    color: &mut Vec3,
    warnings: &mut Vec<String>,
) -> Result<(), String> {
    if !position.is_finite() {
        return Err(format!("light '{name}': position {position} is not finite"));
    }
    if range.is_nan() || range <= 0.0 {
        return Err(format!("light '{name}': range {range} lights nothing (a range must be > 0)"));
    }
    if !(intensity.is_finite() && intensity >= 0.0) {
        return Err(format!("light '{name}': intensity {intensity} is not a finite value ≥ 0"));
    }
    if !(color.is_finite() && color.min_element() >= 0.0) {
        let c = Vec3::from_array(color.to_array().map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 }));
        warnings.push(format!("light '{name}': colour {color} clamped to {c}"));
        *color = c;
    }
    Ok(())
}

/// A spot's cone as the shaders evaluate it: `saturate(dot(-l, axis) · scale + offset)²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The direction the light shines, unit length.
    pub axis: Vec3,
    /// [`cone_scale_offset`]'s scale.
    pub scale: f32,
    /// [`cone_scale_offset`]'s offset.
    pub offset: f32,
    /// The outer angle (radians), for bounds.
    pub outer: f32,
}

/// Any point or spot light, in the form the shaders, the light culling and the references
/// share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Punctual {
    /// World position.
    pub position: Vec3,
    /// Colour × intensity.
    pub radiance: Vec3,
    /// Where the window reaches 0 (may be infinite).
    pub range: f32,
    /// How it falls with distance.
    pub falloff: Falloff,
    /// The spot's cone; `None` for a point light.
    pub cone: Option<Cone>,
    /// It casts shadows.
    pub shadows: bool,
}

impl Punctual {
    /// The falloff × cone at `point`, without the colour: what multiplies the BRDF and n·l.
    pub fn attenuation(&self, point: Vec3) -> f32 {
        let d = self.position - point;
        let dist = d.length();
        let cone = match self.cone {
            None => 1.0,
            Some(c) => {
                let to_point = if dist > 0.0 { -d / dist } else { c.axis };
                let t = (to_point.dot(c.axis) * c.scale + c.offset).clamp(0.0, 1.0);
                t * t
            }
        };
        self.falloff.at(dist, self.range) * cone
    }

    /// The unit vector from `point` toward the light (`fallback` at the light itself).
    pub fn to_light(&self, point: Vec3, fallback: Vec3) -> Vec3 {
        (self.position - point).try_normalize().unwrap_or(fallback)
    }

    /// A sphere holding every point the light reaches (centre, radius; the radius is infinite
    /// for an unbounded light). A spot narrower than 60° gets the sphere through its apex and
    /// its cap's rim, `r / (2 cos θ)` along the axis, which holds the whole cone of range `r`.
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        match self.cone {
            Some(c) if c.outer.cos() > 0.5 && self.range.is_finite() => {
                let half = self.range / (2.0 * c.outer.cos());
                (self.position + c.axis * half, half)
            }
            _ => (self.position, self.range),
        }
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
    /// It casts shadows (a perspective map, when the light shadows feature gives it a slot).
    pub shadows: bool,
}

impl SpotLight {
    /// Radiance-scale of this light at `point`: colour × intensity × falloff × cone.
    pub fn irradiance_scale(&self, point: Vec3) -> Vec3 {
        self.punctual().radiance * self.punctual().attenuation(point)
    }

    /// The light in the one form every light takes in the shaders (angles as given: call
    /// [`SpotLight::checked`] first).
    pub fn punctual(&self) -> Punctual {
        let (scale, offset) = cone_scale_offset(self.inner_cone, self.outer_cone);
        Punctual {
            position: self.position,
            radiance: self.color * self.intensity,
            range: self.range,
            falloff: Falloff::InverseSquare,
            cone: Some(Cone { axis: self.direction, scale, offset, outer: self.outer_cone }),
            shadows: self.shadows,
        }
    }

    /// The light as the shaders can evaluate it, with a warning per value changed; `Err` with
    /// the reason when it cannot light anything (skip it). `name` names it in the messages.
    pub fn checked(&self, name: &str) -> Result<(SpotLight, Vec<String>), String> {
        let mut l = *self;
        let mut warnings = Vec::new();
        check_common(name, l.position, l.intensity, l.range, &mut l.color, &mut warnings)?;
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

impl crate::scene::Scene {
    /// Every point and spot light in the shaders' form, points first, then spots; a light
    /// [`PointLight::checked`] or [`SpotLight::checked`] would skip is left out, and the
    /// clamped values are used ([`crate::Scene::check_lights`] reports them).
    pub fn punctual_lights(&self) -> impl Iterator<Item = Punctual> + '_ {
        let points = self.point_lights.iter().filter_map(|l| l.checked("").ok()).map(|(l, _)| l.punctual());
        let spots = self.spot_lights.iter().filter_map(|l| l.checked("").ok()).map(|(l, _)| l.punctual());
        points.chain(spots)
    }

    /// Checks every point and spot light: clamps what can be clamped, removes a light that
    /// lights nothing, and returns one message per change or removal, naming the light
    /// (`point light 3`, `spot light 0`).
    pub fn check_lights(&mut self) -> Vec<String> {
        fn keep<L>(r: Result<(L, Vec<String>), String>, messages: &mut Vec<String>) -> Option<L> {
            match r {
                Ok((l, w)) => {
                    messages.extend(w);
                    Some(l)
                }
                Err(e) => {
                    messages.push(format!("{e}; skipped"));
                    None
                }
            }
        }
        let mut messages = Vec::new();
        let points: Vec<PointLight> = (self.point_lights.iter().enumerate())
            .filter_map(|(i, l)| keep(l.checked(&format!("point light {i}")), &mut messages))
            .collect();
        let spots: Vec<SpotLight> = (self.spot_lights.iter().enumerate())
            .filter_map(|(i, l)| keep(l.checked(&format!("spot light {i}")), &mut messages))
            .collect();
        self.point_lights = points;
        self.spot_lights = spots;
        messages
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
            shadows: false,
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

    #[test]
    fn bad_point_lights_are_skipped_or_clamped_with_their_names() {
        let good = PointLight::smooth(Vec3::Y, Vec3::ONE, 2.0, 5.0);
        let mut scene = crate::Scene {
            point_lights: vec![
                good,
                PointLight { range: 0.0, ..good },
                PointLight { intensity: f32::NAN, ..good },
                PointLight { intensity: -3.0, ..good },
                PointLight { position: Vec3::splat(f32::INFINITY), ..good },
                PointLight { range: f32::INFINITY, ..good },
                PointLight { color: Vec3::new(-1.0, f32::INFINITY, 1.0), ..good },
                PointLight { range: f32::INFINITY, falloff: Falloff::InverseSquare, ..good },
            ],
            spot_lights: vec![SpotLight { inner_cone: 0.0, outer_cone: 0.0, ..spot() }],
            ..Default::default()
        };
        let m = scene.check_lights();
        assert_eq!(scene.point_lights.len(), 3, "{m:?}");
        assert_eq!(scene.point_lights[1].color, Vec3::new(0.0, 0.0, 1.0));
        for (i, why) in
            [(1, "range 0"), (2, "intensity NaN"), (3, "intensity -3"), (4, "position"), (5, "finite range")]
        {
            assert!(m.iter().any(|s| s.contains(&format!("point light {i}'")) && s.contains(why)), "{i}: {m:?}");
        }
        assert!(m.iter().any(|s| s.contains("point light 6") && s.contains("clamped")), "{m:?}");
        assert!(m.iter().any(|s| s.contains("spot light 0") && s.contains("widened")), "{m:?}");
        assert_eq!(scene.punctual_lights().count(), 4);
        for l in scene.punctual_lights() {
            for p in [Vec3::ZERO, l.position, Vec3::new(0.0, 1e30, 0.0)] {
                assert!(l.attenuation(p).is_finite(), "{l:?} at {p}");
            }
        }
    }

    #[test]
    fn the_bounding_sphere_holds_every_lit_point() {
        // bevy#24721: a spot's cone bound that dropped lit points. Every point the light reaches
        // (attenuation > 0) must lie inside the bound the culling uses.
        let mut seed = 7u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        for outer in [0.01f32, 0.3, 0.9, 1.04, 1.1, 1.55] {
            let l = SpotLight {
                outer_cone: outer,
                inner_cone: outer * 0.5,
                direction: Vec3::new(0.3, -1.0, 0.2).normalize(),
                ..spot()
            };
            let p = l.punctual();
            let (c, r) = p.bounding_sphere();
            assert!(r <= l.range + 1e-4);
            let mut lit = 0;
            for _ in 0..20_000 {
                let q = l.position + (Vec3::new(rnd(), rnd(), rnd()) * 2.0 - 1.0) * l.range;
                if p.attenuation(q) > 0.0 {
                    lit += 1;
                    assert!(q.distance(c) <= r * (1.0 + 1e-5), "outer {outer}: {q} outside ({c}, {r})");
                }
            }
            assert!(lit > 0 || outer < 0.05, "outer {outer}: no lit sample");
        }
    }
}
