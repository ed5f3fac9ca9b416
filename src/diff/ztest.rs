//! Statistical comparison of two Monte Carlo renders: a per-pixel, per-channel Welch
//! Z-test on the difference of means, corrected for the number of tests with Šidák's
//! formula — the render-regression test of Mitsuba 3 (`src/render/tests/test_renders.py`),
//! here with both images' variances (Welch) instead of the reference's alone.
//!
//! Each image carries the variance *of its mean estimate* per pixel and channel (the
//! renderer's `variance` AOV: sample variance / sample count). Under the null hypothesis
//! that both estimate the same expectation, z = (test − ref) / sqrt(var_ref + var_test) is
//! approximately standard normal (central limit theorem, many samples per pixel).
//! With m tests at family-wise level α, each is run at α₁ = 1 − (1 − α)^(1/m); the
//! comparison fails if any p-value falls below α₁, i.e. if the Šidák-adjusted smallest
//! p-value 1 − (1 − p_min)^m is below α. (Mitsuba counts m in pixels and accepts up to
//! 0.25 % rejected channels; here m counts pixel channels, the number of tests actually
//! made, and the allowance is opt-in: [`ZTestReport::passes_with`].)

use serde::Serialize;

use crate::image::RgbImage;

/// Below this absolute difference two means with zero variance count as equal (float
/// rounding of identical estimates); above it a zero-variance difference has |z| = ∞.
pub const ZERO_VARIANCE_TOLERANCE: f64 = 1e-6;

/// One tested pixel channel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PixelZ {
    pub x: u32,
    pub y: u32,
    pub channel: u32,
    pub reference: f64,
    pub test: f64,
    /// Welch z-score; ±∞ (JSON null) for a difference with zero variance.
    pub z: f64,
    /// Two-sided p-value of this single test.
    pub p_value: f64,
}

/// The outcome of [`welch_z_test`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ZTestReport {
    /// Family-wise significance level α.
    pub alpha: f64,
    /// Number of tests m (pixel channels with information; zero-variance equal ones skip).
    pub tests: u64,
    /// Per-test level α₁ = 1 − (1 − α)^(1/m).
    pub per_test_alpha: f64,
    /// Šidák-adjusted smallest p-value, 1 − (1 − p_min)^m: the family-wise p-value.
    pub p_value: f64,
    /// Tests whose p-value is below α₁.
    pub rejected: u64,
    /// No test rejected (the strict family-wise test); `limn diff` replaces it with
    /// [`ZTestReport::passes_with`] its `--variance-allow-percent`.
    pub passed: bool,
    /// Mean z over all tests times sqrt(m): standard normal if pixels are independent and
    /// unbiased; a large |value| hints at a global bias too small for any single pixel.
    pub mean_z_scaled: f64,
    /// The most significant pixel channels, largest |z| first.
    pub worst: Vec<PixelZ>,
}

/// Complementary error function erfc(x) for x ≥ 0 to ~1e-15 relative accuracy: Taylor
/// series of erf below 2.5, Lentz's continued fraction of erfc above (A&S 7.1.5, 7.1.14).
pub fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.5 {
        // erf x = 2/√π Σ (−1)^n x^(2n+1) / (n! (2n+1))
        let mut term = x;
        let mut sum = x;
        let x2 = x * x;
        for n in 1..200 {
            term *= -x2 / n as f64;
            let add = term / (2 * n + 1) as f64;
            sum += add;
            if add.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        1.0 - sum * std::f64::consts::FRAC_2_SQRT_PI
    } else {
        if x > 27.0 {
            return 0.0; // below the smallest subnormal
        }
        // erfc x = exp(−x²)/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + 2/(x + …)))))
        let tiny = 1e-300;
        let mut f = x;
        let mut c = x;
        let mut d = 0.0;
        for n in 1..500 {
            let a = n as f64 * 0.5;
            d = x + a * d;
            d = if d.abs() < tiny { tiny } else { d };
            c = x + a / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            let delta = c * d;
            f *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (-x * x).exp() / (f * std::f64::consts::PI.sqrt())
    }
}

/// Two-sided p-value of a standard normal z-score: P(|Z| ≥ |z|) = erfc(|z|/√2).
pub fn two_sided_p(z: f64) -> f64 {
    if z.is_infinite() {
        return 0.0;
    }
    erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// 1 − (1 − p)^m without cancellation for tiny p.
fn sidak_adjust(p: f64, m: f64) -> f64 {
    if p >= 1.0 {
        return 1.0;
    }
    -((m * (-p).ln_1p()).exp_m1())
}

impl ZTestReport {
    /// Whether at most `allowed_percent` % of the tests were rejected. 0 is the strict
    /// family-wise test ([`ZTestReport::passed`]); Mitsuba 3's render tests allow 0.25 %
    /// as a margin for pixels whose few samples make z far from normal (fireflies).
    pub fn passes_with(&self, allowed_percent: f64) -> bool {
        self.rejected as f64 <= allowed_percent / 100.0 * self.tests as f64
    }
}

/// Runs the test. `worst_count` bounds the length of [`ZTestReport::worst`].
/// Panics if the four images differ in size (callers check).
pub fn welch_z_test(
    reference: &RgbImage,
    reference_variance: &RgbImage,
    test: &RgbImage,
    test_variance: &RgbImage,
    alpha: f64,
    worst_count: usize,
) -> ZTestReport {
    let size = (reference.width, reference.height);
    for img in [reference_variance, test, test_variance] {
        assert_eq!(
            (img.width, img.height),
            size,
            "Z-test images differ in size"
        );
    }
    let w = reference.width.max(1);
    let mut all: Vec<PixelZ> = Vec::new();
    let mut z_sum = 0.0f64;
    let mut finite = 0u64;
    for i in 0..reference.pixels.len() {
        for c in 0..3 {
            let r = reference.pixels[i][c] as f64;
            let t = test.pixels[i][c] as f64;
            let var = reference_variance.pixels[i][c].max(0.0) as f64
                + test_variance.pixels[i][c].max(0.0) as f64;
            let diff = t - r;
            let z = if var > 0.0 && var.is_finite() {
                diff / var.sqrt()
            } else if diff.abs() <= ZERO_VARIANCE_TOLERANCE {
                continue; // no information: identical deterministic values
            } else if diff.is_nan() {
                f64::INFINITY
            } else {
                diff.signum() * f64::INFINITY
            };
            let z = if z.is_nan() { f64::INFINITY } else { z };
            if z.is_finite() {
                z_sum += z;
                finite += 1;
            }
            all.push(PixelZ {
                x: i as u32 % w,
                y: i as u32 / w,
                channel: c as u32,
                reference: r,
                test: t,
                z,
                p_value: two_sided_p(z),
            });
        }
    }
    let m = all.len() as u64;
    let per_test_alpha = if m == 0 {
        alpha
    } else {
        sidak_adjust(alpha, 1.0 / m as f64)
    };
    // α₁ = 1 − (1 − α)^(1/m): the same formula with exponent 1/m.
    let p_min = all.iter().map(|p| p.p_value).fold(1.0f64, f64::min);
    let p_value = if m == 0 {
        1.0
    } else {
        sidak_adjust(p_min, m as f64)
    };
    let rejected = all.iter().filter(|p| p.p_value < per_test_alpha).count() as u64;
    all.sort_by(|a, b| b.z.abs().total_cmp(&a.z.abs()));
    all.truncate(worst_count);
    ZTestReport {
        alpha,
        tests: m,
        per_test_alpha,
        p_value,
        rejected,
        passed: rejected == 0,
        mean_z_scaled: if finite == 0 {
            0.0
        } else {
            z_sum / (finite as f64).sqrt()
        },
        worst: all,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_known_values() {
        // Reference values: Python math.erfc (C libm), printed with repr.
        let cases = [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_13),
            (2.0, 4.677_734_981_047_265e-3),
            (2.5, 4.069_520_174_449_589e-4),
            (3.0, 2.209_049_699_858_544e-5),
            (5.0, 1.537_459_794_428_034_8e-12),
            (10.0, 2.088_487_583_762_545e-45),
        ];
        for (x, want) in cases {
            let got = erfc(x);
            assert!(
                ((got - want) / want).abs() < 1e-12,
                "erfc({x}) = {got}, want {want}"
            );
        }
        assert!((erfc(-1.0) - (2.0 - 0.157_299_207_050_285_13)).abs() < 1e-15);
    }

    #[test]
    fn p_values() {
        // P(|Z| > 1.959964) = 0.05, P(|Z| > 2.575829) = 0.01.
        assert!((two_sided_p(1.959_963_985) - 0.05).abs() < 1e-9);
        assert!((two_sided_p(-2.575_829_304) - 0.01).abs() < 1e-9);
        assert_eq!(two_sided_p(f64::INFINITY), 0.0);
    }

    #[test]
    fn sidak_levels() {
        // m = 1 is the plain level; for small α the Šidák level is close to Bonferroni's α/m.
        assert!((sidak_adjust(0.01, 1.0) - 0.01).abs() < 1e-15);
        let a1 = sidak_adjust(0.01, 1.0 / 1000.0);
        assert!((a1 - (1.0 - 0.99f64.powf(1e-3))).abs() < 1e-15);
        assert!(a1 > 0.01 / 1000.0 && a1 < 1.006 * 0.01 / 1000.0);
        assert!((sidak_adjust(1e-12, 1e6) - 1e-6).abs() < 1e-12);
    }
}
