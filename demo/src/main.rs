//! The glfx showcase demo. `demo --help` lists the options and keys.

mod app;
mod bench;
mod cli;
mod debug_views;
mod input;
mod presets;
mod renderer;
mod scenes;
mod sky;

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match cli::parse(&argv) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    if args.help {
        println!("{}", cli::HELP);
        return;
    }
    let result = if args.bench { bench::run(&args) } else { app::run(&args) };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
