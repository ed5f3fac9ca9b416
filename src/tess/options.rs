//! What the tessellator is asked for: a screen-space dicing rate through the render
//! camera (the default, as in Cycles and RenderMan) or object-space tolerances.

use crate::geometry::Camera;
use crate::{Error, Result};

/// How edge lengths are measured.
#[derive(Clone, Debug)]
pub enum DicingMode {
    /// Edges are measured in pixels through this camera; parts outside the view frustum
    /// (or behind the camera) are measured in pixels at their distance, divided by
    /// [`TessOptions::offscreen`].
    ScreenSpace(Camera),
    /// No camera: at most `max_edge_length` world units per segment and/or at most
    /// `flatness` world units between a triangle and the limit surface. At least one
    /// must be given.
    ObjectSpace {
        max_edge_length: Option<f32>,
        flatness: Option<f32>,
    },
}

/// Tessellation options.
#[derive(Clone, Debug)]
pub struct TessOptions {
    /// Target segment length in pixels (screen-space mode). 1 = one-pixel micro-edges.
    pub dicing_rate: f32,
    /// Cap: an edge gets at most 2^max_level segments.
    pub max_level: u32,
    /// Off-screen parts are diced this many times coarser (≥ 1; Cycles' default is 4).
    pub offscreen: f32,
    pub mode: DicingMode,
}

/// Largest accepted `max_level`: 2^16 segments per edge is already ~4·10⁹ triangles
/// for one face, so anything above is certainly a mistake.
pub const MAX_LEVEL_LIMIT: u32 = 16;

impl TessOptions {
    /// Screen-space dicing with the defaults: 1 pixel, max level 8, offscreen factor 4.
    pub fn screen_space(camera: Camera) -> TessOptions {
        TessOptions {
            dicing_rate: 1.0,
            max_level: 8,
            offscreen: 4.0,
            mode: DicingMode::ScreenSpace(camera),
        }
    }

    /// Object-space dicing (max level 8).
    pub fn object_space(max_edge_length: Option<f32>, flatness: Option<f32>) -> TessOptions {
        TessOptions {
            dicing_rate: 1.0,
            max_level: 8,
            offscreen: 4.0,
            mode: DicingMode::ObjectSpace {
                max_edge_length,
                flatness,
            },
        }
    }

    /// The largest segment count per edge.
    pub fn max_rate(&self) -> u32 {
        1u32 << self.max_level.min(MAX_LEVEL_LIMIT)
    }

    /// Rejects values that cannot mean anything (user input from the CLI or a scene).
    pub fn validate(&self) -> Result<()> {
        let positive = |x: f32| x.is_finite() && x > 0.0;
        if self.max_level > MAX_LEVEL_LIMIT {
            return Err(Error::Usage(format!(
                "tessellation max_level {} is above the limit {MAX_LEVEL_LIMIT}",
                self.max_level
            )));
        }
        match &self.mode {
            DicingMode::ScreenSpace(camera) => {
                if !positive(self.dicing_rate) {
                    return Err(Error::Usage(format!(
                        "dicing rate must be a positive number of pixels, got {}",
                        self.dicing_rate
                    )));
                }
                if !(self.offscreen.is_finite() && self.offscreen >= 1.0) {
                    return Err(Error::Usage(format!(
                        "offscreen dicing factor must be at least 1, got {}",
                        self.offscreen
                    )));
                }
                if camera.width == 0 || camera.height == 0 {
                    return Err(Error::Usage(
                        "dicing camera has an empty image (width or height 0)".into(),
                    ));
                }
            }
            DicingMode::ObjectSpace {
                max_edge_length,
                flatness,
            } => {
                if max_edge_length.is_none() && flatness.is_none() {
                    return Err(Error::Usage(
                        "object-space tessellation needs a max edge length or a flatness tolerance"
                            .into(),
                    ));
                }
                if let Some(l) = max_edge_length {
                    if !positive(*l) {
                        return Err(Error::Usage(format!(
                            "max edge length must be positive, got {l}"
                        )));
                    }
                }
                if let Some(f) = flatness {
                    if !positive(*f) {
                        return Err(Error::Usage(format!(
                            "flatness tolerance must be positive, got {f}"
                        )));
                    }
                }
            }
        }
        Ok(())
    }
}
