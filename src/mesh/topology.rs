//! Compact index half-edges over a polygon mesh, with the validation every scheme relies
//! on: manifold edges (≤ 2 faces), consistent winding, no bow-tie vertices.
//!
//! Conventions (as in OpenSubdiv's Vtr): half-edge `offsets[f] + i` of face `f` runs from
//! its vertex i to vertex i+1, so half-edges are parallel to the face index array. Around
//! a vertex, incident edges e₀…eₙ₋₁ and faces f₀… are in counter-clockwise order (seen
//! from the side the faces' winding points to), face i lying between edges i and i+1;
//! at a boundary vertex e₀ and the last edge are the two boundary edges.

use rayon::prelude::*;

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

/// How uniform refinement splits faces; the child numbering (OpenSubdiv's) is described
/// at the top of `subdiv/level.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceSplit {
    /// Every n-gon becomes n quads around a face point.
    Quads,
    /// Every triangle becomes 4 triangles (all faces must be triangles).
    Triangles,
}

/// Below this many parent half-edges a split stays on the calling thread: local
/// neighbourhoods are split once per evaluation step, where a hand-off to the thread pool
/// would cost more than the work.
const PARALLEL_MIN: usize = 1 << 13;

/// Triangle split: offsets (within the 12 child half-edges of a parent triangle) of the
/// child half-edges covering the first and second half of parent face edge i.
const TRI_FIRST_HALF: [u32; 3] = [0, 4, 8];
const TRI_SECOND_HALF: [u32; 3] = [3, 7, 2];
/// Triangle split: the child half-edges leaving edge point i inside one parent triangle,
/// counter-clockwise, starting with the one along the parent edge.
const TRI_EDGE_POINT_FAN: [[u32; 3]; 3] = [[3, 11, 1], [7, 9, 5], [2, 10, 6]];

/// Validated adjacency of a polygon mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    vertex_count: usize,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    // Half-edges as parallel arrays (their origins are `indices`): the twin and the edge of
    // each, and its face unless every face is a quad (then face h / 4). A level-4
    // refinement holds ~10M half-edges: every byte per half-edge is ~10 MB of fresh pages.
    twins: Vec<u32>,
    half_edge_edges: Vec<u32>,
    half_edge_faces: Vec<u32>,
    /// The (one or two) half-edges of each edge; the second is INVALID on a boundary.
    edge_half_edges: Vec<[u32; 2]>,
    /// Per vertex, its outgoing half-edges in counter-clockwise order (one per face).
    ring_offsets: Vec<u32>,
    ring: Vec<u32>,
    /// Per vertex, incident edges in counter-clockwise order (faces + 1 at a boundary).
    edge_ring_offsets: Vec<u32>,
    edge_ring: Vec<u32>,
    boundary_vertex: Vec<bool>,
    /// Every face is a quad: face f is `indices[4f..4f + 4]` and half-edge h lies in face
    /// h / 4, so the hot accessors skip the offsets and half-edge records (as every level
    /// of a Catmull-Clark refinement after the first).
    quads: bool,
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
        let mut twins = vec![INVALID; indices.len()];
        let mut half_edge_edges = Vec::with_capacity(indices.len());
        let mut half_edge_faces = Vec::with_capacity(indices.len());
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
                                    half_edge_faces[slot[0] as usize],
                                    half_edge_faces[slot[1] as usize],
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
                                    half_edge_faces[slot[0] as usize]
                                ),
                            ));
                        }
                        slot[1] = h;
                        e
                    }
                };
                half_edge_edges.push(edge);
                half_edge_faces.push(f as u32);
            }
        }
        for pair in &edge_half_edges {
            if pair[1] != INVALID {
                twins[pair[0] as usize] = pair[1];
                twins[pair[1] as usize] = pair[0];
            }
        }

        let quads = offsets
            .iter()
            .enumerate()
            .all(|(f, &o)| o as usize == 4 * f);
        if quads {
            half_edge_faces = Vec::new();
        }
        let mut topo = Topology {
            vertex_count,
            quads,
            offsets,
            indices,
            twins,
            half_edge_edges,
            half_edge_faces,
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
        for (h, &origin) in self.indices.iter().enumerate() {
            outgoing_count[origin as usize] += 1;
            any_outgoing[origin as usize] = h as u32;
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
                    let twin = self.twins[start as usize];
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
                    self.edge_ring.push(self.half_edge_edges[h as usize]);
                    let incoming = self.prev(h);
                    let twin = self.twins[incoming as usize];
                    if twin == INVALID {
                        debug_assert!(boundary);
                        self.edge_ring.push(self.half_edge_edges[incoming as usize]);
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

    /// This mesh split once uniformly, derived from it by index arithmetic (as OpenSubdiv's
    /// Vtr refines): child vertices, faces, half-edges, twins, edges and counter-clockwise
    /// rings are all numbered from parent components, so nothing is looked up or walked.
    /// Equal, field by field, to [`Topology::build`] of the same child faces (tested);
    /// `build` stays the constructor for cages and local neighbourhoods. Child vertices are
    /// the parent vertices, then face points (quads), then edge points; child face `p` of a
    /// quad split is the corner of parent half-edge `p`, children `4f..4f + 4` of a triangle
    /// split are those of parent triangle `f`.
    pub fn split(&self, split: FaceSplit) -> Topology {
        self.split_on(split, self.indices.len() >= PARALLEL_MIN)
    }

    /// [`Topology::split`] on the thread pool or on the calling thread (same result).
    fn split_on(&self, split: FaceSplit, parallel: bool) -> Topology {
        let (nv, nf, ne) = (self.vertex_count, self.face_count(), self.edge_count());
        let nh = self.indices.len();
        let quads = split == FaceSplit::Quads;
        assert!(
            quads
                || self
                    .offsets
                    .iter()
                    .enumerate()
                    .all(|(f, &o)| o as usize == 3 * f),
            "triangle split of a mesh with non-triangles"
        );
        let face_point = |f: u32| nv as u32 + f;
        let edge_point_base = (nv + if quads { nf } else { 0 }) as u32;
        let edge_point = |e: u32| edge_point_base + e;
        let child_vertex_count = edge_point_base as usize + ne;
        // The 4 child half-edges (origins, twins) of parent half-edge p: child face p (the
        // corner of p at vertex i of face f) is (v_i, e_i, f, e_{i−1}), and its half-edge
        // 4p + k starts at its vertex k.
        let quad_children = |p: usize| -> ([u32; 4], [u32; 4]) {
            let p = p as u32;
            let (prev, next) = (self.prev(p), self.next(p));
            let (twin, before_twin) = (self.twins[p as usize], self.twins[prev as usize]);
            let origins = [
                self.indices[p as usize],
                edge_point(self.half_edge_edges[p as usize]),
                face_point(self.half_edge_face(p)),
                edge_point(self.half_edge_edges[prev as usize]),
            ];
            let twins = [
                // Across a parent edge: the neighbour's child at the other end.
                if twin == INVALID {
                    INVALID
                } else {
                    4 * self.next(twin) + 3
                },
                4 * next + 2,
                4 * prev + 1,
                if before_twin == INVALID {
                    INVALID
                } else {
                    4 * before_twin
                },
            ];
            (origins, twins)
        };
        // The 12 child half-edges of parent triangle f.
        let triangle_children = |f: usize| -> ([u32; 12], [u32; 12]) {
            let f = f as u32;
            let mut origins = [0u32; 12];
            let mut twins = [0u32; 12];
            for k in 0..12u32 {
                // Corner children (v0, e0, e2), (e0, v1, e1), (e2, e1, v2); middle (e1, e2,
                // e0): which parent corner (0–2) or edge point (3–5) each child half-edge
                // starts at.
                const ORIGIN: [usize; 12] = [0, 3, 5, 3, 1, 4, 5, 4, 2, 4, 5, 3];
                let o = ORIGIN[k as usize];
                origins[k as usize] = if o < 3 {
                    self.indices[(3 * f) as usize + o]
                } else {
                    edge_point(self.half_edge_edges[(3 * f) as usize + o - 3])
                };
                // Inside the parent triangle: the middle child against the corners.
                let inner = match k {
                    1 => Some(10),
                    10 => Some(1),
                    5 => Some(11),
                    11 => Some(5),
                    6 => Some(9),
                    9 => Some(6),
                    _ => None,
                };
                twins[k as usize] = match inner {
                    Some(t) => 12 * f + t,
                    None => {
                        // Half of parent edge i: the neighbour's child on the other half.
                        let (i, first) = match TRI_FIRST_HALF.iter().position(|&x| x == k) {
                            Some(i) => (i, true),
                            None => (TRI_SECOND_HALF.iter().position(|&x| x == k).unwrap(), false),
                        };
                        let q = self.twins[(3 * f) as usize + i];
                        if q == INVALID {
                            INVALID
                        } else {
                            let (g, j) = (q / 3, (q % 3) as usize);
                            12 * g
                                + if first {
                                    TRI_SECOND_HALF[j]
                                } else {
                                    TRI_FIRST_HALF[j]
                                }
                        }
                    }
                };
            }
            (origins, twins)
        };
        // Every parent half-edge yields 4 child half-edges in either split.
        let (indices, twins): (Vec<u32>, Vec<u32>) = if quads {
            let (o, t): (Vec<[u32; 4]>, Vec<[u32; 4]>) = if parallel {
                (0..nh).into_par_iter().map(quad_children).unzip()
            } else {
                (0..nh).map(quad_children).unzip()
            };
            (o.into_flattened(), t.into_flattened())
        } else {
            let (o, t): (Vec<[u32; 12]>, Vec<[u32; 12]>) = if parallel {
                (0..nf).into_par_iter().map(triangle_children).unzip()
            } else {
                (0..nf).map(triangle_children).unzip()
            };
            (o.into_flattened(), t.into_flattened())
        };
        let face_size = if quads { 4 } else { 3 };
        let prev_in_face =
            |h: usize| h - h % face_size + (h % face_size + face_size - 1) % face_size;

        // Edges in order of their first half-edge, as `build` numbers them (a serial pass:
        // its random reads of earlier half-edges' edges cost less than parallel prefix
        // sums over groups, measured).
        let mut edge_half_edges = Vec::with_capacity(2 * ne + nh);
        let mut half_edge_edges: Vec<u32> = Vec::with_capacity(4 * nh);
        for (h, &twin) in twins.iter().enumerate() {
            let edge = if twin == INVALID || (h as u32) < twin {
                edge_half_edges.push([h as u32, twin]);
                edge_half_edges.len() as u32 - 1
            } else {
                half_edge_edges[twin as usize]
            };
            half_edge_edges.push(edge);
        }

        // Rings, counter-clockwise; a boundary ring starts at its boundary half-edge, an
        // interior one ends at its largest half-edge (where `build_rings` puts them).
        // Vertex points keep the parent ring (child half-edge 4p leaves v along parent
        // half-edge p in both splits); a face point's ring is its face's children in
        // corner order; an edge point's is derived from the edge's one or two faces.
        let edge_point_ring = |e: usize| -> ([u32; 6], usize) {
            let mut out = [0u32; 6];
            let mut n = 0;
            for h in self.edge_half_edges[e] {
                if h == INVALID {
                    continue;
                }
                if quads {
                    out[n] = 4 * self.next(h) + 3;
                    out[n + 1] = 4 * h + 1;
                    n += 2;
                } else {
                    let (f, i) = (h / 3, (h % 3) as usize);
                    for k in TRI_EDGE_POINT_FAN[i] {
                        out[n] = 12 * f + k;
                        n += 1;
                    }
                }
            }
            if self.edge_half_edges[e][1] != INVALID {
                let last = (0..n).max_by_key(|&k| out[k]).expect("an edge has a face");
                out[..n].rotate_left(last + 1);
            }
            (out, n)
        };
        let per_face = if quads { 2 } else { 3 };
        let mut ring_offsets = Vec::with_capacity(child_vertex_count + 1);
        ring_offsets.extend_from_slice(&self.ring_offsets);
        let mut total = self.ring.len() as u32;
        if quads {
            ring_offsets.extend(self.offsets[1..].iter().map(|&o| total + o));
            total += nh as u32;
        }
        for pair in &self.edge_half_edges {
            total += per_face * if pair[1] == INVALID { 1 } else { 2 };
            ring_offsets.push(total);
        }
        let mut ring = Vec::with_capacity(total as usize);
        let vertex_point_ring = |&p: &u32| 4 * p;
        let face_point_ring = |p: u32| 4 * p + 2;
        let edge_point_fan = |e: usize| {
            let (fan, n) = edge_point_ring(e);
            fan.into_iter().take(n)
        };
        if parallel {
            ring.par_extend(self.ring.par_iter().map(vertex_point_ring));
            if quads {
                ring.par_extend((0..nh as u32).into_par_iter().map(face_point_ring));
            }
            let edge_points_start = ring.len();
            if quads && self.edge_half_edges.iter().all(|p| p[1] != INVALID) {
                // Every edge point has 4 ring entries: fill them in place (no per-job
                // buffers to concatenate, as an unindexed `flat_map_iter` makes).
                ring.resize(total as usize, 0);
                ring[edge_points_start..]
                    .par_chunks_mut(4)
                    .enumerate()
                    .for_each(|(e, out)| out.copy_from_slice(&edge_point_ring(e).0[..4]));
            } else {
                ring.par_extend((0..ne).into_par_iter().flat_map_iter(edge_point_fan));
            }
        } else {
            ring.extend(self.ring.iter().map(vertex_point_ring));
            if quads {
                ring.extend((0..nh as u32).map(face_point_ring));
            }
            ring.extend((0..ne).flat_map(edge_point_fan));
        }
        debug_assert_eq!(ring.len(), total as usize);

        let mut boundary_vertex = self.boundary_vertex.clone();
        boundary_vertex.resize(edge_point_base as usize, false);
        boundary_vertex.extend(self.edge_half_edges.iter().map(|p| p[1] == INVALID));
        let mut edge_ring_offsets = Vec::with_capacity(child_vertex_count + 1);
        edge_ring_offsets.push(0u32);
        let mut total = 0;
        for v in 0..child_vertex_count {
            total += ring_offsets[v + 1] - ring_offsets[v] + u32::from(boundary_vertex[v]);
            edge_ring_offsets.push(total);
        }
        // The edge ring is the edges of the ring's half-edges, plus at a boundary vertex
        // the edge of the incoming boundary half-edge: gather through one index list.
        let ring_half_edges: std::borrow::Cow<[u32]> = if total as usize == ring.len() {
            ring.as_slice().into()
        } else {
            let mut list = Vec::with_capacity(total as usize);
            let mut copied = 0;
            for v in (0..child_vertex_count).filter(|&v| boundary_vertex[v]) {
                let end = ring_offsets[v + 1] as usize;
                list.extend_from_slice(&ring[copied..end]);
                list.push(prev_in_face(ring[end - 1] as usize) as u32);
                copied = end;
            }
            list.extend_from_slice(&ring[copied..]);
            list.into()
        };
        let edge_of = |&h: &u32| half_edge_edges[h as usize];
        let edge_ring = if parallel {
            ring_half_edges.par_iter().map(edge_of).collect()
        } else {
            ring_half_edges.iter().map(edge_of).collect()
        };
        let child_face_count = indices.len() / face_size;
        // Triangle children are triangles: face h / 3 (quads need no face array).
        let half_edge_faces = if quads {
            Vec::new()
        } else {
            (0..indices.len() as u32).map(|h| h / 3).collect()
        };
        Topology {
            vertex_count: child_vertex_count,
            offsets: (0..=child_face_count as u32)
                .map(|c| face_size as u32 * c)
                .collect(),
            indices,
            twins,
            half_edge_edges,
            half_edge_faces,
            edge_half_edges,
            ring_offsets,
            ring,
            edge_ring_offsets,
            edge_ring,
            boundary_vertex,
            quads,
        }
    }

    /// The child half-edges covering the first and the second half of half-edge `h` in
    /// [`Topology::split`]`(split)`.
    pub fn split_half_edges(&self, split: FaceSplit, h: u32) -> [u32; 2] {
        match split {
            FaceSplit::Quads => [4 * h, 4 * self.next(h) + 3],
            FaceSplit::Triangles => {
                let (f, i) = (h / 3, (h % 3) as usize);
                [12 * f + TRI_FIRST_HALF[i], 12 * f + TRI_SECOND_HALF[i]]
            }
        }
    }

    #[inline]
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }
    #[inline]
    pub fn face_count(&self) -> usize {
        self.offsets.len() - 1
    }
    #[inline]
    pub fn edge_count(&self) -> usize {
        self.edge_half_edges.len()
    }
    #[inline]
    pub fn face_offsets(&self) -> &[u32] {
        &self.offsets
    }
    #[inline]
    pub fn face_indices(&self) -> &[u32] {
        &self.indices
    }
    #[inline]
    pub fn face(&self, f: usize) -> &[u32] {
        if self.quads {
            return &self.indices[4 * f..4 * f + 4];
        }
        &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize]
    }
    #[inline]
    pub fn face_size(&self, f: usize) -> usize {
        if self.quads {
            return 4;
        }
        (self.offsets[f + 1] - self.offsets[f]) as usize
    }
    /// True when every face is a quad.
    #[inline]
    pub fn is_all_quads(&self) -> bool {
        self.quads
    }
    /// The half-edges of face `f` (half-edge i runs from face vertex i to i+1).
    #[inline]
    pub fn face_half_edges(&self, f: usize) -> std::ops::Range<u32> {
        if self.quads {
            return 4 * f as u32..4 * f as u32 + 4;
        }
        self.offsets[f]..self.offsets[f + 1]
    }
    /// The edges of face `f` in order (edge i from face vertex i to i+1).
    #[inline]
    pub fn face_edges(&self, f: usize) -> impl Iterator<Item = u32> + '_ {
        self.face_half_edges(f)
            .map(move |h| self.half_edge_edges[h as usize])
    }
    /// Number of half-edges (one per face corner).
    #[inline]
    pub fn half_edge_count(&self) -> usize {
        self.indices.len()
    }
    #[inline]
    pub fn half_edge(&self, h: u32) -> HalfEdge {
        HalfEdge {
            origin: self.indices[h as usize],
            face: self.half_edge_face(h),
            twin: self.twins[h as usize],
            edge: self.half_edge_edges[h as usize],
        }
    }
    /// The opposite half-edge of `h`, or [`INVALID`] on a boundary.
    #[inline]
    pub fn twin(&self, h: u32) -> u32 {
        self.twins[h as usize]
    }
    /// The unoriented edge half-edge `h` belongs to.
    #[inline]
    pub fn half_edge_edge(&self, h: u32) -> u32 {
        self.half_edge_edges[h as usize]
    }
    /// The face half-edge `h` lies in.
    #[inline]
    pub fn half_edge_face(&self, h: u32) -> u32 {
        if self.quads {
            return h / 4;
        }
        self.half_edge_faces[h as usize]
    }
    /// The next half-edge around the same face.
    #[inline]
    pub fn next(&self, h: u32) -> u32 {
        if self.quads {
            return (h & !3) | ((h + 1) & 3);
        }
        let f = self.half_edge_faces[h as usize] as usize;
        if h + 1 == self.offsets[f + 1] {
            self.offsets[f]
        } else {
            h + 1
        }
    }
    /// The previous half-edge around the same face.
    #[inline]
    pub fn prev(&self, h: u32) -> u32 {
        if self.quads {
            return (h & !3) | (h.wrapping_add(3) & 3);
        }
        let f = self.half_edge_faces[h as usize] as usize;
        if h == self.offsets[f] {
            self.offsets[f + 1] - 1
        } else {
            h - 1
        }
    }
    /// The vertex a half-edge ends at.
    #[inline]
    pub fn dest(&self, h: u32) -> u32 {
        // Half-edges are parallel to the face index array.
        self.indices[self.next(h) as usize]
    }
    /// The corner index of half-edge `h` within its face.
    #[inline]
    pub fn corner(&self, h: u32) -> usize {
        if self.quads {
            return (h & 3) as usize;
        }
        (h - self.offsets[self.half_edge_faces[h as usize] as usize]) as usize
    }
    /// The ends of edge `e`, oriented as its first half-edge (in the first face that uses
    /// it).
    #[inline]
    pub fn edge_vertices(&self, e: u32) -> [u32; 2] {
        let h = self.edge_half_edges[e as usize][0];
        [
            self.indices[h as usize],
            self.indices[self.next(h) as usize],
        ]
    }
    /// The one or two half-edges of an edge (second INVALID on a boundary).
    #[inline]
    pub fn edge_half_edges(&self, e: u32) -> [u32; 2] {
        self.edge_half_edges[e as usize]
    }
    /// Faces incident to edge `e` (1 on a boundary, 2 inside).
    #[inline]
    pub fn edge_faces(&self, e: u32) -> impl Iterator<Item = u32> + '_ {
        self.edge_half_edges[e as usize]
            .into_iter()
            .filter(|&h| h != INVALID)
            .map(move |h| self.half_edge_face(h))
    }
    #[inline]
    pub fn is_boundary_edge(&self, e: u32) -> bool {
        self.edge_half_edges[e as usize][1] == INVALID
    }
    #[inline]
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        self.boundary_vertex[v as usize]
    }
    /// Outgoing half-edges of `v`, counter-clockwise; face i = `half_edge(h_i).face`.
    #[inline]
    pub fn vertex_ring(&self, v: u32) -> &[u32] {
        &self.ring
            [self.ring_offsets[v as usize] as usize..self.ring_offsets[v as usize + 1] as usize]
    }
    /// Incident edges of `v`, counter-clockwise (face i lies between edges i and i+1).
    #[inline]
    pub fn vertex_edges(&self, v: u32) -> &[u32] {
        &self.edge_ring[self.edge_ring_offsets[v as usize] as usize
            ..self.edge_ring_offsets[v as usize + 1] as usize]
    }
    /// Incident faces of `v`, counter-clockwise.
    #[inline]
    pub fn vertex_faces(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        self.vertex_ring(v)
            .iter()
            .map(move |&h| self.half_edge_face(h))
    }
    /// Number of incident edges.
    #[inline]
    pub fn valence(&self, v: u32) -> usize {
        self.vertex_edges(v).len()
    }
    /// The other end of edge `e` seen from `v`.
    #[inline]
    pub fn other_vertex(&self, e: u32, v: u32) -> u32 {
        let [a, b] = self.edge_vertices(e);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The child faces of one uniform split, written out from the numbering convention of
    /// `subdiv/level.rs` (independently of `Topology::split`).
    fn child_faces(t: &Topology, split: FaceSplit) -> (usize, Vec<u32>, Vec<u32>) {
        let (nv, nf) = (t.vertex_count() as u32, t.face_count() as u32);
        let edge_point = |e: u32| match split {
            FaceSplit::Quads => nv + nf + e,
            FaceSplit::Triangles => nv + e,
        };
        let mut offsets = vec![0u32];
        let mut indices = Vec::new();
        for f in 0..t.face_count() {
            let v = t.face(f);
            let e: Vec<u32> = t.face_edges(f).map(edge_point).collect();
            let n = v.len();
            let children: Vec<Vec<u32>> = match split {
                FaceSplit::Quads => (0..n)
                    .map(|i| vec![v[i], e[i], nv + f as u32, e[(i + n - 1) % n]])
                    .collect(),
                FaceSplit::Triangles => vec![
                    vec![v[0], e[0], e[2]],
                    vec![e[0], v[1], e[1]],
                    vec![e[2], e[1], v[2]],
                    vec![e[1], e[2], e[0]],
                ],
            };
            for c in children {
                indices.extend(c);
                offsets.push(indices.len() as u32);
            }
        }
        let count = t.vertex_count()
            + t.edge_count()
            + if split == FaceSplit::Quads {
                t.face_count()
            } else {
                0
            };
        (count, offsets, indices)
    }

    /// `split` equals `build` of the same child faces, field by field; returns the child.
    fn check_split(name: &str, t: &Topology, split: FaceSplit) -> Topology {
        let fast = t.split_on(split, false);
        assert_eq!(
            fast,
            t.split_on(split, true),
            "{name}: serial and parallel split"
        );
        let (count, offsets, indices) = child_faces(t, split);
        let built = Topology::build(name, count, offsets, indices).unwrap();
        let what = |field: &str| format!("{name}, {split:?} split: {field}");
        assert_eq!(
            fast.vertex_count,
            built.vertex_count,
            "{}",
            what("vertex count")
        );
        assert_eq!(fast.offsets, built.offsets, "{}", what("face offsets"));
        assert_eq!(fast.indices, built.indices, "{}", what("face indices"));
        assert_eq!(fast.twins, built.twins, "{}", what("twins"));
        assert_eq!(
            fast.half_edge_edges,
            built.half_edge_edges,
            "{}",
            what("half-edge edges")
        );
        assert_eq!(
            fast.half_edge_faces,
            built.half_edge_faces,
            "{}",
            what("half-edge faces")
        );
        assert_eq!(
            fast.edge_half_edges,
            built.edge_half_edges,
            "{}",
            what("edge half-edges")
        );
        assert_eq!(
            fast.ring_offsets,
            built.ring_offsets,
            "{}",
            what("ring offsets")
        );
        assert_eq!(fast.ring, built.ring, "{}", what("rings"));
        assert_eq!(
            fast.edge_ring_offsets,
            built.edge_ring_offsets,
            "{}",
            what("edge ring offsets")
        );
        assert_eq!(fast.edge_ring, built.edge_ring, "{}", what("edge rings"));
        assert_eq!(
            fast.boundary_vertex,
            built.boundary_vertex,
            "{}",
            what("boundary flags")
        );
        assert_eq!(fast, built);
        fast
    }

    fn cages() -> Vec<(String, Topology)> {
        let paths = crate::mesh::corpus_cage_paths();
        let mut out: Vec<(String, Topology)> = paths
            .iter()
            .map(|p| {
                let (cage, _) = crate::mesh::obj::read_obj(p).unwrap();
                (p.display().to_string(), Topology::new(&cage).unwrap())
            })
            .collect();
        // Two isolated vertices (0 and 5) and a quad and a triangle sharing an edge.
        let loose = Topology::build("loose", 7, vec![0, 4, 7], vec![1, 2, 3, 4, 4, 3, 6]);
        out.push(("loose".into(), loose.unwrap()));
        out
    }

    #[test]
    fn quad_split_by_index_equals_build() {
        let cages = cages();
        // Boundaries, holes (an open box), triangles, n-gons, high valence, isolated
        // vertices: all must be covered.
        assert!(cages.len() >= 20);
        for (name, t) in &cages {
            let child = check_split(name, t, FaceSplit::Quads);
            check_split(name, &child, FaceSplit::Quads);
        }
    }

    #[test]
    fn triangle_split_by_index_equals_build() {
        let mut tested = 0;
        for (name, t) in &cages() {
            if (0..t.face_count()).all(|f| t.face_size(f) == 3) {
                let child = check_split(name, t, FaceSplit::Triangles);
                check_split(name, &child, FaceSplit::Triangles);
                tested += 1;
            }
        }
        // Icosahedra (closed and open), tetrahedron, triangle grids, triangle torus.
        assert!(tested >= 6, "{tested} triangle cages");
    }

    #[test]
    fn split_half_edges_cover_the_parent_edge() {
        for (name, t) in &cages() {
            for split in [FaceSplit::Quads, FaceSplit::Triangles] {
                if split == FaceSplit::Triangles
                    && !(0..t.face_count()).all(|f| t.face_size(f) == 3)
                {
                    continue;
                }
                let child = t.split(split);
                for h in 0..t.half_edge_count() as u32 {
                    let [a, b] = t.split_half_edges(split, h);
                    let mid = child.dest(a);
                    assert_eq!(child.half_edge(a).origin, t.half_edge(h).origin, "{name}");
                    assert_eq!(child.half_edge(b).origin, mid, "{name}");
                    assert_eq!(child.dest(b), t.dest(h), "{name}");
                }
            }
        }
    }
}
