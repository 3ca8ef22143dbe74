//! GL call and upload counters (cargo feature `counting`): what glfx asks of the driver per
//! frame, independent of how fast the driver is. On llvmpipe, where vertex shading runs inside
//! the draw call, wall-clock "CPU submit" time measures the driver; these counts measure glfx.
//!
//! Every function in [`crate::gl`] that the workspace calls is wrapped: one call each, plus the
//! bytes it reads from the client (buffer uploads, texture uploads, uniform values). The counts
//! are per thread (a GL context is current on one thread).

use std::cell::Cell;

/// Calls and bytes since the last [`reset`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GlCounters {
    /// GL function calls.
    pub calls: u64,
    /// Bytes uploaded: buffer data, texture data and uniform values.
    pub upload_bytes: u64,
}

thread_local! {
    static COUNTS: Cell<GlCounters> = const { Cell::new(GlCounters { calls: 0, upload_bytes: 0 }) };
}

#[cfg_attr(not(feature = "counting"), allow(dead_code))]
pub(crate) fn add(bytes: u64) {
    COUNTS.with(|c| {
        let v = c.get();
        c.set(GlCounters { calls: v.calls + 1, upload_bytes: v.upload_bytes + bytes });
    });
}

/// The counts on this thread since the last [`reset`]; `None` when gfx-gl was built without
/// the `counting` feature.
pub fn get() -> Option<GlCounters> {
    cfg!(feature = "counting").then(|| COUNTS.with(Cell::get))
}

/// Sets this thread's counts to zero.
pub fn reset() {
    COUNTS.with(|c| c.set(GlCounters::default()));
}
