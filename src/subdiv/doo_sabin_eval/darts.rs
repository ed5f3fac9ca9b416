//! Darts (docs/tessellation.md, "Darts"): an infinitely sharp edge whose two ends are
//! smooth vertices otherwise.

use glam::{DMat2, DVec2, DVec3};

use super::features::{
    eval_feature, f_face_corners, feature_anchor, feature_corner, feature_face,
    feature_star_supported, is_chord, newell_normal, starting_at, CornerKind, FaceLevelOne,
    FeatureFace, FeatureNode, FeatureStar,
};
use super::smooth::{
    centroid, child_star, corner_point, corner_points, eval_node, pick_quadrant, to_start,
};
use super::{Star, MAX_DEPTH};
use crate::mesh::INVALID;
use crate::subdiv::crease::Rule;
use crate::subdiv::doo_sabin::{ChildVertex, FaceOrigin};
use crate::subdiv::patch::bilinear;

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
pub(super) struct PairStar {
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
pub(super) fn eval_pair_star(
    root: &PairStar,
    mut uv: DVec2,
) -> (DVec3, DVec3, DVec3, Option<DVec3>) {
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
pub(super) struct PairNode {
    pub(super) node: FeatureNode,
    pub(super) star: PairNodeStar,
}

/// The star a [`PairNode`] refines: next to an isolated dart edge, next to the end edge
/// of a sharp chain, or next to a sharp edge from a dart to a corner vertex.
#[derive(Clone, Debug)]
pub(super) enum PairNodeStar {
    Dart(PairStar),
    Chain(Box<CornerPairStar>),
    /// Next to a sharp edge from a dart to a corner vertex between quads.
    Corner(Box<CornerPairStar>),
}

impl PairNodeStar {
    /// Position, ∂s, ∂t (node parameter) and exact normal.
    pub(super) fn eval(&self, uv: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        match self {
            PairNodeStar::Dart(star) => Some(eval_pair_star(star, uv)),
            PairNodeStar::Chain(star) | PairNodeStar::Corner(star) => {
                eval_corner_pair_star(star, uv)
            }
        }
    }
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
///
/// In the face of a dart edge that has the boundary edge opposite it
/// ([`FaceLevelOne::dart_boundary_half`]) the pair's limit is that boundary edge's
/// midpoint while the diagonal still runs to the sharp edge's midpoint: the half is then
/// the parallelogram (vertex, sharp edge's midpoint, boundary edge's midpoint, boundary
/// vertex) of the chart, `collapsed`: its side between the two midpoints maps onto the
/// node's corner (1,1) (chart coordinates α along the sharp edge, β towards the side
/// corner; node (1 − p)·(1, 1) + β·p·side with p = (1 − α)^E(β), [`pinch_depth`]: a
/// chart whose columns near the pinch turn around it monotonically).
#[derive(Clone, Debug)]
pub(super) struct DartHalf {
    pub(super) star: HalfStar,
    tri: [DVec2; 3],
    /// The half at corner (1,0) (b's face), else at (0,1).
    lead: bool,
    collapsed: bool,
}

/// A cage corner next to a dart ([`FaceLevelOne::dart_corner`]).
struct DartCorner {
    v: u32,
    /// The corner's sharp edge and its other edge in the face.
    edge: u32,
    other: u32,
    /// The face is b's (the half at node corner (1,0)).
    lead: bool,
}

/// The node a [`DartHalf`] is half of.
#[derive(Clone, Debug)]
pub(super) enum HalfStar {
    Pair(PairStar),
    /// A level-2 node without features.
    Plain(Star),
    /// The dart end of a sharp edge whose other end is a corner vertex.
    Corner(Box<CornerPairStar>),
}

impl DartHalf {
    pub(super) fn area(&self) -> f64 {
        let t = &self.tri;
        let parallelogram = (t[1] - t[0]).perp_dot(t[2] - t[0]).abs();
        if self.collapsed {
            parallelogram
        } else {
            0.5 * parallelogram
        }
    }

    /// A collapsed half's chart segment that maps onto the pinch point: from the sharp
    /// edge's midpoint to the boundary edge's midpoint.
    pub(super) fn pinched_segment(&self) -> Option<[DVec2; 2]> {
        let t = &self.tri;
        self.collapsed.then(|| [t[1], t[1] + t[2] - t[0]])
    }

    /// The node's side direction: (s, t) = α·(1, 1) + β·side.
    fn side(&self) -> DVec2 {
        if self.lead {
            DVec2::new(1.0, 0.0)
        } else {
            DVec2::new(0.0, 1.0)
        }
    }

    /// (α, β) of chart point `x`: x = tri[0] + α·(tri[1] − tri[0]) + β·(tri[2] − tri[0]).
    fn coordinates(&self, x: DVec2) -> DVec2 {
        let t = &self.tri;
        DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0])
    }

    /// d(s, t)/d(chart) at chart point `x` ([`pinch_depth`] on a collapsed half). On a
    /// collapsed half's side at the node corner (α = 1) the map is singular: taken 10⁻⁶
    /// of the half inside (the position stays exact), as at other collapsed sides.
    pub(super) fn jacobian(&self, x: DVec2) -> DMat2 {
        let t = &self.tri;
        let to_ab = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse();
        if !self.collapsed {
            return DMat2::from_cols(DVec2::ONE, self.side()) * to_ab;
        }
        let ab = self.coordinates(x);
        let (alpha, beta) = (ab.x.min(1.0 - 1e-6), ab.y.clamp(0.0, 1.0));
        let (p, dp) = pinch_depth(alpha, beta);
        let side = self.side();
        DMat2::from_cols(
            side * (beta * dp.x) - DVec2::ONE * dp.x,
            side * (p + beta * dp.y) - DVec2::ONE * dp.y,
        ) * to_ab
    }

    /// The node parameter of chart point `x`, if the half holds it (`slack` outside).
    pub(super) fn locate(&self, x: DVec2, slack: f64) -> Option<DVec2> {
        let ab = self.coordinates(x);
        if self.collapsed {
            let inside = ab.min_element() >= -slack && ab.max_element() <= 1.0 + slack;
            let ab = ab.clamp(DVec2::ZERO, DVec2::ONE);
            return inside.then(|| self.collapsed_node(ab).clamp(DVec2::ZERO, DVec2::ONE));
        }
        let inside = ab.x >= -slack && ab.y >= -slack && ab.x + ab.y <= 1.0 + slack;
        let st = DVec2::ONE * ab.x + self.side() * ab.y;
        inside.then(|| st.clamp(DVec2::ZERO, DVec2::ONE))
    }

    /// Barycentric minimum of `x` (positive strictly inside).
    pub(super) fn inside(&self, x: DVec2) -> f64 {
        let ab = self.coordinates(x);
        if self.collapsed {
            return ab.min_element().min(1.0 - ab.max_element());
        }
        ab.x.min(ab.y).min(1.0 - ab.x - ab.y)
    }

    /// The node parameter of a collapsed half's (α, β) ([`pinch_depth`]): on the sharp
    /// edge (β = 0) the affine map α·(1, 1), bit for bit (b's half has it there); on the
    /// cage edge (α = 0) p = 1 exactly, so β·side, as before.
    fn collapsed_node(&self, ab: DVec2) -> DVec2 {
        let (alpha, beta) = (ab.x, ab.y);
        if beta == 0.0 {
            return DVec2::ONE * alpha;
        }
        let p = pinch_depth(alpha, beta).0;
        DVec2::ONE * (1.0 - p) + self.side() * (beta * p)
    }

    /// The chart point of node parameter `st` on this half (`None` off it); at the
    /// collapsed corner (1,1) the sharp edge's midpoint.
    #[cfg(test)]
    fn chart_of(&self, st: DVec2) -> Option<DVec2> {
        let (alpha, rest) = if self.lead {
            (st.y, st.x - st.y)
        } else {
            (st.x, st.y - st.x)
        };
        let (alpha, beta) = if !self.collapsed {
            (alpha, rest)
        } else if alpha >= 1.0 {
            (1.0, 0.0)
        } else if rest == 0.0 {
            (alpha, 0.0)
        } else {
            // (s, t) = (1 − p)·(1, 1) + β·p·side, p = (1 − α)^E(β) ([`pinch_depth`]).
            let p = 1.0 - alpha;
            let beta = rest / p;
            (1.0 - p.powf(1.0 / pinch_exponent(beta)), beta)
        };
        let t = &self.tri;
        (rest >= 0.0).then(|| t[0] + (t[1] - t[0]) * alpha + (t[2] - t[0]) * beta)
    }
}

/// How far a collapsed half's exponent falls from the sharp edge to the boundary edge
/// ([`pinch_depth`]): 1 − κ with κ = 0.9, the exponent on the boundary edge.
const PINCH_FALL: f64 = 0.1;

/// The power of (1 − β) in [`pinch_depth`]'s exponent: its fall is 8 × [`PINCH_FALL`]
/// per unit of β at the sharp edge, and nearly all of it within ¼ of the sharp edge.
const PINCH_POWER: i32 = 8;

/// The distance p from the pinch corner (1,1), along the node's diagonal, of a collapsed
/// half's node point at (α, β), and (∂p/∂α, ∂p/∂β): p = (1 − α)^E(β) with
/// E = 1 − c·(1 − (1 − β)⁸), c = [`PINCH_FALL`]: E = 1 on the sharp edge (β = 0), so
/// the sharp edge keeps the affine map it shares with the other face, and p = 1 on the
/// cage edge (α = 0), which it shares with the face across. Inside, a column (α fixed)
/// runs deeper towards the corner as it nears the sharp edge: the pair contracts by
/// only 0.927 per level across the edge while the parameter halves, so with p = 1 − α
/// (the affine map) the column's image ran nearly along the sharp edge's limit there and
/// its angle around the pinch fell again; with p falling as (1 − α)^E it keeps turning
/// (docs/tessellation.md, "A dart edge whose face touches the boundary").
fn pinch_depth(alpha: f64, beta: f64) -> (f64, DVec2) {
    let w = 1.0 - beta;
    let e = 1.0 - PINCH_FALL * (1.0 - w.powi(PINCH_POWER));
    let de = -PINCH_FALL * PINCH_POWER as f64 * w.powi(PINCH_POWER - 1);
    let l = (1.0 - alpha).ln();
    let p = (e * l).exp();
    (p, DVec2::new(-e * p / (1.0 - alpha), de * p * l))
}

/// The exponent E(β) of [`pinch_depth`].
#[cfg(test)]
fn pinch_exponent(beta: f64) -> f64 {
    1.0 - PINCH_FALL * (1.0 - (1.0 - beta).powi(PINCH_POWER))
}

/// Whether the darts of `base` are ones the evaluation handles: an interior vertex
/// whose sharp edge ends in a dart at its other end too, the edge's two faces having no
/// other sharp edge and no corner vertex (at valence 3 the dart's V-face collapses:
/// `FaceLevelOne::dart_three_regions`); or one whose sharp edge ends at a corner vertex
/// ([`dart_to_corner_refusal`]) or at a crease vertex, the end of a sharp chain
/// ([`dart_chain_refusal`]); or one whose one face has the boundary edge opposite it
/// ([`dart_edge_at_boundary_supported`]).
pub(super) fn darts_supported_on(base: &crate::subdiv::level::Level) -> bool {
    (0..base.topo.vertex_count() as u32)
        .filter(|&v| base.rule[v as usize] == Rule::Dart)
        .all(|v| dart_refusal(base, v).is_none())
}

/// Why [`darts_supported_on`] refuses dart `v` (`None`: taken), for the survey of the
/// darts still refused (docs/tessellation.md, "Not done", *Darts*).
pub(super) fn dart_refusal(base: &crate::subdiv::level::Level, v: u32) -> Option<&'static str> {
    let t = &base.topo;
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    if t.is_boundary_vertex(v) {
        return Some("dart on the boundary");
    }
    if t.vertex_ring(v).len() < 3 {
        return Some("dart of valence < 3");
    }
    let Some(&e) = t.vertex_edges(v).iter().find(|&&e| sharp(e)) else {
        return Some("dart without a sharp edge");
    };
    let [a, b] = t.edge_vertices(e);
    let other = if a == v { b } else { a };
    if base.rule[other as usize] == Rule::Corner {
        return dart_to_corner_refusal(base, v, e, other);
    }
    if base.rule[other as usize] == Rule::Crease {
        return dart_chain_refusal(base, v, e);
    }
    if base.rule[other as usize] != Rule::Dart {
        return Some("sharp edge to a vertex of another rule");
    }
    let plain = t.edge_faces(e).all(|f| {
        t.face_edges(f as usize).filter(|&x| sharp(x)).count() == 1
            && t.face(f as usize)
                .iter()
                .all(|&w| base.rule[w as usize] != Rule::Corner)
    });
    (!plain && !dart_edge_at_boundary_supported(base, e))
        .then_some("dart to dart: a face with another sharp edge or a corner vertex")
}

/// An isolated dart edge `e` one ring from the boundary: both ends interior darts of
/// valence ≥ 4, both faces quads without corner vertices, one of them with no other sharp
/// edge and the other with exactly one, a boundary edge opposite `e` (grid_quads' `6 7`;
/// docs/tessellation.md, "A dart edge whose face touches the boundary"). The cover's
/// tiling check and `CornerPairStar::supported` decide the rest.
fn dart_edge_at_boundary_supported(base: &crate::subdiv::level::Level, e: u32) -> bool {
    let t = &base.topo;
    let sharp = |x: u32| base.edge_sharpness[x as usize] > 0.0;
    let [p, q] = t.edge_vertices(e);
    let interior = |v: u32| !t.is_boundary_vertex(v) && t.vertex_ring(v).len() >= 4;
    if t.is_boundary_edge(e) || !interior(p) || !interior(q) {
        return false;
    }
    let mut others = Vec::new();
    for f in t.edge_faces(e) {
        let f = f as usize;
        if t.face_size(f) != 4
            || t.face(f)
                .iter()
                .any(|&w| base.rule[w as usize] == Rule::Corner)
        {
            return false;
        }
        others.extend(t.face_edges(f).filter(|&x| x != e && sharp(x)));
    }
    let &[x] = others.as_slice() else {
        return false;
    };
    let [xp, xq] = t.edge_vertices(x);
    t.is_boundary_edge(x) && ![p, q].contains(&xp) && ![p, q].contains(&xq)
}

/// A dart `v` whose sharp edge `e` ends at the corner vertex `other` (on
/// fan_disk_crease's decayed cage: the centre's spoke, whose boundary end is a corner of
/// three sharp edges): taken when v is interior of valence 4 or more and both faces of e
/// are triangles or quads (a triangle beside a quad too) whose other sharp edge is their
/// edge at `other` (so all their sharp edges end at that corner, onto which they
/// collapse), whose vertex beside `other` is a crease vertex (its sector between its two
/// sharp edges of two faces, this one and the one across its other edge, or of more:
/// then its level-1 crease point's crease sector holds the pair's face, [`SectorPair`];
/// its sharp edge to `other` the boundary or an interior sharp edge, as at a T-junction
/// of creases, whose corner `other` is interior: the rules are the same, measured)
/// and whose other vertices are no corner vertices; a quad's fourth corner, opposite
/// `other`, has no sharp edge (its node refines the pair from its side:
/// docs/tessellation.md, "A dart to a corner between quads"). The cover's tiling check
/// decides the rest ([`CornerPairStar`], `CreaseSector::supported`).
fn dart_to_corner_refusal(
    base: &crate::subdiv::level::Level,
    v: u32,
    e: u32,
    other: u32,
) -> Option<&'static str> {
    let t = &base.topo;
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    if t.vertex_ring(v).len() < 4 {
        return Some("dart to corner: dart of valence 3");
    }
    if t.is_boundary_edge(e) {
        return Some("dart to corner: the sharp edge on the boundary");
    }
    if let Some(refusal) = corner_triple_refusal(base, e, other) {
        return refusal;
    }
    if t.edge_faces(e)
        .any(|f| !(3..=4).contains(&t.face_size(f as usize)))
    {
        return Some("dart to corner: a face larger than a quad");
    }
    for f in t.edge_faces(e) {
        let verts = t.face(f as usize);
        let n = verts.len();
        let at = |w: u32| {
            verts
                .iter()
                .position(|&x| x == w)
                .expect("a vertex of the face")
        };
        let opposite = verts[(at(other) + 2) % n];
        let beside = [verts[(at(other) + 1) % n], verts[(at(other) + n - 1) % n]]
            .into_iter()
            .find(|&x| x != v)
            .expect("a third vertex");
        if base.rule[beside as usize] != Rule::Crease {
            return Some("dart to corner: the vertex beside the corner not a crease vertex");
        }
        if t.face_edges(f as usize).filter(|&x| sharp(x)).count() != 2
            || !t.face_edges(f as usize).all(|x| {
                let [p, q] = t.edge_vertices(x);
                !sharp(x) || p == other || q == other
            })
        {
            return Some("dart to corner: a face with a sharp edge not at the corner");
        }
        if !verts
            .iter()
            .all(|&w| w == other || base.rule[w as usize] != Rule::Corner)
        {
            return Some("dart to corner: a face with a second corner vertex");
        }
        if verts.len() == 4 && base.rule[opposite as usize] != Rule::Smooth {
            return Some("dart to corner: a quad's fourth corner not smooth");
        }
    }
    None
}

/// Whether dart edge `e` is one of two short creases meeting at the interior corner vertex
/// `other` (its only two sharp edges, both from darts, consecutive round it: a
/// [`PairThird`]'s triple; docs/tessellation.md, "Two short creases meeting at an interior
/// corner vertex"), and if so why it is refused (`Some(None)`: taken). Taken as measured:
/// the corner vertex interior of valence 4 or 5, the three faces of the creases quads and
/// the others at it quads or triangles (measured: one quad, or two triangles), the darts
/// interior of valence 4 or more, the middle face (with both sharp edges) and the two
/// faces beside it (one each) without other sharp edges or corner vertices and their other
/// corners smooth vertices. The cover's tiling check and `CornerPairStar::supported`
/// decide the rest.
fn corner_triple_refusal(
    base: &crate::subdiv::level::Level,
    e: u32,
    other: u32,
) -> Option<Option<&'static str>> {
    let t = &base.topo;
    let sharp = |x: u32| base.edge_sharpness[x as usize] > 0.0;
    let rule = |w: u32| base.rule[w as usize];
    let far = |x: u32| {
        let [p, q] = t.edge_vertices(x);
        if p == other {
            q
        } else {
            p
        }
    };
    let at_corner: Vec<u32> = t
        .vertex_edges(other)
        .iter()
        .copied()
        .filter(|&x| sharp(x))
        .collect();
    let &[e1, e2] = at_corner.as_slice() else {
        return None;
    };
    let e_other = if e1 == e { e2 } else { e1 };
    if ![e1, e2].contains(&e) || rule(far(e_other)) != Rule::Dart {
        return None;
    }
    let middle: Vec<usize> = t
        .edge_faces(e)
        .filter(|&f| t.face_edges(f as usize).any(|x| x == e_other))
        .map(|f| f as usize)
        .collect();
    let &[middle] = middle.as_slice() else {
        return None;
    };
    let refuse = |why: &'static str| Some(Some(why));
    if t.is_boundary_vertex(other)
        || !(4..=5).contains(&t.vertex_ring(other).len())
        || t.edge_faces(e)
            .chain(t.edge_faces(e_other))
            .any(|f| t.face_size(f as usize) != 4)
        || t.vertex_faces(other)
            .any(|f| !(3..=4).contains(&t.face_size(f as usize)))
    {
        return refuse(
            "two creases at a corner vertex: not an interior vertex of valence 4 or 5 with their \
             faces quads, the others quads or triangles",
        );
    }
    for x in [e, e_other] {
        let d = far(x);
        if t.is_boundary_vertex(d) || t.vertex_ring(d).len() < 4 || t.is_boundary_edge(x) {
            return refuse(
                "two creases at a corner vertex: a dart of valence 3 or on the boundary",
            );
        }
    }
    let faces: Vec<usize> = t
        .edge_faces(e)
        .chain(t.edge_faces(e_other))
        .map(|f| f as usize)
        .collect();
    for &f in &faces {
        let sharp_edges = t.face_edges(f).filter(|&x| sharp(x)).count();
        let want = if f == middle { 2 } else { 1 };
        let darts = [far(e), far(e_other)];
        let plain = t
            .face(f)
            .iter()
            .all(|&w| w == other || darts.contains(&w) || rule(w) == Rule::Smooth);
        if sharp_edges != want || !plain {
            return refuse("two creases at a corner vertex: a face with another feature");
        }
    }
    // The fourth face: no sharp edge, no other corner vertex.
    let fourth_plain = t.vertex_faces(other).all(|f| {
        let f = f as usize;
        faces.contains(&f)
            || (t.face_edges(f).all(|x| !sharp(x))
                && t.face(f)
                    .iter()
                    .all(|&w| w == other || rule(w) != Rule::Corner))
    });
    if !fourth_plain {
        return refuse("two creases at a corner vertex: a face with another feature");
    }
    Some(None)
}

/// Whether `v` is the interior corner vertex of two short creases that
/// [`corner_triple_refusal`] takes (the faces round it get the cone reparameterization).
pub(super) fn is_triple_corner(base: &crate::subdiv::level::Level, v: u32) -> bool {
    base.rule[v as usize] == Rule::Corner
        && base.topo.vertex_edges(v).iter().any(|&e| {
            base.edge_sharpness[e as usize] > 0.0 && corner_triple_refusal(base, e, v) == Some(None)
        })
}

/// The end edge `e` of a sharp chain at dart `v` (its other end a crease vertex): taken
/// when the dart is interior of valence ≥ 4 and the edge's two faces have no other sharp
/// edge and no corner vertex (docs/tessellation.md, "A sharp chain ending in a dart");
/// the cover's tiling check decides the rest.
fn dart_chain_refusal(base: &crate::subdiv::level::Level, v: u32, e: u32) -> Option<&'static str> {
    let t = &base.topo;
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    if t.vertex_ring(v).len() < 4 {
        return Some("chain end: dart of valence 3");
    }
    if t.is_boundary_edge(e) {
        return Some("chain end: the sharp edge on the boundary");
    }
    if !t
        .edge_faces(e)
        .all(|f| t.face_edges(f as usize).filter(|&x| sharp(x)).count() == 1)
    {
        return Some("chain end: a face with another sharp edge");
    }
    if !t.edge_faces(e).all(|f| {
        t.face(f as usize)
            .iter()
            .all(|&w| base.rule[w as usize] != Rule::Corner)
    }) {
        return Some("chain end: a face with a corner vertex");
    }
    None
}

/// How deep a [`CornerPairStar`] at a chain's end is refined: its faces contract by only
/// ¾ per level, and the radial chart around their limit (`chain_end_cone`: power 4,
/// radius 0.45) puts chart distance ρ at node distance ≈ 9·(ρ/0.45)⁴, so [`MAX_DEPTH`]
/// (2⁻²⁴) is reached 4e-3 of a side from it; 2⁻⁴⁰ at 2.5e-4, where the pair is
/// ¾⁴⁰ = 1e-5 of its size.
const CHAIN_END_DEPTH: usize = 40;

/// The two faces of an infinitely sharp edge from a dart to a corner vertex, each from
/// the dart end `d`: `a` leads with the edge (`a.p[1]` is the corner vertex), `b` ends
/// with it (`b.p[nb − 1]`). Its refinement is the pair of F-faces by the feature rules
/// (the corner vertex stays, crease points along the faces' other sharp edges) but at
/// `d`, whose child is the dart point, the mean of a's and b's smooth corner points
/// there. All their sharp edges end at the corner vertex, so both contract onto it: for
/// the triangles (d, corner, q) of fan_disk_crease's decayed cage the map of (d, q_a,
/// q_b) − corner is [[2/3, 1/12, 1/12], [0, 1/2, 0], [0, 0, 1/2]] (q's crease point is
/// the midpoint towards the corner), eigenvalues 2/3, 1/2, 1/2.
///
/// With `far_dart` the far end is a dart too, and one of the two faces has a boundary
/// edge opposite the dart edge (docs/tessellation.md, "A dart edge whose face touches the
/// boundary"): the far end's child is then the mean of a's and b's smooth corner points
/// there as well, and the pair contracts onto that boundary edge's midpoint.
#[derive(Clone, Debug)]
struct CornerPair {
    a: FeatureFace,
    b: FeatureFace,
    far_dart: bool,
    /// The common limit of both faces ([`CornerPair::new`]), the same for every child.
    limit: DVec3,
    /// The surface's normal there, at a chain's end (at a corner vertex there is none;
    /// with `far_dart` the face is pinched there, and it has none either).
    normal: Option<DVec3>,
    /// Two short creases meeting at an interior corner vertex ([`PairThird`]): the face
    /// across the second sharp edge, whose dart end is a corner of a or b.
    third: Option<Box<PairThird>>,
}

/// The third face of a [`CornerPair`] round an interior corner vertex P between two
/// short creases d₁–P and d₂–P (docs/tessellation.md, "Two short creases meeting at an
/// interior corner vertex"): one of a, b (the middle face) holds both sharp edges, and
/// its corner `at` (face b when `at.0`) is the second dart d₂, whose sharp edge to P is
/// also an edge of `face`, seen from d₂ (its corner 0). The triple refines by
/// [`CornerPair::child`]'s rule with the second dart point the mean of the middle face's
/// and the third face's smooth corner points at d₂, and contracts onto P by
/// (19 + √73)/32 = 0.860750 per level (`interior_corner_triple_measured`).
#[derive(Clone, Debug)]
struct PairThird {
    face: FeatureFace,
    at: (bool, usize),
}

/// How deep a [`CornerPairStar`] with a third face ([`PairThird`]) is refined: its faces
/// contract onto the corner vertex by only 0.860750 per level, so to 1e-10 of their size
/// after ⌈ln 10⁻¹⁰ / ln 0.860750⌉ = 154 levels, as at a cone point of quads.
pub(super) const TRIPLE_DEPTH: usize = 154;

impl CornerPair {
    /// The pair of faces `a`, `b` with their common limit: the corner vertex; at the end
    /// of a sharp chain (the edge's far end a crease vertex, not pinned) the pair refined
    /// until it is 1e-15 of its size (it contracts by ¾ per level, docs/tessellation.md,
    /// "A sharp chain ending in a dart"), and the normal there: the two faces' Newell
    /// normals once the pair is 1e-6 of its size (its shape is then its two leading
    /// modes', ¾ across the edge and (15 + √33)/32 along it, to (½ / 0.656)^48 ≈ 2e-6;
    /// smaller, the rounding of the positions takes over). With `far_dart` (the far end a
    /// dart too, a boundary edge opposite it) the limit is that boundary edge's midpoint:
    /// its crease points are Chaikin's, which keeps it, and everything else contracts onto
    /// it (by 0.927 per level).
    fn new(a: FeatureFace, b: FeatureFace, far_dart: bool) -> CornerPair {
        let mut pair = CornerPair {
            a,
            b,
            far_dart,
            limit: DVec3::ZERO,
            normal: None,
            third: None,
        };
        if pair.a.pinned[1] {
            pair.limit = pair.a.p[1];
            return pair;
        }
        if far_dart {
            if let Some(&(in_b, i)) = pair.other_sharp_edges().first() {
                let f = pair.face(in_b);
                pair.limit = (f.p[i] + f.p[(i + 1) % f.p.len()]) * 0.5;
                return pair;
            }
        }
        let points = |p: &CornerPair| p.a.p.iter().chain(&p.b.p).copied().collect::<Vec<_>>();
        let size = |p: &CornerPair| {
            let pts = points(p);
            let c = centroid(&pts);
            pts.iter().map(|q| q.distance(c)).fold(0.0, f64::max)
        };
        let start = size(&pair);
        let mut deep = pair.clone();
        let mut normal = None;
        for _ in 0..400 {
            let now = size(&deep);
            if normal.is_none() && now <= start * 1e-6 {
                let c = centroid(&points(&deep));
                normal =
                    (newell_normal(&deep.a.p, c) + newell_normal(&deep.b.p, c)).try_normalize();
            }
            if now <= start * 1e-15 {
                break;
            }
            deep = deep.child();
        }
        pair.limit = centroid(&points(&deep));
        pair.normal = normal;
        pair
    }

    /// The dart end's child: the mean of a's and b's smooth corner points there.
    fn dart_point(&self) -> DVec3 {
        (corner_point(&self.a.p, 0) + corner_point(&self.b.p, 0)) * 0.5
    }

    fn child(&self) -> CornerPair {
        let dart = self.dart_point();
        let far = self.far_dart.then(|| self.far_dart_point());
        let second = self.second_dart_point();
        let refine = |f: &FeatureFace, far_at: usize, in_b: bool| {
            let (mut corners, sharp) = f_face_corners(f);
            corners[0] = (dart, CornerKind::Smooth);
            if let Some(far) = far {
                corners[far_at] = (far, CornerKind::Smooth);
            }
            if let (Some(third), Some(second)) = (&self.third, second) {
                if third.at.0 == in_b {
                    corners[third.at.1] = (second, CornerKind::Smooth);
                }
            }
            feature_face(&corners, &sharp)
        };
        let third = self.third.as_ref().zip(second).map(|(third, second)| {
            let (mut corners, sharp) = f_face_corners(&third.face);
            corners[0] = (second, CornerKind::Smooth);
            Box::new(PairThird {
                face: feature_face(&corners, &sharp),
                at: third.at,
            })
        });
        CornerPair {
            a: refine(&self.a, 1, false),
            b: refine(&self.b, self.b.p.len() - 1, true),
            far_dart: self.far_dart,
            limit: self.limit,
            normal: self.normal,
            third,
        }
    }

    /// The second dart end's child when the pair has a third face ([`PairThird`]): the
    /// mean of the middle face's and the third face's smooth corner points there.
    fn second_dart_point(&self) -> Option<DVec3> {
        let third = self.third.as_ref()?;
        let (in_b, i) = third.at;
        Some((corner_point(&self.face(in_b).p, i) + corner_point(&third.face.p, 0)) * 0.5)
    }

    /// How deep its stars are refined ([`eval_corner_pair_star`]).
    fn depth(&self) -> usize {
        if self.third.is_some() {
            TRIPLE_DEPTH
        } else if self.a.pinned[1] || self.far_dart {
            MAX_DEPTH
        } else {
            CHAIN_END_DEPTH
        }
    }

    /// How close to the node corner (1, 1), in each node parameter, a point is taken as
    /// the pair's limit ([`eval_corner_pair_star`]): 1e-12, but 0 with a third face, whose
    /// cone reparameterization around the corner vertex puts chart points 10⁻⁴ of a side
    /// from it 1e-14 of the node from its corner (only the corner itself is the limit).
    fn limit_snap(&self) -> f64 {
        if self.third.is_some() {
            0.0
        } else {
            1e-12
        }
    }

    /// The far end's child when it is a dart: the mean of a's and b's smooth corner
    /// points there.
    fn far_dart_point(&self) -> DVec3 {
        (corner_point(&self.a.p, 1) + corner_point(&self.b.p, self.b.p.len() - 1)) * 0.5
    }

    /// The pair's sharp edges other than the dart edge, as (face in b, first corner).
    fn other_sharp_edges(&self) -> Vec<(bool, usize)> {
        let (na, nb) = (self.a.p.len(), self.b.p.len());
        let in_a = (1..na).filter(|&i| self.a.sharp[i]).map(|i| (false, i));
        let in_b = (0..nb - 1).filter(|&i| self.b.sharp[i]).map(|i| (true, i));
        in_a.chain(in_b).collect()
    }

    /// A dart-to-dart pair whose one other sharp edge (a boundary edge) shares no corner
    /// with the dart edge, both faces quads: the configuration measured
    /// (`dart_boundary_pair_measured`: the map's eigenvalues 1, ¾ ± √2/8, ½, ⅜ ± √2/16).
    fn is_boundary_pair(&self) -> bool {
        let (na, nb) = (self.a.p.len(), self.b.p.len());
        let others = self.other_sharp_edges();
        let apart = |&(in_b, i): &(bool, usize)| {
            if in_b {
                i != 0 && i + 1 != nb - 1
            } else {
                i != 1 && (i + 1) % na != 0
            }
        };
        self.far_dart
            && na == 4
            && nb == 4
            && self.a.sharp[0]
            && self.b.sharp[nb - 1]
            && self.a.p[0] == self.b.p[0]
            && self.a.p[1] == self.b.p[nb - 1]
            && others.len() == 1
            && others.iter().all(apart)
            && !self.a.pinned.iter().chain(&self.b.pinned).any(|&p| p)
    }

    /// Face `a` (else `b`) of the pair.
    fn face(&self, in_b: bool) -> &FeatureFace {
        if in_b {
            &self.b
        } else {
            &self.a
        }
    }

    /// The child of corner `at` of the pair's slot, seen from the dart end (`corner` =
    /// `None`): the dart point, the child of b's second corner, or of a's last; or seen
    /// from corner `o` of a (b when `in_b`): the child of that face's corner there, the
    /// dart point at its corner 0.
    fn corner_child(&self, corner: Option<(bool, usize)>, at: Seen) -> Option<(DVec3, CornerKind)> {
        let Some((in_b, o)) = corner else {
            return match at {
                Seen::First => Some((self.dart_point(), CornerKind::Smooth)),
                Seen::Second => feature_corner(&self.b, 1),
                Seen::Last => feature_corner(&self.a, self.a.p.len() - 1),
            };
        };
        let f = self.face(in_b);
        let n = f.p.len();
        let t = match at {
            Seen::First => o,
            Seen::Second => (o + 1) % n,
            Seen::Last => (o + n - 1) % n,
        };
        if t == 0 {
            return Some((self.dart_point(), CornerKind::Smooth));
        }
        if self
            .third
            .as_ref()
            .is_some_and(|third| third.at == (in_b, t))
        {
            return Some((self.second_dart_point()?, CornerKind::Smooth));
        }
        let far_at = if in_b { n - 1 } else { 1 };
        if self.far_dart && t == far_at {
            return Some((self.far_dart_point(), CornerKind::Smooth));
        }
        feature_corner(f, t)
    }
}

/// The node of the dart end of a [`CornerPair`], in node layout (V, E_lead, the pair,
/// E_trail) as a [`PairStar`] with `corner` = `None`, but the other slots are
/// [`FeatureFace`]s (next to the corner vertex its E-faces hold sharp edges: chords of
/// the crease vertices beside it). Refined towards the pair it stays such a node, with
/// the corner vertex as its (1,1) anchor; towards the others it is a feature node
/// ([`eval_feature`]).
///
/// At the end of a sharp chain (the edge's far end a crease vertex) the same node holds
/// the dart end, and the nodes of a's and b's smooth corners are such stars too with
/// `corner` = `Some((in_b, o))`: the node vertex is corner `o` of a (of b when `in_b`),
/// slot 2 that face, the other slots feature faces (the E-face next to the crease
/// vertex holds its chord).
#[derive(Clone, Debug)]
pub(super) struct CornerPairStar {
    faces: [FeatureFace; 3],
    pair: CornerPair,
    corner: Option<(bool, usize)>,
}

impl CornerPairStar {
    /// Slot `j` (0, 1, 3) of the node layout.
    fn slot(&self, j: usize) -> &FeatureFace {
        &self.faces[if j == 3 { 2 } else { j }]
    }

    /// The child of corner `at` of slot `j` ([`feature_corner`]; the pair's by its rule).
    fn corner_child(&self, j: usize, at: Seen) -> Option<(DVec3, CornerKind)> {
        if j == 2 {
            return self.pair.corner_child(self.corner, at);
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
    ///
    /// [`feature_child`]: super::features::feature_child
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
                corner: self.corner,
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
            self.pair.limit,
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
        let third_ok = self.pair.third.as_ref().is_none_or(|third| {
            let (in_b, i) = third.at;
            let (f, g) = (self.pair.face(in_b), &third.face);
            let n = g.p.len();
            // The second dart: a corner of the middle face with one sharp edge, to the
            // corner vertex, and corner 0 of the third face, whose only sharp edge that is.
            i != 0
                && f.p.get(i) == g.p.first()
                && !f.pinned[i]
                && pair_ok(g)
                && g.pinned.iter().filter(|&&p| p).count() == 1
                && g.sharp.iter().filter(|&&s| s).count() == 1
                && (g.sharp[0] && g.pinned[1] || g.sharp[n - 1] && g.pinned[n - 1])
        });
        if self.anchors().is_none()
            || !third_ok
            || !pair_ok(&self.pair.a)
            || !pair_ok(&self.pair.b)
            || self.pair.a.p[1] != self.pair.b.p[self.pair.b.p.len() - 1]
            || !self.pair.a.sharp[0]
            || !self.pair.b.sharp[self.pair.b.p.len() - 1]
        {
            return false;
        }
        if let Some((in_b, o)) = self.corner {
            // A smooth corner of its face, whose corner count refinement keeps.
            let f = self.pair.face(in_b);
            let child = self.pair.child();
            let n = f.p.len();
            if o == 0
                || self
                    .pair
                    .third
                    .as_ref()
                    .is_some_and(|third| third.at == (in_b, o))
                || f.pinned[o]
                || f.sharp[o]
                || f.sharp[(o + n - 1) % n]
                || child.face(in_b).p.len() != n
            {
                return false;
            }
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
/// node takes over), or to [`MAX_DEPTH`] ([`CHAIN_END_DEPTH`] at a chain's end, not
/// at a dart edge's pinch at the boundary;
/// bilinear between the anchors; the corner (1,1) itself is the pair's limit).
pub(super) fn eval_corner_pair_star(
    root: &CornerPairStar,
    uv: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    eval_corner_pair_star_to(root, uv, root.pair.depth())
}

/// [`eval_corner_pair_star`] refined to `depth` at most.
pub(super) fn eval_corner_pair_star_to(
    root: &CornerPairStar,
    mut uv: DVec2,
    depth: usize,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    if (DVec2::ONE - uv).max_element() <= root.pair.limit_snap() {
        // Derivatives 2⁻²¹ of the node towards its centre along the diagonal, as at the
        // pair's limit of [`eval_pair_star`], and the normal there at a corner vertex (a
        // chain's end has its own); the position is the pair's limit.
        let inside = DVec2::ONE - DVec2::splat(0.5f64.powi(21));
        let (_, du, dv, normal) = eval_corner_pair_star_to(root, inside, depth)?;
        return Some((root.pair.limit, du, dv, root.pair.normal.or(normal)));
    }
    let mut jac = DMat2::IDENTITY;
    let mut owned: Option<CornerPairStar> = None;
    for d in 1..depth {
        let star = owned.as_ref().unwrap_or(root);
        let (k, child_uv, step) = pick_quadrant(uv);
        jac = step * jac;
        match star.child(k)? {
            Ok(next) => {
                owned = Some(next);
                uv = child_uv;
            }
            Err(feature) => {
                let (p, pu, pv, normal) = eval_feature(&feature, child_uv, depth - d)?;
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

/// A face of a [`CornerPair`] as the first (`slot` 0) or last (`slot` 2) face of a
/// crease sector ([`CreaseSector`]): that of the crease point of the vertex beside the
/// corner vertex, when that vertex has three or more faces between its sharp edges
/// (docs/tessellation.md, "A dart to a corner between quads"). The crease point is
/// corner `o` of the pair's a (of b when `in_b`); the sector refines that face by the
/// pair's rule (its dart corner's child is the dart point), and the sector of its child
/// holds the pair's child.
///
/// [`CreaseSector`]: super::features::CreaseSector
#[derive(Clone, Debug)]
pub(super) struct SectorPair {
    pair: CornerPair,
    slot: usize,
    corner: (bool, usize),
}

impl SectorPair {
    /// Which face of the sector is the pair's.
    pub(super) fn slot(&self) -> usize {
        self.slot
    }

    /// The pair's face from the crease point.
    fn face(&self) -> Option<FeatureFace> {
        let (in_b, o) = self.corner;
        let f = self.pair.face(in_b);
        starting_at(f, *f.p.get(o)?)
    }

    /// Whether `f` is the pair's face from the crease point, and refinement keeps the
    /// face's corner count (the crease point then stays corner `o`).
    pub(super) fn holds(&self, f: &FeatureFace) -> bool {
        let (in_b, o) = self.corner;
        let n = self.pair.face(in_b).p.len();
        let same = self
            .face()
            .is_some_and(|g| g.p == f.p && g.pinned == f.pinned && g.sharp == f.sharp);
        same && o != 0 && self.pair.child().face(in_b).p.len() == n
    }

    /// The F-face of the pair's face from the crease point's child, and the children of
    /// the crease point, of the corner after it and of the one before it
    /// ([`CornerPair::corner_child`]).
    pub(super) fn f_face(&self) -> Option<(FeatureFace, [(DVec3, CornerKind); 3])> {
        let corner = Some(self.corner);
        let at = |seen: Seen| self.pair.corner_child(corner, seen);
        let children = [at(Seen::First)?, at(Seen::Second)?, at(Seen::Last)?];
        let child = self.child();
        Some((child.face()?, children))
    }

    /// The pair refined once, seen from the crease point's child.
    pub(super) fn child(&self) -> SectorPair {
        SectorPair {
            pair: self.pair.child(),
            slot: self.slot,
            corner: self.corner,
        }
    }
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

    /// The rule at the far end of level-1 dart point `c`'s sharp edge.
    fn dart_edge_far_rule(&self, c: u32) -> Option<Rule> {
        let (l1, t1) = (&self.one.level, &self.one.level.topo);
        let h = *t1
            .vertex_ring(c)
            .iter()
            .find(|&&h| l1.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0)?;
        Some(l1.rule[t1.half_edge(t1.next(h)).origin as usize])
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
        let other = t1.half_edge(twin).face as usize;
        let sharp_in = |f: usize| {
            t1.face_half_edges(f)
                .filter(|&h| l1.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0)
                .count()
        };
        if sharp_in(other) != 1 {
            // A face of the edge touches the boundary: `dart_boundary_half`'s pair.
            return None;
        }
        let pair = DartPair {
            a: self.positions_from(g, d)?,
            b: self.positions_from(other, d)?,
        };
        Some((pair, d))
    }

    /// The node of smooth corner child `y` as a [`PairStar`], if its F-face is a face of
    /// a dart edge.
    pub(super) fn pair_node(&self, y: u32) -> Option<PairStar> {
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

    /// The node of smooth corner child `y` as a [`CornerPairStar`] with a corner, if its
    /// F-face is a face of the end edge of a sharp chain (from a dart to a crease vertex).
    pub(super) fn chain_pair_node(&self, y: u32) -> Option<CornerPairStar> {
        self.end_pair_node(y, Rule::Crease)
    }

    /// The node of smooth corner child `y` as a [`CornerPairStar`] with a corner, if its
    /// F-face is a face of a sharp edge from a dart to a corner vertex (a quad's smooth
    /// corner opposite the corner vertex: docs/tessellation.md, "A dart to a corner
    /// between quads").
    pub(super) fn corner_pair_node(&self, y: u32) -> Option<CornerPairStar> {
        self.end_pair_node(y, Rule::Corner)
    }

    /// [`FaceLevelOne::chain_pair_node`] (`far` a crease vertex: the F-face's one sharp
    /// edge) and [`FaceLevelOne::corner_pair_node`] (`far` a corner vertex: the F-face's
    /// sharp edge from a dart to it; its other sharp edge ends there too).
    fn end_pair_node(&self, y: u32, far: Rule) -> Option<CornerPairStar> {
        let ring = self.ring(y)?;
        let (pair, in_b) = self.end_pair(ring[2], far)?;
        self.corner_pair_star(ring, y, pair, in_b)
    }

    /// The node of smooth corner child `y` (its faces `ring`, the F-face `ring[2]` the
    /// pair's face a, or b where `in_b`) as a [`CornerPairStar`] with a corner at `y`,
    /// if supported.
    fn corner_pair_star(
        &self,
        ring: [usize; 4],
        y: u32,
        pair: CornerPair,
        in_b: bool,
    ) -> Option<CornerPairStar> {
        let o = pair
            .face(in_b)
            .p
            .iter()
            .position(|&x| x == self.one.positions[y as usize])?;
        let star = CornerPairStar {
            faces: [
                self.face_at(ring[0], y).0,
                self.face_at(ring[1], y).0,
                self.face_at(ring[3], y).0,
            ],
            pair,
            corner: Some((in_b, o)),
        };
        star.supported(3).then_some(star)
    }

    /// The crease sector `ring` of level-1 crease point `c` (its faces [a, m, b]) as a
    /// [`SectorPair`], if its a or b is a face of a sharp edge from a dart to a corner
    /// vertex.
    pub(super) fn sector_pair(&self, ring: [usize; 3], c: u32) -> Option<Box<SectorPair>> {
        let at = self.one.positions[c as usize];
        [0, 2].into_iter().find_map(|slot| {
            let (pair, in_b) = self.end_pair(ring[slot], Rule::Corner)?;
            let o = pair.face(in_b).p.iter().position(|&x| x == at)?;
            Some(Box::new(SectorPair {
                pair,
                slot,
                corner: (in_b, o),
            }))
        })
    }

    /// The [`CornerPair`] of level-1 face `g` if g is a face of the end edge of a sharp
    /// chain (`far` a crease vertex: g's one sharp edge) or of a sharp edge from a dart
    /// to a corner vertex (`far` a corner vertex: its other sharp edges end there too),
    /// and whether g is the pair's b.
    fn end_pair(&self, g: usize, far: Rule) -> Option<(CornerPair, bool)> {
        let (l1, t1) = (&self.one.level, &self.one.level.topo);
        let rule = |v: u32| l1.rule[v as usize];
        let ends = |h: u32| (t1.half_edge(h).origin, t1.half_edge(t1.next(h)).origin);
        let sharp: Vec<u32> = t1
            .face_half_edges(g)
            .filter(|&h| l1.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0)
            .collect();
        let h = if far == Rule::Crease {
            let &[h] = sharp.as_slice() else {
                return None;
            };
            h
        } else {
            *sharp.iter().find(|&&h| {
                let (p, q) = ends(h);
                (rule(p), rule(q)) == (Rule::Dart, far) || (rule(p), rule(q)) == (far, Rule::Dart)
            })?
        };
        let twin = t1.half_edge(h).twin;
        if twin == INVALID {
            return None;
        }
        let (p, q) = ends(h);
        let other = t1.half_edge(twin).face as usize;
        // g leads with the edge from the dart (it is a), or ends with it (it is b).
        let (d, g_a, g_b, in_b) = match (rule(p), rule(q)) {
            (Rule::Dart, r) if r == far => (p, g, other, false),
            (r, Rule::Dart) if r == far => (q, other, g, true),
            _ => return None,
        };
        let (a, b) = (self.face_at(g_a, d).0, self.face_at(g_b, d).0);
        let pair = CornerPair::new(a, b, false);
        Some((self.with_third(pair, g_a, g_b, d), in_b))
    }

    /// `pair`, the level-1 faces `g_a`, `g_b` from dart `d`, with its third face
    /// ([`PairThird`]) where a's edge after the corner vertex (b's before it) is a second
    /// sharp edge from it to a dart: the face across that edge, from that dart.
    fn with_third(&self, mut pair: CornerPair, g_a: usize, g_b: usize, d: u32) -> CornerPair {
        let (l1, t1) = (&self.one.level, &self.one.level.topo);
        for (in_b, g) in [(false, g_a), (true, g_b)] {
            let verts = t1.face(g);
            let n = verts.len();
            let Some(start) = verts.iter().position(|&v| v == d) else {
                continue;
            };
            if n < 4 {
                continue;
            }
            let order: Vec<u32> = (0..n).map(|k| verts[(start + k) % n]).collect();
            // The second dart's corner and the index of its sharp edge to the corner.
            let (i, k) = if in_b { (n - 2, n - 2) } else { (2, 1) };
            if !pair.face(in_b).sharp[k] || l1.rule[order[i] as usize] != Rule::Dart {
                continue;
            }
            let Some(h) = t1
                .face_half_edges(g)
                .find(|&h| t1.half_edge(h).origin == order[k])
            else {
                continue;
            };
            let twin = t1.half_edge(h).twin;
            if twin == INVALID {
                continue;
            }
            let face = self.face_at(t1.half_edge(twin).face as usize, order[i]).0;
            pair.third = Some(Box::new(PairThird {
                face,
                at: (in_b, i),
            }));
            return pair;
        }
        pair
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
    pub(super) fn dart_three_regions(
        &self,
        base: &crate::subdiv::level::Level,
        h0: u32,
    ) -> Option<(Vec<DartHalf>, Vec<FeatureNode>)> {
        let one = &self.one;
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
            collapsed: false,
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
        let walked = self.faces_around(y, 3)?;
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

    /// Cage corner `h0` of this face as a dart half sees it, from the five level-1 faces
    /// `ring` around the dart point (F(a), E_trail, V, E_lead, F(b)): its vertex, its
    /// sharp edge and its other edge in this face, and whether this face is b's; `None`
    /// unless this face is a or b and ring[2] is the vertex's V-face.
    fn dart_corner(
        &self,
        base: &crate::subdiv::level::Level,
        h0: u32,
        ring: &[usize],
    ) -> Option<DartCorner> {
        let (one, t0) = (&self.one, &base.topo);
        let v = t0.half_edge(h0).origin;
        let (lead_edge, trail_edge) = (t0.half_edge(h0).edge, t0.half_edge(t0.prev(h0)).edge);
        let sharp0 = |e: u32| base.edge_sharpness[e as usize] > 0.0;
        let (edge, other) = if sharp0(lead_edge) {
            (lead_edge, trail_edge)
        } else {
            (trail_edge, lead_edge)
        };
        let lead = match (one.origins[ring[0]], one.origins[ring[4]]) {
            (FaceOrigin::Face(f), _) if f as usize == self.face => false,
            (_, FaceOrigin::Face(f)) if f as usize == self.face => true,
            _ => return None,
        };
        let v_face =
            matches!(one.origins[ring[2]], FaceOrigin::Vertex { vertex, .. } if vertex == v);
        v_face.then_some(DartCorner {
            v,
            edge,
            other,
            lead,
        })
    }

    /// The part in this face of the node of dart point `c` (level 1, at cage corner `h0`
    /// of this face), if c has the five faces F(a), E_trail, V, E_lead, F(b).
    pub(super) fn dart_half(
        &self,
        base: &crate::subdiv::level::Level,
        h0: u32,
        c: u32,
    ) -> Option<DartHalf> {
        let one = &self.one;
        // Around c across entering edges: F(a), E_trail, V, E_lead, F(b), back to F(a).
        let ring = self.dart_ring(c, 5)?;
        let g_a = ring[0];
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
        let DartCorner {
            v,
            edge,
            other,
            lead,
        } = self.dart_corner(base, h0, &ring)?;
        // The side slot's E-face is that of this face's other edge at the vertex.
        let side = if lead { ring[3] } else { ring[1] };
        if one.origins[side] != FaceOrigin::Edge(other) {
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
            collapsed: false,
        })
    }

    /// The part in this face of the node of dart point `c` (level 1, at cage corner `h0`
    /// of this face) whose sharp edge ends at a corner vertex ([`CornerPair`]), if c has
    /// the five faces F(a), E_trail, V, E_lead, F(b). The node's (1,1) anchor is the
    /// corner vertex, and its side slot's E-face is anchored at the face's third vertex
    /// (the chord of that crease vertex), so the half is the whole cage triangle
    /// (vertex, corner vertex, third vertex), split from the other face's half along
    /// the sharp edge.
    pub(super) fn dart_corner_half(
        &self,
        base: &crate::subdiv::level::Level,
        h0: u32,
        c: u32,
    ) -> Option<DartHalf> {
        let one = &self.one;
        let t0 = &base.topo;
        let ring = self.dart_ring(c, 5)?;
        if self.dart_edge_far_rule(c)? == Rule::Dart {
            // Two darts: `dart_half`'s or `dart_boundary_half`'s pair.
            return None;
        }
        let (g_a, g_b) = (ring[0], ring[4]);
        let face = |g: usize| self.face_at(g, c);
        let (a, b) = (face(g_a).0, face(g_b).0);
        let nb = b.p.len();
        // The far end pinned (a corner vertex) or not (a crease vertex: a sharp chain).
        let pinned = a.pinned[1];
        if a.p[0] != one.positions[c as usize]
            || !a.sharp[0]
            || !b.sharp[nb - 1]
            || b.pinned[nb - 1] != pinned
        {
            return None;
        }
        let DartCorner {
            v,
            edge,
            other,
            lead,
        } = self.dart_corner(base, h0, &ring)?;
        let [p, q] = t0.edge_vertices(edge);
        let corner = if p == v { q } else { p };
        let side = if lead { ring[3] } else { ring[1] };
        let star = CornerPairStar {
            faces: [face(ring[2]).0, face(ring[3]).0, face(ring[1]).0],
            pair: self.with_third(CornerPair::new(a, b, false), g_a, g_b, c),
            corner: None,
        };
        if !star.supported(3) {
            return None;
        }
        // At a chain's end the pair's limit sits at the sharp edge's midpoint, and the
        // side slot is the plain E-face of the face's other edge, as for two darts.
        let tri = if pinned {
            [self.vertex_uv(v)?, self.vertex_uv(corner)?, face(side).1?]
        } else {
            if one.origins[side] != FaceOrigin::Edge(other) {
                return None;
            }
            [
                self.vertex_uv(v)?,
                self.edge_uv(edge)?,
                self.edge_uv(other)?,
            ]
        };
        Some(DartHalf {
            star: HalfStar::Corner(Box::new(star)),
            tri,
            lead,
            collapsed: false,
        })
    }

    /// The part in this face of the node of dart point `c` (level 1, at cage corner `h0`
    /// of this face) whose sharp edge ends in a dart too while one of its two faces has
    /// a boundary edge opposite it ([`CornerPair`] with `far_dart`), if c has the five
    /// faces F(a), E_trail, V, E_lead, F(b). The node's (1,1) anchor is that boundary
    /// edge's midpoint. In the face without the boundary edge the half is the dart
    /// pair's triangle (vertex, sharp edge's midpoint, midpoint of the face's other edge);
    /// in the face with it the side slot's E-face is anchored at the boundary vertex (the
    /// chord of that crease vertex) and the half is the collapsed parallelogram (vertex,
    /// sharp edge's midpoint, boundary edge's midpoint, boundary vertex): the face's
    /// limit is two curved triangles, pinched where the dart edge's limit touches the
    /// boundary (docs/tessellation.md, "A dart edge whose face touches the boundary").
    pub(super) fn dart_boundary_half(
        &self,
        base: &crate::subdiv::level::Level,
        h0: u32,
        c: u32,
    ) -> Option<DartHalf> {
        let one = &self.one;
        let t0 = &base.topo;
        let ring = self.dart_ring(c, 5)?;
        let face = |g: usize| self.face_at(g, c);
        let pair = CornerPair::new(face(ring[0]).0, face(ring[4]).0, true);
        if pair.a.p[0] != one.positions[c as usize] || !pair.is_boundary_pair() {
            return None;
        }
        let DartCorner {
            v,
            edge,
            other,
            lead,
        } = self.dart_corner(base, h0, &ring)?;
        let side = if lead { ring[3] } else { ring[1] };
        // This face's F-face: b when its half leads, else a.
        let touches = pair
            .other_sharp_edges()
            .iter()
            .any(|&(in_b, _)| in_b == lead);
        let star = CornerPairStar {
            faces: [face(ring[2]).0, face(ring[3]).0, face(ring[1]).0],
            pair,
            corner: None,
        };
        if !star.supported(3) {
            return None;
        }
        let (vertex, mid) = (self.vertex_uv(v)?, self.edge_uv(edge)?);
        let tri = if touches {
            // The boundary edge of this cage face (opposite the sharp edge) must be the
            // parallelogram's fourth side.
            let side_uv = face(side).1?;
            let boundary = t0
                .face_edges(self.face)
                .find(|&x| x != edge && base.edge_sharpness[x as usize] > 0.0)?;
            let far = self.edge_uv(boundary)?;
            if (mid + side_uv - vertex - far).length() > 1e-12 {
                return None;
            }
            [vertex, mid, side_uv]
        } else {
            if one.origins[side] != FaceOrigin::Edge(other) {
                return None;
            }
            [vertex, mid, self.edge_uv(other)?]
        };
        Some(DartHalf {
            star: HalfStar::Corner(Box::new(star)),
            tri,
            lead,
            collapsed: touches,
        })
    }

    /// The node of smooth corner child `y` as a [`CornerPairStar`] with a corner, if its
    /// F-face is the face of a dart edge without the boundary edge of
    /// [`Self::dart_boundary_half`]'s pair (seen from the dart at the origin of the F-face's
    /// sharp half-edge).
    pub(super) fn boundary_pair_node(&self, y: u32) -> Option<CornerPairStar> {
        let (l1, t1) = (&self.one.level, &self.one.level.topo);
        let ring = self.ring(y)?;
        let g = ring[2];
        let sharp: Vec<u32> = t1
            .face_half_edges(g)
            .filter(|&h| l1.edge_sharpness[t1.half_edge(h).edge as usize] > 0.0)
            .collect();
        let &[h] = sharp.as_slice() else {
            return None;
        };
        let twin = t1.half_edge(h).twin;
        if twin == INVALID {
            return None;
        }
        let (d, e) = (t1.half_edge(h).origin, t1.half_edge(t1.next(h)).origin);
        if l1.rule[d as usize] != Rule::Dart || l1.rule[e as usize] != Rule::Dart {
            return None;
        }
        let pair = CornerPair::new(
            self.face_at(g, d).0,
            self.face_at(t1.half_edge(twin).face as usize, d).0,
            true,
        );
        if !pair.is_boundary_pair() {
            return None;
        }
        self.corner_pair_star(ring, y, pair, false)
    }
}

// Which darts users' cages hit that are still refused, and why; which are exact: test code.
#[cfg(test)]
#[path = "dart_survey.rs"]
mod dart_survey;

/// The chart points of a cover's regions at node parameters i/2^m, j/2^m (each region
/// once): its pair nodes, its plain nodes where `with_nodes`, and its dart halves (the
/// node parameter mapped onto the half's chart triangle, on the half's side of the
/// diagonal). The dart tests check the limit points these stand for.
#[cfg(test)]
fn dyadic_charts(cover: &super::features::FeatureCover, m: usize, with_nodes: bool) -> Vec<DVec2> {
    let k = 1usize << m;
    let mut charts = Vec::new();
    for i in 0..=k {
        for j in 0..=k {
            let st = DVec2::new(i as f64, j as f64) / k as f64;
            for p in &cover.pairs {
                charts.push(p.node.at(st));
            }
            if with_nodes {
                for n in &cover.nodes {
                    charts.push(n.at(st));
                }
            }
            charts.extend(cover.darts.iter().filter_map(|d| d.chart_of(st)));
        }
    }
    charts
}

/// The chart points of a cover's crease sectors at the dyadic points of their triangles,
/// tri[0] + (i·(tri[1] − tri[0]) + j·(tri[2] − tri[0]))/2^m, i + j ≤ 2^m: the anchors of
/// the level-(1 + m) faces the sector's nodes and sectors refine into (its own faces are
/// level 1).
#[cfg(test)]
fn sector_dyadic_charts(cover: &super::features::FeatureCover, m: usize) -> Vec<DVec2> {
    let k = 1usize << m;
    let mut charts = Vec::new();
    for c in &cover.sectors {
        let t = &c.tri;
        for i in 0..=k {
            for j in 0..=k - i {
                let (a, b) = (i as f64 / k as f64, j as f64 / k as f64);
                charts.push(t[0] + (t[1] - t[0]) * a + (t[2] - t[0]) * b);
            }
        }
    }
    charts
}

#[cfg(test)]
mod dart_tests {
    use super::*;
    use crate::subdiv::doo_sabin::face_limit;
    use crate::subdiv::doo_sabin_eval::features::{cover_sample, feature_cover_memo};
    use crate::subdiv::surface::SubdivSurface;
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

    use crate::subdiv::surface::level_two_diagonal as diagonal;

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
                    let charts = dyadic_charts(cover, m, !cover.darts.is_empty());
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
            assert_regions_meet_inside_their_faces(name, &s, 100);
        }
    }
}

/// Inside each face with dart halves, every region (crease sectors too) holding a point of
/// another region's side (17 points per side) gives it the same position (to 1e-12 of the bbox
/// diagonal), at more than `min_shared` such points.
#[cfg(test)]
fn assert_regions_meet_inside_their_faces(
    name: &str,
    s: &crate::subdiv::surface::SubdivSurface,
    min_shared: usize,
) {
    use super::features::feature_cover_memo;
    let diag = crate::subdiv::surface::level_two_diagonal(s);
    let (mut worst, mut shared) = (0.0f64, 0);
    for f in 0..s.base_level().topo.face_count() {
        let Some(cover) = feature_cover_memo(s, f).as_ref() else {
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
        for c in &cover.sectors {
            sides.extend((0..3).map(|k| (c.tri[k], c.tri[(k + 1) % 3])));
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
                        found.push(p.star.eval(st).unwrap().0);
                    }
                }
                for c in &cover.sectors {
                    if c.barycentric(x).min_element() >= -1e-9 {
                        found.push(super::features::eval_sector(c, x).unwrap().0);
                    }
                }
                for d in &cover.darts {
                    if let Some(st) = d.locate(x, 1e-9) {
                        found.push(match &d.star {
                            HalfStar::Pair(star) => eval_pair_star(star, st).0,
                            HalfStar::Plain(star) => eval_node(star, st, 2).0,
                            HalfStar::Corner(star) => eval_corner_pair_star(star, st).unwrap().0,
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
    eprintln!("{name}: {shared} points on shared sides, regions {worst:e} of the diagonal apart");
    assert!(shared > min_shared, "{name}: {shared}");
    assert!(worst < 1e-12, "{name}: {worst:e}");
}

#[cfg(test)]
mod dart_measurements {
    use super::*;
    use crate::subdiv::doo_sabin_eval::features::feature_cover_memo;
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
                            p.star.eval(if k == 0 { DVec2::ONE } else { st }).unwrap();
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
pub(super) mod dart_corner_tests {
    use super::*;
    use crate::subdiv::doo_sabin::face_limit;
    use crate::subdiv::doo_sabin_eval::features::{cover_sample, feature_cover_memo};
    use crate::subdiv::surface::SubdivSurface;
    use crate::subdiv::Scheme;

    fn fan() -> SubdivSurface {
        crate::subdiv::surface::corpus_surface("fan_disk_crease", Scheme::DooSabin)
            .into_exact()
            .unwrap_or_else(|_| panic!("fan_disk_crease: no exact evaluation"))
    }

    use crate::subdiv::surface::level_two_diagonal as diagonal;

    /// The sharp edge of `base`'s one dart, from the dart to a corner vertex.
    pub(super) fn dart_edge(base: &crate::subdiv::level::Level) -> u32 {
        let t = &base.topo;
        let d = (0..t.vertex_count() as u32)
            .find(|&v| base.rule[v as usize] == Rule::Dart)
            .unwrap();
        let e = *t
            .vertex_edges(d)
            .iter()
            .find(|&&e| base.edge_sharpness[e as usize] > 0.0)
            .unwrap();
        let [p, q] = t.edge_vertices(e);
        assert_eq!(base.rule[(p ^ q ^ d) as usize], Rule::Corner);
        e
    }

    /// The limit points level `level` knows exactly: centroids of faces without sharp
    /// edges or corner vertices (with their cos/sin-mask normals), midpoints of sharp
    /// edges whose ends are no corner vertices (Chaikin keeps them), corner vertices.
    pub(super) fn known_points(
        s: &SubdivSurface,
        level: usize,
    ) -> (Vec<DVec3>, Vec<(DVec3, DVec3)>) {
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

    /// Samples compared with the limit points of [`known_points`]: at `corner` (bit for
    /// bit), nearest a centroid (its distance and the normals' angle), or nearest another
    /// known point (a sharp-edge midpoint or a corner vertex; its distance).
    #[derive(Clone, Copy, Default)]
    pub(super) struct KnownTally {
        pub(super) count: usize,
        pub(super) at_corner: usize,
        /// Centroids: the largest distance (of the diagonal) and normals' angle (rad).
        pub(super) worst: f64,
        pub(super) worst_angle: f64,
        /// Other known points: how many, and the largest distance (of the diagonal).
        pub(super) others: usize,
        pub(super) worst_other: f64,
    }

    impl KnownTally {
        /// Counts one sample (position, ∂u, ∂v, normal), with `known` and `centroids` as
        /// [`known_points`] gives them and `diag` the diagonal.
        pub(super) fn add(
            &mut self,
            (p, du, dv, normal): (DVec3, DVec3, DVec3, Option<DVec3>),
            corner: DVec3,
            known: &[DVec3],
            centroids: &[(DVec3, DVec3)],
            diag: f64,
        ) {
            self.count += 1;
            if p == corner {
                self.at_corner += 1;
                return;
            }
            let nearest = known
                .iter()
                .map(|q| q.distance(p))
                .fold(f64::INFINITY, f64::min);
            let centroid = centroids
                .iter()
                .map(|(c, n)| (c.distance(p), n))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match centroid {
                Some((d, n)) if d <= nearest => {
                    self.worst = self.worst.max(d / diag);
                    let got = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                    let turn = got.cross(*n).length().atan2(got.dot(*n));
                    self.worst_angle = self.worst_angle.max(turn);
                }
                _ => {
                    self.worst_other = self.worst_other.max(nearest / diag);
                    self.others += 1;
                }
            }
        }

        /// Prints the tally of `what` (samples known at `level`) and asserts more than 100
        /// samples, some at the corner, and the worst centroid, other point (of the
        /// diagonal) and normal angle (rad) below `limits`.
        pub(super) fn assert_within(&self, what: &str, level: usize, limits: [f64; 3]) {
            let Self {
                count,
                at_corner,
                worst,
                worst_angle,
                others,
                worst_other,
            } = *self;
            eprintln!(
                "{what}: {count} dyadic points of level {level}: {at_corner} at the corner \
                 vertex, centroids to {worst:.1e} of the diagonal with normals to \
                 {worst_angle:.1e} rad, {others} other known points to {worst_other:.1e}"
            );
            assert!(count > 100 && at_corner > 0, "{what}: {count}, {at_corner}");
            assert!(worst < limits[0], "{what}: {worst:e}");
            assert!(worst_other < limits[1], "{what}: {worst_other:e}");
            assert!(worst_angle < limits[2], "{what}: {worst_angle:e} rad");
        }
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
        for f in 0..s.base_level().topo.face_count() {
            assert!(feature_cover_memo(&s, f).as_ref().unwrap().pairs.is_empty());
        }
        assert_dyadic_points_are_known_limit_points("fan_disk_crease", &s);
    }

    /// [`dart_corner_dyadic_points_are_known_limit_points`] on `s`: the faces with a
    /// dart-to-corner half or a dart vertex.
    pub(super) fn assert_dyadic_points_are_known_limit_points(name: &str, s: &SubdivSurface) {
        let diag = diagonal(s);
        let t = &s.base_level().topo;
        for m in 1..=4usize {
            let (known, centroids) = known_points(s, 2 + m);
            let mut tally = KnownTally::default();
            // The far end of the dart's sharp edge.
            let base = s.base_level();
            let [p, q] = t.edge_vertices(dart_edge(base));
            let corner = s.base_positions()[if base.rule[p as usize] == Rule::Corner {
                p
            } else {
                q
            } as usize];
            for f in 0..t.face_count() {
                let cover = feature_cover_memo(s, f).as_ref().unwrap();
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
                let mut charts = dyadic_charts(cover, m, true);
                charts.extend(sector_dyadic_charts(cover, m));
                for x in charts {
                    let sample = cover_sample(cover, x, DMat2::IDENTITY).unwrap();
                    tally.add(sample, corner, &known, &centroids, diag);
                }
            }
            // Along the boundary the anchors are the depth-24 nodes' sharp-edge
            // midpoints (Chaikin keeps the midpoint, in rounding).
            tally.assert_within(&format!("{name} m = {m}"), 2 + m, [1e-14, 1e-12, 1e-10]);
        }
    }

    /// Normals towards the corner vertex along rays into it, in both halves (run by hand:
    /// `--ignored --nocapture`).
    #[test]
    #[ignore]
    fn dart_corner_normals_towards_the_corner() {
        let quads = super::dart_corner_quad_tests::CAGES
            .map(|(name, tags)| (name, super::dart_corner_quad_tests::with_tags(name, tags)));
        for (name, s) in [("fan_disk_crease", fan())].into_iter().chain(quads) {
            eprintln!("{name}");
            dart_corner_normals_on(&s);
        }
    }

    fn dart_corner_normals_on(s: &SubdivSurface) {
        for f in 0..s.base_level().topo.face_count() {
            let cover = feature_cover_memo(s, f).as_ref().unwrap();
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
                let corner = star.pair.limit;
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
                    assert_eq!(pair.limit, corner);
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

/// A sharp chain ending in a dart (docs/tessellation.md, "A sharp chain ending in a
/// dart"): an open chain of
/// two or more infinitely sharp edges whose ends are darts, on torus_quads (every vertex
/// of valence 4) and grid_quads. What the end edge (dart d, crease vertex c) and its two
/// faces refine into, against `SubdivSurface::refine`, and the evaluation's regions at
/// the limit points they stand for.
#[cfg(test)]
mod dart_chain_tests {
    use super::*;
    use crate::subdiv::level::Level;
    use crate::subdiv::surface::SubdivSurface;
    use crate::subdiv::{Options, Scheme};

    fn with_tags(name: &str, tags: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin))
    }

    /// The two faces of a chain's end edge from the dart d to the crease vertex c, each in
    /// face order from d: a = (d, c, …), b = (d, …, c). Their refinement is their F-faces:
    /// smooth corner points but at d (the dart point, the mean of a's and b's smooth
    /// corner points there, as for [`DartPair`]) and at c (the crease point ¾c + ¼d, where
    /// `DartPair` has its second dart point), so it is again such a pair: a linear map of
    /// its nA + nB − 2 points into itself.
    #[derive(Clone, Debug)]
    struct EndPair {
        a: Vec<DVec3>,
        b: Vec<DVec3>,
    }

    impl EndPair {
        fn child(&self) -> EndPair {
            let nb = self.b.len();
            let (mut a, mut b) = (corner_points(&self.a), corner_points(&self.b));
            let d = (a[0] + b[0]) * 0.5;
            let c = self.a[1] * 0.75 + self.a[0] * 0.25;
            (a[0], a[1], b[0], b[nb - 1]) = (d, c, d, c);
            EndPair { a, b }
        }

        /// The pair's distinct points: a, then b without d and c.
        fn points(&self) -> Vec<DVec3> {
            let nb = self.b.len();
            self.a.iter().chain(&self.b[1..nb - 1]).copied().collect()
        }

        fn with_points(&self, p: &[DVec3]) -> EndPair {
            let (na, nb) = (self.a.len(), self.b.len());
            let mut b = vec![p[0]];
            b.extend_from_slice(&p[na..na + nb - 2]);
            b.push(p[1]);
            EndPair {
                a: p[..na].to_vec(),
                b,
            }
        }

        fn size(&self, x: DVec3) -> f64 {
            self.points()
                .iter()
                .map(|q| q.distance(x))
                .fold(0.0, f64::max)
        }

        /// Refined until it is 1e-15 of its size: the common limit of both faces.
        fn limit(&self) -> DVec3 {
            let start = self.size(centroid(&self.a));
            let mut pair = self.clone();
            while pair.size(centroid(&pair.a)) > start * 1e-15 {
                pair = pair.child();
            }
            centroid(&pair.points())
        }
    }

    /// The end pair at dart `d` of `level`.
    fn end_pair(level: &Level, positions: &[DVec3], d: u32) -> EndPair {
        let t = &level.topo;
        let sharp = |e: u32| level.edge_sharpness[e as usize] > 0.0;
        let e = *t.vertex_edges(d).iter().find(|&&e| sharp(e)).unwrap();
        let [p, q] = t.edge_vertices(e);
        let c = if p == d { q } else { p };
        let from_d = |f: u32| {
            let vs = t.face(f as usize);
            let k = vs.iter().position(|&v| v == d).unwrap();
            (0..vs.len())
                .map(|i| vs[(k + i) % vs.len()])
                .collect::<Vec<u32>>()
        };
        let (mut a, mut b) = (None, None);
        for f in t.edge_faces(e) {
            let vs = from_d(f);
            let pts: Vec<DVec3> = vs.iter().map(|&v| positions[v as usize]).collect();
            if vs[1] == c {
                a = Some(pts);
            } else {
                assert_eq!(*vs.last().unwrap(), c);
                b = Some(pts);
            }
        }
        EndPair {
            a: a.unwrap(),
            b: b.unwrap(),
        }
    }

    /// The dyadic points i/2^m of every region of `s`'s feature covers
    /// ([`dyadic_charts`]) as the limit points the level-(2 + m) refinement knows
    /// ([`known_limit_points`]): each is counted at the nearest of one of `limits` (or
    /// within `limit_slack` of the diagonal of one), a centroid's limit (with its normal)
    /// or a sharp-edge midpoint or corner vertex, and the worst distances of each kind are
    /// kept, relative to the diagonal.
    pub(super) struct DyadicTally {
        /// The refinement level the points are known at (2 + m).
        pub(super) level: usize,
        pub(super) count: usize,
        pub(super) at_limit: usize,
        pub(super) worst_limit: f64,
        pub(super) worst_centroid: f64,
        pub(super) worst_angle: f64,
        pub(super) worst_other: f64,
    }

    impl DyadicTally {
        pub(super) fn of(s: &SubdivSurface, m: usize, limits: &[DVec3], limit_slack: f64) -> Self {
            use crate::subdiv::doo_sabin_eval::features::{cover_sample, feature_cover_memo};
            let diag = diagonal(s);
            let (centroids, others) = known_limit_points(s, 2 + m);
            let mut tally = DyadicTally {
                level: 2 + m,
                count: 0,
                at_limit: 0,
                worst_limit: 0.0,
                worst_centroid: 0.0,
                worst_angle: 0.0,
                worst_other: 0.0,
            };
            let nearest = |points: &mut dyn Iterator<Item = &DVec3>, p: DVec3| {
                points.map(|q| q.distance(p)).fold(f64::INFINITY, f64::min)
            };
            for f in 0..s.base_level().topo.face_count() {
                let Some(cover) = feature_cover_memo(s, f).as_ref() else {
                    continue;
                };
                for x in dyadic_charts(cover, m, true) {
                    let (p, du, dv, normal) = cover_sample(cover, x, DMat2::IDENTITY).unwrap();
                    tally.count += 1;
                    let limit = nearest(&mut limits.iter(), p);
                    let other = nearest(&mut others.iter(), p);
                    let centroid = centroids
                        .iter()
                        .map(|(c, n)| (c.distance(p), n))
                        .min_by(|a, b| a.0.total_cmp(&b.0))
                        .unwrap();
                    if limit <= other.min(centroid.0) || limit < limit_slack * diag {
                        tally.at_limit += 1;
                        tally.worst_limit = tally.worst_limit.max(limit / diag);
                    } else if centroid.0 <= other {
                        tally.worst_centroid = tally.worst_centroid.max(centroid.0 / diag);
                        let got = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                        let n = centroid.1;
                        let turn = got.cross(*n).length().atan2(got.dot(*n));
                        tally.worst_angle = tally.worst_angle.max(turn);
                    } else {
                        tally.worst_other = tally.worst_other.max(other / diag);
                    }
                }
            }
            tally
        }

        /// More than 100 points, some at a limit, every kind exact to rounding.
        pub(super) fn assert_known(&self, m: usize) {
            assert!(
                self.count > 100 && self.at_limit > 0,
                "{} {}",
                self.count,
                self.at_limit
            );
            assert!(
                self.worst_centroid < 1e-14,
                "m = {m}: {:e}",
                self.worst_centroid
            );
            assert!(self.worst_limit < 1e-14, "m = {m}: {:e}", self.worst_limit);
            assert!(self.worst_other < 1e-12, "m = {m}: {:e}", self.worst_other);
            assert!(
                self.worst_angle < 1e-10,
                "m = {m}: {:e} rad",
                self.worst_angle
            );
        }
    }

    impl std::fmt::Display for DyadicTally {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(
                f,
                "{} dyadic points of level {}: {} at a limit (to {:e}), centroids to {:e} of \
                 the diagonal with normals to {:e} rad, sharp-edge midpoints and corners to {:e}",
                self.count,
                self.level,
                self.at_limit,
                self.worst_limit,
                self.worst_centroid,
                self.worst_angle,
                self.worst_other
            )
        }
    }

    /// The limit points the level-`level` refinement of `s` knows exactly: the centroids'
    /// limits (`face_limit`) of faces without sharp edges, with the midpoints of sharp
    /// edges between crease vertices (Chaikin keeps them) and the corner vertices.
    pub(super) fn known_limit_points(
        s: &SubdivSurface,
        level: usize,
    ) -> (Vec<(DVec3, DVec3)>, Vec<DVec3>) {
        use crate::subdiv::doo_sabin::face_limit;
        let (refined, positions) = s.refine(level);
        let t = &refined.topo;
        let sharp = |e: u32| refined.edge_sharpness[e as usize] > 0.0;
        let rule = |v: u32| refined.rule[v as usize];
        let mut centroids = Vec::new();
        for f in 0..t.face_count() {
            if !t.face_edges(f).any(sharp) {
                let pts: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                centroids.push(face_limit(&pts));
            }
        }
        let mut others: Vec<DVec3> = (0..t.edge_count() as u32)
            .filter(|&e| sharp(e))
            .filter_map(|e| {
                let [p, q] = t.edge_vertices(e);
                let plain = |v: u32| !matches!(rule(v), Rule::Dart | Rule::Corner);
                (plain(p) && plain(q))
                    .then(|| (positions[p as usize] + positions[q as usize]) * 0.5)
            })
            .collect();
        others.extend(
            (0..t.vertex_count() as u32)
                .filter(|&v| rule(v) == Rule::Corner)
                .map(|v| positions[v as usize]),
        );
        (centroids, others)
    }

    /// The matrix of a linear refinement map on one coordinate, by columns: `child(None)`
    /// the child's points, `child(Some(k))` those with point k moved by ⅛ along x (the
    /// map is affine, so the difference over ⅛ is column k exactly where ⅛ and 8 are).
    pub(super) fn map_matrix(
        n: usize,
        child: impl Fn(Option<usize>) -> Vec<DVec3>,
    ) -> Vec<Vec<f64>> {
        let from = child(None);
        let columns: Vec<Vec<f64>> = (0..n)
            .map(|k| {
                child(Some(k))
                    .iter()
                    .zip(&from)
                    .map(|(p, q)| (p.x - q.x) * 8.0)
                    .collect()
            })
            .collect();
        (0..n)
            .map(|i| (0..n).map(|k| columns[k][i]).collect())
            .collect()
    }

    /// How far det(m − λI) is from ∏(μ − λ) over `spectrum`, the largest difference at
    /// nine λ from −0.3 to 1.38: m's characteristic polynomial against the one of the
    /// spectrum written out.
    pub(super) fn spectrum_error(m: &[Vec<f64>], spectrum: &[f64]) -> f64 {
        (0..9)
            .map(|i| {
                let l = -0.3 + 0.21 * i as f64;
                let want: f64 = spectrum.iter().map(|&mu| mu - l).product();
                (char_det(m, l) - want).abs()
            })
            .fold(0.0, f64::max)
    }

    /// det(m − λI) by Gaussian elimination with partial pivoting.
    pub(super) fn char_det(m: &[Vec<f64>], lambda: f64) -> f64 {
        let n = m.len();
        let mut a: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| m[i][j] - if i == j { lambda } else { 0.0 })
                    .collect()
            })
            .collect();
        let mut det = 1.0;
        for i in 0..n {
            let p = (i..n)
                .max_by(|&r, &s| a[r][i].abs().total_cmp(&a[s][i].abs()))
                .unwrap();
            if p != i {
                a.swap(p, i);
                det = -det;
            }
            det *= a[i][i];
            if a[i][i] == 0.0 {
                return 0.0;
            }
            let pivot = a[i].clone();
            for row in &mut a[i + 1..] {
                let k = row[i] / pivot[i];
                for (x, p) in row[i..].iter_mut().zip(&pivot[i..]) {
                    *x -= k * p;
                }
            }
        }
        det
    }

    /// The chain cages of the measurement below.
    const CHAINS: [(&str, &str); 4] = [
        ("torus_quads", "t crease 3/1/0 0 6 12 inf\n"),
        ("torus_quads", "t crease 3/1/0 0 1 2 inf\n"),
        ("torus_quads", "t crease 4/1/0 0 6 12 18 inf\n"),
        ("grid_quads", "t crease 3/1/0 11 12 13 inf\n"),
    ];

    use crate::subdiv::surface::level_two_diagonal as diagonal;

    /// Every region of every face with a feature cover, sampled at the dyadic points
    /// i/2^m of its node parameter (m = 1…3) at the chart point its cover gives it, is a
    /// limit point the level-(2 + m) refinement knows exactly: a centroid of a face
    /// without a sharp edge (with its cos/sin-mask normal), a midpoint of a sharp edge
    /// without a dart or corner vertex (Chaikin keeps it), a corner vertex, or a chain
    /// end's limit (the end pair of the cage refined to 1e-15 by the rule written out
    /// here).
    #[test]
    fn dart_chain_dyadic_points_are_known_limit_points() {
        for (name, tags) in CHAINS {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name} {tags}");
            let base = s.base_level();
            let ends: Vec<DVec3> = (0..base.topo.vertex_count() as u32)
                .filter(|&v| base.rule[v as usize] == Rule::Dart)
                .map(|d| end_pair(base, s.base_positions(), d).limit())
                .collect();
            assert_eq!(ends.len(), 2);
            for m in 1..=3usize {
                let tally = DyadicTally::of(&s, m, &ends, 0.0);
                eprintln!("{name} {} m = {m}: {tally}", tags.trim());
                tally.assert_known(m);
            }
        }
    }

    /// Near a chain end's limit X (the end edge's midpoint in both faces' charts): the
    /// surface's distance from X against the chart distance ρ along rays into each face
    /// of the end edge (its growth exponent between consecutive ρ), and the normal's
    /// turn: along each ray (from ρ to ρ/10) and across rays and faces at the smallest ρ.
    /// Run with `cargo test --release --lib dart_chain_near_the_end -- --ignored
    /// --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn dart_chain_near_the_end_measured() {
        use super::super::features::{feature_sample, FaceLevelOne};
        let angle = |a: DVec3, b: DVec3| a.cross(b).length().atan2(a.dot(b));
        for (name, tags) in CHAINS {
            let s = with_tags(name, tags);
            let diag = diagonal(&s);
            let base = s.base_level();
            let t = &base.topo;
            eprintln!("{name} {}", tags.trim());
            for d in (0..t.vertex_count() as u32).filter(|&v| base.rule[v as usize] == Rule::Dart) {
                let x = end_pair(base, s.base_positions(), d).limit();
                let e = *t
                    .vertex_edges(d)
                    .iter()
                    .find(|&&e| base.edge_sharpness[e as usize] > 0.0)
                    .unwrap();
                let mut last_normals = Vec::new();
                for f in t.edge_faces(e) {
                    let f = f as usize;
                    let m = FaceLevelOne::new(&s, f).edge_uv(e).unwrap();
                    let (p_at, _, _, n_at) = feature_sample(&s, f, None, m).unwrap();
                    let inward = (DVec2::splat(0.5) - m).normalize();
                    let along = inward.perp();
                    eprintln!(
                        "  dart {d} face {f}: X at chart {m:?}, evaluated {:.1e} off, normal there {:?}",
                        p_at.distance(x) / diag,
                        n_at.map(|n| n.normalize())
                    );
                    for deg in [10.0f64, 45.0, 90.0, 135.0, 170.0] {
                        let th = deg.to_radians();
                        let dir = along * th.cos() + inward * th.sin();
                        let mut line = String::new();
                        let mut previous: Option<(f64, f64, DVec3)> = None;
                        let mut turn = String::new();
                        for k in 1..=12 {
                            let rho = 10f64.powf(-0.5 * k as f64);
                            let (p, du, dv, normal) =
                                feature_sample(&s, f, None, m + dir * rho).unwrap();
                            let n = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                            let dist = p.distance(x) / diag;
                            if let Some((r0, d0, n0)) = previous {
                                let expo = (dist / d0).ln() / (rho / r0).ln();
                                line += &format!(" {expo:.3}");
                                turn += &format!(" {:.3}", angle(n, n0));
                            }
                            previous = Some((rho, dist, n));
                            if k == 12 {
                                last_normals.push((f, deg, n));
                                line += &format!(" | dist at 1e-6: {dist:.2e}");
                            }
                        }
                        eprintln!("    ray {deg:>3}°: exponents{line}");
                        eprintln!("             normal turn per half-decade{turn}");
                    }
                }
                let mut spread = 0.0f64;
                for (i, a) in last_normals.iter().enumerate() {
                    for b in &last_normals[i + 1..] {
                        spread = spread.max(angle(a.2, b.2));
                    }
                }
                // The pair's own normal at X.
                let f0 = t.edge_faces(e).next().unwrap() as usize;
                let cover = super::super::features::feature_cover_memo(&s, f0)
                    .as_ref()
                    .unwrap();
                let pair_normal = cover
                    .darts
                    .iter()
                    .find_map(|h| match &h.star {
                        HalfStar::Corner(star) => star.pair.normal,
                        _ => None,
                    })
                    .unwrap();
                let off = last_normals
                    .iter()
                    .map(|(_, _, n)| angle(*n, pair_normal))
                    .fold(0.0, f64::max);
                eprintln!(
                    "  dart {d}: normals at ρ = 1e-6, largest angle between rays {spread:.3} rad, \
                     from the pair's normal {pair_normal:.4?} {off:.3} rad"
                );
            }
        }
    }

    /// Run with `cargo test --release --lib dart_chain -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn dart_chain_end_measured() {
        let root3 = 33f64.sqrt();
        let spectrum = [
            1.0,
            0.75,
            (15.0 + root3) / 32.0,
            0.5,
            0.375,
            (15.0 - root3) / 32.0,
        ];
        // The flat grid is symmetric about the end edge's perpendicular bisector: there
        // the limit is the end edge's midpoint, and Chaikin's end keeps it.
        for (name, tags, end_moves) in [
            ("torus_quads", "t crease 3/1/0 0 6 12 inf\n", true),
            ("torus_quads", "t crease 3/1/0 0 1 2 inf\n", true),
            ("torus_quads", "t crease 4/1/0 0 6 12 18 inf\n", true),
            ("grid_quads", "t crease 3/1/0 11 12 13 inf\n", false),
        ] {
            let s = with_tags(name, tags);
            eprintln!("{name} {}", tags.trim());
            eprintln!("  exact: {}", s.has_exact_evaluation());
            let diag = diagonal(&s);
            let base = s.base_level();
            let darts: Vec<u32> = (0..base.topo.vertex_count() as u32)
                .filter(|&v| base.rule[v as usize] == Rule::Dart)
                .collect();
            assert_eq!(darts.len(), 2);
            for &d in &darts {
                let cage_pair = end_pair(base, s.base_positions(), d);
                let x = cage_pair.limit();

                // The pair's map: its matrix on one coordinate, its spectrum.
                let n = cage_pair.points().len();
                let columns: Vec<Vec<f64>> = (0..n)
                    .map(|k| {
                        let unit: Vec<DVec3> = (0..n)
                            .map(|i| DVec3::new(f64::from(u8::from(i == k)), 0.0, 0.0))
                            .collect();
                        let child = cage_pair.with_points(&unit).child().points();
                        child.iter().map(|p| p.x).collect()
                    })
                    .collect();
                let m: Vec<Vec<f64>> = (0..n)
                    .map(|i| (0..n).map(|k| columns[k][i]).collect())
                    .collect();
                let dets: Vec<f64> = spectrum.iter().map(|&l| char_det(&m, l)).collect();
                let off = char_det(&m, 0.9);
                eprintln!(
                    "  dart {d}: max |det(M − λ)| over the spectrum {:.1e} (at 0.9: {off:.1e})",
                    dets.iter().fold(0.0f64, |a, v| a.max(v.abs()))
                );
                assert_eq!(n, 6);
                assert!(dets.iter().all(|v| v.abs() < 1e-14), "{dets:?}");
                assert!(off.abs() > 1e-4);

                // The limit in closed form (regular quads; the left eigenvector of 1):
                // 5/16 d + 3/8 c + 1/16 (x₁ + y₂) + 3/32 (x₂ + y₁), x₁ (y₂) the vertex
                // of a (b) next to c, x₂ (y₁) next to d.
                let (a, b) = (&cage_pair.a, &cage_pair.b);
                let closed = a[0] * (5.0 / 16.0)
                    + a[1] * (3.0 / 8.0)
                    + (a[2] + b[2]) * (1.0 / 16.0)
                    + (a[3] + b[1]) * (3.0 / 32.0);
                eprintln!(
                    "  limit {x:.6?}: closed form to {:.1e} of the diagonal; from d {:.3}, from c {:.3}, from the edge's midpoint {:.3} of |dc|",
                    closed.distance(x) / diag,
                    x.distance(a[0]) / a[0].distance(a[1]),
                    x.distance(a[1]) / a[0].distance(a[1]),
                    x.distance((a[0] + a[1]) * 0.5) / a[0].distance(a[1]),
                );
                assert!(closed.distance(x) < 1e-12 * diag);

                // `CornerPair`'s rule (the feature rules but for the dart point) is the end
                // pair's when no corner is pinned: only its limit differs.
                let feature = |p: &[DVec3], sharp: usize| FeatureFace {
                    p: p.to_vec(),
                    pinned: vec![false; p.len()],
                    sharp: (0..p.len()).map(|i| i == sharp).collect(),
                };
                let mut by_features =
                    CornerPair::new(feature(a, 0), feature(b, b.len() - 1), false);
                let mut by_rule = cage_pair.clone();
                for _ in 0..6 {
                    (by_features, by_rule) = (by_features.child(), by_rule.child());
                    assert_eq!(
                        (&by_features.a.p, &by_features.b.p),
                        (&by_rule.a, &by_rule.b)
                    );
                }

                // The pair's rule is what `refine` does; the end pair and the dart point
                // converge to x, by ¾ (across) per level.
                let mut pair = cage_pair.clone();
                let mut dart = s.base_positions()[d as usize];
                let mut last = (pair.size(x), dart.distance(x));
                for level in 1..=6 {
                    pair = pair.child();
                    let (refined, positions) = s.refine(level);
                    let dl = (0..refined.topo.vertex_count() as u32)
                        .filter(|&v| refined.rule[v as usize] == Rule::Dart)
                        .min_by(|&p, &q| {
                            let dp = positions[p as usize].distance(pair.a[0]);
                            let dq = positions[q as usize].distance(pair.a[0]);
                            dp.total_cmp(&dq)
                        })
                        .unwrap();
                    dart = positions[dl as usize];
                    let measured = end_pair(&refined, &positions, dl);
                    let rule_gap = measured
                        .points()
                        .iter()
                        .zip(pair.points())
                        .map(|(p, q)| p.distance(q))
                        .fold(0.0, f64::max);
                    assert!(rule_gap < 1e-14 * diag, "{rule_gap}");
                    let now = (pair.size(x), dart.distance(x));
                    let mid = (measured.a[0] + measured.a[1]) * 0.5;
                    eprintln!(
                        "  level {level}: rule vs refine {:.1e}, pair size {:.3e} (×{:.4}), dart point to x {:.3e} (×{:.4}), end edge's midpoint to x {:.3e}",
                        rule_gap / diag,
                        now.0 / diag,
                        now.0 / last.0,
                        now.1 / diag,
                        now.1 / last.1,
                        mid.distance(x) / diag,
                    );
                    last = now;
                }
                let rate = {
                    let mut p = pair.clone();
                    for _ in 0..60 {
                        p = p.child();
                    }
                    p.child().size(x) / p.size(x)
                };
                eprintln!("  pair size ratio after 66 levels: {rate:.6}");
                assert!((rate - 0.75).abs() < 1e-3);
            }

            // Along the chain (its interior sharp edges), Chaikin keeps every sharp
            // edge's midpoint but the end edges' (a dart at one end): the anchors of the
            // faces beside the chain.
            for level in 1..=4 {
                let midpoints = |l: usize| {
                    let (refined, positions) = s.refine(l);
                    let t = &refined.topo;
                    (0..t.edge_count() as u32)
                        .filter(|&e| {
                            refined.edge_sharpness[e as usize] > 0.0 && !t.is_boundary_edge(e)
                        })
                        .map(|e| {
                            let [p, q] = t.edge_vertices(e);
                            let end = refined.rule[p as usize] == Rule::Dart
                                || refined.rule[q as usize] == Rule::Dart;
                            (end, (positions[p as usize] + positions[q as usize]) * 0.5)
                        })
                        .collect::<Vec<_>>()
                };
                let (here, next) = (midpoints(level), midpoints(level + 1));
                let gap = |m: DVec3| {
                    next.iter()
                        .map(|(_, q)| q.distance(m))
                        .fold(f64::INFINITY, f64::min)
                };
                let kept = here
                    .iter()
                    .filter(|(end, _)| !end)
                    .map(|(_, m)| gap(*m))
                    .fold(0.0, f64::max);
                let ends = here
                    .iter()
                    .filter(|(end, _)| *end)
                    .map(|(_, m)| gap(*m))
                    .fold(f64::INFINITY, f64::min);
                eprintln!(
                    "  level {level}: {} sharp edges; inner midpoints kept to {:.1e}, the end edges' moved by ≥ {:.2e} of the diagonal",
                    here.len(),
                    kept / diag,
                    ends / diag
                );
                assert!(kept < 1e-14 * diag);
                assert!(!end_moves || ends > 1e-6 * diag);
            }
        }
    }

    /// The partial crease loops on a cube (docs/tessellation.md, "Darts", *a chain end at
    /// a dart of valence 3*). Run with `cargo test --release --lib
    /// cube_chain_end_measured -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn cube_chain_end_measured() {
        for (tags, crease_vertices) in [
            ("t crease 3/1/0 4 5 6 inf\n", 1),
            ("t crease 4/1/0 4 5 6 7 inf\n", 2),
        ] {
            let s = with_tags("cube", tags);
            eprintln!("cube {}", tags.trim());
            let diag = diagonal(&s);
            let base = s.base_level();
            let t = &base.topo;
            let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;

            // At a crease vertex of valence 3 the two sharp edges are two of its three
            // edges, so they share a face: every chain on such a cage turns inside a face.
            let creases: Vec<u32> = (0..t.vertex_count() as u32)
                .filter(|&v| base.rule[v as usize] == Rule::Crease)
                .collect();
            assert_eq!(creases.len(), crease_vertices);
            for &c in &creases {
                assert_eq!(t.vertex_ring(c).len(), 3);
                let shared = (0..t.face_count())
                    .filter(|&f| {
                        t.face(f).contains(&c)
                            && t.face_edges(f)
                                .filter(|&e| sharp(e) && t.edge_vertices(e).contains(&c))
                                .count()
                                == 2
                    })
                    .count();
                eprintln!("  crease vertex {c}: its two sharp edges share {shared} face");
                assert_eq!(shared, 1);
            }

            let darts: Vec<u32> = (0..t.vertex_count() as u32)
                .filter(|&v| base.rule[v as usize] == Rule::Dart)
                .collect();
            assert_eq!(darts.len(), 2);
            for &d in &darts {
                assert_eq!(t.vertex_ring(d).len(), 3);
                assert_eq!(dart_refusal(base, d), Some("chain end: dart of valence 3"));
                let e = *t.vertex_edges(d).iter().find(|&&e| sharp(e)).unwrap();
                let counts: Vec<usize> = t
                    .edge_faces(e)
                    .map(|f| t.face_edges(f as usize).filter(|&x| sharp(x)).count())
                    .collect();
                eprintln!("  dart {d}: sharp edges in the end edge's two faces {counts:?}");
                // The top face holds the whole loop's sharp edges: the chain end is also
                // the L-shaped case (*a chain end's face has another sharp edge*).
                assert_eq!(counts.iter().max(), Some(&(crease_vertices + 1)));

                // The chain's end pair (two quads, one sharp edge each, contracting by ¾
                // onto the end) is not what `refine` makes here: the top face's F-face
                // gains corners (Chaikin cuts its crease corners) and keeps its size, the
                // side face's stays a quad.
                let mut at = s.base_positions()[d as usize];
                for level in 1..=6 {
                    let (refined, positions) = s.refine(level);
                    let dl = (0..refined.topo.vertex_count() as u32)
                        .filter(|&v| refined.rule[v as usize] == Rule::Dart)
                        .min_by(|&p, &q| {
                            let dp = positions[p as usize].distance(at);
                            let dq = positions[q as usize].distance(at);
                            dp.total_cmp(&dq)
                        })
                        .unwrap();
                    at = positions[dl as usize];
                    let measured = end_pair(&refined, &positions, dl);
                    let corners = [measured.a.len(), measured.b.len()];
                    eprintln!("  level {level}: the end edge's faces have {corners:?} corners");
                    let top = (1 << (level + crease_vertices - 1)) + 2 + (2 - crease_vertices);
                    assert_eq!(corners.iter().max(), Some(&top));
                    assert_eq!(corners.iter().min(), Some(&4));
                }
            }

            // The refined faces with two or more sharp edges (the top face's F-faces):
            // how many, how many corners, their size.
            for level in 1..=6 {
                let (refined, positions) = s.refine(level);
                let rt = &refined.topo;
                let many: Vec<(usize, f64)> = (0..rt.face_count())
                    .filter(|&f| {
                        rt.face_edges(f)
                            .filter(|&e| refined.edge_sharpness[e as usize] > 0.0)
                            .count()
                            >= 2
                    })
                    .map(|f| {
                        let vs = rt.face(f);
                        let size = vs
                            .iter()
                            .flat_map(|&p| vs.iter().map(move |&q| (p, q)))
                            .map(|(p, q)| positions[p as usize].distance(positions[q as usize]))
                            .fold(0.0, f64::max);
                        (vs.len(), size / diag)
                    })
                    .collect();
                eprintln!("  level {level}: faces with ≥ 2 sharp edges (corners, size) {many:.4?}");
                assert_eq!(many.len(), 1);
            }
        }

        // The whole loop (no dart): is its top face, the same growing face, exact?
        let full = with_tags("cube", "t crease 5/1/0 4 5 6 7 4 inf\n");
        eprintln!(
            "cube with its whole top loop sharp: exact {}",
            full.has_exact_evaluation()
        );

        // The interior L on the grid (crease vertex 12 of valence 4, its two sharp edges
        // in one face) grows the same face: the cube's chain ends are L-shaped ones.
        let s = with_tags("grid_quads", "t crease 3/1/0 7 12 13 inf\n");
        for level in 1..=6 {
            let (refined, _) = s.refine(level);
            let rt = &refined.topo;
            let many: Vec<usize> = (0..rt.face_count())
                .filter(|&f| {
                    rt.face_edges(f)
                        .filter(|&e| {
                            refined.edge_sharpness[e as usize] > 0.0 && !rt.is_boundary_edge(e)
                        })
                        .count()
                        >= 2
                })
                .map(|f| rt.face(f).len())
                .collect();
            eprintln!("grid_quads 7 12 13, level {level}: faces with ≥ 2 sharp edges have {many:?} corners");
            assert_eq!(many, [(1 << level) + 3]);
        }
    }
}

/// A sharp edge from an interior dart to a boundary corner vertex between two quads
/// (docs/tessellation.md, "Darts": a dart to a corner between quads): grid_quads and
/// grid_wavy with `t crease 2/1/0 7 2 inf` (7 interior of valence 4, 2 on the boundary,
/// a corner of three sharp edges) and grid_quads `10 11`; grid_wavy `7 2` with a dart of
/// valence 5 too. What the edge's two quads refine into, against `SubdivSurface::refine`,
/// and the regions that cover them.
#[cfg(test)]
pub(super) mod dart_corner_quad_tests {
    use super::dart_corner_tests::dart_edge;
    use super::*;
    use crate::subdiv::level::Level;
    use crate::subdiv::surface::SubdivSurface;
    use crate::subdiv::{Options, Scheme};

    pub(super) const CAGES: [(&str, &str); 7] = [
        ("grid_quads", "t crease 2/1/0 7 2 inf\n"),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n"),
        ("grid_quads", "t crease 2/1/0 10 11 inf\n"),
        (GRID_WAVY_VALENCE_FIVE, "t crease 2/1/0 7 2 inf\n"),
        (GRID_WAVY_VALENCE_SEVEN, "t crease 2/1/0 7 2 inf\n"),
        (GRID_WAVY_VALENCE_EIGHT, "t crease 2/1/0 7 2 inf\n"),
        (TORUS_T, TORUS_T_TAGS),
    ];

    /// grid_wavy with the quad (6, 7, 12, 11) split into three triangles at 7 (through two
    /// added vertices) and (7, 8, 13, 12) into two: the dart 7 of the sharp edge 7-2 has
    /// valence 7, its faces a and b still quads (`dart_survey::grid_dart_of_valence`).
    pub(in crate::subdiv::doo_sabin_eval) const GRID_WAVY_VALENCE_SEVEN: &str =
        "grid_wavy_valence_7";

    /// grid_wavy with both quads (6, 7, 12, 11) and (7, 8, 13, 12) split into three
    /// triangles at 7: the dart has valence 8.
    pub(in crate::subdiv::doo_sabin_eval) const GRID_WAVY_VALENCE_EIGHT: &str =
        "grid_wavy_valence_8";

    /// grid_wavy with the quad (1, 2, 7, 6) split into the triangles (1, 2, 7) and
    /// (1, 7, 6): the sharp edge 7-2 between a triangle and a quad, whose boundary vertex
    /// 1 has three faces ([`dart_corner_edges_not_taken`]).
    pub(in crate::subdiv::doo_sabin_eval) const GRID_WAVY_MIXED: &str = "grid_wavy_mixed";

    /// grid_wavy with the quad (3, 4, 9, 8) split into the triangles (3, 4, 9) and
    /// (3, 9, 8): the boundary vertex 3 beside the corner 2 has three faces.
    pub(in crate::subdiv::doo_sabin_eval) const GRID_WAVY_SECTOR: &str = "grid_wavy_sector";

    /// grid_wavy with both faces of the sharp edge 7-2 split into triangles, (1, 2, 7),
    /// (1, 7, 6) and (2, 3, 7), (3, 8, 7): two triangles whose vertices 1 and 3 beside the
    /// corner have three faces each; the dart 7 has valence 6.
    pub(in crate::subdiv::doo_sabin_eval) const GRID_WAVY_TRIANGLES: &str = "grid_wavy_triangles";

    /// The cages whose vertex beside the corner has three faces ([`SectorPair`]), with
    /// their creases: its sharp edge to the corner the boundary (grid_wavy's) or an
    /// interior sharp edge (the T-junctions on the torus).
    pub(super) const SECTOR_CAGES: [(&str, &str); 6] = [
        (GRID_WAVY_MIXED, SECTOR_TAGS),
        (GRID_WAVY_SECTOR, SECTOR_TAGS),
        (GRID_WAVY_TRIANGLES, SECTOR_TAGS),
        (TORUS_T_SECTOR, TORUS_T_TAGS),
        (TORUS_T_MIXED, TORUS_T_TAGS),
        (TORUS_T_SECTORS, TORUS_T_TAGS),
    ];

    /// grid_wavy with the quad (6, 7, 12, 11) split into the triangles (6, 7, 11) and
    /// (7, 12, 11): the dart 7 has valence 5.
    pub(in crate::subdiv::doo_sabin_eval) const GRID_WAVY_VALENCE_FIVE: &str =
        "grid_wavy_valence_5";

    /// torus_quads with an infinitely sharp loop along its outer equator (0, 6, 12, …,
    /// 42) and a spur from it, the sharp edge 6-7 to the dart 7 (interior, valence 4):
    /// 6 is a corner vertex of three sharp edges, a T-junction of creases. The spur's
    /// quads a = (7, 6, 0, 1) and b = (7, 13, 12, 6) have the crease vertices 0 and 12
    /// beside the corner, each with a sector of two faces between its sharp edges on the
    /// spur's side, and their sharp edges to the corner are interior sharp edges.
    pub(in crate::subdiv::doo_sabin_eval) const TORUS_T: &str = "torus_t";

    /// [`TORUS_T`] with the quad (42, 0, 1, 43) split into the triangles (42, 0, 43) and
    /// (0, 1, 43): the crease vertex 0 beside the corner has three faces between its
    /// sharp edges on the spur's side.
    pub(in crate::subdiv::doo_sabin_eval) const TORUS_T_SECTOR: &str = "torus_t_sector";

    /// [`TORUS_T`] with the spur's quad a = (0, 6, 7, 1) split into the triangles
    /// (0, 6, 7) and (0, 7, 1): a triangle beside a quad, whose vertex 0 then has three
    /// faces between its sharp edges; the dart 7 has valence 5.
    pub(in crate::subdiv::doo_sabin_eval) const TORUS_T_MIXED: &str = "torus_t_mixed";

    /// [`TORUS_T_SECTOR`] with the quad (12, 18, 19, 13) split into the triangles
    /// (12, 18, 19) and (12, 19, 13) too: both vertices beside the corner have three faces.
    pub(super) const TORUS_T_SECTORS: &str = "torus_t_sectors";

    /// The T-junction's creases.
    pub(in crate::subdiv::doo_sabin_eval) const TORUS_T_TAGS: &str =
        "t crease 9/1/0 0 6 12 18 24 30 36 42 0 inf\nt crease 2/1/0 6 7 inf\n";

    pub(in crate::subdiv::doo_sabin_eval) fn with_tags(name: &str, tags: &str) -> SubdivSurface {
        let options = Options::new(Scheme::DooSabin);
        // The cage and its face lines split (OBJ text, 1-based).
        let (cage, splits): (&str, &[(&str, &str)]) = match name {
            GRID_WAVY_VALENCE_SEVEN | GRID_WAVY_VALENCE_EIGHT => {
                assert_eq!(tags, "t crease 2/1/0 7 2 inf\n", "{name}");
                let valence = if name == GRID_WAVY_VALENCE_SEVEN {
                    7
                } else {
                    8
                };
                return super::dart_survey::grid_dart_of_valence("grid_wavy", valence);
            }
            GRID_WAVY_VALENCE_FIVE => ("grid_wavy", &[("f 7 8 13 12\n", "f 7 8 12\nf 8 13 12\n")]),
            GRID_WAVY_MIXED => ("grid_wavy", &[("f 2 3 8 7\n", "f 2 3 8\nf 2 8 7\n")]),
            GRID_WAVY_SECTOR => ("grid_wavy", &[("f 4 5 10 9\n", "f 4 5 10\nf 4 10 9\n")]),
            GRID_WAVY_TRIANGLES => (
                "grid_wavy",
                &[(
                    "f 2 3 8 7\nf 3 4 9 8\n",
                    "f 2 3 8\nf 2 8 7\nf 3 4 8\nf 4 9 8\n",
                )],
            ),
            TORUS_T => ("torus_quads", &[]),
            TORUS_T_SECTOR => ("torus_quads", &[("f 43 1 2 44\n", "f 43 1 44\nf 1 2 44\n")]),
            TORUS_T_MIXED => ("torus_quads", &[("f 1 7 8 2\n", "f 1 7 8\nf 1 8 2\n")]),
            TORUS_T_SECTORS => (
                "torus_quads",
                &[
                    ("f 43 1 2 44\n", "f 43 1 44\nf 1 2 44\n"),
                    ("f 13 19 20 14\n", "f 13 19 20\nf 13 20 14\n"),
                ],
            ),
            _ => return crate::subdiv::surface::corpus_surface_tagged(name, tags, options),
        };
        let path = format!("{}/scenes/cages/{cage}.obj", env!("CARGO_MANIFEST_DIR"));
        let mut text = std::fs::read_to_string(path).unwrap();
        for (quad, split) in splits {
            assert!(text.contains(quad), "{name}");
            text = text.replace(quad, split);
        }
        let (cage, tags) = crate::mesh::obj::parse_obj(name, &(text + tags)).unwrap();
        SubdivSurface::new(cage, &tags, options).unwrap()
    }

    use crate::subdiv::surface::level_two_diagonal as diagonal;

    /// Face `f` of `level` as a [`FeatureFace`] from its vertex `v`.
    fn feature_from(level: &Level, positions: &[DVec3], f: usize, v: u32) -> FeatureFace {
        let t = &level.topo;
        let verts = t.face(f);
        let edges: Vec<u32> = t.face_edges(f).collect();
        let n = verts.len();
        let k = verts.iter().position(|&x| x == v).unwrap();
        FeatureFace {
            p: (0..n)
                .map(|i| positions[verts[(k + i) % n] as usize])
                .collect(),
            pinned: (0..n)
                .map(|i| level.rule[verts[(k + i) % n] as usize] == Rule::Corner)
                .collect(),
            sharp: (0..n)
                .map(|i| level.edge_sharpness[edges[(k + i) % n] as usize] > 0.0)
                .collect(),
        }
    }

    /// The pair of the sharp edge at the dart of `level` nearest to `near`.
    pub(super) fn pair_at(level: &Level, positions: &[DVec3], near: DVec3) -> CornerPair {
        let t = &level.topo;
        let d = (0..t.vertex_count() as u32)
            .filter(|&v| level.rule[v as usize] == Rule::Dart)
            .min_by(|&p, &q| {
                let at = |v: u32| positions[v as usize].distance(near);
                at(p).total_cmp(&at(q))
            })
            .unwrap();
        let e = *t
            .vertex_edges(d)
            .iter()
            .find(|&&e| level.edge_sharpness[e as usize] > 0.0)
            .unwrap();
        let [p, q] = t.edge_vertices(e);
        let corner = if p == d { q } else { p };
        let (mut a, mut b) = (None, None);
        for f in t.edge_faces(e) {
            let face = feature_from(level, positions, f as usize, d);
            if face.p[1] == positions[corner as usize] {
                a = Some(face);
            } else {
                b = Some(face);
            }
        }
        CornerPair::new(a.unwrap(), b.unwrap(), false)
    }

    /// The pair's distinct points: a = (d, P, x₁, x₂), then b's y₁, y₂ (b = (d, y₁, y₂, P)).
    fn points(p: &CornerPair) -> Vec<DVec3> {
        let mut v = p.a.p.clone();
        v.extend_from_slice(&p.b.p[1..p.b.p.len() - 1]);
        v
    }

    fn with_points(p: &CornerPair, x: &[DVec3]) -> CornerPair {
        let (na, nb) = (p.a.p.len(), p.b.p.len());
        let mut pair = p.clone();
        pair.a.p = x[..na].to_vec();
        pair.b.p = [&[x[0]], &x[na..na + nb - 2], &[x[1]]].concat();
        pair
    }

    /// The pair's rule ([`CornerPair::child`]) is what `refine` does, level by level (to
    /// 1e-14 of the diagonal, a pair of the same kind each time); its map of (d, P, x₁,
    /// x₂, y₁, y₂) has the spectrum 1, ¾, 9/16, ½, ½, ⅜, and the pair contracts onto P
    /// by ¾ per level, to a sliver along the sharp edge (`--nocapture` prints the
    /// numbers).
    #[test]
    fn dart_corner_quad_pair_is_refine_and_contracts_by_three_quarters() {
        let quads = vec![1.0, 0.75, 9.0 / 16.0, 0.5, 0.5, 0.375];
        // A quad a and a triangle b = (d, y, P): 1, (113 ± √673)/192, ½, ½.
        let root = 673f64.sqrt();
        let mixed = vec![
            1.0,
            (113.0 + root) / 192.0,
            (113.0 - root) / 192.0,
            0.5,
            0.5,
        ];
        let cages = CAGES
            .iter()
            .map(|&(name, tags)| (name, tags, quads.clone()))
            .chain([
                (GRID_WAVY_SECTOR, SECTOR_TAGS, quads.clone()),
                (GRID_WAVY_MIXED, SECTOR_TAGS, mixed.clone()),
                // The T-junction of creases on the torus: the same rule, the same maps.
                (TORUS_T, TORUS_T_TAGS, quads.clone()),
                (TORUS_T_SECTOR, TORUS_T_TAGS, quads.clone()),
                (TORUS_T_MIXED, TORUS_T_TAGS, mixed),
                (TORUS_T_SECTORS, TORUS_T_TAGS, quads.clone()),
                // Two triangles: fan_disk_crease's map, 2/3, ½, ½ (and P's 1).
                (
                    GRID_WAVY_TRIANGLES,
                    SECTOR_TAGS,
                    vec![1.0, 2.0 / 3.0, 0.5, 0.5],
                ),
            ]);
        for (name, tags, spectrum) in cages {
            let s = with_tags(name, tags);
            let diag = diagonal(&s);
            let base = s.base_level();
            eprintln!("{name} {}: exact {}", tags.trim(), s.has_exact_evaluation());
            let d0 = (0..base.topo.vertex_count())
                .find(|&v| base.rule[v] == Rule::Dart)
                .unwrap();
            let cage_pair = pair_at(base, s.base_positions(), s.base_positions()[d0]);
            let corner = cage_pair.a.p[1];
            eprintln!(
                "  a pinned {:?} sharp {:?}; b pinned {:?} sharp {:?}",
                cage_pair.a.pinned, cage_pair.a.sharp, cage_pair.b.pinned, cage_pair.b.sharp
            );

            // The map of (d, P, x₁, x₂, y₁, y₂) on one coordinate, its characteristic
            // polynomial against (1 − λ)(¾ − λ)(9/16 − λ)(½ − λ)²(⅜ − λ) at 9 values
            // (of (d, P, x₁, x₂, y) against (1 − λ)((113 ± √673)/192 − λ)(½ − λ)² for
            // the triangle beside a quad); the contraction is the second eigenvalue.
            let contraction = spectrum[1];
            let n = spectrum.len();
            assert_eq!(points(&cage_pair).len(), n, "{name}");
            // Columns as differences about the cage's own points (distinct points:
            // `feature_face` merges equal ones).
            let at = points(&cage_pair);
            let m = super::dart_chain_tests::map_matrix(n, |moved| {
                let mut x = at.clone();
                if let Some(k) = moved {
                    x[k] += DVec3::X * 0.125;
                }
                points(&with_points(&cage_pair, &x).child())
            });
            for row in &m {
                eprintln!("  {:?}", row.iter().map(|x| x * 32.0).collect::<Vec<_>>());
            }
            let worst = super::dart_chain_tests::spectrum_error(&m, &spectrum);
            eprintln!("  characteristic polynomial vs the spectrum: {worst:.1e}");
            assert!(worst < 1e-14);

            // The rule against `refine`, level by level; sizes about P.
            let size = |p: &CornerPair| {
                points(p)
                    .iter()
                    .map(|q| q.distance(corner))
                    .fold(0.0, f64::max)
            };
            let edge = |p: &CornerPair| p.a.p[0].distance(p.a.p[1]);
            let mut pair = cage_pair.clone();
            let mut last = (size(&pair), edge(&pair));
            for level in 1..=6 {
                pair = pair.child();
                let (refined, positions) = s.refine(level);
                let measured = pair_at(&refined, &positions, pair.a.p[0]);
                let gap = points(&measured)
                    .iter()
                    .zip(points(&pair))
                    .map(|(p, q)| p.distance(q))
                    .fold(0.0, f64::max);
                let same_kind = measured.a.pinned == pair.a.pinned
                    && measured.a.sharp == pair.a.sharp
                    && measured.b.pinned == pair.b.pinned
                    && measured.b.sharp == pair.b.sharp;
                let now = (size(&pair), edge(&pair));
                eprintln!(
                    "  level {level}: rule vs refine {:.1e} of the diagonal, same kind {same_kind}, \
                     size about P {:.3e} (×{:.4}), sharp edge {:.3e} (×{:.4})",
                    gap / diag,
                    now.0 / diag,
                    now.0 / last.0,
                    now.1 / diag,
                    now.1 / last.1
                );
                assert!(gap < 1e-14 * diag && same_kind);
                last = now;
            }
            // The long run about P at the origin: far from it the vertices beside P,
            // which approach it by ½ per level, reach it bit for bit after ~55 levels
            // (torus_t: P at 1.9 from the origin), and the face then loses a corner.
            let at_origin: Vec<DVec3> = points(&pair).iter().map(|x| *x - corner).collect();
            let mut p = with_points(&pair, &at_origin);
            for _ in 0..60 {
                p = p.child();
            }
            let size = |p: &CornerPair| points(p).iter().map(|q| q.length()).fold(0.0, f64::max);
            let corner = DVec3::ZERO;
            let (rate, shape) = (size(&p.child()) / size(&p), {
                // The points' largest distance off the line of the sharp edge, against
                // the edge's length.
                let q = p.child();
                let axis = (q.a.p[0] - q.a.p[1]).normalize();
                let off = points(&q)
                    .iter()
                    .map(|x| (*x - q.a.p[1]).reject_from_normalized(axis).length())
                    .fold(0.0, f64::max);
                off / (q.a.p[0] - q.a.p[1]).length()
            });
            let nb = p.b.p.len();
            eprintln!(
                "  after 66 levels: size ×{rate:.6} per level (expected {contraction:.6}), \
                 width/length {shape:.3e}, the vertices beside P to P {:.1e}, {:.1e} of the size",
                p.a.p[2].distance(corner) / size(&p),
                p.b.p[nb - 2].distance(corner) / size(&p)
            );
            assert!((rate - contraction).abs() < 1e-3);
        }
    }

    /// Each quad of the sharp edge is covered by the half of the dart end's node (the
    /// triangle of the dart, the corner vertex and the midpoint of the quad's other edge
    /// at the dart: ¼ of the chart) and the node of its smooth corner opposite the corner
    /// vertex (the rest), which refines the pair from its side; no other face has either.
    #[test]
    fn dart_corner_quads_are_covered_by_a_half_and_a_pair_node() {
        use crate::subdiv::doo_sabin_eval::features::feature_cover_memo;
        for (name, tags) in CAGES {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name} {tags}");
            let base = s.base_level();
            let t = &base.topo;
            let e = dart_edge(base);
            let mut faces = 0;
            for f in 0..t.face_count() {
                let cover = feature_cover_memo(&s, f).as_ref().unwrap();
                let halves: Vec<&DartHalf> = cover
                    .darts
                    .iter()
                    .filter(|d| matches!(d.star, HalfStar::Corner(_)))
                    .collect();
                let pairs = cover
                    .pairs
                    .iter()
                    .filter(|p| matches!(p.star, PairNodeStar::Corner(_)))
                    .count();
                if !t.face_edges(f).any(|x| x == e) {
                    assert!(halves.is_empty() && pairs == 0, "{name} face {f}");
                    continue;
                }
                assert_eq!((halves.len(), cover.darts.len()), (1, 1), "{name} face {f}");
                assert!(cover.nodes.is_empty(), "{name} face {f}");
                assert!(cover.sectors.is_empty(), "{name} face {f}");
                assert_eq!((pairs, cover.pairs.len()), (1, 1), "{name} face {f}");
                assert!((halves[0].area() - 0.25).abs() < 1e-12);
                faces += 1;
            }
            assert_eq!(faces, 2, "{name}");
        }
    }

    /// The dyadic points of every region of the faces at the dart and of the sharp
    /// edge's faces are limit points the refinement knows exactly
    /// (`dart_corner_dyadic_points_are_known_limit_points`'s check).
    #[test]
    fn dart_corner_quads_dyadic_points_are_known_limit_points() {
        for (name, tags) in CAGES {
            let s = with_tags(name, tags);
            super::dart_corner_tests::assert_dyadic_points_are_known_limit_points(name, &s);
        }
    }

    /// Inside the faces of the sharp edge the dart half and the pair node meet (two
    /// regions in each face: fewer shared points than at cube_dart).
    #[test]
    fn dart_corner_quad_regions_meet_inside_their_faces() {
        for (name, tags) in CAGES {
            super::assert_regions_meet_inside_their_faces(name, &with_tags(name, tags), 50);
        }
    }

    /// The crease of the sector cages ([`GRID_WAVY_SECTOR`], [`GRID_WAVY_MIXED`]).
    pub(in crate::subdiv::doo_sabin_eval) const SECTOR_TAGS: &str = "t crease 2/1/0 7 2 inf\n";

    /// Exact now: a triangle beside a quad, and quads whose vertex beside the corner
    /// vertex has three faces. There that vertex's level-1 crease point has a crease
    /// sector of three faces whose first or last is the pair's F-face, which the sector
    /// refines by the pair's rule ([`SectorPair`]); without it (a plain face, its dart
    /// corner a crease point) the sector is a wrong surface the tiling check lets through
    /// (`dart_corner_sector_measured`). Each face of the sharp edge with such a vertex is
    /// covered by the dart end's half (¼ of a quad, ½ of the triangle), that sector (the
    /// triangle of the corner vertex, the vertex beside it and the midpoint of its other
    /// edge in the face: ¼, ½) and, in a quad, the node of its fourth corner (½); a face
    /// whose vertex beside the corner has two faces keeps the half and the pair node.
    #[test]
    fn dart_corner_sector_faces_are_covered_by_a_half_a_pair_sector_and_a_pair_node() {
        use crate::subdiv::doo_sabin_eval::features::feature_cover_memo;
        for (name, tags) in SECTOR_CAGES {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name}");
            let base = s.base_level();
            let t = &base.topo;
            let e = dart_edge(base);
            let (mut faces, mut with_sector) = (0, 0);
            for f in 0..t.face_count() {
                let cover = feature_cover_memo(&s, f).as_ref().unwrap();
                let paired = cover.sectors.iter().filter(|c| c.pair.is_some()).count();
                if !t.face_edges(f).any(|x| x == e) {
                    assert_eq!(paired, 0, "{name} face {f}");
                    continue;
                }
                faces += 1;
                let n = t.face_size(f);
                let chart = if n == 4 { 1.0 } else { 0.75 * 3f64.sqrt() };
                assert_eq!(cover.darts.len(), 1, "{name} face {f}");
                assert!(matches!(cover.darts[0].star, HalfStar::Corner(_)));
                assert!(cover.nodes.is_empty(), "{name} face {f}");
                let half = cover.darts[0].area() / chart;
                if paired == 0 {
                    // The vertex beside the corner has two faces.
                    assert_eq!((n, cover.pairs.len(), cover.sectors.len()), (4, 1, 0));
                    assert!((half - 0.25).abs() < 1e-12, "{name} face {f}: {half}");
                    continue;
                }
                with_sector += 1;
                assert_eq!((paired, cover.sectors.len()), (1, 1), "{name} face {f}");
                let sector = cover.sectors[0].area() / chart;
                let (want, pairs) = if n == 4 { (0.25, 1) } else { (0.5, 0) };
                assert_eq!(cover.pairs.len(), pairs, "{name} face {f}");
                assert!((half - want).abs() < 1e-12, "{name} face {f}: {half}");
                assert!((sector - want).abs() < 1e-12, "{name} face {f}: {sector}");
            }
            let both = if [GRID_WAVY_TRIANGLES, TORUS_T_SECTORS].contains(&name) {
                2
            } else {
                1
            };
            assert_eq!((faces, with_sector), (2, both), "{name}");
        }
    }

    /// The dyadic points of every region of the faces at the dart and of the sharp edge's
    /// faces, the pair's crease sectors' too, are limit points the refinement knows
    /// exactly (`dart_corner_dyadic_points_are_known_limit_points`'s check).
    #[test]
    fn dart_corner_sector_dyadic_points_are_known_limit_points() {
        for (name, tags) in SECTOR_CAGES {
            let s = with_tags(name, tags);
            super::dart_corner_tests::assert_dyadic_points_are_known_limit_points(name, &s);
        }
    }

    /// Inside the faces of the sharp edge the dart half, the pair's crease sector and the
    /// pair node meet.
    #[test]
    fn dart_corner_sector_regions_meet_inside_their_faces() {
        for (name, tags) in SECTOR_CAGES {
            super::assert_regions_meet_inside_their_faces(name, &with_tags(name, tags), 50);
        }
    }

    /// What the pair's crease sector changes (run by hand: `--ignored --nocapture`): on
    /// the sector cages, the regions of the faces with dart halves meet to 0 of the
    /// diagonal, and the sector's dyadic points are limit points the refinement knows;
    /// with the sector refining the pair's face as a plain face (its dart corner's child a
    /// crease point: the sector of `CreaseSector` alone), neither.
    #[test]
    #[ignore = "measurement"]
    fn dart_corner_sector_measured() {
        use crate::subdiv::doo_sabin_eval::features::{
            cover_sample, eval_sector, feature_cover_memo,
        };
        for (name, tags) in SECTOR_CAGES {
            let s = with_tags(name, tags);
            let diag = diagonal(&s);
            let with_pairs: Vec<_> = (0..s.base_level().topo.face_count())
                .filter_map(|f| feature_cover_memo(&s, f).clone())
                .filter(|c| c.sectors.iter().any(|c| c.pair.is_some()))
                .collect();
            for plain in [true, false] {
                let covers: Vec<_> = with_pairs
                    .iter()
                    .cloned()
                    .map(|mut c| {
                        if plain {
                            c.sectors.iter_mut().for_each(|c| c.pair = None);
                        }
                        c
                    })
                    .collect();
                // The sector against the other regions along its sides.
                let (mut apart, mut shared) = (0.0f64, 0);
                for cover in &covers {
                    for c in &cover.sectors {
                        for k in 0..3 {
                            let (a, b) = (c.tri[k], c.tri[(k + 1) % 3]);
                            for i in 0..=16 {
                                let x = a + (b - a) * (i as f64 / 16.0);
                                let p = eval_sector(c, x).unwrap().0;
                                let others = cover
                                    .darts
                                    .iter()
                                    .filter_map(|d| d.locate(x, 1e-9).map(|st| (d, st)))
                                    .map(|(d, st)| match &d.star {
                                        HalfStar::Corner(star) => {
                                            eval_corner_pair_star(star, st).unwrap().0
                                        }
                                        _ => unreachable!(),
                                    })
                                    .chain(cover.pairs.iter().filter_map(|q| {
                                        q.node.locate(x).map(|st| q.star.eval(st).unwrap().0)
                                    }));
                                for q in others {
                                    shared += 1;
                                    apart = apart.max(p.distance(q) / diag);
                                }
                            }
                        }
                    }
                }
                eprintln!(
                    "{name} ({}): sector and the other regions {apart:.2e} of the diagonal \
                     apart at {shared} points of its sides",
                    if plain {
                        "plain sector"
                    } else {
                        "sector with the pair"
                    }
                );
                for m in 1..=4usize {
                    let (centroids, others) =
                        super::dart_chain_tests::known_limit_points(&s, 2 + m);
                    let (mut worst, mut count) = (0.0f64, 0);
                    for (cover, with_pair) in covers.iter().zip(&with_pairs) {
                        for x in super::sector_dyadic_charts(with_pair, m) {
                            let p = cover_sample(cover, x, DMat2::IDENTITY).unwrap().0;
                            let d = centroids
                                .iter()
                                .map(|c| &c.0)
                                .chain(&others)
                                .map(|q| q.distance(p))
                                .fold(f64::INFINITY, f64::min);
                            worst = worst.max(d / diag);
                            count += 1;
                        }
                    }
                    eprintln!(
                        "  m = {m}: {count} dyadic points of the sector, {worst:.2e} of the \
                         diagonal from the nearest known limit point of level {}",
                        2 + m
                    );
                }
            }
        }
    }
}

/// A dart edge one ring from the boundary (grid_quads' and grid_wavy's `6 7`): the pair's
/// face a (here (1, 2, 7, 6)) has the boundary edge 1-2 as a second sharp edge.
#[cfg(test)]
mod dart_boundary_tests {
    use super::*;
    use crate::subdiv::level::Level;
    use crate::subdiv::surface::SubdivSurface;
    use crate::subdiv::{Options, Scheme};

    fn with_tags(name: &str, tags: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin))
    }

    /// The two faces of the dart edge at `d` as feature faces, each from d: a = (d, e, …),
    /// b = (d, …, e).
    fn pair_at(level: &Level, positions: &[DVec3], d: u32) -> (FeatureFace, FeatureFace) {
        let t = &level.topo;
        let sharp = |e: u32| level.edge_sharpness[e as usize] > 0.0;
        let e = *t.vertex_edges(d).iter().find(|&&e| sharp(e)).unwrap();
        let [p, q] = t.edge_vertices(e);
        let other = if p == d { q } else { p };
        let (mut a, mut b) = (None, None);
        for f in t.edge_faces(e) {
            let vs = t.face(f as usize);
            let k = vs.iter().position(|&v| v == d).unwrap();
            let n = vs.len();
            let order: Vec<u32> = (0..n).map(|i| vs[(k + i) % n]).collect();
            let face = FeatureFace {
                p: order.iter().map(|&v| positions[v as usize]).collect(),
                pinned: order
                    .iter()
                    .map(|&v| level.rule[v as usize] == Rule::Corner)
                    .collect(),
                sharp: (0..n)
                    .map(|i| {
                        let (x, y) = (order[i], order[(i + 1) % n]);
                        sharp(t.find_edge(x, y).unwrap())
                    })
                    .collect(),
            };
            if order[1] == other {
                a = Some(face);
            } else {
                b = Some(face);
            }
        }
        (a.unwrap(), b.unwrap())
    }

    /// The pair's rule: feature corners (crease points along the boundary) but at the
    /// two dart ends, the mean of a's and b's smooth corner points.
    fn child(a: &FeatureFace, b: &FeatureFace) -> (FeatureFace, FeatureFace) {
        let nb = b.p.len();
        let d = (corner_point(&a.p, 0) + corner_point(&b.p, 0)) * 0.5;
        let e = (corner_point(&a.p, 1) + corner_point(&b.p, nb - 1)) * 0.5;
        let refine = |f: &FeatureFace, i: usize, j: usize| {
            let (mut corners, sharp) = f_face_corners(f);
            corners[i] = (d, CornerKind::Smooth);
            corners[j] = (e, CornerKind::Smooth);
            feature_face(&corners, &sharp)
        };
        (refine(a, 0, 1), refine(b, 0, nb - 1))
    }

    fn points(a: &FeatureFace, b: &FeatureFace) -> Vec<DVec3> {
        let nb = b.p.len();
        a.p.iter().chain(&b.p[1..nb - 1]).copied().collect()
    }

    fn with_points(a: &FeatureFace, b: &FeatureFace, p: &[DVec3]) -> (FeatureFace, FeatureFace) {
        let (na, nb) = (a.p.len(), b.p.len());
        let mut bp = vec![p[0]];
        bp.extend_from_slice(&p[na..na + nb - 2]);
        bp.push(p[1]);
        let mut a2 = a.clone();
        a2.p = p[..na].to_vec();
        let mut b2 = b.clone();
        b2.p = bp;
        (a2, b2)
    }

    use super::dart_chain_tests::{char_det, DyadicTally};

    /// The real eigenvalues of `m` in (−1.2, 1.2): sign changes of det(m − λI) on a grid
    /// of 200 000 steps, each bisected 80 times (a double root shows as det ≈ 0 there).
    fn real_eigenvalues(m: &[Vec<f64>]) -> Vec<f64> {
        let f = |l: f64| char_det(m, l);
        let (mut roots, steps) = (Vec::new(), 200_000);
        let mut prev = (-1.2, f(-1.2));
        for i in 1..=steps {
            let l = -1.2 + 2.4 * i as f64 / steps as f64;
            let v = f(l);
            if v == 0.0 || v.signum() != prev.1.signum() {
                let (mut lo, mut hi) = (prev.0, l);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid).signum() == f(lo).signum() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                roots.push(0.5 * (lo + hi));
            }
            prev = (l, v);
        }
        roots
    }

    const CAGES: [(&str, &str); 2] = [
        ("grid_quads", "t crease 2/1/0 6 7 inf\n"),
        ("grid_wavy", "t crease 2/1/0 6 7 inf\n"),
    ];

    use crate::subdiv::surface::level_two_diagonal as diagonal;

    /// The pair's limit by its own rule ([`child`]), refined 600 levels (it contracts by
    /// 0.927 per level: to 1e-19 of its size, below rounding).
    fn pair_limit(s: &SubdivSurface, d: u32) -> DVec3 {
        let (mut a, mut b) = pair_at(s.base_level(), s.base_positions(), d);
        for _ in 0..600 {
            (a, b) = child(&a, &b);
        }
        let pts = points(&a, &b);
        let c = centroid(&pts);
        let size = pts.iter().map(|q| q.distance(c)).fold(0.0, f64::max);
        assert!(size < 1e-14, "{size:e}");
        c
    }

    /// The covers' two halves of each dart node tile the faces of the sharp edge: in the
    /// face with the boundary edge, the two collapsed parallelograms (each half of the
    /// chart), in the other the two triangles (⅛ each) beside the nodes of its other two
    /// corners (3/8 each); the collapsed halves map the sharp edge's midpoint and the
    /// boundary edge's midpoint onto node corner (1,1), which both evaluate to the pair's
    /// limit, the boundary edge's midpoint.
    #[test]
    fn dart_boundary_halves_cover_the_faces_of_the_sharp_edge() {
        use crate::subdiv::doo_sabin_eval::features::{cover_sample, feature_cover_memo};
        for (name, tags) in CAGES {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name}");
            let limit = pair_limit(&s, 7);
            let positions = s.base_positions();
            let boundary_mid = (positions[1] + positions[2]) * 0.5;
            assert!(
                limit.distance(boundary_mid) < 1e-14,
                "{name}: {limit} {boundary_mid}"
            );
            // Faces (1, 2, 7, 6) and (6, 7, 12, 11).
            let (with_boundary, without) = (1, 5);
            let cover = feature_cover_memo(&s, with_boundary).as_ref().unwrap();
            assert_eq!(cover.darts.len(), 2);
            assert!(cover.darts.iter().all(|d| d.collapsed && d.area() == 0.5));
            assert!(cover.nodes.is_empty() && cover.pairs.is_empty());
            let cover_b = feature_cover_memo(&s, without).as_ref().unwrap();
            assert_eq!(cover_b.darts.len(), 2);
            assert!(cover_b
                .darts
                .iter()
                .all(|d| !d.collapsed && d.area() == 0.125));
            assert_eq!(cover_b.pairs.len(), 2);
            // u along 1 → 2, v from the boundary to the dart edge.
            for x in [
                DVec2::new(0.5, 0.0),
                DVec2::new(0.5, 1.0),
                DVec2::new(0.5, 0.5),
            ] {
                let (p, du, dv, _) = cover_sample(cover, x, DMat2::IDENTITY).unwrap();
                eprintln!(
                    "{name}: face 1 at {x}: {:.1e} from the limit",
                    p.distance(limit)
                );
                assert_eq!(p, boundary_mid, "{name} {x}");
                assert!(du.cross(dv).length() > 0.0, "{name} {x}");
            }
            let (p, ..) = cover_sample(cover_b, DVec2::new(0.5, 0.0), DMat2::IDENTITY).unwrap();
            assert_eq!(p, boundary_mid, "{name}");
        }
    }

    /// Every region of every face with a feature cover, sampled at the dyadic points
    /// i/2^m of its node parameter (m = 1…3) at the chart point its cover gives it, is a
    /// limit point the level-(2 + m) refinement knows exactly: a centroid of a face
    /// without a sharp edge (with its cos/sin-mask normal), a midpoint of a sharp edge
    /// without a dart or corner vertex (the boundary's, which Chaikin keeps), a corner
    /// vertex, or the pair's limit (the pair refined to 1e-15 by the rule written out
    /// here, [`child`]).
    #[test]
    fn dart_boundary_dyadic_points_are_known_limit_points() {
        use crate::subdiv::doo_sabin_eval::features::feature_cover_memo;
        for (name, tags) in CAGES {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name} {tags}");
            let diag = diagonal(&s);
            let end = pair_limit(&s, 7);
            assert!(end.distance(pair_limit(&s, 6)) < 1e-15 * diag);
            for m in 1..=3usize {
                let mut in_halves = 0;
                for f in 0..s.base_level().topo.face_count() {
                    let Some(cover) = feature_cover_memo(&s, f).as_ref() else {
                        continue;
                    };
                    let k = 1usize << m;
                    in_halves += (0..=k * (k + 1) * (k + 1))
                        .filter(|i| {
                            let st = DVec2::new((i / (k + 1)) as f64, (i % (k + 1)) as f64);
                            i / (k + 1) <= k
                                && cover
                                    .darts
                                    .iter()
                                    .any(|d| d.chart_of(st / k as f64).is_some())
                        })
                        .count();
                }
                // The limit is a boundary edge's midpoint too.
                let tally = DyadicTally::of(&s, m, &[end], 1e-15);
                eprintln!("{name} m = {m} ({in_halves} points of dart halves): {tally}");
                tally.assert_known(m);
            }
        }
    }

    /// ∂u and ∂v are the central differences of the positions (h = 1e-6, double
    /// precision) over every face, on a 17² grid per face off the node sides (none on the
    /// collapsed side u = ½ of the boundary face, where ∂ along it vanishes).
    #[test]
    fn dart_boundary_derivatives_are_the_finite_differences() {
        use crate::subdiv::doo_sabin_eval::features::feature_sample;
        for (name, tags) in CAGES {
            let s = with_tags(name, tags);
            let h = 1e-6;
            let (mut worst, mut count) = (0.0f64, 0);
            for face in 0..s.base_level().topo.face_count() {
                for a in 0..17 {
                    for b in 0..17 {
                        let c = DVec2::new(
                            0.01 + 0.98 * (a as f64 + 0.37) / 17.0,
                            0.01 + 0.98 * (b as f64 + 0.61) / 17.0,
                        );
                        let at = |d: DVec2| feature_sample(&s, face, None, c + d).unwrap();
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
            eprintln!(
                "{name} {}: {count} derivatives, worst {worst:e} of |∂| off",
                tags.trim()
            );
            assert!(worst < 1e-6, "{name}: {worst:e}");
        }
    }

    /// A dart edge across a strip two faces wide (5 × 3 vertices, rows 0 and 2 the
    /// boundary): both faces of 6-7 touch the boundary. The pair's map (on x and on y, the
    /// across direction) and what the pair's size and the dart points do over 50 levels.
    /// Run with `cargo test --release --lib dart_boundary_strip -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn dart_boundary_strip_measured() {
        let s = super::dart_survey::strip_cage("t crease 2/1/0 6 7 inf\n");
        let base = s.base_level();
        assert_eq!(base.rule[6], Rule::Dart);
        assert_eq!(base.rule[7], Rule::Dart);
        let (a0, b0) = pair_at(base, s.base_positions(), 7);
        eprintln!(
            "strip: a sharp {:?}, b sharp {:?}; exact {}",
            a0.sharp,
            b0.sharp,
            s.has_exact_evaluation()
        );
        let n = points(&a0, &b0).len();
        for axis in [0usize, 1] {
            let cols: Vec<Vec<f64>> = (0..n)
                .map(|k| {
                    let mut unit = DVec3::ZERO;
                    unit[axis] = 1.0 / 1024.0;
                    let moved: Vec<DVec3> = points(&a0, &b0)
                        .iter()
                        .enumerate()
                        .map(|(i, p)| if i == k { *p + unit } else { *p })
                        .collect();
                    let (ua, ub) = with_points(&a0, &b0, &moved);
                    let (ca, cb) = child(&ua, &ub);
                    let (za, zb) = child(&a0, &b0);
                    points(&ca, &cb)
                        .iter()
                        .zip(points(&za, &zb))
                        .map(|(p, q)| (p[axis] - q[axis]) * 1024.0)
                        .collect()
                })
                .collect();
            let m: Vec<Vec<f64>> = (0..n)
                .map(|i| (0..n).map(|k| cols[k][i]).collect())
                .collect();
            let f = |l: f64| char_det(&m, l);
            let roots = real_eigenvalues(&m);
            // An eigenvalue the sign scan misses (a double root) shows as det ≈ 0 there.
            eprintln!("  axis {axis}: real eigenvalues {roots:.6?}, det(M − 1) = {:.1e}, det(M − 0.75) = {:.1e}", f(1.0), f(0.75));
        }
        let (mut a, mut b) = (a0.clone(), b0.clone());
        // (Beyond level 50 the dart edge is below rounding and its ends merge.)
        for level in 1..=50 {
            (a, b) = child(&a, &b);
            if level % 10 == 0 || level <= 3 {
                let pts = points(&a, &b);
                let c = centroid(&pts);
                let size = pts.iter().map(|q| q.distance(c)).fold(0.0, f64::max);
                let across_a = ((a.p[0] + a.p[1]) * 0.5).distance((a.p[2] + a.p[3]) * 0.5);
                let across_b = ((b.p[0] + b.p[3]) * 0.5).distance((b.p[1] + b.p[2]) * 0.5);
                eprintln!(
                    "  level {level}: size {size:.4e}, dart edge {:.3e}, a across {across_a:.4e}, b across {across_b:.4e}, dart point {:.6?}",
                    a.p[0].distance(a.p[1]),
                    a.p[0]
                );
            }
        }
    }

    /// Run with `cargo test --release --lib dart_boundary -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn dart_boundary_pair_measured() {
        for (name, tags) in [
            ("grid_quads", "t crease 2/1/0 6 7 inf\n"),
            ("grid_wavy", "t crease 2/1/0 6 7 inf\n"),
        ] {
            let s = with_tags(name, tags);
            let base = s.base_level();
            eprintln!("{name} {}: exact {}", tags.trim(), s.has_exact_evaluation());
            let darts: Vec<u32> = (0..base.topo.vertex_count() as u32)
                .filter(|&v| base.rule[v as usize] == Rule::Dart)
                .collect();
            eprintln!("  darts {darts:?}");
            let d = darts[1];
            let (a0, b0) = pair_at(base, s.base_positions(), d);
            eprintln!(
                "  a sharp {:?} pinned {:?}; b sharp {:?}",
                a0.sharp, a0.pinned, b0.sharp
            );
            // The map on x.
            let n = points(&a0, &b0).len();
            let m: Vec<Vec<f64>> = {
                let cols: Vec<Vec<f64>> = (0..n)
                    .map(|k| {
                        // The map is linear: the child of the cage pair with point k
                        // moved by x, less the cage pair's child (no points merge).
                        let moved: Vec<DVec3> = points(&a0, &b0)
                            .iter()
                            .enumerate()
                            .map(|(i, p)| *p + DVec3::X * (f64::from(u8::from(i == k)) / 1024.0))
                            .collect();
                        let (ua, ub) = with_points(&a0, &b0, &moved);
                        let (ca, cb) = child(&ua, &ub);
                        let (za, zb) = child(&a0, &b0);
                        points(&ca, &cb)
                            .iter()
                            .zip(points(&za, &zb))
                            .map(|(p, q)| (p.x - q.x) * 1024.0)
                            .collect()
                    })
                    .collect();
                (0..n)
                    .map(|i| (0..n).map(|k| cols[k][i]).collect())
                    .collect()
            };
            for row in &m {
                eprintln!(
                    "    {:?}",
                    row.iter().map(|v| format!("{v:.5}")).collect::<Vec<_>>()
                );
            }
            let roots = real_eigenvalues(&m);
            eprintln!("  real eigenvalues: {roots:.6?}");
            // The pair's rule against `refine`, its size, the dart points' distance to
            // the boundary.
            let (mut a, mut b) = (a0.clone(), b0.clone());
            let mut limit = {
                let (mut a, mut b) = (a0.clone(), b0.clone());
                for _ in 0..2000 {
                    (a, b) = child(&a, &b);
                }
                centroid(&points(&a, &b))
            };
            let size = |a: &FeatureFace, b: &FeatureFace, x: DVec3| {
                points(a, b)
                    .iter()
                    .map(|q| q.distance(x))
                    .fold(0.0, f64::max)
            };
            let mut last = size(&a, &b, limit);
            eprintln!("  limit {limit:.9?}");
            for level in 1..=8 {
                (a, b) = child(&a, &b);
                let (refined, positions) = s.refine(level);
                let t = &refined.topo;
                let dl = (0..t.vertex_count() as u32)
                    .filter(|&v| refined.rule[v as usize] == Rule::Dart)
                    .min_by(|&p, &q| {
                        positions[p as usize]
                            .distance(a.p[0])
                            .total_cmp(&positions[q as usize].distance(a.p[0]))
                    })
                    .unwrap();
                let (ra, rb) = pair_at(&refined, &positions, dl);
                let gap = points(&ra, &rb)
                    .iter()
                    .zip(points(&a, &b))
                    .map(|(p, q)| p.distance(q))
                    .fold(0.0, f64::max);
                let now = size(&a, &b, limit);
                let along = a.p[0].distance(a.p[1]);
                let bnd = (a.p[2] + a.p[3]) * 0.5;
                let across = ((a.p[0] + a.p[1]) * 0.5).distance(bnd);
                let bfar = ((b.p[1] + b.p[2]) * 0.5).distance((a.p[0] + a.p[1]) * 0.5);
                eprintln!(
                    "  level {level}: rule vs refine {gap:.1e}; a sharp {:?} b sharp {:?}; size {now:.4e} (×{:.4}), dart edge {along:.4e}, a across {across:.4e}, b across {bfar:.4e}; dart point valence {}",
                    ra.sharp,
                    rb.sharp,
                    now / last,
                    t.vertex_ring(dl).len()
                );
                last = now;
            }
            let mut ratios = Vec::new();
            for k in 0..400 {
                (a, b) = child(&a, &b);
                let now = size(&a, &b, limit);
                if k % 50 == 49 {
                    ratios.push(now / last);
                }
                last = now;
            }
            eprintln!(
                "  size ratios every 50 levels (levels 58..): {ratios:.6?}, size now {last:.3e}"
            );
            limit = centroid(&points(&a, &b));
            eprintln!(
                "  limit after 408 {limit:.9?}; boundary edge 1-2's midpoint {:.9?}",
                (a0.p[2] + a0.p[3]) * 0.5
            );
        }
    }
}

/// A crease from the border next to the grid's corner and creases from the border side
/// by side (docs/tessellation.md, "A dart to a corner beside a second corner vertex"):
/// measured against `refine`, not evaluated (`dart_refusal` still refuses them).
#[cfg(test)]
mod dart_beside_corner_tests {
    use super::*;
    use crate::subdiv::level::Level;
    use crate::subdiv::surface::{
        corpus_surface_tagged, level_two_diagonal as diagonal, SubdivSurface,
    };
    use crate::subdiv::{Options, Scheme};

    /// The faces of every interior sharp edge with a dart end, refined on their own: their
    /// F-faces are again such faces (the corner vertices kept, crease points along their
    /// sharp edges, the dart points shared by the two faces of a dart's edge, smooth
    /// corner points elsewhere), so the faces are a fixed set of points and a linear map.
    #[derive(Clone, Debug)]
    struct Closed {
        pts: Vec<DVec3>,
        pinned: Vec<bool>,
        /// Per point: the (face, corner) holding it; two for a dart point.
        at: Vec<Vec<(usize, usize)>>,
        /// Per face: its corners' points and the sharpness of the edge after each.
        faces: Vec<(Vec<usize>, Vec<bool>)>,
    }

    impl Closed {
        fn of(level: &Level, positions: &[DVec3]) -> Closed {
            let t = &level.topo;
            let sharp = |e: u32| level.edge_sharpness[e as usize] > 0.0;
            let rule = |v: u32| level.rule[v as usize];
            let dart_edges: Vec<u32> = (0..t.edge_count() as u32)
                .filter(|&e| sharp(e) && !t.is_boundary_edge(e))
                .filter(|&e| t.edge_vertices(e).iter().any(|&v| rule(v) == Rule::Dart))
                .collect();
            let mut faces: Vec<usize> = dart_edges
                .iter()
                .flat_map(|&e| t.edge_faces(e).map(|f| f as usize))
                .collect();
            faces.sort_unstable();
            faces.dedup();
            let mut closed = Closed {
                pts: Vec::new(),
                pinned: Vec::new(),
                at: Vec::new(),
                faces: Vec::new(),
            };
            let mut shared: Vec<(u32, usize)> = Vec::new();
            for (fi, &f) in faces.iter().enumerate() {
                let verts = t.face(f);
                let edges: Vec<u32> = t.face_edges(f).collect();
                let mut idx = Vec::new();
                for (k, &v) in verts.iter().enumerate() {
                    // Shared: a corner vertex, or a dart in a face of its sharp edge.
                    let own_dart_edge = rule(v) == Rule::Dart
                        && t.face_edges(f)
                            .any(|e| dart_edges.contains(&e) && t.edge_vertices(e).contains(&v));
                    let key = (rule(v) == Rule::Corner || own_dart_edge).then_some(v);
                    let found = key.and_then(|v| shared.iter().find(|s| s.0 == v).map(|s| s.1));
                    let i = found.unwrap_or_else(|| {
                        closed.pts.push(positions[v as usize]);
                        closed.pinned.push(rule(v) == Rule::Corner);
                        closed.at.push(Vec::new());
                        if let Some(v) = key {
                            shared.push((v, closed.pts.len() - 1));
                        }
                        closed.pts.len() - 1
                    });
                    closed.at[i].push((fi, k));
                    idx.push(i);
                }
                closed
                    .faces
                    .push((idx, edges.iter().map(|&e| sharp(e)).collect()));
            }
            closed
        }

        fn face(&self, fi: usize) -> FeatureFace {
            let (idx, sharp) = &self.faces[fi];
            FeatureFace {
                p: idx.iter().map(|&i| self.pts[i]).collect(),
                pinned: idx.iter().map(|&i| self.pinned[i]).collect(),
                sharp: sharp.clone(),
            }
        }

        fn child(&self) -> Closed {
            let mut next = self.clone();
            for i in 0..self.pts.len() {
                if self.pinned[i] {
                    continue;
                }
                next.pts[i] = match self.at[i].as_slice() {
                    &[(f, k)] => feature_corner(&self.face(f), k).expect("one sharp edge").0,
                    many => {
                        let sum: DVec3 = many
                            .iter()
                            .map(|&(f, k)| corner_point(&self.face(f).p, k))
                            .sum();
                        sum / many.len() as f64
                    }
                };
            }
            next
        }

        /// The largest distance of the system's faces from the refined level's faces of
        /// the same corners (nearest vertices), and whether those have the same sharp
        /// edges and corner vertices ([`faces_against`]).
        fn against(&self, level: &Level, positions: &[DVec3]) -> (f64, bool) {
            let faces: Vec<FeatureFace> = (0..self.faces.len()).map(|fi| self.face(fi)).collect();
            faces_against(&faces, level, positions)
        }
    }

    /// The largest distance of `faces` from the refined level's faces of the same corners
    /// (nearest vertices), and whether those have the same sharp edges and corner
    /// vertices.
    fn faces_against(faces: &[FeatureFace], level: &Level, positions: &[DVec3]) -> (f64, bool) {
        let t = &level.topo;
        let mut gap = 0.0f64;
        let mut same = true;
        for face in faces {
            let ids: Vec<u32> = face
                .p
                .iter()
                .map(|p| {
                    (0..t.vertex_count() as u32)
                        .min_by(|&a, &b| {
                            positions[a as usize]
                                .distance(*p)
                                .total_cmp(&positions[b as usize].distance(*p))
                        })
                        .unwrap()
                })
                .collect();
            for (p, &v) in face.p.iter().zip(&ids) {
                gap = gap.max(p.distance(positions[v as usize]));
            }
            let n = ids.len();
            let found = t.vertex_faces(ids[0]).find_map(|g| {
                let verts = t.face(g as usize);
                let r = verts.iter().position(|&v| v == ids[0])?;
                (verts.len() == n && (0..n).all(|k| verts[(r + k) % n] == ids[k]))
                    .then_some((g as usize, r))
            });
            let Some((g, r)) = found else {
                same = false;
                continue;
            };
            let edges: Vec<u32> = t.face_edges(g).collect();
            for k in 0..n {
                same &= (level.edge_sharpness[edges[(r + k) % n] as usize] > 0.0) == face.sharp[k];
                same &= (level.rule[ids[k] as usize] == Rule::Corner) == face.pinned[k];
            }
        }
        (gap, same)
    }

    fn surface(name: &str, tags: &str) -> SubdivSurface {
        corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin))
    }

    /// The closed system's map of its points on one coordinate (columns by unit moves).
    fn matrix(c: &Closed) -> Vec<Vec<f64>> {
        super::dart_chain_tests::map_matrix(c.pts.len(), |moved| {
            let mut x = c.clone();
            if let Some(k) = moved {
                x.pts[k] += DVec3::X * 0.125;
            }
            x.child().pts
        })
    }

    /// The point of `c` nearest `x`.
    fn nearest(c: &Closed, x: DVec3) -> usize {
        (0..c.pts.len())
            .min_by(|&a, &b| c.pts[a].distance(x).total_cmp(&c.pts[b].distance(x)))
            .unwrap()
    }

    /// `t crease 2/1/0 1 6 inf` on grid_quads and grid_wavy: the sharp edge from the dart
    /// 6 to the boundary vertex 1 (a corner vertex), whose face a = (6, 1, 0, 5) has the
    /// grid's corner vertex 0 beside it and the boundary vertex 5 (a crease vertex) as its
    /// fourth corner, b = (6, 7, 2, 1) the quad of "A dart to a corner between quads".
    /// Measured: the pair refines as [`Closed`] says (`CornerPair::child`'s rule, the same
    /// kind each level, to 1e-14 of the diagonal at levels 1–8); its map of (d, P, C₀,
    /// x₂, y₁, y₂) has the spectrum 1, 1, (18 ± 3√2)/32, ½, ½ (P and C₀ pinned); and the
    /// pair does not contract onto P: d and y₁ converge to the points X = (61 P + 28
    /// C₀)/89 and Y = (77 P + 12 C₀)/89 of the boundary segment P–C₀ (by (18 + 3√2)/32 ≈
    /// 0.695 per level), x₂ and y₂ to C₀ and P (by ½), so a's F-faces shrink onto the
    /// segment P–C₀ and b's onto P–X; the centroids of the faces without a sharp edge at
    /// the level-L dart vertex and at y₁'s child (limit points) approach that segment
    /// and on it X and Y (not P: levels 1–8, by ≈ 0.70 per level), the centroid of the
    /// E-face of d–y₁ the midpoint of X and Y. Run with `--ignored --nocapture`.
    #[test]
    #[ignore]
    fn dart_beside_corner_measured() {
        let tags = "t crease 2/1/0 1 6 inf\n";
        let root = 2f64.sqrt();
        let spectrum = [
            1.0,
            1.0,
            (18.0 + 3.0 * root) / 32.0,
            0.5,
            0.5,
            (18.0 - 3.0 * root) / 32.0,
        ];
        for name in ["grid_quads", "grid_wavy"] {
            let s = surface(name, tags);
            let diag = diagonal(&s);
            let base = s.base_level();
            let pos = s.base_positions();
            assert_eq!(
                dart_refusal(base, 6),
                Some("dart to corner: the vertex beside the corner not a crease vertex")
            );
            let cage = Closed::of(base, pos);
            assert_eq!(cage.faces.len(), 2, "{name}");
            assert_eq!(cage.pts.len(), 6, "{name}");
            let (p, c0) = (pos[1], pos[0]);
            let (id_d, id_p, id_c, id_x2, id_y1, id_y2) = (
                nearest(&cage, pos[6]),
                nearest(&cage, p),
                nearest(&cage, c0),
                nearest(&cage, pos[5]),
                nearest(&cage, pos[7]),
                nearest(&cage, pos[2]),
            );
            // The pair as `CornerPair` builds it, a the face holding C₀.
            let pair = super::dart_corner_quad_tests::pair_at(base, pos, pos[6]);
            let (a, b) = if pair.a.p.contains(&c0) {
                (&pair.a, &pair.b)
            } else {
                (&pair.b, &pair.a)
            };
            eprintln!(
                "{name} {}: exact {}; a pinned {:?} sharp {:?}, b pinned {:?} sharp {:?}",
                tags.trim(),
                s.has_exact_evaluation(),
                a.pinned,
                a.sharp,
                b.pinned,
                b.sharp
            );
            let m = matrix(&cage);
            for row in &m {
                eprintln!("  {:?}", row.iter().map(|x| x * 32.0).collect::<Vec<_>>());
            }
            let worst = super::dart_chain_tests::spectrum_error(&m, &spectrum);
            eprintln!("  characteristic polynomial vs 1, 1, (18 ± 3√2)/32, ½, ½: {worst:.1e}");
            assert!(worst < 1e-14, "{name}");

            let x = (p * 61.0 + c0 * 28.0) / 89.0;
            let y = (p * 77.0 + c0 * 12.0) / 89.0;
            let limits = [
                (id_d, x),
                (id_y1, y),
                (id_x2, c0),
                (id_y2, p),
                (id_p, p),
                (id_c, c0),
            ];
            let far = |c: &Closed| {
                limits
                    .iter()
                    .map(|&(i, l)| c.pts[i].distance(l))
                    .fold(0.0, f64::max)
            };
            let size = |c: &Closed, fi: usize| {
                let f = c.face(fi);
                let mut d = 0.0f64;
                for q in &f.p {
                    for r in &f.p {
                        d = d.max(q.distance(*r));
                    }
                }
                d
            };
            let fa = cage.at[id_c][0].0;
            let fb = 1 - fa;
            let mut c = cage.clone();
            let mut last = far(&c);
            let mut first = ((0.0, 0.0), (0.0, 0.0));
            let mut previous = first;
            let (mut first_mid, mut previous_mid) = (0.0, 0.0);
            for level in 1..=8 {
                c = c.child();
                let (refined, positions) = s.refine(level);
                let (gap, same) = c.against(&refined, &positions);
                // Limit points the refinement knows at the dart vertex and at y₁'s
                // child: centroids of the faces there without a sharp edge, against X
                // and Y.
                let near = |x: DVec3| {
                    (0..refined.topo.vertex_count() as u32)
                        .min_by(|&a, &b| {
                            positions[a as usize]
                                .distance(x)
                                .total_cmp(&positions[b as usize].distance(x))
                        })
                        .unwrap()
                };
                // At vertex v: the largest distance of those centroids from the
                // segment P–C₀, and the smallest from `target`.
                let centroids_to = |v: u32, target: DVec3| {
                    refined
                        .topo
                        .vertex_faces(v)
                        .filter(|&f| {
                            !refined
                                .topo
                                .face_edges(f as usize)
                                .any(|e| refined.edge_sharpness[e as usize] > 0.0)
                        })
                        .map(|f| {
                            let pts: Vec<DVec3> = refined
                                .topo
                                .face(f as usize)
                                .iter()
                                .map(|&v| positions[v as usize])
                                .collect();
                            let q = crate::subdiv::doo_sabin::face_limit(&pts).0;
                            let t =
                                ((q - p).dot(c0 - p) / (c0 - p).length_squared()).clamp(0.0, 1.0);
                            (q.distance(p + (c0 - p) * t), q.distance(target))
                        })
                        .fold((0.0f64, f64::INFINITY), |(a, b), (x, y)| {
                            (a.max(x), b.min(y))
                        })
                };
                let at_y1 = centroids_to(near(c.pts[id_y1]), y);
                let dv = near(c.pts[id_d]);
                assert_eq!(refined.rule[dv as usize], Rule::Dart);
                let at_dart = centroids_to(dv, x);
                // The E-face of the edge d–y₁ (the face at both without a sharp edge):
                // its centroid against the midpoint of X and Y.
                let y1v = near(c.pts[id_y1]);
                let e_face = refined
                    .topo
                    .vertex_faces(dv)
                    .find(|&f| {
                        refined.topo.face(f as usize).contains(&y1v)
                            && !refined
                                .topo
                                .face_edges(f as usize)
                                .any(|e| refined.edge_sharpness[e as usize] > 0.0)
                    })
                    .expect("the E-face of d–y₁");
                let e_pts: Vec<DVec3> = refined
                    .topo
                    .face(e_face as usize)
                    .iter()
                    .map(|&v| positions[v as usize])
                    .collect();
                let at_mid = crate::subdiv::doo_sabin::face_limit(&e_pts)
                    .0
                    .distance((x + y) * 0.5);
                let now = far(&c);
                eprintln!(
                    "  level {level}: rule vs refine {:.1e} of the diagonal, same kind {same}; \
                     to the limits {:.3e} (×{:.4}); d to X {:.3e}, to P {:.3e}; \
                     a {} corners, size {:.4}; b {} corners, size {:.4} (|PC₀| {:.4}, |PX| {:.4}); \
                     centroids of smooth faces at the dart: to the segment ≤ {:.3e}, to X ≥ {:.3e}; \
                     at y₁: to the segment ≤ {:.3e}, to Y ≥ {:.3e}; \
                     the E-face of d–y₁ to (X + Y)/2 {:.3e}",
                    gap / diag,
                    now / diag,
                    now / last,
                    c.pts[id_d].distance(x) / diag,
                    c.pts[id_d].distance(p) / diag,
                    c.faces[fa].0.len(),
                    size(&c, fa) / diag,
                    c.faces[fb].0.len(),
                    size(&c, fb) / diag,
                    p.distance(c0) / diag,
                    p.distance(x) / diag,
                    at_dart.0 / diag,
                    at_dart.1 / diag,
                    at_y1.0 / diag,
                    at_y1.1 / diag,
                    at_mid / diag,
                );
                assert!(gap < 1e-14 * diag && same, "{name} level {level}");
                if level == 1 {
                    first = (at_dart, at_y1);
                    first_mid = at_mid;
                }
                if level == 8 {
                    // The limit points at both approach the boundary segment P–C₀ and
                    // on it X and Y, not P (by ≈ 0.70 per level).
                    let ((s1, x1), (t1, y1)) = first;
                    let ((s8, x8), (t8, y8)) = (at_dart, at_y1);
                    assert!(s8 < 0.1 * s1 && x8 < 0.1 * x1, "{name}");
                    assert!(t8 < 0.1 * t1 && y8 < 0.1 * y1, "{name}");
                    let rate = s8 / previous.0 .0;
                    assert!((0.6..0.8).contains(&rate), "{name}: {rate}");
                    let mid_rate = at_mid / previous_mid;
                    assert!(
                        at_mid < 0.15 * first_mid && (0.6..0.8).contains(&mid_rate),
                        "{name}"
                    );
                }
                previous = (at_dart, at_y1);
                previous_mid = at_mid;
                last = now;
            }
            // The long run: every point to its limit, by the second eigenvalue.
            let mut deep = c.clone();
            for _ in 0..34 {
                deep = deep.child();
            }
            // The contraction at level 40, then on to level 120.
            let (before, after) = (far(&deep), far(&deep.child()));
            let rate = after / before;
            for _ in 0..80 {
                deep = deep.child();
            }
            eprintln!(
                "  after 120 levels: d to X {:.1e}, y₁ to Y {:.1e} of the diagonal; ×{rate:.6} per level at level 40",
                deep.pts[id_d].distance(x) / diag,
                deep.pts[id_y1].distance(y) / diag,
            );
            assert!(
                deep.pts[id_d].distance(x) < 1e-12 * diag
                    && deep.pts[id_y1].distance(y) < 1e-12 * diag
            );
            assert!((rate - spectrum[2]).abs() < 1e-3, "{name}");
            // a's F-face keeps the segment P–C₀ (both pinned), b's shrinks onto P–X.
            assert!((size(&deep, fa) - p.distance(c0)).abs() < 1e-9 * diag);
            assert!((size(&deep, fb) - p.distance(x)).abs() < 1e-9 * diag);
        }
    }

    /// The limit of every point of `c` as weights on its pinned points (the system's
    /// eigenvalue 1; every other eigenvalue is below 1, so the limit does not depend on
    /// the other points): the limit of the system with one pinned point at 1, the rest 0.
    fn limit_weights(c: &Closed, levels: usize) -> Vec<Vec<(usize, f64)>> {
        let pinned: Vec<usize> = (0..c.pts.len()).filter(|&i| c.pinned[i]).collect();
        let mut out = vec![Vec::new(); c.pts.len()];
        for &j in &pinned {
            let mut unit = c.clone();
            for (i, p) in unit.pts.iter_mut().enumerate() {
                *p = DVec3::X * f64::from(u8::from(i == j));
            }
            for _ in 0..levels {
                unit = unit.child();
            }
            for (i, w) in out.iter_mut().enumerate() {
                w.push((j, unit.pts[i].x));
            }
        }
        out
    }

    /// A limit as weights on cage vertices.
    type Weights = Vec<(u32, f64)>;

    /// The survey's other layouts refused for the vertex beside the corner: on grid_quads
    /// and grid_wavy creases from the border side by side (2-7, 3-8), next to both
    /// corners (1-6, 3-8), a crease whose quad's fourth corner is another's dart (2-7,
    /// 5-6), two short creases meeting at an interior corner vertex (7-12, 12-13, `t
    /// corner` at 12); on torus_quads two spurs side by side from the sharp equator (6-7,
    /// 12-13). Their dart edges' faces refine on their own too ([`Closed`], the same rule
    /// as `refine` to 1e-14 of the diagonal at levels 1–5, the same kind each level);
    /// every dart point converges to a fixed affine combination of the corner vertices of
    /// those faces (asserted as fractions, the same on both grids): 1-6 and 3-8 each
    /// (61 P + 28 C₀)/89, as `1 6` alone, and so does 5-6 beside 2-7, whose dart 7
    /// contracts onto its corner 2 as the plain pair does (in the face (1, 2, 7, 6) the
    /// other dart's child is a smooth corner point); at 2-7 with 3-8 the middle face
    /// (7, 2, 3, 8) keeps the segment 2-3 and the limits are (125·2 + 32·3 + 12·4)/169
    /// and (272·2 + 555·3 + 356·4)/1183 (vertex ids for their positions), on the
    /// boundary polygon of grid_quads but off grid_wavy's (4.7e-4 and 1.5e-3 of the
    /// diagonal: vertex 4 is off the line of 2 and 3); at the interior corner both darts
    /// contract onto it (the three faces around 12 are one pair, by ≈ 0.854 per level);
    /// the torus spurs' darts go to (41·6 + 14·12)/55 and (14·6 + 41·12)/55, on the
    /// straight equator edge 6-12 between the two corner vertices. Run with `--ignored
    /// --nocapture`.
    #[test]
    #[ignore]
    fn darts_beside_corners_measured() {
        let mut weights_of: Vec<(String, Vec<Weights>)> = Vec::new();
        let torus_t = "t crease 9/1/0 0 6 12 18 24 30 36 42 0 inf\n";
        // (cage, tags, each dart onto a corner vertex, on the boundary polygon, the
        // limits' weights, read off as fractions)
        type Case<'a> = (&'a str, String, [bool; 2], bool, Vec<Weights>);
        let mut cases: Vec<Case> = Vec::new();
        let over =
            |d: f64, w: &[(u32, f64)]| -> Weights { w.iter().map(|&(v, x)| (v, x / d)).collect() };
        for name in ["grid_quads", "grid_wavy"] {
            for (tags, onto_corner, side_by_side, weights) in [
                (
                    "t crease 2/1/0 2 7 inf\nt crease 2/1/0 3 8 inf\n",
                    [false, false],
                    true,
                    vec![
                        over(169.0, &[(2, 125.0), (3, 32.0), (4, 12.0)]),
                        over(1183.0, &[(2, 272.0), (3, 555.0), (4, 356.0)]),
                    ],
                ),
                (
                    "t crease 2/1/0 1 6 inf\nt crease 2/1/0 3 8 inf\n",
                    [false, false],
                    false,
                    vec![
                        over(89.0, &[(0, 28.0), (1, 61.0)]),
                        over(89.0, &[(3, 61.0), (4, 28.0)]),
                    ],
                ),
                (
                    "t crease 2/1/0 2 7 inf\nt crease 2/1/0 5 6 inf\n",
                    [false, true],
                    false,
                    vec![over(89.0, &[(0, 28.0), (5, 61.0)]), vec![(2, 1.0)]],
                ),
            ] {
                // On the boundary but where the middle face of the creases side by side
                // mixes in a third corner vertex off the line of the other two.
                let on_boundary = name == "grid_quads" || !side_by_side;
                cases.push((name, tags.to_string(), onto_corner, on_boundary, weights));
            }
            // Two short creases meeting at an interior corner vertex.
            cases.push((
                name,
                "t crease 2/1/0 7 12 inf\nt crease 2/1/0 12 13 inf\nt corner 1/1/0 12 inf\n"
                    .to_string(),
                [true, true],
                false,
                vec![vec![(12, 1.0)], vec![(12, 1.0)]],
            ));
        }
        // Two spurs side by side from the torus' sharp equator (corner vertices 6, 12).
        cases.push((
            "torus_quads",
            format!("{torus_t}t crease 2/1/0 6 7 inf\nt crease 2/1/0 12 13 inf\n"),
            [false, false],
            false,
            vec![
                over(55.0, &[(6, 41.0), (12, 14.0)]),
                over(55.0, &[(6, 14.0), (12, 41.0)]),
            ],
        ));
        for (name, tags, onto_corner, on_boundary, expected) in &cases {
            let (name, tags) = (*name, tags.as_str());
            {
                let s = surface(name, tags);
                let diag = diagonal(&s);
                let base = s.base_level();
                let pos = s.base_positions();
                let darts: Vec<u32> = (0..base.topo.vertex_count() as u32)
                    .filter(|&v| base.rule[v as usize] == Rule::Dart)
                    .collect();
                let reasons: Vec<_> = darts.iter().map(|&v| dart_refusal(base, v)).collect();
                let cage = Closed::of(base, pos);
                eprintln!(
                    "{name} {}: exact {}, {} faces, {} points; darts {darts:?}: {reasons:?}",
                    tags.trim().replace('\n', ", "),
                    s.has_exact_evaluation(),
                    cage.faces.len(),
                    cage.pts.len()
                );
                let mut c = cage.clone();
                for level in 1..=5 {
                    c = c.child();
                    let (refined, positions) = s.refine(level);
                    let (gap, same) = c.against(&refined, &positions);
                    eprintln!(
                        "  level {level}: rule vs refine {:.1e} of the diagonal, same kind {same}",
                        gap / diag
                    );
                    assert!(gap < 1e-14 * diag && same, "{name} {tags} level {level}");
                }
                // The contraction: the step at level 40 against level 39.
                let mut deep = cage.clone();
                for _ in 0..39 {
                    deep = deep.child();
                }
                let step = |c: &Closed| {
                    let next = c.child();
                    c.pts
                        .iter()
                        .zip(&next.pts)
                        .map(|(p, q)| p.distance(*q))
                        .fold(0.0, f64::max)
                };
                let rate = step(&deep.child()) / step(&deep);
                for _ in 0..160 {
                    deep = deep.child();
                }
                let weights = limit_weights(&cage, 200);
                let vertex_of = |i: usize| {
                    (0..pos.len() as u32)
                        .find(|&v| pos[v as usize] == cage.pts[i])
                        .expect("a cage vertex")
                };
                let mut named = Vec::new();
                for (k, &d) in darts.iter().enumerate() {
                    let i = nearest(&cage, pos[d as usize]);
                    let w: Vec<(u32, f64)> = weights[i]
                        .iter()
                        .filter(|w| w.1.abs() > 1e-15)
                        .map(|&(j, w)| (vertex_of(j), w))
                        .collect();
                    let sum: DVec3 = w.iter().map(|&(v, x)| pos[v as usize] * x).sum();
                    let nearest_corner = (0..pos.len())
                        .filter(|&v| base.rule[v] == Rule::Corner)
                        .map(|v| pos[v].distance(deep.pts[i]))
                        .fold(f64::INFINITY, f64::min);
                    // Its distance from the boundary polygon of the cage.
                    let t0 = &base.topo;
                    let off = (0..t0.edge_count() as u32)
                        .filter(|&e| t0.is_boundary_edge(e))
                        .map(|e| {
                            let [u, v] = t0.edge_vertices(e);
                            let (a, b) = (pos[u as usize], pos[v as usize]);
                            let t = ((deep.pts[i] - a).dot(b - a) / (b - a).length_squared())
                                .clamp(0.0, 1.0);
                            deep.pts[i].distance(a + (b - a) * t)
                        })
                        .fold(f64::INFINITY, f64::min);
                    eprintln!(
                        "  dart {d}: {:.1e} of the diagonal off the boundary polygon",
                        off / diag
                    );
                    assert_eq!(off < 1e-12 * diag, *on_boundary, "{name} {tags} {d}");
                    eprintln!(
                        "  dart {d}: limit = {}, to {:.1e} of the diagonal; {:.3e} from the \
                         nearest corner vertex; ×{rate:.6} per level at level 40",
                        w.iter()
                            .map(|(v, x)| format!("{x:.6}·{v}"))
                            .collect::<Vec<_>>()
                            .join(" + "),
                        deep.pts[i].distance(sum) / diag,
                        nearest_corner / diag
                    );
                    assert!(deep.pts[i].distance(sum) < 1e-12 * diag, "{name} {tags}");
                    assert!((w.iter().map(|x| x.1).sum::<f64>() - 1.0).abs() < 1e-12);
                    assert_eq!(
                        nearest_corner < 1e-12 * diag,
                        onto_corner[k],
                        "{name} {tags} {d}"
                    );
                    let want = &expected[k];
                    assert_eq!(w.len(), want.len(), "{name} {tags} {d}");
                    for (x, y) in w.iter().zip(want) {
                        assert!(x.0 == y.0 && (x.1 - y.1).abs() < 1e-12, "{name} {tags} {d}");
                    }
                    named.push(w);
                }
                let key = tags.to_string();
                match weights_of.iter().find(|(t, _)| *t == key) {
                    Some((_, w)) => {
                        for (x, y) in w.iter().flatten().zip(named.iter().flatten()) {
                            assert!(x.0 == y.0 && (x.1 - y.1).abs() < 1e-12, "{tags}");
                        }
                    }
                    None => weights_of.push((key, named)),
                }
            }
        }
    }

    /// The three faces round an interior corner vertex P between two short creases d₁–P
    /// and d₂–P (d₁, d₂ darts): a = (d₁, P, a₁₁, a₆), b = (d₁, b₈, d₂, P) with both
    /// darts, c = (d₂, c₁₈, c₁₇, P), named by the cage vertices of grid_quads' `7 12`,
    /// `12 13`, `t corner` 12 (a₁₁ beside P in a, a₆ opposite it). Points in the order
    /// P, d₁, d₂, a₆, a₁₁, b₈, c₁₇, c₁₈.
    #[derive(Clone, Debug)]
    struct CornerTriple {
        pts: [DVec3; 8],
    }

    impl CornerTriple {
        const P: usize = 0;
        const D1: usize = 1;
        const D2: usize = 2;
        /// Each face's corners (indices into `pts`) and the sharpness of the edge after
        /// each (d₁–P in a and b, P–d₂ in b and c).
        const FACES: [([usize; 4], [bool; 4]); 3] = [
            ([1, 0, 4, 3], [true, false, false, false]),
            ([1, 5, 2, 0], [false, false, true, true]),
            ([2, 7, 6, 0], [false, false, false, true]),
        ];

        fn face(&self, f: usize) -> FeatureFace {
            let (idx, sharp) = Self::FACES[f];
            FeatureFace {
                p: idx.iter().map(|&i| self.pts[i]).collect(),
                pinned: idx.iter().map(|&i| i == Self::P).collect(),
                sharp: sharp.to_vec(),
            }
        }

        fn faces(&self) -> Vec<FeatureFace> {
            (0..3).map(|f| self.face(f)).collect()
        }

        /// The rule, as [`CornerPair::child`] for two faces: each face's F-face by the
        /// feature rules (P kept, the other corners' smooth corner points: no corner but
        /// P touches a sharp edge of its own face, except the darts), the dart points
        /// the means of the two smooth corner points at each dart (d₁ in a and b, d₂ in
        /// b and c).
        fn child(&self) -> CornerTriple {
            let (a, b, c) = (self.face(0), self.face(1), self.face(2));
            let mut next = self.clone();
            for (f, face) in [&a, &b, &c].into_iter().enumerate() {
                let (corners, sharp) = f_face_corners(face);
                assert_eq!(corners.len(), 4);
                let child = feature_face(&corners, &sharp);
                for (k, &i) in Self::FACES[f].0.iter().enumerate() {
                    next.pts[i] = child.p[k];
                }
            }
            next.pts[Self::D1] = (corner_point(&a.p, 0) + corner_point(&b.p, 0)) * 0.5;
            next.pts[Self::D2] = (corner_point(&b.p, 2) + corner_point(&c.p, 0)) * 0.5;
            next
        }
    }

    /// Two short creases meeting at an interior corner vertex: grid_quads and grid_wavy
    /// with `t crease 2/1/0 7 12 inf`, `t crease 2/1/0 12 13 inf`, `t corner 1/1/0 12
    /// inf` (both darts refused until corner3b: the vertex beside the corner, 11 in (6, 7,
    /// 12, 11), 17 in (12, 13, 18, 17), is smooth; now taken as a [`PairThird`]'s triple,
    /// `corner_triple_tests`). Measured: the three faces round 12 between and
    /// beside the two sharp edges refine on their own by [`CornerTriple::child`] (the
    /// same points as `refine` at levels 1–6, three quads of the same kind each level);
    /// its map of (P, d₁, d₂, a₆, a₁₁, b₈, c₁₇, c₁₈), in 32nds, is the closed form below,
    /// spectrum 1, (19 ± √73)/32, (37 ± √217)/64, (35 ± √73)/64, ½; the leading
    /// (19 + √73)/32 = 0.860750 is the cone rate of a plain quad with one corner pinned
    /// (`cone_collapse_rate`, cube_corner's), its mode symmetric, d₁ = d₂ = a₁₁ = c₁₇ = v,
    /// a₆ = b₈ = c₁₈ = (√73 − 1)/6 · v: all three faces collapse onto P along one
    /// direction (the two sharp edges leave P alike in the limit), the next mode
    /// (antisymmetric, (37 + √217)/64 = 0.808296) closing the angle between them by
    /// 0.939 per level; on grid_quads that direction is P's diagonal towards 8 (b's
    /// fourth corner), and the fourth face at P, (11, 12, 17, 16), a plain quad with P
    /// pinned, collapses at the same rate towards 16. Run with `--ignored --nocapture`.
    #[test]
    #[ignore]
    fn interior_corner_triple_measured() {
        let tags = "t crease 2/1/0 7 12 inf\nt crease 2/1/0 12 13 inf\nt corner 1/1/0 12 inf\n";
        let (r73, r217) = (73f64.sqrt(), 217f64.sqrt());
        let lead = (19.0 + r73) / 32.0;
        let second = (37.0 + r217) / 64.0;
        let spectrum = [
            1.0,
            lead,
            (19.0 - r73) / 32.0,
            second,
            (37.0 - r217) / 64.0,
            (35.0 + r73) / 64.0,
            (35.0 - r73) / 64.0,
            0.5,
        ];
        // The map in 32nds, rows and columns P, d₁, d₂, a₆, a₁₁, b₈, c₁₇, c₁₈.
        let closed: [[f64; 8]; 8] = [
            [32.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [6.0, 18.0, 1.0, 3.0, 1.0, 3.0, 0.0, 0.0],
            [6.0, 1.0, 18.0, 0.0, 0.0, 3.0, 1.0, 3.0],
            [2.0, 6.0, 0.0, 18.0, 6.0, 0.0, 0.0, 0.0],
            [6.0, 2.0, 0.0, 6.0, 18.0, 0.0, 0.0, 0.0],
            [2.0, 6.0, 6.0, 0.0, 0.0, 18.0, 0.0, 0.0],
            [6.0, 0.0, 2.0, 0.0, 0.0, 0.0, 18.0, 6.0],
            [2.0, 0.0, 6.0, 0.0, 0.0, 0.0, 6.0, 18.0],
        ];
        assert!(
            (super::super::features::cone_collapse_rate([4usize; 4].into_iter()) - lead).abs()
                < 1e-12
        );
        for name in ["grid_quads", "grid_wavy"] {
            let s = surface(name, tags);
            let diag = diagonal(&s);
            let base = s.base_level();
            let pos = s.base_positions();
            // Taken since corner3b (`corner_triple_refusal`, `PairThird`).
            for d in [7, 13] {
                assert_eq!(dart_refusal(base, d), None, "{name} {d}");
            }
            assert!(s.has_exact_evaluation(), "{name}");
            let ids = [12usize, 7, 13, 6, 11, 8, 17, 18];
            let cage = CornerTriple {
                pts: ids.map(|v| pos[v]),
            };
            // The triple's faces are the cage's, with their sharp edges and corner.
            assert_eq!(
                faces_against(&cage.faces(), base, pos),
                (0.0, true),
                "{name}"
            );
            let angle = |c: &CornerTriple| {
                let p = c.pts[CornerTriple::P];
                (c.pts[CornerTriple::D1] - p).angle_between(c.pts[CornerTriple::D2] - p)
            };
            let mut c = cage.clone();
            for level in 1..=6 {
                c = c.child();
                let (refined, positions) = s.refine(level);
                let (gap, same) = faces_against(&c.faces(), &refined, &positions);
                eprintln!(
                    "{name} level {level}: rule vs refine {:.1e} of the diagonal, same kind {same}; \
                     the sharp edges at P {:.4} rad apart",
                    gap / diag,
                    angle(&c)
                );
                assert!(gap < 1e-14 * diag && same, "{name} level {level}");
            }
            // The map, by unit moves of each point's x.
            let from = cage.child();
            let mut worst_row = 0.0f64;
            let mut m = vec![vec![0.0; 8]; 8];
            for k in 0..8 {
                let mut moved = cage.clone();
                moved.pts[k] += DVec3::X * 0.125;
                let to = moved.child();
                for i in 0..8 {
                    m[i][k] = (to.pts[i].x - from.pts[i].x) * 8.0;
                    worst_row = worst_row.max((m[i][k] * 32.0 - closed[i][k]).abs());
                }
            }
            let worst = super::dart_chain_tests::spectrum_error(&m, &spectrum);
            eprintln!(
                "{name}: map vs the closed form {worst_row:.1e} (32nds); characteristic \
                 polynomial vs 1, (19 ± √73)/32, (37 ± √217)/64, (35 ± √73)/64, ½: {worst:.1e}"
            );
            assert!(worst_row < 1e-12 && worst < 1e-14, "{name}");

            // The faces at P in the refinement, levels 1–8: the sizes (largest distance of
            // a corner from P) of those with a sharp edge (the triple's F-faces) and of the
            // others (the fourth face's F-face and the E-faces of the smooth edges at P).
            let p = pos[12];
            let mut previous = (0.0, 0.0);
            let mut ring_rates = (0.0, 0.0);
            for level in 1..=8 {
                let (refined, positions) = s.refine(level);
                let t = &refined.topo;
                let pv = (0..t.vertex_count() as u32)
                    .find(|&v| positions[v as usize] == p)
                    .expect("P kept");
                let (mut with_sharp, mut others, mut count) = (0.0f64, 0.0f64, 0);
                for f in t.vertex_faces(pv) {
                    let size = t
                        .face(f as usize)
                        .iter()
                        .map(|&v| positions[v as usize].distance(p))
                        .fold(0.0, f64::max);
                    if t.face_edges(f as usize)
                        .any(|e| refined.edge_sharpness[e as usize] > 0.0)
                    {
                        with_sharp = with_sharp.max(size);
                    } else {
                        others = others.max(size);
                    }
                    count += 1;
                }
                if level > 1 {
                    ring_rates = (with_sharp / previous.0, others / previous.1);
                }
                eprintln!(
                    "{name} level {level}: {count} faces at P; with a sharp edge {:.3e} of the \
                     diagonal (×{:.4}), the others {:.3e} (×{:.4})",
                    with_sharp / diag,
                    ring_rates.0,
                    others / diag,
                    ring_rates.1
                );
                // P's valence doubles less two each level, as at a cone point.
                assert_eq!(count, (2 << level) + 2, "{name} level {level}");
                previous = (with_sharp, others);
            }
            assert!(
                (0.80..lead).contains(&ring_rates.0),
                "{name} {ring_rates:?}"
            );
            assert!(
                (0.85..lead).contains(&ring_rates.1),
                "{name} {ring_rates:?}"
            );

            // The long run about P (the rule is affine: P at the origin).
            let p = cage.pts[CornerTriple::P];
            let mut deep = CornerTriple {
                pts: cage.pts.map(|q| q - p),
            };
            let size = |c: &CornerTriple| c.pts.iter().map(|q| q.length()).fold(0.0, f64::max);
            // The fourth face at P, a plain quad with P pinned: (12, 17, 16, 11).
            let mut fourth = FeatureFace {
                p: [12, 17, 16, 11].iter().map(|&v| pos[v] - p).collect(),
                pinned: vec![true, false, false, false],
                sharp: vec![false; 4],
            };
            let fourth_size = |f: &FeatureFace| f.p.iter().map(|q| q.length()).fold(0.0, f64::max);
            let (mut rate, mut fourth_rate, mut angle_rate) = (0.0, 0.0, 0.0);
            for level in 1..=200 {
                let next = deep.child();
                let (corners, sharp) = f_face_corners(&fourth);
                let fourth_next = feature_face(&corners, &sharp);
                if level == 200 {
                    rate = size(&next) / size(&deep);
                    fourth_rate = fourth_size(&fourth_next) / fourth_size(&fourth);
                    angle_rate = angle(&next) / angle(&deep);
                }
                deep = next;
                fourth = fourth_next;
            }
            // All points on one ray from P: their largest angle from d₁'s direction.
            let dir = deep.pts[CornerTriple::D1].normalize();
            let spread = deep.pts[1..]
                .iter()
                .map(|q| q.angle_between(dir))
                .fold(0.0, f64::max);
            let ratio = deep.pts[3].length() / deep.pts[CornerTriple::D1].length();
            let fourth_dir = fourth.p[2].normalize();
            eprintln!(
                "{name}: after 200 levels ×{rate:.6} per level (the fourth face ×{fourth_rate:.6}); \
                 the points {spread:.1e} rad off one ray from P, the sharp edges {:.1e} rad apart \
                 (×{angle_rate:.4} per level); |a₆|/|d₁| {ratio:.6}; direction {:.4?}, the fourth \
                 face's {:.4?}",
                angle(&deep),
                dir,
                fourth_dir
            );
            assert!(
                (rate - lead).abs() < 1e-6 && (fourth_rate - lead).abs() < 1e-6,
                "{name}"
            );
            assert!((angle_rate - second / lead).abs() < 1e-3, "{name}");
            assert!(
                spread < 1e-4 && (ratio - (r73 - 1.0) / 6.0).abs() < 1e-4,
                "{name}"
            );
            if name == "grid_quads" {
                let towards = |v: usize| (pos[v] - p).normalize();
                assert!(dir.distance(towards(8)) < 1e-4, "{dir}");
                assert!(fourth_dir.distance(towards(16)) < 1e-4, "{fourth_dir}");
            }
        }
    }
}

#[cfg(test)]
pub(super) mod corner_triple_tests {
    use super::dart_corner_tests::{known_points, KnownTally};
    use super::*;
    use crate::subdiv::doo_sabin_eval::features::{cover_sample, feature_cover_memo};
    use crate::subdiv::surface::{
        corpus_surface_tagged, level_two_diagonal as diagonal, SubdivSurface,
    };
    use crate::subdiv::{Options, Scheme};

    /// Two short creases 7-12 and 12-13 meeting at the interior corner vertex 12 of
    /// grid_quads and grid_wavy (docs/tessellation.md, "Two short creases meeting at an
    /// interior corner vertex").
    pub(in crate::subdiv::doo_sabin_eval) const TRIPLE_TAGS: &str =
        "t crease 2/1/0 7 12 inf\nt crease 2/1/0 12 13 inf\nt corner 1/1/0 12 inf\n";

    pub(in crate::subdiv::doo_sabin_eval) const TRIPLE_CAGES: [&str; 2] =
        ["grid_quads", "grid_wavy"];

    pub(in crate::subdiv::doo_sabin_eval) fn surface(name: &str) -> SubdivSurface {
        corpus_surface_tagged(name, TRIPLE_TAGS, Options::new(Scheme::DooSabin))
    }

    /// The fourth face at the corner vertex, (11, 12, 17, 16), split into the triangles
    /// (11, 12, 16) and (12, 17, 16) at 12: the corner vertex of valence 5.
    pub(in crate::subdiv::doo_sabin_eval) const SPLIT_FOURTH: (&str, &str) =
        ("f 12 13 18 17\n", "f 12 13 17\nf 13 18 17\n");

    /// The two cages, and each with [`SPLIT_FOURTH`].
    pub(in crate::subdiv::doo_sabin_eval) fn surfaces() -> Vec<(String, SubdivSurface)> {
        let mut all: Vec<(String, SubdivSurface)> = TRIPLE_CAGES
            .iter()
            .map(|&name| (name.to_string(), surface(name)))
            .collect();
        for name in TRIPLE_CAGES {
            let label = format!("{name} split at 12");
            let s =
                super::dart_survey::survey_cage(&label, name, &[SPLIT_FOURTH], &[], TRIPLE_TAGS);
            all.push((label, s));
        }
        all
    }

    /// The cage face with these corners (any order).
    fn face_of(s: &SubdivSurface, corners: [u32; 4]) -> usize {
        let t = &s.base_level().topo;
        (0..t.face_count())
            .find(|&f| {
                let mut v = t.face(f).to_vec();
                v.sort_unstable();
                let mut c = corners;
                c.sort_unstable();
                v == c
            })
            .expect("a face")
    }

    /// Both darts are taken and the cages are exact; the faces round the corner vertex 12
    /// are covered as docs/tessellation.md says: a = (7, 12, 11, 6) and c = (13, 18, 17,
    /// 12) by a dart half and two pair nodes (the kite of 6 / 18, the triangle of 11 /
    /// 17 pinched at 12), b = (7, 8, 13, 12) by the two dart halves and the pair node of
    /// 8, the fourth face (12, 17, 16, 11) by three plain nodes (two triangles and a kite,
    /// as at a cone point); all four with the cone reparameterization at 12, 154 levels
    /// deep. A third short crease at 12 stays refused.
    #[test]
    fn corner_triple_faces_are_covered_by_halves_and_pair_nodes() {
        for name in TRIPLE_CAGES {
            let s = surface(name);
            let base = s.base_level();
            for d in [7, 13] {
                assert_eq!(dart_refusal(base, d), None, "{name} {d}");
            }
            assert!(s.has_exact_evaluation(), "{name}");
            let layouts = [
                ([7, 12, 11, 6], 1, 2, 0),
                ([7, 8, 13, 12], 2, 1, 0),
                ([13, 18, 17, 12], 1, 2, 0),
                ([12, 17, 16, 11], 0, 0, 3),
            ];
            for (corners, darts, pairs, nodes) in layouts {
                let f = face_of(&s, corners);
                let cover = feature_cover_memo(&s, f).as_ref().expect("a cover");
                eprintln!(
                    "{name} {corners:?}: {} halves, {} pair nodes, {} nodes, {} cones, depth {}",
                    cover.darts.len(),
                    cover.pairs.len(),
                    cover.nodes.len(),
                    cover.cones.len(),
                    cover.depth
                );
                assert_eq!(
                    (cover.darts.len(), cover.pairs.len(), cover.nodes.len()),
                    (darts, pairs, nodes),
                    "{name} {corners:?}"
                );
                assert_eq!(cover.cones.len(), 1, "{name} {corners:?}");
                assert_eq!(cover.depth, TRIPLE_DEPTH, "{name} {corners:?}");
                assert!(cover.tiles_chart_grid(4, 101), "{name} {corners:?}");
            }
            // A third short crease at the corner (12-17) is not the triple: refused.
            let three = corpus_surface_tagged(
                name,
                &format!("{TRIPLE_TAGS}t crease 2/1/0 12 17 inf\n"),
                Options::new(Scheme::DooSabin),
            );
            assert!(
                dart_refusal(three.base_level(), 7).is_some() && !three.has_exact_evaluation(),
                "{name}: three creases"
            );
        }
    }

    /// Every region of the faces at the corner vertex and at the darts, sampled at the
    /// dyadic points i/2^m of its node parameter (m = 1…4) at the chart point its cover
    /// gives it, is a limit point the level-(2 + m) refinement knows exactly: a centroid
    /// (with its cos/sin-mask normal), a sharp-edge midpoint (the boundary), or the corner
    /// vertex.
    #[test]
    fn corner_triple_dyadic_points_are_known_limit_points() {
        for (name, s) in surfaces() {
            let diag = diagonal(&s);
            let t = &s.base_level().topo;
            let p12 = s.base_positions()[12];
            for m in 1..=4usize {
                let (known, centroids) = known_points(&s, 2 + m);
                let mut tally = KnownTally::default();
                for f in (0..t.face_count())
                    .filter(|&f| t.face(f).iter().any(|&v| [7, 12, 13].contains(&v)))
                {
                    let cover = feature_cover_memo(&s, f).as_ref().expect("a cover");
                    for x in dyadic_charts(cover, m, true) {
                        let sample = cover_sample(cover, x, DMat2::IDENTITY).expect("a region");
                        tally.add(sample, p12, &known, &centroids, diag);
                    }
                }
                tally.assert_within(&format!("{name} m = {m}"), 2 + m, [1e-12, 1e-12, 1e-9]);
            }
        }
    }

    /// Inside each face at the darts every region holding a point of another region's
    /// side gives it the same position.
    #[test]
    fn corner_triple_regions_meet_inside_their_faces() {
        for (name, s) in surfaces() {
            super::assert_regions_meet_inside_their_faces(&name, &s, 50);
        }
    }
}
