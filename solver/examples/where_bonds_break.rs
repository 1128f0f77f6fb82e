//! Where the first bonds break: runs the paper's scene with an exponential size–strength curve
//! until `N` bonds have broken (or the run ends), prints each broken bond as it breaks (time, size
//! of its smaller element, strength factor s, distance from the indenter edge, depth, limits), and
//! then how many broke at each element size. Shows whether failure starts in the fine zone (where
//! the size effect acts) or outside it.
//! `cargo run --release -p indent-solver --example where_bonds_break -- WIDTH RATE [N] [mixed]`
//! (`mixed`: on mixed cells with jitter 0.2 and the logarithmic strain, as `size-effect` and
//! `calibration` run).
use solver::{BondState, Cells, Scene, Simulation, StrainMeasure};

fn main() {
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (width, rate, n) = (arg(1, 1.0), arg(2, 10.0), arg(3, 20.0) as usize);
    let mut scene = Scene::paper(width);
    if std::env::args().nth(4).as_deref() == Some("mixed") {
        scene.mesh.cells = Cells::Mixed;
        scene.mesh.jitter = 0.2;
        scene.numerics.strain = StrainMeasure::Log;
    }
    scene.strength.curve = solver::strength::SizeStrength::Exponential {
        l0: 0.32,
        rate,
        cap: 1000.0,
    };
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("bad scene: {e}");
            std::process::exit(2);
        }
    };
    let top = scene.layer.thickness;
    let b = 0.5 * width;
    // Each bond is reported once, when it is first seen broken (splits add bonds, so the list
    // grows); `by_size` counts the broken bonds by the size of their smaller element.
    let mut seen: Vec<bool> = Vec::new();
    let mut by_size: Vec<(f64, f64, usize)> = Vec::new();
    let mut reported = 0;
    let sys = sim.system_mut();
    let mut step = 0u64;
    while sys.time() < 0.45 && reported < n {
        if sys.step().is_err() {
            break;
        }
        step += 1;
        seen.resize(sys.bonds().len(), false);
        for (k, done) in seen.iter_mut().enumerate() {
            if *done || sys.bonds().state[k] != BondState::Broken {
                continue;
            }
            *done = true;
            reported += 1;
            let (a, c) = (sys.bonds().a[k] as usize, sys.bonds().b[k] as usize);
            let size = sys.elements().size[a].min(sys.elements().size[c]);
            let factor = 0.5 * (sys.elements().size_factor[a] + sys.elements().size_factor[c]);
            let x = 0.5 * (sys.elements().ref_centroid[a] + sys.elements().ref_centroid[c]);
            println!(
                "t {:.4} s bond {k}: size {:.3} m, s = {:.2}, x − b = {:+.3} m, depth {:.3} m, limits T {:.2} c {:.2} MPa",
                sys.time(),
                size,
                factor,
                x.x - b,
                top - x.y,
                sys.bonds().tension_limit[k] / 1e6,
                sys.bonds().cohesion_limit[k] / 1e6
            );
            match by_size
                .iter_mut()
                .find(|e| (e.0 - size).abs() < 1e-3 * size)
            {
                Some(e) => e.2 += 1,
                None => by_size.push((size, factor, 1)),
            }
        }
    }
    println!(
        "{reported} bonds broken after {step} steps, t = {:.4} s",
        sys.time()
    );
    by_size.sort_by(|p, q| p.0.total_cmp(&q.0));
    for (size, factor, count) in by_size {
        println!("  size {size:.3} m (s = {factor:.2}): {count} broken");
    }
}
