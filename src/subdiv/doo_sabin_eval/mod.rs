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

// A face with one sharp edge of any size: measured by its tests, not part of the evaluation.
#[cfg(test)]
mod crease_fan;

use std::cell::RefCell;
use std::rc::Rc;

use glam::{DMat2, DVec2, DVec3};

use super::doo_sabin::{
    child_vertices, corner_points_fourier, face_limit, with_corner_weights, ChildVertex,
    FaceOrigin, TABLED_SIZES,
};
use super::patch::{bilinear, PatchSample};
use super::surface::SubdivSurface;
use crate::mesh::INVALID;
use crate::subdiv::crease::Rule;
use crate::tess::LimitSample;

/// The largest exponent of a cone point's radial reparameterization ([`Cone`]): node
/// parameters are then at least ≈ 20·R·(ρ/R)⁴ from the apex at chart distance ρ, so f64
/// still resolves them 2⁻¹⁰ of a side away (faces larger than quads at the vertex would
/// want 5.5 and more).
const MAX_CONE_POWER: f64 = 4.0;

/// Refinement depth after which a sample is interpolated bilinearly from the node's four
/// corner limit points (its size is then 2⁻²⁴ of the sub-face: below f32 precision).
const MAX_DEPTH: usize = 24;

/// The most corners of a face with one sharp edge in a node's star ([`feature_anchor`]):
/// quads, the largest such faces the corpus checks.
const MAX_CREASE_FACE_SIZE: usize = 4;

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

// ---------------------------------------------------------------------------------------
// Next to infinitely sharp creases, boundaries and corner vertices (docs/tessellation.md,
// "Doo-Sabin next to sharp features").

/// A face of a node's star next to sharp features: positions in face order from the node
/// vertex, which of them are corner vertices (pinned: a single child at the vertex), and
/// which edges (i → i + 1) are infinitely sharp.
#[derive(Clone, Debug)]
struct FeatureFace {
    p: Vec<DVec3>,
    pinned: Vec<bool>,
    sharp: Vec<bool>,
}

/// The four faces of a node (layout as [`Star`]).
type FeatureStar = Vec<FeatureFace>;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CornerKind {
    Smooth,
    Crease,
    Pinned,
}

/// The child of corner `t` of `g` (`doo_sabin::refine`'s rules): the corner vertex itself,
/// the crease point of its one sharp edge (Chaikin's ¾–¼, or the midpoint when the far
/// end is a corner vertex), or the smooth corner point. `None` where both of the corner's
/// edges are sharp (a one-face sector: two children).
fn feature_corner(g: &FeatureFace, t: usize) -> Option<(DVec3, CornerKind)> {
    let n = g.p.len();
    if g.pinned[t] {
        return Some((g.p[t], CornerKind::Pinned));
    }
    let (lead, trail) = (g.sharp[t], g.sharp[(t + n - 1) % n]);
    match (lead, trail) {
        (false, false) => Some((corner_point(&g.p, t), CornerKind::Smooth)),
        (true, false) => Some((crease_point(g, t, (t + 1) % n), CornerKind::Crease)),
        (false, true) => Some((crease_point(g, t, (t + n - 1) % n), CornerKind::Crease)),
        (true, true) => None,
    }
}

/// The crease point of corner `t` of `g` along its sharp edge to corner `w`: Chaikin's
/// ¾–¼, the midpoint when `w` is a corner vertex.
fn crease_point(g: &FeatureFace, t: usize, w: usize) -> DVec3 {
    if g.pinned[w] {
        (g.p[t] + g.p[w]) * 0.5
    } else {
        g.p[t] * 0.75 + g.p[w] * 0.25
    }
}

/// The corners of the F-face of `g` and the sharpness of the edge after each: one child
/// per corner ([`feature_corner`]), two at a corner whose edges are both sharp (a
/// one-face sector: the crease points ¾–¼ along its trailing and its leading edge, the
/// chord between them sharp), as `doo_sabin::refine` does.
fn f_face_corners(g: &FeatureFace) -> (Vec<(DVec3, CornerKind)>, Vec<bool>) {
    let n = g.p.len();
    let mut corners = Vec::with_capacity(n + 2);
    let mut sharp = Vec::with_capacity(n + 2);
    // Beyond the weight table, the smooth corners all at once (O(n) in all, not each).
    let smooth = (n > TABLED_SIZES).then(|| corner_points_fourier(&g.p));
    for t in 0..n {
        let corner = match &smooth {
            Some(points) if !g.pinned[t] && !g.sharp[t] && !g.sharp[(t + n - 1) % n] => {
                Some((points[t], CornerKind::Smooth))
            }
            _ => feature_corner(g, t),
        };
        if let Some(c) = corner {
            corners.push(c);
        } else {
            corners.push((crease_point(g, t, (t + n - 1) % n), CornerKind::Crease));
            sharp.push(true);
            corners.push((crease_point(g, t, (t + 1) % n), CornerKind::Crease));
        }
        sharp.push(g.sharp[t]);
    }
    (corners, sharp)
}

/// A child face from its corners (cyclic) and the sharpness of the edge after each;
/// repeated corner vertices (a corner vertex's faces collapse onto it) are merged.
fn feature_face(points: &[(DVec3, CornerKind)], sharp: &[bool]) -> FeatureFace {
    let mut face = FeatureFace {
        p: Vec::with_capacity(points.len()),
        pinned: Vec::with_capacity(points.len()),
        sharp: Vec::with_capacity(points.len()),
    };
    for (&(p, kind), &s) in points.iter().zip(sharp) {
        if face.p.last() == Some(&p) {
            *face.sharp.last_mut().expect("a previous edge") = s;
            continue;
        }
        face.p.push(p);
        face.pinned.push(kind == CornerKind::Pinned);
        face.sharp.push(s);
    }
    while face.p.len() > 1 && face.p.first() == face.p.last() {
        face.p.pop();
        face.pinned.pop();
        let s = face.sharp.pop().expect("an edge per corner");
        *face.sharp.last_mut().expect("a previous edge") = s;
    }
    face
}

/// The V-edge at a far vertex between two of its corner children is a chord (sharp)
/// exactly when both are crease points (of its two sharp edges).
fn is_chord(a: (DVec3, CornerKind), b: (DVec3, CornerKind)) -> bool {
    a.1 == CornerKind::Crease && b.1 == CornerKind::Crease && a.0 != b.0
}

/// [`child_star`] next to sharp features: the star of the child of the node vertex in
/// face `k` (its corners there are smooth: a node vertex has no sharp edge). Face `k` may
/// have one-face-sector corners ([`f_face_corners`]): the F-face of a grid corner next to
/// smooth faces, which the node of the opposite corner refines towards (the chain node
/// of a [`ChainCorner`]; docs/tessellation.md, "One-face sectors next to other features").
fn feature_child(star: &FeatureStar, k: usize) -> Option<FeatureStar> {
    let (corners, sharp) = f_face_corners(&star[k]);
    let x_last = corners[corners.len() - 1];
    let [v_face, e_lead, e_trail] = child_ring(k, |j, at| {
        let f = &star[j];
        match at {
            Near::At => Some((corner_point(&f.p, 0), CornerKind::Smooth)),
            Near::Next => feature_corner(f, 1),
            Near::Prev if j == k => Some(x_last),
            Near::Prev => feature_corner(f, f.p.len() - 1),
        }
    })?;
    Some(vec![
        v_face,
        e_lead,
        feature_face(&corners, &sharp),
        e_trail,
    ])
}

/// Which corner child of a star face one refinement step reads: at the node vertex, at
/// the corner after it, or at the one before it (of face k itself: its F-face's last
/// corner).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Near {
    At,
    Next,
    Prev,
}

/// The V-face and the two E-faces of [`feature_child`]`(star, k)`, from the corner
/// children `corner(j, at)` of the star's faces (`None` where one is a one-face sector):
/// the same rule whether the faces are held whole or, for a large F-face, only its
/// corners near the node vertex (`CreaseFan`, test code).
fn child_ring(
    k: usize,
    corner: impl Fn(usize, Near) -> Option<(DVec3, CornerKind)>,
) -> Option<[FeatureFace; 3]> {
    let (before, after) = ((k + 3) % 4, (k + 1) % 4);
    let smooth = |j: usize| corner(j, Near::At).expect("a node vertex's corner is smooth");
    let c = smooth(k);
    let v_face = feature_face(
        &(0..4).map(|j| smooth((k + j) % 4)).collect::<Vec<_>>(),
        &[false; 4],
    );
    let (b_far, x_far) = (corner(before, Near::Prev)?, corner(k, Near::Next)?);
    let e_lead = feature_face(
        &[c, smooth(before), b_far, x_far],
        &[false, false, is_chord(b_far, x_far), false],
    );
    let (x_last, a_far) = (corner(k, Near::Prev)?, corner(after, Near::Next)?);
    let e_trail = feature_face(
        &[c, x_last, a_far, smooth(after)],
        &[false, is_chord(x_last, a_far), false, false],
    );
    Some([v_face, e_lead, e_trail])
}

/// The limit point a face of a node stands for (a patch corner), where its F-faces
/// converge to one: the centroid of a face without sharp edges or corner vertices (it is
/// invariant); the midpoint of the one sharp edge of a face (the edge's children keep
/// it, the other corners approach the crease); the corner vertex of a face whose sharp
/// edges all end there (its row is absorbing). Other faces never shrink to a point.
///
/// A face with one sharp edge collapses onto its midpoint only at the rate λ(n) of its
/// smooth corners' weights among themselves (0.75 for quads, 0.79 for pentagons, 0.86 at
/// n = 8, 0.994 at n = 258), so at [`MAX_DEPTH`] its F-face is still λ^24 of its size
/// across the crease (1e-3 for quads, 3.8e-3 for pentagons; 0.87 at n = 258, where the
/// bilinear interpolation between anchors is far off the surface and the tessellation
/// folds: the 258-gon of cube_crease_high's decayed cage). Such faces count as anchored
/// up to [`MAX_CREASE_FACE_SIZE`] corners, the largest checked. (`CreaseFan`, test code,
/// follows the descent exactly at any depth; that face's tessellation folds for other
/// reasons: docs/tessellation.md.)
fn feature_anchor(g: &FeatureFace) -> Option<DVec3> {
    let n = g.p.len();
    let sharp: Vec<usize> = (0..n).filter(|&i| g.sharp[i]).collect();
    let pinned: Vec<usize> = (0..n).filter(|&i| g.pinned[i]).collect();
    match (sharp.len(), pinned.as_slice()) {
        (0, []) => Some(centroid(&g.p)),
        (1, []) if n > MAX_CREASE_FACE_SIZE => None,
        (1, []) => Some((g.p[sharp[0]] + g.p[(sharp[0] + 1) % n]) * 0.5),
        (_, &[c]) => sharp
            .iter()
            .all(|&i| i == c || (i + 1) % n == c)
            .then_some(g.p[c]),
        _ => None,
    }
}

fn is_smooth_star(star: &FeatureStar) -> bool {
    star.iter()
        .all(|f| !f.sharp.iter().any(|&s| s) && !f.pinned.iter().any(|&p| p))
}

/// Whether every face of the node has an anchor and none has a corner with two sharp
/// edges (then every descendant node has the same properties).
fn feature_star_supported(star: &FeatureStar) -> bool {
    star.iter().all(|f| {
        feature_anchor(f).is_some() && (0..f.p.len()).all(|t| feature_corner(f, t).is_some())
    })
}

/// Position, ∂u, ∂v (node parameter) and exact normal on a node next to features: refine
/// into the quadrant holding `uv` until the star has no feature left (then the smooth
/// evaluation takes over), or to [`MAX_DEPTH`], where the point is interpolated between
/// the node's four anchors (exact at them; along a crease the node is then 2⁻²⁴ long).
/// `depth` is the cover's: [`MAX_DEPTH`], or more next to a cone point, whose faces
/// shrink by far less than ½ per level (then a smooth node found on the way is refined up
/// to [`MAX_DEPTH`] more levels of its own).
fn eval_feature(
    root: &FeatureStar,
    mut uv: DVec2,
    depth: usize,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    let mut jac = DMat2::IDENTITY;
    let mut owned: Option<FeatureStar> = None;
    for d in 1..=depth {
        let star = owned.as_ref().unwrap_or(root);
        if is_smooth_star(star) {
            let plain: Star = star.iter().map(|f| f.p.clone()).collect();
            let from = if depth > MAX_DEPTH { 1 } else { d };
            let (p, pu, pv, normal) = eval_node(&plain, uv, from);
            let (du, dv) = to_start(pu, pv, jac);
            return Some((p, du, dv, normal));
        }
        if d == depth {
            break;
        }
        let (k, child_uv, step) = pick_quadrant(uv);
        let child = feature_child(star, k)?;
        owned = Some(child);
        uv = child_uv;
        jac = step * jac;
    }
    let star = owned.as_ref().unwrap_or(root);
    let c: Vec<DVec3> = star.iter().map(feature_anchor).collect::<Option<_>>()?;
    let s = bilinear([c[0], c[1], c[2], c[3]], uv);
    let (du, dv) = to_start(s.du, s.dv, jac);
    Some((s.position, du, dv, None))
}

/// The level-1 refinement of a cage, with what each child vertex and face comes from.
struct LevelOne {
    level: super::level::Level,
    positions: Vec<DVec3>,
    origins: Vec<FaceOrigin>,
    kinds: Vec<ChildVertex>,
    /// Child vertex of each smooth corner (cage half-edge), else `u32::MAX`.
    corner_child: Vec<u32>,
}

fn level_one(surface: &SubdivSurface) -> Rc<LevelOne> {
    thread_local! {
        static LAST: RefCell<Option<(u64, Rc<LevelOne>)>> = const { RefCell::new(None) };
    }
    if let Some(one) = LAST.with(|l| {
        l.borrow()
            .as_ref()
            .filter(|(id, _)| *id == surface.id())
            .map(|(_, o)| o.clone())
    }) {
        return one;
    }
    let base = surface.base_level();
    let (level, stencils, origins) =
        super::doo_sabin::refine_traced(base, surface.crease_method(), &surface.cage().source)
            .expect("the refinement of a valid level is valid");
    let positions = stencils.apply(surface.base_positions());
    let kinds = child_vertices(base);
    let mut corner_child = vec![u32::MAX; base.topo.half_edge_count()];
    for (i, k) in kinds.iter().enumerate() {
        if let ChildVertex::Corner { half_edge } = *k {
            corner_child[half_edge as usize] = i as u32;
        }
    }
    let one = Rc::new(LevelOne {
        level,
        positions,
        origins,
        kinds,
        corner_child,
    });
    LAST.with(|l| *l.borrow_mut() = Some((surface.id(), one.clone())));
    one
}

/// A level-1 node of a cage face next to features, and the quadrilateral of the face's
/// chart it covers, corners in node order (bilinear in the node's (s, t)). The chart of
/// a quad is its (u, v); that of another face the regular polygon with vertex i at
/// angle 2πi/n, each sub-face mapped bilinearly onto its kite (vertex i, midpoint of
/// edge i, centre, midpoint of edge i − 1).
#[derive(Clone, Debug)]
struct FeatureNode {
    star: FeatureStar,
    q: [DVec2; 4],
}

impl FeatureNode {
    fn at(&self, st: DVec2) -> DVec2 {
        let q = &self.q;
        q[0] * ((1.0 - st.x) * (1.0 - st.y))
            + q[1] * (st.x * (1.0 - st.y))
            + q[2] * (st.x * st.y)
            + q[3] * ((1.0 - st.x) * st.y)
    }
    /// d(chart)/d(s, t).
    fn jacobian(&self, st: DVec2) -> DMat2 {
        let q = &self.q;
        DMat2::from_cols(
            (q[1] - q[0]) * (1.0 - st.y) + (q[2] - q[3]) * st.y,
            (q[3] - q[0]) * (1.0 - st.x) + (q[2] - q[1]) * st.x,
        )
    }
    /// The node parameter of chart point `x`, if the node holds it (Newton's method on
    /// the bilinear map: one step where the quadrilateral is a parallelogram). Outside
    /// the quadrilateral Newton's method may stop anywhere, so the result must map back
    /// to `x`.
    fn locate(&self, x: DVec2) -> Option<DVec2> {
        self.locate_within(x, 1e-9)
    }

    /// [`FeatureNode::locate`], accepting points up to `slack` outside in (s, t).
    fn locate_within(&self, x: DVec2, slack: f64) -> Option<DVec2> {
        if let Some(k) = self.collapsed_side() {
            return self.locate_in_triangle(k, x, slack);
        }
        // Outside the bounding box: no Newton iterations.
        let lo = self.q.iter().fold(DVec2::INFINITY, |a, c| a.min(*c)) - 1e-9;
        let hi = self.q.iter().fold(DVec2::NEG_INFINITY, |a, c| a.max(*c)) + 1e-9;
        if x.cmplt(lo).any() || x.cmpgt(hi).any() {
            return None;
        }
        let mut st = DVec2::splat(0.5);
        for _ in 0..32 {
            let j = self.jacobian(st);
            if j.determinant().abs() < 1e-300 {
                return None;
            }
            let step = j.inverse() * (self.at(st) - x);
            st -= step;
            if step.length() < 1e-15 {
                break;
            }
        }
        let inside =
            (-slack..=1.0 + slack).contains(&st.x) && (-slack..=1.0 + slack).contains(&st.y);
        let solved = (self.at(st) - x).length() < 1e-12;
        (inside && solved).then(|| st.clamp(DVec2::ZERO, DVec2::ONE))
    }
}

impl FeatureNode {
    /// The side k → k + 1 whose two corners coincide (both faces there are anchored at
    /// one corner vertex off creases: the node is a triangle in the chart), if any.
    fn collapsed_side(&self) -> Option<usize> {
        let q = &self.q;
        (0..4).find(|&k| q[k] == q[(k + 1) % 4])
    }

    /// [`FeatureNode::locate`] on a node whose side k → k + 1 collapses to the apex a of
    /// the chart triangle (a, c, d), c = q[k + 2], d = q[k + 3]: the bilinear map is
    /// (1 − r)·((1 − w)·c + w·d) + r·a along its other two sides, so r is the
    /// barycentric weight of a and w that of d among the rest (½ at the apex itself).
    fn locate_in_triangle(&self, k: usize, x: DVec2, slack: f64) -> Option<DVec2> {
        let q = &self.q;
        let (a, c, d) = (q[k], q[(k + 2) % 4], q[(k + 3) % 4]);
        let m = DMat2::from_cols(c - a, d - a);
        if m.determinant().abs() < 1e-300 {
            return None;
        }
        let l = m.inverse() * (x - a);
        let (lc, ld) = (l.x, l.y);
        let r = 1.0 - lc - ld;
        if r < -slack || lc < -slack || ld < -slack {
            return None;
        }
        let r = r.clamp(0.0, 1.0);
        let w = if lc + ld > 1e-300 {
            (ld / (lc + ld)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        // The bilinear map with corners k and k + 1 merged, read off per k.
        let st = match k {
            // q2 = q3 = a: (1 − t)·((1 − s)·q0 + s·q1) + t·a.
            2 => DVec2::new(w, r),
            // q3 = q0 = a: (1 − s)·a + s·((1 − t)·q1 + t·q2).
            3 => DVec2::new(1.0 - r, w),
            // q0 = q1 = a: (1 − t)·a + t·(s·q2 + (1 − s)·q3).
            0 => DVec2::new(1.0 - w, 1.0 - r),
            // q1 = q2 = a: s·a + (1 − s)·((1 − t)·q0 + t·q3).
            _ => DVec2::new(r, 1.0 - w),
        };
        Some(st)
    }
}

/// Vertex `i` of an n-gon's chart ([`FeatureNode`]).
fn chart_vertex(n: usize, i: usize) -> DVec2 {
    if n == 4 {
        CORNERS[i]
    } else {
        let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        DVec2::new(a.cos(), a.sin())
    }
}

/// Sub-face `sub` of an n-gon in its chart: the point at `uv` and d(chart)/d(uv).
fn sub_face_chart(n: usize, sub: usize, uv: DVec2) -> (DVec2, DMat2) {
    let p = chart_vertex(n, sub);
    let m = (p + chart_vertex(n, (sub + 1) % n)) * 0.5;
    let o = DVec2::ZERO;
    let w = (p + chart_vertex(n, (sub + n - 1) % n)) * 0.5;
    let (u, v) = (uv.x, uv.y);
    let x = p * ((1.0 - u) * (1.0 - v)) + m * (u * (1.0 - v)) + o * (u * v) + w * ((1.0 - u) * v);
    let j = DMat2::from_cols(
        (m - p) * (1.0 - v) + (o - w) * v,
        (w - p) * (1.0 - u) + (o - m) * u,
    );
    (x, j)
}

/// What covers a cage face next to sharp features: level-1 nodes and, at corners whose
/// crease point has a sector of three faces, crease-sector triangles (docs/tessellation.md,
/// "Doo-Sabin next to sharp features").
#[derive(Clone, Debug, Default)]
struct FeatureCover {
    /// A face whose every corner is a one-face sector: its limit is the flat region
    /// inside its crease curve, which covers the whole chart.
    flat: Option<FlatFace>,
    /// A quad with one one-face-sector corner next to other features: the chain node
    /// and the flat part at that corner cover the whole chart.
    chain: Option<ChainCorner>,
    /// The same for a triangle whose one corner is a one-face sector.
    chain_triangle: Option<ChainTriangle>,
    nodes: Vec<FeatureNode>,
    sectors: Vec<CreaseSector>,
    /// The radial reparameterizations around the face's corner vertices off creases.
    cones: Vec<Cone>,
    /// The refinement depth of its nodes ([`eval_feature`]).
    depth: usize,
    /// Nodes whose F-face is a face of a dart edge.
    pairs: Vec<PairNode>,
    /// The parts of dart ends' nodes in this face.
    darts: Vec<DartHalf>,
}

/// A corner vertex off creases (a cone point) at chart point `apex`: its faces collapse
/// onto it by λ per level (`collapse_rate`) while the node parameter halves, so the
/// surface is ≈ λ^k = ρⁿ^(log₂ 1/λ) away at node-chart distance ρⁿ, far slower than the
/// chart. Within `radius` of the apex the chart is reparameterized radially,
/// ρⁿ = R·g(ρ/R) with g(x) = x^a·e^((a − 1)(1 − x)), a = 1 / log₂(1/λ): the surface is then
/// about proportional to the chart distance, and g(1) = 1, g'(1) = 1 (C¹ at the circle).
/// The radius is the same fraction of the chart side in every face at the vertex, so the
/// two faces of an edge through it reparameterize it alike.
#[derive(Clone, Copy, Debug)]
struct Cone {
    apex: DVec2,
    radius: f64,
    power: f64,
}

impl Cone {
    /// The node-chart point of chart point `x` and d(node chart)/d(chart).
    fn map(&self, x: DVec2) -> (DVec2, DMat2) {
        let d = x - self.apex;
        let rho = d.length();
        if rho >= self.radius {
            return (x, DMat2::IDENTITY);
        }
        let (a, r) = (self.power, self.radius);
        let xr = rho / r;
        if xr == 0.0 {
            return (self.apex, DMat2::ZERO);
        }
        // Φ = apex + h(ρ)·d, h = R·g(ρ/R)/ρ; DΦ = h·I + h'(ρ)·d dᵀ/ρ.
        let g = xr.powf(a) * ((a - 1.0) * (1.0 - xr)).exp();
        let h = g / xr;
        // h(ρ) = g(x)/x with x = ρ/R: dh/dρ = (g'(x)/x − g(x)/x²)/R, g' = g·(a/x − (a − 1)).
        let dg = g * (a / xr - (a - 1.0));
        let dh = (dg / xr - g / (xr * xr)) / r;
        let outer = DMat2::from_cols(d * d.x, d * d.y) * (dh / rho);
        (
            self.apex + d * h,
            DMat2::from_diagonal(DVec2::splat(h)) + outer,
        )
    }
}

/// The rate at which the faces at a corner vertex off creases collapse onto it: the
/// largest spectral radius of the corner masks of an n-gon with that corner fixed, over
/// the cage faces at the vertex and the E-triangles (n = 3) born at it each level.
fn cone_collapse_rate(sizes: impl Iterator<Item = usize>) -> f64 {
    let rate = |n: usize| {
        // Power iteration on the positive (n − 1)² matrix of the free corners' weights.
        let m = n - 1;
        let mut x = vec![1.0f64; m];
        let mut lambda = 0.0;
        for _ in 0..200 {
            let y: Vec<f64> = (0..m)
                .map(|t| {
                    with_corner_weights(n, |w| (0..m).map(|j| w[(j + n - t) % n] * x[j]).sum())
                })
                .collect();
            lambda = y.iter().copied().fold(0.0, f64::max);
            x = y.iter().map(|v| v / lambda).collect();
        }
        lambda
    };
    sizes.chain([3]).map(rate).fold(0.0, f64::max)
}

/// The level-1 refinement seen from one cage face: its faces as [`FeatureFace`]s and the
/// parameters of their anchors in the face's chart ([`FeatureNode`]).
struct FaceLevelOne {
    one: Rc<LevelOne>,
    face: usize,
    cage_face: Vec<u32>,
    edges: Vec<u32>,
}

impl FaceLevelOne {
    fn new(surface: &SubdivSurface, face: usize) -> FaceLevelOne {
        let t0 = &surface.base_level().topo;
        FaceLevelOne {
            one: level_one(surface),
            face,
            cage_face: t0.face(face).to_vec(),
            edges: t0.face_edges(face).collect(),
        }
    }

    fn vertex_uv(&self, v: u32) -> Option<DVec2> {
        let n = self.cage_face.len();
        self.cage_face
            .iter()
            .position(|&x| x == v)
            .map(|i| chart_vertex(n, i))
    }

    fn edge_uv(&self, e: u32) -> Option<DVec2> {
        let n = self.cage_face.len();
        self.edges
            .iter()
            .position(|&x| x == e)
            .map(|i| (chart_vertex(n, i) + chart_vertex(n, (i + 1) % n)) * 0.5)
    }

    /// Level-1 face `g` from its vertex `y`, and the parameter of its anchor in this
    /// face's chart (`None` where it has none).
    fn face_at(&self, g: usize, y: u32) -> (FeatureFace, Option<DVec2>) {
        let (one, l1, t1) = (&self.one, &self.one.level, &self.one.level.topo);
        let verts = t1.face(g);
        let n = verts.len();
        let start = verts.iter().position(|&v| v == y).unwrap_or(0);
        let order: Vec<u32> = (0..n).map(|k| verts[(start + k) % n]).collect();
        let face_edges: Vec<u32> = t1.face_edges(g).collect();
        let ff = FeatureFace {
            p: order.iter().map(|&v| one.positions[v as usize]).collect(),
            pinned: order
                .iter()
                .map(|&v| l1.rule[v as usize] == Rule::Corner)
                .collect(),
            sharp: (0..n)
                .map(|k| l1.edge_sharpness[face_edges[(start + k) % n] as usize] > 0.0)
                .collect(),
        };
        if verts[start] != y {
            return (ff, None);
        }
        let centre = if self.cage_face.len() == 4 {
            DVec2::splat(0.5)
        } else {
            DVec2::ZERO
        };
        let sharp_k: Vec<usize> = (0..n).filter(|&k| ff.sharp[k]).collect();
        let pinned_k: Vec<usize> = (0..n).filter(|&k| ff.pinned[k]).collect();
        let param = match (sharp_k.as_slice(), pinned_k.as_slice()) {
            ([], []) => match one.origins[g] {
                FaceOrigin::Face(_) => Some(centre),
                FaceOrigin::Edge(e) => self.edge_uv(e),
                FaceOrigin::Vertex { vertex, .. } => self.vertex_uv(vertex),
            },
            (&[k], []) => {
                let (a, b) = (order[k], order[(k + 1) % n]);
                match (one.kinds[a as usize], one.kinds[b as usize]) {
                    (
                        ChildVertex::Crease { edge: ea, end: va },
                        ChildVertex::Crease { edge: eb, end: vb },
                    ) => {
                        if ea == eb {
                            self.edge_uv(ea)
                        } else if va == vb {
                            self.vertex_uv(va)
                        } else {
                            None
                        }
                    }
                    _ => None,
                }
            }
            (_, &[k]) => match one.kinds[order[k] as usize] {
                ChildVertex::Pinned { vertex } => self.vertex_uv(vertex),
                _ => None,
            },
            _ => None,
        };
        (ff, param)
    }

    /// The level-1 F-face of the face holding child vertex `y`, and y's half-edge in it.
    fn f_face_at(&self, y: u32) -> Option<(usize, u32)> {
        let t1 = &self.one.level.topo;
        let g = (0..t1.face_count()).find(|&g| {
            self.one.origins[g] == FaceOrigin::Face(self.face as u32) && t1.face(g).contains(&y)
        })?;
        let h = t1
            .face_half_edges(g)
            .find(|&h| t1.half_edge(h).origin == y)?;
        Some((g, h))
    }

    /// The four level-1 faces around `y` (a smooth corner's child in this face) in node
    /// order (V, E_lead, F, E_trail).
    fn ring(&self, y: u32) -> Option<[usize; 4]> {
        let t1 = &self.one.level.topo;
        // The ring of y from its F-face, across the edge entering y each time: F,
        // E_trail, V, E_lead; the node layout starts at V.
        let (f_face, mut h) = self.f_face_at(y)?;
        let mut walked = Vec::new();
        for _ in 0..4 {
            walked.push(t1.half_edge(h).face as usize);
            h = t1.half_edge(t1.prev(h)).twin;
            if h == INVALID {
                return None;
            }
        }
        if t1.half_edge(h).face as usize != f_face {
            return None;
        }
        Some([walked[2], walked[3], walked[0], walked[1]])
    }

    /// The node of level-1 vertex `y` (a smooth corner's child in this face): its star in
    /// node order (V, E_lead, F, E_trail) and its faces' anchor parameters.
    fn node(&self, y: u32) -> Option<(FeatureStar, [Option<DVec2>; 4])> {
        let ring = self.ring(y)?;
        let mut star = Vec::with_capacity(4);
        let mut params = [None; 4];
        for (k, g) in ring.into_iter().enumerate() {
            let (ff, param) = self.face_at(g, y);
            star.push(ff);
            params[k] = param;
        }
        Some((star, params))
    }
}

/// The face's level-1 nodes and crease-sector triangles, if their anchors' parameters tile
/// the face (see docs/tessellation.md), or its [`FlatFace`], [`ChainCorner`] or
/// [`ChainTriangle`]; next to darts also pair nodes and dart halves; `None` where they do
/// not (semi-sharp features, other darts).
fn feature_cover(surface: &SubdivSurface, face: usize) -> Option<FeatureCover> {
    let base = surface.base_level();
    let t0 = &base.topo;
    if !features_supported(surface) {
        return None;
    }
    if let Some(flat) = flat_face(surface, face) {
        return Some(FeatureCover {
            flat: Some(flat),
            ..FeatureCover::default()
        });
    }
    let charts = FaceLevelOne::new(surface, face);
    if let Some(chain) = chain_corner(surface, face, &charts, CHAIN_LEVELS) {
        return Some(FeatureCover {
            chain: Some(chain),
            ..FeatureCover::default()
        });
    }
    if let Some(chain) = chain_triangle(surface, face, &charts, CHAIN_LEVELS) {
        return Some(FeatureCover {
            chain_triangle: Some(chain),
            ..FeatureCover::default()
        });
    }
    let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
    let cage_face = t0.face(face);
    let n_face = cage_face.len();
    let face_at = |g: usize, y: u32| -> Option<(FeatureFace, DVec2)> {
        let (ff, param) = charts.face_at(g, y);
        Some((ff, param?))
    };
    let mut cover = FeatureCover {
        depth: MAX_DEPTH,
        ..FeatureCover::default()
    };
    for (i, &v) in cage_face.iter().enumerate() {
        let sharp_edge = t0
            .vertex_edges(v)
            .iter()
            .any(|&e| base.edge_sharpness[e as usize] > 0.0);
        if base.rule[v as usize] != Rule::Corner || sharp_edge || t0.is_boundary_vertex(v) {
            continue;
        }
        let sizes: Vec<usize> = t0
            .vertex_ring(v)
            .iter()
            .map(|&h| t0.face_size(t0.half_edge(h).face as usize))
            .collect();
        let lambda = cone_collapse_rate(sizes.iter().copied());
        // Half of the fraction of a side that keeps the disc off the face's far sides.
        let fraction = 0.5
            * sizes
                .iter()
                .map(|&n| (2.0 * std::f64::consts::PI / n as f64).sin().min(1.0))
                .fold(1.0, f64::min);
        let side = if n_face == 4 {
            1.0
        } else {
            2.0 * (std::f64::consts::PI / n_face as f64).sin()
        };
        cover.cones.push(Cone {
            apex: chart_vertex(n_face, i),
            radius: fraction * side,
            power: (std::f64::consts::LN_2 / (1.0 / lambda).ln()).min(MAX_CONE_POWER),
        });
        // Deep enough for the faces at the vertex to shrink to 1e-10 of their size.
        let depth = (1e-10f64.ln() / lambda.ln()).ceil() as usize;
        cover.depth = cover.depth.max(depth);
    }
    let mut area = 0.0;
    for h0 in t0.face_half_edges(face) {
        let y = one.corner_child[h0 as usize];
        if y == u32::MAX {
            // A crease corner: its crease point's sector of three faces, if it has one.
            if let Some(c) = crease_child(one, base, h0) {
                let v = t0.half_edge(h0).origin;
                if base.rule[v as usize] == Rule::Dart && t0.vertex_ring(v).len() == 3 {
                    let (halves, _) = charts.dart_three_regions(base, h0)?;
                    area += halves.iter().map(DartHalf::area).sum::<f64>();
                    cover.darts.extend(halves);
                    continue;
                }
                if base.rule[v as usize] == Rule::Dart {
                    let half = charts
                        .dart_half(base, h0, c)
                        .or_else(|| charts.dart_corner_half(base, h0, c))?;
                    area += half.area();
                    cover.darts.push(half);
                    continue;
                }
                let (f_face, h) = charts.f_face_at(c)?;
                let Some(ring) = crease_sector_ring(t1, l1, f_face, h) else {
                    continue;
                };
                let mut faces = Vec::with_capacity(3);
                let mut tri = [DVec2::ZERO; 3];
                for (k, g) in ring.into_iter().enumerate() {
                    let (ff, param) = face_at(g, c)?;
                    faces.push(ff);
                    tri[k] = param;
                }
                let sector = CreaseSector {
                    faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
                    tri,
                };
                if !sector.supported(4) {
                    return None;
                }
                area += sector.area();
                cover.sectors.push(sector);
            }
            continue;
        }
        let v = t0.half_edge(h0).origin;
        if base.rule[v as usize] == Rule::Dart && t0.vertex_ring(v).len() == 3 {
            // The third face at a dart of valence 3.
            let (halves, kites) = charts.dart_three_regions(base, h0)?;
            area += halves.iter().map(DartHalf::area).sum::<f64>();
            for kite in &kites {
                let q = &kite.q;
                if !is_convex_quad(q) {
                    return None;
                }
                let shoelace: f64 =
                    (0..4).map(|k| q[k].perp_dot(q[(k + 1) % 4])).sum::<f64>() * 0.5;
                area += shoelace.abs();
            }
            cover.darts.extend(halves);
            cover.nodes.extend(kites);
            continue;
        }
        let (star, params) = charts.node(y)?;
        let params: Vec<DVec2> = params.into_iter().collect::<Option<_>>()?;
        if let Some(pair) = charts.pair_node(y) {
            let q = [params[0], params[1], params[2], params[3]];
            if !is_convex_quad(&q) {
                return None;
            }
            let shoelace: f64 = (0..4).map(|k| q[k].perp_dot(q[(k + 1) % 4])).sum::<f64>() * 0.5;
            area += shoelace.abs();
            cover.pairs.push(PairNode {
                node: FeatureNode { star, q },
                star: pair,
            });
            continue;
        }
        if !feature_star_supported(&star) {
            return None;
        }
        let q = [params[0], params[1], params[2], params[3]];
        // An axis-aligned rectangle of a quad (next to a sharp edge or a boundary corner)
        // or a convex quadrilateral (a node of a polygon; next to a crease sector).
        // Or a triangle: at a corner vertex off creases two of the node's faces (the
        // F-face and an E-face, both with that vertex as a corner) collapse onto it.
        if !(is_rectangle(&q) || is_convex_quad(&q) || is_cone_triangle(&star, &q)) {
            return None;
        }
        let shoelace: f64 = (0..4).map(|k| q[k].perp_dot(q[(k + 1) % 4])).sum::<f64>() * 0.5;
        area += shoelace.abs();
        cover.nodes.push(FeatureNode { star, q });
    }
    // The regions tile the face: inside it, total area that of the chart, and disjoint
    // interiors (rectangles of a quad are checked pairwise; every region by sampling: a
    // grid of chart points, each inside exactly one region).
    let bounds = |n: &FeatureNode| {
        let lo = n.q.iter().fold(DVec2::INFINITY, |a, c| a.min(*c));
        let hi = n.q.iter().fold(DVec2::NEG_INFINITY, |a, c| a.max(*c));
        (lo, hi)
    };
    if n_face == 4 {
        for (i, a) in cover.nodes.iter().enumerate() {
            let (lo, hi) = bounds(a);
            if lo.min_element() < -1e-12 || hi.max_element() > 1.0 + 1e-12 {
                return None;
            }
            for b in cover.nodes[i + 1..]
                .iter()
                .filter(|b| is_rectangle(&a.q) && is_rectangle(&b.q))
            {
                let (lo2, hi2) = bounds(b);
                let overlap = (hi.min(hi2) - lo.max(lo2)).max(DVec2::ZERO);
                if overlap.x * overlap.y > 1e-12 {
                    return None;
                }
            }
        }
    }
    let chart_area = if n_face == 4 {
        1.0
    } else {
        0.5 * n_face as f64 * (2.0 * std::f64::consts::PI / n_face as f64).sin()
    };
    if (area - chart_area).abs() > 1e-9 || !cover.tiles_chart(n_face) {
        return None;
    }
    Some(cover)
}

/// An axis-aligned rectangle of positive area, corners in order.
fn is_rectangle(q: &[DVec2; 4]) -> bool {
    let (axis_s, axis_t) = (q[1] - q[0], q[3] - q[0]);
    (q[0] + q[2] - q[1] - q[3]).length() < 1e-12
        && axis_s.x * axis_s.y == 0.0
        && axis_t.x * axis_t.y == 0.0
        && axis_s.perp_dot(axis_t).abs() > 1e-12
}

/// Convex, counter-clockwise or clockwise; a corner may sit on a straight side (a
/// triangle's node whose F-face anchor is the midpoint of its sharp edge).
fn is_convex_quad(q: &[DVec2; 4]) -> bool {
    let turns: Vec<f64> = (0..4)
        .map(|k| (q[(k + 1) % 4] - q[k]).perp_dot(q[(k + 2) % 4] - q[(k + 1) % 4]))
        .collect();
    let bent = turns.iter().filter(|c| c.abs() > 1e-12).count();
    bent >= 3 && (turns.iter().all(|&c| c > -1e-12) || turns.iter().all(|&c| c < 1e-12))
}

/// A node whose side k → k + 1 collapses in the chart and on the surface: faces k and
/// k + 1 share their edge from the node vertex to a corner vertex (face k enters the
/// node vertex from it, face k + 1 leaves towards it), both are anchored there, and the
/// other three chart corners span a triangle. Refinement keeps the side collapsed (the
/// E-face of that edge is a triangle on the corner vertex again).
fn is_cone_triangle(star: &FeatureStar, q: &[DVec2; 4]) -> bool {
    let sides: Vec<usize> = (0..4).filter(|&k| q[k] == q[(k + 1) % 4]).collect();
    let &[k] = sides.as_slice() else {
        return false;
    };
    let (f, g) = (&star[k], &star[(k + 1) % 4]);
    let (last, lead) = (f.p.len() - 1, 1 % g.p.len());
    let on_corner = f.pinned[last] && g.pinned[lead] && f.p[last] == g.p[lead];
    let anchored = feature_anchor(f).is_some_and(|a| a == f.p[last])
        && feature_anchor(g).is_some_and(|a| a == g.p[lead]);
    let (a, c, d) = (q[k], q[(k + 2) % 4], q[(k + 3) % 4]);
    on_corner && anchored && (c - a).perp_dot(d - a).abs() > 1e-12
}

/// Whether `x` lies in the chart of an n-gon (quads: the unit square; others: the regular
/// polygon with vertex i at angle 2πi/n), `margin` inside.
fn in_chart(n: usize, x: DVec2, margin: f64) -> bool {
    (0..n).all(|i| {
        let (a, b) = (chart_vertex(n, i), chart_vertex(n, (i + 1) % n));
        let side = if n == 4 { 1.0 } else { (b - a).length() };
        (b - a).perp_dot(x - a) / side > margin
    })
}

/// The level-1 crease point that cage corner `h0` spawns when exactly one of its edges is
/// sharp and its vertex is no corner vertex.
fn crease_child(one: &LevelOne, base: &super::level::Level, h0: u32) -> Option<u32> {
    let t0 = &base.topo;
    let v = t0.half_edge(h0).origin;
    let (lead, trail) = (t0.half_edge(h0).edge, t0.half_edge(t0.prev(h0)).edge);
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    if sharp(lead) == sharp(trail) || base.rule[v as usize] == Rule::Corner {
        return None;
    }
    let edge = if sharp(lead) { lead } else { trail };
    one.kinds
        .iter()
        .position(|k| *k == ChildVertex::Crease { edge, end: v })
        .map(|i| i as u32)
}

/// The three level-1 faces around crease point `c` (half-edge `h` from it in face
/// `f_face`) between its two sharp edges, ordered [a, m, b] as [`CreaseSector`] wants, if
/// that sector has exactly three faces.
fn crease_sector_ring(
    t1: &crate::mesh::Topology,
    l1: &super::level::Level,
    f_face: usize,
    h: u32,
) -> Option<[usize; 3]> {
    let sharp = |h: u32| l1.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0;
    let face_of = |h: u32| t1.half_edge(h).face as usize;
    if sharp(h) && !sharp(t1.prev(h)) {
        // f_face leads with the sharp edge: it is face a; walk across entering edges.
        let hm = t1.half_edge(t1.prev(h)).twin;
        if hm == INVALID || sharp(t1.prev(hm)) {
            return None;
        }
        let hb = t1.half_edge(t1.prev(hm)).twin;
        if hb == INVALID || !sharp(t1.prev(hb)) || sharp(hb) {
            return None;
        }
        Some([f_face, face_of(hm), face_of(hb)])
    } else if !sharp(h) && sharp(t1.prev(h)) {
        // f_face ends with the sharp edge: it is face b; walk across leading edges.
        let tm = t1.half_edge(h).twin;
        if tm == INVALID {
            return None;
        }
        let hm = t1.next(tm);
        if sharp(hm) {
            return None;
        }
        let ta = t1.half_edge(hm).twin;
        if ta == INVALID {
            return None;
        }
        let ha = t1.next(ta);
        if !sharp(ha) || sharp(t1.prev(ha)) {
            return None;
        }
        Some([face_of(ha), face_of(hm), f_face])
    } else {
        None
    }
}

/// A crease-sector triangle: the three faces around a crease point whose sector between
/// its two sharp edges has three faces (a crease vertex of three or more faces spawns such
/// points, and so do they), each from the crease point — `a` leading with a sharp edge,
/// `m` across a's entering edge, `b` across m's, ending with a sharp edge (the chord) —
/// and the chart triangle of their anchors. One Doo–Sabin step turns it into the node of
/// m's corner (a parallelogram: the triangle's midpoint subdivision without its two
/// corners on the crease) and the sectors of the two crease-point children, the corner
/// triangles at a's and b's anchors; nodes of every level tile it.
#[derive(Clone, Debug)]
struct CreaseSector {
    faces: [FeatureFace; 3],
    tri: [DVec2; 3],
}

/// `f` rotated to start at its vertex at `p`.
fn starting_at(f: &FeatureFace, p: DVec3) -> Option<FeatureFace> {
    let n = f.p.len();
    let k = f.p.iter().position(|&q| q == p)?;
    let rot = |v: &Vec<bool>| (0..n).map(|i| v[(k + i) % n]).collect();
    Some(FeatureFace {
        p: (0..n).map(|i| f.p[(k + i) % n]).collect(),
        pinned: rot(&f.pinned),
        sharp: rot(&f.sharp),
    })
}

impl CreaseSector {
    fn area(&self) -> f64 {
        let t = &self.tri;
        0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs()
    }

    /// Barycentric coordinates of chart point `x` (weights of a, m, b).
    fn barycentric(&self, x: DVec2) -> DVec3 {
        let t = &self.tri;
        let l = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0]);
        DVec3::new(1.0 - l.x - l.y, l.x, l.y)
    }

    /// One Doo–Sabin step: the node of m's corner and the sectors at a's and b's corners
    /// (`doo_sabin::refine`'s rules, as [`feature_child`]).
    fn children(&self) -> Option<(FeatureNode, CreaseSector, CreaseSector)> {
        let [fa, fm, fb] = &self.faces;
        // A face may have one-face-sector corners (the F-face of a one-face sector next to
        // smooth faces: grid_tris_edge_only's corners, [`ChainTriangle`]).
        let ((ka, sa), (km, sm), (kb, sb)) =
            (f_face_corners(fa), f_face_corners(fm), f_face_corners(fb));
        let (ca, cm, cb) = (ka[0], km[0], kb[0]);
        if ca.1 != CornerKind::Crease || cm.1 != CornerKind::Smooth || cb.1 != CornerKind::Crease {
            return None;
        }
        let f_a = feature_face(&ka, &sa);
        let f_m = feature_face(&km, &sm);
        let f_b = feature_face(&kb, &sb);
        let (a_last, m_first, m_last, b_first) = (ka[ka.len() - 1], km[1], km[km.len() - 1], kb[1]);
        // E-faces of a's trailing edge (= m's leading one) and of m's trailing edge; the
        // V-face of the crease point, whose edge b → a is the chord.
        let e_am = feature_face(
            &[ca, a_last, m_first, cm],
            &[false, is_chord(a_last, m_first), false, false],
        );
        let e_mb = feature_face(
            &[cm, m_last, b_first, cb],
            &[false, is_chord(m_last, b_first), false, false],
        );
        let v = feature_face(&[ca, cm, cb], &[false, false, true]);
        let [pa, pm, pb] = self.tri;
        let node = FeatureNode {
            star: vec![
                starting_at(&v, cm.0)?,
                starting_at(&e_am, cm.0)?,
                f_m,
                e_mb.clone(),
            ],
            q: [(pa + pb) * 0.5, (pa + pm) * 0.5, pm, (pm + pb) * 0.5],
        };
        let at_a = CreaseSector {
            faces: [f_a, e_am, v.clone()],
            tri: [pa, (pa + pm) * 0.5, (pa + pb) * 0.5],
        };
        let at_b = CreaseSector {
            faces: [starting_at(&v, cb.0)?, starting_at(&e_mb, cb.0)?, f_b],
            tri: [(pa + pb) * 0.5, (pm + pb) * 0.5, pb],
        };
        Some((node, at_a, at_b))
    }

    /// Whether every face has an anchor and the refinement keeps the structure for
    /// `depth` levels (every node supported, every child a crease sector).
    fn supported(&self, depth: usize) -> bool {
        if self.area() < 1e-300 || self.faces.iter().any(|f| feature_anchor(f).is_none()) {
            return false;
        }
        if depth == 0 {
            return true;
        }
        match self.children() {
            Some((node, a, b)) => {
                feature_star_supported(&node.star)
                    && a.supported(depth - 1)
                    && b.supported(depth - 1)
            }
            None => false,
        }
    }
}

/// Position, ∂x, ∂y (chart) and exact normal in a crease sector: the node of the level
/// holding `x`, or at [`MAX_DEPTH`] linear between the sector's three anchors (along the
/// crease the triangle is then 2⁻²⁴ of the face long).
fn eval_sector(root: &CreaseSector, x: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    let mut owned: Option<CreaseSector> = None;
    for _ in 1..MAX_DEPTH {
        let sector = owned.as_ref().unwrap_or(root);
        let (node, a, b) = sector.children()?;
        if let Some(st) = node.locate(x) {
            // A parallelogram: d(st)/d(chart) is constant.
            let jac = node.jacobian(st).inverse();
            let (p, ps, pt, normal) = eval_feature(&node.star, st, MAX_DEPTH)?;
            let (dx, dy) = to_start(ps, pt, jac);
            return Some((p, dx, dy, normal));
        }
        let inside = |s: &CreaseSector| s.barycentric(x).min_element();
        owned = Some(if inside(&a) >= inside(&b) { a } else { b });
    }
    let sector = owned.as_ref().unwrap_or(root);
    let c: Vec<DVec3> = sector
        .faces
        .iter()
        .map(feature_anchor)
        .collect::<Option<_>>()?;
    let t = &sector.tri;
    let inv = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse();
    let l = inv * (x - t[0]);
    let (ea, eb) = (c[1] - c[0], c[2] - c[0]);
    let (dx, dy) = to_start(ea, eb, inv);
    Some((c[0] + ea * l.x + eb * l.y, dx, dy, None))
}

/// A cage face whose every corner is a one-face sector (a crease vertex whose two sharp
/// edges are this face's edges there), planar and convex, such as the top of
/// `cube_crease_sharp`. Its F-faces never shrink: each is the Chaikin polygon of the
/// last (the corner's two crease points sit ¾–¼ along its two sharp edges), so the limit
/// is the flat region inside the closed quadratic B-spline of the face polygon, which
/// passes through the edge midpoints at the cage vertices' knots ± ½ (docs/tessellation.md,
/// "One-face sectors"). The chart is mapped radially: chart point x = c + ρ·(boundary
/// point at edge i, parameter t) goes to C + ρ·(B_i(t) − C), C the vertex centroid, B_i
/// the crease curve over edge i with the parameter of the neighbouring faces (vertex i's
/// knot at t = 0, the edge midpoint at t = ½). A chart corner's 90° then opens onto the
/// 180° of the smooth crease there, split by the segment to C, so the tessellator's corner
/// triangles are proper triangles (a per-face [0,1]² fill has du ∥ dv at its corners).
/// The image is the cone from C over the curve: flat for a planar polygon, and what the
/// uniform limit meshes converge to in any case (they fan each level's F-face from its
/// centroid, which Chaikin keeps at C), so a polygon planar only to the cage's rounding
/// stays within that rounding of its plane. Normals are du × dv.
#[derive(Clone, Debug)]
struct FlatFace {
    polygon: Vec<DVec3>,
    centre: DVec3,
}

/// Newell's normal of a polygon about a point `centre` (its centroid), not normalized:
/// twice the vector area, facing the side from which the polygon runs counter-clockwise.
fn newell_normal(polygon: &[DVec3], centre: DVec3) -> DVec3 {
    let n = polygon.len();
    (0..n)
        .map(|k| (polygon[k] - centre).cross(polygon[(k + 1) % n] - centre))
        .sum()
}

/// The [`FlatFace`] of `face`, if it is one.
fn flat_face(surface: &SubdivSurface, face: usize) -> Option<FlatFace> {
    let base = surface.base_level();
    let t0 = &base.topo;
    let verts = t0.face(face);
    let sharp = t0
        .face_edges(face)
        .all(|e| base.edge_sharpness[e as usize] > 0.0);
    // Two sharp edges at each vertex (Rule::Crease), both of them this face's.
    if !sharp || verts.iter().any(|&v| base.rule[v as usize] != Rule::Crease) {
        return None;
    }
    let polygon: Vec<DVec3> = verts
        .iter()
        .map(|&v| surface.base_positions()[v as usize])
        .collect();
    let n = polygon.len();
    let centre = centroid(&polygon);
    let normal = newell_normal(&polygon, centre).try_normalize()?;
    let size = polygon
        .iter()
        .map(|p| p.distance(centre))
        .fold(0.0, f64::max);
    // Planar to 1e-6 of its size (cages are single precision: decimal coordinates are
    // planar only to their rounding; a bent one-face sector has no flat limit, and no
    // other filling convention is chosen) and strictly convex in that plane (then C lies
    // inside the curve, which is convex, and every ray from C crosses it once).
    let planar = polygon
        .iter()
        .all(|p| (*p - centre).dot(normal).abs() <= 1e-6 * size);
    let convex = (0..n).all(|k| {
        let (a, b, c) = (polygon[k], polygon[(k + 1) % n], polygon[(k + 2) % n]);
        (b - a).cross(c - b).dot(normal) > 1e-9 * size * size
    });
    (planar && convex).then_some(FlatFace { polygon, centre })
}

impl FlatFace {
    /// The crease curve over edge i at parameter t and its derivative d/dt: the closed
    /// quadratic B-spline of the polygon, the Bézier span (m_{i−1}, q_i, m_i) at
    /// s = t + ½ for t ≤ ½, the span (m_i, q_{i+1}, m_{i+1}) at s = t − ½ after.
    fn crease(&self, i: usize, t: f64) -> (DVec3, DVec3) {
        let n = self.polygon.len();
        let q = |k: usize| self.polygon[k % n];
        let (k, s) = if t <= 0.5 {
            (i, t + 0.5)
        } else {
            (i + 1, t - 0.5)
        };
        let (a, b, c) = ((q(k + n - 1) + q(k)) * 0.5, q(k), (q(k) + q(k + 1)) * 0.5);
        let p = a * ((1.0 - s) * (1.0 - s)) + b * (2.0 * s * (1.0 - s)) + c * (s * s);
        let d = (b - a) * (2.0 * (1.0 - s)) + (c - b) * (2.0 * s);
        (p, d)
    }

    /// Position and derivatives by the chart coordinates at chart point `x`.
    fn at(&self, x: DVec2) -> (DVec3, DVec3, DVec3) {
        let n = self.polygon.len();
        let c = if n == 4 {
            DVec2::splat(0.5)
        } else {
            DVec2::ZERO
        };
        // The sector (c, vertex i, vertex i + 1) holding x: x − c = a·e_i + b·e_{i+1}.
        let (i, m, inverse, ab) = (0..n)
            .map(|i| {
                let m = DMat2::from_cols(chart_vertex(n, i) - c, chart_vertex(n, (i + 1) % n) - c);
                let inverse = m.inverse();
                (i, m, inverse, inverse * (x - c))
            })
            .max_by(|a, b| a.3.min_element().total_cmp(&b.3.min_element()))
            .expect("a polygon has sectors");
        let ab = ab.max(DVec2::ZERO);
        let rho = ab.x + ab.y;
        if rho < 1e-9 {
            // The centre: the map is a cone there (no derivative); derivatives 10⁻⁶ of
            // the way into sector i, the position exactly C.
            let (_, du, dv) = self.at(c + (m.x_axis + m.y_axis) * 0.5e-6);
            return (self.centre, du, dv);
        }
        let t = ab.y / rho;
        let (b, db) = self.crease(i, t);
        let p = self.centre + (b - self.centre) * rho;
        // ∂/∂a, ∂/∂b of C + ρ·(B(t) − C), ρ = a + b, t = b/ρ; then by x through M⁻¹.
        let pa = (b - self.centre) - db * (ab.y / rho);
        let pb = (b - self.centre) + db * (ab.x / rho);
        let (px, py) = to_start(pa, pb, inverse);
        (p, px, py)
    }
}

impl FeatureCover {
    /// The region holding chart point `x`: a node and its (s, t), or a sector.
    fn locate(&self, x: DVec2) -> Option<Region<'_>> {
        if let Some(flat) = &self.flat {
            return Some(Region::Flat(flat));
        }
        if let Some(chain) = &self.chain {
            return Some(Region::Chain(chain));
        }
        if let Some(chain) = &self.chain_triangle {
            return Some(Region::ChainTriangle(chain));
        }
        // Next to a cone point node parameters are compressed far below the slack: a
        // point strictly inside a node is taken before one within the slack of another.
        if !self.cones.is_empty() {
            if let Some(r) = self
                .nodes
                .iter()
                .find_map(|n| n.locate_within(x, 0.0).map(|st| Region::Node(n, st)))
            {
                return Some(r);
            }
        }
        if let Some(r) = self
            .nodes
            .iter()
            .find_map(|n| n.locate(x).map(|st| Region::Node(n, st)))
        {
            return Some(r);
        }
        if let Some(r) = self
            .pairs
            .iter()
            .find_map(|n| n.node.locate(x).map(|st| Region::Pair(n, st)))
        {
            return Some(r);
        }
        if let Some(r) = self
            .darts
            .iter()
            .find_map(|d| d.locate(x, 1e-9).map(|st| Region::Dart(d, st)))
        {
            return Some(r);
        }
        self.sectors
            .iter()
            .map(|s| (s, s.barycentric(x).min_element()))
            .filter(|(_, m)| *m > -1e-9)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(s, _)| Region::Sector(s))
    }

    /// Every point of a 23² grid over the chart (off-set so that no point sits on a
    /// region's side) lies in exactly one region.
    fn tiles_chart(&self, n: usize) -> bool {
        self.tiles_chart_grid(n, 23)
    }

    /// [`FeatureCover::tiles_chart`] on a `steps`² grid.
    fn tiles_chart_grid(&self, n: usize, steps: usize) -> bool {
        let (lo, size) = if n == 4 { (0.0, 1.0) } else { (-1.0, 2.0) };
        for i in 0..steps {
            for j in 0..steps {
                let x = DVec2::new(
                    lo + size * (i as f64 + 0.4137) / steps as f64,
                    lo + size * (j as f64 + 0.5291) / steps as f64,
                );
                if !in_chart(n, x, 1e-6) {
                    continue;
                }
                let strictly = |m: f64| m > 1e-9;
                let in_nodes = self
                    .nodes
                    .iter()
                    .filter(|node| {
                        node.locate(x).is_some_and(|st| {
                            strictly(st.min_element()) && strictly(1.0 - st.max_element())
                        })
                    })
                    .count();
                let in_sectors = self
                    .sectors
                    .iter()
                    .filter(|s| strictly(s.barycentric(x).min_element()))
                    .count();
                let in_pairs = self
                    .pairs
                    .iter()
                    .filter(|n| {
                        n.node.locate(x).is_some_and(|st| {
                            strictly(st.min_element()) && strictly(1.0 - st.max_element())
                        })
                    })
                    .count();
                let in_darts = self.darts.iter().filter(|d| strictly(d.inside(x))).count();
                let whole = usize::from(
                    self.flat.is_some() || self.chain.is_some() || self.chain_triangle.is_some(),
                );
                if in_nodes + in_sectors + in_pairs + in_darts + whole != 1 {
                    return false;
                }
            }
        }
        true
    }
}

/// A region of a [`FeatureCover`] holding a point.
enum Region<'a> {
    Node(&'a FeatureNode, DVec2),
    Sector(&'a CreaseSector),
    Flat(&'a FlatFace),
    Chain(&'a ChainCorner),
    ChainTriangle(&'a ChainTriangle),
    Pair(&'a PairNode, DVec2),
    Dart(&'a DartHalf, DVec2),
}

/// The cage-wide conditions of the feature evaluation: every sharpness infinite (no
/// semi-sharp edge or vertex), and darts only where [`darts_supported_on`] holds (a
/// crease point at a dart end is the mean of two smooth corner points, whose faces a
/// [`FeatureStar`] does not hold: next to darts the evaluation uses [`PairStar`]s).
fn features_supported(surface: &SubdivSurface) -> bool {
    *surface
        .feature_covers()
        .supported
        .get_or_init(|| features_supported_on(surface.base_level()))
}

fn features_supported_on(base: &super::level::Level) -> bool {
    let infinite = |s: &f32| *s == 0.0 || *s >= crate::mesh::tags::SHARPNESS_INFINITE;
    base.edge_sharpness.iter().all(infinite)
        && base.vertex_sharpness.iter().all(infinite)
        && darts_supported_on(base)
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

/// The feature cover of `face`, built once per surface.
fn feature_cover_memo(surface: &SubdivSurface, face: usize) -> &Option<FeatureCover> {
    surface.feature_covers().covers[face].get_or_init(|| feature_cover(surface, face))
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

/// Evaluation next to sharp features: the node whose quadrilateral holds the point.
fn evaluate_feature(
    surface: &SubdivSurface,
    face: usize,
    subface: Option<u32>,
    uv: DVec2,
) -> Option<LimitSample> {
    let (p, du, dv, normal) = feature_sample(surface, face, subface, uv)?;
    let sample = PatchSample {
        position: p,
        du,
        dv,
    };
    Some(sample.to_limit_sample(normal))
}

/// [`evaluate_feature`] in double precision: position, ∂u, ∂v and the exact normal where
/// one is known.
fn feature_sample(
    surface: &SubdivSurface,
    face: usize,
    subface: Option<u32>,
    uv: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    let nodes = feature_cover_memo(surface, face).as_ref()?;
    let n = surface.base_level().topo.face_size(face);
    let (x, chart_jac) = if n == 4 {
        (uv, DMat2::IDENTITY)
    } else {
        let sub = subface.unwrap_or(0).min(n as u32 - 1) as usize;
        sub_face_chart(n, sub, uv)
    };
    if nodes.cones.is_empty() {
        return cover_sample(nodes, x, chart_jac);
    }
    let (p, du, dv, normal) = cone_sample(nodes, x, chart_jac)?;
    if du.cross(dv).length_squared() > 0.0 || normal.is_some() {
        return Some((p, du, dv, normal));
    }
    // At the apex the surface has no tangent plane and the reparameterization no
    // derivative: derivatives and normal 10⁻⁴ of the way towards the face's centre (the
    // position stays exact; node parameters nearer the apex are below f64 resolution).
    let centre = if n == 4 {
        DVec2::splat(0.5)
    } else {
        DVec2::ZERO
    };
    let (_, du, dv, normal) = cone_sample(nodes, x + (centre - x) * 1e-4, chart_jac)?;
    Some((p, du, dv, normal))
}

/// [`cover_sample`] through the reparameterizations around the face's cone points.
fn cone_sample(
    cover: &FeatureCover,
    mut x: DVec2,
    mut chart_jac: DMat2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    for cone in &cover.cones {
        let (y, jac) = cone.map(x);
        x = y;
        chart_jac = jac * chart_jac;
    }
    cover_sample(cover, x, chart_jac)
}

/// The sample at chart point `x` of a feature cover (node chart), with derivatives by the
/// face parameter through d(chart)/d(uv) = `chart_jac`.
fn cover_sample(
    nodes: &FeatureCover,
    x: DVec2,
    chart_jac: DMat2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    match nodes.locate(x)? {
        Region::Node(node, local) => {
            // d(node st)/d(face uv); at a node corner on a straight side the bilinear map
            // is singular, and the derivatives are taken a hair inside (the position
            // stays exact).
            let mut node_jac = node.jacobian(local);
            if node_jac.determinant().abs() < 1e-12 {
                node_jac = node.jacobian(local + (DVec2::splat(0.5) - local) * 1e-6);
            }
            let jac = node_jac.inverse() * chart_jac;
            let (p, pu, pv, normal) = eval_feature(&node.star, local, nodes.depth)?;
            let (du, dv) = to_start(pu, pv, jac);
            Some((p, du, dv, normal))
        }
        Region::Sector(sector) => {
            let (p, px, py, normal) = eval_sector(sector, x)?;
            let (du, dv) = to_start(px, py, chart_jac);
            Some((p, du, dv, normal))
        }
        Region::Flat(flat) => {
            let (p, px, py) = flat.at(x);
            let (du, dv) = to_start(px, py, chart_jac);
            Some((p, du, dv, None))
        }
        Region::Chain(chain) => chain.sample(x, chart_jac),
        Region::ChainTriangle(chain) => chain.sample(x, chart_jac),
        Region::Pair(pair, local) => {
            let mut node_jac = pair.node.jacobian(local);
            if node_jac.determinant().abs() < 1e-12 {
                node_jac = pair
                    .node
                    .jacobian(local + (DVec2::splat(0.5) - local) * 1e-6);
            }
            let jac = node_jac.inverse() * chart_jac;
            let (p, pu, pv, normal) = eval_pair_star(&pair.star, local);
            let (du, dv) = to_start(pu, pv, jac);
            Some((p, du, dv, normal))
        }
        Region::Dart(half, local) => {
            let jac = half.jacobian() * chart_jac;
            let (p, pu, pv, normal) = match &half.star {
                HalfStar::Pair(star) => eval_pair_star(star, local),
                HalfStar::Plain(star) => eval_node(star, local, 2),
                HalfStar::Corner(star) => eval_corner_pair_star(star, local)?,
            };
            let (du, dv) = to_start(pu, pv, jac);
            Some((p, du, dv, normal))
        }
    }
}

// ---------------------------------------------------------------------------------------
// Darts (docs/tessellation.md, "Darts"): an infinitely sharp edge whose two ends are
// smooth vertices otherwise.

/// The two faces of an infinitely sharp edge whose both ends are darts, each from the end
/// d in view: `a` leads with the edge (`a[1]` is the other end), `b` ends with it. Its
/// refinement is the pair of F-faces: smooth corner points but at the two ends, whose
/// children are the dart points (the mean of a's and b's corner points there), so the
/// edge stays one edge, half as long, and the pair contracts to one point
/// ([`DartPair::limit`]).
#[derive(Clone, Debug)]
struct DartPair {
    a: Vec<DVec3>,
    b: Vec<DVec3>,
}

impl DartPair {
    fn child(&self) -> DartPair {
        let nb = self.b.len();
        let (mut a, mut b) = (corner_points(&self.a), corner_points(&self.b));
        let d = (a[0] + b[0]) * 0.5;
        let e = (a[1] + b[nb - 1]) * 0.5;
        (a[0], a[1], b[0], b[nb - 1]) = (d, e, d, e);
        DartPair { a, b }
    }

    /// The same pair seen from its other end.
    fn reversed(&self) -> DartPair {
        let (na, nb) = (self.a.len(), self.b.len());
        DartPair {
            a: (0..nb).map(|k| self.b[(nb - 1 + k) % nb]).collect(),
            b: (0..na).map(|k| self.a[(1 + k) % na]).collect(),
        }
    }

    /// The common limit of both faces: the pair refined until it is 1e-15 of its size
    /// (it contracts by ¾ per level across the edge, ½ along it), from the end with the
    /// lexicographically smaller position, so that every region at the point gets the
    /// same bits.
    fn limit(&self) -> DVec3 {
        let key = |p: DVec3| p.to_array();
        let (d, e) = (self.a[0], self.a[1]);
        if key(e).partial_cmp(&key(d)) == Some(std::cmp::Ordering::Less) {
            return self.reversed().limit_from_here();
        }
        self.limit_from_here()
    }

    fn limit_from_here(&self) -> DVec3 {
        let size = |p: &DartPair| {
            let c = centroid(&p.a);
            p.a.iter()
                .chain(&p.b)
                .map(|q| (*q - c).length())
                .fold(0.0, f64::max)
        };
        let start = size(self);
        let mut pair = self.clone();
        for _ in 0..400 {
            if size(&pair) <= start * 1e-15 {
                break;
            }
            pair = pair.child();
        }
        (centroid(&pair.a) + centroid(&pair.b)) * 0.5
    }
}

/// A node next to a dart edge, in node layout (V, E_lead, F, E_trail at (0,0), (1,0),
/// (1,1), (0,1)) with the F slot a face of a [`DartPair`]: either the node vertex is a
/// smooth corner of `pair.a` (`corner` = its index there: slot 2 is `a` from it), or it is
/// the dart end itself (`corner` = `None`: slot 2 stands for both faces, b then a, and the
/// node's five faces F(b), F(a), E_trail, V, E_lead have valence-4 layout). The other
/// slots are plain faces from the node vertex (no sharp edge, smooth corners). Refined
/// towards the pair it stays such a node; towards the others it is a plain node
/// ([`child_star`]). A dart end of valence 4 (the level-1 dart point of a cage dart of
/// valence 3) has three slots, E_lead, the pair, E_trail: it is no node, only the parent
/// of three (`dart_three_regions`). The pair's slot is always the second to last.
#[derive(Clone, Debug)]
struct PairStar {
    faces: Vec<Vec<DVec3>>,
    pair: DartPair,
    corner: Option<usize>,
}

/// Which corner of a face, seen from the node vertex.
#[derive(Clone, Copy)]
enum Seen {
    First,
    Second,
    Last,
}

impl PairStar {
    /// The child (Doo–Sabin corner point) of corner `at` of slot `j`, with `child` the
    /// pair's refinement.
    fn corner_child(&self, child: &DartPair, j: usize, at: Seen) -> DVec3 {
        if j != self.faces.len() - 2 {
            let f = &self.faces[j];
            let t = match at {
                Seen::First => 0,
                Seen::Second => 1,
                Seen::Last => f.len() - 1,
            };
            return corner_point(f, t);
        }
        let na = child.a.len();
        match (self.corner, at) {
            (None, Seen::First) => child.a[0],
            (None, Seen::Second) => child.b[1],
            (None, Seen::Last) => child.a[na - 1],
            (Some(o), Seen::First) => child.a[o],
            (Some(o), Seen::Second) => child.a[(o + 1) % na],
            (Some(o), Seen::Last) => child.a[(o + na - 1) % na],
        }
    }

    /// The star of the child of the node vertex in slot `k` ([`child_star`]'s rule):
    /// `Ok` a pair star (k = 2), `Err` a plain node.
    fn child(&self, k: usize) -> std::result::Result<PairStar, Star> {
        let child = self.pair.child();
        let cp = |j: usize, at: Seen| self.corner_child(&child, j, at);
        let m = self.faces.len();
        let (before, after) = ((k + m - 1) % m, (k + 1) % m);
        let c = cp(k, Seen::First);
        let v_face: Vec<DVec3> = (0..m).map(|j| cp((k + j) % m, Seen::First)).collect();
        let e_lead = vec![
            c,
            cp(before, Seen::First),
            cp(before, Seen::Last),
            cp(k, Seen::Second),
        ];
        let e_trail = vec![
            c,
            cp(k, Seen::Last),
            cp(after, Seen::Second),
            cp(after, Seen::First),
        ];
        if k == m - 2 {
            Ok(PairStar {
                faces: vec![v_face, e_lead, Vec::new(), e_trail],
                pair: child,
                corner: self.corner,
            })
        } else {
            Err(vec![v_face, e_lead, corner_points(&self.faces[k]), e_trail])
        }
    }

    /// The limit points the four slots stand for: centroids, and the pair's limit.
    fn anchors(&self) -> [DVec3; 4] {
        let f = &self.faces;
        [
            centroid(&f[0]),
            centroid(&f[1]),
            self.pair.limit(),
            centroid(&f[3]),
        ]
    }
}

/// Position, ∂s, ∂t (node parameter) and exact normal on a [`PairStar`]: refined towards
/// the quadrant holding `uv` until that is not the pair's (then the plain node is exact,
/// [`eval_node`]), or to [`MAX_DEPTH`] (within 2⁻²⁴ of the pair's corner; the corner
/// itself is the pair's limit).
fn eval_pair_star(root: &PairStar, mut uv: DVec2) -> (DVec3, DVec3, DVec3, Option<DVec3>) {
    if (DVec2::ONE - uv).max_element() < 1e-12 {
        // The pair's limit has no tangent plane (normals along rays into it converge to
        // different directions): derivatives and normal are taken 2⁻²¹ of the node
        // towards its centre along the diagonal, as at cone points; the position is the
        // limit itself.
        let (_, du, dv, normal) = eval_pair_star(root, DVec2::ONE - DVec2::splat(0.5f64.powi(21)));
        return (root.pair.limit(), du, dv, normal);
    }
    let mut jac = DMat2::IDENTITY;
    let mut owned: Option<PairStar> = None;
    for d in 1..MAX_DEPTH {
        let star = owned.as_ref().unwrap_or(root);
        let (k, child_uv, step) = pick_quadrant(uv);
        jac = step * jac;
        match star.child(k) {
            Ok(pair_child) => {
                owned = Some(pair_child);
                uv = child_uv;
            }
            Err(plain) => {
                let (p, pu, pv, normal) = eval_node(&plain, child_uv, d + 1);
                let (du, dv) = to_start(pu, pv, jac);
                return (p, du, dv, normal);
            }
        }
    }
    let star = owned.as_ref().unwrap_or(root);
    let s = bilinear(star.anchors(), uv);
    let (du, dv) = to_start(s.du, s.dv, jac);
    (s.position, du, dv, None)
}

/// A node of a cage face whose F slot is a face of a dart edge (the face's F-face): the
/// quadrilateral of its anchors in the face's chart, as [`FeatureNode`] (the pair's limit
/// sits at the edge's midpoint, as a crease-side F-face's anchor does).
#[derive(Clone, Debug)]
struct PairNode {
    node: FeatureNode,
    star: PairStar,
}

/// The part of a dart end's node in one of the two faces of its edge: the node's
/// parameter square is split along its diagonal from the V-face's corner (0,0) (the
/// cage vertex) to the pair's (1,1) (the edge's midpoint), the half of `a` (corner (0,1),
/// E_trail: the E-face of a's other cage edge at the vertex) in a's cage face and the
/// half of `b` (corner (1,0)) in b's, each mapped affinely onto the chart triangle
/// `tri` = (vertex, edge midpoint, midpoint of the face's other edge at the vertex).
/// Both faces map the diagonal — the half of the sharp cage edge — linearly, so they meet.
/// At a cage dart of valence 3 the level-2 nodes around its dart point are split so too
/// (`dart_three_regions`): the dart node between the two faces of the edge, the plain
/// nodes of the dart point's children in the two E-faces between one of them and the
/// third face, each along its diagonal from the cage vertex to its F-face's anchor.
#[derive(Clone, Debug)]
struct DartHalf {
    star: HalfStar,
    tri: [DVec2; 3],
    /// The half at corner (1,0) (b's face), else at (0,1).
    lead: bool,
}

/// The node a [`DartHalf`] is half of.
#[derive(Clone, Debug)]
enum HalfStar {
    Pair(PairStar),
    /// A level-2 node without features.
    Plain(Star),
    /// The dart end of a sharp edge whose other end is a corner vertex.
    Corner(Box<CornerPairStar>),
}

impl DartHalf {
    fn area(&self) -> f64 {
        let t = &self.tri;
        0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs()
    }

    /// d(s, t)/d(chart).
    fn jacobian(&self) -> DMat2 {
        let t = &self.tri;
        let to_ab = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse();
        // (s, t) = α·(1, 1) + β·(1, 0) or β·(0, 1).
        let side = if self.lead {
            DVec2::new(1.0, 0.0)
        } else {
            DVec2::new(0.0, 1.0)
        };
        DMat2::from_cols(DVec2::ONE, side) * to_ab
    }

    /// The node parameter of chart point `x`, if the triangle holds it (`slack` outside).
    fn locate(&self, x: DVec2, slack: f64) -> Option<DVec2> {
        let t = &self.tri;
        let ab = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0]);
        let inside = ab.x >= -slack && ab.y >= -slack && ab.x + ab.y <= 1.0 + slack;
        inside.then(|| (self.jacobian() * (x - t[0])).clamp(DVec2::ZERO, DVec2::ONE))
    }

    /// Barycentric minimum of `x` (positive strictly inside).
    fn inside(&self, x: DVec2) -> f64 {
        let t = &self.tri;
        let ab = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0]);
        ab.x.min(ab.y).min(1.0 - ab.x - ab.y)
    }
}

/// Whether the darts of `base` are ones the evaluation handles: an interior vertex
/// whose sharp edge ends in a dart at its other end too, the edge's two faces having no
/// other sharp edge and no corner vertex (at valence 3 the dart's V-face collapses:
/// `FaceLevelOne::dart_three_regions`); or one whose sharp edge ends at a corner vertex
/// ([`dart_to_corner_supported`]).
fn darts_supported_on(base: &super::level::Level) -> bool {
    let t = &base.topo;
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    (0..t.vertex_count() as u32)
        .filter(|&v| base.rule[v as usize] == Rule::Dart)
        .all(|v| {
            if t.is_boundary_vertex(v) || t.vertex_ring(v).len() < 3 {
                return false;
            }
            let Some(&e) = t.vertex_edges(v).iter().find(|&&e| sharp(e)) else {
                return false;
            };
            let [a, b] = t.edge_vertices(e);
            let other = if a == v { b } else { a };
            if base.rule[other as usize] == Rule::Corner {
                return dart_to_corner_supported(base, v, e, other);
            }
            base.rule[other as usize] == Rule::Dart
                && t.edge_faces(e).all(|f| {
                    t.face_edges(f as usize).filter(|&x| sharp(x)).count() == 1
                        && t.face(f as usize)
                            .iter()
                            .all(|&w| base.rule[w as usize] != Rule::Corner)
                })
        })
}

/// A dart `v` whose sharp edge `e` ends at the corner vertex `other` (on
/// fan_disk_crease's decayed cage: the centre's spoke, whose boundary end is a corner of
/// three sharp edges): taken when v is interior of valence 4 or more and both faces of e
/// are triangles whose other sharp edge is their edge at `other` (so all their sharp
/// edges end at that corner, onto which they collapse) and whose third vertex is no
/// corner vertex. The cover's tiling check decides the rest ([`CornerPairStar`]).
fn dart_to_corner_supported(base: &super::level::Level, v: u32, e: u32, other: u32) -> bool {
    let t = &base.topo;
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    if t.is_boundary_vertex(v) || t.vertex_ring(v).len() < 4 || t.is_boundary_edge(e) {
        return false;
    }
    t.edge_faces(e).all(|f| {
        let verts = t.face(f as usize);
        verts.len() == 3
            && t.face_edges(f as usize).filter(|&x| sharp(x)).count() == 2
            && t.face_edges(f as usize).all(|x| {
                let [p, q] = t.edge_vertices(x);
                !sharp(x) || p == other || q == other
            })
            && verts
                .iter()
                .all(|&w| w == other || base.rule[w as usize] != Rule::Corner)
    })
}

/// The two faces of an infinitely sharp edge from a dart to a corner vertex, each from
/// the dart end `d`: `a` leads with the edge (`a.p[1]` is the corner vertex), `b` ends
/// with it (`b.p[nb − 1]`). Its refinement is the pair of F-faces by the feature rules
/// (the corner vertex stays, crease points along the faces' other sharp edges) but at
/// `d`, whose child is the dart point, the mean of a's and b's smooth corner points
/// there. All their sharp edges end at the corner vertex, so both contract onto it: for
/// the triangles (d, corner, q) of fan_disk_crease's decayed cage the map of (d, q_a,
/// q_b) − corner is [[2/3, 1/12, 1/12], [0, 1/2, 0], [0, 0, 1/2]] (q's crease point is
/// the midpoint towards the corner), eigenvalues 2/3, 1/2, 1/2.
#[derive(Clone, Debug)]
struct CornerPair {
    a: FeatureFace,
    b: FeatureFace,
}

impl CornerPair {
    /// The dart end's child: the mean of a's and b's smooth corner points there.
    fn dart_point(&self) -> DVec3 {
        (corner_point(&self.a.p, 0) + corner_point(&self.b.p, 0)) * 0.5
    }

    fn child(&self) -> CornerPair {
        let dart = self.dart_point();
        let refine = |f: &FeatureFace| {
            let (mut corners, sharp) = f_face_corners(f);
            corners[0] = (dart, CornerKind::Smooth);
            feature_face(&corners, &sharp)
        };
        CornerPair {
            a: refine(&self.a),
            b: refine(&self.b),
        }
    }

    /// The common limit of both faces: the corner vertex.
    fn limit(&self) -> DVec3 {
        self.a.p[1]
    }

    /// The child of corner `at` of the pair's slot, seen from the dart end: the dart
    /// point, the child of b's second corner, or of a's last.
    fn corner_child(&self, at: Seen) -> Option<(DVec3, CornerKind)> {
        match at {
            Seen::First => Some((self.dart_point(), CornerKind::Smooth)),
            Seen::Second => feature_corner(&self.b, 1),
            Seen::Last => feature_corner(&self.a, self.a.p.len() - 1),
        }
    }
}

/// The node of the dart end of a [`CornerPair`], in node layout (V, E_lead, the pair,
/// E_trail) as a [`PairStar`] with `corner` = `None`, but the other slots are
/// [`FeatureFace`]s (next to the corner vertex its E-faces hold sharp edges: chords of
/// the crease vertices beside it). Refined towards the pair it stays such a node, with
/// the corner vertex as its (1,1) anchor; towards the others it is a feature node
/// ([`eval_feature`]).
#[derive(Clone, Debug)]
struct CornerPairStar {
    faces: [FeatureFace; 3],
    pair: CornerPair,
}

impl CornerPairStar {
    /// Slot `j` (0, 1, 3) of the node layout.
    fn slot(&self, j: usize) -> &FeatureFace {
        &self.faces[if j == 3 { 2 } else { j }]
    }

    /// The child of corner `at` of slot `j` ([`feature_corner`]; the pair's by its rule).
    fn corner_child(&self, j: usize, at: Seen) -> Option<(DVec3, CornerKind)> {
        if j == 2 {
            return self.pair.corner_child(at);
        }
        let f = self.slot(j);
        let t = match at {
            Seen::First => 0,
            Seen::Second => 1,
            Seen::Last => f.p.len() - 1,
        };
        feature_corner(f, t)
    }

    /// The star of the child of the node vertex in slot `k` ([`feature_child`]'s rule):
    /// `Ok` the next dart end's node (k = 2), `Err` a feature node.
    fn child(&self, k: usize) -> Option<std::result::Result<CornerPairStar, FeatureStar>> {
        let cp = |j: usize, at: Seen| self.corner_child(j, at);
        let (before, after) = ((k + 3) % 4, (k + 1) % 4);
        let c = cp(k, Seen::First)?;
        let v_face = feature_face(
            &(0..4)
                .map(|j| cp((k + j) % 4, Seen::First))
                .collect::<Option<Vec<_>>>()?,
            &[false; 4],
        );
        let (b_far, x_far) = (cp(before, Seen::Last)?, cp(k, Seen::Second)?);
        let e_lead = feature_face(
            &[c, cp(before, Seen::First)?, b_far, x_far],
            &[false, false, is_chord(b_far, x_far), false],
        );
        let (x_last, a_far) = (cp(k, Seen::Last)?, cp(after, Seen::Second)?);
        let e_trail = feature_face(
            &[c, x_last, a_far, cp(after, Seen::First)?],
            &[false, is_chord(x_last, a_far), false, false],
        );
        if k == 2 {
            return Some(Ok(CornerPairStar {
                faces: [v_face, e_lead, e_trail],
                pair: self.pair.child(),
            }));
        }
        let (corners, sharp) = f_face_corners(self.slot(k));
        Some(Err(vec![
            v_face,
            e_lead,
            feature_face(&corners, &sharp),
            e_trail,
        ]))
    }

    /// The limit points the four slots stand for.
    fn anchors(&self) -> Option<[DVec3; 4]> {
        Some([
            feature_anchor(self.slot(0))?,
            feature_anchor(self.slot(1))?,
            self.pair.limit(),
            feature_anchor(self.slot(3))?,
        ])
    }

    /// Whether its slots are anchored and the pair's faces have no corner with two
    /// sharp edges but the corner vertex, for `levels` levels down every branch.
    fn supported(&self, levels: usize) -> bool {
        let pair_ok = |f: &FeatureFace| {
            f.pinned[1..].iter().filter(|&&p| p).count() <= 1
                && (0..f.p.len()).all(|t| f.pinned[t] || feature_corner(f, t).is_some())
        };
        if self.anchors().is_none()
            || !pair_ok(&self.pair.a)
            || !pair_ok(&self.pair.b)
            || self.pair.a.p[1] != self.pair.b.p[self.pair.b.p.len() - 1]
        {
            return false;
        }
        if levels == 0 {
            return true;
        }
        (0..4).all(|k| match self.child(k) {
            Some(Ok(next)) => next.supported(levels - 1),
            Some(Err(star)) => feature_star_supported(&star),
            None => false,
        })
    }
}

/// Position, ∂s, ∂t (node parameter) and exact normal on a [`CornerPairStar`]: refined
/// towards the quadrant holding `uv` until that is not the pair's (then the feature
/// node takes over), or to [`MAX_DEPTH`] (bilinear between the anchors; the corner
/// (1,1) itself is the corner vertex).
fn eval_corner_pair_star(
    root: &CornerPairStar,
    mut uv: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    if (DVec2::ONE - uv).max_element() < 1e-12 {
        // Derivatives and normal 2⁻²¹ of the node towards its centre along the diagonal,
        // as at the pair's limit of [`eval_pair_star`]; the position is the corner vertex.
        let inside = DVec2::ONE - DVec2::splat(0.5f64.powi(21));
        let (_, du, dv, normal) = eval_corner_pair_star(root, inside)?;
        return Some((root.pair.limit(), du, dv, normal));
    }
    let mut jac = DMat2::IDENTITY;
    let mut owned: Option<CornerPairStar> = None;
    for d in 1..MAX_DEPTH {
        let star = owned.as_ref().unwrap_or(root);
        let (k, child_uv, step) = pick_quadrant(uv);
        jac = step * jac;
        match star.child(k)? {
            Ok(next) => {
                owned = Some(next);
                uv = child_uv;
            }
            Err(feature) => {
                let (p, pu, pv, normal) = eval_feature(&feature, child_uv, MAX_DEPTH - d)?;
                let (du, dv) = to_start(pu, pv, jac);
                return Some((p, du, dv, normal));
            }
        }
    }
    let star = owned.as_ref().unwrap_or(root);
    let s = bilinear(star.anchors()?, uv);
    let (du, dv) = to_start(s.du, s.dv, jac);
    Some((s.position, du, dv, None))
}

impl FaceLevelOne {
    /// Level-1 face `g` from its vertex at `y`.
    fn positions_from(&self, g: usize, y: u32) -> Option<Vec<DVec3>> {
        let verts = self.one.level.topo.face(g);
        let start = verts.iter().position(|&v| v == y)?;
        let n = verts.len();
        Some(
            (0..n)
                .map(|k| self.one.positions[verts[(start + k) % n] as usize])
                .collect(),
        )
    }

    /// The `n` faces around level-1 vertex `c` across entering edges, from the face of its
    /// (first) sharp edge, when they close up after `n` and the edge entering the first
    /// again is that sharp edge: a dart point's ring.
    fn dart_ring(&self, c: u32, n: usize) -> Option<Vec<usize>> {
        let (one, t1) = (&self.one, &self.one.level.topo);
        let sharp = |h: u32| one.level.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0;
        let h_a = *t1.vertex_ring(c).iter().find(|&&h| sharp(h))?;
        let mut ring = vec![t1.half_edge(h_a).face as usize];
        let mut h = h_a;
        for _ in 1..n {
            h = t1.half_edge(t1.prev(h)).twin;
            if h == INVALID {
                return None;
            }
            ring.push(t1.half_edge(h).face as usize);
        }
        (t1.half_edge(t1.prev(h)).twin == h_a && sharp(t1.prev(h))).then_some(ring)
    }

    /// The dart pair of level-1 face `g` (an F-face with one sharp edge, both of whose
    /// ends are darts), viewed from the origin of g's sharp half-edge.
    fn dart_pair(&self, g: usize) -> Option<(DartPair, u32)> {
        let (l1, t1) = (&self.one.level, &self.one.level.topo);
        let sharp: Vec<u32> = t1
            .face_half_edges(g)
            .filter(|&h| l1.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0)
            .collect();
        let &[h] = sharp.as_slice() else {
            return None;
        };
        let (d, twin) = (t1.half_edge(h).origin, t1.half_edge(h).twin);
        let e = t1.half_edge(t1.next(h)).origin;
        if twin == INVALID || l1.rule[d as usize] != Rule::Dart || l1.rule[e as usize] != Rule::Dart
        {
            return None;
        }
        let pair = DartPair {
            a: self.positions_from(g, d)?,
            b: self.positions_from(t1.half_edge(twin).face as usize, d)?,
        };
        Some((pair, d))
    }

    /// The node of smooth corner child `y` as a [`PairStar`], if its F-face is a face of
    /// a dart edge.
    fn pair_node(&self, y: u32) -> Option<PairStar> {
        let ring = self.ring(y)?;
        let (pair, _) = self.dart_pair(ring[2])?;
        let corner = pair
            .a
            .iter()
            .position(|&p| p == self.one.positions[y as usize])?;
        let face = |k: usize| self.positions_from(ring[k], y);
        Some(PairStar {
            faces: vec![face(0)?, face(1)?, Vec::new(), face(3)?],
            pair,
            corner: Some(corner),
        })
    }

    /// The regions at cage corner `h0` of this face, whose vertex is a dart of valence 3
    /// (faces a, b of the sharp edge and a third face c): its level-1 dart point d has
    /// the four faces F(a), E_trail (of a's other edge), E_lead (of b's), F(b), a star of
    /// three slots whose children are the level-2 dart node and the plain nodes of d's
    /// children in E_trail and E_lead; c's corner spawns a valence-3 vertex, whose three
    /// children are plain level-2 nodes. Parameters (documented choice): the cage vertex
    /// is the common corner of those three nodes at d (their V-face), the sharp edge's
    /// midpoint the pair's anchor, the E-faces of level 2 the means of their two faces'
    /// anchors; each node between two cage faces is split along its diagonal
    /// ([`DartHalf`]), the valence-3 vertex's nodes are the kites of its triangle of
    /// anchors (centre, the midpoints of c's edges at the vertex) in c's chart.
    fn dart_three_regions(
        &self,
        base: &super::level::Level,
        h0: u32,
    ) -> Option<(Vec<DartHalf>, Vec<FeatureNode>)> {
        let (one, t1) = (&self.one, &self.one.level.topo);
        let t0 = &base.topo;
        let v = t0.half_edge(h0).origin;
        let sharp0 = |e: u32| base.edge_sharpness[e as usize] > 0.0;
        let &e = t0.vertex_edges(v).iter().find(|&&e| sharp0(e))?;
        let d = one
            .kinds
            .iter()
            .position(|k| *k == ChildVertex::Crease { edge: e, end: v })? as u32;
        // Around d across entering edges: F(a), E_trail, E_lead, F(b), back to F(a).
        let ring = self.dart_ring(d, 4)?;
        let (pair, from) = self.dart_pair(ring[0])?;
        let (FaceOrigin::Edge(e_trail), FaceOrigin::Edge(e_lead)) =
            (one.origins[ring[1]], one.origins[ring[2]])
        else {
            return None;
        };
        if from != d {
            return None;
        }
        let star = PairStar {
            faces: vec![
                self.positions_from(ring[2], d)?,
                Vec::new(),
                self.positions_from(ring[1], d)?,
            ],
            pair,
            corner: None,
        };
        let (Ok(dart), Err(at_lead), Err(at_trail)) = (star.child(1), star.child(0), star.child(2))
        else {
            return None;
        };
        let vertex = self.vertex_uv(v)?;
        let mid = |a: DVec2, b: DVec2| (a + b) * 0.5;
        let half = |star: HalfStar, far: DVec2, side: DVec2, lead: bool| DartHalf {
            star,
            tri: [vertex, far, side],
            lead,
        };
        let is_face = |g: usize| one.origins[g] == FaceOrigin::Face(self.face as u32);
        if is_face(ring[0]) {
            // a's face: halves of the dart node and of d's child in E_trail.
            let (p, m) = (self.edge_uv(e)?, self.edge_uv(e_trail)?);
            let halves = vec![
                half(HalfStar::Pair(dart), p, mid(p, m), false),
                half(HalfStar::Plain(at_trail), m, mid(p, m), true),
            ];
            return Some((halves, Vec::new()));
        }
        if is_face(ring[3]) {
            let (p, m) = (self.edge_uv(e)?, self.edge_uv(e_lead)?);
            let halves = vec![
                half(HalfStar::Pair(dart), p, mid(p, m), true),
                half(HalfStar::Plain(at_lead), m, mid(p, m), false),
            ];
            return Some((halves, Vec::new()));
        }
        // The third face: halves of d's children in E_trail and E_lead, and the kites of
        // its corner's valence-3 child.
        let (ma, mb) = (self.edge_uv(e_trail)?, self.edge_uv(e_lead)?);
        let halves = vec![
            half(HalfStar::Plain(at_trail), ma, mid(ma, mb), false),
            half(HalfStar::Plain(at_lead), mb, mid(ma, mb), true),
        ];
        let y = one.corner_child[h0 as usize];
        let (f_face, mut h) = self.f_face_at(y)?;
        let mut walked = Vec::new();
        for _ in 0..3 {
            walked.push(t1.half_edge(h).face as usize);
            h = t1.half_edge(t1.prev(h)).twin;
            if h == INVALID {
                return None;
            }
        }
        if t1.half_edge(h).face as usize != f_face {
            return None;
        }
        let mut plain = Vec::new();
        let mut anchors = Vec::new();
        for &g in &walked {
            let (ff, param) = self.face_at(g, y);
            if ff.sharp.iter().any(|&s| s) || ff.pinned.iter().any(|&p| p) {
                return None;
            }
            plain.push(ff.p);
            anchors.push(param?);
        }
        let centre = (anchors[0] + anchors[1] + anchors[2]) / 3.0;
        let kites = (0..3)
            .map(|k| {
                let (before, after) = (anchors[(k + 2) % 3], anchors[(k + 1) % 3]);
                let star = child_star(&plain, k)
                    .into_iter()
                    .map(|p| FeatureFace {
                        pinned: vec![false; p.len()],
                        sharp: vec![false; p.len()],
                        p,
                    })
                    .collect();
                FeatureNode {
                    star,
                    q: [
                        centre,
                        mid(anchors[k], before),
                        anchors[k],
                        mid(anchors[k], after),
                    ],
                }
            })
            .collect();
        Some((halves, kites))
    }

    /// The part in this face of the node of dart point `c` (level 1, at cage corner `h0`
    /// of this face), if c has the five faces F(a), E_trail, V, E_lead, F(b).
    fn dart_half(&self, base: &super::level::Level, h0: u32, c: u32) -> Option<DartHalf> {
        let one = &self.one;
        let t0 = &base.topo;
        // Around c across entering edges: F(a), E_trail, V, E_lead, F(b), back to F(a).
        let ring = self.dart_ring(c, 5)?;
        let (g_a, g_b) = (ring[0], ring[4]);
        let (pair, d) = self.dart_pair(g_a)?;
        if d != c {
            return None;
        }
        let face = |g: usize| self.positions_from(g, c);
        let star = PairStar {
            faces: vec![face(ring[2])?, face(ring[3])?, Vec::new(), face(ring[1])?],
            pair,
            corner: None,
        };
        let v = t0.half_edge(h0).origin;
        let (lead_edge, trail_edge) = (t0.half_edge(h0).edge, t0.half_edge(t0.prev(h0)).edge);
        let sharp0 = |e: u32| base.edge_sharpness[e as usize] > 0.0;
        let (edge, other) = if sharp0(lead_edge) {
            (lead_edge, trail_edge)
        } else {
            (trail_edge, lead_edge)
        };
        let lead = match (one.origins[g_a], one.origins[g_b]) {
            (FaceOrigin::Face(f), _) if f as usize == self.face => false,
            (_, FaceOrigin::Face(f)) if f as usize == self.face => true,
            _ => return None,
        };
        // The side slot's E-face is that of this face's other edge at the vertex.
        let side = if lead { ring[3] } else { ring[1] };
        let v_face =
            matches!(one.origins[ring[2]], FaceOrigin::Vertex { vertex, .. } if vertex == v);
        if one.origins[side] != FaceOrigin::Edge(other) || !v_face {
            return None;
        }
        Some(DartHalf {
            star: HalfStar::Pair(star),
            tri: [
                self.vertex_uv(v)?,
                self.edge_uv(edge)?,
                self.edge_uv(other)?,
            ],
            lead,
        })
    }

    /// The part in this face of the node of dart point `c` (level 1, at cage corner `h0`
    /// of this face) whose sharp edge ends at a corner vertex ([`CornerPair`]), if c has
    /// the five faces F(a), E_trail, V, E_lead, F(b). The node's (1,1) anchor is the
    /// corner vertex, and its side slot's E-face is anchored at the face's third vertex
    /// (the chord of that crease vertex), so the half is the whole cage triangle
    /// (vertex, corner vertex, third vertex), split from the other face's half along
    /// the sharp edge.
    fn dart_corner_half(&self, base: &super::level::Level, h0: u32, c: u32) -> Option<DartHalf> {
        let one = &self.one;
        let t0 = &base.topo;
        let ring = self.dart_ring(c, 5)?;
        let (g_a, g_b) = (ring[0], ring[4]);
        let face = |g: usize| self.face_at(g, c);
        let (a, b) = (face(g_a).0, face(g_b).0);
        let nb = b.p.len();
        if a.p[0] != one.positions[c as usize]
            || !a.sharp[0]
            || !a.pinned[1]
            || !b.sharp[nb - 1]
            || !b.pinned[nb - 1]
        {
            return None;
        }
        let v = t0.half_edge(h0).origin;
        let (lead_edge, trail_edge) = (t0.half_edge(h0).edge, t0.half_edge(t0.prev(h0)).edge);
        let sharp0 = |e: u32| base.edge_sharpness[e as usize] > 0.0;
        let edge = if sharp0(lead_edge) {
            lead_edge
        } else {
            trail_edge
        };
        let [p, q] = t0.edge_vertices(edge);
        let corner = if p == v { q } else { p };
        let lead = match (one.origins[g_a], one.origins[g_b]) {
            (FaceOrigin::Face(f), _) if f as usize == self.face => false,
            (_, FaceOrigin::Face(f)) if f as usize == self.face => true,
            _ => return None,
        };
        let v_face =
            matches!(one.origins[ring[2]], FaceOrigin::Vertex { vertex, .. } if vertex == v);
        if !v_face {
            return None;
        }
        let side = if lead { ring[3] } else { ring[1] };
        let star = CornerPairStar {
            faces: [face(ring[2]).0, face(ring[3]).0, face(ring[1]).0],
            pair: CornerPair { a, b },
        };
        if !star.supported(3) {
            return None;
        }
        Some(DartHalf {
            star: HalfStar::Corner(Box::new(star)),
            tri: [self.vertex_uv(v)?, self.vertex_uv(corner)?, face(side).1?],
            lead,
        })
    }
}

// ---------------------------------------------------------------------------------------
// A one-face sector next to other features (docs/tessellation.md, "One-face sectors next
// to other features").

/// The chain levels L₀ of a [`ChainCorner`]: the chain node N_L is followed for
/// L < L₀, and the square of node distance 2^(1−L₀) at its F-corner is replaced by the
/// flat part, which is on the surface to N_{L₀}'s planarity (×¼ per level; measured in
/// `chain_tests`).
const CHAIN_LEVELS: usize = 17;

/// A quad whose corner c₀ is a one-face sector (a crease vertex whose two sharp edges are
/// this face's) while its other corners are not, such as the corners of an open grid in
/// edge-only mode. The node of the opposite corner (the *chain node*) covers the face,
/// its F-corner at c₀, but its F-face (a sharp chain with one smooth corner) never
/// shrinks to a point and the node's patches repeat once per level towards it, so no
/// chart follows it to c₀. Parameter choice (documented, as the issue lets Doo-Sabin
/// choose): in node offsets σ = (1, 1) − (s, t) (σ = 0 at c₀), the L-shaped part
/// r = max(σ) ≥ ½ maps to the chain node at σ·ρ(r)/r, ρ = δ + (2r − 1)(1 − δ),
/// δ = 2^(1−L₀) (affine along each ∞-norm ring: the identity on the face's outer sides,
/// so shared edges are the node's own), through its memoized F-ward descendants N_L;
/// the square r < ½ is the *flat part*, mapped radially from the quadrant centre onto
/// the cone from C over its boundary: the boundary's quadratic B-spline from N_{L₀}'s
/// E-anchors through c₀'s knot (uniform in its parameter) and N_{L₀}'s two outer sides
/// (the chain node at σ = 2δ·(boundary point)). C is the midpoint of c₀'s knot and
/// N_{L₀}'s V-corner.
#[derive(Clone, Debug)]
struct ChainCorner {
    /// The chain node and its chart rectangle, F-corner q[2] at c₀.
    node: FeatureNode,
    /// Children 0, 1, 3 of N_L for L = 1..L₀ − 1 (N_1 the chain node, N_{L+1} the child
    /// 2 of N_L).
    rings: Vec<[FeatureStar; 3]>,
    /// The boundary polygon along the node side s = 1 (σx = 0, towards the E_lead
    /// anchor) and t = 1 (σy = 0, towards E_trail): [c_far, c_next, c₀, c_other].
    lead: [DVec3; 4],
    trail: [DVec3; 4],
    /// The edge parameter of N_{L₀}'s E-anchors (½ + 2^(−L₀); 0 at c₀'s knot, 1 at
    /// the next vertex's).
    t_anchor: f64,
    delta: f64,
    centre: DVec3,
}

/// The child of a node in quadrant `k` ([`pick_quadrant`]): its parameter and
/// d(child uv)/d(node uv).
fn quadrant(k: usize, uv: DVec2) -> (DVec2, DMat2) {
    let centre = DVec2::splat(0.5);
    let a = (CORNERS[k] + CORNERS[(k + 3) % 4]) * 0.5 - centre;
    let b = (CORNERS[k] + CORNERS[(k + 1) % 4]) * 0.5 - centre;
    let inv = DMat2::from_cols(a, b).inverse();
    (inv * (uv - centre), inv)
}

/// The boundary's quadratic B-spline at edge parameter `t` from vertex p[2] (its knot at
/// t = 0) towards p[1] (the edge midpoint at t = ½), for the polygon [p1's far
/// neighbour, p1, p2, p2's other neighbour]; and d/dt.
fn boundary_spline(p: &[DVec3; 4], t: f64) -> (DVec3, DVec3) {
    let (a, b, c, s) = if t <= 0.5 {
        ((p[3] + p[2]) * 0.5, p[2], (p[2] + p[1]) * 0.5, t + 0.5)
    } else {
        ((p[2] + p[1]) * 0.5, p[1], (p[1] + p[0]) * 0.5, t - 0.5)
    };
    let pos = a * ((1.0 - s) * (1.0 - s)) + b * (2.0 * s * (1.0 - s)) + c * (s * s);
    let d = (b - a) * (2.0 * (1.0 - s)) + (c - b) * (2.0 * s);
    (pos, d)
}

/// The [`ChainCorner`] of `face` with `levels` chain levels, if it is one.
fn chain_corner(
    surface: &SubdivSurface,
    face: usize,
    charts: &FaceLevelOne,
    levels: usize,
) -> Option<ChainCorner> {
    let base = surface.base_level();
    let t0 = &base.topo;
    if t0.face_size(face) != 4 || levels < 2 {
        return None;
    }
    let positions = surface.base_positions();
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let halves: Vec<u32> = t0.face_half_edges(face).collect();
    let one_face = |h: u32| {
        let v = t0.half_edge(h).origin;
        sharp(t0.half_edge(h).edge)
            && sharp(t0.half_edge(t0.prev(h)).edge)
            && base.rule[v as usize] == Rule::Crease
    };
    let sectors: Vec<usize> = (0..4).filter(|&i| one_face(halves[i])).collect();
    let &[i0] = sectors.as_slice() else {
        return None;
    };
    let y = charts.one.corner_child[halves[(i0 + 2) % 4] as usize];
    if y == u32::MAX {
        return None;
    }
    let (star, params) = charts.node(y)?;
    if params[2].is_some() {
        return None;
    }
    let q = [params[0]?, params[1]?, chart_vertex(4, i0), params[3]?];
    // The node covers the whole chart (its corners at the chart's).
    let mut corners = q.to_vec();
    corners.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    if !is_rectangle(&q) || corners != CORNERS_SORTED {
        return None;
    }
    let mut rings = Vec::with_capacity(levels - 1);
    let mut n_l = star.clone();
    for _ in 1..levels {
        let [a, b, c] = [0, 1, 3].map(|k| feature_child(&n_l, k));
        let (a, b, c) = (a?, b?, c?);
        if ![&a, &b, &c].iter().all(|s| feature_star_supported(s)) {
            return None;
        }
        rings.push([a, b, c]);
        n_l = feature_child(&n_l, 2)?;
    }
    // The boundary polygons: c₀, its neighbours along the two sharp edges, and theirs.
    let c0 = t0.half_edge(halves[i0]).origin;
    let vertex_at = |x: DVec2| (0..4).find(|&i| chart_vertex(4, i) == x);
    let (i_lead, i_trail) = (vertex_at(q[1])?, vertex_at(q[3])?);
    let v_of = |i: usize| t0.half_edge(halves[i]).origin;
    let (c_lead, c_trail) = (v_of(i_lead), v_of(i_trail));
    let far = |v: u32, from: u32| -> Option<u32> {
        let others: Vec<u32> = t0
            .vertex_edges(v)
            .iter()
            .filter(|&&e| sharp(e))
            .map(|&e| t0.other_vertex(e, v))
            .filter(|&w| w != from)
            .collect();
        (others.len() == 1).then(|| others[0])
    };
    let p = |v: u32| positions[v as usize];
    let lead = [p(far(c_lead, c0)?), p(c_lead), p(c0), p(c_trail)];
    let trail = [p(far(c_trail, c0)?), p(c_trail), p(c0), p(c_lead)];
    let delta = 0.5f64.powi(levels as i32 - 1);
    let mut chain = ChainCorner {
        node: FeatureNode { star, q },
        rings,
        lead,
        trail,
        t_anchor: 0.5 + 0.5f64.powi(levels as i32),
        delta,
        centre: DVec3::ZERO,
    };
    // N_{L₀}'s E-anchors are the boundary spline's points at t_anchor.
    let size = (lead[1] - lead[2])
        .length()
        .max((trail[1] - trail[2]).length());
    let (e_lead, e_trail) = (
        chain.ring(DVec2::new(0.0, delta))?.0,
        chain.ring(DVec2::new(delta, 0.0))?.0,
    );
    let on_spline = |polygon: &[DVec3; 4], e: DVec3| {
        boundary_spline(polygon, chain.t_anchor).0.distance(e) < 1e-9 * size
    };
    if !on_spline(&lead, e_lead) || !on_spline(&trail, e_trail) {
        return None;
    }
    let knot = boundary_spline(&lead, 0.0).0;
    chain.centre = (knot + chain.ring(DVec2::splat(delta))?.0) * 0.5;
    chain.flat_part_is_star_shaped(size).then_some(chain)
}

const CORNERS_SORTED: [DVec2; 4] = [
    DVec2::new(0.0, 0.0),
    DVec2::new(0.0, 1.0),
    DVec2::new(1.0, 0.0),
    DVec2::new(1.0, 1.0),
];

impl ChainCorner {
    /// The chain node at node offset `sp` (F-corner at 0; max(sp) ≥ δ): the child 0, 1 or
    /// 3 of the N_L whose ring holds it (on N_L's inner sides, child 1 or 3). Position and
    /// derivatives by sp.
    fn ring(&self, sp: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let rho = sp.max_element();
        let mut l = 1;
        while l < self.rings.len() && rho < 0.5f64.powi(l as i32) {
            l += 1;
        }
        let scale = 2f64.powi(l as i32 - 1);
        let local = DVec2::ONE - sp * scale;
        let k = match (local.x < 0.5, local.y < 0.5) {
            (true, true) => 0,
            (false, true) => 1,
            (true, false) => 3,
            (false, false) if local.x <= local.y => 3,
            (false, false) => 1,
        };
        let (child_st, step) = quadrant(k, local);
        // Children 0, 1, 3 are kept at 0, 1, 2.
        let star = &self.rings[l - 1][if k == 3 { 2 } else { k }];
        let (p, ps, pt, normal) = eval_feature(star, child_st, MAX_DEPTH - l)?;
        let (dx, dy) = to_start(ps, pt, step * -scale);
        Some((p, dx, dy, normal))
    }

    /// The flat part's boundary at quadrant point `sb` (σ in [0, ½]², on a side; `x_side`:
    /// on σx = 0 or ½, else on σy = 0 or ½): position and d/d(the side's coordinate).
    fn flat_boundary(&self, sb: DVec2, x_side: bool) -> Option<(DVec3, DVec3)> {
        let (main, tau) = if x_side { (sb.x, sb.y) } else { (sb.y, sb.x) };
        if main < 0.25 {
            let polygon = if x_side { &self.lead } else { &self.trail };
            let (p, d) = boundary_spline(polygon, 2.0 * tau * self.t_anchor);
            return Some((p, d * (2.0 * self.t_anchor)));
        }
        let sp = if x_side {
            DVec2::new(self.delta, 2.0 * self.delta * tau)
        } else {
            DVec2::new(2.0 * self.delta * tau, self.delta)
        };
        let (p, dx, dy, _) = self.ring(sp)?;
        let d = if x_side { dy } else { dx };
        Some((p, d * (2.0 * self.delta)))
    }

    /// The flat part at σ in [0, ½]²: C + ρ·(B − C), ρ the ∞-norm distance from the
    /// quadrant centre (1 on its sides), B the boundary point on the ray from the centre.
    /// Position and derivatives by σ.
    fn flat(&self, sigma: DVec2) -> Option<(DVec3, DVec3, DVec3)> {
        let c = DVec2::splat(0.25);
        let d = sigma - c;
        let m = d.abs().max_element();
        if m < 1e-9 {
            // The centre: a cone (no derivative); derivatives a hair inside one sector.
            let (_, dx, dy) = self.flat(c + DVec2::new(1e-6, 0.5e-6))?;
            return Some((self.centre, dx, dy));
        }
        let rho = 4.0 * m;
        let x_side = d.x.abs() >= d.y.abs();
        let sb = c + d / rho;
        let (b, db) = self.flat_boundary(sb, x_side)?;
        let p = self.centre + (b - self.centre) * rho;
        let (d_main, d_other) = if x_side { (d.x, d.y) } else { (d.y, d.x) };
        let s = d_main.signum();
        let p_main = (b - self.centre) * (4.0 * s) - db * (d_other * 4.0 * s / rho);
        let p_other = db;
        Some(if x_side {
            (p, p_main, p_other)
        } else {
            (p, p_other, p_main)
        })
    }

    /// The sample at node offset σ (chart rectangle's (s, t) = 1 − σ): the chain node
    /// through the ring map for max(σ) ≥ ½, else the flat part. Derivatives by σ.
    fn at(&self, sigma: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let r = sigma.max_element();
        if r < 0.5 {
            let (p, dx, dy) = self.flat(sigma)?;
            return Some((p, dx, dy, None));
        }
        let delta = self.delta;
        let rho = delta + (2.0 * r - 1.0) * (1.0 - delta);
        let g = rho / r;
        let dg = (2.0 * (1.0 - delta) * r - rho) / (r * r);
        let grad = if sigma.x >= sigma.y {
            DVec2::X
        } else {
            DVec2::Y
        };
        // d(σ')/dσ = g·I + σ ⊗ (g'·∇r).
        let jac = DMat2::from_diagonal(DVec2::splat(g))
            + DMat2::from_cols(sigma * (dg * grad.x), sigma * (dg * grad.y));
        let (p, dx, dy, normal) = self.ring(sigma * g)?;
        let (dx, dy) = to_start(dx, dy, jac);
        Some((p, dx, dy, normal))
    }

    /// The flat part is star-shaped from C: along its boundary (sampled, 64 points per
    /// side) the angle around C, in the plane of the boundary, increases monotonically
    /// once around; and the boundary is planar to 1e-6 of the face's size.
    fn flat_part_is_star_shaped(&self, size: f64) -> bool {
        let k = 64;
        let mut boundary = Vec::with_capacity(4 * k);
        // Counter-clockwise in σ: σy = 0 (x from 0 to ½), σx = ½, σy = ½ (back), σx = 0.
        for i in 0..k {
            let u = 0.5 * i as f64 / k as f64;
            let sides = [
                (DVec2::new(u, 0.0), false),
                (DVec2::new(0.5, u), true),
                (DVec2::new(0.5 - u, 0.5), false),
                (DVec2::new(0.0, 0.5 - u), true),
            ];
            for (side, (sb, x_side)) in sides.into_iter().enumerate() {
                let Some((p, _)) = self.flat_boundary(sb, x_side) else {
                    return false;
                };
                boundary.push((side, i, p));
            }
        }
        boundary.sort_by_key(|&(side, i, _)| (side, i));
        let points: Vec<DVec3> = boundary.into_iter().map(|(_, _, p)| p).collect();
        let Some(normal) = newell_normal(&points, self.centre).try_normalize() else {
            return false;
        };
        let planar = points
            .iter()
            .all(|p| (*p - self.centre).dot(normal).abs() <= 1e-6 * size);
        let n = points.len();
        let turns = (0..n).all(|i| {
            let (a, b) = (points[i] - self.centre, points[(i + 1) % n] - self.centre);
            a.cross(b).dot(normal) > 0.0
        });
        let total: f64 = (0..n)
            .map(|i| {
                let (a, b) = (points[i] - self.centre, points[(i + 1) % n] - self.centre);
                a.cross(b).dot(normal).atan2(a.dot(b))
            })
            .sum();
        planar && turns && (total - 2.0 * std::f64::consts::PI).abs() < 1e-6
    }

    /// The sample at chart point `x` and d(chart)/d(uv) = `chart_jac`.
    fn sample(&self, x: DVec2, chart_jac: DMat2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let st = self.node.locate(x)?;
        // A rectangle: d(st)/d(chart) is constant; dσ/d(uv) = −(d chart/d st)⁻¹ · chart_jac.
        let jac = -(self.node.jacobian(st).inverse() * chart_jac);
        let (p, ds, dt, normal) = self.at(DVec2::ONE - st)?;
        let (du, dv) = to_start(ds, dt, jac);
        Some((p, du, dv, normal))
    }
}

/// A triangle whose corner c₀ is a one-face sector while its other two corners are crease
/// corners with sectors of three faces (grid_tris_edge_only's corner triangles): the
/// quad's convention ([`ChainCorner`]) on the chart triangle. The F-face (a sharp chain
/// closed by one smooth edge, no anchor) gets c₀'s chart vertex, so the two crease sectors
/// at c₁ and c₂ tile the chart (split by the median from c₀) and their descents towards
/// the F-face shrink onto c₀ by ½ per level, as the chain node's F-ward descendants do.
/// With r = 1 − (c₀'s barycentric weight), the part r ≥ ½ maps to the sectors at
/// c₀ + (x − c₀)·ρ(r)/r (ρ as the quad's: the identity on the edge c₁c₂), through the
/// memoized m-node and side sector of each level of both descents; the sub-triangle
/// r < ½ at c₀ is the flat part, mapped radially from its centroid onto the cone from C
/// over its boundary: the boundary spline from c₀'s knot to the depth-L₀ crease anchors
/// (edge parameter t_anchor) and the depth-L₀ sectors' inner sides (the sectors at
/// c₀ + (x − c₀)·2δ). C is the midpoint of c₀'s knot and the image of the inner side's
/// midpoint.
#[derive(Clone, Debug)]
struct ChainTriangle {
    c0: DVec2,
    /// ∇r in the chart (r = grad·(x − c₀)).
    grad: DVec2,
    /// Per half (the sector at c₁, the one at c₂): its root chart triangle and, for levels
    /// 1..L₀ − 1, the m-node and the side sector of the level's descent.
    halves: Vec<(CreaseSector, Vec<(FeatureNode, CreaseSector)>)>,
    /// The flat part's corners c₀, M₁ = (c₀ + c₁)/2, M₂ = (c₀ + c₂)/2.
    m: [DVec2; 3],
    /// Boundary polygons along c₀ → c₁ and c₀ → c₂ ([`boundary_spline`]).
    towards: [[DVec3; 4]; 2],
    t_anchor: f64,
    delta: f64,
    centre: DVec3,
}

/// The [`ChainTriangle`] of `face` with `levels` chain levels, if it is one.
fn chain_triangle(
    surface: &SubdivSurface,
    face: usize,
    charts: &FaceLevelOne,
    levels: usize,
) -> Option<ChainTriangle> {
    let base = surface.base_level();
    let t0 = &base.topo;
    if t0.face_size(face) != 3 || levels < 2 {
        return None;
    }
    let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let halves_e: Vec<u32> = t0.face_half_edges(face).collect();
    let one_face = |h: u32| {
        let v = t0.half_edge(h).origin;
        sharp(t0.half_edge(h).edge)
            && sharp(t0.half_edge(t0.prev(h)).edge)
            && base.rule[v as usize] == Rule::Crease
    };
    let sectors: Vec<usize> = (0..3).filter(|&i| one_face(halves_e[i])).collect();
    let &[i0] = sectors.as_slice() else {
        return None;
    };
    let c0 = chart_vertex(3, i0);
    let mut halves = Vec::new();
    for (i, &h0) in halves_e.iter().enumerate() {
        if i == i0 {
            continue;
        }
        let c = crease_child(one, base, h0)?;
        let (f_face, h) = charts.f_face_at(c)?;
        let ring = crease_sector_ring(t1, l1, f_face, h)?;
        let mut faces = Vec::with_capacity(3);
        let mut tri = [DVec2::ZERO; 3];
        let mut chain_at = None;
        for (k, g) in ring.into_iter().enumerate() {
            let (ff, param) = charts.face_at(g, c);
            if param.is_none() {
                if chain_at.is_some() {
                    return None;
                }
                chain_at = Some(k);
            }
            tri[k] = param.unwrap_or(c0);
            faces.push(ff);
        }
        let chain_at = chain_at?;
        if chain_at == 1 {
            return None;
        }
        let mut sector = CreaseSector {
            faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
            tri,
        };
        let root = sector.clone();
        let mut rings = Vec::with_capacity(levels - 1);
        for _ in 1..levels {
            let (node, at_a, at_b) = sector.children()?;
            let (down, other) = if chain_at == 0 {
                (at_a, at_b)
            } else {
                (at_b, at_a)
            };
            if !feature_star_supported(&node.star) || !other.supported(2) {
                return None;
            }
            rings.push((node, other));
            sector = down;
        }
        halves.push((root, rings));
    }
    let area: f64 = halves.iter().map(|(s, _)| s.area()).sum();
    let chart_area = 1.5 * (2.0 * std::f64::consts::PI / 3.0).sin();
    if halves.len() != 2 || (area - chart_area).abs() > 1e-9 {
        return None;
    }
    let (c1, c2) = (chart_vertex(3, (i0 + 1) % 3), chart_vertex(3, (i0 + 2) % 3));
    // r = 1 − λ₀, λ₀ = (c₁ − x) × (c₂ − x) / ((c₁ − c₀) × (c₂ − c₀)): ∇λ₀ = perp(c₂ − c₁)/D.
    let det = (c1 - c0).perp_dot(c2 - c0);
    let grad = -DVec2::new(c1.y - c2.y, c2.x - c1.x) / det;
    let v_of = |i: usize| t0.half_edge(halves_e[i]).origin;
    let (v0, v1, v2) = (v_of(i0), v_of((i0 + 1) % 3), v_of((i0 + 2) % 3));
    let far = |v: u32, from: u32| -> Option<u32> {
        let others: Vec<u32> = t0
            .vertex_edges(v)
            .iter()
            .filter(|&&e| sharp(e))
            .map(|&e| t0.other_vertex(e, v))
            .filter(|&w| w != from)
            .collect();
        (others.len() == 1).then(|| others[0])
    };
    let p = |v: u32| surface.base_positions()[v as usize];
    let towards = [
        [p(far(v1, v0)?), p(v1), p(v0), p(v2)],
        [p(far(v2, v0)?), p(v2), p(v0), p(v1)],
    ];
    let delta = 0.5f64.powi(levels as i32 - 1);
    let mut chain = ChainTriangle {
        c0,
        grad,
        halves,
        m: [c0, (c0 + c1) * 0.5, (c0 + c2) * 0.5],
        towards,
        t_anchor: 0.5 + 0.5f64.powi(levels as i32),
        delta,
        centre: DVec3::ZERO,
    };
    // The depth-L₀ crease anchors are the boundary spline's points at t_anchor.
    let size = (towards[0][1] - towards[0][2])
        .length()
        .max((towards[1][1] - towards[1][2]).length());
    for (k, c) in [c1, c2].into_iter().enumerate() {
        let e = chain.ring(c0 + (c - c0) * delta)?.0;
        if boundary_spline(&towards[k], chain.t_anchor).0.distance(e) >= 1e-9 * size {
            return None;
        }
    }
    let knot = boundary_spline(&towards[0], 0.0).0;
    let mid = (chain.m[1] + chain.m[2]) * 0.5;
    chain.centre = (knot + chain.ring(c0 + (mid - c0) * (2.0 * delta))?.0) * 0.5;
    chain.flat_part_is_star_shaped(size).then_some(chain)
}

impl ChainTriangle {
    fn r(&self, x: DVec2) -> f64 {
        self.grad.dot(x - self.c0)
    }

    /// The sectors at chart point `y` (r(y) ≥ δ): the m-node or side sector of the level
    /// of the half holding it. Position and derivatives by the chart.
    fn ring(&self, y: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let rho = self.r(y);
        let (_, rings) = self
            .halves
            .iter()
            .max_by(|a, b| {
                let m = |s: &CreaseSector| s.barycentric(y).min_element();
                m(&a.0).total_cmp(&m(&b.0))
            })
            .expect("two halves");
        let mut l = 1;
        while l < rings.len() && rho < 0.5f64.powi(l as i32) {
            l += 1;
        }
        let (node, other) = &rings[l - 1];
        if let Some(st) = node.locate(y) {
            let jac = node.jacobian(st).inverse();
            let (p, ps, pt, normal) = eval_feature(&node.star, st, MAX_DEPTH)?;
            let (dx, dy) = to_start(ps, pt, jac);
            return Some((p, dx, dy, normal));
        }
        eval_sector(other, y)
    }

    /// The flat part's boundary on side `k` (c₀ → M₁, M₁ → M₂, M₂ → c₀) at t ∈ [0, 1]:
    /// position and d/dt.
    fn flat_boundary(&self, k: usize, t: f64) -> Option<(DVec3, DVec3)> {
        match k {
            0 => {
                let (p, d) = boundary_spline(&self.towards[0], t * self.t_anchor);
                Some((p, d * self.t_anchor))
            }
            1 => {
                let x = self.m[1] + (self.m[2] - self.m[1]) * t;
                let (p, dx, dy, _) = self.ring(self.c0 + (x - self.c0) * (2.0 * self.delta))?;
                let dir = (self.m[2] - self.m[1]) * (2.0 * self.delta);
                Some((p, dx * dir.x + dy * dir.y))
            }
            _ => {
                let (p, d) = boundary_spline(&self.towards[1], (1.0 - t) * self.t_anchor);
                Some((p, -d * self.t_anchor))
            }
        }
    }

    /// The flat part at chart point x (r(x) < ½): C + ρ·(B − C) in the sector (G, side k)
    /// holding x, G the sub-triangle's centroid, as [`FlatFace::at`]. Derivatives by the
    /// chart.
    fn flat(&self, x: DVec2) -> Option<(DVec3, DVec3, DVec3)> {
        let g = (self.m[0] + self.m[1] + self.m[2]) / 3.0;
        let (k, m, inverse, ab) = (0..3)
            .map(|k| {
                let m = DMat2::from_cols(self.m[k] - g, self.m[(k + 1) % 3] - g);
                let inverse = m.inverse();
                (k, m, inverse, inverse * (x - g))
            })
            .max_by(|a, b| a.3.min_element().total_cmp(&b.3.min_element()))
            .expect("three sides");
        let ab = ab.max(DVec2::ZERO);
        let rho = ab.x + ab.y;
        if rho < 1e-9 {
            let (_, dx, dy) = self.flat(g + (m.x_axis + m.y_axis) * 0.5e-6)?;
            return Some((self.centre, dx, dy));
        }
        let t = ab.y / rho;
        let (b, db) = self.flat_boundary(k, t)?;
        let p = self.centre + (b - self.centre) * rho;
        let pa = (b - self.centre) - db * (ab.y / rho);
        let pb = (b - self.centre) + db * (ab.x / rho);
        let (px, py) = to_start(pa, pb, inverse);
        Some((p, px, py))
    }

    /// As [`ChainCorner::flat_part_is_star_shaped`], over the three sides.
    fn flat_part_is_star_shaped(&self, size: f64) -> bool {
        let k = 64;
        let mut points = Vec::with_capacity(3 * k);
        for side in 0..3 {
            for i in 0..k {
                let Some((p, _)) = self.flat_boundary(side, i as f64 / k as f64) else {
                    return false;
                };
                points.push(p);
            }
        }
        star_shaped(&points, self.centre, size)
    }

    /// The sample at chart point `x` (node chart) and d(chart)/d(uv) = `chart_jac`.
    fn sample(&self, x: DVec2, chart_jac: DMat2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let r = self.r(x);
        if r < 0.5 {
            let (p, px, py) = self.flat(x)?;
            let (du, dv) = to_start(px, py, chart_jac);
            return Some((p, du, dv, None));
        }
        let delta = self.delta;
        let rho = delta + (2.0 * r - 1.0) * (1.0 - delta);
        let g = rho / r;
        let dg = (2.0 * (1.0 - delta) * r - rho) / (r * r);
        let d = x - self.c0;
        // d(y)/dx = g·I + d ⊗ (g'·∇r).
        let jac = DMat2::from_diagonal(DVec2::splat(g))
            + DMat2::from_cols(d * (dg * self.grad.x), d * (dg * self.grad.y));
        let (p, px, py, normal) = self.ring(self.c0 + d * g)?;
        let (px, py) = to_start(px, py, jac);
        let (du, dv) = to_start(px, py, chart_jac);
        Some((p, du, dv, normal))
    }
}

/// Whether the closed polygon `points` (sampled boundary) is planar to 1e-6 of `size` and
/// star-shaped from `centre` (the angle around it increases monotonically, once around).
fn star_shaped(points: &[DVec3], centre: DVec3, size: f64) -> bool {
    let Some(normal) = newell_normal(points, centre).try_normalize() else {
        return false;
    };
    let planar = points
        .iter()
        .all(|p| (*p - centre).dot(normal).abs() <= 1e-6 * size);
    let n = points.len();
    let turn = |i: usize| {
        let (a, b) = (points[i] - centre, points[(i + 1) % n] - centre);
        (a.cross(b).dot(normal), a.dot(b))
    };
    let turns = (0..n).all(|i| turn(i).0 > 0.0);
    let total: f64 = (0..n).map(|i| turn(i).0.atan2(turn(i).1)).sum();
    planar && turns && (total - 2.0 * std::f64::consts::PI).abs() < 1e-6
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::{Options, Scheme};

    fn surface(name: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin)
    }

    /// Next to a cone point the refinement depth of the cover is enough: 100 levels more
    /// change no position by more than 1e-12 of the cube, at chart points from 10⁻¹ down
    /// to 10⁻⁴ of a side from the apex (the faces there shrink by only 0.86 per level),
    /// and the points still approach the apex strictly.
    #[test]
    fn cone_depth_is_converged() {
        for (name, tag, faces) in [
            ("cube", "t corner 1/1/0 6 inf\n", 3),
            ("icosahedron", "t corner 1/1/0 3 inf\n", 5),
            ("mixed_polygons", "t corner 2/1/0 0 10 inf\n", 8),
        ] {
            let path = format!("{}/scenes/cages/{name}.obj", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(path).unwrap() + tag;
            let (cage, tags) = crate::mesh::obj::parse_obj(name, &text).unwrap();
            let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
            assert_eq!(cone_rays(&s), faces * 13 * 3, "{name}");
        }
    }

    /// [`cone_depth_is_converged`] on every face of `s` at a cone point: the number of
    /// points checked.
    fn cone_rays(s: &SubdivSurface) -> usize {
        let mut checked = 0;
        for face in 0..s.base_level().topo.face_count() {
            let cover = feature_cover(s, face).unwrap();
            let Some(cone) = cover.cones.first().copied() else {
                continue;
            };
            let deeper = FeatureCover {
                depth: cover.depth + 100,
                ..cover.clone()
            };
            // Rays into the chart's corner at the apex, spread over its angle.
            let n = s.base_level().topo.face_size(face);
            let (centre, corner) = if n == 4 {
                (DVec2::splat(0.5), std::f64::consts::FRAC_PI_2)
            } else {
                (DVec2::ZERO, std::f64::consts::PI * (1.0 - 2.0 / n as f64))
            };
            let bisector = (centre - cone.apex).normalize();
            let apex = cone_sample(&cover, cone.apex, DMat2::IDENTITY).unwrap().0;
            for a in [0.1f64, 0.5, 0.9] {
                let inward = DVec2::from_angle((a - 0.5) * corner).rotate(bisector);
                // Along each ray the points approach the apex strictly: the node
                // parameters are still resolved 10⁻⁴ of a side away.
                let mut previous = f64::INFINITY;
                for k in 0..=12 {
                    let r = 10f64.powf(-1.0 - 3.0 * k as f64 / 12.0);
                    let x = cone.apex + inward * r;
                    let p = cone_sample(&cover, x, DMat2::IDENTITY).unwrap().0;
                    let q = cone_sample(&deeper, x, DMat2::IDENTITY).unwrap().0;
                    assert!(
                        p.distance(q) < 1e-12,
                        "face {face} at {r:e}: {p:?} against {q:?}"
                    );
                    let d = p.distance(apex);
                    assert!(d > 0.0 && d < previous, "face {face} at {r:e}: {d:e}");
                    previous = d;
                    checked += 1;
                }
            }
        }
        checked
    }

    /// Next to features (nodes and crease sectors) ∂u and ∂v are the central differences
    /// of the positions, in double precision (f32 parameters cannot resolve them: next to
    /// a crease the parameterization bends strongly, the rows approaching it by ¾ per
    /// level while the parameter halves).
    #[test]
    fn feature_derivatives_are_the_finite_differences() {
        // The icosahedron with an infinitely sharp loop: an interior crease whose
        // vertices have sectors of two and of three faces.
        let path = format!(
            "{}/scenes/cages/icosahedron.obj",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap() + "t crease 6/1/0 11 5 1 7 10 11 inf\n";
        let (cage, tags) = crate::mesh::obj::parse_obj("icosahedron_sharp_loop", &text).unwrap();
        let sharp_loop = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
        let tagged = |name: &str, tags: &str| {
            let path = format!("{}/scenes/cages/{name}.obj", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(path).unwrap() + tags;
            let (cage, tags) = crate::mesh::obj::parse_obj(name, &text).unwrap();
            SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
        };
        // Corner vertices off creases (cone points).
        let cones = [
            ("cube_cone", tagged("cube", "t corner 1/1/0 6 inf\n")),
            (
                "icosahedron_cone",
                tagged("icosahedron", "t corner 1/1/0 3 inf\n"),
            ),
            (
                "mixed_polygons_cones",
                tagged("mixed_polygons", "t corner 2/1/0 0 10 inf\n"),
            ),
        ];
        // One-face sectors (flat faces): quads, and a pentagon through its polygon chart.
        let flat = [
            ("cube_crease_sharp", surface("cube_crease_sharp")),
            (
                "mixed_polygons_sharp_base",
                tagged("mixed_polygons", "t crease 6/1/0 4 3 2 1 0 4 inf\n"),
            ),
        ];
        let surfaces = ["grid_wavy", "fan_disk", "grid_tris", "icosahedron_open"]
            .map(|name| (name, surface(name)))
            .into_iter()
            .chain([("icosahedron_sharp_loop", sharp_loop)])
            .chain(cones)
            .chain(flat)
            .chain([(
                "fan_disk_crease_decayed",
                surface("fan_disk_crease").into_exact().ok().unwrap(),
            )]);
        for (name, s) in surfaces {
            let t = &s.base_level().topo;
            let h = 1e-6;
            let (mut worst, mut count) = (0.0f64, 0);
            for face in 0..t.face_count() {
                let n = t.face_size(face);
                let subs: Vec<Option<u32>> = if n == 4 {
                    vec![None]
                } else {
                    (0..n as u32).map(Some).collect()
                };
                for sub in subs {
                    if feature_cover(&s, face).is_none() {
                        continue;
                    }
                    for a in 0..9 {
                        for b in 0..9 {
                            let c = DVec2::new(
                                0.02 + 0.96 * (a as f64 + 0.37) / 9.0,
                                0.02 + 0.96 * (b as f64 + 0.61) / 9.0,
                            );
                            let at = |d: DVec2| feature_sample(&s, face, sub, c + d).unwrap();
                            let (_, du, dv, _) = at(DVec2::ZERO);
                            let fd_u =
                                (at(DVec2::new(h, 0.0)).0 - at(DVec2::new(-h, 0.0)).0) / (2.0 * h);
                            let fd_v =
                                (at(DVec2::new(0.0, h)).0 - at(DVec2::new(0.0, -h)).0) / (2.0 * h);
                            let off = (du - fd_u).length().max((dv - fd_v).length())
                                / du.length().max(dv.length());
                            worst = worst.max(off);
                            count += 1;
                        }
                    }
                }
            }
            eprintln!("{name}: {count} derivatives, worst {worst:e} of |∂| off");
            assert!(count > 100, "{name}");
            assert!(worst < 1e-6, "{name}: {worst:e}");
        }
    }
}

/// The node of the corner opposite a one-face sector next to smooth faces
/// (`grid_wavy_edge_only`'s grid corners; docs/tessellation.md, "One-face sectors next
/// to other features"): its F-face
/// has a sharp chain and one smooth corner, and the node is refined towards it.
#[cfg(test)]
mod chain_tests {
    use super::*;
    use crate::subdiv::level::Level;
    use crate::subdiv::Scheme;

    fn surface(name: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin)
    }

    /// The level-1 node of corner `corner` of `face` and its anchors' chart parameters.
    fn node_of(s: &SubdivSurface, face: usize, corner: usize) -> (FeatureStar, [Option<DVec2>; 4]) {
        let charts = FaceLevelOne::new(s, face);
        let h0 = s.base_level().topo.face_half_edges(face).start + corner as u32;
        let y = charts.one.corner_child[h0 as usize];
        charts.node(y).unwrap()
    }

    /// Levels 1..=levels of `s` with positions, and per level the F-face descended from
    /// cage face `face`.
    fn f_face_chain(
        s: &SubdivSurface,
        face: usize,
        levels: usize,
    ) -> Vec<(Level, Vec<DVec3>, usize)> {
        let mut level = s.base_level().clone();
        let mut positions = s.base_positions().to_vec();
        let mut f = face;
        let mut out = Vec::new();
        for _ in 0..levels {
            let (child, stencils, origins) =
                crate::subdiv::doo_sabin::refine_traced(&level, s.crease_method(), "chain")
                    .unwrap();
            positions = stencils.apply(&positions);
            f = origins
                .iter()
                .position(|o| *o == FaceOrigin::Face(f as u32))
                .unwrap();
            level = child;
            out.push((level.clone(), positions.clone(), f));
        }
        out
    }

    /// Whether `face` is a face of `level` (as a cyclic sequence of positions, either
    /// start) to `tol`.
    fn is_face_of(level: &Level, positions: &[DVec3], face: &[DVec3], tol: f64) -> bool {
        let t = &level.topo;
        (0..t.face_count()).any(|g| {
            let verts = t.face(g);
            verts.len() == face.len()
                && (0..verts.len()).any(|k| {
                    (0..verts.len()).all(|i| {
                        positions[verts[(k + i) % verts.len()] as usize].distance(face[i]) < tol
                    })
                })
        })
    }

    /// Position on a chain node (node parameter `st`, F-corner at (1, 1)): refined
    /// towards the F-face while `st` lies in its quadrant, then the ordinary feature node
    /// holding it. `None` at the F-corner itself (no anchor).
    fn eval_chain(root: &FeatureStar, mut st: DVec2, max_chain: usize) -> Option<DVec3> {
        let mut star = root.clone();
        for level in 0..max_chain {
            let (k, child_st, _) = pick_quadrant(st);
            let child = feature_child(&star, k)?;
            if k != 2 {
                assert!(
                    feature_star_supported(&child),
                    "child {k} at chain level {level}"
                );
                return eval_feature(&child, child_st, MAX_DEPTH - level - 1).map(|r| r.0);
            }
            star = child;
            st = child_st;
        }
        None
    }

    /// The F-ward refinement of the chain node is `doo_sabin::refine`'s: at levels 1..9
    /// the node's four faces are faces of the refined cage (to 1e-12 of its size), the
    /// F-face the one descended from the cage face, with 2^L + 3 corners; its other
    /// three children are ordinary feature nodes (every face anchored).
    #[test]
    fn chain_node_refines_as_the_cage() {
        for (name, face, corner) in [("grid_wavy_edge_only", 0, 2)] {
            let s = surface(name);
            let (mut star, params) = node_of(&s, face, corner);
            assert!(params[0].is_some() && params[1].is_some() && params[3].is_some());
            assert!(params[2].is_none(), "{name}: the F-face has no anchor");
            let chain = f_face_chain(&s, face, 9);
            for (l, (level, positions, f)) in chain.iter().enumerate() {
                let f_face: Vec<DVec3> = level
                    .topo
                    .face(*f)
                    .iter()
                    .map(|&v| positions[v as usize])
                    .collect();
                assert_eq!(
                    star[2].p.len(),
                    (1 << (l + 1)) + 3,
                    "{name} level {}",
                    l + 1
                );
                assert_eq!(f_face.len(), star[2].p.len());
                for (k, g) in star.iter().enumerate() {
                    assert!(
                        is_face_of(level, positions, &g.p, 1e-12),
                        "{name} level {} face {k}",
                        l + 1
                    );
                }
                for k in [0, 1, 3] {
                    assert!(feature_star_supported(&feature_child(&star, k).unwrap()));
                }
                star = feature_child(&star, 2).unwrap();
            }
        }
    }

    /// The F-faces of one-face-sector faces next to smooth faces refine as
    /// `doo_sabin::refine`'s ([`f_face_corners`]): from level 1, the grid corners of
    /// grid_wavy_edge_only (a sharp chain and one smooth corner) and the corner triangles
    /// of grid_tris_edge_only (a sharp chain closed by one smooth edge) are the F-faces
    /// of the refined cage at levels 1..8, to 1e-12.
    #[test]
    fn sharp_chain_f_faces_refine_as_the_cage() {
        for (name, faces) in [
            ("grid_wavy_edge_only", vec![0, 3, 12, 15]),
            ("grid_tris_edge_only", vec![6, 25]),
        ] {
            let s = surface(name);
            let charts = FaceLevelOne::new(&s, 0);
            for face in faces {
                let chain = f_face_chain(&s, face, 8);
                let (level, _, g) = &chain[0];
                let first = level.topo.face(*g)[0];
                let (mut f, _) = charts.face_at(*g, first);
                assert!(
                    f.sharp.iter().filter(|&&x| x).count() >= 3,
                    "{name} face {face}"
                );
                for (l, (level, positions, g)) in chain.iter().enumerate() {
                    let refined: Vec<DVec3> = level
                        .topo
                        .face(*g)
                        .iter()
                        .map(|&v| positions[v as usize])
                        .collect();
                    let n = refined.len();
                    let same = f.p.len() == n
                        && (0..n)
                            .any(|k| (0..n).all(|i| f.p[i].distance(refined[(k + i) % n]) < 1e-12));
                    assert!(same, "{name} face {face} level {}", l + 1);
                    let (corners, sharp) = f_face_corners(&f);
                    f = feature_face(&corners, &sharp);
                }
            }
        }
    }

    /// The limit points a refined level knows exactly (the cage has no corner vertex):
    /// centroids of faces without sharp edges, midpoints of sharp edges.
    fn known_limit_points(level: &Level, positions: &[DVec3]) -> Vec<DVec3> {
        let t = &level.topo;
        let mut known = Vec::new();
        for f in 0..t.face_count() {
            if !t
                .face_edges(f)
                .any(|e| level.edge_sharpness[e as usize] > 0.0)
            {
                let p: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                known.push(centroid(&p));
            }
        }
        for e in 0..t.edge_count() as u32 {
            if level.edge_sharpness[e as usize] > 0.0 {
                let [a, b] = t.edge_vertices(e);
                known.push((positions[a as usize] + positions[b as usize]) * 0.5);
            }
        }
        known
    }

    /// Why the chain node alone covers no face ([`ChainCorner`] stops following it
    /// 2^(1−L₀) from its F-corner): towards its F-corner the surface does not
    /// converge. On the node's diagonal, the points at node distance 0.5625·2⁻ᵐ and
    /// 0.875·2⁻ᵐ (dyadic points, which are limit points the refinement knows exactly, as
    /// [`chain_node_dyadic_points_are_known_limit_points`] checks at levels 2..5) converge each by about ½ per
    /// level for m = 10..14, but to two points about 1.5e-3 apart.
    #[test]
    fn chain_node_does_not_converge_at_its_f_corner() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        let diagonal = |phase: f64| -> Vec<DVec3> {
            (10..=14)
                .map(|m| {
                    let st = DVec2::ONE - DVec2::ONE * (phase * 0.5f64.powi(m));
                    eval_chain(&root, st, 16).unwrap()
                })
                .collect()
        };
        let (near, far) = (diagonal(0.5625), diagonal(0.875));
        let step = |v: &[DVec3], k: usize| v[k].distance(v[k - 1]);
        for k in 2..near.len() {
            assert!(step(&near, k) < 0.6 * step(&near, k - 1));
            assert!(step(&far, k) < 0.6 * step(&far, k - 1));
        }
        let last = near.len() - 1;
        let apart = near[last].distance(far[last]);
        let moving = step(&near, last).max(step(&far, last));
        eprintln!(
            "diagonal at m = 14: at 0.5625 {:?}, at 0.875 {:?}, apart {apart:.3e}; last steps {:.3e}, {:.3e}",
            near[last],
            far[last],
            step(&near, last),
            step(&far, last)
        );
        assert!(apart > 20.0 * moving, "{apart:e} against {moving:e}");
    }

    /// Off its F-corner the chain node is exact: at levels 2..5 of grid_wavy_edge_only
    /// every point of its dyadic grid (node parameters i/2^(L−1), j/2^(L−1)) but the
    /// F-corner is a limit point the refinement knows exactly (centroid of a face with
    /// smooth corners, midpoint of a sharp edge).
    #[test]
    fn chain_node_dyadic_points_are_known_limit_points() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        let diag = 4.0 * 2f64.sqrt();
        let mut worst = 0.0f64;
        for (l, (level, positions, _)) in f_face_chain(&s, 0, 5).iter().enumerate().skip(1) {
            let known = known_limit_points(level, positions);
            let steps = 1 << l;
            for i in 0..=steps {
                for j in 0..=steps {
                    if i == steps && j == steps {
                        continue;
                    }
                    let st = DVec2::new(i as f64, j as f64) / steps as f64;
                    let p = eval_chain(&root, st, 12).unwrap();
                    let d = known
                        .iter()
                        .map(|k| k.distance(p))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d / diag);
                    assert!(d < 1e-10 * diag, "level {} at {st:?}: {d:e}", l + 1);
                }
            }
        }
        eprintln!("chain node dyadic points: worst {worst:e} of the diagonal");
    }

    /// Measurements for docs/tessellation.md ("Not done"): the chain's smooth corner X_L,
    /// the E-anchors, the F-face's flatness, and the surface along rays into the
    /// F-corner of the node parameter.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_node_measurements() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        let mut star = root.clone();
        for l in 1..=20 {
            let f = &star[2];
            let c = centroid(&f.p);
            let newell: DVec3 = (0..f.p.len())
                .map(|k| (f.p[k] - c).cross(f.p[(k + 1) % f.p.len()] - c))
                .sum();
            let nrm = newell.normalize();
            let flat =
                f.p.iter()
                    .map(|p| (*p - c).dot(nrm).abs())
                    .fold(0.0, f64::max);
            eprintln!(
                "L {l:2}: X {:?} E_lead {:?} E_trail {:?} flat {flat:.2e} V-anchor {:?}",
                f.p[0],
                feature_anchor(&star[1]).unwrap(),
                feature_anchor(&star[3]).unwrap(),
                feature_anchor(&star[0]).unwrap()
            );
            star = feature_child(&star, 2).unwrap();
        }
        // The V-face of X_L: its size (largest distance of a corner from its centroid).
        let mut star = root.clone();
        for l in 1..=16 {
            let v = &star[0];
            let c = centroid(&v.p);
            let size = v.p.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
            let e = &star[1];
            let ce = centroid(&e.p);
            let e_size = e.p.iter().map(|p| p.distance(ce)).fold(0.0, f64::max);
            eprintln!("L {l:2}: V-face size {size:.4e}, E_lead size {e_size:.4e}");
            star = feature_child(&star, 2).unwrap();
        }
        // At level 17: the plane of the F-face; every face of the node against it, and
        // the node's patch over its outer annulus (children 0, 1, 3) against it and
        // against the polyline m0–X–m3.
        let f = &star[2];
        let c = centroid(&f.p);
        let nrm = newell_normal(&f.p, c).normalize();
        for (k, g) in star.iter().enumerate() {
            let off =
                g.p.iter()
                    .map(|p| (*p - c).dot(nrm).abs())
                    .fold(0.0, f64::max);
            eprintln!(
                "L 17 face {k}: {} corners, off the F-plane {off:.3e}: {:?}",
                g.p.len(),
                if g.p.len() < 6 { g.p.clone() } else { vec![] }
            );
        }
        let x = f.p[0];
        let (m0, m3) = (f.p[f.p.len() - 1], f.p[1]);
        eprintln!("X {x:?} m0 {m0:?} m3 {m3:?}");
        let seg = |p: DVec3, a: DVec3, b: DVec3| {
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            p.distance(a + (b - a) * t)
        };
        let (mut lo, mut hi, mut plane) = (f64::INFINITY, 0.0f64, 0.0f64);
        for i in 0..=20 {
            for j in 0..=20 {
                let st = DVec2::new(i as f64, j as f64) / 20.0;
                if st.min_element() >= 0.5 {
                    continue;
                }
                let (p, ..) = {
                    let (k, child_st, _) = pick_quadrant(st);
                    let child = feature_child(&star, k).unwrap();
                    eval_feature(&child, child_st, 8).unwrap()
                };
                let d = seg(p, m0, x).min(seg(p, x, m3));
                lo = lo.min(d);
                hi = hi.max(d);
                plane = plane.max((p - c).dot(nrm).abs());
            }
        }
        eprintln!(
            "annulus at L 17: distance to m0-X-m3 {lo:.3e}..{hi:.3e}, off the F-plane {plane:.3e}"
        );
        // Along the diagonal at two fractions of each level: do the limits agree?
        for rho in [0.55f64, 0.7, 0.85, 1.0] {
            let mut p = DVec3::ZERO;
            for m in 1..=18 {
                p = eval_chain(&root, DVec2::ONE - DVec2::ONE * (rho * 0.5f64.powi(m)), 22)
                    .unwrap();
            }
            eprintln!("diagonal at rho {rho}: {p:?}");
        }
        // Along rays into the F-corner over one level's phase (chart distance
        // r·2⁻¹² for r in [½, 1)), at two depths: the spread of the points (the
        // oscillation), and how far one level deeper moves them.
        for theta in [0.1f64, 0.25, 0.5, 0.75, 0.9] {
            let dir = DVec2::from_angle(theta * std::f64::consts::FRAC_PI_2);
            let at = |r: f64| eval_chain(&root, DVec2::ONE - dir * r, 22).unwrap();
            let pts: Vec<DVec3> = (0..32)
                .map(|k| at((0.5 + k as f64 / 64.0) * 2f64.powi(-12)))
                .collect();
            let deeper: Vec<DVec3> = (0..32)
                .map(|k| at((0.5 + k as f64 / 64.0) * 2f64.powi(-13)))
                .collect();
            let spread = pts
                .iter()
                .flat_map(|a| pts.iter().map(move |b| a.distance(*b)))
                .fold(0.0, f64::max);
            let moved = pts
                .iter()
                .zip(&deeper)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
            eprintln!("ray theta {theta}: spread over a level {spread:.3e}, one level deeper moves {moved:.3e}");
        }
        for theta in [0.0f64, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0] {
            let dir = DVec2::from_angle(theta * std::f64::consts::FRAC_PI_2);
            let mut prev = DVec3::ZERO;
            for m in 1..=16 {
                let r = 0.7 * 0.5f64.powi(m);
                let p = eval_chain(&root, DVec2::ONE - dir * r, 20).unwrap();
                eprintln!(
                    "theta {theta} r {r:.3e}: {p:?} moved {:.3e}",
                    p.distance(prev)
                );
                prev = p;
            }
        }
    }

    /// Measurement for docs/tessellation.md ("Not done"): grid_tris_edge_only's corner
    /// triangle 6. Its F-face is a sharp chain closed by one smooth edge; the face across
    /// that edge, per level: its corners along the edge (0 and 1 at the edge's ends) and
    /// across it, and its centroid.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_triangle_measurements() {
        let s = surface("grid_tris_edge_only");
        for (l, (level, positions, f)) in f_face_chain(&s, 6, 9).iter().enumerate() {
            let t = &level.topo;
            let h = t
                .face_half_edges(*f)
                .find(|&h| level.edge_sharpness[t.half_edge(h).edge as usize] == 0.0)
                .unwrap();
            let (a, b) = (
                positions[t.half_edge(h).origin as usize],
                positions[t.half_edge(t.next(h)).origin as usize],
            );
            let across = t.half_edge(h).face;
            let twin = t.half_edge(h).twin;
            let g = t.half_edge(twin).face as usize;
            assert_ne!(g as u32, across);
            let corners: Vec<DVec3> = t.face(g).iter().map(|&v| positions[v as usize]).collect();
            let along: Vec<String> = corners
                .iter()
                .map(|p| {
                    let u = (*p - a).dot(b - a) / (b - a).length_squared();
                    let off = (*p - a - (b - a) * u).length();
                    format!("({u:.5}, {off:.2e})")
                })
                .collect();
            let c = centroid(&corners);
            let u = (c - a).dot(b - a) / (b - a).length_squared();
            eprintln!(
                "L {}: F-face {} corners, smooth edge {a:?}-{b:?}; across: {} corners {} centroid at {u:.5}",
                l + 1,
                t.face_size(*f),
                corners.len(),
                along.join(" ")
            );
        }
    }

    /// Measurement for docs/tessellation.md ("Not done"): do the node's deeper rings stay
    /// inside the region bounded by the boundary span and the outer sides of the node's
    /// F-ward descendant at depth `l0` (the square of node distance 2^(1−l0) from the
    /// F-corner)? In the F-face's plane, for l0 = 6..14: the points of deeper rings
    /// outside that region, and how far.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_node_deeper_rings_against_a_descendant() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        for l0 in [6, 8, 10, 12, 14] {
            let delta = 2f64.powi(1 - l0);
            // The F-face plane at depth 16 and a basis in it.
            let mut star = root.clone();
            for _ in 0..16 {
                star = feature_child(&star, 2).unwrap();
            }
            let f = &star[2];
            let c = centroid(&f.p);
            let nrm = newell_normal(&f.p, c).normalize();
            let e1 = (f.p[1] - c).reject_from(nrm).normalize();
            let e2 = nrm.cross(e1);
            let flat = |p: DVec3| DVec2::new((p - c).dot(e1), (p - c).dot(e2));
            // The region's boundary: node side t = 1 − δ from s = 1 to 1 − δ, then s = 1 − δ
            // from t = 1 − δ to 1 (the two outer sides, through the descendant's V-corner),
            // then the boundary span back (the cage's boundary polygon at c0, as a Bézier).
            let mut poly = Vec::new();
            let k = 400;
            for i in 0..=k {
                let tau = delta * i as f64 / k as f64;
                poly.push(flat(
                    eval_chain(&root, DVec2::new(1.0 - tau, 1.0 - delta), 24).unwrap(),
                ));
            }
            for i in 1..=k {
                let tau = delta * i as f64 / k as f64;
                poly.push(flat(
                    eval_chain(&root, DVec2::new(1.0 - delta, 1.0 - delta + tau), 24).unwrap(),
                ));
            }
            let q = s.base_positions();
            let (m0, c0, m3) = ((q[0] + q[1]) * 0.5, q[0], (q[0] + q[5]) * 0.5);
            // The span from the end near the second side's last point back to the first.
            let (first, last) = (poly[0], poly[poly.len() - 1]);
            let ends = [flat(m0), flat(m3)];
            let span: Vec<DVec2> = (0..=k)
                .map(|i| {
                    let t = i as f64 / k as f64;
                    flat(m0 * ((1.0 - t) * (1.0 - t)) + c0 * (2.0 * t * (1.0 - t)) + m3 * (t * t))
                })
                .collect();
            let span: Vec<DVec2> = if (span[0] - last).length() < (span[k] - last).length() {
                span
            } else {
                span.into_iter().rev().collect()
            };
            eprintln!(
                "ends {ends:?}, sides from {first:?} to {last:?}, span from {:?}",
                span[0]
            );
            poly.extend(span);
            let inside = |x: DVec2| {
                let mut wind = false;
                for i in 0..poly.len() {
                    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                    if (a.y > x.y) != (b.y > x.y)
                        && x.x < a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y)
                    {
                        wind = !wind;
                    }
                }
                wind
            };
            let dist = |x: DVec2| {
                (0..poly.len())
                    .map(|i| {
                        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                        let t = ((x - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                        x.distance(a + (b - a) * t)
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let (mut outside, mut worst, mut count) = (0, 0.0f64, 0);
            let mut worst_at = (DVec2::ZERO, DVec2::ZERO);
            for ring in 1..=4 {
                for phase in 0..8 {
                    let d = delta * 0.5f64.powi(ring) * (1.0 + phase as f64 / 8.0);
                    for i in 0..=40 {
                        let tau = d * i as f64 / 40.0;
                        for st in [
                            DVec2::new(1.0 - tau, 1.0 - d),
                            DVec2::new(1.0 - d, 1.0 - tau),
                        ] {
                            let x = flat(eval_chain(&root, st, 24).unwrap());
                            count += 1;
                            if !inside(x) {
                                outside += 1;
                                if dist(x) > worst {
                                    worst = dist(x);
                                    worst_at = (st, x);
                                }
                            }
                        }
                    }
                }
            }
            eprintln!(
                "deeper rings below depth {l0}: {outside} of {count} points outside, up to {worst:.3e} (node {:?}, plane {:?})",
                worst_at.0, worst_at.1
            );
        }
    }

    /// Measurement for docs/tessellation.md ("Not done"): grid_tris_edge_only's corner
    /// triangle 6, whose other two corners are crease points with sectors of three faces,
    /// face a the F-face (a sharp chain). Refined towards that F-face, the sector's
    /// m-nodes per level: the size of each face of the node's star, and its anchors.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_sector_measurements() {
        let s = surface("grid_tris_edge_only");
        let face = 6;
        let charts = FaceLevelOne::new(&s, face);
        let base = s.base_level();
        let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
        for h0 in base.topo.face_half_edges(face) {
            let Some(c) = crease_child(one, base, h0) else {
                continue;
            };
            let (f_face, h) = charts.f_face_at(c).unwrap();
            let ring = crease_sector_ring(t1, l1, f_face, h).unwrap();
            let faces: Vec<FeatureFace> = ring.iter().map(|&g| charts.face_at(g, c).0).collect();
            let chain_at = faces
                .iter()
                .position(|f| f.sharp.iter().filter(|&&x| x).count() >= 3)
                .unwrap();
            eprintln!("corner {h0}: the F-face is face {chain_at} of the sector [a, m, b]");
            let mut sector = CreaseSector {
                faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
                tri: [DVec2::ZERO, DVec2::X, DVec2::Y],
            };
            for l in 2..=16 {
                let (node, at_a, at_b) = sector.children().unwrap();
                let size = |f: &FeatureFace| {
                    let c = centroid(&f.p);
                    f.p.iter().map(|p| p.distance(c)).fold(0.0, f64::max)
                };
                let sizes: Vec<String> = node
                    .star
                    .iter()
                    .map(|f| format!("{:.4e}", size(f)))
                    .collect();
                let anchors: Vec<String> = node
                    .star
                    .iter()
                    .map(|f| {
                        feature_anchor(f).map_or("-".to_string(), |a| {
                            format!("{:.5} {:.5} {:.5}", a.x, a.y, a.z)
                        })
                    })
                    .collect();
                eprintln!("  L {l}: node face sizes {sizes:?}, anchors {anchors:?}");
                sector = if chain_at == 0 { at_a } else { at_b };
            }
        }
    }
}

#[cfg(test)]
mod chain_corner_tests {
    use super::*;
    use crate::subdiv::Scheme;

    fn surface(name: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin)
    }

    fn chain_of(s: &SubdivSurface, face: usize, levels: usize) -> ChainCorner {
        let charts = FaceLevelOne::new(s, face);
        chain_corner(s, face, &charts, levels).unwrap()
    }

    /// The plane the chain's F-faces converge to: the Newell plane of N_24's F-face
    /// (point, unit normal), and N_L's largest distance from it for each L.
    fn limit_plane(chain: &ChainCorner, levels: usize) -> ((DVec3, DVec3), Vec<f64>) {
        let mut stars = vec![chain.node.star.clone()];
        for _ in 1..levels {
            let next = feature_child(stars.last().unwrap(), 2).unwrap();
            stars.push(next);
        }
        let f = &stars.last().unwrap()[2];
        let c = centroid(&f.p);
        let n = newell_normal(&f.p, c).normalize();
        let off = stars
            .iter()
            .map(|star| {
                star.iter()
                    .flat_map(|g| g.p.iter())
                    .map(|p| (*p - c).dot(n).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        ((c, n), off)
    }

    /// The corner faces of grid_wavy_edge_only, whose corner vertex is a boundary vertex of
    /// one face.
    const CORNER_FACES: [usize; 4] = [0, 3, 12, 15];

    /// The chart point of node offset σ' (max(σ') ≥ δ): the inverse of the ring map.
    fn chart_of(chain: &ChainCorner, sp: DVec2) -> DVec2 {
        let rho = sp.max_element();
        let r = 0.5 + (rho - chain.delta) / (2.0 * (1.0 - chain.delta));
        chain.node.at(DVec2::ONE - sp * (r / rho))
    }

    /// The limit points level `level` knows exactly (the cage has no corner vertex):
    /// centroids of faces without sharp edges, with their cos/sin-mask normals, and
    /// midpoints of sharp edges (normal `None`).
    fn known_points(s: &SubdivSurface, level: usize) -> Vec<(DVec3, Option<DVec3>)> {
        let (refined, positions) = s.refine(level);
        let t = &refined.topo;
        let sharp = |e: u32| refined.edge_sharpness[e as usize] > 0.0;
        let mut known = Vec::new();
        for f in 0..t.face_count() {
            if !t.face_edges(f).any(sharp) {
                let p: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                let (c, n) = face_limit(&p);
                known.push((c, Some(n)));
            }
        }
        for e in (0..t.edge_count() as u32).filter(|&e| sharp(e)) {
            let [a, b] = t.edge_vertices(e);
            known.push(((positions[a as usize] + positions[b as usize]) * 0.5, None));
        }
        known
    }

    /// At the parameters the chart gives them, the limit points levels 2..5 know exactly
    /// are evaluated points of the corner faces: the chain node's dyadic points (node
    /// parameters i/2^(L−1), all in the L-shaped part, through the inverse ring map) and,
    /// on the flat part's boundary, the level-L knots of the boundary spline between c₀'s
    /// knot and the edge midpoints (t = k/2^L at τ = t/(2·t_anchor)); at centroids the
    /// normal is the face's cos/sin-mask normal.
    #[test]
    fn chain_corner_known_limit_points_at_their_parameters() {
        let s = surface("grid_wavy_edge_only");
        let diag = 4.0 * 2f64.sqrt();
        let (mut worst, mut worst_angle, mut checked) = (0.0f64, 0.0f64, 0);
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            for level in 2..=5 {
                let known = known_points(&s, level);
                let mut check = |x: DVec2| {
                    let (p, du, dv, normal) = feature_sample(&s, face, None, x).unwrap();
                    let (q, n) = known
                        .iter()
                        .min_by(|a, b| a.0.distance(p).total_cmp(&b.0.distance(p)))
                        .unwrap();
                    let d = q.distance(p) / diag;
                    assert!(d < 1e-10, "face {face} level {level} at {x:?}: {d:e}");
                    worst = worst.max(d);
                    if let Some(n) = n {
                        let e = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                        let a = e.angle_between(*n);
                        assert!(a < 1e-6, "face {face} level {level} at {x:?}: {a:e} rad");
                        worst_angle = worst_angle.max(a);
                    }
                    checked += 1;
                };
                let steps = 1 << (level - 1);
                for i in 0..=steps {
                    for j in 0..=steps {
                        let sp = DVec2::new(i as f64, j as f64) / steps as f64;
                        if sp.max_element() > 0.0 {
                            check(chart_of(&chain, sp));
                        }
                    }
                }
                for k in 0..=(1 << (level - 1)) {
                    let tau = k as f64 / (1 << level) as f64 / (2.0 * chain.t_anchor);
                    for sigma in [DVec2::new(0.0, tau), DVec2::new(tau, 0.0)] {
                        check(chain.node.at(DVec2::ONE - sigma));
                    }
                }
            }
        }
        eprintln!(
            "chain corners: {checked} known limit points at their parameters, worst {worst:e} \
             of the diagonal, normals {worst_angle:e} rad"
        );
        assert!(checked > 1000);
    }

    /// The flat part lies in the limit plane of the chain's F-faces (their Newell plane at
    /// L = 24) to N_{L₀}'s distance from it (the planarity the convention states), with
    /// its normal (du × dv) on the plane's side at every point of a 64² grid, and that
    /// grid's cells are positively oriented in the plane (the radial map is one to one).
    #[test]
    fn chain_corner_flat_part_is_flat_to_the_planarity_of_its_node() {
        let s = surface("grid_wavy_edge_only");
        let diag = 4.0 * 2f64.sqrt();
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            let ((c, n), off) = limit_plane(&chain, 24);
            let stated = off[CHAIN_LEVELS - 1];
            let steps = 64;
            let at = |i: usize, j: usize| {
                let sigma =
                    DVec2::new(i as f64 + 0.13, j as f64 + 0.29) / (2.0 * steps as f64 + 1.0);
                chain.flat(sigma).unwrap()
            };
            let (mut worst, mut smallest) = (0.0f64, f64::INFINITY);
            for i in 0..=steps {
                for j in 0..=steps {
                    let (p, dx, dy) = at(i, j);
                    worst = worst.max((p - c).dot(n).abs());
                    smallest = smallest.min(dx.cross(dy).normalize().dot(n));
                }
            }
            let mut turned = 0;
            for i in 0..steps {
                for j in 0..steps {
                    let [a, b, cc, d] =
                        [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)].map(|x| x.0);
                    let area = |p: DVec3, q: DVec3, r: DVec3| (q - p).cross(r - p).dot(n);
                    let split_ac = area(a, b, cc) > 0.0 && area(a, cc, d) > 0.0;
                    let split_bd = area(a, b, d) > 0.0 && area(b, cc, d) > 0.0;
                    turned += usize::from(!split_ac && !split_bd);
                }
            }
            eprintln!(
                "face {face}: flat part {worst:.3e} from the limit plane ({:.3e} of the \
                 diagonal; N_L0 {stated:.3e}), normals at least {smallest:.9} along the \
                 plane's, {turned} turned cells",
                worst / diag
            );
            assert!(worst <= stated, "face {face}: {worst:e} against {stated:e}");
            assert!(stated / diag < 1e-8, "face {face}: {stated:e}");
            assert!(smallest > 0.999, "face {face}: {smallest}");
            assert_eq!(turned, 0, "face {face}");
        }
    }

    /// Across the chart split r = ½ the two maps meet: the flat part's boundary there is
    /// the chain node at σ' = 2δ·σ (positions to 1e-12), and the one-sided tangent planes
    /// (1e-9 of the chart inside and outside) agree, with one orientation.
    #[test]
    fn chain_corner_normals_are_continuous_across_the_split() {
        let s = surface("grid_wavy_edge_only");
        let (mut worst, mut worst_angle) = (0.0f64, 0.0f64);
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            for k in 0..=64 {
                let tau = k as f64 / 128.0;
                for sigma in [DVec2::new(0.5, tau), DVec2::new(tau, 0.5)] {
                    let flat = chain.flat(sigma).unwrap().0;
                    let ring = chain.ring(sigma * (2.0 * chain.delta)).unwrap().0;
                    worst = worst.max(flat.distance(ring));
                    let (_, ai, bi, _) = chain.at(sigma * (1.0 - 1e-9)).unwrap();
                    let (_, ao, bo, _) = chain.at(sigma * (1.0 + 1e-9)).unwrap();
                    let a = ai.cross(bi).angle_between(ao.cross(bo));

                    worst_angle = worst_angle.max(a);
                }
            }
        }
        eprintln!("chart split: maps {worst:e} apart, one-sided normals {worst_angle:e} rad");
        assert!(worst < 1e-12, "{worst:e}");
        assert!(worst_angle < 1e-4, "{worst_angle:e} rad");
    }

    /// ∂u, ∂v of the corner faces are the central differences (h = 1e-6, double
    /// precision) to 1e-6 of |∂|, on a grid over the chart off the split and the kinks
    /// (the diagonal of the L-shaped part, the quadrant's diagonals) and outside the band
    /// of the turned-over rings (max(u, v) within 2^-8 of the split).
    #[test]
    fn chain_corner_derivatives_are_the_finite_differences() {
        let s = surface("grid_wavy_edge_only");
        let h = 1e-6;
        let (mut worst, mut checked) = (0.0f64, 0);
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            for i in 0..24 {
                for j in 0..24 {
                    let x = DVec2::new(i as f64 + 0.37, j as f64 + 0.61) / 24.0;
                    let st = chain.node.locate(x).unwrap();
                    let sigma = DVec2::ONE - st;
                    let r = sigma.max_element();
                    let d = sigma - DVec2::splat(0.25);
                    let kink = if r < 0.5 {
                        (d.x.abs() - d.y.abs()).abs() < 1e-3 || r > 0.5 - 1e-3
                    } else {
                        (sigma.x - sigma.y).abs() < 1e-3 || r < 0.5 + 0.5f64.powi(8)
                    };
                    if kink {
                        continue;
                    }
                    let (_, du, dv, _) = feature_sample(&s, face, None, x).unwrap();
                    let p = |y: DVec2| feature_sample(&s, face, None, y).unwrap().0;
                    let fu = (p(x + DVec2::X * h) - p(x - DVec2::X * h)) / (2.0 * h);
                    let fv = (p(x + DVec2::Y * h) - p(x - DVec2::Y * h)) / (2.0 * h);
                    let e = (fu - du).length() / du.length() + (fv - dv).length() / dv.length();
                    worst = worst.max(e);
                    checked += 1;
                }
            }
        }
        eprintln!(
            "chain corners: {checked} points, derivatives {worst:e} of |∂| from the differences"
        );
        assert!(checked > 1500);
        assert!(worst < 1e-6, "{worst:e}");
    }

    /// Measurements for the choice of L₀ (docs/tessellation.md, "One-face sectors next
    /// to other features"): per L₀ the build time, N_{L₀}'s distance from the limit
    /// plane, the flat part's (33² grid) and the rings' orientation against that plane.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_corner_levels_measurements() {
        let s = surface("grid_wavy_edge_only");
        let diag = 4.0 * 2f64.sqrt();
        let deep = chain_of(&s, 0, 17);
        let ((c, n), off) = limit_plane(&deep, 24);
        for (l, o) in off.iter().enumerate() {
            eprintln!(
                "N_{}: {o:.3e} from the limit plane ({:.3e} of the diagonal)",
                l + 1,
                o / diag
            );
        }
        for levels in 2..13 {
            let charts = FaceLevelOne::new(&s, 0);
            assert!(chain_corner(&s, 0, &charts, levels).is_none(), "{levels}");
        }
        for levels in [13, 14, 15, 17, 20] {
            let started = std::time::Instant::now();
            let chain = chain_of(&s, 0, levels);
            let built = started.elapsed();
            let mut flat_off = 0.0f64;
            let mut flat_turned = 0;
            for i in 0..=32 {
                for j in 0..=32 {
                    let sigma = DVec2::new(i as f64, j as f64) / 64.0 * 0.999;
                    let (p, dx, dy) = chain.flat(sigma).unwrap();
                    flat_off = flat_off.max((p - c).dot(n).abs());
                    if dx.cross(dy).dot(n) <= 0.0 {
                        flat_turned += 1;
                    }
                }
            }
            eprintln!(
                "L0 {levels}: built in {built:?}; flat part {flat_off:.3e} from the limit plane \
                 ({:.3e} of the diagonal), {flat_turned} of 1089 samples turned",
                flat_off / diag
            );
        }
        // The rings' orientation against the plane: per ring l, the smallest n·normal over
        // samples of the ring (negative: that ring's sheet is turned over there).
        let chain = chain_of(&s, 0, 20);
        for l in 1..20 {
            let mut plane = 0.0f64;
            let mut lowest = f64::INFINITY;
            let mut below = 0;
            let mut count = 0;
            for a in 0..16 {
                for b in 0..=32 {
                    let rho = 0.5f64.powi(l) * (1.0 + a as f64 / 16.0);
                    let tau = rho * b as f64 / 32.0;
                    for sp in [DVec2::new(rho, tau), DVec2::new(tau, rho)] {
                        let (p, dx, dy, _) = chain.ring(sp).unwrap();
                        plane = plane.max((p - c).dot(n).abs());
                        // σ' is the node offset: d/dσ' turns the orientation of (s, t) twice.
                        let d = dx.cross(dy).normalize().dot(n);
                        lowest = lowest.min(d);
                        below += usize::from(d < 0.0);
                        count += 1;
                    }
                }
            }
            eprintln!(
                "ring {l}: n·normal ≥ {lowest:.4}, {below} of {count} samples below 0; \
                 {plane:.3e} from the limit plane"
            );
        }
    }
}

#[cfg(test)]
mod chain_triangle_tests {
    use super::*;
    use crate::subdiv::Scheme;

    /// Feasibility of the quad's convention on grid_tris_edge_only's corner triangles
    /// (docs/tessellation.md, "Not done"): with the F-face's parameter at the one-face
    /// sector's chart vertex c₀, the two crease sectors at the triangle's other corners
    /// tile its chart, and along the descent towards the F-face (the sector side holding
    /// it) every level's m-node is an ordinary feature node and its other child sector is
    /// supported, while the chart triangle of the descent shrinks onto c₀ by ½ per level.
    #[test]
    fn chain_triangle_sectors_tile_the_chart_and_descend_onto_the_sector_corner() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let base = s.base_level();
        for face in [6, 25] {
            let charts = FaceLevelOne::new(&s, face);
            let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
            let halves: Vec<u32> = base.topo.face_half_edges(face).collect();
            let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
            let i0 = (0..3)
                .find(|&i| {
                    let h = halves[i];
                    sharp(base.topo.half_edge(h).edge)
                        && sharp(base.topo.half_edge(base.topo.prev(h)).edge)
                })
                .unwrap();
            let c0 = chart_vertex(3, i0);
            let mut area = 0.0;
            let mut sectors = Vec::new();
            for &h0 in &halves {
                let Some(c) = crease_child(one, base, h0) else {
                    continue;
                };
                let (f_face, h) = charts.f_face_at(c).unwrap();
                let ring = crease_sector_ring(t1, l1, f_face, h).unwrap();
                let mut faces = Vec::new();
                let mut tri = [DVec2::ZERO; 3];
                let mut chain_at = None;
                for (k, g) in ring.into_iter().enumerate() {
                    let (ff, param) = charts.face_at(g, c);
                    if param.is_none() {
                        chain_at = Some(k);
                    }
                    tri[k] = param.unwrap_or(c0);
                    faces.push(ff);
                }
                let sector = CreaseSector {
                    faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
                    tri,
                };
                area += sector.area();
                sectors.push((sector, chain_at.unwrap()));
            }
            let chart_area = 1.5 * (2.0 * std::f64::consts::PI / 3.0).sin();
            eprintln!(
                "face {face}: {} sectors, area {area} of {chart_area}",
                sectors.len()
            );
            assert_eq!(sectors.len(), 2);
            assert!((area - chart_area).abs() < 1e-12);
            let cover = FeatureCover {
                sectors: sectors.iter().map(|(s, _)| s.clone()).collect(),
                ..FeatureCover::default()
            };
            assert!(cover.tiles_chart_grid(3, 47), "face {face}");
            for (mut sector, chain_at) in sectors {
                for level in 1..=16 {
                    let (node, at_a, at_b) = sector.children().unwrap();
                    assert!(
                        feature_star_supported(&node.star),
                        "face {face} level {level}"
                    );
                    let (down, other) = if chain_at == 0 {
                        (at_a, at_b)
                    } else {
                        (at_b, at_a)
                    };
                    assert!(other.supported(2), "face {face} level {level}");
                    let size = down.tri.iter().map(|p| p.distance(c0)).fold(0.0, f64::max);
                    assert!(
                        (size - 0.5f64.powi(level) * 3f64.sqrt()).abs() < 1e-9,
                        "face {face} level {level}: {size}"
                    );
                    sector = down;
                }
            }
        }
    }
    fn chain_of(s: &SubdivSurface, face: usize) -> ChainTriangle {
        let charts = FaceLevelOne::new(s, face);
        chain_triangle(s, face, &charts, CHAIN_LEVELS).unwrap()
    }

    /// The chart point of sector point y (r(y) ≥ δ): the inverse of the ring map.
    fn chart_of(chain: &ChainTriangle, y: DVec2) -> DVec2 {
        let rho = chain.r(y);
        let r = 0.5 + (rho - chain.delta) / (2.0 * (1.0 - chain.delta));
        chain.c0 + (y - chain.c0) * (r / rho)
    }

    fn sample_at(s: &SubdivSurface, face: usize, x: DVec2) -> (DVec3, DVec3, DVec3, Option<DVec3>) {
        let cover = feature_cover_memo(s, face).as_ref().unwrap();
        cover_sample(cover, x, DMat2::IDENTITY).unwrap()
    }

    /// The plane the descent's F-faces converge to (the Newell plane of the depth-24
    /// F-face) and the depth-(L₀ − 1) sector's distance from it (its faces' corners: the
    /// flat part's inner side is that sector's m-node's side).
    fn limit_plane(chain: &ChainTriangle) -> ((DVec3, DVec3), f64) {
        let (root, _) = &chain.halves[0];
        let chain_at = (0..3)
            .find(|&k| feature_anchor(&root.faces[k]).is_none())
            .unwrap();
        let mut sector = root.clone();
        let mut at_l0 = None;
        for level in 1..24 {
            if level == CHAIN_LEVELS - 1 {
                at_l0 = Some(sector.clone());
            }
            let (_, a, b) = sector.children().unwrap();
            sector = if chain_at == 0 { a } else { b };
        }
        let f = &sector.faces[chain_at];
        let c = centroid(&f.p);
        let n = newell_normal(&f.p, c).normalize();
        let off = at_l0
            .unwrap()
            .faces
            .iter()
            .flat_map(|g| g.p.iter())
            .map(|p| (*p - c).dot(n).abs())
            .fold(0.0, f64::max);
        ((c, n), off)
    }

    /// At the parameters the chart gives them (through the inverse ring map), the corners
    /// of the m-nodes of the descents' first five levels are their faces' anchors, limit
    /// points the refinement knows exactly (centroids, with their cos/sin-mask normals, or
    /// sharp-edge midpoints); on the flat part's boundary the boundary spline's level-L
    /// knots between c₀'s knot and the edge midpoints (L = 2..5) are evaluated points.
    #[test]
    fn chain_triangle_known_limit_points_at_their_parameters() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let diag = 4.0 * 2f64.sqrt();
        let (mut worst, mut worst_angle, mut checked) = (0.0f64, 0.0f64, 0);
        for face in [6, 25] {
            let chain = chain_of(&s, face);
            for (_, rings) in &chain.halves {
                for (node, _) in &rings[..5] {
                    for (k, q) in node.q.iter().enumerate() {
                        let (p, du, dv, normal) = sample_at(&s, face, chart_of(&chain, *q));
                        let f = &node.star[k];
                        let anchor = feature_anchor(f).unwrap();
                        let d = p.distance(anchor) / diag;
                        assert!(d < 1e-10, "face {face} at {q:?}: {d:e}");
                        worst = worst.max(d);
                        if !f.sharp.iter().any(|&x| x) && f.p.len() >= 3 {
                            let (_, n) = face_limit(&f.p);
                            let e = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                            let a = e.angle_between(n);
                            assert!(a < 1e-6, "face {face} at {q:?}: {a:e} rad");
                            worst_angle = worst_angle.max(a);
                        }
                        checked += 1;
                    }
                }
            }
            for level in 2..=5 {
                let (refined, positions) = s.refine(level);
                let t = &refined.topo;
                let known: Vec<DVec3> = (0..t.edge_count() as u32)
                    .filter(|&e| refined.edge_sharpness[e as usize] > 0.0)
                    .map(|e| {
                        let [a, b] = t.edge_vertices(e);
                        (positions[a as usize] + positions[b as usize]) * 0.5
                    })
                    .collect();
                for k in 0..=(1 << (level - 1)) {
                    let t_edge = k as f64 / (1 << level) as f64;
                    let side = t_edge / chain.t_anchor;
                    for x in [
                        chain.m[0] + (chain.m[1] - chain.m[0]) * side,
                        chain.m[0] + (chain.m[2] - chain.m[0]) * side,
                    ] {
                        let p = sample_at(&s, face, x).0;
                        let d = known
                            .iter()
                            .map(|q| q.distance(p))
                            .fold(f64::INFINITY, f64::min);
                        assert!(
                            d < 1e-12 * diag,
                            "face {face} level {level} at {x:?}: {d:e}"
                        );
                        worst = worst.max(d / diag);
                        checked += 1;
                    }
                }
            }
        }
        eprintln!(
            "chain triangles: {checked} known limit points at their parameters, worst {worst:e} \
             of the diagonal, normals {worst_angle:e} rad"
        );
        assert!(checked > 100);
    }

    /// The flat part (a barycentric grid over its sub-triangle) lies in the limit plane of
    /// the descent's F-faces to the depth-L₀ sector's distance from it, with its normal on
    /// the plane's side, and the grid's cells are positively oriented (one to one). Across
    /// the split r = ½ the flat part's boundary is the sectors at c₀ + (x − c₀)·2δ, and the
    /// one-sided tangent planes (1e-9 of the chart either side) agree.
    #[test]
    fn chain_triangle_flat_part_and_split() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let diag = 4.0 * 2f64.sqrt();
        for face in [6, 25] {
            let chain = chain_of(&s, face);
            let ((c, n), stated) = limit_plane(&chain);
            let steps = 64;
            let at = |i: usize, j: usize| {
                let (a, b) = (
                    (i as f64 + 0.13) / (steps as f64 + 1.0),
                    (j as f64 + 0.29) / (steps as f64 + 1.0),
                );
                let x = chain.m[0]
                    + (chain.m[1] - chain.m[0]) * a
                    + (chain.m[2] - chain.m[0]) * (b * (1.0 - a));
                chain.flat(x).unwrap()
            };
            let (mut worst, mut smallest, mut turned) = (0.0f64, f64::INFINITY, 0);
            for i in 0..=steps {
                for j in 0..=steps {
                    let (p, dx, dy) = at(i, j);
                    worst = worst.max((p - c).dot(n).abs());
                    smallest = smallest.min(dx.cross(dy).normalize().dot(n));
                }
            }
            for i in 0..steps {
                for j in 0..steps {
                    let [a, b, cc, d] =
                        [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)].map(|x| x.0);
                    let area = |p: DVec3, q: DVec3, r: DVec3| (q - p).cross(r - p).dot(n);
                    let split_ac = area(a, b, cc) > 0.0 && area(a, cc, d) > 0.0;
                    let split_bd = area(a, b, d) > 0.0 && area(b, cc, d) > 0.0;
                    turned += usize::from(!split_ac && !split_bd);
                }
            }
            let (mut apart, mut angle) = (0.0f64, 0.0f64);
            for k in 0..=64 {
                let x = chain.m[1] + (chain.m[2] - chain.m[1]) * (k as f64 / 64.0);
                let flat = chain.flat(x).unwrap().0;
                let ring = chain
                    .ring(chain.c0 + (x - chain.c0) * (2.0 * chain.delta))
                    .unwrap()
                    .0;
                apart = apart.max(flat.distance(ring));
                let inside = chain.c0 + (x - chain.c0) * (1.0 - 1e-9);
                let outside = chain.c0 + (x - chain.c0) * (1.0 + 1e-9);
                let (_, ai, bi, _) = sample_at(&s, face, inside);
                let (_, ao, bo, _) = sample_at(&s, face, outside);
                angle = angle.max(ai.cross(bi).angle_between(ao.cross(bo)));
            }
            eprintln!(
                "face {face}: flat part {worst:.3e} from the limit plane ({:.3e} of the diagonal; \
                 depth-L0 sector {stated:.3e}), normals at least {smallest:.9} along the plane's, \
                 {turned} turned cells; split: {apart:e} apart, one-sided normals {angle:e} rad",
                worst / diag
            );
            assert!(worst <= stated, "face {face}: {worst:e} against {stated:e}");
            assert!(stated / diag < 1e-8, "face {face}: {stated:e}");
            assert!(smallest > 0.999, "face {face}: {smallest}");
            assert_eq!(turned, 0, "face {face}");
            assert!(apart < 1e-12, "face {face}: {apart:e}");
            assert!(angle < 1e-4, "face {face}: {angle:e} rad");
        }
    }

    /// ∂x, ∂y (chart) of the corner triangles are the central differences (h = 1e-6) to
    /// 1e-5 of |∂| on a grid over the chart, off the split, the kinks (the median from c₀,
    /// the flat part's lines to its centroid) and the band of the turned-over levels.
    #[test]
    fn chain_triangle_derivatives_are_the_finite_differences() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let h = 1e-6;
        let (mut worst, mut checked) = (0.0f64, 0);
        for face in [6, 25] {
            let chain = chain_of(&s, face);
            let g = (chain.m[0] + chain.m[1] + chain.m[2]) / 3.0;
            let c1 = chain.m[1] * 2.0 - chain.c0;
            let c2 = chain.m[2] * 2.0 - chain.c0;
            let median = (c1 + c2) * 0.5 - chain.c0;
            let off_line =
                |x: DVec2, a: DVec2, d: DVec2| (x - a).perp_dot(d.normalize()).abs() > 1e-3;
            for i in 0..30 {
                for j in 0..30 {
                    let (a, b) = ((i as f64 + 0.37) / 30.0, (j as f64 + 0.61) / 30.0);
                    let x = chain.c0 + (c1 - chain.c0) * a + (c2 - chain.c0) * (b * (1.0 - a));
                    let r = chain.r(x);
                    let ok = if r < 0.5 {
                        r < 0.5 - 1e-3 && (0..3).all(|k| off_line(x, g, chain.m[k] - g))
                    } else {
                        r > 0.5 + 0.5f64.powi(8) && off_line(x, chain.c0, median) && r < 1.0 - 1e-3
                    };
                    if !ok {
                        continue;
                    }
                    let (_, dx, dy, _) = sample_at(&s, face, x);
                    let p = |y: DVec2| sample_at(&s, face, y).0;
                    let fx = (p(x + DVec2::X * h) - p(x - DVec2::X * h)) / (2.0 * h);
                    let fy = (p(x + DVec2::Y * h) - p(x - DVec2::Y * h)) / (2.0 * h);
                    let e = (fx - dx).length() / dx.length() + (fy - dy).length() / dy.length();
                    worst = worst.max(e);
                    checked += 1;
                }
            }
        }
        eprintln!(
            "chain triangles: {checked} points, derivatives {worst:e} of |∂| from the differences"
        );
        assert!(checked > 300);
        // The floor of the differences: positions are smooth to about 1e-12 here (the
        // error grows to 7e-5 at h = 1e-7), and the bend next to the split is steep.
        assert!(worst < 1e-5, "{worst:e}");
    }
}

#[cfg(test)]
mod chain_triangle_measurements {
    use super::*;
    use crate::subdiv::Scheme;

    /// Measurements for docs/tessellation.md ("One-face sectors next to other features"):
    /// on grid_tris_edge_only's face 6, the descent's sectors' distance from the limit
    /// plane per level, the sign of the rings' normals against it, and the build time per
    /// L₀ (refused from 19 on).
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_triangle_levels_measurements() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let charts = FaceLevelOne::new(&s, 6);
        let chain = chain_triangle(&s, 6, &charts, 17).unwrap();
        let (root, _) = &chain.halves[0];
        let chain_at = (0..3)
            .find(|&k| feature_anchor(&root.faces[k]).is_none())
            .unwrap();
        let mut sector = root.clone();
        let mut offs = Vec::new();
        for _ in 1..24 {
            offs.push(
                sector
                    .faces
                    .iter()
                    .flat_map(|g| g.p.clone())
                    .collect::<Vec<_>>(),
            );
            let (_, a, b) = sector.children().unwrap();
            sector = if chain_at == 0 { a } else { b };
        }
        let f = &sector.faces[chain_at];
        let c = centroid(&f.p);
        let n = newell_normal(&f.p, c).normalize();
        for (l, pts) in offs.iter().enumerate() {
            let off = pts
                .iter()
                .map(|p| (*p - c).dot(n).abs())
                .fold(0.0, f64::max);
            eprintln!("sector {}: {off:.3e}", l + 1);
        }
        let c1 = chain.m[1] * 2.0 - chain.c0;
        let c2 = chain.m[2] * 2.0 - chain.c0;
        for l in 1..17 {
            let (mut below, mut count) = (0, 0);
            for a in 0..16 {
                for b in 0..=32 {
                    let rho = 0.5f64.powi(l) * (1.0 + a as f64 / 16.0);
                    let w = b as f64 / 32.0;
                    let y = chain.c0 + ((c1 - chain.c0) * (1.0 - w) + (c2 - chain.c0) * w) * rho;
                    let (_, dx, dy, _) = chain.ring(y).unwrap();
                    below += usize::from(dx.cross(dy).normalize().dot(n) < 0.0);
                    count += 1;
                }
            }
            eprintln!("ring {l}: {below} of {count} below 0");
        }
        for levels in [13, 15, 17, 18, 19, 20] {
            let t = std::time::Instant::now();
            let ok = chain_triangle(&s, 6, &charts, levels).is_some();
            eprintln!("L0 {levels}: {ok} built in {:?}", t.elapsed());
        }
    }
}

#[cfg(test)]
mod dart_tests {
    use super::*;
    use crate::subdiv::Scheme;

    /// The dart cages as `into_exact` gives them.
    fn dart_surfaces() -> Vec<(&'static str, SubdivSurface)> {
        ["cube_dart", "icosahedron_creases"]
            .into_iter()
            .map(|name| {
                let s = crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin);
                let exact = s.into_exact().unwrap_or_else(|_| panic!("{name}"));
                (name, exact)
            })
            .collect()
    }

    fn diagonal(s: &SubdivSurface) -> f64 {
        let p = &s.uniform_limit_mesh(2).positions;
        let lo = p.iter().fold(glam::Vec3::INFINITY, |a, q| a.min(*q));
        let hi = p.iter().fold(glam::Vec3::NEG_INFINITY, |a, q| a.max(*q));
        (hi - lo).length() as f64
    }

    /// The limit points level `level` of `s` knows exactly: centroids of faces without a
    /// sharp edge (with their cos/sin-mask normals), and the common limit of the two faces
    /// of its one sharp edge, from that pair refined 150 times more by `DartPair::child`.
    fn known_points(s: &SubdivSurface, level: usize) -> (Vec<(DVec3, DVec3)>, DVec3) {
        let (refined, positions) = s.refine(level);
        let t = &refined.topo;
        let sharp = |e: u32| refined.edge_sharpness[e as usize] > 0.0;
        let mut centroids = Vec::new();
        for f in 0..t.face_count() {
            if !t.face_edges(f).any(sharp) {
                let pts: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                centroids.push(face_limit(&pts));
            }
        }
        let e = (0..t.edge_count() as u32)
            .find(|&e| sharp(e))
            .expect("a sharp edge");
        let [h, h2] = t.edge_half_edges(e);
        let from = |h: u32, v: u32| -> Vec<DVec3> {
            let verts = t.face(t.half_edge(h).face as usize);
            let k = verts.iter().position(|&x| x == v).unwrap();
            (0..verts.len())
                .map(|i| positions[verts[(k + i) % verts.len()] as usize])
                .collect()
        };
        let d = t.half_edge(h).origin;
        let mut pair = DartPair {
            a: from(h, d),
            b: from(h2, d),
        };
        for _ in 0..150 {
            pair = pair.child();
        }
        (centroids, centroid(&pair.a))
    }

    /// Every region of the covers next to the darts (nodes whose F-face is a face of the
    /// dart edge, the halves of the dart ends' nodes, the other nodes of faces at darts),
    /// sampled at the dyadic points of its node parameter, i/2^m (m = 1..3): each is a
    /// limit point of level 2 + m (a centroid or the pair's limit) at the chart point the
    /// cover gives it, and at centroids the normal is the face's cos/sin-mask normal.
    #[test]
    fn dart_regions_dyadic_points_are_known_limit_points() {
        for (name, s) in dart_surfaces() {
            let diag = diagonal(&s);
            let n_faces = s.base_level().topo.face_count();
            let mut regions = (0, 0);
            for m in 1..=3usize {
                // Level-1 nodes at i/2^m stand for level-(1 + m) faces, the level-2 nodes
                // of valence-3 darts for level-(2 + m) ones; a centroid of level L is one
                // of level L + 1 (its F-face's).
                let (centroids, star_point) = known_points(&s, 2 + m);
                let (mut worst, mut worst_angle, mut count, mut at_star) = (0.0f64, 0.0f64, 0, 0);
                let mut first_star: Option<DVec3> = None;
                for f in 0..n_faces {
                    let Some(cover) = feature_cover_memo(&s, f).as_ref() else {
                        continue;
                    };
                    if m == 1 {
                        regions.0 += cover.pairs.len();
                        regions.1 += cover.darts.len();
                    }
                    let k = 1usize << m;
                    let mut charts = Vec::new();
                    for i in 0..=k {
                        for j in 0..=k {
                            let st = DVec2::new(i as f64, j as f64) / k as f64;
                            for p in &cover.pairs {
                                charts.push(p.node.at(st));
                            }
                            if !cover.darts.is_empty() {
                                for n in &cover.nodes {
                                    charts.push(n.at(st));
                                }
                            }
                            for d in &cover.darts {
                                let (alpha, beta) = if d.lead {
                                    (st.y, st.x - st.y)
                                } else {
                                    (st.x, st.y - st.x)
                                };
                                if beta < 0.0 {
                                    continue;
                                }
                                let t = &d.tri;
                                charts.push(t[0] + (t[1] - t[0]) * alpha + (t[2] - t[0]) * beta);
                            }
                        }
                    }
                    for x in charts {
                        let (p, du, dv, normal) =
                            cover_sample(cover, x, DMat2::IDENTITY).expect("a region");
                        count += 1;
                        let to_star = p.distance(star_point) / diag;
                        if to_star < 1e-12 {
                            // Every region gives the dart limit the same bits, with a
                            // finite normal.
                            assert_eq!(p, first_star.get_or_insert(p).to_owned(), "{name}");
                            let n = normal.unwrap_or_else(|| du.cross(dv).normalize());
                            assert!(n.is_finite() && du.is_finite() && dv.is_finite());
                            at_star += 1;
                            continue;
                        }
                        let (d, n) = centroids
                            .iter()
                            .map(|(c, n)| (c.distance(p), *n))
                            .min_by(|a, b| a.0.total_cmp(&b.0))
                            .unwrap();
                        worst = worst.max(d / diag);
                        let ours = normal.unwrap_or_else(|| du.cross(dv).normalize());
                        worst_angle = worst_angle.max(ours.cross(n).length().atan2(ours.dot(n)));
                    }
                }
                eprintln!(
                    "{name} level {}: {count} dyadic points ({at_star} at the dart limit), \
                     worst {worst:e} of the diagonal, normals {worst_angle:e} rad",
                    2 + m
                );
                assert!(at_star > 0 && count > 30, "{name}");
                assert!(worst < 1e-12, "{name} level {}: {worst:e}", 1 + m);
                assert!(
                    worst_angle < 1e-9,
                    "{name} level {}: {worst_angle:e}",
                    1 + m
                );
            }
            eprintln!(
                "{name}: {} pair nodes, {} dart halves",
                regions.0, regions.1
            );
            assert!(regions.0 > 0 && regions.1 >= 4, "{name}: {regions:?}");
        }
    }
    /// Inside a face next to darts, every region holding a point of another region's
    /// side (17 points per side) gives it the same position: the regions meet.
    #[test]
    fn dart_regions_meet_inside_their_faces() {
        for (name, s) in dart_surfaces() {
            let diag = diagonal(&s);
            let (mut worst, mut shared) = (0.0f64, 0);
            for f in 0..s.base_level().topo.face_count() {
                let Some(cover) = feature_cover_memo(&s, f).as_ref() else {
                    continue;
                };
                if cover.darts.is_empty() {
                    continue;
                }
                let mut sides: Vec<(DVec2, DVec2)> = Vec::new();
                for q in cover
                    .nodes
                    .iter()
                    .map(|n| n.q)
                    .chain(cover.pairs.iter().map(|p| p.node.q))
                {
                    sides.extend((0..4).map(|k| (q[k], q[(k + 1) % 4])));
                }
                for d in &cover.darts {
                    sides.extend((0..3).map(|k| (d.tri[k], d.tri[(k + 1) % 3])));
                }
                for (a, b) in sides {
                    for i in 0..=16 {
                        let x = a + (b - a) * (i as f64 / 16.0);
                        let mut found: Vec<DVec3> = Vec::new();
                        for n in &cover.nodes {
                            if let Some(st) = n.locate(x) {
                                found.push(eval_feature(&n.star, st, cover.depth).unwrap().0);
                            }
                        }
                        for p in &cover.pairs {
                            if let Some(st) = p.node.locate(x) {
                                found.push(eval_pair_star(&p.star, st).0);
                            }
                        }
                        for d in &cover.darts {
                            if let Some(st) = d.locate(x, 1e-9) {
                                found.push(match &d.star {
                                    HalfStar::Pair(star) => eval_pair_star(star, st).0,
                                    HalfStar::Plain(star) => eval_node(star, st, 2).0,
                                    HalfStar::Corner(star) => {
                                        eval_corner_pair_star(star, st).unwrap().0
                                    }
                                });
                            }
                        }
                        if found.len() > 1 {
                            shared += 1;
                        }
                        for p in &found {
                            worst = worst.max(p.distance(found[0]) / diag);
                        }
                    }
                }
            }
            eprintln!(
                "{name}: {shared} points on shared sides, regions {worst:e} of the diagonal apart"
            );
            assert!(shared > 100, "{name}");
            assert!(worst < 1e-12, "{name}: {worst:e}");
        }
    }
}

#[cfg(test)]
mod dart_measurements {
    use super::*;
    use crate::subdiv::Scheme;

    /// Normals at and towards the dart limit (run by hand: `--ignored --nocapture`).
    #[test]
    #[ignore]
    fn dart_limit_normals() {
        for name in ["cube_dart", "icosahedron_creases"] {
            let s = crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin)
                .into_exact()
                .unwrap_or_else(|_| panic!("{name}"));
            let mut normals = Vec::new();
            for f in 0..s.base_level().topo.face_count() {
                let Some(cover) = feature_cover_memo(&s, f).as_ref() else {
                    continue;
                };
                for p in &cover.pairs {
                    for k in [0, 4, 8, 12, 16, 20] {
                        let st = DVec2::ONE - DVec2::new(0.5, 0.25) * 0.5f64.powi(k);
                        let (pos, du, dv, n) =
                            eval_pair_star(&p.star, if k == 0 { DVec2::ONE } else { st });
                        let n = n.unwrap_or_else(|| du.cross(dv).normalize());
                        eprintln!(
                            "{name} face {f} pair node k {k}: {pos:?} n {n:?} |du| {:e} |dv| {:e}",
                            du.length(),
                            dv.length()
                        );
                        if k == 0 {
                            normals.push(n);
                        }
                    }
                }
                for d in &cover.darts {
                    let HalfStar::Pair(star) = &d.star else {
                        continue;
                    };
                    for k in [0, 4, 8, 12, 16, 20] {
                        let st = DVec2::ONE - DVec2::new(0.5, 0.25) * 0.5f64.powi(k);
                        let st = if d.lead { st } else { DVec2::new(st.y, st.x) };
                        let (pos, du, dv, n) =
                            eval_pair_star(star, if k == 0 { DVec2::ONE } else { st });
                        let n = n.unwrap_or_else(|| du.cross(dv).normalize());
                        eprintln!(
                            "{name} face {f} dart half k {k}: {pos:?} n {n:?} |du| {:e} |dv| {:e}",
                            du.length(),
                            dv.length()
                        );
                        if k == 0 {
                            normals.push(n);
                        }
                    }
                }
            }
            let spread = normals
                .iter()
                .flat_map(|a| {
                    normals
                        .iter()
                        .map(move |b| a.cross(*b).length().atan2(a.dot(*b)))
                })
                .fold(0.0, f64::max);
            eprintln!(
                "{name}: {} normals at the dart limit, spread {spread:e} rad",
                normals.len()
            );
        }
    }
}

/// A dart whose sharp edge ends at a corner vertex ([`CornerPair`]): fan_disk_crease over
/// its decayed cage, whose centre spoke runs from a dart to a boundary corner.
#[cfg(test)]
mod dart_corner_tests {
    use super::*;
    use crate::subdiv::Scheme;

    fn fan() -> SubdivSurface {
        crate::subdiv::surface::corpus_surface("fan_disk_crease", Scheme::DooSabin)
            .into_exact()
            .unwrap_or_else(|_| panic!("fan_disk_crease: no exact evaluation"))
    }

    fn diagonal(s: &SubdivSurface) -> f64 {
        let p = &s.uniform_limit_mesh(2).positions;
        let lo = p.iter().fold(glam::Vec3::INFINITY, |a, q| a.min(*q));
        let hi = p.iter().fold(glam::Vec3::NEG_INFINITY, |a, q| a.max(*q));
        (hi - lo).length() as f64
    }

    /// The limit points level `level` knows exactly: centroids of faces without sharp
    /// edges or corner vertices (with their cos/sin-mask normals), midpoints of sharp
    /// edges whose ends are no corner vertices (Chaikin keeps them), corner vertices.
    fn known_points(s: &SubdivSurface, level: usize) -> (Vec<DVec3>, Vec<(DVec3, DVec3)>) {
        let (refined, positions) = s.refine(level);
        let t = &refined.topo;
        let sharp = |e: u32| refined.edge_sharpness[e as usize] > 0.0;
        let corner = |v: u32| refined.rule[v as usize] == Rule::Corner;
        let mut points = Vec::new();
        let mut centroids = Vec::new();
        for f in 0..t.face_count() {
            if !t.face_edges(f).any(sharp) && !t.face(f).iter().any(|&v| corner(v)) {
                let pts: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                centroids.push(face_limit(&pts));
            }
        }
        for e in (0..t.edge_count() as u32).filter(|&e| sharp(e)) {
            let [a, b] = t.edge_vertices(e);
            if !corner(a) && !corner(b) {
                points.push((positions[a as usize] + positions[b as usize]) * 0.5);
            }
        }
        points.extend(
            (0..t.vertex_count() as u32)
                .filter(|&v| corner(v))
                .map(|v| positions[v as usize]),
        );
        points.extend(centroids.iter().map(|c| c.0));
        (points, centroids)
    }

    /// The decayed cage is exact, and the two faces of its sharp edge are covered each by
    /// one half of the dart end's node, the whole cage triangle (vertex, corner vertex,
    /// third vertex).
    #[test]
    fn dart_corner_halves_cover_the_faces_of_the_sharp_edge() {
        let s = fan();
        assert!(s.has_exact_evaluation());
        let base = s.base_level();
        let t = &base.topo;
        let e = (0..t.edge_count() as u32)
            .find(|&e| base.edge_sharpness[e as usize] > 0.0 && !t.is_boundary_edge(e))
            .unwrap();
        let mut halves = 0;
        for f in 0..t.face_count() {
            let cover = feature_cover_memo(&s, f).as_ref().unwrap();
            let corner_halves: Vec<&DartHalf> = cover
                .darts
                .iter()
                .filter(|d| matches!(d.star, HalfStar::Corner(_)))
                .collect();
            if !t.face_edges(f).any(|x| x == e) {
                assert!(corner_halves.is_empty(), "face {f}");
                continue;
            }
            assert_eq!(corner_halves.len(), 1, "face {f}");
            assert_eq!(
                cover.darts.len() + cover.nodes.len() + cover.sectors.len(),
                1
            );
            let chart_area = 0.75 * 3f64.sqrt();
            assert!((corner_halves[0].area() - chart_area).abs() < 1e-12);
            halves += 1;
        }
        assert_eq!(halves, 2);
    }

    /// The dart end's node halves and the other regions of the faces at the dart, sampled
    /// at the dyadic points i/2^m of their node parameters (m = 1..4) at the chart points
    /// their covers give them, are limit points the refinement of level 2 + m knows
    /// exactly (a node of level 1 at i/2^m stands for a level-(1 + m) face; known points
    /// of level L are known points of level L + 1): centroids, to f64 rounding, with
    /// their cos/sin-mask normals, sharp-edge midpoints, and the corner vertex.
    #[test]
    fn dart_corner_dyadic_points_are_known_limit_points() {
        let s = fan();
        let diag = diagonal(&s);
        let t = &s.base_level().topo;
        for m in 1..=4usize {
            let (known, centroids) = known_points(&s, 2 + m);
            let (mut worst, mut worst_angle, mut count, mut at_corner) = (0.0f64, 0.0f64, 0, 0);
            let (mut worst_crease, mut on_crease) = (0.0f64, 0);
            let corner = (0..t.vertex_count())
                .find(|&v| s.base_level().rule[v] == Rule::Corner)
                .map(|v| s.base_positions()[v])
                .unwrap();
            for f in 0..t.face_count() {
                let cover = feature_cover_memo(&s, f).as_ref().unwrap();
                if !cover
                    .darts
                    .iter()
                    .any(|d| matches!(d.star, HalfStar::Corner(_)))
                    && !t
                        .face(f)
                        .iter()
                        .any(|&v| s.base_level().rule[v as usize] == Rule::Dart)
                {
                    continue;
                }
                let k = 1usize << m;
                let mut charts = Vec::new();
                for i in 0..=k {
                    for j in 0..=k {
                        let st = DVec2::new(i as f64, j as f64) / k as f64;
                        for n in &cover.nodes {
                            charts.push(n.at(st));
                        }
                        for d in &cover.darts {
                            let (alpha, beta) = if d.lead {
                                (st.y, st.x - st.y)
                            } else {
                                (st.x, st.y - st.x)
                            };
                            if beta < 0.0 {
                                continue;
                            }
                            let tr = &d.tri;
                            charts.push(tr[0] + (tr[1] - tr[0]) * alpha + (tr[2] - tr[0]) * beta);
                        }
                    }
                }
                for x in charts {
                    let (p, du, dv, normal) = cover_sample(cover, x, DMat2::IDENTITY).unwrap();
                    let nearest = known
                        .iter()
                        .map(|q| q.distance(p))
                        .fold(f64::INFINITY, f64::min);
                    count += 1;
                    if p == corner {
                        at_corner += 1;
                        continue;
                    }
                    let centroid = centroids
                        .iter()
                        .map(|(c, n)| (c.distance(p), n))
                        .min_by(|a, b| a.0.total_cmp(&b.0));
                    match centroid {
                        Some((d, n)) if d <= nearest => {
                            worst = worst.max(d / diag);
                            let got = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                            let turn = got.cross(*n).length().atan2(got.dot(*n));
                            worst_angle = worst_angle.max(turn);
                        }
                        _ => {
                            worst_crease = worst_crease.max(nearest / diag);
                            on_crease += 1;
                        }
                    }
                }
            }
            eprintln!(
                "fan_disk_crease m = {m}: {count} dyadic points of level {}: {at_corner} at \
                 the corner vertex, centroids to {worst:e} of the diagonal with normals to \
                 {worst_angle:e} rad, {on_crease} sharp-edge midpoints to {worst_crease:e}",
                2 + m
            );
            assert!(
                count > 100 && at_corner > 0,
                "m = {m}: {count}, {at_corner}"
            );
            assert!(worst < 1e-14, "m = {m}: {worst:e}");
            // Along the boundary the anchors are the depth-24 nodes' sharp-edge
            // midpoints (Chaikin keeps the midpoint, in rounding).
            assert!(worst_crease < 1e-12, "m = {m}: {worst_crease:e}");
            assert!(worst_angle < 1e-10, "m = {m}: {worst_angle:e} rad");
        }
    }

    /// Normals towards the corner vertex along rays into it, in both halves (run by hand:
    /// `--ignored --nocapture`).
    #[test]
    #[ignore]
    fn dart_corner_normals_towards_the_corner() {
        let s = fan();
        for f in 0..s.base_level().topo.face_count() {
            let cover = feature_cover_memo(&s, f).as_ref().unwrap();
            for d in &cover.darts {
                let HalfStar::Corner(star) = &d.star else {
                    continue;
                };
                // Rays in node parameters from (1,1): along the diagonal (the sharp edge),
                // the half's middle and its outer side (the boundary).
                let dirs = if d.lead {
                    [
                        DVec2::new(0.5, 0.5),
                        DVec2::new(0.25, 0.5),
                        DVec2::new(0.0, 0.5),
                    ]
                } else {
                    [
                        DVec2::new(0.5, 0.5),
                        DVec2::new(0.5, 0.25),
                        DVec2::new(0.5, 0.0),
                    ]
                };
                for dir in dirs {
                    let normals: Vec<DVec3> = [2, 6, 10, 14, 18, 20]
                        .iter()
                        .map(|&k| {
                            let st = DVec2::ONE - dir * 0.5f64.powi(k);
                            let (_, du, dv, n) = eval_corner_pair_star(star, st).unwrap();
                            n.unwrap_or_else(|| du.cross(dv)).normalize()
                        })
                        .collect();
                    let angles: Vec<String> = normals
                        .windows(2)
                        .map(|w| format!("{:.1e}", w[0].angle_between(w[1])))
                        .collect();
                    eprintln!(
                        "face {f} ray {dir:?}: last normal {:?}, steps {angles:?}",
                        normals.last().unwrap()
                    );
                }
            }
        }
    }

    /// The pair of faces contracts onto the corner vertex: eigenvalues 2/3 (the dart
    /// point's row), then 1/2.
    #[test]
    fn dart_corner_pair_contracts_onto_the_corner_vertex_by_two_thirds() {
        let s = fan();
        let mut found = false;
        for f in 0..s.base_level().topo.face_count() {
            let cover = feature_cover_memo(&s, f).as_ref().unwrap();
            for d in &cover.darts {
                let HalfStar::Corner(star) = &d.star else {
                    continue;
                };
                found = true;
                let corner = star.pair.limit();
                let size = |p: &CornerPair| {
                    p.a.p
                        .iter()
                        .chain(&p.b.p)
                        .map(|q| q.distance(corner))
                        .fold(0.0, f64::max)
                };
                let mut pair = star.pair.clone();
                let mut sizes = vec![size(&pair)];
                for _ in 0..60 {
                    pair = pair.child();
                    assert_eq!(pair.limit(), corner);
                    sizes.push(size(&pair));
                }
                let rate = sizes[60] / sizes[59];
                eprintln!(
                    "face {f}: pair size {:e} -> {:e}, last ratio {rate}",
                    sizes[0], sizes[60]
                );
                assert!((rate - 2.0 / 3.0).abs() < 1e-4, "{rate}");
            }
        }
        assert!(found);
    }
}
