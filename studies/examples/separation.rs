//! Diagnostic for issue 32's first lead: how the contact pairs of a fragmenting case stand.
//! Runs a preset with the paper's stop off to T0, then steps on to T1, printing every `DT_OUT`
//! seconds the pressure, splits, broken mesh lines, fragments, fragmented and cracked areas,
//! and the contact pairs: touching and still in touch (cohesive, frictional), touching after a
//! separation (the separation values), holding (apart for less than `contact.separation_time`),
//! and the separations and re-touches so far.
//! `cargo run --release -p indent-studies --example separation -- PRESET T0 T1 DT_OUT [dotted.key=value ...]`
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use solver::Simulation;
use solver::observer::Silent;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("calibrated-b1.0", String::as_str);
    let t0: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.36);
    let t1: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.40);
    let every: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1e-3);
    let mut scene = studies::presets::preset(name).unwrap().unwrap();
    scene.failure.stop_at_minimum = false;
    for kv in args.iter().skip(5) {
        let (key, value) = studies::study::parse_override(kv).unwrap();
        scene = studies::study::override_scene(&scene, &key, value, "separation").unwrap();
    }
    scene.run.end_time = t0;
    let half = 0.5 * scene.indenter.width;
    let mut sim = Simulation::new(&scene).unwrap();
    let start = std::time::Instant::now();
    let out = sim.run(&mut Silent);
    println!(
        "{:?} {:?} at {t0}; peak {:.2} MPa at {:.4} s",
        out.status,
        out.reason,
        out.peak.pressure / 1e6,
        out.peak.time
    );
    let sys = sim.system_mut();
    let mut next = sys.time();
    let mut peak: f64 = 0.0;
    let mut mean = (0.0, 0usize);
    println!(
        "t_s p_mpa p_mean_mpa splits broken frags frag_area touch_in touch_sep holding separations retouches ke err dt wall"
    );
    while sys.time() < t1 {
        let r = sys.step();
        let p = sys.contacts().map_or(0.0, |c| c.indenter().force.y) / half;
        mean = (mean.0 + p, mean.1 + 1);
        if r.is_err() || sys.time() >= next {
            let pm = mean.0 / mean.1 as f64;
            peak = peak.max(pm);
            mean = (0.0, 0);
            let c = sys.failure().unwrap().counts;
            let b = sys.bonds();
            let broken = b
                .state
                .iter()
                .filter(|s| **s != solver::BondState::Intact)
                .count();
            let el = sys.elements();
            let (ids, count) = solver::fracture::fragments(el.len(), b);
            let sizes = solver::fracture::fragment_sizes(&ids, count, &el.area);
            let pc = sys.contacts().unwrap().pair_counts();
            let e = sys.energies();
            println!(
                "{:.4} {:.2} {:.2} {} {broken} {count} {:.3} {} {} {} {} {} {:.3e} {:.1e} {:.2e} {:.0}",
                sys.time(),
                p / 1e6,
                pm / 1e6,
                c.shear_splits + c.tension_splits,
                sizes.total,
                pc.touching_in_touch,
                pc.touching_separated,
                pc.holding,
                pc.separations,
                pc.retouches,
                e.kinetic,
                sys.energy_error().0,
                sys.time_step(),
                start.elapsed().as_secs_f64()
            );
            next += every;
            if pm < 0.8 * peak && peak > 0.0 {
                println!(
                    "collapse: mean pressure {:.2} below 0.8 x {:.2}",
                    pm / 1e6,
                    peak / 1e6
                );
                break;
            }
        }
        if let Err(h) = r {
            println!("halt: {h:?}");
            break;
        }
    }
}
