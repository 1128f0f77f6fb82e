//! Broad phase: sort-and-sweep over skin-grown bounding boxes, with a Verlet criterion.

use crate::element::Elements;
use crate::geometry::Aabb;
use crate::math::{Mat2, Real, Vec2};
use crate::parallel::{RUN, min_len};
use rayon::prelude::*;

/// Candidate pairs and the state they were built from.
#[derive(Clone, Debug, Default)]
pub struct BroadPhase {
    /// Verlet skin, m.
    pub skin: Real,
    /// Candidate element pairs `(i, j)`, `i < j`, sorted.
    pub pairs: Vec<(u32, u32)>,
    /// Elements whose grown box overlaps the indenter's grown box.
    pub near_indenter: Vec<u32>,
    /// Number of rebuilds so far.
    pub rebuilds: u64,
    /// Wall time spent in rebuilds.
    pub rebuild_time: std::time::Duration,
    c0: Vec<Vec2>,
    f0: Vec<Mat2>,
    radius: Vec<Real>,
    indenter0: Real,
    dirty: bool,
}

impl BroadPhase {
    /// A broad phase with the given skin (m); the first call to [`BroadPhase::rebuild`] builds it.
    pub fn new(skin: Real) -> Self {
        Self {
            skin,
            dirty: true,
            ..Self::default()
        }
    }

    /// Forces a rebuild at the next update (bonds broke, elements were added).
    pub fn invalidate(&mut self) {
        self.dirty = true;
    }

    /// True if some element's vertices may have moved more than half the skin since the last build:
    /// `|Δc| + ‖ΔF‖_F R` bounds the displacement of every vertex (R the largest vertex distance from
    /// the reference centroid).
    pub fn needs_rebuild(&self, el: &Elements, indenter_bottom: Option<Real>) -> bool {
        if self.dirty || self.c0.len() != el.len() {
            return true;
        }
        let half = 0.5 * self.skin;
        if let Some(y) = indenter_bottom
            && (y - self.indenter0).abs() > half
        {
            return true;
        }
        // In parallel runs (the answer is the same whichever run finds a mover first).
        (0..el.len().div_ceil(RUN))
            .into_par_iter()
            .with_min_len(min_len())
            .any(|run| {
                (run * RUN..((run + 1) * RUN).min(el.len())).any(|i| {
                    (el.c[i] - self.c0[i]).norm() + (el.f[i] - self.f0[i]).norm() * self.radius[i]
                        > half
                })
            })
    }

    /// Rebuilds the candidate lists. `excluded(i, j)` drops pairs that must not interact (bonded);
    /// `indenter` is the indenter's current box, if any.
    pub fn rebuild(
        &mut self,
        el: &Elements,
        excluded: impl Fn(u32, u32) -> bool,
        indenter: Option<Aabb>,
    ) {
        let start = std::time::Instant::now();
        let n = el.len();
        let half = 0.5 * self.skin;
        let boxes: Vec<Aabb> = (0..n)
            .map(|i| crate::geometry::aabb(&el.current_polygon(i)).expanded(half))
            .collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.sort_by(|&a, &b| {
            boxes[a as usize]
                .min
                .x
                .total_cmp(&boxes[b as usize].min.x)
                .then(a.cmp(&b))
        });
        self.pairs.clear();
        for (k, &a) in order.iter().enumerate() {
            let ba = boxes[a as usize];
            for &b in &order[k + 1..] {
                let bb = boxes[b as usize];
                if bb.min.x > ba.max.x {
                    break;
                }
                if bb.min.y <= ba.max.y && ba.min.y <= bb.max.y {
                    let (i, j) = if a < b { (a, b) } else { (b, a) };
                    if !excluded(i, j) {
                        self.pairs.push((i, j));
                    }
                }
            }
        }
        self.pairs.sort_unstable();
        self.near_indenter.clear();
        if let Some(ind) = indenter {
            let ind = ind.expanded(half);
            self.near_indenter
                .extend((0..n as u32).filter(|&i| boxes[i as usize].intersects(&ind)));
            self.indenter0 = ind.min.y + half;
        }
        self.c0 = el.c.clone();
        self.f0 = el.f.clone();
        self.radius = (0..n)
            .map(|i| {
                let xc = el.ref_centroid[i];
                el.ref_polygon(i)
                    .iter()
                    .map(|x| (x - xc).norm())
                    .fold(0.0, Real::max)
            })
            .collect();
        self.rebuilds += 1;
        self.dirty = false;
        self.rebuild_time += start.elapsed();
    }
}
