//! Darts (docs/tessellation.md, "Darts"): an infinitely sharp edge whose two ends are
//! smooth vertices otherwise.

use glam::{DMat2, DVec2, DVec3};

use super::features::{
    eval_feature, f_face_corners, feature_anchor, feature_corner, feature_face,
    feature_star_supported, is_chord, newell_normal, CornerKind, FaceLevelOne, FeatureFace,
    FeatureNode, FeatureStar,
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

/// The star a [`PairNode`] refines: next to an isolated dart edge, or next to the end edge
/// of a sharp chain.
#[derive(Clone, Debug)]
pub(super) enum PairNodeStar {
    Dart(PairStar),
    Chain(Box<CornerPairStar>),
}

impl PairNodeStar {
    /// Position, ∂s, ∂t (node parameter) and exact normal.
    pub(super) fn eval(&self, uv: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        match self {
            PairNodeStar::Dart(star) => Some(eval_pair_star(star, uv)),
            PairNodeStar::Chain(star) => eval_corner_pair_star(star, uv),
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
#[derive(Clone, Debug)]
pub(super) struct DartHalf {
    pub(super) star: HalfStar,
    tri: [DVec2; 3],
    /// The half at corner (1,0) (b's face), else at (0,1).
    lead: bool,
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
        0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs()
    }

    /// d(s, t)/d(chart).
    pub(super) fn jacobian(&self) -> DMat2 {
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
    pub(super) fn locate(&self, x: DVec2, slack: f64) -> Option<DVec2> {
        let t = &self.tri;
        let ab = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0]);
        let inside = ab.x >= -slack && ab.y >= -slack && ab.x + ab.y <= 1.0 + slack;
        inside.then(|| (self.jacobian() * (x - t[0])).clamp(DVec2::ZERO, DVec2::ONE))
    }

    /// Barycentric minimum of `x` (positive strictly inside).
    pub(super) fn inside(&self, x: DVec2) -> f64 {
        let t = &self.tri;
        let ab = DMat2::from_cols(t[1] - t[0], t[2] - t[0]).inverse() * (x - t[0]);
        ab.x.min(ab.y).min(1.0 - ab.x - ab.y)
    }
}

/// Whether the darts of `base` are ones the evaluation handles: an interior vertex
/// whose sharp edge ends in a dart at its other end too, the edge's two faces having no
/// other sharp edge and no corner vertex (at valence 3 the dart's V-face collapses:
/// `FaceLevelOne::dart_three_regions`); or one whose sharp edge ends at a corner vertex
/// ([`dart_to_corner_supported`]) or at a crease vertex, the end of a sharp chain
/// ([`dart_chain_supported`]).
pub(super) fn darts_supported_on(base: &crate::subdiv::level::Level) -> bool {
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
            if base.rule[other as usize] == Rule::Crease {
                return dart_chain_supported(base, v, e);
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
fn dart_to_corner_supported(
    base: &crate::subdiv::level::Level,
    v: u32,
    e: u32,
    other: u32,
) -> bool {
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

/// The end edge `e` of a sharp chain at dart `v` (its other end a crease vertex): taken
/// when the dart is interior of valence ≥ 4 and the edge's two faces have no other sharp
/// edge and no corner vertex (docs/tessellation.md, "A sharp chain ending in a dart");
/// the cover's tiling check decides the rest.
fn dart_chain_supported(base: &crate::subdiv::level::Level, v: u32, e: u32) -> bool {
    let t = &base.topo;
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    !t.is_boundary_vertex(v)
        && t.vertex_ring(v).len() >= 4
        && !t.is_boundary_edge(e)
        && t.edge_faces(e).all(|f| {
            t.face_edges(f as usize).filter(|&x| sharp(x)).count() == 1
                && t.face(f as usize)
                    .iter()
                    .all(|&w| base.rule[w as usize] != Rule::Corner)
        })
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
#[derive(Clone, Debug)]
struct CornerPair {
    a: FeatureFace,
    b: FeatureFace,
    /// The common limit of both faces ([`CornerPair::new`]), the same for every child.
    limit: DVec3,
    /// The surface's normal there, at a chain's end (at a corner vertex there is none).
    normal: Option<DVec3>,
}

impl CornerPair {
    /// The pair of faces `a`, `b` with their common limit: the corner vertex; at the end
    /// of a sharp chain (the edge's far end a crease vertex, not pinned) the pair refined
    /// until it is 1e-15 of its size (it contracts by ¾ per level, docs/tessellation.md,
    /// "A sharp chain ending in a dart"), and the normal there: the two faces' Newell
    /// normals once the pair is 1e-6 of its size (its shape is then its two leading
    /// modes', ¾ across the edge and (15 + √33)/32 along it, to (½ / 0.656)^48 ≈ 2e-6;
    /// smaller, the rounding of the positions takes over).
    fn new(a: FeatureFace, b: FeatureFace) -> CornerPair {
        let mut pair = CornerPair {
            a,
            b,
            limit: DVec3::ZERO,
            normal: None,
        };
        if pair.a.pinned[1] {
            pair.limit = pair.a.p[1];
            return pair;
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
        let refine = |f: &FeatureFace| {
            let (mut corners, sharp) = f_face_corners(f);
            corners[0] = (dart, CornerKind::Smooth);
            feature_face(&corners, &sharp)
        };
        CornerPair {
            a: refine(&self.a),
            b: refine(&self.b),
            limit: self.limit,
            normal: self.normal,
        }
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
        if self.anchors().is_none()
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
/// node takes over), or to [`MAX_DEPTH`] ([`CHAIN_END_DEPTH`] at a chain's end;
/// bilinear between the anchors; the corner (1,1) itself is the pair's limit).
pub(super) fn eval_corner_pair_star(
    root: &CornerPairStar,
    mut uv: DVec2,
) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
    if (DVec2::ONE - uv).max_element() < 1e-12 {
        // Derivatives 2⁻²¹ of the node towards its centre along the diagonal, as at the
        // pair's limit of [`eval_pair_star`], and the normal there at a corner vertex (a
        // chain's end has its own); the position is the pair's limit.
        let inside = DVec2::ONE - DVec2::splat(0.5f64.powi(21));
        let (_, du, dv, normal) = eval_corner_pair_star(root, inside)?;
        return Some((root.pair.limit, du, dv, root.pair.normal.or(normal)));
    }
    let depth = if root.pair.a.pinned[1] {
        MAX_DEPTH
    } else {
        CHAIN_END_DEPTH
    };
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
        let (p, q) = (t1.half_edge(h).origin, t1.half_edge(t1.next(h)).origin);
        let rule = |v: u32| l1.rule[v as usize];
        let other = t1.half_edge(twin).face as usize;
        // g leads with the edge from the dart (it is a), or ends with it (it is b).
        let (d, g_a, g_b, in_b) = match (rule(p), rule(q)) {
            (Rule::Dart, Rule::Crease) => (p, g, other, false),
            (Rule::Crease, Rule::Dart) => (q, other, g, true),
            _ => return None,
        };
        let (a, b) = (self.face_at(g_a, d).0, self.face_at(g_b, d).0);
        let f = if in_b { &b } else { &a };
        let o =
            f.p.iter()
                .position(|&x| x == self.one.positions[y as usize])?;
        let star = CornerPairStar {
            faces: [
                self.face_at(ring[0], y).0,
                self.face_at(ring[1], y).0,
                self.face_at(ring[3], y).0,
            ],
            pair: CornerPair::new(a, b),
            corner: Some((in_b, o)),
        };
        star.supported(3).then_some(star)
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
            pair: CornerPair::new(a, b),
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
        })
    }
}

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
                                found.push(p.star.eval(st).unwrap().0);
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
mod dart_corner_tests {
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
                assert!(cover.pairs.is_empty());
                for x in dyadic_charts(cover, m, true) {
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
/// dart"; evaluated where `Options::doo_sabin_chain_ends` asks for it): an open chain of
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

    /// det(m − λI) by Gaussian elimination with partial pivoting.
    fn char_det(m: &[Vec<f64>], lambda: f64) -> f64 {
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

    fn diagonal(s: &SubdivSurface) -> f64 {
        let p = &s.uniform_limit_mesh(2).positions;
        let lo = p.iter().fold(glam::Vec3::INFINITY, |a, q| a.min(*q));
        let hi = p.iter().fold(glam::Vec3::NEG_INFINITY, |a, q| a.max(*q));
        (hi - lo).length() as f64
    }

    /// Every region of every face with a feature cover, sampled at the dyadic points
    /// i/2^m of its node parameter (m = 1…3) at the chart point its cover gives it, is a
    /// limit point the level-(2 + m) refinement knows exactly: a centroid of a face
    /// without a sharp edge (with its cos/sin-mask normal), a midpoint of a sharp edge
    /// without a dart or corner vertex (Chaikin keeps it), a corner vertex, or a chain
    /// end's limit (the end pair of the cage refined to 1e-15 by the rule written out
    /// here).
    #[test]
    fn dart_chain_dyadic_points_are_known_limit_points() {
        use crate::subdiv::doo_sabin::face_limit;
        use crate::subdiv::doo_sabin_eval::features::{cover_sample, feature_cover_memo};
        for (name, tags) in CHAINS {
            let s = with_tags(name, tags);
            assert!(s.has_exact_evaluation(), "{name} {tags}");
            let diag = diagonal(&s);
            let base = s.base_level();
            let ends: Vec<DVec3> = (0..base.topo.vertex_count() as u32)
                .filter(|&v| base.rule[v as usize] == Rule::Dart)
                .map(|d| end_pair(base, s.base_positions(), d).limit())
                .collect();
            assert_eq!(ends.len(), 2);
            for m in 1..=3usize {
                let (refined, positions) = s.refine(2 + m);
                let t = &refined.topo;
                let sharp = |e: u32| refined.edge_sharpness[e as usize] > 0.0;
                let rule = |v: u32| refined.rule[v as usize];
                let mut centroids = Vec::new();
                for f in 0..t.face_count() {
                    if !t.face_edges(f).any(sharp) {
                        let pts: Vec<DVec3> =
                            t.face(f).iter().map(|&v| positions[v as usize]).collect();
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
                let (mut count, mut at_end) = (0, 0);
                let (mut worst, mut worst_angle, mut worst_other, mut worst_end) =
                    (0.0f64, 0.0f64, 0.0f64, 0.0f64);
                for f in 0..base.topo.face_count() {
                    let Some(cover) = feature_cover_memo(&s, f).as_ref() else {
                        continue;
                    };
                    for x in dyadic_charts(cover, m, true) {
                        let (p, du, dv, normal) = cover_sample(cover, x, DMat2::IDENTITY).unwrap();
                        count += 1;
                        let end = ends
                            .iter()
                            .map(|q| q.distance(p))
                            .fold(f64::INFINITY, f64::min);
                        let other = others
                            .iter()
                            .map(|q| q.distance(p))
                            .fold(f64::INFINITY, f64::min);
                        let centroid = centroids
                            .iter()
                            .map(|(c, n)| (c.distance(p), n))
                            .min_by(|a, b| a.0.total_cmp(&b.0))
                            .unwrap();
                        if end <= other.min(centroid.0) {
                            at_end += 1;
                            worst_end = worst_end.max(end / diag);
                        } else if centroid.0 <= other {
                            worst = worst.max(centroid.0 / diag);
                            let got = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                            let n = centroid.1;
                            worst_angle =
                                worst_angle.max(got.cross(*n).length().atan2(got.dot(*n)));
                        } else {
                            worst_other = worst_other.max(other / diag);
                        }
                    }
                }
                eprintln!(
                    "{name} {} m = {m}: {count} dyadic points of level {}: {at_end} at the ends \
                     (to {worst_end:e}), centroids to {worst:e} of the diagonal with normals to \
                     {worst_angle:e} rad, sharp-edge midpoints and corners to {worst_other:e}",
                    tags.trim(),
                    2 + m
                );
                assert!(count > 100 && at_end > 0, "{count} {at_end}");
                assert!(worst < 1e-14, "m = {m}: {worst:e}");
                assert!(worst_end < 1e-14, "m = {m}: {worst_end:e}");
                assert!(worst_other < 1e-12, "m = {m}: {worst_other:e}");
                assert!(worst_angle < 1e-10, "m = {m}: {worst_angle:e} rad");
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
            let diag = {
                let p = &s.uniform_limit_mesh(2).positions;
                let lo = p.iter().fold(glam::Vec3::INFINITY, |a, q| a.min(*q));
                let hi = p.iter().fold(glam::Vec3::NEG_INFINITY, |a, q| a.max(*q));
                (hi - lo).length() as f64
            };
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
                let mut by_features = CornerPair::new(feature(a, 0), feature(b, b.len() - 1));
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
}
