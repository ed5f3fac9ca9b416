//! Loop (1987) rules for triangle meshes, with Loop's original vertex weights (as
//! OpenSubdiv and RenderMan) or Warren's simplification (as pbrt-v4 and libigl), sharp
//! rules of Hoppe et al. (1994), and Hoppe et al.'s boundary cross-tangents.

use std::f64::consts::PI;

use super::level::Level;
use super::rules::{ring_vertices, Rules, Split};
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
        let edge = |i: usize| ring[(lead + i) % n];
        let interior = span - 1;
        match interior {
            0 => t.extend([(v, -2.0), (edge(0), 1.0), (edge(1), 1.0)]),
            1 => t.extend([(v, -1.0), (edge(1), 1.0)]),
            2 => t.extend([
                (v, -2.0),
                (edge(0), -1.0),
                (edge(3), -1.0),
                (edge(1), 2.0),
                (edge(2), 2.0),
            ]),
            k => {
                let theta = PI / (k + 1) as f64;
                t.push((edge(0), -theta.sin()));
                t.push((edge(k + 1), -theta.sin()));
                let coeff = -2.0 * (theta.cos() - 1.0);
                for i in 1..=k {
                    t.push((edge(i), coeff * (i as f64 * theta).sin()));
                }
            }
        }
    }
}
