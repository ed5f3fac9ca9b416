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

/// The cages of scenes/cages/ (the corpus the unit tests run over), sorted.
#[cfg(test)]
pub(crate) fn corpus_cage_paths() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/cages");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "obj"))
        .collect();
    paths.sort();
    paths
}
