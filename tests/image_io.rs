//! Round trips for every image format, hand-made files for the byte-level conventions
//! (PFM row order and endianness, PPM maxval, TGA origin and RLE), and the error paths.

use std::path::Path;

use limn::image::{
    read_exr_layers, read_image, write_by_extension, write_exr, write_pfm, write_png, write_ppm,
    Aov, PngOptions, RgbImage, Tonemap,
};
use limn::Error;

/// A small image with distinct values in every pixel and channel, inside [0, 1].
fn gradient(w: u32, h: u32) -> RgbImage {
    let pixels = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            [x / w as f32, y / h as f32, ((x + 2.0 * y) % 7.0) / 7.0]
        })
        .collect();
    RgbImage::from_pixels(w, h, pixels).unwrap()
}

fn max_diff(a: &RgbImage, b: &RgbImage) -> f32 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs()))
        .fold(0.0, f32::max)
}

#[test]
fn exr_round_trip_with_aovs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.exr");
    let mut beauty = gradient(5, 3);
    beauty.pixels[4] = [12.5, -0.25, 1e-6]; // HDR, negative, tiny: float32 keeps them exactly
    let albedo = Aov {
        name: "albedo".into(),
        channels: vec!["R".into(), "G".into(), "B".into()],
        data: (0..45).map(|i| i as f32 * 0.1).collect(),
    };
    let depth = Aov {
        name: "depth".into(),
        channels: vec!["Z".into()],
        data: (0..15).map(|i| 100.0 + i as f32).collect(),
    };
    write_exr(&path, &beauty, &[albedo.clone(), depth.clone()]).unwrap();
    let (b, aovs) = read_exr_layers(&path).unwrap();
    assert_eq!(b, beauty);
    assert_eq!(aovs.len(), 2);
    assert_eq!(aovs[0], albedo);
    assert_eq!(aovs[1], depth);

    let a = read_image(&path, Some("albedo"), false).unwrap();
    assert_eq!(a.get(1, 0), [0.3, 0.4, 0.5]);
    let z = read_image(&path, Some("depth"), false).unwrap();
    assert_eq!(z.get(2, 1), [107.0; 3]);
    match read_image(&path, Some("normal"), false) {
        Err(Error::Image { message, .. }) => {
            assert!(message.contains("albedo") && message.contains("depth"))
        }
        other => panic!("expected an image error, got {other:?}"),
    }
}

#[test]
fn exr_rejects_bad_aov() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.exr");
    let aov = Aov {
        name: "variance".into(),
        channels: vec!["R".into(), "G".into(), "B".into()],
        data: vec![0.0; 7],
    };
    let err = write_exr(&path, &gradient(2, 2), &[aov]).unwrap_err();
    assert!(err.to_string().contains("variance"), "{err}");
    assert!(!path.exists());
}

#[test]
fn png_8_and_16_bit_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let img = gradient(7, 4);
    for (bits, tol) in [(8u8, 0.5f32 / 255.0), (16, 0.5 / 65535.0)] {
        let path = dir.path().join(format!("a{bits}.png"));
        let opts = PngOptions {
            bit_depth: bits,
            ..Default::default()
        };
        write_png(&path, &img, &opts).unwrap();
        // Raw read: sRGB codes; their error is the quantisation step.
        let raw = read_image(&path, None, true).unwrap();
        let encoded = RgbImage {
            pixels: img
                .pixels
                .iter()
                .map(|p| p.map(limn::image::srgb::oetf))
                .collect(),
            ..img.clone()
        };
        assert!(max_diff(&raw, &encoded) <= tol * 1.001, "{bits} bit");
        // Decoded read: linear again. The decode's slope is largest at 1: 2.4/1.055 = 2.275.
        let linear = read_image(&path, None, false).unwrap();
        assert!(
            max_diff(&linear, &img) <= tol * 2.275 * 1.001,
            "{bits} bit decoded"
        );
    }
}

#[test]
fn png_code_values_are_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("codes.png");
    // 0.5 linear -> 0.735357 sRGB -> code 188; 0.18 -> 0.461356 -> 118; 2.0 clamps to 255.
    let img = RgbImage::from_pixels(1, 1, vec![[0.5, 0.18, 2.0]]).unwrap();
    write_png(&path, &img, &PngOptions::default()).unwrap();
    let raw = read_image(&path, None, true).unwrap();
    assert_eq!(
        raw.get(0, 0).map(|v| (v * 255.0).round() as u32),
        [188, 118, 255]
    );
    // Exposure -1 stop halves: 1.0 -> 0.5 -> 188. Filmic(1.0) = 2.54/3.16 -> sRGB 0.90823 -> 232.
    let img = RgbImage::from_pixels(1, 1, vec![[1.0, 1.0, 1.0]]).unwrap();
    let opts = PngOptions {
        exposure: -1.0,
        ..Default::default()
    };
    write_png(&path, &img, &opts).unwrap();
    assert_eq!(
        (read_image(&path, None, true).unwrap().get(0, 0)[0] * 255.0).round(),
        188.0
    );
    let opts = PngOptions {
        tonemap: Tonemap::Filmic,
        ..Default::default()
    };
    write_png(&path, &img, &opts).unwrap();
    let expected = (limn::image::srgb::oetf(2.54 / 3.16) * 255.0).round();
    assert_eq!(expected, 232.0);
    assert_eq!(
        (read_image(&path, None, true).unwrap().get(0, 0)[0] * 255.0).round(),
        expected
    );
}

#[test]
fn pfm_round_trip_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.pfm");
    let mut img = gradient(4, 3);
    img.pixels[0] = [1e9, -3.5, 0.1];
    write_pfm(&path, &img).unwrap();
    assert_eq!(read_image(&path, None, false).unwrap(), img);
    // Written little endian, bottom row first.
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.starts_with(b"PF\n4 3\n-1.0\n"));
    let data = &bytes[b"PF\n4 3\n-1.0\n".len()..];
    let first = f32::from_le_bytes(data[0..4].try_into().unwrap());
    assert_eq!(first, img.get(0, 2)[0]);
}

#[test]
fn pfm_big_endian_grey_bottom_to_top() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("be.pfm");
    // 2x2 grey, positive scale = big endian. File rows: bottom (1, 2), then top (3, 4).
    let mut bytes = b"Pf\n2 2\n1.0\n".to_vec();
    for v in [1.0f32, 2.0, 3.0, 4.0] {
        bytes.extend_from_slice(&v.to_be_bytes());
    }
    std::fs::write(&path, &bytes).unwrap();
    let img = read_image(&path, None, false).unwrap();
    assert_eq!(img.pixels, vec![[3.0; 3], [4.0; 3], [1.0; 3], [2.0; 3]]);
    // Truncated data is an error naming the file.
    std::fs::write(&path, &bytes[..bytes.len() - 1]).unwrap();
    let err = read_image(&path, None, false).unwrap_err();
    assert!(
        err.to_string().contains("be.pfm") && err.to_string().contains("truncated"),
        "{err}"
    );
}

#[test]
fn ppm_round_trip_and_hand_made_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.ppm");
    let img = gradient(6, 5);
    write_ppm(&path, &img).unwrap();
    assert!(
        max_diff(&read_image(&path, None, false).unwrap(), &img) <= 0.5 / 255.0 * 2.275 * 1.001
    );

    // P3 ASCII with comments, maxval 255, raw read.
    let p3 = dir.path().join("ascii.ppm");
    std::fs::write(
        &p3,
        "P3\n# a comment\n2 1 # trailing\n255\n255 0 51\n0 102 255\n",
    )
    .unwrap();
    let raw = read_image(&p3, None, true).unwrap();
    assert_eq!(raw.pixels, vec![[1.0, 0.0, 0.2], [0.0, 0.4, 1.0]]);
    let decoded = read_image(&p3, None, false).unwrap();
    assert!((decoded.get(0, 0)[2] - limn::image::srgb::eotf(0.2)).abs() < 1e-7);

    // P6 with maxval 65535: two bytes per sample, big endian.
    let p6 = dir.path().join("deep.ppm");
    let mut bytes = b"P6\n1 1\n65535\n".to_vec();
    for v in [65535u16, 0, 32768] {
        bytes.extend_from_slice(&v.to_be_bytes());
    }
    std::fs::write(&p6, &bytes).unwrap();
    let raw = read_image(&p6, None, true).unwrap();
    assert_eq!(raw.get(0, 0), [1.0, 0.0, 32768.0 / 65535.0]);

    // Sample above maxval.
    std::fs::write(&p3, "P3 1 1 100 101 0 0").unwrap();
    assert!(read_image(&p3, None, true)
        .unwrap_err()
        .to_string()
        .contains("maxval"));
}

#[test]
fn tga_uncompressed_and_rle() {
    let dir = tempfile::tempdir().unwrap();
    let header = |ty: u8, descriptor: u8| {
        let mut h = vec![0u8; 18];
        h[2] = ty;
        h[12] = 2; // width 2
        h[14] = 2; // height 2
        h[16] = 24;
        h[17] = descriptor;
        h
    };
    // Uncompressed, bottom-left origin: the first stored row is the bottom one. BGR order.
    let mut bytes = header(2, 0);
    bytes.extend_from_slice(&[0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255]);
    let path = dir.path().join("a.tga");
    std::fs::write(&path, &bytes).unwrap();
    let img = read_image(&path, None, true).unwrap();
    assert_eq!(
        img.pixels,
        vec![
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0]
        ]
    );
    // RLE, top-left origin: a run of 3 red then one raw white.
    let mut bytes = header(10, 0x20);
    bytes.extend_from_slice(&[0x82, 0, 0, 255, 0x00, 255, 255, 255]);
    std::fs::write(&path, &bytes).unwrap();
    let img = read_image(&path, None, true).unwrap();
    assert_eq!(
        img.pixels,
        vec![[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0; 3]]
    );
}

#[test]
fn write_by_extension_dispatches_and_rejects_unknown() {
    let dir = tempfile::tempdir().unwrap();
    let img = gradient(3, 2);
    for ext in ["exr", "png", "pfm", "ppm"] {
        let path = dir.path().join(format!("x.{ext}"));
        write_by_extension(&path, &img, &[], &PngOptions::default()).unwrap();
        assert!(
            max_diff(&read_image(&path, None, false).unwrap(), &img) < 0.005,
            "{ext}"
        );
    }
    let err = write_by_extension(&dir.path().join("x.jpg"), &img, &[], &PngOptions::default())
        .unwrap_err();
    assert!(err.to_string().contains(".jpg"), "{err}");
    assert_eq!(err.exit_code(), 2);
    // Only the written files remain: no temporaries are left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 4, "{names:?}");
}

#[test]
fn unwritable_path_is_an_io_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no-such-dir").join("out.png");
    let err = write_by_extension(&path, &gradient(2, 2), &[], &PngOptions::default()).unwrap_err();
    match &err {
        Error::Io { path: p, .. } => assert_eq!(p, &path),
        other => panic!("expected Io, got {other:?}"),
    }
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("out.png"));
}

#[test]
fn failed_write_keeps_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("keep.exr");
    write_exr(&path, &gradient(2, 2), &[]).unwrap();
    let before = std::fs::read(&path).unwrap();
    let bad = Aov {
        name: "x".into(),
        channels: vec!["Y".into()],
        data: vec![1.0],
    };
    assert!(write_exr(&path, &gradient(2, 2), &[bad]).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn missing_and_corrupt_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["exr", "png", "pfm", "ppm", "tga"] {
        let missing = dir.path().join(format!("missing.{ext}"));
        assert!(
            matches!(read_image(&missing, None, false), Err(Error::Io { .. })),
            "{ext}"
        );
        let corrupt = dir.path().join(format!("corrupt.{ext}"));
        std::fs::write(&corrupt, b"garbage").unwrap();
        let err = read_image(&corrupt, None, false).unwrap_err();
        assert!(err.to_string().contains(&format!("corrupt.{ext}")), "{err}");
    }
    assert!(read_image(Path::new("x.png"), Some("albedo"), false).is_err());
}

#[test]
fn absurd_header_sizes_are_errors_not_allocations() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[u8]); 4] = [
        ("huge.ppm", b"P6\n4000000000 4000000000\n255\n\x00\x00\x00"),
        ("huge_ascii.ppm", b"P3 4000000000 4000000000 255 0 0 0"),
        (
            "huge.pfm",
            b"PF\n4000000000 4000000000\n-1.0\n\x00\x00\x00\x00",
        ),
        ("zero.ppm", b"P6\n0 1\n255\n"),
    ];
    for (name, bytes) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        let err = read_image(&path, None, true).unwrap_err();
        assert!(err.to_string().contains(name), "{err}");
    }
}
