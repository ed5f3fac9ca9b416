//! One level of a subdivision hierarchy (topology + sharpness + holes) and uniform
//! refinement of a level into the next, with the stencils that carry primvars along.
//!
//! Child vertex order (OpenSubdiv's default): first the children of the parent vertices
//! (so a vertex keeps its index at every level), then face points (quad splits only),
//! then edge points. Child faces follow their parent face; for a quad split, child i of a
//! face sits at its corner i as (vertex i, edge point i, face point, edge point i−1); for a
//! triangle split the corner children are (v0, e0, e2), (e0, v1, e1), (e2, e1, v2) and the
//! middle child (e1, e2, e0). [`Topology::split`] derives the child topology from the
//! parent by index arithmetic in exactly this numbering (tests compare it with
//! `Topology::build` and the results with OpenSubdiv data), so it must not change.

use glam::DVec3;
use rayon::prelude::*;
use smallvec::SmallVec;

use crate::mesh::{CreaseMethod, FaceSplit, Topology};
use crate::Result;

use super::crease::{self, Rule};
use super::rules::{Rules, Split};
use super::stencil::{apply_mask, blend, Mask, Primvar, Stencils};

/// A child vertex whose mask is one of the scheme's smooth rules (see
/// [`Level::refine_values_with`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SmoothChild {
    /// The child of a smooth or dart vertex (with at least one face).
    Vertex(u32),
    /// The face point of a face (quad splits).
    Face(usize),
    /// The edge point of a smooth edge.
    Edge(u32),
}

/// Sharpness of the edges around one vertex, on the stack for the usual valences.
pub type RingSharpness = SmallVec<[f32; 16]>;

/// Levels with fewer vertices are set up on the calling thread (local neighbourhoods).
const PARALLEL_MIN: usize = 8192;

/// A refinement level: validated topology with per-edge/per-vertex sharpness (boundary
/// sharpening already applied), hole flags, and the vertex rule each vertex follows.
#[derive(Clone, Debug)]
pub struct Level {
    pub topo: Topology,
    pub edge_sharpness: Vec<f32>,
    pub vertex_sharpness: Vec<f32>,
    pub hole: Vec<bool>,
    pub rule: Vec<Rule>,
}

impl Level {
    /// A local neighbourhood: faces `seed` (they become local faces 0..) and `rings` rings
    /// of faces around them (ring k: every face sharing a vertex with ring k − 1), with
    /// their sharpness, vertex sharpness, holes and positions. Where an outer vertex's
    /// included faces would form two separate fans (a pinch the half-edge topology
    /// cannot hold), all of its faces are added, until none is pinched.
    pub fn extract(&self, positions: &[DVec3], seed: &[u32], rings: usize) -> (Level, Vec<DVec3>) {
        let topo = &self.topo;
        let mut faces: Vec<u32> = seed.to_vec();
        let mut included = vec![false; topo.face_count()];
        for &f in seed {
            included[f as usize] = true;
        }
        let mut ring_start = 0;
        for _ in 0..rings {
            let ring_end = faces.len();
            for k in ring_start..ring_end {
                for &v in topo.face(faces[k] as usize) {
                    for g in topo.vertex_faces(v) {
                        if !std::mem::replace(&mut included[g as usize], true) {
                            faces.push(g);
                        }
                    }
                }
            }
            ring_start = ring_end;
        }
        // Close pinches: a vertex whose included faces are not one contiguous run of its
        // (counter-clockwise) fan gets its whole fan.
        let mut k = 0;
        while k < faces.len() {
            for &v in topo.face(faces[k] as usize) {
                let fan: Vec<bool> = topo.vertex_faces(v).map(|g| included[g as usize]).collect();
                let n = fan.len();
                // Runs of included faces: count starts of runs, cyclically for interior
                // vertices, linearly on the boundary.
                let cyclic = !topo.is_boundary_vertex(v);
                let starts = (0..n)
                    .filter(|&i| {
                        let previous_included = if i == 0 {
                            cyclic && fan[n - 1]
                        } else {
                            fan[i - 1]
                        };
                        fan[i] && !previous_included
                    })
                    .count();
                let runs = if cyclic && fan.iter().all(|&b| b) {
                    1
                } else {
                    starts
                };
                if runs > 1 {
                    for g in topo.vertex_faces(v) {
                        if !std::mem::replace(&mut included[g as usize], true) {
                            faces.push(g);
                        }
                    }
                }
            }
            k += 1;
        }
        let starts: Vec<(u32, usize)> = faces.iter().map(|&f| (f, 0)).collect();
        let (level, global) = self.sub_level(&starts);
        let local_positions = global.iter().map(|&v| positions[v as usize]).collect();
        (level, local_positions)
    }

    /// The faces `faces`, each given with the corner its vertex list starts at, as a level
    /// of their own (local faces in this order, local vertices numbered by first
    /// appearance) with their sharpness, vertex sharpness and holes; and, per local
    /// vertex, its index in this level. The faces must form a valid mesh on their own
    /// (no pinched vertex).
    pub fn sub_level(&self, faces: &[(u32, usize)]) -> (Level, Vec<u32>) {
        let topo = &self.topo;
        let mut remap = vec![u32::MAX; topo.vertex_count()];
        let mut global = Vec::new();
        let mut offsets = vec![0u32];
        let mut indices = Vec::new();
        for &(f, start) in faces {
            let face = topo.face(f as usize);
            let n = face.len();
            for i in 0..n {
                let v = face[(start + i) % n];
                if remap[v as usize] == u32::MAX {
                    remap[v as usize] = global.len() as u32;
                    global.push(v);
                }
                indices.push(remap[v as usize]);
            }
            offsets.push(indices.len() as u32);
        }
        let local = Topology::build("local patch", global.len(), offsets, indices)
            .expect("a neighbourhood without pinched vertices is a valid mesh");
        let edge_sharpness = (0..local.edge_count() as u32)
            .map(|e| {
                let [a, b] = local.edge_vertices(e);
                let ge = topo
                    .find_edge(global[a as usize], global[b as usize])
                    .expect("a local edge is a global edge");
                self.edge_sharpness[ge as usize]
            })
            .collect();
        let vertex_sharpness = global
            .iter()
            .map(|&v| self.vertex_sharpness[v as usize])
            .collect();
        let hole = faces.iter().map(|&(f, _)| self.hole[f as usize]).collect();
        (
            Level::new(local, edge_sharpness, vertex_sharpness, hole),
            global,
        )
    }

    pub fn new(
        topo: Topology,
        edge_sharpness: Vec<f32>,
        vertex_sharpness: Vec<f32>,
        hole: Vec<bool>,
    ) -> Level {
        // A vertex's rule counts its sharp edges: scatter the (few) sharp edges to their
        // ends instead of gathering every vertex's edge ring (the same count: a vertex
        // meets each incident edge once).
        let n = topo.vertex_count();
        let mut sharp_edges = vec![0u8; n];
        for (e, &s) in edge_sharpness.iter().enumerate() {
            if crease::is_sharp(s) {
                for v in topo.edge_vertices(e as u32) {
                    sharp_edges[v as usize] = sharp_edges[v as usize].saturating_add(1);
                }
            }
        }
        let rule_of =
            |(&vertex, &edges): (&f32, &u8)| crease::vertex_rule_by_count(vertex, edges as usize);
        let rule = if n >= PARALLEL_MIN {
            vertex_sharpness
                .par_iter()
                .zip(&sharp_edges)
                .map(rule_of)
                .collect()
        } else {
            vertex_sharpness
                .iter()
                .zip(&sharp_edges)
                .map(rule_of)
                .collect()
        };
        Level {
            topo,
            edge_sharpness,
            vertex_sharpness,
            hole,
            rule,
        }
    }

    /// Sharpness of the edges around `v`, in ring order.
    pub fn edge_sharpness_around(&self, v: u32) -> Vec<f32> {
        self.topo
            .vertex_edges(v)
            .iter()
            .map(|&e| self.edge_sharpness[e as usize])
            .collect()
    }

    /// [`Level::edge_sharpness_around`] without a heap allocation.
    pub fn ring_sharpness(&self, v: u32) -> RingSharpness {
        self.topo
            .vertex_edges(v)
            .iter()
            .map(|&e| self.edge_sharpness[e as usize])
            .collect()
    }

    /// The sharpness the child edge of parent edge `e` at its end `v` gets (Chaikin
    /// creasing looks at every edge around `v`).
    fn child_sharpness_at(&self, method: CreaseMethod, e: u32, v: u32) -> f32 {
        let s = self.edge_sharpness[e as usize];
        if !crease::is_semi_sharp(s) {
            return crease::decrement(s);
        }
        crease::child_edge_sharpness(method, s, &self.ring_sharpness(v))
    }

    /// Largest finite (semi-sharp) sharpness anywhere: levels needed until rules stop
    /// changing is its ceiling.
    pub fn max_semi_sharpness(&self) -> f32 {
        self.edge_sharpness
            .iter()
            .chain(&self.vertex_sharpness)
            .copied()
            .filter(|&s| crease::is_semi_sharp(s))
            .fold(0.0, f32::max)
    }

    /// True when the vertex has a limit surface: it touches at least one non-hole face.
    pub fn has_limit(&self, v: u32) -> bool {
        self.topo.vertex_faces(v).any(|f| !self.hole[f as usize])
    }

    pub fn all_quads(&self) -> bool {
        (0..self.topo.face_count()).all(|f| self.topo.face_size(f) == 4)
    }

    /// Child vertex index of edge `e`'s edge point.
    pub fn edge_child(&self, split: Split, e: u32) -> u32 {
        let base = self.topo.vertex_count()
            + match split {
                Split::Quads => self.topo.face_count(),
                Split::Triangles => 0,
            };
        (base + e as usize) as u32
    }

    /// Child vertex index of face `f`'s face point (quad splits).
    pub fn face_child(&self, f: usize) -> u32 {
        (self.topo.vertex_count() + f) as u32
    }

    /// The child faces of face `f`, as their vertex lists (see the module docs).
    pub fn child_faces(&self, split: Split, f: usize, out: &mut Vec<[u32; 4]>) {
        let verts = self.topo.face(f);
        let edges: Vec<u32> = self
            .topo
            .face_edges(f)
            .map(|e| self.edge_child(split, e))
            .collect();
        let n = verts.len();
        match split {
            Split::Quads => {
                let fp = self.face_child(f);
                for i in 0..n {
                    out.push([verts[i], edges[i], fp, edges[(i + n - 1) % n]]);
                }
            }
            Split::Triangles => {
                let (v, e) = (verts, &edges);
                out.push([v[0], e[0], e[2], u32::MAX]);
                out.push([e[0], v[1], e[1], u32::MAX]);
                out.push([e[2], e[1], v[2], u32::MAX]);
                out.push([e[1], e[2], e[0], u32::MAX]);
            }
        }
    }

    /// Refine uniformly once. Child topology comes from [`Topology::split`] (index
    /// arithmetic, no lookups); stencils are built block-parallel, the same for any number
    /// of threads. `_source` would name the mesh in topology errors, which the split of a
    /// valid level cannot produce.
    pub fn refine(
        &self,
        rules: &dyn Rules,
        method: CreaseMethod,
        _source: &str,
    ) -> Result<(Level, Stencils)> {
        let child = self.child_level(rules.split(), method);
        let stencils = Stencils::build(child.topo.vertex_count(), |i, mask| {
            self.child_mask(rules, method, i, mask)
        });
        Ok((child, stencils))
    }

    /// Refine uniformly once and carry `values` (a primvar of this level) along: the same
    /// level and values as [`Level::refine`] + [`Stencils::apply`], bit for bit, but each
    /// mask is applied as soon as it is built instead of being stored (as OpenSubdiv's
    /// `PrimvarRefiner::Interpolate` does), which saves the table's memory traffic.
    pub fn refine_values<T: Primvar>(
        &self,
        rules: &dyn Rules,
        method: CreaseMethod,
        values: &[T],
    ) -> (Level, Vec<T>) {
        self.refine_values_with(rules, method, values, |_| None)
    }

    /// [`Level::refine_values`] where `smooth(child)` may give the value of a child that
    /// follows the smooth rules without building its mask (a scheme's own sums, which must
    /// be the same bits as applying the mask); `None` builds the mask.
    pub fn refine_values_with<T, S>(
        &self,
        rules: &dyn Rules,
        method: CreaseMethod,
        values: &[T],
        smooth: S,
    ) -> (Level, Vec<T>)
    where
        T: Primvar,
        S: Fn(SmoothChild) -> Option<T> + Sync,
    {
        let child = self.child_level(rules.split(), method);
        let count = child.topo.vertex_count();
        let nv = self.topo.vertex_count();
        let face_points = match rules.split() {
            Split::Quads => self.topo.face_count(),
            Split::Triangles => 0,
        };
        // Which children follow the smooth rules: as `child_mask` dispatches.
        let smooth_child = |i: usize| {
            if i < nv {
                let v = i as u32;
                (!self.topo.vertex_ring(v).is_empty()
                    && matches!(self.rule[i], Rule::Smooth | Rule::Dart))
                .then_some(SmoothChild::Vertex(v))
            } else if i < nv + face_points {
                Some(SmoothChild::Face(i - nv))
            } else {
                let e = (i - nv - face_points) as u32;
                (!crease::is_sharp(self.edge_sharpness[e as usize])).then_some(SmoothChild::Edge(e))
            }
        };
        let value = |mask: &mut Mask, i: usize| {
            if let Some(v) = smooth_child(i).and_then(&smooth) {
                return v;
            }
            mask.clear();
            self.child_mask(rules, method, i, mask);
            apply_mask(mask, values)
        };
        let new_mask = || Mask::with_capacity(64);
        let out = if count >= PARALLEL_MIN {
            (0..count)
                .into_par_iter()
                .map_init(new_mask, value)
                .collect()
        } else {
            let mut mask = new_mask();
            (0..count).map(|i| value(&mut mask, i)).collect()
        };
        (child, out)
    }

    /// The child level of a uniform refinement: split topology, decayed sharpness, holes
    /// and the child rules.
    fn child_level(&self, split: Split, method: CreaseMethod) -> Level {
        let face_split = match split {
            Split::Quads => FaceSplit::Quads,
            Split::Triangles => FaceSplit::Triangles,
        };
        let topo = &self.topo;
        let (nf, ne) = (topo.face_count(), topo.edge_count());
        let child_topo = topo.split(face_split);
        let child_vertex_count = child_topo.vertex_count();

        // Child faces follow their parent face (quad split: one per parent half-edge).
        let hole: Vec<bool> = if !self.hole.iter().any(|&h| h) {
            let child_faces = match split {
                Split::Quads => topo.half_edge_count(),
                Split::Triangles => 4 * nf,
            };
            vec![false; child_faces]
        } else {
            match split {
                Split::Quads => (0..nf)
                    .flat_map(|f| std::iter::repeat_n(self.hole[f], topo.face_size(f)))
                    .collect(),
                Split::Triangles => (0..4 * nf).map(|c| self.hole[c / 4]).collect(),
            }
        };

        // Both halves of a sharp parent edge inherit its (decayed) sharpness.
        let mut edge_sharpness = vec![0.0f32; child_topo.edge_count()];
        for e in 0..ne as u32 {
            if !crease::is_sharp(self.edge_sharpness[e as usize]) {
                continue;
            }
            let h = topo.edge_half_edges(e)[0];
            let halves = topo.split_half_edges(face_split, h);
            // `edge_vertices` is oriented as the edge's first half-edge.
            for (half, end) in halves.into_iter().zip(topo.edge_vertices(e)) {
                let ce = child_topo.half_edge(half).edge;
                edge_sharpness[ce as usize] = self.child_sharpness_at(method, e, end);
            }
        }
        let mut vertex_sharpness = vec![0.0f32; child_vertex_count];
        for (child, &parent) in vertex_sharpness.iter_mut().zip(&self.vertex_sharpness) {
            *child = crease::decrement(parent);
        }
        Level::new(child_topo, edge_sharpness, vertex_sharpness, hole)
    }

    /// The mask of child vertex `i` over this level's vertices (child order: vertex
    /// points, face points, edge points).
    fn child_mask(&self, rules: &dyn Rules, method: CreaseMethod, i: usize, mask: &mut Mask) {
        let nv = self.topo.vertex_count();
        let face_points = match rules.split() {
            Split::Quads => self.topo.face_count(),
            Split::Triangles => 0,
        };
        if i < nv {
            self.vertex_point(rules, method, i as u32, mask);
        } else if i < nv + face_points {
            rules.face_point(self, i - nv, mask);
        } else {
            self.edge_point(rules, method, (i - nv - face_points) as u32, mask);
        }
    }

    /// The mask of edge `e`'s edge point: smooth, crease midpoint, or (a semi-sharp crease
    /// decaying to smooth this level) their blend by the parent sharpness.
    fn edge_point(&self, rules: &dyn Rules, method: CreaseMethod, e: u32, mask: &mut Mask) {
        let s = self.edge_sharpness[e as usize];
        if !crease::is_sharp(s) {
            rules.smooth_edge_point(self, e, mask);
            return;
        }
        let [a, b] = self.topo.edge_vertices(e);
        let crease_mask = [(a, 0.5), (b, 0.5)];
        let child_is_crease = crease::is_sharp(self.child_sharpness_at(method, e, a))
            && crease::is_sharp(self.child_sharpness_at(method, e, b));
        if child_is_crease {
            mask.extend_from_slice(&crease_mask);
        } else {
            let mut smooth = Mask::new();
            rules.smooth_edge_point(self, e, &mut smooth);
            mask.extend(blend(&crease_mask, &smooth, s as f64));
        }
    }

    /// The mask of the child of vertex `v` (OpenSubdiv `ComputeVertexVertexMask`).
    fn vertex_point(&self, rules: &dyn Rules, method: CreaseMethod, v: u32, mask: &mut Mask) {
        if self.topo.vertex_ring(v).is_empty() {
            mask.push((v, 1.0));
            return;
        }
        let parent_rule = self.rule[v as usize];
        if matches!(parent_rule, Rule::Smooth | Rule::Dart) {
            rules.smooth_vertex_point(self, v, mask);
            return;
        }
        let rule_mask = |rule: Rule, edges: &[f32], out: &mut Mask| match rule {
            Rule::Smooth | Rule::Dart => rules.smooth_vertex_point(self, v, out),
            Rule::Crease => rules.crease_vertex_point(self, v, crease::crease_pair(edges), out),
            Rule::Corner => out.push((v, 1.0)),
        };
        let parent_edges = self.ring_sharpness(v);
        rule_mask(parent_rule, &parent_edges, mask);
        let child_edges: RingSharpness = parent_edges
            .iter()
            .map(|&s| crease::child_edge_sharpness(method, s, &parent_edges))
            .collect();
        let child_vertex = crease::decrement(self.vertex_sharpness[v as usize]);
        let child_rule = crease::vertex_rule(child_vertex, &child_edges);
        if child_rule == parent_rule {
            return;
        }
        let mut child_mask = Mask::new();
        rule_mask(child_rule, &child_edges, &mut child_mask);
        let w = crease::fractional_weight(
            method,
            self.vertex_sharpness[v as usize],
            child_vertex,
            &parent_edges,
            &child_edges,
        );
        let blended = blend(mask, &child_mask, w);
        *mask = blended;
    }
}
