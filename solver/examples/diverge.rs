//! Diagnostic: runs a fragmenting paper scene to just before it diverges, then steps and prints
//! the energy ledger, to find which term creates energy.
//! `cargo run --release -p indent-solver --example diverge -- T_STOP RATE [mc|cut]`
use solver::observer::Silent;
use solver::{Scene, Simulation};

fn main() {
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let t_stop = arg(1, 0.094);
    let mut scene = Scene::paper(1.0);
    scene.strength.curve = solver::strength::SizeStrength::Exponential {
        l0: 0.32,
        rate: arg(2, 12.0),
        cap: 1000.0,
    };
    if std::env::args().nth(3).as_deref() != Some("cut") {
        scene.failure.mesh_line = solver::fracture::MeshLine::MohrCoulomb;
    }
    scene.run.end_time = t_stop;
    let mut sim = match Simulation::new(&scene) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("bad scene: {e}");
            std::process::exit(2);
        }
    };
    let out = sim.run(&mut Silent);
    println!("{:?} at {t_stop}", out.status);
    let sys = sim.system_mut();
    for s in 0..20000 {
        let r = sys.step();
        let e = sys.energies();
        if s % 200 == 0 || r.is_err() {
            println!(
                "step {s} KE {:.3e} Eel {:.3e} Eb {:.3e} W {:.3e} damp {:.3e} contact {:.3e} fric {:.3e} frac {:.3e} plast {:.3e} err {:.3e}",
                e.kinetic,
                e.elastic_elements,
                e.elastic_bonds,
                e.external_work,
                e.damping,
                e.contact,
                e.friction,
                e.fracture,
                e.plastic,
                sys.energy_error().0
            );
        }
        if let Err(h) = r {
            println!("halt at {s}: {h:?}");
            break;
        }
    }
}
