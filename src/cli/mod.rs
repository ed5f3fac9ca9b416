//! Subcommands: one file each. Each exposes a clap `Args` struct and `run(&Args)`.

pub mod export;
pub mod render;
