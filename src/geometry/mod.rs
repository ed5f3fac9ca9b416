//! Geometry shared by the tessellator (dicing) and the renderer (rays), so neither
//! depends on the other: triangle meshes, rays, the camera.

pub mod camera;
pub mod mesh;
pub mod offset;
pub mod ray;
pub mod triangle;

pub use camera::Camera;
pub use mesh::{SurfaceParam, TriMesh};
pub use ray::Ray;
