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
//! * **Strengths**: the peak `c`, `T` and `S = 2c cos φ/(1 − sin φ)` ([`PeakStrengths`]) times the
//!   size factor `s(L)` of [`crate::strength`], with `L` the element's or its fragment's size.
//!
//! A split conserves area, mass, momentum and angular momentum exactly: each child inherits the
//! parent's affine motion (`c' = c + F (X_c' − X_c)`, `ċ' = ċ + Ḟ (X_c' − X_c)`, same `F`, `Ḟ`),
//! stress and plastic state. The parent's bonds and supports go to the child owning each edge
//! piece; an edge the cut crosses gives two bonds, and the neighbour across it gains the cut point
//! as a hanging vertex. No split may make a child below the minimum area or with an interior angle
//! below the minimum; an element that should split but cannot is the paper's "element with
//! near-zero area", and stops the run as degenerate when `stop_at_minimum` is set.
//!
//! * [`criteria`]: when a bond breaks and when an element splits (pure functions of stresses).
//! * [`topology`]: what a split does to elements, bonds and supports; fragments.
//! * this module: the failure model a system carries (controls, strengths, counts) and the
//!   application of one step's failures.

pub mod averaging;
pub mod conforming;
pub mod criteria;
pub mod topology;

pub use averaging::Averaging;
pub use criteria::{MeshLine, PeakStrengths, SplitLimits, SplitMode, split_check};
pub use topology::{FragmentSizes, SplitGuards, Topology, fragment_sizes, fragments};

use crate::bond::{BondState, Bonds};
use crate::element::Elements;
use crate::math::{Real, Vec2};
use crate::strength::{SizeEffect, SizeMeasure};
use crate::validate::{InvalidField, check};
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
    /// Check failure on stress averaged over this length, m; 0 checks each bond at its Gauss
    /// points and each element on its own stress, as the paper does (default: 0). See
    /// [`averaging`]: next to the punch corner a point check sees the singular stress, so its
    /// onset falls as the mesh is refined; an average over a fixed length does not.
    pub averaging_length: Real,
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
            averaging_length: 0.0,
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
        )?;
        check(
            "averaging_length",
            self.averaging_length,
            |v| v == 0.0 || v >= 1e-4,
            "0 (point checks) or a length of at least 1e-4 m",
        )
    }
}

/// The failure model a system carries.
#[derive(Clone, Debug)]
pub struct Failure {
    /// Controls.
    pub params: FailureParams,
    /// Peak strengths (before the size factor).
    pub peak: PeakStrengths,
    /// The peak centroid-failure limits, trigonometry done once.
    pub split_limits: SplitLimits,
    /// Size effect: the curve s(L) and the size measure L.
    pub size_effect: SizeEffect,
    /// What a split may not make.
    pub guards: SplitGuards,
    /// Running counts.
    pub counts: FractureCounts,
    /// The averaged-stress checks, when `averaging_length > 0` (built by
    /// [`Failure::assign_limits`]).
    pub averaging: Option<Averaging>,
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
    /// Conforming splits whose centroid cuts the guards refused, made by a cut with one end
    /// snapped onto a vertex instead.
    pub snapped: u64,
}

/// An element that must split through its centroid, found by the element stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitRequest {
    /// The element.
    pub element: u32,
    /// Shear or tension.
    pub mode: SplitMode,
    /// The two candidate split line directions, current frame.
    pub directions: (Vec2, Vec2),
}

impl Failure {
    /// The failure model for `elements` (the finest of which sets the smallest child area).
    pub fn new(
        params: FailureParams,
        peak: PeakStrengths,
        size_effect: SizeEffect,
        elements: &Elements,
    ) -> Self {
        let h_min = elements
            .size
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        Self {
            params,
            peak,
            split_limits: SplitLimits::from(peak),
            size_effect,
            guards: SplitGuards {
                min_area: (params.min_size_fraction * h_min).powi(2),
                min_area_fraction: params.min_area_fraction,
                min_angle_rad: params.min_angle_deg.to_radians(),
            },
            counts: FractureCounts::default(),
            averaging: None,
        }
    }

    /// Sets the mesh-line criterion's friction on `bonds`.
    pub fn configure_bonds(&self, bonds: &mut Bonds) {
        bonds.friction = self.peak.friction_coefficient();
        bonds.friction_in_tension = self.params.mesh_line.friction_in_tension();
    }

    /// Recomputes every element's size factor s(L) and every bond's limits from the current
    /// geometry (and fragments, for the fragment size measure), and rebuilds the averaging
    /// neighbourhoods (when failure is checked on averaged stress).
    pub fn assign_limits(&mut self, elements: &mut Elements, bonds: &mut Bonds) {
        let n = elements.len();
        let length = self.params.averaging_length;
        if length > 0.0 {
            match self.averaging.as_mut() {
                Some(a) => a.rebuild(elements, bonds),
                None => self.averaging = Some(Averaging::new(length, elements, bonds)),
            }
        }
        let lengths: Vec<Real> = match (self.size_effect.measure, &self.averaging) {
            (SizeMeasure::Neighbourhood, Some(a)) => a.sizes().to_vec(),
            // Without averaging (a scene refuses this; a bare system falls back) the
            // neighbourhood is the element.
            (SizeMeasure::Element | SizeMeasure::Neighbourhood, _) => elements.size.clone(),
            (SizeMeasure::Fragment, _) => fragment_lengths(elements, bonds),
            // Not below the averaging length: the check does not resolve a smaller volume.
            (SizeMeasure::Contact, _) => vec![self.size_effect.contact_size().max(length); n],
            (SizeMeasure::ContactOrFragment, _) => {
                let contact = self.size_effect.contact_size().max(length);
                let mut l = fragment_lengths(elements, bonds);
                for x in &mut l {
                    *x = x.min(contact);
                }
                l
            }
        };
        for (i, l) in lengths.iter().enumerate() {
            elements.size_factor[i] = self.size_effect.curve.factor(*l);
        }
        let (t, c) = if self.params.bonds {
            self.params.mesh_line.peak_limits(&self.peak)
        } else {
            (Real::INFINITY, Real::INFINITY)
        };
        for k in 0..bonds.len() {
            let s = 0.5
                * (elements.size_factor[bonds.a[k] as usize]
                    + elements.size_factor[bonds.b[k] as usize]);
            bonds.tension_limit[k] = s * t;
            bonds.cohesion_limit[k] = s * c;
        }
    }

    /// Applies one step's failures to `topo`: breaks `breaks`, then splits `splits`, counting
    /// them. Returns the elements that splits created or changed (pairs: the element each came
    /// from, then the new element),
    /// and the first element that should split but cannot (the degenerate stop) if the stop is
    /// enabled. Size factors and limits are not updated here: see [`Failure::assign_limits`].
    pub fn apply(
        &mut self,
        mut topo: Topology,
        breaks: &[u32],
        splits: &[SplitRequest],
        ground_penalty: Real,
        changed: &mut Vec<usize>,
    ) -> Option<u32> {
        for &k in breaks {
            topo.bonds.state[k as usize] = BondState::Broken;
            // A crack through a mixing cell: its elements no longer deform as one body.
            let (a, b) = (topo.bonds.a[k as usize], topo.bonds.b[k as usize]);
            if topo.elements.cell[a as usize] == topo.elements.cell[b as usize] {
                topo.elements.unmix(a as usize, topo.strain);
            }
        }
        let mut stuck = None;
        self.counts.bonds_broken += breaks.len() as u64;
        for s in splits {
            let i = s.element as usize;
            let pieces = if topo.nodes.is_some() {
                // Dissolves the parent's cell itself, only if the split goes ahead.
                topo.split_conforming(i, s.directions, &self.guards)
                    .map(|(pieces, snapped)| {
                        self.counts.snapped += u64::from(snapped);
                        pieces
                    })
            } else {
                topo.elements.unmix(i, topo.strain);
                topo.split_element(i, s.directions, &self.guards, ground_penalty)
                    .map(|j| vec![(i, j)])
            };
            match pieces {
                Some(pieces) => {
                    for (from, new) in pieces {
                        changed.extend([from, new]);
                    }
                    match s.mode {
                        SplitMode::Shear => self.counts.shear_splits += 1,
                        SplitMode::Tension => self.counts.tension_splits += 1,
                    }
                }
                None => {
                    self.counts.refused += 1;
                    stuck.get_or_insert(s.element);
                }
            }
        }
        if self.params.stop_at_minimum {
            stuck
        } else {
            None
        }
    }
}

/// `√A` of the fragment (connected set of intact bonds) that holds each element, m.
fn fragment_lengths(elements: &Elements, bonds: &Bonds) -> Vec<Real> {
    let n = elements.len();
    let (id, count) = fragments(n, bonds);
    let mut area = vec![0.0; count];
    for i in 0..n {
        area[id[i] as usize] += elements.area[i];
    }
    (0..n).map(|i| area[id[i] as usize].sqrt()).collect()
}
