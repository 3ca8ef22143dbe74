//! Timer and occlusion queries.

use crate::gl;
use gl::types::{GLenum, GLuint};

use crate::context::Context;

/// What a [`Query`] measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QueryKind {
    /// `GL_TIMESTAMP` via `glQueryCounter` (nanoseconds).
    Timestamp,
    /// `GL_TIME_ELAPSED` between begin and end (nanoseconds); one active at a time.
    TimeElapsed,
    /// `GL_SAMPLES_PASSED`: the number of samples that passed the depth test.
    SamplesPassed,
    /// `GL_ANY_SAMPLES_PASSED_CONSERVATIVE` (core in 4.3).
    AnySamplesPassedConservative,
}

impl QueryKind {
    fn gl(self) -> GLenum {
        match self {
            QueryKind::Timestamp => gl::TIMESTAMP,
            QueryKind::TimeElapsed => gl::TIME_ELAPSED,
            QueryKind::SamplesPassed => gl::SAMPLES_PASSED,
            QueryKind::AnySamplesPassedConservative => gl::ANY_SAMPLES_PASSED_CONSERVATIVE,
        }
    }
}

/// A query object. Deleted on drop.
pub struct Query {
    ctx: Context,
    id: GLuint,
    kind: QueryKind,
    issued: bool,
}

impl Query {
    /// Creates a query object.
    pub fn new(ctx: &Context, kind: QueryKind) -> Query {
        let mut id = 0;
        unsafe { gl::GenQueries(1, &mut id) };
        ctx.track(1);
        Query { ctx: ctx.clone(), id, kind, issued: false }
    }

    /// Starts a `TimeElapsed` or samples query.
    pub fn begin(&mut self) {
        unsafe { gl::BeginQuery(self.kind.gl(), self.id) };
        self.issued = true;
    }

    /// Ends the query started by [`Query::begin`].
    pub fn end(&self) {
        unsafe { gl::EndQuery(self.kind.gl()) };
    }

    /// Records a GPU timestamp (`Timestamp` queries).
    pub fn timestamp(&mut self) {
        unsafe { gl::QueryCounter(self.id, gl::TIMESTAMP) };
        self.issued = true;
    }

    /// True once a result can be read without waiting. A query never issued is not available.
    pub fn is_available(&self) -> bool {
        if !self.issued {
            return false;
        }
        let mut avail = 0;
        unsafe { gl::GetQueryObjectiv(self.id, gl::QUERY_RESULT_AVAILABLE, &mut avail) };
        avail != 0
    }

    /// The result if available, without stalling (GL 4.3 has no `QUERY_RESULT_NO_WAIT`).
    pub fn try_result(&self) -> Option<u64> {
        self.is_available().then(|| self.result())
    }

    /// The result, waiting for the GPU if needed.
    pub fn result(&self) -> u64 {
        let mut v = 0u64;
        unsafe { gl::GetQueryObjectui64v(self.id, gl::QUERY_RESULT, &mut v) };
        v
    }

    /// What this query measures.
    pub fn kind(&self) -> QueryKind {
        self.kind
    }

    /// The GL name.
    pub fn id(&self) -> GLuint {
        self.id
    }
}

impl Drop for Query {
    fn drop(&mut self) {
        unsafe { gl::DeleteQueries(1, &self.id) };
        self.ctx.track(-1);
    }
}
