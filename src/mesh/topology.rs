//! Compact index half-edges over a polygon mesh, with the validation every scheme relies
//! on: manifold edges (≤ 2 faces), consistent winding, no bow-tie vertices.
//!
//! Conventions (as in OpenSubdiv's Vtr): half-edge `offsets[f] + i` of face `f` runs from
//! its vertex i to vertex i+1, so half-edges are parallel to the face index array. Around
//! a vertex, incident edges e₀…eₙ₋₁ and faces f₀… are in counter-clockwise order (seen
//! from the side the faces' winding points to), face i lying between edges i and i+1;
//! at a boundary vertex e₀ and the last edge are the two boundary edges.

use super::cage::Cage;
use super::tags::{check_sharpness, Tags, SHARPNESS_INFINITE};
use crate::{Error, Result};

/// "No such element" (a boundary half-edge's twin, a boundary edge's second face).
pub const INVALID: u32 = u32::MAX;

/// One directed side of an edge inside one face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub struct HalfEdge {
    /// Vertex the half-edge starts at.
    pub origin: u32,
    pub face: u32,
    /// The opposite half-edge in the neighbouring face, or [`INVALID`] on a boundary.
    pub twin: u32,
    /// The unoriented edge this half-edge belongs to.
    pub edge: u32,
}

const _: () = assert!(std::mem::size_of::<HalfEdge>() == 16);

/// Validated adjacency of a polygon mesh.
#[derive(Clone, Debug)]
pub struct Topology {
    vertex_count: usize,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    half_edges: Vec<HalfEdge>,
    /// Edge end vertices, oriented as in the first face that uses the edge.
    edges: Vec<[u32; 2]>,
    /// The (one or two) half-edges of each edge; the second is INVALID on a boundary.
    edge_half_edges: Vec<[u32; 2]>,
    /// Per vertex, its outgoing half-edges in counter-clockwise order (one per face).
    ring_offsets: Vec<u32>,
    ring: Vec<u32>,
    /// Per vertex, incident edges in counter-clockwise order (faces + 1 at a boundary).
    edge_ring_offsets: Vec<u32>,
    edge_ring: Vec<u32>,
    boundary_vertex: Vec<bool>,
}

impl Topology {
    pub fn new(cage: &Cage) -> Result<Topology> {
        Self::build(
            &cage.source,
            cage.vertex_count(),
            cage.face_offsets().to_vec(),
            cage.face_indices().to_vec(),
        )
    }

    /// Build from compact face arrays (indices must be in range, faces ≥ 3 vertices and
    /// free of repeats — `Cage` checks that). `source` names the mesh in errors.
    pub fn build(
        source: &str,
        vertex_count: usize,
        offsets: Vec<u32>,
        indices: Vec<u32>,
    ) -> Result<Topology> {
        let face_count = offsets.len() - 1;
        let mut half_edges = Vec::with_capacity(indices.len());
        let mut edges: Vec<[u32; 2]> = Vec::with_capacity(indices.len() / 2 + 4);
        let mut edge_half_edges: Vec<[u32; 2]> = Vec::with_capacity(indices.len() / 2 + 4);
        // Edges are found through buckets keyed by their smaller vertex id (counted, then
        // filled; a bucket holds a vertex's few edges), not a hash map: hashing dominated
        // refinement time (BENCHMARKS.md). Edge ids follow the face order either way.
        let mut bucket_start = vec![0u32; vertex_count + 1];
        for f in 0..face_count {
            let (start, end) = (offsets[f] as usize, offsets[f + 1] as usize);
            let n = end - start;
            for i in 0..n {
                let (a, b) = (indices[start + i], indices[start + (i + 1) % n]);
                // Out-of-range ids are reported by the cage check before topology is
                // built; guard anyway so a bad index can never index out of bounds here.
                let lo = a.min(b) as usize;
                if lo < vertex_count {
                    bucket_start[lo + 1] += 1;
                }
            }
        }
        for v in 0..vertex_count {
            bucket_start[v + 1] += bucket_start[v];
        }
        let mut bucket_len = vec![0u32; vertex_count];
        // (larger vertex id, edge id) per bucket slot.
        let mut bucket: Vec<(u32, u32)> =
            vec![(INVALID, INVALID); bucket_start[vertex_count] as usize];
        for f in 0..face_count {
            let (start, end) = (offsets[f] as usize, offsets[f + 1] as usize);
            let n = end - start;
            for i in 0..n {
                let h = (start + i) as u32;
                let a = indices[start + i];
                let b = indices[start + (i + 1) % n];
                let key = (a.min(b), a.max(b));
                if key.1 as usize >= vertex_count {
                    return Err(Error::cage(
                        source,
                        format!("face {f}"),
                        format!("vertex index {} out of range (0..{vertex_count})", key.1),
                    ));
                }
                let lo = key.0 as usize;
                let slots = bucket_start[lo] as usize..(bucket_start[lo] + bucket_len[lo]) as usize;
                let found = bucket[slots]
                    .iter()
                    .find(|(hi, _)| *hi == key.1)
                    .map(|(_, e)| e);
                let edge = match found {
                    None => {
                        let e = edges.len() as u32;
                        edges.push([a, b]);
                        edge_half_edges.push([h, INVALID]);
                        bucket[(bucket_start[lo] + bucket_len[lo]) as usize] = (key.1, e);
                        bucket_len[lo] += 1;
                        e
                    }
                    Some(&e) => {
                        let slot = &mut edge_half_edges[e as usize];
                        if slot[1] != INVALID {
                            return Err(Error::cage(
                                source,
                                format!("edge ({}, {})", key.0, key.1),
                                format!(
                                    "non-manifold edge: used by faces {}, {} and {}",
                                    half_edges_face(&half_edges, slot[0]),
                                    half_edges_face(&half_edges, slot[1]),
                                    f
                                ),
                            ));
                        }
                        if edges[e as usize] == [a, b] {
                            return Err(Error::cage(
                                source,
                                format!("edge ({a}, {b})"),
                                format!(
                                    "inconsistent winding: faces {} and {f} both traverse it from {a} to {b}",
                                    half_edges_face(&half_edges, slot[0])
                                ),
                            ));
                        }
                        slot[1] = h;
                        e
                    }
                };
                half_edges.push(HalfEdge {
                    origin: a,
                    face: f as u32,
                    twin: INVALID,
                    edge,
                });
            }
        }
        for pair in &edge_half_edges {
            if pair[1] != INVALID {
                half_edges[pair[0] as usize].twin = pair[1];
                half_edges[pair[1] as usize].twin = pair[0];
            }
        }

        let mut topo = Topology {
            vertex_count,
            offsets,
            indices,
            half_edges,
            edges,
            edge_half_edges,
            ring_offsets: Vec::new(),
            ring: Vec::new(),
            edge_ring_offsets: Vec::new(),
            edge_ring: Vec::new(),
            boundary_vertex: vec![false; vertex_count],
        };
        topo.build_rings(source)?;
        Ok(topo)
    }

    /// Order each vertex's faces and edges counter-clockwise; reject bow-ties.
    fn build_rings(&mut self, source: &str) -> Result<()> {
        let nv = self.vertex_count;
        let mut outgoing_count = vec![0u32; nv];
        let mut any_outgoing = vec![INVALID; nv];
        for (h, he) in self.half_edges.iter().enumerate() {
            outgoing_count[he.origin as usize] += 1;
            any_outgoing[he.origin as usize] = h as u32;
        }
        self.ring_offsets = Vec::with_capacity(nv + 1);
        self.edge_ring_offsets = Vec::with_capacity(nv + 1);
        self.ring_offsets.push(0);
        self.edge_ring_offsets.push(0);
        for v in 0..nv {
            let h0 = any_outgoing[v];
            if h0 != INVALID {
                // Walk clockwise to the first face of the fan (a boundary edge, if any).
                let mut start = h0;
                let mut boundary = false;
                loop {
                    let twin = self.half_edges[start as usize].twin;
                    if twin == INVALID {
                        boundary = true;
                        break;
                    }
                    let prev_in_fan = self.next(twin);
                    if prev_in_fan == h0 {
                        break;
                    }
                    start = prev_in_fan;
                }
                // Walk counter-clockwise collecting faces and edges.
                let first = self.ring.len();
                let mut h = start;
                loop {
                    self.ring.push(h);
                    self.edge_ring.push(self.half_edges[h as usize].edge);
                    let incoming = self.prev(h);
                    let twin = self.half_edges[incoming as usize].twin;
                    if twin == INVALID {
                        debug_assert!(boundary);
                        self.edge_ring.push(self.half_edges[incoming as usize].edge);
                        break;
                    }
                    if twin == start {
                        break;
                    }
                    h = twin;
                    if self.ring.len() - first > outgoing_count[v] as usize {
                        break;
                    }
                }
                if self.ring.len() - first != outgoing_count[v] as usize {
                    return Err(Error::cage(
                        source,
                        format!("vertex {v}"),
                        format!(
                            "non-manifold (bow-tie) vertex: its {} faces form more than one fan",
                            outgoing_count[v]
                        ),
                    ));
                }
                self.boundary_vertex[v] = boundary;
            }
            self.ring_offsets.push(self.ring.len() as u32);
            self.edge_ring_offsets.push(self.edge_ring.len() as u32);
        }
        Ok(())
    }

    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }
    pub fn face_count(&self) -> usize {
        self.offsets.len() - 1
    }
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
    pub fn face_offsets(&self) -> &[u32] {
        &self.offsets
    }
    pub fn face_indices(&self) -> &[u32] {
        &self.indices
    }
    pub fn face(&self, f: usize) -> &[u32] {
        &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize]
    }
    pub fn face_size(&self, f: usize) -> usize {
        (self.offsets[f + 1] - self.offsets[f]) as usize
    }
    /// The half-edges of face `f` (half-edge i runs from face vertex i to i+1).
    pub fn face_half_edges(&self, f: usize) -> std::ops::Range<u32> {
        self.offsets[f]..self.offsets[f + 1]
    }
    /// The edges of face `f` in order (edge i from face vertex i to i+1).
    pub fn face_edges(&self, f: usize) -> impl Iterator<Item = u32> + '_ {
        self.face_half_edges(f)
            .map(move |h| self.half_edges[h as usize].edge)
    }
    pub fn half_edges(&self) -> &[HalfEdge] {
        &self.half_edges
    }
    pub fn half_edge(&self, h: u32) -> HalfEdge {
        self.half_edges[h as usize]
    }
    /// The next half-edge around the same face.
    pub fn next(&self, h: u32) -> u32 {
        let f = self.half_edges[h as usize].face as usize;
        if h + 1 == self.offsets[f + 1] {
            self.offsets[f]
        } else {
            h + 1
        }
    }
    /// The previous half-edge around the same face.
    pub fn prev(&self, h: u32) -> u32 {
        let f = self.half_edges[h as usize].face as usize;
        if h == self.offsets[f] {
            self.offsets[f + 1] - 1
        } else {
            h - 1
        }
    }
    /// The vertex a half-edge ends at.
    pub fn dest(&self, h: u32) -> u32 {
        self.half_edges[self.next(h) as usize].origin
    }
    /// The corner index of half-edge `h` within its face.
    pub fn corner(&self, h: u32) -> usize {
        (h - self.offsets[self.half_edges[h as usize].face as usize]) as usize
    }
    pub fn edge_vertices(&self, e: u32) -> [u32; 2] {
        self.edges[e as usize]
    }
    /// The one or two half-edges of an edge (second INVALID on a boundary).
    pub fn edge_half_edges(&self, e: u32) -> [u32; 2] {
        self.edge_half_edges[e as usize]
    }
    /// Faces incident to edge `e` (1 on a boundary, 2 inside).
    pub fn edge_faces(&self, e: u32) -> impl Iterator<Item = u32> + '_ {
        self.edge_half_edges[e as usize]
            .into_iter()
            .filter(|&h| h != INVALID)
            .map(move |h| self.half_edges[h as usize].face)
    }
    pub fn is_boundary_edge(&self, e: u32) -> bool {
        self.edge_half_edges[e as usize][1] == INVALID
    }
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        self.boundary_vertex[v as usize]
    }
    /// Outgoing half-edges of `v`, counter-clockwise; face i = `half_edge(h_i).face`.
    pub fn vertex_ring(&self, v: u32) -> &[u32] {
        &self.ring
            [self.ring_offsets[v as usize] as usize..self.ring_offsets[v as usize + 1] as usize]
    }
    /// Incident edges of `v`, counter-clockwise (face i lies between edges i and i+1).
    pub fn vertex_edges(&self, v: u32) -> &[u32] {
        &self.edge_ring[self.edge_ring_offsets[v as usize] as usize
            ..self.edge_ring_offsets[v as usize + 1] as usize]
    }
    /// Incident faces of `v`, counter-clockwise.
    pub fn vertex_faces(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        self.vertex_ring(v)
            .iter()
            .map(move |&h| self.half_edges[h as usize].face)
    }
    /// Number of incident edges.
    pub fn valence(&self, v: u32) -> usize {
        self.vertex_edges(v).len()
    }
    /// The other end of edge `e` seen from `v`.
    pub fn other_vertex(&self, e: u32, v: u32) -> u32 {
        let [a, b] = self.edges[e as usize];
        if a == v {
            b
        } else {
            a
        }
    }
    /// The edge joining `a` and `b`, if any.
    pub fn find_edge(&self, a: u32, b: u32) -> Option<u32> {
        self.vertex_edges(a)
            .iter()
            .copied()
            .find(|&e| self.other_vertex(e, a) == b)
    }

    /// Per-edge and per-vertex sharpness and per-face hole flags from tags, validated
    /// against this topology. Boundary sharpening is the scheme's business, not done here.
    pub fn feature_sharpness(&self, source: &str, tags: &Tags) -> Result<Features> {
        let mut edge = vec![0.0f32; self.edge_count()];
        let mut vertex = vec![0.0f32; self.vertex_count];
        let mut hole = vec![false; self.face_count()];
        for crease in &tags.creases {
            check_sharpness(crease.sharpness)
                .map_err(|m| Error::cage(source, format!("{}: crease", crease.origin), m))?;
            if crease.vertices.len() < 2 {
                return Err(Error::cage(
                    source,
                    format!("{}: crease", crease.origin),
                    "a crease needs at least 2 vertices",
                ));
            }
            for pair in crease.vertices.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let what = || format!("{}: crease ({a}, {b})", crease.origin);
                if a as usize >= self.vertex_count || b as usize >= self.vertex_count {
                    return Err(Error::cage(
                        source,
                        what(),
                        format!(
                            "vertex out of range (cage has {} vertices)",
                            self.vertex_count
                        ),
                    ));
                }
                let e = self.find_edge(a, b).ok_or_else(|| {
                    Error::cage(source, what(), "vertices are not joined by an edge")
                })?;
                edge[e as usize] = crease.sharpness.min(SHARPNESS_INFINITE);
            }
        }
        for corner in &tags.corners {
            let what = format!("{}: corner {}", corner.origin, corner.vertex);
            check_sharpness(corner.sharpness).map_err(|m| Error::cage(source, what.clone(), m))?;
            if corner.vertex as usize >= self.vertex_count {
                return Err(Error::cage(
                    source,
                    what,
                    format!(
                        "vertex out of range (cage has {} vertices)",
                        self.vertex_count
                    ),
                ));
            }
            vertex[corner.vertex as usize] = corner.sharpness.min(SHARPNESS_INFINITE);
        }
        for (f, origin) in &tags.holes {
            if *f as usize >= self.face_count() {
                return Err(Error::cage(
                    source,
                    format!("{origin}: hole {f}"),
                    format!("face out of range (cage has {} faces)", self.face_count()),
                ));
            }
            hole[*f as usize] = true;
        }
        Ok(Features { edge, vertex, hole })
    }
}

/// Sharpness per edge and per vertex (0 smooth, ≥ 10 infinitely sharp) and hole flags.
#[derive(Clone, Debug, PartialEq)]
pub struct Features {
    pub edge: Vec<f32>,
    pub vertex: Vec<f32>,
    pub hole: Vec<bool>,
}

fn half_edges_face(half_edges: &[HalfEdge], h: u32) -> u32 {
    half_edges[h as usize].face
}
