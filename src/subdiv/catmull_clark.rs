//! Catmull-Clark (1978) rules, with the sharp extensions of DeRose, Kass and Truong
//! (1998), limit masks from the eigenstructure (Halstead, Kass, DeRose 1993) and crease
//! cross-tangents of Biermann, Levin and Zorin (2000).

use std::f64::consts::PI;
use std::sync::OnceLock;

use super::level::Level;
use super::rules::{ring_opposite_vertices, ring_vertices, Rules, Split};
use super::stencil::Mask;

pub struct CatmullClark;

impl Rules for CatmullClark {
    fn split(&self) -> Split {
        Split::Quads
    }

    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let t = &level.topo;
        let [a, b] = t.edge_vertices(e);
        let faces: Vec<u32> = t.edge_faces(e).collect();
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
        let n = level.topo.vertex_ring(v).len();
        if n == 2 || level.topo.is_boundary_vertex(v) {
            mask.push((v, 1.0));
            return;
        }
        // (n² V + 4 Σe + Σd) / (n (n + 5)), d the vertices diagonally across each quad.
        let nf = n as f64;
        let d = 1.0 / (nf * (nf + 5.0));
        mask.push((v, nf / (nf + 5.0)));
        mask.extend(ring_vertices(level, v).into_iter().map(|e| (e, 4.0 * d)));
        mask.extend(ring_opposite_vertices(level, v).into_iter().map(|o| (o, d)));
    }

    fn smooth_tangents(&self, level: &Level, v: u32, t1: &mut Mask, t2: &mut Mask) {
        let n = level.topo.vertex_ring(v).len();
        let edges = ring_vertices(level, v);
        let diagonals = ring_opposite_vertices(level, v);
        if n == 2 {
            t1.extend([(edges[0], 1.0), (v, -1.0)]);
            t2.extend([(edges[1], 1.0), (v, -1.0)]);
            return;
        }
        let theta = 2.0 * PI / n as f64;
        // λ: the subdominant eigenvalue of the Catmull-Clark subdivision matrix.
        let lambda = 5.0 / 16.0
            + (theta.cos() + (theta / 2.0).cos() * (2.0 * (9.0 + theta.cos())).sqrt()) / 16.0;
        let face_scale = 1.0 / (4.0 * lambda - 1.0);
        for (k, mask) in [(0usize, &mut *t1), (1usize, &mut *t2)] {
            // The second tangent is the first rotated one ring step counter-clockwise.
            for i in 0..n {
                let a = (i as f64 - k as f64) * theta;
                mask.push((edges[i], 4.0 * a.cos()));
                mask.push((diagonals[i], face_scale * (a.cos() + (a + theta).cos())));
            }
        }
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

/// Largest sector whose cross-tangent mask is cached; wider sectors compute it per call.
const CACHED_SECTORS: usize = 32;

/// The cross-tangent mask of a crease sector of `k` quads, over the sector's one ring
/// ordered (vertex, edge ends e₀…e_k, face diagonals d₀…d_{k−1}), e₀ and e_k on the
/// crease. It is the left eigenvector of the sector's subdivision matrix under the rules
/// limn (and OpenSubdiv) refine with — crease vertex ¾–⅛–⅛, crease edges halved, smooth
/// Catmull-Clark edge and face points — for its largest eigenvalue below 1 that is
/// symmetric under the sector's reflection (the along-crease tangent is the
/// antisymmetric one, λ = ½). Biermann, Levin and Zorin's closed-form mask (OpenSubdiv's
/// `Sdc` crease tangent), used as the starting vector, is the eigenvector only of their
/// modified rules: under the standard rules it is exact for k = 2 but off by up to half a
/// degree for k = 3, 4 (measured against OpenSubdiv Bfr, tests/tess_subdiv_osd.rs).
fn sector_cross_tangent(k: usize) -> std::borrow::Cow<'static, [f64]> {
    static MASKS: [OnceLock<Vec<f64>>; CACHED_SECTORS + 1] =
        [const { OnceLock::new() }; CACHED_SECTORS + 1];
    if k <= CACHED_SECTORS {
        std::borrow::Cow::Borrowed(MASKS[k].get_or_init(|| sector_eigenvector(k)))
    } else {
        std::borrow::Cow::Owned(sector_eigenvector(k))
    }
}

/// The subdivision matrix of a crease sector of `k` quads (rows: child one ring, columns:
/// parent one ring, both in [`sector_cross_tangent`]'s order), row-major.
fn sector_subdivision_matrix(k: usize) -> Vec<f64> {
    let m = 2 * k + 2;
    let edge = |i: usize| 1 + i;
    let diagonal = |i: usize| k + 2 + i;
    let mut s = vec![0.0; m * m];
    let mut add = |row: usize, col: usize, w: f64| s[row * m + col] += w;
    // Crease vertex and the two crease edges.
    add(0, 0, 0.75);
    add(0, edge(0), 0.125);
    add(0, edge(k), 0.125);
    for i in [0, k] {
        add(edge(i), 0, 0.5);
        add(edge(i), edge(i), 0.5);
    }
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
            add(diagonal(i), col, w);
        }
    }
    // Smooth edge points (v + e_i + F_{i−1} + F_i) / 4.
    for i in 1..k {
        add(edge(i), 0, 0.25);
        add(edge(i), edge(i), 0.25);
        for (col, w) in face_point(i - 1).into_iter().chain(face_point(i)) {
            add(edge(i), col, 0.25 * w);
        }
    }
    s
}

/// Biermann, Levin and Zorin's cross-tangent mask for a crease sector of `k` quads (the
/// starting vector of [`sector_eigenvector`]).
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

/// Power iteration on the transposed sector matrix within the reflection-symmetric,
/// zero-sum row vectors (the zero sum removes the eigenvalue 1, whose right eigenvector
/// is the constant); scaled to the Euclidean length of the starting mask.
fn sector_eigenvector(k: usize) -> Vec<f64> {
    let m = 2 * k + 2;
    let s = sector_subdivision_matrix(k);
    let start = biermann_cross_tangent(k);
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let start_norm = norm(&start);
    // The crease limit mask ⅔–⅙–⅙: the left eigenvector of the eigenvalue 1.
    let mut limit = vec![0.0; m];
    limit[0] = 2.0 / 3.0;
    limit[1] = 1.0 / 6.0;
    limit[1 + k] = 1.0 / 6.0;
    let mirror = |j: usize| match j {
        0 => 0,
        j if j <= k + 1 => k + 2 - j,
        j => 2 * k + 2 + k + 1 - j,
    };
    let mut x: Vec<f64> = start.iter().map(|w| w / start_norm).collect();
    for _ in 0..100_000 {
        let mut y = vec![0.0; m];
        for (row, &xi) in x.iter().enumerate() {
            for (col, yj) in y.iter_mut().enumerate() {
                *yj += xi * s[row * m + col];
            }
        }
        let sum: f64 = y.iter().sum();
        for (yj, lj) in y.iter_mut().zip(&limit) {
            *yj -= sum * lj;
        }
        let y: Vec<f64> = (0..m).map(|j| 0.5 * (y[j] + y[mirror(j)])).collect();
        let n = norm(&y);
        let y: Vec<f64> = y.iter().map(|a| a / n).collect();
        let change = y
            .iter()
            .zip(&x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        x = y;
        if change < 1e-15 {
            break;
        }
    }
    x.iter().map(|a| a * start_norm).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x·S as a row vector.
    fn left_multiply(x: &[f64], s: &[f64]) -> Vec<f64> {
        let m = x.len();
        (0..m)
            .map(|col| (0..m).map(|row| x[row] * s[row * m + col]).sum())
            .collect()
    }

    #[test]
    fn sector_masks_are_left_eigenvectors() {
        for k in 1..=12 {
            let s = sector_subdivision_matrix(k);
            let l = sector_eigenvector(k);
            let ls = left_multiply(&l, &s);
            let lambda = ls.iter().zip(&l).map(|(a, b)| a * b).sum::<f64>()
                / l.iter().map(|a| a * a).sum::<f64>();
            let residual = ls
                .iter()
                .zip(&l)
                .map(|(a, b)| (a - lambda * b).abs())
                .fold(0.0, f64::max);
            assert!(residual < 1e-12, "k = {k}: residual {residual}");
            assert!(lambda > 0.0 && lambda < 1.0, "k = {k}: λ = {lambda}");
            assert!(l.iter().sum::<f64>().abs() < 1e-12, "k = {k}: not zero-sum");
        }
    }

    #[test]
    fn regular_sector_mask_is_the_b_spline_cross_tangent() {
        // Two quads: the regular boundary, where Biermann's mask is exact and λ = ½.
        let l = sector_eigenvector(2);
        let b = biermann_cross_tangent(2);
        for (a, e) in l.iter().zip(&b) {
            assert!((a - e).abs() < 1e-12, "{l:?} vs {b:?}");
        }
        let ls = left_multiply(&l, &sector_subdivision_matrix(2));
        for (a, e) in ls.iter().zip(&l) {
            assert!((a - 0.5 * e).abs() < 1e-12);
        }
    }

    #[test]
    fn irregular_sector_masks_differ_from_biermann() {
        // The reason the eigenvector is computed: under the standard rules Biermann's mask
        // is not an eigenvector for k = 3.
        let s = sector_subdivision_matrix(3);
        let b = biermann_cross_tangent(3);
        let bs = left_multiply(&b, &s);
        let lambda = bs.iter().zip(&b).map(|(a, c)| a * c).sum::<f64>()
            / b.iter().map(|a| a * a).sum::<f64>();
        let residual = bs
            .iter()
            .zip(&b)
            .map(|(a, c)| (a - lambda * c).abs())
            .fold(0.0, f64::max);
        assert!(residual > 1e-4, "residual {residual}");
    }
}
