//! Pass / warn / fail decisions and exit codes in the manner of OpenImageIO's `idiff`.
//!
//! A pixel *fails* when its largest absolute channel difference exceeds `fail` (strictly),
//! *warns* when it exceeds `warn`. The comparison fails when more than `failpercent` % of
//! the pixels fail, else warns when more than `warnpercent` % warn, else passes.
//! See docs/diff.md for how this compares with idiff 2.4 measured on real pairs.

use serde::Serialize;

use super::metrics::max_channel_error;
use crate::image::RgbImage;

/// Thresholds with idiff's defaults (1e-6 absolute, 0 %).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    pub fail: f64,
    pub failpercent: f64,
    pub warn: f64,
    pub warnpercent: f64,
    /// Fail if any single pixel's difference exceeds this (idiff's `-hardfail`).
    pub hardfail: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            fail: 1e-6,
            failpercent: 0.0,
            warn: 1e-6,
            warnpercent: 0.0,
            hardfail: f64::INFINITY,
        }
    }
}

/// The outcome of a comparison; its discriminant is the process exit code (as idiff's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Pass = 0,
    Warning = 1,
    Failure = 2,
    SizeMismatch = 3,
    Unreadable = 4,
}

impl Verdict {
    pub fn exit_code(self) -> i32 {
        self as i32
    }

    /// The worse of two verdicts (higher exit code wins).
    pub fn worst(self, other: Verdict) -> Verdict {
        if other.exit_code() > self.exit_code() {
            other
        } else {
            self
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Warning => "WARNING",
            Verdict::Failure => "FAILURE",
            Verdict::SizeMismatch => "SIZE MISMATCH",
            Verdict::Unreadable => "UNREADABLE",
        }
    }
}

/// Pixel counts behind a verdict.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Counts {
    pub fail_pixels: u64,
    pub warn_pixels: u64,
    pub pixels: u64,
}

/// Applies `t` to per-pixel errors (largest absolute channel difference per pixel).
pub fn judge_errors(errors: &[f64], t: &Thresholds) -> (Verdict, Counts) {
    let fail_pixels = errors.iter().filter(|&&e| e > t.fail).count() as u64;
    let warn_pixels = errors.iter().filter(|&&e| e > t.warn).count() as u64;
    let max = errors.iter().copied().fold(0.0f64, f64::max);
    let pixels = errors.len() as u64;
    let n = pixels as f64;
    let verdict = if fail_pixels as f64 > t.failpercent / 100.0 * n || max > t.hardfail {
        Verdict::Failure
    } else if warn_pixels as f64 > t.warnpercent / 100.0 * n {
        Verdict::Warning
    } else {
        Verdict::Pass
    };
    (
        verdict,
        Counts {
            fail_pixels,
            warn_pixels,
            pixels,
        },
    )
}

/// Judges two same-size images; [`Verdict::SizeMismatch`] if their sizes differ.
pub fn judge(reference: &RgbImage, test: &RgbImage, t: &Thresholds) -> (Verdict, Counts) {
    if (reference.width, reference.height) != (test.width, test.height) {
        let counts = Counts {
            fail_pixels: 0,
            warn_pixels: 0,
            pixels: 0,
        };
        return (Verdict::SizeMismatch, counts);
    }
    judge_errors(&max_channel_error(reference, test), t)
}
