//! Catmull-Clark (1978) rules, with the sharp extensions of DeRose, Kass and Truong
//! (1998), limit masks from the eigenstructure (Halstead, Kass, DeRose 1993) and crease
//! cross-tangents of Biermann, Levin and Zorin (2000).

use std::borrow::Cow;
use std::f64::consts::PI;

use glam::DVec3;

use crate::mesh::INVALID;

use super::level::{Level, SmoothChild};
use super::rules::{ring_opposite_vertices, ring_vertices, Rules, Split};
use super::sector;
use super::stencil::{Mask, MaskSink, Primvar, WeightedSum};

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

/// Valences below this take [`CatmullClark::smooth_limit_frame_at`]'s direct sums.
const MAX_DIRECT_VALENCE: usize = 32;

/// [`TangentWeights`] of valences 0..=32 (valence 2 has its own rule).
static TANGENT_WEIGHTS: std::sync::LazyLock<Vec<TangentWeights>> =
    std::sync::LazyLock::new(|| (0..=32).map(TangentWeights::new).collect());

impl Rules for CatmullClark {
    fn split(&self) -> Split {
        Split::Quads
    }

    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        edge_point_terms(level, e, mask);
    }

    fn smooth_vertex_point(&self, level: &Level, v: u32, mask: &mut Mask) {
        vertex_point_terms(level, v, mask);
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

    fn smooth_limit_frame_at(
        &self,
        level: &Level,
        v: u32,
        positions: &[DVec3],
    ) -> Option<[DVec3; 3]> {
        let t = &level.topo;
        let ring = t.vertex_ring(v);
        let n = ring.len();
        if !t.is_all_quads() || t.is_boundary_vertex(v) || !(3..MAX_DIRECT_VALENCE).contains(&n) {
            return None;
        }
        // The ring's edge ends and diagonals straight from the quads' corners (as
        // `ring_vertices` and `ring_opposite_vertices` find them), then the sums of
        // `limit_mask` and `tangent_masks` in their order, so the results are the same bits.
        let indices = t.face_indices();
        let corner =
            |h: u32, k: u32| positions[indices[((h & !3) | ((h + k) & 3)) as usize] as usize];
        let (edge, diagonal) = (|h| corner(h, 1), |h| corner(h, 2));
        let nf = n as f64;
        let d = 1.0 / (nf * (nf + 5.0));
        let weights = &TANGENT_WEIGHTS[n];
        let (edge_weights, diagonal_weights) = (&weights.edge, &weights.diagonal);
        // One walk for the position's edge terms and both tangents (each sum keeps its own
        // order), a second for the position's diagonal terms.
        let mut position = DVec3::ZERO + nf / (nf + 5.0) * positions[v as usize];
        let mut tangents = [DVec3::ZERO; 2];
        for (i, &h) in ring.iter().enumerate() {
            let (e, o) = (edge(h), diagonal(h));
            position += 4.0 * d * e;
            for (k, sum) in tangents.iter_mut().enumerate() {
                *sum += edge_weights[k][i] * e;
                *sum += diagonal_weights[k][i] * o;
            }
        }
        for &h in ring {
            position += d * diagonal(h);
        }
        Some([position, tangents[0], tangents[1]])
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
        let w = sector_cross_tangent(span);
        t.push((v, w[0]));
        t.extend((0..=span).map(|i| (edge(i), w[1 + i])));
        t.extend((0..span).map(|i| (face(i), w[span + 2 + i])));
    }

    fn limit_needs_quads(&self) -> bool {
        true
    }
}

impl CatmullClark {
    /// The value of a child vertex that follows the smooth rules, summed as its mask's
    /// terms arrive ([`WeightedSum`]: the same bits as applying the mask).
    pub fn smooth_child_value<T: Primvar>(
        &self,
        level: &Level,
        child: SmoothChild,
        values: &[T],
    ) -> T {
        let mut sum = WeightedSum::new(values);
        match child {
            SmoothChild::Vertex(v) => vertex_point_terms(level, v, &mut sum),
            SmoothChild::Face(f) => face_point_terms(level, f, &mut sum),
            SmoothChild::Edge(e) => edge_point_terms(level, e, &mut sum),
        }
        sum.sum
    }
}

/// The face point: the centroid (as [`Rules::face_point`]).
fn face_point_terms(level: &Level, f: usize, out: &mut impl MaskSink) {
    let face = level.topo.face(f);
    let w = 1.0 / face.len() as f64;
    for &v in face {
        out.add(v, w);
    }
}

/// The smooth edge point.
fn edge_point_terms(level: &Level, e: u32, out: &mut impl MaskSink) {
    let t = &level.topo;
    let [a, b] = t.edge_vertices(e);
    let [h0, h1] = t.edge_half_edges(e);
    if h1 == INVALID {
        // Only on the artificial rim of a local sub-mesh, where results are discarded.
        out.add(a, 0.5);
        out.add(b, 0.5);
        return;
    }
    // (a + b + F0 + F1) / 4 with F the face points.
    out.add(a, 0.25);
    out.add(b, 0.25);
    for h in [h0, h1] {
        let face = t.face(t.half_edge_face(h) as usize);
        let w = 0.25 / face.len() as f64;
        for &v in face {
            out.add(v, w);
        }
    }
}

/// The child of a smooth (or dart) vertex.
fn vertex_point_terms(level: &Level, v: u32, out: &mut impl MaskSink) {
    let t = &level.topo;
    let ring = t.vertex_ring(v);
    let n = ring.len();
    if n < 2 || t.is_boundary_vertex(v) {
        out.add(v, 1.0);
        return;
    }
    // ((n−2) V + Σe/n + ΣF/n) / n with e the edge ends and F the face points.
    let nf = n as f64;
    out.add(v, (nf - 2.0) / nf);
    let w = 1.0 / (nf * nf);
    // Inside, ring edge i ends where outgoing half-edge i ends (`ring_vertices`).
    for &h in ring {
        out.add(t.dest(h), w);
    }
    for &h in ring {
        let face = t.face(t.half_edge_face(h) as usize);
        let wf = w / face.len() as f64;
        for &u in face {
            out.add(u, wf);
        }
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

/// The cross-tangent mask of a Catmull-Clark crease sector of `k` quads, over the
/// sector's one ring ordered (vertex, edge ends e₀…e_k, face diagonals d₀…d_{k−1}), e₀
/// and e_k on the crease: the eigenvector of the sector's own subdivision matrix (see
/// [`sector`]). Biermann, Levin and Zorin's closed-form mask (OpenSubdiv's `Sdc` crease
/// tangent), the starting vector, is the eigenvector only of their modified rules: under
/// the standard rules it is exact for k = 2 but off by up to half a degree for k = 3, 4
/// (measured against OpenSubdiv Bfr, tests/tess_subdiv_osd.rs).
fn sector_cross_tangent(k: usize) -> Cow<'static, [f64]> {
    static MASKS: sector::Cache = sector::Cache::new();
    MASKS.get(k, || {
        sector::cross_tangent(&sector_subdivision_matrix(k), &biermann_cross_tangent(k))
    })
}

/// The subdivision matrix of a crease sector of `k` quads, in [`sector_cross_tangent`]'s
/// order: crease vertex ¾–⅛–⅛, crease edges halved, smooth edge and face points.
fn sector_subdivision_matrix(k: usize) -> sector::Matrix {
    let edge = |i: usize| 1 + i;
    let diagonal = |i: usize| k + 2 + i;
    let mirror = (0..2 * k + 2)
        .map(|j| match j {
            0 => 0,
            j if j <= k + 1 => k + 2 - j,
            j => 3 * k + 3 - j,
        })
        .collect();
    let mut s = sector::Matrix::new(2 * k + 2, edge(k), mirror);
    // Face points F_i = (v + e_i + d_i + e_{i+1}) / 4.
    let face_point = |i: usize| {
        [
            (0, 0.25),
            (edge(i), 0.25),
            (diagonal(i), 0.25),
            (edge(i + 1), 0.25),
        ]
    };
    for i in 0..k {
        for (col, w) in face_point(i) {
            s.add(diagonal(i), col, w);
        }
    }
    // Smooth edge points (v + e_i + F_{i−1} + F_i) / 4.
    for i in 1..k {
        s.add(edge(i), 0, 0.25);
        s.add(edge(i), edge(i), 0.25);
        for (col, w) in face_point(i - 1).into_iter().chain(face_point(i)) {
            s.add(edge(i), col, 0.25 * w);
        }
    }
    s
}

/// Biermann, Levin and Zorin's cross-tangent mask for a crease sector of `k` quads.
fn biermann_cross_tangent(k: usize) -> Vec<f64> {
    let mut w = vec![0.0; 2 * k + 2];
    if k == 1 {
        // A single face: the mean of the two crease edges.
        w[0] = -2.0;
        w[1] = 1.0;
        w[2] = 1.0;
        return w;
    }
    let kf = k as f64;
    let theta = PI / kf;
    let (c, s) = (theta.cos(), theta.sin());
    let r = (c + 1.0) / s;
    let denom = 1.0 / (kf * (3.0 + c));
    w[0] = 4.0 * r * (c - 1.0) * denom;
    w[1] = -r * (1.0 + 2.0 * c) * denom;
    w[1 + k] = -r * (1.0 + 2.0 * c) * denom;
    for i in 1..k {
        w[1 + i] = 4.0 * (i as f64 * theta).sin() * denom;
    }
    for i in 0..k {
        w[k + 2 + i] = ((i as f64 * theta).sin() + ((i + 1) as f64 * theta).sin()) * denom;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::stencil::apply_mask;

    /// The maskless sums are the masks applied, bit for bit, at every vertex and every
    /// child of a few levels (boundaries, holes, n-gons, creases, high valence).
    #[test]
    fn direct_sums_equal_the_masks() {
        use crate::subdiv::{Options, Scheme, SubdivSurface};
        let bits = |p: DVec3| p.to_array().map(f64::to_bits);
        let mut frames = 0;
        for name in [
            "cube.obj",
            "cube_crease_semi.obj",
            "cube_hole.obj",
            "high_valence.obj",
            "mixed_polygons.obj",
            "torus_quads.obj",
        ] {
            let path = format!("{}/scenes/cages/{name}", env!("CARGO_MANIFEST_DIR"));
            let (cage, tags) = crate::mesh::Cage::from_obj(path).unwrap();
            let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::CatmullClark)).unwrap();
            for l in 0..3 {
                let (level, positions) = s.refine(l);
                let t = &level.topo;
                let mut masks = [Mask::new(), Mask::new(), Mask::new()];
                for v in 0..t.vertex_count() as u32 {
                    let Some(direct) = CatmullClark.smooth_limit_frame_at(&level, v, &positions)
                    else {
                        continue;
                    };
                    masks.iter_mut().for_each(Vec::clear);
                    let [m, t1, t2] = &mut masks;
                    CatmullClark.smooth_limit_frame(&level, v, m, t1, t2);
                    for (k, mask) in masks.iter().enumerate() {
                        let applied = apply_mask(mask, &positions);
                        assert_eq!(bits(direct[k]), bits(applied), "{name} {l}: {v}, {k}");
                    }
                    frames += 1;
                }
                let mut mask = Mask::new();
                let children = (0..t.vertex_count() as u32)
                    .filter(|&v| !t.vertex_ring(v).is_empty())
                    .map(SmoothChild::Vertex)
                    .chain((0..t.face_count()).map(SmoothChild::Face))
                    .chain((0..t.edge_count() as u32).map(SmoothChild::Edge));
                for child in children {
                    mask.clear();
                    match child {
                        SmoothChild::Vertex(v) => {
                            CatmullClark.smooth_vertex_point(&level, v, &mut mask)
                        }
                        SmoothChild::Face(f) => CatmullClark.face_point(&level, f, &mut mask),
                        SmoothChild::Edge(e) => {
                            CatmullClark.smooth_edge_point(&level, e, &mut mask)
                        }
                    }
                    let direct = CatmullClark.smooth_child_value(&level, child, &positions);
                    let applied = apply_mask(&mask, &positions);
                    assert_eq!(bits(direct), bits(applied), "{name} {l}: {child:?}");
                }
            }
        }
        assert!(frames > 1000, "{frames} direct limit frames");
    }

    #[test]
    fn sector_masks_are_left_eigenvectors() {
        for k in 1..=12 {
            let s = sector_subdivision_matrix(k);
            let l = sector_cross_tangent(k);
            let (lambda, residual) = s.rayleigh(&l);
            assert!(residual < 1e-12, "k = {k}: residual {residual}");
            assert!(lambda > 0.0 && lambda < 1.0, "k = {k}: λ = {lambda}");
        }
    }

    #[test]
    fn regular_sector_mask_is_the_b_spline_cross_tangent() {
        // Two quads: the regular boundary, where Biermann's mask is exact and λ = ½.
        let l = sector_cross_tangent(2);
        let b = biermann_cross_tangent(2);
        for (a, e) in l.iter().zip(&b) {
            assert!((a - e).abs() < 1e-12, "{l:?} vs {b:?}");
        }
        let (lambda, _) = sector_subdivision_matrix(2).rayleigh(&l);
        assert!((lambda - 0.5).abs() < 1e-12);
    }

    #[test]
    fn irregular_sector_masks_differ_from_biermann() {
        // Why the eigenvector is computed: under the standard rules Biermann's mask is not
        // an eigenvector for k = 3.
        let (_, residual) = sector_subdivision_matrix(3).rayleigh(&biermann_cross_tangent(3));
        assert!(residual > 1e-4, "residual {residual}");
    }
}
