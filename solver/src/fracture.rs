//! Fragmentation: failure along mesh lines (bonds break) and through element centroids (elements
//! split), with size-dependent strength.
//!
//! * **Mesh lines** (paper eq. 1 plus tension): a bond breaks when its normal traction exceeds
//!   `T(L)` or its shear traction exceeds `c(L) + μ σ_n` (`σ_n` compressive, `μ = tan φ` of the
//!   material, as the paper words eq. 1). Its faces then interact by contact.
//! * **Centroids** (eqs. 2, 4): with compression-positive principal stresses `σ1 ≥ σ3` of the
//!   element, it splits in shear when `σ1 > S(L) + σ3 tan²(π/4 + φ/2)`, along a Mohr–Coulomb plane
//!   through the centroid at `±(π/4 − φ/2)` from the σ1 direction (the sign that gives the more even
//!   children; `+` on a tie), and in tension when the largest tensile stress exceeds `T(L)`,
//!   perpendicular to it. The new faces are a crack: no bond joins the children (their tensile
//!   strength is the residual `T_r ≈ 0`), contact acts between them.
//! * **Strengths**: the peak `c`, `T` and `S = 2c cos φ/(1 − sin φ)` times the size–strength factor
//!   `s(L)` of [`crate::strength`], with `L` the element's or its fragment's size.
//!
//! A split conserves area, mass, momentum and angular momentum exactly: each child inherits the
//! parent's affine motion (`c' = c + F (X_c' − X_c)`, `ċ' = ċ + Ḟ (X_c' − X_c)`, same `F`, `Ḟ`),
//! stress and plastic state. The parent's bonds and supports go to the child owning each edge
//! piece; an edge the cut crosses gives two bonds, and the neighbour across it gains the cut point
//! as a hanging vertex. No split may make a child below the minimum area or with an interior angle
//! below the minimum; an element that should split but cannot is the paper's "element with
//! near-zero area", and stops the run as degenerate when `stop_at_minimum` is set.

use crate::bond::{BondState, edge_index_of};
use crate::boundary::{Support, ground_bond};
use crate::geometry;
use crate::math::{Mat2, Real, Vec2, perp};
use crate::mesh::{BoundaryEdge, SharedEdge};
use crate::scene::{InvalidField, check};
use crate::strength::{SizeMeasure, StrengthSpec};
use crate::system::System;
use serde::{Deserialize, Serialize};

/// Failure controls of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FailureParams {
    /// Failure along mesh lines: bonds break (default: true).
    pub bonds: bool,
    /// Failure through element centroids: elements split (default: true).
    pub splits: bool,
    /// Smallest child area as a fraction of its parent's, − (default: 0.05).
    pub min_area_fraction: Real,
    /// Smallest child size sqrt(A) as a fraction of the finest initial element, − (default: 0.2).
    pub min_size_fraction: Real,
    /// Smallest interior angle of a child, degrees (default: 10).
    pub min_angle_deg: Real,
    /// Stop (status degenerate) when an element meets a split criterion but cannot split without
    /// breaking the guards — the paper's near-zero-area stop (default: true).
    pub stop_at_minimum: bool,
    /// The mesh-line (bond) criterion: the paper's eq. 1 alone, or with a tension cut-off at T.
    pub mesh_line: MeshLine,
}

/// Which criterion breaks a bond (failure along a mesh line).
///
/// The paper states `τ > c + μσ` (its eq. 1) for mesh lines and the tension cut-off `σ3 = T`
/// (eq. 4) for elements; its heading speaks of "Mohr–Coulomb/tension cut-off" criteria without
/// saying whether the cut-off also applies to mesh lines. Both readings are offered.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshLine {
    /// `|t_s| > c + μ max(σ_n, 0)` or `t_n > T`: Mohr–Coulomb in compression, friction-free
    /// cohesion in tension, and a tension cut-off at the tensile strength T.
    #[default]
    CutOff,
    /// `|t_s| > c + μ σ_n` with σ_n signed (compression positive): eq. 1 alone. The shear
    /// strength falls under tension, and a bond opens in pure tension at the apex `c/μ`.
    MohrCoulomb,
}

impl Default for FailureParams {
    fn default() -> Self {
        Self {
            bonds: true,
            splits: true,
            min_area_fraction: 0.05,
            min_size_fraction: 0.2,
            min_angle_deg: 10.0,
            stop_at_minimum: true,
            mesh_line: MeshLine::CutOff,
        }
    }
}

impl FailureParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidField> {
        check(
            "min_area_fraction",
            self.min_area_fraction,
            |v| (0.0..0.5).contains(&v),
            "a fraction in [0, 0.5)",
        )?;
        check(
            "min_size_fraction",
            self.min_size_fraction,
            |v| (0.0..1.0).contains(&v),
            "a fraction in [0, 1)",
        )?;
        check(
            "min_angle_deg",
            self.min_angle_deg,
            |v| (0.0..60.0).contains(&v),
            "an angle in [0, 60) degrees",
        )
    }
}

/// Peak strengths of the material that failure criteria use (before the size factor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strengths {
    /// Cohesion c, Pa.
    pub cohesion: Real,
    /// Friction angle φ, radians.
    pub friction: Real,
    /// Tensile strength T, Pa.
    pub tension: Real,
}

impl Strengths {
    /// Unconfined compressive strength `S = 2c cos φ/(1 − sin φ)` (paper eq. 3 inverted), Pa.
    #[inline]
    pub fn ucs(&self) -> Real {
        2.0 * self.cohesion * self.friction.cos() / (1.0 - self.friction.sin())
    }

    /// Passive coefficient `tan²(π/4 + φ/2) = (1 + sin φ)/(1 − sin φ)`.
    pub fn passive(&self) -> Real {
        (1.0 + self.friction.sin()) / (1.0 - self.friction.sin())
    }
}

/// The centroid-failure limits of [`Strengths`], with the trigonometry done once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitLimits {
    /// T, Pa.
    pub tension: Real,
    /// S = 2c cos φ/(1 − sin φ), Pa.
    pub ucs: Real,
    /// tan²(π/4 + φ/2).
    pub passive: Real,
    /// φ, radians.
    pub friction: Real,
}

impl From<Strengths> for SplitLimits {
    fn from(s: Strengths) -> Self {
        Self {
            tension: s.tension,
            ucs: s.ucs(),
            passive: s.passive(),
            friction: s.friction,
        }
    }
}

/// How an element fails through its centroid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SplitMode {
    /// Mohr–Coulomb shear, eq. (2).
    Shear,
    /// Tension, eq. (4).
    Tension,
}

/// The failure model installed in a [`System`].
#[derive(Clone, Debug)]
pub struct Failure {
    /// Controls.
    pub params: FailureParams,
    /// Peak strengths.
    pub strengths: Strengths,
    /// Size effect.
    pub strength: StrengthSpec,
    /// Smallest allowed child area, m².
    pub min_area: Real,
    /// Running counts.
    pub counts: FractureCounts,
}

/// Counts of fracture events.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FractureCounts {
    /// Bonds broken.
    pub bonds_broken: u64,
    /// Splits in shear.
    pub shear_splits: u64,
    /// Splits in tension.
    pub tension_splits: u64,
    /// Splits refused by the area or angle guards.
    pub refused: u64,
}

/// Centroid-failure check of one element from its corotated stress (tension positive) and
/// strength factor. Returns the mode and the split line direction in the corotated frame.
#[inline]
pub fn split_check(
    sigma: &Mat2,
    factor: Real,
    st: &SplitLimits,
) -> Option<(SplitMode, Vec2, Vec2)> {
    let m = 0.5 * (sigma.m11 + sigma.m22);
    let d = 0.5 * (sigma.m11 - sigma.m22);
    let r = (d * d + sigma.m12 * sigma.m12).sqrt();
    let (sa, sb) = (m + r, m - r); // tension positive, sa ≥ sb
    // Compression positive: σ1 = −sb (most compressive), σ3 = −sa.
    let tension = sa > factor * st.tension;
    let shear = -sb > factor * st.ucs + -sa * st.passive;
    if !(tension || shear) {
        return None;
    }
    // Directions only for the (rare) failing elements: σa at angle θ, σb perpendicular.
    let theta = 0.5 * sigma.m12.atan2(d);
    let dir_b = perp(&Vec2::new(theta.cos(), theta.sin()));
    if tension {
        return Some((SplitMode::Tension, dir_b, dir_b));
    }
    let beta = std::f64::consts::FRAC_PI_4 - 0.5 * st.friction;
    let rot = |a: Real| {
        Vec2::new(
            dir_b.x * a.cos() - dir_b.y * a.sin(),
            dir_b.x * a.sin() + dir_b.y * a.cos(),
        )
    };
    Some((SplitMode::Shear, rot(beta), rot(-beta)))
}

impl System {
    /// Installs failure with the given peak strengths and size effect; sets the bond limits.
    pub fn enable_failure(
        &mut self,
        params: FailureParams,
        strengths: Strengths,
        strength: StrengthSpec,
    ) {
        let h_min = self
            .elements
            .size
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        let min_area = (params.min_size_fraction * h_min).powi(2);
        self.bonds.friction = strengths.friction.tan();
        self.bonds.friction_in_tension = params.mesh_line == MeshLine::MohrCoulomb;
        self.failure = Some(Failure {
            params,
            strengths,
            strength,
            min_area,
            counts: FractureCounts::default(),
        });
        self.update_strengths();
    }

    /// Recomputes every element's size factor s(L) and every bond's limits from the current
    /// geometry (and fragments, for the fragment size measure).
    pub fn update_strengths(&mut self) {
        let Some(f) = self.failure.as_ref() else {
            return;
        };
        let n = self.elements.len();
        let lengths: Vec<Real> = match f.strength.measure {
            SizeMeasure::Element => self.elements.size.clone(),
            SizeMeasure::Fragment => {
                let (id, count) = crate::simulation::fragments(n, &self.bonds);
                let mut area = vec![0.0; count];
                for i in 0..n {
                    area[id[i] as usize] += self.elements.area[i];
                }
                (0..n).map(|i| area[id[i] as usize].sqrt()).collect()
            }
        };
        for (i, l) in lengths.iter().enumerate() {
            self.elements.strength[i] = f.strength.curve.factor(*l);
        }
        let (t, c) = if f.params.bonds {
            let c = f.strengths.cohesion;
            match f.params.mesh_line {
                MeshLine::CutOff => (f.strengths.tension, c),
                MeshLine::MohrCoulomb => (c / f.strengths.friction.tan(), c),
            }
        } else {
            (Real::INFINITY, Real::INFINITY)
        };
        for k in 0..self.bonds.len() {
            let s = 0.5
                * (self.elements.strength[self.bonds.a[k] as usize]
                    + self.elements.strength[self.bonds.b[k] as usize]);
            self.bonds.tension_limit[k] = s * t;
            self.bonds.cohesion_limit[k] = s * c;
        }
    }

    /// Applies the failures found in a step: breaks `breaks`, then splits `splits` (each with its
    /// two candidate line directions in the current frame). Returns an element that should split
    /// but cannot (the degenerate stop), if any and if the stop is enabled.
    pub fn apply_fracture(
        &mut self,
        breaks: &[u32],
        splits: &[(u32, SplitMode, Vec2, Vec2)],
    ) -> Option<u32> {
        if breaks.is_empty() && splits.is_empty() {
            return None;
        }
        let before = self.bond_energy();
        for &k in breaks {
            self.bonds.state[k as usize] = BondState::Broken;
        }
        let mut stuck = None;
        let mut counts = self.failure.as_ref().map(|f| f.counts).unwrap_or_default();
        counts.bonds_broken += breaks.len() as u64;
        for &(i, mode, d1, d2) in splits {
            match self.split(i as usize, d1, d2) {
                true => match mode {
                    SplitMode::Shear => counts.shear_splits += 1,
                    SplitMode::Tension => counts.tension_splits += 1,
                },
                false => {
                    counts.refused += 1;
                    stuck.get_or_insert(i);
                }
            }
        }
        if let Some(f) = self.failure.as_mut() {
            f.counts = counts;
        }
        self.update_strengths();
        if let Some(c) = self.contacts.as_mut() {
            if splits.is_empty() {
                c.bonds_broken(breaks, &self.bonds);
            } else {
                c.rebuild_neighbours(&self.elements, &self.bonds);
            }
        }
        // Energy that left the bonds (broken bonds, re-integrated pieces) is fracture energy.
        let after = self.bond_energy();
        self.book_fracture_energy(before - after);
        let stop = self
            .failure
            .as_ref()
            .is_some_and(|f| f.params.stop_at_minimum);
        if stop { stuck } else { None }
    }

    /// Stored energy of the intact bonds and supports, J/m.
    fn bond_energy(&self) -> Real {
        self.bonds.energy(&self.elements) + self.boundary.ground_energy(&self.elements)
    }

    /// Splits element `i` through its centroid along the better of two current-frame directions.
    /// Returns false if the guards refuse it.
    fn split(&mut self, i: usize, d1: Vec2, d2: Vec2) -> bool {
        let Some(f) = self.failure.as_ref() else {
            return false;
        };
        let (min_area, min_frac, min_angle) = (
            f.min_area,
            f.params.min_area_fraction,
            f.params.min_angle_deg.to_radians(),
        );
        let el = &self.elements;
        let poly = el.ref_polygon(i).to_vec();
        let parent_area = el.area[i];
        let finv = el.f[i].try_inverse().unwrap_or_else(Mat2::identity);
        // Try both candidate lines (reference directions), keep the more even split that passes.
        let mut best: Option<(Vec<Vec2>, Vec<Vec2>, Vec2, Real)> = None;
        for d in [d1, d2] {
            let dr = finv * d;
            if dr.norm() == 0.0 {
                continue;
            }
            let Some((p1, p2)) = geometry::split_through_centroid(&poly, dr) else {
                continue;
            };
            let (a1, a2) = (geometry::signed_area(&p1), geometry::signed_area(&p2));
            let ok = a1.min(a2) >= min_area.max(min_frac * parent_area)
                && geometry::min_interior_angle(&p1) >= min_angle
                && geometry::min_interior_angle(&p2) >= min_angle;
            let balance = a1.min(a2);
            if ok && best.as_ref().is_none_or(|b| balance > b.3) {
                best = Some((p1, p2, dr, balance));
            }
        }
        let Some((p1, p2, dr, _)) = best else {
            return false;
        };
        let xc = el.ref_centroid[i];
        // The parent's bonded edges, read before its reference geometry changes.
        let parent_bonds: Vec<(usize, SharedEdge)> = (0..self.bonds.len())
            .filter(|&k| self.bonds.a[k] as usize == i || self.bonds.b[k] as usize == i)
            .map(|k| (k, self.bonds.shared_edge(k)))
            .collect();
        let rho = el.mass[i] / el.area[i];
        let normal = perp(&dr).normalize(); // first piece: (x − xc)·normal ≤ 0 (right of dr)
        // Children: i keeps p1, j = new gets p2.
        let j = self.elements.len();
        self.elements.push_polygon(&p2, rho);
        self.elements.set_reference(i, &p1, rho);
        self.elements.inherit(i, xc, j);
        self.elements.inherit(i, xc, i);
        // The cut points, bit-identical in both children.
        let cut: Vec<Vec2> = p1.iter().filter(|p| p2.contains(p)).copied().collect();
        let side = |x: &Vec2| (x - xc).dot(&normal);
        let tol = 1e-9 * parent_area.sqrt();
        let owner = |x0: &Vec2, x1: &Vec2| -> Option<usize> {
            let (s0, s1) = (side(x0), side(x1));
            if s0 <= tol && s1 <= tol {
                Some(i)
            } else if s0 >= -tol && s1 >= -tol {
                Some(j)
            } else {
                None
            }
        };
        // Bonds on the parent's edges.
        for (k, mut e) in parent_bonds {
            let (a, b) = (e.a as usize, e.b as usize);
            let assign = |e: &mut SharedEdge, child: usize| {
                if a == i {
                    e.a = child as u32;
                } else {
                    e.b = child as u32;
                }
            };
            match owner(&e.p0, &e.p1) {
                Some(child) => {
                    assign(&mut e, child);
                    self.bonds.reset(k, &e, &self.elements);
                }
                None => {
                    let Some(x) = cut_point(&cut, &e.p0, &e.p1) else {
                        continue;
                    };
                    let other = if a == i { b } else { a };
                    insert_vertex(&mut self.elements.polygons[other], &e.p0, &e.p1, x);
                    let (c0, c1) = if side(&e.p0) <= 0.0 { (i, j) } else { (j, i) };
                    let mut first = SharedEdge { p1: x, ..e };
                    let mut second = SharedEdge { p0: x, ..e };
                    assign(&mut first, c0);
                    assign(&mut second, c1);
                    let (state, tl, cl) = (
                        self.bonds.state[k],
                        self.bonds.tension_limit[k],
                        self.bonds.cohesion_limit[k],
                    );
                    self.bonds.reset(k, &first, &self.elements);
                    self.bonds.push(&second, &self.elements);
                    let n = self.bonds.len() - 1;
                    self.bonds.state[n] = state;
                    self.bonds.tension_limit[n] = tl;
                    self.bonds.cohesion_limit[n] = cl;
                    self.reindex_bonds_of(other);
                }
            }
        }
        // Supports on the parent's edges.
        let pb = self.bond_penalty();
        let mut extra = Vec::new();
        for g in self.boundary.ground.iter_mut() {
            if g.element as usize != i {
                continue;
            }
            let [p0, p1] = g.edge;
            let support: Support = g.support;
            let edge = |el: usize, p0: Vec2, p1: Vec2| BoundaryEdge {
                element: el as u32,
                p0,
                p1,
            };
            match owner(&p0, &p1) {
                Some(child) => *g = ground_bond(&edge(child, p0, p1), &self.elements, support, pb),
                None => {
                    let Some(x) = cut_point(&cut, &p0, &p1) else {
                        continue;
                    };
                    let (c0, c1) = if side(&p0) <= 0.0 { (i, j) } else { (j, i) };
                    *g = ground_bond(&edge(c0, p0, x), &self.elements, support, pb);
                    extra.push(ground_bond(&edge(c1, x, p1), &self.elements, support, pb));
                }
            }
        }
        self.boundary.ground.extend(extra);
        self.reindex_bonds_of(i);
        self.reindex_bonds_of(j);
        self.note_new_element(i);
        self.note_new_element(j);
        true
    }

    /// Recomputes the edge indices of every bond of element `e` (after its polygon changed).
    fn reindex_bonds_of(&mut self, e: usize) {
        for k in 0..self.bonds.len() {
            let (a, b) = (self.bonds.a[k] as usize, self.bonds.b[k] as usize);
            if a != e && b != e {
                continue;
            }
            let [p0, p1] = self.bonds.ends[k];
            self.bonds.edge_index[k] = [
                edge_index_of(self.elements.ref_polygon(a), p0, p1),
                edge_index_of(self.elements.ref_polygon(b), p1, p0),
            ];
        }
    }
}

/// The cut point on segment p0–p1 (one of the children's shared cut vertices strictly inside it).
fn cut_point(cut: &[Vec2], p0: &Vec2, p1: &Vec2) -> Option<Vec2> {
    let e = p1 - p0;
    let len2 = e.norm_squared();
    cut.iter()
        .copied()
        .filter(|x| {
            let t = (x - p0).dot(&e) / len2;
            let off = crate::math::cross(&e, &(x - p0)).abs() / len2.sqrt();
            t > 0.0 && t < 1.0 && off <= 1e-9 * len2.sqrt()
        })
        .min_by(|x, y| {
            let (dx, dy) = (
                crate::math::cross(&e, &(x - p0)).abs(),
                crate::math::cross(&e, &(y - p0)).abs(),
            );
            dx.total_cmp(&dy)
        })
}

/// Inserts `x` into polygon `poly` on its edge between `p0` and `p1` (either orientation).
fn insert_vertex(poly: &mut Vec<Vec2>, p0: &Vec2, p1: &Vec2, x: Vec2) {
    let m = poly.len();
    for k in 0..m {
        let (a, b) = (poly[k], poly[(k + 1) % m]);
        if (a == *p0 && b == *p1) || (a == *p1 && b == *p0) {
            poly.insert(k + 1, x);
            return;
        }
    }
}
