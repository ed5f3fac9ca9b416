//! Edge rates: how many segments a curve on the limit surface needs. Every measured
//! rate is a function of the curve's limit points alone, so both faces of an edge
//! (which ask about the same canonical curve) get the same answer; the tessellator then
//! raises a curve's one rate where a patch beside it would fold ([`fold_free_rate`]),
//! still one rate per curve.

use glam::{Vec2, Vec3};

use super::options::{DicingMode, TessOptions};
use crate::geometry::Camera;

/// Points sampled along a curve to measure it (4 sub-segments): the length is measured
/// along the limit curve, not the chord, so a curved edge between close corners is
/// still diced finely.
pub const CURVE_SAMPLES: usize = 5;

/// Object-space flatness: splitting a curve of chord deviation d into r segments leaves
/// about d/r² per segment; a triangle spanning two such segments (the diagonal of a grid
/// cell) deviates up to twice as much on a doubly curved surface, and the parameter
/// speed varies inside a measured span (up to ~1.2× the span's average on a radially
/// projected cube face), hence 2 × 1.25.
const FLATNESS_SAFETY: f32 = 2.5;

/// Fraction of the image added on each side before a segment counts as off-screen, so
/// that silhouettes just outside the frame are still diced at the full rate.
const FRUSTUM_MARGIN: f32 = 0.05;

/// Fractional segment count wanted for the curve through `samples` (in order).
/// Never NaN (a surface that returns NaN positions gets no refinement); may be +∞ (the
/// caller caps it).
pub fn curve_segments(samples: &[Vec3], opts: &TessOptions) -> f32 {
    let wanted = match &opts.mode {
        DicingMode::ScreenSpace(camera) => {
            let pixels: f32 = samples
                .windows(2)
                .map(|w| screen_length(camera, w[0], w[1], opts.offscreen))
                .sum();
            pixels / opts.dicing_rate
        }
        DicingMode::ObjectSpace {
            max_edge_length,
            flatness,
        } => {
            // Rates are spread uniformly in the parameter, so each bound is taken where
            // the curve is densest per unit parameter (its longest sub-segment, its most
            // curved half), not on average.
            let pieces = (samples.len() - 1) as f32;
            let mut wanted = 0.0f32;
            if let Some(max_len) = max_edge_length {
                wanted = wanted.max(pieces * peak_sub_length(samples) / max_len);
            }
            if let Some(tolerance) = flatness {
                // A span of the curve covering a fraction f of the parameter with chord
                // deviation d needs √(S·d/tol) segments, i.e. that / f over the curve.
                let whole = (FLATNESS_SAFETY * chord_deviation(samples) / tolerance).sqrt();
                let span = 2.0 / pieces; // parameter fraction of three consecutive samples
                let local = samples
                    .windows(3)
                    .map(|w| (FLATNESS_SAFETY * chord_deviation(w) / tolerance).sqrt() / span)
                    .fold(0.0, f32::max);
                wanted = wanted.max(whole).max(local);
            }
            wanted
        }
    };
    if wanted.is_nan() {
        0.0
    } else {
        wanted
    }
}

/// A chord may stray from its limit curve by at most this fraction of the spacing of
/// the inner grid beside it. That grid's row next to the edge lies on the limit
/// surface one spacing inside the curve; a chord farther from the curve than that
/// puts the row beyond the chord, and the ring stitching them folds over itself.
/// Half a spacing, with the curve's bend already an upper estimate
/// ([`FLATNESS_SAFETY`]), keeps the ring's triangles facing outward.
const FOLD_FRACTION: f32 = 0.5;

/// How far the curve through `samples` (uniform in the parameter) bends away from
/// its chords: split into r uniform segments, each chord deviates from it by about
/// bend / r². The larger of the whole curve's chord deviation and its most curved
/// three consecutive samples' (scaled to the whole parameter), times
/// [`FLATNESS_SAFETY`].
pub fn curve_bend(samples: &[Vec3]) -> f32 {
    let span = 2.0 / (samples.len() - 1) as f32; // parameter fraction of three samples
    let local = samples.windows(3).map(chord_deviation).fold(0.0, f32::max) / (span * span);
    FLATNESS_SAFETY * chord_deviation(samples).max(local)
}

/// The least rate at which a curve of this [`curve_bend`] keeps its chords within
/// [`FOLD_FRACTION`] of `spacing` (world units) of itself, but at most `cap` (the
/// patch's own count of grid columns along the curve, where the ring between the edge
/// and the inner grid is a plain strip of the grid's own cells, which follow the limit
/// surface). A spacing that is not a positive number (the grid rows meet the edge at a
/// vanishing angle) asks for `cap`; a straight curve (bend 0) for 1.
pub fn fold_free_rate(bend: f32, spacing: f32, cap: u32) -> u32 {
    let spacing = if spacing > 0.0 { spacing } else { 0.0 };
    to_rate((bend / (FOLD_FRACTION * spacing)).sqrt(), cap.max(1))
}

/// Integer rate in [1, max_rate] from a fractional segment count.
pub fn to_rate(segments: f32, max_rate: u32) -> u32 {
    if segments.is_nan() || segments <= 1.0 {
        1
    } else if segments >= max_rate as f32 {
        max_rate
    } else {
        segments.ceil() as u32
    }
}

/// Pixel length of the segment a–b: its projected length when it is in front of the
/// camera and overlaps the (widened) image, else its world length in pixels at its
/// distance from the eye, divided by the off-screen factor. Distances, not depths, so a
/// segment beside or behind the camera stays finite.
fn screen_length(camera: &Camera, a: Vec3, b: Vec3, offscreen: f32) -> f32 {
    if let (Some(ra), Some(rb)) = (camera.project(a), camera.project(b)) {
        if overlaps_image(camera, ra, rb) {
            let l = ra.distance(rb);
            return if l.is_finite() { l } else { f32::INFINITY };
        }
    }
    let distance = camera.position.distance(a).min(camera.position.distance(b));
    a.distance(b) * camera.pixels_per_unit(distance) / offscreen
}

/// Does the raster bounding box of a–b overlap the image widened by the margin?
/// (Conservative: a segment whose box touches the image counts as on-screen.)
fn overlaps_image(camera: &Camera, ra: Vec2, rb: Vec2) -> bool {
    let mx = FRUSTUM_MARGIN * camera.width as f32;
    let my = FRUSTUM_MARGIN * camera.height as f32;
    let lo = ra.min(rb);
    let hi = ra.max(rb);
    hi.x >= -mx
        && lo.x <= camera.width as f32 + mx
        && hi.y >= -my
        && lo.y <= camera.height as f32 + my
}

/// The longest sub-segment between consecutive samples, extrapolated by half the
/// change to its neighbours: the parameter speed peaks above a sub-segment's average
/// where it varies (a radially projected face is fastest at its centre); exact when the
/// speed is constant.
fn peak_sub_length(samples: &[Vec3]) -> f32 {
    // Each sub-length with its neighbours, in one pass (no array of them).
    let n = samples.len().saturating_sub(1);
    let length = |i: usize| samples[i].distance(samples[i + 1]);
    let (mut peak, mut previous) = (0.0f32, None);
    let Some(mut current) = (n > 0).then(|| length(0)) else {
        return 0.0;
    };
    for i in 0..n {
        let next = (i + 1 < n).then(|| length(i + 1));
        let before = previous.map_or(0.0, |p: f32| (current - p).abs());
        let after = next.map_or(0.0, |l: f32| (l - current).abs());
        peak = peak.max(current + 0.5 * before.max(after));
        previous = Some(current);
        current = next.unwrap_or(current);
    }
    peak
}

/// Largest distance from an interior sample to the chord between the end samples.
pub fn chord_deviation(samples: &[Vec3]) -> f32 {
    let (Some(&a), Some(&b)) = (samples.first(), samples.last()) else {
        return 0.0;
    };
    samples[1..samples.len().saturating_sub(1)]
        .iter()
        .map(|&p| point_segment_distance(p, a, b))
        .fold(0.0, f32::max)
}

pub fn point_segment_distance(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + t * ab)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_rounds_up_and_caps() {
        assert_eq!(to_rate(0.0, 64), 1);
        assert_eq!(to_rate(1.0, 64), 1);
        assert_eq!(to_rate(1.01, 64), 2);
        assert_eq!(to_rate(63.5, 64), 64);
        assert_eq!(to_rate(1e30, 64), 64);
        assert_eq!(to_rate(f32::INFINITY, 64), 64);
        assert_eq!(to_rate(f32::NAN, 64), 1);
    }

    #[test]
    fn fold_free_rate_bounds_the_chord_deviation_by_half_the_spacing() {
        // A bend b split into r segments deviates about b/r²: b = 2, spacing 0.02
        // needs √(2 / 0.01) ≈ 14.1 segments.
        assert_eq!(fold_free_rate(2.0, 0.02, 64), 15);
        assert_eq!(fold_free_rate(2.0, 0.02, 8), 8, "capped");
        assert_eq!(fold_free_rate(0.0, 0.02, 64), 1, "straight");
        assert_eq!(fold_free_rate(0.0, 0.0, 64), 1, "straight, no spacing");
        assert_eq!(
            fold_free_rate(1e-3, 0.0, 64),
            64,
            "rows at a vanishing angle"
        );
        assert_eq!(fold_free_rate(1e-3, f32::NAN, 64), 64);
    }

    #[test]
    fn chord_deviation_of_a_circular_arc_is_its_sagitta() {
        // Quarter circle of radius 2: sagitta = r(1 − cos 45°).
        let samples: Vec<Vec3> = (0..CURVE_SAMPLES)
            .map(|i| {
                let a = std::f32::consts::FRAC_PI_2 * i as f32 / (CURVE_SAMPLES - 1) as f32;
                Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 0.0)
            })
            .collect();
        let expected = 2.0 * (1.0 - std::f32::consts::FRAC_PI_4.cos());
        assert!((chord_deviation(&samples) - expected).abs() < 1e-5);
    }

    #[test]
    fn projected_length_matches_pixels_per_unit_face_on() {
        let camera = Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            200,
            100,
        );
        let opts = TessOptions::screen_space(camera.clone());
        let samples: Vec<Vec3> = (0..CURVE_SAMPLES)
            .map(|i| Vec3::new(-0.5 + i as f32 / 4.0, 0.0, 0.0))
            .collect();
        let expected = camera.pixels_per_unit(5.0);
        assert!((curve_segments(&samples, &opts) - expected).abs() < 1e-3 * expected);
    }

    #[test]
    fn length_is_measured_along_the_curve_not_the_chord() {
        // A half circle of diameter 1 between two points 1 apart, seen face-on, against
        // the straight edge between the same points: the curve needs ≈ π/2 times the
        // segments (4 chords of the half circle: 4 sin(π/8) ≈ 1.53).
        let camera = Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            100,
            100,
        );
        let opts = TessOptions::screen_space(camera);
        let arc: Vec<Vec3> = (0..CURVE_SAMPLES)
            .map(|i| {
                let a = std::f32::consts::PI * (1.0 - i as f32 / 4.0);
                Vec3::new(0.5 * a.cos(), 0.5 * a.sin(), 0.0)
            })
            .collect();
        let chord: Vec<Vec3> = (0..CURVE_SAMPLES)
            .map(|i| Vec3::new(-0.5 + i as f32 / 4.0, 0.0, 0.0))
            .collect();
        let ratio = curve_segments(&arc, &opts) / curve_segments(&chord, &opts);
        let expected = 4.0 * (std::f32::consts::PI / 8.0).sin();
        assert!((ratio - expected).abs() < 1e-3, "{ratio} vs {expected}");
    }

    #[test]
    fn behind_the_camera_is_finite_and_coarser() {
        let camera = Camera::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            200,
            100,
        );
        let opts = TessOptions::screen_space(camera.clone());
        let behind: Vec<Vec3> = (0..CURVE_SAMPLES)
            .map(|i| Vec3::new(-0.5 + i as f32 / 4.0, 0.0, 10.0))
            .collect();
        let s = curve_segments(&behind, &opts);
        let expected = camera.pixels_per_unit(5.0) / opts.offscreen;
        assert!(s.is_finite());
        assert!((s - expected).abs() < 1e-3 * expected, "{s} vs {expected}");
    }
}
