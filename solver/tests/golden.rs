//! Bit-identity guard: twelve short scenes that together exercise every stage of the step
//! (elastic, viscoplastic, rate-independent, fracture with splits, the fragment size measure, eq. 1
//! mesh lines, the three dampings, mass scaling, power-law flow, an unstable step, a stiff contact
//! penalty, and the conforming continuum with point checks, averaged checks and plastic flow),
//! each reduced to one line: its status, steps, peak and an FNV-1a hash of the whole outcome
//! (wall times zeroed) and of its frames.
//!
//! The lines are committed in `snapshots/golden_*.txt`. A refactor that must not move results
//! leaves them as they are; a change of physics moves them, and then the test writes
//! `golden_*.txt.new` beside them: review the change, move the file over the old one, and say in
//! the commit why the numbers moved. The hashes are of this toolchain's and this C library's
//! floating point (`ln_1p`, `atan2` and the like come from libm): on another platform the first
//! run may differ, which says nothing about the code.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::fracture::MeshLine;
use solver::material::Flow;
use solver::strength::SizeMeasure;
use solver::{Damping, Scene};
use std::path::PathBuf;

mod common;
use common::{conforming, outcome_without_timings, plastic_punch};

/// FNV-1a, 64 bits: stable across runs, builds and Rust versions (unlike `DefaultHasher`).
fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// One line per scene: name, status, steps, peak and the hashes of the outcome and the frames.
fn lines(scenes: &[(&str, Scene)]) -> String {
    let mut out = String::new();
    for (name, s) in scenes {
        let (o, frames) = outcome_without_timings(s);
        out.push_str(&format!(
            "{name:19} {:?} steps {} peak {:.17e} out {:016x} frames {:016x}\n",
            o.status,
            o.counters.steps,
            o.peak.pressure,
            fnv(&format!("{o:?}")),
            fnv(&frames.join("|")),
        ));
    }
    out
}

/// Compares `got` with `snapshots/NAME.txt`; on a difference writes `NAME.txt.new` and fails.
fn check(name: &str, got: &str) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../snapshots");
    let path = dir.join(format!("{name}.txt"));
    let want = std::fs::read_to_string(&path).unwrap_or_default();
    let new = dir.join(format!("{name}.txt.new"));
    if got == want {
        let _ = std::fs::remove_file(&new);
        return;
    }
    std::fs::write(&new, got).unwrap();
    panic!(
        "the outcomes moved:\n--- {}\n{want}+++ {}\n{got}\nIf they should have, move the new file over the old and say why in the commit.",
        path.display(),
        new.display()
    );
}

/// Claim: the nine scenes on bonded squares (the scene default before the conforming continuum)
/// end exactly as committed.
/// Reference: `snapshots/golden_bonded.txt`; tolerance: none (bit-identical).
#[test]
fn bonded_scenes_end_as_committed() {
    let mut scenes: Vec<(&str, Scene)> = Vec::new();
    let mut s = Scene::paper(1.0).bonded_squares();
    s.layer.thickness = 15.0;
    s.layer.half_width = 15.0;
    s.mesh.density = 3.0;
    s.run.end_time = 0.005;
    s.run.output_interval = 0.0005;
    s.run.frames = vec![0.0025, 0.005];
    scenes.push(("smoke", s));
    let mut s = Scene::paper(1.0).bonded_squares();
    s.mesh.density = 5.0;
    s.run.end_time = 0.08;
    scenes.push(("paper1-d5", s));
    let mut s = Scene::paper(0.6).bonded_squares().elastic();
    s.mesh.density = 4.0;
    s.run.end_time = 0.02;
    scenes.push(("elastic", s));
    let mut s = plastic_punch(Scene::paper(1.0).bonded_squares());
    s.run.end_time = 0.02;
    s.run.output_interval = 0.002;
    scenes.push(("bearing", s));
    let mut s = Scene::paper(0.2).bonded_squares();
    s.mesh.density = 5.0;
    s.run.end_time = 0.05;
    s.strength.measure = SizeMeasure::Fragment;
    s.failure.mesh_line = MeshLine::MohrCoulomb;
    s.numerics.damping = Damping::MassProportional { alpha: 200.0 };
    scenes.push(("fragment-mc-mass", s));
    let mut s = Scene::paper(0.6).bonded_squares();
    s.mesh.density = 4.0;
    s.run.end_time = 0.06;
    s.numerics.mass_scaling = 4.0;
    s.numerics.safety_factor = 0.5;
    s.plastic.flow = Flow::Power { exponent: 3.0 };
    s.plastic.fluidity = 1.0;
    s.plastic.residual_fluidity = 1.0;
    scenes.push(("mass4-power", s));
    let mut s = Scene::paper(1.0).bonded_squares();
    s.mesh.density = 3.0;
    s.run.end_time = 0.02;
    s.numerics.safety_factor = 1.5;
    scenes.push(("diverge", s));
    let mut s = Scene::paper(1.0).bonded_squares();
    s.mesh.density = 3.0;
    s.run.end_time = 0.01;
    s.contact.normal_stiffness = 1e13;
    scenes.push(("contact-stiff", s));
    let mut s = Scene::paper(1.0).bonded_squares();
    s.mesh.density = 4.0;
    s.run.end_time = 0.15;
    s.numerics.damping = Damping::Local { alpha: 0.5 };
    s.strength.curve = solver::strength::SizeStrength::Exponential {
        l0: 0.32,
        rate: 4.0,
        cap: 4.0,
    };
    scenes.push(("local-rate4", s));
    check("golden_bonded", &lines(&scenes));
}

/// Claim: the three scenes on the conforming continuum end exactly as committed (on any number
/// of threads: `tests/threads.rs`). Reference: `snapshots/golden_conforming.txt`;
/// tolerance: none (bit-identical).
#[test]
fn conforming_scenes_end_as_committed() {
    let mut scenes: Vec<(&str, Scene)> = Vec::new();
    // The conforming continuum: point checks at base strength (bonds break, nodes are
    // duplicated, triangles split), the calibrated model's averaged checks, and a
    // rate-independent plastic punch with local damping.
    let mut s = conforming(Scene::paper(1.0));
    s.mesh.density = 3.0;
    s.strength.curve = solver::strength::SizeStrength::Constant;
    s.run.end_time = 0.03;
    s.run.output_interval = 0.005;
    s.run.frames = vec![0.03];
    scenes.push(("conforming-point", s));
    let mut s = conforming(Scene::paper(0.2));
    s.mesh.density = 5.0;
    s.failure.averaging_length = 0.1;
    s.strength.measure = SizeMeasure::Contact;
    s.strength.contact_fraction = 0.16;
    s.failure.stop_at_minimum = true;
    s.strength.curve = solver::strength::SizeStrength::Exponential {
        l0: 0.32,
        rate: 7.6,
        cap: 1000.0,
    };
    s.run.end_time = 0.03;
    scenes.push(("conforming-averaged", s));
    let mut s = plastic_punch(conforming(Scene::paper(1.0)));
    s.run.end_time = 0.05;
    s.run.output_interval = 0.005;
    scenes.push(("conforming-bearing", s));
    check("golden_conforming", &lines(&scenes));
}
