//! Pearson χ² tests of every sampling routine against its own pdf, after pbrt-v4's
//! `bsdfs_test.cpp`: histogram the samples, integrate the pdf over each bin numerically
//! for the expected counts, pool bins with small expectations, and reject at a Šidák-
//! corrected significance of 1% over all the tests in this file. The pdf integrals over
//! the whole domain are checked to be 1 on the way.
//!
//! Random numbers come from the `Independent` sampler, because the χ² statistic assumes
//! independent samples (stratified ones would fit too well to mean anything).

use glam::{Quat, Vec2, Vec3};
use limn::light::distribution::{Distribution1D, Distribution2D};
use limn::light::envmap::EnvironmentMap;
use limn::render::sampler::{PixelSampler, SamplerKind};
use limn::render::sampling::*;
use std::f64::consts::PI;

#[path = "sampling_support/chi2.rs"]
mod chi2;
use chi2::*;

/// Number of χ² tests of correct samplers in this file, for the Šidák correction.
const CHI2_TESTS: u32 = 12;
const SIGNIFICANCE: f64 = 0.01;

fn sidak_threshold() -> f64 {
    chi2::sidak_threshold(SIGNIFICANCE, CHI2_TESTS)
}

fn uniform_2d(seed: u64, i: usize) -> Vec2 {
    PixelSampler::new(SamplerKind::Independent, seed, (17, 5), i as u32).get_2d()
}

const THETA_BINS: usize = 40;
const PHI_BINS: usize = 80;
const SAMPLES: usize = 400_000;

/// χ² of a direction sampler against a solid-angle pdf, binned over (θ, φ).
fn direction_test(
    seed: u64,
    sample: impl Fn(Vec2) -> Vec3,
    pdf: impl Fn(Vec3) -> f64,
) -> (Chi2, f64) {
    direction_chi2(
        THETA_BINS,
        PHI_BINS,
        SAMPLES,
        |i| Some(sample(uniform_2d(seed, i))),
        pdf,
    )
}

fn assert_accepted(name: &str, (chi2, total): (Chi2, f64)) {
    let alpha = sidak_threshold();
    eprintln!(
        "{name}: χ² = {:.1}, {} dof, p = {:.3}, ∫pdf = {total:.6}",
        chi2.statistic, chi2.dof, chi2.p_value
    );
    assert!(
        chi2.p_value >= alpha,
        "{name}: rejected, χ² = {:.1} with {} dof, p = {:.3e} < {alpha:.3e}",
        chi2.statistic,
        chi2.dof,
        chi2.p_value
    );
    assert!(
        (total - 1.0).abs() < 2e-3,
        "{name}: pdf integrates to {total}"
    );
}

// ---------------------------------------------------------------------------------------
// The χ² machinery itself
// ---------------------------------------------------------------------------------------

#[test]
fn chi2_survival_matches_closed_forms_and_tables() {
    // ln Γ at integers and at ½.
    assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
    assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-12);
    assert!((ln_gamma(0.1) - 9.513_507_698_668_732f64.ln()).abs() < 1e-10);
    // Two degrees of freedom: P(X ≥ x) = e^{−x/2}.
    for x in [0.1, 1.0, 5.0, 30.0, 100.0] {
        assert!(
            (chi2_survival(x, 2) - (-x / 2.0f64).exp()).abs() < 1e-12,
            "x = {x}"
        );
    }
    // Four: e^{−x/2}(1 + x/2).
    for x in [0.5, 3.0, 12.0, 40.0] {
        let q = (-x / 2.0f64).exp() * (1.0 + x / 2.0);
        assert!((chi2_survival(x, 4) - q).abs() < 1e-12, "x = {x}");
    }
    // Table critical values: χ²₀.₉₅(10) = 18.307, χ²₀.₉₉(1) = 6.635, χ²₀.₉₉(100) = 135.807.
    assert!((chi2_survival(18.307, 10) - 0.05).abs() < 1e-4);
    assert!((chi2_survival(6.635, 1) - 0.01).abs() < 1e-4);
    assert!((chi2_survival(135.807, 100) - 0.01).abs() < 1e-4);
}

// ---------------------------------------------------------------------------------------
// Correct samplers are accepted
// ---------------------------------------------------------------------------------------

#[test]
fn chi2_cosine_hemisphere() {
    let r = direction_test(1, cosine_hemisphere, |d| cosine_hemisphere_pdf(d.z) as f64);
    assert_accepted("cosine hemisphere", r);
}

#[test]
fn chi2_uniform_sphere() {
    let r = direction_test(2, uniform_sphere, |_| uniform_sphere_pdf() as f64);
    assert_accepted("uniform sphere", r);
}

#[test]
fn chi2_uniform_hemisphere() {
    let r = direction_test(3, uniform_hemisphere, |d| {
        if d.z >= 0.0 {
            uniform_hemisphere_pdf() as f64
        } else {
            0.0
        }
    });
    assert_accepted("uniform hemisphere", r);
}

#[test]
fn chi2_uniform_cone() {
    // θmax on a bin edge (12 of 40 bins), so the pdf is smooth inside every bin.
    let theta_max = 12.0 * PI / THETA_BINS as f64;
    let cos_max = theta_max.cos() as f32;
    let r = direction_test(
        4,
        |u| uniform_cone(u, cos_max),
        |d| {
            let theta = (d.z as f64).clamp(-1.0, 1.0).acos();
            if theta <= theta_max {
                uniform_cone_pdf(cos_max) as f64
            } else {
                0.0
            }
        },
    );
    assert_accepted("uniform cone", r);
}

/// A triangle in "Duffy" coordinates (s, t) ∈ [0,1]²: b1 = s(1−t), b2 = st, so a bin
/// is a smooth patch of the triangle and dA = 2·area·s ds dt.
struct TriangleChart {
    tri: [Vec3; 3],
}

impl TriangleChart {
    fn point(&self, s: f64, t: f64) -> Vec3 {
        let [a, b, c] = self.tri.map(|v| v.as_dvec3());
        (a + s * (1.0 - t) * (b - a) + s * t * (c - a)).as_vec3()
    }

    fn chart(&self, bary: [f32; 3]) -> (f64, f64) {
        let (b1, b2) = (bary[1] as f64, bary[2] as f64);
        let s = b1 + b2;
        (s, if s > 0.0 { b2 / s } else { 0.5 })
    }

    fn area(&self) -> f64 {
        triangle_area(self.tri) as f64
    }
}

const TRIANGLE: [Vec3; 3] = [
    Vec3::new(-1.0, -0.5, 0.1),
    Vec3::new(1.5, -0.2, 0.3),
    Vec3::new(0.1, 1.2, -0.2),
];

#[test]
fn chi2_uniform_triangle_by_area() {
    let chart = TriangleChart { tri: TRIANGLE };
    let mut h = Histogram::new(30, 30, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        h.add(Some(chart.chart(uniform_triangle(uniform_2d(5, i)))));
    }
    let pdf_a = uniform_triangle_pdf(triangle_area(TRIANGLE)) as f64;
    let jacobian = 2.0 * chart.area();
    let r = h.test(&|s: f64, _t: f64| pdf_a * jacobian * s, 1);
    assert_accepted("uniform triangle", r);
}

/// Arvo's sampler is uniform in solid angle; mapped onto the triangle its area density
/// is p_ω cos θ_light / d², smooth over the triangle, so the test bins in the chart.
/// The integral of that density being 1 checks the pdf 1/Ω against quadrature.
#[test]
fn chi2_spherical_triangle() {
    let chart = TriangleChart { tri: TRIANGLE };
    let normal = (TRIANGLE[1] - TRIANGLE[0])
        .cross(TRIANGLE[2] - TRIANGLE[0])
        .normalize();
    // Close to the triangle and off-centre, so the density varies by a factor of ~10.
    let p = Vec3::new(0.9, -0.1, 0.55);
    let mut h = Histogram::new(30, 30, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        let s =
            sample_spherical_triangle(TRIANGLE, p, uniform_2d(6, i)).expect("large solid angle");
        h.add(Some(chart.chart(s.barycentrics)));
    }
    let pdf_w = spherical_triangle_pdf(TRIANGLE, p) as f64;
    let jacobian = 2.0 * chart.area();
    let r = h.test(
        &|s: f64, t: f64| {
            let x = chart.point(s, t);
            let to_p = (p - x).as_dvec3();
            let d2 = to_p.length_squared();
            let cos_light = normal.as_dvec3().dot(to_p).abs() / d2.sqrt();
            pdf_w * cos_light / d2 * jacobian * s
        },
        2,
    );
    assert_accepted("spherical triangle", r);
}

/// The same check from a point hovering just above the triangle's interior, where it
/// covers nearly a hemisphere and Arvo's construction is most stressed.
#[test]
fn chi2_spherical_triangle_close_up() {
    let chart = TriangleChart { tri: TRIANGLE };
    let normal = (TRIANGLE[1] - TRIANGLE[0])
        .cross(TRIANGLE[2] - TRIANGLE[0])
        .normalize();
    let centroid = (TRIANGLE[0] + TRIANGLE[1] + TRIANGLE[2]) / 3.0;
    let p = centroid + 0.05 * normal;
    let mut h = Histogram::new(30, 30, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        let s =
            sample_spherical_triangle(TRIANGLE, p, uniform_2d(15, i)).expect("large solid angle");
        h.add(Some(chart.chart(s.barycentrics)));
    }
    let pdf_w = spherical_triangle_pdf(TRIANGLE, p) as f64;
    assert!(pdf_w < 1.0 / 5.0, "solid angle {}", 1.0 / pdf_w);
    let jacobian = 2.0 * chart.area();
    let r = h.test(
        &|s: f64, t: f64| {
            let to_p = (p - chart.point(s, t)).as_dvec3();
            let d2 = to_p.length_squared();
            let cos_light = normal.as_dvec3().dot(to_p).abs() / d2.sqrt();
            pdf_w * cos_light / d2 * jacobian * s
        },
        3,
    );
    assert_accepted("spherical triangle close up", r);
}

/// Discrete sampling of a 1D distribution (the light-selection use): counts against
/// the pmf, and the pmf against the normalized weights.
#[test]
fn chi2_distribution_1d_discrete() {
    let weights: Vec<f32> = (0..40)
        .map(|i| {
            if i % 7 == 3 {
                0.0
            } else {
                ((i as f32) * 0.37).sin().abs() + 0.01 * i as f32
            }
        })
        .collect();
    let d = Distribution1D::new(&weights);
    let mut observed = vec![0.0; weights.len()];
    for i in 0..SAMPLES {
        let s = d.sample_discrete(uniform_2d(16, i).x);
        assert!(s.pmf > 0.0);
        observed[s.index] += 1.0;
    }
    let expected: Vec<f64> = (0..weights.len())
        .map(|i| d.pmf(i) as f64 * SAMPLES as f64)
        .collect();
    let total: f64 = expected.iter().sum::<f64>() / SAMPLES as f64;
    assert_accepted(
        "distribution 1D discrete",
        (chi2_test(&observed, &expected, SAMPLES), total),
    );
    let sum: f32 = weights.iter().sum();
    for (i, &w) in weights.iter().enumerate() {
        assert!((d.pmf(i) - w / sum).abs() < 1e-6, "pmf {i}");
    }
}

/// The continuous 1D distribution, binned 4 per cell.
#[test]
fn chi2_distribution_1d_continuous() {
    let weights = [0.5f32, 0.0, 3.0, 0.25, 8.0, 0.0, 0.0, 1.0, 2.0];
    let d = Distribution1D::new(&weights);
    let n = weights.len();
    let mut h = Histogram::new(4 * n, 1, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        let s = d.sample_continuous(uniform_2d(17, i).x);
        assert_eq!(s.pdf, d.pdf(s.x));
        h.add(Some((s.x as f64, 0.5)));
    }
    assert_accepted(
        "distribution 1D continuous",
        h.test(&|x: f64, _| d.pdf(x as f32) as f64, 1),
    );
}

/// A grid function with zero rows, zero cells and a wide dynamic range; bins align with
/// its cells (3 bins per cell), so Gauss–Legendre integrates the density exactly.
fn test_grid() -> (Vec<f32>, usize, usize) {
    let (nu, nv) = (9, 7);
    let func = (0..nu * nv)
        .map(|k| {
            let (i, j) = (k % nu, k / nu);
            if j == 2 || (i + j) % 5 == 0 {
                0.0
            } else {
                (0.05 + (i * j) as f32).powf(1.5)
            }
        })
        .collect();
    (func, nu, nv)
}

#[test]
fn chi2_distribution_2d() {
    let (func, nu, nv) = test_grid();
    let d = Distribution2D::new(&func, nu, nv);
    let mut h = Histogram::new(3 * nu, 3 * nv, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        let s = d.sample_continuous(uniform_2d(7, i));
        h.add(Some((s.point.x as f64, s.point.y as f64)));
    }
    let r = h.test(
        &|u: f64, v: f64| d.pdf(Vec2::new(u as f32, v as f32)) as f64,
        1,
    );
    assert_accepted("distribution 2D", r);
    // And the pdf is the normalized function, independently of the CDF machinery.
    let mean = func.iter().map(|&f| f as f64).sum::<f64>() / func.len() as f64;
    for (k, &f) in func.iter().enumerate() {
        let p = Vec2::new(
            ((k % nu) as f32 + 0.5) / nu as f32,
            ((k / nu) as f32 + 0.5) / nv as f32,
        );
        assert!((d.pdf(p) as f64 - f as f64 / mean).abs() < 1e-4 * (1.0 + f as f64 / mean));
    }
}

/// A 64×32 lat-long map: a sun (a Gaussian spot peaking at 2000) on a sky gradient
/// with a black band, so the distribution has zero rows and four orders of magnitude.
fn synthetic_sky() -> (usize, usize, Vec<Vec3>) {
    let (w, h) = (64, 32);
    let sun = Vec2::new(0.7, 0.3);
    let texels = (0..w * h)
        .map(|k| {
            let (i, j) = (k % w, k / w);
            let uv = Vec2::new((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32);
            if (20..23).contains(&j) {
                return Vec3::ZERO; // a black band: zero-probability rows
            }
            let d = (uv - sun) * Vec2::new(64.0, 32.0);
            let spot = 2000.0 * (-0.5 * d.length_squared() / 1.5).exp();
            let sky = Vec3::new(0.2 + uv.x, 0.5, 1.0 - 0.8 * uv.y);
            sky + Vec3::new(1.0, 0.9, 0.7) * spot
        })
        .collect();
    (w, h, texels)
}

/// Light-frame direction of image coordinates, written from the documented convention
/// (not by calling the library), and its inverse.
fn convention_direction(u: f64, v: f64) -> Vec3 {
    let (theta, phi) = (PI * v, 2.0 * PI * u);
    Vec3::new(
        (-theta.sin() * phi.sin()) as f32,
        theta.cos() as f32,
        (theta.sin() * phi.cos()) as f32,
    )
}

fn convention_uv(d: Vec3) -> (f64, f64) {
    let d = d.as_dvec3().normalize();
    let mut u = (-d.x).atan2(d.z) / (2.0 * PI);
    if u < 0.0 {
        u += 1.0;
    }
    (u, d.y.clamp(-1.0, 1.0).acos() / PI)
}

/// Bins in the light frame's (u, v), one bin per texel, so the density per unit (u, v),
/// p(ω)·2π² sin θ, is constant inside each bin.
fn envmap_test(world_from_light: Quat, seed: u64) -> (Chi2, f64) {
    let (w, hgt, texels) = synthetic_sky();
    let map =
        EnvironmentMap::from_texels(w, hgt, texels, Vec3::splat(1.5), world_from_light).unwrap();
    let light_from_world = world_from_light.inverse();
    let mut h = Histogram::new(w, hgt, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        let s = map.sample_li(uniform_2d(seed, i));
        if s.pdf == 0.0 {
            // Only an exact pole (u.y = 0, probability 2⁻²⁴) has no density; L/p → 0 there.
            assert!(
                (light_from_world * s.direction).y.abs() > 0.999_999,
                "{i}: {s:?}"
            );
            h.add(None);
            continue;
        }
        assert!(s.radiance.max_element() > 0.0, "{i}: {s:?}");
        h.add(Some(convention_uv(light_from_world * s.direction)));
    }
    h.test(
        &|u: f64, v: f64| {
            let d = world_from_light * convention_direction(u, v);
            map.pdf(d) as f64 * 2.0 * PI * PI * (PI * v).sin()
        },
        1,
    )
}

#[test]
fn chi2_environment_map() {
    assert_accepted("environment map", envmap_test(Quat::IDENTITY, 8));
}

#[test]
fn chi2_environment_map_rotated() {
    let rotation = Quat::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), 1.1);
    assert_accepted("rotated environment map", envmap_test(rotation, 9));
}

// ---------------------------------------------------------------------------------------
// Wrong pdfs are rejected: the test can fail.
// ---------------------------------------------------------------------------------------

fn assert_rejected(name: &str, (chi2, _): (Chi2, f64)) {
    eprintln!(
        "{name}: χ² = {:.1}, {} dof, p = {:.3e}",
        chi2.statistic, chi2.dof, chi2.p_value
    );
    assert!(
        chi2.p_value < sidak_threshold(),
        "{name}: a wrong pdf was accepted (χ² = {:.1}, {} dof, p = {:.3e})",
        chi2.statistic,
        chi2.dof,
        chi2.p_value
    );
}

#[test]
fn chi2_rejects_uniform_samples_against_cosine_pdf() {
    let r = direction_test(10, uniform_hemisphere, |d| {
        cosine_hemisphere_pdf(d.z) as f64
    });
    assert_rejected("uniform hemisphere vs cosine pdf", r);
}

/// The classic mistake: θ uniform in [0, π] instead of cos θ uniform in [−1, 1].
#[test]
fn chi2_rejects_naive_sphere_sampling() {
    let naive = |u: Vec2| spherical(PI * u.x as f64, 2.0 * PI * u.y as f64);
    let r = direction_test(11, naive, |_| uniform_sphere_pdf() as f64);
    assert_rejected("θ-uniform sphere", r);
}

/// A subtle one: a cosine lobe whose pdf claims cos^1.1 (normalized, (n+1)/2π cosⁿ).
#[test]
fn chi2_rejects_slightly_wrong_exponent() {
    let n = 1.1f64;
    let r = direction_test(12, cosine_hemisphere, |d| {
        if d.z > 0.0 {
            (n + 1.0) / (2.0 * PI) * (d.z as f64).powf(n)
        } else {
            0.0
        }
    });
    assert_rejected("cos^1.1 pdf for cosine samples", r);
}

/// Mixing up measures: Arvo's solid-angle-uniform samples against the area-uniform pdf.
#[test]
fn chi2_rejects_area_pdf_for_solid_angle_samples() {
    let chart = TriangleChart { tri: TRIANGLE };
    let p = Vec3::new(0.9, -0.1, 0.55);
    let mut h = Histogram::new(30, 30, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES {
        let s =
            sample_spherical_triangle(TRIANGLE, p, uniform_2d(14, i)).expect("large solid angle");
        h.add(Some(chart.chart(s.barycentrics)));
    }
    assert_rejected(
        "area pdf for spherical samples",
        h.test(&|s: f64, _t: f64| 2.0 * s, 1),
    );
}

/// An off-by-one cell in the 2D distribution's pdf (the row below's conditional).
#[test]
fn chi2_rejects_shifted_distribution_pdf() {
    let (func, nu, nv) = test_grid();
    let d = Distribution2D::new(&func, nu, nv);
    let mut h = Histogram::new(nu, nv, [0.0, 1.0, 0.0, 1.0]);
    for i in 0..SAMPLES / 4 {
        let s = d.sample_continuous(uniform_2d(13, i));
        h.add(Some((s.point.x as f64, s.point.y as f64)));
    }
    let shifted =
        |u: f64, v: f64| d.pdf(Vec2::new(((u + 1.0 / nu as f64) % 1.0) as f32, v as f32)) as f64;
    assert_rejected("shifted distribution pdf", h.test(&shifted, 1));
}
