//! Tessellation: subdivision limit surfaces → crack-free triangle meshes whose vertices
//! lie on the limit surface.
//!
//! The seam between subdivision and tessellation is [`LimitSurface`]: the tessellator
//! only asks a surface for its base faces, their parametric domains and exact limit
//! evaluation; it never sees masks or crease rules.
//!
//! * [`edges`]: the shared skeleton (points and edge curves with canonical keys and
//!   directions, and the patches that use them);
//! * [`rates`]: edge rates from a screen-space dicing rate or object-space tolerances;
//! * [`pattern`]: per-patch stitching patterns in (u, v);
//! * [`tessellate()`]: evaluation once per shared point, patches in parallel, assembly
//!   in face order; [`ply`] writes the result; [`check`] verifies watertightness.
//!
//! See docs/tessellation.md for the conventions and why the output is crack-free.
//!
//! ```
//! use glam::Vec3;
//! use limn::geometry::Camera;
//! use limn::tess::test_surfaces::{PolygonCage, SphereSurface};
//! use limn::tess::{tessellate, TessOptions};
//!
//! let surface = SphereSurface { cage: PolygonCage::cube(), radius: 1.0 };
//! let camera = Camera::look_at(Vec3::new(0.0, -4.0, 0.0), Vec3::ZERO, Vec3::Z, 40.0, 64, 64);
//! let opts = TessOptions { dicing_rate: 2.0, ..TessOptions::screen_space(camera) };
//! let t = tessellate(&surface, &opts).unwrap();
//! assert_eq!(t.stats.triangles, t.mesh.triangle_count());
//! ```

use glam::Vec3;

pub mod check;
pub mod edges;
pub mod options;
pub mod pattern;
pub mod ply;
pub mod rates;
pub mod tessellate;
pub mod test_surfaces;

pub use options::{DicingMode, TessOptions};
pub use tessellate::{tessellate, TessStats, Tessellation, Tessellator};

/// The parametric domain of one base (cage) face, in the OpenSubdiv Bfr / Ptex convention.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// (u, v) in [0,1]², corners (0,0), (1,0), (1,1), (0,1) at face vertices 0, 1, 2, 3.
    Quad,
    /// (u, v) with u, v ≥ 0, u + v ≤ 1; corners (0,0), (1,0), (0,1) at vertices 0, 1, 2.
    Triangle,
    /// An n-gon split into n quad sub-faces, one per corner i: (0,0) at vertex i, (1,0) at
    /// the midpoint of edge i→i+1, (0,1) at the midpoint of edge i−1→i, (1,1) at the centre.
    SplitNgon(u32),
}

/// Exact limit position, first derivatives and unit limit normal at a parameter.
#[derive(Clone, Copy, Debug)]
pub struct LimitSample {
    pub position: Vec3,
    pub du: Vec3,
    pub dv: Vec3,
    /// Unit normal, oriented by the face winding (counter-clockwise → outward).
    pub normal: Vec3,
}

/// A surface the tessellator can dice. Implemented by `subdiv::SubdivSurface` for every
/// scheme (and by simple test surfaces).
pub trait LimitSurface: Sync {
    /// Number of base faces (cage faces, or whatever faces the scheme's parameterization
    /// uses, e.g. Doo-Sabin's).
    fn face_count(&self) -> usize;
    /// The base face's vertex ids in winding order; edge i runs from vertex i to i+1.
    /// Two faces share an edge exactly when they share these two ids.
    fn face_vertices(&self, face: usize) -> &[u32];
    fn domain(&self, face: usize) -> Domain;
    /// Hole faces are not tessellated (they still shape their neighbours).
    fn is_hole(&self, face: usize) -> bool;
    /// Position of a base-face vertex on the limit surface (for edge-length estimates).
    fn vertex_limit_position(&self, vertex: u32) -> Vec3;
    /// True when the limit normal is known to be continuous across base edge `edge` of
    /// `face` (vertex `edge` to `edge + 1`) everywhere between its two ends: then the
    /// faces on either side agree on the normal there, and the tessellator evaluates the
    /// edge's points from one side only. False (the default) makes it evaluate each side
    /// and compare normals, which finds creases.
    fn normal_continuous_across(&self, face: usize, edge: usize) -> bool {
        let _ = (face, edge);
        false
    }
    /// Which mid-lines of a quad face, [u = ½, v = ½], map each onto one point of the
    /// limit (a face pinched there, e.g. Doo-Sabin's face with a boundary edge opposite an
    /// isolated dart edge). The tessellator then makes that mid-line a grid line of the
    /// patch, with its two ends vertices of the edges across it (even rates), so that no
    /// triangle spans the pinch. None (the default) for every other face.
    fn pinched_mid_lines(&self, face: usize) -> [bool; 2] {
        let _ = face;
        [false; 2]
    }
    /// Whether the face's chart is reparameterized so far from affine that a grid cell's
    /// shorter diagonal can fold it (e.g. radially, where a chart's wedges meet along a
    /// line with derivatives an order of magnitude apart on its two sides): the
    /// tessellator then splits each cell along the other diagonal where only that one
    /// keeps it from folding (`pattern::split_cell_along_02`). False (the default):
    /// cells split along their shorter diagonal, which costs less.
    fn chart_shears(&self, face: usize) -> bool {
        let _ = face;
        false
    }
    /// Whether any face may have a pinched mid-line ([`Self::pinched_mid_lines`]): the
    /// tessellator asks the faces only then. False (the default) where none does.
    fn has_pinched_faces(&self) -> bool {
        false
    }
    /// Exact limit evaluation. `subface` is `Some(i)` only for `Domain::SplitNgon`.
    fn evaluate(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> LimitSample;
    /// [`Self::evaluate`] at every parameter of `uvs` of one patch, appended to `out`, with
    /// the same results. Surfaces with a per-patch setup cost (finding and gathering a
    /// patch) override it; the tessellator asks for whole rows and edges at once.
    fn evaluate_many(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<LimitSample>,
    ) {
        out.extend(uvs.iter().map(|&uv| self.evaluate(face, subface, uv)));
    }
    /// The positions of [`Self::evaluate_many`] (the same bits), appended to `out`: for
    /// samples that only measure, which a surface may evaluate for less.
    fn evaluate_positions(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<Vec3>,
    ) {
        out.extend(
            uvs.iter()
                .map(|&uv| self.evaluate(face, subface, uv).position),
        );
    }
}
