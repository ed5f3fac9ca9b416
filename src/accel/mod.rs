//! Ray queries against a scene of triangle meshes: an 8-wide BVH built from obvhs's PLOC
//! binary tree, traversed by our own code with the watertight triangle test.
//!
//! `build` holds construction (obvhs → wide nodes, triangles in leaf order), `node` the
//! node layout, `leaf` the four-triangle packs, `traverse` the traversal, so the traversal can be replaced on its own.

mod build;
mod leaf;
mod node;
mod traverse;

pub use build::{Bvh, BvhStats, Hit};
