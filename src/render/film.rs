//! The film: per-pixel sums of sample values (box filter), their variance and AOVs,
//! turned into images at the end.

use glam::Vec3;

use super::integrator::FirstHit;
use crate::image::{Aov, RgbImage};
use crate::scene::format::AovDesc;

/// Accumulated samples of one pixel. Sums are in f64 so that 10⁶ samples add up exactly
/// enough; the pixel is the mean (a box filter over the pixel area).
#[derive(Clone, Copy, Debug, Default)]
pub struct PixelStats {
    pub sum: [f64; 3],
    pub sum_sq: [f64; 3],
    pub albedo: [f64; 3],
    pub normal: [f64; 3],
    pub depth: f64,
    pub hits: u32,
    pub samples: u32,
}

impl PixelStats {
    pub fn add(&mut self, l: Vec3, first: &FirstHit) {
        // A NaN or infinite sample is a bug upstream; keep it out of the image.
        let l = if l.is_finite() { l } else { Vec3::ZERO };
        for c in 0..3 {
            self.sum[c] += l[c] as f64;
            self.sum_sq[c] += (l[c] as f64) * (l[c] as f64);
            self.albedo[c] += first.albedo[c] as f64;
            self.normal[c] += first.normal[c] as f64;
        }
        if first.depth.is_finite() {
            self.depth += first.depth as f64;
            self.hits += 1;
        }
        self.samples += 1;
    }

    pub fn mean(&self) -> [f32; 3] {
        let n = self.samples.max(1) as f64;
        self.sum.map(|s| (s / n) as f32)
    }

    /// Variance of the mean estimate: sample variance / n.
    pub fn variance_of_mean(&self) -> [f32; 3] {
        let n = self.samples as f64;
        if n < 2.0 {
            return [0.0; 3];
        }
        std::array::from_fn(|c| {
            let mean = self.sum[c] / n;
            let var = ((self.sum_sq[c] / n - mean * mean) * n / (n - 1.0)).max(0.0);
            (var / n) as f32
        })
    }
}

/// Build the beauty image and the requested AOV layers from per-pixel stats (row-major,
/// top row first).
pub fn develop(
    width: u32,
    height: u32,
    pixels: &[PixelStats],
    aovs: &[AovDesc],
) -> (RgbImage, Vec<Aov>) {
    let beauty = RgbImage {
        width,
        height,
        pixels: pixels.iter().map(PixelStats::mean).collect(),
    };
    let rgb = |name: &str, f: &dyn Fn(&PixelStats) -> [f32; 3]| Aov {
        name: name.to_string(),
        channels: vec!["R".into(), "G".into(), "B".into()],
        data: pixels.iter().flat_map(f).collect(),
    };
    let mut layers = Vec::new();
    for aov in aovs {
        let layer = match aov {
            AovDesc::Albedo => rgb("albedo", &|p| {
                let n = p.samples.max(1) as f64;
                p.albedo.map(|a| (a / n) as f32)
            }),
            AovDesc::Normal => rgb("normal", &|p| {
                let v = Vec3::new(p.normal[0] as f32, p.normal[1] as f32, p.normal[2] as f32);
                v.normalize_or_zero().to_array()
            }),
            AovDesc::Variance => rgb("variance", &PixelStats::variance_of_mean),
            AovDesc::Depth => Aov {
                name: "depth".to_string(),
                channels: vec!["Z".into()],
                data: pixels
                    .iter()
                    .map(|p| {
                        if p.hits == 0 {
                            f32::INFINITY
                        } else {
                            (p.depth / p.hits as f64) as f32
                        }
                    })
                    .collect(),
            },
        };
        layers.push(layer);
    }
    (beauty, layers)
}
