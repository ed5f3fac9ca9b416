//! Image I/O: linear-RGB frame buffers, EXR (with AOV layers), PNG, PFM, PPM and TGA,
//! display encoding (exposure, tonemap, sRGB OETF).
//!
//! Conventions: pixels are linear RGB, row-major, top row first. Display formats (PNG,
//! PPM, TGA) hold sRGB-encoded values and are decoded to linear on read unless `raw`.
//! Float formats (EXR, PFM) hold linear values as they are. Every write goes to a
//! temporary file in the destination directory and is renamed into place.

pub mod atomic;
mod exr_io;
mod pfm;
mod png_io;
mod ppm;
pub mod sheet;
pub mod srgb;
mod tga;
pub mod tonemap;

use std::path::Path;

use crate::{Error, Result};

pub use exr_io::{read_exr_layers, write_exr};
pub use pfm::{read_pfm, write_pfm};
pub use png_io::{read_png, write_png, write_png_rgb8};
pub use ppm::{read_ppm, write_ppm, write_ppm_with};
pub use tga::read_tga;
pub use tonemap::{PngOptions, Tonemap};

/// Linear RGB, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 3]>,
}

impl RgbImage {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        RgbImage {
            width,
            height,
            pixels: vec![[0.0; 3]; width as usize * height as usize],
        }
    }

    /// Builds an image from `width * height` pixels; `None` if the count is wrong.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<[f32; 3]>) -> Option<Self> {
        (pixels.len() == width as usize * height as usize).then_some(RgbImage {
            width,
            height,
            pixels,
        })
    }

    pub fn get(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    pub fn set(&mut self, x: u32, y: u32, rgb: [f32; 3]) {
        let w = self.width as usize;
        self.pixels[y as usize * w + x as usize] = rgb;
    }

    pub fn pixel_count(&self) -> usize {
        self.pixels.len()
    }
}

/// An extra EXR layer (AOV): `channels` e.g. `["R","G","B"]` or `["Z"]`; `data`
/// interleaved, `width * height * channels.len()` values, same pixel order as [`RgbImage`].
#[derive(Clone, Debug, PartialEq)]
pub struct Aov {
    pub name: String,
    pub channels: Vec<String>,
    pub data: Vec<f32>,
}

impl Aov {
    /// The AOV as an RGB image: R,G,B channels by name, a single channel replicated to grey.
    /// `None` if it has neither shape.
    pub fn to_rgb(&self, width: u32, height: u32) -> Option<RgbImage> {
        let n = self.channels.len();
        let count = width as usize * height as usize;
        if n == 0 || self.data.len() != count * n {
            return None;
        }
        let index = |name: &str| {
            self.channels
                .iter()
                .position(|c| c.eq_ignore_ascii_case(name))
        };
        let rgb = match (index("R"), index("G"), index("B")) {
            (Some(r), Some(g), Some(b)) => [r, g, b],
            _ if n == 1 => [0, 0, 0],
            _ => return None,
        };
        let pixels = (0..count)
            .map(|i| {
                let p = &self.data[i * n..(i + 1) * n];
                [p[rgb[0]], p[rgb[1]], p[rgb[2]]]
            })
            .collect();
        RgbImage::from_pixels(width, height, pixels)
    }
}

/// The lower-case file extension of `path`, or an error naming the path.
fn extension(path: &Path) -> Result<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .ok_or_else(|| Error::Image {
            path: path.to_path_buf(),
            message: "no file extension; expected .exr, .png, .pfm or .ppm".into(),
        })
}

/// Writes `beauty` in the format named by the extension: `.exr` (float32, with `aovs`),
/// `.png` (`png` options), `.pfm`, `.ppm` (8-bit, `png` exposure and tonemap).
/// AOVs are dropped for formats other than EXR.
pub fn write_by_extension(
    path: &Path,
    beauty: &RgbImage,
    aovs: &[Aov],
    png: &PngOptions,
) -> Result<()> {
    match extension(path)?.as_str() {
        "exr" => write_exr(path, beauty, aovs),
        "png" => write_png(path, beauty, png),
        "pfm" => write_pfm(path, beauty),
        "ppm" => write_ppm_with(path, beauty, png),
        other => Err(Error::Image {
            path: path.to_path_buf(),
            message: format!(
                "unknown image extension `.{other}`; expected .exr, .png, .pfm or .ppm"
            ),
        }),
    }
}

/// Reads any supported image as linear RGB. `layer` selects an EXR layer (e.g. `albedo`,
/// `variance`; `None` is the beauty R,G,B); it is an error for other formats. `raw` skips
/// the sRGB decode of display formats (for files that hold linear values, e.g. Embree's
/// PPM/TGA output or POV-Ray's `File_Gamma=1.0` PNGs).
pub fn read_image(path: &Path, layer: Option<&str>, raw: bool) -> Result<RgbImage> {
    let ext = extension(path)?;
    if layer.is_some() && ext != "exr" {
        return Err(Error::Image {
            path: path.to_path_buf(),
            message: format!("layers exist only in EXR files, not `.{ext}`"),
        });
    }
    let mut img = match ext.as_str() {
        "exr" => {
            let (beauty, aovs) = read_exr_layers(path)?;
            return match layer {
                None => Ok(beauty),
                Some(name) => select_layer(path, &beauty, &aovs, name),
            };
        }
        "png" => read_png(path)?,
        "pfm" => return read_pfm(path),
        "ppm" | "pnm" | "pgm" => read_ppm(path)?,
        "tga" => read_tga(path)?,
        other => {
            return Err(Error::Image {
                path: path.to_path_buf(),
                message: format!(
                    "unknown image extension `.{other}`; expected .exr, .png, .pfm, .ppm or .tga"
                ),
            })
        }
    };
    if !raw {
        for p in &mut img.pixels {
            *p = p.map(srgb::eotf);
        }
    }
    Ok(img)
}

fn select_layer(path: &Path, beauty: &RgbImage, aovs: &[Aov], name: &str) -> Result<RgbImage> {
    let aov = aovs
        .iter()
        .find(|a| a.name == name)
        .ok_or_else(|| Error::Image {
            path: path.to_path_buf(),
            message: format!(
                "no layer `{name}`; the file has: {}",
                aovs.iter()
                    .map(|a| a.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?;
    aov.to_rgb(beauty.width, beauty.height)
        .ok_or_else(|| Error::Image {
            path: path.to_path_buf(),
            message: format!(
                "layer `{name}` has channels {:?}; expected R,G,B or a single channel",
                aov.channels
            ),
        })
}

fn image_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Image {
        path: path.to_path_buf(),
        message: message.into(),
    }
}
