//! Contact history: the tangential spring of every contact point, and whether each pair of
//! elements has stayed in touch since it first met.
//!
//! The pair map holds every pair that has ever touched: a pair that separated keeps the
//! separation values of the contact law if it touches again (the paper's reading), so it is not
//! pruned; it is bounded by the pairs that ever touched. The tangential springs are kept for the
//! points in contact at the last step only (two maps swapped each step, no allocation once warm).

use super::law::PairState;
use crate::math::Real;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A fast, deterministic hasher for small integer keys (the Fx multiply-rotate hash). Contact
/// history is looked up for every contact point every step; SipHash cost more than the geometry.
#[derive(Clone, Copy, Debug, Default)]
pub struct FxHasher(u64);

impl Hasher for FxHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

/// A hash map with [`FxHasher`].
pub type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// Key of a contact point's tangential spring: (element a, point of a, body b).
pub type PointKey = (u32, u32, u32);

/// Tangential springs and pair states.
#[derive(Clone, Debug, Default)]
pub struct ContactHistory {
    /// Tangential force of each point in contact at the last step, N/m.
    shear: FxMap<PointKey, f64>,
    /// The same for the step being evaluated.
    next_shear: FxMap<PointKey, f64>,
    /// State of every pair `(i, j)`, `i < j`, that has ever touched.
    pairs: FxMap<(u32, u32), PairState>,
    /// The pairs that can still be in touch, sorted, with the time each last touched: the pairs
    /// touching at the last step, and those out of touch for less than the hold time.
    live: Vec<((u32, u32), Real)>,
    /// The same, built by this step.
    next_live: Vec<((u32, u32), Real)>,
    /// Pairs that have separated so far.
    separations: u64,
    /// Times a separated pair touched again.
    retouches: u64,
}

/// How the pairs in contact stand: what [`ContactHistory::counts`] returns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PairCounts {
    /// Pairs touching at the last step that have stayed in touch.
    pub touching_in_touch: usize,
    /// Pairs touching at the last step that had separated before.
    pub touching_separated: usize,
    /// Pairs out of touch but within the hold time (still in touch).
    pub holding: usize,
    /// Pairs that have separated so far.
    pub separations: u64,
    /// Times a separated pair touched again.
    pub retouches: u64,
}

impl ContactHistory {
    /// Tangential force of point `key` at the last step (0 for a new point), N/m.
    #[inline]
    pub fn shear(&self, key: &PointKey) -> f64 {
        self.shear.get(key).copied().unwrap_or(0.0)
    }

    /// Records the tangential force of point `key` for this step.
    #[inline]
    pub fn record_shear(&mut self, key: PointKey, force: f64) {
        self.next_shear.insert(key, force);
    }

    /// State of the pair `(i, j)`, `i < j`: in touch if it never touched before.
    #[inline]
    pub fn pair(&self, pair: &(u32, u32)) -> PairState {
        self.pairs.get(pair).copied().unwrap_or(PairState::InTouch)
    }

    /// State of the pair `(i, j)`, `i < j`, if it has ever touched.
    pub fn pair_state(&self, pair: &(u32, u32)) -> Option<PairState> {
        self.pairs.get(pair).copied()
    }

    /// Ends a step at time `now` (s): `touching` (sorted, deduplicated) are the pairs with a
    /// contact point now; new ones start in touch, and a known pair that has not touched for
    /// `hold` seconds or more has separated (with `hold = 0`, the first step it does not touch).
    /// This step's springs become the history.
    ///
    /// A pair can only be in touch if it is live (it touched within the hold: a pair is known
    /// once it touches, and separates for good once the hold has passed), so only those are
    /// visited, not every pair that ever touched.
    pub fn end_step(&mut self, touching: &[(u32, u32)], now: Real, hold: Real) {
        // Both lists are sorted: one merge finds the pairs that are new (their state is entered)
        // and the live ones that do not touch now (separated once the hold has passed); a pair
        // in both keeps its state.
        let mut next = std::mem::take(&mut self.next_live);
        next.clear();
        let (mut i, mut j) = (0, 0);
        loop {
            match (touching.get(i), self.live.get(j)) {
                (Some(p), Some((q, _))) if p == q => {
                    next.push((*p, now));
                    i += 1;
                    j += 1;
                }
                (Some(p), Some(&(q, last))) if *p > q => {
                    self.lapse(q, last, now, hold, &mut next);
                    j += 1;
                }
                (Some(p), _) => {
                    let state = self.pairs.entry(*p).or_insert(PairState::InTouch);
                    if *state == PairState::Separated {
                        self.retouches += 1;
                    }
                    next.push((*p, now));
                    i += 1;
                }
                (None, Some(&(q, last))) => {
                    self.lapse(q, last, now, hold, &mut next);
                    j += 1;
                }
                (None, None) => break,
            }
        }
        self.next_live = std::mem::replace(&mut self.live, next);
        std::mem::swap(&mut self.shear, &mut self.next_shear);
        self.next_shear.clear();
    }

    /// A live pair `q` that did not touch this step: separated if it last touched `hold` or
    /// more ago, else kept live.
    fn lapse(
        &mut self,
        q: (u32, u32),
        last: Real,
        now: Real,
        hold: Real,
        next: &mut Vec<((u32, u32), Real)>,
    ) {
        if now - last >= hold {
            if let Some(s) = self.pairs.get_mut(&q)
                && *s == PairState::InTouch
            {
                *s = PairState::Separated;
                self.separations += 1;
            }
        } else {
            next.push((q, last));
        }
    }

    /// How the live pairs stand after the step that ended at `now`.
    pub fn counts(&self, now: Real) -> PairCounts {
        let mut c = PairCounts {
            separations: self.separations,
            retouches: self.retouches,
            ..PairCounts::default()
        };
        for (p, last) in &self.live {
            if *last < now {
                c.holding += 1;
            } else if self.pair(p) == PairState::Separated {
                c.touching_separated += 1;
            } else {
                c.touching_in_touch += 1;
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The separation rule, step by step at Δt = 2⁻¹⁰ s (binary fractions, so the times are
    /// exact). Claims: with no hold (the default) a pair separates the first step it has no
    /// contact point, and touching again does not bring its in-touch values back (one re-touch
    /// counted); with a hold of 8 Δt a pair apart for five steps is still in touch when it
    /// touches again, and one apart for longer is holding through its seventh step apart and
    /// separated at its eighth, when the time apart reaches the hold.
    #[test]
    fn a_pair_separates_once_it_has_been_apart_for_the_hold() {
        let dt = 1.0 / 1024.0;
        let pair = [(0, 1)];
        let run = |hold: Real, pattern: &[bool]| {
            let mut h = ContactHistory::default();
            let mut states = Vec::new();
            for (k, &touch) in pattern.iter().enumerate() {
                let now = (k + 1) as Real * dt;
                h.end_step(if touch { &pair } else { &[] }, now, hold);
                states.push(h.pair(&(0, 1)));
            }
            (states, h.counts(pattern.len() as Real * dt))
        };
        // No hold: apart for one step is separated for good.
        let (s, c) = run(0.0, &[true, false, true, true]);
        assert_eq!(s[0], PairState::InTouch);
        assert!(s[1..].iter().all(|s| *s == PairState::Separated), "{s:?}");
        assert_eq!(
            (c.separations, c.retouches, c.touching_separated),
            (1, 1, 1)
        );
        // A hold of 8 steps: five steps apart, then in touch again.
        let hold = 8.0 * dt;
        let mut five = vec![true];
        five.extend([false; 5]);
        five.push(true);
        let (s, c) = run(hold, &five);
        assert!(s.iter().all(|s| *s == PairState::InTouch), "{s:?}");
        assert_eq!((c.separations, c.retouches, c.touching_in_touch), (0, 0, 1));
        // Apart for longer: holding through the seventh step apart, separated at the eighth.
        let mut long = vec![true];
        long.extend([false; 10]);
        let (s, c) = run(hold, &long);
        assert!(s[..8].iter().all(|s| *s == PairState::InTouch), "{s:?}");
        assert!(s[8..].iter().all(|s| *s == PairState::Separated), "{s:?}");
        assert_eq!((c.separations, c.holding), (1, 0));
        let (_, c) = run(hold, &long[..8]);
        assert_eq!((c.separations, c.holding), (0, 1));
    }
}
