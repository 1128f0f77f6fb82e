//! Verification of the elastic indentation scene: a rigid, flat, smooth indenter pressing the top of
//! the half layer (base fixed, symmetry roller at x = 0). Failure is not built yet, so every run is
//! elastic and undamped.
//!
//! Each test is one physical claim; its doc comment states the claim, the reference value and the
//! tolerance. Numbers worth reporting are printed with `--nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::math::{Real, Vec2};
use solver::observer::{HistoryRow, Silent};
use solver::{Scene, Simulation, Status};
use std::f64::consts::FRAC_2_PI;
use std::sync::OnceLock;

/// The paper's B = 1 m indenter on a reduced layer `side × side` (m), at the given mesh density.
/// With the default fine zone (3 b = 1.5 m) the mesh under and around the indenter is the paper's;
/// only the graded far field is smaller, and elastic waves cross it in a couple of milliseconds.
fn small_layer(side: Real, density: Real) -> Scene {
    let mut scene = Scene::paper(1.0).elastic();
    scene.layer.thickness = side;
    scene.layer.half_width = side;
    scene.mesh.density = density;
    scene
}

/// Every floating-point field of a history row.
fn row_values(r: &HistoryRow) -> [Real; 12] {
    [
        r.time,
        r.penetration,
        r.force,
        r.pressure,
        r.contact_length,
        r.kinetic,
        r.elastic,
        r.contact,
        r.external_work,
        r.damping,
        r.friction,
        r.balance_error,
    ]
}

/// Undamped elastic run of the paper's scene (B = 1 m, H = W = 60 m, density 10) for 0.05 s
/// (5 mm of penetration, about 35k steps). Claims: the run finishes (status `Finished`, last row at
/// the end time) with every history value finite and a positive indenter force; the relative
/// energy-balance error `|K + U + contact + D + friction − W − E₀| / max energy` is below 2% at every
/// history row (leapfrog with the product-form kinetic energy conserves the balance to round-off for
/// a linear system, so 2% leaves room only for the corotational nonlinearity and the contact
/// detection); and the contact dissipation `friction` is never below −1% of the external work: the
/// smooth penalty indenter neither creates nor destroys more than 1% of the work it does.
#[test]
fn paper_scene_elastic_run_closes_energy_balance() {
    let mut scene = Scene::paper(1.0).elastic();
    scene.run.end_time = 0.05;
    let mut sim = Simulation::new(&scene).unwrap();
    let out = sim.run(&mut Silent);
    let c = out.counters;
    let last = *out.history.last().unwrap();
    let worst_error = out
        .history
        .iter()
        .map(|r| r.balance_error)
        .fold(0.0, Real::max);
    let worst_friction = out
        .history
        .iter()
        .filter(|r| r.external_work > 0.0)
        .map(|r| r.friction / r.external_work)
        .fold(Real::INFINITY, Real::min);
    eprintln!(
        "paper scene: {} elements, {} steps of dt = {:.4e} s, t = {:.4} s, penetration {:.3} mm, \
         pressure {:.3} MPa, wall {:.2} s, {:.3e} element-steps/s",
        c.elements_start,
        c.steps,
        c.dt,
        last.time,
        last.penetration * 1e3,
        last.pressure / 1e6,
        c.wall_seconds,
        c.element_steps_per_second
    );
    eprintln!(
        "paper scene: {} rows, worst balance error {worst_error:.3e}, \
         most negative friction / W {worst_friction:.3e}, external work {:.4e} J/m",
        out.history.len(),
        last.external_work
    );
    assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
    assert!(last.time >= scene.run.end_time, "last row at {}", last.time);
    assert!(last.force > 0.0 && last.external_work > 0.0, "{last:?}");
    for r in &out.history {
        assert!(row_values(r).iter().all(|v| v.is_finite()), "{r:?}");
        assert!(
            r.balance_error < 0.02,
            "balance error {:e} at t = {}",
            r.balance_error,
            r.time
        );
        assert!(
            r.friction >= -0.01 * r.external_work.abs(),
            "contact created energy: friction {:e} J/m, work {:e} J/m at t = {}",
            r.friction,
            r.external_work,
            r.time
        );
    }
}

/// The state at the end of a run of exactly `steps` steps.
struct StepState {
    /// Total momentum Σ m v at the last half step, kg·m/s per m.
    momentum: Vec2,
    /// Force of the layer on the indenter, from the last step's force evaluation, N/m.
    indenter: Vec2,
    /// Force of the layer on the ground: [fixed base, symmetry roller], same evaluation, N/m.
    reactions: [Vec2; 2],
    history: Vec<HistoryRow>,
}

/// Runs `scene` for exactly `steps` steps of `dt`: the loop stops at the first `t ≥ end_time`, so
/// `end_time = (steps − ½) dt` is reached after `steps` steps.
fn run_steps(scene: &Scene, dt: Real, steps: u64) -> StepState {
    let mut scene = scene.clone();
    scene.run.end_time = (steps as Real - 0.5) * dt;
    let mut sim = Simulation::new(&scene).unwrap();
    let out = sim.run(&mut Silent);
    assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
    assert_eq!(out.counters.steps, steps);
    assert_eq!(out.counters.dt, dt);
    let sys = sim.system();
    StepState {
        momentum: sys.momentum(),
        indenter: sys.contacts().unwrap().indenter().force,
        reactions: sys.boundary().reactions,
        history: out.history,
    }
}

/// Global momentum balance of the layer. Signs: `indenter_force` is the force of the layer on the
/// indenter and `reactions` the forces of the layer on the ground, so the indenter and the ground
/// push the layer with `−indenter_force − Σ reactions` (gravity is off), and Newton's second law for
/// the layer reads `indenter_force + R_base + R_roller + dP/dt = 0`.
///
/// `Simulation::run` cannot be resumed (it stops at `run.end_time`, and the scene is private), but
/// the solver is deterministic, so runs of the same scene to n − 1 − k, n − 1, n and n + k steps
/// follow the same trajectory (checked: the shorter run's history rows equal the longer run's). The
/// case is the B = 1 m indenter on a 5 m × 5 m layer (b/H = 0.1, density 10), n ≈ 0.02 s / dt
/// (2 mm of penetration, ten P-wave transits H/c_p of the layer): loading is quasi-static in the
/// sense that the force grows smoothly with penetration, but the undamped layer keeps reverberating,
/// so inertia is not negligible (it is printed: several percent of the load horizontally) and must
/// be in the balance.
///
/// Momenta live at half steps: after m steps `P_m = Σ m v_{m−½}`, and the stored forces are those
/// of the m-th step, at x_{m−1}. Claims:
/// * one-step central difference, `dP/dt ≈ (P_n − P_{n−1}) / dt`, centred on the force evaluation:
///   the balance closes in both components to 1e-9 of the vertical load (it is exact up to
///   round-off, ~1e-14; a reaction or indenter force off by one step would leave ~1e-4);
/// * window of 2k + 1 = 41 steps, `(P_{n+k} − P_{n−1−k}) / ((2k+1) dt)`: closes to 1% of the load.
///   This estimate is the force averaged over 59 µs, far shorter than the layer's lowest wave
///   periods (4H/c_p ≈ 8 ms), so the low-frequency inertia of the reverberating layer is captured;
///   what it misses is the element-scale, step-to-step ripple of the contact and support forces,
///   which is expected at the sub-percent level. The horizontal inertia (printed) is about ten times
///   this bound at the chosen instant, so a balance that ignored or mis-signed it would fail.
#[test]
fn global_force_balance_closes() {
    let scene = small_layer(5.0, 10.0);
    let dt = Simulation::new(&scene)
        .unwrap()
        .system()
        .clone()
        .time_step();
    let n = (0.02 / dt).round() as u64;
    let k = 20;
    let start = std::time::Instant::now();
    let before = run_steps(&scene, dt, n - 1);
    let now = run_steps(&scene, dt, n);
    let early = run_steps(&scene, dt, n - 1 - k);
    let late = run_steps(&scene, dt, n + k);
    let wall = start.elapsed().as_secs_f64();

    // Same trajectory: every row the shorter run wrote before its final row is in the longer run.
    for (short, long) in [(&before, &now), (&early, &late)] {
        let rows = short.history.len() - 1;
        assert!(rows > 10, "{rows} rows");
        assert_eq!(short.history[..rows], long.history[..rows]);
    }

    let load = now.indenter.y;
    assert!(load > 0.0, "indenter force {load}");
    let statics = now.indenter + now.reactions[0] + now.reactions[1];
    let inertia_1 = (now.momentum - before.momentum) / dt;
    let inertia_k = (late.momentum - early.momentum) / ((2 * k + 1) as Real * dt);
    let residual_1 = statics + inertia_1;
    let residual_k = statics + inertia_k;
    eprintln!(
        "force balance at step {n} (t = {:.4} s), 4 runs in {wall:.2} s: indenter {:.5e} N/m, \
         base reaction ({:.5e}, {:.5e}), roller reaction ({:.5e}, {:.5e})",
        n as Real * dt,
        load,
        now.reactions[0].x,
        now.reactions[0].y,
        now.reactions[1].x,
        now.reactions[1].y
    );
    let rel = |v: Vec2| format!("({:+.3e}, {:+.3e})", v.x / load, v.y / load);
    eprintln!(
        "force balance / load (x, y): without inertia {}, inertia (1 step) {}, \
         residual (1 step) {}, inertia ({} steps) {}, residual ({} steps) {}",
        rel(statics),
        rel(inertia_1),
        rel(residual_1),
        2 * k + 1,
        rel(inertia_k),
        2 * k + 1,
        rel(residual_k)
    );
    assert!(
        residual_1.x.abs() < 1e-9 * load && residual_1.y.abs() < 1e-9 * load,
        "one-step residual {residual_1:?} N/m for a load of {load:e} N/m"
    );
    assert!(
        residual_k.x.abs() < 1e-2 * load && residual_k.y.abs() < 1e-2 * load,
        "windowed residual {residual_k:?} N/m for a load of {load:e} N/m"
    );
}

/// One elastic indentation of the 5 m layer at one mesh density, to t = 0.02 s.
struct LayerRun {
    density: Real,
    elements: usize,
    steps: u64,
    dt: Real,
    wall: Real,
    penetration: Real,
    /// Vertical force of the layer on the indenter, N/m.
    force: Real,
    /// Contact points on the indenter face, sorted by x: (x m, normal force N/m, length m).
    points: Vec<(Real, Real, Real)>,
}

const DENSITIES: [Real; 3] = [5.0, 10.0, 20.0];

/// The runs at densities 5, 10, 20 shared by the convergence and pressure-profile tests: B = 1 m on
/// a 5 m × 5 m layer (the paper's fine zone, a smaller graded far field, so density 20 costs ≈ 5 s),
/// 0.02 s at 0.1 m/s (2 mm of penetration).
fn layer_runs() -> &'static [LayerRun] {
    static RUNS: OnceLock<Vec<LayerRun>> = OnceLock::new();
    RUNS.get_or_init(|| {
        DENSITIES
            .iter()
            .map(|&density| {
                let mut scene = small_layer(5.0, density);
                scene.run.end_time = 0.02;
                let mut sim = Simulation::new(&scene).unwrap();
                let out = sim.run(&mut Silent);
                assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
                let contacts = sim.system().contacts().unwrap();
                let mut points = contacts.indenter().points.clone();
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                LayerRun {
                    density,
                    elements: out.counters.elements_start,
                    steps: out.counters.steps,
                    dt: out.counters.dt,
                    wall: out.counters.wall_seconds,
                    penetration: sim.penetration(),
                    force: contacts.indenter().force.y,
                    points,
                }
            })
            .collect()
    })
}

/// Mesh convergence of the elastic force–penetration response: the secant stiffness k = F/d at
/// d = 2 mm (t = 0.02 s; F/d removes the < v·dt differences in penetration between the meshes) on
/// the 5 m layer at densities 5, 10, 20 (the domain is reduced from the paper's 60 m so that density
/// 20 fits in the test suite; the same domain for all three). Claims: the differences shrink,
/// |k10 − k5| > |k20 − k10| (the observed order log2 of their ratio is printed, with the Richardson
/// extrapolation), and the finest difference |k20 − k10| / k20 is below M/(M + p_b) = 3.1%, the
/// uniform stiffness error the default bond penalty already makes (apparent modulus
/// 1/(1/M + 1/p_b) instead of the plane-strain modulus M): refining beyond the paper's density 10
/// must change the answer by less than the penalty model does.
#[test]
fn elastic_force_penetration_converges_with_mesh() {
    let runs = layer_runs();
    let k: Vec<Real> = runs.iter().map(|r| r.force / r.penetration).collect();
    for (r, k) in runs.iter().zip(&k) {
        eprintln!(
            "density {:>2}: {} elements, {} steps of dt = {:.4e} s, wall {:.2} s, \
             penetration {:.5} mm, force {:.5e} N/m, F/d {:.5e} N/m²",
            r.density,
            r.elements,
            r.steps,
            r.dt,
            r.wall,
            r.penetration * 1e3,
            r.force,
            k
        );
    }
    let (d1, d2) = (k[1] - k[0], k[2] - k[1]);
    let order = (d1.abs() / d2.abs()).log2();
    let extrapolated = k[2] + d2 / (2.0_f64.powf(order) - 1.0);
    eprintln!(
        "F/d differences: density 5→10 {:+.3}%, 10→20 {:+.3}% (of k20); observed order {order:.3}; \
         Richardson limit {extrapolated:.5e} N/m², density 10 off it by {:+.3}%, density 20 by {:+.3}%",
        100.0 * d1 / k[2],
        100.0 * d2 / k[2],
        100.0 * (k[1] / extrapolated - 1.0),
        100.0 * (k[2] / extrapolated - 1.0)
    );
    let scene = Scene::paper(1.0).elastic();
    let m = scene.material.p_wave_modulus();
    let pb = scene.bond.penalty_factor * scene.material.young;
    let bound = m / (m + pb);
    assert!(k.iter().all(|k| k.is_finite() && *k > 0.0), "{k:?}");
    assert!(
        d1.abs() > d2.abs(),
        "differences do not shrink: {d1:e}, {d2:e}"
    );
    assert!(
        d2.abs() / k[2] < bound,
        "density 10→20 changes F/d by {:.3}% (bound {:.3}%)",
        100.0 * d2.abs() / k[2],
        100.0 * bound
    );
}

/// Mean pressure of the points in `lo·b ≤ x < hi·b` (total force over total tributary length).
fn band_pressure(points: &[(Real, Real, Real)], b: Real, lo: Real, hi: Real) -> Real {
    let (f, l) = points
        .iter()
        .filter(|p| p.0 >= lo * b && (p.0 < hi * b || hi >= 1.0))
        .fold((0.0, 0.0), |(f, l), p| (f + p.1, l + p.2));
    f / l
}

/// The rigid flat punch's pressure concentrates at its edge. For a smooth rigid punch on an
/// elastic half-plane (Sadowsky), p(x) = P / (π sqrt(b² − x²)); over a band [lo, hi]·b its mean
/// relative to the mean pressure P/(2b) is (2/π)(asin hi − asin lo)/(hi − lo): 0.641 for the inner
/// 20% (2/π = 0.637 at the centre), 0.669, 0.738, 0.903, 2.048 for the next bands out. From the contact
/// points on the indenter face at d = 2 mm (5 m layer, b/H = 0.1, close to the half-plane; densities
/// 5, 10, 20, the runs of the convergence test), with pressure = force / tributary length and the
/// mean = Σ force / b. Claims, at every density: the five 20% band pressures rise strictly towards
/// the edge, the outer band is above the mean and the inner band below it; the inner-band-to-mean
/// ratio lies in [0.5, 0.85] (the analytic 0.641, −20%/+33%: the penalty contact (compliance h/K)
/// and the finite layer make the profile more uniform, i.e. raise the ratio towards 1, while a few
/// cells across the edge singularity can over- or under-load the edge; 0.85 still excludes a
/// near-uniform profile); and the ratio approaches 0.641 as the mesh is refined (its distance to
/// 0.641 decreases from density 5 to 10 to 20).
#[test]
fn flat_punch_pressure_concentrates_at_edge() {
    let b = 0.5 * Scene::paper(1.0).indenter.width;
    let bands: [Real; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
    let analytic: Vec<Real> = bands
        .windows(2)
        .map(|w| FRAC_2_PI * (w[1].asin() - w[0].asin()) / (w[1] - w[0]))
        .collect();
    eprintln!("analytic band pressure / mean: {analytic:.3?}");
    let mut distances = Vec::new();
    for r in layer_runs() {
        let total: Real = r.points.iter().map(|p| p.1).sum();
        let mean = total / b;
        let profile: Vec<Real> = bands
            .windows(2)
            .map(|w| band_pressure(&r.points, b, w[0], w[1]) / mean)
            .collect();
        eprintln!(
            "density {:>2}: {} points, mean pressure {:.4} MPa (indenter force / b {:.4} MPa), \
             band pressure / mean {profile:.3?}",
            r.density,
            r.points.len(),
            mean / 1e6,
            r.force / b / 1e6
        );
        let line: Vec<String> = r
            .points
            .iter()
            .map(|p| format!("{:.4}:{:.3}", p.0 / b, p.1 / p.2 / 1e6))
            .collect();
        eprintln!("density {:>2}: x/b:p[MPa] {}", r.density, line.join(" "));
        assert!(
            profile.iter().all(|p| p.is_finite()),
            "empty band: {profile:?}"
        );
        assert!(
            profile.windows(2).all(|w| w[1] > w[0]),
            "density {}: band pressures do not rise towards the edge: {profile:?}",
            r.density
        );
        let (inner, outer) = (profile[0], profile[4]);
        assert!(
            inner < 1.0 && outer > 1.0,
            "density {}: inner {inner}, outer {outer}",
            r.density
        );
        assert!(
            (0.5..=0.85).contains(&inner),
            "density {}: centre / mean {inner:.3}, analytic {:.3}",
            r.density,
            analytic[0]
        );
        distances.push((inner - analytic[0]).abs());
    }
    eprintln!("|centre/mean − analytic| by density: {distances:.4?}");
    assert!(
        distances.windows(2).all(|w| w[1] < w[0]),
        "centre / mean does not approach the analytic value: {distances:?}"
    );
}
