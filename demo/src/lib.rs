//! The demo's command line as a library, so that the fuzz target and the tests can call the
//! parser (a pure function of the argument list) without a GL context.

pub mod cli;
