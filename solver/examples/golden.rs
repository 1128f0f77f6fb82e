//! Bit-identity check for refactors: runs twelve short scenes that together exercise every stage of
//! the step (elastic, viscoplastic, rate-independent, fracture with splits, the fragment size
//! measure, eq. 1 mesh lines, the three dampings, mass scaling, power-law flow, an unstable step,
//! a stiff contact penalty, and the conforming continuum with point checks, averaged checks and plastic flow) and prints, per scene, its status, steps, peak and a hash of the whole
//! outcome (timings zeroed) and of its frames.
//!
//! A change that must not move results prints the same hashes before and after: run it in a
//! worktree of the old commit and in the new one, and diff the output (the wall times in
//! parentheses differ). `cargo run --release -p indent-solver --example golden [INDEX]`, with
//! `RAYON_NUM_THREADS` the threads of each run.
#![allow(clippy::unwrap_used, missing_docs)]
use solver::fracture::MeshLine;
use solver::material::{Flow, Mode};
use solver::observer::{Frame, Observer};
use solver::strength::SizeMeasure;
use solver::{Damping, Scene, Simulation};
use std::hash::{Hash, Hasher};

struct Frames(Vec<String>);
impl Observer for Frames {
    fn on_frame(&mut self, f: &Frame) {
        self.0.push(format!("{f:?}"));
    }
}

fn h(s: &str) -> u64 {
    let mut x = std::collections::hash_map::DefaultHasher::new();
    s.hash(&mut x);
    x.finish()
}

fn main() {
    let only: Option<usize> = std::env::args().nth(1).and_then(|a| a.parse().ok());
    let mut scenes: Vec<(&str, Scene)> = Vec::new();
    let mut s = Scene::paper(1.0);
    s.layer.thickness = 15.0;
    s.layer.half_width = 15.0;
    s.mesh.density = 3.0;
    s.run.end_time = 0.005;
    s.run.output_interval = 0.0005;
    s.run.frames = vec![0.0025, 0.005];
    scenes.push(("smoke", s));
    let mut s = Scene::paper(1.0);
    s.mesh.density = 5.0;
    s.run.end_time = 0.08;
    scenes.push(("paper1-d5", s));
    let mut s = Scene::paper(0.6).elastic();
    s.mesh.density = 4.0;
    s.run.end_time = 0.02;
    scenes.push(("elastic", s));
    let mut s = Scene::paper(1.0);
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
    scenes.push(("bearing", s));
    let mut s = Scene::paper(0.2);
    s.mesh.density = 5.0;
    s.run.end_time = 0.05;
    s.strength.measure = SizeMeasure::Fragment;
    s.failure.mesh_line = MeshLine::MohrCoulomb;
    s.numerics.damping = Damping::MassProportional { alpha: 200.0 };
    scenes.push(("fragment-mc-mass", s));
    let mut s = Scene::paper(0.6);
    s.mesh.density = 4.0;
    s.run.end_time = 0.06;
    s.numerics.mass_scaling = 4.0;
    s.numerics.safety_factor = 0.5;
    s.plastic.flow = Flow::Power { exponent: 3.0 };
    s.plastic.fluidity = 1.0;
    s.plastic.residual_fluidity = 1.0;
    scenes.push(("mass4-power", s));
    let mut s = Scene::paper(1.0);
    s.mesh.density = 3.0;
    s.run.end_time = 0.02;
    s.numerics.safety_factor = 1.5;
    scenes.push(("diverge", s));
    let mut s = Scene::paper(1.0);
    s.mesh.density = 3.0;
    s.run.end_time = 0.01;
    s.contact.normal_stiffness = 1e13;
    scenes.push(("contact-stiff", s));
    let mut s = Scene::paper(1.0);
    s.mesh.density = 4.0;
    s.run.end_time = 0.15;
    s.numerics.damping = Damping::Local { alpha: 0.5 };
    s.strength.curve = solver::strength::SizeStrength::Exponential {
        l0: 0.32,
        rate: 4.0,
        cap: 4.0,
    };
    scenes.push(("local-rate4", s));
    // The conforming continuum: point checks at base strength (bonds break, nodes are
    // duplicated, triangles split), the calibrated model's averaged checks, and a
    // rate-independent plastic punch with local damping.
    let conforming = |width: f64| {
        let mut s = Scene::paper(width);
        s.mesh.continuum = solver::scene::Continuum::Conforming;
        s.mesh.cells = solver::scene::Cells::Mixed;
        s.mesh.jitter = 0.2;
        s.numerics.strain = solver::integrator::StrainMeasure::Log;
        s
    };
    let mut s = conforming(1.0);
    s.mesh.density = 3.0;
    s.strength.curve = solver::strength::SizeStrength::Constant;
    s.run.end_time = 0.03;
    s.run.output_interval = 0.005;
    s.run.frames = vec![0.03];
    scenes.push(("conforming-point", s));
    let mut s = conforming(0.2);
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
    s.run.end_time = 0.05;
    s.run.output_interval = 0.005;
    scenes.push(("conforming-bearing", s));
    for (k, (name, s)) in scenes.iter().enumerate() {
        if only.is_some_and(|o| o != k) {
            continue;
        }
        let t = std::time::Instant::now();
        let mut sim = Simulation::new(s).unwrap();
        let mut fr = Frames(Vec::new());
        // In a pool of RAYON_NUM_THREADS threads (default: one per core): the hashes must not
        // depend on it.
        let pool = rayon::ThreadPoolBuilder::new().build().unwrap();
        let mut out = pool.install(|| sim.run(&mut fr));
        let c = &mut out.counters;
        c.wall_seconds = 0.0;
        c.bonds_seconds = 0.0;
        c.contact_seconds = 0.0;
        c.broad_seconds = 0.0;
        c.elements_seconds = 0.0;
        c.element_steps_per_second = 0.0;
        let js = format!("{out:?}");
        println!(
            "{name:18} {:?} steps {} peak {:.17e} out {:016x} frames {:016x}  ({:.1}s)",
            out.status,
            out.counters.steps,
            out.peak.pressure,
            h(&js),
            h(&fr.0.join("|")),
            t.elapsed().as_secs_f64()
        );
    }
}
