//! Verification of the elastic indentation scene: a rigid, flat, smooth indenter pressing the top of
//! the half layer (base fixed, symmetry roller at x = 0). Failure is not built yet, so every run is
//! elastic and undamped.
//!
//! Each test is one physical claim; its doc comment states the claim, the reference value and the
//! tolerance. Numbers worth reporting are printed with `--nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::math::{Real, Vec2};
use solver::observer::{HistoryRow, Silent};
use solver::{Cells, Continuum, Scene, Simulation, Status, StrainMeasure};
use std::f64::consts::FRAC_2_PI;
use std::sync::OnceLock;

/// The paper's B = 1 m indenter on a reduced layer `side × side` (m) of bonded squares
/// ([`Scene::bonded_squares`]), at the given mesh density.
/// With the default fine zone (3 b = 1.5 m) the mesh under and around the indenter is the paper's;
/// only the graded far field is smaller, and elastic waves cross it in a couple of milliseconds.
fn small_layer(side: Real, density: Real) -> Scene {
    let mut scene = Scene::paper(1.0).bonded_squares().elastic();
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

/// Undamped elastic run of the paper's scene (B = 1 m, H = W = 60 m, density 10) on bonded squares
/// (`conforming.rs` has the conforming continuum's) for 0.05 s
/// (5 mm of penetration, about 35k steps). Claims: the run finishes (status `Finished`, last row at
/// the end time) with every history value finite and a positive indenter force; the relative
/// energy-balance error `|K + U + contact + D + friction − W − E₀| / max energy` is below 2% at every
/// history row (leapfrog with the product-form kinetic energy conserves the balance to round-off for
/// a linear system, so 2% leaves room only for the corotational nonlinearity and the contact
/// detection); and the contact dissipation `friction` is never below −1% of the external work: the
/// smooth penalty indenter neither creates nor destroys more than 1% of the work it does.
#[test]
fn paper_scene_elastic_run_closes_energy_balance() {
    let mut scene = Scene::paper(1.0).bonded_squares().elastic();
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
    /// Its mean over the last output interval (1 ms), N/m.
    mean_force: Real,
    /// The penetration at the middle of that interval, m.
    mean_penetration: Real,
    /// Contact points on the indenter face, sorted by x: (x m, normal force N/m, length m).
    points: Vec<(Real, Real, Real)>,
}

const DENSITIES: [Real; 3] = [5.0, 10.0, 20.0];

/// The runs at densities 5, 10, 20 shared by the convergence and pressure-profile tests: B = 1 m on
/// a 5 m × 5 m layer (the paper's fine zone, a smaller graded far field, so density 20 costs ≈ 5 s),
/// 0.02 s at 0.1 m/s (2 mm of penetration); on the paper's squares (bonded), or with `conforming`
/// on the calibrated preset's cells (mixed crossed triangles, jitter 0.2, logarithmic strain) on
/// the conforming continuum.
fn layer_runs_on(conforming: bool) -> &'static [LayerRun] {
    static BONDED: OnceLock<Vec<LayerRun>> = OnceLock::new();
    static CONFORMING: OnceLock<Vec<LayerRun>> = OnceLock::new();
    let cache = if conforming { &CONFORMING } else { &BONDED };
    cache.get_or_init(|| {
        DENSITIES
            .iter()
            .map(|&density| {
                let mut scene = small_layer(5.0, density);
                scene.run.end_time = 0.02;
                if conforming {
                    scene.mesh.cells = Cells::Mixed;
                    scene.mesh.jitter = 0.2;
                    scene.numerics.strain = StrainMeasure::Log;
                    scene.mesh.continuum = Continuum::Conforming;
                }
                if conforming {
                    conforming_run(&scene, density)
                } else {
                    let mut sim = Simulation::new(&scene).unwrap();
                    let out = sim.run(&mut Silent);
                    assert_eq!(out.status, Status::Finished, "{:?}", out.reason);
                    let contacts = sim.system().contacts().unwrap();
                    let last = out.history.last().unwrap();
                    let interval = scene.run.output_interval;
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
                        mean_force: last.pressure_mean * 0.5 * scene.indenter.width,
                        mean_penetration: sim.penetration()
                            - 0.5 * interval * scene.indenter.velocity,
                        points,
                    }
                }
            })
            .collect()
    })
}

/// A conforming run of `scene` to its end time, stepped by hand so that the contact points'
/// forces can be averaged over its last output interval (1 ms, about 100 to 500 steps): the
/// lumped nodes under the stiff contact penalty ring at the step's frequency, undamped, so one
/// instant's point forces scatter by several per cent about their mean. `points` then holds the
/// mean force of each point (the points are the face nodes in contact, sorted by x; a sample
/// whose number of points differs from the last instant's is left out).
fn conforming_run(scene: &Scene, density: Real) -> LayerRun {
    let mut sim = Simulation::new(scene).unwrap();
    let start = std::time::Instant::now();
    let (end, interval) = (scene.run.end_time, scene.run.output_interval);
    let mut samples: Vec<Vec<(Real, Real, Real)>> = Vec::new();
    let (mut force_sum, mut pen_sum, mut n) = (0.0, 0.0, 0.0);
    while sim.system().time() < end {
        sim.system_mut().step().unwrap();
        if sim.system().time() >= end - interval {
            let c = sim.system().contacts().unwrap().indenter();
            let mut p = c.points.clone();
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
            samples.push(p);
            force_sum += c.force.y;
            pen_sum += sim.penetration();
            n += 1.0;
        }
    }
    let last = samples.last().unwrap().clone();
    let same: Vec<&Vec<(Real, Real, Real)>> =
        samples.iter().filter(|p| p.len() == last.len()).collect();
    let points = (0..last.len())
        .map(|j| {
            let f = same.iter().map(|p| p[j].1).sum::<Real>() / same.len() as Real;
            (last[j].0, f, last[j].2)
        })
        .collect();
    let sys = sim.system_mut();
    LayerRun {
        density,
        elements: sys.elements().len(),
        steps: sys.steps(),
        dt: sys.time_step(),
        wall: start.elapsed().as_secs_f64(),
        penetration: sim.penetration(),
        force: sim.system().contacts().unwrap().indenter().force.y,
        mean_force: force_sum / n,
        mean_penetration: pen_sum / n,
        points,
    }
}

/// The squares' runs ([`layer_runs_on`]).
fn layer_runs() -> &'static [LayerRun] {
    layer_runs_on(false)
}

/// Mesh convergence of the elastic force–penetration response: the secant stiffness k = F/d at
/// d = 2 mm (t = 0.02 s; F/d removes the < v·dt differences in penetration between the meshes) on
/// bonded squares on the 5 m layer at densities 5, 10, 20 (the domain is reduced from the paper's 60 m so that density
/// 20 fits in the test suite; the same domain for all three). Claims: the differences shrink,
/// |k10 − k5| > |k20 − k10| (the observed order log2 of their ratio is printed, with the Richardson
/// extrapolation), and the finest difference |k20 − k10| / k20 is below M/(M + p_b) = 3.1%, the
/// uniform stiffness error the default bond penalty already makes (apparent modulus
/// 1/(1/M + 1/p_b) instead of the plane-strain modulus M): refining beyond the paper's density 10
/// must change the answer by less than the penalty model does.
#[test]
fn elastic_force_penetration_converges_with_mesh() {
    let scene = Scene::paper(1.0).bonded_squares().elastic();
    let m = scene.material.p_wave_modulus();
    let pb = scene.bond.penalty_factor * scene.material.young;
    force_penetration_converges(layer_runs(), m / (m + pb), false);
}

/// The claims of [`elastic_force_penetration_converges_with_mesh`] on `runs`: the secant
/// stiffnesses are finite and positive, their differences shrink with refinement, and the finest
/// one is below `bound` of k20; returns the stiffnesses, coarse to fine. With `mean` the stiffness
/// is the mean force over the last output interval over the penetration at its middle, else the
/// force and penetration at the end.
fn force_penetration_converges(runs: &[LayerRun], bound: Real, mean: bool) -> Vec<Real> {
    let k: Vec<Real> = runs
        .iter()
        .map(|r| {
            if mean {
                r.mean_force / r.mean_penetration
            } else {
                r.force / r.penetration
            }
        })
        .collect();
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
    k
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
    punch_profile_is_sadowskys(layer_runs());
}

/// Sadowsky's band-mean pressures over the mean, for the five 20% bands of the half-width (centre
/// to edge), and the bands' bounds: `(2/π)(asin hi − asin lo)/(hi − lo)`.
fn sadowsky_bands() -> ([Real; 6], Vec<Real>) {
    let bands: [Real; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
    let analytic = bands
        .windows(2)
        .map(|w| FRAC_2_PI * (w[1].asin() - w[0].asin()) / (w[1] - w[0]))
        .collect();
    (bands, analytic)
}

/// The band-mean pressures of a run over its mean pressure (Σ point force / b), centre to edge.
fn band_profile(r: &LayerRun, b: Real, bands: &[Real; 6]) -> Vec<Real> {
    let total: Real = r.points.iter().map(|p| p.1).sum();
    let mean = total / b;
    bands
        .windows(2)
        .map(|w| band_pressure(&r.points, b, w[0], w[1]) / mean)
        .collect()
}

/// The claims of [`flat_punch_pressure_concentrates_at_edge`] on `runs`; returns the inner
/// band's distance to the analytic ratio at each density, coarse to fine.
fn punch_profile_is_sadowskys(runs: &[LayerRun]) -> Vec<Real> {
    let b = 0.5 * Scene::paper(1.0).indenter.width;
    let bands: [Real; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
    let analytic: Vec<Real> = bands
        .windows(2)
        .map(|w| FRAC_2_PI * (w[1].asin() - w[0].asin()) / (w[1] - w[0]))
        .collect();
    eprintln!("analytic band pressure / mean: {analytic:.3?}");
    let mut distances = Vec::new();
    for r in runs {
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
    distances
}

/// Sadowsky's punch on the conforming continuum (the calibrated preset's cells: mixed crossed
/// triangles, jitter 0.2, logarithmic strain; the 5 m layer at densities 5, 10, 20, 2 mm; forces
/// averaged over the last millisecond, see [`conforming_run`]). Claims:
/// * the secant stiffness converges: its differences shrink with refinement, and the finest is
///   below 1% (no bond compliance is left to bound it by, as the squares' 3.1% is);
/// * the pressure profile is Sadowsky's `p ∝ 1/sqrt(b² − x²)`: at densities 10 and 20 each of the
///   five 20% band pressures over the mean is within 5% of the analytic 0.641, 0.669, 0.738,
///   0.903 and 2.048, and the largest band error falls from density 10 to 20. (At density 5 a
///   band holds one or two contact points, so the band means sample single nodal forces; it is
///   printed, not checked.)
///
/// Measured: secant stiffness 1.2604, 1.2644 and 1.2619 GN/m² (+0.32%, −0.20%; the squares'
/// 1.391, 1.341 and 1.324 lock; bonded triangles are 3% softer, 1.20–1.24, the bond compliance
/// M/(M + p_b) = 3.1%). Band ratios at density 10: 0.643, 0.642, 0.737, 0.926, 2.051 (largest
/// error 4.0%); at density 20: 0.649, 0.669, 0.744, 0.914, 2.023 (1.3%); at density 5 0.638,
/// 0.658, 0.781, 0.706, 2.214. The squares at density 20 are 0.618, 0.643, 0.697, 0.807, 2.233.
#[test]
fn conforming_punch_is_sadowskys_and_converges() {
    let runs = layer_runs_on(true);
    let k = force_penetration_converges(runs, 0.01, true);
    let squares: Vec<Real> = layer_runs()
        .iter()
        .map(|r| r.force / r.penetration)
        .collect();
    eprintln!("secant stiffness, conforming {k:?} against squares {squares:?} N/m²");
    let b = 0.5 * Scene::paper(1.0).indenter.width;
    let (bands, analytic) = sadowsky_bands();
    let mut worst = Vec::new();
    for r in runs {
        let profile = band_profile(r, b, &bands);
        let error = profile
            .iter()
            .zip(&analytic)
            .map(|(p, a)| (p / a - 1.0).abs())
            .fold(0.0, Real::max);
        eprintln!(
            "density {:>2}: {} points, band pressure / mean {profile:.3?} (analytic {analytic:.3?}), largest error {:.1}%",
            r.density,
            r.points.len(),
            100.0 * error
        );
        if r.density >= 10.0 {
            assert!(
                error < 0.05,
                "density {}: band ratios {profile:?} against {analytic:?}",
                r.density
            );
            worst.push(error);
        }
    }
    assert!(worst[1] < worst[0], "band error does not fall: {worst:?}");
}
