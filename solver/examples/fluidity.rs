//! What fluidity, F0 and the flow mode do to the peak of the paper's B = 1.0 m case.
//! `cargo run --release -p indent-solver --example fluidity` (two threads).
use solver::material::Mode;
use solver::observer::Silent;
use solver::{Scene, Simulation};
use std::sync::Mutex;

fn main() {
    let base = Scene::paper(1.0);
    let mut cases: Vec<(String, Scene)> = Vec::new();
    let f0 = base.plastic.reference_stress;
    for g in [1e-4, 1e-2, 1.0] {
        let mut s = base.clone();
        s.plastic.fluidity = g;
        s.plastic.residual_fluidity = g;
        cases.push((format!("gamma = {g:e} /s, F0 = {f0:.3e} Pa"), s));
    }
    for f in [0.1 * f0, 10.0 * f0] {
        let mut s = base.clone();
        s.plastic.reference_stress = f;
        cases.push((format!("gamma = 1e-2 /s, F0 = {f:.3e} Pa"), s));
    }
    let mut s = base.clone();
    s.plastic.mode = Mode::RateIndependent;
    cases.push(("rate-independent".into(), s));
    let mut s = base.clone();
    s.model.plasticity = false;
    cases.push(("elastic blocks (bonds and splits only)".into(), s));
    let queue = Mutex::new(cases.into_iter().enumerate().collect::<Vec<_>>());
    let results = Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..2 {
            sc.spawn(|| {
                while let Some((k, (label, scene))) = queue.lock().ok().and_then(|mut q| q.pop()) {
                    let Ok(mut sim) = Simulation::new(&scene) else {
                        continue;
                    };
                    let out = sim.run(&mut Silent);
                    let last = out.history.last().copied().unwrap_or_default();
                    let el = &sim.system().elements();
                    let softened = (0..el.len()).filter(|&i| el.softened(i)).count();
                    if let Ok(mut r) = results.lock() {
                        r.push((
                            k,
                            format!(
                                "| {label} | {:.2} | {:.4} | {:?} | {} | {} | {softened} | {:.1} |",
                                out.peak.pressure / 1e6,
                                out.peak.time,
                                out.status,
                                last.bonds_broken,
                                last.splits,
                                out.counters.wall_seconds
                            ),
                        ));
                    }
                }
            });
        }
    });
    let mut r = results.into_inner().unwrap_or_default();
    r.sort();
    println!(
        "| case | peak MPa | t_peak s | status | bonds broken | splits | softened elements | wall s |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (_, line) in r {
        println!("{line}");
    }
}
