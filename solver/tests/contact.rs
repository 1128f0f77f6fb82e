//! Verification of contact: energy in an elastic impact, no force at a gap, Coulomb friction on a
//! slope. Each test's doc comment states the claim, the reference value and the tolerance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::contact::ContactParams;
use solver::element::{FIX_X, FIX_Y};
use solver::math::{Real, Vec2, vec2};
use solver::mesh::{self, Mesh};
use solver::{BondParams, Damping, Elastic, IntegratorParams, System};

/// Two meshes side by side as one mesh (no shared vertices, so no bonds between them).
fn join(a: Mesh, b: Mesh) -> Mesh {
    let mut m = a;
    let off = m.vertices.len() as u32;
    m.vertices.extend(b.vertices);
    m.polygons.extend(
        b.polygons
            .into_iter()
            .map(|p| p.into_iter().map(|k| k + off).collect()),
    );
    m
}

/// Undamped, frictionless elastic impact: two bonded 3 × 3 blocks of ice (1 m), 1 mm apart,
/// approach each other at ±1 m/s (frictionless, because Poisson expansion of the faces against
/// friction dissipates energy physically). After they have separated, the mechanical energy (kinetic + elastic) is at least 99%
/// of the initial kinetic energy and at most 101% of it (contact neither loses nor creates more
/// than 1%), and the contact springs hold nothing.
#[test]
fn elastic_impact_returns_kinetic_energy() {
    let a = mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 3, 3);
    let b = mesh::structured_quads(vec2(1.001, 0.0), 1.0, 1.0, 3, 3);
    let m = join(a, b);
    let mut sys = System::new(
        &m,
        Elastic::default(),
        BondParams::default(),
        IntegratorParams::default(),
    );
    let frictionless = ContactParams {
        friction_deg: 0.0,
        cohesion: 0.0,
        ..ContactParams::default()
    };
    sys.enable_contact(frictionless, None);
    for i in 0..sys.elements().len() {
        let v = if sys.elements().ref_centroid[i].x < 1.0 {
            1.0
        } else {
            -1.0
        };
        sys.elements_mut().v[i] = vec2(v, 0.0);
    }
    let ke0: Real = (0..sys.elements().len())
        .map(|i| sys.elements().kinetic_energy(i))
        .sum();
    let mut touched = false;
    let mut steps_apart = 0;
    while steps_apart < 2000 {
        sys.step().unwrap();
        let (ee, _) = sys.contacts().unwrap().active_points();
        touched |= ee > 0;
        if touched && ee == 0 {
            steps_apart += 1;
        }
        assert!(sys.steps() < 200_000, "blocks never separated");
    }
    let e = sys.energies();
    let ratio = e.mechanical() / ke0;
    eprintln!(
        "impact: energy after/before = {ratio:.5}, contact store {:.2e}, friction {:.2e} J/m",
        e.contact, e.friction
    );
    assert!(touched);
    assert!((0.99..=1.01).contains(&ratio), "energy ratio {ratio}");
    assert!(e.contact.abs() < 1e-12 * ke0);
    // The blocks move apart.
    let vl = sys.elements().v[0].x;
    assert!(vl < 0.0, "left block still moving right: {vl}");
}

/// No force at a positive gap: two elements 1 µm apart (gap > 0) exert no contact force on each
/// other (exactly zero), while at 1 µm overlap they repel.
#[test]
fn no_force_at_positive_gap() {
    for (gap, expect_force) in [(1e-6, false), (-1e-6, true)] {
        let a = mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 1, 1);
        let b = mesh::structured_quads(vec2(1.0 + gap, 0.0), 1.0, 1.0, 1, 1);
        let mut sys = System::new(
            &join(a, b),
            Elastic::default(),
            BondParams::default(),
            IntegratorParams::default(),
        );
        sys.enable_contact(ContactParams::default(), None);
        sys.compute_forces();
        let f = sys.elements().force[0];
        if expect_force {
            assert!(f.x < 0.0, "overlap must repel: {f:?}");
        } else {
            assert_eq!(f, Vec2::zeros(), "force at a positive gap");
        }
    }
}

/// Block on a slope: a 1 m ice block rests on a fixed ice base (friction φ = 30°, no cohesion);
/// gravity tilts slowly (quasi-statically) from 0° to 40°. Claim: the block starts to slide (its
/// speed passes 1 mm/s) when tan θ = tan φ within 2%, and it moves less than 1 mm (elastic
/// deflection is about 10 µm) while tan θ < 0.98 tan φ.
///
/// Regression: with one contact point at the centre of each half-edge the block's support polygon
/// was [L/4, 3L/4], and it tipped over at tan θ = 0.5, which looked like early sliding.
#[test]
fn block_on_slope_slides_at_friction_angle() {
    let base = mesh::structured_quads(vec2(-5.0, -1.0), 10.0, 1.0, 1, 1);
    let block = mesh::structured_quads(vec2(0.0, 0.0), 1.0, 1.0, 1, 1);
    let mut sys = System::new(
        &join(base, block),
        Elastic::default(),
        BondParams::default(),
        IntegratorParams {
            damping: Damping::MassProportional { alpha: 50.0 },
            ..IntegratorParams::default()
        },
    );
    sys.elements_mut().fixity[0] = FIX_X | FIX_Y;
    let phi: Real = 30.0;
    sys.enable_contact(
        ContactParams {
            friction_deg: phi,
            cohesion: 0.0,
            separation_friction_deg: phi,
            separation_cohesion: 0.0,
            ..ContactParams::default()
        },
        None,
    );
    let g = 9.81;
    // Settle under vertical gravity.
    sys.gravity = vec2(0.0, -g);
    sys.run(20_000).unwrap();
    let x0 = sys.elements().c[1].x;
    let dt = sys.time_step();
    let ramp_time = 4.0;
    let steps = (ramp_time / dt) as u64;
    let theta_max: Real = 40.0_f64.to_radians();
    let mu = phi.to_radians().tan();
    let mut onset = None;
    for s in 0..steps {
        let theta = theta_max * s as Real / steps as Real;
        sys.gravity = vec2(g * theta.sin(), -g * theta.cos());
        sys.step().unwrap();
        let moved = sys.elements().c[1].x - x0;
        if theta.tan() < 0.98 * mu {
            assert!(
                moved.abs() < 1e-3,
                "moved {moved} m at tan θ = {:.4} < 0.98 μ",
                theta.tan()
            );
        }
        if onset.is_none() && sys.elements().v[1].x > 1e-3 {
            onset = Some(theta);
        }
    }
    let onset = onset.expect("block never slid");
    eprintln!(
        "slope: slides at tan θ = {:.4}, tan φ = {mu:.4}",
        onset.tan()
    );
    assert!(
        (onset.tan() / mu - 1.0).abs() < 0.02,
        "onset tan θ = {}",
        onset.tan()
    );
}
