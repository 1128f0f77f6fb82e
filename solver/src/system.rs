//! The assembled mechanical system: elements, bonds and boundary conditions, advanced by leapfrog.

use crate::bond::{BondParams, Bonds};
use crate::boundary::{Boundary, Support};
use crate::contact::{ContactParams, Contacts, Indenter};
use crate::element::{Elements, FIX_X, FIX_Y, rot};
use crate::energy::{Energies, Ledger, StepPowers};
use crate::integrator::{Damping, IntegratorParams, local_damp};
use crate::material::Elastic;
use crate::math::{Mat2, Real, Vec2, ddot};
use crate::mesh::{BoundaryEdge, Mesh};
use crate::status::Halt;

/// Wall time spent per stage of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Bond and support forces.
    pub bonds: std::time::Duration,
    /// Contact detection and forces.
    pub contact: std::time::Duration,
    /// Element stresses, damping and integration.
    pub elements: std::time::Duration,
}

/// Smallest det F before an element counts as degenerate (the paper's "near-zero area").
pub const MIN_DET_F: Real = 1e-3;

/// A bonded assembly of elements with boundary conditions, ready to step.
#[derive(Clone, Debug)]
pub struct System {
    /// Element state.
    pub elements: Elements,
    /// Bonds on the shared mesh edges.
    pub bonds: Bonds,
    /// Supports and loads.
    pub boundary: Boundary,
    /// The mesh's boundary edges, for attaching supports and loads.
    pub boundary_edges: Vec<BoundaryEdge>,
    /// Elastic constants of the elements.
    pub material: Elastic,
    /// Bond law parameters.
    pub bond_params: BondParams,
    /// Integration parameters.
    pub integrator: IntegratorParams,
    /// Contact (none: elements interact through bonds only).
    pub contacts: Option<Contacts>,
    /// Gravity, m/s² (default: zero; the indentation scene has none — MPa contact stresses dwarf
    /// the weight of a 60 m layer's top metres).
    pub gravity: Vec2,
    /// Factor on the dead loads (1 by default; a caller may ramp it).
    pub load_scale: Real,
    /// Time, s.
    pub time: Real,
    /// Steps taken.
    pub steps: u64,
    /// Wall time per stage.
    pub timings: StageTimes,
    /// Failure model (none: the ice never breaks).
    pub failure: Option<crate::fracture::Failure>,
    /// Viscoplastic law of the elements (none: linear elastic).
    pub plasticity: Option<crate::material::Plastic>,
    /// Smallest `A / longest edge` over the elements when the time step was estimated; splits
    /// that make smaller elements shrink the step in proportion.
    step_size_measure: Real,
    dt: Option<Real>,
    omega_max: Option<Real>,
    ledger: Ledger,
}

impl System {
    /// Elements of `mesh` with a bond on every shared edge, no supports and no loads.
    pub fn new(
        mesh: &Mesh,
        material: Elastic,
        bond_params: BondParams,
        integrator: IntegratorParams,
    ) -> Self {
        let elements = Elements::from_mesh(mesh, material.density, integrator.mass_scaling);
        let bonds = Bonds::from_edges(
            &mesh.shared_edges(),
            &elements,
            &bond_params,
            material.young,
        );
        Self {
            elements,
            bonds,
            boundary: Boundary::default(),
            boundary_edges: mesh.boundary_edges(),
            material,
            bond_params,
            integrator,
            contacts: None,
            gravity: Vec2::zeros(),
            load_scale: 1.0,
            time: 0.0,
            steps: 0,
            timings: StageTimes::default(),
            failure: None,
            plasticity: None,
            step_size_measure: 0.0,
            dt: None,
            omega_max: None,
            ledger: Ledger::default(),
        }
    }

    /// Switches contact on, with an optional rigid indenter.
    pub fn enable_contact(&mut self, params: ContactParams, indenter: Option<Indenter>) {
        self.contacts = Some(Contacts::new(params, &self.elements, &self.bonds, indenter));
    }

    /// Bond penalty p_b, Pa.
    pub fn bond_penalty(&self) -> Real {
        self.bond_params.penalty_factor * self.material.young
    }

    /// Supports every boundary edge for which `select` is true. Returns how many.
    pub fn support(&mut self, select: impl Fn(&BoundaryEdge) -> bool, support: Support) -> usize {
        let pb = self.bond_penalty();
        let edges: Vec<_> = self
            .boundary_edges
            .iter()
            .filter(|e| select(e))
            .copied()
            .collect();
        for e in &edges {
            self.boundary.support_edge(e, &self.elements, support, pb);
        }
        self.invalidate_time_step();
        edges.len()
    }

    /// Loads every boundary edge for which `select` is true with the uniform traction `t`, Pa.
    pub fn load(&mut self, select: impl Fn(&BoundaryEdge) -> bool, t: Vec2) -> usize {
        let edges: Vec<_> = self
            .boundary_edges
            .iter()
            .filter(|e| select(e))
            .copied()
            .collect();
        for e in &edges {
            self.boundary.traction_on_edge(e, &self.elements, t);
        }
        edges.len()
    }

    /// Forgets the time step, so it is estimated again (after stiffness changes).
    pub fn invalidate_time_step(&mut self) {
        self.dt = None;
        self.omega_max = None;
    }

    /// The time step in use, s: the fixed one if given, else `safety · 2/ω_max`, reduced by
    /// [`damping_step_factor`] for local damping.
    pub fn time_step(&mut self) -> Real {
        if let Some(dt) = self.dt {
            return dt;
        }
        self.step_size_measure = (0..self.elements.len())
            .map(|i| self.elements.step_measure(i))
            .fold(Real::INFINITY, Real::min);
        let dt = match self.integrator.time_step {
            Some(dt) => dt,
            None => {
                self.integrator.safety_factor
                    * self.critical_time_step()
                    * damping_step_factor(&self.integrator.damping)
            }
        };
        self.dt = Some(dt);
        dt
    }

    /// The critical step of undamped leapfrog, `2/ω_max`, s.
    pub fn critical_time_step(&mut self) -> Real {
        let w = match self.omega_max {
            Some(w) => w,
            None => {
                let w = self.estimate_max_frequency();
                self.omega_max = Some(w);
                w
            }
        };
        if w > 0.0 { 2.0 / w } else { Real::INFINITY }
    }

    /// Called for each element a split creates or changes: if it is smaller (by `A / longest
    /// edge`) than any element was when the step was estimated, the step shrinks in proportion
    /// (the critical step of the bonded assembly scales with the element size).
    pub(crate) fn note_new_element(&mut self, i: usize) {
        let m = self.elements.step_measure(i);
        if let Some(dt) = self.dt.as_mut()
            && self.integrator.time_step.is_none()
            && m < self.step_size_measure
            && self.step_size_measure > 0.0
        {
            *dt *= m / self.step_size_measure;
            self.step_size_measure = m;
        }
    }

    /// Books energy that fracture took out of the bonds, J/m.
    pub(crate) fn book_fracture_energy(&mut self, e: Real) {
        self.ledger.fracture += e;
    }

    /// Energies at the last completed step.
    pub fn energies(&self) -> Energies {
        self.ledger.now
    }

    /// Relative energy balance error at the last step, and the largest so far.
    pub fn energy_error(&self) -> (Real, Real) {
        (self.ledger.error(), self.ledger.max_error)
    }

    /// Total linear momentum, kg·m/s per m.
    pub fn momentum(&self) -> Vec2 {
        (0..self.elements.len())
            .map(|i| self.elements.momentum(i))
            .sum()
    }

    /// Total angular momentum about the origin, kg·m²/s per m.
    pub fn angular_momentum(&self) -> Real {
        (0..self.elements.len())
            .map(|i| self.elements.angular_momentum(i))
            .sum()
    }

    /// Advances `n` steps, stopping early on divergence or a degenerate element.
    pub fn run(&mut self, n: u64) -> Result<(), Halt> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Evaluates all forces at the current placement without moving anything: fills the elements'
    /// force accumulators (internal, bonds, supports, loads, gravity, contact) and stresses. Returns
    /// the stored energies (elements; bonds and contact springs), J/m.
    pub fn compute_forces(&mut self) -> (Real, Real) {
        let el = &mut self.elements;
        el.force.fill(Vec2::zeros());
        el.gforce.fill(Mat2::zeros());
        let mut pe_bonds =
            self.bonds.accumulate_forces::<true>(el) + self.boundary.accumulate_ground_forces(el);
        self.boundary.accumulate_loads(el, self.load_scale);
        apply_gravity(el, &self.gravity, self.integrator.mass_scaling);
        if let Some(c) = self.contacts.as_mut() {
            // No time passes: tangential springs keep their history (zero slip increment).
            pe_bonds += c.accumulate_forces(el, &self.bonds, 0.0);
        }
        (internal_forces(el, &self.material), pe_bonds)
    }

    /// One leapfrog step: forces at `x_n`, kick to `v_{n+½}`, drift to `x_{n+1}`.
    pub fn step(&mut self) -> Result<(), Halt> {
        let dt = self.time_step();
        let full = self
            .steps
            .is_multiple_of(self.integrator.energy_interval.max(1));
        let t0 = std::time::Instant::now();
        let el = &mut self.elements;
        el.force.fill(Vec2::zeros());
        el.gforce.fill(Mat2::zeros());
        let (check_bonds, check_splits) = self
            .failure
            .as_ref()
            .map_or((false, false), |f| (f.params.bonds, f.params.splits));
        let mut breaks: Vec<u32> = Vec::new();
        let mut splits: Vec<(u32, crate::fracture::SplitMode, Vec2, Vec2)> = Vec::new();
        let mut pe_bonds = match (full, check_bonds) {
            (true, false) => self.bonds.accumulate_forces::<true>(el),
            (false, false) => self.bonds.accumulate_forces::<false>(el),
            (true, true) => self
                .bonds
                .accumulate_forces_with_failure::<true>(el, &mut breaks),
            (false, true) => self
                .bonds
                .accumulate_forces_with_failure::<false>(el, &mut breaks),
        };
        pe_bonds += self.boundary.accumulate_ground_forces(el);
        self.boundary.accumulate_loads(el, self.load_scale);
        let ext_before = self.boundary.load_power(el, self.load_scale)
            + apply_gravity(el, &self.gravity, self.integrator.mass_scaling);
        let (mut contact_stored, mut contact_before, mut indenter_power) = (0.0, 0.0, 0.0);
        let t1 = std::time::Instant::now();
        if let Some(c) = self.contacts.as_mut() {
            contact_stored = c.accumulate_forces(el, &self.bonds, dt);
            contact_before = c.power_on_elements(el);
            if let Some(ind) = c.indenter {
                indenter_power = c.indenter_force.y * ind.velocity;
            }
        }

        let t2 = std::time::Instant::now();
        let strengths = self
            .failure
            .as_ref()
            .map(|f| crate::fracture::SplitLimits::from(f.strengths));
        let plasticity = self.plasticity;
        let material = self.material;
        let mut plastic_dissipation = 0.0;
        let (lambda, two_mu) = (self.material.lambda(), 2.0 * self.material.shear_modulus());
        let damping = self.integrator.damping;
        let damped = !matches!(damping, Damping::None);
        let (mut pe_el, mut kinetic, mut damp_before, mut damp_after) = (0.0, 0.0, 0.0, 0.0);
        let mut degenerate: Option<(u32, Real)> = None;
        for i in 0..el.len() {
            let f = el.f[i];
            let det = f.determinant();
            if det < MIN_DET_F && degenerate.is_none() {
                degenerate = Some((i as u32, det));
            }
            let (cs, sn, u) = crate::math::polar(&f);
            let eps = u - Mat2::identity();
            let area = el.area[i];
            // Elastic trial stress (the stress itself for the elastic law); failure checks use it,
            // so an element that yields and softens in this step can still split.
            let eps_e = eps - el.plastic[i].plastic_strain;
            let tr = lambda * (eps_e.m11 + eps_e.m22);
            let trial = Mat2::new(
                tr + two_mu * eps_e.m11,
                two_mu * eps_e.m12,
                two_mu * eps_e.m21,
                tr + two_mu * eps_e.m22,
            );
            let sigma = match plasticity.as_ref() {
                None => trial,
                Some(p) => {
                    let s = p.update(&material, &eps, dt, el.strength[i], &mut el.plastic[i]);
                    el.softened[i] = el.plastic[i].softened;
                    s
                }
            };
            if full {
                let st = &el.plastic[i];
                pe_el += 0.5 * area * ddot(&sigma, &(eps - st.plastic_strain));
                plastic_dissipation += area * st.dissipation;
            }
            el.rotation[i] = Vec2::new(cs, sn);
            el.strain[i] = eps;
            el.stress[i] = sigma;
            if check_splits
                && let Some(st) = strengths
                && let Some((mode, d1, d2)) =
                    crate::fracture::split_check(&trial, el.strength[i], &st)
            {
                let r = rot(Vec2::new(cs, sn));
                splits.push((i as u32, mode, r * d1, r * d2));
            }

            let fc = el.force[i];
            let g = el.gforce[i] - rot(Vec2::new(cs, sn)) * sigma * area;
            let (v0, fd0) = (el.v[i], el.fdot[i]);
            let (m, j, jinv) = (el.mass[i], el.inertia[i], el.inertia_inv[i]);
            let inv_m = el.inv_mass[i];
            let (mut v1, mut fd1) = match damping {
                Damping::None => (v0 + fc * (dt * inv_m), fd0 + g * jinv * dt),
                Damping::MassProportional { alpha } => {
                    let (a, b) = (1.0 - 0.5 * alpha * dt, 1.0 / (1.0 + 0.5 * alpha * dt));
                    (
                        (v0 * a + fc * (dt * inv_m)) * b,
                        (fd0 * a + g * jinv * dt) * b,
                    )
                }
                Damping::Local { alpha } => {
                    let fc =
                        Vec2::new(local_damp(fc.x, v0.x, alpha), local_damp(fc.y, v0.y, alpha));
                    let g = Mat2::new(
                        local_damp(g.m11, fd0.m11, alpha),
                        local_damp(g.m12, fd0.m12, alpha),
                        local_damp(g.m21, fd0.m21, alpha),
                        local_damp(g.m22, fd0.m22, alpha),
                    );
                    (v0 + fc * (dt * inv_m), fd0 + g * jinv * dt)
                }
            };
            let fix = el.fixity[i];
            if fix & FIX_X != 0 {
                v1.x = 0.0;
                fd1.m11 = 0.0;
                fd1.m12 = 0.0;
            }
            if fix & FIX_Y != 0 {
                v1.y = 0.0;
                fd1.m21 = 0.0;
                fd1.m22 = 0.0;
            }
            if damped {
                // The damping force is whatever the kick did beyond the undamped forces.
                let dc = (v1 - v0) * (m / dt) - fc;
                let dg = (fd1 - fd0) * j / dt - g;
                damp_before += v0.dot(&dc) + ddot(&fd0, &dg);
                damp_after += v1.dot(&dc) + ddot(&fd1, &dg);
            }
            if full {
                kinetic += 0.5 * m * v0.dot(&v1) + 0.5 * ddot(&fd0, &(fd1 * j));
            }
            el.v[i] = v1;
            el.fdot[i] = fd1;
            el.c[i] += v1 * dt;
            el.f[i] += fd1 * dt;
        }
        let t3 = std::time::Instant::now();
        self.timings.bonds += t1 - t0;
        self.timings.contact += t2 - t1;
        self.timings.elements += t3 - t2;
        let el = &self.elements;
        let ext_after = self.boundary.load_power(el, self.load_scale)
            + gravity_power(el, &self.gravity, self.integrator.mass_scaling);
        let mut contact_after = 0.0;
        if let Some(c) = self.contacts.as_mut() {
            contact_after = c.power_on_elements(el);
            if let Some(ind) = c.indenter.as_mut() {
                ind.bottom -= ind.velocity * dt;
            }
        }
        if full {
            self.ledger.plastic = plastic_dissipation;
        }
        self.ledger.book(
            dt,
            StepPowers {
                kinetic,
                stored: (pe_el, pe_bonds),
                ext_before,
                ext_after,
                damp_before,
                damp_after,
                contact_before,
                contact_after,
                indenter: indenter_power,
                contact_stored,
            },
            full,
        );
        self.time += dt;
        self.steps += 1;
        if full {
            self.check_health()?;
        }
        if let Some(element) = self.apply_fracture(&breaks, &splits) {
            let step = self.steps;
            return Err(self.classify_degenerate(Halt::MinimumSize { step, element }));
        }
        match degenerate {
            Some((element, det)) => Err(self.classify_degenerate(Halt::Degenerate {
                step: self.steps,
                element,
                det,
            })),
            None => Ok(()),
        }
    }

    /// An inverted element, or one that must split but is at the minimum size, is the paper's
    /// degenerate stop (`stop`), unless the whole solution is blowing up: the energies are
    /// evaluated now, and growth beyond the divergence bound reports divergence. (An unstable step
    /// inverts or over-stresses elements within a few steps, before the periodic energy check.)
    fn classify_degenerate(&mut self, stop: Halt) -> Halt {
        let step = self.steps;
        let kinetic: Real = (0..self.elements.len())
            .map(|i| self.elements.kinetic_energy(i))
            .sum();
        let (pe_el, pe_b) = self.compute_forces();
        let mechanical = kinetic + pe_el + pe_b;
        let input = self.ledger.initial.unwrap_or(0.0).abs()
            + (self.ledger.work + self.ledger.indenter_work).abs();
        if !mechanical.is_finite() {
            Halt::NonFinite { step }
        } else if input > 0.0 && mechanical > self.integrator.divergence_growth * input {
            Halt::EnergyGrowth {
                step,
                ratio: mechanical / input,
            }
        } else {
            stop
        }
    }

    fn check_health(&self) -> Result<(), Halt> {
        let e = self.ledger.now;
        let step = self.steps;
        if !(e.kinetic.is_finite() && e.mechanical().is_finite()) {
            return Err(Halt::NonFinite { step });
        }
        let input = self.ledger.initial.unwrap_or(0.0).abs() + e.external_work.abs();
        if input > 0.0 {
            let ratio = (e.kinetic.abs() + e.elastic_elements + e.elastic_bonds) / input;
            if ratio > self.integrator.divergence_growth {
                return Err(Halt::EnergyGrowth { step, ratio });
            }
        }
        Ok(())
    }

    /// Highest natural frequency ω_max of the linearised assembly about its reference placement
    /// (elements, bonds and supports), rad/s, by power iteration on `M⁻¹K` with the Rayleigh
    /// quotient `vᵀKv / vᵀMv`. Converged to 1e-6 relative or 400 iterations. The quotient approaches
    /// ω_max² from below; the safety factor covers the rest.
    pub fn estimate_max_frequency(&self) -> Real {
        let mut el = self.elements.clone();
        let n = el.len();
        if n == 0 {
            return 0.0;
        }
        // Deterministic, sign-mixed start vector (excites the highest, checkerboard-like modes).
        let hash = |i: usize, k: usize| -> Real {
            let x = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ (k as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
            let x = (x ^ (x >> 31)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            ((x >> 11) as Real / (1u64 << 53) as Real) - 0.5
        };
        let mut vc: Vec<Vec2> = (0..n).map(|i| Vec2::new(hash(i, 0), hash(i, 1))).collect();
        let mut vf: Vec<Mat2> = (0..n)
            .map(|i| Mat2::new(hash(i, 2), hash(i, 3), hash(i, 4), hash(i, 5)) / el.size[i])
            .collect();
        let h_min = el.size.iter().copied().fold(Real::INFINITY, Real::min);
        let mut lambda_old = 0.0;
        let mut lambda = 0.0;
        for _ in 0..400 {
            for i in 0..n {
                let fix = el.fixity[i];
                if fix & FIX_X != 0 {
                    vc[i].x = 0.0;
                    vf[i].m11 = 0.0;
                    vf[i].m12 = 0.0;
                }
                if fix & FIX_Y != 0 {
                    vc[i].y = 0.0;
                    vf[i].m21 = 0.0;
                    vf[i].m22 = 0.0;
                }
            }
            let norm2: Real = (0..n)
                .map(|i| el.mass[i] * vc[i].norm_squared() + ddot(&vf[i], &(vf[i] * el.inertia[i])))
                .sum();
            if norm2 <= 0.0 {
                return 0.0;
            }
            let inv = 1.0 / norm2.sqrt();
            let dmax = (0..n)
                .map(|i| (vc[i].norm() + vf[i].norm() * el.size[i]) * inv)
                .fold(0.0, Real::max);
            let eps = 1e-7 * h_min / dmax;
            for i in 0..n {
                vc[i] *= inv;
                vf[i] *= inv;
                el.c[i] = el.ref_centroid[i] + vc[i] * eps;
                el.f[i] = Mat2::identity() + vf[i] * eps;
            }
            el.force.fill(Vec2::zeros());
            el.gforce.fill(Mat2::zeros());
            self.bonds.accumulate_forces::<false>(&mut el);
            self.boundary.ground_forces(&mut el);
            internal_forces(&mut el, &self.material);
            let mut rq = 0.0;
            for i in 0..n {
                let (fc, g) = (el.force[i], el.gforce[i]);
                // K v = −f/ε
                rq -= (vc[i].dot(&fc) + ddot(&vf[i], &g)) / eps;
                vc[i] = -fc / (el.mass[i] * eps);
                vf[i] = -(g * el.inertia_inv[i]) / eps;
            }
            lambda = rq;
            if (lambda - lambda_old).abs() <= 1e-6 * lambda.abs() {
                break;
            }
            lambda_old = lambda;
        }
        lambda.max(0.0).sqrt()
    }
}

/// Corotational internal forces of all elements: updates rotation, strain and stress, subtracts
/// `A R σ'` from the generalised forces, and returns the stored elastic energy, J/m.
pub fn internal_forces(el: &mut Elements, material: &Elastic) -> Real {
    let mut energy = 0.0;
    for i in 0..el.len() {
        let (cs, sn, u) = crate::math::polar(&el.f[i]);
        let eps = u - Mat2::identity();
        // The stress of the current plastic state (no plastic update: nothing advances here).
        let eps_e = eps - el.plastic[i].plastic_strain;
        let sigma = material.stress(&eps_e);
        energy += 0.5 * el.area[i] * ddot(&sigma, &eps_e);
        el.rotation[i] = Vec2::new(cs, sn);
        el.strain[i] = eps;
        el.stress[i] = sigma;
        el.gforce[i] -= rot(Vec2::new(cs, sn)) * sigma * el.area[i];
    }
    energy
}

/// Factor on the critical step that a damping law needs. Local damping multiplies a force that
/// opposes the motion by up to `1 + α`, which raises the effective stiffness by as much, so the stable
/// step shrinks by `1/sqrt(1 + α)` (without this, α = 0.8 at a safety factor of 0.8 diverges).
/// Mass-proportional damping, integrated semi-implicitly, needs no reduction.
pub fn damping_step_factor(damping: &Damping) -> Real {
    match damping {
        Damping::Local { alpha } => 1.0 / (1.0 + alpha).sqrt(),
        Damping::None | Damping::MassProportional { .. } => 1.0,
    }
}

/// Adds gravity `m g` to the forces (physical mass: inertia scaling does not change weight) and
/// returns its power at the current velocities, W/m.
fn apply_gravity(el: &mut Elements, g: &Vec2, mass_scaling: Real) -> Real {
    if g.x == 0.0 && g.y == 0.0 {
        return 0.0;
    }
    for i in 0..el.len() {
        el.force[i] += g * (el.mass[i] / mass_scaling);
    }
    gravity_power(el, g, mass_scaling)
}

/// Power of gravity at the current velocities, W/m.
fn gravity_power(el: &Elements, g: &Vec2, mass_scaling: Real) -> Real {
    if g.x == 0.0 && g.y == 0.0 {
        return 0.0;
    }
    (0..el.len())
        .map(|i| (g * (el.mass[i] / mass_scaling)).dot(&el.v[i]))
        .sum()
}
