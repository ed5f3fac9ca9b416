//! The sRGB transfer functions (IEC 61966-2-1), piecewise: linear toe, 2.4 power.

/// Linear → sRGB-encoded (the OETF). Input is expected in [0, 1].
pub fn oetf(linear: f32) -> f32 {
    if linear <= 0.003_130_8 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB-encoded → linear (the inverse of [`oetf`]).
pub fn eotf(encoded: f32) -> f32 {
    if encoded <= 0.040_45 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_values() {
        // Below the knee the curve is the line 12.92 x.
        assert!((oetf(0.001) - 0.012_92).abs() < 1e-8);
        assert!((eotf(0.012_92) - 0.001).abs() < 1e-9);
        // 1.055 * 0.5^(1/2.4) - 0.055 = 0.735356983...
        assert!((oetf(0.5) - 0.735_357).abs() < 1e-6);
        // ((0.5 + 0.055) / 1.055)^2.4 = 0.214041140...
        assert!((eotf(0.5) - 0.214_041_14).abs() < 1e-6);
        assert!((oetf(1.0) - 1.0).abs() < 1e-6);
        assert_eq!(oetf(0.0), 0.0);
        // 18% grey encodes to 0.46135612...
        assert!((oetf(0.18) - 0.461_356_1).abs() < 1e-6);
    }

    #[test]
    fn round_trip() {
        for i in 0..=1000 {
            let x = i as f32 / 1000.0;
            assert!((eotf(oetf(x)) - x).abs() < 1e-6, "{x}");
        }
    }

    #[test]
    fn continuous_at_the_knee() {
        let a = 12.92 * 0.003_130_8f32;
        let b = 1.055 * 0.003_130_8f32.powf(1.0 / 2.4) - 0.055;
        assert!((a - b).abs() < 1e-6);
    }
}
