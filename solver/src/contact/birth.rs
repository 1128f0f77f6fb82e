//! Contact energy that is continuous in time: a pair that starts to touch starts at zero energy,
//! whatever its overlap, and a split hands each pair of its parent the energy it had.
//!
//! A pair born overlapping — two elements whose bond just broke, a newly free element against its
//! diagonal neighbour, a split child against its neighbour — overlaps by the bond-sized amounts
//! that intact ice carries. The potential `U` of that overlap would appear as energy from nowhere
//! (`K_n / p_b` times the bond's energy) and push the pieces apart. So each pair born of a
//! topology change (a pair that did not touch at the last evaluation and has an element that a
//! break or a split just changed) stores
//!
//! `E = (√U − √U₀)²` for `U > U₀`, and 0 otherwise,
//!
//! with `U₀` its potential at birth; every other pair has `U₀ = 0`, the plain potential. For a
//! face pressed flat (`U = ½ k d²`) this is `½ k (d − d₀)²`: the contact starts at its birth depth
//! with its full stiffness, and for any `U` quadratic in the placement the stiffness stays below
//! the plain potential's, so the stable step is unchanged. The force is `(1 − √(U₀/U)) ∇U`, the
//! gradient of `E`, so energy is conserved. While `U ≤ U₀` the offset follows `U` down
//! (`U₀ ← U`, where `E` and its derivative in `U₀` are both zero, so nothing is created), and a
//! pair that separates forgets it: fragments that part and meet again meet as the plain
//! potential.
//!
//! (Offsetting every pair at its first touch was tried first: a corner sliding onto a new element
//! is born with a small contact length L₀ but its full depth, and as `U` grows linearly with the
//! length, `(√U − √U₀)²` has a stiffness `∝ 1/L₀` along the slide; the vertex-crossing test then
//! drifted 13% and the stiff impact diverged.)
//!
//! A split changes the shapes, hence `U`, of every pair of its parent. Each pair that touched at
//! the last evaluation is measured at the current placement just before the split (`E`) and
//! again after it, as the pairs of the two children with the partner (or the partner's children)
//! (`U_k`). The parent pair's energy is shared in proportion, `E_k = E U_k / ΣU`, each child pair
//! taking the offset with that energy, `√U₀ = √U_k − √E_k`, so the contact energy and its
//! direction of push are continuous through the split. If `ΣU < E` the children take the plain
//! potential and `E − ΣU` is released, booked as fracture energy (the tangential springs keep
//! their forces, see [`super::Contacts::before_splits`]).

use super::law::PairState;
use crate::math::Real;

/// What a pair carries from one evaluation to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record<K> {
    /// The pair.
    pub key: K,
    /// Its birth offset `U₀`, J/m.
    pub u0: Real,
    /// The forces of its two tangential springs, N/m (0 for a spring not loaded).
    pub shear: [Real; 2],
    /// Its state, if known here (else the contact history has it).
    pub state: Option<PairState>,
}

/// The records of the pairs of one kind (element pairs, or elements against the indenter),
/// keyed by `K` and visited in increasing key order each evaluation: offsets `U₀`, tangential
/// springs and pair states of the pairs touching at the last evaluation, found by one merge
/// instead of a hash lookup per pair.
#[derive(Clone, Debug, Default)]
pub struct Births<K> {
    /// Every pair touching at the last evaluation, sorted by key.
    last: Vec<Record<K>>,
    /// The same, built by this evaluation.
    next: Vec<Record<K>>,
    /// Position in `last` of the merge with this evaluation's keys.
    cursor: usize,
    /// Whether the pair of the last [`Births::energy`] call touched at the last evaluation.
    matched: bool,
    /// Energy released so far and not yet taken ([`Births::take_released`]), J/m.
    released: Real,
}

impl<K: Ord + Copy> Births<K> {
    /// Starts an evaluation.
    pub fn begin(&mut self) {
        self.cursor = 0;
        self.next.clear();
    }

    /// Pair `key` (keys in increasing order within an evaluation) has potential `u` ≥ 0, J/m;
    /// `reborn`: one of its elements was just changed by a break or a split, so if it did not
    /// touch at the last evaluation it is born now. Returns its stored energy `E` (J/m) and the
    /// factor `1 − √(U₀/U)` of its force; its record for the next evaluation starts with
    /// unloaded springs and the state it had ([`Births::record`] sets them).
    #[inline]
    pub fn energy(&mut self, key: K, u: Real, reborn: bool) -> (Real, Real) {
        // The overlap integral can round to a tiny negative value.
        let u = u.max(0.0);
        while self.cursor < self.last.len() && self.last[self.cursor].key < key {
            self.cursor += 1;
        }
        let prior = self.last.get(self.cursor).filter(|r| r.key == key);
        self.matched = prior.is_some();
        let (mut u0, state) = match prior {
            Some(r) => (r.u0, r.state),
            None if reborn => (u, None),
            None => (0.0, None),
        };
        let out = if u0 <= 0.0 {
            (u, 1.0)
        } else if u > u0 {
            let (su, s0) = (u.sqrt(), u0.sqrt());
            let d = su - s0;
            (d * d, d / su)
        } else {
            u0 = u;
            (0.0, 0.0)
        };
        self.next.push(Record {
            key,
            u0,
            shear: [0.0; 2],
            state,
        });
        out
    }

    /// The spring forces (N/m) and the state (if known) that the pair of the last
    /// [`Births::energy`] call had at the last evaluation.
    #[inline]
    pub fn prior(&self) -> ([Real; 2], Option<PairState>) {
        match self.last.get(self.cursor) {
            Some(r) if self.matched => (r.shear, r.state),
            _ => ([0.0; 2], None),
        }
    }

    /// Records the spring forces (N/m) and state of the pair of the last [`Births::energy`]
    /// call, for the next evaluation.
    #[inline]
    pub fn record(&mut self, shear: [Real; 2], state: PairState) {
        if let Some(r) = self.next.last_mut() {
            r.shear = shear;
            r.state = Some(state);
        }
    }

    /// Ends an evaluation: its pairs become the last ones.
    pub fn end(&mut self) {
        std::mem::swap(&mut self.last, &mut self.next);
    }

    /// The pairs touching at the last evaluation.
    pub fn last(&self) -> &[Record<K>] {
        &self.last
    }

    /// A split replaced the pair `gone` by `born`, `(key, U J/m)` at the current placement,
    /// which share energy `e` (J/m, the gone pair's energy just before the split): each takes
    /// the offset with its share, as if it had touched at the last evaluation. A born pair with
    /// the gone one's key keeps its springs and state.
    pub fn hand_over(&mut self, gone: K, born: &[(K, Real)], e: Real) {
        let kept = self.last.iter().find(|r| r.key == gone).copied();
        self.last.retain(|r| r.key != gone);
        let total: Real = born.iter().map(|&(_, u)| u.max(0.0)).sum();
        for &(k, u) in born {
            let u = u.max(0.0);
            let u0 = if total > e && total > 0.0 {
                let share = e * u / total;
                let d = u.sqrt() - share.sqrt();
                d * d
            } else {
                0.0
            };
            let old = kept.filter(|r| r.key == k);
            self.last.retain(|r| r.key != k);
            self.last.push(Record {
                key: k,
                u0,
                shear: old.map_or([0.0; 2], |r| r.shear),
                state: old.and_then(|r| r.state),
            });
        }
        if total <= e {
            self.released += e - total;
        }
        self.last.sort_unstable_by_key(|r| r.key);
    }

    /// Energy released since the last call, J/m.
    pub fn take_released(&mut self) -> Real {
        std::mem::take(&mut self.released)
    }
}

/// Stored energy of a pair with potential `u` and offset `u0`: `(√u − √u0)²` above the offset.
#[inline]
pub fn shifted(u: Real, u0: Real) -> Real {
    if u > u0 {
        let d = u.sqrt() - u0.sqrt();
        d * d
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair born (reborn) at potential 4 has zero energy; at 9 it stores (3 − 2)² = 1 with force factor
    /// 1 − 2/3; pulled back to 1 it stores nothing and its offset follows down, so at 4 it stores
    /// (2 − 1)² = 1. A pair that separates and returns starts again from zero. Exact in floating
    /// point (squares of small integers).
    #[test]
    fn offset_starts_at_zero_and_follows_down() {
        let mut b = Births::<u32>::default();
        let eval = |b: &mut Births<u32>, u: Option<Real>| {
            b.begin();
            let out = u.map(|u| b.energy(7, u, true));
            b.end();
            out
        };
        assert_eq!(eval(&mut b, Some(4.0)), Some((0.0, 0.0)));
        assert_eq!(eval(&mut b, Some(9.0)), Some((1.0, 1.0 / 3.0)));
        assert_eq!(eval(&mut b, Some(1.0)), Some((0.0, 0.0)));
        assert_eq!(eval(&mut b, Some(4.0)), Some((1.0, 0.5)));
        assert_eq!(eval(&mut b, None), None);
        assert_eq!(eval(&mut b, Some(9.0)), Some((0.0, 0.0)));
        // A pair that touches without a topology change is the plain potential.
        b.begin();
        assert_eq!(b.energy(8, 9.0, false), (9.0, 1.0));
        b.end();
    }

    /// A split hands energy E = 2 to child pairs with U = 8 and 10: shares 8/9 and 10/9 of it,
    /// offsets `(√U_k − √E_k)²`, so that the next evaluation at the same placement stores exactly
    /// E in total (to 1e-15). Handing E = 20 to the same pairs stores all of ΣU = 18 (plain
    /// potential) and releases 2.
    #[test]
    fn a_split_hands_its_energy_to_the_children() {
        for (e, stored, released) in [(2.0, 2.0, 0.0), (20.0, 18.0, 2.0)] {
            let mut b = Births::<u32>::default();
            b.begin();
            b.energy(5, 3.0, true);
            b.end();
            b.hand_over(5, &[(5, 8.0), (9, 10.0)], e);
            b.begin();
            let total = b.energy(5, 8.0, false).0 + b.energy(9, 10.0, false).0;
            b.end();
            assert!(
                (total - stored).abs() < 1e-15,
                "stored {total}, expected {stored}"
            );
            assert_eq!(b.take_released(), released);
        }
    }
}
