//! The elastic stiffness of the punch on squares and on triangles (README, Cells): the paper's
//! B = 1 m indenter, elastic and unbroken, (1) on a 5 m × 5 m layer, the secant stiffness F/d at
//! 2 mm (t = 0.02 s) for squares at densities 3, 5, 6, 10, 20, crossed triangles at 3, 6 and mixed
//! cells (jitter 0 and 0.2, logarithmic strain) at 3, 6 (and 12 with jitter); (2) on the paper's
//! 60 m layer, the mean pressure at 10 ms for squares and mixed cells at densities 3, 6, 12.
//! `cargo run --release -p indent-solver --example punch_stiffness [bonded|conforming]` (a few
//! minutes; the continuum of the triangles, bonded by default; squares are always bonded).
use solver::observer::Silent;
use solver::{Cells, Continuum, Scene, Simulation, StrainMeasure};

/// The elastic punch on `cells` (`jitter`; mixed cells with the log strain) at `density`, on a
/// square layer of `side` m (the paper's 60 m when `None`), run to `end` s.
fn run(cells: Cells, jitter: f64, density: f64, side: Option<f64>, end: f64) -> (f64, f64) {
    let mut s = Scene::paper(1.0).elastic();
    if cells != Cells::Squares && std::env::args().nth(1).as_deref() == Some("conforming") {
        s.mesh.continuum = Continuum::Conforming;
    }
    if let Some(side) = side {
        s.layer.thickness = side;
        s.layer.half_width = side;
    }
    s.mesh.density = density;
    s.mesh.cells = cells;
    s.mesh.jitter = jitter;
    if cells == Cells::Mixed {
        s.numerics.strain = StrainMeasure::Log;
    }
    s.run.end_time = end;
    let mut sim = match Simulation::new(&s) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("bad scene: {e}");
            std::process::exit(2);
        }
    };
    let out = sim.run(&mut Silent);
    let force = sim
        .system()
        .contacts()
        .map_or(0.0, |c| c.indenter().force.y);
    let mean = out.history.last().map_or(0.0, |r| r.pressure_mean);
    (force / sim.penetration(), mean)
}

fn main() {
    println!("5 m layer, secant stiffness F/d at 2 mm:");
    let small: [(Cells, f64, &[f64]); 4] = [
        (Cells::Squares, 0.0, &[3.0, 5.0, 6.0, 10.0, 20.0]),
        (Cells::Crossed, 0.0, &[3.0, 6.0]),
        (Cells::Mixed, 0.0, &[3.0, 6.0]),
        (Cells::Mixed, 0.2, &[3.0, 6.0, 12.0]),
    ];
    for (cells, jitter, densities) in small {
        for &d in densities {
            let (k, _) = run(cells, jitter, d, Some(5.0), 0.02);
            println!(
                "  {cells:?} jitter {jitter}, density {d}: {:.4} GN/m²",
                k / 1e9
            );
        }
    }
    println!("60 m layer, mean pressure at 10 ms:");
    for (cells, jitter) in [(Cells::Squares, 0.0), (Cells::Mixed, 0.2)] {
        for d in [3.0, 6.0, 12.0] {
            let (_, p) = run(cells, jitter, d, None, 0.01);
            println!(
                "  {cells:?} jitter {jitter}, density {d}: {:.4} MPa",
                p / 1e6
            );
        }
    }
}
