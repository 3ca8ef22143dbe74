//! The scene's point and spot lights for the lit pass: packed in one form, and above a few
//! lights culled per cluster (clustered forward shading) so that a pixel pays for the lights
//! that reach it, not for every light in the scene.
//!
//! Falloffs: glfx's point lights keep Karis' smooth `window² / (d² + 1)`
//! ([`glfx_core::Falloff::Smooth`]); glTF's point lights and every spot light use
//! `KHR_lights_punctual`'s inverse square `window² / max(d, 0.01 m)²` with intensity in candela
//! ([`glfx_core::Falloff::InverseSquare`]); both are windowed to 0 at the range by
//! `saturate(1 - (d/r)⁴)²`. A spot's cone is the spec's `saturate(cos θ · scale + offset)²`.
//!
//! Paths (a scene's lights are modelled only as far as it needs them): no light, no loop; up to
//! [`LightSettings::direct_up_to`] lights, a loop over all of them from uniforms (one
//! `glUniform4fv`), with no pass and no buffer; above it a storage buffer, and with
//! [`LightSettings::culling`] the cluster lists ([`clusters`]). The GL calls per frame do not
//! grow with the number of lights.
//!
//! References: the `KHR_lights_punctual` specification (Khronos); B. Karis, "Real Shading in
//! Unreal Engine 4", 2013 (the smooth window); O. Olsson, M. Billeter and U. Assarsson,
//! "Clustered Deferred and Forward Shading", HPG 2012; Bevy's `assign_lights_to_clusters` and
//! Filament's froxels (the CPU-side assignment).

pub mod clusters;
mod feature;
mod settings;

use glam::{Vec3, Vec4};
use glfx_core::punctual::Punctual;
use glfx_core::{Camera, Scene};
use glfx_gl::{Buffer, BufferTarget, BufferUsage, Context, Program};

pub use clusters::{ClusterGrid, ClusterLists};
pub use feature::SceneLights;
pub use settings::LightSettings;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("lights/lights.glsl", include_str!("lights.glsl"))];

/// The most lights a program variant shades from uniforms (`3 × 64` `vec4`s).
pub const MAX_DIRECT_LIGHTS: usize = 64;

/// The storage-buffer binding of the light list.
pub const LIGHT_BINDING: u32 = 1;
/// The storage-buffer binding of the cluster lists.
pub const CLUSTER_BINDING: u32 = 2;

/// How the lit pass gets the scene's point and spot lights ([`crate::pbr::Frame::lights`]).
#[derive(Clone, Copy, Default)]
pub enum FrameLights<'a> {
    /// No point or spot light is shaded.
    None,
    /// The lit pass loops over the scene's first
    /// [`crate::pbr::PbrSettings::max_point_lights`] lights, from uniforms.
    #[default]
    Direct,
    /// Every light, from a buffer; culled per cluster when the buffer holds cluster lists.
    Buffer(&'a LightBuffer),
}

/// Three `vec4`s per light, as `lights.glsl` reads them (a caster's `1/range` negated).
pub fn pack(lights: &[Punctual]) -> Vec<Vec4> {
    let mut out = Vec::with_capacity(3 * lights.len());
    for l in lights {
        let inv_range = if l.range.is_finite() { 1.0 / l.range } else { 0.0 };
        // A light that casts has its 1/range negated (the falloff squares it): the lit pass then
        // reads its shadow, and skips the lookup for every other light. An unbounded one gets a
        // negative whose square is 0 in f32.
        let w = match (l.shadows, inv_range > 0.0) {
            (false, _) => inv_range,
            (true, true) => -inv_range,
            (true, false) => -1e-30,
        };
        out.push(l.position.extend(w));
        out.push(l.radiance.extend(l.falloff.distance_offset()));
        out.push(match l.cone {
            Some(c) => (c.axis * c.scale).extend(c.offset),
            None => Vec4::W,
        });
    }
    out
}

/// Whether any of `lights` is a spot (the shader then needs the cone term).
pub fn any_spot(lights: &[Punctual]) -> bool {
    lights.iter().any(|l| l.cone.is_some())
}

/// The scene's lights in a storage buffer ([`LIGHT_BINDING`]) and, when culled, their cluster
/// lists ([`CLUSTER_BINDING`]). A host may make one and hand it to the lit pass as
/// [`FrameLights::Buffer`].
pub struct LightBuffer {
    lights: Buffer,
    clusters: Buffer,
    count: usize,
    spots: bool,
    grid: Option<ClusterGrid>,
    max_per_cluster: u32,
}

impl LightBuffer {
    /// An empty buffer.
    pub fn new(ctx: &Context) -> LightBuffer {
        let _state = ctx.guard();
        let lights = Buffer::with_data::<f32>(ctx, BufferTarget::Storage, &[0.0; 12], BufferUsage::Dynamic, "lights");
        let clusters = Buffer::with_data::<u32>(ctx, BufferTarget::Storage, &[0; 2], BufferUsage::Dynamic, "light-clusters");
        LightBuffer { lights, clusters, count: 0, spots: false, grid: None, max_per_cluster: 0 }
    }

    /// Uploads `scene`'s lights and, with `culling`, their cluster lists for `camera` and a
    /// `size` viewport: one or two buffer uploads, whatever the number of lights.
    pub fn update(&mut self, scene: &Scene, camera: &Camera, size: (u32, u32), settings: &LightSettings, culling: bool) {
        let _state = self.lights.context().guard();
        let lights: Vec<Punctual> = scene.punctual_lights().collect();
        self.count = lights.len();
        self.spots = any_spot(&lights);
        let packed = pack(&lights);
        if !packed.is_empty() {
            self.lights.set_data(&packed, BufferUsage::Dynamic);
        }
        self.grid = None;
        self.max_per_cluster = 0;
        if culling {
            let grid = ClusterGrid::new(size, settings.tile_px, settings.slices, camera);
            let lists = clusters::assign(&grid, size, camera, &lights);
            self.clusters.set_data(&lists.words, BufferUsage::Dynamic);
            self.max_per_cluster = lists.max_per_cluster;
            self.grid = Some(grid);
        }
    }

    /// Lights in the buffer.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The cluster grid, when culled.
    pub fn grid(&self) -> Option<&ClusterGrid> {
        self.grid.as_ref()
    }

    /// The longest cluster list of the last update (0 unculled).
    pub fn max_per_cluster(&self) -> u32 {
        self.max_per_cluster
    }

    /// Whether a light is a spot.
    pub fn has_spots(&self) -> bool {
        self.spots
    }

    /// Binds the buffers to their bindings (the caller's state guard restores them).
    pub fn bind(&self) {
        self.lights.bind_base(LIGHT_BINDING);
        if self.grid.is_some() {
            self.clusters.bind_base(CLUSTER_BINDING);
        }
    }

    /// Sets the uniforms `lights.glsl` reads with `LIGHT_BUFFER`.
    pub fn set_uniforms(&self, p: &Program) {
        match &self.grid {
            Some(g) => {
                p.set_ivec3("u_cluster_dims", g.dims.map(|d| d as i32));
                p.set_vec3("u_cluster_params", Vec3::new(g.tile_px as f32, g.slice_scale, g.slice_bias));
            }
            None => p.set_i32("u_light_count", self.count as i32),
        }
    }
}
