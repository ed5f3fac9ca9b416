//! Reading files written by an independent implementation, OpenImageIO 2.4's oiiotool
//! (made by tests/data/image/make_oiio_refs.sh and stored).

use std::path::{Path, PathBuf};

use limn::image::{read_exr_layers, read_image, srgb, RgbImage};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/image")
        .join(name)
}

fn max_diff(a: &RgbImage, b: &RgbImage) -> f32 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs()))
        .fold(0.0, f32::max)
}

/// The float source, clamped to [0, 1] and sRGB-encoded: what OIIO quantised.
fn encoded_source() -> RgbImage {
    let mut img = read_image(&data("oiio_float.exr"), None, false).unwrap();
    for p in &mut img.pixels {
        *p = p.map(|v| srgb::oetf(v.clamp(0.0, 1.0)));
    }
    img
}

#[test]
fn float_exr_corners() {
    let img = read_image(&data("oiio_float.exr"), None, false).unwrap();
    assert_eq!((img.width, img.height), (7, 5));
    // The pattern's corners, exactly; top-left is row 0.
    assert_eq!(img.get(0, 0), [0.0, 0.2, 1.5]);
    assert_eq!(img.get(6, 0), [1.0, 0.0, 0.01]);
    assert_eq!(img.get(0, 4), [0.25, 0.75, 0.5]);
    assert_eq!(img.get(6, 4), [4.0, 0.5, 0.001]);
}

#[test]
fn half_exr_with_layers() {
    let float = read_image(&data("oiio_float.exr"), None, false).unwrap();
    let (beauty, aovs) = read_exr_layers(&data("oiio_layers_half.exr")).unwrap();
    // Half precision: relative error below 2^-11, plus the smallest normal near zero.
    for (h, f) in beauty.pixels.iter().zip(&float.pixels) {
        for c in 0..3 {
            assert!(
                (h[c] - f[c]).abs() <= f[c].abs() * 4.9e-4 + 6.2e-5,
                "{h:?} vs {f:?}"
            );
        }
    }
    let names: Vec<&str> = aovs.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["albedo", "depth"]);
    let albedo = read_image(&data("oiio_layers_half.exr"), Some("albedo"), false).unwrap();
    assert!(albedo
        .pixels
        .iter()
        .all(|p| (p[0] - 0.1).abs() < 1e-4 && (p[2] - 0.3).abs() < 1e-4));
    let depth = read_image(&data("oiio_layers_half.exr"), Some("depth"), false).unwrap();
    assert!(depth.pixels.iter().all(|p| *p == [42.5; 3]));
}

#[test]
fn srgb_png_8_and_16_bit() {
    let src = encoded_source();
    let png16 = read_image(&data("oiio_srgb16.png"), None, true).unwrap();
    // OIIO's own sRGB curve differs from the closed form by under one 16-bit code (measured
    // 1.4e-5 = 0.92 codes); half a code of rounding plus one code of curve.
    assert!(
        max_diff(&png16, &src) <= 1.5 / 65535.0,
        "{}",
        max_diff(&png16, &src)
    );
    let png8 = read_image(&data("oiio_srgb8.png"), None, true).unwrap();
    assert!(
        max_diff(&png8, &src) <= 0.5 / 255.0 + 1e-6,
        "{}",
        max_diff(&png8, &src)
    );
    // Decoded, the 16-bit file gives back the clamped linear source.
    let linear = read_image(&data("oiio_srgb16.png"), None, false).unwrap();
    let mut clamped = read_image(&data("oiio_float.exr"), None, false).unwrap();
    for p in &mut clamped.pixels {
        *p = p.map(|v| v.clamp(0.0, 1.0));
    }
    assert!(max_diff(&linear, &clamped) < 1e-4);
}

#[test]
fn ppm_and_tga_match_the_png() {
    let png8 = read_image(&data("oiio_srgb8.png"), None, true).unwrap();
    for name in ["oiio_srgb8.ppm", "oiio_srgb8.tga", "oiio_srgb8_rle.tga"] {
        let img = read_image(&data(name), None, true).unwrap();
        assert_eq!(img, png8, "{name}");
    }
}
