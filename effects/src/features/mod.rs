//! The scene side's door: a scene feature is a pass that runs before the lit pass and feeds it
//! (the sun's shadow maps, ambient occlusion, image-based lighting), declared once in its own
//! folder and registered by one line in the `features` list of `lib.rs`'s `effects!`
//! declaration ([`SCENE_FEATURES`]). As with the post chain's stages ([`crate::post::STAGES`]),
//! everything a showcase lists is derived from the declarations: its `--effects` names, key
//! help, presets, bench rows, Pareto series and soak toggles (`docs/ADDING_AN_EFFECT.md`).
//!
//! A feature is a type implementing [`SceneFeature`] (what it does each frame) and
//! [`DeclaredFeature`] (what it is: [`FeatureInfo`], its settings, its constructor). The
//! [`FeatureSet`] makes each enabled feature on first use, hands it new settings when they
//! change, and runs [`SceneFeature::prepare`] in registry order, once a frame, before the lit
//! pass: a feature that is off runs no pass and allocates nothing. The lit pass reads what the
//! features made through [`FeatureSet::get`] (`pbr::Frame::with_features`).

mod environment;
mod set;
mod settings;

use std::any::Any;

use glfx_core::Sun;
use glfx_gl::{Context, Texture2D};

pub use environment::Environment;
pub use set::{FeatureSet, SceneFrame};
pub use settings::{SceneFeatures, SceneSettings};

use crate::post::stage::{AnySettings, AsAny, DebugTexture, OneShape, Reshape, StageSettings, StageTimer};
use crate::post::Quality;
use crate::sky::SkySource;
use crate::Result;

/// GLSL files of this module: none (each feature's are in its own folder).
pub(crate) const SHADERS: &[(&str, &str)] = &[];

/// What a feature needs the frame to provide before its [`SceneFeature::prepare`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameNeeds {
    /// The view's depth, drawn by a depth prepass ([`SceneFrame::depth`]); the lit pass then
    /// tests against it instead of writing depth.
    pub depth_prepass: bool,
    /// The sun above the horizon ([`SceneFrame::sun`]); without one the feature does not run.
    pub sun: bool,
}

impl FrameNeeds {
    /// Both needs together.
    pub const fn union(self, other: FrameNeeds) -> FrameNeeds {
        FrameNeeds { depth_prepass: self.depth_prepass || other.depth_prepass, sun: self.sun || other.sun }
    }
}

/// Where a feature appears in a showcase's benchmark table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchRow {
    /// A step of the thesis's cumulative table, after `+PBR` and before `+post`, named by
    /// the label (`"+shadows"`): every later row has the feature on.
    Step(&'static str),
    /// Its own row, `+post +NAME`: the `+post` row with the feature on.
    OnPost,
}

/// What a scene feature is, read by the [`FeatureSet`] and by every list derived from the
/// registry.
#[derive(Clone, Copy, Debug)]
pub struct FeatureInfo {
    /// Its name in `--effects`, bench rows and the soak (lowercase, `-` separated).
    pub name: &'static str,
    /// One line on what it does, for `--help`.
    pub about: &'static str,
    /// A showcase's toggle key for it (lowercase letter), if it has one.
    pub key: Option<char>,
    /// Its name in key help (`"shadows"`).
    pub label: &'static str,
    /// On in [`SceneFeatures::defaults`].
    pub on_by_default: bool,
    /// What it needs from the frame.
    pub needs: FrameNeeds,
    /// The names its passes are timed under.
    pub passes: &'static [&'static str],
    /// Its benchmark row.
    pub bench: BenchRow,
    /// It offers a full-screen view of what it made ([`SceneFeature::debug_view`]): a
    /// showcase's `--debug NAME`.
    pub debug_view: bool,
    /// The passes whose cost its presets change, for a speed/accuracy series (`None`: no
    /// series).
    pub pareto: Option<&'static [&'static str]>,
}

/// What a live feature does each frame. Each method runs under the caller's state guard or
/// takes its own.
pub trait SceneFeature: AsAny + Reshape + 'static {
    /// Runs the feature's passes for this frame, before the lit pass; returns whether it has
    /// something for the lit pass this frame (false: the lit pass runs as if it were off).
    fn prepare(&mut self, frame: &SceneFrame, timer: &mut StageTimer) -> Result<bool>;
    /// What the sky pass draws instead of the sky, when the feature owns the environment.
    fn sky_source(&self, _sun: Option<Sun>) -> Option<SkySource<'_>> {
        None
    }
    /// Intermediate textures worth showing beside the frame.
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        Vec::new()
    }
    /// The texture a full-screen debug view of the feature shows, linearly, when
    /// [`FeatureInfo::debug_view`] is set (`None` before its first pass).
    fn debug_view(&self) -> Option<&Texture2D> {
        None
    }
}

/// The static half of a feature: what it is ([`FeatureInfo`]); how it is made is its
/// [`OneShape`].
pub trait DeclaredFeature: SceneFeature + OneShape {
    /// Its name, key, needs and rows.
    const INFO: FeatureInfo;
}

/// A type-erased feature constructor.
type NewFeature = fn(&Context, (u32, u32), &dyn AnySettings) -> Result<Box<dyn SceneFeature>>;

/// A registered feature: its info and type-erased constructors. Made by [`entry`].
#[derive(Clone, Copy)]
pub struct FeatureEntry {
    /// What it is.
    pub info: FeatureInfo,
    preset: fn(Quality) -> Box<dyn AnySettings>,
    new: NewFeature,
    same: fn(&dyn Any, &dyn Any) -> bool,
}

/// The registry line of feature `F`.
pub const fn entry<F: DeclaredFeature>() -> FeatureEntry {
    FeatureEntry {
        info: F::INFO,
        preset: preset_of::<F::Settings>,
        new: new_boxed::<F>,
        same: same_settings::<F::Settings>,
    }
}

fn preset_of<T: StageSettings>(q: Quality) -> Box<dyn AnySettings> {
    Box::new(T::preset(q))
}

fn new_boxed<F: DeclaredFeature>(ctx: &Context, size: (u32, u32), s: &dyn AnySettings) -> Result<Box<dyn SceneFeature>> {
    let settings = crate::post::stage::settings_of::<F::Settings>(F::INFO.name, s.as_any())?;
    Ok(Box::new(F::create(ctx, size, settings)?))
}

fn same_settings<T: StageSettings + PartialEq>(a: &dyn Any, b: &dyn Any) -> bool {
    matches!((a.downcast_ref::<T>(), b.downcast_ref::<T>()), (Some(a), Some(b)) if a == b)
}

/// Every scene feature, in the order their passes run.
pub const SCENE_FEATURES: &[FeatureEntry] = crate::FEATURE_ENTRIES;

/// The index of feature `name` in [`SCENE_FEATURES`].
pub fn index_of(name: &str) -> Option<usize> {
    SCENE_FEATURES.iter().position(|e| e.info.name == name)
}
