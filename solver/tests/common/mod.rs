//! Helpers shared by the verification tests of the bonded (`verification.rs`) and the conforming
//! (`conforming.rs`) continuum.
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
