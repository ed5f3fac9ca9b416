//! χ² goodness-of-fit machinery for sampling tests, after pbrt-v4's `bsdfs_test.cpp`:
//! histograms over a 2D domain, expected counts by Gauss–Legendre integration of the
//! pdf over each bin, Pearson's statistic with pooling of small bins, and p-values from
//! the regularized incomplete gamma function.
//!
//! Shared by test crates with `#[path = "sampling_support/chi2.rs"] mod chi2;` (not a
//! test crate itself: cargo only builds top-level files in tests/ as tests).

use glam::Vec3;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------
// χ² distribution
// ---------------------------------------------------------------------------------------

/// ln Γ(x) for x > 0 by the Lanczos approximation (g = 7, 9 terms), ~1e-15 relative.
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1−x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularized upper incomplete gamma Q(a, x) = Γ(a, x) / Γ(a): the power series of P
/// below x = a + 1, Lentz's continued fraction for Q above (Abramowitz & Stegun 6.5.29,
/// 6.5.31).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let log_prefactor = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * log_prefactor.exp()
    } else {
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        log_prefactor.exp() * h
    }
}

/// P(X ≥ x) for X ~ χ²(dof).
pub fn chi2_survival(x: f64, dof: usize) -> f64 {
    gamma_q(dof as f64 / 2.0, x / 2.0)
}

/// Per-test significance that keeps the family-wise rate at `significance` over
/// `tests` independent tests (Šidák correction).
pub fn sidak_threshold(significance: f64, tests: u32) -> f64 {
    1.0 - (1.0 - significance).powf(1.0 / tests as f64)
}

/// Outcome of a Pearson test.
#[derive(Debug)]
pub struct Chi2 {
    pub statistic: f64,
    pub dof: usize,
    pub p_value: f64,
}

/// Pearson's test with pooling: bins are taken in order of increasing expectation and
/// merged until each pooled bin expects at least `MIN_EXPECTED`. More than a 10⁻⁵
/// fraction of the samples in a bin of zero expectation is an immediate failure (p = 0);
/// fewer are tolerated as rounding onto a support boundary (as in pbrt-v4's Chi2Test).
pub fn chi2_test(observed: &[f64], expected: &[f64], samples: usize) -> Chi2 {
    const MIN_EXPECTED: f64 = 5.0;
    let mut order: Vec<usize> = (0..observed.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut statistic, mut cells) = (0.0, 0usize);
    let (mut pooled_obs, mut pooled_exp) = (0.0, 0.0);
    for &i in &order {
        if expected[i] <= 0.0 {
            if observed[i] > samples as f64 * 1e-5 {
                return Chi2 {
                    statistic: f64::INFINITY,
                    dof: 0,
                    p_value: 0.0,
                };
            }
            continue;
        }
        pooled_obs += observed[i];
        pooled_exp += expected[i];
        if pooled_exp >= MIN_EXPECTED {
            statistic += (pooled_obs - pooled_exp).powi(2) / pooled_exp;
            cells += 1;
            pooled_obs = 0.0;
            pooled_exp = 0.0;
        }
    }
    if pooled_exp > 0.0 {
        // Leftover below the threshold: count it as its own cell (it is tiny).
        statistic += (pooled_obs - pooled_exp).powi(2) / pooled_exp;
        cells += 1;
    }
    let dof = cells.saturating_sub(1).max(1);
    Chi2 {
        statistic,
        dof,
        p_value: chi2_survival(statistic, dof),
    }
}

// ---------------------------------------------------------------------------------------
// Histograms and pdf integration
// ---------------------------------------------------------------------------------------

/// 5-point Gauss–Legendre rule on [−1, 1]: interior nodes, so a pdf with a jump on a bin
/// edge is never evaluated on the edge itself.
pub const GL_NODES: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
pub const GL_WEIGHTS: [f64; 5] = [
    0.236_926_885_056_189_1,
    0.478_628_670_499_366_5,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
];

/// ∫∫ f over [x0,x1]×[y0,y1], composite Gauss–Legendre with `k`² panels.
pub fn integrate_2d(
    f: &impl Fn(f64, f64) -> f64,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    k: usize,
) -> f64 {
    let (hx, hy) = ((x1 - x0) / k as f64, (y1 - y0) / k as f64);
    let mut sum = 0.0;
    for a in 0..k {
        for b in 0..k {
            let (cx, cy) = (x0 + (a as f64 + 0.5) * hx, y0 + (b as f64 + 0.5) * hy);
            for (i, xi) in GL_NODES.iter().enumerate() {
                for (j, yj) in GL_NODES.iter().enumerate() {
                    let w = GL_WEIGHTS[i] * GL_WEIGHTS[j];
                    sum += w * f(cx + 0.5 * hx * xi, cy + 0.5 * hy * yj);
                }
            }
        }
    }
    sum * 0.25 * hx * hy
}

/// A 2D histogram over [x0,x1)×[y0,y1) and the expected counts from a density on it.
pub struct Histogram {
    pub nx: usize,
    pub ny: usize,
    pub range: [f64; 4],
    pub observed: Vec<f64>,
    pub samples: usize,
}

impl Histogram {
    pub fn new(nx: usize, ny: usize, range: [f64; 4]) -> Self {
        Histogram {
            nx,
            ny,
            range,
            observed: vec![0.0; nx * ny],
            samples: 0,
        }
    }

    /// Counts every attempted sample; `None` (a rejected draw) adds to the total only,
    /// so the density must then integrate to less than 1.
    pub fn add(&mut self, point: Option<(f64, f64)>) {
        self.samples += 1;
        let Some((x, y)) = point else { return };
        let [x0, x1, y0, y1] = self.range;
        let i = (((x - x0) / (x1 - x0)) * self.nx as f64).floor();
        let j = (((y - y0) / (y1 - y0)) * self.ny as f64).floor();
        let i = (i.max(0.0) as usize).min(self.nx - 1);
        let j = (j.max(0.0) as usize).min(self.ny - 1);
        self.observed[j * self.nx + i] += 1.0;
    }

    /// Expected counts from `density` (per unit area of this histogram's domain) and its
    /// integral over the whole domain.
    pub fn expected(&self, density: &impl Fn(f64, f64) -> f64, panels: usize) -> (Vec<f64>, f64) {
        let [x0, x1, y0, y1] = self.range;
        let (hx, hy) = ((x1 - x0) / self.nx as f64, (y1 - y0) / self.ny as f64);
        let mut expected = vec![0.0; self.nx * self.ny];
        let mut total = 0.0;
        for j in 0..self.ny {
            for i in 0..self.nx {
                let (bx, by) = (x0 + i as f64 * hx, y0 + j as f64 * hy);
                let mass = integrate_2d(density, bx, bx + hx, by, by + hy, panels);
                total += mass;
                expected[j * self.nx + i] = mass * self.samples as f64;
            }
        }
        (expected, total)
    }

    pub fn test(&self, density: &impl Fn(f64, f64) -> f64, panels: usize) -> (Chi2, f64) {
        let (expected, total) = self.expected(density, panels);
        (chi2_test(&self.observed, &expected, self.samples), total)
    }
}

/// Spherical coordinates (θ ∈ [0,π], φ ∈ [0,2π)) around +z.
pub fn theta_phi(d: Vec3) -> (f64, f64) {
    let d = d.as_dvec3().normalize();
    let theta = d.z.clamp(-1.0, 1.0).acos();
    let mut phi = d.y.atan2(d.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    (theta, phi)
}

pub fn spherical(theta: f64, phi: f64) -> Vec3 {
    Vec3::new(
        (theta.sin() * phi.cos()) as f32,
        (theta.sin() * phi.sin()) as f32,
        theta.cos() as f32,
    )
}

/// χ² of `samples` directions (the i-th from `sample(i)`) against a solid-angle pdf,
/// binned over (θ, φ) around +z with 2×2 Gauss–Legendre panels per bin. Returns the
/// test and ∫ pdf dω over the sphere.
pub fn direction_chi2(
    theta_bins: usize,
    phi_bins: usize,
    samples: usize,
    mut sample: impl FnMut(usize) -> Option<Vec3>,
    pdf: impl Fn(Vec3) -> f64,
) -> (Chi2, f64) {
    let mut h = Histogram::new(theta_bins, phi_bins, [0.0, PI, 0.0, 2.0 * PI]);
    for i in 0..samples {
        h.add(sample(i).map(theta_phi));
    }
    h.test(
        &|theta: f64, phi: f64| pdf(spherical(theta, phi)) * theta.sin(),
        2,
    )
}
