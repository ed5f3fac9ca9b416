//! Display encoding of linear radiance: exposure, tone curve, sRGB OETF, quantisation.

use super::srgb;

/// The tone curve applied after exposure and before the sRGB OETF.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp to [0, 1]: values stay linear up to white.
    #[default]
    Clamp,
    /// Narkowicz's 2015 rational fit of the ACES RRT+ODT filmic curve,
    /// `x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14)`, per channel, clamped to [0, 1]
    /// (no 0.6 pre-scale: brightness is the exposure's job).
    Filmic,
}

impl Tonemap {
    pub fn apply(self, x: f32) -> f32 {
        let x = if x.is_nan() { 0.0 } else { x.max(0.0) };
        match self {
            Tonemap::Clamp => x.min(1.0),
            Tonemap::Filmic => {
                if x.is_infinite() {
                    return 1.0;
                }
                (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
            }
        }
    }
}

/// How a linear image becomes display values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PngOptions {
    /// Exposure in stops: values are multiplied by 2^exposure before the tone curve.
    pub exposure: f32,
    pub tonemap: Tonemap,
    /// 8 or 16.
    pub bit_depth: u8,
}

impl Default for PngOptions {
    fn default() -> Self {
        PngOptions {
            exposure: 0.0,
            tonemap: Tonemap::Clamp,
            bit_depth: 8,
        }
    }
}

impl PngOptions {
    /// Linear value → sRGB-encoded display value in [0, 1].
    pub fn encode(&self, linear: f32) -> f32 {
        srgb::oetf(self.tonemap.apply(linear * self.exposure.exp2()))
    }

    /// Linear value → integer code in [0, max_code], rounded to nearest.
    pub fn quantize(&self, linear: f32, max_code: u32) -> u32 {
        (self.encode(linear) * max_code as f32 + 0.5)
            .floor()
            .min(max_code as f32) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filmic_closed_form() {
        // x = 1: 2.54 / 3.16
        assert!((Tonemap::Filmic.apply(1.0) - 2.54 / 3.16).abs() < 1e-6);
        // x = 0.18: 0.18(0.4518 + 0.03) / (0.18(0.4374 + 0.59) + 0.14)
        let x = 0.18f32;
        let expected = x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14);
        assert!((Tonemap::Filmic.apply(x) - expected).abs() < 1e-7);
        assert_eq!(Tonemap::Filmic.apply(0.0), 0.0);
        assert_eq!(Tonemap::Filmic.apply(1e9), 1.0);
        assert_eq!(Tonemap::Filmic.apply(f32::INFINITY), 1.0);
        assert_eq!(Tonemap::Filmic.apply(f32::NAN), 0.0);
        // Monotone.
        let mut prev = 0.0;
        for i in 1..2000 {
            let y = Tonemap::Filmic.apply(i as f32 * 0.01);
            assert!(y >= prev);
            prev = y;
        }
    }

    #[test]
    fn exposure_is_stops() {
        let opts = PngOptions {
            exposure: 1.0,
            ..Default::default()
        };
        assert!((opts.encode(0.25) - srgb::oetf(0.5)).abs() < 1e-7);
        let opts = PngOptions {
            exposure: -2.0,
            ..Default::default()
        };
        assert!((opts.encode(1.0) - srgb::oetf(0.25)).abs() < 1e-7);
        assert_eq!(opts.quantize(-1.0, 255), 0);
        assert_eq!(PngOptions::default().quantize(7.0, 255), 255);
        assert_eq!(PngOptions::default().quantize(1.0, 65535), 65535);
    }
}
