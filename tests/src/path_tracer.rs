//! A path tracer for a whole glfx [`Scene`]: the ground truth for light transport.
//!
//! - One primary ray per pixel centre (the rasteriser's sample), through the tests crate's BVH
//!   ([`crate::raytrace`]); the shading normal is the interpolated vertex normal, as the lit
//!   pass's.
//! - The glTF BRDF the shaders use ([`glfx_core::brdf::evaluate_vectors`]).
//! - The sun and the point and spot lights (their falloffs and cones,
//!   [`glfx_core::punctual::Punctual::attenuation`]) by next-event estimation with a shadow ray;
//!   every light is occluded (in the rasteriser only those that cast are), by what lies more
//!   than [`LIGHT_BODY`] from it.
//! - The environment (the baked sky without its disc, or a constant) by BRDF sampling: a
//!   mixture of cosine and GGX half-vector sampling, weighted by the mixture's pdf.
//! - [`Settings::bounces`] surfaces after the primary gather light (0: the environment only, no
//!   interreflection); [`Settings::env_visibility`] off lets environment rays pass through
//!   geometry (the lit pass's IBL without AO).
//! - Material factors only: a scene with texture maps is refused, rather than traced wrong
//!   ([`crate::flat_maps::flatten`] folds them into the factors).
//! - Emissive surfaces light others where a path meets them (the lit pass's emission lights
//!   nothing): the light sources are the punctual lights, their glowing beads only add.
//! - The rows are split between the machine's cores; each pixel draws from its own stream, so
//!   the image does not depend on how many.
//!
//! Convergence: each pixel keeps its samples' variance; [`Image::relative_error`] is the mean
//! standard error over the mean.

use glam::{Mat3, Mat4, Vec2, Vec3};
use glfx_core::brdf::{evaluate_vectors, MIN_PERCEPTUAL_ROUGHNESS};
use glfx_core::punctual::Punctual;
use glfx_core::{Camera, MeshData, Scene, Sun};

use crate::ao_reference::Rng;
use crate::light_grid::LightGrid;
use crate::raytrace::{Hit, TraceScene};

/// What lights the scene besides its lights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Environment {
    /// The sky pass's radiance without the sun's disc (`glfx_effects::sky::radiance`).
    Sky,
    /// A constant radiance (the lit pass's `Scene::ambient` without IBL).
    Constant(Vec3),
}

/// How the paths are traced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Paths per pixel after the primary hit.
    pub samples: u32,
    /// Surfaces after the primary whose light is gathered.
    pub bounces: u32,
    /// Environment rays are blocked by geometry.
    pub env_visibility: bool,
    /// The environment.
    pub environment: Environment,
    /// Seed of the pixel's random streams.
    pub seed: u64,
}

/// A traced frame: linear radiance per pixel (bottom row first, as GL reads back), `None` where
/// the primary ray meets nothing.
pub struct Image {
    /// Width and height.
    pub size: (u32, u32),
    /// Radiance, or `None` for the background.
    pub pixels: Vec<Option<Vec3>>,
    /// The standard error of each pixel's mean (0 for the background).
    pub std_error: Vec<f32>,
    /// The instance each pixel's primary ray hit.
    pub instance: Vec<Option<u32>>,
}

impl Image {
    /// Mean over the hit pixels of standard error / max(mean, `floor`) (luminance).
    pub fn relative_error(&self, floor: f32) -> f32 {
        let (mut sum, mut n) = (0.0, 0);
        for (p, e) in self.pixels.iter().zip(&self.std_error) {
            if let Some(c) = p {
                sum += e / luminance(*c).max(floor);
                n += 1;
            }
        }
        sum / n.max(1) as f32
    }
}

/// Rec. 709 luminance.
pub fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The traceable scene: triangles, and per instance its mesh, normal matrix and material.
pub struct PathTracer<'a> {
    scene: &'a Scene,
    trace: TraceScene,
    normal_matrices: Vec<Mat3>,
    lights: Vec<Punctual>,
    grid: LightGrid,
    sun: Option<Sun>,
}

impl<'a> PathTracer<'a> {
    /// The scene's items as triangles; `Err` naming a material with a texture map.
    pub fn new(scene: &'a Scene) -> Result<PathTracer<'a>, String> {
        for m in &scene.materials {
            let maps = [m.albedo_map, m.normal_map, m.roughness_map, m.metallic_map, m.emissive_map, m.occlusion_map];
            if maps.iter().any(Option::is_some) {
                return Err(format!("material '{}' has texture maps, which the path tracer does not model", m.name));
            }
        }
        let instances: Vec<(&MeshData, Mat4)> =
            scene.items.iter().map(|it| (&scene.meshes[it.mesh.0 as usize], it.transform)).collect();
        let normal_matrices =
            scene.items.iter().map(|it| Mat3::from_mat4(it.transform).inverse().transpose()).collect();
        let sun = scene.sun.filter(|s| s.is_above_horizon());
        let lights: Vec<Punctual> = scene.punctual_lights().collect();
        Ok(PathTracer {
            scene,
            trace: TraceScene::new(&instances),
            normal_matrices,
            grid: LightGrid::new(&lights),
            lights,
            sun,
        })
    }

    /// The frame `camera` sees at `size`.
    pub fn render(&self, camera: &Camera, size: (u32, u32), s: &Settings) -> Image {
        let n = (size.0 * size.1) as usize;
        let mut img = Image { size, pixels: vec![None; n], std_error: vec![0.0; n], instance: vec![None; n] };
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
        let rows_each = size.1.div_ceil(threads as u32).max(1) as usize;
        let chunk = rows_each * size.0 as usize;
        std::thread::scope(|scope| {
            let parts =
                img.pixels.chunks_mut(chunk).zip(img.std_error.chunks_mut(chunk)).zip(img.instance.chunks_mut(chunk));
            for (k, ((pixels, errors), instances)) in parts.enumerate() {
                scope.spawn(move || {
                    for (j, ((p, e), inst)) in pixels.iter_mut().zip(errors).zip(instances).enumerate() {
                        let i = k * chunk + j;
                        if let Some((mean, err, hit)) = self.trace_pixel(camera, size, i, s) {
                            (*p, *e, *inst) = (Some(mean), err, Some(hit));
                        }
                    }
                });
            }
        });
        img
    }

    /// Pixel `i`'s mean, its standard error and the instance its primary ray hit.
    fn trace_pixel(&self, camera: &Camera, size: (u32, u32), i: usize, s: &Settings) -> Option<(Vec3, f32, u32)> {
        let (x, y) = ((i % size.0 as usize) as f32, (i / size.0 as usize) as f32);
        let inv = camera.view_projection().inverse();
        let ndc = Vec2::new((x + 0.5) / size.0 as f32, (y + 0.5) / size.1 as f32) * 2.0 - 1.0;
        let a = inv.project_point3(ndc.extend(-1.0));
        let b = inv.project_point3(ndc.extend(1.0));
        let hit = self.trace.intersect(a, (b - a).normalize(), (b - a).length())?;
        let mut rng = Rng::new(s.seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let (mean, err) = self.pixel(&hit, -(b - a).normalize(), s, &mut rng);
        Some((mean, err, hit.instance))
    }

    /// A pixel's mean radiance and its standard error (luminance), from its primary hit.
    fn pixel(&self, hit: &Hit, v: Vec3, s: &Settings, rng: &mut Rng) -> (Vec3, f32) {
        let surface = self.surface(hit, v);
        let direct = surface.emissive + self.direct(&surface, v);
        let (mut sum, mut sum2) = (Vec3::ZERO, 0.0f64);
        // The first bounce's directions follow the R3 low-discrepancy sequence (Roberts 2018),
        // rotated per pixel: the sky's bright glow around the sun converges far faster than with
        // independent samples. Deeper bounces draw from `rng`.
        let rot = [rng.next_f32(), rng.next_f32(), rng.next_f32()];
        for k in 0..s.samples {
            let u = [0, 1, 2].map(|d| (rot[d] + (k + 1) as f32 * R3[d]).fract());
            let l = self.indirect(&surface, v, s, s.bounces, Some(u), rng);
            sum += l;
            sum2 += f64::from(luminance(l)).powi(2);
        }
        let k = s.samples.max(1) as f64;
        let mean = sum / k as f32;
        let var = (sum2 / k - f64::from(luminance(mean)).powi(2)).max(0.0);
        (direct + mean, (var / k).sqrt() as f32)
    }

    /// Light from the environment and other surfaces along one BRDF-sampled path.
    fn indirect(&self, at: &Surface, v: Vec3, s: &Settings, depth: u32, u: Option<[f32; 3]>, rng: &mut Rng) -> Vec3 {
        let u = u.unwrap_or_else(|| [rng.next_f32(), rng.next_f32(), rng.next_f32()]);
        let Some((l, weight)) = sample_brdf(at, v, u) else { return Vec3::ZERO };
        let origin = at.position + at.geometric * 1e-4;
        match self.trace.intersect(origin, l, f32::INFINITY) {
            Some(h) if depth > 0 => {
                let next = self.surface(&h, -l);
                let light = next.emissive + self.direct(&next, -l) + self.indirect(&next, -l, s, depth - 1, None, rng);
                weight * light
            }
            Some(_) if s.env_visibility => Vec3::ZERO,
            _ => weight * self.environment(l, s),
        }
    }

    fn environment(&self, dir: Vec3, s: &Settings) -> Vec3 {
        match s.environment {
            Environment::Sky => glfx_effects::sky::radiance(dir, self.scene.sun, false),
            Environment::Constant(c) => c,
        }
    }

    /// The sun's and every punctual light's reflected radiance, each with a shadow ray.
    fn direct(&self, at: &Surface, v: Vec3) -> Vec3 {
        let origin = at.position + at.geometric * 1e-4;
        let brdf = |l: Vec3| evaluate_vectors(at.normal, v, l, at.roughness, at.metallic, at.albedo);
        let mut sum = Vec3::ZERO;
        if let Some(sun) = self.sun {
            let l = -sun.direction.normalize();
            let f = brdf(l);
            if f != Vec3::ZERO && self.trace.intersect(origin, l, f32::INFINITY).is_none() {
                sum += sun.color * sun.intensity * f;
            }
        }
        for light in self.grid.near(at.position).map(|i| &self.lights[i as usize]) {
            let att = light.attenuation(at.position);
            if att <= 0.0 {
                continue;
            }
            let d = light.position - origin;
            let l = light.to_light(at.position, at.normal);
            let f = brdf(l);
            if f != Vec3::ZERO && self.trace.intersect(origin, d.normalize_or_zero(), d.length() - LIGHT_BODY).is_none()
            {
                sum += light.radiance * att * f;
            }
        }
        sum
    }

    /// The material and shading frame at `hit`.
    fn surface(&self, hit: &Hit, v: Vec3) -> Surface {
        let item = &self.scene.items[hit.instance as usize];
        let mesh = &self.scene.meshes[item.mesh.0 as usize];
        let t = hit.triangle as usize * 3;
        let [a, b, c] = [0, 1, 2].map(|k| mesh.indices[t + k] as usize);
        let (u, w) = (hit.uv.x, hit.uv.y);
        let local = mesh.normals[a] * (1.0 - u - w) + mesh.normals[b] * u + mesh.normals[c] * w;
        let mut normal = (self.normal_matrices[hit.instance as usize] * local).normalize_or(hit.normal);
        if !normal.is_finite() {
            normal = hit.normal;
        }
        let _ = v;
        let m = &self.scene.materials[item.material.0 as usize];
        Surface {
            position: hit.position,
            normal,
            geometric: hit.normal,
            albedo: m.albedo,
            roughness: m.roughness.max(MIN_PERCEPTUAL_ROUGHNESS),
            metallic: m.metallic.clamp(0.0, 1.0),
            emissive: m.emissive,
        }
    }
}

/// How far short of a punctual light its shadow ray stops (metres): the light's own glowing
/// body (the lantern's 8 cm glass) encloses it and must not shadow it. The rasteriser's shadow
/// pass does not see that body either: it culls the back faces a light sees from inside.
const LIGHT_BODY: f32 = 0.1;

/// The R3 sequence's increments (the plastic number's powers).
const R3: [f32; 3] = [0.819_172_5, 0.671_043_6, 0.549_700_5];

/// What the BRDF needs at a surface point.
struct Surface {
    position: Vec3,
    normal: Vec3,
    /// The face normal, toward the incoming ray: where to offset new rays.
    geometric: Vec3,
    albedo: Vec3,
    roughness: f32,
    metallic: f32,
    emissive: Vec3,
}

/// A direction from the mixture of cosine and GGX half-vector sampling, and the BRDF × cos
/// over the mixture's pdf; `None` when the sample falls below the surface.
fn sample_brdf(s: &Surface, v: Vec3, [u1, u2, pick]: [f32; 3]) -> Option<(Vec3, Vec3)> {
    let n = s.normal;
    let (t, b) = basis(n);
    let a = s.roughness * s.roughness;
    let p_spec = 0.5 + 0.4 * s.metallic;
    let l = if pick < p_spec {
        let phi = std::f32::consts::TAU * u1;
        let cos_h = ((1.0 - u2) / (1.0 + (a * a - 1.0) * u2)).max(0.0).sqrt();
        let sin_h = (1.0 - cos_h * cos_h).max(0.0).sqrt();
        let h = t * (sin_h * phi.cos()) + b * (sin_h * phi.sin()) + n * cos_h;
        2.0 * v.dot(h) * h - v
    } else {
        let r = u1.sqrt();
        let phi = std::f32::consts::TAU * u2;
        t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt()
    };
    let nl = n.dot(l);
    if nl <= 0.0 {
        return None;
    }
    let h = (v + l).normalize_or(n);
    let (nh, vh) = (n.dot(h).max(0.0), v.dot(h).abs().max(1e-6));
    let d = a * a / (std::f32::consts::PI * (nh * nh * (a * a - 1.0) + 1.0).powi(2));
    let pdf = p_spec * d * nh / (4.0 * vh) + (1.0 - p_spec) * nl / std::f32::consts::PI;
    let f = evaluate_vectors(n, v, l, s.roughness, s.metallic, s.albedo);
    (pdf > 0.0 && pdf.is_finite()).then(|| (l, f / pdf))
}

/// Two unit vectors completing `n` to an orthonormal basis (Duff et al. 2017).
fn basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}
