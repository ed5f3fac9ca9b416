//! Metrics against hand-computed values on tiny images, and against the numbers
//! OpenImageIO's idiff 2.4.7 printed for the same pair (`idiff -v a.pfm b.pfm`).

use limn::diff::{compute, max_channel_error};
use limn::image::RgbImage;

fn img(w: u32, h: u32, pixels: Vec<[f32; 3]>) -> RgbImage {
    RgbImage::from_pixels(w, h, pixels).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

#[test]
fn two_pixel_hand_computed() {
    // Differences (test − ref): pixel 0 = (+0.25, 0, 0), pixel 1 = (0, 0, +0.125).
    let reference = img(2, 1, vec![[0.5, 0.5, 0.5], [0.0, 0.0, 0.0]]);
    let test = img(2, 1, vec![[0.75, 0.5, 0.5], [0.0, 0.0, 0.125]]);
    let m = compute(&reference, &test, 0.2);
    assert_eq!((m.width, m.height), (2, 1));
    assert!(close(m.mae, (0.25 + 0.125) / 6.0, 1e-12));
    let mse: f64 = (0.0625 + 0.015625) / 6.0;
    assert!(close(m.rmse, mse.sqrt(), 1e-12));
    assert!(close(m.psnr.unwrap(), -10.0 * mse.log10(), 1e-12));
    // Relative: 0.0625 / (0.25 + 0.01) and 0.015625 / (0 + 0.01), over 6 values.
    assert!(close(
        m.rel_mse,
        (0.0625 / 0.26 + 0.015625 / 0.01) / 6.0,
        1e-12
    ));
    assert_eq!(m.max_abs, 0.25);
    assert_eq!(m.max_abs_at, [0, 0, 0]);
    // Pixel 0 (0.25) is over 0.2, pixel 1 (0.125) is not.
    assert_eq!(m.over_threshold_percent, 50.0);
    assert_eq!(m.nonfinite_pixels, 0);
    assert!(m.flip_mean > 0.0 && m.flip_mean <= 1.0);
    assert_eq!(max_channel_error(&reference, &test), vec![0.25, 0.125]);
}

#[test]
fn identical_images() {
    let a = img(3, 2, (0..6).map(|i| [i as f32, 0.5, -1.0]).collect());
    let m = compute(&a, &a, 1e-6);
    assert_eq!(
        (m.mae, m.rmse, m.rel_mse, m.max_abs, m.flip_mean),
        (0.0, 0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(m.psnr, None);
    assert_eq!(m.over_threshold_percent, 0.0);
    // JSON: psnr is null, all documented keys are present.
    let j = serde_json::to_value(&m).unwrap();
    assert!(j["psnr"].is_null());
    for key in [
        "mae",
        "rmse",
        "psnr",
        "rel_mse",
        "max_abs",
        "over_threshold_percent",
        "flip_mean",
        "width",
        "height",
    ] {
        assert!(j.get(key).is_some(), "{key}");
    }
}

#[test]
fn relative_mse_uses_the_reference_in_the_denominator() {
    let a = img(1, 1, vec![[1.0, 1.0, 1.0]]);
    let b = img(1, 1, vec![[2.0, 2.0, 2.0]]);
    let ab = compute(&a, &b, 0.0).rel_mse;
    let ba = compute(&b, &a, 0.0).rel_mse;
    assert!(close(ab, 1.0 / 1.01, 1e-12));
    assert!(close(ba, 1.0 / 4.01, 1e-12));
}

#[test]
fn nonfinite_values_are_counted_not_averaged() {
    let a = img(2, 1, vec![[0.0; 3], [0.5; 3]]);
    let b = img(2, 1, vec![[f32::NAN, 0.0, 0.0], [0.75, 0.5, 0.5]]);
    let m = compute(&a, &b, 0.1);
    assert_eq!(m.nonfinite_pixels, 1);
    assert!(close(m.mae, 0.25 / 3.0, 1e-12));
    assert_eq!(m.over_threshold_percent, 100.0);
    assert_eq!(max_channel_error(&a, &b)[0], f64::INFINITY);
    // A NaN is always a difference, even against a NaN (a regression test must not pass
    // a broken reference); equal infinities are not.
    let c = img(1, 1, vec![[f32::NAN, 0.0, 0.0]]);
    assert_eq!(compute(&c, &c, 0.0).nonfinite_pixels, 1);
    assert_eq!(max_channel_error(&c, &c), vec![f64::INFINITY]);
    let inf = img(1, 1, vec![[f32::INFINITY, 0.0, 0.0]]);
    assert_eq!(compute(&inf, &inf, 0.0).nonfinite_pixels, 0);
    assert_eq!(max_channel_error(&inf, &inf), vec![0.0]);
}

/// The pair measured with idiff: 10x10 grey 0.5, one pixel's red raised to 0.75.
fn idiff_pair() -> (RgbImage, RgbImage) {
    let a = img(10, 10, vec![[0.5; 3]; 100]);
    let mut b = a.clone();
    b.pixels[3] = [0.75, 0.5, 0.5];
    (a, b)
}

#[test]
fn matches_idiff_mean_rms_psnr() {
    // idiff -v a.pfm b.pfm: Mean error = 0.000833333, RMS error = 0.0144338,
    // Peak SNR = 36.8124, Max error = 0.25 @ (3, 0, R). idiff prints 6 significant digits.
    let (a, b) = idiff_pair();
    let m = compute(&a, &b, 1e-6);
    assert!(close(m.mae, 0.000833333, 1e-6));
    assert!(close(m.rmse, 0.0144338, 1e-5));
    assert!(close(m.psnr.unwrap(), 36.8124, 1e-5));
    assert_eq!((m.max_abs, m.max_abs_at), (0.25, [3, 0, 0]));
}
