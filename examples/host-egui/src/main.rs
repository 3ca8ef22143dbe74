//! host-egui: glfx effects inside an egui paint callback (eframe with the glow backend).
//!
//! Each frame the central panel shows a heading, sliders for exposure and bloom strength, a
//! rectangle that glfx paints through an `egui_glow::CallbackFn` (a lit scene, bloom, tone
//! mapping, drawn into egui's framebuffer within the callback's viewport), and a label that egui
//! paints after the callback. glfx adopts eframe's context with `Context::from_loader`; the
//! state guard hands egui its GL state back, so egui keeps painting.
//!
//! `--frames N --screenshot PATH` captures every frame from the second on, checks that the
//! widgets above and the label below the callback are drawn in each, and saves the last frame;
//! a frame whose widgets are missing fails the run (exit 1).
//!
//! ```sh
//! xvfb-run -a cargo run --release -p host-egui -- --frames 5 --screenshot out.png
//! ```

mod glfx_view;
mod shots;

use std::ffi::CString;
use std::sync::{Arc, Mutex};

use eframe::{egui, egui_glow};
use glfx_gl::{AdoptOptions, Context};

/// Command-line options.
#[derive(Clone)]
struct Args {
    frames: Option<u64>,
    screenshot: Option<std::path::PathBuf>,
    size: [f32; 2],
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args { frames: None, screenshot: None, size: [900.0, 640.0] };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match flag.as_str() {
            "--frames" => a.frames = Some(value("--frames")?.parse().map_err(|e| format!("--frames: {e}"))?),
            "--screenshot" => a.screenshot = Some(value("--screenshot")?.into()),
            "--width" => a.size[0] = value("--width")?.parse().map_err(|e| format!("--width: {e}"))?,
            "--height" => a.size[1] = value("--height")?.parse().map_err(|e| format!("--height: {e}"))?,
            "--help" => {
                println!("host-egui [--frames N] [--screenshot PATH] [--width W] [--height H]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument '{other}' (see --help)")),
        }
    }
    if a.frames == Some(0) || !(64.0..=4096.0).contains(&a.size[0]) || !(64.0..=4096.0).contains(&a.size[1]) {
        return Err("--frames must be at least 1 and the size within 64..=4096".into());
    }
    Ok(a)
}

struct App {
    args: Args,
    frame: u64,
    exposure: f32,
    bloom: f32,
    start: std::time::Instant,
    /// Errors from the paint callback (it cannot return them).
    paint_error: Arc<Mutex<Option<String>>>,
    shots: shots::Shots,
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame += 1;
        let ctx = ui.ctx().clone();
        let mut gl_rect = egui::Rect::NOTHING;
        let mut label_rect = egui::Rect::NOTHING;
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("glfx effects in an egui paint callback");
            ui.add(egui::Slider::new(&mut self.exposure, 0.1..=10.0).logarithmic(true).text("exposure"));
            ui.add(egui::Slider::new(&mut self.bloom, 0.0..=1.0).text("bloom strength"));
            let size = ui.available_size() - egui::vec2(0.0, 28.0);
            let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
            gl_rect = rect;
            let (exposure, bloom, t) = (self.exposure, self.bloom, self.start.elapsed().as_secs_f32());
            let errors = self.paint_error.clone();
            // Captures only `Copy` values and an `Arc`: Send + Sync. GL objects stay thread-local.
            let cb = egui_glow::CallbackFn::new(move |_info, _painter| {
                if let Err(e) = glfx_view::paint(exposure, bloom, t) {
                    *errors.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                }
            });
            ui.painter().add(egui::PaintCallback { rect, callback: Arc::new(cb) });
            label_rect = ui.label(format!("frame {}: egui paints this label after glfx", self.frame)).rect;
        });
        if let Some(e) = self.paint_error.lock().unwrap_or_else(|p| p.into_inner()).take() {
            eprintln!("host-egui: glfx paint failed: {e}");
            std::process::exit(1);
        }
        let layout = shots::Layout { gl: gl_rect, label: label_rect, pixels_per_point: ctx.pixels_per_point() };
        if self.shots.step(&ctx, &self.args, self.frame, layout) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ctx.request_repaint();
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        glfx_view::shutdown();
    }
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("host-egui: {e}");
            std::process::exit(2);
        }
    };
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size(args.size).with_title("host-egui (glfx)"),
        renderer: eframe::Renderer::Glow,
        ..Default::default()
    };
    options.glow_options.vsync = false;
    let result = eframe::run_native(
        "host-egui",
        options,
        Box::new(move |cc| {
            let gpa = cc.get_proc_address.clone().ok_or("eframe's glow renderer gave no get_proc_address")?;
            let loader = |s: &str| CString::new(s).map_or(std::ptr::null(), |c| gpa(&c));
            let ctx = unsafe { Context::from_loader(loader, AdoptOptions::default()) }?;
            eprintln!("host-egui: adopted {} ({})", ctx.info().version, ctx.info().renderer);
            glfx_view::init(ctx)?;
            let shots = shots::Shots::new(args.screenshot.clone());
            let app = App {
                args,
                frame: 0,
                exposure: 1.0,
                bloom: 0.3,
                start: std::time::Instant::now(),
                paint_error: Arc::default(),
                shots,
            };
            Ok(Box::new(app))
        }),
    );
    if let Err(e) = result {
        eprintln!("host-egui: {e}");
        std::process::exit(1);
    }
}
