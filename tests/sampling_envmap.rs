//! Environment light: EXR loading and its errors, the documented direction convention
//! under rotation, pdf ∝ luminance, and unbiased importance-sampled estimates.

use glam::{Quat, Vec2, Vec3};
use limn::light::envmap::{luminance, Environment, EnvironmentMap};
use limn::render::sampler::{PixelSampler, SamplerKind};
use limn::Error;
use std::f32::consts::PI;

/// Light-frame direction of image coordinates, straight from the documented formulas.
fn documented_direction(uv: Vec2) -> Vec3 {
    let (theta, phi) = (PI * uv.y, 2.0 * PI * uv.x);
    Vec3::new(
        -theta.sin() * phi.sin(),
        theta.cos(),
        theta.sin() * phi.cos(),
    )
}

fn texel_centre(i: usize, j: usize, w: usize, h: usize) -> Vec2 {
    Vec2::new((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32)
}

/// A small map whose every texel is distinct, so a lookup names its texel.
fn labelled(w: usize, h: usize) -> Vec<Vec3> {
    (0..w * h)
        .map(|k| Vec3::new((k % w) as f32 + 1.0, (k / w) as f32 + 1.0, 0.25))
        .collect()
}

#[test]
fn exr_round_trip_keeps_orientation_and_scale() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sky.exr");
    let (w, h) = (8, 4);
    let texels = labelled(w, h);
    exr::prelude::write_rgb_file(&path, w, h, |x, y| {
        let t = texels[y * w + x];
        (t.x, t.y, t.z)
    })
    .unwrap();
    let scale = Vec3::new(2.0, 0.5, 1.0);
    let map = EnvironmentMap::from_exr(&path, scale, Quat::IDENTITY).unwrap();
    assert_eq!(map.resolution(), (w, h));
    for j in 0..h {
        for i in 0..w {
            let d = documented_direction(texel_centre(i, j, w, h));
            assert_eq!(
                map.radiance(d),
                texels[j * w + i] * scale,
                "texel ({i}, {j})"
            );
        }
    }
    // Row 0 is the top of the image and of the sky.
    assert_eq!(map.radiance(Vec3::new(0.0, 1.0, 1e-3).normalize()).y, 0.5);
}

#[test]
fn missing_exr_is_an_io_error_naming_the_path() {
    let path = std::path::Path::new("/nonexistent/dir/sky.exr");
    let err = EnvironmentMap::from_exr(path, Vec3::ONE, Quat::IDENTITY).unwrap_err();
    assert!(matches!(err, Error::Io { .. }), "{err:?}");
    assert!(
        err.to_string().contains("/nonexistent/dir/sky.exr"),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
}

#[test]
fn garbage_exr_is_an_image_error_naming_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("not-an.exr");
    std::fs::write(&path, b"P6\n2 2\n255\n............").unwrap();
    let err = EnvironmentMap::from_exr(&path, Vec3::ONE, Quat::IDENTITY).unwrap_err();
    assert!(matches!(err, Error::Image { .. }), "{err:?}");
    assert!(err.to_string().contains("not-an.exr"), "{err}");
}

#[test]
fn nan_texel_in_exr_is_an_error_naming_texel_and_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nan.exr");
    exr::prelude::write_rgb_file(&path, 4, 2, |x, y| {
        let v = if (x, y) == (3, 1) { f32::NAN } else { 1.0 };
        (v, 1.0f32, 1.0f32)
    })
    .unwrap();
    let err = EnvironmentMap::from_exr(&path, Vec3::ONE, Quat::IDENTITY).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("nan.exr") && msg.contains("texel (3, 1)"),
        "{msg}"
    );
}

/// The rotation maps light directions to world directions: the texel seen along the
/// light-frame direction d is seen in the world along R·d.
#[test]
fn rotation_moves_the_sky_as_documented() {
    let (w, h) = (16, 8);
    let texels = labelled(w, h);
    // A quarter turn about +Y takes light −Z (the image centre) to world −X.
    let rotation = Quat::from_rotation_y(PI / 2.0);
    assert!((rotation * -Vec3::Z - -Vec3::X).length() < 1e-6);
    let map = EnvironmentMap::from_texels(w, h, texels.clone(), Vec3::ONE, rotation).unwrap();
    let centre = texels[(h / 2) * w + w / 2];
    assert_eq!(
        map.radiance(Vec3::new(-1.0, -0.01, 0.0).normalize()),
        centre
    );
    let general = Quat::from_axis_angle(Vec3::new(0.3, -1.0, 0.6).normalize(), 2.2);
    let map = EnvironmentMap::from_texels(w, h, texels.clone(), Vec3::ONE, general).unwrap();
    for j in 0..h {
        for i in 0..w {
            let d = general * documented_direction(texel_centre(i, j, w, h));
            assert_eq!(map.radiance(d), texels[j * w + i], "texel ({i}, {j})");
        }
    }
}

fn sky() -> EnvironmentMap {
    let (w, h) = (48, 24);
    let texels = (0..w * h)
        .map(|k| {
            let uv = texel_centre(k % w, k / w, w, h);
            let d = (uv - Vec2::new(0.3, 0.35)) * Vec2::new(48.0, 24.0);
            let sun = 500.0 * (-d.length_squared() / 2.0).exp();
            Vec3::new(0.3 + uv.x, 0.6, 1.2 - uv.y) + Vec3::new(1.0, 0.95, 0.8) * sun
        })
        .collect();
    let rotation = Quat::from_axis_angle(Vec3::new(1.0, 0.2, 0.4).normalize(), 0.7);
    EnvironmentMap::from_texels(w, h, texels, Vec3::splat(0.8), rotation).unwrap()
}

/// p(ω)·2π² sin θ at a texel centre is luminance·sin θ_texel over its mean: the pdf is
/// the normalized luminance, checked without the sampling code.
#[test]
fn pdf_is_normalized_luminance() {
    let map = sky();
    let (w, h) = map.resolution();
    let r = map.world_from_light();
    let weight = |i: usize, j: usize| {
        let uv = texel_centre(i, j, w, h);
        luminance(map.radiance(r * documented_direction(uv))) * (PI * uv.y).sin()
    };
    let mean: f32 = (0..w * h).map(|k| weight(k % w, k / w)).sum::<f32>() / (w * h) as f32;
    for (i, j) in [(0, 0), (14, 8), (40, 23), (7, 12)] {
        let uv = texel_centre(i, j, w, h);
        let p_uv = map.pdf(r * documented_direction(uv)) * 2.0 * PI * PI * (PI * uv.y).sin();
        let expected = weight(i, j) / mean;
        assert!(
            (p_uv / expected - 1.0).abs() < 1e-3,
            "texel ({i}, {j}): {p_uv} vs {expected}"
        );
    }
}

#[test]
fn sample_pdf_matches_pdf_function() {
    let map = sky();
    for i in 0..2000 {
        let u = PixelSampler::new(SamplerKind::Independent, 5, (0, 0), i).get_2d();
        let s = map.sample_li(u);
        assert!((s.direction.length() - 1.0).abs() < 1e-5);
        let p = map.pdf(s.direction);
        assert!((p / s.pdf - 1.0).abs() < 1e-3, "{u}: {p} vs {}", s.pdf);
        assert!((map.radiance(s.direction) - s.radiance).length() <= 1e-4 * s.radiance.length());
    }
}

/// Mean and standard error of the estimator f(ω)·L(ω)/p(ω) over n Sobol samples.
fn estimate(env: &Environment, n: u32, f: impl Fn(Vec3) -> f32) -> (f64, f64) {
    let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
    for i in 0..n {
        let u = PixelSampler::new(SamplerKind::Sobol, 77, (2, 3), i).get_2d();
        let s = env.sample_li(u);
        let x = if s.pdf > 0.0 {
            (f(s.direction) * luminance(s.radiance) / s.pdf) as f64
        } else {
            0.0
        };
        sum += x;
        sum_sq += x * x;
    }
    let mean = sum / n as f64;
    let var = (sum_sq / n as f64 - mean * mean).max(0.0);
    (mean, (var / n as f64).sqrt())
}

/// Reference ∫ f L dω by midpoint quadrature over (θ, φ) of the world sphere, 8× finer
/// than the texels.
fn quadrature(env: &Environment, f: impl Fn(Vec3) -> f32) -> f64 {
    let (nt, np) = (384, 768);
    let mut sum = 0.0f64;
    for a in 0..nt {
        let theta = PI * (a as f32 + 0.5) / nt as f32;
        for b in 0..np {
            let phi = 2.0 * PI * (b as f32 + 0.5) / np as f32;
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            sum += (f(d) * luminance(env.radiance(d)) * theta.sin()) as f64;
        }
    }
    sum * (PI as f64 / nt as f64) * (2.0 * PI as f64 / np as f64)
}

#[test]
fn importance_sampled_estimates_are_unbiased() {
    type Integrand = Box<dyn Fn(Vec3) -> f32>;
    let env = Environment::Map(Box::new(sky()));
    let normal = Vec3::new(0.2, 0.9, -0.3).normalize();
    let cosine = move |d: Vec3| d.dot(normal).max(0.0);
    let tests: [(&str, Integrand); 2] = [("∫L", Box::new(|_| 1.0)), ("∫L cos", Box::new(cosine))];
    for (name, f) in tests {
        let (mean, se) = estimate(&env, 1 << 16, &f);
        let reference = quadrature(&env, &f);
        // Quadrature error of a texel-discontinuous integrand: ~1e-3 relative.
        let tol = 5.0 * se + 3e-3 * reference;
        eprintln!("{name}: estimate {mean:.4} ± {se:.4}, quadrature {reference:.4}");
        assert!(
            (mean - reference).abs() < tol,
            "{name}: {mean} vs {reference}"
        );
    }
    // Against the exact integral of the nearest-texel radiance, the estimate of ∫L must
    // agree to within its own standard error (no quadrature slack).
    let exact = 4.0 * PI as f64 * luminance(env.mean_radiance()) as f64;
    let (mean, se) = estimate(&env, 1 << 16, |_| 1.0);
    eprintln!("∫L exact {exact:.4}");
    assert!(
        (mean - exact).abs() < 5.0 * se + 1e-5 * exact,
        "{mean} ± {se} vs {exact}"
    );
}

#[test]
fn uniform_environment() {
    let l = Vec3::new(0.5, 1.0, 2.0);
    let env = Environment::Uniform { radiance: l };
    assert_eq!(env.mean_radiance(), l);
    for i in 0..256 {
        let u = PixelSampler::new(SamplerKind::Sobol, 1, (0, 0), i).get_2d();
        let s = env.sample_li(u);
        assert!((s.direction.length() - 1.0).abs() < 1e-5);
        assert_eq!(s.radiance, l);
        assert!((s.pdf - 1.0 / (4.0 * PI)).abs() < 1e-7);
        assert_eq!(env.pdf(s.direction), s.pdf);
        assert_eq!(env.radiance(s.direction), l);
    }
    // Cosine-weighted irradiance of a uniform sky: E = π L.
    let (e, se) = estimate(&env, 1 << 14, |d| d.y.max(0.0));
    let expected = PI as f64 * luminance(l) as f64;
    assert!((e - expected).abs() < 5.0 * se + 1e-3, "{e} vs {expected}");
}

/// A black map still samples valid directions (uniform distribution) that carry no light.
#[test]
fn black_map_is_harmless() {
    let map =
        EnvironmentMap::from_texels(8, 4, vec![Vec3::ZERO; 32], Vec3::ONE, Quat::IDENTITY).unwrap();
    let s = map.sample_li(Vec2::new(0.3, 0.6));
    assert!(s.pdf > 0.0 && s.pdf.is_finite());
    assert_eq!(s.radiance, Vec3::ZERO);
    assert_eq!(map.mean_radiance(), Vec3::ZERO);
}
