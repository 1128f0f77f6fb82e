//! Results do not depend on the number of threads: a case run on the calling thread alone and in
//! rayon pools of 1, 2 and 4 threads ends with the same outcome, bit for bit (every history row,
//! every counter but the wall times, every frame). The step's parallel passes work on runs fixed
//! by the data (`parallel::RUN`), and every sum, list and first find is gathered in index order.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::{Outcome, Scene};

mod common;
use common::{conforming, outcome_without_timings, plastic_punch};

/// The tests of this file run one at a time: each uses pools of up to four threads on a machine
/// of two cores.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The whole outcome (wall times zeroed) and the frames of `scene`, run in a pool of `threads`
/// threads, or on the calling thread when `None`.
fn outcome(scene: &Scene, threads: Option<usize>) -> (String, Vec<String>, Outcome) {
    let (out, frames) = match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| outcome_without_timings(scene)),
        None => outcome_without_timings(scene),
    };
    (format!("{out:?}"), frames, out)
}

/// Runs `scene` alone and on 1, 2 and 4 threads; asserts the four outcomes are identical and
/// returns the serial one.
fn same_on_any_thread_count(scene: &Scene) -> Outcome {
    let (serial, serial_frames, out) = outcome(scene, None);
    for threads in [1, 2, 4] {
        let (text, frames, _) = outcome(scene, Some(threads));
        assert!(
            text == serial,
            "{threads} threads:\n{text}\nalone:\n{serial}"
        );
        assert_eq!(frames, serial_frames, "frames on {threads} threads");
    }
    out
}

/// Claim: a case that fractures (the paper's point checks at base strength on the conforming
/// mixed cells, B = 0.6 m, density 3, 22 ms, past the paper's stop: bonds break, nodes are
/// duplicated, triangles split, the neighbours are bisected and refused splits change nothing)
/// gives the same outcome on any thread count. Reference: the run on
/// the calling thread alone; tolerance: none (bit-identical), and something must have broken.
#[test]
fn fracturing_case_is_bit_identical_on_1_2_and_4_threads() {
    let _one = ONE_AT_A_TIME.lock();
    let mut s = conforming(Scene::paper(0.6));
    s.mesh.density = 3.0;
    s.strength.curve = solver::strength::SizeStrength::Constant;
    // Past the paper's stop: since the guards cover every triangle a split makes, an element
    // here asks for a split they refuse at 20 ms, before any mesh line has broken; by 22 ms 27
    // lines have broken and 35 triangles split (by 24 ms 452 and 348, in ten times the time).
    s.failure.stop_at_minimum = false;
    s.run.end_time = 0.022;
    s.run.output_interval = 0.002;
    s.run.frames = vec![0.015, 0.022];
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
    let mut s = plastic_punch(conforming(Scene::paper(1.0)));
    s.run.end_time = 0.02;
    s.run.output_interval = 0.002;
    let out = same_on_any_thread_count(&s);
    let last = out.history.last().unwrap();
    eprintln!("plastic: dissipation {:.3e} J/m", last.plastic);
    assert!(last.plastic > 0.0, "{last:?}");

    let mut s = conforming(Scene::paper(0.2));
    s.mesh.density = 5.0;
    s.failure.averaging_length = 0.1;
    s.strength.measure = solver::strength::SizeMeasure::Contact;
    s.strength.contact_fraction = 0.16;
    s.failure.stop_at_minimum = true;
    s.run.end_time = 0.005;
    s.run.output_interval = 0.001;
    same_on_any_thread_count(&s);
}
