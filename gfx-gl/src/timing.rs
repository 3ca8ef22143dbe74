//! Per-pass CPU and GPU timing.
//!
//! - [`TimingMode::Async`] (real GPUs): a pair of `GL_TIMESTAMP` queries around each pass, read a
//!   few frames later once available, so nothing stalls.
//! - [`TimingMode::Sync`] (llvmpipe, where timer queries do not measure rendering): `glFinish`
//!   before and after each pass; the wall time between them is the pass's true cost.
//!
//! [`TimingMode::auto`] picks from the renderer string.

use crate::gl;
use std::collections::{HashMap, VecDeque};
use std::time::Instant;

use crate::context::{Context, GlInfo};
use crate::query::{Query, QueryKind};

/// How GPU time is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimingMode {
    /// `glFinish` around each pass: exact on CPU rasterisers, but serialises a real GPU.
    Sync,
    /// Timestamp queries read frames later.
    Async,
    /// CPU time only.
    Off,
}

impl TimingMode {
    /// `Sync` on software renderers (llvmpipe), `Async` elsewhere.
    pub fn auto(info: &GlInfo) -> TimingMode {
        if info.is_software() {
            TimingMode::Sync
        } else {
            TimingMode::Async
        }
    }
}

/// One pass's times in milliseconds.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    /// The pass name.
    pub name: String,
    /// CPU time spent issuing the pass.
    pub cpu_ms: f64,
    /// GPU time, when known.
    pub gpu_ms: Option<f64>,
}

struct Pending {
    name: String,
    cpu_ms: f64,
    queries: Option<(Query, Query)>,
}

/// Frames kept for medians.
const HISTORY: usize = 240;

/// Collects pass timings frame by frame.
pub struct PassTimer {
    ctx: Context,
    mode: TimingMode,
    pending: VecDeque<Vec<Pending>>,
    current: Vec<Pending>,
    free: Vec<Query>,
    latest: Vec<PassTiming>,
    history: HashMap<String, VecDeque<(f64, f64)>>,
}

impl PassTimer {
    /// A timer in `mode`.
    pub fn new(ctx: &Context, mode: TimingMode) -> PassTimer {
        PassTimer {
            ctx: ctx.clone(),
            mode,
            pending: VecDeque::new(),
            current: Vec::new(),
            free: Vec::new(),
            latest: Vec::new(),
            history: HashMap::new(),
        }
    }

    /// The mode.
    pub fn mode(&self) -> TimingMode {
        self.mode
    }

    /// Runs `f` as the pass `name` and records its time.
    pub fn time<R>(&mut self, name: &str, f: impl FnOnce() -> R) -> R {
        let _group = crate::debug::DebugGroup::new(name);
        let mut queries = None;
        match self.mode {
            TimingMode::Sync => unsafe { gl::Finish() },
            TimingMode::Async => {
                let mut a = self.take_query();
                a.timestamp();
                queries = Some((a, self.take_query()));
            }
            TimingMode::Off => {}
        }
        let start = Instant::now();
        let r = f();
        let cpu_ms = start.elapsed().as_secs_f64() * 1e3;
        let mut sync_gpu = None;
        match self.mode {
            TimingMode::Sync => {
                unsafe { gl::Finish() };
                sync_gpu = Some(start.elapsed().as_secs_f64() * 1e3);
            }
            TimingMode::Async => {
                if let Some((_, b)) = queries.as_mut() {
                    b.timestamp();
                }
            }
            TimingMode::Off => {}
        }
        if let Some(gpu) = sync_gpu {
            self.record(name, cpu_ms, Some(gpu));
        } else {
            self.current.push(Pending { name: name.to_owned(), cpu_ms, queries });
        }
        r
    }

    fn take_query(&mut self) -> Query {
        self.free.pop().unwrap_or_else(|| Query::new(&self.ctx, QueryKind::Timestamp))
    }

    fn record(&mut self, name: &str, cpu: f64, gpu: Option<f64>) {
        if let Some(t) = self.latest.iter_mut().find(|t| t.name == name) {
            t.cpu_ms = cpu;
            t.gpu_ms = gpu;
        } else {
            self.latest.push(PassTiming { name: name.to_owned(), cpu_ms: cpu, gpu_ms: gpu });
        }
        let h = self.history.entry(name.to_owned()).or_default();
        if h.len() == HISTORY {
            h.pop_front();
        }
        h.push_back((cpu, gpu.unwrap_or(f64::NAN)));
    }

    /// Ends the frame: queues this frame's queries and reads back older frames that are done.
    pub fn end_frame(&mut self) {
        let frame = std::mem::take(&mut self.current);
        if !frame.is_empty() {
            self.pending.push_back(frame);
        }
        while let Some(front) = self.pending.front() {
            let ready = front.iter().all(|p| p.queries.as_ref().is_none_or(|(_, b)| b.is_available()));
            // Never let more than 4 frames queue up.
            if !ready && self.pending.len() <= 4 {
                break;
            }
            let frame = self.pending.pop_front().unwrap_or_default();
            for p in frame {
                let gpu = p.queries.as_ref().map(|(a, b)| b.result().saturating_sub(a.result()) as f64 * 1e-6);
                self.record(&p.name, p.cpu_ms, gpu);
                if let Some((a, b)) = p.queries {
                    self.free.push(a);
                    self.free.push(b);
                }
            }
        }
    }

    /// The latest known times, in first-seen order.
    pub fn latest(&self) -> &[PassTiming] {
        &self.latest
    }

    /// Median `(cpu_ms, gpu_ms)` over the recent history of `name`.
    pub fn median(&self, name: &str) -> Option<(f64, f64)> {
        let h = self.history.get(name)?;
        Some((median(h.iter().map(|x| x.0)), median(h.iter().map(|x| x.1))))
    }

    /// Forgets the history (for example between benchmark steps).
    pub fn reset(&mut self) {
        self.history.clear();
        self.latest.clear();
    }
}

/// The median of finite values; NaN when there are none.
pub fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
