//! The glfx showcase demo. `glfx --help` lists the options and keys.

mod allocator;
mod app;
mod bench;
mod bench_json;
mod cpu;
mod debug_views;
mod environment;
mod input;
mod presets;
mod renderer;
mod scenes;
mod soak;

use glfx::cli::{self, Mode};

/// Exit code of a usage error: a bad flag, value, path or input file, found before any GL.
const USAGE: i32 = 2;

fn main() {
    default_sigpipe();
    allocator::keep_freed_memory();
    let args = match cli::parse(std::env::args_os().skip(1)) {
        Ok(a) => a,
        Err(e) => usage_error(&e),
    };
    if args.help {
        // A closed stdout (where SIGPIPE does not end the process: Windows) is no error here.
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), "{}", cli::help());
        return;
    }
    if let Err(e) = cli::check_files(&args) {
        usage_error(&e);
    }
    // Every input file is read before the GL context exists.
    if let Err(e) = environment::load(&args) {
        usage_error(&format!("{e:#}"));
    }
    let scene = match scenes::build(&args) {
        Ok(s) => s,
        Err(e) => usage_error(&format!("{e:#}")),
    };
    let result = match args.mode {
        Mode::Run => app::run(&args, scene),
        Mode::Bench => bench::run(&args, scene),
        Mode::Soak => soak::run(&args, scene),
        Mode::Aa => bench::aa::run(&args, scene),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// Writing to a closed pipe (`glfx --help | head -1`, `glfx bench | head`) ends the process
/// quietly, as a C tool's would. Rust ignores SIGPIPE, so `println!` would panic instead.
fn default_sigpipe() {
    #[cfg(unix)]
    {
        extern "C" {
            fn signal(signum: i32, handler: usize) -> usize;
        }
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        // SAFETY: resets one signal's disposition, before any other thread exists.
        unsafe { signal(SIGPIPE, SIG_DFL) };
    }
}

fn usage_error(e: &dyn std::fmt::Display) -> ! {
    eprintln!("error: {e}");
    std::process::exit(USAGE);
}
