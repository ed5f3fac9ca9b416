//! LDR-FLIP against NVIDIA's implementation: the `flip-evaluator` package's error maps and
//! means for four 48x40 LDR pairs and two HDR pairs, made by
//! tests/data/diff/flip/make_flip_refs.py and stored.

use std::path::{Path, PathBuf};

use limn::diff::{flip_error_map, hdr_flip_error_map, DEFAULT_PPD};
use limn::image::read_image;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/diff/flip")
        .join(name)
}

fn reference_summary() -> serde_json::Value {
    let text = std::fs::read_to_string(data("flip_reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Per-pixel tolerance. Both sides work in float32 with the same separable filters, so the
/// remaining differences are float rounding in pow/exp and summation order (the largest
/// measured is 5.2e-6, on ramp_noise; print with --nocapture). 5e-5 is ten times that.
const PIXEL_TOLERANCE: f32 = 5e-5;
/// HDR-FLIP, pixels whose FLIP is below 1e-3: see the comment in the HDR test.
const TINY_FLIP_TOLERANCE: f32 = 1e-3;
/// Mean tolerance: the largest measured mean difference is 5e-7; ten times that.
const MEAN_TOLERANCE: f64 = 5e-6;

#[test]
fn ldr_flip_matches_nvidia_flip_evaluator() {
    let summary = reference_summary();
    let pairs = summary["pairs"].as_object().unwrap();
    assert_eq!(pairs.len(), 4);
    for (name, expected) in pairs {
        let reference = read_image(&data(&format!("{name}_ref.png")), None, false).unwrap();
        let test = read_image(&data(&format!("{name}_test.png")), None, false).unwrap();
        let expected_map = read_image(&data(&format!("{name}_flip.pfm")), None, false).unwrap();
        assert!((expected["ppd"].as_f64().unwrap() - DEFAULT_PPD as f64).abs() < 1e-4);

        let map = flip_error_map(&reference, &test, DEFAULT_PPD);
        assert_eq!(map.len(), expected_map.pixels.len());
        let mut worst = (0.0f32, 0usize);
        for (i, (got, want)) in map.iter().zip(&expected_map.pixels).enumerate() {
            let d = (got - want[0]).abs();
            if d > worst.0 {
                worst = (d, i);
            }
        }
        let mean = map.iter().map(|&v| v as f64).sum::<f64>() / map.len() as f64;
        let want_mean = expected["mean"].as_f64().unwrap();
        println!(
            "{name}: mean {mean:.7} vs {want_mean:.7}, worst pixel diff {:.2e} at {}",
            worst.0, worst.1
        );
        assert!(
            worst.0 <= PIXEL_TOLERANCE,
            "{name}: pixel {} differs by {}",
            worst.1,
            worst.0
        );
        assert!(
            (mean - want_mean).abs() <= MEAN_TOLERANCE,
            "{name}: mean {mean} vs {want_mean}"
        );
    }
}

#[test]
fn hdr_flip_matches_nvidia_flip_evaluator() {
    let summary = reference_summary();
    let pairs = summary["hdr_pairs"].as_object().unwrap();
    assert_eq!(pairs.len(), 2);
    for (name, expected) in pairs {
        let reference = read_image(&data(&format!("{name}_ref.pfm")), None, false).unwrap();
        let test = read_image(&data(&format!("{name}_test.pfm")), None, false).unwrap();
        let expected_map = read_image(&data(&format!("{name}_flip.pfm")), None, false).unwrap();
        let (map, exposures) = hdr_flip_error_map(&reference, &test, DEFAULT_PPD);
        let start = expected["start_exposure"].as_f64().unwrap() as f32;
        let stop = expected["stop_exposure"].as_f64().unwrap() as f32;
        assert!(
            (exposures.start - start).abs() < 1e-5,
            "{name}: {exposures:?}"
        );
        assert!(
            (exposures.stop - stop).abs() < 1e-5,
            "{name}: {exposures:?}"
        );
        assert_eq!(
            exposures.count as u64,
            expected["exposures"].as_u64().unwrap()
        );
        let worst = map
            .iter()
            .zip(&expected_map.pixels)
            .map(|(g, w)| (g - w[0]).abs())
            .fold(0.0f32, f32::max);
        let mean = map.iter().map(|&v| v as f64).sum::<f64>() / map.len() as f64;
        let want_mean = expected["mean"].as_f64().unwrap();
        // Where FLIP is tiny the colour error is a filter tail of order 1e-6 that
        // x^(1-f) amplifies (slope ~x^-f): float rounding there moves FLIP by up to 1.1e-4
        // (measured, hdr_room_fireflies). Visible errors are many orders larger; pixels with
        // FLIP >= 1e-3 keep the LDR tolerance.
        let worst_visible = map
            .iter()
            .zip(&expected_map.pixels)
            .filter(|(_, w)| w[0] >= 1e-3)
            .map(|(g, w)| (g - w[0]).abs())
            .fold(0.0f32, f32::max);
        println!(
            "{name}: mean {mean:.7} vs {want_mean:.7}, worst pixel diff {worst:.2e}, \
             worst where FLIP >= 1e-3 {worst_visible:.2e}"
        );
        assert!(
            worst_visible <= PIXEL_TOLERANCE,
            "{name}: a pixel differs by {worst_visible}"
        );
        assert!(
            worst <= TINY_FLIP_TOLERANCE,
            "{name}: worst pixel differs by {worst}"
        );
        assert!(
            (mean - want_mean).abs() <= MEAN_TOLERANCE,
            "{name}: mean {mean} vs {want_mean}"
        );
    }
}
