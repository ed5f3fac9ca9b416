//! Error heatmaps: a per-pixel error mapped through a colour map, with a legend bar and
//! its minimum and maximum labelled below the image. Written as 8-bit sRGB PNG.

use std::path::Path;

use super::colormap::Colormap;
use super::font;
use crate::Result;

#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapOptions {
    pub colormap: Colormap,
    /// Error mapped to the bottom of the colour map.
    pub min: f32,
    /// Error mapped to the top (values above saturate).
    pub max: f32,
    /// Legend title, e.g. `FLIP` or `ABS ERROR`.
    pub title: String,
}

/// An sRGB 8-bit raster, rows top first.
#[derive(Clone, Debug, PartialEq)]
pub struct Raster {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Raster {
    fn new(width: u32, height: u32, fill: [u8; 3]) -> Self {
        Raster {
            width,
            height,
            rgb: fill.repeat(width as usize * height as usize),
        }
    }

    fn put(&mut self, x: u32, y: u32, c: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = (y as usize * self.width as usize + x as usize) * 3;
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    pub fn get(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    fn text(&mut self, x: u32, y: u32, text: &str, scale: u32, c: [u8; 3]) {
        font::rasterize(text, scale, |dx, dy| self.put(x + dx, y + dy, c));
    }
}

/// A short label: plain decimals between 1e-3 and 1e4, else scientific (`2.5e-5`).
pub fn format_label(v: f32) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return if v.is_nan() {
            "NAN".into()
        } else {
            "INF".into()
        };
    }
    let a = v.abs();
    if (1e-3..1e4).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        s
    } else {
        let s = format!("{v:.2e}");
        // Rust prints `2.50e-5`; drop trailing zeros of the mantissa.
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        }
    }
}

const BACKGROUND: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [0, 0, 0];

/// Renders the heatmap of `errors` (`width * height`, row-major). Small images are
/// enlarged by an integer factor (nearest neighbour) to at least 256 pixels wide.
pub fn render_heatmap(errors: &[f32], width: u32, height: u32, opts: &HeatmapOptions) -> Raster {
    assert_eq!(errors.len(), width as usize * height as usize);
    let zoom = 256u32.div_ceil(width.max(1)).clamp(1, 16);
    let (img_w, img_h) = (width * zoom, height * zoom);
    let text_scale = (img_w / 256).clamp(1, 4);
    let margin = 6 * text_scale;
    let line = font::GLYPH_HEIGHT * text_scale;
    let bar_h = 12 * text_scale;
    let min_label = format_label(opts.min);
    let max_label = format_label(opts.max);
    let labels_w = (font::text_width(&min_label)
        + font::text_width(&opts.title)
        + font::text_width(&max_label))
        * text_scale
        + 4 * margin;
    let canvas_w = img_w.max(labels_w);
    let canvas_h = img_h + margin + bar_h + margin / 2 + line + margin;
    let mut out = Raster::new(canvas_w, canvas_h, BACKGROUND);
    let span = opts.max - opts.min;
    let normalise = |v: f32| {
        if span > 0.0 {
            (v - opts.min) / span
        } else {
            f32::from(v > opts.min)
        }
    };
    let x_off = (canvas_w - img_w) / 2;
    for y in 0..img_h {
        for x in 0..img_w {
            let e = errors[(y / zoom) as usize * width as usize + (x / zoom) as usize];
            out.put(x_off + x, y, opts.colormap.color(normalise(e)));
        }
    }
    // Legend bar: the colour map left to right under the image, framed in ink.
    let bar_y = img_h + margin;
    let (bar_x0, bar_x1) = (margin, canvas_w - margin);
    for x in bar_x0..bar_x1 {
        let t = (x - bar_x0) as f32 / (bar_x1 - bar_x0 - 1).max(1) as f32;
        let c = opts.colormap.color(t);
        for y in bar_y..bar_y + bar_h {
            out.put(x, y, c);
        }
    }
    for x in bar_x0 - 1..=bar_x1 {
        out.put(x, bar_y - 1, INK);
        out.put(x, bar_y + bar_h, INK);
    }
    for y in bar_y - 1..=bar_y + bar_h {
        out.put(bar_x0 - 1, y, INK);
        out.put(bar_x1, y, INK);
    }
    let text_y = bar_y + bar_h + margin / 2;
    out.text(bar_x0, text_y, &min_label, text_scale, INK);
    let max_w = font::text_width(&max_label) * text_scale;
    out.text(bar_x1 - max_w, text_y, &max_label, text_scale, INK);
    let title_w = font::text_width(&opts.title) * text_scale;
    out.text(
        (canvas_w - title_w) / 2,
        text_y,
        &opts.title,
        text_scale,
        INK,
    );
    out
}

/// Renders and writes the heatmap as PNG (atomically, like every image write).
pub fn write_heatmap(
    path: &Path,
    errors: &[f32],
    width: u32,
    height: u32,
    opts: &HeatmapOptions,
) -> Result<()> {
    let r = render_heatmap(errors, width, height, opts);
    crate::image::write_png_rgb8(path, r.width, r.height, &r.rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels() {
        assert_eq!(format_label(0.0), "0");
        assert_eq!(format_label(1.0), "1");
        assert_eq!(format_label(0.25), "0.25");
        assert_eq!(format_label(0.123456), "0.1235");
        assert_eq!(format_label(12.5), "12.5");
        assert_eq!(format_label(2.5e-5), "2.5e-5");
        assert_eq!(format_label(3e6), "3e6");
        assert_eq!(format_label(-0.5), "-0.5");
    }

    #[test]
    fn pixels_follow_the_map_and_legend_spans_it() {
        let errors = [0.0, 0.5, 1.0, 2.0];
        let opts = HeatmapOptions {
            colormap: Colormap::Viridis,
            min: 0.0,
            max: 1.0,
            title: "FLIP".into(),
        };
        let r = render_heatmap(&errors, 4, 1, &opts);
        // 4 px wide -> zoom 16 (the cap) -> 64 px image, as wide as the canvas.
        assert_eq!((r.width, r.height), (64, 16 + 6 + 12 + 3 + 7 + 6));
        assert_eq!(r.get(5, 5), Colormap::Viridis.color(0.0));
        assert_eq!(r.get(16 + 5, 5), Colormap::Viridis.color(0.5));
        assert_eq!(r.get(32 + 5, 5), Colormap::Viridis.color(1.0));
        assert_eq!(r.get(48 + 5, 5), Colormap::Viridis.color(1.0)); // saturates
                                                                    // The bar starts at the map's bottom and ends at its top.
        let bar_y = 16 + 6 + 2;
        assert_eq!(r.get(6, bar_y), Colormap::Viridis.color(0.0));
        assert_eq!(r.get(r.width - 7, bar_y), Colormap::Viridis.color(1.0));
        // Some ink below the bar: the labels.
        let ink = (bar_y + 12..r.height).any(|y| (0..r.width).any(|x| r.get(x, y) == INK));
        assert!(ink);
    }
}
