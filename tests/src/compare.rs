//! Image comparison with explicit tolerances, as in Filament's renderdiff: a pixel fails when
//! any channel differs by more than `max_abs`; the image fails when more than
//! `max_fail_fraction` of its pixels fail. On failure `NAME-actual.png` and `NAME-diff.png` are
//! written to `target/test-output/` and their paths printed.

use std::path::PathBuf;

/// Explicit tolerances.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Largest allowed absolute difference per channel (for 8-bit images, e.g. 5/255).
    pub max_abs: f32,
    /// Largest allowed fraction of failing pixels (0.001 = 0.1%).
    pub max_fail_fraction: f64,
}

impl Tolerance {
    /// Filament's renderdiff default: 5/255 per channel, 0.1% of pixels.
    pub const FILAMENT: Tolerance = Tolerance { max_abs: 5.0 / 255.0, max_fail_fraction: 0.001 };

    /// Every pixel within `max_abs`.
    pub const fn all_within(max_abs: f32) -> Tolerance {
        Tolerance { max_abs, max_fail_fraction: 0.0 }
    }
}

/// What a comparison found.
#[derive(Clone, Debug)]
pub struct Report {
    /// Largest channel difference over the image.
    pub max_diff: f32,
    /// Pixels over `max_abs`.
    pub failing: usize,
    /// Total pixels.
    pub pixels: usize,
    /// Where the failure images were written (empty when it passed).
    pub written: Vec<PathBuf>,
}

/// Compares two RGBA float images (`w*h*4` values, bottom row first, as GL reads them). NaN in
/// either image always fails. Returns `Err` with a readable message after writing the images.
pub fn compare(name: &str, actual: &[f32], expected: &[f32], w: u32, h: u32, tol: Tolerance) -> Result<Report, String> {
    assert_eq!(actual.len(), (w * h * 4) as usize, "{name}: actual has the wrong size");
    assert_eq!(expected.len(), actual.len(), "{name}: expected has the wrong size");
    let mut max_diff = 0f32;
    let mut failing = 0;
    let mut worst = (0, 0);
    let mut diff_img = vec![0u8; (w * h * 4) as usize];
    for i in 0..(w * h) as usize {
        let mut d = 0f32;
        for c in 0..4 {
            let (a, e) = (actual[i * 4 + c], expected[i * 4 + c]);
            let dc = if a.is_nan() || e.is_nan() { f32::INFINITY } else { (a - e).abs() };
            d = d.max(dc);
        }
        if d > tol.max_abs {
            failing += 1;
            diff_img[i * 4] = 255;
        } else {
            diff_img[i * 4 + 1] = ((d / tol.max_abs.max(1e-9)) * 128.0) as u8;
        }
        diff_img[i * 4 + 3] = 255;
        if d > max_diff {
            max_diff = d;
            worst = (i as u32 % w, i as u32 / w);
        }
    }
    let pixels = (w * h) as usize;
    let mut report = Report { max_diff, failing, pixels, written: Vec::new() };
    if failing as f64 <= tol.max_fail_fraction * pixels as f64 {
        return Ok(report);
    }
    let dir = crate::output_dir();
    let actual_path = dir.join(format!("{name}-actual.png"));
    let diff_path = dir.join(format!("{name}-diff.png"));
    save_png(&actual_path, &to_rgba8(actual), w, h);
    save_png(&diff_path, &diff_img, w, h);
    report.written = vec![actual_path.clone(), diff_path.clone()];
    let (x, y) = worst;
    let i = ((y * w + x) * 4) as usize;
    Err(format!(
        "{name}: {failing}/{pixels} pixels ({:.3}%) differ by more than {} (allowed {:.3}%); max diff {max_diff} at ({x},{y}): actual {:?} expected {:?}\n  wrote {}\n  wrote {}",
        100.0 * failing as f64 / pixels as f64,
        tol.max_abs,
        100.0 * tol.max_fail_fraction,
        &actual[i..i + 4],
        &expected[i..i + 4],
        actual_path.display(),
        diff_path.display()
    ))
}

/// [`compare`] that panics on failure and returns the report otherwise.
pub fn assert_close(name: &str, actual: &[f32], expected: &[f32], w: u32, h: u32, tol: Tolerance) -> Report {
    compare(name, actual, expected, w, h, tol).unwrap_or_else(|e| panic!("{e}"))
}

/// Clamps floats to bytes (no encode) for viewing.
pub fn to_rgba8(px: &[f32]) -> Vec<u8> {
    px.iter().map(|v| if v.is_nan() { 255 } else { (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8 }).collect()
}

/// Writes RGBA8 pixels stored bottom row first as a PNG (top row first).
pub fn save_png(path: &std::path::Path, rgba: &[u8], w: u32, h: u32) {
    let row = (w * 4) as usize;
    let flipped: Vec<u8> = rgba.chunks_exact(row).rev().flatten().copied().collect();
    if let Err(e) = image::save_buffer(path, &flipped, w, h, image::ExtendedColorType::Rgba8) {
        eprintln!("could not write {}: {e}", path.display());
    }
}

/// What the `GLFX_UPDATE_GOLDEN` value asks for: `Ok(true)` (bless: rewrite the golden) only
/// for `1`; unset, empty or `0` compare with the committed golden (`Ok(false)`); any other
/// value is an error, so that `GLFX_UPDATE_GOLDEN=0` or a typo never rewrites a golden.
pub fn update_golden_requested(value: Option<&std::ffi::OsStr>) -> Result<bool, String> {
    match value.map(|v| v.to_str()) {
        None => Ok(false),
        Some(Some("" | "0")) => Ok(false),
        Some(Some("1")) => Ok(true),
        Some(other) => Err(format!(
            "GLFX_UPDATE_GOLDEN={}: use 1 to rewrite the golden images, or 0 / unset to compare with them",
            other.unwrap_or("<not UTF-8>")
        )),
    }
}

/// Reads `path` as RGBA8 and flips it to GL's row order (bottom row first), as 0..1 floats.
fn read_golden(path: &std::path::Path, name: &str, w: u32, h: u32) -> Result<Vec<f32>, String> {
    let golden = image::open(path)
        .map_err(|e| {
            format!("{name}: cannot read golden {}: {e}\n  create it with GLFX_UPDATE_GOLDEN=1", path.display())
        })?
        .to_rgba8();
    if (golden.width(), golden.height()) != (w, h) {
        return Err(format!(
            "{name}: golden {} is {}x{}, the image {w}x{h}",
            path.display(),
            golden.width(),
            golden.height()
        ));
    }
    // The golden is stored top row first.
    let row = (w * 4) as usize;
    Ok(golden.as_raw().chunks_exact(row).rev().flatten().map(|&b| b as f32 / 255.0).collect())
}

/// Compares RGBA8 pixels (bottom row first, as GL reads them) with the golden image
/// `tests/golden/NAME.png` under `tol` (`max_abs` in 0..1 units, e.g. 5/255). With
/// `GLFX_UPDATE_GOLDEN=1` the golden is rewritten instead, and the returned report (and the
/// printed line) compares the new image with the previous golden, not with itself; any value
/// other than `1`, `0` or empty panics (see [`update_golden_requested`]). A missing golden is
/// a failure that says how to create it.
pub fn assert_golden(name: &str, rgba8: &[u8], w: u32, h: u32, tol: Tolerance) -> Report {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("golden").join(format!("{name}.png"));
    let bless =
        update_golden_requested(std::env::var_os("GLFX_UPDATE_GOLDEN").as_deref()).unwrap_or_else(|e| panic!("{e}"));
    let actual: Vec<f32> = rgba8.iter().map(|&b| b as f32 / 255.0).collect();
    if bless {
        let previous = read_golden(&path, name, w, h);
        save_png(&path, rgba8, w, h);
        eprintln!("updated golden {}", path.display());
        let Ok(expected) = previous else {
            eprintln!("{name}: there was no previous golden of this size to compare with");
            return Report { max_diff: 0.0, failing: 0, pixels: (w * h) as usize, written: vec![path] };
        };
        // Reported, never failed: blessing is the decision to accept the change.
        let all = Tolerance { max_fail_fraction: 1.0, ..tol };
        let mut report = compare(name, &actual, &expected, w, h, all).expect("a fail fraction of 1 always passes");
        eprintln!(
            "{name}: the new golden differs from the previous one by up to {} ({} pixels over {})",
            report.max_diff, report.failing, tol.max_abs
        );
        report.written = vec![path];
        return report;
    }
    let expected = read_golden(&path, name, w, h).unwrap_or_else(|e| panic!("{e}"));
    assert_close(name, &actual, &expected, w, h, tol)
}

#[cfg(test)]
mod tests {
    use super::update_golden_requested;
    use std::ffi::OsStr;

    #[test]
    fn only_1_blesses_the_golden() {
        assert_eq!(update_golden_requested(None), Ok(false));
        assert_eq!(update_golden_requested(Some(OsStr::new(""))), Ok(false));
        assert_eq!(update_golden_requested(Some(OsStr::new("0"))), Ok(false));
        assert_eq!(update_golden_requested(Some(OsStr::new("1"))), Ok(true));
        for bad in ["true", "yes", "2", " 1", "false"] {
            assert!(update_golden_requested(Some(OsStr::new(bad))).is_err(), "{bad}");
        }
    }
}
