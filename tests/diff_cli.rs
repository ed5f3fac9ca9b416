//! `limn diff` end to end through `cli::diff::run_with_output`: files on disk, exit codes,
//! the JSON report, heatmaps and the variance test.

use std::path::Path;

use clap::Parser;
use limn::cli::diff::{run_with_output, DiffArgs};
use limn::image::{read_image, write_exr, write_pfm, Aov, RgbImage};

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    diff: DiffArgs,
}

fn run(args: &[&str]) -> (i32, String) {
    let cli =
        Cli::try_parse_from(std::iter::once("limn-diff").chain(args.iter().copied())).unwrap();
    let mut out = Vec::new();
    let code = run_with_output(&cli.diff, &mut out).unwrap();
    (code, String::from_utf8(out).unwrap())
}

fn grey(w: u32, h: u32, v: f32) -> RgbImage {
    RgbImage::from_pixels(w, h, vec![[v; 3]; (w * h) as usize]).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn exit_codes_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, small) = (
        dir.path().join("a.pfm"),
        dir.path().join("b.pfm"),
        dir.path().join("s.pfm"),
    );
    write_pfm(&a, &grey(10, 10, 0.5)).unwrap();
    let mut img = grey(10, 10, 0.5);
    img.pixels[3] = [0.75, 0.5, 0.5];
    write_pfm(&b, &img).unwrap();
    write_pfm(&small, &grey(5, 10, 0.5)).unwrap();

    assert_eq!(run(&[s(&a), s(&a)]).0, 0);
    let (code, text) = run(&[s(&a), s(&b)]);
    assert_eq!(code, 2);
    assert!(text.contains("FAILURE") && text.contains("PSNR"), "{text}");
    assert_eq!(
        run(&["--fail", "0.1", "--failpercent", "1", s(&a), s(&b)]).0,
        1
    );
    assert_eq!(run(&["--fail", "0.3", "--warn", "0.3", s(&a), s(&b)]).0, 0);
    assert_eq!(run(&[s(&a), s(&small)]).0, 3);
    let missing = dir.path().join("missing.exr");
    assert_eq!(run(&[s(&a), s(&missing)]).0, 4);

    let (code, text) = run(&["--json", "--fail", "0.2", s(&a), s(&b)]);
    assert_eq!(code, 2);
    let j: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(text.trim().lines().count(), 1);
    assert_eq!(j["verdict"], "failure");
    assert_eq!(j["exit_code"], 2);
    assert_eq!(j["fail_pixels"], 1);
    assert_eq!(j["max_abs"], 0.25);
    assert_eq!(j["over_threshold_percent"], 1.0);
    assert_eq!(
        (j["width"].as_u64(), j["height"].as_u64()),
        (Some(10), Some(10))
    );
    for key in ["mae", "rmse", "psnr", "rel_mse", "flip_mean", "thresholds"] {
        assert!(!j[key].is_null(), "{key}");
    }
    let (_, text) = run(&["--json", s(&a), s(&small)]);
    let j: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(
        (j["verdict"].as_str(), j["test_size"][0].as_u64()),
        (Some("size_mismatch"), Some(5))
    );
    let (_, text) = run(&["--json", s(&a), s(&missing)]);
    let j: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert!(j["error"].as_str().unwrap().contains("missing.exr"));
}

#[test]
fn bad_options_are_usage_errors() {
    let cli = Cli::try_parse_from(["x", "--fail=-1", "a.pfm", "b.pfm"]).unwrap();
    let err = run_with_output(&cli.diff, &mut Vec::new()).unwrap_err();
    assert!(err.to_string().contains("--fail"));
    let cli = Cli::try_parse_from(["x", "--alpha", "1.5", "a.pfm", "b.pfm"]).unwrap();
    assert!(run_with_output(&cli.diff, &mut Vec::new()).is_err());
}

#[test]
fn heatmaps_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.pfm"), dir.path().join("b.pfm"));
    let ramp = |k: f32| {
        RgbImage::from_pixels(
            32,
            16,
            (0..512)
                .map(|i| [(i % 32) as f32 / 31.0 * k, 0.3, 0.6])
                .collect(),
        )
        .unwrap()
    };
    write_pfm(&a, &ramp(1.0)).unwrap();
    write_pfm(&b, &ramp(0.8)).unwrap();
    for metric in ["flip", "abs"] {
        let heat = dir.path().join(format!("heat-{metric}.png"));
        let (code, _) = run(&[
            "--heatmap",
            s(&heat),
            "--heatmap-metric",
            metric,
            s(&a),
            s(&b),
        ]);
        assert_eq!(code, 2);
        let img = read_image(&heat, None, true).unwrap();
        // 32 px wide -> zoomed 8x to 256, legend below the image.
        assert_eq!(img.width, 256);
        assert!(img.height > 128);
        // Column 0 has zero error: the map's bottom colour (black-ish magma, purple viridis).
        let left = img.get(0, 0);
        let right = img.get(255, 0);
        assert_ne!(left, right);
    }
    // An unwritable heatmap path is a file problem: exit 4.
    let bad = dir.path().join("no/such/dir/h.png");
    assert_eq!(run(&["--heatmap", s(&bad), s(&a), s(&b)]).0, 4);
}

#[test]
fn variance_test_from_exr_layers() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (16u32, 8u32);
    let n = (w * h) as usize;
    let var = |v: f32| Aov {
        name: "variance".into(),
        channels: vec!["R".into(), "G".into(), "B".into()],
        data: vec![v; n * 3],
    };
    // Deterministic "noise": ±1 standard deviation alternating, well inside any threshold.
    let noisy = |sd: f32, phase: usize| {
        RgbImage::from_pixels(
            w,
            h,
            (0..n)
                .map(|i| {
                    [0.5 + if (i + phase).is_multiple_of(2) {
                        sd
                    } else {
                        -sd
                    }; 3]
                })
                .collect(),
        )
        .unwrap()
    };
    let (reference, same, biased) = (
        dir.path().join("r.exr"),
        dir.path().join("s.exr"),
        dir.path().join("b.exr"),
    );
    write_exr(&reference, &noisy(0.01, 0), &[var(1e-4)]).unwrap();
    write_exr(&same, &noisy(0.01, 1), &[var(1e-4)]).unwrap();
    let mut off = noisy(0.01, 0);
    off.pixels[5] = [0.9, 0.5, 0.5];
    write_exr(&biased, &off, &[var(1e-4)]).unwrap();

    // Differences of 0.02 against a combined sd of 0.0141: |z| = 1.41, p = 0.157 each.
    let (code, text) = run(&["--variance-test", "--json", s(&reference), s(&same)]);
    assert_eq!(code, 0, "{text}");
    let j: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(j["variance_test"]["tests"], 3 * n as u64);
    assert_eq!(j["variance_test"]["passed"], true);
    assert!(j.get("fail_pixels").is_none());
    // With explicit thresholds they apply too.
    assert_eq!(
        run(&["--variance-test", "--fail", "0.01", s(&reference), s(&same)]).0,
        2
    );

    let (code, text) = run(&["--variance-test", s(&reference), s(&biased)]);
    assert_eq!(code, 2, "{text}");
    assert!(
        text.contains("DIFFERENT") && text.contains("(5, 0, R)"),
        "{text}"
    );
    // A file without the layer cannot be tested: exit 4.
    let plain = dir.path().join("p.exr");
    write_exr(&plain, &noisy(0.01, 1), &[]).unwrap();
    assert_eq!(run(&["--variance-test", s(&reference), s(&plain)]).0, 4);
}

#[test]
fn layers_and_raw() {
    let dir = tempfile::tempdir().unwrap();
    let albedo = |v: f32| Aov {
        name: "albedo".into(),
        channels: vec!["R".into(), "G".into(), "B".into()],
        data: vec![v; 12],
    };
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    write_exr(&a, &grey(2, 2, 0.1), &[albedo(0.5)]).unwrap();
    write_exr(&b, &grey(2, 2, 0.9), &[albedo(0.5)]).unwrap();
    assert_eq!(run(&[s(&a), s(&b)]).0, 2);
    assert_eq!(run(&["--layer", "albedo", s(&a), s(&b)]).0, 0);
    assert_eq!(run(&["--layer", "normal", s(&a), s(&b)]).0, 4);
}

#[test]
fn flip_mode_follows_the_reference_format() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.pfm"), dir.path().join("b.pfm"));
    let (pa, pb) = (dir.path().join("a.png"), dir.path().join("b.png"));
    let ramp = |k: f32| {
        RgbImage::from_pixels(16, 8, (0..128).map(|i| [i as f32 / 32.0 * k; 3]).collect()).unwrap()
    };
    write_pfm(&a, &ramp(1.0)).unwrap();
    write_pfm(&b, &ramp(1.2)).unwrap();
    let opts = limn::image::PngOptions::default();
    limn::image::write_png(&pa, &ramp(1.0), &opts).unwrap();
    limn::image::write_png(&pb, &ramp(1.2), &opts).unwrap();
    let report = |args: &[&str]| -> serde_json::Value {
        let (_, text) = run(args);
        serde_json::from_str(text.trim()).unwrap()
    };
    let hdr = report(&["--json", s(&a), s(&b)]);
    assert_eq!(hdr["flip_mode"], "hdr");
    assert!(hdr["flip_exposures"]["count"].as_u64().unwrap() >= 2);
    let ldr = report(&["--json", "--flip-mode", "ldr", s(&a), s(&b)]);
    assert_eq!(ldr["flip_mode"], "ldr");
    assert!(ldr["flip_exposures"].is_null());
    // Values up to 4: LDR-FLIP clamps them, HDR-FLIP sees the differences above 1.
    assert_ne!(hdr["flip_mean"], ldr["flip_mean"]);
    assert_eq!(report(&["--json", s(&pa), s(&pb)])["flip_mode"], "ldr");
}
