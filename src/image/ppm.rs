//! Netpbm PPM/PGM: `P6`/`P5` binary (1 byte per sample if maxval < 256, else 2 bytes big
//! endian) and `P3`/`P2` ASCII. Samples are display-encoded (sRGB here), top row first.

use std::io::Write;
use std::path::Path;

use super::atomic::write_atomically;
use super::{image_error, PngOptions, RgbImage};
use crate::{Error, Result};

/// Writes `img` as 8-bit binary PPM: clamp, sRGB OETF.
pub fn write_ppm(path: &Path, img: &RgbImage) -> Result<()> {
    write_ppm_with(
        path,
        img,
        &PngOptions {
            bit_depth: 8,
            ..Default::default()
        },
    )
}

/// Writes `img` as binary PPM with `opts`' exposure and tonemap; bit depth 16 gives
/// maxval 65535.
pub fn write_ppm_with(path: &Path, img: &RgbImage, opts: &PngOptions) -> Result<()> {
    if img.pixels.len() != img.width as usize * img.height as usize || img.pixels.is_empty() {
        return Err(image_error(
            path,
            "image is empty or its pixel count does not match its size",
        ));
    }
    let maxval: u32 = match opts.bit_depth {
        8 => 255,
        16 => 65535,
        other => {
            return Err(image_error(
                path,
                format!("PPM bit depth {other}; expected 8 or 16"),
            ))
        }
    };
    let mut bytes = format!("P6\n{} {}\n{maxval}\n", img.width, img.height).into_bytes();
    for p in &img.pixels {
        for v in p {
            let q = opts.quantize(*v, maxval);
            if maxval == 255 {
                bytes.push(q as u8);
            } else {
                bytes.extend_from_slice(&(q as u16).to_be_bytes());
            }
        }
    }
    write_atomically(path, |out| {
        out.write_all(&bytes).map_err(|e| Error::io(path, e))
    })
}

/// Reads a PPM/PGM as RGB in [0, 1] (sample / maxval), still display-encoded.
pub fn read_ppm(path: &Path) -> Result<RgbImage> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let mut header = HeaderReader::new(&bytes, path, true);
    let magic = header.token()?.to_string();
    let (channels, ascii) = match magic.as_str() {
        "P6" => (3, false),
        "P3" => (3, true),
        "P5" => (1, false),
        "P2" => (1, true),
        other => {
            return Err(image_error(
                path,
                format!("not a PPM/PGM file (magic `{other}`)"),
            ))
        }
    };
    let width = header.unsigned("width")?;
    let height = header.unsigned("height")?;
    let maxval = header.unsigned("maxval")?;
    if maxval == 0 || maxval > 65535 {
        return Err(image_error(
            path,
            format!("maxval {maxval} outside 1..=65535"),
        ));
    }
    let count = (width as usize)
        .checked_mul(height as usize)
        .and_then(|n| n.checked_mul(channels))
        .ok_or_else(|| image_error(path, format!("size {width}x{height} is too large")))?;
    // Every sample takes at least one byte (binary) or two (ASCII digit and separator), so
    // a header larger than the file is truncated or corrupt: reject before allocating.
    if count > bytes.len() {
        return Err(image_error(
            path,
            format!(
                "data is truncated: {width}x{height} needs more than the file's {} bytes",
                bytes.len()
            ),
        ));
    }
    let mut samples = Vec::with_capacity(count);
    if ascii {
        for i in 0..count {
            let v = header.token().map_err(|_| {
                image_error(
                    path,
                    format!("ASCII data ends after {i} of {count} samples"),
                )
            })?;
            let v: u32 = v
                .parse()
                .map_err(|_| image_error(path, format!("sample {i} `{v}` is not an integer")))?;
            samples.push(v);
        }
    } else {
        let data = header.data_after_single_whitespace()?;
        let size = if maxval < 256 { 1 } else { 2 };
        if data.len() < count * size {
            return Err(image_error(
                path,
                format!(
                    "data is truncated: {} bytes, expected {}",
                    data.len(),
                    count * size
                ),
            ));
        }
        for i in 0..count {
            samples.push(if size == 1 {
                data[i] as u32
            } else {
                u16::from_be_bytes([data[2 * i], data[2 * i + 1]]) as u32
            });
        }
    }
    if let Some(i) = samples.iter().position(|&s| s > maxval) {
        return Err(image_error(
            path,
            format!("sample {i} exceeds maxval {maxval}"),
        ));
    }
    let max = maxval as f32;
    let pixels = samples
        .chunks(channels)
        .map(|s| {
            if channels == 3 {
                [s[0] as f32 / max, s[1] as f32 / max, s[2] as f32 / max]
            } else {
                [s[0] as f32 / max; 3]
            }
        })
        .collect();
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}

/// Whitespace-separated header tokens of Netpbm-style files (`#` comments optional).
pub(super) struct HeaderReader<'a> {
    bytes: &'a [u8],
    pos: usize,
    path: &'a Path,
    comments: bool,
}

impl<'a> HeaderReader<'a> {
    pub fn new(bytes: &'a [u8], path: &'a Path, comments: bool) -> Self {
        HeaderReader {
            bytes,
            pos: 0,
            path,
            comments,
        }
    }

    pub fn token(&mut self) -> Result<&'a str> {
        loop {
            while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
            if self.comments && self.pos < self.bytes.len() && self.bytes[self.pos] == b'#' {
                while self.pos < self.bytes.len() && self.bytes[self.pos] != b'\n' {
                    self.pos += 1;
                }
                continue;
            }
            break;
        }
        let start = self.pos;
        while self.pos < self.bytes.len() && !self.bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(image_error(self.path, "header ends early"));
        }
        std::str::from_utf8(&self.bytes[start..self.pos])
            .map_err(|_| image_error(self.path, "header is not ASCII"))
    }

    pub fn unsigned(&mut self, what: &str) -> Result<u32> {
        let t = self.token()?;
        match t.parse::<u32>() {
            Ok(v) if v > 0 => Ok(v),
            _ => Err(image_error(
                self.path,
                format!("{what} `{t}` is not a positive integer"),
            )),
        }
    }

    /// The binary payload: everything after the one whitespace byte ending the header.
    pub fn data_after_single_whitespace(&mut self) -> Result<&'a [u8]> {
        match self.bytes.get(self.pos) {
            Some(b) if b.is_ascii_whitespace() => Ok(&self.bytes[self.pos + 1..]),
            _ => Err(image_error(self.path, "no data after the header")),
        }
    }
}
