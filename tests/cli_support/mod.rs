//! Helpers shared by the command-line tests: the `limn` binary and a fresh scratch
//! directory per test.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The `limn` binary cargo built for the tests.
pub fn limn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_limn"))
}

/// An empty directory under cargo's test scratch directory.
pub fn tmpdir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
