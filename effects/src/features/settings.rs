//! Which scene features run, and each one's settings, by type.

use super::{index_of, SCENE_FEATURES};
use crate::post::stage::{AnySettings, StageSettings};
use crate::post::Quality;
use crate::Result;

/// Which scene features run, one bit per registered feature ([`super::SCENE_FEATURES`]).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct SceneFeatures(u32);

impl SceneFeatures {
    /// None.
    pub const NONE: SceneFeatures = SceneFeatures(0);

    /// Every feature that is on by default.
    pub fn defaults() -> SceneFeatures {
        let on = SCENE_FEATURES.iter().enumerate().filter(|(_, e)| e.info.on_by_default);
        on.fold(SceneFeatures::NONE, |f, (i, _)| f.set_index(i, true))
    }

    /// True when any feature runs.
    pub fn any(&self) -> bool {
        self.0 != 0
    }

    /// With the feature named `name` on or off; `None` when no feature has that name.
    pub fn set(self, name: &str, on: bool) -> Option<SceneFeatures> {
        index_of(name).map(|i| self.set_index(i, on))
    }

    /// Whether the feature named `name` is on (false for an unknown name).
    pub fn has_name(&self, name: &str) -> bool {
        index_of(name).is_some_and(|i| self.has_index(i))
    }

    /// The names of the features that are on, in registry order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        SCENE_FEATURES.iter().enumerate().filter(|(i, _)| self.has_index(*i)).map(|(_, e)| e.info.name)
    }

    /// Whether the feature of index `i` in [`super::SCENE_FEATURES`] is on.
    pub fn has_index(&self, i: usize) -> bool {
        self.0 & (1 << i) != 0
    }

    /// With the feature of index `i` on or off.
    pub fn set_index(self, i: usize, on: bool) -> SceneFeatures {
        if on {
            SceneFeatures(self.0 | (1 << i))
        } else {
            SceneFeatures(self.0 & !(1 << i))
        }
    }
}

impl Default for SceneFeatures {
    fn default() -> Self {
        SceneFeatures::defaults()
    }
}

impl std::fmt::Debug for SceneFeatures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.names()).finish()
    }
}

/// One settings value per registered feature, in [`super::SCENE_FEATURES`] order; read and
/// written by type.
#[derive(Clone, Debug)]
pub struct SceneSettings(Vec<Box<dyn AnySettings>>);

impl SceneSettings {
    /// Every feature at its preset of `quality`.
    pub fn preset(quality: Quality) -> SceneSettings {
        SceneSettings(SCENE_FEATURES.iter().map(|e| (e.preset)(quality)).collect())
    }

    /// The settings of type `T` (a registered feature's).
    pub fn get<T: StageSettings>(&self) -> Option<&T> {
        self.0.iter().find_map(|s| s.as_any().downcast_ref::<T>())
    }

    /// The settings of type `T`, mutably.
    pub fn get_mut<T: StageSettings>(&mut self) -> Option<&mut T> {
        self.0.iter_mut().find_map(|s| s.as_any_mut().downcast_mut::<T>())
    }

    /// Replaces the settings of type `T`; a type no registered feature uses is ignored.
    pub fn set<T: StageSettings>(&mut self, value: T) {
        if let Some(s) = self.get_mut::<T>() {
            *s = value;
        }
    }

    /// `self` with the feature `name`'s settings taken from `other` (a Pareto point: one
    /// feature at another preset). False when no feature has that name.
    pub fn take_feature(&mut self, name: &str, other: &SceneSettings) -> bool {
        match index_of(name) {
            Some(i) => {
                self.0[i] = other.0[i].clone();
                true
            }
            None => false,
        }
    }

    /// The settings of the feature of index `i`.
    pub(super) fn of(&self, i: usize) -> &dyn AnySettings {
        self.0[i].as_ref()
    }

    /// Checks every feature's settings against its documented ranges.
    pub fn validate(&self) -> Result<()> {
        self.0.iter().try_for_each(|s| s.check())
    }
}

impl Default for SceneSettings {
    fn default() -> Self {
        SceneSettings::preset(Quality::High)
    }
}

#[cfg(test)]
mod tests {
    use super::{SceneFeatures, SceneSettings, SCENE_FEATURES};
    use crate::post::Quality;

    #[test]
    fn names_are_unique_and_each_bit_is_its_own() {
        let mut names: Vec<_> = SCENE_FEATURES.iter().map(|e| e.info.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), SCENE_FEATURES.len());
        assert!(SCENE_FEATURES.len() <= 32, "SceneFeatures holds 32 bits");
        for e in SCENE_FEATURES {
            let f = SceneFeatures::NONE.set(e.info.name, true).unwrap();
            assert_eq!(f.names().collect::<Vec<_>>(), [e.info.name]);
            assert!(!f.set(e.info.name, false).unwrap().any());
        }
        assert!(SceneFeatures::NONE.set("no-such-feature", true).is_none());
    }

    #[test]
    fn every_preset_validates() {
        for q in Quality::ALL {
            SceneSettings::preset(q).validate().unwrap();
        }
    }
}
