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

/// One row of a case's history, written every output interval.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    /// Time since first contact, s.
    pub time: Real,
    /// Indenter penetration, m.
    pub penetration: Real,
    /// Vertical force of the layer on the indenter, N/m (positive in compression).
    pub force: Real,
    /// Average contact pressure `force / (B/2)` at this step, Pa.
    pub pressure: Real,
    /// The same, averaged over the steps of the output interval ending here, Pa.
    pub pressure_mean: Real,
    /// Contact length under the indenter (largest x in contact), m.
    pub contact_length: Real,
    /// Bonds broken so far.
    pub bonds_broken: u64,
    /// Element splits so far.
    pub splits: u64,
    /// Fragments (connected clusters of intact bonds).
    pub fragments: u64,
    /// Mean area of the fragments other than the largest (the intact body), m².
    pub fragment_area_mean: Real,
    /// Largest area of the fragments other than the largest, m².
    pub fragment_area_max: Real,
    /// Fragmented area: the total area of every element outside the largest fragment, m².
    pub fragmented_area: Real,
    /// Kinetic energy, J/m.
    pub kinetic: Real,
    /// Elastic energy of elements and bonds, J/m.
    pub elastic: Real,
    /// Energy stored in contact springs, J/m.
    pub contact: Real,
    /// Work of the indenter and loads, J/m.
    pub external_work: Real,
    /// Energy removed by damping, J/m.
    pub damping: Real,
    /// Energy dissipated by plastic flow, J/m.
    pub plastic: Real,
    /// Energy dissipated in contact, J/m.
    pub friction: Real,
    /// Relative energy-balance error.
    pub balance_error: Real,
}

/// Receives what a running simulation reports. Every method has a no-op default.
pub trait Observer {
    /// A history row was recorded.
    fn on_output(&mut self, _row: &HistoryRow) {}
    /// A frame was taken.
    fn on_frame(&mut self, _frame: &Frame) {}
    /// Progress as a fraction of the end time, in [0, 1].
    fn on_progress(&mut self, _fraction: Real) {}
}

/// An observer that ignores everything.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Observer for Silent {}
