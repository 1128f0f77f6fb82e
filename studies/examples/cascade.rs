//! Diagnostic for issue 32: what a preset's case does after its first split with the paper's
//! stop off. Runs to T0, then steps one at a time, printing elements, splits (and refused ones),
//! the step, the largest speed, the smallest area and the energy ledger whenever the mesh
//! changes, and any intact bond whose elements no longer share an edge (a hanging node).
//! `cargo run --release -p indent-studies --example cascade -- PRESET T0 STEPS [key=value ...]`
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use solver::Simulation;
use solver::observer::Silent;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("calibrated-b1.0", String::as_str);
    let t0: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.364);
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(200);
    let mut scene = studies::presets::preset(name).unwrap().unwrap();
    scene.failure.stop_at_minimum = false;
    for kv in args.iter().skip(4) {
        let (k, v) = kv.split_once('=').unwrap();
        match k {
            "min_size_fraction" => scene.failure.min_size_fraction = v.parse().unwrap(),
            "min_area_fraction" => scene.failure.min_area_fraction = v.parse().unwrap(),
            "cells" if v == "crossed" => scene.mesh.cells = solver::Cells::Crossed,
            "safety" => scene.numerics.safety_factor = v.parse().unwrap(),
            _ => panic!("unknown {k}"),
        }
    }
    scene.run.end_time = t0;
    let mut sim = Simulation::new(&scene).unwrap();
    let out = sim.run(&mut Silent);
    println!("{:?} {:?} at {t0}", out.status, out.reason);
    let sys = sim.system_mut();
    let mut last = (0usize, 0u64);
    let mut rebuilds = sys.contacts().map_or(0, |c| c.broad_rebuilds().0);
    let mut quiet_rebuilds = 0u64;
    for s in 0..n {
        let r = sys.step();
        let dt = sys.time_step();
        let e = sys.energies();
        let c = sys.failure().unwrap().counts;
        let el = sys.elements();
        let vmax = (0..el.len()).map(|i| el.v[i].norm()).fold(0.0, f64::max);
        let amin = el.area.iter().copied().fold(f64::INFINITY, f64::min);
        let splits = c.shear_splits + c.tension_splits;
        let (err, _) = sys.energy_error();
        let now = sys.contacts().map_or(0, |c| c.broad_rebuilds().0);
        if now != rebuilds && el.len() == last.0 {
            quiet_rebuilds += now - rebuilds;
        }
        rebuilds = now;
        if s % 2000 == 0 {
            let (imax, _) = (0..el.len()).fold((0, 0.0), |(bi, bv), i| {
                let v = el.v[i].norm();
                if v > bv { (i, v) } else { (bi, bv) }
            });
            println!(
                "  rebuilds {now}, {quiet_rebuilds} without a split; fastest element {imax} v {:.3e} |fdot| {:.3e} area {:.2e}",
                el.v[imax].norm(),
                el.fdot[imax].norm(),
                el.area[imax]
            );
        }
        if el.len() != last.0 || splits != last.1 || s % 2000 == 0 || r.is_err() {
            println!(
                "step {s} t {:.6} el {} splits {splits} refused {} dt {:.3e} vmax {:.3e} amin {:.2e} KE {:.3e} Eel {:.3e} W {:.3e} pl {:.3e} frac {:.3e} fric {:.3e} err {:.2e}",
                sys.time(),
                el.len(),
                c.refused,
                dt,
                vmax,
                amin,
                e.kinetic,
                e.elastic_elements,
                e.external_work,
                e.plastic,
                e.fracture,
                e.friction,
                err
            );
            last = (el.len(), splits);
        }
        if let Some(nodes) = sys.nodes() {
            let b = sys.bonds();
            let el = sys.elements();
            let bad: Vec<usize> = (0..b.len())
                .filter(|&k| {
                    b.state[k] == solver::BondState::Intact
                        && nodes.shared(b.a[k] as usize, b.b[k] as usize).count() < 2
                })
                .collect();
            if !bad.is_empty() {
                println!(
                    "  {} intact bonds without a shared edge: {:?}",
                    bad.len(),
                    &bad[..bad.len().min(5)]
                );
                for &k in bad.iter().take(2) {
                    let (ea, eb) = (b.a[k] as usize, b.b[k] as usize);
                    println!(
                        "   bond {k} ({ea},{eb}) ends {:?} poly a {:?} b {:?} nodes {:?} {:?}",
                        b.ends[k],
                        el.ref_polygon(ea),
                        el.ref_polygon(eb),
                        nodes.of_element[ea],
                        nodes.of_element[eb]
                    );
                }
            }
        }
        if let Err(h) = r {
            println!("halt at {s}: {h:?}");
            break;
        }
    }
}
