//! Boundary conditions on the elements: penalty bonds to fixed ground, and dead edge loads.
//!
//! A ground bond ties an element's edge to a fixed line with the bond law of [`crate::bond`]. The
//! length scale is `h = 2 d`, with `d` the distance from the element's reference centroid to the
//! edge: the bond behaves like one to the element's mirror image, so a fixed base or a symmetry
//! roller adds the same compliance as an interior bond.
//!
//! * `Fixed`: both components of the gap are penalised (a base the layer is fixed to).
//! * `Roller`: only the component along the fixed wall normal (a symmetry line with `u·n = 0`, which
//!   carries tension and compression; free to slide).

use crate::bond::GAUSS_2;
use crate::element::Elements;
use crate::math::{Real, Vec2, outer, perp};
use crate::mesh::BoundaryEdge;

/// Kind of ground bond.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    /// Both displacement components held.
    Fixed,
    /// Only the displacement along the given unit normal held.
    Roller {
        /// Unit normal of the wall.
        normal: Vec2,
    },
}

/// A penalty bond from an element edge to fixed ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundBond {
    /// The element.
    pub element: u32,
    /// Kind of support.
    pub support: Support,
    /// Reference (and ground) positions of the two Gauss points, m.
    pub points: [Vec2; 2],
    /// Lever arms `X_q − X_c`, m.
    pub arms: [Vec2; 2],
    /// Stiffness per Gauss point, `(p_b / h) · L / 2`, N/m².
    pub k: Real,
    /// Reference end points of the supported edge piece, m.
    pub edge: [Vec2; 2],
}

/// A dead (fixed-direction, fixed-magnitude) point force on an element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLoad {
    /// The element.
    pub element: u32,
    /// Lever arm of the point of application, `X − X_c`, m.
    pub arm: Vec2,
    /// Force, N/m.
    pub force: Vec2,
}

/// A ground bond on edge `e` with penalty `pb` Pa.
pub fn ground_bond(
    e: &BoundaryEdge,
    elements: &Elements,
    support: Support,
    pb: Real,
) -> GroundBond {
    let xc = elements.ref_centroid[e.element as usize];
    let edge = e.p1 - e.p0;
    let len = edge.norm();
    let n = -perp(&edge) / len;
    let h = 2.0 * (e.p0 - xc).dot(&n);
    let points = GAUSS_2.map(|s| e.p0 + edge * s);
    GroundBond {
        element: e.element,
        support,
        points,
        arms: points.map(|p| p - xc),
        k: pb / h * 0.5 * len,
        edge: [e.p0, e.p1],
    }
}

/// All boundary conditions on the elements.
#[derive(Clone, Debug, Default)]
pub struct Boundary {
    /// Penalty bonds to ground.
    pub ground: Vec<GroundBond>,
    /// Dead loads.
    pub loads: Vec<PointLoad>,
    /// Reactions of the supports at the last force evaluation (force on the ground from the
    /// elements, N/m): `[fixed, roller]`.
    pub reactions: [Vec2; 2],
}

impl Boundary {
    /// Ties edge `e` to ground with penalty `pb` Pa.
    pub fn support_edge(
        &mut self,
        e: &BoundaryEdge,
        elements: &Elements,
        support: Support,
        pb: Real,
    ) {
        self.ground.push(ground_bond(e, elements, support, pb));
    }

    /// A uniform traction `t` (Pa, fixed in space) on edge `e`. The resultant acts at the edge
    /// midpoint, which integrates a uniform traction exactly for an affine element.
    pub fn traction_on_edge(&mut self, e: &BoundaryEdge, elements: &Elements, t: Vec2) {
        let xc = elements.ref_centroid[e.element as usize];
        let len = (e.p1 - e.p0).norm();
        self.loads.push(PointLoad {
            element: e.element,
            arm: 0.5 * (e.p0 + e.p1) - xc,
            force: t * len,
        });
    }

    /// Adds ground-bond forces to the elements, records the reactions, and returns their stored
    /// energy, J/m.
    pub fn accumulate_ground_forces(&mut self, el: &mut Elements) -> Real {
        let (energy, reactions) = self.ground_forces(el);
        self.reactions = reactions;
        energy
    }

    /// Adds ground-bond forces to the elements; returns their stored energy (J/m) and the
    /// reactions `[fixed, roller]` (N/m).
    pub fn ground_forces(&self, el: &mut Elements) -> (Real, [Vec2; 2]) {
        let mut energy = 0.0;
        let mut reactions = [Vec2::zeros(); 2];
        for gb in &self.ground {
            let i = gb.element as usize;
            for q in 0..2 {
                let x = el.c[i] + el.f[i] * gb.arms[q];
                let d = gb.points[q] - x;
                let (f, group) = match gb.support {
                    Support::Fixed => (d * gb.k, 0),
                    Support::Roller { normal } => (normal * (gb.k * d.dot(&normal)), 1),
                };
                reactions[group] -= f;
                energy += 0.5 * f.dot(&d);
                el.force[i] += f;
                el.gforce[i] += outer(&f, &gb.arms[q]);
            }
        }
        (energy, reactions)
    }

    /// Stored energy of the ground bonds at the current placement, J/m.
    pub fn ground_energy(&self, el: &Elements) -> Real {
        let mut energy = 0.0;
        for gb in &self.ground {
            let i = gb.element as usize;
            for q in 0..2 {
                let d = gb.points[q] - (el.c[i] + el.f[i] * gb.arms[q]);
                energy += 0.5
                    * gb.k
                    * match gb.support {
                        Support::Fixed => d.norm_squared(),
                        Support::Roller { normal } => d.dot(&normal).powi(2),
                    };
            }
        }
        energy
    }

    /// Adds the dead loads to the elements.
    pub fn accumulate_loads(&self, el: &mut Elements, scale: Real) {
        for l in &self.loads {
            let i = l.element as usize;
            let f = l.force * scale;
            el.force[i] += f;
            el.gforce[i] += outer(&f, &l.arm);
        }
    }

    /// Power of the dead loads at the current velocities, W/m.
    pub fn load_power(&self, el: &Elements, scale: Real) -> Real {
        self.loads
            .iter()
            .map(|l| {
                let i = l.element as usize;
                (l.force * scale).dot(&(el.v[i] + el.fdot[i] * l.arm))
            })
            .sum()
    }
}
