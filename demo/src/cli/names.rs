//! The named values of the command line. Each enum's names live in one table, [`Named::NAMES`],
//! which both the parser and `--help` read: a name added there is parsed and listed.

/// An enum whose values have command-line names.
pub trait Named: Copy + PartialEq + 'static {
    /// What a value is, for messages (`"preset"`).
    const WHAT: &'static str;
    /// Every value with its name, in `--help` order.
    const NAMES: &'static [(&'static str, Self)];

    /// The value's name.
    fn name(self) -> &'static str {
        Self::NAMES.iter().find(|(_, v)| *v == self).map(|(n, _)| *n).unwrap_or("?")
    }

    /// The value named `s` (ASCII case-insensitive).
    fn from_name(s: &str) -> Option<Self> {
        Self::NAMES.iter().find(|(n, _)| n.eq_ignore_ascii_case(s.trim())).map(|(_, v)| *v)
    }

    /// `a | b | c`, for `--help`.
    fn choices() -> String {
        Self::NAMES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(" | ")
    }

    /// `a, b or c`, for messages.
    fn expected() -> String {
        let names: Vec<&str> = Self::NAMES.iter().map(|(n, _)| *n).collect();
        match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => names.join(""),
        }
    }
}

macro_rules! named {
    ($(#[$m:meta])* $name:ident, $what:literal { $($(#[$vm:meta])* $v:ident = $s:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name { $($(#[$vm])* $v),+ }
        impl Named for $name {
            const WHAT: &'static str = $what;
            const NAMES: &'static [(&'static str, Self)] = &[$(($s, $name::$v)),+];
        }
    };
}

named!(
    /// `--scene`.
    SceneName, "scene" {
        /// The thesis's showcase.
        Default = "default",
        /// The fixed benchmark scene.
        Spheres = "spheres",
        /// One lit, spinning cube.
        Cube = "cube",
    }
);

named!(
    /// `--preset`: the quality of every effect.
    PresetName, "preset" { Low = "low", Medium = "medium", High = "high", Ultra = "ultra" }
);

named!(
    /// `--tonemap`: the tone-mapping operator.
    ToneMapper, "tone mapper" {
        Exposure = "exposure",
        Reinhard = "reinhard",
        Aces = "aces",
        Agx = "agx",
        Neutral = "neutral",
        /// Clamp only.
        None = "none",
    }
);

named!(
    /// One entry of `--effects`.
    Effect, "effect" {
        NormalMaps = "normal-maps",
        Shadows = "shadows",
        Bloom = "bloom",
        Scattering = "scattering",
        Flare = "flare",
    }
);

named!(
    /// One entry of `--debug`.
    DebugView, "debug view" {
        Hud = "hud",
        Normals = "normals",
        Tangents = "tangents",
        Bitangents = "bitangents",
        Uvs = "uvs",
        Tbn = "tbn",
        Buffers = "buffers",
        NanInf = "naninf",
    }
);

named!(
    /// `--timing`: how GPU pass times are measured.
    Timing, "timing mode" {
        /// Async where the driver's timer queries are cheap, else sync.
        Auto = "auto",
        Sync = "sync",
        Async = "async",
        Off = "off",
    }
);

/// `--gamma`: the display encoding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gamma {
    /// The exact sRGB curve (the default).
    Srgb,
    /// `pow(1/G)`, G in [`GAMMA_RANGE`].
    Power(f32),
}

/// The accepted `--gamma` numbers.
pub const GAMMA_RANGE: std::ops::RangeInclusive<f32> = 1.0..=3.0;

/// Every effect, the default of `--effects`.
pub fn all_effects() -> Vec<Effect> {
    Effect::NAMES.iter().map(|(_, e)| *e).collect()
}
