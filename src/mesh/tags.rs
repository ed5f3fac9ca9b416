//! Semi-sharp features attached to a cage: edge creases (vertex chains with a sharpness),
//! corner (vertex) sharpness, holes, the boundary interpolation mode and the creasing
//! method. The OBJ `t` reader fills this; a scene file may add to it.

use std::fmt;
use std::str::FromStr;

/// Sharpness at or above which a crease is infinitely sharp (OpenSubdiv, RenderMan).
pub const SHARPNESS_INFINITE: f32 = 10.0;

/// How the limit surface treats the cage boundary (see docs/creases-and-boundaries.md).
/// Spellings differ between tools; map them by meaning, never by integer cast.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BoundaryMode {
    /// No boundary surface: faces touching a boundary vertex are not rendered
    /// (OpenSubdiv `VTX_BOUNDARY_NONE`, RenderMan `interpolateboundary 0`).
    None,
    /// Boundary edges are infinitely sharp, valence-2 corners stay smooth
    /// (`VTX_BOUNDARY_EDGE_ONLY`, RenderMan 2).
    EdgeOnly,
    /// Boundary edges and valence-2 corners are infinitely sharp
    /// (`VTX_BOUNDARY_EDGE_AND_CORNER`, RenderMan 1). OpenSubdiv's default.
    #[default]
    EdgeAndCorner,
}

impl BoundaryMode {
    pub const NAMES: &'static str = "none, edge-only, edge-and-corner";

    pub fn name(self) -> &'static str {
        match self {
            BoundaryMode::None => "none",
            BoundaryMode::EdgeOnly => "edge-only",
            BoundaryMode::EdgeAndCorner => "edge-and-corner",
        }
    }

    /// RenderMan's `interpolateboundary` integer, mapped by meaning (1 and 2 are
    /// deliberately not in enum order: 1 = edge-and-corner, 2 = edge-only).
    pub fn from_renderman(value: i64) -> Option<Self> {
        match value {
            0 => Some(BoundaryMode::None),
            1 => Some(BoundaryMode::EdgeAndCorner),
            2 => Some(BoundaryMode::EdgeOnly),
            _ => None,
        }
    }
}

impl FromStr for BoundaryMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "none" => Ok(BoundaryMode::None),
            "edge-only" => Ok(BoundaryMode::EdgeOnly),
            "edge-and-corner" => Ok(BoundaryMode::EdgeAndCorner),
            _ => Err(format!(
                "unknown boundary mode `{s}` (expected {})",
                Self::NAMES
            )),
        }
    }
}

impl fmt::Display for BoundaryMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How semi-sharp edge sharpness decays per level (OpenSubdiv `CREASE_UNIFORM` /
/// `CREASE_CHAIKIN`). On chains of equal sharpness the two agree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CreaseMethod {
    /// Every child edge loses 1 (DeRose, Kass, Truong 1998).
    #[default]
    Uniform,
    /// Child sharpness = ¾ own + ¼ mean of the other semi-sharp edges at the end vertex, − 1.
    Chaikin,
}

impl CreaseMethod {
    pub const NAMES: &'static str = "uniform, chaikin";

    pub fn name(self) -> &'static str {
        match self {
            CreaseMethod::Uniform => "uniform",
            CreaseMethod::Chaikin => "chaikin",
        }
    }
}

impl FromStr for CreaseMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "uniform" => Ok(CreaseMethod::Uniform),
            "chaikin" => Ok(CreaseMethod::Chaikin),
            _ => Err(format!(
                "unknown crease method `{s}` (expected {})",
                Self::NAMES
            )),
        }
    }
}

impl fmt::Display for CreaseMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A crease along a chain of cage vertices v0–v1–…–vN-1: every consecutive pair must be
/// a cage edge, and each gets `sharpness`.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeCrease {
    pub vertices: Vec<u32>,
    pub sharpness: f32,
    /// Where the tag came from, for error messages (e.g. `line 12`, `creases[3]`).
    pub origin: String,
}

/// Vertex (corner) sharpness.
#[derive(Clone, Debug, PartialEq)]
pub struct CornerTag {
    pub vertex: u32,
    pub sharpness: f32,
    pub origin: String,
}

/// Every feature tag of one cage. `boundary` and `crease_method` are `None` when the
/// source did not say (then `subdiv::Options` decides).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tags {
    pub creases: Vec<EdgeCrease>,
    pub corners: Vec<CornerTag>,
    /// Hole faces (cage face indices) with their origins.
    pub holes: Vec<(u32, String)>,
    pub boundary: Option<BoundaryMode>,
    pub crease_method: Option<CreaseMethod>,
}

impl Tags {
    /// Add a crease chain (from a scene file). `origin` names it in errors.
    pub fn add_crease(&mut self, vertices: Vec<u32>, sharpness: f32, origin: impl Into<String>) {
        self.creases.push(EdgeCrease {
            vertices,
            sharpness,
            origin: origin.into(),
        });
    }

    pub fn add_corner(&mut self, vertex: u32, sharpness: f32, origin: impl Into<String>) {
        self.corners.push(CornerTag {
            vertex,
            sharpness,
            origin: origin.into(),
        });
    }

    pub fn add_hole(&mut self, face: u32, origin: impl Into<String>) {
        self.holes.push((face, origin.into()));
    }

    /// Add every tag of `other` (a scene file's tags on top of the OBJ's); `other`'s
    /// boundary mode and creasing method win where set.
    pub fn extend(&mut self, other: Tags) {
        self.creases.extend(other.creases);
        self.corners.extend(other.corners);
        self.holes.extend(other.holes);
        self.boundary = other.boundary.or(self.boundary);
        self.crease_method = other.crease_method.or(self.crease_method);
    }

    /// The largest finite (semi-sharp) sharpness of any tag, 0 if none.
    pub fn max_semi_sharpness(&self) -> f32 {
        let edges = self.creases.iter().map(|c| c.sharpness);
        let corners = self.corners.iter().map(|c| c.sharpness);
        edges
            .chain(corners)
            .filter(|s| *s < SHARPNESS_INFINITE)
            .fold(0.0, f32::max)
    }
}

/// A sharpness must be a non-negative number (`inf` allowed); NaN and negatives are
/// user errors.
pub fn check_sharpness(s: f32) -> Result<(), String> {
    if s.is_nan() {
        Err("sharpness is NaN".into())
    } else if s < 0.0 {
        Err(format!("negative sharpness {s}"))
    } else {
        Ok(())
    }
}
