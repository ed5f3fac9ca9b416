//! Doo–Sabin (1978) subdivision: a dual scheme on any polygons. Every corner (f, v) of a
//! face spawns a vertex, by the weights α₀ = 1/4 + 5/(4n), αₖ = (3 + 2cos(2πk/n))/(4n)
//! over the face's n vertices (k counted from the corner, as CGAL's `DooSabin_mask_3`);
//! the child mesh has one face per face (F-face), per edge (E-face, a quad) and per
//! vertex (V-face, an n-gon for valence n).
//!
//! Creases and boundaries (docs/creases-and-boundaries.md, "Doo-Sabin"): a sharp edge
//! (v, w) has no E-face; the corners of its two faces next to it merge into one child
//! vertex at Chaikin's ¾v + ¼w, so the crease curve is Chaikin's corner cutting (the
//! quadratic B-spline) and each side sees it as its boundary. The V-face of a crease
//! vertex is split into one face per sector, the chord between the sector's two crease
//! points being a child crease edge (its sharpness the mean of the two sides' child
//! sharpness over the finite sides only, `crease::chord_sharpness`). A corner vertex
//! (sharpness, ≥ 3 sharp edges, or a pinned boundary corner) keeps one child vertex at
//! its own position, so the crease curves end there as clamped quadratic B-splines (the
//! far point of an edge from a corner is its midpoint). Boundary edges are infinitely
//! sharp, so the limit boundary is the quadratic B-spline of the boundary polygon.
//! Semi-sharp features use the sharp layout while sharp and blend the crease point with
//! the mean of the smooth corner points by the sharpness in the level where it decays
//! to 0.
//!
//! Limits: the centroid of a face is invariant under the face's circulant corner mask
//! (every column sums to 1), so it is a limit point; the limit point of a vertex is the
//! centroid of the V-face it spawns, and its tangents are the cos/sin masks over that
//! V-face (the face's Fourier modes 1 and n−1 are its subdominant eigenvectors, λ = 1/2,
//! and the face is an invariant sub-system, so the left eigenvectors live on it).

use std::f64::consts::PI;

use glam::{DVec2, DVec3};

use crate::geometry::{SurfaceParam, TriMesh};
use crate::mesh::{CreaseMethod, Topology};
use crate::Result;

use super::crease::{self, Rule};
use super::level::Level;
use super::limit::{limit_point, LimitPoint};
use super::rules::{Rules, Split};
use super::stencil::{blend, Mask, Stencils};

/// Faces up to this size take their corner weights from a table (the cosines dominated
/// evaluation and refinement profiles).
pub const TABLED_SIZES: usize = 32;

/// The corner weights of the tabled sizes, per size.
fn weight_table() -> &'static [Vec<f64>] {
    static TABLE: std::sync::OnceLock<Vec<Vec<f64>>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=TABLED_SIZES)
            .map(|m| (0..m).map(|j| corner_weight_formula(m, j)).collect())
            .collect()
    })
}

/// The Doo–Sabin corner weight of the vertex `k` steps after the corner in an n-gon.
pub fn corner_weight(n: usize, k: usize) -> f64 {
    if n <= TABLED_SIZES && k < n {
        return weight_table()[n][k];
    }
    corner_weight_formula(n, k)
}

/// `f` of the corner weights of an n-gon (index k: the vertex k steps after the corner),
/// the values of [`corner_weight`]: from its table, else from a per-thread cache of the
/// larger sizes last asked for (refined levels of semi-sharp cages have faces of
/// hundreds of corners, whose every corner point would otherwise cost n cosines).
pub fn with_corner_weights<R>(n: usize, f: impl FnOnce(&[f64]) -> R) -> R {
    if n <= TABLED_SIZES {
        return f(&weight_table()[n]);
    }
    thread_local! {
        static LARGE: std::cell::RefCell<Vec<(usize, Vec<f64>)>> =
            const { std::cell::RefCell::new(Vec::new()) };
    }
    LARGE.with(|cache| {
        let mut cache = cache.borrow_mut();
        let i = match cache.iter().position(|(m, _)| *m == n) {
            Some(i) => i,
            None => {
                if cache.len() == 8 {
                    cache.remove(0);
                }
                cache.push((n, (0..n).map(|k| corner_weight_formula(n, k)).collect()));
                cache.len() - 1
            }
        };
        f(&cache[i].1)
    })
}

/// The smooth Doo–Sabin points of all corners of an n-gon in O(n) instead of O(n²), for
/// faces beyond the weight table (refined levels of semi-sharp cages have faces of
/// hundreds of corners): the weights are ¼ at the corner plus (3 + 2 cos θₖ)/(4n),
/// θₖ = 2πk/n, so corner t is xₜ/4 + ¾·(centroid) + (cos θₜ·A + sin θₜ·B)/(2n) with
/// A = Σⱼ cos θⱼ·xⱼ, B = Σⱼ sin θⱼ·xⱼ. The same values as [`corner_weight`]'s sums, up
/// to rounding.
pub fn corner_points_fourier(face: &[DVec3]) -> Vec<DVec3> {
    let n = face.len();
    let step = 2.0 * PI / n as f64;
    let (mut sum, mut a, mut b) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    let angles: Vec<(f64, f64)> = (0..n).map(|j| (j as f64 * step).sin_cos()).collect();
    for (&x, &(sin, cos)) in face.iter().zip(&angles) {
        sum += x;
        a += x * cos;
        b += x * sin;
    }
    let centre = sum * (0.75 / n as f64);
    let scale = 0.5 / n as f64;
    face.iter()
        .zip(&angles)
        .map(|(&x, &(sin, cos))| x * 0.25 + centre + (a * cos + b * sin) * scale)
        .collect()
}

fn corner_weight_formula(n: usize, k: usize) -> f64 {
    let nf = n as f64;
    let generic = (3.0 + 2.0 * (2.0 * PI * k as f64 / nf).cos()) / (4.0 * nf);
    if k == 0 {
        0.25 + generic
    } else {
        generic
    }
}

/// The smooth Doo–Sabin point of the corner of half-edge `h` (its origin in its face).
pub fn corner_mask(topo: &Topology, h: u32, mask: &mut Mask) {
    let f = topo.half_edge(h).face as usize;
    let face = topo.face(f);
    let n = face.len();
    let i = topo.corner(h);
    with_corner_weights(n, |w| {
        for (k, &w) in w.iter().enumerate() {
            mask.push((face[(i + k) % n], w));
        }
    });
}

/// Doo–Sabin limit and tangent masks, expressed over one level's vertices (used by
/// [`limit_point`]). Through the primal interface [`Level::refine`] these give the
/// centroids of the Doo–Sabin child faces (F, E and V-face centroids as face, edge and
/// vertex points) — limit points, on the dual of the Doo–Sabin child mesh. limn's
/// Doo–Sabin refinement itself is [`refine`].
pub struct DooSabin;

impl DooSabin {
    /// The mean of the smooth corner points of ring faces `first..first+count` of `v`.
    fn sector_centroid(level: &Level, v: u32, first: usize, count: usize, mask: &mut Mask) {
        let ring = level.topo.vertex_ring(v);
        let n = ring.len();
        let start = mask.len();
        for k in 0..count {
            corner_mask(&level.topo, ring[(first + k) % n], mask);
        }
        let s = 1.0 / count as f64;
        for (_, w) in &mut mask[start..] {
            *w *= s;
        }
    }
}

impl Rules for DooSabin {
    fn split(&self) -> Split {
        Split::Quads
    }

    /// The centroid of the E-face of a smooth edge: the mean of its four corner points.
    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let t = &level.topo;
        let halves: Vec<u32> = t
            .edge_half_edges(e)
            .into_iter()
            .filter(|&h| h != crate::mesh::INVALID)
            .collect();
        let start = mask.len();
        for &h in &halves {
            corner_mask(t, h, mask);
            corner_mask(t, t.next(h), mask);
        }
        let s = 1.0 / (2 * halves.len()) as f64;
        for (_, w) in &mut mask[start..] {
            *w *= s;
        }
    }

    fn smooth_vertex_point(&self, level: &Level, v: u32, mask: &mut Mask) {
        self.smooth_limit(level, v, mask);
    }

    /// The midpoint of the chord the crease vertex spawns (¾v + ⅛a + ⅛b, or with a
    /// corner at a far end its clamped form): a midpoint of the child crease polygon,
    /// which the quadratic B-spline interpolates.
    fn crease_vertex_point(&self, level: &Level, v: u32, pair: [usize; 2], mask: &mut Mask) {
        self.crease_limit(level, v, pair, mask);
    }

    /// The centroid of the V-face: exact, as face centroids are invariant.
    fn smooth_limit(&self, level: &Level, v: u32, mask: &mut Mask) {
        let n = level.topo.vertex_ring(v).len();
        if n == 0 {
            mask.push((v, 1.0));
            return;
        }
        Self::sector_centroid(level, v, 0, n, mask);
    }

    fn crease_limit(&self, level: &Level, v: u32, pair: [usize; 2], mask: &mut Mask) {
        let edges = level.topo.vertex_edges(v);
        for i in pair {
            let start = mask.len();
            crease_point_sharp(level, edges[i], v, mask);
            for (_, w) in &mut mask[start..] {
                *w *= 0.5;
            }
        }
    }

    /// Σ cos(2πi/n)·cᵢ and Σ sin(2πi/n)·cᵢ over the V-face corners cᵢ, counter-clockwise.
    fn smooth_tangents(&self, level: &Level, v: u32, t1: &mut Mask, t2: &mut Mask) {
        let ring = level.topo.vertex_ring(v);
        let theta = 2.0 * PI / ring.len() as f64;
        let mut corner = Mask::new();
        for (i, &h) in ring.iter().enumerate() {
            corner.clear();
            corner_mask(&level.topo, h, &mut corner);
            let (c, s) = ((i as f64 * theta).cos(), (i as f64 * theta).sin());
            t1.extend(corner.iter().map(|&(u, w)| (u, w * c)));
            t2.extend(corner.iter().map(|&(u, w)| (u, w * s)));
        }
    }

    /// From the crease limit point to the centroid of the sector's smooth corner points
    /// (an approximation: the one-sided tangent of a Doo–Sabin crease has no closed form
    /// here).
    fn crease_cross_tangent(&self, level: &Level, v: u32, lead: usize, trail: usize, t: &mut Mask) {
        let n_edges = level.topo.vertex_edges(v).len();
        let span = (trail + n_edges - lead) % n_edges;
        let span = if span == 0 { n_edges } else { span };
        Self::sector_centroid(level, v, lead, span, t);
        let mut on_crease = Mask::new();
        let sharp = level.edge_sharpness_around(v);
        self.crease_limit(level, v, crease::crease_pair(&sharp), &mut on_crease);
        t.extend(on_crease.into_iter().map(|(u, w)| (u, -w)));
    }
}

/// The crease point of sharp edge `e` at its end `v` (v not a corner): Chaikin's ¾v + ¼w,
/// or the midpoint when the far end w is a corner (clamped quadratic B-spline).
fn crease_point_sharp(level: &Level, e: u32, v: u32, mask: &mut Mask) {
    let w = level.topo.other_vertex(e, v);
    if level.rule[w as usize] == Rule::Corner {
        mask.extend([(v, 0.5), (w, 0.5)]);
    } else {
        mask.extend([(v, 0.75), (w, 0.25)]);
    }
}

/// The mean of the smooth corner points of the faces of edge `e` at its end `v`.
fn edge_corners_smooth(level: &Level, e: u32, v: u32, mask: &mut Mask) {
    let t = &level.topo;
    let corners: Vec<u32> = t
        .edge_half_edges(e)
        .into_iter()
        .filter(|&h| h != crate::mesh::INVALID)
        .map(|h| {
            if t.half_edge(h).origin == v {
                h
            } else {
                t.next(h)
            }
        })
        .collect();
    let start = mask.len();
    for &h in &corners {
        corner_mask(t, h, mask);
    }
    let s = 1.0 / corners.len() as f64;
    for (_, w) in &mut mask[start..] {
        *w *= s;
    }
}

/// A child vertex of one Doo–Sabin step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    /// The smooth corner point of a half-edge's origin in its face.
    Corner(u32),
    /// The crease point of a sharp edge at one of its ends (shared by the edge's faces).
    Crease { edge: u32, end: u32 },
    /// The single child of a corner vertex.
    Pinned(u32),
}

/// What a child vertex of one Doo–Sabin step is (child vertex order of [`refine`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChildVertex {
    /// The smooth corner point of a half-edge's origin in its face.
    Corner { half_edge: u32 },
    /// The crease point of a sharp edge at its end `end`.
    Crease { edge: u32, end: u32 },
    /// The single child of a corner vertex.
    Pinned { vertex: u32 },
}

/// The kind of every child vertex that [`refine`] makes from `level`.
pub fn child_vertices(level: &Level) -> Vec<ChildVertex> {
    Slots::new(level)
        .slots
        .iter()
        .map(|s| match *s {
            Slot::Corner(h) => ChildVertex::Corner { half_edge: h },
            Slot::Crease { edge, end } => ChildVertex::Crease { edge, end },
            Slot::Pinned(v) => ChildVertex::Pinned { vertex: v },
        })
        .collect()
}

/// Child vertex ids of one level's corners, crease ends and corner vertices.
struct Slots {
    slots: Vec<Slot>,
    corner: Vec<u32>,
    /// Per edge, the slot at its first and second end (`edge_vertices` order).
    crease: Vec<[u32; 2]>,
    pinned: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Slots {
    fn new(level: &Level) -> Slots {
        let t = &level.topo;
        let mut s = Slots {
            slots: Vec::new(),
            corner: vec![NONE; t.half_edge_count()],
            crease: vec![[NONE; 2]; t.edge_count()],
            pinned: vec![NONE; t.vertex_count()],
        };
        for v in 0..t.vertex_count() as u32 {
            if t.vertex_ring(v).is_empty() {
                continue;
            }
            if is_pinned(level, v) {
                s.pinned[v as usize] = s.push(Slot::Pinned(v));
                continue;
            }
            for &e in t.vertex_edges(v) {
                if crease::is_sharp(level.edge_sharpness[e as usize]) {
                    let end = usize::from(t.edge_vertices(e)[1] == v);
                    s.crease[e as usize][end] = s.push(Slot::Crease { edge: e, end: v });
                }
            }
            for &h in t.vertex_ring(v) {
                let (lead, trail) = (t.half_edge(h).edge, t.half_edge(t.prev(h)).edge);
                if !is_sharp_edge(level, lead) && !is_sharp_edge(level, trail) {
                    s.corner[h as usize] = s.push(Slot::Corner(h));
                }
            }
        }
        s
    }

    fn push(&mut self, slot: Slot) -> u32 {
        self.slots.push(slot);
        (self.slots.len() - 1) as u32
    }

    fn crease_at(&self, level: &Level, e: u32, v: u32) -> u32 {
        if self.pinned[v as usize] != NONE {
            return self.pinned[v as usize];
        }
        let end = usize::from(level.topo.edge_vertices(e)[1] == v);
        self.crease[e as usize][end]
    }

    /// The child vertices of the corner of half-edge `h`, in face order (the one next to
    /// the trailing edge first).
    fn of_corner(&self, level: &Level, h: u32, out: &mut Vec<u32>) {
        let t = &level.topo;
        let v = t.half_edge(h).origin;
        if self.pinned[v as usize] != NONE {
            out.push(self.pinned[v as usize]);
            return;
        }
        let (lead, trail) = (t.half_edge(h).edge, t.half_edge(t.prev(h)).edge);
        match (is_sharp_edge(level, trail), is_sharp_edge(level, lead)) {
            (false, false) => out.push(self.corner[h as usize]),
            (true, false) => out.push(self.crease_at(level, trail, v)),
            (false, true) => out.push(self.crease_at(level, lead, v)),
            (true, true) => {
                out.push(self.crease_at(level, trail, v));
                out.push(self.crease_at(level, lead, v));
            }
        }
    }
}

fn is_sharp_edge(level: &Level, e: u32) -> bool {
    crease::is_sharp(level.edge_sharpness[e as usize])
}

fn is_pinned(level: &Level, v: u32) -> bool {
    level.rule[v as usize] == Rule::Corner
}

/// Remove cyclically repeated neighbours (collapsed corners).
fn dedup_cyclic(face: &mut Vec<u32>) {
    face.dedup();
    while face.len() > 1 && face.first() == face.last() {
        face.pop();
    }
}

/// The element of the parent level a child face comes from (Doo–Sabin's F-, E- and
/// V-faces).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceOrigin {
    /// The F-face of parent face `f`.
    Face(u32),
    /// The E-face of a smooth interior parent edge.
    Edge(u32),
    /// The V-face of a parent vertex, or of one sector of it: ring faces
    /// `first..first + count` (cyclically) of the vertex.
    Vertex { vertex: u32, first: u32, count: u32 },
}

/// One uniform Doo–Sabin step: the child level and the stencils of its vertices.
/// `source` names the mesh in (unexpected) topology errors.
pub fn refine(level: &Level, method: CreaseMethod, source: &str) -> Result<(Level, Stencils)> {
    refine_traced(level, method, source).map(|(l, s, _)| (l, s))
}

/// [`refine`], also returning the origin of every child face.
pub fn refine_traced(
    level: &Level,
    method: CreaseMethod,
    source: &str,
) -> Result<(Level, Stencils, Vec<FaceOrigin>)> {
    let t = &level.topo;
    let slots = Slots::new(level);
    let mut offsets = vec![0u32];
    let mut indices = Vec::new();
    let mut hole = Vec::new();
    let mut origins = Vec::new();
    let mut face = Vec::new();
    let mut emit = |face: &mut Vec<u32>, is_hole: bool, origin: FaceOrigin| {
        dedup_cyclic(face);
        if face.len() >= 3 {
            indices.extend_from_slice(face);
            offsets.push(indices.len() as u32);
            hole.push(is_hole);
            origins.push(origin);
        }
        face.clear();
    };
    // F-faces.
    for f in 0..t.face_count() {
        for h in t.face_half_edges(f) {
            slots.of_corner(level, h, &mut face);
        }
        emit(&mut face, level.hole[f], FaceOrigin::Face(f as u32));
    }
    // E-faces of smooth interior edges.
    let mut corner = Vec::new();
    for e in 0..t.edge_count() as u32 {
        let [h, h2] = t.edge_half_edges(e);
        if is_sharp_edge(level, e) || h2 == crate::mesh::INVALID {
            continue;
        }
        for (a, b) in [(h, t.next(h)), (h2, t.next(h2))] {
            // Corner at the far end (first child, next to this edge), then at the origin
            // (last child).
            corner.clear();
            slots.of_corner(level, b, &mut corner);
            face.push(corner[0]);
            corner.clear();
            slots.of_corner(level, a, &mut corner);
            face.push(*corner.last().expect("a corner has a child"));
        }
        let is_hole = t.edge_faces(e).any(|f| level.hole[f as usize]);
        emit(&mut face, is_hole, FaceOrigin::Edge(e));
    }
    // V-faces, one per sector between sharp edges.
    for v in 0..t.vertex_count() as u32 {
        let ring = t.vertex_ring(v);
        if ring.is_empty() || is_pinned(level, v) {
            continue;
        }
        let edges = t.vertex_edges(v);
        let k = ring.len();
        let start = (0..k)
            .find(|&i| is_sharp_edge(level, edges[i]))
            .unwrap_or(0);
        let mut is_hole = false;
        let mut first = start;
        for step in 0..k {
            let i = (start + step) % k;
            corner.clear();
            slots.of_corner(level, ring[i], &mut corner);
            face.extend(corner.iter().rev());
            is_hole |= level.hole[t.half_edge(ring[i]).face as usize];
            let trailing = t.half_edge(t.prev(ring[i])).edge;
            if is_sharp_edge(level, trailing) || step + 1 == k {
                let origin = FaceOrigin::Vertex {
                    vertex: v,
                    first: first as u32,
                    count: ((i + k - first) % k + 1) as u32,
                };
                emit(&mut face, is_hole, origin);
                is_hole = false;
                first = (i + 1) % k;
            }
        }
    }
    let child_topo = Topology::build(source, slots.slots.len(), offsets, indices)?;

    // Child sharpness: along each sharp edge, and on the chord of each crease vertex (the
    // mean over its finite sides, `crease::chord_sharpness`).
    let child_at = |e: u32, v: u32| -> f32 {
        let around = level.edge_sharpness_around(v);
        crease::child_edge_sharpness(method, level.edge_sharpness[e as usize], &around)
    };
    let mut edge_sharpness = vec![0.0f32; child_topo.edge_count()];
    for e in 0..t.edge_count() as u32 {
        if !is_sharp_edge(level, e) {
            continue;
        }
        let [a, b] = t.edge_vertices(e);
        let (sa, sb) = (slots.crease_at(level, e, a), slots.crease_at(level, e, b));
        if let Some(ce) = child_topo.find_edge(sa, sb) {
            edge_sharpness[ce as usize] = 0.5 * (child_at(e, a) + child_at(e, b));
        }
    }
    for v in 0..t.vertex_count() as u32 {
        if level.rule[v as usize] != Rule::Crease {
            continue;
        }
        let edges = t.vertex_edges(v);
        let [i, j] = crease::crease_pair(&level.edge_sharpness_around(v));
        let (ea, eb) = (edges[i], edges[j]);
        let (sa, sb) = (slots.crease_at(level, ea, v), slots.crease_at(level, eb, v));
        if let Some(ce) = child_topo.find_edge(sa, sb) {
            edge_sharpness[ce as usize] = crease::chord_sharpness(child_at(ea, v), child_at(eb, v));
        }
    }
    let mut vertex_sharpness = vec![0.0f32; slots.slots.len()];
    for (i, slot) in slots.slots.iter().enumerate() {
        if let Slot::Pinned(v) = *slot {
            vertex_sharpness[i] = crease::decrement(level.vertex_sharpness[v as usize]);
        }
    }

    // Stencils.
    let mut stencils = Stencils::with_capacity(slots.slots.len());
    let mut mask = Mask::with_capacity(32);
    for slot in &slots.slots {
        mask.clear();
        match *slot {
            Slot::Corner(h) => corner_mask(t, h, &mut mask),
            Slot::Crease { edge, end } => crease_slot_mask(level, method, edge, end, &mut mask),
            Slot::Pinned(v) => pinned_slot_mask(level, method, v, &mut mask),
        }
        stencils.push(&mask);
    }
    Ok((
        Level::new(child_topo, edge_sharpness, vertex_sharpness, hole),
        stencils,
        origins,
    ))
}

/// The crease point of sharp edge `e` at `v`: Chaikin while sharp, the mean of the smooth
/// corner points at a dart, blended by the sharpness in the level where it decays.
fn crease_slot_mask(level: &Level, method: CreaseMethod, e: u32, v: u32, mask: &mut Mask) {
    let mut smooth = Mask::new();
    edge_corners_smooth(level, e, v, &mut smooth);
    if level.rule[v as usize] == Rule::Dart {
        *mask = smooth;
        return;
    }
    let mut sharp = Mask::new();
    crease_point_sharp(level, e, v, &mut sharp);
    let s = level.edge_sharpness[e as usize];
    let around = level.edge_sharpness_around(v);
    if crease::is_sharp(crease::child_edge_sharpness(method, s, &around)) {
        *mask = sharp;
    } else {
        *mask = blend(&sharp, &smooth, (s as f64).min(1.0));
    }
}

/// The child of a corner vertex: the vertex itself while sharp; blended with the V-face
/// centroid in the level where its sharpness decays (OpenSubdiv's fractional weight).
fn pinned_slot_mask(level: &Level, method: CreaseMethod, v: u32, mask: &mut Mask) {
    mask.push((v, 1.0));
    let parent_edges = level.edge_sharpness_around(v);
    let child_edges: Vec<f32> = parent_edges
        .iter()
        .map(|&s| crease::child_edge_sharpness(method, s, &parent_edges))
        .collect();
    let child_vertex = crease::decrement(level.vertex_sharpness[v as usize]);
    if crease::vertex_rule(child_vertex, &child_edges) == Rule::Corner
        || level.topo.is_boundary_vertex(v)
    {
        return;
    }
    let w = crease::fractional_weight(
        method,
        level.vertex_sharpness[v as usize],
        child_vertex,
        &parent_edges,
        &child_edges,
    );
    let mut smooth = Mask::new();
    DooSabin.smooth_limit(level, v, &mut smooth);
    *mask = blend(mask, &smooth, w);
}

/// Refine `levels` times from `base`; every step's stencils applied to `positions`.
pub fn refine_levels(
    base: &Level,
    positions: &[DVec3],
    levels: usize,
    method: CreaseMethod,
    source: &str,
) -> (Level, Vec<DVec3>) {
    let mut level = base.clone();
    let mut positions = positions.to_vec();
    for _ in 0..levels {
        let (child, stencils) =
            refine(&level, method, source).expect("the refinement of a valid level is valid");
        positions = stencils.apply(&positions);
        level = child;
    }
    (level, positions)
}

/// Limit point of every vertex of `level`: the centroid of the V-face it spawns (crease
/// vertices: the midpoint of the chord it spawns; corners: themselves).
pub fn limit_points(level: &Level, positions: &[DVec3]) -> Vec<Option<LimitPoint>> {
    (0..level.topo.vertex_count() as u32)
        .map(|v| limit_point(level, &DooSabin, positions, v))
        .collect()
}

/// A point of the parameter domain in every cage chart (face, sub-face) that holds it:
/// a cage vertex lies in all its faces, an edge midpoint in both faces of the edge, a
/// split n-gon's centre in all its sub-faces.
type ChartPoint = Vec<(u32, Option<u32>, DVec2)>;

/// The mean of parameter points, in every chart that holds all of them. Dual faces next
/// to sharp features can straddle cage faces (no common chart): the first point stands
/// in for the mean there.
fn chart_mean(points: &[&ChartPoint]) -> ChartPoint {
    let first = points[0];
    let mut out = Vec::new();
    'chart: for &(f, sub, uv) in first {
        let mut sum = uv;
        for p in &points[1..] {
            match p.iter().find(|c| c.0 == f && c.1 == sub) {
                Some(c) => sum += c.2,
                None => continue 'chart,
            }
        }
        out.push((f, sub, sum / points.len() as f64));
    }
    if out.is_empty() {
        first.clone()
    } else {
        out
    }
}

const QUAD_UV: [DVec2; 4] = [
    DVec2::new(0.0, 0.0),
    DVec2::new(1.0, 0.0),
    DVec2::new(1.0, 1.0),
    DVec2::new(0.0, 1.0),
];

/// The parameter points of cage vertices, edge midpoints and face centres (quads whole,
/// other faces one sub-face per corner: (0,0) the corner, (1,0) the midpoint of its
/// leading edge, (1,1) the centre, (0,1) the midpoint of its trailing edge).
struct CageCharts<'a> {
    topo: &'a Topology,
}

impl CageCharts<'_> {
    fn sorted(mut p: ChartPoint) -> ChartPoint {
        p.sort_by_key(|c| (c.0, c.1));
        p
    }
    fn vertex(&self, v: u32) -> ChartPoint {
        let t = self.topo;
        Self::sorted(
            t.vertex_ring(v)
                .iter()
                .map(|&h| {
                    let f = t.half_edge(h).face;
                    let i = t.corner(h);
                    if t.face_size(f as usize) == 4 {
                        (f, None, QUAD_UV[i])
                    } else {
                        (f, Some(i as u32), DVec2::ZERO)
                    }
                })
                .collect(),
        )
    }
    fn edge_midpoint(&self, e: u32) -> ChartPoint {
        let t = self.topo;
        let mut p = Vec::new();
        for h in t.edge_half_edges(e) {
            if h == crate::mesh::INVALID {
                continue;
            }
            let f = t.half_edge(h).face;
            let (i, n) = (t.corner(h), t.face_size(f as usize));
            if n == 4 {
                p.push((f, None, (QUAD_UV[i] + QUAD_UV[(i + 1) % 4]) * 0.5));
            } else {
                p.push((f, Some(i as u32), DVec2::new(1.0, 0.0)));
                p.push((f, Some(((i + 1) % n) as u32), DVec2::new(0.0, 1.0)));
            }
        }
        Self::sorted(p)
    }
    fn face_centre(&self, f: u32) -> ChartPoint {
        let n = self.topo.face_size(f as usize);
        if n == 4 {
            vec![(f, None, DVec2::splat(0.5))]
        } else {
            (0..n as u32).map(|i| (f, Some(i), DVec2::ONE)).collect()
        }
    }
}

fn to_param(p: &ChartPoint) -> SurfaceParam {
    let (face, subface, uv) = p[0];
    SurfaceParam {
        face,
        subface,
        uv: [uv.x as f32, uv.y as f32],
    }
}

/// Surface parameters of the vertices and faces of a refined level, in the
/// parameterization `evaluate` uses (docs/tessellation.md, "Doo-Sabin
/// parameterization"): quads whole, every other face (triangles included) split into
/// one sub-face per corner. The centroid of a level-L face (L ≥ 1) is the limit point at
/// a primal level-L vertex: an F-face keeps its parent's parameter, an E-face takes the
/// mean of its edge's two faces, a V-face the mean of its vertex's faces; a vertex's
/// limit point is the centroid of the V-face it spawns, so it takes the mean of its own
/// faces (the centre of its patch). Exact where the neighbourhood is smooth; next to
/// sharp features (merged corners, dropped E-faces) a stand-in from one neighbour.
pub fn level_params(
    base: &Level,
    levels: usize,
    method: CreaseMethod,
    source: &str,
) -> (Vec<SurfaceParam>, Vec<SurfaceParam>) {
    let (_, _, vertex, face) = refine_with_params(base, None, levels, method, source);
    (vertex, face)
}

/// Refine `levels` times from `base` (carrying `positions` when given) and compute the
/// [`level_params`] of the result in the same pass.
pub fn refine_with_params(
    base: &Level,
    positions: Option<&[DVec3]>,
    levels: usize,
    method: CreaseMethod,
    source: &str,
) -> (Level, Vec<DVec3>, Vec<SurfaceParam>, Vec<SurfaceParam>) {
    let mut points = positions.map(<[DVec3]>::to_vec).unwrap_or_default();
    let charts = CageCharts { topo: &base.topo };
    let t0 = &base.topo;
    let mut faces: Vec<ChartPoint> = (0..t0.face_count() as u32)
        .map(|f| charts.face_centre(f))
        .collect();
    let mut vertices: Vec<ChartPoint> = (0..t0.vertex_count() as u32)
        .map(|v| charts.vertex(v))
        .collect();
    let mut level = base.clone();
    for l in 0..levels {
        let (child, stencils, origins) = refine_traced(&level, method, source)
            .expect("the refinement of a valid level is valid");
        if positions.is_some() {
            points = stencils.apply(&points);
        }
        let t = &level.topo;
        let child_faces: Vec<ChartPoint> = origins
            .iter()
            .map(|origin| match (*origin, l) {
                (FaceOrigin::Face(f), _) => faces[f as usize].clone(),
                (FaceOrigin::Edge(e), 0) => charts.edge_midpoint(e),
                (FaceOrigin::Vertex { vertex, .. }, 0) => charts.vertex(vertex),
                (FaceOrigin::Edge(e), _) => {
                    let sides: Vec<&ChartPoint> =
                        t.edge_faces(e).map(|f| &faces[f as usize]).collect();
                    chart_mean(&sides)
                }
                (
                    FaceOrigin::Vertex {
                        vertex,
                        first,
                        count,
                    },
                    _,
                ) => {
                    let ring = t.vertex_ring(vertex);
                    let sector: Vec<&ChartPoint> = (0..count as usize)
                        .map(|k| {
                            let h = ring[(first as usize + k) % ring.len()];
                            &faces[t.half_edge(h).face as usize]
                        })
                        .collect();
                    chart_mean(&sector)
                }
            })
            .collect();
        let ct = &child.topo;
        vertices = (0..ct.vertex_count() as u32)
            .map(|v| {
                let around: Vec<&ChartPoint> = ct
                    .vertex_faces(v)
                    .map(|f| &child_faces[f as usize])
                    .collect();
                if around.is_empty() {
                    Vec::new()
                } else {
                    chart_mean(&around)
                }
            })
            .collect();
        faces = child_faces;
        level = child;
    }
    let param = |p: &ChartPoint| {
        if p.is_empty() {
            SurfaceParam {
                face: 0,
                subface: None,
                uv: [0.0, 0.0],
            }
        } else {
            to_param(p)
        }
    };
    (
        level,
        points,
        vertices.iter().map(param).collect(),
        faces.iter().map(param).collect(),
    )
}

/// Per-vertex surface parameters of a refined level ([`level_params`]).
pub fn vertex_params(
    base: &Level,
    levels: usize,
    method: CreaseMethod,
    source: &str,
) -> Vec<SurfaceParam> {
    level_params(base, levels, method, source).0
}

/// The uniform limit mesh of a refined level: every vertex at its limit point with its
/// limit normal; quads split along their 0–2 diagonal, larger faces fanned around a
/// vertex at their centroid (a limit point, normal from the face's cos/sin masks). A
/// vertex on a sharp feature gets one copy per sector between its sharp edges, each with
/// that side's normal (a crease is a normal discontinuity; the copies share a position).
pub fn uniform_limit_mesh(
    level: &Level,
    positions: &[DVec3],
    params: &[SurfaceParam],
    face_params: &[SurfaceParam],
) -> TriMesh {
    let limits = limit_points(level, positions);
    let topo = &level.topo;
    let mut remap: std::collections::HashMap<(u32, usize), u32> = Default::default();
    let mut mesh = TriMesh::default();
    let mut normals = Vec::new();
    let mut vertex_params = Vec::new();
    for (f, &centre_param) in face_params.iter().enumerate() {
        if level.hole[f] {
            continue;
        }
        let face = topo.face(f);
        let mut ids = Vec::with_capacity(face.len());
        for h in topo.face_half_edges(f) {
            let v = topo.half_edge(h).origin;
            let sector = sector_of(level, v, h);
            let id = *remap
                .entry((v, sector.map_or(usize::MAX, |s| s.0)))
                .or_insert_with(|| {
                    let limit = limits[v as usize].expect("vertex of a non-hole face has a limit");
                    let normal = sector
                        .and_then(|(lead, trail)| sector_normal(level, positions, v, lead, trail))
                        .unwrap_or(limit.normal);
                    mesh.positions.push(limit.position.as_vec3());
                    normals.push(normal.as_vec3());
                    vertex_params.push(params[v as usize]);
                    (mesh.positions.len() - 1) as u32
                });
            ids.push(id);
        }
        match ids.len() {
            3 => mesh.triangles.push([ids[0], ids[1], ids[2]]),
            4 => {
                mesh.triangles.push([ids[0], ids[1], ids[2]]);
                mesh.triangles.push([ids[0], ids[2], ids[3]]);
            }
            n => {
                let pts: Vec<DVec3> = face.iter().map(|&v| positions[v as usize]).collect();
                let (centre, normal) = face_limit(&pts);
                let c = mesh.positions.len() as u32;
                mesh.positions.push(centre.as_vec3());
                normals.push(normal.as_vec3());
                vertex_params.push(centre_param);
                for i in 0..n {
                    mesh.triangles.push([c, ids[i], ids[(i + 1) % n]]);
                }
            }
        }
    }
    mesh.normals = Some(normals);
    mesh.params = Some(vertex_params);
    mesh
}

/// For a crease or corner vertex `v`, the sector (lead, trail ring-edge indices,
/// counter-clockwise) that holds the face of its outgoing half-edge `h`.
fn sector_of(level: &Level, v: u32, h: u32) -> Option<(usize, usize)> {
    if !matches!(level.rule[v as usize], Rule::Crease | Rule::Corner) {
        return None;
    }
    let t = &level.topo;
    let i = t.vertex_ring(v).iter().position(|&x| x == h)?;
    let sharp: Vec<usize> = (0..t.vertex_edges(v).len())
        .filter(|&k| is_sharp_edge(level, t.vertex_edges(v)[k]))
        .collect();
    if sharp.len() < 2 {
        return None;
    }
    let lead = *sharp
        .iter()
        .rev()
        .find(|&&k| k <= i)
        .unwrap_or(sharp.last()?);
    let trail = *sharp.iter().find(|&&k| k > i).unwrap_or(&sharp[0]);
    Some((lead, trail))
}

/// One side's normal at a sharp vertex: along-crease × cross tangent at a crease vertex,
/// the fan of the sector's faces at a corner.
fn sector_normal(level: &Level, p: &[DVec3], v: u32, lead: usize, trail: usize) -> Option<DVec3> {
    let t = &level.topo;
    let ends: Vec<DVec3> = t
        .vertex_edges(v)
        .iter()
        .map(|&e| p[t.other_vertex(e, v) as usize])
        .collect();
    let n = if level.rule[v as usize] == Rule::Crease {
        let mut across = Mask::new();
        DooSabin.crease_cross_tangent(level, v, lead, trail, &mut across);
        let across = super::stencil::apply_mask(&across, p);
        (ends[lead] - ends[trail]).cross(across)
    } else {
        let ring = t.vertex_ring(v);
        let faces = (trail + ends.len() - lead) % ends.len();
        let faces = if faces == 0 { ring.len() } else { faces };
        (0..faces)
            .map(|k| {
                let h = ring[(lead + k) % ring.len()];
                let (a, b) = (
                    p[t.dest(h) as usize],
                    p[t.half_edge(t.prev(h)).origin as usize],
                );
                (a - p[v as usize])
                    .cross(b - p[v as usize])
                    .normalize_or_zero()
            })
            .sum()
    };
    n.try_normalize()
}

/// The limit point (centroid) and unit normal (cos/sin tangent masks) of a smooth face.
pub fn face_limit(points: &[DVec3]) -> (DVec3, DVec3) {
    let n = points.len();
    let centre = points.iter().copied().sum::<DVec3>() / n as f64;
    let theta = 2.0 * PI / n as f64;
    let (mut t1, mut t2) = (DVec3::ZERO, DVec3::ZERO);
    for (i, p) in points.iter().enumerate() {
        t1 += (i as f64 * theta).cos() * *p;
        t2 += (i as f64 * theta).sin() * *p;
    }
    (centre, t1.cross(t2).try_normalize().unwrap_or(DVec3::NAN))
}
