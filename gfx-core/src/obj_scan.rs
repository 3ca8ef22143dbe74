//! A light line scanner that finds the first bad statement of an OBJ file.
//!
//! `tobj` reports *what* failed but not *where*; after it fails, this scan
//! re-reads the text to find the first `v`/`vt`/`vn`/`f`/`l`/`usemtl` line
//! whose numbers do not parse or whose face indices are out of range.

/// Counts of the vertex attributes declared so far.
#[derive(Default)]
struct Counts {
    v: i64,
    vt: i64,
    vn: i64,
}

fn floats_ok(words: &[&str], min: usize, max: usize) -> bool {
    (min..=max).contains(&words.len()) && words.iter().all(|w| w.parse::<f32>().is_ok())
}

/// Whether a 1-based (or negative, relative) OBJ index refers to one of `count` items.
fn index_ok(text: &str, count: i64) -> bool {
    match text.parse::<i64>() {
        Ok(i) if i > 0 => i <= count,
        Ok(i) if i < 0 => count + i >= 0,
        _ => false,
    }
}

/// Checks one face vertex `v`, `v/vt`, `v//vn` or `v/vt/vn`.
fn face_vertex_ok(token: &str, c: &Counts) -> Result<(), String> {
    let parts: Vec<&str> = token.split('/').collect();
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(format!("malformed face vertex '{token}'"));
    }
    let limits = [("vertex", c.v), ("texcoord", c.vt), ("normal", c.vn)];
    for (k, part) in parts.iter().enumerate() {
        if k > 0 && part.is_empty() {
            continue;
        }
        let (what, count) = limits[k];
        if !index_ok(part, count) {
            return Err(format!("face {what} index '{part}' in '{token}' is invalid or out of range (have {count})"));
        }
    }
    Ok(())
}

fn check_line(keyword: &str, args: &[&str], c: &mut Counts) -> Result<(), String> {
    match keyword {
        "v" => {
            c.v += 1;
            // Positions may carry a w or an RGB vertex colour.
            floats_ok(args, 3, 7).then_some(()).ok_or_else(|| format!("bad vertex position '{}'", args.join(" ")))
        }
        "vt" => {
            c.vt += 1;
            floats_ok(args, 1, 3).then_some(()).ok_or_else(|| format!("bad texture coordinate '{}'", args.join(" ")))
        }
        "vn" => {
            c.vn += 1;
            floats_ok(args, 3, 3).then_some(()).ok_or_else(|| format!("bad normal '{}'", args.join(" ")))
        }
        "f" | "l" => {
            let min = if keyword == "f" { 3 } else { 2 };
            if args.len() < min {
                return Err(format!("'{keyword}' needs at least {min} vertices, got {}", args.len()));
            }
            args.iter().try_for_each(|t| face_vertex_ok(t, c))
        }
        "usemtl" | "mtllib" | "o" | "g" if args.is_empty() => Err(format!("'{keyword}' without a name")),
        _ => Ok(()),
    }
}

/// Returns the 1-based line number and a description of the first bad line.
pub(crate) fn find_bad_line(text: &str) -> Option<(usize, String)> {
    let mut counts = Counts::default();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let args: Vec<&str> = words.collect();
        if let Err(message) = check_line(keyword, &args, &mut counts) {
            return Some((i + 1, message));
        }
    }
    None
}

/// The first MTL line that would make `tobj` panic instead of failing: a colour statement
/// (`Ka`, `Kd`, `Ks`, `Ke`) with fewer than three values. tobj 4.0.5 `unwrap`s the
/// conversion of what it read to `[f32; 3]` (src/lib.rs:783, `parse_float3`).
pub(crate) fn find_bad_mtl_line(text: &str) -> Option<(usize, String)> {
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if let Some(k @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
            let n = words.count();
            if n < 3 {
                return Some((i + 1, format!("'{k}' needs 3 values, got {n}")));
            }
        }
    }
    None
}
