//! When and where failure starts under the punch, against the mesh density, for point checks and
//! checks on averaged stress (`failure.averaging_length`). Runs the paper's scene on mixed cells
//! (jitter 0.2, logarithmic strain, as `size-effect` and `calibration`) until the first bond breaks
//! or the first element splits, and prints the time, the mean pressure, what failed and where
//! (distance from the punch edge, depth), for every density × averaging length.
//!
//! `cargo run --release -p indent-solver --example corner_onset -- WIDTH DENSITIES LENGTHS [RATE]
//! [elastic]`, e.g. `-- 1.0 5,10,20 0,0.1,0.2`; DENSITIES and LENGTHS comma separated; RATE (/m)
//! gives the exponential size–strength curve with L0 = 0.32 m on the neighbourhood size measure
//! (element measure for point checks), 0 the same strength everywhere (s = 1, the default);
//! `elastic` turns plasticity off (an elastic–brittle layer: the singular field the point checks
//! see, without the corner's yielding).
use solver::strength::{SizeMeasure, SizeStrength};
use solver::{BondState, Cells, Scene, Simulation, StrainMeasure};

/// `s` as a number, or a message naming `what` and the exit.
fn num(s: &str, what: &str) -> f64 {
    s.trim().parse().unwrap_or_else(|_| {
        eprintln!("{what}: `{s}` is not a number");
        std::process::exit(2)
    })
}

fn list(s: Option<String>, default: &str, what: &str) -> Vec<f64> {
    s.unwrap_or_else(|| default.to_string())
        .split(',')
        .map(|v| num(v, what))
        .collect()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let width = args.next().map_or(1.0, |s| num(&s, "WIDTH (m)"));
    let densities = list(args.next(), "5,10,20", "DENSITIES");
    let lengths = list(args.next(), "0,0.1,0.2", "LENGTHS (m)");
    let rate = args
        .next()
        .map(|s| num(&s, "RATE (/m)"))
        .filter(|&r| r > 0.0);
    let elastic = args.next().as_deref() == Some("elastic");
    println!("B = {width} m, rate {rate:?}, plasticity {}", !elastic);
    for &density in &densities {
        for &length in &lengths {
            let mut scene = Scene::paper(width);
            scene.mesh.density = density;
            scene.mesh.cells = Cells::Mixed;
            scene.mesh.jitter = 0.2;
            scene.numerics.strain = StrainMeasure::Log;
            scene.failure.averaging_length = length;
            scene.model.plasticity = !elastic;
            scene.strength.curve = match rate {
                Some(rate) => SizeStrength::Exponential {
                    l0: 0.32,
                    rate,
                    cap: 1000.0,
                },
                None => SizeStrength::Constant,
            };
            if length > 0.0 && rate.is_some() {
                scene.strength.measure = SizeMeasure::Neighbourhood;
            }
            let mut sim = match Simulation::new(&scene) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("bad scene: {e}");
                    std::process::exit(2);
                }
            };
            let b = 0.5 * width;
            let top = scene.layer.thickness;
            let sys = sim.system_mut();
            let n = sys.elements().len();
            let h = sys
                .elements()
                .size
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
            let mut halted = None;
            while sys.time() < 0.45 {
                if let Err(e) = sys.step() {
                    halted = Some(e);
                    break;
                }
                let broken: Vec<usize> = (0..sys.bonds().len())
                    .filter(|&k| sys.bonds().state[k] == BondState::Broken)
                    .collect();
                let split = sys.elements().len() > n;
                if broken.is_empty() && !split {
                    continue;
                }
                let el = sys.elements();
                let (what, x) = match broken.first() {
                    Some(&k) => {
                        let (a, c) = (sys.bonds().a[k] as usize, sys.bonds().b[k] as usize);
                        ("bond", 0.5 * (el.ref_centroid[a] + el.ref_centroid[c]))
                    }
                    None => ("split", el.ref_centroid[n]),
                };
                let force = sys.contacts().map_or(0.0, |c| c.indenter().force.y);
                println!(
                    "d {density:>4} ℓ {length:.3} m (finest {h:.4} m, {n} elements): first {what} at t {:.5} s, p {:.3} MPa, x − b {:+.3} m, depth {:.3} m ({} bonds broken, {} splits that step)",
                    sys.time(),
                    force / b / 1e6,
                    x.x - b,
                    top - x.y,
                    broken.len(),
                    el.len() - n
                );
                break;
            }
            if let Some(e) = halted {
                println!("d {density} ℓ {length}: halted before any failure: {e:?}");
            } else if sys.time() >= 0.45 {
                println!("d {density} ℓ {length}: no failure by 0.45 s");
            }
        }
    }
}
