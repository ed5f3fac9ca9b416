//! Truevision TGA reader: uncompressed (type 2, 3) and run-length (10, 11) true-colour or
//! grey, 8/24/32 bits per pixel, either vertical origin. Embree's tutorials write these.

use std::path::Path;

use super::{image_error, RgbImage};
use crate::{Error, Result};

/// Reads a TGA as RGB in [0, 1], still display-encoded; alpha is dropped.
pub fn read_tga(path: &Path) -> Result<RgbImage> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if bytes.len() < 18 {
        return Err(image_error(path, "TGA header is truncated"));
    }
    let id_len = bytes[0] as usize;
    let colour_map_type = bytes[1];
    let image_type = bytes[2];
    let map_len = u16::from_le_bytes([bytes[5], bytes[6]]) as usize;
    let map_entry_bits = bytes[7] as usize;
    let width = u16::from_le_bytes([bytes[12], bytes[13]]) as u32;
    let height = u16::from_le_bytes([bytes[14], bytes[15]]) as u32;
    let bpp = bytes[16] as usize;
    let top_origin = bytes[17] & 0x20 != 0;
    let (grey, rle) = match image_type {
        2 => (false, false),
        3 => (true, false),
        10 => (false, true),
        11 => (true, true),
        other => {
            return Err(image_error(
                path,
                format!("TGA image type {other} is not supported (2, 3, 10, 11 are)"),
            ))
        }
    };
    let bytes_pp = match (grey, bpp) {
        (true, 8) => 1,
        (false, 24) => 3,
        (false, 32) => 4,
        _ => {
            return Err(image_error(
                path,
                format!("TGA with {bpp} bits per pixel is not supported"),
            ))
        }
    };
    if width == 0 || height == 0 {
        return Err(image_error(path, "TGA has zero size"));
    }
    let map_bytes = if colour_map_type == 1 {
        map_len * map_entry_bits.div_ceil(8)
    } else {
        0
    };
    let mut pos = 18 + id_len + map_bytes;
    let count = width as usize * height as usize;
    let mut raw: Vec<u8> = Vec::with_capacity(count * bytes_pp);
    let truncated = || image_error(path, "TGA pixel data is truncated");
    if rle {
        while raw.len() < count * bytes_pp {
            let header = *bytes.get(pos).ok_or_else(truncated)?;
            pos += 1;
            let run = (header & 0x7f) as usize + 1;
            if header & 0x80 != 0 {
                let px = bytes.get(pos..pos + bytes_pp).ok_or_else(truncated)?;
                pos += bytes_pp;
                for _ in 0..run {
                    raw.extend_from_slice(px);
                }
            } else {
                let px = bytes.get(pos..pos + run * bytes_pp).ok_or_else(truncated)?;
                pos += run * bytes_pp;
                raw.extend_from_slice(px);
            }
        }
        raw.truncate(count * bytes_pp);
    } else {
        raw.extend_from_slice(
            bytes
                .get(pos..pos + count * bytes_pp)
                .ok_or_else(truncated)?,
        );
    }
    let (w, h) = (width as usize, height as usize);
    let mut pixels = Vec::with_capacity(count);
    for y in 0..h {
        let file_row = if top_origin { y } else { h - 1 - y };
        for x in 0..w {
            let p = &raw[(file_row * w + x) * bytes_pp..][..bytes_pp];
            let s = |v: u8| v as f32 / 255.0;
            // True-colour samples are stored B, G, R(, A).
            pixels.push(if grey {
                [s(p[0]); 3]
            } else {
                [s(p[2]), s(p[1]), s(p[0])]
            });
        }
    }
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}
