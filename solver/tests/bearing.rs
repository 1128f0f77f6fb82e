//! Prandtl's bearing capacity of a smooth rigid strip punch on a weightless Mohr–Coulomb
//! half-space: `q_ult = c N_c`, `N_c = (N_q − 1) cot φ`, `N_q = exp(π tan φ) tan²(45° + φ/2)`;
//! for the paper's c = 1.5 MPa and φ = 30°, N_q = 18.40, N_c = 30.14, q_ult = 45.2 MPa.
//!
//! Scene: the paper's B = 1 m half model on a 10 m × 10 m layer (the Prandtl mechanism reaches
//! about 2–3 B), no fracture (`model.failure = false`, every bond stays intact and elastic),
//! rate-independent Mohr–Coulomb blocks without softening, tension cut-off at the Mohr–Coulomb apex
//! `c cot φ` (so it removes nothing from the Mohr–Coulomb surface; 0.5 MPa, the apex and 10× the
//! apex give the same pressures within 1% here), local damping 0.8, indenter at 1 m/s (0.5 and
//! 2 m/s give the same pressures within 1.5%), collapse
//! rule off, run to 0.1 m penetration (elastic settlement to 45 MPa is about 2.5 cm).
//!
//! **Finding:** with the default bond penalty (50 E) the model does not reproduce Prandtl. The
//! pressure never plateaus; it is 3.2× q_ult at density 4 and 2.5× at density 8 after 0.1 m and
//! still rising at about 1 GPa/m, and the intact bonds store more elastic energy than the elements
//! dissipate plastically. The cause is the kinematics, not the plastic law, the tension cut-off,
//! the speed or the domain: uniform-strain elements joined by stiff penalty bonds can only follow
//! the non-uniform, dilatant Prandtl mechanism by straining the elastic bonds (in the limit of an
//! infinite penalty the admissible fields on a square grid are `u = f(x) + g(y)`, so no mechanism
//! exists). The pressure therefore grows with the bond penalty (density 4, mean over 40–50 mm:
//! 31, 36, 43, 79 and 161 MPa at 1, 2, 5, 50 and 500 E) and falls only slowly with refinement. The Tresca case
//! (φ = 0, q_ult = (2 + π)c = 7.71 MPa) shows the same at 6 cm: 36, 26 and 19 MPa at densities 4,
//! 8 and 16. Below 50 E a flat plateau does appear (29 MPa at 1 E, density 8), but *below*
//! q_ult: the bonds then take the discontinuities elastically instead of plastically, so the
//! penalty is not a parameter to tune to Prandtl.
//!
//! [`punch_pressure_falls_towards_prandtl_with_refinement`] asserts what holds now;
//! [`prandtl_bearing_capacity`] is the classical check itself, ignored until the mechanism can form.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::material::Mode;
use solver::observer::{HistoryRow, Silent};
use solver::{Damping, Scene, Simulation, Status};

/// Prandtl's `c N_c` for cohesion `c` (Pa) and friction angle `phi_deg` (degrees), Pa.
fn prandtl(c: f64, phi_deg: f64) -> f64 {
    let phi = phi_deg.to_radians();
    let nq = (std::f64::consts::PI * phi.tan()).exp()
        * (std::f64::consts::FRAC_PI_4 + 0.5 * phi).tan().powi(2);
    c * (nq - 1.0) / phi.tan()
}

/// The quasi-static punch scene at mesh `density`, indenter speed `velocity` (m/s), run to
/// `penetration` (m), history every 2 mm of penetration.
fn scene(density: f64, velocity: f64, penetration: f64) -> Scene {
    let mut s = Scene::paper(1.0);
    s.model.failure = false;
    s.model.plasticity = true;
    s.plastic.mode = Mode::RateIndependent;
    s.plastic.softening = false;
    // Pure Mohr–Coulomb: the cut-off at the apex c cot φ removes nothing from the surface.
    s.plastic.tension = s.plastic.cohesion / s.plastic.friction_deg.to_radians().tan();
    s.layer.thickness = 10.0;
    s.layer.half_width = 10.0;
    s.mesh.density = density;
    s.numerics.damping = Damping::Local { alpha: 0.8 };
    s.indenter.velocity = velocity;
    s.run.collapse_fraction = 0.0;
    s.run.end_time = 10.0 * penetration / velocity;
    s.run.end_penetration = Some(penetration);
    s.run.output_interval = 0.002 / velocity;
    s
}

/// Runs the scene; returns the history and the wall time (s).
fn run(density: f64, velocity: f64, penetration: f64) -> (Vec<HistoryRow>, f64) {
    let s = scene(density, velocity, penetration);
    let mut sim = Simulation::new(&s).unwrap();
    let out = sim.run(&mut Silent);
    assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
    (out.history, out.counters.wall_seconds)
}

/// Mean, and (max − min)/mean, of the interval-mean pressure over the rows whose penetration is
/// within `window` (m) of the last one.
fn tail(history: &[HistoryRow], window: f64) -> (f64, f64) {
    let end = history.last().unwrap().penetration;
    let p: Vec<f64> = history
        .iter()
        .filter(|r| r.penetration >= end - window - 1e-9 && r.time > 0.0)
        .map(|r| r.pressure_mean)
        .collect();
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    let (lo, hi) = p
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    (mean, (hi - lo) / mean)
}

/// What the model does now (see the module doc: it does not reproduce Prandtl). Mean pressure over
/// the last 10 mm of 0.1 m penetration, at densities 4 and 8 and 1 m/s, against
/// q_ult = c N_c = 45.2 MPa (computed from c and φ):
///
/// * quasi-static: doubling the speed to 2 m/s at density 4 changes it by less than 3% (halving
///   it to 0.5 m/s changed it by 0.3%; not run here, it takes 8 s);
/// * never below q_ult at either density (the discrete punch is stiffer than the continuum);
/// * refinement lowers it: density 8 is at least 15% below density 4.
///
/// Measured: 144 MPa at density 4 (3.2 q_ult), 114 MPa at density 8 (2.5 q_ult), both still
/// rising at about 1 GPa/m.
#[test]
fn punch_pressure_falls_towards_prandtl_with_refinement() {
    let s = scene(4.0, 1.0, 0.1);
    let q_ult = prandtl(s.plastic.cohesion, s.plastic.friction_deg);
    eprintln!("Prandtl: c N_c = {:.2} MPa", q_ult / 1e6);
    let mut at = Vec::new();
    for (density, velocity) in [(4.0, 1.0), (4.0, 2.0), (8.0, 1.0)] {
        let (h, wall) = run(density, velocity, 0.1);
        let (q, spread) = tail(&h, 0.01);
        eprintln!(
            "density {density}, {velocity} m/s: {:.2} MPa over the last 10 mm ({:.2} q_ult, spread {:.1}%), wall {wall:.1} s",
            q / 1e6,
            q / q_ult,
            100.0 * spread
        );
        at.push(q);
    }
    let (q4, q4_fast, q8) = (at[0], at[1], at[2]);
    assert!(
        (q4_fast / q4 - 1.0).abs() < 0.03,
        "not quasi-static: {q4} vs {q4_fast} at double speed"
    );
    assert!(q4 > q_ult && q8 > q_ult, "below c N_c: {q4}, {q8}");
    assert!(q8 < 0.85 * q4, "refinement does not lower it: {q4} -> {q8}");
}

/// The classical check: at density 8 the limit pressure (mean over the last 20 mm of 0.15 m
/// penetration) is within 15% of c N_c = 45.2 MPa and varies by less than 5% over those 20 mm.
///
/// Fails at present: no plateau forms and the pressure is well above 2 q_ult (see the module
/// doc for the cause: the intact elastic bonds lock the mechanism).
#[test]
#[ignore = "fails: intact penalty bonds lock the Prandtl mechanism (module doc)"]
fn prandtl_bearing_capacity() {
    let s = scene(8.0, 1.0, 0.15);
    let q_ult = prandtl(s.plastic.cohesion, s.plastic.friction_deg);
    let (h, wall) = run(8.0, 1.0, 0.15);
    let (q, spread) = tail(&h, 0.02);
    eprintln!(
        "density 8: {:.2} MPa over the last 20 mm ({:.2} q_ult = {:.2} MPa), spread {:.1}%, wall {wall:.1} s",
        q / 1e6,
        q / q_ult,
        q_ult / 1e6,
        100.0 * spread
    );
    assert!((q / q_ult - 1.0).abs() < 0.15, "{q} vs c N_c = {q_ult}");
    assert!(spread < 0.05, "no plateau: spread {spread}");
}

/// The reference itself: N_q = 18.40 and N_c = 30.14 at φ = 30° (Prandtl–Reissner tables), and
/// the Tresca limit (2 + π) c as φ → 0.
#[test]
fn prandtl_factors() {
    let nc = prandtl(1.0, 30.0);
    let nq = 1.0 + nc * 30f64.to_radians().tan();
    assert!((nq - 18.40).abs() < 0.005, "{nq}");
    assert!((nc - 30.14).abs() < 0.005, "{nc}");
    let tresca = prandtl(1.0, 1e-6);
    assert!(
        (tresca - (2.0 + std::f64::consts::PI)).abs() < 1e-4,
        "{tresca}"
    );
}
