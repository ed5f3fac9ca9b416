//! Rendering: sampler, integrators, film.

pub mod sampler;
pub mod sampling;
