//! View-frustum culling of the lit pass: per material group, only the objects whose world
//! bounds reach the camera's clip volume are drawn, as runs of the stored indirect commands
//! (nothing is uploaded). An object wholly to one side of a frustum plane covers no pixel, so
//! the image is the same. When a group's kept objects fall into more than [`MAX_RUNS`] runs,
//! the runs across the smallest gaps are merged (drawing the culled objects between them),
//! which keeps the GL calls per group bounded whatever the object count.

use glam::Mat4;
use glfx_core::Aabb;

use super::draw::{multi_draw, DrawGroup};

/// The most multi-draws one group's kept objects are split into.
pub(crate) const MAX_RUNS: usize = 32;

/// The runs of `true` in `kept` as (first, count).
pub(crate) fn runs(kept: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < kept.len() {
        if !kept[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i < kept.len() && kept[i] {
            i += 1;
        }
        out.push((start, i - start));
    }
    out
}

/// `runs` (sorted, disjoint) with the smallest gaps between them closed until at most `most`
/// remain.
pub(crate) fn merged(runs: Vec<(usize, usize)>, most: usize) -> Vec<(usize, usize)> {
    if runs.len() <= most.max(1) {
        return runs;
    }
    // Gap k lies between runs k and k + 1; close the len - most smallest.
    let gap = |k: usize| runs[k + 1].0 - (runs[k].0 + runs[k].1);
    let mut order: Vec<usize> = (0..runs.len() - 1).collect();
    order.sort_by_key(|&k| (gap(k), k));
    let mut closed = vec![false; runs.len() - 1];
    for &k in &order[..runs.len() - most.max(1)] {
        closed[k] = true;
    }
    let mut out: Vec<(usize, usize)> = vec![runs[0]];
    for k in 0..runs.len() - 1 {
        let next = runs[k + 1];
        let last = out.last_mut().expect("starts with one run");
        if closed[k] {
            last.1 = next.0 + next.1 - last.0;
        } else {
            out.push(next);
        }
    }
    out
}

/// Draws the objects of `group` (bounds by object index in `bounds`) that reach the clip volume
/// of `clip_from_world`, with the bound program, VAO and indirect buffer; returns how many.
pub(crate) fn draw_group_in(group: &DrawGroup, bounds: &[Aabb], clip_from_world: &Mat4) -> usize {
    let objects = &bounds[group.first..group.first + group.count];
    let kept: Vec<bool> = objects.iter().map(|b| !b.outside_clip(clip_from_world, true)).collect();
    let runs = merged(runs(&kept), MAX_RUNS);
    for &(start, count) in &runs {
        multi_draw(group.first + start, count);
    }
    runs.iter().map(|r| r.1).sum()
}

#[cfg(test)]
mod tests {
    use super::runs;

    #[test]
    fn runs_of_kept_objects() {
        assert_eq!(runs(&[true, true, false, true, false, false, true]), vec![(0, 2), (3, 1), (6, 1)]);
        assert_eq!(runs(&[false, false]), vec![]);
        assert_eq!(runs(&[]), vec![]);
    }

    #[test]
    fn the_smallest_gaps_close_first() {
        use super::merged;
        let r = vec![(0, 2), (3, 1), (10, 1), (12, 2)];
        assert_eq!(merged(r.clone(), 4), r);
        assert_eq!(merged(r.clone(), 3), vec![(0, 4), (10, 1), (12, 2)], "gap 1 (ties: the first)");
        assert_eq!(merged(r.clone(), 2), vec![(0, 4), (10, 4)]);
        assert_eq!(merged(r, 1), vec![(0, 14)]);
    }
}
