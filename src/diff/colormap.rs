//! Colour maps for error images: perceptually uniform sequential maps from matplotlib.
//! Magma is also the map of NVIDIA's FLIP tool.

use super::colormap_data::{MAGMA, VIRIDIS};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Colormap {
    Magma,
    Viridis,
}

impl Colormap {
    fn table(self) -> &'static [[u8; 3]; 256] {
        match self {
            Colormap::Magma => &MAGMA,
            Colormap::Viridis => &VIRIDIS,
        }
    }

    /// The sRGB colour of `t` in [0, 1] (clamped; NaN maps to the top), quantised to the
    /// nearest of 256 entries as FLIP's tool does.
    pub fn color(self, t: f32) -> [u8; 3] {
        let t = if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) };
        self.table()[(t * 255.0 + 0.5) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative luminance of an sRGB colour (linearised, Rec. 709 weights).
    fn luminance(c: [u8; 3]) -> f32 {
        let l = c.map(|v| crate::image::srgb::eotf(v as f32 / 255.0));
        0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2]
    }

    #[test]
    fn maps_are_monotone_in_luminance_and_have_known_ends() {
        for map in [Colormap::Magma, Colormap::Viridis] {
            let t = map.table();
            // 8-bit rounding leaves neighbours nearly equal; over 8 entries it must rise.
            for i in 8..256 {
                assert!(luminance(t[i]) > luminance(t[i - 8]), "{map:?} {i}");
                assert!(
                    luminance(t[i - 7]) > luminance(t[i - 8]) - 1e-3,
                    "{map:?} {i}"
                );
            }
        }
        // Magma runs from near-black to a pale yellow, viridis from purple to yellow.
        assert!(luminance(Colormap::Magma.color(0.0)) < 0.01);
        assert_eq!(Colormap::Viridis.color(0.0), [68, 1, 84]);
        assert_eq!(Colormap::Viridis.color(1.0), [253, 231, 37]);
        assert_eq!(Colormap::Magma.color(f32::NAN), Colormap::Magma.color(1.0));
    }
}
