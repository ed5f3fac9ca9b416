//! Subdivision surfaces: rules apart from topology apart from data (OpenSubdiv's
//! Sdc/Vtr/Far split).
//!
//! - [`rules`]: the [`Rules`] trait, one implementation per primal scheme
//!   ([`catmull_clark`], [`loop_scheme`], [`bilinear`]); [`crease`] holds the sharpness
//!   rules shared by all of them.
//! - [`level`]: a refinement level and uniform refinement (topology, sharpness decay,
//!   stencils); [`stencil`] applies masks to any primvar.
//! - [`limit`]: limit positions and normals at vertices; [`eval`]: exact evaluation at
//!   (face, u, v); [`surface`]: [`SubdivSurface`], what the rest of limn uses.
//!
//! Adding a scheme: one file implementing [`Rules`] (or its own refinement, for dual
//! schemes) and one arm in [`surface::rules_for`].

pub mod bilinear;
pub mod butterfly;
pub mod butterfly_eval;
pub mod butterfly_lattice;
pub mod catmull_clark;
pub mod crease;
pub mod doo_sabin;
pub mod doo_sabin_eval;
pub mod eval;
pub mod level;
pub mod limit;
pub mod loop_scheme;
pub mod patch;
pub mod rules;
pub mod sector;
pub mod stencil;
pub mod surface;

use std::fmt;
use std::str::FromStr;

pub use crate::mesh::{BoundaryMode, CreaseMethod};
pub use limit::LimitPoint;
pub use loop_scheme::LoopWeights;
pub use rules::Rules;
pub use surface::SubdivSurface;

/// A subdivision scheme, named as on the command line and in scene files.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scheme {
    #[default]
    CatmullClark,
    Loop,
    Bilinear,
    DooSabin,
    Butterfly,
}

impl Scheme {
    pub const NAMES: &'static str = "catmull-clark, loop, bilinear, doo-sabin, butterfly";

    pub fn name(self) -> &'static str {
        match self {
            Scheme::CatmullClark => "catmull-clark",
            Scheme::Loop => "loop",
            Scheme::Bilinear => "bilinear",
            Scheme::DooSabin => "doo-sabin",
            Scheme::Butterfly => "butterfly",
        }
    }
}

impl FromStr for Scheme {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "catmull-clark" => Ok(Scheme::CatmullClark),
            "loop" => Ok(Scheme::Loop),
            "bilinear" => Ok(Scheme::Bilinear),
            "doo-sabin" => Ok(Scheme::DooSabin),
            "butterfly" => Ok(Scheme::Butterfly),
            _ => Err(format!("unknown scheme `{s}` (expected {})", Self::NAMES)),
        }
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How to subdivide a cage. `boundary` and `crease_method` left `None` take the cage's
/// own tags (`t interpolateboundary`, `t creasemethod`), else the defaults
/// (edge-and-corner, uniform).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub scheme: Scheme,
    pub boundary: Option<BoundaryMode>,
    pub crease_method: Option<CreaseMethod>,
    pub loop_weights: LoopWeights,
    /// Butterfly tension t (1/8 is the classic scheme); ignored by other schemes.
    pub butterfly_tension: f32,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            scheme: Scheme::CatmullClark,
            boundary: None,
            crease_method: None,
            loop_weights: LoopWeights::Loop,
            butterfly_tension: 0.125,
        }
    }
}

impl Options {
    pub fn new(scheme: Scheme) -> Self {
        Options {
            scheme,
            ..Options::default()
        }
    }
}
