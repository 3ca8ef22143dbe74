//! Screenshots of every frame and the check that egui's widgets survived glfx's pass in each.
//!
//! A screenshot requested in frame `f` is taken while frame `f + 1` is painted (after egui
//! painted, before the swap), so requests in frames `1..N` capture frames `2..=N`.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use eframe::egui;

use crate::Args;

/// Where the callback and the label after it were laid out this frame.
#[derive(Clone, Copy)]
pub struct Layout {
    pub gl: egui::Rect,
    pub label: egui::Rect,
    pub pixels_per_point: f32,
}

type Captured = Arc<Mutex<Vec<Arc<egui::ColorImage>>>>;

pub struct Shots {
    path: Option<PathBuf>,
    captured: Captured,
    layout: Option<Layout>,
    done: bool,
}

fn luma(c: egui::Color32) -> u32 {
    (c.r() as u32 * 3 + c.g() as u32 * 6 + c.b() as u32) / 10
}

/// Pixels brighter than `min` inside `rect` (in points).
fn bright(img: &egui::ColorImage, rect: egui::Rect, ppp: f32, min: u32) -> usize {
    let [w, h] = img.size;
    let (x0, y0) = ((rect.min.x * ppp).max(0.0) as usize, (rect.min.y * ppp).max(0.0) as usize);
    let (x1, y1) = (((rect.max.x * ppp) as usize).min(w), ((rect.max.y * ppp) as usize).min(h));
    (y0..y1).flat_map(|y| (x0..x1).map(move |x| (x, y))).filter(|&(x, y)| luma(img.pixels[y * w + x]) > min).count()
}

/// What is wrong with one captured frame, if anything.
fn check(img: &egui::ColorImage, l: Layout) -> Option<String> {
    let ppp = l.pixels_per_point;
    let widgets = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(l.gl.max.x, l.gl.min.y));
    let (text, label) = (bright(img, widgets, ppp, 120), bright(img, l.label, ppp, 120));
    let gl_lit = bright(img, l.gl, ppp, 60);
    let gl_area = (l.gl.width() * l.gl.height() * ppp * ppp) as usize;
    if text < 300 {
        return Some(format!("the heading and sliders are gone ({text} bright pixels)"));
    }
    if label < 30 {
        return Some(format!("the label after the callback is gone ({label} bright pixels)"));
    }
    if gl_lit < gl_area / 50 {
        return Some(format!("glfx drew nothing visible ({gl_lit} of {gl_area} pixels lit)"));
    }
    None
}

impl Shots {
    pub fn new(path: Option<PathBuf>) -> Shots {
        Shots { path, captured: Arc::default(), layout: None, done: false }
    }

    /// Requests this frame's screenshot and checks the ones that landed; true when it is time to
    /// close. Exits with status 1 when a frame's widgets are missing.
    pub fn step(&mut self, ctx: &egui::Context, args: &Args, frame: u64, layout: Layout) -> bool {
        let Some(n) = args.frames else { return false };
        if self.done {
            return true;
        }
        if self.path.is_none() {
            return frame >= n;
        }
        let frames = self.captured.lock().unwrap_or_else(|p| p.into_inner()).clone();
        if let Some(prev) = self.layout {
            for (i, img) in frames.iter().enumerate() {
                if let Some(problem) = check(img, prev) {
                    eprintln!("host-egui: frame {}: {problem}", i + 2);
                    std::process::exit(1);
                }
            }
        }
        self.layout = Some(layout);
        if frames.len() as u64 >= n.saturating_sub(1) && frame > 1 {
            self.save(frames.last().map(|f| f.as_ref()), n);
            self.done = true;
            return true;
        }
        if frame < n {
            let sink = self.captured.clone();
            ctx.request_screenshot(move |img| sink.lock().unwrap_or_else(|p| p.into_inner()).push(img));
        } else if frame > n + 10 {
            eprintln!("host-egui: screenshots did not arrive ({} of {})", frames.len(), n - 1);
            std::process::exit(1);
        }
        false
    }

    fn save(&self, last: Option<&egui::ColorImage>, n: u64) {
        let (Some(path), Some(img)) = (&self.path, last) else { return };
        let rgb: Vec<u8> = img.pixels.iter().flat_map(|c| [c.r(), c.g(), c.b()]).collect();
        let [w, h] = img.size;
        match image::save_buffer(path, &rgb, w as u32, h as u32, image::ExtendedColorType::Rgb8) {
            Ok(()) => eprintln!("host-egui: checked frames 2..={n}; wrote {}", path.display()),
            Err(e) => {
                eprintln!("host-egui: writing {}: {e}", path.display());
                std::process::exit(1);
            }
        }
    }
}
