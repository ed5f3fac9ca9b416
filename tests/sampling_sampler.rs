//! Properties of the pixel samplers: determinism, range, stratification of the Sobol
//! sampler's 1D and 2D projections, unbiasedness, decorrelation, and faster convergence
//! than independent sampling on a smooth integrand.

use glam::Vec2;
use limn::render::sampler::{PixelSampler, SamplerKind, ONE_MINUS_EPSILON};

const KINDS: [SamplerKind; 2] = [SamplerKind::Sobol, SamplerKind::Independent];

/// The first `dims` values (pixel pair, then `get_2d` pairs, then `get_1d`s) of a sample.
fn draw(kind: SamplerKind, seed: u64, pixel: (u32, u32), index: u32) -> Vec<f32> {
    let mut s = PixelSampler::new(kind, seed, pixel, index);
    let p = s.get_pixel_2d();
    let a = s.get_2d();
    let b = s.get_2d();
    let c = s.get_1d();
    let d = s.get_1d();
    let e = s.get_2d();
    vec![p.x, p.y, a.x, a.y, b.x, b.y, c, d, e.x, e.y]
}

#[test]
fn samples_are_pure_functions_of_their_inputs() {
    for kind in KINDS {
        for index in [0, 1, 7, 1000, u32::MAX] {
            let a = draw(kind, 42, (3, 9), index);
            let b = draw(kind, 42, (3, 9), index);
            assert_eq!(a, b, "{kind:?}");
            // Interleaving other samplers (other pixels, threads) changes nothing.
            let _ = draw(kind, 42, (4, 9), index);
            assert_eq!(a, draw(kind, 42, (3, 9), index));
            assert_ne!(a, draw(kind, 43, (3, 9), index), "{kind:?}: seed ignored");
            assert_ne!(a, draw(kind, 42, (9, 3), index), "{kind:?}: pixel ignored");
            assert_ne!(
                a,
                draw(kind, 42, (3, 9), index ^ 1),
                "{kind:?}: index ignored"
            );
        }
    }
}

#[test]
fn pixel_offset_ignores_other_dimensions() {
    for kind in KINDS {
        let mut s = PixelSampler::new(kind, 7, (1, 2), 5);
        let first = s.get_pixel_2d();
        s.get_2d();
        s.get_1d();
        assert_eq!(first, s.get_pixel_2d());
        let mut fresh = PixelSampler::new(kind, 7, (1, 2), 5);
        let a = fresh.get_2d();
        assert_ne!(
            a, first,
            "{kind:?}: dimension 2 must not repeat the pixel offset"
        );
    }
}

#[test]
fn values_are_in_the_unit_interval() {
    assert_eq!(ONE_MINUS_EPSILON.next_up(), 1.0);
    for kind in KINDS {
        let mut hi = 0.0f32;
        for px in 0..4 {
            for index in (0..2048).chain(u32::MAX - 64..=u32::MAX) {
                for v in draw(kind, 11, (px, 2 * px), index) {
                    assert!((0.0..1.0).contains(&v), "{kind:?}: {v}");
                    hi = hi.max(v);
                }
            }
        }
        assert!(hi > 0.999, "{kind:?}: values never get close to 1 ({hi})");
    }
}

/// For Sobol, the first n² samples of a pixel put exactly one point in each of the n×n
/// strata of every 2D dimension pair, and the first n samples one point in each of the
/// n strata of every 1D dimension — for every pixel and seed.
#[test]
fn sobol_projections_are_stratified() {
    for (seed, pixel) in [(0u64, (0u32, 0u32)), (5, (13, 200)), (u64::MAX, (4095, 7))] {
        for n in [2usize, 4, 8, 16, 32] {
            let count = n * n;
            let samples: Vec<Vec<f32>> = (0..count as u32)
                .map(|i| draw(SamplerKind::Sobol, seed, pixel, i))
                .collect();
            for pair in [(0, 1), (2, 3), (4, 5), (8, 9)] {
                let mut seen = vec![false; count];
                for s in &samples {
                    let cell =
                        (s[pair.1] * n as f32) as usize * n + (s[pair.0] * n as f32) as usize;
                    assert!(
                        !seen[cell],
                        "seed {seed} pixel {pixel:?} n {n} dims {pair:?}"
                    );
                    seen[cell] = true;
                }
            }
            for dim in 0..10 {
                let mut seen = vec![false; count];
                for s in &samples {
                    let cell = (s[dim] * count as f32) as usize;
                    assert!(!seen[cell], "1D: seed {seed} n {count} dim {dim}");
                    seen[cell] = true;
                }
            }
        }
    }
}

/// Stronger: the first 2^m points of a 2D pair form a (0, m, 2)-net, one point in every
/// elementary interval 2^-a × 2^-(m-a).
#[test]
fn sobol_pairs_are_zero_m_two_nets() {
    let m = 10;
    let count = 1usize << m;
    let pts: Vec<Vec2> = (0..count as u32)
        .map(|i| PixelSampler::new(SamplerKind::Sobol, 99, (31, 17), i).get_2d())
        .collect();
    for a in 0..=m {
        let (nx, ny) = (1usize << a, 1usize << (m - a));
        let mut seen = vec![false; count];
        for p in &pts {
            let cell = (p.y * ny as f32) as usize * nx + (p.x * nx as f32) as usize;
            assert!(!seen[cell], "elementary interval {nx}×{ny}");
            seen[cell] = true;
        }
    }
}

/// The independent sampler is not stratified: with n² samples some stratum of a 16×16
/// grid is empty (the chance that none is, is 256!/256²⁵⁶ ≈ 1e-110).
#[test]
fn independent_sampler_is_not_stratified() {
    let n = 16;
    let mut hit = vec![false; n * n];
    for i in 0..(n * n) as u32 {
        let p = PixelSampler::new(SamplerKind::Independent, 3, (1, 1), i).get_2d();
        hit[(p.y * n as f32) as usize * n + (p.x * n as f32) as usize] = true;
    }
    assert!(hit.iter().any(|&h| !h));
}

#[test]
fn means_are_one_half_and_pairs_uncorrelated() {
    let count = 4096u32;
    for kind in KINDS {
        for pixel in [(0, 0), (77, 3)] {
            let samples: Vec<Vec<f32>> = (0..count).map(|i| draw(kind, 8, pixel, i)).collect();
            let dims = samples[0].len();
            let mean = |d: usize| samples.iter().map(|s| s[d] as f64).sum::<f64>() / count as f64;
            for d in 0..dims {
                // Independent: σ(mean) = 0.289/64 ≈ 0.0045; 0.02 is 4.4σ.
                assert!(
                    (mean(d) - 0.5).abs() < 0.02,
                    "{kind:?} dim {d}: mean {}",
                    mean(d)
                );
            }
            // Correlation between dimensions from different pairs (the padding must
            // decorrelate them; Sobol without shuffles would repeat the same points).
            for (a, b) in [(0, 2), (1, 3), (2, 4), (3, 5), (6, 7), (0, 8), (6, 8)] {
                let (ma, mb) = (mean(a), mean(b));
                let cov: f64 = samples
                    .iter()
                    .map(|s| (s[a] as f64 - ma) * (s[b] as f64 - mb))
                    .sum::<f64>()
                    / count as f64;
                let corr = cov / (1.0 / 12.0);
                assert!(
                    corr.abs() < 0.06,
                    "{kind:?} dims {a},{b}: correlation {corr}"
                );
            }
        }
    }
}

/// Different pixels get different randomizations: the same sample index in two pixels
/// does not give the same point, and their sequences are uncorrelated.
#[test]
fn pixels_are_decorrelated() {
    let count = 4096u32;
    let a: Vec<f32> = (0..count)
        .map(|i| PixelSampler::new(SamplerKind::Sobol, 1, (10, 10), i).get_1d())
        .collect();
    let b: Vec<f32> = (0..count)
        .map(|i| PixelSampler::new(SamplerKind::Sobol, 1, (11, 10), i).get_1d())
        .collect();
    let cov: f64 = a
        .iter()
        .zip(&b)
        .map(|(&x, &y)| (x as f64 - 0.5) * (y as f64 - 0.5))
        .sum::<f64>()
        / count as f64;
    assert!((cov * 12.0).abs() < 0.06, "correlation {}", cov * 12.0);
    assert!(a.iter().zip(&b).filter(|(x, y)| x == y).count() < 4);
}

/// ∫∫ over [0,1)² of a smooth integrand with a closed-form value.
fn integrand(p: Vec2) -> f64 {
    let (x, y) = (p.x as f64, p.y as f64);
    (x * y).exp() + (3.0 * x).sin() * y * y
}

fn exact_integral() -> f64 {
    // ∫₀¹∫₀¹ e^{xy} = Σ 1/(k·k!) for k ≥ 1; ∫ sin 3x dx · ∫ y² dy = (1 − cos 3)/3 · 1/3.
    let mut s = 0.0;
    let mut fact = 1.0;
    for k in 1..30 {
        fact *= k as f64;
        s += 1.0 / (k as f64 * fact);
    }
    s + (1.0 - 3f64.cos()) / 9.0
}

/// RMS error over 64 pixels (independent randomizations) of the n-sample estimate,
/// using the second `get_2d` pair (dimensions 4–5).
fn rms_error(kind: SamplerKind, n: u32) -> f64 {
    let exact = exact_integral();
    let pixels = 64u32;
    let sum_sq: f64 = (0..pixels)
        .map(|px| {
            let est = (0..n)
                .map(|i| {
                    let mut s = PixelSampler::new(kind, 2024, (px, 3 * px), i);
                    s.get_2d();
                    integrand(s.get_2d())
                })
                .sum::<f64>()
                / n as f64;
            (est - exact).powi(2)
        })
        .sum();
    (sum_sq / pixels as f64).sqrt()
}

/// Owen-scrambled Sobol has RMS error O(n^-1.5) on smooth integrands versus O(n^-0.5)
/// for independent samples (Owen 1997): at n = 1024 it must be far more accurate, and
/// quadrupling n must shrink its error much more than independent sampling's ×½.
#[test]
fn sobol_converges_faster_than_independent() {
    let sobol_256 = rms_error(SamplerKind::Sobol, 256);
    let sobol_1024 = rms_error(SamplerKind::Sobol, 1024);
    let indep_256 = rms_error(SamplerKind::Independent, 256);
    let indep_1024 = rms_error(SamplerKind::Independent, 1024);
    eprintln!("rms error n=256: sobol {sobol_256:.3e} independent {indep_256:.3e}");
    eprintln!("rms error n=1024: sobol {sobol_1024:.3e} independent {indep_1024:.3e}");
    assert!(
        sobol_1024 < 0.05 * indep_1024,
        "{sobol_1024} vs {indep_1024}"
    );
    assert!(
        sobol_256 / sobol_1024 > 4.0,
        "sobol error ratio {}",
        sobol_256 / sobol_1024
    );
    let indep_ratio = indep_256 / indep_1024;
    assert!(
        (1.4..2.9).contains(&indep_ratio),
        "independent error ratio {indep_ratio}"
    );
}
