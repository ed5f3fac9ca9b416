//! Next to infinitely sharp creases, boundaries and corner vertices (docs/tessellation.md,
//! "Doo-Sabin next to sharp features").

use std::cell::RefCell;
use std::rc::Rc;

use glam::{DMat2, DVec2, DVec3};

use super::darts::{
    darts_supported_on, eval_corner_pair_star, eval_pair_star, is_triple_corner, DartHalf,
    HalfStar, PairNode, PairNodeStar, SectorPair,
};
use super::one_face_sectors::{
    chain_corner, chain_triangle, ChainCorner, ChainTriangle, CHAIN_LEVELS,
};
use super::ruled::{ruled_face, RuledFace};
use super::smooth::{centroid, corner_point, eval_node, pick_quadrant, to_start, CORNERS};
use super::{Star, MAX_DEPTH};
use crate::mesh::INVALID;
use crate::subdiv::crease::Rule;
use crate::subdiv::doo_sabin::{
    child_vertices, corner_points_fourier, with_corner_weights, ChildVertex, FaceOrigin,
    TABLED_SIZES,
};
use crate::subdiv::patch::{bilinear, PatchSample};
use crate::subdiv::surface::SubdivSurface;
use crate::tess::LimitSample;

/// The largest exponent of a cone point's radial reparameterization ([`Cone`]): node
/// parameters are then at least ≈ 20·R·(ρ/R)⁴ from the apex at chart distance ρ, so f64
/// still resolves them 2⁻¹⁰ of a side away (faces larger than quads at the vertex would
/// want 5.5 and more).
const MAX_CONE_POWER: f64 = 4.0;

/// The most corners of a face with one sharp edge in a node's star ([`feature_anchor`]):
/// quads, the largest such faces the corpus checks.
const MAX_CREASE_FACE_SIZE: usize = 4;

/// A face of a node's star next to sharp features: positions in face order from the node
/// vertex, which of them are corner vertices (pinned: a single child at the vertex), and
/// which edges (i → i + 1) are infinitely sharp.
#[derive(Clone, Debug)]
pub(super) struct FeatureFace {
    pub(super) p: Vec<DVec3>,
    pub(super) pinned: Vec<bool>,
    pub(super) sharp: Vec<bool>,
}

/// The four faces of a node (layout as [`Star`]).
pub(super) type FeatureStar = Vec<FeatureFace>;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum CornerKind {
    Smooth,
    Crease,
    Pinned,
}

/// The child of corner `t` of `g` (`doo_sabin::refine`'s rules): the corner vertex itself,
/// the crease point of its one sharp edge (Chaikin's ¾–¼, or the midpoint when the far
/// end is a corner vertex), or the smooth corner point. `None` where both of the corner's
/// edges are sharp (a one-face sector: two children).
pub(super) fn feature_corner(g: &FeatureFace, t: usize) -> Option<(DVec3, CornerKind)> {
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
pub(super) fn f_face_corners(g: &FeatureFace) -> (Vec<(DVec3, CornerKind)>, Vec<bool>) {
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
pub(super) fn feature_face(points: &[(DVec3, CornerKind)], sharp: &[bool]) -> FeatureFace {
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
pub(super) fn is_chord(a: (DVec3, CornerKind), b: (DVec3, CornerKind)) -> bool {
    a.1 == CornerKind::Crease && b.1 == CornerKind::Crease && a.0 != b.0
}

/// [`child_star`] next to sharp features: the star of the child of the node vertex in
/// face `k` (its corners there are smooth: a node vertex has no sharp edge). Face `k` may
/// have one-face-sector corners ([`f_face_corners`]): the F-face of a grid corner next to
/// smooth faces, which the node of the opposite corner refines towards (the chain node
/// of a [`ChainCorner`]; docs/tessellation.md, "One-face sectors next to other features").
///
/// [`child_star`]: super::smooth::child_star
pub(super) fn feature_child(star: &FeatureStar, k: usize) -> Option<FeatureStar> {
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
pub(super) enum Near {
    At,
    Next,
    Prev,
}

/// The V-face and the two E-faces of [`feature_child`]`(star, k)`, from the corner
/// children `corner(j, at)` of the star's faces (`None` where one is a one-face sector):
/// the same rule whether the faces are held whole or, for a large F-face, only its
/// corners near the node vertex (`CreaseFan`, test code).
pub(super) fn child_ring(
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
pub(super) fn feature_anchor(g: &FeatureFace) -> Option<DVec3> {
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
pub(super) fn feature_star_supported(star: &FeatureStar) -> bool {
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
pub(super) fn eval_feature(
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
pub(super) struct LevelOne {
    pub(super) level: crate::subdiv::level::Level,
    pub(super) positions: Vec<DVec3>,
    pub(super) origins: Vec<FaceOrigin>,
    pub(super) kinds: Vec<ChildVertex>,
    /// Child vertex of each smooth corner (cage half-edge), else `u32::MAX`.
    pub(super) corner_child: Vec<u32>,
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
    let (level, stencils, origins) = crate::subdiv::doo_sabin::refine_traced(
        base,
        surface.crease_method(),
        &surface.cage().source,
    )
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
pub(super) struct FeatureNode {
    pub(super) star: FeatureStar,
    pub(super) q: [DVec2; 4],
}

impl FeatureNode {
    pub(super) fn at(&self, st: DVec2) -> DVec2 {
        let q = &self.q;
        q[0] * ((1.0 - st.x) * (1.0 - st.y))
            + q[1] * (st.x * (1.0 - st.y))
            + q[2] * (st.x * st.y)
            + q[3] * ((1.0 - st.x) * st.y)
    }
    /// d(chart)/d(s, t).
    pub(super) fn jacobian(&self, st: DVec2) -> DMat2 {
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
    pub(super) fn locate(&self, x: DVec2) -> Option<DVec2> {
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
pub(super) fn chart_vertex(n: usize, i: usize) -> DVec2 {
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
pub(super) struct FeatureCover {
    /// A face whose every corner is a one-face sector: its limit is the flat region
    /// inside its crease curve, which covers the whole chart.
    pub(super) flat: Option<FlatFace>,
    /// A quad with one one-face-sector corner next to other features: the chain node
    /// and the flat part at that corner cover the whole chart.
    pub(super) chain: Option<ChainCorner>,
    /// The same for a triangle whose one corner is a one-face sector.
    pub(super) chain_triangle: Option<ChainTriangle>,
    /// A quad between two sharp lines without a smooth corner: the ruled surface between
    /// the lines' limit curves covers the whole chart.
    pub(super) ruled: Option<RuledFace>,
    pub(super) nodes: Vec<FeatureNode>,
    pub(super) sectors: Vec<CreaseSector>,
    /// The radial reparameterizations around the face's corner vertices off creases.
    pub(super) cones: Vec<Cone>,
    /// The refinement depth of its nodes ([`eval_feature`]).
    pub(super) depth: usize,
    /// Nodes whose F-face is a face of a dart edge.
    pub(super) pairs: Vec<PairNode>,
    /// The parts of dart ends' nodes in this face.
    pub(super) darts: Vec<DartHalf>,
}

/// A corner vertex off creases (a cone point) at chart point `apex`: its faces collapse
/// onto it by λ per level (`collapse_rate`) while the node parameter halves, so the
/// surface is ≈ λ^k = ρⁿ^(log₂ 1/λ) away at node-chart distance ρⁿ, far slower than the
/// chart. Within `radius` of the apex the chart is reparameterized radially,
/// ρⁿ = R·g(ρ/R) with g(x) = x^a·e^((a − 1)(1 − x)), a = 1 / log₂(1/λ): the surface is then
/// about proportional to the chart distance, and g(1) = 1, g'(1) = 1 (C¹ at the circle).
/// The radius is the same fraction of the chart side in every face at the vertex, so the
/// two faces of an edge through it reparameterize it alike. The limit of a sharp chain's
/// end has such a reparameterization too ([`chain_end_cone`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Cone {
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

/// The radial reparameterization around the limit X of a sharp chain's end, if `face` is
/// a face of the chain's end edge (from a dart to a crease vertex; docs/tessellation.md,
/// "A sharp chain ending in a dart"). X sits at the edge's midpoint in the chart, and
/// both faces contract onto it by ¾ per level while the node parameter halves, so the
/// surface is ≈ ρ^(log₂ 4/3) = ρ^0.415 from X at node-chart distance ρ, as at a cone
/// point with λ = ¾: power 1/0.415 = 2.41 would make it about proportional to the chart
/// distance. But the normal turns by ≈ 1 rad within a few hundredths of the diagonal of X
/// (the crease fades out there; it converges at X, unlike a cone point's), so the chart
/// is compressed further, with the largest power f64 resolves ([`MAX_CONE_POWER`]):
/// the tessellation's vertices then gather where the normal turns (measured: the eyelight
/// renders of torus_quads with the chain 0-6-12 from five views are 2.0e-3–4.4e-3 RMSE
/// from the uniform level-6 mesh, against 2.0e-3–6.5e-3 with power 2.41 and radius ¼, and
/// up to 1.9e-2 without the reparameterization). The radius is 0.9 of the distance from
/// the midpoint to the face's neighbouring sides (0.45 of a quad's side), the least over
/// the edge's two faces in units of their sides, so both faces reparameterize the shared
/// edge alike (radially, along itself).
fn chain_end_cone(base: &crate::subdiv::level::Level, face: usize) -> Option<Cone> {
    let t0 = &base.topo;
    let n = t0.face_size(face);
    let i = t0.face_edges(face).position(|e| {
        let [p, q] = t0.edge_vertices(e);
        let rules = (base.rule[p as usize], base.rule[q as usize]);
        base.edge_sharpness[e as usize] > 0.0
            && matches!(
                rules,
                (Rule::Dart, Rule::Crease) | (Rule::Crease, Rule::Dart)
            )
    })?;
    let e = t0.face_edges(face).nth(i)?;
    // The distance from a side's midpoint to its neighbouring sides, per side.
    let fraction = 0.9
        * t0.edge_faces(e)
            .map(|f| {
                let m = t0.face_size(f as usize);
                0.5 * (2.0 * std::f64::consts::PI / m as f64).sin().min(1.0)
            })
            .fold(1.0, f64::min);
    let side = if n == 4 {
        1.0
    } else {
        2.0 * (std::f64::consts::PI / n as f64).sin()
    };
    Some(Cone {
        apex: (chart_vertex(n, i) + chart_vertex(n, (i + 1) % n)) * 0.5,
        radius: fraction * side,
        power: MAX_CONE_POWER,
    })
}

/// The rate at which the faces at a corner vertex off creases collapse onto it: the
/// largest spectral radius of the corner masks of an n-gon with that corner fixed, over
/// the cage faces at the vertex and the E-triangles (n = 3) born at it each level.
pub(super) fn cone_collapse_rate(sizes: impl Iterator<Item = usize>) -> f64 {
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
pub(super) struct FaceLevelOne {
    pub(super) one: Rc<LevelOne>,
    pub(super) face: usize,
    cage_face: Vec<u32>,
    edges: Vec<u32>,
}

impl FaceLevelOne {
    pub(super) fn new(surface: &SubdivSurface, face: usize) -> FaceLevelOne {
        let t0 = &surface.base_level().topo;
        FaceLevelOne {
            one: level_one(surface),
            face,
            cage_face: t0.face(face).to_vec(),
            edges: t0.face_edges(face).collect(),
        }
    }

    pub(super) fn vertex_uv(&self, v: u32) -> Option<DVec2> {
        let n = self.cage_face.len();
        self.cage_face
            .iter()
            .position(|&x| x == v)
            .map(|i| chart_vertex(n, i))
    }

    pub(super) fn edge_uv(&self, e: u32) -> Option<DVec2> {
        let n = self.cage_face.len();
        self.edges
            .iter()
            .position(|&x| x == e)
            .map(|i| (chart_vertex(n, i) + chart_vertex(n, (i + 1) % n)) * 0.5)
    }

    /// Level-1 face `g` from its vertex `y`, and the parameter of its anchor in this
    /// face's chart (`None` where it has none).
    pub(super) fn face_at(&self, g: usize, y: u32) -> (FeatureFace, Option<DVec2>) {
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
    pub(super) fn f_face_at(&self, y: u32) -> Option<(usize, u32)> {
        let t1 = &self.one.level.topo;
        let g = (0..t1.face_count()).find(|&g| {
            self.one.origins[g] == FaceOrigin::Face(self.face as u32) && t1.face(g).contains(&y)
        })?;
        let h = t1
            .face_half_edges(g)
            .find(|&h| t1.half_edge(h).origin == y)?;
        Some((g, h))
    }

    /// The `n` level-1 faces around `y` (a child vertex in this face), from its F-face
    /// across the edge entering y each time, if y has exactly `n` faces.
    pub(super) fn faces_around(&self, y: u32, n: usize) -> Option<Vec<usize>> {
        let t1 = &self.one.level.topo;
        let (f_face, mut h) = self.f_face_at(y)?;
        let mut walked = Vec::with_capacity(n);
        for _ in 0..n {
            walked.push(t1.half_edge(h).face as usize);
            h = t1.half_edge(t1.prev(h)).twin;
            if h == INVALID {
                return None;
            }
        }
        (t1.half_edge(h).face as usize == f_face).then_some(walked)
    }

    /// The four level-1 faces around `y` (a smooth corner's child in this face) in node
    /// order (V, E_lead, F, E_trail).
    pub(super) fn ring(&self, y: u32) -> Option<[usize; 4]> {
        // Walked from the F-face: F, E_trail, V, E_lead; the node layout starts at V.
        let walked = self.faces_around(y, 4)?;
        Some([walked[2], walked[3], walked[0], walked[1]])
    }

    /// The node of level-1 vertex `y` (a smooth corner's child in this face): its star in
    /// node order (V, E_lead, F, E_trail) and its faces' anchor parameters.
    pub(super) fn node(&self, y: u32) -> Option<(FeatureStar, [Option<DVec2>; 4])> {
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
pub(super) fn feature_cover(surface: &SubdivSurface, face: usize) -> Option<FeatureCover> {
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
    if let Some(ruled) = ruled_face(surface, face) {
        return Some(FeatureCover {
            ruled: Some(ruled),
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
        // A cone point; or the corner vertex of two short creases, whose faces collapse
        // onto it by the same rate (docs/tessellation.md, "Two short creases meeting at
        // an interior corner vertex").
        let cone = base.rule[v as usize] == Rule::Corner && !sharp_edge;
        if !(cone || is_triple_corner(base, v)) || t0.is_boundary_vertex(v) {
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
    if let Some(cone) = chain_end_cone(base, face) {
        cover.cones.push(cone);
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
                        .or_else(|| charts.dart_boundary_half(base, h0, c))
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
                    pair: charts.sector_pair(ring, c),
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
        let pair = match charts.pair_node(y) {
            Some(star) => Some(PairNodeStar::Dart(star)),
            None => charts
                .chain_pair_node(y)
                .or_else(|| charts.boundary_pair_node(y))
                .map(|star| PairNodeStar::Chain(Box::new(star)))
                .or_else(|| {
                    charts
                        .corner_pair_node(y)
                        .map(|star| PairNodeStar::Corner(Box::new(star)))
                }),
        };
        if let Some(pair) = pair {
            let q = [params[0], params[1], params[2], params[3]];
            // A triangle next to two creases at a corner vertex: the F-face and the E-face
            // of the node vertex's edge to the corner vertex both collapse onto it.
            if !(is_convex_quad(&q) || is_cone_triangle(&star, &q)) {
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
pub(super) fn is_rectangle(q: &[DVec2; 4]) -> bool {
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
pub(super) fn crease_child(
    one: &LevelOne,
    base: &crate::subdiv::level::Level,
    h0: u32,
) -> Option<u32> {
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
pub(super) fn crease_sector_ring(
    t1: &crate::mesh::Topology,
    l1: &crate::subdiv::level::Level,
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
///
/// Where `a` or `b` is a face of a sharp edge from a dart to a corner vertex (the crease
/// point is that of the vertex beside the corner vertex), `pair` refines it: its dart
/// corner's child is the dart point, the mean of both faces' corner points there
/// ([`SectorPair`]; docs/tessellation.md, "A dart to a corner between quads").
#[derive(Clone, Debug)]
pub(super) struct CreaseSector {
    pub(super) faces: [FeatureFace; 3],
    pub(super) tri: [DVec2; 3],
    pub(super) pair: Option<Box<SectorPair>>,
}

/// `f` rotated to start at its vertex at `p`.
pub(super) fn starting_at(f: &FeatureFace, p: DVec3) -> Option<FeatureFace> {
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
    pub(super) fn area(&self) -> f64 {
        let t = &self.tri;
        0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs()
    }

    /// Barycentric coordinates of chart point `x` (weights of a, m, b).
    pub(super) fn barycentric(&self, x: DVec2) -> DVec3 {
        let t = &self.tri;
        let l = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0]);
        DVec3::new(1.0 - l.x - l.y, l.x, l.y)
    }

    /// One Doo–Sabin step: the node of m's corner and the sectors at a's and b's corners
    /// (`doo_sabin::refine`'s rules, as [`feature_child`]).
    pub(super) fn children(&self) -> Option<(FeatureNode, CreaseSector, CreaseSector)> {
        let [fa, fm, fb] = &self.faces;
        // A face may have one-face-sector corners (the F-face of a one-face sector next to
        // smooth faces: grid_tris_edge_only's corners, [`ChainTriangle`]). The F-face and
        // its corners after and before the crease point's child; the pair's by its rule.
        let refined = |f: &FeatureFace, slot: usize| match &self.pair {
            Some(p) if p.slot() == slot => p.f_face(),
            _ => {
                let (k, s) = f_face_corners(f);
                Some((feature_face(&k, &s), [k[0], k[1], k[k.len() - 1]]))
            }
        };
        let (f_a, [ca, _, a_last]) = refined(fa, 0)?;
        let (f_b, [cb, b_first, _]) = refined(fb, 2)?;
        let (km, sm) = f_face_corners(fm);
        let cm = km[0];
        if ca.1 != CornerKind::Crease || cm.1 != CornerKind::Smooth || cb.1 != CornerKind::Crease {
            return None;
        }
        let f_m = feature_face(&km, &sm);
        let (m_first, m_last) = (km[1], km[km.len() - 1]);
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
        let pair_at = |slot: usize| {
            self.pair
                .as_ref()
                .filter(|p| p.slot() == slot)
                .map(|p| Box::new(p.child()))
        };
        let at_a = CreaseSector {
            faces: [f_a, e_am, v.clone()],
            tri: [pa, (pa + pm) * 0.5, (pa + pb) * 0.5],
            pair: pair_at(0),
        };
        let at_b = CreaseSector {
            faces: [starting_at(&v, cb.0)?, starting_at(&e_mb, cb.0)?, f_b],
            tri: [(pa + pb) * 0.5, (pm + pb) * 0.5, pb],
            pair: pair_at(2),
        };
        Some((node, at_a, at_b))
    }

    /// Whether every face has an anchor and the refinement keeps the structure for
    /// `depth` levels (every node supported, every child a crease sector).
    pub(super) fn supported(&self, depth: usize) -> bool {
        if self.area() < 1e-300 || self.faces.iter().any(|f| feature_anchor(f).is_none()) {
            return false;
        }
        if let Some(p) = &self.pair {
            if !p.holds(&self.faces[p.slot()]) {
                return false;
            }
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
pub(super) fn eval_sector(
    root: &CreaseSector,
    x: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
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
pub(super) struct FlatFace {
    polygon: Vec<DVec3>,
    centre: DVec3,
}

/// Newell's normal of a polygon about a point `centre` (its centroid), not normalized:
/// twice the vector area, facing the side from which the polygon runs counter-clockwise.
pub(super) fn newell_normal(polygon: &[DVec3], centre: DVec3) -> DVec3 {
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
        if self.ruled.is_some() {
            return Some(Region::Ruled);
        }
        // Next to a cone point (or a chain's end) node parameters are compressed far below
        // the slack: a point strictly inside a region is taken before one within the
        // slack of another.
        if !self.cones.is_empty() {
            if let Some(r) = self
                .nodes
                .iter()
                .find_map(|n| n.locate_within(x, 0.0).map(|st| Region::Node(n, st)))
                .or_else(|| {
                    self.pairs
                        .iter()
                        .find_map(|n| n.node.locate_within(x, 0.0).map(|st| Region::Pair(n, st)))
                })
                .or_else(|| {
                    self.darts
                        .iter()
                        .find_map(|d| d.locate(x, 0.0).map(|st| Region::Dart(d, st)))
                })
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
    pub(super) fn tiles_chart_grid(&self, n: usize, steps: usize) -> bool {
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
                    self.flat.is_some()
                        || self.chain.is_some()
                        || self.chain_triangle.is_some()
                        || self.ruled.is_some(),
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
    Ruled,
    Pair(&'a PairNode, DVec2),
    Dart(&'a DartHalf, DVec2),
}

/// The cage-wide conditions of the feature evaluation: every sharpness infinite (no
/// semi-sharp edge or vertex), and darts only where [`darts_supported_on`] holds (a
/// crease point at a dart end is the mean of two smooth corner points, whose faces a
/// [`FeatureStar`] does not hold: next to darts the evaluation uses [`PairStar`]s).
///
/// [`PairStar`]: super::darts::PairStar
fn features_supported(surface: &SubdivSurface) -> bool {
    *surface
        .feature_covers()
        .supported
        .get_or_init(|| features_supported_on(surface.base_level()))
}

fn features_supported_on(base: &crate::subdiv::level::Level) -> bool {
    let infinite = |s: &f32| *s == 0.0 || *s >= crate::mesh::tags::SHARPNESS_INFINITE;
    base.edge_sharpness.iter().all(infinite)
        && base.vertex_sharpness.iter().all(infinite)
        && darts_supported_on(base)
}

/// The feature cover of `face`, built once per surface.
pub(super) fn feature_cover_memo(surface: &SubdivSurface, face: usize) -> &Option<FeatureCover> {
    surface.feature_covers().covers[face].get_or_init(|| feature_cover(surface, face))
}

/// Evaluation next to sharp features: the node whose quadrilateral holds the point.
pub(super) fn evaluate_feature(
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
pub(super) fn feature_sample(
    surface: &SubdivSurface,
    face: usize,
    subface: Option<u32>,
    uv: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    let nodes = feature_cover_memo(surface, face).as_ref()?;
    if let Some(ruled) = &nodes.ruled {
        let (p, du, dv) = ruled.at(surface, uv)?;
        return Some((p, du, dv, None));
    }
    let n = surface.base_level().topo.face_size(face);
    let (x, chart_jac) = if n == 4 {
        (uv, DMat2::IDENTITY)
    } else {
        let sub = subface.unwrap_or(0).min(n as u32 - 1) as usize;
        sub_face_chart(n, sub, uv)
    };
    let centre = if n == 4 {
        DVec2::splat(0.5)
    } else {
        DVec2::ZERO
    };
    if nodes.cones.is_empty() {
        let (p, du, dv, normal) = cover_sample(nodes, x, chart_jac)?;
        if du.cross(dv).length_squared() > 0.0 || normal.is_some() {
            return Some((p, du, dv, normal));
        }
        // At a corner vertex in a crease (a T-junction's corner, `t corner` on a sharp
        // loop) a node beside the crease can have a side collapsed onto the vertex, or
        // anchors beside it along the crease equal to it (the faces there collapse onto
        // it): the derivative along the crease vanishes there and the surface has no
        // tangent plane (the normals along rays into it depend on the ray). As at an
        // apex below, derivatives and normal are taken 2⁻²¹ of the way towards the
        // face's centre; the position stays exact.
        let inside = x + (centre - x) * 0.5f64.powi(21);
        let (_, du, dv, normal) = cover_sample(nodes, inside, chart_jac)?;
        return Some((p, du, dv, normal));
    }
    let (p, du, dv, normal) = cone_sample(nodes, x, chart_jac)?;
    if du.cross(dv).length_squared() > 0.0 || normal.is_some() {
        return Some((p, du, dv, normal));
    }
    // At the apex the surface has no tangent plane and the reparameterization no
    // derivative: derivatives and normal 10⁻⁴ of the way towards the face's centre (the
    // position stays exact; node parameters nearer the apex are below f64 resolution).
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
pub(super) fn cover_sample(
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
        // Evaluated by `feature_sample`, which has the surface (a ruled face reads its
        // sides from the faces across them).
        Region::Ruled => None,
        Region::Pair(pair, local) => {
            let mut node_jac = pair.node.jacobian(local);
            if node_jac.determinant().abs() < 1e-12 {
                node_jac = pair
                    .node
                    .jacobian(local + (DVec2::splat(0.5) - local) * 1e-6);
            }
            let jac = node_jac.inverse() * chart_jac;
            let (p, pu, pv, normal) = pair.star.eval(local)?;
            let (du, dv) = to_start(pu, pv, jac);
            Some((p, du, dv, normal))
        }
        Region::Dart(half, local) => {
            let jac = half.jacobian(x) * chart_jac;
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

    /// At the corner vertex of two short creases (docs/tessellation.md, "Two short creases
    /// meeting at an interior corner vertex") the depths are enough too: in each of the
    /// four faces at the vertex, 100 levels more (the cover's depth for its nodes,
    /// `TRIPLE_DEPTH` for its pair nodes and dart halves) change no position by more than
    /// 1e-12 at chart points 10⁻¹ … 10⁻⁴ of a side from the vertex on three rays, and
    /// along each ray the points approach the vertex strictly.
    #[test]
    fn corner_triple_depth_is_converged() {
        use super::super::darts::{corner_triple_tests, eval_corner_pair_star_to, TRIPLE_DEPTH};
        for (name, s) in corner_triple_tests::surfaces() {
            let t = &s.base_level().topo;
            let mut checked = 0;
            for face in (0..t.face_count()).filter(|&f| t.face(f).contains(&12)) {
                let cover = feature_cover(&s, face).unwrap();
                let cone = cover.cones[0];
                let deeper = |x: DVec2| -> DVec3 {
                    let y = cone.map(x).0;
                    let more = TRIPLE_DEPTH + 100;
                    match cover.locate(y).unwrap() {
                        Region::Node(n, st) => eval_feature(&n.star, st, cover.depth + 100),
                        Region::Pair(pair, st) => match &pair.star {
                            PairNodeStar::Corner(star) => eval_corner_pair_star_to(star, st, more),
                            _ => panic!("{name} face {face}: another pair"),
                        },
                        Region::Dart(half, st) => match &half.star {
                            HalfStar::Corner(star) => eval_corner_pair_star_to(star, st, more),
                            _ => panic!("{name} face {face}: another half"),
                        },
                        _ => panic!("{name} face {face}: another region"),
                    }
                    .unwrap()
                    .0
                };
                let apex = cone_sample(&cover, cone.apex, DMat2::IDENTITY).unwrap().0;
                assert_eq!(apex, s.base_positions()[12], "{name} face {face}");
                for ray in apex_rays(t.face_size(face), cone.apex) {
                    let mut previous = f64::INFINITY;
                    for (r, x) in ray {
                        let p = cone_sample(&cover, x, DMat2::IDENTITY).unwrap().0;
                        let q = deeper(x);
                        assert!(
                            p.distance(q) < 1e-12,
                            "{name} face {face} at {r:e}: {p:?} against {q:?}"
                        );
                        let d = p.distance(apex);
                        assert!(
                            d > 0.0 && d < previous,
                            "{name} face {face} at {r:e}: {d:e}"
                        );
                        previous = d;
                        checked += 1;
                    }
                }
            }
            let faces = t.vertex_ring(12).len();
            assert_eq!(checked, faces * 3 * 13, "{name}");
        }
    }

    /// Three rays into the chart corner at a cone's `apex` of a face of `face_size`
    /// corners, spread over the corner's angle: 13 chart points each, (r, x) at distance
    /// r = 10⁻¹ … 10⁻⁴ of a side from the apex, outermost first.
    fn apex_rays(face_size: usize, apex: DVec2) -> Vec<Vec<(f64, DVec2)>> {
        let (centre, corner) = if face_size == 4 {
            (DVec2::splat(0.5), std::f64::consts::FRAC_PI_2)
        } else {
            let n = face_size as f64;
            (DVec2::ZERO, std::f64::consts::PI * (1.0 - 2.0 / n))
        };
        let bisector = (centre - apex).normalize();
        [0.1f64, 0.5, 0.9]
            .iter()
            .map(|a| {
                let inward = DVec2::from_angle((a - 0.5) * corner).rotate(bisector);
                (0..=12)
                    .map(|k| {
                        let r = 10f64.powf(-1.0 - 3.0 * k as f64 / 12.0);
                        (r, apex + inward * r)
                    })
                    .collect()
            })
            .collect()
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
            let apex = cone_sample(&cover, cone.apex, DMat2::IDENTITY).unwrap().0;
            for ray in apex_rays(s.base_level().topo.face_size(face), cone.apex) {
                // Along each ray the points approach the apex strictly: the node
                // parameters are still resolved 10⁻⁴ of a side away.
                let mut previous = f64::INFINITY;
                for (r, x) in ray {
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
        use crate::subdiv::surface::corpus_surface_tagged;
        let tagged = |name: &str, tags: &str| {
            corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin))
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
        // The dart-to-corner test cages (darts.rs), with exact evaluation.
        use super::super::darts::dart_corner_quad_tests::{
            with_tags, GRID_WAVY_MIXED, GRID_WAVY_SECTOR, GRID_WAVY_TRIANGLES,
            GRID_WAVY_VALENCE_EIGHT, GRID_WAVY_VALENCE_FIVE, GRID_WAVY_VALENCE_SEVEN, SECTOR_TAGS,
            TORUS_T, TORUS_T_MIXED, TORUS_T_SECTOR, TORUS_T_TAGS,
        };
        let exact = |name, tags| {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name}");
            (name, s)
        };
        let surfaces = ["grid_wavy", "fan_disk", "grid_tris", "icosahedron_open"]
            .map(|name| (name, surface(name)))
            .into_iter()
            .chain([("icosahedron_sharp_loop", sharp_loop)])
            .chain(cones)
            .chain(flat)
            .chain([(
                "fan_disk_crease_decayed",
                surface("fan_disk_crease").into_exact().ok().unwrap(),
            )])
            // Sharp chains ending in darts.
            .chain([
                ("torus_quads_dart_chain", surface("torus_dart_chain")),
                (
                    "grid_quads_dart_chain",
                    tagged("grid_quads", "t crease 3/1/0 11 12 13 inf\n"),
                ),
            ])
            // A sharp edge from a dart to a boundary corner between quads; with the quad
            // (6, 7, 12, 11) split at the dart, of valence 5.
            .chain([
                (
                    "grid_wavy_dart_to_corner",
                    tagged("grid_wavy", "t crease 2/1/0 7 2 inf\n"),
                ),
                (
                    "grid_wavy_valence_5_dart_to_corner",
                    with_tags(GRID_WAVY_VALENCE_FIVE, SECTOR_TAGS),
                ),
            ])
            // The dart of valence 7 and 8 (quads around it split into triangles).
            .chain(
                [GRID_WAVY_VALENCE_SEVEN, GRID_WAVY_VALENCE_EIGHT].map(|n| exact(n, SECTOR_TAGS)),
            )
            // The vertex beside the corner with three faces (a quad split there), a
            // triangle beside a quad, two triangles: the pair's crease sectors.
            .chain(
                [GRID_WAVY_SECTOR, GRID_WAVY_MIXED, GRID_WAVY_TRIANGLES]
                    .map(|name| exact(name, SECTOR_TAGS)),
            )
            // A T-junction of creases: torus_quads' sharp outer equator with a spur to
            // the dart 7; with the vertex 0 beside the corner 6 of three faces (a quad
            // beside it split there, or the spur's face itself).
            .chain([TORUS_T, TORUS_T_SECTOR, TORUS_T_MIXED].map(|name| exact(name, TORUS_T_TAGS)));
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

    /// The one-face strip between a crease and the boundary (docs/tessellation.md, "The
    /// strip between two sharp lines"). On grid_quads and grid_wavy with a sharp crease
    /// along the second row (`5 … 9`) or column (`1 6 … 21`), and for comparison the middle
    /// row and the boundary row: per face whether [`evaluate`](super::super::evaluate) is
    /// exact and, per corner, the branch [`feature_cover`] takes there (a smooth corner's
    /// node, a crease point with its level-1 sector size, no child). The strip's faces have
    /// no smooth corner, and their crease points have sectors of two faces, not the three a
    /// [`CreaseSector`] needs: no node or sector covers them; they are ruled faces
    /// (`RuledFace`), and every face is exact (asserted). Then the refinement of grid_wavy's
    /// strip `5 … 9` over levels 1–5 (asserted): its faces (every vertex at y ≤ −1) are
    /// quads with one sharp side on each row's Chaikin polygon, the cross edges joining
    /// points of the same index, no corner off the two rows, no corner without a sharp
    /// edge, the cross edges never shorter than 0.99 while the sharp sides halve: no level
    /// has a smooth node there, and the strip's limit is the ruled surface between the two
    /// rows' limit curves (`ruled::tests` check the evaluation against it). Run with
    /// `cargo test --release --lib crease_strip -- --nocapture`.
    #[test]
    fn crease_strip_is_covered_by_ruled_faces() {
        use crate::subdiv::surface::corpus_surface_tagged;
        let cases = [
            ("second row", "t crease 5/1/0 5 6 7 8 9 inf\n"),
            ("second column", "t crease 5/1/0 1 6 11 16 21 inf\n"),
            ("middle row", "t crease 5/1/0 10 11 12 13 14 inf\n"),
            ("boundary row", "t crease 5/1/0 0 1 2 3 4 inf\n"),
        ];
        for name in ["grid_quads", "grid_wavy"] {
            for (label, tags) in cases {
                let s = corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin));
                let base = s.base_level();
                let t0 = &base.topo;
                let charts0 = FaceLevelOne::new(&s, 0);
                let one = charts0.one.clone();
                let t1 = &one.level.topo;
                let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
                eprintln!(
                    "{name} {label}: exact_everywhere {}, features_supported {}",
                    super::super::exact_everywhere(&s),
                    features_supported(&s)
                );
                for f in 0..t0.face_count() {
                    let exact = super::super::evaluate(&s, f, None, [0.3, 0.6]).is_some();
                    let charts = FaceLevelOne::new(&s, f);
                    let mut corners = Vec::new();
                    let mut smooth_nodes = 0;
                    for h0 in t0.face_half_edges(f) {
                        let v = t0.half_edge(h0).origin;
                        let (lead, trail) = (t0.half_edge(h0).edge, t0.half_edge(t0.prev(h0)).edge);
                        let non_sharp = t0
                            .vertex_ring(v)
                            .iter()
                            .filter(|&&h| !sharp(t0.half_edge(h).edge))
                            .count();
                        let y = one.corner_child[h0 as usize];
                        let what = if y != u32::MAX {
                            smooth_nodes += 1;
                            let node = charts.node(y);
                            let anchored = node
                                .as_ref()
                                .is_some_and(|(_, p)| p.iter().all(Option::is_some));
                            let supported = node
                                .as_ref()
                                .is_some_and(|(st, _)| feature_star_supported(st));
                            format!("node(anchored {anchored}, supported {supported})")
                        } else if let Some(c) = crease_child(&one, base, h0) {
                            // The faces of c's sector: across its non-sharp edges both ways.
                            let sharp1 = |h: u32| {
                                one.level.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0
                            };
                            let (g, h) = charts.f_face_at(c).expect("c is in the F-face");
                            let (mut faces, mut x) = (1, h);
                            while !sharp1(t1.prev(x)) && faces < 9 {
                                x = t1.half_edge(t1.prev(x)).twin;
                                faces += 1;
                            }
                            x = h;
                            while !sharp1(x) && faces < 9 {
                                x = t1.next(t1.half_edge(x).twin);
                                faces += 1;
                            }
                            let ring = crease_sector_ring(t1, &one.level, g, h);
                            format!(
                                "crease point, level-1 sector of {faces} faces (three-face \
                                 sector {})",
                                ring.is_some()
                            )
                        } else {
                            "no child (one-face sector or corner vertex)".to_string()
                        };
                        corners.push(format!(
                            "v{v} {:?}, edges sharp (trailing, leading) ({}, {}), {non_sharp} \
                             non-sharp edges at v: {what}",
                            base.rule[v as usize],
                            sharp(trail) as u8,
                            sharp(lead) as u8,
                        ));
                    }
                    // Exact everywhere; a ruled face exactly where the face has no smooth
                    // corner (the strip).
                    let ruled = feature_cover_memo(&s, f)
                        .as_ref()
                        .is_some_and(|c| c.ruled.is_some());
                    assert!(exact, "{name} {label} face {f}");
                    assert_eq!(ruled, smooth_nodes == 0, "{name} {label} face {f}");
                    if smooth_nodes > 0 && !label.starts_with("second") {
                        continue;
                    }
                    eprintln!(
                        "  face {f}: exact {exact}, ruled {ruled}, flat {}, chain {}, chain \
                         triangle {}, cover {}, smooth corners {smooth_nodes}",
                        flat_face(&s, f).is_some(),
                        chain_corner(&s, f, &charts, CHAIN_LEVELS).is_some(),
                        chain_triangle(&s, f, &charts, CHAIN_LEVELS).is_some(),
                        feature_cover(&s, f).is_some()
                    );
                    for c in corners {
                        eprintln!("    {c}");
                    }
                }
            }
        }
        // The strip below the crease 5 … 9 under refinement.
        let s = corpus_surface_tagged("grid_wavy", cases[0].1, Options::new(Scheme::DooSabin));
        let mut level = s.base_level().clone();
        let mut positions = s.base_positions().to_vec();
        // The boundary row and the crease row refined alone by the crease rule (¾–¼, the
        // midpoint next to a corner vertex, corner vertices kept): Chaikin with pinned ends.
        let chaikin = super::super::ruled::tests::chaikin;
        let mut rows: [Vec<DVec3>; 2] = [
            (0..5).map(|i| positions[i]).collect(),
            (5..10).map(|i| positions[i]).collect(),
        ];
        for l in 1..=5 {
            rows = [chaikin(&rows[0]), chaikin(&rows[1])];
            let (next, stencils) =
                crate::subdiv::doo_sabin::refine(&level, s.crease_method(), &s.cage().source)
                    .unwrap();
            positions = stencils.apply(&positions);
            level = next;
            let t = &level.topo;
            let sharp = |e: u32| level.edge_sharpness[e as usize] > 0.0;
            let strip: Vec<usize> = (0..t.face_count())
                .filter(|&f| {
                    t.face(f)
                        .iter()
                        .all(|&v| positions[v as usize].y < -1.0 + 1e-9)
                })
                .collect();
            let (mut off_lines, mut smooth_corner, mut two_opposite) = (0, 0, 0);
            let mut on_chaikin = 0;
            let mut along = 0.0f64;
            let mut across = f64::INFINITY;
            for &f in &strip {
                let vs = t.face(f);
                let es: Vec<u32> = t.face_edges(f).collect();
                let on_line = |v: u32| {
                    let y = positions[v as usize].y;
                    (y + 2.0).abs() < 1e-9 || (y + 1.0).abs() < 1e-9
                };
                off_lines += vs.iter().filter(|&&v| !on_line(v)).count();
                let n = vs.len();
                smooth_corner += (0..n)
                    .filter(|&i| !sharp(es[i]) && !sharp(es[(i + n - 1) % n]))
                    .count();
                let sh: Vec<usize> = (0..n).filter(|&i| sharp(es[i])).collect();
                if n == 4 && sh.len() == 2 && sh[1] - sh[0] == 2 {
                    two_opposite += 1;
                    let p = |i: usize| positions[vs[i] as usize];
                    let (a, b) = (sh[0], sh[1]);
                    // Each sharp side is a segment of one row's Chaikin polygon, and the
                    // cross edges join points of the same index in both rows.
                    let index = |q: DVec3| {
                        rows.iter()
                            .find_map(|r| r.iter().position(|x| x.distance(q) < 1e-12))
                    };
                    let idx: Vec<Option<usize>> = (0..4).map(|i| index(p(i))).collect();
                    let rungs = idx[(a + 1) % 4] == idx[b] && idx[a] == idx[(b + 1) % 4];
                    if idx.iter().all(Option::is_some) && rungs {
                        on_chaikin += 1;
                    }
                    along = along
                        .max(p(a).distance(p(a + 1)))
                        .max(p(b).distance(p((b + 1) % 4)));
                    across = across.min(p((a + 1) % 4).distance(p(b)));
                }
            }
            eprintln!(
                "level {l}: {} strip faces, {two_opposite} quads with two opposite sharp edges \
                 (one on each line; {on_chaikin} of them between the same index of both rows' \
                 Chaikin polygons), {off_lines} corners off the two lines, {smooth_corner} \
                 corners without a sharp edge; longest sharp side {along:.4e}, shortest \
                 cross edge {across:.4}",
                strip.len()
            );
            // The two others are the end quads, with the boundary edge 0-5 or 4-9 as a
            // third sharp side.
            assert_eq!((off_lines, smooth_corner), (0, 0), "level {l}");
            assert_eq!(on_chaikin, strip.len() - 2, "level {l}");
            assert!(across > 0.99, "level {l}: {across}");
        }
    }
}
