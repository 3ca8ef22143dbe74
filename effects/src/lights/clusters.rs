//! Clustered light culling on the CPU, as Bevy's `assign_lights_to_clusters` does: the view is
//! cut into screen tiles × exponential depth slices, and each light is listed in every cluster
//! its bounding sphere may reach. The lit pass finds a pixel's cluster from its position and
//! view depth and loops over that cluster's list only.
//!
//! A light's clusters are a box of tiles × slices: the slices its sphere spans in view depth,
//! and the tiles its sphere's view-space bounding box projects to (the projection of a box in
//! front of the eye is the hull of its projected corners, so the tiles hold the sphere's image),
//! widened by a pixel for TAA's jitter. A sphere crossing the near plane covers every tile.

use glam::{Vec3, Vec4Swizzles};
use glfx_core::punctual::Punctual;
use glfx_core::Camera;

/// How the view is cut: what the lit pass needs to find a pixel's cluster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterGrid {
    /// Tiles across, tiles down, depth slices.
    pub dims: [u32; 3],
    /// A tile's edge in pixels.
    pub tile_px: u32,
    /// `slice = floor(ln(depth) · scale + bias)`.
    pub slice_scale: f32,
    /// See [`ClusterGrid::slice_scale`].
    pub slice_bias: f32,
}

impl ClusterGrid {
    /// The grid for a `size` viewport seen by `camera`.
    pub fn new(size: (u32, u32), tile_px: u32, slices: u32, camera: &Camera) -> ClusterGrid {
        let (_, _, near, far) = camera.sanitized_params();
        let tiles = |n: u32| n.div_ceil(tile_px).max(1);
        let scale = slices as f32 / (far / near).ln().max(1e-6);
        ClusterGrid {
            dims: [tiles(size.0), tiles(size.1), slices],
            tile_px,
            slice_scale: scale,
            slice_bias: -near.ln() * scale,
        }
    }

    /// Clusters in the grid.
    pub fn len(&self) -> usize {
        self.dims.iter().map(|&d| d as usize).product()
    }

    /// Whether the grid has no cluster (never: every dimension is at least 1).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The slice of view depth `depth`, as the shader computes it.
    pub fn slice(&self, depth: f32) -> u32 {
        let s = (depth.max(1e-6).ln() * self.slice_scale + self.slice_bias).floor();
        (s.max(0.0) as u32).min(self.dims[2] - 1)
    }

    /// The index of the cluster at pixel `(x, y)` and view depth `depth`.
    pub fn index(&self, x: f32, y: f32, depth: f32) -> usize {
        let t = |p: f32, n: u32| ((p.max(0.0) as u32) / self.tile_px).min(n - 1) as usize;
        let [w, h, _] = self.dims.map(|d| d as usize);
        (self.slice(depth) as usize * h + t(y, self.dims[1])) * w + t(x, self.dims[0])
    }
}

/// The clusters' lists as the lit pass reads them: for cluster `c`, `words[2c]` is the offset
/// of its list in `words` and `words[2c + 1]` its length; the lists follow the header.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClusterLists {
    /// Header, then the light indices.
    pub words: Vec<u32>,
    /// The longest list.
    pub max_per_cluster: u32,
}

impl ClusterLists {
    /// The lights listed in cluster `c`.
    pub fn lights(&self, c: usize) -> &[u32] {
        let (offset, count) = (self.words[2 * c] as usize, self.words[2 * c + 1] as usize);
        &self.words[offset..offset + count]
    }
}

/// The box of clusters a light may reach: `[x0, x1] × [y0, y1] × [s0, s1]`, or `None` when it
/// reaches none.
fn cluster_box(grid: &ClusterGrid, size: (u32, u32), camera: &Camera, light: &Punctual) -> Option<[[u32; 2]; 3]> {
    let (_, _, near, far) = camera.sanitized_params();
    let last = grid.dims.map(|d| d - 1);
    let (center, radius) = light.bounding_sphere();
    if !radius.is_finite() {
        return Some([[0, last[0]], [0, last[1]], [0, last[2]]]);
    }
    let c = camera.view().transform_point3(center);
    let depth = -c.z;
    let (d0, d1) = (depth - radius, depth + radius);
    if d1 < near || d0 > far {
        return None;
    }
    // A margin of a thousandth in depth covers the shader's own rounding of the slice.
    let slices = [grid.slice(d0.max(near) * 0.999), grid.slice(d1.min(far) * 1.001)];
    if d0 <= near {
        return Some([[0, last[0]], [0, last[1]], slices]);
    }
    let projection = camera.projection();
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::INFINITY), glam::Vec2::splat(f32::NEG_INFINITY));
    for corner in 0..8 {
        let pick = |bit: u32, a: f32, b: f32| if corner & bit == 0 { a } else { b };
        let p = Vec3::new(pick(1, c.x - radius, c.x + radius), pick(2, c.y - radius, c.y + radius), -pick(4, d0, d1));
        let clip = projection * p.extend(1.0);
        let ndc = clip.xy() / clip.w;
        lo = lo.min(ndc);
        hi = hi.max(ndc);
    }
    let to_px = |ndc: f32, n: u32| (ndc * 0.5 + 0.5) * n as f32;
    let tiles = |a: f32, b: f32, n: u32, last: u32| -> Option<[u32; 2]> {
        let (p0, p1) = (to_px(a, n) - 1.0, to_px(b, n) + 1.0);
        if p1 < 0.0 || p0 > n as f32 {
            return None;
        }
        let t = |p: f32| ((p.max(0.0) as u32) / grid.tile_px).min(last);
        Some([t(p0), t(p1)])
    };
    Some([tiles(lo.x, hi.x, size.0, last[0])?, tiles(lo.y, hi.y, size.1, last[1])?, slices])
}

/// Lists each of `lights` (indices into it) in every cluster of `grid` it may reach.
pub fn assign(grid: &ClusterGrid, size: (u32, u32), camera: &Camera, lights: &[Punctual]) -> ClusterLists {
    let boxes: Vec<Option<[[u32; 2]; 3]>> = lights.iter().map(|l| cluster_box(grid, size, camera, l)).collect();
    let n = grid.len();
    let [w, h, _] = grid.dims.map(|d| d as usize);
    let each = |b: &[[u32; 2]; 3], f: &mut dyn FnMut(usize)| {
        for s in b[2][0]..=b[2][1] {
            for y in b[1][0]..=b[1][1] {
                for x in b[0][0]..=b[0][1] {
                    f((s as usize * h + y as usize) * w + x as usize);
                }
            }
        }
    };
    let mut counts = vec![0u32; n];
    for b in boxes.iter().flatten() {
        each(b, &mut |c| counts[c] += 1);
    }
    let total: usize = counts.iter().map(|&c| c as usize).sum();
    let mut words = vec![0u32; 2 * n + total];
    let mut next = 2 * n as u32;
    for (c, &count) in counts.iter().enumerate() {
        words[2 * c] = next;
        next += count;
    }
    let mut fill: Vec<u32> = (0..n).map(|c| words[2 * c]).collect();
    for (i, b) in boxes.iter().enumerate() {
        if let Some(b) = b {
            each(b, &mut |c| {
                words[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
    }
    for (c, &count) in counts.iter().enumerate() {
        words[2 * c + 1] = count;
    }
    ClusterLists { words, max_per_cluster: counts.iter().copied().max().unwrap_or(0) }
}

/// The view depth and pixel of world point `p` (for tests and references).
pub fn pixel_of(camera: &Camera, size: (u32, u32), p: Vec3) -> Option<(f32, f32, f32)> {
    let clip = camera.view_projection() * p.extend(1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.xyz() / clip.w;
    let depth = -(camera.view() * p.extend(1.0)).z;
    Some(((ndc.x * 0.5 + 0.5) * size.0 as f32, (ndc.y * 0.5 + 0.5) * size.1 as f32, depth))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glfx_core::{Falloff, PointLight, SpotLight};

    struct Rng(u32);
    impl Rng {
        fn f(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (self.0 >> 8) as f32 / (1u32 << 24) as f32
        }
        fn v(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
            lo + (hi - lo) * Vec3::new(self.f(), self.f(), self.f())
        }
    }

    fn lights(rng: &mut Rng, n: usize, max_range: f32) -> Vec<Punctual> {
        (0..n)
            .map(|i| {
                let position = rng.v(Vec3::new(-20.0, 0.0, -40.0), Vec3::new(20.0, 6.0, 8.0));
                let range = 0.1 * max_range + 0.9 * max_range * rng.f();
                if i % 3 == 0 {
                    let outer = 0.05 + 1.5 * rng.f();
                    let direction = rng.v(Vec3::splat(-1.0), Vec3::splat(1.0)).normalize_or(Vec3::NEG_Y);
                    let s = SpotLight { position, direction, color: Vec3::ONE, intensity: 1.0, range, inner_cone: outer * 0.3, outer_cone: outer, shadows: false };
                    s.checked("t").unwrap().0.punctual()
                } else {
                    PointLight { falloff: Falloff::InverseSquare, ..PointLight::smooth(position, Vec3::ONE, 1.0, range) }.punctual()
                }
            })
            .collect()
    }

    fn camera() -> Camera {
        Camera::looking_at(Vec3::new(0.0, 3.0, 6.0), Vec3::new(0.0, 1.0, -10.0), 1.0, 16.0 / 9.0, 0.1, 60.0)
    }

    #[test]
    fn no_lit_pixel_misses_its_light() {
        // bevy#24721 (spot lights dropped by their cone's cull): every visible point a light
        // reaches must find that light in its cluster's list.
        let mut rng = Rng(3);
        let (size, cam) = ((320, 180), camera());
        let lights = lights(&mut rng, 300, 6.5);
        let grid = ClusterGrid::new(size, 32, 16, &cam);
        let lists = assign(&grid, size, &cam, &lights);
        let mut checked = 0;
        for _ in 0..40_000 {
            let l = (rng.f() * lights.len() as f32) as usize % lights.len();
            let light = &lights[l];
            let p = light.position + rng.v(Vec3::splat(-1.0), Vec3::splat(1.0)) * light.range;
            let Some((x, y, depth)) = pixel_of(&cam, size, p) else { continue };
            let inside = (0.0..size.0 as f32).contains(&x) && (0.0..size.1 as f32).contains(&y);
            if !inside || !(0.1..60.0).contains(&depth) || light.attenuation(p) <= 0.0 {
                continue;
            }
            checked += 1;
            let c = grid.index(x, y, depth);
            assert!(lists.lights(c).contains(&(l as u32)), "light {l} {light:?} misses {p} (pixel {x},{y} depth {depth})");
        }
        assert!(checked > 5_000, "{checked}");
    }

    #[test]
    fn a_cluster_lists_few_of_many_small_lights() {
        let mut rng = Rng(11);
        let (size, cam) = ((1280, 720), camera());
        let lights = lights(&mut rng, 1024, 1.5);
        let grid = ClusterGrid::new(size, 32, 16, &cam);
        let lists = assign(&grid, size, &cam, &lights);
        let listed = lists.words.len() - 2 * grid.len();
        let mean = listed as f32 / grid.len() as f32;
        assert!(mean < 10.0 && lists.max_per_cluster < 100, "mean {mean}, max {}", lists.max_per_cluster);
        // A light behind the camera is in no list.
        let behind = [PointLight::smooth(Vec3::new(0.0, 3.0, 20.0), Vec3::ONE, 1.0, 2.0).punctual()];
        let none = assign(&grid, size, &cam, &behind);
        assert_eq!(none.words.len(), 2 * grid.len());
        // An unbounded one is in every list.
        let sky = [PointLight { range: f32::INFINITY, falloff: Falloff::InverseSquare, ..PointLight::smooth(Vec3::ZERO, Vec3::ONE, 1.0, 1.0) }.punctual()];
        assert_eq!(assign(&grid, size, &cam, &sky).words.len(), 3 * grid.len());
    }

    #[test]
    fn slices_cover_near_to_far() {
        let cam = camera();
        let g = ClusterGrid::new((100, 100), 32, 16, &cam);
        assert_eq!(g.dims, [4, 4, 16]);
        assert_eq!(g.slice(0.1), 0);
        assert_eq!(g.slice(59.9), 15);
        assert_eq!(g.slice(1e9), 15);
        assert_eq!(g.slice(0.0), 0);
        let mut last = 0;
        for i in 1..100 {
            let s = g.slice(0.1 * 600f32.powf(i as f32 / 100.0));
            assert!(s >= last);
            last = s;
        }
    }
}
