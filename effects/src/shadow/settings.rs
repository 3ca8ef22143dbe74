//! Settings of the shadow map: resolution, cascades, filtering and bias.

use crate::Result;

/// The percentage-closer filter run per shaded pixel. Each tap is one hardware depth compare
/// with bilinear filtering (a 2×2 texel footprint), so even `Hardware2x2` is smoothed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PcfKernel {
    /// One hardware-filtered tap (2×2 texels). `#define SHADOW_PCF_HARDWARE`.
    Hardware2x2,
    /// 3×3 hardware taps one texel apart (a 4×4 texel tent), drawn as 4 compares placed
    /// between texel pairs ([`pcf`](super::pcf)). `#define SHADOW_PCF_GRID3`.
    Grid3x3,
    /// 5×5 hardware taps one texel apart (a 6×6 texel tent), drawn as 9 compares.
    /// `#define SHADOW_PCF_GRID5`.
    Grid5x5,
    /// 16 hardware taps on a Poisson disk of radius [`POISSON_RADIUS_TEXELS`], rotated per
    /// pixel by an interleaved-gradient-noise angle (see [`poisson`](super::poisson)).
    /// `#define SHADOW_PCF_POISSON16`.
    Poisson16,
}

/// Radius of the [`PcfKernel::Poisson16`] disk, in shadow-map texels.
pub const POISSON_RADIUS_TEXELS: f32 = 2.0;

impl PcfKernel {
    /// The kernel's `#define` name.
    pub fn define(self) -> &'static str {
        match self {
            PcfKernel::Hardware2x2 => "SHADOW_PCF_HARDWARE",
            PcfKernel::Grid3x3 => "SHADOW_PCF_GRID3",
            PcfKernel::Grid5x5 => "SHADOW_PCF_GRID5",
            PcfKernel::Poisson16 => "SHADOW_PCF_POISSON16",
        }
    }

    /// How far (in texels) the outermost tap centre lies from the pixel's own position: the
    /// normal offset grows by this much so the taps do not reach into the receiver itself.
    pub fn radius_texels(self) -> f32 {
        match self {
            PcfKernel::Hardware2x2 => 0.0,
            PcfKernel::Grid3x3 => 1.0,
            PcfKernel::Grid5x5 => 2.0,
            PcfKernel::Poisson16 => POISSON_RADIUS_TEXELS,
        }
    }

    /// Hardware compares per shaded pixel (the grids' paired taps).
    pub fn taps(self) -> u32 {
        match self {
            PcfKernel::Hardware2x2 => 1,
            PcfKernel::Grid3x3 => 4,
            PcfKernel::Grid5x5 => 9,
            PcfKernel::Poisson16 => 16,
        }
    }
}

/// Everything the shadow map can be tuned with.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Width of the depth atlas in texels. One cascade uses it whole; 2 cascades are tiles of
    /// `map_size/2` side by side; 3–4 cascades are a 2×2 grid of `map_size/2` tiles.
    /// Default 4096 (HIGH), range 64..=8192.
    pub map_size: u32,
    /// Number of cascades. 1 fits the map to the casters' bounds (small and medium scenes);
    /// 2–4 split the camera frustum up to `max_distance` (large scenes). Default 2, range 1..=4.
    pub cascades: u32,
    /// The PCF kernel. Default [`PcfKernel::Grid3x3`].
    pub pcf: PcfKernel,
    /// `glPolygonOffset` units (the constant part of the depth bias, in the depth format's
    /// smallest steps). Default 1.0, range 0..=64.
    pub depth_bias_constant: f32,
    /// `glPolygonOffset` factor (the slope-scaled part of the depth bias). Default 2.0,
    /// range 0..=16.
    pub depth_bias_slope: f32,
    /// Normal-offset bias: the shaded point moves this many texels (of its cascade, in world
    /// units) along its normal before the lookup, on top of the kernel's own radius
    /// ([`PcfKernel::radius_texels`]) which is always added. Default 1.0, range 0..=8.
    pub normal_offset_texels: f32,
    /// Render back faces only into the map (closed meshes stop self-shadowing; single-sided
    /// geometry such as a ground plane then casts nothing). Default false.
    pub cull_front_faces: bool,
    /// Cull the back faces of closed meshes in the pass ([`DepthCulling`](crate::scene::DepthCulling)):
    /// seen from the sun, a closed mesh's nearest surface faces it, so the map is the same
    /// with half the triangles rasterised (open meshes are drawn double-sided as before).
    /// Ignored with `cull_front_faces`. Default true.
    pub cull_closed_back_faces: bool,
    /// Skip, per cascade, the casters wholly outside its light box ([`DepthCulling`](crate::scene::DepthCulling)):
    /// the map is the same (a skipped caster covers no texel of it). Default true.
    pub cull_casters: bool,
    /// Skip flat casters (a ground) that every other caster stands in front of, as the sun
    /// sees them ([`DepthCulling`](crate::scene::DepthCulling)): they shadow nothing, so the shadows
    /// are the same while the map loses the plane's texels (on the spheres scene, the pass
    /// stops filling the whole 2048² map). Default true.
    pub cull_receiver_planes: bool,
    /// Snap the light's box to whole texels so the map does not swim when the camera moves.
    /// With cascades this also fits each slice's bounding sphere instead of its tight box, so
    /// the texel size stays fixed under rotation too. Default true.
    pub snap_to_texels: bool,
    /// Cascade split blend: 0 uniform, 1 logarithmic (Zhang's practical split scheme).
    /// Default 0.75, range 0..=1.
    pub cascade_lambda: f32,
    /// View distance where the last cascade ends; farther surfaces get no shadow. Only used
    /// with `cascades > 1`. Default 100, range (0, 1e6].
    pub max_distance: f32,
    /// Width of the band at the far end of every cascade but the last where the lookup blends
    /// into the next cascade, as a fraction of the cascade's own depth range (the next cascade
    /// is fitted to start at the band, so it covers it). 0 turns blending off (and the shader
    /// has no blend code). Only used with `cascades > 1`. Default 0.1, range 0..=0.5.
    pub cascade_blend: f32,
    /// Blend by dithering: in the band a pixel looks up one cascade, the next with the blend
    /// weight as its probability (against interleaved gradient noise of the pixel, Jimenez
    /// 2014), instead of looking up both and mixing them. Every pixel then pays one lookup:
    /// a CPU rasteriser (llvmpipe) runs both sides of a branch for all lanes of its SIMD
    /// group, so the mix's second lookup cost every pixel of the frame, not only the band's
    /// (docs/effects/shadow.md, "Cascade blending", gives the cost). The band shows the mix as
    /// an ordered dither; outside it the result is the same. Default true (HIGH); ULTRA mixes.
    pub dither_cascade_blend: bool,
    /// Keep the map while the sun, the casters ([`ShadowCaster::revision`](super::ShadowCaster))
    /// and every cascade's fitted matrices are unchanged: the pass is skipped and the map is the
    /// one it would draw, texel for texel. With `snap_to_texels`, a moving camera refits in whole
    /// texels, so small moves keep the map too. Casters without a revision are always redrawn.
    /// Default true.
    pub cache: bool,
}

impl ShadowSettings {
    /// 1024² map, one cascade, a single hardware tap.
    pub const LOW: ShadowSettings = ShadowSettings {
        map_size: 1024,
        cascades: 1,
        pcf: PcfKernel::Hardware2x2,
        depth_bias_constant: 1.0,
        depth_bias_slope: 2.0,
        normal_offset_texels: 1.0,
        cull_front_faces: false,
        cull_closed_back_faces: true,
        cull_casters: true,
        cull_receiver_planes: true,
        snap_to_texels: true,
        cascade_lambda: 0.75,
        max_distance: 100.0,
        cascade_blend: 0.1,
        dither_cascade_blend: true,
        cache: true,
    };
    /// 2048² map, one cascade, 3×3 hardware taps.
    pub const MEDIUM: ShadowSettings =
        ShadowSettings { map_size: 2048, pcf: PcfKernel::Grid3x3, ..ShadowSettings::LOW };
    /// 4096×2048 atlas, two 2048² cascades blended over 10% of the first by dithering, the 3×3
    /// grid (4 paired compares). The 16-tap Poisson disk it had cost more to sample and
    /// misclassified more pixels (docs/effects/shadow.md, "Presets").
    pub const HIGH: ShadowSettings =
        ShadowSettings { map_size: 4096, cascades: 2, pcf: PcfKernel::Grid3x3, ..ShadowSettings::LOW };
    /// 4096² atlas, four 2048² cascades each mixed into the next over 10% of its depth range
    /// (both looked up: no dither), 5×5 hardware taps.
    pub const ULTRA: ShadowSettings = ShadowSettings {
        map_size: 4096,
        cascades: 4,
        pcf: PcfKernel::Grid5x5,
        dither_cascade_blend: false,
        ..ShadowSettings::LOW
    };

    /// The named presets, lowest first, with their names.
    pub const PRESETS: [(&'static str, ShadowSettings); 4] = [
        ("LOW", ShadowSettings::LOW),
        ("MEDIUM", ShadowSettings::MEDIUM),
        ("HIGH", ShadowSettings::HIGH),
        ("ULTRA", ShadowSettings::ULTRA),
    ];

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        check("map_size", self.map_size as f32, (64..=8192).contains(&self.map_size), "64..=8192")?;
        check("cascades", self.cascades as f32, (1..=4).contains(&self.cascades), "1..=4")?;
        let c = self.depth_bias_constant;
        check("depth_bias_constant", c, (0.0..=64.0).contains(&c), "0..=64")?;
        let s = self.depth_bias_slope;
        check("depth_bias_slope", s, (0.0..=16.0).contains(&s), "0..=16")?;
        let n = self.normal_offset_texels;
        check("normal_offset_texels", n, (0.0..=8.0).contains(&n), "0..=8")?;
        let l = self.cascade_lambda;
        check("cascade_lambda", l, (0.0..=1.0).contains(&l), "0..=1")?;
        let d = self.max_distance;
        check("max_distance", d, d > 0.0 && d <= 1e6, "(0, 1e6]")?;
        let b = self.cascade_blend;
        check("cascade_blend", b, (0.0..=0.5).contains(&b), "0..=0.5")
    }

    /// Whether the lookup blends between cascades (`cascade_blend > 0` and `cascades > 1`).
    pub fn blends_cascades(&self) -> bool {
        self.cascades > 1 && self.cascade_blend > 0.0
    }
}

impl Default for ShadowSettings {
    /// [`ShadowSettings::HIGH`]: the thesis targets a GTX 1060-class GPU at 60–120 FPS, where
    /// the HIGH pass and its 4–8 compares a pixel cost well under a millisecond; LOW and MEDIUM
    /// are for software rasterisers and integrated GPUs.
    fn default() -> Self {
        ShadowSettings::HIGH
    }
}

fn check(field: &'static str, value: f32, ok: bool, range: &'static str) -> Result<()> {
    crate::error::check_setting("shadow", field, value, ok, range)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EffectError;

    #[test]
    fn presets_are_valid_and_ordered() {
        for (name, s) in ShadowSettings::PRESETS {
            s.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(ShadowSettings::default(), ShadowSettings::HIGH);
        let sizes: Vec<u32> = ShadowSettings::PRESETS.iter().map(|(_, s)| s.map_size).collect();
        assert!(sizes.windows(2).all(|w| w[0] <= w[1]), "{sizes:?}");
        // The cascaded presets blend; the single-map ones have nothing to blend.
        let blends: Vec<bool> = ShadowSettings::PRESETS.iter().map(|(_, s)| s.blends_cascades()).collect();
        assert_eq!(blends, [false, false, true, true]);
        assert!(!ShadowSettings { cascade_blend: 0.0, ..ShadowSettings::HIGH }.blends_cascades());
    }

    #[test]
    fn out_of_range_settings_are_errors() {
        let bad = [
            ShadowSettings { map_size: 32, ..ShadowSettings::LOW },
            ShadowSettings { cascades: 0, ..ShadowSettings::LOW },
            ShadowSettings { cascades: 5, ..ShadowSettings::LOW },
            ShadowSettings { depth_bias_slope: f32::NAN, ..ShadowSettings::LOW },
            ShadowSettings { normal_offset_texels: -1.0, ..ShadowSettings::LOW },
            ShadowSettings { cascade_lambda: 1.5, ..ShadowSettings::LOW },
            ShadowSettings { max_distance: f32::INFINITY, ..ShadowSettings::LOW },
            ShadowSettings { max_distance: 0.0, ..ShadowSettings::LOW },
            ShadowSettings { cascade_blend: -0.1, ..ShadowSettings::LOW },
            ShadowSettings { cascade_blend: 0.6, ..ShadowSettings::LOW },
            ShadowSettings { cascade_blend: f32::NAN, ..ShadowSettings::LOW },
        ];
        for s in bad {
            assert!(matches!(s.validate(), Err(EffectError::Setting { .. })), "{s:?}");
        }
    }
}
