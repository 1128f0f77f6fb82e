//! Where the first bonds break: runs the paper's scene with an exponential size–strength curve
//! until `N` bonds have broken (or the run ends) and prints, by the size of the smaller element of
//! each broken bond, how many broke and the strength factor s there, and the depth and distance
//! from the indenter edge of the first ones. Shows whether failure starts in the fine zone (where
//! the size effect acts) or outside it.
//! `cargo run --release -p indent-solver --example where_bonds_break -- WIDTH RATE [N]`
use solver::{BondState, Scene, Simulation};

fn main() {
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (width, rate, n) = (arg(1, 1.0), arg(2, 10.0), arg(3, 20.0) as usize);
    let mut scene = Scene::paper(width);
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
    let mut reported = 0;
    let sys = sim.system_mut();
    let mut step = 0u64;
    while sys.time < 0.45 {
        if sys.step().is_err() {
            break;
        }
        step += 1;
        let broken: Vec<usize> = (0..sys.bonds.len())
            .filter(|&k| sys.bonds.state[k] == BondState::Broken)
            .collect();
        if broken.len() > reported {
            for &k in broken.iter().skip(reported) {
                let (a, c) = (sys.bonds.a[k] as usize, sys.bonds.b[k] as usize);
                let size = sys.elements.size[a].min(sys.elements.size[c]);
                let x = 0.5 * (sys.elements.ref_centroid[a] + sys.elements.ref_centroid[c]);
                println!(
                    "t {:.4} s bond {k}: size {:.3} m, s = {:.2}, x − b = {:+.3} m, depth {:.3} m, limits T {:.2} c {:.2} MPa",
                    sys.time,
                    size,
                    0.5 * (sys.elements.strength[a] + sys.elements.strength[c]),
                    x.x - b,
                    top - x.y,
                    sys.bonds.tension_limit[k] / 1e6,
                    sys.bonds.cohesion_limit[k] / 1e6
                );
            }
            reported = broken.len();
            if reported >= n {
                break;
            }
        }
    }
    println!(
        "{reported} bonds broken after {step} steps, t = {:.4} s",
        sys.time
    );
}
