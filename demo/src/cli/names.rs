//! The named values of the command line. Each enum's names live in one table, [`Named::NAMES`],
//! which both the parser and `--help` read: a name added there is parsed and listed.

use glfx_effects::features::SCENE_FEATURES;
use glfx_effects::post::{Group, STAGES};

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
        /// The white furnace: rows of albedo-1 spheres, metallic 0 and 1, roughness 0 to 1,
        /// lit by the environment alone.
        Furnace = "furnace",
        /// The house at dusk: a street lamp (spot), a lantern inside (point) and a field of
        /// 256 small point lights, under a low sun.
        Lights = "lights",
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

/// The scene features that offer a full-screen debug view, as `--debug` names them: their
/// index in `SCENE_FEATURES` and name.
pub fn feature_views() -> impl Iterator<Item = (usize, &'static str)> {
    SCENE_FEATURES.iter().enumerate().filter(|(_, e)| e.info.debug_view).map(|(i, e)| (i, e.info.name))
}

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

/// One entry of `--effects`: the lit pass's normal maps, a scene feature (any entry of
/// `glfx_effects::features::SCENE_FEATURES`) or a post-chain stage (any entry of
/// `glfx_effects::post::STAGES`), by its registered name: the lists are the registries'.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Effect {
    /// Normal maps in the lit pass.
    NormalMaps,
    /// The scene feature of this index in `SCENE_FEATURES`.
    Feature(usize),
    /// The post-chain stage of this index in `STAGES`.
    Stage(usize),
}

impl Effect {
    /// Every effect, in `--help` order: normal maps, the scene features, the chain's stages.
    pub fn every() -> impl Iterator<Item = Effect> {
        std::iter::once(Effect::NormalMaps)
            .chain((0..SCENE_FEATURES.len()).map(Effect::Feature))
            .chain((0..STAGES.len()).map(Effect::Stage))
    }

    /// The effect's name.
    pub fn name(self) -> &'static str {
        match self {
            Effect::NormalMaps => "normal-maps",
            Effect::Feature(i) => SCENE_FEATURES[i].info.name,
            Effect::Stage(i) => STAGES[i].info.name,
        }
    }

    /// The effect named `s` (ASCII case-insensitive).
    pub fn from_name(s: &str) -> Option<Effect> {
        Effect::every().find(|e| e.name().eq_ignore_ascii_case(s.trim()))
    }

    /// The effect toggled by key `k` (lowercase letter): normal maps on N, else the key a
    /// feature or stage declares.
    pub fn of_key(k: char) -> Option<Effect> {
        Effect::every().find(|e| e.key() == Some(k))
    }

    /// Its toggle key, if it has one.
    pub fn key(self) -> Option<char> {
        match self {
            Effect::NormalMaps => Some('n'),
            Effect::Feature(i) => SCENE_FEATURES[i].info.key,
            Effect::Stage(i) => STAGES[i].info.key,
        }
    }

    /// Its name in key help.
    pub fn label(self) -> &'static str {
        match self {
            Effect::NormalMaps => "normal maps",
            Effect::Feature(i) => SCENE_FEATURES[i].info.label,
            Effect::Stage(i) => STAGES[i].info.label,
        }
    }

    /// On in the default `--effects` list.
    pub fn on_by_default(self) -> bool {
        match self {
            Effect::NormalMaps => true,
            Effect::Feature(i) => SCENE_FEATURES[i].info.on_by_default,
            Effect::Stage(i) => STAGES[i].info.on_by_default,
        }
    }

    /// The chain stage's group: the anti-aliasing methods are chosen with `--aa`.
    pub fn group(self) -> Option<Group> {
        match self {
            Effect::Stage(i) => STAGES[i].info.group,
            _ => None,
        }
    }

    /// `a,b,c`, for `--help`.
    pub fn choices() -> String {
        Effect::every().map(Effect::name).collect::<Vec<_>>().join(",")
    }
}

/// `--effects all`: every effect that is not one of a group's alternatives (the anti-aliasing
/// method is `--aa`'s).
pub fn all_effects() -> Vec<Effect> {
    Effect::every().filter(|e| e.group().is_none()).collect()
}

/// The default of `--effects`: each effect that declares itself on by default, but a group's
/// alternatives (the preset picks the anti-aliasing method).
pub fn default_effects() -> Vec<Effect> {
    Effect::every().filter(|e| e.on_by_default() && e.group().is_none()).collect()
}

/// `--aa`: `none`, one of the chain's anti-aliasing stages (`Group::AntiAliasing`) by name, or
/// `msaa2`, `msaa4`, `msaa8` (a multisampled lit pass, a target option rather than a stage).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Aa {
    /// The stage's index in `STAGES`.
    pub stage: Option<usize>,
    /// Samples per pixel of the lit pass (1: no MSAA).
    pub msaa: u32,
}

impl Aa {
    /// No anti-aliasing.
    pub const NONE: Aa = Aa { stage: None, msaa: 1 };
    /// The MSAA sample counts offered.
    pub const MSAA: [u32; 3] = [2, 4, 8];

    /// Every method: `none`, each of the chain's, then MSAA 2×, 4×, 8×.
    pub fn every() -> impl Iterator<Item = Aa> {
        let stages = (0..STAGES.len()).filter(|&i| STAGES[i].info.group == Some(Group::AntiAliasing));
        std::iter::once(Aa::NONE)
            .chain(stages.map(|i| Aa { stage: Some(i), msaa: 1 }))
            .chain(Aa::MSAA.into_iter().map(|msaa| Aa { stage: None, msaa }))
    }

    /// Its name.
    pub fn name(self) -> String {
        match (self.stage, self.msaa) {
            (Some(i), _) => STAGES[i].info.name.to_string(),
            (None, 1) => "none".into(),
            (None, n) => format!("msaa{n}"),
        }
    }

    /// The method named `s` (ASCII case-insensitive).
    pub fn from_name(s: &str) -> Option<Aa> {
        Aa::every().find(|a| a.name().eq_ignore_ascii_case(s.trim()))
    }

    /// `a | b | c`, for `--help`.
    pub fn choices() -> String {
        Aa::every().map(Aa::name).collect::<Vec<_>>().join(" | ")
    }
}
