//! The chain's one door for effects: a stage is a type implementing [`Stage`] (what it does
//! each frame) and [`PostStage`] (what it is: its name, slot, needs and settings), living in
//! one folder under `src/`, registered by one line in the `effects!` list of `lib.rs`
//! ([`super::STAGES`]). The chain, the settings, the feature set and the demo's lists
//! (`--effects`, presets, bench rows, the Pareto series, the soak's toggles) all read that
//! registry; see `docs/ADDING_AN_EFFECT.md`.

use std::any::{Any, TypeId};
use std::fmt::Debug;

use glam::{Mat4, Vec2, Vec3};
use glfx_gl::{Context, Framebuffer, PassTimer, Texture2D};

use super::SceneDepth;
use crate::common::sun::SunScreen;
use crate::debug::OverlayMode;
use crate::tonemap::Layer;
use crate::Result;

/// Where in the chain a stage runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// A pass over the scene's linear HDR colour, before the layers and tone mapping: what a
    /// lens does to the light before the sensor (the vignette, chromatic aberration). HDR
    /// stages run first, in registration order, ping-ponging between the chain's RGBA16F
    /// targets; the layer stages and tone mapping read the result as the frame's colour
    /// ([`StageFrame::color`]).
    Hdr,
    /// Reads the frame's HDR colour (after the HDR stages) and hands the tone mapper the
    /// exposure to apply, in place of its fixed one: a 1×1 texture whose `r` is log2 of the
    /// factor (auto exposure). It writes no image. With more than one enabled, the last
    /// registered one's exposure is used.
    Meter,
    /// Renders a texture that is folded into the tone-mapping pass ([`Layer`]): bloom, rays,
    /// the flare. Layer stages run in registration order and their layers apply in that order.
    Layer,
    /// A pass over the tone-mapped, display-encoded image (anti-aliasing). Display stages run
    /// after tone mapping in registration order, ping-ponging between the chain's LDR targets;
    /// the last one writes the chain's output.
    Display,
}

/// A set of stages that are alternatives: enabling one disables the others.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Group {
    /// The anti-aliasing methods (a showcase's `--aa`).
    AntiAliasing,
}

/// What a stage reads besides the HDR colour. A stage whose needs the frame cannot meet is
/// skipped for that frame (no pass).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// The scene depth ([`super::PostInput::depth`]).
    pub depth: bool,
    /// The scene depth attached to a framebuffer (for an occlusion query against it).
    pub depth_target: bool,
    /// The previous frame's camera (reprojection), and moving objects' motion where the host
    /// has it ([`super::PostInput::motion`], [`super::PostChain::needs_motion`]).
    pub history: bool,
}

/// Quality level of a preset: each stage's settings type maps it to its named preset const.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quality {
    /// The cheapest preset.
    Low,
    /// Between low and high.
    Medium,
    /// The default.
    High,
    /// The most accurate preset.
    Ultra,
}

impl Quality {
    /// Every level, cheapest first.
    pub const ALL: [Quality; 4] = [Quality::Low, Quality::Medium, Quality::High, Quality::Ultra];
}

/// A stage's settings: a plain struct with a validation of its documented ranges and one preset
/// per [`Quality`].
pub trait StageSettings: Any + Clone + Debug + Send + Sync {
    /// Checks every field against its documented range.
    fn check(&self) -> Result<()>;
    /// The named preset of `quality`.
    fn preset(quality: Quality) -> Self;
    /// For a stage that accumulates jittered frames (TAA): the sub-pixel jitter, in pixels,
    /// the host should render frame `frame` with. `None` (the default): no jitter.
    fn jitter(&self, _frame: u64) -> Option<Vec2> {
        None
    }
}

/// Implements [`StageSettings`] for a settings struct with the `LOW`..`ULTRA` preset consts
/// and an inherent `validate`; further associated items (an overriding `jitter`) follow the
/// type.
#[macro_export]
#[doc(hidden)]
macro_rules! stage_settings {
    ($t:ty $(, $extra:item)* $(,)?) => {
        impl $crate::post::StageSettings for $t {
            $($extra)*
            fn check(&self) -> $crate::Result<()> {
                self.validate()
            }
            fn preset(q: $crate::post::Quality) -> Self {
                match q {
                    $crate::post::Quality::Low => <$t>::LOW,
                    $crate::post::Quality::Medium => <$t>::MEDIUM,
                    $crate::post::Quality::High => <$t>::HIGH,
                    $crate::post::Quality::Ultra => <$t>::ULTRA,
                }
            }
        }
    };
}

/// What a stage is, read by the chain and by every list derived from the registry.
#[derive(Clone, Copy, Debug)]
pub struct StageInfo {
    /// The stage's name in `--effects`, bench rows and the soak (lowercase, `-` separated).
    pub name: &'static str,
    /// One line on what it does, for `--help`.
    pub about: &'static str,
    /// Where it runs.
    pub slot: Slot,
    /// What it reads.
    pub needs: Needs,
    /// The names its passes are timed under (the first is its bench row's).
    pub passes: &'static [&'static str],
    /// Stages sharing a group are alternatives: enabling one disables the others.
    pub group: Option<Group>,
    /// On in [`super::PostFeatures::default`].
    pub on_by_default: bool,
    /// A showcase's toggle key for it (lowercase letter), if it has one.
    pub key: Option<char>,
    /// Its name in key help (`"light scattering"`).
    pub label: &'static str,
}

/// One frame as a stage sees it.
pub struct StageFrame<'a> {
    /// The scene's linear HDR colour: the host's, or after the HDR stages (an HDR stage is
    /// handed its own input).
    pub color: &'a Texture2D,
    /// The scene depth and its convention, when the host gave one.
    pub depth: Option<SceneDepth<'a>>,
    /// The depth attached to a depth-only framebuffer, when an enabled stage needs it.
    pub depth_target: Option<&'a Framebuffer>,
    /// The camera's world → clip matrix, without the jitter.
    pub view_projection: Mat4,
    /// The sub-pixel jitter this frame was rendered with, in pixels (x right, y up).
    pub jitter: Vec2,
    /// Moving objects' screen motion, when the host gave it ([`super::PostInput::motion`]).
    pub motion: Option<&'a Texture2D>,
    /// The display encode of the tone-mapped image a display stage reads.
    pub encode: crate::tonemap::Encode,
    /// The camera position.
    pub eye: Vec3,
    /// The sun on screen ([`SunScreen::HIDDEN`] when there is none or it is below the horizon).
    pub sun: SunScreen,
    /// The sun's linear colour times its intensity (zero without a sun).
    pub sun_color: Vec3,
    /// Seconds since the previous frame ([`super::PostChain::set_frame_time`]; 1/60 until set),
    /// for stages that adapt over time.
    pub frame_time: f32,
}

/// Times a stage's passes under their names when the chain runs timed.
pub struct StageTimer<'a>(pub(super) Option<&'a mut PassTimer>);

impl<'a> StageTimer<'a> {
    /// Times under `timer` when given; otherwise runs untimed.
    pub fn new(timer: Option<&'a mut PassTimer>) -> StageTimer<'a> {
        StageTimer(timer)
    }

    /// Runs `f`, timed under `name` when the chain is timed.
    pub fn time<R>(&mut self, name: &str, f: impl FnOnce() -> R) -> R {
        match &mut self.0 {
            Some(t) => t.time(name, f),
            None => f(),
        }
    }
}

/// An intermediate texture a stage shows in the demo's buffer view.
pub struct DebugTexture<'a> {
    /// Its label.
    pub name: &'static str,
    /// The texture.
    pub texture: &'a Texture2D,
    /// How to show it.
    pub mode: OverlayMode,
}

/// The concrete value behind a `dyn Stage`, for [`super::PostChain::stage`]; every stage has it.
pub trait AsAny {
    /// `self` as `Any`.
    fn as_any(&self) -> &dyn Any;
}

impl<T: Any> AsAny for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// The one shape as a trait, for the registries: an effect made from a context, a size and its
/// settings, resized, and given new settings. [`crate::one_shape!`] implements it from the
/// effect's inherent `new`, `resize` and `set_settings`, so a stage or scene feature forwards
/// none of them by hand.
pub trait OneShape: Sized + 'static {
    /// Its settings (a preset per [`Quality`]).
    type Settings: StageSettings + PartialEq;
    /// `new(ctx, size, settings)`.
    fn create(ctx: &Context, size: (u32, u32), settings: Self::Settings) -> Result<Self>;
    /// `resize(size)`.
    fn resize_to(&mut self, size: (u32, u32)) -> Result<()>;
    /// `set_settings(settings)`.
    fn reconfigure(&mut self, settings: Self::Settings) -> Result<()>;
}

/// The object-safe half of [`OneShape`], through which a live stage or feature is resized and
/// reconfigured; every [`OneShape`] has it.
pub trait Reshape {
    /// Follows the frame's size.
    fn resize(&mut self, size: (u32, u32)) -> Result<()>;
    /// Takes new settings, of the effect's [`OneShape::Settings`] type (validated already).
    fn update(&mut self, settings: &dyn Any) -> Result<()>;
}

impl<T: OneShape> Reshape for T {
    fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.resize_to(size)
    }
    fn update(&mut self, settings: &dyn Any) -> Result<()> {
        let name = std::any::type_name::<T>().rsplit("::").next().unwrap_or("effect");
        self.reconfigure(settings_of(name, settings)?)
    }
}

/// Implements [`OneShape`] for `Type` with settings `Settings` from its inherent
/// `new(ctx, size, settings)`, `resize(size)` and `set_settings(settings)`.
#[macro_export]
#[doc(hidden)]
macro_rules! one_shape {
    ($t:ty, $s:ty) => {
        impl $crate::post::stage::OneShape for $t {
            type Settings = $s;
            fn create(ctx: &glfx_gl::Context, size: (u32, u32), settings: $s) -> $crate::Result<Self> {
                <$t>::new(ctx, size, settings)
            }
            fn resize_to(&mut self, size: (u32, u32)) -> $crate::Result<()> {
                <$t>::resize(self, size)
            }
            fn reconfigure(&mut self, settings: $s) -> $crate::Result<()> {
                <$t>::set_settings(self, settings)
            }
        }
    };
}

/// What a live stage does each frame. Each method runs under the chain's state guard; it is
/// resized and reconfigured through [`Reshape`].
pub trait Stage: AsAny + Reshape + 'static {
    /// ([`Slot::Layer`]) Renders this frame's layer; `None` when there is nothing to add (then
    /// no pass ran).
    fn layer(&mut self, _frame: &StageFrame, _timer: &mut StageTimer) -> Result<Option<Layer<'_>>> {
        Ok(None)
    }
    /// ([`Slot::Hdr`]) Filters the linear HDR `input` into `output` (RGBA16F, of the chain's
    /// size), writing finite values only.
    fn hdr(&mut self, _frame: &StageFrame, _input: &Texture2D, _output: &Framebuffer) -> Result<()> {
        Ok(())
    }
    /// ([`Slot::Meter`]) Meters this frame's HDR colour ([`StageFrame::color`]) and returns the
    /// exposure texture the tone mapper reads (1×1, `r` = log2 of the factor, finite); `None`:
    /// the tone mapper keeps its fixed exposure.
    fn meter(&mut self, _frame: &StageFrame, _timer: &mut StageTimer) -> Result<Option<&Texture2D>> {
        Ok(None)
    }
    /// ([`Slot::Display`]) Filters the display-encoded `input` into `output`.
    fn display(&mut self, _frame: &StageFrame, _input: &Texture2D, _output: &Framebuffer) -> Result<()> {
        Ok(())
    }
    /// Called on a frame this live stage does not run (disabled, or its needs unmet): a stage
    /// with history drops it, since the next frame it runs does not follow this one.
    fn idle(&mut self) {}
    /// Intermediate textures worth showing.
    fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        Vec::new()
    }
}

/// The static half of a stage: what it is ([`StageInfo`]); how it is made is its [`OneShape`].
pub trait PostStage: Stage + OneShape {
    /// Its name, slot and needs.
    const INFO: StageInfo;
}

/// A type-erased stage constructor.
type NewStage = fn(&Context, (u32, u32), &dyn AnySettings) -> Result<Box<dyn Stage>>;

/// A registered stage: its info and type-erased constructors. Made by [`entry`].
#[derive(Clone, Copy)]
pub struct StageEntry {
    /// What it is.
    pub info: StageInfo,
    pub(super) settings_type: fn() -> TypeId,
    pub(super) preset: fn(Quality) -> Box<dyn AnySettings>,
    pub(super) new: NewStage,
}

/// The registry line of stage `S`.
pub const fn entry<S: PostStage>() -> StageEntry {
    StageEntry {
        info: S::INFO,
        settings_type: TypeId::of::<S::Settings>,
        preset: preset_of::<S::Settings>,
        new: new_boxed::<S>,
    }
}

fn preset_of<T: StageSettings>(q: Quality) -> Box<dyn AnySettings> {
    Box::new(T::preset(q))
}

fn new_boxed<S: PostStage>(ctx: &Context, size: (u32, u32), s: &dyn AnySettings) -> Result<Box<dyn Stage>> {
    let settings = settings_of::<S::Settings>(S::INFO.name, s.as_any())?;
    Ok(Box::new(S::create(ctx, size, settings)?))
}

/// A [`StageSettings`] behind a pointer.
pub trait AnySettings: Debug + Send + Sync {
    /// [`StageSettings::check`].
    fn check(&self) -> Result<()>;
    /// [`StageSettings::jitter`].
    fn jitter(&self, frame: u64) -> Option<Vec2>;
    /// A boxed copy.
    fn clone_box(&self) -> Box<dyn AnySettings>;
    /// The concrete settings.
    fn as_any(&self) -> &dyn Any;
    /// The concrete settings, mutably.
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: StageSettings> AnySettings for T {
    fn check(&self) -> Result<()> {
        StageSettings::check(self)
    }
    fn jitter(&self, frame: u64) -> Option<Vec2> {
        StageSettings::jitter(self, frame)
    }
    fn clone_box(&self) -> Box<dyn AnySettings> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Clone for Box<dyn AnySettings> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Downcasts `settings` to `T` for [`Reshape::update`]; a wrong type is an error naming the stage.
pub fn settings_of<T: StageSettings>(stage: &'static str, settings: &dyn Any) -> Result<T> {
    settings.downcast_ref::<T>().cloned().ok_or_else(|| {
        glfx_gl::GlError::Invalid {
            what: format!("{stage} settings"),
            message: format!("expected {}", std::any::type_name::<T>()),
        }
        .into()
    })
}
