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
//! A split changes the shapes, hence `U`, of every pair of its parent. Before the split each pair
//! energy `E` is taken at the current placement ([`Births::hold`]); at the next evaluation the
//! pair of the child that keeps the parent's index gets the `U₀` with the same `E`,
//! `√U₀ = √U − √E`. If `U < E`, then `U₀ = 0` and `E − U` is released, as is the whole `E` of a
//! pair that no longer overlaps; the released energy is booked as fracture energy.

use crate::math::Real;

/// Offsets `U₀` of the pairs of one kind (element pairs, or elements against the indenter), keyed
/// by `K` and visited in increasing key order each evaluation.
#[derive(Clone, Debug, Default)]
pub struct Births<K> {
    /// `(key, U₀)` of every pair touching at the last evaluation, sorted by key (J/m).
    last: Vec<(K, Real)>,
    /// The same, built by this evaluation.
    next: Vec<(K, Real)>,
    /// Position in `last` of the merge with this evaluation's keys.
    cursor: usize,
    /// Energies that pairs keep across a split: `(key, E J/m, matched)`, sorted by key; consumed
    /// by the next evaluation.
    targets: Vec<(K, Real, bool)>,
    /// Energy released so far and not yet taken ([`Births::take_released`]), J/m.
    released: Real,
}

impl<K: Ord + Copy> Births<K> {
    /// Starts an evaluation.
    pub fn begin(&mut self) {
        self.cursor = 0;
        self.next.clear();
        self.targets.sort_unstable_by_key(|a| a.0);
    }

    /// Pair `key` (keys in increasing order within an evaluation) has potential `u` ≥ 0, J/m;
    /// `reborn`: one of its elements was just changed by a break or a split, so if it did not
    /// touch at the last evaluation it is born now. Returns its stored energy `E` (J/m) and the
    /// factor `1 − √(U₀/U)` of its force.
    #[inline]
    pub fn energy(&mut self, key: K, u: Real, reborn: bool) -> (Real, Real) {
        // The overlap integral can round to a tiny negative value.
        let u = u.max(0.0);
        while self.cursor < self.last.len() && self.last[self.cursor].0 < key {
            self.cursor += 1;
        }
        let mut u0 = match self.last.get(self.cursor) {
            Some(&(k, u0)) if k == key => u0,
            _ if reborn => u,
            _ => 0.0,
        };
        if !self.targets.is_empty()
            && let Ok(t) = self.targets.binary_search_by(|t| t.0.cmp(&key))
        {
            let (_, e, matched) = &mut self.targets[t];
            *matched = true;
            let (su, se) = (u.sqrt(), e.sqrt());
            if su >= se {
                u0 = (su - se) * (su - se);
            } else {
                u0 = 0.0;
                self.released += *e - u;
            }
        }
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
        self.next.push((key, u0));
        out
    }

    /// Ends an evaluation: its pairs become the last ones; the energy of a held pair that no
    /// longer touches is released.
    pub fn end(&mut self) {
        std::mem::swap(&mut self.last, &mut self.next);
        for &(_, e, matched) in &self.targets {
            if !matched {
                self.released += e;
            }
        }
        self.targets.clear();
    }

    /// The pairs touching at the last evaluation, with their `U₀`.
    pub fn last(&self) -> &[(K, Real)] {
        &self.last
    }

    /// Pair `key` must keep energy `e` (J/m) through the next evaluation (a split is about to
    /// change its shapes).
    pub fn hold(&mut self, key: K, e: Real) {
        self.targets.push((key, e, false));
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

    /// A held pair keeps its energy across a change of U: E = 1 held, U = 9 gives U₀ = (3 − 1)²
    /// and E = 1; U = 0.25 < E releases 0.75 and stores 0.25; a held pair that is not seen
    /// releases all of its E.
    #[test]
    fn held_pairs_keep_or_release_their_energy() {
        let mut b = Births::<u32>::default();
        b.hold(1, 1.0);
        b.hold(2, 1.0);
        b.hold(3, 2.0);
        b.begin();
        assert_eq!(b.energy(1, 9.0, true), (1.0, 1.0 / 3.0));
        assert_eq!(b.energy(2, 0.25, true).0, 0.25);
        b.end();
        assert_eq!(b.take_released(), 0.75 + 2.0);
        assert_eq!(b.take_released(), 0.0);
        assert_eq!(b.last(), &[(1, 4.0), (2, 0.0)]);
    }
}
