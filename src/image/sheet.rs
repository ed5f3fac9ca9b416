//! Contact sheets: display-encoded tiles laid out in a grid with a text label under
//! each, for figures (levels, schemes or crease sharpnesses side by side).

use std::path::Path;

use super::png_io::write_png_rgb8;
use super::{PngOptions, RgbImage};
use crate::diff::font;
use crate::Result;

/// Font pixels are drawn as `LABEL_SCALE` × `LABEL_SCALE` blocks.
const LABEL_SCALE: u32 = 2;
const PAD: u32 = 6;
const BACKGROUND: [u8; 3] = [24, 24, 24];
const INK: [u8; 3] = [235, 235, 235];

/// One labelled picture of the sheet; each label line is drawn centred under it.
pub struct Tile {
    pub image: RgbImage,
    pub label: Vec<String>,
}

/// An 8-bit sRGB raster.
pub struct Sheet {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

/// Lay `tiles` (all the same size) out `columns` wide, each tone-mapped with `display`,
/// with its label lines centred in a strip below it (at half size when a line would not
/// fit the tile's width).
pub fn compose(tiles: &[Tile], columns: u32, display: &PngOptions) -> Sheet {
    let columns = columns.clamp(1, tiles.len().max(1) as u32);
    let rows = (tiles.len() as u32).div_ceil(columns);
    let (tw, th) = tiles
        .first()
        .map_or((1, 1), |t| (t.image.width, t.image.height));
    let widest = tiles
        .iter()
        .flat_map(|t| t.label.iter())
        .map(|l| font::text_width(l))
        .max()
        .unwrap_or(0);
    let scale = if widest * LABEL_SCALE <= tw {
        LABEL_SCALE
    } else {
        1
    };
    let lines = tiles
        .iter()
        .map(|t| t.label.len() as u32)
        .max()
        .unwrap_or(0);
    let line_h = (font::GLYPH_HEIGHT + 3) * scale;
    let strip = lines * line_h + 2 * PAD;
    let cell_w = tw + PAD;
    let cell_h = th + strip;
    let width = PAD + columns * cell_w;
    let height = PAD + rows * cell_h;
    let mut rgb = vec![0u8; (width * height * 3) as usize];
    for px in rgb.chunks_exact_mut(3) {
        px.copy_from_slice(&BACKGROUND);
    }
    let put = |x: u32, y: u32, c: [u8; 3], rgb: &mut Vec<u8>| {
        if x < width && y < height {
            let i = ((y * width + x) * 3) as usize;
            rgb[i..i + 3].copy_from_slice(&c);
        }
    };
    for (i, tile) in tiles.iter().enumerate() {
        let (col, row) = (i as u32 % columns, i as u32 / columns);
        let (x0, y0) = (PAD + col * cell_w, PAD + row * cell_h);
        for y in 0..th.min(tile.image.height) {
            for x in 0..tw.min(tile.image.width) {
                let p = tile.image.get(x, y);
                let c = p.map(|v| display.quantize(v, 255) as u8);
                put(x0 + x, y0 + y, c, &mut rgb);
            }
        }
        for (li, line) in tile.label.iter().enumerate() {
            let text = line.to_uppercase();
            let text_w = font::text_width(&text) * scale;
            let lx = x0 + tw.saturating_sub(text_w) / 2;
            let ly = y0 + th + PAD + li as u32 * line_h;
            font::rasterize(&text, scale, |x, y| put(lx + x, ly + y, INK, &mut rgb));
        }
    }
    Sheet { width, height, rgb }
}

pub fn write_sheet(path: &Path, sheet: &Sheet) -> Result<()> {
    write_png_rgb8(path, sheet.width, sheet.height, &sheet.rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_land_in_their_cells_and_labels_are_drawn() {
        let red = RgbImage::from_pixels(4, 3, vec![[1.0, 0.0, 0.0]; 12]).unwrap();
        let blue = RgbImage::from_pixels(4, 3, vec![[0.0, 0.0, 1.0]; 12]).unwrap();
        let tiles = [
            Tile {
                image: red,
                label: vec!["A".into()],
            },
            Tile {
                image: blue,
                label: vec!["B".into()],
            },
        ];
        let sheet = compose(&tiles, 2, &PngOptions::default());
        let at = |x: u32, y: u32| {
            let i = ((y * sheet.width + x) * 3) as usize;
            [sheet.rgb[i], sheet.rgb[i + 1], sheet.rgb[i + 2]]
        };
        assert_eq!(at(PAD, PAD), [255, 0, 0]);
        assert_eq!(at(PAD + 4 + PAD, PAD), [0, 0, 255]);
        assert_eq!(sheet.width, PAD + 2 * (4 + PAD));
        // Some label ink below the first tile.
        let strip_y = PAD + 3 + PAD;
        let ink = (0..sheet.width)
            .flat_map(|x| (strip_y..strip_y + 14).map(move |y| (x, y)))
            .filter(|&(x, y)| at(x, y) == INK)
            .count();
        assert!(ink > 0);
    }
}
