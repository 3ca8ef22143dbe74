//! The demo's command-line parser (a pure function of the argument list): the bytes split at
//! NUL are the arguments, non-UTF-8 included. Every accepted value must be in range.
#![no_main]

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;

use glfx::cli::{self, Gamma, GAMMA_RANGE, MAX_SIZE};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let argv: Vec<OsString> = data.split(|&b| b == 0).map(|a| OsString::from_vec(a.to_vec())).collect();
    let Ok(a) = cli::parse(argv) else {
        return;
    };
    assert!((1..=MAX_SIZE).contains(&a.width) && (1..=MAX_SIZE).contains(&a.height));
    assert!(a.tick_rate.is_finite() && a.tick_rate > 0.0);
    assert!(a.exposure.is_finite() && a.exposure > 0.0);
    if let Gamma::Power(g) = a.gamma {
        assert!(GAMMA_RANGE.contains(&g));
    }
    assert!(a.camera.is_none_or(|c| c.iter().all(|v| v.is_finite())));
    assert!(a.frames.is_none_or(|n| n > 0));
    let _ = cli::help();
});
