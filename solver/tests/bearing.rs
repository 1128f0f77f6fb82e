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
//! [`punch_pressure_falls_towards_prandtl_with_refinement`] asserts what holds now on squares.
//!
//! **Mixed crossed triangles** (`mesh.cells = "mixed"`: each cell fanned into triangles that share
//! the cell's volumetric strain and plastic volumetric strain, fan vertices jittered) with the
//! logarithmic strain form the mechanism, on a 20 m layer (doubling it to 40 m moves the Tresca
//! plateau by 0.5%). The tests below run them on the conforming continuum
//! (`mesh.continuum = "conforming"`: the triangles share their nodes, no bond joins intact
//! material), with a step 20 times the bonded continuum's; [`mixed_limit_load_is_penalty_independent`]
//! checks that the bonded continuum of the same cells carries the same limit load. At φ = 30° the layer needs a roller on its far side
//! ([`prandtl_domain_is_large_enough_with_a_roller`]): the associated flow dilates, and a free
//! edge lets the layer spread.
//!
//! The classical values are small-deformation limits. At the paper's stiffness the punch sinks
//! 2–5 cm before the mechanism forms, and the load then includes the hardening of the deforming
//! geometry ([`mixed_tresca_plateau_converges`]). On a layer ten times stiffer the mechanism forms
//! within millimetres, and refining the singular punch corner converges both limits to within
//! 5%: [`tresca_limit_converges_at_the_corner`] and [`prandtl_bearing_capacity`].
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::material::Mode;
use solver::observer::{HistoryRow, Silent};
use solver::{Cells, Continuum, Damping, FarSide, Scene, Simulation, Status, StrainMeasure};

/// Prandtl's `c N_c` for cohesion `c` (Pa) and friction angle `phi_deg` (degrees), Pa.
fn prandtl(c: f64, phi_deg: f64) -> f64 {
    solver::material::prandtl_bearing_capacity(c, phi_deg)
}

/// The quasi-static punch scene at mesh `density`, indenter speed `velocity` (m/s), run to
/// `penetration` (m), history every 2 mm of penetration.
fn scene(density: f64, velocity: f64, penetration: f64) -> Scene {
    let mut s = Scene::paper(1.0).bonded_squares();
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

/// Prandtl's c N_c = 45.2 MPa at the paper's c and φ = 30° (associated flow), in the
/// small-deformation limit, converged by refining the singular punch corner: on the stiff layer
/// of [`stiff`] at 0.125 m/s, with corner levels 0, 1 and 2, over 1.2–1.8 cm of penetration
/// (after the mechanism has formed at about 0.8 cm):
///
/// * the work-equation pressure ([`plastic_pressure`]) falls monotonically with refinement and
///   lies within 5% of c N_c at the finest level;
/// * the contact pressure is lower at the finest level than at the coarsest and stays above
///   c N_c (it need not fall at every level: the share of the work that local damping takes
///   grows as the corner elements get smaller);
/// * the energy balance closes within 1% throughout.
///
/// This is the check that used to be ignored here: on squares the bonds lock the mechanism
/// ([`punch_pressure_falls_towards_prandtl_with_refinement`]), and on mixed cells it passed c N_c
/// and kept rising until the cells shared their plastic volumetric strain (1.40 c N_c on this
/// layer at density 2 without corner levels, 1.08 with).
///
/// Measured: work-equation pressure 1.069, 1.049 and 1.038 c N_c (observed order 1.01); contact
/// pressure 1.084, 1.057 and 1.040; balance error below 3.3e-3; 2.8, 6.6 and 14.7 s. The bonded
/// continuum of the same cells gave 1.071, 1.057 and 1.043 (order 0.05, not yet asymptotic;
/// first-order dissipation booking) and contact pressures 1.083, 1.083 and 1.061, in 51, 100 and
/// 249 s. On the bonded continuum global refinement did not lower it either: without corner levels
/// at 0.25 m/s, densities 2, 4 and 8 gave 1.082, 1.079 and 1.073 (`examples/punch`). At 0.25 m/s
/// an impact overshoot (1.15 at 0.8 cm) has not died out by 1.2 cm at the finer corners, and local
/// damping takes 4–6% of the work instead of 2%.
#[test]
fn prandtl_bearing_capacity() {
    let (p, c) = corner_series(30.0, [0, 1, 2], 0.125, (0.012, 0.018), 0.002);
    assert!(p[0] > p[1] && p[1] > p[2], "not converging: {p:?}");
    assert!(
        c[0] > c[1] && c[1] > c[2],
        "contact pressure not lowered by refinement: {c:?}"
    );
    assert!(c[2] > 1.0, "contact pressure below c N_c: {c:?}");
    assert!(p[2] < 1.05, "not within 5% at the finest level: {p:?}");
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

/// The limit-load scene on the continuum that can flow: a smooth punch (no contact friction or
/// adhesion) on a 20 m × 20 m rate-independent, non-softening Mohr–Coulomb layer of friction angle
/// `phi_deg` (the paper's c; no tension cut-off below the Mohr–Coulomb apex), mixed crossed
/// triangles with fan vertices jittered by 0.2 on the conforming continuum, logarithmic strain,
/// local damping 0.8, bond penalty `penalty` E (it acts only where a continuum is bonded), 1 m/s,
/// run to `penetration` with history every 5 mm.
fn flowing(phi_deg: f64, density: f64, penalty: f64, penetration: f64) -> Scene {
    let mut s = scene(density, 1.0, penetration);
    s.plastic.friction_deg = phi_deg;
    s.plastic.tension = 1e12;
    s.layer.thickness = 20.0;
    s.layer.half_width = 20.0;
    s.contact.friction_deg = 0.0;
    s.contact.cohesion = 0.0;
    s.mesh.cells = Cells::Mixed;
    s.mesh.jitter = 0.2;
    s.numerics.strain = StrainMeasure::Log;
    s.bond.penalty_factor = penalty;
    s.mesh.continuum = Continuum::Conforming;
    s.run.output_interval = 0.005;
    s
}

/// Peak of the interval-mean pressure, Pa, and its penetration, m.
fn peak(history: &[HistoryRow]) -> (f64, f64) {
    history
        .iter()
        .map(|r| (r.pressure_mean, r.penetration))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// Plastic power per unit punch speed over the history rows with penetration in `[a, b]` (m):
/// `ΔD / (b_half Δδ)`, Pa (D the plastic dissipation): the pressure the work equation gives
/// for the mechanism, without the work that damping takes or elasticity stores.
fn plastic_pressure(history: &[HistoryRow], a: f64, b: f64, half_width: f64) -> f64 {
    window_rate(history, a, b, |r| r.plastic) / half_width
}

/// `ΔE/Δδ` of a ledger entry `energy` (J/m) between the first history row at penetration ≥ `a`
/// and the last at ≤ `b` (m), N/m.
fn window_rate(history: &[HistoryRow], a: f64, b: f64, energy: impl Fn(&HistoryRow) -> f64) -> f64 {
    let first = history.iter().find(|r| r.penetration >= a - 1e-9).unwrap();
    let last = history
        .iter()
        .rev()
        .find(|r| r.penetration <= b + 1e-9)
        .unwrap();
    (energy(last) - energy(first)) / (last.penetration - first.penetration)
}

/// The classical limit-load scene, small-deformation limit: [`flowing`] at density 2 with ten
/// times the paper's Young's modulus (E/c ≈ 23,000, so the mechanism forms after a few
/// millimetres, δ/B below 1%, and the geometry barely changes), `corner_levels` extra mesh levels
/// at the punch edge (the smallest element there is `h_f/2^k`, the refinement the singular corner
/// of the Prandtl fan needs), the step following the distortion, a roller far side (a half-space
/// cut at 20 m), punch speed `velocity`, run to `penetration` with history every `every` m.
fn stiff(phi_deg: f64, corner_levels: u32, velocity: f64, penetration: f64, every: f64) -> Scene {
    let mut s = flowing(phi_deg, 2.0, 50.0, penetration);
    if phi_deg > 0.0 {
        s.plastic.tension = s.plastic.cohesion / phi_deg.to_radians().tan();
    }
    s.material.young *= 10.0;
    s.mesh.corner_levels = corner_levels;
    s.numerics.track_distortion = true;
    s.layer.far_side = FarSide::Roller;
    s.indenter.velocity = velocity;
    s.run.end_time = 10.0 * penetration / velocity;
    s.run.output_interval = every / velocity;
    s
}

/// Interval-mean contact pressure over the history rows with penetration in `(a, b]` (m), Pa:
/// the external work over the window per unit punch advance and half-width.
fn contact_pressure(history: &[HistoryRow], a: f64, b: f64, half_width: f64) -> f64 {
    window_rate(history, a, b, |r| r.external_work) / half_width
}

/// Runs [`stiff`] and returns the work-equation pressure ([`plastic_pressure`]) and the contact
/// pressure ([`contact_pressure`]) over the penetration window `(a, b]`, as fractions of
/// `reference`, and the largest energy-balance error of the run.
fn stiff_limit(s: &Scene, a: f64, b: f64, reference: f64) -> (f64, f64, f64) {
    let out = Simulation::new(s).unwrap().run(&mut Silent);
    assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
    let half = 0.5 * s.indenter.width;
    let power = plastic_pressure(&out.history, a, b, half) / reference;
    let contact = contact_pressure(&out.history, a, b, half) / reference;
    let balance = out
        .history
        .iter()
        .map(|r| r.balance_error.abs())
        .fold(0.0, f64::max);
    eprintln!(
        "φ = {}°, corner levels {}: work-equation pressure {power:.3}, contact pressure {contact:.3} of the classical value over {a}-{b} m; {} elements, {} steps, {:.1} s; largest balance error {balance:.2e}",
        s.plastic.friction_deg,
        s.mesh.corner_levels,
        out.counters.elements_start,
        out.counters.steps,
        out.counters.wall_seconds
    );
    (power, contact, balance)
}

/// The corner-refinement series of a classical limit: [`stiff`] at friction angle `phi_deg`,
/// speed `velocity`, run to `window.1`, for each of `levels`; asserts every run's energy balance
/// within 1% and returns the work-equation and contact pressures over `window` (fractions of
/// the classical value), coarse to fine, after printing them with the observed order.
fn corner_series(
    phi_deg: f64,
    levels: [u32; 3],
    velocity: f64,
    window: (f64, f64),
    every: f64,
) -> (Vec<f64>, Vec<f64>) {
    let reference = prandtl(1.5e6, phi_deg);
    let (mut p, mut c) = (Vec::new(), Vec::new());
    for k in levels {
        let s = stiff(phi_deg, k, velocity, window.1, every);
        let (power, contact, balance) = stiff_limit(&s, window.0, window.1, reference);
        assert!(
            balance < 0.01,
            "energy balance error {balance} at corner level {k}"
        );
        p.push(power);
        c.push(contact);
    }
    let order = ((p[0] - p[1]) / (p[1] - p[2])).log2();
    eprintln!(
        "φ = {phi_deg}°: work-equation pressures {p:?}, contact {c:?}, observed order {order:.2}"
    );
    (p, c)
}

/// Tresca's (2 + π)c in the small-deformation limit, converged by refining the singular punch
/// corner. On the stiff layer of [`stiff`] at 0.3 m/s, with corner levels 1, 2 and 3 (smallest
/// element 1/16, 1/32 and 1/64 m), over 3–6 mm of penetration (after the mechanism has formed):
///
/// * the work-equation pressure (the plastic power per unit punch speed, the quantity of the
///   upper-bound theorem) falls monotonically with refinement and lies within 5% of (2 + π)c
///   at the finest level (the 5%, at the finest mesh of a doubling series);
/// * the contact pressure falls monotonically too and stays above (2 + π)c;
/// * the energy balance closes within 1% throughout.
///
/// Measured: work-equation pressure 1.055, 1.021 and 1.004 (2 + π)c, observed order 0.95; contact
/// pressure 1.078, 1.045 and 1.030; balance error below 2.4e-4; 0.8, 2.0 and 4.5 s. The gap
/// between the two pressures is Cundall's local damping, which the quasi-static limit removes.
/// The bonded continuum of the same cells gave 1.076, 1.049 and 1.032 (order 0.71; its plastic
/// power then booked with the first-order `½(σ_tr + σ_new) : Δεp`, see `tests/material.rs`) and
/// contact pressures 1.099, 1.074 and 1.057, at 20 times the steps.
#[test]
fn tresca_limit_converges_at_the_corner() {
    let (p, c) = corner_series(0.0, [1, 2, 3], 0.3, (0.003, 0.006), 0.001);
    assert!(p[0] > p[1] && p[1] > p[2], "not converging: {p:?}");
    assert!(c[0] > c[1] && c[1] > c[2], "contact not converging: {c:?}");
    assert!(c[2] > 1.0, "contact pressure below (2+π)c: {c:?}");
    assert!(p[2] < 1.05, "not within 5% at the finest level: {p:?}");
}

/// Tresca (φ = 0) on mixed crossed triangles with one extra mesh level at the punch edge and the
/// step following the distortion: the limit plateau converges towards (2 + π)c = 7.71 MPa with
/// refinement. Over 5 cm of penetration at densities 2, 4 and 8 (h = 0.25, 0.125, 0.0625 m):
///
/// * the peak of the interval-mean pressure falls monotonically with refinement and is at least
///   (2 + π)c at every density (the discrete mechanism is an upper bound);
/// * it is a plateau: the pressure at 5 cm is at least 95% of the peak;
/// * the plastic power over 3–5 cm (the work equation, [`plastic_pressure`]) falls
///   monotonically too;
/// * at density 8 the peak is below 1.11 and the plastic power below 1.08 times (2 + π)c.
///
/// Measured: peaks 1.159, 1.115 and 1.101 × (2 + π)c (observed order 1.65); plastic power 1.088,
/// 1.058 and 1.048; 1.5, 6.4 and 42 s. The density-8 bounds sit about 1% above the measured
/// values, as regression guards. (The bonded continuum of the same cells: peaks 1.168, 1.117 and
/// 1.099, plastic power 1.121, 1.080 and 1.068 with the first-order dissipation booking.) At this stiffness the load is not the small-deformation limit
/// ([`tresca_limit_converges_at_the_corner`] is): the pressure under the inner 70% of the punch
/// is (2 + π)c to 0.1% at 5 cm (`examples/punch` with `PROFILE=1`), and the excess sits
/// under the outer 0.1 m, where the material is pushed round the corner and up the punch side.
/// The load rises with penetration (1.064 at 2–3 cm, 1.099 at 5 cm), as large-deformation
/// analyses of a punch on weightless Tresca material find (the embedment and the heaved lip lift
/// the mechanism), and at 1 m/s Cundall's local damping takes 1–4% of the work (under 1% at
/// 0.5 m/s). Without the corner level density 8 peaks at 1.13; squares give 6.6× and 4.4× at
/// densities 4 and 8 and still rise.
#[test]
fn mixed_tresca_plateau_converges() {
    let reference = prandtl(1.5e6, 0.0);
    let (mut peaks, mut powers) = (Vec::new(), Vec::new());
    for density in [2.0, 4.0, 8.0] {
        let mut s = flowing(0.0, density, 50.0, 0.05);
        s.mesh.corner_levels = 1;
        s.numerics.track_distortion = true;
        let out = Simulation::new(&s).unwrap().run(&mut Silent);
        assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
        let (p, at) = peak(&out.history);
        let end = out.history.last().unwrap().pressure_mean;
        let power = plastic_pressure(&out.history, 0.03, 0.05, 0.5 * s.indenter.width);
        eprintln!(
            "Tresca, mixed, density {density}: peak {:.3} MPa = {:.3} (2+π)c at {at:.3} m; at 5 cm {:.3} of the peak; plastic power over 3-5 cm {:.3} (2+π)c; {} elements, {:.1} s",
            p / 1e6,
            p / reference,
            end / p,
            power / reference,
            out.counters.elements_start,
            out.counters.wall_seconds
        );
        assert!(p >= reference, "below (2+π)c at density {density}: {p}");
        assert!(
            end >= 0.95 * p,
            "no plateau at density {density}: {end} after {p}"
        );
        peaks.push(p);
        powers.push(power);
    }
    assert!(
        peaks[0] > peaks[1] && peaks[1] > peaks[2],
        "not falling with refinement: {peaks:?}"
    );
    assert!(
        powers[0] > powers[1] && powers[1] > powers[2],
        "plastic power not falling with refinement: {powers:?}"
    );
    assert!(peaks[2] < 1.11 * reference, "density 8: {}", peaks[2]);
    assert!(
        powers[2] < 1.06 * reference,
        "density 8 plastic power: {}",
        powers[2]
    );
}

/// The verification domain is large enough for the dilating φ = 30° mechanism once its far side
/// is a roller, as for a half-space: at density 2 on mixed cells, the peak of the interval-mean
/// pressure over 0.1 m on a 40 m × 40 m layer is within 1% of the one on the 20 m × 20 m layer of
/// the limit-load study. With a free far side (a floe of half-width 20 m) the dilation pushes
/// the edge out and the same punch carries at least 8% less.
///
/// Measured: 58.02 and 57.73 MPa (1.283 and 1.277 c N_c, −0.5%, peaks at 8 and 9 cm) with the
/// roller; 49.4 MPa (1.092) on the free 20 m layer (bonded continuum: 57.64, 57.49 and 48.5 MPa). At the paper's stiffness the pressure
/// reaches c N_c only after 4–5 cm, when the geometry has changed: the classical value is checked
/// on a stiffer layer ([`prandtl_bearing_capacity`]). Before the mixed cells shared
/// their plastic volumetric strain the roller runs rose to 1.432 and 1.428 and kept rising.
#[test]
fn prandtl_domain_is_large_enough_with_a_roller() {
    let run = |size: f64, far_side: FarSide| {
        let mut s = flowing(30.0, 2.0, 50.0, 0.1);
        s.plastic.tension = s.plastic.cohesion / 30f64.to_radians().tan();
        s.layer.thickness = size;
        s.layer.half_width = size;
        s.layer.far_side = far_side;
        s.numerics.track_distortion = true;
        s.run.output_interval = 0.01;
        let out = Simulation::new(&s).unwrap().run(&mut Silent);
        assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
        let (p, at) = peak(&out.history);
        eprintln!(
            "φ = 30°, {size} m layer, far side {far_side:?}: peak {:.2} MPa = {:.3} c N_c at {at:.3} m",
            p / 1e6,
            p / prandtl(1.5e6, 30.0)
        );
        p
    };
    let near = run(20.0, FarSide::Roller);
    let far = run(40.0, FarSide::Roller);
    let free = run(20.0, FarSide::Free);
    assert!((far / near - 1.0).abs() < 0.01, "{near} vs {far}");
    assert!(free < 0.92 * near, "free far side {free} vs roller {near}");
}

/// Plastic flow of a Tresca material conserves volume; with the logarithmic strain the cells that
/// flow keep it. Tresca punch at density 4 on mixed crossed triangles after 6 cm: in every mixing
/// cell (the triangles of one quadtree cell, which share their volumetric strain) holding an
/// element with an equivalent plastic strain above 0.2, the volumetric strain the cell's law sees,
/// the area mean `θ = Σ A ln det F / Σ A`, stays within 0.5% of zero (it is the elastic `p/K`,
/// of order 1e-3 at the punch). With the Biot strain `U − I` the same cells compact by more than
/// 1% on average, because an isochoric shear γ has `tr(U − I) ≈ γ²/4`, which the deviatoric
/// plastic strain leaves to the elastic strain, and the cell then shrinks to cancel it.
///
/// Measured: −0.0010 on average and −0.0016 at most with log (10 cells); −0.045 on average and
/// −0.099 at most with Biot (12 cells) (bonded continuum: −0.046 and −0.086 with Biot). (The cell's area `Σ A det F` itself may grow by a few per
/// cent, up to 1.8% here, since only the mean of the triangles' `ln det F` is constrained and the
/// exponential is convex.) On plain crossed triangles (no mixing, each triangle its own cell) the
/// mean area of the flowing elements is 0.999 (log) and 0.946 (Biot), and the Biot punch falls to
/// 0.7 of its peak by 10 cm.
#[test]
fn log_strain_keeps_plastic_flow_isochoric() {
    let mut mean_theta = Vec::new();
    for strain in [StrainMeasure::Log, StrainMeasure::Biot] {
        let mut s = flowing(0.0, 4.0, 50.0, 0.06);
        s.numerics.strain = strain;
        let mut sim = Simulation::new(&s).unwrap();
        let out = sim.run(&mut Silent);
        assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
        let el = sim.system().elements();
        // Cells are runs of consecutive elements with the same `cell`.
        let mut theta = Vec::new();
        let mut start = 0;
        while start < el.len() {
            let mut end = start + 1;
            while end < el.len() && el.cell[end] == el.cell[start] {
                end += 1;
            }
            let flows = (start..end).any(|i| el.plastic[i].equivalent_plastic_strain > 0.2);
            if flows {
                let sum: f64 = (start..end)
                    .map(|i| el.area[i] * el.f[i].determinant().ln())
                    .sum();
                let area: f64 = (start..end).map(|i| el.area[i]).sum();
                theta.push(sum / area);
            }
            start = end;
        }
        assert!(theta.len() >= 5, "too few flowing cells: {}", theta.len());
        let mean = theta.iter().sum::<f64>() / theta.len() as f64;
        let worst = theta
            .iter()
            .fold(0.0_f64, |a, &t| if t.abs() > a.abs() { t } else { a });
        eprintln!(
            "{strain:?}: {} flowing cells, mean volumetric strain {mean:.4}, largest {worst:.4}",
            theta.len()
        );
        if strain == StrainMeasure::Log {
            assert!(worst.abs() < 0.005, "log strain: volumetric strain {worst}");
        }
        mean_theta.push(mean);
    }
    assert!(
        mean_theta[1] < -0.01,
        "Biot strain: mean volumetric strain {}",
        mean_theta[1]
    );
}

/// The bonded continuum carries the limit load of the conforming one, whatever its penalty: the
/// plastic power per unit punch speed, `(dD/dδ)/b` (D the plastic dissipation, δ the
/// penetration, b the half-width) over 3–5 cm (Tresca, density 4, mixed crossed triangles), on the
/// bonded continuum at bond penalties 20 E and 200 E, is within 3% of the conforming continuum's,
/// which has no penalty in intact material (the limit of an infinitely stiff bond), and the two
/// penalties are within 3% of each other.
///
/// Measured: conforming 8.456 MPa; bonded 8.580 and 8.579 MPa at 20 and 200 E (+1.5%, −0.01%
/// between the penalties); the mean contact pressure over the last 2.5 cm is 8.768 MPa on the
/// conforming continuum and 8.73 and 8.78 MPa on the bonded one. (Before the dissipation was
/// booked as `σ_new : Δεp` the bonded plastic power read 8.593 and 8.588 MPa; over 50 → 500 E
/// it moved by 0.2% and the contact pressure by 7%, which is Cundall's local damping taking the
/// stiffer bonds' high-frequency motion, 5.6% of the work at 50 E and 9% at 500 E.)
#[test]
fn mixed_limit_load_is_penalty_independent() {
    let run = |continuum: Continuum, penalty: f64| {
        let mut s = flowing(0.0, 4.0, penalty, 0.05);
        s.mesh.continuum = continuum;
        let b = 0.5 * s.indenter.width;
        let mut sim = Simulation::new(&s).unwrap();
        let mut at = Vec::new();
        let mut force = Vec::new();
        for target in [0.03, 0.05] {
            while sim.penetration() < target {
                sim.system_mut().step().unwrap();
                force.push(sim.system().contacts().unwrap().indenter().force.y / b);
            }
            at.push((sim.penetration(), sim.system().energies().plastic));
        }
        let p = (at[1].1 - at[0].1) / (at[1].0 - at[0].0) / b;
        let n = force.len();
        let late = force[n / 2..].iter().sum::<f64>() / (n - n / 2) as f64;
        eprintln!(
            "{continuum:?}, penalty {penalty} E: plastic power pressure {:.3} MPa, mean contact pressure over the second half {:.3} MPa, {n} steps",
            p / 1e6,
            late / 1e6
        );
        p
    };
    let conforming = run(Continuum::Conforming, 50.0);
    let soft = run(Continuum::Bonded, 20.0);
    let stiff = run(Continuum::Bonded, 200.0);
    assert!(
        (stiff / soft - 1.0).abs() < 0.03,
        "penalty dependence: {soft} at 20 E, {stiff} at 200 E"
    );
    for (penalty, p) in [(20, soft), (200, stiff)] {
        assert!(
            (p / conforming - 1.0).abs() < 0.03,
            "bonded at {penalty} E: {p}, conforming {conforming}"
        );
    }
}
