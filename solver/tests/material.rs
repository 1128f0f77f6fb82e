//! Verification of the elastic–viscoplastic Mohr–Coulomb law against closed-form values.
//!
//! Each test is one physical claim; its doc comment states the claim, the reference value and the
//! tolerance. The reference values are derived here independently of the implementation:
//! for the paper's ice (E = 3.5 GPa, ν = 0.35) the shear surface has `H_s = μ + (λ+μ) sin²φ`
//! (2.3765 GPa at φ = 30°) and the tension cut-off `H_t = λ + 2μ`, and Perzyna relaxation at fixed
//! strain has `τ = F0/(γ H)`. Numbers are printed with `--nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use solver::Elastic;
use solver::material::{Flow, Mode, Plastic, PlasticState, principal};
use solver::math::{Mat2, Real, mat2, rotation};

const ICE: Elastic = Elastic {
    young: 3.5e9,
    poisson: 0.35,
    density: 917.0,
};

fn relative(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs()
}

fn rate_independent(softening: bool) -> Plastic {
    Plastic {
        mode: Mode::RateIndependent,
        softening,
        ..Plastic::default()
    }
}

fn sin_cos_deg(deg: Real) -> (Real, Real) {
    deg.to_radians().sin_cos()
}

/// Shear coupling `H_s = a·C_p·a = μ + (λ+μ) sin²φ`, Pa.
fn shear_coupling(phi_deg: Real) -> Real {
    let (l, mu) = (ICE.lambda(), ICE.shear_modulus());
    mu + (l + mu) * sin_cos_deg(phi_deg).0.powi(2)
}

/// Plane-strain UCS `2c cos φ/(1 − sin φ)`, Pa.
fn ucs(c: Real, phi_deg: Real) -> Real {
    let (s, co) = sin_cos_deg(phi_deg);
    2.0 * c * co / (1.0 - s)
}

/// One increment of plane-strain uniaxial stress (σ_xx = 0) at axial strain `eyy`. The lateral
/// strain is found on copies of the state and the state is committed at the converged lateral
/// strain; returns the stress. σ_xx(ε_xx) is increasing and piecewise linear, with a downward jump
/// where softening switches on, so the root is bracketed (steps of the elastic tangent, doubled
/// until the sign changes) and then found by the Illinois variant of regula falsi.
fn uniaxial(p: &Plastic, eyy: Real, exx: &mut Real, scale: Real, state: &mut PlasticState) -> Mat2 {
    let eval = |x: Real| {
        let mut st = *state;
        let sig = p.update(&ICE, &mat2(x, 0.0, 0.0, eyy), 1.0, scale, &mut st);
        (sig, st)
    };
    let x0 = *exx;
    let (s0, st0) = eval(x0);
    let mut best = (x0, s0, st0);
    let mut consider = |x: Real| {
        let (sig, st) = eval(x);
        if sig.m11.abs() < best.1.m11.abs() {
            best = (x, sig, st);
        }
        sig.m11
    };
    let mut width = (s0.m11.abs() / ICE.p_wave_modulus()).max(1e-15);
    let (mut lo, mut flo, mut hi, mut fhi) = (x0, s0.m11, x0, s0.m11);
    for _ in 0..200 {
        if flo <= 0.0 && fhi >= 0.0 {
            break;
        }
        if flo > 0.0 {
            lo -= width;
            flo = consider(lo);
        } else {
            hi += width;
            fhi = consider(hi);
        }
        width *= 2.0;
    }
    let mut side = 0;
    for _ in 0..200 {
        if (fhi - flo) <= 0.0 || hi - lo <= 1e-16 * hi.abs().max(lo.abs()) {
            break;
        }
        let x = (lo * fhi - hi * flo) / (fhi - flo);
        let fx = consider(x);
        if fx.abs() <= 1e-9 {
            break;
        }
        if fx < 0.0 {
            (lo, flo) = (x, fx);
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            (hi, fhi) = (x, fx);
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    *exx = best.0;
    *state = best.2;
    best.1
}

/// Loads a fresh element in plane-strain uniaxial stress to axial strain `end` in `n` equal
/// increments; returns the axial stress σ_yy and lateral residual σ_xx of every increment.
fn uniaxial_path(p: &Plastic, end: Real, n: usize, scale: Real) -> Vec<(Real, Real, bool)> {
    let mut state = PlasticState::default();
    let mut exx = 0.0;
    (1..=n)
        .map(|k| {
            let sig = uniaxial(p, end * k as Real / n as Real, &mut exx, scale, &mut state);
            (sig.m22, sig.m11, state.softened)
        })
        .collect()
}

/// Rate-independent plane-strain uniaxial compression (σ_xx = 0 iterated each increment, softening
/// off) yields at the unconfined compressive strength `S = 2c cos φ/(1 − sin φ)` = 5.196 MPa: the
/// peak and the plateau of |σ_yy| equal S within 0.5%. With softening on, every increment after
/// first yield carries the residual strength `S_r = 2c_r cos φ_r/(1 − sin φ_r)` = 4.215 Pa within
/// 1e-6 relative.
#[test]
fn uniaxial_compression_yields_at_ucs_then_softens() {
    let s_peak = ucs(1.5e6, 30.0);
    let path = uniaxial_path(&rate_independent(false), -3e-3, 150, 1.0);
    let peak = path.iter().map(|r| -r.0).fold(0.0, Real::max);
    let last = -path.last().unwrap().0;
    let lateral = path.iter().map(|r| r.1.abs()).fold(0.0, Real::max);
    println!(
        "UCS: S = {s_peak:.6e} Pa, peak {peak:.6e}, plateau {last:.6e}, max |σxx| {lateral:.1e}"
    );
    assert!((s_peak - 5.196152e6).abs() < 1.0);
    assert!(relative(peak, s_peak) < 5e-3, "peak {peak}");
    assert!(relative(last, s_peak) < 5e-3, "plateau {last}");
    assert!(lateral < 1e-6 * s_peak);

    let s_res = ucs(2.0, 3.0);
    let path = uniaxial_path(&rate_independent(true), -3e-3, 150, 1.0);
    let first = path.iter().position(|r| r.2).unwrap();
    let before = -path[first - 1].0;
    let worst = path[first..]
        .iter()
        .map(|r| relative(-r.0, s_res))
        .fold(0.0, Real::max);
    println!(
        "softened at increment {first}: |σyy| {before:.4e} Pa before, then S_r = {s_res:.6} Pa, \
         worst relative error {worst:.2e}"
    );
    assert!(before <= s_peak * (1.0 + 1e-9) && before > 0.95 * s_peak);
    assert!((s_res - 4.2148).abs() < 1e-3, "{s_res}");
    assert!(worst < 1e-6, "{worst}");
}

/// Rate-independent plane-strain uniaxial tension (σ_xx = 0) yields at the cut-off T = 0.5 MPa:
/// peak and plateau of σ_yy within 0.5% (softening off). With softening on, every increment after
/// first yield carries T_r = 1 Pa within 1e-6 relative.
#[test]
fn uniaxial_tension_yields_at_cutoff_then_softens() {
    let t = 0.5e6;
    let path = uniaxial_path(&rate_independent(false), 3e-4, 150, 1.0);
    let peak = path.iter().map(|r| r.0).fold(0.0, Real::max);
    let last = path.last().unwrap().0;
    println!("tension: T = {t:.4e} Pa, peak {peak:.6e}, plateau {last:.6e}");
    assert!(relative(peak, t) < 5e-3 && relative(last, t) < 5e-3);

    let path = uniaxial_path(&rate_independent(true), 3e-4, 150, 1.0);
    let first = path.iter().position(|r| r.2).unwrap();
    let worst = path[first..]
        .iter()
        .map(|r| relative(r.0, 1.0))
        .fold(0.0, Real::max);
    println!(
        "softened at increment {first} ({:.4e} Pa before), then T_r: worst relative error {worst:.2e}",
        path[first - 1].0
    );
    assert!(worst < 1e-6, "{worst}");
}

/// Strength scale: with s = 2 the rate-independent uniaxial compressive peak doubles to
/// 2S = 10.392 MPa within 0.5%.
#[test]
fn strength_scale_doubles_compressive_peak() {
    let path = uniaxial_path(&rate_independent(false), -5e-3, 250, 2.0);
    let peak = path.iter().map(|r| -r.0).fold(0.0, Real::max);
    let expected = 2.0 * ucs(1.5e6, 30.0);
    println!("s = 2: peak {peak:.6e} Pa, 2S = {expected:.6e} Pa");
    assert!(relative(peak, expected) < 5e-3, "{peak}");
}

/// Strain with in-plane principal stresses σm ± R at 45° (pure shear on a confining mean stress).
fn shear_strain(mean: Real, radius: Real) -> Mat2 {
    let (l, mu) = (ICE.lambda(), ICE.shear_modulus());
    let a = mean / (2.0 * (l + mu));
    let g = radius / (2.0 * mu);
    mat2(a, g, g, a)
}

/// Perzyna, linear Φ, at fixed strain after a jump into the shear region (σm = −4 MPa, R = 4 MPa:
/// F_tr = 0.701 MPa, below the cut-off; softening off): the overstress relaxes as
/// `F_tr exp(−t/τ)` with `τ = F0/(γ H_s)` = 0.0547 s within 1% over three τ, and the state at
/// t = 3τ is the same to 1e-9 relative for Δt = τ/10, τ/100 and one step of 3τ.
#[test]
fn perzyna_relaxation_is_exponential_and_step_independent() {
    let p = Plastic {
        softening: false,
        ..Plastic::default()
    };
    let strength = p.limits(1.0, false);
    let tau = p.reference_stress / (p.fluidity * shear_coupling(30.0));
    let eps = shear_strain(-4e6, 4e6);
    let f_tr = strength.yield_function(&ICE.stress(&eps));
    println!("τ = {tau:.6} s, F_tr = {f_tr:.6e} Pa");
    assert!((tau - 0.05466).abs() < 1e-5);
    assert!(f_tr > 0.5e6 && strength.tension_cutoff(principal(&ICE.stress(&eps)).major) < 0.0);

    let run = |steps: usize| {
        let dt = 3.0 * tau / steps as Real;
        let mut state = PlasticState::default();
        let mut worst: Real = 0.0;
        let mut sig = Mat2::zeros();
        for k in 1..=steps {
            sig = p.update(&ICE, &eps, dt, 1.0, &mut state);
            let exact = f_tr * (-(k as Real) * dt / tau).exp();
            worst = worst.max(relative(strength.yield_function(&sig), exact));
        }
        (sig, worst)
    };
    let (s10, w10) = run(10);
    let (s100, w100) = run(100);
    let (s1, w1) = run(1);
    let f3 = strength.yield_function(&s100);
    println!(
        "F(3τ) = {f3:.6e} Pa (exact {:.6e}); worst error vs exp: {w10:.1e} (τ/10), {w100:.1e} \
         (τ/100), {w1:.1e} (3τ); state differences {:.1e}, {:.1e}",
        f_tr * (-3.0 as Real).exp(),
        (s10 - s100).norm() / s100.norm(),
        (s1 - s100).norm() / s100.norm()
    );
    assert!(w10 < 1e-2 && w100 < 1e-2 && w1 < 1e-2);
    assert!((s10 - s100).norm() < 1e-9 * s100.norm());
    assert!((s1 - s100).norm() < 1e-9 * s100.norm());
    let (f10, f1) = (strength.yield_function(&s10), strength.yield_function(&s1));
    assert!(relative(f10, f3) < 1e-9 && relative(f1, f3) < 1e-9);
}

/// Runs pure shear at rate ġ (principal strain rate (ġ, −ġ) at 45°) on a confining mean stress
/// of −4 MPa from just below yield for `duration` seconds; returns the final overstress.
fn shear_at_rate(p: &Plastic, gdot: Real, dt: Real, duration: Real) -> Real {
    let base = shear_strain(-4e6, 3.2e6);
    let mut state = PlasticState::default();
    let mut sig = Mat2::zeros();
    let steps = (duration / dt).round() as usize;
    for k in 1..=steps {
        let g = gdot * k as Real * dt;
        let eps = base + mat2(0.0, g, g, 0.0);
        sig = p.update(&ICE, &eps, dt, 1.0, &mut state);
    }
    p.limits(1.0, false).yield_function(&sig)
}

/// Perzyna, linear Φ, pure shear at constant rate ġ = 1e-3 /s (softening off): from
/// `Ḟ = a·C_p·ε̇ − F/τ` with `a·C_p·ε̇ = 2μġ` for the shear gradient and principal rate (ġ, −ġ),
/// the steady overstress is `F_ss = τ 2μ ġ` = 1.417e5 Pa; after 12 τ at Δt = τ/1000 it matches within
/// 1%.
#[test]
fn perzyna_linear_steady_overstress_under_constant_rate() {
    let p = Plastic {
        softening: false,
        ..Plastic::default()
    };
    let tau = p.reference_stress / (p.fluidity * shear_coupling(30.0));
    let gdot = 1e-3;
    let expected = tau * 2.0 * ICE.shear_modulus() * gdot;
    let f = shear_at_rate(&p, gdot, tau / 1000.0, 12.0 * tau + 0.05);
    println!(
        "linear: F_ss = {f:.6e} Pa, analytic τ·2μġ = {expected:.6e} Pa ({:+.3}%)",
        100.0 * (f / expected - 1.0)
    );
    assert!(relative(f, expected) < 1e-2);
}

/// Perzyna, power law Φ = (F/F0)^3, pure shear at ġ = 1e-3 /s (softening off): the steady
/// overstress solves `γ H_s (F/F0)^N = 2μġ`, i.e. `F_ss = F0 (2μġ/(γ H_s))^{1/3}` = 6.207e5 Pa;
/// after 1.5 s at Δt = 1e-4 s it matches within 1%.
#[test]
fn perzyna_power_law_steady_overstress_under_constant_rate() {
    let n = 3.0;
    let p = Plastic {
        softening: false,
        flow: Flow::Power { exponent: n },
        ..Plastic::default()
    };
    let gdot = 1e-3;
    let ratio = 2.0 * ICE.shear_modulus() * gdot / (p.fluidity * shear_coupling(30.0));
    let expected = p.reference_stress * ratio.powf(1.0 / n);
    let f = shear_at_rate(&p, gdot, 1e-4, 1.5);
    println!(
        "power N = 3: F_ss = {f:.6e} Pa, analytic {expected:.6e} Pa ({:+.3}%)",
        100.0 * (f / expected - 1.0)
    );
    assert!((expected - 6.207e5).abs() < 1e3);
    assert!(relative(f, expected) < 1e-2);
}

/// Strain states sweeping every region of principal space (elastic, shear face, tension face,
/// shear/tension corner, biaxial-tension apex, deep compression), at several orientations and with
/// and without a prior plastic strain that is not coaxial with them.
fn sweep() -> Vec<(Mat2, Mat2)> {
    let prior = [Mat2::zeros(), mat2(2e-4, -1e-4, -1e-4, -3e-4)];
    let values: Vec<Real> = (0..19).map(|k| -3e-3 + 2.5e-4 * k as Real).collect();
    let mut out = Vec::new();
    for ep in prior {
        for theta in [0.0, 0.4, 1.1, 2.5] {
            let q = rotation(theta);
            for &e1 in &values {
                for &e2 in &values {
                    out.push((q * mat2(e1, 0.0, 0.0, e2) * q.transpose(), ep));
                }
            }
        }
    }
    out
}

/// Consistency of the rate-independent return (softening off) over the sweep: elastic steps return
/// exactly `C:(ε − εp)` with the state untouched; after a return the stress is on the yield
/// surface (`|max F| < 1e-9 c`), the plastic increment is coaxial with the stress and lies in the
/// normal cone of the active surfaces (associated flow, Koiter at corners: non-negative multipliers,
/// residual below 1e-9 of |Δεp|), and `σzz = ν(σxx + σyy)` to 1e-9 relative.
#[test]
fn rate_independent_return_is_on_surface_and_normal() {
    let p = rate_independent(false);
    let st = p.limits(1.0, false);
    let (s, _) = sin_cos_deg(30.0);
    let shear_grad = [0.5 * (1.0 + s), -0.5 * (1.0 - s)];
    let tol_f = 1e-9 * p.cohesion;
    let mut counts = [0usize; 5]; // elastic, shear, tension, shear+tension, biaxial apex
    for (eps, ep0) in sweep() {
        let mut state = PlasticState {
            plastic_strain: ep0,
            ..PlasticState::default()
        };
        let trial = ICE.stress(&(eps - ep0));
        let sig = p.update(&ICE, &eps, 1e-3, 1.0, &mut state);
        let szz = p.sigma_zz(&ICE, &eps, &state);
        assert!((szz - ICE.poisson * sig.trace()).abs() <= 1e-9 * sig.norm().max(1.0));
        if st.yield_function(&trial) <= 0.0 {
            assert_eq!(sig, trial);
            assert_eq!(state.plastic_strain, ep0);
            counts[0] += 1;
            continue;
        }
        let f = st.yield_function(&sig);
        assert!(f.abs() < tol_f, "F = {f} after return from {trial}");
        let d = state.plastic_strain - ep0;
        let comm = sig * d - d * sig;
        assert!(comm.norm() <= 1e-9 * sig.norm() * d.norm(), "not coaxial");
        let pr = principal(&sig);
        // The principal frame of σ (of Δεp when σ is isotropic, at the biaxial apex).
        let n1 = if pr.major - pr.minor > 1e-9 * sig.norm() {
            pr.direction
        } else {
            principal(&d).direction
        };
        let n2 = solver::math::perp(&n1);
        let e = [n1.dot(&(d * n1)), n2.dot(&(d * n2))];
        let mut grads = Vec::new();
        if st.shear(pr.major, pr.minor).abs() < 1e-6 * p.cohesion {
            grads.push(shear_grad);
        }
        if (pr.major - st.tension).abs() < 1e-6 * p.cohesion {
            grads.push([1.0, 0.0]);
        }
        if (pr.minor - st.tension).abs() < 1e-6 * p.cohesion {
            grads.push([0.0, 1.0]);
        }
        let en = e[0].hypot(e[1]);
        match grads[..] {
            [a] => {
                let mu = (e[0] * a[0] + e[1] * a[1]) / (a[0] * a[0] + a[1] * a[1]);
                let r = (e[0] - mu * a[0]).hypot(e[1] - mu * a[1]);
                assert!(mu > 0.0 && r < 1e-9 * en, "not normal: e {e:?}, a {a:?}");
                counts[if a == shear_grad { 1 } else { 2 }] += 1;
            }
            [a, b] => {
                let det = a[0] * b[1] - a[1] * b[0];
                let mu_a = (e[0] * b[1] - e[1] * b[0]) / det;
                let mu_b = (a[0] * e[1] - a[1] * e[0]) / det;
                assert!(
                    mu_a >= -1e-9 * en && mu_b >= -1e-9 * en,
                    "outside the cone: {e:?}"
                );
                counts[if a == shear_grad { 3 } else { 4 }] += 1;
            }
            _ => panic!("unexpected active set {grads:?} at {sig}"),
        }
    }
    println!("elastic, shear face, tension face, shear/tension corner, biaxial apex: {counts:?}");
    assert!(counts.iter().all(|&c| c > 0), "{counts:?}");
}

/// Viscoplastic returns over the sweep with a large step (Δt = τ_s, so overstresses are large and
/// corners frequent) satisfy Perzyna–Koiter backward Euler for all four principal-space surfaces
/// at the new stress, `Δεp = Σ_i Δλ_i a_i` with `Δλ_i = k_i ⟨F_i⟩` (linear, k_i =
/// (exp(Δt/τ_i) − 1)/H_i, the exponentially fitted fluidity) or `Δλ_i = γΔt ⟨F_i/F0⟩^3` (power
/// law), to 1e-9 of |Δεp| (plus the round-off 1e-15 |εp| of forming Δεp = εp_new − εp_old).
#[test]
fn viscoplastic_return_satisfies_backward_euler_at_corners() {
    let (s, c) = sin_cos_deg(30.0);
    let grads = [
        [0.5 * (1.0 + s), -0.5 * (1.0 - s)],
        [-0.5 * (1.0 - s), 0.5 * (1.0 + s)],
        [1.0, 0.0],
        [0.0, 1.0],
    ];
    let h = [
        shear_coupling(30.0),
        shear_coupling(30.0),
        ICE.p_wave_modulus(),
        ICE.p_wave_modulus(),
    ];
    for flow in [Flow::Linear, Flow::Power { exponent: 3.0 }] {
        let p = Plastic {
            softening: false,
            flow,
            ..Plastic::default()
        };
        let (f0, gamma) = (p.reference_stress, p.fluidity);
        let dt = f0 / (gamma * h[0]);
        let mut multi = 0;
        let mut worst: Real = 0.0;
        for (eps, ep0) in sweep() {
            let mut state = PlasticState {
                plastic_strain: ep0,
                ..PlasticState::default()
            };
            let sig = p.update(&ICE, &eps, dt, 1.0, &mut state);
            let d = state.plastic_strain - ep0;
            if d == Mat2::zeros() {
                continue;
            }
            let pr = principal(&sig);
            let n1 = if pr.major - pr.minor > 1e-9 * sig.norm() {
                pr.direction
            } else {
                principal(&d).direction
            };
            let n2 = solver::math::perp(&n1);
            let e = [n1.dot(&(d * n1)), n2.dot(&(d * n2))];
            let fs = [
                0.5 * (pr.major - pr.minor) + 0.5 * (pr.major + pr.minor) * s - p.cohesion * c,
                0.5 * (pr.minor - pr.major) + 0.5 * (pr.major + pr.minor) * s - p.cohesion * c,
                pr.major - p.tension,
                pr.minor - p.tension,
            ];
            let mut expected = [0.0; 2];
            let mut active = 0;
            for i in 0..4 {
                if fs[i] > 0.0 {
                    active += 1;
                    let dl = match flow {
                        Flow::Linear => ((gamma * h[i] * dt / f0).exp_m1() / h[i]) * fs[i],
                        Flow::Power { exponent } => gamma * dt * (fs[i] / f0).powf(exponent),
                    };
                    expected[0] += dl * grads[i][0];
                    expected[1] += dl * grads[i][1];
                }
            }
            if active > 1 {
                multi += 1;
            }
            // Tolerance 1e-9 |Δεp| plus the round-off of forming Δεp = εp_new − εp_old.
            let allowed = 1e-9 * e[0].hypot(e[1]) + 1e-15 * state.plastic_strain.norm();
            let err = (e[0] - expected[0]).hypot(e[1] - expected[1]) / allowed;
            worst = worst.max(err);
        }
        println!(
            "{flow:?}: {multi} returns with several surfaces active, worst error {worst:.2} of the \
             tolerance"
        );
        assert!(multi > 0);
        assert!(worst <= 1.0, "{worst}");
    }
}

/// Isotropy/objectivity: rotating the strain and the prior plastic strain by Q rotates the returned
/// stress and the new plastic strain by Q, to 1e-12 relative (of the trial stress and of εp), in
/// every region of the sweep (both modes, softening on).
#[test]
fn update_is_rotation_equivariant() {
    let q = rotation(0.77);
    for mode in [Mode::RateIndependent, Mode::Viscoplastic] {
        let p = Plastic {
            mode,
            ..Plastic::default()
        };
        for (eps, ep0) in sweep() {
            let mut a = PlasticState {
                plastic_strain: ep0,
                ..PlasticState::default()
            };
            let mut b = PlasticState {
                plastic_strain: q * ep0 * q.transpose(),
                ..PlasticState::default()
            };
            let sa = p.update(&ICE, &eps, 0.01, 1.0, &mut a);
            let sb = p.update(&ICE, &(q * eps * q.transpose()), 0.01, 1.0, &mut b);
            // Relative to the trial stress: a softened stress of a few Pa carries the round-off
            // of C:(ε − εp) at MPa scale.
            let trial = ICE.stress(&(eps - ep0)).norm();
            let ds = (q * sa * q.transpose() - sb).norm();
            assert!(ds <= 1e-12 * trial, "{ds} at {eps}");
            let de = (q * a.plastic_strain * q.transpose() - b.plastic_strain).norm();
            assert!(de <= 1e-12 * a.plastic_strain.norm() + 1e-18, "{de}");
            assert_eq!(a.softened, b.softened);
        }
    }
}

/// In-plane double contraction `a : b` of two symmetric tensors, the work of a stress on a
/// strain increment in plane strain (ε_zz = 0, so σ_zz does no work).
fn ddot(a: &Mat2, b: &Mat2) -> Real {
    a[(0, 0)] * b[(0, 0)] + a[(1, 1)] * b[(1, 1)] + 2.0 * a[(0, 1)] * b[(0, 1)]
}

/// Energy balance of one element under a strain path that goes well into plastic flow: the
/// dissipation the return mapping books, `σ_new : Δεp` per return (the stress it ends on times the
/// plastic increment, the backward-Euler dissipation), plus the stored energy `½ σ : (ε − εp)`,
/// equals the work the stresses do, integrated by the trapezoid rule `Σ ½(σ_{k−1} + σ_k) : Δε`
/// as the explicit integrator does. Path: pure shear on a confining mean of −4 MPa, from zero
/// strain to 10 times the yield shear strain, rate-independent Mohr–Coulomb (φ = 30°, associated,
/// dilating), softening off, in `n` equal increments. Claim: the relative mismatch
/// `|W − ψ − D| / W` is below 1e-3 at n = 20 (two increments to yield) and below 1e-6 at
/// n = 2000, and falls faster than first order (by more than 1000 for the 100 times smaller
/// increment). The error left is the work of the elastic strain that changes within a plastic
/// increment (`½ C Δεp : Δεe` per return), which steady flow does not have.
///
/// Measured: 1.4e-4 and 3.7e-8. The earlier booking, `½(σ_trial + σ_new) : Δεp` (the elastic
/// energy a return releases at fixed total strain), overcounts by `½ Δεp : C : Δεp` per return, a
/// first-order error: 4.3e-2 and 4.3e-4 here, and 3–6% of the energy in the conforming
/// continuum's stiff limit-load runs, whose steps are 20 times the bonded continuum's.
#[test]
fn return_mapping_dissipation_closes_the_work_balance() {
    let p = rate_independent(false);
    let base = shear_strain(-4e6, 0.0);
    let yield_shear = 3.2e6 / (2.0 * ICE.shear_modulus());
    let run = |n: usize| {
        let mut state = PlasticState::default();
        let (mut work, mut sig_old, mut eps_old) = (0.0, Mat2::zeros(), Mat2::zeros());
        let mut booked_old_rule = 0.0;
        for k in 0..=n {
            let g = 10.0 * yield_shear * k as Real / n as Real;
            let eps = base + mat2(0.0, g, g, 0.0);
            let trial = ICE.stress(&state.elastic_strain(&eps));
            let before = state.plastic_strain;
            let sig = p.update(&ICE, &eps, 1e-3, 1.0, &mut state);
            booked_old_rule += 0.5 * ddot(&(trial + sig), &(state.plastic_strain - before));
            if k > 0 {
                work += 0.5 * ddot(&(sig_old + sig), &(eps - eps_old));
            }
            (sig_old, eps_old) = (sig, eps);
        }
        let stored = 0.5 * ddot(&sig_old, &state.elastic_strain(&eps_old));
        // The work from the unstressed state to the base strain is elastic: ψ(base).
        let w = work + 0.5 * ddot(&ICE.stress(&base), &base);
        (
            (w - stored - state.dissipation).abs() / w,
            (w - stored - booked_old_rule).abs() / w,
        )
    };
    let (coarse, coarse_old) = run(20);
    let (fine, fine_old) = run(2000);
    println!(
        "|W − ψ − D| / W: {coarse:.2e} (n = 20), {fine:.2e} (n = 2000); with ½(σ_tr + σ_new) : Δεp: \
         {coarse_old:.2e}, {fine_old:.2e}"
    );
    assert!(coarse < 1e-3, "n = 20: {coarse:.3e}");
    assert!(fine < 1e-6, "n = 2000: {fine:.3e}");
    assert!(
        fine < 1e-3 * coarse,
        "not better than first order: {fine} vs {coarse}"
    );
}
