//! The per-pixel Welch Z-test on synthetic renders: means drawn around a known truth with
//! known variances of the mean. A deterministic generator (SplitMix64 + Box-Muller) keeps
//! every run identical.

use limn::diff::ztest::{two_sided_p, welch_z_test};
use limn::image::RgbImage;

struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

const W: u32 = 48;
const H: u32 = 32;

/// A smooth "true" image and per-pixel variances of the mean that vary over the image.
fn truth_and_variance(scale: f64) -> (Vec<[f64; 3]>, RgbImage) {
    let mut truth = Vec::new();
    let mut var = Vec::new();
    for y in 0..H {
        for x in 0..W {
            let (u, v) = (x as f64 / W as f64, y as f64 / H as f64);
            truth.push([0.2 + 0.6 * u, 0.5 + 0.3 * v, 0.3 + 0.2 * u * v]);
            let s = scale * (0.5 + u);
            var.push([s as f32, (1.5 * s) as f32, (0.7 * s) as f32]);
        }
    }
    (truth, RgbImage::from_pixels(W, H, var).unwrap())
}

fn estimate(
    truth: &[[f64; 3]],
    var: &RgbImage,
    bias: impl Fn(u32, u32) -> f64,
    rng: &mut SplitMix64,
) -> RgbImage {
    let pixels = truth
        .iter()
        .zip(&var.pixels)
        .enumerate()
        .map(|(i, (t, v))| {
            let (x, y) = (i as u32 % W, i as u32 / W);
            std::array::from_fn(|c| {
                (t[c] + bias(x, y) + (v[c] as f64).sqrt() * rng.normal()) as f32
            })
        })
        .collect();
    RgbImage::from_pixels(W, H, pixels).unwrap()
}

#[test]
fn unbiased_estimates_pass_over_many_seeds() {
    // With α = 0.01 about 1 run in 100 fails by chance; 20 seeds all pass with these values.
    let (truth, ref_var) = truth_and_variance(1e-4);
    let (_, test_var) = truth_and_variance(4e-4);
    let mut fails = 0;
    for seed in 0..20 {
        let mut rng = SplitMix64(seed);
        let reference = estimate(&truth, &ref_var, |_, _| 0.0, &mut rng);
        let test = estimate(&truth, &test_var, |_, _| 0.0, &mut rng);
        let r = welch_z_test(&reference, &ref_var, &test, &test_var, 0.01, 5);
        assert_eq!(r.tests, (W * H * 3) as u64);
        assert!(r.p_value > 0.0 && r.p_value <= 1.0);
        // The aggregate z is standard normal here; |z| < 4 has probability 1 − 6e-5.
        assert!(
            r.mean_z_scaled.abs() < 4.0,
            "seed {seed}: {}",
            r.mean_z_scaled
        );
        if !r.passed {
            fails += 1;
        }
    }
    assert_eq!(fails, 0);
}

#[test]
fn a_biased_patch_fails_and_is_the_worst() {
    let (truth, ref_var) = truth_and_variance(1e-4);
    let (_, test_var) = truth_and_variance(4e-4);
    let mut rng = SplitMix64(7);
    let reference = estimate(&truth, &ref_var, |_, _| 0.0, &mut rng);
    // +0.2 in a 3x3 patch: 7 to 9 combined standard deviations there.
    let patch = |x: u32, y: u32| {
        if (20..23).contains(&x) && (10..13).contains(&y) {
            0.2
        } else {
            0.0
        }
    };
    let test = estimate(&truth, &test_var, patch, &mut rng);
    let r = welch_z_test(&reference, &ref_var, &test, &test_var, 0.01, 5);
    assert!(!r.passed);
    assert!(r.p_value < 1e-3, "{}", r.p_value);
    assert!(r.rejected >= 5);
    // 9 pixels × 3 channels of 4608 tests is 0.59 %: Mitsuba's 0.25 % allowance still fails
    // it, a 1 % allowance would not.
    assert!(r.rejected <= 27);
    assert!(!r.passes_with(0.25));
    assert!(r.passes_with(1.0));
    assert_eq!(r.worst.len(), 5);
    for p in &r.worst {
        assert!((20..23).contains(&p.x) && (10..13).contains(&p.y), "{p:?}");
        assert!(p.z > 0.0 && p.p_value < r.per_test_alpha);
    }
}

#[test]
fn a_small_global_bias_shows_in_the_aggregate_z() {
    // Bias of 0.2 standard deviations everywhere: no single pixel is significant, but the
    // scaled mean z over 4608 tests moves by about 0.2·sqrt(4608) ≈ 14.
    let (truth, ref_var) = truth_and_variance(1e-4);
    let (_, test_var) = truth_and_variance(1e-4);
    let mut rng = SplitMix64(11);
    let reference = estimate(&truth, &ref_var, |_, _| 0.0, &mut rng);
    let test = estimate(
        &truth,
        &test_var,
        |_, _| 0.2 * (2.0f64 * 1e-4).sqrt(),
        &mut rng,
    );
    let r = welch_z_test(&reference, &ref_var, &test, &test_var, 0.01, 3);
    // Measured: 14.07, with no pixel rejected — the per-pixel test alone misses it.
    assert!(r.mean_z_scaled > 6.0, "{}", r.mean_z_scaled);
    assert_eq!(r.rejected, 0);
}

#[test]
fn zero_variance_pixels() {
    let a = RgbImage::from_pixels(2, 1, vec![[0.0; 3], [0.5; 3]]).unwrap();
    let zero = RgbImage::new(2, 1);
    // Identical deterministic pixels carry no information and are skipped.
    let r = welch_z_test(&a, &zero, &a, &zero, 0.01, 10);
    assert_eq!((r.tests, r.passed, r.p_value), (0, true, 1.0));
    // A deterministic difference is infinitely significant.
    let mut b = a.clone();
    b.pixels[1][2] = 0.6;
    let r = welch_z_test(&a, &zero, &b, &zero, 0.01, 10);
    assert_eq!((r.tests, r.rejected, r.passed), (1, 1, false));
    assert_eq!(r.worst[0].z, f64::INFINITY);
    assert_eq!(two_sided_p(r.worst[0].z), 0.0);
}
