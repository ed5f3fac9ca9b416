//! Portable FloatMap: `PF` (RGB) or `Pf` (grey), width height, scale (negative = little
//! endian, |scale| ignored), then float32 rows from the BOTTOM row up.

use std::io::Write;
use std::path::Path;

use super::atomic::write_atomically;
use super::{image_error, RgbImage};
use crate::{Error, Result};

/// Writes `img` as little-endian RGB PFM (scale -1).
pub fn write_pfm(path: &Path, img: &RgbImage) -> Result<()> {
    if img.pixels.len() != img.width as usize * img.height as usize || img.pixels.is_empty() {
        return Err(image_error(
            path,
            "image is empty or its pixel count does not match its size",
        ));
    }
    let w = img.width as usize;
    let mut bytes = format!("PF\n{} {}\n-1.0\n", img.width, img.height).into_bytes();
    for row in img.pixels.chunks(w).rev() {
        for p in row {
            for v in p {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    write_atomically(path, |out| {
        out.write_all(&bytes).map_err(|e| Error::io(path, e))
    })
}

/// Reads a PFM (RGB or grey, either endianness) as linear RGB, top row first.
pub fn read_pfm(path: &Path) -> Result<RgbImage> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let mut header = super::ppm::HeaderReader::new(&bytes, path, false);
    let channels = match header.token()? {
        "PF" => 3,
        "Pf" => 1,
        other => {
            return Err(image_error(
                path,
                format!("not a PFM file (magic `{other}`)"),
            ))
        }
    };
    let width = header.unsigned("width")?;
    let height = header.unsigned("height")?;
    let scale: f32 = header
        .token()?
        .parse()
        .map_err(|_| image_error(path, "PFM scale is not a number"))?;
    if scale == 0.0 || !scale.is_finite() {
        return Err(image_error(path, "PFM scale must be a non-zero number"));
    }
    let data = header.data_after_single_whitespace()?;
    let (w, h) = (width as usize, height as usize);
    let expected = w
        .checked_mul(h)
        .and_then(|n| n.checked_mul(channels * 4))
        .ok_or_else(|| image_error(path, format!("size {width}x{height} is too large")))?;
    if data.len() < expected {
        return Err(image_error(
            path,
            format!(
                "PFM data is truncated: {} bytes, expected {expected}",
                data.len()
            ),
        ));
    }
    let little = scale < 0.0;
    let value = |i: usize| {
        let b: [u8; 4] = data[i * 4..i * 4 + 4].try_into().expect("4 bytes");
        if little {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let mut pixels = Vec::with_capacity(w * h);
    for y in 0..h {
        let file_row = h - 1 - y;
        for x in 0..w {
            let base = (file_row * w + x) * channels;
            pixels.push(if channels == 3 {
                [value(base), value(base + 1), value(base + 2)]
            } else {
                [value(base); 3]
            });
        }
    }
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}
