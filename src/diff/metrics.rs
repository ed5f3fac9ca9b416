//! Pixel-error metrics between a reference and a test image of the same size.
//!
//! Means run over every channel value (3 per pixel), like OpenImageIO's `idiff`, so MAE,
//! RMSE and PSNR here equal idiff's "Mean error", "RMS error" and "Peak SNR" on RGB images.

use serde::Serialize;

use super::flip::{flip_error_map, FlipExposures, FlipMode, DEFAULT_PPD};
use crate::image::RgbImage;

/// Denominator offset of the relative MSE, d² / (ref² + ε): keeps black pixels finite.
pub const REL_MSE_EPSILON: f64 = 1e-2;

/// Every metric `limn diff` reports. Pixels with a non-finite difference (any NaN, even
/// against a NaN, or an infinity against anything but the same infinity) are left out of
/// the means and counted in `nonfinite_pixels`; they always count as over any threshold.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    pub width: u32,
    pub height: u32,
    /// Mean absolute error over all channel values.
    pub mae: f64,
    /// Root mean squared error over all channel values.
    pub rmse: f64,
    /// Peak signal-to-noise ratio in dB for a peak of 1.0: 20·log10(1/RMSE);
    /// `None` (JSON null) when the images are identical.
    pub psnr: Option<f64>,
    /// Relative MSE: mean of (test − ref)² / (ref² + 0.01) over channel values.
    pub rel_mse: f64,
    /// Largest absolute channel difference.
    pub max_abs: f64,
    /// Where `max_abs` occurs: [x, y, channel], channel 0..3 = R, G, B.
    pub max_abs_at: [u32; 3],
    /// The per-pixel threshold behind `over_threshold_percent`.
    pub threshold: f64,
    /// Share of pixels, in percent, whose largest channel difference exceeds `threshold`.
    pub over_threshold_percent: f64,
    /// Mean FLIP error in [0, 1] (`flip_mode`, at `flip_ppd` pixels per degree).
    pub flip_mean: f64,
    pub flip_mode: FlipMode,
    pub flip_ppd: f64,
    /// The exposure sweep of HDR-FLIP; `None` for LDR-FLIP.
    pub flip_exposures: Option<FlipExposures>,
    pub nonfinite_pixels: u64,
}

/// Per-pixel largest absolute channel difference; infinity where it is not finite.
pub fn max_channel_error(reference: &RgbImage, test: &RgbImage) -> Vec<f64> {
    reference
        .pixels
        .iter()
        .zip(&test.pixels)
        .map(|(a, b)| {
            let mut m = 0.0f64;
            for c in 0..3 {
                let d = (a[c] as f64 - b[c] as f64).abs();
                if a[c] == b[c] {
                    continue;
                }
                m = if d.is_finite() {
                    m.max(d)
                } else {
                    f64::INFINITY
                };
            }
            m
        })
        .collect()
}

/// Computes all metrics. `threshold` is the per-pixel limit for `over_threshold_percent`.
/// Panics if the sizes differ (callers check, as [`super::judge`] and `limn diff` do).
pub fn compute(reference: &RgbImage, test: &RgbImage, threshold: f64) -> Metrics {
    compute_with_flip(
        reference,
        test,
        threshold,
        &flip_error_map(reference, test, DEFAULT_PPD),
    )
}

/// [`compute`] with a FLIP map the caller already has (the heatmap needs it too). The
/// FLIP fields say LDR at the default ppd; a caller with another map sets them.
pub fn compute_with_flip(
    reference: &RgbImage,
    test: &RgbImage,
    threshold: f64,
    flip: &[f32],
) -> Metrics {
    assert_eq!(
        (reference.width, reference.height),
        (test.width, test.height)
    );
    let mut sum_abs = 0.0f64;
    let mut sum_sq = 0.0f64;
    let mut sum_rel = 0.0f64;
    let mut values = 0u64;
    let mut max_abs = 0.0f64;
    let mut max_at = [0u32; 3];
    let mut nonfinite = 0u64;
    let w = reference.width.max(1);
    for (i, (a, b)) in reference.pixels.iter().zip(&test.pixels).enumerate() {
        let diffs: [f64; 3] = std::array::from_fn(|c| {
            if a[c] == b[c] {
                0.0
            } else {
                b[c] as f64 - a[c] as f64
            }
        });
        if diffs.iter().any(|d| !d.is_finite()) {
            nonfinite += 1;
            continue;
        }
        for c in 0..3 {
            let d = diffs[c];
            sum_abs += d.abs();
            sum_sq += d * d;
            let r = a[c] as f64;
            sum_rel += d * d / (r * r + REL_MSE_EPSILON);
            if d.abs() > max_abs {
                max_abs = d.abs();
                max_at = [i as u32 % w, i as u32 / w, c as u32];
            }
        }
        values += 3;
    }
    let n = values.max(1) as f64;
    let rmse = (sum_sq / n).sqrt();
    let pixels = reference.pixels.len().max(1) as f64;
    let over = max_channel_error(reference, test)
        .iter()
        .filter(|&&e| e > threshold)
        .count();
    let flip_mean = if flip.is_empty() {
        0.0
    } else {
        flip.iter().map(|&v| v as f64).sum::<f64>() / flip.len() as f64
    };
    Metrics {
        width: reference.width,
        height: reference.height,
        mae: sum_abs / n,
        rmse,
        psnr: (rmse > 0.0).then(|| 20.0 * (1.0 / rmse).log10()),
        rel_mse: sum_rel / n,
        max_abs,
        max_abs_at: max_at,
        threshold,
        over_threshold_percent: 100.0 * over as f64 / pixels,
        flip_mean,
        flip_mode: FlipMode::Ldr,
        flip_ppd: DEFAULT_PPD as f64,
        flip_exposures: None,
        nonfinite_pixels: nonfinite,
    }
}
