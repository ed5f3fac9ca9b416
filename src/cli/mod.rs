//! Subcommands: one file each. Each exposes a clap `Args` struct and `run(&Args)`.

pub mod diff;
pub mod export;
pub mod figure;
pub mod render;
pub mod subdiv;
pub mod tessellate;
