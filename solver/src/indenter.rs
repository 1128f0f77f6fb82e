//! The rigid, flat, smooth indenter of the half model, pushed down at a prescribed speed.
//!
//! The system moves it; contact reads its box to find the elements it presses on; the simulation
//! reads its position for the penetration.

use crate::geometry::Aabb;
use crate::math::{Real, Vec2};

/// The rigid, flat indenter of the half model: the box `[0, b] × [bottom, bottom + height]`, moving
/// down at a prescribed speed. Its left side is the symmetry line and takes no contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Indenter {
    /// Half-width b = B/2, m.
    pub half_width: Real,
    /// Height of the rigid box above its face, m.
    pub height: Real,
    /// Current y of the face, m.
    pub bottom: Real,
    /// Downward speed, m/s.
    pub velocity: Real,
    /// Normal penalty, Pa (traction ≈ K d / h with h the element size). The indenter is smooth
    /// (frictionless), as in the paper.
    pub stiffness: Real,
}

impl Indenter {
    /// Current box.
    pub fn aabb(&self) -> Aabb {
        Aabb {
            min: Vec2::new(0.0, self.bottom),
            max: Vec2::new(self.half_width, self.bottom + self.height),
        }
    }

    /// Current corners, counter-clockwise from the face's left end: the faces are bottom, side,
    /// top and the symmetry line.
    pub fn corners(&self) -> [Vec2; 4] {
        let (b, y0, y1) = (self.half_width, self.bottom, self.bottom + self.height);
        [
            Vec2::new(0.0, y0),
            Vec2::new(b, y0),
            Vec2::new(b, y1),
            Vec2::new(0.0, y1),
        ]
    }

    /// Current outline, counter-clockwise (see [`Indenter::corners`]).
    pub fn outline(&self) -> Vec<Vec2> {
        self.corners().to_vec()
    }
}

impl Indenter {
    /// Moves the face down by `velocity · dt`.
    pub fn advance(&mut self, dt: Real) {
        self.bottom -= self.velocity * dt;
    }
}
