//! Exact limit evaluation at (face, u, v), feature-adaptively: where the face is a
//! regular patch (Catmull-Clark: B-spline, also along infinitely sharp creases and
//! boundaries; Loop: box spline) evaluate it in closed form; otherwise refine a local
//! neighbourhood of the face one level, step into the child containing (u, v) and try
//! again (as OpenSubdiv's feature-adaptive Far/Bfr patches do). Only the point exactly at
//! an extraordinary vertex never becomes regular; there the vertex's limit mask is exact.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use glam::{DMat2, DVec2, DVec3};

use super::crease::{self, Rule};
use super::level::Level;
use super::limit::{limit_point, sharp_sectors};
use super::patch::{
    bilinear, eval_bspline, eval_loop, BsplineRow, PatchSample, LOOP_DIRECTIONS, LOOP_LATTICE,
};
use super::rules::Split;
use super::surface::SubdivSurface;
use crate::mesh::tags::SHARPNESS_INFINITE;
use crate::tess::LimitSample;

/// One node of the per-face local refinement tree: a regular patch, ready to evaluate,
/// or an irregular neighbourhood to refine further.
// Nodes live behind an `Arc` each, so the inline grid costs no copies.
#[allow(clippy::large_enum_variant)]
enum Node {
    /// Inline (not boxed): a tessellator reads a root's grid once per batch, and one
    /// allocation is one fewer cache miss.
    Bspline([[DVec3; 4]; 4]),
    BoxSpline(Box<([DVec3; 12], usize)>),
    Irregular(Box<Local>),
}

/// A node of the refinement tree: surface, base face, sub-face, and the child taken at
/// each level (2 bits per level).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct NodeKey {
    surface: u64,
    face: u32,
    sub: u32,
    depth: u8,
    path: u64,
}

impl NodeKey {
    fn child(self, c: usize) -> NodeKey {
        NodeKey {
            depth: self.depth + 1,
            path: self.path | ((c as u64) << (2 * self.depth)),
            ..self
        }
    }
}

/// Nodes are cached per thread: neighbouring samples of a tessellation walk the same
/// refinement paths. Bounded (a B-spline node is ~400 bytes, so the bound is ~25 MB per
/// thread for a cage's worth of root patches); cleared when full. Large enough to hold
/// every root of a ~10k-face cage, since a tessellation visits each face several times
/// (rates, shared points, curves, interiors).
const NODE_CACHE_LIMIT: usize = 1 << 16;

/// Behind the per-thread caches, one cache shared by all threads (same bound): work
/// stealing hands a thread faces another one has already refined, and an irregular
/// face's tree costs far more to build than to look up. A node is a pure function of
/// its key, so which thread built it never changes a result. The lock is held only to
/// look up or insert, never while a node is built (no lock order, no deadlock).
fn shared_nodes() -> &'static Mutex<NodeMap> {
    static SHARED: OnceLock<Mutex<NodeMap>> = OnceLock::new();
    SHARED.get_or_init(|| Mutex::new(NodeMap::default()))
}

/// Multiplicative (Fx-style) hashing of the key's few integers: the cache is probed once
/// per refinement level of every evaluation, and SipHash dominated the profile.
#[derive(Default)]
struct NodeHasher(u64);

impl std::hash::Hasher for NodeHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u8(&mut self, i: u8) {
        self.write_u64(i as u64);
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type NodeMap = HashMap<NodeKey, Arc<Node>, std::hash::BuildHasherDefault<NodeHasher>>;

thread_local! {
    static NODES: RefCell<NodeMap> = RefCell::new(NodeMap::default());
    /// The nodes found last, replaced round-robin: a tessellator's batches alternate
    /// between the few faces around one edge, and an adaptive walk revisits the nodes
    /// above its sample, which these answer without a map probe.
    static RECENT: RefCell<Recent> = const { RefCell::new(Recent { nodes: [const { None }; RECENT_NODES], next: 0 }) };
}

const RECENT_NODES: usize = 8;

/// Root nodes of the (whole, not split) faces of one surface, by face index: the
/// tessellator asks for each root a handful of times (one batch per patch, per edge),
/// and a probe of the large node map misses the cache. Cleared with the map.
struct Roots {
    surface: u64,
    nodes: Vec<Option<Arc<Node>>>,
}

thread_local! {
    static ROOTS: RefCell<Roots> = const { RefCell::new(Roots { surface: u64::MAX, nodes: Vec::new() }) };
}

struct Recent {
    nodes: [Option<(NodeKey, Arc<Node>)>; RECENT_NODES],
    next: usize,
}

/// Refinement depth after which a sample is interpolated from the tiny face's corners
/// (its size is then 2⁻²⁴ of the base face: far below f32 precision).
const MAX_DEPTH: usize = 24;

/// A face with the one-ring of faces around its vertices: everything its limit surface
/// depends on. Local face 0 is the face of interest.
struct Local {
    level: Level,
    positions: Vec<DVec3>,
}

impl Local {
    /// Extract face `face` of `level` with every face touching one of its vertices, and
    /// with `rings` = 2 also every face touching those: Chaikin creasing decides a child
    /// edge's sharpness from all edges at its far end, so those must be present too.
    fn around(level: &Level, positions: &[DVec3], face: usize, rings: usize) -> Local {
        let (level, positions) = level.extract(positions, &[face as u32], rings);
        Local { level, positions }
    }
}

/// Levels of local refinement before the smooth limit mask is applied at a dart: the
/// smooth mask is not the dart's eigenvector, but its error shrinks with the neighbourhood
/// (by the subdominant eigenvalue, ≤ 0.6, per level), to < 1e-7 of the ring after 32.
const DART_DEPTH: usize = 32;

impl SubdivSurface {
    /// The exact limit point of vertex `v` of `level`. Where the rules around `v` still
    /// change (a semi-sharp feature decaying; Catmull-Clark non-quads) its neighbourhood is
    /// refined locally until they do; darts are refined a further [`DART_DEPTH`] levels
    /// (OpenSubdiv applies the smooth mask at the dart directly, which is not exact).
    pub fn exact_limit_point(
        &self,
        level: &Level,
        positions: &[DVec3],
        v: u32,
    ) -> Option<super::limit::LimitPoint> {
        if !level.has_limit(v) {
            return None;
        }
        let ready = |l: &Level, v: u32| {
            stationary_at(l, v)
                && (!self.rules().limit_needs_quads()
                    || l.topo
                        .vertex_faces(v)
                        .all(|f| l.topo.face_size(f as usize) == 4))
        };
        if ready(level, v) && level.rule[v as usize] != Rule::Dart {
            return limit_point(level, self.rules(), positions, v);
        }
        let topo = &level.topo;
        let h = *topo
            .vertex_ring(v)
            .iter()
            .find(|&&h| !level.hole[topo.half_edge(h).face as usize])?;
        let face = topo.half_edge(h).face as usize;
        let mut corner = topo.corner(h);
        let mut local = Local::around(level, positions, face, self.local_rings(level));
        let mut dart_levels = 0;
        // Sharpness < 10 decays to 0 within 10 levels; +1 for the quads.
        for _ in 0..(11 + DART_DEPTH) {
            let lv = local.level.topo.face(0)[corner];
            if ready(&local.level, lv) {
                if local.level.rule[lv as usize] != Rule::Dart || dart_levels == DART_DEPTH {
                    break;
                }
                dart_levels += 1;
            }
            local = self.refine_local(&local, corner);
            if self.rules().split() == Split::Quads {
                // The corner child of a quad split has the vertex at its corner 0.
                corner = 0;
            }
        }
        let local_v = local.level.topo.face(0)[corner];
        limit_point(&local.level, self.rules(), &local.positions, local_v)
    }

    /// Face rings a local neighbourhood needs (see [`Local::around`]).
    fn local_rings(&self, level: &Level) -> usize {
        let chaikin = self.crease_method() == crate::mesh::CreaseMethod::Chaikin;
        if chaikin && level.max_semi_sharpness() > 0.0 {
            2
        } else {
            1
        }
    }

    /// Exact limit position, derivatives and unit normal on cage face `face` at `uv`
    /// (for split n-gons, on sub-face `subface`), in the OpenSubdiv Bfr parameterization.
    pub fn evaluate_limit(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> LimitSample {
        FaceEvaluator::new(self, face, subface).eval(uv)
    }

    /// [`Self::evaluate_limit`] at every parameter of `uvs`, appended to `out` (bit for
    /// bit the same results). The face's patch is looked up once; on a regular B-spline
    /// patch, consecutive parameters with the same v share one [`BsplineRow`], so grid
    /// rows cost about a third of independent samples.
    pub fn evaluate_limit_many(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<LimitSample>,
    ) {
        FaceEvaluator::new(self, face, subface).eval_many(uvs, out);
    }

    /// The positions of [`Self::evaluate_limit_many`] (the same bits); on a regular
    /// B-spline patch without derivatives or normals.
    pub fn evaluate_limit_positions(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<glam::Vec3>,
    ) {
        FaceEvaluator::new(self, face, subface).positions_many(uvs, out);
    }

    /// The cached root node of a face (sub-face `sub` of a split n-gon).
    fn root_node(
        &self,
        key: NodeKey,
        split: Split,
        ngon: bool,
        face: usize,
        sub: u32,
    ) -> Arc<Node> {
        if ngon {
            return self.make_root(key, split, ngon, face, sub);
        }
        let known = ROOTS.with(|r| {
            let r = r.borrow();
            (r.surface == key.surface)
                .then(|| r.nodes.get(face).cloned().flatten())
                .flatten()
        });
        if let Some(node) = known {
            return node;
        }
        let node = self.make_root(key, split, ngon, face, sub);
        ROOTS.with(|r| {
            let mut r = r.borrow_mut();
            if r.surface != key.surface {
                r.surface = key.surface;
                r.nodes.clear();
            }
            if r.nodes.len() <= face {
                r.nodes
                    .resize(self.base_level().topo.face_count().max(face + 1), None);
            }
            r.nodes[face] = Some(node.clone());
        });
        node
    }

    fn make_root(
        &self,
        key: NodeKey,
        split: Split,
        ngon: bool,
        face: usize,
        sub: u32,
    ) -> Arc<Node> {
        self.node(key, || {
            let (level, positions) = (self.base_level(), self.base_positions());
            // A regular face's patch comes straight from the cage, without extracting
            // a local neighbourhood (most faces of a typical cage).
            if !ngon {
                if let Some(node) = regular_node(split, level, positions, face) {
                    return node;
                }
            }
            let local = Local::around(level, positions, face, self.local_rings(level));
            // Sub-face i of an n-gon is child quad i after one refinement.
            let local = if ngon {
                self.refine_local(&local, sub as usize)
            } else {
                local
            };
            self.classify(local)
        })
    }

    /// A regular patch if local face 0 is one, else the irregular neighbourhood itself.
    fn classify(&self, local: Local) -> Node {
        regular_node(self.rules().split(), &local.level, &local.positions, 0)
            .unwrap_or_else(|| Node::Irregular(Box::new(local)))
    }

    /// The cached node for `key`, built from `make` on a miss.
    fn node(&self, key: NodeKey, make: impl FnOnce() -> Node) -> Arc<Node> {
        let recent = RECENT.with(|r| {
            r.borrow()
                .nodes
                .iter()
                .flatten()
                .find(|(k, _)| *k == key)
                .map(|(_, n)| n.clone())
        });
        if let Some(node) = recent {
            return node;
        }
        let node = match NODES.with(|c| c.borrow().get(&key).cloned()) {
            Some(node) => node,
            None => self.insert_node(key, make),
        };
        RECENT.with(|r| {
            let mut r = r.borrow_mut();
            let i = r.next;
            r.nodes[i] = Some((key, node.clone()));
            r.next = (i + 1) % RECENT_NODES;
        });
        node
    }

    fn insert_node(&self, key: NodeKey, make: impl FnOnce() -> Node) -> Arc<Node> {
        let lock = || shared_nodes().lock().unwrap_or_else(|e| e.into_inner());
        let known = lock().get(&key).cloned();
        let node = known.unwrap_or_else(|| {
            let node = Arc::new(make());
            let mut shared = lock();
            if shared.len() >= NODE_CACHE_LIMIT {
                shared.clear();
            }
            shared.entry(key).or_insert(node).clone()
        });
        NODES.with(|c| {
            let mut cache = c.borrow_mut();
            if cache.len() >= NODE_CACHE_LIMIT {
                cache.clear();
                ROOTS.with(|r| r.borrow_mut().nodes.clear());
            }
            cache.insert(key, node.clone());
        });
        node
    }

    fn refine_local(&self, local: &Local, child: usize) -> Local {
        let (level, positions) = self.refine_level(local);
        let rings = self.local_rings(&level);
        Local::around(&level, &positions, child, rings)
    }

    /// The neighbourhood refined once (all of it; children are extracted from it).
    fn refine_level(&self, local: &Local) -> (Level, Vec<DVec3>) {
        let (level, stencils) = local
            .level
            .refine(self.rules(), self.crease_method(), "local patch")
            .expect("the refinement of a valid level is valid");
        let positions = stencils.apply(&local.positions);
        (level, positions)
    }

    /// Walks the refinement tree from `node` to the node holding `uv` and evaluates it;
    /// a regular patch it ends at is left in `leaf` (see [`replay_leaf`]).
    fn eval_adaptive(
        &self,
        mut key: NodeKey,
        mut node: Arc<Node>,
        mut uv: DVec2,
        leaf: &mut Option<(NodeKey, Arc<Node>)>,
    ) -> (PatchSample, Option<DVec3>) {
        let split = self.rules().split();
        // d(base uv)/d(local uv) composed so far: [du dv]_base = [du dv]_local · jac.
        let mut jac = DMat2::IDENTITY;
        loop {
            let depth = key.depth as usize;
            let local = match &*node {
                Node::Bspline(_) | Node::BoxSpline(_) => {
                    let sample = eval_regular(&node, uv).expect("a regular node");
                    if leaf.as_ref().map(|l| l.0) != Some(key) {
                        *leaf = Some((key, node.clone()));
                    }
                    return (transform(sample, jac), None);
                }
                Node::Irregular(local) => local,
            };
            let corners = local.level.topo.face_size(0);
            if let Some(c) = corner_at(uv, corners) {
                let v = local.level.topo.face(0)[c];
                let quads_ok = !self.rules().limit_needs_quads()
                    || local
                        .level
                        .topo
                        .vertex_faces(v)
                        .all(|f| local.level.topo.face_size(f as usize) == 4);
                // At a regular vertex keep refining: the child around it becomes a regular
                // patch with exact derivatives.
                let irregular = !regular_vertex(&local.level, split, v);
                if (irregular && stationary_at(&local.level, v) && quads_ok) || depth >= MAX_DEPTH {
                    return self.eval_corner(key, &node, local, v, uv, c, jac);
                }
            }
            if depth >= MAX_DEPTH {
                return (transform(self.interpolate_corners(local, uv), jac), None);
            }
            let (child, child_uv, step) = pick_child(split, uv);
            let child_key = key.child(child);
            let child_node = self.node(child_key, || {
                // One refinement yields all four children, and a tessellation visits them
                // all: cache the siblings from the same refinement.
                let (level, positions) = self.refine_level(local);
                let rings = self.local_rings(&level);
                for sibling in (0..4).filter(|&c| c != child) {
                    let k = key.child(sibling);
                    if !NODES.with(|c| c.borrow().contains_key(&k)) {
                        self.insert_node(k, || {
                            self.classify(Local::around(&level, &positions, sibling, rings))
                        });
                    }
                }
                self.classify(Local::around(&level, &positions, child, rings))
            });
            node = child_node;
            key = child_key;
            uv = child_uv;
            jac = step * jac;
        }
    }

    /// At an extraordinary (or feature) vertex: the limit mask gives the exact position
    /// and normal; derivatives by one-sided differences a short step inside the face.
    #[allow(clippy::too_many_arguments)]
    fn eval_corner(
        &self,
        key: NodeKey,
        node: &Arc<Node>,
        local: &Local,
        v: u32,
        uv: DVec2,
        corner: usize,
        jac: DMat2,
    ) -> (PatchSample, Option<DVec3>) {
        let depth = key.depth as usize;
        let limit = self.exact_limit_point(&local.level, &local.positions, v);
        let position = limit.map_or(local.positions[v as usize], |l| l.position);
        // At an infinitely sharp crease or corner, the normal of this face's own sector.
        let t = &local.level.topo;
        let sectors = if stationary_at(&local.level, v) {
            sharp_sectors(&local.level, self.rules(), &local.positions, v)
        } else {
            Vec::new()
        };
        let sector_normal = (sectors.len() >= 2)
            .then(|| {
                let ring = t.vertex_ring(v);
                let k = ring.iter().position(|&h| t.half_edge(h).face == 0)?;
                let n = ring.len();
                sectors
                    .iter()
                    .find(|s| (k + n - s.first) % n < s.count)
                    .map(|s| s.normal)
            })
            .flatten();
        let normal = sector_normal
            .or(limit.map(|l| l.normal))
            .filter(|n| n.is_finite());
        if depth >= MAX_DEPTH {
            // No room left for differences: the tiny face's chords are this face's
            // (one-sided) derivatives.
            let chords = self.interpolate_corners(local, uv);
            let s = PatchSample { position, ..chords };
            return (transform(s, jac), normal);
        }
        // A secant over 1/64 of the current face: at an extraordinary vertex the true
        // parametric derivatives are 0 or unbounded, so any finite value is a convention.
        let h = 1.0 / 64.0;
        let (d1, d2) = corner_axes(local.level.topo.face_size(0), corner);
        let sample_at = |p: DVec2| {
            self.eval_adaptive(key, node.clone(), p, &mut None)
                .0
                .position
        };
        // One-sided differences along two inward directions, [q1 q2] = [∂u ∂v]·[d1 d2],
        // Richardson-extrapolated (2·q(h/2) − q(h)) to second order.
        let q = |d: DVec2| {
            let coarse = (sample_at(uv + d * h) - position) / h;
            let fine = (sample_at(uv + d * (h / 2.0)) - position) / (h / 2.0);
            2.0 * fine - coarse
        };
        let (q1, q2) = (q(d1), q(d2));
        let inv = DMat2::from_cols(d1, d2).inverse();
        let du = q1 * inv.x_axis.x + q2 * inv.x_axis.y;
        let dv = q1 * inv.y_axis.x + q2 * inv.y_axis.y;
        let s = transform(PatchSample { position, du, dv }, jac);
        (s, normal)
    }

    /// Last resort at the depth limit: blend the corner limit points of a tiny face.
    fn interpolate_corners(&self, local: &Local, uv: DVec2) -> PatchSample {
        let face = local.level.topo.face(0);
        let p = |i: usize| {
            limit_point(&local.level, self.rules(), &local.positions, face[i])
                .map_or(local.positions[face[i] as usize], |l| l.position)
        };
        if face.len() == 3 {
            let (a, b, c) = (p(0), p(1), p(2));
            PatchSample {
                position: a + (b - a) * uv.x + (c - a) * uv.y,
                du: b - a,
                dv: c - a,
            }
        } else {
            bilinear([p(0), p(1), p(2), p(3)], uv)
        }
    }

    fn eval_bilinear(
        &self,
        face: usize,
        subface: Option<u32>,
        uv: DVec2,
    ) -> (PatchSample, Option<DVec3>) {
        let level = self.base_level();
        let pos = self.base_positions();
        let verts = level.topo.face(face);
        let n = verts.len();
        let p = |i: usize| pos[verts[i % n] as usize];
        let corners = if n == 4 {
            [p(0), p(1), p(2), p(3)]
        } else {
            let i = subface.unwrap_or(0) as usize;
            let centre = verts.iter().map(|&v| pos[v as usize]).sum::<DVec3>() / n as f64;
            [
                p(i),
                (p(i) + p(i + 1)) * 0.5,
                centre,
                (p(i + n - 1) + p(i)) * 0.5,
            ]
        };
        (bilinear(corners, uv), None)
    }
}

/// A regular node (B-spline or box-spline patch) evaluated in its own (u, v).
fn eval_regular(node: &Node, uv: DVec2) -> Option<PatchSample> {
    match node {
        Node::Bspline(grid) => Some(eval_bspline(grid, uv)),
        Node::BoxSpline(patch) => Some(eval_loop_rotated(&patch.0, patch.1, uv)),
        Node::Irregular(_) => None,
    }
}

/// [`SubdivSurface::eval_adaptive`] from the root at `uv` without the walk, when it
/// would end at `leaf` (the last regular patch it ended at): the same child choices,
/// parameters and Jacobian, replayed arithmetically. None where the walk could choose
/// otherwise (`uv` in another child, or on a corner of a node on the way, where the
/// walk may stop at an extraordinary vertex).
fn replay_leaf(split: Split, leaf: &(NodeKey, Arc<Node>), mut uv: DVec2) -> Option<PatchSample> {
    let (key, node) = leaf;
    let corners = if split == Split::Quads { 4 } else { 3 };
    let mut jac = DMat2::IDENTITY;
    for level in 0..key.depth {
        if corner_at(uv, corners).is_some() {
            return None;
        }
        let (child, child_uv, step) = pick_child(split, uv);
        if child as u64 != (key.path >> (2 * level)) & 3 {
            return None;
        }
        uv = child_uv;
        jac = step * jac;
    }
    Some(transform(eval_regular(node, uv)?, jac))
}

/// Local-to-base derivatives: [du dv]_base = [du dv]_local · jac.
fn transform(s: PatchSample, jac: DMat2) -> PatchSample {
    PatchSample {
        position: s.position,
        du: s.du * jac.x_axis.x + s.dv * jac.x_axis.y,
        dv: s.du * jac.y_axis.x + s.dv * jac.y_axis.y,
    }
}

/// Which child of the current face holds `uv`, the child's parameter, and the Jacobian
/// d(child uv)/d(parent uv) (see `Level::child_faces` for the child layouts).
fn pick_child(split: Split, uv: DVec2) -> (usize, DVec2, DMat2) {
    let (u, v) = (uv.x, uv.y);
    let m = |a: f64, b: f64, c: f64, d: f64| DMat2::from_cols(DVec2::new(a, c), DVec2::new(b, d));
    match split {
        // Quad children at corners 0..3, local (0,0) at the corner, rotated.
        Split::Quads => match (u >= 0.5, v >= 0.5) {
            (false, false) => (0, DVec2::new(2.0 * u, 2.0 * v), m(2.0, 0.0, 0.0, 2.0)),
            (true, false) => (
                1,
                DVec2::new(2.0 * v, 2.0 - 2.0 * u),
                m(0.0, 2.0, -2.0, 0.0),
            ),
            (true, true) => (
                2,
                DVec2::new(2.0 - 2.0 * u, 2.0 - 2.0 * v),
                m(-2.0, 0.0, 0.0, -2.0),
            ),
            (false, true) => (
                3,
                DVec2::new(2.0 - 2.0 * v, 2.0 * u),
                m(0.0, -2.0, 2.0, 0.0),
            ),
        },
        Split::Triangles => {
            if u >= 0.5 {
                (1, DVec2::new(2.0 * u - 1.0, 2.0 * v), m(2.0, 0.0, 0.0, 2.0))
            } else if v >= 0.5 {
                (2, DVec2::new(2.0 * u, 2.0 * v - 1.0), m(2.0, 0.0, 0.0, 2.0))
            } else if u + v <= 0.5 {
                (0, DVec2::new(2.0 * u, 2.0 * v), m(2.0, 0.0, 0.0, 2.0))
            } else {
                (
                    3,
                    DVec2::new(1.0 - 2.0 * u, 1.0 - 2.0 * v),
                    m(-2.0, 0.0, 0.0, -2.0),
                )
            }
        }
    }
}

/// The face corner `uv` sits exactly on, if any.
fn corner_at(uv: DVec2, corners: usize) -> Option<usize> {
    let points: &[DVec2] = if corners == 3 {
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ]
    } else {
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ]
    };
    points.iter().position(|c| (*c - uv).length() < 1e-12)
}

/// Two independent parameter directions from a corner into the face.
fn corner_axes(corners: usize, corner: usize) -> (DVec2, DVec2) {
    let d = DVec2::new;
    match (corners, corner) {
        (3, 1) => (d(-1.0, 0.0), d(-1.0, 1.0)),
        (3, 2) => (d(0.0, -1.0), d(1.0, -1.0)),
        (4, 1) => (d(-1.0, 0.0), d(0.0, 1.0)),
        (4, 2) => (d(-1.0, 0.0), d(0.0, -1.0)),
        (4, 3) => (d(1.0, 0.0), d(0.0, -1.0)),
        _ => (d(1.0, 0.0), d(0.0, 1.0)),
    }
}

/// A vertex around which subdivision is regular: smooth with valence 4 (quad splits) or
/// 6 (triangle splits), or (quad splits) on a straight infinitely sharp crease/boundary.
fn regular_vertex(level: &Level, split: Split, v: u32) -> bool {
    let t = &level.topo;
    let size = if split == Split::Quads { 4 } else { 3 };
    if t.vertex_faces(v).any(|f| t.face_size(f as usize) != size) {
        return false;
    }
    let sharp = level.edge_sharpness_around(v);
    if sharp.iter().any(|&s| crease::is_semi_sharp(s))
        || crease::is_sharp(level.vertex_sharpness[v as usize])
    {
        return false;
    }
    match (level.rule[v as usize], split) {
        (Rule::Smooth, Split::Quads) => !t.is_boundary_vertex(v) && t.valence(v) == 4,
        (Rule::Smooth, Split::Triangles) => !t.is_boundary_vertex(v) && t.valence(v) == 6,
        (Rule::Crease, Split::Quads) => {
            let [i, j] = crease::crease_pair(&sharp);
            if t.is_boundary_vertex(v) {
                t.valence(v) == 3
            } else {
                t.valence(v) == 4 && j - i == 2
            }
        }
        _ => false,
    }
}

/// True when no semi-sharp feature at `v` is still decaying (its limit mask is exact).
pub(crate) fn stationary_at(level: &Level, v: u32) -> bool {
    !crease::is_semi_sharp(level.vertex_sharpness[v as usize])
        && level
            .topo
            .vertex_edges(v)
            .iter()
            .all(|&e| !crease::is_semi_sharp(level.edge_sharpness[e as usize]))
}

/// Face `f` of `level` as a ready regular patch of the scheme's split, if it is one.
fn regular_node(split: Split, level: &Level, positions: &[DVec3], f: usize) -> Option<Node> {
    match split {
        Split::Quads => regular_bspline(level, positions, f).map(Node::Bspline),
        Split::Triangles => regular_loop(level, positions, f).map(|p| Node::BoxSpline(Box::new(p))),
    }
}

fn infinitely_sharp(s: f32) -> bool {
    s >= SHARPNESS_INFINITE
}

/// The 4×4 B-spline grid of face `f` of `level` if it is a regular Catmull-Clark patch: every
/// corner smooth with valence 4, or on a straight infinitely sharp crease/boundary
/// running along the face, or a boundary corner; all incident faces quads.
fn regular_bspline(level: &Level, positions: &[DVec3], f: usize) -> Option<[[DVec3; 4]; 4]> {
    let t = &level.topo;
    if t.face_size(f) != 4 {
        return None;
    }
    let face = t.face(f);
    let face_edges: Vec<u32> = t.face_edges(f).collect();
    // Which face sides (edge i from corner i to i+1) are sharp boundaries of the patch.
    let sharp_side: Vec<bool> = face_edges
        .iter()
        .map(|&e| infinitely_sharp(level.edge_sharpness[e as usize]))
        .collect();
    for (c, &v) in face.iter().enumerate() {
        let ring = t.vertex_ring(v);
        if t.vertex_faces(v).any(|f| t.face_size(f as usize) != 4) {
            return None;
        }
        let sharp: Vec<f32> = level.edge_sharpness_around(v);
        if sharp.iter().any(|&s| crease::is_semi_sharp(s))
            || crease::is_semi_sharp(level.vertex_sharpness[v as usize])
        {
            return None;
        }
        let (a_sharp, b_sharp) = (sharp_side[c], sharp_side[(c + 3) % 4]);
        let ok = match level.rule[v as usize] {
            Rule::Smooth => !t.is_boundary_vertex(v) && ring.len() == 4,
            Rule::Crease => {
                let [i, j] = crease::crease_pair(&sharp);
                let straight = if t.is_boundary_vertex(v) {
                    ring.len() == 2
                } else {
                    ring.len() == 4 && j - i == 2
                };
                // The crease must run along one side of this face at this corner.
                straight && (a_sharp ^ b_sharp)
            }
            Rule::Corner => {
                t.is_boundary_vertex(v)
                    && ring.len() == 1
                    && a_sharp
                    && b_sharp
                    && infinitely_sharp(level.vertex_sharpness[v as usize])
            }
            Rule::Dart => false,
        };
        if !ok {
            return None;
        }
    }
    // Gather: corner c at grid base with axes a (towards corner c+1) and b (towards c−1).
    let bases = [(1i32, 1i32), (2, 1), (2, 2), (1, 2)];
    let a_axis = [(1i32, 0i32), (0, 1), (-1, 0), (0, -1)];
    let b_axis = [(0i32, 1i32), (-1, 0), (0, -1), (1, 0)];
    let mut grid = [[DVec3::NAN; 4]; 4];
    let mut set = |i: i32, j: i32, p: DVec3| {
        if (0..4).contains(&i) && (0..4).contains(&j) {
            grid[i as usize][j as usize] = p;
        }
    };
    let pos = |v: u32| positions[v as usize];
    for (c, &v) in face.iter().enumerate() {
        let (bx, by) = bases[c];
        let (ax, ay) = a_axis[c];
        let (cx, cy) = b_axis[c];
        let at = |alpha: i32, beta: i32| (bx + alpha * ax + beta * cx, by + alpha * ay + beta * cy);
        let (i, j) = at(0, 0);
        set(i, j, pos(v));
        let ring = t.vertex_ring(v);
        let edges = t.vertex_edges(v);
        let k = ring
            .iter()
            .position(|&h| t.half_edge(h).face as usize == f)
            .expect("the face in its corner's ring") as i32;
        let boundary = t.is_boundary_vertex(v);
        let edge_end = |m: i32| -> Option<u32> {
            let n = edges.len() as i32;
            let idx = if boundary {
                k + m
            } else {
                (k + m).rem_euclid(n)
            };
            (0..n)
                .contains(&idx)
                .then(|| t.other_vertex(edges[idx as usize], v))
        };
        let diagonal = |m: i32| -> Option<u32> {
            let n = ring.len() as i32;
            let idx = if boundary {
                k + m
            } else {
                (k + m).rem_euclid(n)
            };
            (0..n).contains(&idx).then(|| {
                let h = ring[idx as usize];
                t.dest(t.next(h))
            })
        };
        // Points beyond a sharp side come from reflection, not from the mesh.
        let (beyond_a, beyond_b) = (sharp_side[(c + 3) % 4], sharp_side[c]);
        let mut put = |alpha: i32, beta: i32, v: Option<u32>| {
            if (alpha < 0 && beyond_a) || (beta < 0 && beyond_b) {
                return;
            }
            if let Some(v) = v {
                let (i, j) = at(alpha, beta);
                set(i, j, pos(v));
            }
        };
        put(-1, 1, diagonal(1));
        put(-1, 0, edge_end(2));
        put(-1, -1, diagonal(2));
        put(0, -1, edge_end(-1));
        put(1, -1, diagonal(-1));
    }
    // Phantom rows and columns across sharp sides: p₀ = 2p₁ − p₂ reproduces the crease rules.
    if sharp_side[0] {
        for row in &mut grid {
            row[0] = 2.0 * row[1] - row[2];
        }
    }
    if sharp_side[2] {
        for row in &mut grid {
            row[3] = 2.0 * row[2] - row[1];
        }
    }
    if sharp_side[3] {
        grid[0] = std::array::from_fn(|j| 2.0 * grid[1][j] - grid[2][j]);
    }
    if sharp_side[1] {
        grid[3] = std::array::from_fn(|j| 2.0 * grid[2][j] - grid[1][j]);
    }
    grid.iter().flatten().all(|p| p.is_finite()).then_some(grid)
}

/// The 12 box-spline points of face `f` of `level` if it is a regular Loop patch, and the
/// corner that plays lattice (0,0): three smooth valence-6 corners, or one side on a
/// straight infinitely sharp crease or boundary (its two ends crease vertices of valence
/// 6, or 4 on a boundary) with a smooth valence-6 opposite corner. Across the crease the
/// points are phantoms p(a,−1) = p(a,0) + p(a−1,0) − p(a−1,1), which turn the box-spline
/// rules into the crease rules (midpoint; ¾–⅛–⅛).
fn regular_loop(level: &Level, positions: &[DVec3], f: usize) -> Option<([DVec3; 12], usize)> {
    let t = &level.topo;
    let face = t.face(f);
    let sides: Vec<bool> = t
        .face_edges(0)
        .map(|e| infinitely_sharp(level.edge_sharpness[e as usize]))
        .collect();
    let rotation = match sides.iter().filter(|&&s| s).count() {
        0 => 0,
        1 => sides.iter().position(|&s| s)?,
        _ => return None,
    };
    let crease_side = sides[rotation];
    for (c, &v) in face.iter().enumerate() {
        let sharp = level.edge_sharpness_around(v);
        if sharp.iter().any(|&s| crease::is_semi_sharp(s))
            || crease::is_sharp(level.vertex_sharpness[v as usize])
        {
            return None;
        }
        let on_crease = crease_side && (c == rotation || c == (rotation + 1) % 3);
        let ok = if on_crease {
            let [i, j] = crease::crease_pair(&sharp);
            level.rule[v as usize] == Rule::Crease
                && if t.is_boundary_vertex(v) {
                    t.valence(v) == 4
                } else {
                    t.valence(v) == 6 && j - i == 3
                }
        } else {
            level.rule[v as usize] == Rule::Smooth && !t.is_boundary_vertex(v) && t.valence(v) == 6
        };
        if !ok {
            return None;
        }
    }
    let corner_lattice = [(0i32, 0i32), (1, 0), (0, 1)];
    // Direction index (in LOOP_DIRECTIONS) of each corner's edge along the face.
    let start = [0usize, 2, 4];
    let mut points = [DVec3::NAN; 12];
    for c in 0..3 {
        let v = face[(rotation + c) % 3];
        let ring = t.vertex_ring(v);
        let edges = t.vertex_edges(v);
        // A boundary ring is the valence-6 ring with its last two slots missing.
        let k = ring
            .iter()
            .position(|&h| t.half_edge(h).face as usize == f)?;
        let (cx, cy) = corner_lattice[c];
        points[lattice_index(cx, cy)?] = positions[v as usize];
        for m in 0..6 {
            let (dx, dy) = LOOP_DIRECTIONS[(start[c] + m) % 6];
            let (a, b) = (cx + dx, cy + dy);
            if crease_side && b < 0 {
                continue;
            }
            if let (Some(idx), Some(&e)) = (lattice_index(a, b), edges.get((k + m) % 6)) {
                points[idx] = positions[t.other_vertex(e, v) as usize];
            }
        }
    }
    if crease_side {
        for a in 0..3 {
            let p = |a: i32, b: i32| lattice_index(a, b).map(|i| points[i]);
            let phantom = p(a, 0)? + p(a - 1, 0)? - p(a - 1, 1)?;
            points[lattice_index(a, -1)?] = phantom;
        }
    }
    points
        .iter()
        .all(|p| p.is_finite())
        .then_some((points, rotation))
}

/// Evaluate a Loop patch whose lattice (0,0) is face corner `rotation`, in the face's
/// own (u, v).
fn eval_loop_rotated(points: &[DVec3; 12], rotation: usize, uv: DVec2) -> PatchSample {
    let (u, v) = (uv.x, uv.y);
    match rotation {
        1 => {
            let s = eval_loop(points, DVec2::new(v, 1.0 - u - v));
            PatchSample {
                position: s.position,
                du: -s.dv,
                dv: s.du - s.dv,
            }
        }
        2 => {
            let s = eval_loop(points, DVec2::new(1.0 - u - v, u));
            PatchSample {
                position: s.position,
                du: s.dv - s.du,
                dv: -s.du,
            }
        }
        _ => eval_loop(points, uv),
    }
}

fn lattice_index(a: i32, b: i32) -> Option<usize> {
    LOOP_LATTICE.iter().position(|&p| p == (a, b))
}

/// B-spline rows kept per thread.
const ROWS: usize = 8;

/// Recent rows of one root patch (`owner`), keyed by their v bits and replaced
/// round-robin: a batch revisits a few v values (edge samples, mid-lines and corners
/// at quarters of the patch). Per thread rather than per batch, so a batch sets up
/// nothing; a row is a pure function of its patch and v, so any batch may reuse it.
struct RowCache {
    owner: Option<NodeKey>,
    v: [Option<u32>; ROWS],
    rows: [BsplineRow; ROWS],
    next: usize,
}

impl RowCache {
    /// The cache for rows of the root patch of `owner` (emptied if it held another's).
    fn of(&mut self, owner: NodeKey) -> &mut RowCache {
        if self.owner != Some(owner) {
            self.owner = Some(owner);
            self.v = [None; ROWS];
        }
        self
    }

    /// The row of `grid` (the patch [`RowCache::of`] was last asked for) at `v`, set up
    /// if it is new.
    fn row(&mut self, grid: &[[DVec3; 4]; 4], v: f32) -> &BsplineRow {
        let r = self.slot(grid, v);
        &self.rows[r]
    }

    /// Where [`RowCache::row`] keeps the row at `v`.
    fn slot(&mut self, grid: &[[DVec3; 4]; 4], v: f32) -> usize {
        let v_bits = Some(v.to_bits());
        match self.v.iter().position(|&b| b == v_bits) {
            Some(r) => r,
            None => {
                let r = self.next;
                self.next = (r + 1) % ROWS;
                self.v[r] = v_bits;
                self.rows[r].set(grid, v as f64);
                r
            }
        }
    }
}

thread_local! {
    /// A batch's B-spline samples before they are normalised ([`FaceEvaluator::eval_many`]).
    static PATCH_SAMPLES: RefCell<Vec<PatchSample>> = const { RefCell::new(Vec::new()) };
    static ROW_CACHE: RefCell<RowCache> = const {
        RefCell::new(RowCache {
            owner: None,
            v: [None; ROWS],
            rows: [BsplineRow::EMPTY; ROWS],
            next: 0,
        })
    };
}

/// Evaluation of one face at many parameters: the scheme dispatch and the root patch
/// lookup happen once, and the v-contraction of a B-spline patch is reused while v stays.
struct FaceEvaluator<'a> {
    surface: &'a SubdivSurface,
    face: usize,
    subface: Option<u32>,
    split: Split,
    ngon: bool,
    key: NodeKey,
    root: Option<Arc<Node>>,
    /// The regular patch the last adaptive walk ended at (see [`replay_leaf`]).
    leaf: Option<(NodeKey, Arc<Node>)>,
}

impl<'a> FaceEvaluator<'a> {
    fn new(surface: &'a SubdivSurface, face: usize, subface: Option<u32>) -> FaceEvaluator<'a> {
        let split = surface.rules().split();
        let n = surface.base_level().topo.face_size(face);
        let ngon = split == Split::Quads && n != 4;
        let sub = if ngon {
            subface.unwrap_or(0).min(n as u32 - 1)
        } else {
            0
        };
        FaceEvaluator {
            surface,
            face,
            subface,
            split,
            ngon,
            key: NodeKey {
                surface: surface.id(),
                face: face as u32,
                sub,
                depth: 0,
                path: 0,
            },
            root: None,
            leaf: None,
        }
    }

    /// The scheme evaluates by a tree of patches (not by its own refinement).
    fn has_patch_tree(&self) -> bool {
        use super::Scheme;
        !matches!(
            self.surface.scheme(),
            Scheme::Butterfly | Scheme::DooSabin | Scheme::Bilinear
        )
    }

    /// The root node, looked up on first use. None for schemes that evaluate by their
    /// own refinement.
    fn root(&mut self) -> Option<&Arc<Node>> {
        let s = self.surface;
        if !self.has_patch_tree() {
            return None;
        }
        let (key, split, ngon, face) = (self.key, self.split, self.ngon, self.face);
        Some(
            self.root
                .get_or_insert_with(|| s.root_node(key, split, ngon, face, key.sub)),
        )
    }

    /// `run(row, same_v, out)` for every run of consecutive parameters with one v, in
    /// order, where the root patch is a regular B-spline patch (most faces): without the
    /// per-sample dispatch, rows from the per-thread cache. False (nothing appended)
    /// elsewhere.
    fn bspline_many<T>(
        &mut self,
        uvs: &[[f32; 2]],
        out: &mut Vec<T>,
        run: impl Fn(&BsplineRow, &[[f32; 2]], &mut Vec<T>),
    ) -> bool {
        let key = self.key;
        let batch = |grid: &[[DVec3; 4]; 4], out: &mut Vec<T>| {
            out.reserve(uvs.len());
            ROW_CACHE.with(|c| {
                let mut c = c.borrow_mut();
                let rows = c.of(key);
                // Each run of consecutive parameters of one v (grid rows, edges along u)
                // finds its row once, and is evaluated from it in one call.
                let mut rest = uvs;
                while let Some(first) = rest.first() {
                    let v = first[1].to_bits();
                    let len = rest.iter().position(|uv| uv[1].to_bits() != v);
                    let (same_v, next) = rest.split_at(len.unwrap_or(rest.len()));
                    run(&rows.rows[rows.slot(grid, first[1])], same_v, out);
                    rest = next;
                }
            });
        };
        if uvs.is_empty() {
            return false;
        }
        // A root already in this thread's table is evaluated where it lies, without
        // taking a reference (an atomic count on a cache line of its own) per batch.
        if self.root.is_none() && !self.ngon && self.has_patch_tree() {
            let known = ROOTS.with(|r| {
                let r = r.borrow();
                let node = (r.surface == key.surface)
                    .then(|| r.nodes.get(self.face)?.as_deref())
                    .flatten()?;
                Some(match node {
                    Node::Bspline(grid) => {
                        batch(grid, out);
                        true
                    }
                    _ => false,
                })
            });
            if known == Some(true) {
                return true;
            }
        }
        let Some(Node::Bspline(grid)) = self.root().map(|n| &**n) else {
            return false;
        };
        batch(grid, out);
        true
    }

    /// The positions of [`Self::eval_many`].
    fn positions_many(&mut self, uvs: &[[f32; 2]], out: &mut Vec<glam::Vec3>) {
        if !self.bspline_many(uvs, out, |row, uvs, out| row.positions_run(uvs, out)) {
            out.extend(uvs.iter().map(|&uv| self.eval(uv).position));
        }
    }

    /// [`Self::eval`] at every parameter; on a regular B-spline root patch (most faces)
    /// without the per-sample dispatch. With AVX2 each run of one v is evaluated and
    /// normalised in one pass ([`BsplineRow::limit_samples_run`]); without, all samples
    /// are evaluated first and normalised after, so that the square roots and divisions
    /// of consecutive normals overlap instead of each waiting for its own sample's
    /// evaluation. The same operations either way, the same bits.
    fn eval_many(&mut self, uvs: &[[f32; 2]], out: &mut Vec<LimitSample>) {
        // With AVX2 each sample is normalised straight from its evaluation's registers.
        if super::patch::avx2() {
            if !self.bspline_many(uvs, out, |row, uvs, out| row.limit_samples_run(uvs, out)) {
                out.extend(uvs.iter().map(|&uv| self.eval(uv)));
            }
            return;
        }
        let done = PATCH_SAMPLES.with(|samples| {
            let mut samples = samples.borrow_mut();
            samples.clear();
            if !self.bspline_many(uvs, &mut samples, |row, uvs, out| row.eval_run(uvs, out)) {
                return false;
            }
            out.extend(samples.iter().map(|s| s.to_limit_sample(None)));
            true
        });
        if !done {
            out.extend(uvs.iter().map(|&uv| self.eval(uv)));
        }
    }

    fn eval(&mut self, uv_f: [f32; 2]) -> LimitSample {
        let s = self.surface;
        // Schemes with their own refinement evaluate by it (butterfly_eval, doo_sabin_eval).
        match s.scheme() {
            super::Scheme::Butterfly => return super::butterfly_eval::evaluate(s, self.face, uv_f),
            super::Scheme::DooSabin => {
                if let Some(r) = super::doo_sabin_eval::evaluate(s, self.face, self.subface, uv_f) {
                    return r;
                }
            }
            _ => {}
        }
        let uv = DVec2::new(uv_f[0] as f64, uv_f[1] as f64);
        if s.scheme() == super::Scheme::Bilinear {
            let (sample, normal) = s.eval_bilinear(self.face, self.subface, uv);
            return sample.to_limit_sample(normal);
        }
        let (key, split, ngon, face) = (self.key, self.split, self.ngon, self.face);
        let node = self
            .root
            .get_or_insert_with(|| s.root_node(key, split, ngon, face, key.sub));
        let (sample, normal) = match &**node {
            Node::Bspline(grid) => {
                // A root patch is in the face's own (u, v): no Jacobian to apply.
                let row =
                    |c: &RefCell<RowCache>| c.borrow_mut().of(key).row(grid, uv_f[1]).eval(uv.x);
                (ROW_CACHE.with(row), None)
            }
            _ => match self.leaf.as_ref().and_then(|l| replay_leaf(split, l, uv)) {
                Some(sample) => (sample, None),
                None => s.eval_adaptive(key, node.clone(), uv, &mut self.leaf),
            },
        };
        sample.to_limit_sample(normal)
    }
}
