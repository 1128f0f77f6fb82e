//! Simply deformable convex polygons: the discrete elements.
//!
//! Each element carries a uniform (affine) deformation. A material point with reference position
//! `X` is placed at `x(X) = c + F (X − X_c)`, so an element has six degrees of freedom: the
//! centroid `c` and the deformation gradient `F`.
//!
//! * Kinetic energy: `½ m |ċ|² + ½ Ḟ : (Ḟ J)`, with `J = ρ ∫ (X−X_c)(X−X_c)ᵀ dA`.
//! * A point force `f` at material point `X` adds `f` to the force on `c` and `f (X−X_c)ᵀ` to the
//!   generalised force `G` on `F`.
//! * Internal force on `F`: `−A P`, with the corotational first Piola–Kirchhoff stress `P = R σ'`,
//!   where `F = R U` (polar), `ε = U − I` and `σ' = C : ε`. This `P` is the exact derivative of the
//!   stored energy `A ψ(U − I)` (McAdams et al. 2011), so the element is conservative and exerts no
//!   torque on itself: `U σ'` is symmetric for an isotropic law.
//! * Equations of motion: `m c̈ = f_c`, `F̈ = G J⁻¹`.

use crate::geometry;
use crate::integrator::StrainMeasure;
use crate::math::{Mat2, Real, Vec2};
use crate::mesh::Mesh;
pub(crate) use crate::parallel::RUN;

/// Typed index of an element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ElementId(pub u32);

impl ElementId {
    /// The index as `usize`.
    #[inline(always)]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Most elements in one mixing cell (a 2:1 quadtree cell with a hanging vertex on every side,
/// fanned, makes eight triangles).
pub const MAX_CELL: usize = 8;

/// Kinematic constraint of a whole element: `FIX_X` keeps the x coordinate of every material point
/// (c_x, F_11, F_12 do not move), `FIX_Y` likewise in y. Used for one-dimensional strain states.
pub type Fixity = u8;
/// No constraint.
pub const FREE: Fixity = 0;
/// Every material point keeps its x coordinate.
pub const FIX_X: Fixity = 1;
/// Every material point keeps its y coordinate.
pub const FIX_Y: Fixity = 2;

/// Zeroes the components of a centroid velocity (or force) `v` and a rate (or generalised force)
/// `fd` that the constraint `fix` holds: `FIX_X` holds `c_x`, `F_11`, `F_12`; `FIX_Y` holds `c_y`,
/// `F_21`, `F_22`.
#[inline(always)]
pub fn mask_fixed(fix: Fixity, v: &mut Vec2, fd: &mut Mat2) {
    if fix & FIX_X != 0 {
        v.x = 0.0;
        fd.m11 = 0.0;
        fd.m12 = 0.0;
    }
    if fix & FIX_Y != 0 {
        v.y = 0.0;
        fd.m21 = 0.0;
        fd.m22 = 0.0;
    }
}

/// Element state as a struct of arrays, indexed by [`ElementId`].
///
/// Splitting (a later capability) appends elements; nothing is removed mid-step.
#[derive(Clone, Debug, Default)]
pub struct Elements {
    // --- reference configuration (fixed per element) ---
    /// Reference polygon of each element, counter-clockwise (a split replaces one and appends
    /// one; a neighbour's polygon gains the cut point as a hanging vertex).
    pub polygons: Vec<Vec<Vec2>>,
    /// Reference centroid X_c, m.
    pub ref_centroid: Vec<Vec2>,
    /// Reference area A, m².
    pub area: Vec<Real>,
    /// Size measure sqrt(A), m.
    pub size: Vec<Real>,
    /// Inertial mass m = s ρ A (s the mass-scaling factor), kg.
    pub mass: Vec<Real>,
    /// 1/m, 1/kg.
    pub inv_mass: Vec<Real>,
    /// Inertial second moment J = s ρ ∫ (X−X_c)(X−X_c)ᵀ dA, kg·m².
    pub inertia: Vec<Mat2>,
    /// J⁻¹, 1/(kg·m²).
    pub inertia_inv: Vec<Mat2>,
    /// Kinematic constraint flags.
    pub fixity: Vec<Fixity>,
    /// Mixing cell: consecutive elements with the same value share their volumetric strain,
    /// mean pressure and plastic volumetric strain (the mixed discretisation of crossed
    /// triangles; see
    /// [`Elements::set_cells`]). An element alone in its cell has its own index.
    pub cell: Vec<u32>,
    /// Whether [`Elements::set_cells`] made any cell of more than one element.
    mixing: bool,

    // --- kinematic state ---
    /// Centroid position c, m.
    pub c: Vec<Vec2>,
    /// Centroid velocity ċ, m/s (at the half step in the leapfrog scheme).
    pub v: Vec<Vec2>,
    /// Deformation gradient F.
    pub f: Vec<Mat2>,
    /// Rate Ḟ, 1/s (at the half step).
    pub fdot: Vec<Mat2>,

    // --- constitutive state ---
    /// Rotation of the polar decomposition as (cos θ, sin θ).
    pub rotation: Vec<Vec2>,
    /// Corotated small strain ε = U − I.
    pub strain: Vec<Mat2>,
    /// Corotated stress σ' = C : ε, Pa (tension positive).
    pub stress: Vec<Mat2>,

    /// Size factor s(L) on the peak strengths of each element (1: no size effect).
    pub size_factor: Vec<Real>,
    /// Plastic state (plastic strain, softening flag, dissipation).
    pub plastic: Vec<crate::material::PlasticState>,

    // --- forces of the current step ---
    /// Force on c, N/m (per unit thickness).
    pub force: Vec<Vec2>,
    /// Generalised force G on F, N·m/m.
    pub gforce: Vec<Mat2>,
}

impl Elements {
    /// Elements of a mesh at rest in their reference placement, with density `rho` (kg/m³) and
    /// inertia scaled by `mass_scaling` (1 for physical mass).
    pub fn from_mesh(mesh: &Mesh, rho: Real, mass_scaling: Real) -> Self {
        let mut e = Self::default();
        for i in 0..mesh.len() {
            e.push_polygon(&mesh.polygon(i), rho * mass_scaling);
        }
        e
    }

    /// Appends an element at rest in its reference placement. `rho_inertial` is the density used
    /// for inertia (physical density times mass scaling). Returns its id.
    pub fn push_polygon(&mut self, poly: &[Vec2], rho_inertial: Real) -> ElementId {
        let id = ElementId(self.ref_centroid.len() as u32);
        let props = geometry::properties(poly);
        self.polygons.push(poly.to_vec());
        self.ref_centroid.push(props.centroid);
        self.area.push(props.area);
        self.size.push(props.area.sqrt());
        self.mass.push(rho_inertial * props.area);
        self.inv_mass.push(1.0 / (rho_inertial * props.area));
        let j = props.second_moment * rho_inertial;
        self.inertia.push(j);
        self.inertia_inv
            .push(j.try_inverse().unwrap_or_else(Mat2::zeros));
        self.fixity.push(FREE);
        self.cell.push(id.0);
        self.c.push(props.centroid);
        self.v.push(Vec2::zeros());
        self.f.push(Mat2::identity());
        self.fdot.push(Mat2::zeros());
        self.rotation.push(Vec2::new(1.0, 0.0));
        self.strain.push(Mat2::zeros());
        self.stress.push(Mat2::zeros());
        self.size_factor.push(1.0);
        self.plastic.push(crate::material::PlasticState::default());
        self.force.push(Vec2::zeros());
        self.gforce.push(Mat2::zeros());
        id
    }

    /// Replaces the reference geometry of element `i` by `poly` (density for inertia
    /// `rho_inertial`), keeping its kinematic and constitutive state.
    pub fn set_reference(&mut self, i: usize, poly: &[Vec2], rho_inertial: Real) {
        let props = geometry::properties(poly);
        self.polygons[i] = poly.to_vec();
        self.ref_centroid[i] = props.centroid;
        self.area[i] = props.area;
        self.size[i] = props.area.sqrt();
        self.mass[i] = rho_inertial * props.area;
        self.inv_mass[i] = 1.0 / self.mass[i];
        let j = props.second_moment * rho_inertial;
        self.inertia[i] = j;
        self.inertia_inv[i] = j.try_inverse().unwrap_or_else(Mat2::zeros);
    }

    /// Copies the kinematic and constitutive state of element `from` to `to`, as the rigid
    /// continuation of `from`'s affine motion at `to`'s reference centroid.
    pub fn inherit(&mut self, from: usize, parent_centroid: Vec2, to: usize) {
        let r = self.ref_centroid[to] - parent_centroid;
        self.c[to] = self.c[from] + self.f[from] * r;
        self.v[to] = self.v[from] + self.fdot[from] * r;
        self.f[to] = self.f[from];
        self.fdot[to] = self.fdot[from];
        self.rotation[to] = self.rotation[from];
        self.strain[to] = self.strain[from];
        self.stress[to] = self.stress[from];
        self.size_factor[to] = self.size_factor[from];
        self.plastic[to] = self.plastic[from];
        self.fixity[to] = self.fixity[from];
    }

    /// Groups consecutive elements into mixing cells: `sizes` lists the number of elements of
    /// each cell in order (summing to the element count; each at most [`MAX_CELL`]). A cell of
    /// one element is unmixed.
    ///
    /// # Panics
    /// If the sizes do not cover the elements or one is 0 or above [`MAX_CELL`].
    pub fn set_cells(&mut self, sizes: &[usize]) {
        assert_eq!(
            sizes.iter().sum::<usize>(),
            self.len(),
            "cells must cover the elements"
        );
        self.mixing = sizes.iter().any(|&n| n > 1);
        let mut i = 0;
        for &n in sizes {
            assert!((1..=MAX_CELL).contains(&n), "a cell of {n} elements");
            for k in i..i + n {
                self.cell[k] = i as u32;
            }
            i += n;
        }
    }

    /// Dissolves the mixing cell of element `i` (when a bond inside it breaks or one of its
    /// elements splits, the cell is no longer one body): every element of it becomes its own
    /// cell, keeping the stress it carries.
    ///
    /// In the cell each element's volumetric strain was the cell's area mean `θ̄`; alone it is
    /// its own `tr ε` (`ln det F` for the logarithmic strain, `tr U − 2` for Biot's). Taken
    /// as it is, the difference would change each element's pressure at once and put the
    /// energy `Σ ½ (λ + μ) A (tr ε − θ̄)²`, which the mean had removed, into the pieces: energy
    /// from nowhere, 3 kJ of the 420 kJ of work in the splitting cascade of the calibrated
    /// B = 1 m case run past the paper's stop. So the difference is taken into each element's
    /// plastic strain as an isotropic eigenstrain, `εp += ½ (tr ε − θ̄) I`: its elastic strain,
    /// stress and stored energy are those it had in the cell, and from then on it deforms on
    /// its own. (Nothing is dissipated: the equivalent plastic strain, the softening flag and
    /// the dissipation are untouched.)
    pub fn unmix(&mut self, i: usize, strain: StrainMeasure) {
        let id = self.cell[i];
        let mut lo = i;
        while lo > 0 && self.cell[lo - 1] == id {
            lo -= 1;
        }
        let mut hi = i + 1;
        while hi < self.len() && self.cell[hi] == id {
            hi += 1;
        }
        if hi - lo > 1 {
            let trace = |f: &Mat2| match strain {
                StrainMeasure::Log => f.determinant().ln(),
                StrainMeasure::Biot => (f.norm_squared() + 2.0 * f.determinant()).sqrt() - 2.0,
            };
            let (mut area, mut sum) = (0.0, 0.0);
            for k in lo..hi {
                area += self.area[k];
                sum += self.area[k] * trace(&self.f[k]);
            }
            let theta = sum / area;
            for k in lo..hi {
                let d = trace(&self.f[k]) - theta;
                if d.is_finite() {
                    self.plastic[k].plastic_strain += Mat2::identity() * (0.5 * d);
                }
            }
        }
        for k in lo..hi {
            self.cell[k] = k as u32;
        }
    }

    /// True if some mixing cell has more than one element (else the element stage takes each
    /// element alone, without looking for cells). Stays true once set, even after every cell
    /// has been dissolved.
    pub fn has_cells(&self) -> bool {
        self.mixing
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.ref_centroid.len()
    }

    /// True if there are no elements.
    pub fn is_empty(&self) -> bool {
        self.ref_centroid.is_empty()
    }

    /// Size measure for the time step: area over longest edge (the side of a square; small for
    /// slivers), m.
    pub fn step_measure(&self, i: usize) -> Real {
        self.measure(i, &Mat2::identity())
    }

    /// [`Elements::step_measure`] of the deformed placement: `A det F / longest edge of F·p`
    /// (0 for an inverted element).
    pub fn deformed_step_measure(&self, i: usize) -> Real {
        self.measure(i, &self.f[i])
    }

    /// `A det f / longest edge of f·p` of element `i` (0 if inverted or degenerate); with
    /// `f = I` (exact in floating point) the reference measure.
    fn measure(&self, i: usize, f: &Mat2) -> Real {
        let p = &self.polygons[i];
        let longest = (0..p.len())
            .map(|k| (f * (p[(k + 1) % p.len()] - p[k])).norm())
            .fold(0.0, Real::max);
        if longest > 0.0 {
            (self.area[i] * f.determinant()).max(0.0) / longest
        } else {
            0.0
        }
    }

    /// Reference vertices of element `i`.
    pub fn ref_polygon(&self, i: usize) -> &[Vec2] {
        &self.polygons[i]
    }

    /// Current placement of material point `x_ref` (reference coordinates) of element `i`.
    #[inline(always)]
    pub fn place(&self, i: usize, x_ref: &Vec2) -> Vec2 {
        self.c[i] + self.f[i] * (x_ref - self.ref_centroid[i])
    }

    /// Velocity of material point `x_ref` of element `i`.
    #[inline(always)]
    pub fn velocity_at(&self, i: usize, x_ref: &Vec2) -> Vec2 {
        self.v[i] + self.fdot[i] * (x_ref - self.ref_centroid[i])
    }

    /// Velocity of the material point at lever arm `arm = X − X_c` of element `i`.
    #[inline(always)]
    pub fn velocity_at_arm(&self, i: usize, arm: &Vec2) -> Vec2 {
        self.v[i] + self.fdot[i] * arm
    }

    /// True once element `i` has yielded and softened to residual strength.
    pub fn softened(&self, i: usize) -> bool {
        self.plastic[i].softened
    }

    /// Current polygon of element `i`.
    pub fn current_polygon(&self, i: usize) -> Vec<Vec2> {
        self.ref_polygon(i)
            .iter()
            .map(|x| self.place(i, x))
            .collect()
    }

    /// Cauchy-like stress in the global frame, `R σ' Rᵀ`, Pa (small strain: no volume factor).
    pub fn global_stress(&self, i: usize) -> Mat2 {
        let r = rot(self.rotation[i]);
        r * self.stress[i] * r.transpose()
    }

    /// Imposes the affine motion `x = a + B X`, `ẋ = ȧ + Ḃ X` on element `i`.
    pub fn set_affine(&mut self, i: usize, a: &Vec2, b: &Mat2, adot: &Vec2, bdot: &Mat2) {
        let xc = self.ref_centroid[i];
        self.c[i] = a + b * xc;
        self.f[i] = *b;
        self.v[i] = adot + bdot * xc;
        self.fdot[i] = *bdot;
    }

    /// Kinetic energy of element `i`, J/m: `½ m |ċ|² + ½ Ḟ : (Ḟ J)`.
    #[inline(always)]
    pub fn kinetic_energy(&self, i: usize) -> Real {
        let (v, fd) = (&self.v[i], &self.fdot[i]);
        0.5 * self.mass[i] * v.norm_squared() + 0.5 * crate::math::ddot(fd, &(fd * self.inertia[i]))
    }

    /// Linear momentum of element `i`, kg·m/s per m.
    pub fn momentum(&self, i: usize) -> Vec2 {
        self.v[i] * self.mass[i]
    }

    /// Angular momentum of element `i` about the origin, kg·m²/s per m: orbital `m c × ċ` plus spin
    /// `ε : (F J Ḟᵀ)`.
    pub fn angular_momentum(&self, i: usize) -> Real {
        let s = self.f[i] * self.inertia[i] * self.fdot[i].transpose();
        self.mass[i] * crate::math::cross(&self.c[i], &self.v[i]) + (s.m12 - s.m21)
    }
}

/// The element arrays of the run of consecutive elements `start..start + len` that one pass of the
/// element stage reads and writes ([`Elements::runs`]): shared where it only reads, exclusive
/// where it writes, so that runs go to different threads with nothing mutable in common.
pub(crate) struct ElementRun<'a> {
    /// Index of the run's first element.
    pub start: usize,
    pub area: &'a [Real],
    pub size_factor: &'a [Real],
    pub mass: &'a [Real],
    pub inv_mass: &'a [Real],
    pub inertia: &'a [Mat2],
    pub inertia_inv: &'a [Mat2],
    pub fixity: &'a [Fixity],
    pub cell: &'a [u32],
    pub force: &'a [Vec2],
    pub c: &'a mut [Vec2],
    pub v: &'a mut [Vec2],
    pub f: &'a mut [Mat2],
    pub fdot: &'a mut [Mat2],
    pub rotation: &'a mut [Vec2],
    pub strain: &'a mut [Mat2],
    pub stress: &'a mut [Mat2],
    pub plastic: &'a mut [crate::material::PlasticState],
    pub gforce: &'a mut [Mat2],
}

/// `s` cut at `bounds` (ascending, from 0 to `s.len()`) into `bounds.len() − 1` pieces.
pub(crate) fn cut<'a, T>(mut s: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (head, tail) = std::mem::take(&mut s).split_at_mut(w[1] - w[0]);
        out.push(head);
        s = tail;
    }
    out
}

impl Elements {
    /// Boundaries `0 = b₀ < b₁ < … = len` of runs of about `target` consecutive elements that
    /// never cut a mixing cell (each run holds whole cells). They depend on the elements only,
    /// never on the number of threads, so work split along them sums the same way on any.
    pub(crate) fn run_bounds(&self, target: usize, bounds: &mut Vec<usize>) {
        bounds.clear();
        bounds.push(0);
        let n = self.len();
        let mut b = 0;
        while b < n {
            b = (b + target.max(1)).min(n);
            while b < n && self.cell[b] == self.cell[b - 1] {
                b += 1;
            }
            bounds.push(b);
        }
    }

    /// The element arrays cut into the runs `bounds` ([`Elements::run_bounds`]).
    pub(crate) fn runs(&mut self, bounds: &[usize]) -> Vec<ElementRun<'_>> {
        let shared = |i: usize| bounds[i]..bounds[i + 1];
        let mut c = cut(&mut self.c, bounds).into_iter();
        let mut v = cut(&mut self.v, bounds).into_iter();
        let mut f = cut(&mut self.f, bounds).into_iter();
        let mut fdot = cut(&mut self.fdot, bounds).into_iter();
        let mut rotation = cut(&mut self.rotation, bounds).into_iter();
        let mut strain = cut(&mut self.strain, bounds).into_iter();
        let mut stress = cut(&mut self.stress, bounds).into_iter();
        let mut plastic = cut(&mut self.plastic, bounds).into_iter();
        let mut gforce = cut(&mut self.gforce, bounds).into_iter();
        let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
        for i in 0..bounds.len().saturating_sub(1) {
            let r = shared(i);
            let (Some(c), Some(v), Some(f), Some(fdot)) =
                (c.next(), v.next(), f.next(), fdot.next())
            else {
                break;
            };
            let (Some(rotation), Some(strain), Some(stress), Some(plastic), Some(gforce)) = (
                rotation.next(),
                strain.next(),
                stress.next(),
                plastic.next(),
                gforce.next(),
            ) else {
                break;
            };
            out.push(ElementRun {
                start: r.start,
                area: &self.area[r.clone()],
                size_factor: &self.size_factor[r.clone()],
                mass: &self.mass[r.clone()],
                inv_mass: &self.inv_mass[r.clone()],
                inertia: &self.inertia[r.clone()],
                inertia_inv: &self.inertia_inv[r.clone()],
                fixity: &self.fixity[r.clone()],
                cell: &self.cell[r.clone()],
                force: &self.force[r],
                c,
                v,
                f,
                fdot,
                rotation,
                strain,
                stress,
                plastic,
                gforce,
            });
        }
        out
    }
}

/// Rotation matrix from (cos θ, sin θ).
#[inline(always)]
pub fn rot(cs: Vec2) -> Mat2 {
    Mat2::new(cs.x, -cs.y, cs.y, cs.x)
}
