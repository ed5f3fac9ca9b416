//! PNG via the `image` crate (png feature only): sRGB-encoded 8- or 16-bit RGB.

use std::path::Path;

use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};

use super::atomic::write_atomically;
use super::{image_error, PngOptions, RgbImage};
use crate::Result;

/// Writes `img` as RGB PNG after exposure, tonemap and the sRGB OETF.
pub fn write_png(path: &Path, img: &RgbImage, opts: &PngOptions) -> Result<()> {
    if img.pixels.len() != img.width as usize * img.height as usize || img.pixels.is_empty() {
        return Err(image_error(
            path,
            "image is empty or its pixel count does not match its size",
        ));
    }
    let (bytes, color) = match opts.bit_depth {
        8 => (
            img.pixels
                .iter()
                .flat_map(|p| p.map(|v| opts.quantize(v, 255) as u8))
                .collect::<Vec<u8>>(),
            ExtendedColorType::Rgb8,
        ),
        // The encoder takes 16-bit samples in native byte order.
        16 => (
            img.pixels
                .iter()
                .flat_map(|p| p.map(|v| opts.quantize(v, 65535) as u16))
                .flat_map(u16::to_ne_bytes)
                .collect::<Vec<u8>>(),
            ExtendedColorType::Rgb16,
        ),
        other => {
            return Err(image_error(
                path,
                format!("PNG bit depth {other}; expected 8 or 16"),
            ))
        }
    };
    write_atomically(path, |out| {
        PngEncoder::new(out)
            .write_image(&bytes, img.width, img.height, color)
            .map_err(|e| image_error(path, format!("PNG encoding failed: {e}")))
    })
}

/// Writes already display-encoded 8-bit RGB samples (`width * height * 3` bytes, rows
/// top first) as PNG, unchanged: for images made of sRGB colours, such as heatmaps.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    if rgb.len() != width as usize * height as usize * 3 || rgb.is_empty() {
        return Err(image_error(
            path,
            "image is empty or its byte count does not match its size",
        ));
    }
    write_atomically(path, |out| {
        PngEncoder::new(out)
            .write_image(rgb, width, height, ExtendedColorType::Rgb8)
            .map_err(|e| image_error(path, format!("PNG encoding failed: {e}")))
    })
}

/// Reads a PNG (any colour type, 8 or 16 bit) as RGB in [0, 1], still sRGB-encoded;
/// alpha is dropped, grey replicated.
pub fn read_png(path: &Path) -> Result<RgbImage> {
    let reader = image::ImageReader::open(path)
        .map_err(|e| crate::Error::io(path, e))?
        .with_guessed_format()
        .map_err(|e| crate::Error::io(path, e))?;
    let decoded = reader
        .decode()
        .map_err(|e| image_error(path, format!("cannot decode PNG: {e}")))?;
    let rgb = decoded.to_rgb32f();
    let (width, height) = rgb.dimensions();
    let pixels = rgb.pixels().map(|p| p.0).collect();
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}
