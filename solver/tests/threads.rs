//! Results do not depend on the number of threads: a case run on the calling thread alone and in
//! rayon pools of 1, 2 and 4 threads ends with the same outcome, bit for bit (every history row,
//! every counter but the wall times, every frame). The step's parallel passes work on runs fixed
//! by the data (`parallel::RUN`), and every sum, list and first find is gathered in index order.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::integrator::StrainMeasure;
use solver::material::Mode;
use solver::observer::{Frame, Observer};
use solver::scene::{Cells, Continuum};
use solver::{Damping, Outcome, Scene, Simulation};

/// The tests of this file run one at a time: each uses pools of up to four threads on a machine
/// of two cores.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Collects the frames a run takes, as text.
struct Frames(Vec<String>);

impl Observer for Frames {
    fn on_frame(&mut self, f: &Frame) {
        self.0.push(format!("{f:?}"));
    }
}

/// The paper's scene on the conforming continuum of the calibrated preset (mixed cells, jittered
/// fans, logarithmic strain).
fn conforming(width: f64) -> Scene {
    let mut s = Scene::paper(width);
    s.mesh.continuum = Continuum::Conforming;
    s.mesh.cells = Cells::Mixed;
    s.mesh.jitter = 0.2;
    s.numerics.strain = StrainMeasure::Log;
    s
}

/// The whole outcome (wall times zeroed) and the frames of `scene`, run in a pool of `threads`
/// threads, or on the calling thread when `None`.
fn outcome(scene: &Scene, threads: Option<usize>) -> (String, Vec<String>, Outcome) {
    let mut sim = Simulation::new(scene).unwrap();
    let mut frames = Frames(Vec::new());
    let mut out = match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| sim.run(&mut frames)),
        None => sim.run(&mut frames),
    };
    let c = &mut out.counters;
    c.wall_seconds = 0.0;
    c.bonds_seconds = 0.0;
    c.contact_seconds = 0.0;
    c.broad_seconds = 0.0;
    c.elements_seconds = 0.0;
    c.element_steps_per_second = 0.0;
    (format!("{out:?}"), frames.0, out)
}

/// Runs `scene` alone and on 1, 2 and 4 threads; asserts the four outcomes are identical and
/// returns the serial one.
fn same_on_any_thread_count(scene: &Scene) -> Outcome {
    let (serial, serial_frames, out) = outcome(scene, None);
    for threads in [1, 2, 4] {
        let (text, frames) = {
            let (t, f, _) = outcome(scene, Some(threads));
            (t, f)
        };
        assert!(
            text == serial,
            "{threads} threads:\n{text}\nalone:\n{serial}"
        );
        assert_eq!(frames, serial_frames, "frames on {threads} threads");
    }
    out
}

/// Claim: a case that fractures (the paper's point checks at base strength on the conforming
/// mixed cells, B = 0.6 m, density 3, 30 ms: bonds break, nodes are duplicated, triangles split and
/// the neighbours are bisected) gives the same outcome on any thread count. Reference: the run on
/// the calling thread alone; tolerance: none (bit-identical), and something must have broken.
#[test]
fn fracturing_case_is_bit_identical_on_1_2_and_4_threads() {
    let _one = ONE_AT_A_TIME.lock();
    let mut s = conforming(0.6);
    s.mesh.density = 3.0;
    s.strength.curve = solver::strength::SizeStrength::Constant;
    s.run.end_time = 0.03;
    s.run.output_interval = 0.005;
    s.run.frames = vec![0.015, 0.03];
    let out = same_on_any_thread_count(&s);
    let last = out.history.last().unwrap();
    eprintln!(
        "fracturing: {} bonds broken, {} splits, {} fragments",
        last.bonds_broken, last.splits, last.fragments
    );
    assert!(last.bonds_broken > 0 && last.splits > 0, "{last:?}");
}

/// Claim: a plastic collapse (a rate-independent Tresca-like punch, no fracture, local damping,
/// 1 m/s, 20 ms on a 10 m layer at density 4) and the calibrated model's averaged failure checks
/// (B = 0.2 m, ℓ = 0.1 m, s(L) at 0.16 B, 5 ms) give the same outcome on any thread count.
/// Reference: the run on the calling thread alone; tolerance: none (bit-identical), and the punch
/// must have flowed.
#[test]
fn plastic_and_averaged_cases_are_bit_identical_on_1_2_and_4_threads() {
    let _one = ONE_AT_A_TIME.lock();
    let mut s = conforming(1.0);
    s.model.failure = false;
    s.plastic.mode = Mode::RateIndependent;
    s.plastic.softening = false;
    s.layer.thickness = 10.0;
    s.layer.half_width = 10.0;
    s.mesh.density = 4.0;
    s.numerics.damping = Damping::Local { alpha: 0.8 };
    s.indenter.velocity = 1.0;
    s.run.collapse_fraction = 0.0;
    s.run.end_time = 0.02;
    s.run.output_interval = 0.002;
    let out = same_on_any_thread_count(&s);
    let last = out.history.last().unwrap();
    eprintln!("plastic: dissipation {:.3e} J/m", last.plastic);
    assert!(last.plastic > 0.0, "{last:?}");

    let mut s = conforming(0.2);
    s.mesh.density = 5.0;
    s.failure.averaging_length = 0.1;
    s.strength.measure = solver::strength::SizeMeasure::Contact;
    s.strength.contact_fraction = 0.16;
    s.failure.stop_at_minimum = true;
    s.run.end_time = 0.005;
    s.run.output_interval = 0.001;
    same_on_any_thread_count(&s);
}
