//! Contact history: the tangential spring of every contact point, and whether each pair of
//! elements has stayed in touch since it first met.
//!
//! The pair map holds every pair that has ever touched: a pair that separated keeps the
//! separation values of the contact law if it touches again (the paper's reading), so it is not
//! pruned; it is bounded by the pairs that ever touched. The tangential springs are kept for the
//! points in contact at the last step only (two maps swapped each step, no allocation once warm).

use super::law::PairState;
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
    /// The pairs touching at the last step, sorted: the only ones that can still be in touch.
    touching: Vec<(u32, u32)>,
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

    /// Ends a step: `touching` (sorted, deduplicated) are the pairs with a contact point now; new
    /// ones start in touch, and every other known pair has separated. This step's springs become
    /// the history.
    ///
    /// A pair can only be in touch if it touched at the last step (a pair is known once it
    /// touches, and separates for good the first step it does not), so only those are visited,
    /// not every pair that ever touched.
    pub fn end_step(&mut self, touching: &[(u32, u32)]) {
        // Both lists are sorted: one merge finds the pairs that are new (their state is entered)
        // and the ones that no longer touch (separated); a pair in both keeps its state.
        let (mut i, mut j) = (0, 0);
        while i < touching.len() || j < self.touching.len() {
            match (touching.get(i), self.touching.get(j)) {
                (Some(p), Some(q)) if p == q => {
                    i += 1;
                    j += 1;
                }
                (Some(p), Some(q)) if p > q => {
                    if let Some(s) = self.pairs.get_mut(q) {
                        *s = PairState::Separated;
                    }
                    j += 1;
                }
                (Some(p), _) => {
                    self.pairs.entry(*p).or_insert(PairState::InTouch);
                    i += 1;
                }
                (None, Some(q)) => {
                    if let Some(s) = self.pairs.get_mut(q) {
                        *s = PairState::Separated;
                    }
                    j += 1;
                }
                (None, None) => break,
            }
        }
        self.touching.clear();
        self.touching.extend_from_slice(touching);
        std::mem::swap(&mut self.shear, &mut self.next_shear);
        self.next_shear.clear();
    }
}
