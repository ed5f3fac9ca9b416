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
//! needs no topology: a node is four polygons of positions.
//!
//! Next to infinitely sharp creases, boundaries and corner vertices (the second half of
//! this file; docs/tessellation.md, "Doo-Sabin next to sharp features") a face is
//! covered by the level-1 nodes of its smooth corners, whose patch corners are the limit
//! points their faces converge to (centroid, sharp-edge midpoint or corner vertex); they
//! are refined with the crease rules on a topology-free star until no feature is left.
//! At crease vertices with sectors of three or more faces, crease-sector triangles cover
//! the rest, tiled by nodes of every level. At corner vertices off creases (cone points)
//! nodes with a side collapsed onto the vertex are chart triangles, and the chart is
//! reparameterized radially around the vertex, whose faces shrink far slower than the
//! node parameter. A face whose every corner is a one-face sector is the flat region
//! inside its crease curve, charted radially ([`FlatFace`]). A quad with one one-face
//! sector corner next to other faces (an open grid's corner in edge-only mode) is its
//! chain node over an L-shaped part of the chart and a flat part at that corner
//! ([`ChainCorner`]); a triangle with such a corner, its two crease sectors and a flat
//! part ([`ChainTriangle`]). Next to an isolated sharp edge with darts at both ends the
//! edge's two faces contract to one point, and nodes holding them refine them as a pair
//! ([`PairStar`]); a dart end is such a node, split between the two faces along its
//! diagonal ([`DartHalf`]). A sharp edge from a dart to a corner vertex contracts onto
//! that corner: the dart end's node covers both its faces, split along the edge
//! ([`CornerPairStar`]). Where that does not cover a face (semi-sharp features, other
//! darts) [`evaluate`] returns `None` and the caller falls back;
//! [`exact_everywhere`] tells whether a surface has no such face. Hole faces are no
//! feature: they refine like any face and are only left out of the output.

mod darts;
mod features;
mod one_face_sectors;
// A face with one sharp edge of any size: measured by its tests, not part of the evaluation.
#[cfg(test)]
mod crease_fan;

use std::cell::RefCell;
use std::rc::Rc;

use glam::{DMat2, DVec2, DVec3};

use super::doo_sabin::{corner_points_fourier, face_limit, with_corner_weights, TABLED_SIZES};
use super::patch::{bilinear, PatchSample};
use super::surface::SubdivSurface;
use crate::mesh::INVALID;
use crate::subdiv::crease::Rule;
use crate::tess::LimitSample;
use features::{evaluate_feature, feature_cover, feature_cover_memo, FeatureCover};

/// Refinement depth after which a sample is interpolated bilinearly from the node's four
/// corner limit points (its size is then 2⁻²⁴ of the sub-face: below f32 precision).
const MAX_DEPTH: usize = 24;

/// The star of a vertex: its faces counter-clockwise, each as the positions of its
/// vertices in face order starting at the vertex; face j + 1 lies across the edge
/// entering the vertex in face j. For a node, faces 0..3 sit at the patch corners
/// (0,0), (1,0), (1,1), (0,1).
type Star = Vec<Vec<DVec3>>;

/// The smooth Doo–Sabin point of corner `t` of a polygon.
fn corner_point(face: &[DVec3], t: usize) -> DVec3 {
    let n = face.len();
    if n == 4 {
        // 9/16, 3/16, 1/16, 3/16 (the general weights at n = 4, as exact binary fractions).
        let at = |k: usize| face[(t + k) & 3];
        return (at(0) * 9.0 + (at(1) + at(3)) * 3.0 + at(2)) * (1.0 / 16.0);
    }
    with_corner_weights(n, |w| {
        w.iter()
            .enumerate()
            .map(|(k, &w)| face[(t + k) % n] * w)
            .sum()
    })
}

/// [`corner_point`] of every corner of `face` (O(n) beyond the weight table).
fn corner_points(face: &[DVec3]) -> Vec<DVec3> {
    if face.len() > TABLED_SIZES {
        return corner_points_fourier(face);
    }
    (0..face.len()).map(|t| corner_point(face, t)).collect()
}

/// The star of the child vertex spawned by corner 0 of face `k` of `star`, in node order
/// (V-face of the centre, E-face of the face's leading edge, its F-face, E-face of its
/// trailing edge).
fn child_star(star: &Star, k: usize) -> Star {
    let m = star.len();
    let x = &star[k];
    let before = &star[(k + m - 1) % m]; // shares x's leading edge
    let after = &star[(k + 1) % m]; // shares x's trailing edge
    let c = corner_point(x, 0);
    let v_face = (0..m)
        .map(|j| corner_point(&star[(k + j) % m], 0))
        .collect();
    let e_lead = vec![
        c,
        corner_point(before, 0),
        corner_point(before, before.len() - 1),
        corner_point(x, 1),
    ];
    let f_face = corner_points(x);
    let e_trail = vec![
        c,
        corner_point(x, x.len() - 1),
        corner_point(after, 1),
        corner_point(after, 0),
    ];
    vec![v_face, e_lead, f_face, e_trail]
}

const CORNERS: [DVec2; 4] = [
    DVec2::new(0.0, 0.0),
    DVec2::new(1.0, 0.0),
    DVec2::new(1.0, 1.0),
    DVec2::new(0.0, 1.0),
];

/// The quadrant of a node holding `uv`: child k has its (1,1) at the node's corner k,
/// (1,0) and (0,1) at the midpoints of the node sides towards corners k − 1 and k + 1,
/// (0,0) at the centre. Returns k, the child's parameter and d(child uv)/d(node uv).
fn pick_quadrant(uv: DVec2) -> (usize, DVec2, DMat2) {
    let k = match (uv.x >= 0.5, uv.y >= 0.5) {
        (false, false) => 0,
        (true, false) => 1,
        (true, true) => 2,
        (false, true) => 3,
    };
    let centre = DVec2::splat(0.5);
    let a = (CORNERS[k] + CORNERS[(k + 3) % 4]) * 0.5 - centre;
    let b = (CORNERS[k] + CORNERS[(k + 1) % 4]) * 0.5 - centre;
    let inv = DMat2::from_cols(a, b).inverse();
    (k, inv * (uv - centre), inv)
}

/// The 3×3 control grid of a node whose four faces are quads, `grid[i][j]` with i along
/// u and j along v (see [`Star`] for the face layout).
fn regular_grid(star: &Star) -> Option<[[DVec3; 3]; 3]> {
    if star.iter().any(|f| f.len() != 4) {
        return None;
    }
    let mut g = [[DVec3::ZERO; 3]; 3];
    g[1][1] = star[0][0];
    // Face k: centre, then the vertices towards corner k − 1's side, corner k, and the
    // side towards corner k + 1.
    let cells = [
        [(0, 1), (0, 0), (1, 0)],
        [(1, 0), (2, 0), (2, 1)],
        [(2, 1), (2, 2), (1, 2)],
        [(1, 2), (0, 2), (0, 1)],
    ];
    for (face, cell) in star.iter().zip(cells) {
        for (t, (i, j)) in cell.into_iter().enumerate() {
            g[i][j] = face[t + 1];
        }
    }
    Some(g)
}

/// Uniform quadratic B-spline basis on [0, 1] and its derivative.
fn quadratic(t: f64) -> ([f64; 3], [f64; 3]) {
    (
        [0.5 * (1.0 - t) * (1.0 - t), 0.5 + t - t * t, 0.5 * t * t],
        [t - 1.0, 1.0 - 2.0 * t, t],
    )
}

/// The biquadratic B-spline patch over a 3×3 grid: position, ∂u, ∂v.
pub fn eval_biquadratic(grid: &[[DVec3; 3]; 3], uv: DVec2) -> (DVec3, DVec3, DVec3) {
    let (bu, du) = quadratic(uv.x);
    let (bv, dv) = quadratic(uv.y);
    let (mut p, mut pu, mut pv) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for i in 0..3 {
        for j in 0..3 {
            p += grid[i][j] * (bu[i] * bv[j]);
            pu += grid[i][j] * (du[i] * bv[j]);
            pv += grid[i][j] * (bu[i] * dv[j]);
        }
    }
    (p, pu, pv)
}

fn centroid(face: &[DVec3]) -> DVec3 {
    face.iter().copied().sum::<DVec3>() / face.len() as f64
}

/// Position, local ∂u, ∂v, and the exact normal where one is known, on a node.
fn eval_node(root: &Star, mut uv: DVec2, depth: usize) -> (DVec3, DVec3, DVec3, Option<DVec3>) {
    // d(node uv)/d(start uv).
    let mut jac = DMat2::IDENTITY;
    // The current node once below `root` (the root itself is borrowed, often from the
    // per-thread memo).
    let mut owned: Option<Star> = None;
    for d in depth..=MAX_DEPTH {
        let star = owned.as_ref().unwrap_or(root);
        if let Some(grid) = regular_grid(star) {
            let (p, pu, pv) = eval_biquadratic(&grid, uv);
            let (du, dv) = to_start(pu, pv, jac);
            return (p, du, dv, None);
        }
        if let Some(k) = CORNERS.iter().position(|c| (*c - uv).length() < 1e-12) {
            if star[k].len() != 4 {
                // An extraordinary point: the centroid and the face's tangent masks are
                // exact; derivatives by one-sided differences over 1/64 of the node.
                let (position, normal) = face_limit(&star[k]);
                let h = 1.0 / 64.0;
                let inward = DVec2::splat(0.5) - CORNERS[k];
                let (sx, sy) = (inward.x.signum(), inward.y.signum());
                let pu = eval_node(star, uv + DVec2::new(sx * h, 0.0), d).0;
                let pv = eval_node(star, uv + DVec2::new(0.0, sy * h), d).0;
                let (du, dv) =
                    to_start((pu - position) * (sx / h), (pv - position) * (sy / h), jac);
                return (position, du, dv, normal.is_finite().then_some(normal));
            }
        }
        if d == MAX_DEPTH {
            break;
        }
        let (k, child_uv, step) = pick_quadrant(uv);
        let child = child_star(star, k);
        owned = Some(child);
        uv = child_uv;
        jac = step * jac;
    }
    // Bilinear between the corner limit points (centroids) of a tiny node.
    let star = owned.as_ref().unwrap_or(root);
    let c: Vec<DVec3> = star.iter().map(|f| centroid(f)).collect();
    let s = bilinear([c[0], c[1], c[2], c[3]], uv);
    let (du, dv) = to_start(s.du, s.dv, jac);
    (s.position, du, dv, None)
}

/// [∂u ∂v]_start = [∂u ∂v]_node · jac.
fn to_start(pu: DVec3, pv: DVec3, jac: DMat2) -> (DVec3, DVec3) {
    (
        pu * jac.x_axis.x + pv * jac.x_axis.y,
        pu * jac.y_axis.x + pv * jac.y_axis.y,
    )
}

/// The cage star of corner `corner` of `face`, starting with that face, if every face
/// in it is free of sharp edges and boundaries and every vertex of them is smooth enough
/// that Doo–Sabin's corner masks alone produce the level-1 vertices.
fn smooth_cage_star(surface: &SubdivSurface, face: usize, corner: usize) -> Option<Star> {
    let level = surface.base_level();
    let t = &level.topo;
    let positions = surface.base_positions();
    let h0 = t.face_half_edges(face).start + corner as u32;
    debug_assert_eq!(t.corner(h0), corner);
    let mut star = Vec::new();
    let mut h = h0;
    loop {
        let f = t.half_edge(h).face as usize;
        for e in t.face_edges(f) {
            if level.edge_sharpness[e as usize] != 0.0 {
                return None;
            }
        }
        let verts = t.face(f);
        for &w in verts {
            if level.vertex_sharpness[w as usize] != 0.0 || level.rule[w as usize] == Rule::Corner {
                return None;
            }
        }
        let n = verts.len();
        let c = t.corner(h);
        star.push(
            (0..n)
                .map(|k| positions[verts[(c + k) % n] as usize])
                .collect(),
        );
        let twin = t.half_edge(t.prev(h)).twin;
        if twin == INVALID {
            return None;
        }
        h = twin;
        if h == h0 {
            break;
        }
        if star.len() > t.half_edge_count() {
            return None;
        }
    }
    Some(star)
}

/// The level-1 node of corner `corner` of `face` (`None` where its cage star is not
/// smooth), memoized per thread: a tessellation evaluates a patch's samples in a row.
fn level_one_node(surface: &SubdivSurface, face: usize, corner: usize) -> Option<Rc<Star>> {
    type Memo = Option<((u64, usize, usize), Option<Rc<Star>>)>;
    thread_local! {
        static LAST: RefCell<Memo> = const { RefCell::new(None) };
    }
    let key = (surface.id(), face, corner);
    if let Some(node) = LAST.with(|l| {
        l.borrow()
            .as_ref()
            .filter(|(k, _)| *k == key)
            .map(|(_, n)| n.clone())
    }) {
        return node;
    }
    let node = smooth_cage_star(surface, face, corner).map(|star| Rc::new(child_star(&star, 0)));
    LAST.with(|l| *l.borrow_mut() = Some((key, node.clone())));
    node
}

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
    let n = surface.base_level().topo.face_size(face);
    let uv = DVec2::new(uv[0] as f64, uv[1] as f64).clamp(DVec2::ZERO, DVec2::ONE);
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
        return evaluate_feature(surface, face, subface, uv);
    };
    let (p, pu, pv, normal) = eval_node(&node, sub_uv, 1);
    let (du, dv) = to_start(pu, pv, jac);
    let sample = PatchSample {
        position: p,
        du,
        dv,
    };
    Some(sample.to_limit_sample(normal))
}

/// The feature cover of every face and the cage-wide [`features_supported`], each
/// built on first use and kept with the surface: a tessellation asks for a face's cover
/// from its patch and from each of its edges' curves, and a decayed cage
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

/// Whether `face` has a feature cover and every point of a `steps`² grid over its chart
/// lies in exactly one of its regions: for tests (the cover's own check uses 23²).
pub fn cover_tiles_face(surface: &SubdivSurface, face: usize, steps: usize) -> bool {
    let n = surface.base_level().topo.face_size(face);
    feature_cover(surface, face).is_some_and(|c| c.tiles_chart_grid(n, steps))
}
