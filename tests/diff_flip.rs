//! LDR-FLIP against NVIDIA's implementation: the `flip-evaluator` package's error maps and
//! means for four 48x40 pairs, made by tests/data/diff/flip/make_flip_refs.py and stored.

use std::path::{Path, PathBuf};

use limn::diff::{flip_error_map, DEFAULT_PPD};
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
