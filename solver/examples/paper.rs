//! Runs the paper's scene and prints the history.
//! `cargo run --release -p indent-solver --example paper -- [width] [density] [end_time] [elastic]`
use solver::observer::Silent;
use solver::{Scene, Simulation};

fn main() {
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let mut scene = Scene::paper(arg(1, 1.0));
    scene.mesh.density = arg(2, 10.0);
    scene.run.end_time = arg(3, 0.05);
    scene.run.output_interval = scene.run.end_time / 30.0;
    match std::env::args().nth(4).as_deref() {
        Some("elastic") => scene = scene.elastic(),
        Some("local") => scene.numerics.damping = solver::Damping::Local { alpha: 0.5 },
        Some("viscous") => {
            scene.numerics.damping = solver::Damping::MassProportional { alpha: 200.0 }
        }
        _ => {}
    }
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("bad scene: {e}");
            std::process::exit(2);
        }
    };
    let out = sim.run(&mut Silent);
    for r in &out.history {
        println!(
            "t {:.4} pen {:.4e} p {:.3} MPa len {:.3} KE {:.3e} el {:.3e} W {:.3e} fric {:.3e} err {:.2e}",
            r.time,
            r.penetration,
            r.pressure / 1e6,
            r.contact_length,
            r.kinetic,
            r.elastic,
            r.external_work,
            r.friction,
            r.balance_error
        );
    }
    println!("{:?} {:?}", out.status, out.reason);
    println!("{:#?}", out.counters);
}
