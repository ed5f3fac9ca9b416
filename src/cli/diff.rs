//! `limn diff A B`: compare a reference image A with a test image B.
//!
//! Prints metrics (MAE, RMSE, PSNR, relative MSE, max error, share over threshold,
//! LDR-FLIP) and a verdict; exits like OpenImageIO's `idiff`: 0 pass, 1 warning,
//! 2 failure, 3 different sizes, 4 a file could not be read or written. Optionally writes
//! an error heatmap and runs a per-pixel Welch Z-test on renders carrying variance layers.
//! docs/diff.md documents every option and how the verdict is reached.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::json;

use crate::diff::{
    self, flip_error_map, hdr_flip_error_map, judge_errors, max_channel_error, welch_z_test,
    Colormap, FlipMode, HeatmapOptions, Thresholds, Verdict, ZTestReport,
};
use crate::image::read_image;
use crate::{Error, Result};

/// Which per-pixel error the heatmap shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum HeatmapMetric {
    /// LDR-FLIP error in [0, 1].
    Flip,
    /// Largest absolute channel difference.
    Abs,
}

#[derive(clap::Args, Debug, Clone)]
pub struct DiffArgs {
    /// Reference image (.exr .png .pfm .ppm .tga).
    pub a: PathBuf,
    /// Test image, compared against the reference.
    pub b: PathBuf,
    /// EXR layer to compare in both files (e.g. `albedo`); default the beauty R,G,B.
    #[arg(long)]
    pub layer: Option<String>,
    /// Read PNG/PPM/TGA values as they are, without decoding sRGB to linear.
    #[arg(long)]
    pub raw: bool,
    /// Print one JSON object instead of the human-readable summary.
    #[arg(long)]
    pub json: bool,
    /// A pixel fails when its largest channel difference exceeds this [default: 1e-6].
    #[arg(long)]
    pub fail: Option<f64>,
    /// The comparison fails when more than this percentage of pixels fail [default: 0].
    #[arg(long)]
    pub failpercent: Option<f64>,
    /// A pixel warns when its largest channel difference exceeds this [default: 1e-6].
    #[arg(long)]
    pub warn: Option<f64>,
    /// The comparison warns when more than this percentage of pixels warn [default: 0].
    #[arg(long)]
    pub warnpercent: Option<f64>,
    /// Fail if any one pixel's difference exceeds this [default: inf].
    #[arg(long)]
    pub hardfail: Option<f64>,
    /// Write a colour-mapped error image with a legend to this PNG.
    #[arg(long)]
    pub heatmap: Option<PathBuf>,
    /// Error shown by the heatmap.
    #[arg(long, value_enum, default_value_t = HeatmapMetric::Flip)]
    pub heatmap_metric: HeatmapMetric,
    /// Colour map [default: magma (FLIP's own) for flip, viridis for abs].
    #[arg(long, value_enum)]
    pub heatmap_colormap: Option<Colormap>,
    /// Error at the top of the heatmap's scale [default: 1 for flip, the max error for abs].
    #[arg(long)]
    pub heatmap_max: Option<f32>,
    /// FLIP variant [default: hdr if the reference is .exr or .pfm, else ldr].
    #[arg(long, value_enum)]
    pub flip_mode: Option<FlipMode>,
    /// Pixels per degree of visual angle for FLIP [default: 67.02, the paper's monitor].
    #[arg(long)]
    pub ppd: Option<f32>,
    /// Welch Z-test per pixel and channel using both files' variance layers (EXR); the
    /// thresholds then apply only where given explicitly.
    #[arg(long)]
    pub variance_test: bool,
    /// Name of the variance layer (variance of the mean estimate per channel).
    #[arg(long, default_value = "variance")]
    pub variance_layer: String,
    /// Family-wise significance level of the variance test (Šidák-corrected per test).
    #[arg(long, default_value_t = 0.01)]
    pub alpha: f64,
    /// Percentage of pixel channels the variance test may reject and still pass (Mitsuba 3
    /// uses 0.25 as a margin for heavy-tailed noise).
    #[arg(long, default_value_t = 0.0)]
    pub variance_allow_percent: f64,
}

impl DiffArgs {
    /// The verdict thresholds; `None` when the variance test decides alone.
    fn thresholds(&self) -> Result<Option<Thresholds>> {
        let given = [
            self.fail,
            self.failpercent,
            self.warn,
            self.warnpercent,
            self.hardfail,
        ];
        for (name, v) in [
            "--fail",
            "--failpercent",
            "--warn",
            "--warnpercent",
            "--hardfail",
        ]
        .iter()
        .zip(given)
        {
            if let Some(v) = v {
                if v.is_nan() || v < 0.0 {
                    return Err(Error::Usage(format!(
                        "{name} must be a non-negative number, got {v}"
                    )));
                }
            }
        }
        if self.variance_test && given.iter().all(Option::is_none) {
            return Ok(None);
        }
        let d = Thresholds::default();
        Ok(Some(Thresholds {
            fail: self.fail.unwrap_or(d.fail),
            failpercent: self.failpercent.unwrap_or(d.failpercent),
            warn: self.warn.unwrap_or(d.warn),
            warnpercent: self.warnpercent.unwrap_or(d.warnpercent),
            hardfail: self.hardfail.unwrap_or(d.hardfail),
        }))
    }
}

/// Runs `limn diff`, printing to stdout; returns the exit code.
pub fn run(args: &DiffArgs) -> Result<i32> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    run_with_output(args, &mut out)
}

/// [`run`] writing its report to `out`. File problems are reported there (and on stderr
/// in text mode) and give exit code 4; bad option values are `Error::Usage`.
pub fn run_with_output(args: &DiffArgs, out: &mut dyn Write) -> Result<i32> {
    let thresholds = args.thresholds()?;
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(Error::Usage(format!(
            "--alpha must lie in (0, 1), got {}",
            args.alpha
        )));
    }
    if !(0.0..=100.0).contains(&args.variance_allow_percent) {
        return Err(Error::Usage(format!(
            "--variance-allow-percent must lie in [0, 100], got {}",
            args.variance_allow_percent
        )));
    }
    let ppd = args.ppd.unwrap_or(diff::DEFAULT_PPD);
    if !(ppd.is_finite() && ppd > 0.0) {
        return Err(Error::Usage(format!("--ppd must be positive, got {ppd}")));
    }
    let write_err = |e: std::io::Error| Error::io("<stdout>", e);

    let read = |path: &Path, layer: Option<&str>| read_image(path, layer, args.raw);
    let (reference, test) = match (
        read(&args.a, args.layer.as_deref()),
        read(&args.b, args.layer.as_deref()),
    ) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return report_unreadable(args, out, &e),
    };
    if (reference.width, reference.height) != (test.width, test.height) {
        let v = Verdict::SizeMismatch;
        if args.json {
            let j = json!({
                "reference": args.a, "test": args.b,
                "reference_size": [reference.width, reference.height],
                "test_size": [test.width, test.height],
                "verdict": v, "exit_code": v.exit_code(),
            });
            writeln!(out, "{j}").map_err(write_err)?;
        } else {
            writeln!(
                out,
                "limn diff: {} is {}x{} but {} is {}x{}\n{}",
                args.a.display(),
                reference.width,
                reference.height,
                args.b.display(),
                test.width,
                test.height,
                v.label()
            )
            .map_err(write_err)?;
        }
        return Ok(v.exit_code());
    }

    let flip_mode = args.flip_mode.unwrap_or_else(|| {
        let ext = args
            .a
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("exr" | "pfm") => FlipMode::Hdr,
            _ => FlipMode::Ldr,
        }
    });
    let (flip, exposures) = match flip_mode {
        FlipMode::Ldr => (flip_error_map(&reference, &test, ppd), None),
        FlipMode::Hdr => {
            let (map, e) = hdr_flip_error_map(&reference, &test, ppd);
            (map, Some(e))
        }
    };
    let threshold = thresholds.map_or(Thresholds::default().fail, |t| t.fail);
    let mut metrics = diff::compute_with_flip(&reference, &test, threshold, &flip);
    metrics.flip_ppd = ppd as f64;
    metrics.flip_mode = flip_mode;
    metrics.flip_exposures = exposures;
    let errors = max_channel_error(&reference, &test);
    let (mut verdict, counts) = match &thresholds {
        Some(t) => {
            let (v, c) = judge_errors(&errors, t);
            (v, Some(c))
        }
        None => (Verdict::Pass, None),
    };

    let ztest = if args.variance_test {
        let layer = Some(args.variance_layer.as_str());
        let (rv, tv) = match (read(&args.a, layer), read(&args.b, layer)) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => return report_unreadable(args, out, &e),
        };
        let mut report = welch_z_test(&reference, &rv, &test, &tv, args.alpha, 10);
        report.passed = report.passes_with(args.variance_allow_percent);
        if !report.passed {
            verdict = verdict.worst(Verdict::Failure);
        }
        Some(report)
    } else {
        None
    };

    if let Some(path) = &args.heatmap {
        let (values, opts) = heatmap_values(args, &flip, &errors, &metrics);
        if let Err(e) = diff::write_heatmap(path, &values, reference.width, reference.height, &opts)
        {
            return report_unreadable(args, out, &e);
        }
    }

    if args.json {
        let mut j = serde_json::to_value(&metrics).map_err(|e| Error::Internal(e.to_string()))?;
        let obj = j.as_object_mut().expect("Metrics serialises to an object");
        obj.insert("reference".into(), json!(args.a));
        obj.insert("test".into(), json!(args.b));
        obj.insert("layer".into(), json!(args.layer));
        if let Some(c) = counts {
            obj.insert("fail_pixels".into(), json!(c.fail_pixels));
            obj.insert("warn_pixels".into(), json!(c.warn_pixels));
        }
        if let Some(t) = &thresholds {
            obj.insert(
                "thresholds".into(),
                json!({"fail": t.fail, "failpercent": t.failpercent, "warn": t.warn,
                       "warnpercent": t.warnpercent, "hardfail": t.hardfail}),
            );
        }
        obj.insert("variance_test".into(), json!(ztest));
        obj.insert("heatmap".into(), json!(args.heatmap));
        obj.insert("verdict".into(), json!(verdict));
        obj.insert("exit_code".into(), json!(verdict.exit_code()));
        writeln!(out, "{j}").map_err(write_err)?;
    } else {
        write_summary(
            out,
            args,
            &metrics,
            counts,
            &thresholds,
            ztest.as_ref(),
            verdict,
        )
        .map_err(write_err)?;
    }
    Ok(verdict.exit_code())
}

/// The heatmap's per-pixel values and legend; the title carries the image-wide mean.
fn heatmap_values(
    args: &DiffArgs,
    flip: &[f32],
    errors: &[f64],
    m: &diff::Metrics,
) -> (Vec<f32>, HeatmapOptions) {
    let label = |v: f64| diff::heatmap::format_label(v as f32);
    match args.heatmap_metric {
        HeatmapMetric::Flip => (
            flip.to_vec(),
            HeatmapOptions {
                colormap: args.heatmap_colormap.unwrap_or(Colormap::Magma),
                min: 0.0,
                max: args.heatmap_max.unwrap_or(1.0),
                title: match m.flip_mode {
                    FlipMode::Ldr => format!("FLIP MEAN {}", label(m.flip_mean)),
                    FlipMode::Hdr => format!("HDR-FLIP MEAN {}", label(m.flip_mean)),
                },
            },
        ),
        HeatmapMetric::Abs => {
            let top = args.heatmap_max.unwrap_or(if m.max_abs > 0.0 {
                m.max_abs as f32
            } else {
                1.0
            });
            (
                errors.iter().map(|&e| e as f32).collect(),
                HeatmapOptions {
                    colormap: args.heatmap_colormap.unwrap_or(Colormap::Viridis),
                    min: 0.0,
                    max: top,
                    title: format!(
                        "MAX ABS ERROR MEAN {}",
                        label(errors.iter().sum::<f64>() / errors.len().max(1) as f64)
                    ),
                },
            )
        }
    }
}

fn report_unreadable(args: &DiffArgs, out: &mut dyn Write, e: &Error) -> Result<i32> {
    let v = Verdict::Unreadable;
    let write_err = |e: std::io::Error| Error::io("<stdout>", e);
    if args.json {
        let j = json!({"reference": args.a, "test": args.b, "error": e.to_string(),
                       "verdict": v, "exit_code": v.exit_code()});
        writeln!(out, "{j}").map_err(write_err)?;
    } else {
        eprintln!("limn diff: {e}");
        writeln!(out, "{}", v.label()).map_err(write_err)?;
    }
    Ok(v.exit_code())
}

fn write_summary(
    out: &mut dyn Write,
    args: &DiffArgs,
    m: &diff::Metrics,
    counts: Option<diff::Counts>,
    thresholds: &Option<Thresholds>,
    ztest: Option<&ZTestReport>,
    verdict: Verdict,
) -> std::io::Result<()> {
    let layer = args
        .layer
        .as_deref()
        .map(|l| format!(" [layer {l}]"))
        .unwrap_or_default();
    writeln!(
        out,
        "limn diff: {} (reference) vs {} (test){layer}, {}x{}",
        args.a.display(),
        args.b.display(),
        m.width,
        m.height
    )?;
    writeln!(out, "  mean abs error   {:.6e}", m.mae)?;
    writeln!(out, "  RMS error        {:.6e}", m.rmse)?;
    match m.psnr {
        Some(p) => writeln!(out, "  PSNR (peak 1)    {p:.3} dB")?,
        None => writeln!(out, "  PSNR (peak 1)    inf (identical)")?,
    }
    writeln!(out, "  relative MSE     {:.6e}", m.rel_mse)?;
    let channel = ["R", "G", "B"][m.max_abs_at[2] as usize];
    writeln!(
        out,
        "  max abs error    {:.6e} at ({}, {}, {channel})",
        m.max_abs, m.max_abs_at[0], m.max_abs_at[1]
    )?;
    match &m.flip_exposures {
        None => writeln!(
            out,
            "  FLIP mean        {:.6} (LDR-FLIP, {:.2} ppd)",
            m.flip_mean, m.flip_ppd
        )?,
        Some(e) => writeln!(
            out,
            "  FLIP mean        {:.6} (HDR-FLIP, {:.2} ppd, {} exposures {:.2} to {:.2} stops)",
            m.flip_mean, m.flip_ppd, e.count, e.start, e.stop
        )?,
    }
    if m.nonfinite_pixels > 0 {
        writeln!(
            out,
            "  non-finite       {} pixels (NaN or inf differences)",
            m.nonfinite_pixels
        )?;
    }
    if let (Some(c), Some(t)) = (counts, thresholds) {
        let pct = |n: u64| 100.0 * n as f64 / c.pixels.max(1) as f64;
        writeln!(
            out,
            "  {} pixels ({:.3}%) over warn {}",
            c.warn_pixels,
            pct(c.warn_pixels),
            t.warn
        )?;
        writeln!(
            out,
            "  {} pixels ({:.3}%) over fail {}",
            c.fail_pixels,
            pct(c.fail_pixels),
            t.fail
        )?;
    }
    if let Some(z) = ztest {
        writeln!(
            out,
            "  variance test    {} tests, Šidák p = {:.3e} (alpha {}), {} rejected: {}",
            z.tests,
            z.p_value,
            z.alpha,
            z.rejected,
            if z.passed { "consistent" } else { "DIFFERENT" }
        )?;
        writeln!(out, "  mean z * sqrt(m) {:.3}", z.mean_z_scaled)?;
        for p in z.worst.iter().take(5) {
            writeln!(
                out,
                "    ({}, {}, {}) ref {:.6} test {:.6} z {:.2} p {:.2e}",
                p.x,
                p.y,
                ["R", "G", "B"][p.channel as usize],
                p.reference,
                p.test,
                p.z,
                p.p_value
            )?;
        }
    }
    if let Some(h) = &args.heatmap {
        writeln!(out, "  heatmap          {}", h.display())?;
    }
    writeln!(out, "{}", verdict.label())
}
