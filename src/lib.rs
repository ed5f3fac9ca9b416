//! # limn
//!
//! An offline path tracer whose primitives are subdivision surfaces.
//!
//! Data flows one way (see docs/architecture in ../shared/ARCHITECTURE.md):
//! scene file → [`scene`] → cage [`mesh`] → [`subdiv`] rules → [`tess`] → [`geometry`]
//! triangle meshes → [`accel`] BVH → [`render`] integrators → film → [`image`] output →
//! [`diff`] comparison.

pub mod accel;
pub mod cli;
pub mod diff;
pub mod error;
pub mod export;
pub mod geometry;
pub mod image;
pub mod light;
pub mod material;
pub mod mesh;
pub mod render;
pub mod scene;
pub mod subdiv;
pub mod tess;

pub use error::{Error, Result};
