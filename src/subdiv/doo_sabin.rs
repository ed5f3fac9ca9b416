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
//! points being a child crease edge. A corner vertex (sharpness, ≥ 3 sharp edges, or a
//! pinned boundary corner) keeps one child vertex at its own position, so the crease
//! curves end there as clamped quadratic B-splines (the far point of an edge from a
//! corner is its midpoint). Boundary edges are infinitely sharp, so the limit boundary
//! is the quadratic B-spline of the boundary polygon. Semi-sharp features use the sharp
//! layout while sharp and blend the crease point with the mean of the smooth corner
//! points by the sharpness in the level where it decays to 0.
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

/// The Doo–Sabin corner weight of the vertex `k` steps after the corner in an n-gon.
pub fn corner_weight(n: usize, k: usize) -> f64 {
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
    for k in 0..n {
        mask.push((face[(i + k) % n], corner_weight(n, k)));
    }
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
            corner: vec![NONE; t.half_edges().len()],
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

/// One uniform Doo–Sabin step: the child level and the stencils of its vertices.
/// `source` names the mesh in (unexpected) topology errors.
pub fn refine(level: &Level, method: CreaseMethod, source: &str) -> Result<(Level, Stencils)> {
    let t = &level.topo;
    let slots = Slots::new(level);
    let mut offsets = vec![0u32];
    let mut indices = Vec::new();
    let mut hole = Vec::new();
    let mut face = Vec::new();
    let mut emit = |face: &mut Vec<u32>, is_hole: bool| {
        dedup_cyclic(face);
        if face.len() >= 3 {
            indices.extend_from_slice(face);
            offsets.push(indices.len() as u32);
            hole.push(is_hole);
        }
        face.clear();
    };
    // F-faces.
    for f in 0..t.face_count() {
        for h in t.face_half_edges(f) {
            slots.of_corner(level, h, &mut face);
        }
        emit(&mut face, level.hole[f]);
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
        emit(&mut face, is_hole);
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
        for step in 0..k {
            let i = (start + step) % k;
            corner.clear();
            slots.of_corner(level, ring[i], &mut corner);
            face.extend(corner.iter().rev());
            is_hole |= level.hole[t.half_edge(ring[i]).face as usize];
            let trailing = t.half_edge(t.prev(ring[i])).edge;
            if is_sharp_edge(level, trailing) || step + 1 == k {
                emit(&mut face, is_hole);
                is_hole = false;
            }
        }
    }
    let child_topo = Topology::build(source, slots.slots.len(), offsets, indices)?;

    // Child sharpness: along each sharp edge, and on the chord of each crease vertex.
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
            edge_sharpness[ce as usize] = 0.5 * (child_at(ea, v) + child_at(eb, v));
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

/// Per-vertex surface parameters of a refined level, carried from the cage: a child
/// vertex takes its corner's face domain (level 1) or, deeper, the corner mask applied
/// to its face's parameters when they all lie in one cage (sub-)face, else the
/// parameter of the corner's vertex (dual faces straddle cage faces).
pub fn vertex_params(
    base: &Level,
    levels: usize,
    method: CreaseMethod,
    source: &str,
) -> Vec<SurfaceParam> {
    let topo = &base.topo;
    let corner_uv = |n: usize, i: usize| -> DVec2 {
        match n {
            3 => [
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(0.0, 1.0),
            ][i],
            _ => [
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, 1.0),
                DVec2::new(0.0, 1.0),
            ][i % 4],
        }
    };
    let mut params: Vec<(u32, Option<u32>, DVec2)> =
        vec![(0, None, DVec2::ZERO); topo.vertex_count()];
    let mut seen = vec![false; topo.vertex_count()];
    for f in 0..topo.face_count() {
        let face = topo.face(f);
        let n = face.len();
        for (i, &v) in face.iter().enumerate() {
            if !seen[v as usize] {
                seen[v as usize] = true;
                params[v as usize] = if n <= 4 {
                    (f as u32, None, corner_uv(n, i))
                } else {
                    (f as u32, Some(i as u32), DVec2::ZERO)
                };
            }
        }
    }
    let mut level = base.clone();
    for l in 0..levels {
        let slots = Slots::new(&level);
        let t = &level.topo;
        let mut child = Vec::with_capacity(slots.slots.len());
        for slot in &slots.slots {
            let h = match *slot {
                Slot::Corner(h) => h,
                Slot::Crease { edge, end } => {
                    let h = t.edge_half_edges(edge)[0];
                    if t.half_edge(h).origin == end {
                        h
                    } else {
                        t.next(h)
                    }
                }
                Slot::Pinned(v) => t.vertex_ring(v)[0],
            };
            let f = t.half_edge(h).face as usize;
            let face = t.face(f);
            let (n, i) = (face.len(), t.corner(h));
            let mut mask = Mask::new();
            corner_mask(t, h, &mut mask);
            let p = if l == 0 {
                if n <= 4 {
                    let uvs: Vec<DVec2> = (0..n).map(|k| corner_uv(n, k)).collect();
                    let uv = mask.iter().fold(DVec2::ZERO, |acc, &(u, w)| {
                        let k = face
                            .iter()
                            .position(|&x| x == u)
                            .expect("mask over the face");
                        acc + w * uvs[k]
                    });
                    (f as u32, None, uv)
                } else {
                    (f as u32, Some(i as u32), DVec2::splat(0.5))
                }
            } else {
                let (bf, bs, _) = params[face[0] as usize];
                if face
                    .iter()
                    .all(|&u| params[u as usize].0 == bf && params[u as usize].1 == bs)
                {
                    let uv = mask
                        .iter()
                        .fold(DVec2::ZERO, |acc, &(u, w)| acc + w * params[u as usize].2);
                    (bf, bs, uv)
                } else {
                    params[face[i] as usize]
                }
            };
            child.push(p);
        }
        params = child;
        level = refine(&level, method, source)
            .expect("the refinement of a valid level is valid")
            .0;
    }
    params
        .into_iter()
        .map(|(face, subface, uv)| SurfaceParam {
            face,
            subface,
            uv: [uv.x as f32, uv.y as f32],
        })
        .collect()
}

/// The uniform limit mesh of a refined level: every vertex at its limit point with its
/// limit normal; quads split along their 0–2 diagonal, larger faces fanned around a
/// vertex at their centroid (a limit point, normal from the face's cos/sin masks). A
/// vertex on a sharp feature gets one copy per sector between its sharp edges, each with
/// that side's normal (a crease is a normal discontinuity; the copies share a position).
pub fn uniform_limit_mesh(level: &Level, positions: &[DVec3], params: &[SurfaceParam]) -> TriMesh {
    let limits = limit_points(level, positions);
    let topo = &level.topo;
    let mut remap: std::collections::HashMap<(u32, usize), u32> = Default::default();
    let mut mesh = TriMesh::default();
    let mut normals = Vec::new();
    let mut vertex_params = Vec::new();
    for f in 0..topo.face_count() {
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
                vertex_params.push(params[face[0] as usize]);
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
