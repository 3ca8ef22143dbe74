//! A CPU ray-traced ambient-occlusion reference that GPU AO (GTAO) is measured against.
//!
//! The definition (the contract both sides follow): for a point `p` with unit normal `n`,
//!
//! `AO(p, n) = 1 − (1/π) ∫_hemisphere(n) w(d(ω)) (n·ω) dω`,
//!
//! where `d(ω)` is the distance from `p` to the first surface along `ω` (infinite if none) and
//! `w` is the occluder weight of [`occlusion_weight`]: 1 up to `R·(1−f)`, falling linearly to 0
//! at the radius `R`, 0 beyond. It is estimated by Monte Carlo with cosine-weighted directions,
//! so the estimate is `1 − mean(w)` over the rays. The directions are a Hammersley set, a
//! stratified 2-D point set, given a random toroidal shift (Cranley–Patterson rotation) per point
//! from a seeded [`Rng`]: the result is deterministic for a given seed.
//!
//! [`ao_scenes`] are the four test scenes, as data that both the GPU test and this reference
//! use, so they see the same triangles.

use crate::raytrace::TraceScene;
use glam::{Mat4, Vec2, Vec3};
use glfx_core::mesh::MeshData;
use glfx_core::primitives::{cube, cylinder, plane, uv_sphere};
use std::f32::consts::{FRAC_PI_2, TAU};

/// The occluder weight's parameters: world-space radius `R` and falloff `f ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoDefinition {
    /// Distance (world units) beyond which surfaces do not occlude.
    pub radius: f32,
    /// Fraction of the radius over which the weight fades to 0 (0: a hard cutoff at `radius`).
    pub falloff: f32,
}

/// The weight of an occluder at distance `d`: 1 for `d ≤ R·(1−f)`, falling linearly to 0 at
/// `d = R`, 0 beyond (and for an infinite or NaN `d`, no hit). `f` is clamped to [0, 1]; with
/// `f = 0` the weight is exactly 1 up to and including `R`.
pub fn occlusion_weight(d: f32, def: &AoDefinition) -> f32 {
    let f = def.falloff.clamp(0.0, 1.0);
    let full = def.radius * (1.0 - f);
    if d <= full {
        1.0
    } else if d < def.radius {
        (def.radius - d) / (def.radius * f)
    } else {
        0.0 // also NaN: no hit
    }
}

/// A small deterministic random number generator (SplitMix64): the same seed gives the same
/// sequence on every platform.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator whose sequence depends only on `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform value in [0, 1) with 24 random bits.
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
}

/// An AO estimate and its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoEstimate {
    /// `1 − mean(w)` over the rays.
    pub ao: f32,
    /// The standard error of `ao` as if the rays were independent: the sample standard
    /// deviation of `w` over √rays. Stratification only lowers the true error, so a check
    /// within a few of these is conservative.
    pub std_error: f32,
}

/// The distance from `p` along its normal at which AO rays start, to avoid self-hits: 1e-4 world
/// units, growing with the distance from the origin, where `f32` positions are coarser. Hit
/// distances are measured from the offset origin; the difference is far below any radius.
fn ray_offset(p: Vec3) -> f32 {
    1e-4 * (1.0 + p.abs().max_element() * 0.1)
}

/// Two unit tangents completing `n` to a right-handed orthonormal basis (Duff et al. 2017).
fn tangent_basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// The base-2 radical inverse of `i` (van der Corput), in [0, 1).
fn radical_inverse(i: u32) -> f32 {
    i.reverse_bits() as f32 * (1.0 / 4_294_967_296.0)
}

/// The cosine-weighted direction for the point `(u, v)` of the unit square, in the local frame
/// whose +Z is the normal: `r = √u`, azimuth `2πv`.
fn cosine_direction(u: f32, v: f32) -> Vec3 {
    let r = u.sqrt();
    let (s, c) = (v * TAU).sin_cos();
    Vec3::new(r * c, r * s, (1.0 - u).max(0.0).sqrt())
}

/// [`ao_at`] with the standard error of the estimate. `rays` is raised to 1.
pub fn ao_estimate(scene: &TraceScene, p: Vec3, n: Vec3, def: &AoDefinition, rays: u32, seed: u64) -> AoEstimate {
    let n = n.normalize();
    let (t, b) = tangent_basis(n);
    let origin = p + n * ray_offset(p);
    let rays = rays.max(1);
    let mut rng = Rng::new(seed);
    let shift = (rng.next_f32(), rng.next_f32());
    let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
    for i in 0..rays {
        // The i-th Hammersley point, shifted on the torus: still one point per 1/rays stratum.
        let u = ((i as f32 + 0.5) / rays as f32 + shift.0).fract();
        let v = (radical_inverse(i) + shift.1).fract();
        let l = cosine_direction(u, v);
        let dir = (t * l.x + b * l.y + n * l.z).normalize();
        let w = match scene.intersect(origin, dir, def.radius) {
            Some(hit) => occlusion_weight(hit.t, def) as f64,
            None => 0.0,
        };
        sum += w;
        sum_sq += w * w;
    }
    let count = rays as f64;
    let mean = sum / count;
    let variance = if rays > 1 { ((sum_sq - sum * mean) / (count - 1.0)).max(0.0) } else { 0.0 };
    AoEstimate { ao: (1.0 - mean) as f32, std_error: (variance / count).sqrt() as f32 }
}

/// The AO of point `p` with normal `n` (need not be unit) by `rays` cosine-weighted,
/// stratified rays; deterministic for a given `seed`. 1 means unoccluded.
pub fn ao_at(scene: &TraceScene, p: Vec3, n: Vec3, def: &AoDefinition, rays: u32, seed: u64) -> f32 {
    ao_estimate(scene, p, n, def, rays, seed).ao
}

/// One pixel of a reference image: the visible surface and its AO.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoPixel {
    /// The AO of the visible surface point (1 = unoccluded).
    pub ao: f32,
    /// The world-space point the pixel's centre sees.
    pub position: Vec3,
    /// The geometric (face) normal there, facing the camera; AO is taken about it.
    pub normal: Vec3,
    /// The distance in front of the camera along its forward axis (positive): the clip-space
    /// `w` of `position`, which for a perspective projection is `−z` in view space.
    pub view_depth: f32,
}

/// The seed all reference images use: pixel `i` (row-major from the bottom) gets `i` mixed in.
const IMAGE_SEED: u64 = 0x00A0_5EED;

/// Per pixel (row 0 = the BOTTOM row, OpenGL's order; pixel (x, y) is sampled through its centre
/// (x+0.5, y+0.5)), the primary ray from the camera through the pixel centre of a
/// `width`×`height` image for the world→clip matrix `view_projection` (OpenGL clip conventions,
/// NDC z in [-1, 1]); None where the ray hits nothing (sky). Otherwise the AO of the hit point
/// about its face normal by `rays` rays. The rays start on the near plane and end on the far
/// plane. Rows are shared among `available_parallelism` threads; the image is deterministic.
pub fn reference_image(
    scene: &TraceScene,
    view_projection: Mat4,
    width: u32,
    height: u32,
    def: &AoDefinition,
    rays: u32,
) -> Vec<Option<AoPixel>> {
    let inverse = view_projection.inverse();
    let next_row = std::sync::atomic::AtomicU32::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(height.max(1) as usize);
    let trace_rows = || {
        let mut done = Vec::new();
        loop {
            let y = next_row.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if y >= height {
                return done;
            }
            let row: Vec<Option<AoPixel>> = (0..width)
                .map(|x| {
                    let seed = IMAGE_SEED ^ (y as u64 * width as u64 + x as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
                    let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    let ndc = centre / Vec2::new(width as f32, height as f32) * 2.0 - 1.0;
                    trace_pixel(scene, view_projection, inverse, ndc, def, rays, seed)
                })
                .collect();
            done.push((y, row));
        }
    };
    let mut image = vec![None; width as usize * height as usize];
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads).map(|_| s.spawn(trace_rows)).collect();
        for worker in workers {
            for (y, row) in worker.join().expect("reference_image worker panicked") {
                let start = y as usize * width as usize;
                image[start..start + width as usize].copy_from_slice(&row);
            }
        }
    });
    image
}

/// One pixel of [`reference_image`]: the primary ray through NDC `ndc` and the AO where it hits.
fn trace_pixel(
    scene: &TraceScene,
    view_projection: Mat4,
    inverse: Mat4,
    ndc: Vec2,
    def: &AoDefinition,
    rays: u32,
    seed: u64,
) -> Option<AoPixel> {
    let unproject = |z: f32| {
        let h = inverse * ndc.extend(z).extend(1.0);
        h.truncate() / h.w
    };
    let (near, far) = (unproject(-1.0), unproject(1.0));
    let span = far - near;
    let length = span.length();
    let hit = scene.intersect(near, span / length, length)?;
    let view_depth = (view_projection * hit.position.extend(1.0)).w;
    let ao = ao_at(scene, hit.position, hit.normal, def, rays, seed);
    Some(AoPixel { ao, position: hit.position, normal: hit.normal, view_depth })
}

/// A test scene: meshes with model matrices, a camera, and the AO radius that suits it.
#[derive(Clone, Debug)]
pub struct AoScene {
    /// A short name for messages.
    pub name: &'static str,
    /// Object-space meshes and their model (object→world) matrices.
    pub instances: Vec<(MeshData, Mat4)>,
    /// The camera position (metres).
    pub eye: Vec3,
    /// The point the camera looks at (+Y up).
    pub target: Vec3,
    /// The vertical field of view.
    pub fov_y_radians: f32,
    /// The near clip distance.
    pub near: f32,
    /// The far clip distance.
    pub far: f32,
    /// The AO radius `R` that suits the scene.
    pub radius: f32,
}

impl AoScene {
    /// The world→clip matrix: the OpenGL right-handed perspective (NDC z in [-1, 1], glam's
    /// `camera::rh::proj::opengl::perspective`, formerly `perspective_rh_gl`) of `fov_y_radians`,
    /// `aspect`, `near` and `far`, times the right-handed look-at view from `eye` to `target`
    /// with +Y up (`camera::rh::view::look_at_mat4`, formerly `look_at_rh`).
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        use glam::camera::rh::{proj::opengl::perspective, view::look_at_mat4};
        perspective(self.fov_y_radians, aspect, self.near, self.far) * look_at_mat4(self.eye, self.target, Vec3::Y)
    }

    /// The scene's triangles in world space, in a BVH.
    pub fn trace(&self) -> TraceScene {
        let instances: Vec<(&MeshData, Mat4)> = self.instances.iter().map(|(m, x)| (m, *x)).collect();
        TraceScene::new(&instances)
    }
}

/// The floor every scene stands on: 20 × 20 m in XZ at y = 0, facing +Y.
fn floor() -> (MeshData, Mat4) {
    (plane(20.0, 20.0, 1, 1.0), Mat4::IDENTITY)
}

/// A camera position `distance` from `target`, `pitch` above the horizontal and at azimuth
/// `yaw` around +Y (0 = on +Z, increasing toward +X).
fn orbit(target: Vec3, distance: f32, yaw: f32, pitch: f32) -> Vec3 {
    target + Vec3::new(pitch.cos() * yaw.sin(), pitch.sin(), pitch.cos() * yaw.cos()) * distance
}

/// The Stanford bunny scaled to 1 m tall, centred in XZ and resting on y = 0.
fn bunny() -> (MeshData, Mat4) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/models/bunny.obj");
    let model = glfx_core::load_obj(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
    let mut mesh = MeshData::default();
    for part in model.meshes {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(&part.data.positions);
        mesh.indices.extend(part.data.indices.iter().map(|i| i + base));
    }
    let b = mesh.aabb();
    let scale = 1.0 / (b.max.y - b.min.y);
    let offset = Vec3::new(-(b.min.x + b.max.x) * 0.5, -b.min.y, -(b.min.z + b.max.z) * 0.5);
    (mesh, Mat4::from_scale(Vec3::splat(scale)) * Mat4::from_translation(offset))
}

/// The four AO test scenes (metres): "box on plane", "sphere near wall", "pole and far wall"
/// and "bunny on plane". Each view sees geometry in most pixels and shows its contact regions.
pub fn ao_scenes() -> Vec<AoScene> {
    let base = |name, instances, target: Vec3, eye, fov: f32, radius| AoScene {
        name,
        instances,
        eye,
        target,
        fov_y_radians: fov.to_radians(),
        near: 0.05,
        far: 60.0,
        radius,
    };
    // A 1 m cube on the floor, seen from 30° above; the horizon shows at the top.
    let box_target = Vec3::new(0.0, 0.25, 0.0);
    let box_on_plane = vec![floor(), (cube(1.0), Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)))];
    // A 0.5 m sphere whose side is 0.15 m from a wall at x = −0.65 (a 10 m tall upright plane facing +X).
    let wall_x = Mat4::from_translation(Vec3::new(-0.65, 5.0, 0.0)) * Mat4::from_rotation_z(-FRAC_PI_2);
    let sphere_near_wall = vec![
        floor(),
        (uv_sphere(0.5, 64, 32), Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0))),
        (plane(10.0, 20.0, 1, 1.0), wall_x),
    ];
    // A 5 cm × 3 m pole 3 m in front of a wall at z = −3 (facing +Z): the wall behind the pole is
    // beyond R from it and must come out unoccluded (the GPU "halo" case).
    let wall_z = Mat4::from_translation(Vec3::new(0.0, 5.0, -3.0)) * Mat4::from_rotation_x(FRAC_PI_2);
    let pole_and_far_wall = vec![
        floor(),
        (cylinder(0.05, 3.0, 32), Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0))),
        (plane(20.0, 10.0, 1, 1.0), wall_z),
    ];
    let bunny_target = Vec3::new(0.0, 0.4, 0.0);
    vec![
        base("box on plane", box_on_plane, box_target, orbit(box_target, 3.6, 0.6, 30f32.to_radians()), 50.0, 0.5),
        base("sphere near wall", sphere_near_wall, Vec3::new(-0.4, 0.45, 0.0), Vec3::new(0.9, 1.2, 2.4), 45.0, 0.5),
        base("pole and far wall", pole_and_far_wall, Vec3::new(0.0, 1.2, -3.0), Vec3::new(0.4, 1.5, 4.0), 40.0, 0.5),
        base(
            "bunny on plane",
            vec![floor(), bunny()],
            bunny_target,
            orbit(bunny_target, 2.4, 0.5, 25f32.to_radians()),
            45.0,
            0.3,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hard(radius: f32) -> AoDefinition {
        AoDefinition { radius, falloff: 0.0 }
    }

    #[test]
    fn occlusion_weight_is_one_then_a_linear_fade_then_zero() {
        let def = AoDefinition { radius: 2.0, falloff: 0.5 };
        let w = |d| occlusion_weight(d, &def);
        assert_eq!([w(0.0), w(1.0), w(1.5), w(2.0), w(4.0)], [1.0, 1.0, 0.5, 0.0, 0.0]);
        assert!((w(1.2) - 0.8).abs() < 1e-6, "linear in between: {}", w(1.2));
        assert_eq!(w(f32::INFINITY), 0.0, "no hit");
        assert_eq!(w(f32::NAN), 0.0, "no hit");
        // f = 0: a hard cutoff, R itself still occludes; f = 1: a fade from d = 0.
        assert_eq!([occlusion_weight(2.0, &hard(2.0)), occlusion_weight(2.001, &hard(2.0))], [1.0, 0.0]);
        let full = AoDefinition { radius: 2.0, falloff: 1.0 };
        assert_eq!(
            [occlusion_weight(0.0, &full), occlusion_weight(1.0, &full), occlusion_weight(2.0, &full)],
            [1.0, 0.5, 0.0]
        );
    }

    #[test]
    fn a_point_on_a_lone_plane_is_unoccluded() {
        let ground = plane(200.0, 200.0, 4, 1.0);
        let scene = TraceScene::new(&[(&ground, Mat4::IDENTITY)]);
        for (k, p) in [Vec3::ZERO, Vec3::new(3.7, 0.0, -12.25), Vec3::new(-49.0, 0.0, 50.0)].into_iter().enumerate() {
            let def = hard(0.25);
            assert_eq!(ao_at(&scene, p, Vec3::Y, &def, 1024, k as u64), 1.0, "above the plane at {p}");
            assert_eq!(ao_at(&scene, p, Vec3::NEG_Y, &def, 1024, k as u64), 1.0, "below the plane at {p}");
        }
    }

    /// A point on the floor under a sphere of radius r centred at height h sees the sphere as a
    /// cap of half-angle asin(r/h) about its normal, whose cosine-weighted fraction is (r/h)².
    #[test]
    fn the_floor_under_a_sphere_matches_the_closed_form() {
        let (r, segments, rings) = (0.5f32, 256u32, 128u32);
        let ball = uv_sphere(r, segments, rings);
        let ground = plane(20.0, 20.0, 1, 1.0);
        // The tessellated sphere lies between r and the distance of its faces from the centre,
        // at least r·cos(√(a² + b²)) for the half-steps a (azimuth) and b (latitude).
        let (a, b) = (std::f32::consts::PI / segments as f32, std::f32::consts::PI / (2 * rings) as f32);
        let r_inner = r * (a * a + b * b).sqrt().cos();
        for h in [1.0f32, 2.0] {
            let scene = TraceScene::new(&[(&ground, Mat4::IDENTITY), (&ball, Mat4::from_translation(Vec3::Y * h))]);
            let est = ao_estimate(&scene, Vec3::ZERO, Vec3::Y, &hard(100.0), 16384, 11);
            let (lo, hi) = (1.0 - (r / h).powi(2), 1.0 - (r_inner / h).powi(2));
            let slack = 3.0 * est.std_error;
            assert!(est.std_error > 0.0);
            assert!(
                est.ao >= lo - slack && est.ao <= hi + slack,
                "h = {h}: AO {} ± {} but the closed form gives {lo}..{hi}",
                est.ao,
                est.std_error
            );
        }
    }

    /// The definition integrated numerically for a floor point `d` from an infinite wall: a
    /// midpoint rule over polar angle θ (from the normal, +Y) and azimuth φ, in f64.
    fn wall_quadrature(d: f64, def: &AoDefinition) -> f64 {
        let (n_theta, n_phi) = (1024, 2048);
        let (d_theta, d_phi) = (std::f64::consts::FRAC_PI_2 / n_theta as f64, std::f64::consts::TAU / n_phi as f64);
        let mut occluded = 0.0;
        for i in 0..n_theta {
            let theta = (i as f64 + 0.5) * d_theta;
            let (sin_t, cos_t) = theta.sin_cos();
            let mut ring = 0.0;
            for j in 0..n_phi {
                // The ray's x component toward the wall; it meets the wall plane at t = d / x.
                let x = sin_t * ((j as f64 + 0.5) * d_phi).cos();
                if x > 0.0 {
                    ring += occlusion_weight((d / x) as f32, def) as f64;
                }
            }
            occluded += ring * cos_t * sin_t * d_theta * d_phi;
        }
        1.0 - occluded / std::f64::consts::PI
    }

    #[test]
    fn the_floor_near_a_wall_matches_a_quadrature_of_the_definition() {
        let d = 0.2f32;
        let ground = plane(20.0, 20.0, 1, 1.0);
        let wall = plane(10.0, 20.0, 1, 1.0);
        // Upright at x = d facing −X, from the floor to 10 m up.
        let wall_at = Mat4::from_translation(Vec3::new(d, 5.0, 0.0)) * Mat4::from_rotation_z(FRAC_PI_2);
        let scene = TraceScene::new(&[(&ground, Mat4::IDENTITY), (&wall, wall_at)]);
        for def in [hard(0.5), AoDefinition { radius: 0.5, falloff: 0.6 }, hard(0.15)] {
            let expected = wall_quadrature(d as f64, &def) as f32;
            let est = ao_estimate(&scene, Vec3::ZERO, Vec3::Y, &def, 16384, 3);
            let slack = 3.0 * est.std_error.max(1e-4);
            assert!(
                (est.ao - expected).abs() <= slack,
                "{def:?}: AO {} ± {} but the quadrature gives {expected}",
                est.ao,
                est.std_error
            );
            if def.radius < d {
                assert_eq!(est.ao, 1.0, "the wall is beyond R");
            } else {
                assert!(expected < 0.95, "the wall occludes something ({expected}), so the test can fail");
            }
        }
    }

    #[test]
    fn estimates_are_deterministic_per_seed() {
        let scene = ao_scenes().swap_remove(0);
        let trace = scene.trace();
        let (p, def) = (Vec3::new(0.55, 0.0, 0.2), hard(0.5));
        let a = ao_at(&trace, p, Vec3::Y, &def, 256, 5);
        assert_eq!(a, ao_at(&trace, p, Vec3::Y, &def, 256, 5));
        assert!(a > 0.0 && a < 1.0, "a crease point is partly occluded: {a}");
    }

    #[test]
    fn every_scene_mostly_sees_geometry_and_the_wall_behind_the_pole_is_open() {
        for s in ao_scenes() {
            let image = reference_image(&s.trace(), s.view_projection(1.0), 16, 16, &hard(s.radius), 4);
            let seen = image.iter().flatten().count();
            assert!(seen * 10 >= image.len() * 9, "{}: only {seen} of {} pixels see geometry", s.name, image.len());
        }
        let pole = ao_scenes().into_iter().find(|s| s.name == "pole and far wall").expect("pole scene");
        let def = hard(pole.radius);
        let behind = ao_at(&pole.trace(), Vec3::new(0.0, 1.5, -3.0), Vec3::Z, &def, 1024, 1);
        assert_eq!(behind, 1.0, "the pole is 3 m from the wall, beyond R = {}", pole.radius);
    }

    /// The camera ray through NDC `(nx, ny)`, from the scene's own camera parameters rather than
    /// the inverse view-projection `reference_image` uses.
    fn camera_ray(s: &AoScene, aspect: f32, nx: f32, ny: f32) -> (Vec3, Vec3) {
        let forward = (s.target - s.eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        let k = (s.fov_y_radians * 0.5).tan();
        (forward, (forward + right * (nx * k * aspect) + up * (ny * k)).normalize())
    }

    #[test]
    fn reference_image_of_the_box_scene() {
        let s = ao_scenes().swap_remove(0);
        assert_eq!(s.name, "box on plane");
        let (w, h) = (32u32, 32u32);
        let def = hard(s.radius);
        let trace = s.trace();
        let image = reference_image(&trace, s.view_projection(1.0), w, h, &def, 64);
        assert_eq!(image.len(), (w * h) as usize);
        let (mut crease, mut far_out, mut sky) = (Vec::new(), Vec::new(), 0);
        for (i, px) in image.iter().enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let (nx, ny) = ((x as f32 + 0.5) / w as f32 * 2.0 - 1.0, (y as f32 + 0.5) / h as f32 * 2.0 - 1.0);
            let (forward, dir) = camera_ray(&s, 1.0, nx, ny);
            // Where the floor meets this ray (None when the ray looks up).
            let floor_hit = (dir.y < 0.0).then(|| s.eye + dir * (-s.eye.y / dir.y));
            let Some(px) = px else {
                sky += 1;
                // The eye is above the cube, so a ray that does not look down sees nothing.
                let on_floor = floor_hit.is_some_and(|f| f.x.abs() < 9.9 && f.z.abs() < 9.9);
                assert!(!on_floor, "pixel ({x}, {y}) looks at the floor but is sky");
                continue;
            };
            assert!(px.ao.is_finite() && (0.0..=1.0).contains(&px.ao), "pixel ({x}, {y}): AO {}", px.ao);
            let to_hit = px.position - s.eye;
            assert!(to_hit.cross(dir).length() < 1e-3, "pixel ({x}, {y}) sees {} off its ray", px.position);
            assert!((px.view_depth - to_hit.dot(forward)).abs() < 1e-3 * px.view_depth, "pixel ({x}, {y}) depth");
            assert!(px.normal.dot(dir) < 0.0, "the normal faces the camera");
            if px.position.y.abs() < 1e-4 && px.normal.y > 0.999 {
                // A floor point: its distance outside the cube's 1 m footprint.
                let gap = px.position.x.abs().max(px.position.z.abs()) - 0.5;
                if gap < 0.1 {
                    crease.push(px.ao);
                } else if gap > 2.0 {
                    far_out.push(px.ao);
                }
            }
        }
        assert!(sky > 0 && sky < image.len() / 3, "{sky} sky pixels: the horizon shows at the top");
        assert!(crease.len() >= 3 && far_out.len() >= 10, "{} crease, {} far pixels", crease.len(), far_out.len());
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
        assert!(far_out.iter().all(|&a| a == 1.0), "nothing within R of the far floor: {far_out:?}");
        assert!(mean(&crease) < 0.75, "the crease is dark: {crease:?}");
        assert_eq!(image, reference_image(&trace, s.view_projection(1.0), w, h, &def, 64), "deterministic");
    }

    /// Writes `ao-reference-NAME.png` (AO as grey, sky blue, top row first) to the test output folder.
    fn write_png(s: &AoScene, image: &[Option<AoPixel>], size: u32) {
        let mut img = image::RgbImage::new(size, size);
        for (i, px) in image.iter().enumerate() {
            let (x, y) = (i as u32 % size, size - 1 - i as u32 / size);
            let c = px.map_or([90, 140, 220], |p| [(p.ao * 255.0).round() as u8; 3]);
            img.put_pixel(x, y, image::Rgb(c));
        }
        let path = crate::output_dir().join(format!("ao-reference-{}.png", s.name.replace(' ', "-")));
        img.save(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        println!("wrote {}", path.display());
    }

    /// Times a 128×128, 512-ray reference of each scene (run with `--ignored --nocapture`).
    #[test]
    #[ignore]
    fn time_full_references() {
        for s in ao_scenes() {
            let start = std::time::Instant::now();
            let trace = s.trace();
            let built = start.elapsed();
            let def = AoDefinition { radius: s.radius, falloff: 0.0 };
            let image = reference_image(&trace, s.view_projection(1.0), 128, 128, &def, 512);
            let hits: Vec<f32> = image.iter().flatten().map(|p| p.ao).collect();
            write_png(&s, &image, 128);
            println!(
                "{:>18}: {} triangles, BVH {:.1} ms, image {:.2} s; {:.1}% geometry, mean AO {:.3}, min {:.3}",
                s.name,
                trace.triangle_count(),
                built.as_secs_f64() * 1e3,
                (start.elapsed() - built).as_secs_f64(),
                100.0 * hits.len() as f64 / image.len() as f64,
                hits.iter().sum::<f32>() / hits.len().max(1) as f32,
                hits.iter().cloned().fold(1.0, f32::min),
            );
        }
    }
}
