//! Loop (1987) rules for triangle meshes, with Loop's original vertex weights (as
//! OpenSubdiv and RenderMan) or Warren's simplification (as pbrt-v4 and libigl), sharp
//! rules of Hoppe et al. (1994), and Hoppe et al.'s boundary cross-tangents.

use std::borrow::Cow;
use std::f64::consts::PI;

use super::level::Level;
use super::rules::{ring_vertices, Rules, Split};
use super::sector;
use super::stencil::Mask;

/// Which smooth vertex weights Loop subdivision uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LoopWeights {
    /// β(n) = 5/8 − (3 + 2 cos(2π/n))²/64 of total neighbour weight (Loop 1987).
    #[default]
    Loop,
    /// 3/(8n) per neighbour, 3/16 at n = 3 (Warren 1995).
    Warren,
}

impl std::str::FromStr for LoopWeights {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "loop" => Ok(LoopWeights::Loop),
            "warren" => Ok(LoopWeights::Warren),
            _ => Err(format!(
                "unknown Loop weights `{s}` (expected loop, warren)"
            )),
        }
    }
}

impl LoopWeights {
    /// Total weight of the n neighbours in the smooth vertex rule.
    pub fn beta(self, n: usize) -> f64 {
        let nf = n as f64;
        match self {
            LoopWeights::Loop => {
                let c = 3.0 + 2.0 * (2.0 * PI / nf).cos();
                5.0 / 8.0 - c * c / 64.0
            }
            LoopWeights::Warren => {
                if n == 3 {
                    9.0 / 16.0
                } else {
                    3.0 / 8.0
                }
            }
        }
    }
}

pub struct Loop {
    pub weights: LoopWeights,
}

impl Rules for Loop {
    fn split(&self) -> Split {
        Split::Triangles
    }

    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let t = &level.topo;
        let [a, b] = t.edge_vertices(e);
        let halves: Vec<u32> = t
            .edge_half_edges(e)
            .into_iter()
            .filter(|&h| h != crate::mesh::INVALID)
            .collect();
        if halves.len() < 2 {
            mask.extend([(a, 0.5), (b, 0.5)]);
            return;
        }
        mask.extend([(a, 0.375), (b, 0.375)]);
        for h in halves {
            // The vertex of the triangle opposite the edge.
            mask.push((t.dest(t.next(h)), 0.125));
        }
    }

    fn smooth_vertex_point(&self, level: &Level, v: u32, mask: &mut Mask) {
        let ring = ring_vertices(level, v);
        let n = ring.len();
        if n < 3 || level.topo.is_boundary_vertex(v) {
            mask.push((v, 1.0));
            return;
        }
        let beta = self.weights.beta(n);
        mask.push((v, 1.0 - beta));
        mask.extend(ring.into_iter().map(|q| (q, beta / n as f64)));
    }

    fn smooth_limit(&self, level: &Level, v: u32, mask: &mut Mask) {
        let ring = ring_vertices(level, v);
        let n = ring.len();
        if n < 3 || level.topo.is_boundary_vertex(v) {
            mask.push((v, 1.0));
            return;
        }
        // (εQ + ΣQᵢ)/(ε + n) with ε = 3n/(8β): centre weight 3/(3 + 8β).
        let centre = 3.0 / (3.0 + 8.0 * self.weights.beta(n));
        mask.push((v, centre));
        mask.extend(ring.into_iter().map(|q| (q, (1.0 - centre) / n as f64)));
    }

    fn smooth_tangents(&self, level: &Level, v: u32, t1: &mut Mask, t2: &mut Mask) {
        let ring = ring_vertices(level, v);
        let theta = 2.0 * PI / ring.len() as f64;
        for (i, &q) in ring.iter().enumerate() {
            t1.push((q, (i as f64 * theta).cos()));
            t2.push((q, (i as f64 * theta).sin()));
        }
    }

    fn crease_cross_tangent(&self, level: &Level, v: u32, lead: usize, trail: usize, t: &mut Mask) {
        let ring = ring_vertices(level, v);
        let n = ring.len();
        let span = (trail + n - lead) % n;
        let w = sector_cross_tangent(span);
        t.push((v, w[0]));
        t.extend((0..=span).map(|i| (ring[(lead + i) % n], w[1 + i])));
    }
}

/// The cross-tangent mask of a Loop crease sector of `k` triangles over its one ring
/// (vertex, edge ends e₀…e_k, e₀ and e_k on the crease): the eigenvector of the sector's
/// own subdivision matrix (see [`sector`]), from Hoppe et al.'s closed-form mask.
fn sector_cross_tangent(k: usize) -> Cow<'static, [f64]> {
    static MASKS: sector::Cache = sector::Cache::new();
    MASKS.get(k, || {
        sector::cross_tangent(&sector_subdivision_matrix(k), &hoppe_cross_tangent(k))
    })
}

/// The subdivision matrix of a Loop crease sector of `k` triangles: crease vertex
/// ¾–⅛–⅛, crease edges halved, smooth edge points ⅜–⅜–⅛–⅛ (the β weights only move
/// vertex points, so the sector matrix is the same for Loop's and Warren's weights).
fn sector_subdivision_matrix(k: usize) -> sector::Matrix {
    let mirror = (0..k + 2)
        .map(|j| if j == 0 { 0 } else { k + 2 - j })
        .collect();
    let mut s = sector::Matrix::new(k + 2, k + 1, mirror);
    for i in 1..k {
        let e = 1 + i;
        s.add(e, 0, 0.375);
        s.add(e, e, 0.375);
        s.add(e, e - 1, 0.125);
        s.add(e, e + 1, 0.125);
    }
    s
}

/// Hoppe, DeRose, Duchamp et al. (1994)'s cross-boundary tangent mask for a sector of `k`
/// triangles (OpenSubdiv's Loop crease tangent).
fn hoppe_cross_tangent(k: usize) -> Vec<f64> {
    let mut w = vec![0.0; k + 2];
    match k {
        1 => {
            w[0] = -2.0;
            w[1] = 1.0;
            w[2] = 1.0;
        }
        2 => {
            w[0] = -1.0;
            w[2] = 1.0;
        }
        3 => {
            w[..5].copy_from_slice(&[-2.0, -1.0, 2.0, 2.0, -1.0]);
        }
        _ => {
            let theta = PI / k as f64;
            w[1] = -theta.sin();
            w[k + 1] = -theta.sin();
            let coeff = -2.0 * (theta.cos() - 1.0);
            for i in 1..k {
                w[1 + i] = coeff * (i as f64 * theta).sin();
            }
        }
    }
    w
}

#[cfg(test)]
mod sector_tests {
    use super::*;

    #[test]
    fn sector_masks_are_left_eigenvectors() {
        for k in 1..=12 {
            let (lambda, residual) =
                sector_subdivision_matrix(k).rayleigh(&sector_cross_tangent(k));
            let (_, hoppe) = sector_subdivision_matrix(k).rayleigh(&hoppe_cross_tangent(k));
            eprintln!("k {k} lambda {lambda} hoppe residual {hoppe}");
            assert!(residual < 1e-12, "k = {k}: residual {residual}");
            assert!(lambda > 0.0 && lambda < 1.0, "k = {k}: λ = {lambda}");
        }
    }

    #[test]
    fn regular_sector_mask_is_the_box_spline_cross_tangent() {
        let l = sector_cross_tangent(3);
        let h = hoppe_cross_tangent(3);
        for (a, e) in l.iter().zip(&h) {
            assert!((a - e).abs() < 1e-12, "{l:?} vs {h:?}");
        }
    }
}
