//! What a running simulation tells the outside world. The solver does no I/O: recorders, writers
//! and progress bars implement [`Observer`] in the studies crate.

use crate::math::{Real, Vec2};
use serde::{Deserialize, Serialize};

/// A snapshot of the element polygons for rendering (SVG, VTK).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Time since first contact, s.
    pub time: Real,
    /// Indenter penetration, m.
    pub penetration: Real,
    /// Current polygons of all elements, counter-clockwise, m.
    pub polygons: Vec<Vec<Vec2>>,
    /// Fragment id of each element (connected cluster of intact bonds; 0-based, by lowest element).
    pub fragment: Vec<u32>,
    /// True where the element has yielded and softened to residual strength.
    pub softened: Vec<bool>,
    /// Global in-plane stress of each element `[σxx, σyy, σxy]`, Pa (tension positive).
    pub stress: Vec<[Real; 3]>,
    /// Displacement of each element's centroid from its reference position, m.
    pub displacement: Vec<Vec2>,
    /// Current outline of the indenter (counter-clockwise), m; empty if none.
    pub indenter: Vec<Vec2>,
}

impl Frame {
    /// Number of elements in the frame.
    pub fn len(&self) -> usize {
        self.polygons.len()
    }

    /// True if the frame has no elements.
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }
}
