//! Diagnostic for fragmenting runs that diverge: runs the paper's B = 1 m scene with an exponential
//! size–strength curve to `T_STOP`, then steps on, printing the energy ledger and the largest
//! overlap area between any two elements' current polygons (with whether they are bonded).
//! `cargo run --release -p indent-solver --example diverge -- T_STOP RATE [mc|cut]`
use solver::geometry::{aabb, clip_by_line, signed_area};
use solver::math::Vec2;
use solver::observer::Silent;
use solver::{BondState, Scene, Simulation, System};

/// Area of the intersection of two convex CCW polygons.
fn overlap_area(p: &[Vec2], q: &[Vec2]) -> f64 {
    let mut cur = p.to_vec();
    let m = q.len();
    for k in 0..m {
        let (a, b) = (q[k], q[(k + 1) % m]);
        let e = b - a;
        let (inside, _) = clip_by_line(&cur, a, Vec2::new(e.y, -e.x));
        cur = inside;
        if cur.len() < 3 {
            return 0.0;
        }
    }
    signed_area(&cur).abs()
}

/// The pair with the largest overlap relative to the smaller area: (ratio, i, j, bonded).
fn worst_overlap(sys: &System) -> (f64, usize, usize, bool) {
    let el = sys.elements();
    let polys: Vec<Vec<Vec2>> = (0..el.len()).map(|i| el.current_polygon(i)).collect();
    let boxes: Vec<_> = polys.iter().map(|p| aabb(p)).collect();
    let mut worst = (0.0, 0, 0, false);
    for i in 0..polys.len() {
        for j in i + 1..polys.len() {
            if !boxes[i].intersects(&boxes[j]) {
                continue;
            }
            let r = overlap_area(&polys[i], &polys[j]) / el.area[i].min(el.area[j]);
            if r > worst.0 {
                let bonded = (0..sys.bonds().len()).any(|k| {
                    sys.bonds().state[k] == BondState::Intact
                        && ((sys.bonds().a[k] as usize, sys.bonds().b[k] as usize) == (i, j)
                            || (sys.bonds().a[k] as usize, sys.bonds().b[k] as usize) == (j, i))
                });
                worst = (r, i, j, bonded);
            }
        }
    }
    worst
}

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
            let (ov, i, j, bonded) = worst_overlap(sys);
            println!(
                "step {s} KE {:.3e} Eel {:.3e} W {:.3e} contact {:.3e} fric {:.3e} frac {:.3e} \
                 worst overlap {:.2e} of ({i}, {j}) bonded {bonded}",
                e.kinetic,
                e.elastic_elements,
                e.external_work,
                e.contact,
                e.friction,
                e.fracture,
                ov
            );
        }
        if let Err(h) = r {
            println!("halt at {s}: {h:?}");
            break;
        }
    }
}
