//! Ray queries against a scene of triangle meshes: an 8-wide BVH built from obvhs's PLOC
//! binary tree, traversed by our own code with the watertight triangle test.
//!
//! `build` holds construction (obvhs → wide nodes, triangles in leaf order), `node` the
//! node layout, `leaf` the four-triangle packs, `traverse` the traversal, so the traversal can be replaced on its own.

//! ```
//! use glam::Vec3;
//! use limn::accel::Bvh;
//! use limn::geometry::offset::{spawn_ray_to, triangle_hit_point};
//! use limn::geometry::{Ray, TriMesh};
//!
//! let quad = TriMesh {
//!     positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
//!                     Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)],
//!     triangles: vec![[0, 1, 2], [0, 2, 3]],
//!     ..TriMesh::default()
//! };
//! let meshes = vec![quad];
//! let bvh = Bvh::build(&meshes);
//! let hit = bvh.intersect(&Ray::new(Vec3::new(0.2, 0.3, 2.0), -Vec3::Z)).unwrap();
//! assert_eq!(hit.t, 2.0);
//! // Shading point with its error bound, then a shadow ray that cannot self-intersect.
//! let corners = meshes[hit.mesh as usize].corners(hit.triangle as usize);
//! let sp = triangle_hit_point(corners, hit.b);
//! let n = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalize();
//! let shadow = spawn_ray_to(sp.p, sp.p_error, n, Vec3::new(0.0, 0.0, 5.0));
//! assert!(!bvh.occluded(&shadow));
//! ```

mod build;
mod leaf;
mod node;
mod traverse;

pub use build::{Bvh, BvhStats, Hit};
