//! Thin-lens optics for depth of field: the circle of confusion in closed form from the lens
//! alone, and the pinhole cameras spread over the aperture whose average image is the
//! depth-of-field ground truth (an accumulation render).
//!
//! A thin lens of focal length `f` focused at distance `s` images the focus plane at
//! `v_s = f s / (s - f)` behind it. A point at axial depth `d` comes to focus elsewhere, and
//! its cone of light from the aperture (diameter `A = f / N`) crosses the sensor as a disc,
//! the circle of confusion:
//!
//! ```text
//! c(d) = A · f · (d - s) / (d · (s - f))  =  A · v_s · (1/s - 1/d)
//! ```
//!
//! on the sensor, in metres, signed: negative in front of the focus plane (the near field),
//! positive behind it. In pixels it is `c / sensor_height · image_height`. The same blur
//! comes out of pure geometry: a pinhole moved by `u` across the aperture, its projection
//! sheared so that the focus plane stays put ([`crate::Camera::through_lens`]), shifts a point
//! at depth `d` by `u · v_s · (1/s - 1/d)` on the sensor; over the aperture's diameter that is
//! `c(d)`. The tests tie the two.
//!
//! References: the thin-lens equation and the circle of confusion as in E. Hecht, "Optics"
//! (5th ed., 2017), ch. 5; Potmesil and Chakravarty, "A Lens and Aperture Camera Model for
//! Synthetic Image Generation" (SIGGRAPH 1981), for the CoC in rendering; the accumulation
//! buffer's depth of field: Haeberli and Akeley, "The Accumulation Buffer" (SIGGRAPH 1990).

use glam::Vec2;

use crate::camera::Camera;
use crate::error::CoreError;

/// A thin lens: the camera's optics in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinLens {
    /// Focal length in metres, `(0, 1]`. Default 0.05 (50 mm).
    pub focal_length: f32,
    /// f-number `N`: the aperture's diameter is `focal_length / N`. `[0.5, 64]`, default 2.8.
    pub f_number: f32,
    /// Distance of the focus plane from the lens in metres, more than the focal length.
    /// Default 5.
    pub focus_distance: f32,
    /// Height of the sensor in metres, `(0, 1]`. Default 0.024 (full frame).
    pub sensor_height: f32,
}

impl Default for ThinLens {
    fn default() -> Self {
        ThinLens { focal_length: 0.05, f_number: 2.8, focus_distance: 5.0, sensor_height: 0.024 }
    }
}

impl ThinLens {
    /// Checks every field against its documented range: [`CoreError::InvalidLens`] names the
    /// first field outside it.
    pub fn validate(&self) -> Result<(), CoreError> {
        let check = |field: &'static str, value: f32, ok: bool, range: &'static str| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(CoreError::InvalidLens { field, value, range })
            }
        };
        let (f, s, h) = (self.focal_length, self.focus_distance, self.sensor_height);
        check("focal_length", f, f > 0.0 && f <= 1.0, "(0, 1] m")?;
        check("f_number", self.f_number, (0.5..=64.0).contains(&self.f_number), "[0.5, 64]")?;
        check("focus_distance", s, s > f, "more than the focal length")?;
        check("sensor_height", h, h > 0.0 && h <= 1.0, "(0, 1] m")
    }

    /// The aperture's diameter `f / N` in metres.
    pub fn aperture(&self) -> f32 {
        self.focal_length / self.f_number
    }

    /// Where the focus plane is imaged behind the lens, `f s / (s - f)`, in metres.
    pub fn image_distance(&self) -> f32 {
        let (f, s) = (self.focal_length, self.focus_distance);
        f * s / (s - f)
    }

    /// The vertical field of view (radians) of this lens focused at its distance:
    /// `2 atan(sensor_height / (2 v_s))`. A pinhole camera with this field of view images the
    /// focus plane as the lens does.
    pub fn fov_y(&self) -> f32 {
        2.0 * (0.5 * self.sensor_height / self.image_distance()).atan()
    }

    /// This lens with the focal length that gives it the vertical field of view `fov_y`
    /// (radians, in `(0, π)`) at its focus distance and sensor height: `v_s = h / (2 tan(fov/2))`
    /// and `f = v_s s / (s + v_s)`. A camera with that field of view then sees what the lens
    /// images. Outside the range, the lens as it is.
    pub fn with_fov_y(self, fov_y: f32) -> ThinLens {
        if !(fov_y > 0.0 && fov_y < std::f32::consts::PI) {
            return self;
        }
        let v = 0.5 * self.sensor_height / (0.5 * fov_y).tan();
        let s = self.focus_distance;
        ThinLens { focal_length: v * s / (s + v), ..self }
    }

    /// The signed circle of confusion on the sensor, in metres, of a point at axial depth
    /// `depth` (metres in front of the lens): negative nearer than the focus plane, positive
    /// beyond it, 0 on it. Depths under a micrometre are taken as one micrometre, so the value
    /// is finite.
    pub fn coc_on_sensor(&self, depth: f32) -> f32 {
        let d = if depth.is_nan() { self.focus_distance } else { depth.max(1e-6) };
        self.aperture() * self.image_distance() * (1.0 / self.focus_distance - 1.0 / d)
    }

    /// [`ThinLens::coc_on_sensor`] in pixels of an image `image_height` pixels tall.
    pub fn coc_pixels(&self, depth: f32, image_height: u32) -> f32 {
        self.coc_on_sensor(depth) / self.sensor_height * image_height as f32
    }

    /// The hyperfocal distance for an acceptable circle of confusion `c` on the sensor (metres):
    /// focused there, everything from half of it to infinity has a CoC under `c`.
    pub fn hyperfocal_distance(&self, c: f32) -> f32 {
        let f = self.focal_length;
        f * f / (self.f_number * c) + f
    }
}

/// `n × n` points on the aperture disc of diameter `diameter`, stratified: a jitter-free grid
/// of cell centres mapped to the disc by Shirley and Chiu's concentric map, which keeps each
/// cell's area, so the points weigh the aperture evenly.
pub fn aperture_samples(n: u32, diameter: f32) -> Vec<Vec2> {
    let r = 0.5 * diameter;
    (0..n * n)
        .map(|i| {
            let a = 2.0 * ((i % n) as f32 + 0.5) / n as f32 - 1.0;
            let b = 2.0 * ((i / n) as f32 + 0.5) / n as f32 - 1.0;
            let (radius, phi) = if a.abs() > b.abs() {
                (a, std::f32::consts::FRAC_PI_4 * (b / a))
            } else {
                (b, std::f32::consts::FRAC_PI_2 - std::f32::consts::FRAC_PI_4 * (a / b))
            };
            r * radius * Vec2::new(phi.cos(), phi.sin())
        })
        .collect()
}

impl Camera {
    /// This camera as a pinhole at `offset` (metres, along its right and up vectors) on a lens
    /// focused at `focus_distance`: the eye moves by the offset and the projection shifts so
    /// that the focus plane's image stays where this camera puts it. Averaged over
    /// [`aperture_samples`], these pinholes render the thin lens's depth of field. A non-finite
    /// offset or a focus distance that is not positive gives this camera.
    pub fn through_lens(&self, offset: Vec2, focus_distance: f32) -> Camera {
        if !(offset.is_finite() && focus_distance > 0.0 && focus_distance.is_finite()) {
            return *self;
        }
        let (fov, aspect, _, _) = self.sanitized_params();
        let t = (0.5 * fov).tan();
        // A view-space point (x, y, -s) moves to (x - u, y - v, -s): the NDC shift that brings it
        // back is (u, v) / s over the half extents.
        let shift = Vec2::new(offset.x / (aspect * t), offset.y / t) / focus_distance;
        Camera {
            position: self.position + self.right() * offset.x + self.up() * offset.y,
            jitter: self.jitter + shift,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{aperture_samples, ThinLens};
    use crate::camera::Camera;
    use glam::{Vec2, Vec3, Vec4Swizzles};

    fn pixel(cam: &Camera, p: Vec3, size: (u32, u32)) -> Vec2 {
        let c = cam.view_projection() * p.extend(1.0);
        let ndc = c.xy() / c.w;
        (ndc * 0.5 + 0.5) * Vec2::new(size.0 as f32, size.1 as f32)
    }

    #[test]
    fn the_pinholes_over_the_aperture_spread_a_point_by_the_closed_form_coc() {
        let size = (640u32, 360u32);
        for lens in [
            ThinLens::default(),
            ThinLens { focal_length: 0.085, f_number: 1.4, focus_distance: 2.0, sensor_height: 0.024 },
            ThinLens { focal_length: 0.024, f_number: 8.0, focus_distance: 12.0, sensor_height: 0.0156 },
        ] {
            lens.validate().unwrap();
            let cam = Camera::new(Vec3::new(1.0, 2.0, 3.0), 0.7, -0.3, lens.fov_y(), 16.0 / 9.0, 0.05, 1000.0);
            for depth in [0.5, 1.0, lens.focus_distance, 2.5 * lens.focus_distance, 300.0] {
                // A point on the axis and one off it, `depth` in front of the lens.
                for side in [Vec2::ZERO, Vec2::new(0.3, -0.2) * depth] {
                    let p = cam.position + cam.forward() * depth + cam.right() * side.x + cam.up() * side.y;
                    let r = 0.5 * lens.aperture();
                    // The images from the aperture's left and right edges, and its bottom and top.
                    let at = |o: Vec2| pixel(&cam.through_lens(o, lens.focus_distance), p, size);
                    let across = at(Vec2::new(r, 0.0)) - at(Vec2::new(-r, 0.0));
                    let up = at(Vec2::new(0.0, r)) - at(Vec2::new(0.0, -r));
                    let want = lens.coc_pixels(depth, size.1);
                    for (what, got) in [("across", across.x), ("up", up.y)] {
                        let tol = 1e-3 * want.abs().max(1.0);
                        assert!(
                            (got - want).abs() < tol,
                            "{lens:?} depth {depth} {what}: {got} px, closed form {want}"
                        );
                    }
                    // The spread is along the offset only, and the focus plane stays put.
                    assert!(across.y.abs() < 1e-2 && up.x.abs() < 1e-2, "{across} {up}");
                }
            }
            assert_eq!(lens.coc_on_sensor(lens.focus_distance), 0.0);
            assert!(
                lens.coc_on_sensor(0.5 * lens.focus_distance) < 0.0
                    && lens.coc_on_sensor(2.0 * lens.focus_distance) > 0.0
            );
        }
    }

    #[test]
    fn a_field_of_view_gives_back_its_focal_length() {
        for fov in [0.2f32, 1.047, 2.0] {
            for s in [0.3, 5.0, 100.0] {
                let lens = ThinLens { focus_distance: s, ..ThinLens::default() }.with_fov_y(fov);
                lens.validate().unwrap();
                assert!((lens.fov_y() - fov).abs() < 1e-5, "fov {fov} at {s} m: {}", lens.fov_y());
            }
        }
        // The scenes' 60° on a 24 mm sensor, focused far: about 20.8 mm.
        let f = ThinLens { focus_distance: 1e4, ..ThinLens::default() }.with_fov_y(60f32.to_radians()).focal_length;
        assert!((f - 0.020785).abs() < 1e-5, "{f}");
        assert_eq!(ThinLens::default().with_fov_y(f32::NAN), ThinLens::default());
    }

    #[test]
    fn focused_at_the_hyperfocal_distance_infinity_is_just_acceptable() {
        let c = 0.03e-3; // full frame's customary 0.03 mm
        let mut lens = ThinLens { f_number: 8.0, ..ThinLens::default() };
        lens.focus_distance = lens.hyperfocal_distance(c);
        assert!((lens.focus_distance - 10.467).abs() < 1e-2, "{}", lens.focus_distance);
        assert!((lens.coc_on_sensor(1e12) - c).abs() < 1e-3 * c);
        // And half of it is just as blurred, on the near side.
        let half = 0.5 * lens.focus_distance;
        assert!(lens.coc_on_sensor(half) < 0.0 && (lens.coc_on_sensor(half).abs() - c).abs() < 0.01 * c);
    }

    #[test]
    fn extreme_and_bad_lenses_stay_finite_or_are_named_errors() {
        let lens = ThinLens::default();
        for d in [0.0, -1.0, 1e-30, f32::NAN, f32::INFINITY, f32::MAX] {
            assert!(lens.coc_on_sensor(d).is_finite(), "depth {d}");
        }
        let bad = [
            ThinLens { focal_length: 0.0, ..lens },
            ThinLens { f_number: f32::NAN, ..lens },
            ThinLens { focus_distance: 0.04, ..lens },
            ThinLens { sensor_height: -1.0, ..lens },
            ThinLens { focus_distance: f32::INFINITY, ..lens },
        ];
        for (b, name) in
            bad.iter().zip(["focal_length", "f_number", "focus_distance", "sensor_height", "focus_distance"])
        {
            let e = b.validate().unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
        let cam = Camera::default();
        assert_eq!(cam.through_lens(Vec2::splat(f32::NAN), 5.0), cam);
        assert_eq!(cam.through_lens(Vec2::ONE, 0.0), cam);
    }

    #[test]
    fn the_aperture_samples_cover_the_disc_evenly() {
        let (n, d) = (16, 0.02);
        let s = aperture_samples(n, d);
        assert_eq!(s.len(), 256);
        assert!(s.iter().all(|p| p.length() <= 0.5 * d + 1e-7));
        let mean = s.iter().copied().sum::<Vec2>() / s.len() as f32;
        assert!(mean.length() < 1e-6 * d, "{mean}");
        // A uniform disc of radius R has E[r²] = R²/2.
        let r2 = s.iter().map(|p| p.length_squared()).sum::<f32>() / s.len() as f32;
        assert!((r2 / (0.25 * d * d * 0.5) - 1.0).abs() < 0.01, "{r2}");
    }
}
