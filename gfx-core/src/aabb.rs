//! Axis-aligned bounding boxes.

use glam::{Mat4, Vec3};

/// An axis-aligned box. The empty box has `min = +inf`, `max = -inf`, so
/// extending it by any point gives that point; its [`center`](Aabb::center),
/// [`extent`](Aabb::extent) and [`corners`](Aabb::corners) are zero (never NaN).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Vec3,
    /// Maximum corner.
    pub max: Vec3,
}

impl Default for Aabb {
    /// The empty box.
    fn default() -> Self {
        Aabb::empty()
    }
}

impl Aabb {
    /// The empty box (contains nothing).
    pub fn empty() -> Aabb {
        Aabb { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY }
    }

    /// A box from two corners (sorted per axis).
    pub fn new(a: Vec3, b: Vec3) -> Aabb {
        Aabb::from_points([a, b])
    }

    /// The smallest box holding every finite point; non-finite points are ignored.
    pub fn from_points<I: IntoIterator<Item = Vec3>>(points: I) -> Aabb {
        let mut b = Aabb::empty();
        for p in points {
            b.extend(p);
        }
        b
    }

    /// Grows the box to hold `point` (ignored if it is not finite).
    pub fn extend(&mut self, point: Vec3) {
        if point.is_finite() {
            self.min = self.min.min(point);
            self.max = self.max.max(point);
        }
    }

    /// The smallest box holding both boxes.
    pub fn union(&self, other: &Aabb) -> Aabb {
        if other.is_empty() {
            return *self;
        }
        if self.is_empty() {
            return *other;
        }
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// True when the box holds no point.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }

    /// The 8 corners; bit 0 of the index selects max x, bit 1 max y, bit 2 max z.
    /// All zero for an empty box.
    pub fn corners(&self) -> [Vec3; 8] {
        if self.is_empty() {
            return [Vec3::ZERO; 8];
        }
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 != 0 { self.max.x } else { self.min.x },
                if i & 2 != 0 { self.max.y } else { self.min.y },
                if i & 4 != 0 { self.max.z } else { self.min.z },
            )
        })
    }

    /// Centre of the box (zero when empty).
    pub fn center(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            (self.min + self.max) * 0.5
        }
    }

    /// Full size `max - min` (zero when empty).
    pub fn extent(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            self.max - self.min
        }
    }

    /// Half of [`extent`](Aabb::extent).
    pub fn half_extent(&self) -> Vec3 {
        self.extent() * 0.5
    }

    /// True when `p` is inside or on the boundary.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// True when the box lies wholly outside the clip volume of `clip_from_world` on one side:
    /// left, right, bottom, top or beyond the far plane; with `near`, also in front of the near
    /// plane (a depth-clamped pass draws those, so it passes false). Conservative: a box that
    /// straddles a corner of the volume may be reported inside. Empty boxes are outside.
    pub fn outside_clip(&self, clip_from_world: &Mat4, near: bool) -> bool {
        if self.is_empty() {
            return true;
        }
        let c = self.corners().map(|p| *clip_from_world * p.extend(1.0));
        let all = |f: &dyn Fn(&glam::Vec4) -> bool| c.iter().all(f);
        all(&|v| v.x < -v.w)
            || all(&|v| v.x > v.w)
            || all(&|v| v.y < -v.w)
            || all(&|v| v.y > v.w)
            || all(&|v| v.z > v.w)
            || (near && all(&|v| v.z < -v.w))
    }

    /// The box holding this box's corners after an affine transform
    /// (`m` is applied with `transform_point3`, i.e. w is assumed to be 1).
    /// Empty stays empty.
    pub fn transformed(&self, m: &Mat4) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        Aabb::from_points(self.corners().map(|c| m.transform_point3(c)))
    }
}
/// The Morton (Z-order) code of `p` in `bounds`: 10 bits an axis, interleaved x, y, z from the
/// lowest bit, so points near each other mostly get codes near each other. Points outside the
/// box (or a NaN) clamp to its faces; an empty or flat box maps its axis to 0.
pub fn morton_code(bounds: &Aabb, p: Vec3) -> u32 {
    let extent = bounds.extent();
    let cell = |a: usize| -> u32 {
        let t = if extent[a] > 0.0 { (p[a] - bounds.min[a]) / extent[a] } else { 0.0 };
        // NaN fails both comparisons of clamp's contract, so map it to 0 first.
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        ((t * 1023.0) as u32).min(1023)
    };
    let spread = |mut v: u32| {
        v = (v | (v << 16)) & 0x0300_00ff;
        v = (v | (v << 8)) & 0x0300_f00f;
        v = (v | (v << 4)) & 0x030c_30c3;
        (v | (v << 2)) & 0x0924_9249
    };
    spread(cell(0)) | (spread(cell(1)) << 1) | (spread(cell(2)) << 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_codes_interleave_the_axes_and_clamp() {
        let b = Aabb::new(Vec3::ZERO, Vec3::splat(1023.0));
        assert_eq!(morton_code(&b, Vec3::ZERO), 0);
        assert_eq!(morton_code(&b, Vec3::new(1.0, 0.0, 0.0)), 0b001);
        assert_eq!(morton_code(&b, Vec3::new(0.0, 1.0, 0.0)), 0b010);
        assert_eq!(morton_code(&b, Vec3::new(0.0, 0.0, 1.0)), 0b100);
        assert_eq!(morton_code(&b, Vec3::new(3.0, 0.0, 0.0)), 0b1001);
        assert_eq!(morton_code(&b, Vec3::splat(1023.0)), (1 << 30) - 1);
        assert_eq!(morton_code(&b, Vec3::splat(5000.0)), (1 << 30) - 1, "outside clamps");
        assert_eq!(morton_code(&b, Vec3::splat(f32::NAN)), 0);
        assert_eq!(morton_code(&Aabb::empty(), Vec3::ONE), 0);
    }
}
