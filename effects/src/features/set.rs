//! The live features of a renderer: made on first use, updated when their settings change,
//! prepared once a frame in registry order.

use glfx_core::{Camera, Scene, Sun};
use glfx_gl::{Context, PassTimer};

use super::{Environment, FrameNeeds, SceneFeature, SceneFeatures, SceneSettings, SCENE_FEATURES};
use crate::post::stage::{AnySettings, DebugTexture, StageTimer};
use crate::post::SceneDepth;
use crate::scene::GpuScene;
use crate::sky::{Sky, SkySource};
use crate::Result;

/// One frame as a feature sees it.
pub struct SceneFrame<'a> {
    /// The uploaded scene.
    pub gpu: &'a GpuScene,
    /// Its lights, materials and sun.
    pub scene: &'a Scene,
    /// The viewer, without TAA's jitter (shadow fits, levels of detail).
    pub camera: &'a Camera,
    /// The viewer the lit pass draws with (jittered under TAA).
    pub jittered: &'a Camera,
    /// The sun when it is above the horizon.
    pub sun: Option<Sun>,
    /// The view's depth, when an enabled feature needs a depth prepass
    /// ([`super::FrameNeeds::depth_prepass`]).
    pub depth: Option<SceneDepth<'a>>,
    /// The sky pass (what a baked sky environment bakes).
    pub sky: &'a Sky,
    /// What the scene is lit by besides its lights.
    pub environment: &'a Environment,
}

/// One registered feature's live state.
#[derive(Default)]
struct Slot {
    feature: Option<Box<dyn SceneFeature>>,
    /// The settings it was last given.
    settings: Option<Box<dyn AnySettings>>,
    /// It ran this frame and has something for the lit pass.
    ready: bool,
}

/// The features a renderer runs, by registry index.
pub struct FeatureSet {
    ctx: Context,
    size: (u32, u32),
    slots: Vec<Slot>,
    on: SceneFeatures,
}

impl FeatureSet {
    /// Makes nothing yet: each feature is made the first frame it is on.
    pub fn new(ctx: &Context, size: (u32, u32)) -> FeatureSet {
        let slots = SCENE_FEATURES.iter().map(|_| Slot::default()).collect();
        FeatureSet { ctx: ctx.clone(), size, slots, on: SceneFeatures::NONE }
    }

    /// Follows the frame's size (every feature made so far).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.slots.iter_mut().filter_map(|s| s.feature.as_mut()).try_for_each(|f| f.resize(size))
    }

    /// What the features of `on` need from the frame.
    pub fn needs(on: SceneFeatures) -> FrameNeeds {
        let enabled = SCENE_FEATURES.iter().enumerate().filter(|(i, _)| on.has_index(*i));
        enabled.fold(FrameNeeds::default(), |n, (_, e)| n.union(e.info.needs))
    }

    /// Makes the features of `on` that do not exist yet and gives each its settings when they
    /// changed; no feature has anything for the lit pass until [`FeatureSet::prepare`].
    pub fn begin(&mut self, on: SceneFeatures, settings: &SceneSettings) -> Result<()> {
        self.on = on;
        for (i, (slot, entry)) in self.slots.iter_mut().zip(SCENE_FEATURES).enumerate() {
            slot.ready = false;
            if !on.has_index(i) {
                continue;
            }
            let wanted = settings.of(i);
            match (&mut slot.feature, &slot.settings) {
                (None, _) => {
                    wanted.check()?;
                    slot.feature = Some((entry.new)(&self.ctx, self.size, wanted)?);
                }
                (Some(_), Some(old)) if (entry.same)(old.as_any(), wanted.as_any()) => continue,
                (Some(f), _) => {
                    wanted.check()?;
                    f.update(wanted.as_any())?;
                }
            }
            slot.settings = Some(wanted.clone_box());
        }
        Ok(())
    }

    /// Runs every enabled feature's passes for `frame`, in registry order, timed under their
    /// pass names when `timer` is given. A feature that needs the sun does not run without it.
    pub fn prepare(&mut self, frame: &SceneFrame, timer: Option<&mut PassTimer>) -> Result<()> {
        let mut timer = StageTimer::new(timer);
        for (i, (slot, entry)) in self.slots.iter_mut().zip(SCENE_FEATURES).enumerate() {
            let Some(f) = slot.feature.as_mut().filter(|_| self.on.has_index(i)) else { continue };
            if entry.info.needs.sun && frame.sun.is_none() {
                continue;
            }
            if entry.info.needs.depth_prepass && frame.depth.is_none() {
                continue;
            }
            slot.ready = f.prepare(frame, &mut timer)?;
        }
        Ok(())
    }

    /// The feature of type `T` when it ran this frame and has something for the lit pass.
    pub fn get<T: SceneFeature>(&self) -> Option<&T> {
        self.slots.iter().filter(|s| s.ready).find_map(|s| s.feature.as_ref()?.as_any().downcast_ref::<T>())
    }

    /// Whether the feature named `name` ran this frame and has something for the lit pass.
    pub fn ready(&self, name: &str) -> bool {
        super::index_of(name).is_some_and(|i| self.slots[i].ready)
    }

    /// What the sky pass draws: the first made feature's environment, else the sky of `sun`.
    pub fn sky_source(&self, sun: Option<Sun>) -> SkySource<'_> {
        let made = self.slots.iter().filter_map(|s| s.feature.as_deref());
        made.into_iter().find_map(|f| f.sky_source(sun)).unwrap_or(SkySource::Gradient(sun))
    }

    /// The full-screen debug view of feature `name`, when it ran this frame.
    pub fn debug_view(&self, name: &str) -> Option<&glfx_gl::Texture2D> {
        let slot = &self.slots[super::index_of(name)?];
        slot.feature.as_deref().filter(|_| slot.ready)?.debug_view()
    }

    /// The intermediate textures of the features that ran this frame.
    pub fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let ready = self.slots.iter().filter(|s| s.ready).filter_map(|s| s.feature.as_deref());
        ready.flat_map(|f| f.debug_textures()).collect()
    }
}
