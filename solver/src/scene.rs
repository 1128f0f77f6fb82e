//! The indentation scene: one case's geometry, materials, mesh, loading, numerics and stop rules,
//! as a serde-deserialisable struct with the paper's parameters as defaults, its presets, and its
//! validation (each field named by its dotted path).

use crate::bond::BondParams;
use crate::contact::ContactParams;
use crate::fracture::{FailureParams, PeakStrengths};
use crate::integrator::IntegratorParams;
use crate::material::Elastic;
use crate::material::Plastic;
use crate::math::Real;
use crate::mesh::QuadtreeSpec;
use crate::strength::SizeEffect;
use crate::validate::{InvalidField, check};
use serde::{Deserialize, Serialize};

/// The layer of ice on its rigid base (the half `x ≥ 0` is modelled).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Layer {
    /// Thickness H, m (default: 60, the paper's B/H = 10/600 read with B = 1 m).
    pub thickness: Real,
    /// Modelled half-width W, m (default: 60; the paper does not give it).
    pub half_width: Real,
    /// The far side `x = W` (default: `free`).
    pub far_side: FarSide,
}

impl Default for Layer {
    fn default() -> Self {
        Self {
            thickness: 60.0,
            half_width: 60.0,
            far_side: FarSide::Free,
        }
    }
}

/// The boundary condition on the layer's far side `x = W`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FarSide {
    /// A free edge: the layer is a floe of half-width W.
    #[default]
    Free,
    /// A roller (no horizontal motion), as for a half-space cut at W: the usual boundary of
    /// bearing-capacity analyses. A dilating mechanism then cannot push the free edge out, and the
    /// limit load stops depending on W (`tests/bearing.rs`).
    Roller,
}

/// The rigid flat indenter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IndenterSpec {
    /// Full width B, m (default: 1.0; the paper's cases are 1.0, 0.6 and 0.2).
    pub width: Real,
    /// Downward speed from first touch, m/s (default: 0.1).
    pub velocity: Real,
    /// Contact penalty against the ice, Pa (default: 1e10, the paper's interaction stiffness).
    pub stiffness: Real,
}

impl Default for IndenterSpec {
    fn default() -> Self {
        Self {
            width: 1.0,
            velocity: 0.1,
            stiffness: 1e10,
        }
    }
}

/// Mesh controls of the half layer (see [`QuadtreeSpec`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshSpec {
    /// Elements across the indenter half-width, − (default: 10).
    pub density: Real,
    /// Side of the fine zone in indenter half-widths, − (default: 3).
    pub fine_zone: Real,
    /// Growth of the element size with distance from the fine zone, − (default: 0.25).
    pub grading: Real,
    /// The elements made from each quadtree cell (default: `mixed`).
    pub cells: Cells,
    /// For `crossed` and `mixed` cells: each fan vertex is moved from the cell's vertex mean,
    /// pseudo-randomly but reproducibly, by up to this fraction of the cell's side, so that not
    /// every triangle edge lies at 0°, 45° or 90° ([`crate::Mesh::fanned_jittered`]; default: 0.2;
    /// at most 0.25; ignored by squares).
    pub jitter: Real,
    /// Extra refinement levels at the indenter's edge, where a plastic mechanism's velocity field
    /// and the contact pressure are singular: elements there are `h_f / 2^k`, graded back to
    /// `h_f` ([`QuadtreeSpec::corner_levels`]; default: 0; at most 4). The stable step shrinks
    /// with the smallest element.
    pub corner_levels: u32,
    /// How intact material holds together (default: `conforming`): one conforming mesh with
    /// shared nodes (needs triangles: `cells = "crossed"` or `"mixed"`), or each element its own
    /// body joined to its neighbours by penalty bonds (`bonded`, the only one that takes
    /// `cells = "squares"`).
    pub continuum: Continuum,
}

/// How intact material holds together.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Continuum {
    /// Every element is its own affine body, joined to its neighbours along each shared edge by
    /// a penalty bond (`bond.penalty_factor`): the DECICE / FDEM discretisation. The bonds'
    /// compliance softens the layer (about 4% at 50 E) and their stiffness sets the stable step,
    /// about 0.09 h/c_p for squares and 0.02 h/c_p for crossed triangles. A named option for the
    /// studies that compare it: on squares it locks under plastic flow (`limit-load`).
    Bonded,
    /// The default. One conforming mesh of constant-strain triangles sharing their nodes, with
    /// lumped nodal masses ([`crate::nodes`]): no penalty in intact material, so the step is the
    /// triangles' own. A mesh line that fails is opened by duplicating its nodes; its faces then interact
    /// by contact. Supports are nodal constraints.
    #[default]
    Conforming,
}

impl Default for MeshSpec {
    fn default() -> Self {
        Self {
            density: 10.0,
            fine_zone: 3.0,
            grading: 0.25,
            cells: Cells::Mixed,
            jitter: 0.2,
            corner_levels: 0,
            continuum: Continuum::Conforming,
        }
    }
}

/// The elements made from each quadtree cell.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Cells {
    /// One element per cell: a square, or a pentagon where a finer neighbour leaves a hanging
    /// vertex. Only on the bonded continuum; locks under plastic flow (`limit-load`: the
    /// pressure is still rising at several times Prandtl's).
    Squares,
    /// Each cell fanned from its vertex mean into triangles ([`crate::Mesh::fanned`]): four
    /// crossed triangles per square, five per pentagon.
    Crossed,
    /// Crossed triangles with the mixed discretisation of Marti & Cundall (1982): the triangles
    /// of a cell share the cell's mean volumetric strain, mean pressure and mean plastic
    /// volumetric strain, each keeps its own deviatoric strain ([`crate::Elements::set_cells`]).
    /// A crack through a cell or a split dissolves it. The default: it forms the classical
    /// collapse mechanisms (`solver/tests/bearing.rs`).
    #[default]
    Mixed,
}

impl Cells {
    /// Elements per quadtree cell, at least (4 for crossed squares; pentagons make 5).
    pub fn per_cell(self) -> u64 {
        match self {
            Self::Squares => 1,
            Self::Crossed | Self::Mixed => 4,
        }
    }
}

/// How long to run and what to record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSpec {
    /// End time after first contact, s (default: 0.3, the paper's collapse time for B = 1 m).
    pub end_time: Real,
    /// End penetration, m (default: none).
    pub end_penetration: Option<Real>,
    /// Interval between history rows, s (default: 1e-3).
    pub output_interval: Real,
    /// Times at which frames are taken, s (default: none).
    pub frames: Vec<Real>,
    /// Collapse: stop when the pressure falls below this fraction of its peak after the peak,
    /// − (default: 0.5; 0 disables).
    pub collapse_fraction: Real,
}

impl Default for RunSpec {
    fn default() -> Self {
        Self {
            end_time: 0.3,
            end_penetration: None,
            output_interval: 1e-3,
            frames: Vec::new(),
            collapse_fraction: 0.5,
        }
    }
}

/// Which physics a scene models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSpec {
    /// Viscoplastic Mohr–Coulomb blocks with softening (default: true); false: linear elastic.
    pub plasticity: bool,
    /// Fragmentation: bonds break and elements split (default: true).
    pub failure: bool,
}

impl Default for ModelSpec {
    fn default() -> Self {
        Self {
            plasticity: true,
            failure: true,
        }
    }
}

/// One indentation case: geometry, materials, mesh, loading, numerics and stop rules. Every field
/// has a documented default equal to the paper's parameters where the paper gives one.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// Layer geometry.
    pub layer: Layer,
    /// The indenter.
    pub indenter: IndenterSpec,
    /// Which physics is on.
    pub model: ModelSpec,
    /// Elastic constants of the ice.
    pub material: Elastic,
    /// Viscoplastic Mohr–Coulomb law with softening (the paper's §2.1 values).
    pub plastic: Plastic,
    /// Fragmentation controls.
    pub failure: FailureParams,
    /// Size–strength curve and size measure.
    pub strength: SizeEffect,
    /// Bond law (the intact mesh lines).
    pub bond: BondParams,
    /// Contact between fragments.
    pub contact: ContactParams,
    /// Mesh controls.
    pub mesh: MeshSpec,
    /// Time integration.
    pub numerics: IntegratorParams,
    /// Duration, output and stop rules.
    pub run: RunSpec,
}

impl Scene {
    /// The paper's example with indenter width `b` (1.0, 0.6 or 0.2 m), on the default continuum
    /// (mixed crossed triangles on one conforming mesh; the paper's own discretisation, bonded
    /// blocks, is [`Scene::bonded_squares`]).
    pub fn paper(width: Real) -> Self {
        let mut s = Self::default();
        s.indenter.width = width;
        s
    }

    /// A named preset: `paper-b1.0`, `paper-b0.6`, `paper-b0.2`.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "paper-b1.0" => Some(Self::paper(1.0)),
            "paper-b0.6" => Some(Self::paper(0.6)),
            "paper-b0.2" => Some(Self::paper(0.2)),
            _ => None,
        }
    }

    /// Names of the presets.
    pub const PRESETS: [&'static str; 3] = ["paper-b1.0", "paper-b0.6", "paper-b0.2"];

    /// The peak strengths the failure criteria use (those of the plastic law).
    pub fn peak_strengths(&self) -> PeakStrengths {
        PeakStrengths {
            cohesion: self.plastic.cohesion,
            friction_rad: self.plastic.friction_deg.to_radians(),
            tension: self.plastic.tension,
        }
    }

    /// This scene on the project's first discretisation, kept as a named option for the tests
    /// and studies that compare it: squares on the bonded continuum with Biot strain (every
    /// element its own body, penalty bonds on every mesh line, no jitter). It locks under plastic
    /// flow (`limit-load`) and its step is set by the bonds, about 0.09 h/c_p.
    pub fn bonded_squares(mut self) -> Self {
        self.mesh.cells = Cells::Squares;
        self.mesh.continuum = Continuum::Bonded;
        self.mesh.jitter = 0.0;
        self.numerics.strain = crate::integrator::StrainMeasure::Biot;
        self
    }

    /// An elastic variant of this scene: no plasticity, no failure.
    pub fn elastic(mut self) -> Self {
        self.model = ModelSpec {
            plasticity: false,
            failure: false,
        };
        self
    }

    /// The stable step the solver will choose, estimated from the scene alone (nothing is
    /// meshed; `indent study --plan` uses it; a run's step is [`crate::System::time_step`]).
    ///
    /// Bonded: the P-wave time across the smallest element (the fine size, or finer with corner
    /// levels) stiffened by the bond penalty, `dt ≈ 0.5 h sf √ms / (c √(1 + p_b/E))` with
    /// `c = √(E/ρ)`; the factor 0.5 fits every committed report's `dt_s` within a few per cent.
    /// Triangulated cells (`crossed`, `mixed`) have a step 3.1 times shorter (the short bonds
    /// between a cell's triangles; `limit-load` measures 3.05–3.08 at densities 2 to 8), and
    /// `1 − jitter` shorter again: a fan vertex moved by up to `jitter` of the half cell comes
    /// that much closer to a side.
    ///
    /// The conforming continuum has no penalty: its step is the triangles' with the contact springs
    /// of its free faces, which at the paper's `K_n` set it, `dt ≈ 0.265 (1 − jitter) h sf √ms / c`
    /// (fitted 2026-12-23 to the solver's steps on the paper's scene, B = 1 m, mixed cells, jitter
    /// 0.2: 0.25 gave 0.968, 0.950 and 0.894 of them at densities 5, 10 and 20, 0.265 gives 1.026,
    /// 1.007 and 0.947).
    pub fn estimated_time_step(&self) -> Real {
        if let Some(dt) = self.numerics.time_step {
            return dt;
        }
        let c = (self.material.young / self.material.density).sqrt();
        if self.mesh.continuum == crate::Continuum::Conforming {
            let h = self.quadtree().smallest_size();
            return 0.265
                * (1.0 - self.mesh.jitter.clamp(0.0, 0.9))
                * h
                * self.numerics.safety_factor
                * self.numerics.mass_scaling.sqrt()
                / c;
        }
        let cells = match self.mesh.cells {
            crate::Cells::Squares => 1.0,
            crate::Cells::Crossed | crate::Cells::Mixed => {
                (1.0 - self.mesh.jitter.clamp(0.0, 0.9)) / 3.07
            }
        };
        let h = cells * self.quadtree().smallest_size();
        0.5 * h * self.numerics.safety_factor * self.numerics.mass_scaling.sqrt()
            / (c * (1.0 + self.bond.penalty_factor).sqrt())
    }

    /// The quadtree spec of this scene's mesh.
    pub fn quadtree(&self) -> QuadtreeSpec {
        QuadtreeSpec {
            half_width: self.layer.half_width,
            thickness: self.layer.thickness,
            indenter_half_width: 0.5 * self.indenter.width,
            density: self.mesh.density,
            fine_zone: self.mesh.fine_zone,
            grading: self.mesh.grading,
            corner_levels: self.mesh.corner_levels,
        }
    }

    /// Checks every field; the error names it by its dotted path (`indenter.width`).
    pub fn validate(&self) -> Result<(), InvalidField> {
        check(
            "layer.thickness",
            self.layer.thickness,
            |v| v > 0.0,
            "a positive thickness in m",
        )?;
        check(
            "layer.half_width",
            self.layer.half_width,
            |v| v > 0.0,
            "a positive width in m",
        )?;
        check(
            "indenter.width",
            self.indenter.width,
            |v| v > 0.0,
            "a positive width in m",
        )?;
        check(
            "indenter.width",
            self.indenter.width,
            |v| v <= 2.0 * self.layer.half_width,
            "at most twice layer.half_width",
        )?;
        check(
            "indenter.velocity",
            self.indenter.velocity,
            |v| v > 0.0,
            "a positive speed in m/s",
        )?;
        check(
            "indenter.stiffness",
            self.indenter.stiffness,
            |v| v > 0.0,
            "a positive penalty in Pa",
        )?;
        self.material.validate().map_err(|e| e.within("material"))?;
        self.plastic.validate().map_err(|e| e.within("plastic"))?;
        self.failure.validate().map_err(|e| e.within("failure"))?;
        // A disc longer than the layer averages the whole layer: no local check is left.
        let layer = self.layer.thickness.min(self.layer.half_width);
        check(
            "failure.averaging_length",
            self.failure.averaging_length,
            |v| v <= layer,
            "at most the layer's thickness and half_width, m (the disc would hold the whole layer)",
        )?;
        self.strength
            .curve
            .validate()
            .map_err(|e| e.within("strength.curve"))?;
        check(
            "strength.contact_fraction",
            self.strength.contact_fraction,
            |v| v > 0.0,
            "a positive fraction of indenter.width",
        )?;
        if self.strength.measure == crate::strength::SizeMeasure::Neighbourhood {
            check(
                "failure.averaging_length",
                self.failure.averaging_length,
                |v| v > 0.0,
                "a positive length in m when strength.measure = \"neighbourhood\"",
            )?;
        }
        check(
            "bond.penalty_factor",
            self.bond.penalty_factor,
            |v| v > 0.0,
            "a positive multiple of E",
        )?;
        check(
            "bond.shear_ratio",
            self.bond.shear_ratio,
            |v| v > 0.0,
            "a positive ratio",
        )?;
        self.contact.validate().map_err(|e| e.within("contact"))?;
        self.quadtree().validate().map_err(|e| {
            let field = match e.field.as_str() {
                "indenter_half_width" => "indenter.width".to_string(),
                "half_width" | "thickness" => format!("layer.{}", e.field),
                f => format!("mesh.{f}"),
            };
            InvalidField { field, ..e }
        })?;
        check(
            "mesh.jitter",
            self.mesh.jitter,
            |v| (0.0..=0.25).contains(&v),
            "a fraction of the cell size in [0, 0.25]",
        )?;
        if self.mesh.continuum == Continuum::Conforming && self.mesh.cells == Cells::Squares {
            return Err(InvalidField {
                field: "mesh.cells".into(),
                value: Real::NAN,
                expected: "\"crossed\" or \"mixed\" on the conforming continuum (the default; it needs triangles); squares need mesh.continuum = \"bonded\"",
            });
        }
        self.numerics.validate().map_err(|e| e.within("numerics"))?;
        check(
            "run.end_time",
            self.run.end_time,
            |v| v > 0.0,
            "a positive time in s",
        )?;
        if let Some(p) = self.run.end_penetration {
            check(
                "run.end_penetration",
                p,
                |v| v > 0.0,
                "a positive penetration in m",
            )?;
        }
        check(
            "run.output_interval",
            self.run.output_interval,
            |v| v > 0.0,
            "a positive interval in s",
        )?;
        for &t in &self.run.frames {
            check("run.frames", t, |v| v >= 0.0, "times >= 0 in s")?;
        }
        check(
            "run.collapse_fraction",
            self.run.collapse_fraction,
            |v| (0.0..1.0).contains(&v),
            "a fraction in [0, 1)",
        )
    }
}
