//! Lights. The environment light and the piecewise-constant distributions it samples
//! from live here; point, directional and area lights are added by their owner.

pub mod distribution;
pub mod envmap;
