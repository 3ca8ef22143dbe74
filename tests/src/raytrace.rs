//! A small CPU ray tracer for reference images: world-space triangles in a bounding volume
//! hierarchy (binned SAH over triangle centroids, flattened nodes, slab test) and
//! Möller–Trumbore ray/triangle intersection. Triangles are two-sided: a ray hits either face.

use glam::{Mat4, Vec3};
use glfx_core::mesh::MeshData;

/// The nearest surface a ray met.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) ray direction; in units of `dir` when it is not unit.
    pub t: f32,
    /// The world-space hit point, `origin + t * dir`.
    pub position: Vec3,
    /// The triangle's geometric (face) normal, unit, turned to face the ray origin.
    pub normal: Vec3,
    /// Which instance (index into [`TraceScene::new`]'s list) and which of its mesh's
    /// triangles (index into `MeshData::triangles`).
    pub instance: u32,
    /// See [`Hit::instance`].
    pub triangle: u32,
    /// Barycentric weights of the triangle's second and third corners at the hit.
    pub uv: glam::Vec2,
}

/// One triangle kept as a vertex and two edges, the form Möller–Trumbore wants.
#[derive(Clone, Copy, Debug)]
struct Triangle {
    v0: Vec3,
    e1: Vec3,
    e2: Vec3,
}

impl Triangle {
    /// Ray parameter and barycentrics of the hit with `t > 0`, or `None`. Edges and vertices
    /// count as inside, so a ray through a shared edge of two triangles cannot slip between them.
    #[inline]
    fn intersect(&self, origin: Vec3, dir: Vec3) -> Option<(f32, f32, f32)> {
        let p = dir.cross(self.e2);
        let det = self.e1.dot(p);
        if det == 0.0 || !det.is_finite() {
            return None; // the ray is parallel to the triangle's plane (or the triangle is degenerate)
        }
        let inv_det = 1.0 / det;
        let s = origin - self.v0;
        let u = s.dot(p) * inv_det;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(self.e1);
        let v = dir.dot(q) * inv_det;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = self.e2.dot(q) * inv_det;
        (t > 0.0).then_some((t, u, v))
    }

    fn centroid(&self) -> Vec3 {
        self.v0 + (self.e1 + self.e2) / 3.0
    }

    fn bounds(&self) -> Bounds {
        let (a, b, c) = (self.v0, self.v0 + self.e1, self.v0 + self.e2);
        Bounds { min: a.min(b).min(c), max: a.max(b).max(c) }
    }
}

/// An axis-aligned box; the empty one has `min = +inf`, `max = -inf`.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    min: Vec3,
    max: Vec3,
}

impl Bounds {
    const EMPTY: Bounds = Bounds { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    fn grow(self, p: Vec3) -> Bounds {
        Bounds { min: self.min.min(p), max: self.max.max(p) }
    }

    /// Half the surface area (the SAH only compares areas); 0 for the empty box.
    fn half_area(self) -> f32 {
        let e = (self.max - self.min).max(Vec3::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// A flattened BVH node: a leaf (`count > 0`) holds `tris[first..first + count]`; an interior
/// node (`count == 0`) has its two children at `first` and `first + 1`.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: Vec3,
    max: Vec3,
    first: u32,
    count: u32,
}

/// Slab margin: a box's far distance is stretched by a few ulps so that rounding in the slab
/// test never drops a triangle lying on the box's face (PBRT's `1 + 2γ(3)`).
const SLAB_MARGIN: f32 = 1.0 + 4.0 * f32::EPSILON;

impl Node {
    /// Entry distance of the ray into the box if it enters before `t_max`, else infinity.
    /// `inv_dir` has no infinities (see [`safe_recip`]), so no `0 × inf` NaN can appear.
    #[inline]
    fn entry(&self, origin: Vec3, inv_dir: Vec3, t_max: f32) -> f32 {
        let t1 = (self.min - origin) * inv_dir;
        let t2 = (self.max - origin) * inv_dir;
        let near = t1.min(t2).max_element().max(0.0);
        let far = (t1.max(t2).min_element() * SLAB_MARGIN).min(t_max);
        if near <= far {
            near
        } else {
            f32::INFINITY
        }
    }
}

/// `1 / c`, with ±1e30 for a zero component so the slab test stays NaN-free.
fn safe_recip(d: Vec3) -> Vec3 {
    let r = |c: f32| if c.abs() < 1e-30 { 1e30f32.copysign(c) } else { 1.0 / c };
    Vec3::new(r(d.x), r(d.y), r(d.z))
}

/// Deepest BVH level; a node there is a leaf whatever its size (the traversal stack is sized by it).
const MAX_DEPTH: usize = 60;
/// Number of SAH bins per axis.
const BINS: usize = 16;
/// Largest leaf the SAH may keep when splitting would not pay.
const MAX_LEAF: usize = 8;

/// World-space triangles of every instance (positions transformed by the model matrix) in a BVH.
#[derive(Clone, Debug)]
pub struct TraceScene {
    tris: Vec<Triangle>,
    /// Each triangle's (instance, triangle), in the BVH's order.
    ids: Vec<(u32, u32)>,
    nodes: Vec<Node>,
}

impl TraceScene {
    /// Collects the triangles of every `(mesh, model matrix)` instance in world space and builds
    /// the BVH. Triangles with an out-of-range index or a non-finite corner are skipped.
    pub fn new(instances: &[(&MeshData, Mat4)]) -> TraceScene {
        let (mut tris, mut ids) = (Vec::new(), Vec::new());
        for (k, (mesh, model)) in instances.iter().enumerate() {
            let world: Vec<Vec3> = mesh.positions.iter().map(|p| model.transform_point3(*p)).collect();
            for (t, [a, b, c]) in mesh.triangles().enumerate() {
                let (Some(&a), Some(&b), Some(&c)) = (world.get(a), world.get(b), world.get(c)) else { continue };
                if a.is_finite() && b.is_finite() && c.is_finite() {
                    tris.push(Triangle { v0: a, e1: b - a, e2: c - a });
                    ids.push((k as u32, t as u32));
                }
            }
        }
        let mut scene = TraceScene { tris, ids, nodes: Vec::new() };
        scene.build();
        scene
    }

    /// Number of triangles in the scene.
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Nearest hit with t in (0, t_max): t, position, and the geometric (face) normal turned to
    /// face the ray origin. `dir` need not be unit (t is then in its units); a zero or
    /// non-finite ray hits nothing.
    pub fn intersect(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<Hit> {
        if self.nodes.is_empty() || !origin.is_finite() || !dir.is_finite() || dir == Vec3::ZERO {
            return None;
        }
        let inv_dir = safe_recip(dir);
        let mut best = (t_max, usize::MAX, 0.0, 0.0);
        let mut stack = [0u32; MAX_DEPTH + 2];
        let mut top = 0;
        if self.nodes[0].entry(origin, inv_dir, t_max) < f32::INFINITY {
            top = 1; // the root is stack[0] = 0
        }
        while top > 0 {
            top -= 1;
            let node = self.nodes[stack[top] as usize];
            if node.count > 0 {
                let range = node.first as usize..(node.first + node.count) as usize;
                for i in range {
                    if let Some((t, u, v)) = self.tris[i].intersect(origin, dir) {
                        if t < best.0 {
                            best = (t, i, u, v);
                        }
                    }
                }
                continue;
            }
            // Visit the nearer child first (pushed last) so `best` shrinks early.
            let (l, r) = (node.first, node.first + 1);
            let tl = self.nodes[l as usize].entry(origin, inv_dir, best.0);
            let tr = self.nodes[r as usize].entry(origin, inv_dir, best.0);
            let (near, far, t_near, t_far) = if tl <= tr { (l, r, tl, tr) } else { (r, l, tr, tl) };
            if t_far < f32::INFINITY {
                stack[top] = far;
                top += 1;
            }
            if t_near < f32::INFINITY {
                stack[top] = near;
                top += 1;
            }
        }
        (best.1 != usize::MAX).then(|| self.hit(best, origin, dir))
    }

    /// [`intersect`](Self::intersect) by testing every triangle: slow, for checking the BVH.
    pub fn intersect_brute_force(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<Hit> {
        if !origin.is_finite() || !dir.is_finite() || dir == Vec3::ZERO {
            return None;
        }
        let mut best = (t_max, usize::MAX, 0.0, 0.0);
        for (i, tri) in self.tris.iter().enumerate() {
            if let Some((t, u, v)) = tri.intersect(origin, dir) {
                if t < best.0 {
                    best = (t, i, u, v);
                }
            }
        }
        (best.1 != usize::MAX).then(|| self.hit(best, origin, dir))
    }

    fn hit(&self, (t, tri, u, v): (f32, usize, f32, f32), origin: Vec3, dir: Vec3) -> Hit {
        let n = self.tris[tri].e1.cross(self.tris[tri].e2).normalize_or_zero();
        let normal = if n.dot(dir) > 0.0 { -n } else { n };
        let (instance, triangle) = self.ids[tri];
        Hit { t, position: origin + dir * t, normal, instance, triangle, uv: glam::Vec2::new(u, v) }
    }

    /// Builds the BVH over `tris`, reordering them so every leaf's triangles are contiguous.
    fn build(&mut self) {
        if self.tris.is_empty() {
            return;
        }
        let centroids: Vec<Vec3> = self.tris.iter().map(Triangle::centroid).collect();
        let bounds: Vec<Bounds> = self.tris.iter().map(Triangle::bounds).collect();
        let mut order: Vec<u32> = (0..self.tris.len() as u32).collect();
        let mut nodes = vec![Node { min: Vec3::ZERO, max: Vec3::ZERO, first: 0, count: 0 }];
        let input = BuildInput { centroids: &centroids, bounds: &bounds };
        input.build_node(&mut nodes, 0, &mut order, 0, 0);
        self.tris = order.iter().map(|&i| self.tris[i as usize]).collect();
        self.ids = order.iter().map(|&i| self.ids[i as usize]).collect();
        self.nodes = nodes;
    }
}

/// Per-triangle data the BVH build reads.
struct BuildInput<'a> {
    centroids: &'a [Vec3],
    bounds: &'a [Bounds],
}

impl BuildInput<'_> {
    /// Fills `nodes[index]` with the subtree over `order` (which starts at `first` in the final
    /// triangle order), splitting by the binned SAH, or at the median when no bin split exists.
    fn build_node(&self, nodes: &mut Vec<Node>, index: usize, order: &mut [u32], first: usize, depth: usize) {
        let b = order.iter().fold(Bounds::EMPTY, |acc, &i| acc.union(self.bounds[i as usize]));
        let cb = order.iter().fold(Bounds::EMPTY, |acc, &i| acc.grow(self.centroids[i as usize]));
        nodes[index] = Node { min: b.min, max: b.max, first: first as u32, count: order.len() as u32 };
        let extent = cb.max - cb.min;
        let axis = extent.max_position();
        // (`extent` is never NaN: the triangles are finite.)
        if order.len() <= 2 || depth >= MAX_DEPTH || extent[axis] <= 0.0 {
            return; // a leaf: too small, too deep, or every centroid at one point
        }
        let mid = match self.sah_split(order, cb) {
            Some((cost, mid)) if cost < order.len() as f32 * b.half_area() || order.len() > MAX_LEAF => mid,
            Some(_) => return, // splitting would cost more than testing every triangle
            None => {
                let key = |i: &u32| self.centroids[*i as usize][axis];
                order.sort_unstable_by(|a, b| key(a).total_cmp(&key(b)));
                order.len() / 2
            }
        };
        let left = nodes.len();
        nodes.push(nodes[index]);
        nodes.push(nodes[index]);
        nodes[index].first = left as u32;
        nodes[index].count = 0;
        let (lo, hi) = order.split_at_mut(mid);
        self.build_node(nodes, left, lo, first, depth + 1);
        self.build_node(nodes, left + 1, hi, first + mid, depth + 1);
    }

    /// The cheapest binned SAH split over all three axes: its cost (sum of child area × count)
    /// and the size of the left part, with `order` partitioned accordingly. `None` when every
    /// candidate leaves one side empty.
    fn sah_split(&self, order: &mut [u32], cb: Bounds) -> Option<(f32, usize)> {
        let extent = cb.max - cb.min;
        let bin_of = |i: u32, axis: usize| {
            let f = (self.centroids[i as usize][axis] - cb.min[axis]) / extent[axis] * BINS as f32;
            (f as usize).min(BINS - 1)
        };
        let mut best: Option<(f32, usize, usize)> = None; // (cost, axis, first bin on the right)
        for axis in (0..3).filter(|&a| extent[a] > 0.0) {
            let mut bins = [(Bounds::EMPTY, 0usize); BINS];
            for &i in order.iter() {
                let bin = &mut bins[bin_of(i, axis)];
                *bin = (bin.0.union(self.bounds[i as usize]), bin.1 + 1);
            }
            // Sweep from the right, then from the left, to get both sides of every boundary.
            let mut right = [(0.0f32, 0usize); BINS];
            let (mut rb, mut rn) = (Bounds::EMPTY, 0);
            for k in (1..BINS).rev() {
                (rb, rn) = (rb.union(bins[k].0), rn + bins[k].1);
                right[k] = (rb.half_area(), rn);
            }
            let (mut lb, mut ln) = (Bounds::EMPTY, 0);
            for k in 1..BINS {
                (lb, ln) = (lb.union(bins[k - 1].0), ln + bins[k - 1].1);
                if ln == 0 || right[k].1 == 0 {
                    continue;
                }
                let cost = lb.half_area() * ln as f32 + right[k].0 * right[k].1 as f32;
                if best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, k));
                }
            }
        }
        let (cost, axis, split) = best?;
        let mut mid = 0;
        for j in 0..order.len() {
            if bin_of(order[j], axis) < split {
                order.swap(j, mid);
                mid += 1;
            }
        }
        Some((cost, mid))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ao_reference::{ao_scenes, Rng};

    /// A uniformly random unit vector.
    fn random_dir(rng: &mut Rng) -> Vec3 {
        let z = rng.next_f32() * 2.0 - 1.0;
        let phi = rng.next_f32() * std::f32::consts::TAU;
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }

    #[test]
    fn bvh_nearest_hit_matches_brute_force_on_the_bunny_scene() {
        let scene = ao_scenes().into_iter().find(|s| s.name == "bunny on plane").expect("bunny scene");
        let trace = scene.trace();
        assert!(trace.triangle_count() > 3000, "the bunny has thousands of triangles");
        let mut rng = Rng::new(7);
        let (mut hits, mut rays) = (0, 0);
        for k in 0..600 {
            // Origins around the bunny; half the rays aim at a random point near it, so most hit.
            let origin = Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 2.0, rng.next_f32() * 4.0 - 2.0);
            let dir = if k % 2 == 0 {
                let aim = Vec3::new(rng.next_f32() - 0.5, rng.next_f32(), rng.next_f32() - 0.5);
                (aim - origin).normalize()
            } else {
                random_dir(&mut rng)
            };
            let t_max = if k % 3 == 0 { 0.3 + rng.next_f32() } else { f32::INFINITY };
            let (fast, slow) = (trace.intersect(origin, dir, t_max), trace.intersect_brute_force(origin, dir, t_max));
            rays += 1;
            match (fast, slow) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    hits += 1;
                    assert!((a.t - b.t).abs() <= 1e-4, "ray {k}: BVH t {} vs brute force {}", a.t, b.t);
                    assert!(a.t < t_max && a.t > 0.0);
                }
                (a, b) => panic!("ray {k} from {origin} along {dir}: BVH {a:?} vs brute force {b:?}"),
            }
        }
        assert!(hits > rays / 3, "only {hits} of {rays} rays hit: the test would check little");
    }

    #[test]
    fn hit_normal_faces_the_ray_origin() {
        let plane = glfx_core::primitives::plane(4.0, 4.0, 1, 1.0);
        let trace = TraceScene::new(&[(&plane, Mat4::IDENTITY)]);
        let down = trace.intersect(Vec3::new(0.1, 1.0, 0.2), Vec3::NEG_Y, f32::INFINITY).expect("hit from above");
        assert!((down.t - 1.0).abs() < 1e-6 && down.normal.abs_diff_eq(Vec3::Y, 1e-6));
        assert!(down.position.abs_diff_eq(Vec3::new(0.1, 0.0, 0.2), 1e-6));
        let up = trace.intersect(Vec3::new(0.1, -2.0, 0.2), Vec3::Y, f32::INFINITY).expect("hit from below");
        assert!((up.t - 2.0).abs() < 1e-6 && up.normal.abs_diff_eq(Vec3::NEG_Y, 1e-6));
        assert!(trace.intersect(Vec3::new(0.1, 1.0, 0.2), Vec3::NEG_Y, 0.99).is_none(), "t_max bounds the hit");
        assert!(trace.intersect(Vec3::new(0.1, 1.0, 0.2), Vec3::Y, f32::INFINITY).is_none(), "nothing behind");
    }
}
