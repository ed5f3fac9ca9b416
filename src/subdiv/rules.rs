//! The seam between a scheme's rules and the topology walk: a scheme is a set of pure
//! functions from a vertex/edge/face neighbourhood of one level to mask weights
//! (OpenSubdiv's `Sdc::Scheme`). Refinement (`level.rs`) and limit evaluation
//! (`limit.rs`) call these; they never look at positions.

use glam::DVec3;
use smallvec::SmallVec;

use super::level::Level;
use super::stencil::Mask;

/// Vertices around one vertex, on the stack for the usual valences (masks are built per
/// vertex of every level: a heap allocation each dominated refinement).
pub type RingVertices = SmallVec<[u32; 16]>;

/// How a scheme splits faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    /// Every n-gon becomes n quads around a face point (Catmull-Clark, bilinear).
    Quads,
    /// Every triangle becomes 4 triangles (Loop, butterfly).
    Triangles,
}

/// The rules of one primal scheme. Sharp rules common to the schemes with creases
/// (crease vertex ¾–⅛–⅛, crease limit ⅔–⅙–⅙, corner = identity) are defaults.
pub trait Rules: Sync {
    fn split(&self) -> Split;

    /// The face point (quad splits only): the centroid.
    fn face_point(&self, level: &Level, f: usize, mask: &mut Mask) {
        let face = level.topo.face(f);
        let w = 1.0 / face.len() as f64;
        mask.extend(face.iter().map(|&v| (v, w)));
    }

    /// The edge point of a smooth edge.
    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask);

    /// The child of a smooth (or dart) vertex.
    fn smooth_vertex_point(&self, level: &Level, v: u32, mask: &mut Mask);

    /// The child of a crease vertex whose sharp edges are ring edges `pair`.
    fn crease_vertex_point(&self, level: &Level, v: u32, pair: [usize; 2], mask: &mut Mask) {
        let [a, b] = ring_ends(level, v, pair);
        mask.extend([(v, 0.75), (a, 0.125), (b, 0.125)]);
    }

    /// Limit position of a smooth or dart vertex (rules stationary around it).
    fn smooth_limit(&self, level: &Level, v: u32, mask: &mut Mask);

    /// Limit position of a crease vertex: the cubic B-spline crease curve's point.
    fn crease_limit(&self, level: &Level, v: u32, pair: [usize; 2], mask: &mut Mask) {
        let [a, b] = ring_ends(level, v, pair);
        mask.extend([(v, 2.0 / 3.0), (a, 1.0 / 6.0), (b, 1.0 / 6.0)]);
    }

    /// Two limit tangents of a smooth vertex; `t1 × t2` points to the winding side.
    fn smooth_tangents(&self, level: &Level, v: u32, t1: &mut Mask, t2: &mut Mask);

    /// [`Rules::smooth_limit`] and [`Rules::smooth_tangents`] at once (schemes may share
    /// the neighbourhood walk; the masks are the same).
    fn smooth_limit_frame(
        &self,
        level: &Level,
        v: u32,
        mask: &mut Mask,
        t1: &mut Mask,
        t2: &mut Mask,
    ) {
        self.smooth_limit(level, v, mask);
        self.smooth_tangents(level, v, t1, t2);
    }

    /// The masks of [`Rules::smooth_limit_frame`] applied to `positions` (limit position,
    /// tangents), bit for bit, where the scheme evaluates them without building the masks
    /// (the limit pass of a uniform level visits every vertex); `None` to use the masks.
    fn smooth_limit_frame_at(
        &self,
        _level: &Level,
        _v: u32,
        _positions: &[DVec3],
    ) -> Option<[DVec3; 3]> {
        None
    }

    /// The limit tangent across the surface spanned counter-clockwise from ring edge
    /// `lead` to ring edge `trail` (both sharp), pointing away from the crease into that
    /// span. With `t_along = e_lead − e_trail`, `t_along × t_across` points to the winding side.
    fn crease_cross_tangent(&self, level: &Level, v: u32, lead: usize, trail: usize, t: &mut Mask);

    /// True if limit masks need every incident face to be a quad (Catmull-Clark).
    fn limit_needs_quads(&self) -> bool {
        false
    }

    /// Interpolating schemes whose vertices never move have no tangent masks; their
    /// normal is the mean of the incident face normals.
    fn is_interpolating(&self) -> bool {
        false
    }
}

/// The far ends of two ring edges of `v`.
pub fn ring_ends(level: &Level, v: u32, pair: [usize; 2]) -> [u32; 2] {
    let edges = level.topo.vertex_edges(v);
    pair.map(|i| level.topo.other_vertex(edges[i], v))
}

/// The far end of every ring edge of `v`, counter-clockwise.
pub fn ring_vertices(level: &Level, v: u32) -> RingVertices {
    let t = &level.topo;
    if !t.is_boundary_vertex(v) {
        // Inside, ring edge i is the edge of outgoing half-edge i: its far end is where
        // that half-edge ends (read from the face arrays, not the edge records).
        return t.vertex_ring(v).iter().map(|&h| t.dest(h)).collect();
    }
    t.vertex_edges(v)
        .iter()
        .map(|&e| t.other_vertex(e, v))
        .collect()
}

/// For each face around `v` (counter-clockwise), the vertex diagonally across from `v`
/// (the face must be a quad).
pub fn ring_opposite_vertices(level: &Level, v: u32) -> RingVertices {
    let t = &level.topo;
    let indices = t.face_indices();
    // Corner i + 2 of the face, straight from the face arrays (half-edges are parallel
    // to them).
    t.vertex_ring(v)
        .iter()
        .map(|&h| indices[t.next(t.next(h)) as usize])
        .collect()
}
