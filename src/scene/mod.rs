//! Scenes: the TOML file format ([`format`]), reading and validating it ([`load`]), and
//! turning the description into what the renderer consumes ([`build`]).

pub mod build;
pub mod format;
pub mod load;
pub mod subdiv;

pub use build::{build_scene, BuildOptions, BuiltScene, ObjectStats};
pub use format::SceneDesc;
pub use load::{KeySeg, SceneFile};
