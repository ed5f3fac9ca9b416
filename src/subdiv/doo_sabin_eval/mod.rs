//! Doo–Sabin limit evaluation at (face, u, v) (docs/tessellation.md, "Doo-Sabin
//! parameterization").
//!
//! Parameterization: the cage faces, as for Catmull–Clark (quads whole, other faces
//! split into one quad sub-face per corner). Sub-face i of face f is the patch of the
//! level-1 vertex that corner (f, i) spawns: that vertex has valence 4, and its four
//! faces — the V-face of vertex i, the E-face of edge i, the F-face of f, the E-face of
//! edge i − 1 — have centroids that are limit points, at sub-face corners (0,0), (1,0),
//! (1,1), (0,1). Where those four faces are quads the patch is the biquadratic uniform
//! B-spline over their 3×3 vertices (Doo–Sabin on a regular grid is tensor Chaikin);
//! otherwise the vertex's star is refined once more by the Doo–Sabin corner masks and
//! the quadrant holding (u, v) — again a valence-4 vertex's patch — is evaluated, until
//! it is regular. Only the corners at non-quad faces (the scheme's extraordinary points,
//! face centroids) never become regular; there the centroid and the face's cos/sin
//! masks are the exact limit point and normal. Neighbouring patches share the three
//! control points along their common side, so shared edges agree.
//!
//! The star of a valence-4 vertex determines its children's stars, so the refinement
//! needs no topology: a node is four polygons of positions ([`smooth`]).
//!
//! Next to infinitely sharp creases, boundaries and corner vertices ([`features`];
//! docs/tessellation.md, "Doo-Sabin next to sharp features") a face is covered by the
//! level-1 nodes of its smooth corners, whose patch corners are the limit points their
//! faces converge to (centroid, sharp-edge midpoint or corner vertex); they are refined
//! with the crease rules on a topology-free star until no feature is left. At crease
//! vertices with sectors of three or more faces, crease-sector triangles cover the rest,
//! tiled by nodes of every level. At corner vertices off creases (cone points) nodes
//! with a side collapsed onto the vertex are chart triangles, and the chart is
//! reparameterized radially around the vertex, whose faces shrink far slower than the
//! node parameter. A face whose every corner is a one-face sector is the flat region
//! inside its crease curve, charted radially ([`FlatFace`](features::FlatFace)). A quad
//! with one one-face sector corner next to other faces (an open grid's corner in
//! edge-only mode) is its chain node over an L-shaped part of the chart and a flat part
//! at that corner ([`ChainCorner`](one_face_sectors::ChainCorner)); a triangle with such
//! a corner, its two crease sectors and a flat part
//! ([`ChainTriangle`](one_face_sectors::ChainTriangle)). A quad between two sharp lines
//! without a smooth corner (the strip between a crease and the boundary one face away)
//! is the ruled surface between the lines' limit curves
//! ([`RuledFace`](ruled::RuledFace)). Next to an isolated sharp edge
//! with darts at both ends the edge's two faces contract to one point, and nodes holding
//! them refine them as a pair ([`PairStar`](darts::PairStar)); a dart end is such a
//! node, split between the two faces along its diagonal ([`DartHalf`](darts::DartHalf)).
//! A sharp edge from a dart to a corner vertex contracts onto that corner: the dart
//! end's node covers both its faces, split along the edge
//! ([`CornerPairStar`](darts::CornerPairStar)); between quads it covers a triangle of
//! each, and the node of each quad's smooth corner opposite the corner vertex, which
//! refines the pair from its side, the rest; where the vertex beside the corner vertex
//! has three or more faces, its crease sector refines the pair's face by the pair's rule
//! ([`SectorPair`](darts::SectorPair)). The end edge of a sharp chain (from a
//! dart to a crease vertex) is such a pair too, contracting to the chain end's limit, with
//! nodes at its faces' smooth corners that refine it from their side, and the chart is
//! reparameterized radially around that limit, as at cone points. An isolated dart edge
//! whose one face has the boundary edge opposite it contracts onto that edge's midpoint,
//! which pinches the face (its dart halves are parallelograms collapsing onto it, through
//! a chart that fans around that point). Where that does not cover a face
//! (semi-sharp features, other darts) [`evaluate`] returns `None` and the caller falls
//! back; [`exact_everywhere`] tells whether a surface has no such face. Hole faces are
//! no feature: they refine like any face and are only left out of the output.
//!
//! Files: [`smooth`] (smooth nodes, the biquadratic patch); [`features`] (feature stars
//! and their anchors, the face's feature cover: nodes, crease sectors, cones, flat
//! faces); [`darts`] (dart pairs, dart halves, a dart's edge onto a corner vertex);
//! [`one_face_sectors`] (chain corners and chain triangles); [`ruled`] (the strip between
//! two sharp lines); `crease_fan` (test code: the
//! exact descent of a face with one sharp edge of any size). The public entry points are
//! here.

mod darts;
mod features;
mod one_face_sectors;
mod ruled;
mod smooth;
// A face with one sharp edge of any size: measured by its tests, not part of the evaluation.
#[cfg(test)]
mod crease_fan;

use glam::{DMat2, DVec2, DVec3};

use super::patch::PatchSample;
use super::surface::SubdivSurface;
use crate::tess::LimitSample;
use features::{evaluate_feature, feature_cover, feature_cover_memo, feature_sample, FeatureCover};
pub use smooth::eval_biquadratic;
use smooth::{eval_node, level_one_node, pick_quadrant, smooth_cage_star, to_start};

/// Refinement depth after which a sample is interpolated bilinearly from the node's four
/// corner limit points (its size is then 2⁻²⁴ of the sub-face: below f32 precision).
const MAX_DEPTH: usize = 24;

/// The star of a vertex: its faces counter-clockwise, each as the positions of its
/// vertices in face order starting at the vertex; face j + 1 lies across the edge
/// entering the vertex in face j. For a node, faces 0..3 sit at the patch corners
/// (0,0), (1,0), (1,1), (0,1).
type Star = Vec<Vec<DVec3>>;

/// True when every non-hole face has smooth cage stars at all its corners or a feature
/// cover (level-1 nodes and crease-sector triangles that tile it), so that [`evaluate`]
/// is exact on the whole surface (docs/tessellation.md, "Doo-Sabin parameterization",
/// "Doo-Sabin next to sharp features").
pub fn exact_everywhere(surface: &SubdivSurface) -> bool {
    let level = surface.base_level();
    (0..level.topo.face_count()).all(|f| {
        level.hole[f]
            || (0..level.topo.face_size(f)).all(|i| smooth_cage_star(surface, f, i).is_some())
            || feature_cover_memo(surface, f).is_some()
    })
}

/// The Doo–Sabin limit surface at (face, subface, uv), or `None` where the corner's
/// neighbourhood has sharp features (see the module docs).
pub fn evaluate(
    surface: &SubdivSurface,
    face: usize,
    subface: Option<u32>,
    uv: [f32; 2],
) -> Option<LimitSample> {
    let uv = DVec2::new(uv[0] as f64, uv[1] as f64).clamp(DVec2::ZERO, DVec2::ONE);
    let (position, du, dv, normal) = sample(surface, face, subface, uv)?;
    let sample = PatchSample { position, du, dv };
    Some(sample.to_limit_sample(normal))
}

/// [`evaluate`] in double precision at `uv` (in [0,1]²): position, ∂u, ∂v and the exact
/// normal where one is known.
pub(super) fn sample(
    surface: &SubdivSurface,
    face: usize,
    subface: Option<u32>,
    uv: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    let n = surface.base_level().topo.face_size(face);
    // Quads: quadrant i is sub-face i ((0,0) at corner i, (1,0) towards corner i + 1).
    let (corner, sub_uv, jac) = if n == 4 {
        let (k, child_uv, step) = pick_quadrant(uv);
        // pick_quadrant puts the corner at (1,1), the sub-face at (0,0): sub = 1 − child.
        (k, DVec2::ONE - child_uv, -step)
    } else {
        (
            subface.unwrap_or(0).min(n as u32 - 1) as usize,
            uv,
            DMat2::IDENTITY,
        )
    };
    let Some(node) = level_one_node(surface, face, corner) else {
        return feature_sample(surface, face, subface, uv);
    };
    let (p, pu, pv, normal) = eval_node(&node, sub_uv, 1);
    let (du, dv) = to_start(pu, pv, jac);
    Some((p, du, dv, normal))
}

/// The feature cover of every face and the cage-wide `features_supported` ([`features`]),
/// each built on first use and kept with the surface: a tessellation asks for a face's
/// cover from its patch and from each of its edges' curves, and a decayed cage
/// ([`SubdivSurface::decayed_cage`]) has thousands of faces next to features.
#[derive(Debug, Default)]
pub struct FeatureCovers {
    supported: std::sync::OnceLock<bool>,
    covers: Vec<std::sync::OnceLock<Option<FeatureCover>>>,
}

impl FeatureCovers {
    /// Empty slots for `face_count` faces.
    pub fn new(face_count: usize) -> Self {
        FeatureCovers {
            supported: std::sync::OnceLock::new(),
            covers: (0..face_count)
                .map(|_| std::sync::OnceLock::new())
                .collect(),
        }
    }
}

/// The evaluation next to sharp features on `face` (sub-face `subface` of a split
/// n-gon), also where the smooth one applies (`None` where the face's level-1 nodes do
/// not tile it): for comparisons.
pub fn evaluate_next_to_features(
    surface: &SubdivSurface,
    face: usize,
    subface: Option<u32>,
    uv: [f32; 2],
) -> Option<LimitSample> {
    let uv = DVec2::new(uv[0] as f64, uv[1] as f64).clamp(DVec2::ZERO, DVec2::ONE);
    evaluate_feature(surface, face, subface, uv)
}

/// The mid-lines [u = ½, v = ½] of quad `face` that its limit pinches to one point: the
/// chart segment of a collapsed dart half (docs/tessellation.md, "A dart edge whose face
/// touches the boundary"). Only faces with an interior sharp edge have such a half.
pub fn pinched_mid_lines(surface: &SubdivSurface, face: usize) -> [bool; 2] {
    let level = surface.base_level();
    let topo = &level.topo;
    let interior_sharp =
        |e: u32| !topo.is_boundary_edge(e) && level.edge_sharpness[e as usize] > 0.0;
    if topo.face_size(face) != 4 || !topo.face_edges(face).any(interior_sharp) {
        return [false; 2];
    }
    let Some(cover) = feature_cover_memo(surface, face).as_ref() else {
        return [false; 2];
    };
    let mut pinched = [false; 2];
    for [a, b] in cover.darts.iter().filter_map(|d| d.pinched_segment()) {
        for (axis, p) in pinched.iter_mut().enumerate() {
            *p |= a[axis] == 0.5 && b[axis] == 0.5;
        }
    }
    pinched
}

/// Whether `face`'s chart is reparameterized radially somewhere (a cone point's
/// neighbourhood, a flat face, a chain corner's or chain triangle's flat part): there the
/// chart's wedges meet along lines across which the derivatives jump (up to 14.5× on
/// grid_wavy_edge_only's corner faces), so a grid cell across such a line can fold
/// along its shorter diagonal ([`crate::tess::LimitSurface::chart_shears`]). Faces
/// evaluated by smooth nodes at every corner have none.
pub fn chart_shears(surface: &SubdivSurface, face: usize) -> bool {
    let level = surface.base_level();
    let smooth = |&v: &u32| level.rule[v as usize] == crate::subdiv::crease::Rule::Smooth;
    // Evaluated by the smooth nodes at every corner: no feature cover.
    if level.topo.face(face).iter().all(smooth)
        || (0..level.topo.face_size(face)).all(|i| smooth_cage_star(surface, face, i).is_some())
    {
        return false;
    }
    feature_cover_memo(surface, face).as_ref().is_some_and(|c| {
        c.flat.is_some() || c.chain.is_some() || c.chain_triangle.is_some() || !c.cones.is_empty()
    })
}

/// Whether `face` has a feature cover and every point of a `steps`² grid over its chart
/// lies in exactly one of its regions: for tests (the cover's own check uses 23²).
pub fn cover_tiles_face(surface: &SubdivSurface, face: usize, steps: usize) -> bool {
    let n = surface.base_level().topo.face_size(face);
    feature_cover(surface, face).is_some_and(|c| c.tiles_chart_grid(n, steps))
}
