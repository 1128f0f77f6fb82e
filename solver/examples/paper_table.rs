//! Peak pressure for the paper's three widths with each size measure and without a size effect.
//! `cargo run --release -p indent-solver --example paper_table` (runs on two threads).
use solver::observer::Silent;
use solver::strength::{SizeMeasure, SizeStrength};
use solver::{Scene, Simulation};
use std::sync::Mutex;

fn main() {
    let mut cases = Vec::new();
    for (label, curve, measure) in [
        (
            "exponential / element",
            SizeStrength::default(),
            SizeMeasure::Element,
        ),
        (
            "exponential / fragment",
            SizeStrength::default(),
            SizeMeasure::Fragment,
        ),
        ("constant", SizeStrength::Constant, SizeMeasure::Element),
    ] {
        for b in [1.0, 0.6, 0.2] {
            let mut s = Scene::paper(b);
            s.strength.curve = curve.clone();
            s.strength.measure = measure;
            if let Some(g) = std::env::args().nth(1).and_then(|v| v.parse().ok()) {
                s.plastic.fluidity = g;
                s.plastic.residual_fluidity = g;
            }
            cases.push((label, b, s));
        }
    }
    let queue = Mutex::new(cases.into_iter().enumerate().collect::<Vec<_>>());
    let results = Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..2 {
            sc.spawn(|| {
                while let Some((k, (label, b, scene))) = queue.lock().ok().and_then(|mut q| q.pop()) {
                let Ok(mut sim) = Simulation::new(&scene) else { continue };
                let out = sim.run(&mut Silent);
                let last = out.history.last().copied().unwrap_or_default();
                if let Ok(mut r) = results.lock() {
                    r.push((k, format!(
                        "| {label} | {b:.1} | {:.2} | {:.4} | {:?} | {} | {} | {:.1} | {:.2e} |",
                        out.peak.pressure / 1e6, out.peak.time, out.status, last.bonds_broken, last.splits,
                        out.counters.wall_seconds, out.counters.element_steps_per_second
                    )));
                }
                }
            });
        }
    });
    let mut r = results.into_inner().unwrap_or_default();
    r.sort();
    println!(
        "| curve / measure | B m | peak MPa | t_peak s | status | bonds broken | splits | wall s | el-steps/s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (_, line) in r {
        println!("{line}");
    }
}
