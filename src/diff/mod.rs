//! Image comparison behind `limn diff` and the image-regression tests: pixel metrics,
//! LDR-FLIP, idiff-style verdicts, error heatmaps and a per-pixel Welch Z-test.

pub mod flip;
pub mod metrics;
pub mod verdict;

pub use flip::{
    flip_error_map, hdr_flip_error_map, hdr_flip_exposures, FlipExposures, FlipMode, DEFAULT_PPD,
};
pub use metrics::{compute, compute_with_flip, max_channel_error, Metrics};
pub use verdict::{judge, judge_errors, Counts, Thresholds, Verdict};
pub mod ztest;
pub use ztest::{welch_z_test, ZTestReport};
pub mod colormap;
mod colormap_data;
pub mod font;
pub mod heatmap;
pub use colormap::Colormap;
pub use heatmap::{render_heatmap, write_heatmap, HeatmapOptions};
