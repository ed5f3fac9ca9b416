//! Catmull-Clark (1978) rules, with the sharp extensions of DeRose, Kass and Truong
//! (1998), limit masks from the eigenstructure (Halstead, Kass, DeRose 1993) and crease
//! cross-tangents of Biermann, Levin and Zorin (2000).

use std::f64::consts::PI;

use super::level::Level;
use super::rules::{ring_opposite_vertices, ring_vertices, Rules, Split};
use super::stencil::Mask;

pub struct CatmullClark;

/// Smooth limit tangent weights of valence n: of ring edge end i and of the vertex
/// diagonally across face i, in tangent k. They depend on the valence only, so they are
/// tabulated for the usual valences (their cosines dominated the limit-point pass).
struct TangentWeights {
    edge: [Vec<f64>; 2],
    diagonal: [Vec<f64>; 2],
}

impl TangentWeights {
    fn new(n: usize) -> Self {
        let mut weights = TangentWeights {
            edge: [Vec::new(), Vec::new()],
            diagonal: [Vec::new(), Vec::new()],
        };
        let theta = 2.0 * PI / n as f64;
        // λ: the subdominant eigenvalue of the Catmull-Clark subdivision matrix.
        let lambda = 5.0 / 16.0
            + (theta.cos() + (theta / 2.0).cos() * (2.0 * (9.0 + theta.cos())).sqrt()) / 16.0;
        let face_scale = 1.0 / (4.0 * lambda - 1.0);
        for k in 0..2 {
            // The second tangent is the first rotated one ring step counter-clockwise.
            for i in 0..n {
                let a = (i as f64 - k as f64) * theta;
                weights.edge[k].push(4.0 * a.cos());
                weights.diagonal[k].push(face_scale * (a.cos() + (a + theta).cos()));
            }
        }
        weights
    }
}

/// [`TangentWeights`] of valences 0..=32 (valence 2 has its own rule).
static TANGENT_WEIGHTS: std::sync::LazyLock<Vec<TangentWeights>> =
    std::sync::LazyLock::new(|| (0..=32).map(TangentWeights::new).collect());

impl Rules for CatmullClark {
    fn split(&self) -> Split {
        Split::Quads
    }

    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let t = &level.topo;
        let [a, b] = t.edge_vertices(e);
        let faces: smallvec::SmallVec<[u32; 2]> = t.edge_faces(e).collect();
        if faces.len() < 2 {
            // Only on the artificial rim of a local sub-mesh, where results are discarded.
            mask.extend([(a, 0.5), (b, 0.5)]);
            return;
        }
        // (a + b + F0 + F1) / 4 with F the face points.
        mask.extend([(a, 0.25), (b, 0.25)]);
        for f in faces {
            let face = t.face(f as usize);
            let w = 0.25 / face.len() as f64;
            mask.extend(face.iter().map(|&v| (v, w)));
        }
    }

    fn smooth_vertex_point(&self, level: &Level, v: u32, mask: &mut Mask) {
        let t = &level.topo;
        let n = t.vertex_ring(v).len();
        if n < 2 || t.is_boundary_vertex(v) {
            mask.push((v, 1.0));
            return;
        }
        // ((n−2) V + Σe/n + ΣF/n) / n with e the edge ends and F the face points.
        let nf = n as f64;
        mask.push((v, (nf - 2.0) / nf));
        let w = 1.0 / (nf * nf);
        mask.extend(ring_vertices(level, v).into_iter().map(|e| (e, w)));
        for f in t.vertex_faces(v) {
            let face = t.face(f as usize);
            let wf = w / face.len() as f64;
            mask.extend(face.iter().map(|&u| (u, wf)));
        }
    }

    fn smooth_limit(&self, level: &Level, v: u32, mask: &mut Mask) {
        let (edges, diagonals) = (ring_vertices(level, v), ring_opposite_vertices(level, v));
        limit_mask(level, v, &edges, &diagonals, mask);
    }

    fn smooth_tangents(&self, level: &Level, v: u32, t1: &mut Mask, t2: &mut Mask) {
        let (edges, diagonals) = (ring_vertices(level, v), ring_opposite_vertices(level, v));
        tangent_masks(level, v, &edges, &diagonals, t1, t2);
    }

    fn smooth_limit_frame(
        &self,
        level: &Level,
        v: u32,
        mask: &mut Mask,
        t1: &mut Mask,
        t2: &mut Mask,
    ) {
        let (edges, diagonals) = (ring_vertices(level, v), ring_opposite_vertices(level, v));
        limit_mask(level, v, &edges, &diagonals, mask);
        tangent_masks(level, v, &edges, &diagonals, t1, t2);
    }

    fn crease_cross_tangent(&self, level: &Level, v: u32, lead: usize, trail: usize, t: &mut Mask) {
        let edges = ring_vertices(level, v);
        let diagonals = ring_opposite_vertices(level, v);
        let n_edges = edges.len();
        let n_faces = diagonals.len();
        // Faces of the span: lead, lead+1, …, trail−1 (face i lies between edges i, i+1).
        let span = (trail + n_edges - lead) % n_edges;
        let edge = |i: usize| edges[(lead + i) % n_edges];
        let face = |i: usize| diagonals[(lead + i) % n_edges.max(n_faces)];
        if span == 1 {
            // A single face: the mean of the two crease edges.
            t.extend([(v, -2.0), (edge(0), 1.0), (edge(1), 1.0)]);
            return;
        }
        let k = span as f64;
        let theta = PI / k;
        let (c, s) = (theta.cos(), theta.sin());
        let r = (c + 1.0) / s;
        let denom = 1.0 / (k * (3.0 + c));
        t.push((v, 4.0 * r * (c - 1.0) * denom));
        t.push((edge(0), -r * (1.0 + 2.0 * c) * denom));
        t.push((edge(span), -r * (1.0 + 2.0 * c) * denom));
        for i in 1..span {
            t.push((edge(i), 4.0 * (i as f64 * theta).sin() * denom));
        }
        for i in 0..span {
            let w = (i as f64 * theta).sin() + ((i + 1) as f64 * theta).sin();
            t.push((face(i), w * denom));
        }
    }

    fn limit_needs_quads(&self) -> bool {
        true
    }
}

/// The limit mask of a smooth vertex from its ring (edge ends and quad diagonals).
fn limit_mask(level: &Level, v: u32, edges: &[u32], diagonals: &[u32], mask: &mut Mask) {
    let n = level.topo.vertex_ring(v).len();
    if n == 2 || level.topo.is_boundary_vertex(v) {
        mask.push((v, 1.0));
        return;
    }
    // (n² V + 4 Σe + Σd) / (n (n + 5)), d the vertices diagonally across each quad.
    let nf = n as f64;
    let d = 1.0 / (nf * (nf + 5.0));
    mask.push((v, nf / (nf + 5.0)));
    mask.extend(edges.iter().map(|&e| (e, 4.0 * d)));
    mask.extend(diagonals.iter().map(|&o| (o, d)));
}

/// The two limit tangent masks of a smooth vertex from its ring.
fn tangent_masks(
    level: &Level,
    v: u32,
    edges: &[u32],
    diagonals: &[u32],
    t1: &mut Mask,
    t2: &mut Mask,
) {
    let n = level.topo.vertex_ring(v).len();
    if n == 2 {
        t1.extend([(edges[0], 1.0), (v, -1.0)]);
        t2.extend([(edges[1], 1.0), (v, -1.0)]);
        return;
    }
    let computed;
    let weights = match TANGENT_WEIGHTS.get(n) {
        Some(w) => w,
        None => {
            computed = TangentWeights::new(n);
            &computed
        }
    };
    for (k, mask) in [(0usize, &mut *t1), (1usize, &mut *t2)] {
        for i in 0..n {
            mask.push((edges[i], weights.edge[k][i]));
            mask.push((diagonals[i], weights.diagonal[k][i]));
        }
    }
}
