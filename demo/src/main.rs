//! The glfx showcase demo. `demo --help` lists the options and keys.

mod app;
mod cli;
mod input;
mod renderer;
mod scenes;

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
    if let Err(e) = app::run(&args) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
