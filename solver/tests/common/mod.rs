//! Helpers shared by the verification tests of the bonded (`verification.rs`) and the conforming
//! (`conforming.rs`) continuum, and the scenes and outcome text of the bit-identity tests
//! (`golden.rs`, `threads.rs`).
#![allow(dead_code)] // each test file uses its own subset

use solver::Elastic;
use solver::System;
use solver::math::Real;
use solver::mesh::BoundaryEdge;

/// The paper's ice.
pub const ICE: Elastic = Elastic {
    young: 3.5e9,
    poisson: 0.35,
    density: 917.0,
};

/// Boundary edges on the line `x = x`.
pub fn on_x(x: Real) -> impl Fn(&BoundaryEdge) -> bool {
    move |e| (e.p0.x - x).abs() < 1e-12 && (e.p1.x - x).abs() < 1e-12
}

/// Boundary edges on the line `y = y`.
pub fn on_y(y: Real) -> impl Fn(&BoundaryEdge) -> bool {
    move |e| (e.p0.y - y).abs() < 1e-12 && (e.p1.y - y).abs() < 1e-12
}

/// `|a − b| / |b|`.
pub fn relative(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs()
}

/// Steps until the kinetic energy is below `tol` times the stored energy (checked every 100 steps),
/// or `max_steps`. Returns the steps taken.
pub fn relax(sys: &mut System, tol: Real, max_steps: u64) -> u64 {
    while sys.steps() < max_steps {
        sys.run(100).unwrap();
        let e = sys.energies();
        if e.kinetic < tol * (e.elastic_elements + e.elastic_bonds) {
            break;
        }
    }
    sys.steps()
}

/// Largest relative change of KE + PE from its value after the first step, over `steps` steps.
pub fn worst_energy_drift(sys: &mut System, steps: u64) -> Real {
    let mut worst: Real = 0.0;
    let mut e0 = None;
    for _ in 0..steps {
        sys.step().unwrap();
        let e = sys.energies().mechanical();
        let e0 = *e0.get_or_insert(e);
        worst = worst.max(relative(e, e0));
    }
    worst
}

/// Collects the frames a run takes, as text.
pub struct Frames(pub Vec<String>);

impl solver::observer::Observer for Frames {
    fn on_frame(&mut self, f: &solver::observer::Frame) {
        self.0.push(format!("{f:?}"));
    }
}

/// `scene` on the conforming continuum of the calibrated preset: mixed cells, jittered fans,
/// logarithmic strain.
pub fn conforming(mut s: solver::Scene) -> solver::Scene {
    s.mesh.continuum = solver::scene::Continuum::Conforming;
    s.mesh.cells = solver::scene::Cells::Mixed;
    s.mesh.jitter = 0.2;
    s.numerics.strain = solver::StrainMeasure::Log;
    s
}

/// `scene` as the smooth punch of `bearing.rs` on a plastic layer that cannot fracture:
/// rate-independent, non-softening, a 10 m layer at density 4, local damping 0.8, 1 m/s, no
/// collapse stop (end time and output interval are the caller's).
pub fn plastic_punch(mut s: solver::Scene) -> solver::Scene {
    s.model.failure = false;
    s.plastic.mode = solver::material::Mode::RateIndependent;
    s.plastic.softening = false;
    s.layer.thickness = 10.0;
    s.layer.half_width = 10.0;
    s.mesh.density = 4.0;
    s.numerics.damping = solver::Damping::Local { alpha: 0.8 };
    s.indenter.velocity = 1.0;
    s.run.collapse_fraction = 0.0;
    s
}

/// Runs `scene` (on the pool the caller installed, if any) and returns the outcome with its
/// wall-clock counters zeroed, and the frames it took.
pub fn outcome_without_timings(scene: &solver::Scene) -> (solver::Outcome, Vec<String>) {
    let mut sim = solver::Simulation::new(scene).unwrap_or_else(|e| panic!("{e}"));
    let mut frames = Frames(Vec::new());
    let mut out = sim.run(&mut frames);
    let c = &mut out.counters;
    c.wall_seconds = 0.0;
    c.bonds_seconds = 0.0;
    c.contact_seconds = 0.0;
    c.broad_seconds = 0.0;
    c.elements_seconds = 0.0;
    c.element_steps_per_second = 0.0;
    (out, frames.0)
}
