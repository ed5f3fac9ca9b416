//! The polygon control cage, its crease/corner/hole tags, and its topology.
//!
//! [`Cage`] is pure data (positions + polygons); [`Tags`] are the semi-sharp features a
//! scene or an OBJ `t` line attaches to it; [`Topology`] is the validated half-edge view
//! every subdivision scheme walks.

pub mod cage;
pub mod obj;
pub mod tags;
pub mod topology;

pub use cage::Cage;
pub use tags::{BoundaryMode, CornerTag, CreaseMethod, EdgeCrease, Tags};
pub use topology::{FaceSplit, Features, HalfEdge, Topology, INVALID};
