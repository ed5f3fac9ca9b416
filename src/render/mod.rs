//! Rendering: sampler, integrators, film.

pub mod sampling;
