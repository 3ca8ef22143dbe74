//! Settings of the post chain: which stages run, and each stage's settings.

use std::any::TypeId;

use super::registry::{index_of, STAGES};
use super::stage::{AnySettings, PostStage, Quality, StageSettings};
use crate::tonemap::TonemapSettings;
use crate::Result;

/// Which stages of the chain run, one bit per registered stage ([`super::STAGES`]). Tone
/// mapping always does.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct PostFeatures(u32);

impl PostFeatures {
    /// Tone mapping only.
    pub const NONE: PostFeatures = PostFeatures(0);

    /// Every stage that is on by default.
    pub fn defaults() -> PostFeatures {
        let mut f = PostFeatures::NONE;
        for (i, e) in STAGES.iter().enumerate() {
            if e.info.on_by_default {
                f = f.with_index(i);
            }
        }
        f
    }

    /// True when any stage besides tone mapping runs.
    pub fn any(&self) -> bool {
        self.0 != 0
    }

    /// With stage `S` on (and any other stage of its group off).
    pub fn with<S: PostStage>(self) -> PostFeatures {
        self.with_index(index_of(S::INFO.name).expect("a PostStage is registered in STAGES"))
    }

    /// With stage `S` off.
    pub fn without<S: PostStage>(self) -> PostFeatures {
        self.set_index(index_of(S::INFO.name).expect("a PostStage is registered in STAGES"), false)
    }

    /// Whether stage `S` is on.
    pub fn has<S: PostStage>(&self) -> bool {
        index_of(S::INFO.name).is_some_and(|i| self.has_index(i))
    }

    /// With the stage named `name` on or off; `None` when no stage has that name.
    pub fn set(self, name: &str, on: bool) -> Option<PostFeatures> {
        index_of(name).map(|i| self.set_index(i, on))
    }

    /// Whether the stage named `name` is on (false for an unknown name).
    pub fn has_name(&self, name: &str) -> bool {
        index_of(name).is_some_and(|i| self.has_index(i))
    }

    /// The names of the stages that are on, in chain order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        STAGES.iter().enumerate().filter(|(i, _)| self.has_index(*i)).map(|(_, e)| e.info.name)
    }

    pub(super) fn has_index(&self, i: usize) -> bool {
        self.0 & (1 << i) != 0
    }

    fn with_index(self, i: usize) -> PostFeatures {
        self.set_index(i, true)
    }

    fn set_index(self, i: usize, on: bool) -> PostFeatures {
        if !on {
            return PostFeatures(self.0 & !(1 << i));
        }
        let mut bits = self.0;
        if let Some(g) = STAGES[i].info.group {
            for (j, e) in STAGES.iter().enumerate() {
                if e.info.group == Some(g) {
                    bits &= !(1 << j);
                }
            }
        }
        PostFeatures(bits | (1 << i))
    }
}

impl Default for PostFeatures {
    fn default() -> Self {
        PostFeatures::defaults()
    }
}

impl std::fmt::Debug for PostFeatures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.names()).finish()
    }
}

/// Settings of every stage in the chain, by type, and of tone mapping.
#[derive(Clone, Debug)]
pub struct PostSettings {
    /// Which stages run. Default: [`PostFeatures::defaults`].
    pub features: PostFeatures,
    /// Tone mapping and the display encode. Default: [`TonemapSettings::FILMIC`] (ACES, exact
    /// sRGB).
    pub tonemap: TonemapSettings,
    /// Each registered stage's settings. Default: every stage's HIGH preset.
    pub stages: StageSettingsSet,
}

/// One settings value per registered stage, in [`super::STAGES`] order; read and written by
/// type with [`PostSettings::get`] and [`PostSettings::set`].
#[derive(Clone, Debug)]
pub struct StageSettingsSet(Vec<Box<dyn AnySettings>>);

impl PostSettings {
    /// Every stage at its preset of `quality`, the default stages on, ACES tone mapping.
    pub fn preset(quality: Quality) -> PostSettings {
        PostSettings {
            features: PostFeatures::defaults(),
            tonemap: TonemapSettings::FILMIC,
            stages: StageSettingsSet(STAGES.iter().map(|e| (e.preset)(quality)).collect()),
        }
    }

    /// The settings of type `T` (a registered stage's).
    pub fn get<T: StageSettings>(&self) -> Option<&T> {
        self.stages.0.iter().find_map(|s| s.as_any().downcast_ref::<T>())
    }

    /// Replaces the settings of type `T`; a type no registered stage uses is ignored.
    pub fn set<T: StageSettings>(&mut self, value: T) {
        if let Some(s) = self.stages.0.iter_mut().find_map(|s| s.as_any_mut().downcast_mut::<T>()) {
            *s = value;
        }
    }

    /// `self` with `value` set ([`PostSettings::set`]).
    pub fn with<T: StageSettings>(mut self, value: T) -> PostSettings {
        self.set(value);
        self
    }

    /// `self` with the stage `name`'s settings taken from `other` (a Pareto point: one stage
    /// at another preset). False when no stage has that name.
    pub fn take_stage(&mut self, name: &str, other: &PostSettings) -> bool {
        match index_of(name) {
            Some(i) => {
                self.stages.0[i] = other.stages.0[i].clone();
                true
            }
            None => false,
        }
    }

    pub(super) fn stage_settings(&self, i: usize) -> &dyn AnySettings {
        self.stages.0[i].as_ref()
    }

    pub(super) fn index_of_type(&self, t: TypeId) -> Option<usize> {
        STAGES.iter().position(|e| (e.settings_type)() == t)
    }

    /// Checks every stage's settings against its documented ranges.
    pub fn validate(&self) -> Result<()> {
        for s in &self.stages.0 {
            s.check()?;
        }
        self.tonemap.validate()
    }
}

impl Default for PostSettings {
    fn default() -> Self {
        PostSettings::preset(Quality::High)
    }
}

#[cfg(test)]
mod tests {
    use super::{PostFeatures, STAGES};

    #[test]
    fn any_is_true_when_one_stage_runs() {
        assert!(!PostFeatures::NONE.any());
        assert!(PostFeatures::defaults().any());
        for e in STAGES {
            let f = PostFeatures::NONE.set(e.info.name, true).unwrap();
            assert!(f.any() && f.has_name(e.info.name), "{}", e.info.name);
            assert_eq!(f.names().collect::<Vec<_>>(), [e.info.name]);
            assert!(!f.set(e.info.name, false).unwrap().any());
        }
    }

    #[test]
    fn a_group_holds_one_stage() {
        for a in STAGES.iter().filter(|e| e.info.group.is_some()) {
            for b in STAGES.iter().filter(|e| e.info.group == a.info.group && e.info.name != a.info.name) {
                let f = PostFeatures::NONE.set(a.info.name, true).unwrap().set(b.info.name, true).unwrap();
                assert!(!f.has_name(a.info.name) && f.has_name(b.info.name));
            }
        }
    }

    #[test]
    fn names_are_unique_and_unknown_names_are_refused() {
        let mut names: Vec<_> = STAGES.iter().map(|e| e.info.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), STAGES.len());
        assert!(STAGES.len() <= 32, "PostFeatures holds 32 bits");
        assert!(PostFeatures::NONE.set("no-such-stage", true).is_none());
    }
}
