//! The sun's visibility from occlusion queries, read late and never waited for.
//!
//! Each frame issues two `GL_SAMPLES_PASSED` queries over the same small square at the sun:
//! `passed` with the depth test against the scene depth, `total` with the depth test off (so
//! screen-edge clipping and multisampling count the same in both). The fraction `passed/total`
//! is the visibility. Results are read by polling `GL_QUERY_RESULT_AVAILABLE` over a ring of
//! [`RING`] slots (GL 4.3 has no `GL_QUERY_RESULT_NO_WAIT`): the newest available result wins;
//! a frame whose slots are all in flight issues nothing rather than wait.

use glfx_gl::{Context, Query, QueryKind};

/// Slots in the ring: results are used up to `RING - 1` frames late.
pub const RING: usize = 4;

struct Slot {
    passed: Query,
    total: Query,
    /// Issued and not yet read.
    pending: bool,
    /// Issue order, to keep the newest result.
    serial: u64,
    /// Issued before the sun left the screen: read and dropped.
    stale: bool,
}

/// A ring of query pairs.
pub struct VisibilityRing {
    slots: Vec<Slot>,
    serial: u64,
    newest_read: u64,
    visibility: f32,
}

/// `passed / total`, clamped to `[0, 1]`; 0 when nothing was drawn.
pub fn fraction(passed: u64, total: u64) -> f32 {
    if total == 0 {
        0.0
    } else {
        (passed as f64 / total as f64).clamp(0.0, 1.0) as f32
    }
}

impl VisibilityRing {
    /// Creates [`RING`] pairs of queries.
    pub fn new(ctx: &Context) -> VisibilityRing {
        let slots = (0..RING)
            .map(|_| Slot {
                passed: Query::new(ctx, QueryKind::SamplesPassed),
                total: Query::new(ctx, QueryKind::SamplesPassed),
                pending: false,
                serial: 0,
                stale: false,
            })
            .collect();
        VisibilityRing { slots, serial: 0, newest_read: 0, visibility: 0.0 }
    }

    /// The last visibility read, `[0, 1]`.
    pub fn visibility(&self) -> f32 {
        self.visibility
    }

    /// Sets the visibility to 0 and marks every query in flight stale.
    pub fn hide(&mut self) {
        self.visibility = 0.0;
        for s in &mut self.slots {
            s.stale |= s.pending;
        }
    }

    /// Reads every pair whose results are available (no waiting), keeping the newest.
    pub fn poll(&mut self) {
        for s in &mut self.slots {
            if !(s.pending && s.passed.is_available() && s.total.is_available()) {
                continue;
            }
            let (passed, total) = (s.passed.result(), s.total.result());
            s.pending = false;
            if !s.stale && s.serial > self.newest_read {
                self.newest_read = s.serial;
                self.visibility = fraction(passed, total);
            }
            s.stale = false;
        }
    }

    /// Queries in flight.
    pub fn in_flight(&self) -> usize {
        self.slots.iter().filter(|s| s.pending).count()
    }

    /// Runs `draw_passed` inside the `passed` query and `draw_total` inside the `total` query of
    /// a free slot. Returns false (drawing nothing) when every slot is in flight.
    pub fn issue(&mut self, draw_passed: impl FnOnce(), draw_total: impl FnOnce()) -> bool {
        let Some(s) = self.slots.iter_mut().find(|s| !s.pending) else { return false };
        self.serial += 1;
        s.serial = self.serial;
        s.pending = true;
        s.stale = false;
        s.passed.begin();
        draw_passed();
        s.passed.end();
        s.total.begin();
        draw_total();
        s.total.end();
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fraction_is_bounded() {
        assert_eq!(fraction(0, 0), 0.0);
        assert_eq!(fraction(128, 256), 0.5);
        assert_eq!(fraction(300, 256), 1.0);
    }
}
