//! The registered stages. The list itself is in `lib.rs` (the `stages` of its `effects!`
//! declaration), beside the modules it declares: adding an effect is one line there
//! (`docs/ADDING_AN_EFFECT.md`).

use super::stage::StageEntry;

/// Every stage the chain can run, in chain order.
pub const STAGES: &[StageEntry] = crate::STAGE_ENTRIES;

/// The index of stage `name` in [`STAGES`].
pub fn index_of(name: &str) -> Option<usize> {
    STAGES.iter().position(|e| e.info.name == name)
}
