//! Penalty contact between elements, and between elements and the rigid indenter.
//!
//! * [`broad`]: sort-and-sweep over bounding boxes grown by a Verlet skin. The candidate list is
//!   rebuilt only when some element (or the indenter) has moved more than half the skin since the
//!   last build, or when bonds have broken. Bonded pairs are excluded while their bond holds.
//! * Only free faces (edges not covered by an intact bond) take part, so elements inside intact ice,
//!   whose corners overlap by bond-sized amounts, never see contact.
//! * [`narrow`]: vertex-to-edge detection between convex polygons.
//! * [`law`]: the force law — normal penalty, incremental tangential spring, Coulomb limit with
//!   cohesion — and its parameters.

pub mod broad;
pub mod law;
pub mod narrow;

pub use law::{ContactParams, PairState};
pub use narrow::{Contacts, Indenter};
