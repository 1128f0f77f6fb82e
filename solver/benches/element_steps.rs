//! Element-steps per second (`just bench`).
//!
//! * `bonded_block`: blocks of about 10³, 10⁴ and 10⁵ quadrilaterals on a fixed base, intact,
//!   elastic, vibrating without damping.
//! * `paper_scene`: the paper's half layer (B = 1 m) at mesh densities 5, 10 and 20, with the
//!   indenter pressing and contact on.
//! * `plastic_punch`: the smooth punch on a rate-independent Tresca layer (10 m, no fracture,
//!   local damping 0.8, 1 m/s, as in `tests/bearing.rs`) at densities 4 and 8, timed after 2 cm of
//!   penetration, when a plastic zone has formed under the punch and the return mapping runs.
//! * `plastic_punch_mixed`: the same punch on the continuum that can flow (mixed crossed
//!   triangles, jitter 0.2, logarithmic strain), at densities 4 and 8.
//! * `fragmenting`: the paper's scene (B = 1 m, density 10) with every bond between elements
//!   within 2 m of the indenter's corner broken before the start (2,482 bonds), so the fine zone
//!   is a pack of loose elements in contact that the indenter presses (about 2,450 touching pairs,
//!   18,300 half-edge points), timed after 2,000 steps; with the half-edge and the potential
//!   contact.
//!
//! * `continuum_intact` / `continuum_plastic`: the paper's scene (B = 1 m, density 5) on the
//!   cells of the calibrated model (mixed crossed triangles, jitter 0.2, logarithmic strain),
//!   elastic with contact, and with plasticity and the paper's failure checks, for the bonded and
//!   the conforming continuum. Each prints its step once, so simulated seconds per wall second
//!   are `(element-steps/s) × dt / elements`.
//!
//! * `continuum_threads`: `continuum_plastic` on the conforming continuum in rayon pools of 1
//!   and 2 threads (the results are the same; the speed-up is the point).
//!
//! divan reports time per iteration; one iteration is `STEPS` steps of the whole system, and the
//! throughput counter gives element-steps per second.

use divan::counter::ItemsCount;
use solver::contact::ContactMethod;
use solver::material::Mode;
use solver::math::{Mat2, Vec2, mat2};
use solver::observer::Silent;
use solver::{
    BondParams, Cells, Damping, Elastic, IntegratorParams, Scene, Simulation, Status,
    StrainMeasure, Support, System,
};

const STEPS: u64 = 20;

fn main() {
    divan::main();
}

/// Times `STEPS` steps of `sys` per iteration, counting element-steps. A diverged run would make
/// the number meaningless, so it fails loudly, naming `what`.
fn time_steps(bencher: divan::Bencher, sys: &mut System, what: &str) {
    let elements = sys.elements().len();
    bencher
        .counter(ItemsCount::new(elements * STEPS as usize))
        .bench_local(|| {
            if let Err(h) = sys.run(STEPS) {
                panic!("{what} diverged: {h}");
            }
        });
}

fn block(n: usize) -> System {
    let mesh = solver::mesh::structured_quads(Vec2::zeros(), n as f64 * 0.1, n as f64 * 0.1, n, n);
    let mut sys = System::new(
        &mesh,
        Elastic::default(),
        BondParams::default(),
        IntegratorParams::default(),
    );
    sys.support(|e| e.p0.y == 0.0 && e.p1.y == 0.0, Support::Fixed);
    let stretch = mat2(1.0, 0.0, 0.0, 1.0 + 1e-4);
    for i in 0..sys.elements().len() {
        sys.elements_mut()
            .set_affine(i, &Vec2::zeros(), &stretch, &Vec2::zeros(), &Mat2::zeros());
    }
    sys.time_step();
    sys
}

/// `n × n` block: 32² ≈ 10³, 100² = 10⁴, 316² ≈ 10⁵ elements.
#[divan::bench(args = [32, 100, 316], sample_count = 10)]
fn bonded_block(bencher: divan::Bencher, n: usize) {
    let mut sys = block(n);
    time_steps(bencher, &mut sys, "benchmark block");
}

/// The paper's scene on bonded squares at mesh density `density` (853, 1822 and 5005 elements).
#[divan::bench(args = [5.0, 10.0, 20.0], sample_count = 10)]
fn paper_scene(bencher: divan::Bencher, density: f64) {
    let mut scene = Scene::paper(1.0).bonded_squares();
    scene.mesh.density = density;
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => panic!("paper scene invalid: {e}"),
    };
    let sys = sim.system_mut();
    sys.time_step();
    time_steps(bencher, sys, "paper scene");
}

/// The Tresca punch at mesh `density` on `cells`, advanced to 2 cm of penetration before timing.
fn punch(bencher: divan::Bencher, density: f64, cells: Cells) {
    let mut scene = Scene::paper(1.0);
    scene.model.failure = false;
    scene.plastic.mode = Mode::RateIndependent;
    scene.plastic.softening = false;
    scene.plastic.friction_deg = 0.0;
    scene.plastic.tension = 1e12;
    scene.layer.thickness = 10.0;
    scene.layer.half_width = 10.0;
    scene.mesh.density = density;
    if cells == Cells::Squares {
        scene = scene.bonded_squares();
    } else {
        scene.mesh.cells = cells;
        scene.mesh.jitter = 0.2;
        scene.numerics.strain = StrainMeasure::Log;
    }
    scene.numerics.damping = Damping::Local { alpha: 0.8 };
    scene.indenter.velocity = 1.0;
    scene.run.collapse_fraction = 0.0;
    scene.run.end_penetration = Some(0.02);
    scene.run.end_time = 1.0;
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => panic!("punch scene invalid: {e}"),
    };
    let out = sim.run(&mut Silent);
    if out.status != Status::Finished {
        panic!("punch scene stopped before timing: {:?}", out.reason);
    }
    let sys = sim.system_mut();
    time_steps(bencher, sys, "punch scene");
}

/// The Tresca punch on squares.
#[divan::bench(args = [4.0, 8.0], sample_count = 10)]
fn plastic_punch(bencher: divan::Bencher, density: f64) {
    punch(bencher, density, Cells::Squares);
}

/// The Tresca punch on mixed crossed triangles.
#[divan::bench(args = [4.0, 8.0], sample_count = 10)]
fn plastic_punch_mixed(bencher: divan::Bencher, density: f64) {
    punch(bencher, density, Cells::Mixed);
}

/// The paper's scene on bonded squares with a pre-broken fine zone, contact by `method`.
fn fragmenting_scene(bencher: divan::Bencher, method: ContactMethod) {
    let mut scene = Scene::paper(1.0).bonded_squares();
    scene.mesh.density = 10.0;
    scene.contact.method = method;
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => panic!("paper scene invalid: {e}"),
    };
    let sys = sim.system_mut();
    let corner = match sys.indenter() {
        Some(ind) => Vec2::new(ind.half_width, ind.bottom),
        None => panic!("the paper scene has an indenter"),
    };
    let near = |i: u32| (sys.elements().c[i as usize] - corner).norm() < 2.0;
    let bonds = sys.bonds();
    let broken: Vec<u32> = (0..bonds.len() as u32)
        .filter(|&k| near(bonds.a[k as usize]) && near(bonds.b[k as usize]))
        .collect();
    sys.apply_fracture(&broken, &[]);
    if let Err(h) = sys.run(2000) {
        panic!("fragmenting scene diverged before timing: {h}");
    }
    time_steps(bencher, sys, "fragmenting scene");
}

/// The pre-broken fine zone, half-edge and potential contact.
#[divan::bench(args = ["half-edge", "potential"], sample_count = 10)]
fn fragmenting(bencher: divan::Bencher, method: &str) {
    let method = if method == "potential" {
        ContactMethod::Potential
    } else {
        ContactMethod::HalfEdge
    };
    fragmenting_scene(bencher, method);
}

/// The paper's scene on the calibrated model's cells for `continuum`, elastic or not.
fn continuum_scene(bencher: divan::Bencher, continuum: &str, plastic: bool) {
    let mut scene = Scene::paper(1.0);
    scene.mesh.density = 5.0;
    scene.mesh.cells = Cells::Mixed;
    scene.mesh.jitter = 0.2;
    scene.numerics.strain = StrainMeasure::Log;
    scene.mesh.continuum = match continuum {
        "conforming" => solver::Continuum::Conforming,
        _ => solver::Continuum::Bonded,
    };
    if !plastic {
        scene = scene.elastic();
    }
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => panic!("continuum scene invalid: {e}"),
    };
    let sys = sim.system_mut();
    let dt = sys.time_step();
    eprintln!(
        "{continuum} ({}): {} elements, dt = {dt:.3e} s",
        if plastic { "plastic" } else { "intact" },
        sys.elements().len()
    );
    time_steps(bencher, sys, "continuum scene");
}

/// The calibrated cells, elastic with contact, bonded and conforming.
#[divan::bench(args = ["bonded", "conforming"], sample_count = 10)]
fn continuum_intact(bencher: divan::Bencher, continuum: &str) {
    continuum_scene(bencher, continuum, false);
}

/// The calibrated cells with plasticity and failure checks, bonded and conforming.
#[divan::bench(args = ["bonded", "conforming"], sample_count = 10)]
fn continuum_plastic(bencher: divan::Bencher, continuum: &str) {
    continuum_scene(bencher, continuum, true);
}

/// The calibrated cells with plasticity and failure checks on the conforming continuum, in a pool
/// of `threads` threads.
#[divan::bench(args = [1, 2], sample_count = 10)]
fn continuum_threads(bencher: divan::Bencher, threads: usize) {
    let mut scene = Scene::paper(1.0);
    scene.mesh.density = 5.0;
    scene.mesh.cells = Cells::Mixed;
    scene.mesh.jitter = 0.2;
    scene.numerics.strain = StrainMeasure::Log;
    scene.mesh.continuum = solver::Continuum::Conforming;
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => panic!("continuum scene invalid: {e}"),
    };
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p,
        Err(e) => panic!("no pool of {threads} threads: {e}"),
    };
    let sys = sim.system_mut();
    let elements = sys.elements().len();
    bencher
        .counter(ItemsCount::new(elements * STEPS as usize))
        .bench_local(|| {
            if let Err(h) = pool.install(|| sys.run(STEPS)) {
                panic!("continuum scene on {threads} threads diverged: {h}");
            }
        });
}
