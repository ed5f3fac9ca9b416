//! LDR-FLIP, NVIDIA's perceptual difference evaluator for images shown alternately
//! (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", HPG 2020).
//!
//! Pipeline per the paper: both images go to the opponent space YCxCz; each channel is
//! filtered with its contrast sensitivity function (Gaussians in visual degrees, §3.1);
//! the filtered colours are clamped to the linear RGB cube, moved to L*a*b*, Hunt-adjusted
//! and compared with the HyAB distance, which is compressed and remapped (§3.2). Edges and
//! points are detected on the achromatic channel with first and second derivatives of a
//! Gaussian (§3.3); their difference raises the colour error to a power (§3.4).
//! The filters are applied separably with clamp-to-edge borders, as in NVIDIA's reference
//! code, so results agree with the `flip-evaluator` package to float rounding.
//!
//! Inputs are linear RGB; values are clamped to [0, 1] first (LDR-FLIP compares what a
//! display shows).

use crate::image::RgbImage;

/// Pixels per degree of the paper's default viewing condition: a 0.7 m wide 3840-pixel
/// monitor seen from 0.7 m.
pub const DEFAULT_PPD: f32 = 0.7 * (3840.0 / 0.7) * (std::f32::consts::PI / 180.0);

/// Colour-pipeline exponent q_c, error-remap knee p_c and level p_t, feature width w
/// (degrees) and feature exponent q_f (paper, §3).
const QC: f32 = 0.7;
const PC: f32 = 0.4;
const PT: f32 = 0.95;
const FEATURE_WIDTH: f32 = 0.082;
const QF: f32 = 0.5;

/// CSF parameters (a1, b1, a2, b2) of the achromatic, red-green and blue-yellow channels
/// (paper, Table 1). b2 = 1e-5 with a2 = 0 stands for "no second Gaussian".
const CSF_Y: [f32; 4] = [1.0, 0.0047, 0.0, 1e-5];
const CSF_CX: [f32; 4] = [1.0, 0.0053, 0.0, 1e-5];
const CSF_CZ: [f32; 4] = [34.1, 0.04, 13.5, 0.025];

/// CIE XYZ of linear-sRGB white (D65), used to normalise YCxCz and L*a*b*.
const WHITE: [f32; 3] = [0.950_428_5, 1.0, 1.088_900_4];

fn linear_rgb_to_xyz(c: [f32; 3]) -> [f32; 3] {
    // The sRGB primaries' matrix in exact fractions (IEC 61966-2-1, D65).
    let m = [
        [
            10135552.0 / 24577794.0,
            8788810.0 / 24577794.0,
            4435075.0 / 24577794.0,
        ],
        [
            2613072.0 / 12288897.0,
            8788810.0 / 12288897.0,
            887015.0 / 12288897.0,
        ],
        [
            1425312.0 / 73733382.0,
            8788810.0 / 73733382.0,
            70074185.0 / 73733382.0,
        ],
    ];
    m.map(|row: [f32; 3]| row[0] * c[0] + row[1] * c[1] + row[2] * c[2])
}

fn xyz_to_linear_rgb(c: [f32; 3]) -> [f32; 3] {
    let m = [
        [3.241_003_3, -1.537_398_9, -0.498_615_87],
        [-0.969_224_3, 1.875_930_1, 0.041_554_224],
        [0.055_639_423, -0.204_011_2, 1.057_148_9],
    ];
    m.map(|row: [f32; 3]| row[0] * c[0] + row[1] * c[1] + row[2] * c[2])
}

/// XYZ → YCxCz: the linear opponent space of Zhang & Wandell's S-CIELAB.
fn xyz_to_ycxcz(c: [f32; 3]) -> [f32; 3] {
    let (x, y, z) = (c[0] / WHITE[0], c[1] / WHITE[1], c[2] / WHITE[2]);
    [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
}

fn ycxcz_to_xyz(c: [f32; 3]) -> [f32; 3] {
    let y = (c[0] + 16.0) / 116.0;
    let x = c[1] / 500.0 + y;
    let z = y - c[2] / 200.0;
    [x * WHITE[0], y * WHITE[1], z * WHITE[2]]
}

fn xyz_to_lab(c: [f32; 3]) -> [f32; 3] {
    let delta = 6.0f32 / 29.0;
    let f = |t: f32| {
        if t > delta * delta * delta {
            t.powf(1.0 / 3.0)
        } else {
            t / (3.0 * delta * delta) + 4.0 / 29.0
        }
    };
    let (fx, fy, fz) = (f(c[0] / WHITE[0]), f(c[1] / WHITE[1]), f(c[2] / WHITE[2]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// Hunt effect: chroma is perceived weaker at low luminance (paper, eq. 4).
fn hunt(lab: [f32; 3]) -> [f32; 3] {
    [lab[0], 0.01 * lab[0] * lab[1], 0.01 * lab[0] * lab[2]]
}

/// HyAB: city-block in lightness plus Euclidean in chroma (Abasi et al. 2020).
fn hyab(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).abs() + ((a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The largest compressed colour distance, between pure green and pure blue.
fn max_color_distance() -> f32 {
    let green = hunt(xyz_to_lab(linear_rgb_to_xyz([0.0, 1.0, 0.0])));
    let blue = hunt(xyz_to_lab(linear_rgb_to_xyz([0.0, 0.0, 1.0])));
    hyab(green, blue).powf(QC)
}

/// The CSF Gaussian in the paper's form a·sqrt(π/b)·exp(−π²x²/b), x in degrees.
fn csf_gaussian(x2: f32, a: f32, b: f32) -> f32 {
    let pi = std::f32::consts::PI;
    a * (pi / b).sqrt() * (-pi * pi * x2 / b).exp()
}

/// The square root of a 2D CSF Gaussian's amplitude, so that the outer product of two
/// 1D filters reproduces it: how a sum of two Gaussians is filtered separably.
fn csf_gaussian_sqrt(x2: f32, a: f32, b: f32) -> f32 {
    let pi = std::f32::consts::PI;
    (a * (pi / b).sqrt()).sqrt() * (-pi * pi * x2 / b).exp()
}

/// Radius in pixels covering 3 standard deviations of the widest CSF Gaussian.
fn spatial_filter_radius(ppd: f32) -> usize {
    let pi = std::f32::consts::PI;
    let b_max = [CSF_Y, CSF_CX, CSF_CZ]
        .iter()
        .flat_map(|p| [p[1], p[3]])
        .fold(0.0f32, f32::max);
    (3.0 * (b_max / (2.0 * pi * pi)).sqrt() * ppd).ceil() as usize
}

/// The 1D spatial filters: [Y, Cx, Cz first Gaussian, Cz second Gaussian], each tap.
fn spatial_filters(ppd: f32) -> Vec<[f32; 4]> {
    let r = spatial_filter_radius(ppd) as i64;
    let taps: Vec<[f32; 4]> = (-r..=r)
        .map(|i| {
            let x = i as f32 / ppd;
            let x2 = x * x;
            [
                csf_gaussian(x2, CSF_Y[0], CSF_Y[1]),
                csf_gaussian(x2, CSF_CX[0], CSF_CX[1]),
                csf_gaussian_sqrt(x2, CSF_CZ[0], CSF_CZ[1]),
                csf_gaussian_sqrt(x2, CSF_CZ[2], CSF_CZ[3]),
            ]
        })
        .collect();
    let sum = taps.iter().fold([0.0f32; 4], |s, t| {
        [s[0] + t[0], s[1] + t[1], s[2] + t[2], s[3] + t[3]]
    });
    // Y and Cx each sum to 1; the Cz pair so that the 2D sum S1² + S2² is 1.
    let cz_norm = 1.0 / (sum[2] * sum[2] + sum[3] * sum[3]).sqrt();
    taps.iter()
        .map(|t| [t[0] / sum[0], t[1] / sum[1], t[2] * cz_norm, t[3] * cz_norm])
        .collect()
}

/// The 1D feature filters: [Gaussian, first derivative, second derivative], each tap.
/// Gaussian weights sum to 1; each derivative's positive and negative weights sum to ±1.
fn feature_filters(ppd: f32) -> Vec<[f32; 3]> {
    let sd = 0.5 * FEATURE_WIDTH * ppd;
    let r = (3.0 * sd).ceil() as i64;
    let taps: Vec<[f32; 3]> = (-r..=r)
        .map(|i| {
            let x = i as f32;
            let g = (-(x * x) / (2.0 * sd * sd)).exp();
            [g, -x * g, (x * x / (sd * sd) - 1.0) * g]
        })
        .collect();
    let g_sum: f32 = taps.iter().map(|t| t[0]).sum();
    let pos = |k: usize| taps.iter().map(|t| t[k].max(0.0)).sum::<f32>();
    let neg = |k: usize| -taps.iter().map(|t| t[k].min(0.0)).sum::<f32>();
    let (d_pos, d_neg, dd_pos, dd_neg) = (pos(1), neg(1), pos(2), neg(2));
    taps.iter()
        .map(|t| {
            [
                t[0] / g_sum,
                t[1] / if t[1] > 0.0 { d_pos } else { d_neg },
                t[2] / if t[2] > 0.0 { dd_pos } else { dd_neg },
            ]
        })
        .collect()
}

/// Separable correlation with clamp-to-edge borders. `horizontal(x, y)` yields the `N`
/// values to sum with the filter weights along x, `vertical` the same along y over the
/// horizontal results. Returns the vertical pass's sums.
fn separable<const N: usize, const M: usize, T: Copy>(
    width: usize,
    height: usize,
    radius: usize,
    source: impl Fn(usize, usize) -> T + Sync,
    horizontal: impl Fn(T, usize) -> [f32; N] + Sync,
    vertical: impl Fn([f32; N], usize) -> [f32; M] + Sync,
) -> Vec<[f32; M]> {
    use rayon::prelude::*;
    let r = radius as i64;
    let clamp = |v: i64, n: usize| v.clamp(0, n as i64 - 1) as usize;
    let mut first = vec![[0.0f32; N]; width * height];
    first
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, out) in row.iter_mut().enumerate() {
                let mut acc = [0.0f32; N];
                for i in -r..=r {
                    let v = horizontal(source(clamp(x as i64 + i, width), y), (i + r) as usize);
                    for k in 0..N {
                        acc[k] += v[k];
                    }
                }
                *out = acc;
            }
        });
    let mut second = vec![[0.0f32; M]; width * height];
    second
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, out) in row.iter_mut().enumerate() {
                let mut acc = [0.0f32; M];
                for i in -r..=r {
                    let v = vertical(
                        first[clamp(y as i64 + i, height) * width + x],
                        (i + r) as usize,
                    );
                    for k in 0..M {
                        acc[k] += v[k];
                    }
                }
                *out = acc;
            }
        });
    second
}

/// The per-pixel LDR-FLIP error in [0, 1], row-major like the inputs.
/// Panics if the images differ in size (callers check sizes first).
pub fn flip_error_map(reference: &RgbImage, test: &RgbImage, ppd: f32) -> Vec<f32> {
    assert_eq!(
        (reference.width, reference.height),
        (test.width, test.height)
    );
    let (w, h) = (reference.width as usize, reference.height as usize);
    if w == 0 || h == 0 {
        return Vec::new();
    }
    let to_ycxcz = |img: &RgbImage| -> Vec<[f32; 3]> {
        img.pixels
            .iter()
            .map(|p| {
                let c = p.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) });
                xyz_to_ycxcz(linear_rgb_to_xyz(c))
            })
            .collect()
    };
    let (ref_ycc, test_ycc) = (to_ycxcz(reference), to_ycxcz(test));

    // Colour pipeline: CSF filtering of both images at once (8 channels).
    let sf = spatial_filters(ppd);
    let filtered = separable::<8, 6, ([f32; 3], [f32; 3])>(
        w,
        h,
        spatial_filter_radius(ppd),
        |x, y| (ref_ycc[y * w + x], test_ycc[y * w + x]),
        |(a, b), i| {
            let f = sf[i];
            [
                f[0] * a[0],
                f[1] * a[1],
                f[2] * a[2],
                f[3] * a[2],
                f[0] * b[0],
                f[1] * b[1],
                f[2] * b[2],
                f[3] * b[2],
            ]
        },
        |v, i| {
            let f = sf[i];
            [
                f[0] * v[0],
                f[1] * v[1],
                f[2] * v[2] + f[3] * v[3],
                f[0] * v[4],
                f[1] * v[5],
                f[2] * v[6] + f[3] * v[7],
            ]
        },
    );
    let cmax = max_color_distance();
    let pccmax = PC * cmax;
    let perceived = |ycc: [f32; 3]| {
        let rgb = xyz_to_linear_rgb(ycxcz_to_xyz(ycc)).map(|v| v.clamp(0.0, 1.0));
        hunt(xyz_to_lab(linear_rgb_to_xyz(rgb)))
    };
    let color_error: Vec<f32> = filtered
        .iter()
        .map(|v| {
            let d = hyab(perceived([v[0], v[1], v[2]]), perceived([v[3], v[4], v[5]])).powf(QC);
            // Errors below p_c·cmax map linearly onto [0, p_t], the rest onto (p_t, 1].
            if d < pccmax {
                d * PT / pccmax
            } else {
                PT + (d - pccmax) / (cmax - pccmax) * (1.0 - PT)
            }
        })
        .collect();

    // Feature pipeline on the achromatic channel normalised to [0, 1].
    let ff = feature_filters(ppd);
    let radius = ff.len() / 2;
    let features = separable::<6, 8, (f32, f32)>(
        w,
        h,
        radius,
        |x, y| {
            let i = y * w + x;
            (
                (ref_ycc[i][0] + 16.0) / 116.0,
                (test_ycc[i][0] + 16.0) / 116.0,
            )
        },
        |(a, b), i| {
            let f = ff[i];
            [f[1] * a, f[2] * a, f[0] * a, f[1] * b, f[2] * b, f[0] * b]
        },
        |v, i| {
            let f = ff[i];
            // dx, ddx smoothed along y; dy, ddy from the x-smoothed image.
            [
                f[0] * v[0],
                f[0] * v[1],
                f[1] * v[2],
                f[2] * v[2],
                f[0] * v[3],
                f[0] * v[4],
                f[1] * v[5],
                f[2] * v[5],
            ]
        },
    );
    color_error
        .iter()
        .zip(&features)
        .map(|(&color, v)| {
            let edge_ref = (v[0] * v[0] + v[2] * v[2]).sqrt();
            let point_ref = (v[1] * v[1] + v[3] * v[3]).sqrt();
            let edge_test = (v[4] * v[4] + v[6] * v[6]).sqrt();
            let point_test = (v[5] * v[5] + v[7] * v[7]).sqrt();
            let diff = (edge_ref - edge_test)
                .abs()
                .max((point_ref - point_test).abs());
            let feature = (std::f32::consts::FRAC_1_SQRT_2 * diff).powf(QF);
            color.powf(1.0 - feature)
        })
        .collect()
}

/// Which FLIP variant to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum FlipMode {
    /// LDR-FLIP on values clamped to [0, 1].
    Ldr,
    /// HDR-FLIP: LDR-FLIP over a range of exposures, per-pixel maximum.
    Hdr,
}

/// The exposures HDR-FLIP swept, in stops.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FlipExposures {
    pub start: f32,
    pub stop: f32,
    pub count: u32,
}

/// ACES filmic curve as fitted by Narkowicz, with the fit's 0.6 pre-exposure folded into
/// the coefficients (HDR-FLIP's tone mapper): (a x² + b x) / (c x² + d x + e).
const ACES: [f32; 5] = [
    0.6 * 0.6 * 2.51,
    0.6 * 0.03,
    0.6 * 0.6 * 2.43,
    0.6 * 0.59,
    0.14,
];

fn aces(x: f32) -> f32 {
    (x * x * ACES[0] + x * ACES[1]) / (x * x * ACES[2] + x * ACES[3] + ACES[4])
}

fn luminance(c: [f32; 3]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// The exposure range of HDR-FLIP (Andersson et al., "Visualizing Errors in Rendered High
/// Dynamic Range Images", Eurographics 2021, §4): from the exposure at which the reference's
/// brightest luminance tone-maps to 0.85 to the one at which its median does, in at least
/// two steps of at most one stop. Where the median luminance is 0 (mostly black renders,
/// for which the paper's rule has no finite stop), the median of the non-zero luminances
/// is used instead; an all-black reference gives the single exposure 0 (twice).
pub fn hdr_flip_exposures(reference: &RgbImage) -> FlipExposures {
    // Solve tonemap(x) = 0.85 for x: (a − t c) x² + (b − t d) x − t e = 0, larger root.
    let t = 0.85f32;
    let (qa, qb, qc) = (ACES[0] - t * ACES[2], ACES[1] - t * ACES[3], -t * ACES[4]);
    let d1 = -0.5 * (qb / qa);
    let x_max = d1 + (d1 * d1 - qc / qa).sqrt();
    let mut lum: Vec<f32> = reference.pixels.iter().map(|&p| luminance(p)).collect();
    let y_max = lum.iter().copied().fold(f32::MIN, f32::max);
    if lum.is_empty() || y_max.is_nan() || y_max <= 0.0 {
        return FlipExposures {
            start: 0.0,
            stop: 0.0,
            count: 2,
        };
    }
    let mid = lum.len() / 2;
    lum.select_nth_unstable_by(mid, f32::total_cmp);
    let mut y_median = lum[mid];
    if y_median <= 0.0 {
        let mut positive: Vec<f32> = lum.iter().copied().filter(|&v| v > 0.0).collect();
        let m = positive.len() / 2;
        positive.select_nth_unstable_by(m, f32::total_cmp);
        y_median = positive[m];
    }
    let start = (x_max / y_max).log2();
    let stop = (x_max / y_median).log2();
    FlipExposures {
        start,
        stop,
        count: ((stop - start).ceil() as u32).max(2),
    }
}

/// The per-pixel HDR-FLIP error: for each exposure e of [`hdr_flip_exposures`], both
/// images are scaled by 2^e, tone-mapped with ACES and clamped, and compared with
/// LDR-FLIP; a pixel's error is its maximum over the exposures. Negative values count as 0.
pub fn hdr_flip_error_map(
    reference: &RgbImage,
    test: &RgbImage,
    ppd: f32,
) -> (Vec<f32>, FlipExposures) {
    let exposures = hdr_flip_exposures(reference);
    let mut error = vec![0.0f32; reference.pixels.len()];
    let step = (exposures.stop - exposures.start) / (exposures.count - 1) as f32;
    for i in 0..exposures.count {
        let scale = (exposures.start + i as f32 * step).exp2();
        let tonemap = |img: &RgbImage| RgbImage {
            pixels: img
                .pixels
                .iter()
                .map(|p| p.map(|v| aces(v.max(0.0) * scale).clamp(0.0, 1.0)))
                .collect(),
            ..img.clone()
        };
        let ldr = flip_error_map(&tonemap(reference), &tonemap(test), ppd);
        for (e, v) in error.iter_mut().zip(ldr) {
            *e = e.max(v);
        }
    }
    (error, exposures)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hdr_exposure_range() {
        // The tone curve reaches 0.85 at x_max; with luminances 1 (max) and 1/8 (median)
        // the sweep runs from log2(x_max) over 3 stops.
        let img = RgbImage::from_pixels(3, 1, vec![[1.0; 3], [0.125; 3], [0.0; 3]]).unwrap();
        let e = hdr_flip_exposures(&img);
        assert!((aces(e.start.exp2()) - 0.85).abs() < 1e-5, "{e:?}");
        assert!(
            (e.stop - e.start - 3.0).abs() < 1e-5 && e.count == 3,
            "{e:?}"
        );
        // Mostly black: the median of the non-zero pixels stands in.
        let img = RgbImage::from_pixels(3, 1, vec![[0.0; 3], [0.0; 3], [2.0; 3]]).unwrap();
        let e = hdr_flip_exposures(&img);
        assert!(
            e.start.is_finite() && e.stop == e.start && e.count == 2,
            "{e:?}"
        );
        assert_eq!(hdr_flip_exposures(&RgbImage::new(2, 2)).count, 2);
    }

    #[test]
    fn default_ppd_is_67() {
        assert!((DEFAULT_PPD - 67.020_64).abs() < 1e-3);
    }

    #[test]
    fn spatial_filters_normalised() {
        let f = spatial_filters(DEFAULT_PPD);
        // 3·sqrt(0.04 / (2π²))·67.02 = 9.05 → 10.
        assert_eq!(f.len(), 2 * 10 + 1);
        let s: [f32; 4] = f.iter().fold([0.0; 4], |s, t| {
            [s[0] + t[0], s[1] + t[1], s[2] + t[2], s[3] + t[3]]
        });
        assert!((s[0] - 1.0).abs() < 1e-6 && (s[1] - 1.0).abs() < 1e-6);
        assert!((s[2] * s[2] + s[3] * s[3] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn feature_filters_normalised() {
        let f = feature_filters(DEFAULT_PPD);
        // sd = 0.041·67.02 = 2.748 → radius ceil(8.24) = 9.
        assert_eq!(f.len(), 19);
        for k in 1..3 {
            let pos: f32 = f.iter().map(|t| t[k].max(0.0)).sum();
            let neg: f32 = f.iter().map(|t| t[k].min(0.0)).sum();
            assert!((pos - 1.0).abs() < 1e-6 && (neg + 1.0).abs() < 1e-6);
        }
        assert!((f.iter().map(|t| t[0]).sum::<f32>() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn colour_space_round_trip() {
        for c in [
            [0.2, 0.5, 0.9],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
        ] {
            let back = xyz_to_linear_rgb(ycxcz_to_xyz(xyz_to_ycxcz(linear_rgb_to_xyz(c))));
            for k in 0..3 {
                assert!((back[k] - c[k]).abs() < 1e-5, "{c:?} -> {back:?}");
            }
        }
        // White is L* = 100, a* = b* = 0.
        let lab = xyz_to_lab(linear_rgb_to_xyz([1.0; 3]));
        assert!((lab[0] - 100.0).abs() < 1e-3 && lab[1].abs() < 1e-3 && lab[2].abs() < 1e-3);
    }

    #[test]
    fn identical_images_have_zero_error_and_black_white_is_large() {
        let img =
            RgbImage::from_pixels(8, 8, (0..64).map(|i| [i as f32 / 64.0, 0.5, 0.1]).collect())
                .unwrap();
        assert!(flip_error_map(&img, &img, DEFAULT_PPD)
            .iter()
            .all(|&e| e == 0.0));
        let black = RgbImage::new(16, 16);
        let white = RgbImage::from_pixels(16, 16, vec![[1.0; 3]; 256]).unwrap();
        let e = flip_error_map(&black, &white, DEFAULT_PPD);
        assert!(e.iter().all(|&v| v > 0.5 && v <= 1.0), "{:?}", &e[..4]);
    }
}
