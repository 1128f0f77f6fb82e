//! The smoke scene: a bonded ice block on a fixed base, released from a uniform vertical stretch,
//! vibrating without damping. It exercises elements, bonds, supports, the time-step estimate and
//! the energy ledger in well under a second.

use solver::math::{Real, Vec2};
use solver::{BondParams, Elastic, IntegratorParams, Support, System};

/// What the smoke run reports.
#[derive(Clone, Debug)]
pub struct SmokeReport {
    /// Elements in the block.
    pub elements: usize,
    /// Intact bonds.
    pub bonds: usize,
    /// Time step, s.
    pub dt: Real,
    /// Steps taken.
    pub steps: u64,
    /// Largest relative energy-balance error over the run.
    pub max_energy_error: Real,
    /// Mechanical energy at the start and the end, J/m.
    pub energy: (Real, Real),
    /// Wall time of the stepping, s.
    pub wall_seconds: Real,
}

/// Runs the smoke scene: an `n × n` block of the paper's ice, 1 m wide, for `steps` steps.
pub fn run(n: usize, steps: u64) -> Result<SmokeReport, solver::Halt> {
    let mesh = solver::mesh::structured_quads(Vec2::zeros(), 1.0, 1.0, n, n);
    let mut sys = System::new(
        &mesh,
        Elastic::default(),
        BondParams::default(),
        IntegratorParams::default(),
    );
    sys.support(|e| e.p0.y == 0.0 && e.p1.y == 0.0, Support::Fixed);
    // Initial state: a uniform vertical stretch of 1e-4 above the base.
    let stretch = solver::math::mat2(1.0, 0.0, 0.0, 1.0 + 1e-4);
    for i in 0..sys.elements.len() {
        sys.elements.set_affine(
            i,
            &Vec2::zeros(),
            &stretch,
            &Vec2::zeros(),
            &solver::math::Mat2::zeros(),
        );
    }
    let dt = sys.time_step();
    let start = std::time::Instant::now();
    sys.run(steps)?;
    let wall_seconds = start.elapsed().as_secs_f64();
    let e_end = sys.energies().mechanical();
    let (_, max_err) = sys.energy_error();
    let e0 = sys.energies().balance() - sys.energies().damping + sys.energies().external_work;
    Ok(SmokeReport {
        elements: sys.elements.len(),
        bonds: sys.bonds.len(),
        dt,
        steps,
        max_energy_error: max_err,
        energy: (e0, e_end),
        wall_seconds,
    })
}
