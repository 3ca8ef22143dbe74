//! IBL settings: the prefiltered specular cube's size, levels and samples, the diffuse term's
//! representation, the DFG term's source, energy compensation and intensity.

use crate::error::check_setting;
use crate::Result;

/// How diffuse irradiance is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Diffuse {
    /// 9 spherical-harmonic coefficients, projected on the CPU from a ≤ 32² mip of the
    /// environment (uniforms; no texture fetch when shading).
    Sh,
    /// An irradiance cube map of `size`² faces, `samples` cosine-distributed directions per
    /// texel with PDF-based source mips. `size` `[4, 128]`, `samples` `[1, 4096]`.
    Cube {
        /// Face edge.
        size: u32,
        /// Directions per texel.
        samples: u32,
    },
}

/// Where the split sum's DFG term comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dfg {
    /// A `size`² RG16F LUT integrated on the CPU with `samples` GGX directions per texel
    /// (once per process and size). `size` `[8, 256]`, `samples` `[16, 65536]`.
    Lut {
        /// LUT edge.
        size: u32,
        /// Directions per texel.
        samples: u32,
    },
    /// Karis' analytic fit: no texture, but fitted to UE4's Schlick-Smith visibility, so off
    /// from this BRDF's integral at rough, grazing angles (docs/effects/ibl.md gives by how
    /// much; `math` tests). No preset uses it.
    Analytic,
}

/// Image-based lighting parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct IblSettings {
    /// Face edge of the prefiltered specular cube's level 0, `[8, 1024]`. Default (HIGH) 128.
    pub specular_size: u32,
    /// Its mip levels, roughness 0 at level 0 to 1 at the last, `[2, 8]` and at most the
    /// size's chain. Default 6 (128² down to 4²).
    pub specular_levels: u32,
    /// GGX directions per texel of each rough level, `[1, 4096]`. Default (HIGH) 64.
    pub specular_samples: u32,
    /// Diffuse irradiance. Default (HIGH) a 16² cube of 256 samples: against SH it measured
    /// lower error on both test environments and a cheaper lit pass on llvmpipe
    /// (docs/effects/ibl.md).
    pub diffuse: Diffuse,
    /// The DFG term. Default a 32² LUT of 512 samples.
    pub dfg: Dfg,
    /// Multi-scatter energy compensation of the specular lobe. Default on.
    pub multi_scatter: bool,
    /// Scale on the environment's radiance, `[0, 1000]`. Default 1.
    pub intensity: f32,
}

impl IblSettings {
    /// 64² specular faces, 16 samples; a 16² irradiance cube of 64 samples; a 16² DFG LUT.
    pub const LOW: IblSettings = IblSettings {
        specular_size: 64,
        specular_levels: 5,
        specular_samples: 16,
        diffuse: Diffuse::Cube { size: 16, samples: 64 },
        dfg: Dfg::Lut { size: 16, samples: 512 },
        multi_scatter: true,
        intensity: 1.0,
    };
    /// 128² specular faces, 32 samples; a 16² irradiance cube of 128 samples; a 32² DFG LUT.
    pub const MEDIUM: IblSettings = IblSettings {
        specular_size: 128,
        specular_levels: 6,
        specular_samples: 32,
        diffuse: Diffuse::Cube { size: 16, samples: 128 },
        dfg: Dfg::Lut { size: 32, samples: 512 },
        ..IblSettings::LOW
    };
    /// 128² specular faces, 64 samples; a 16² irradiance cube of 256 samples; a 32² DFG LUT
    /// (the default).
    pub const HIGH: IblSettings =
        IblSettings { specular_samples: 64, diffuse: Diffuse::Cube { size: 16, samples: 256 }, ..IblSettings::MEDIUM };
    /// 256² specular faces, 128 samples; a 32² irradiance cube of 512 samples; a 64² LUT.
    pub const ULTRA: IblSettings = IblSettings {
        specular_size: 256,
        specular_levels: 7,
        specular_samples: 128,
        diffuse: Diffuse::Cube { size: 32, samples: 512 },
        dfg: Dfg::Lut { size: 64, samples: 1024 },
        ..IblSettings::HIGH
    };

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let s = self;
        let size_ok = (8..=1024).contains(&s.specular_size);
        check_setting("ibl", "specular_size", s.specular_size, size_ok, "[8, 1024]")?;
        let chain = 32 - s.specular_size.leading_zeros();
        let levels_ok = (2..=8).contains(&s.specular_levels) && s.specular_levels <= chain;
        check_setting("ibl", "specular_levels", s.specular_levels, levels_ok, "[2, 8], within the size's mip chain")?;
        check_setting("ibl", "specular_samples", s.specular_samples, (1..=4096).contains(&s.specular_samples), "[1, 4096]")?;
        if let Diffuse::Cube { size, samples } = s.diffuse {
            check_setting("ibl", "diffuse cube size", size, (4..=128).contains(&size), "[4, 128]")?;
            check_setting("ibl", "diffuse cube samples", samples, (1..=4096).contains(&samples), "[1, 4096]")?;
        }
        if let Dfg::Lut { size, samples } = s.dfg {
            check_setting("ibl", "dfg LUT size", size, (8..=256).contains(&size), "[8, 256]")?;
            check_setting("ibl", "dfg LUT samples", samples, (16..=65536).contains(&samples), "[16, 65536]")?;
        }
        check_setting("ibl", "intensity", s.intensity, (0.0..=1000.0).contains(&s.intensity), "[0, 1000]")
    }
}

impl Default for IblSettings {
    fn default() -> Self {
        IblSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid() {
        for s in [IblSettings::LOW, IblSettings::MEDIUM, IblSettings::HIGH, IblSettings::ULTRA] {
            s.validate().unwrap();
        }
    }

    #[test]
    fn out_of_range_is_refused() {
        let h = IblSettings::HIGH;
        assert!(IblSettings { specular_size: 4, ..h.clone() }.validate().is_err());
        assert!(IblSettings { specular_levels: 9, ..h.clone() }.validate().is_err());
        assert!(IblSettings { specular_size: 8, specular_levels: 5, ..h.clone() }.validate().is_err());
        assert!(IblSettings { specular_samples: 0, ..h.clone() }.validate().is_err());
        assert!(IblSettings { diffuse: Diffuse::Cube { size: 2, samples: 64 }, ..h.clone() }.validate().is_err());
        assert!(IblSettings { dfg: Dfg::Lut { size: 32, samples: 1 }, ..h.clone() }.validate().is_err());
        assert!(IblSettings { intensity: f32::NAN, ..h }.validate().is_err());
    }
}
