//! The assembled mechanical system: elements, bonds, supports, contact, the indenter, the material
//! and the failure model, advanced by leapfrog one staged step at a time.
//!
//! * `forces.rs`: the one force assembly (bonds and supports, loads and gravity, contact, the
//!   element stage with its material law and failure checks), used by the step, by the energy
//!   check and, linearised, by the stable-step estimate.
//! * `step.rs`: the step as its stages — forces and integration ([`crate::integrator::Leapfrog`]),
//!   the ledger, health, fracture.
//! * `time_step.rs`: the stable step from the highest natural frequency of the assembly.

mod forces;
mod step;
mod time_step;

pub use forces::StageTimes;

use crate::bond::{BondParams, Bonds};
use crate::boundary::{Boundary, Support};
use crate::contact::{ContactParams, Contacts};
use crate::element::Elements;
use crate::energy::{Energies, Ledger};
use crate::fracture::{Failure, FailureParams, PeakStrengths, SplitRequest};
use crate::indenter::Indenter;
use crate::integrator::IntegratorParams;
use crate::material::{Elastic, ElasticPlastic, ElementLaw, Plastic};
use crate::math::{Real, Vec2};
use crate::mesh::{BoundaryEdge, Mesh};
use crate::nodes::{Nodes, NotTriangles};
use crate::status::Halt;
use crate::strength::SizeEffect;

/// Smallest det F before an element counts as degenerate (the paper's "near-zero area").
pub const MIN_DET_F: Real = 1e-3;

/// Buffers a step reuses (no allocation per step once warm).
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// Bonds found broken by this step's force evaluation.
    breaks: Vec<u32>,
    /// Elements found to split by this step's element stage.
    splits: Vec<SplitRequest>,
    /// Elements a split created or changed.
    changed: Vec<usize>,
    /// The runs of the element stage ([`Elements::run_bounds`]).
    bounds: Vec<usize>,
    /// Each element's terms of the element stage's sums.
    tally: forces::Tally,
}

/// A bonded assembly of elements with boundary conditions, ready to step.
#[derive(Clone, Debug)]
pub struct System {
    /// Element state.
    pub(crate) elements: Elements,
    /// Bonds on the shared mesh edges.
    pub(crate) bonds: Bonds,
    /// The nodes of the conforming continuum (none: every element is its own body, joined to its
    /// neighbours by penalty bonds).
    pub(crate) nodes: Option<Nodes>,
    /// Supports and loads.
    pub(crate) boundary: Boundary,
    /// The mesh's boundary edges, for attaching supports and loads.
    boundary_edges: Vec<BoundaryEdge>,
    /// Constitutive law of the elements.
    law: ElementLaw,
    /// Bond law parameters.
    bond_params: BondParams,
    /// Integration parameters.
    integrator: IntegratorParams,
    /// Contact (none: elements interact through bonds only).
    contacts: Option<Contacts>,
    /// The rigid indenter, if any (it needs contact to act).
    indenter: Option<Indenter>,
    /// Gravity, m/s² (default: zero; the indentation scene has none — MPa contact stresses dwarf
    /// the weight of a 60 m layer's top metres).
    pub gravity: Vec2,
    /// Factor on the dead loads (1 by default; a caller may ramp it).
    pub load_scale: Real,
    /// Time, s.
    time: Real,
    /// Steps taken.
    steps: u64,
    /// Wall time per stage.
    timings: StageTimes,
    /// Failure model (none: the ice never breaks).
    failure: Option<Failure>,
    /// Smallest `A / longest edge` over the elements when the time step was estimated; splits
    /// that make smaller elements shrink the step in proportion.
    step_size_measure: Real,
    dt: Option<Real>,
    /// The critical frequency the step was estimated from (conforming: with the contact springs
    /// of the faces then free).
    omega_max: Option<Real>,
    /// The diagonal contact springs per node when `omega_max` was estimated (conforming).
    springs_at_estimate: Vec<Real>,
    ledger: Ledger,
    scratch: Scratch,
}

impl System {
    /// Elements of `mesh` with a bond on every shared edge, no supports and no loads.
    pub fn new(
        mesh: &Mesh,
        material: Elastic,
        bond_params: BondParams,
        integrator: IntegratorParams,
    ) -> Self {
        let elements = Elements::from_mesh(mesh, material.density, integrator.mass_scaling);
        let bonds = Bonds::from_edges(
            &mesh.shared_edges(),
            &elements,
            &bond_params,
            material.young,
        );
        Self {
            elements,
            bonds,
            nodes: None,
            boundary: Boundary::default(),
            boundary_edges: mesh.boundary_edges(),
            law: ElementLaw::Elastic(material),
            bond_params,
            integrator,
            contacts: None,
            indenter: None,
            gravity: Vec2::zeros(),
            load_scale: 1.0,
            time: 0.0,
            steps: 0,
            timings: StageTimes::default(),
            failure: None,
            step_size_measure: 0.0,
            dt: None,
            omega_max: None,
            springs_at_estimate: Vec::new(),
            ledger: Ledger::default(),
            scratch: Scratch::default(),
        }
    }

    /// The conforming continuum of a triangle mesh: the elements share the mesh's vertices as
    /// nodes with lumped masses ([`crate::nodes`]), so no penalty joins intact material. The
    /// bonds are kept as the records of the intact mesh lines (what the failure checks test,
    /// what fragments and averaging neighbourhoods follow, what contact skips) but carry no force;
    /// supports are nodal constraints. Every polygon of `mesh` must be a triangle.
    pub fn conforming(
        mesh: &Mesh,
        material: Elastic,
        bond_params: BondParams,
        integrator: IntegratorParams,
    ) -> Result<Self, NotTriangles> {
        let mut sys = Self::new(mesh, material, bond_params, integrator);
        let nodes = Nodes::from_mesh(mesh, &sys.elements, &sys.bonds)?;
        nodes.gather(&mut sys.elements);
        sys.nodes = Some(nodes);
        Ok(sys)
    }

    /// The nodes of the conforming continuum, if this is one.
    pub fn nodes(&self) -> Option<&Nodes> {
        self.nodes.as_ref()
    }

    /// The nodes, to impose a motion (tests, examples); call [`System::sync_elements`] after.
    pub fn nodes_mut(&mut self) -> Option<&mut Nodes> {
        self.nodes.as_mut()
    }

    /// Places the elements of a conforming continuum from its nodes (after [`System::nodes_mut`]
    /// moved them); nothing for a bonded one.
    pub fn sync_elements(&mut self) {
        if let Some(n) = self.nodes.as_ref() {
            n.gather(&mut self.elements);
        }
    }

    /// Kinetic energy, J/m: of the nodes (lumped) in a conforming continuum, else of the elements.
    pub fn kinetic_energy(&self) -> Real {
        match self.nodes.as_ref() {
            Some(n) => n.kinetic_energy(),
            None => (0..self.elements.len())
                .map(|i| self.elements.kinetic_energy(i))
                .sum(),
        }
    }

    /// Switches contact on, with an optional rigid indenter.
    pub fn enable_contact(&mut self, params: ContactParams, indenter: Option<Indenter>) {
        self.contacts = Some(Contacts::new(params, &self.elements, &self.bonds));
        self.indenter = indenter;
        // The contact stiffness bounds the step too (System::critical_time_step).
        self.invalidate_time_step();
    }

    /// Makes the elements elastic–viscoplastic with `plastic` (none: linear elastic).
    pub fn set_plasticity(&mut self, plastic: Option<Plastic>) {
        let elastic = *self.law.elastic();
        self.law = match plastic {
            None => ElementLaw::Elastic(elastic),
            Some(plastic) => ElementLaw::ElasticPlastic(ElasticPlastic::new(elastic, plastic)),
        };
    }

    /// Installs failure with the given peak strengths and size effect; sets the size factors and
    /// the bond limits.
    pub fn enable_failure(
        &mut self,
        params: FailureParams,
        peak: PeakStrengths,
        size_effect: SizeEffect,
    ) {
        let mut failure = Failure::new(params, peak, size_effect, &self.elements);
        failure.configure_bonds(&mut self.bonds);
        failure.assign_limits(&mut self.elements, &mut self.bonds);
        self.failure = Some(failure);
    }

    /// Element state.
    pub fn elements(&self) -> &Elements {
        &self.elements
    }

    /// Element state, to impose a motion or a constraint (tests, examples). Changing the
    /// reference geometry or the mass here leaves the time step stale: call
    /// [`System::invalidate_time_step`].
    pub fn elements_mut(&mut self) -> &mut Elements {
        &mut self.elements
    }

    /// Bonds on the shared mesh edges.
    pub fn bonds(&self) -> &Bonds {
        &self.bonds
    }

    /// Removes every bond (a system of free elements), and forgets the time step.
    pub fn remove_bonds(&mut self) {
        self.bonds = Bonds::default();
        if let Some(c) = self.contacts.as_mut() {
            c.rebuild_neighbours(&self.elements, &self.bonds);
        }
        self.invalidate_time_step();
    }

    /// Supports and loads, with the reactions of the last force evaluation.
    pub fn boundary(&self) -> &Boundary {
        &self.boundary
    }

    /// Supports and loads, to add or change point loads.
    pub fn boundary_mut(&mut self) -> &mut Boundary {
        &mut self.boundary
    }

    /// The elastic constants of the elements.
    pub fn material(&self) -> &Elastic {
        self.law.elastic()
    }

    /// The integration parameters.
    pub fn integrator(&self) -> &IntegratorParams {
        &self.integrator
    }

    /// Contact, if enabled.
    pub fn contacts(&self) -> Option<&Contacts> {
        self.contacts.as_ref()
    }

    /// The rigid indenter, if any.
    pub fn indenter(&self) -> Option<&Indenter> {
        self.indenter.as_ref()
    }

    /// The failure model, if enabled.
    pub fn failure(&self) -> Option<&Failure> {
        self.failure.as_ref()
    }

    /// Time, s.
    pub fn time(&self) -> Real {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Wall time per stage so far.
    pub fn timings(&self) -> StageTimes {
        self.timings
    }

    /// The mesh's boundary edges (for attaching supports and loads).
    pub fn boundary_edges(&self) -> &[BoundaryEdge] {
        &self.boundary_edges
    }

    /// Bond penalty p_b, Pa.
    pub fn bond_penalty(&self) -> Real {
        self.bond_params.penalty_factor * self.law.elastic().young
    }

    /// Supports every boundary edge for which `select` is true. Returns how many.
    ///
    /// In a bonded system each edge gets a penalty bond to ground; in a conforming one the edge's
    /// nodes are held (both components for `Fixed`, the component along the roller's normal for
    /// `Roller`, whose normal must then lie along x or y).
    pub fn support(&mut self, select: impl Fn(&BoundaryEdge) -> bool, support: Support) -> usize {
        let pb = self.bond_penalty();
        let mut count = 0;
        for e in self.boundary_edges.iter().filter(|e| select(e)) {
            match self.nodes.as_mut() {
                Some(nodes) => {
                    let fix = match support {
                        Support::Fixed => crate::element::FIX_X | crate::element::FIX_Y,
                        Support::Roller { normal } if normal.x.abs() >= normal.y.abs() => {
                            crate::element::FIX_X
                        }
                        Support::Roller { .. } => crate::element::FIX_Y,
                    };
                    for p in [e.p0, e.p1] {
                        if let Some(n) = nodes.node_at(e.element as usize, &p) {
                            nodes.fixity[n as usize] |= fix;
                        }
                    }
                }
                None => self.boundary.support_edge(e, &self.elements, support, pb),
            }
            count += 1;
        }
        self.invalidate_time_step();
        count
    }

    /// Loads every boundary edge for which `select` is true with the uniform traction `t`, Pa.
    pub fn load(&mut self, select: impl Fn(&BoundaryEdge) -> bool, t: Vec2) -> usize {
        let mut count = 0;
        for e in self.boundary_edges.iter().filter(|e| select(e)) {
            self.boundary.traction_on_edge(e, &self.elements, t);
            count += 1;
        }
        count
    }

    /// Energies at the last completed step.
    pub fn energies(&self) -> Energies {
        self.ledger.now
    }

    /// Relative energy balance error at the last step, and the largest so far.
    pub fn energy_error(&self) -> (Real, Real) {
        (self.ledger.error(), self.ledger.max_error)
    }

    /// Total linear momentum, kg·m/s per m.
    pub fn momentum(&self) -> Vec2 {
        if let Some(n) = self.nodes.as_ref() {
            return n.momentum();
        }
        (0..self.elements.len())
            .map(|i| self.elements.momentum(i))
            .sum()
    }

    /// Total angular momentum about the origin, kg·m²/s per m.
    pub fn angular_momentum(&self) -> Real {
        if let Some(n) = self.nodes.as_ref() {
            return n.angular_momentum();
        }
        (0..self.elements.len())
            .map(|i| self.elements.angular_momentum(i))
            .sum()
    }

    /// Advances `n` steps, stopping early on divergence or a degenerate element. Like
    /// [`crate::Simulation::run`], it uses every thread of the rayon pool it is installed in.
    pub fn run(&mut self, n: u64) -> Result<(), Halt> {
        let _team = crate::parallel::Team::gather();
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }
}
