//! The modified butterfly scheme of Zorin, Schröder and Sweldens (1996) on triangle
//! meshes: interpolating, so cage vertices stay put and every edge gets a new point.
//!
//! - Regular edge (both ends valence 6, or an end on a boundary/crease): the 8-point
//!   butterfly of Dyn, Levin and Gregory (1990) — ends ½, the two vertices opposite the
//!   edge t, the four wings −t/2 (t = 1/8 classic, w = 1/16 in their notation). A wing
//!   missing behind a boundary or crease edge is reflected through that edge's midpoint
//!   (wing = x + apex − y), as OpenMesh's `ModifiedButterflyT`.
//! - An end of valence K ≠ 6 away from features: ¾ on it and sⱼ on its ring, j counted
//!   from the edge's other end: sⱼ = (1/4 + cos(2πj/K) + ½cos(4πj/K))/K for K ≥ 5,
//!   (5/12, −1/12, −1/12) for K = 3, (3/8, 0, −1/8, 0) for K = 4; both ends extraordinary:
//!   the mean of the two masks.
//! - Boundary and sharp edges: the 4-point rule (−1/16, 9/16, 9/16, −1/16) along the
//!   crease curve; where the curve ends (corner or dart) the missing point is reflected
//!   (2a − b). Semi-sharp edges blend 4-point and smooth by the sharpness in the level
//!   where they decay, as for the primal approximating schemes.
//! - Tension t ≠ 1/8: every mask is midpoint + 8t·(classic mask − midpoint), so t = 0 is
//!   plain midpoint splitting and the classic rules are exact at t = 1/8.
//!
//! Normals come from the cos/sin tangent masks over the one-ring (Loop's masks). Around an
//! extraordinary vertex whose neighbours are regular the new one-ring depends on the old
//! one-ring alone and the ring's Fourier mode 1 has eigenvalue ½ for every K, so these
//! masks are its exact limit tangents; at valence-6 vertices (whose butterfly stencils
//! reach the two-ring) they approximate the tangent plane.

use std::f64::consts::PI;

use crate::mesh::{CreaseMethod, INVALID};
use crate::Result;

use super::crease::{self, Rule};
use super::level::Level;
use super::rules::{ring_vertices, Rules, Split};
use super::stencil::{blend, Mask, Stencils};

/// The classic tension t = 1/8 for which the extraordinary rules are defined.
pub const CLASSIC_TENSION: f64 = 0.125;

pub struct Butterfly {
    /// Tension t: weight of the two vertices opposite an edge.
    pub tension: f64,
}

impl Butterfly {
    pub fn new(tension: f64) -> Self {
        Butterfly { tension }
    }

    /// The classic (t = 1/8) mask of a smooth interior edge.
    fn classic_smooth(&self, level: &Level, e: u32, mask: &mut Mask) {
        let t = &level.topo;
        let [a, b] = t.edge_vertices(e);
        let [h, h2] = t.edge_half_edges(e);
        if h2 == INVALID {
            mask.extend([(a, 0.5), (b, 0.5)]);
            return;
        }
        let feature = |v: u32| matches!(level.rule[v as usize], Rule::Crease | Rule::Corner);
        let irregular = |v: u32| !feature(v) && t.valence(v) != 6;
        if !irregular(a) && !irregular(b) {
            butterfly_8_point(level, h, mask);
            butterfly_8_point_wings(level, h, h2, mask);
            return;
        }
        let ends: Vec<u32> = [a, b].into_iter().filter(|&v| irregular(v)).collect();
        let share = 1.0 / ends.len() as f64;
        for v in ends {
            let other = t.other_vertex(e, v);
            extraordinary(level, v, other, share, mask);
        }
    }

    /// The classic 4-point mask of a sharp edge along its crease curve.
    fn classic_crease(&self, level: &Level, e: u32, mask: &mut Mask) {
        let [a, b] = level.topo.edge_vertices(e);
        mask.extend([(a, 9.0 / 16.0), (b, 9.0 / 16.0)]);
        for (v, w) in [(a, b), (b, a)] {
            match crease_neighbour(level, e, v) {
                Some(p) => mask.push((p, -1.0 / 16.0)),
                // Reflected: −1/16 (2v − w).
                None => mask.extend([(v, -2.0 / 16.0), (w, 1.0 / 16.0)]),
            }
        }
    }

    /// midpoint + 8t·(classic − midpoint).
    fn with_tension(&self, level: &Level, e: u32, classic: Mask, mask: &mut Mask) {
        let [a, b] = level.topo.edge_vertices(e);
        let mid: Mask = vec![(a, 0.5), (b, 0.5)];
        mask.extend(blend(&classic, &mid, self.tension / CLASSIC_TENSION));
    }

    /// The edge point of a sharp edge (4-point rule with tension).
    pub fn crease_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let mut classic = Mask::new();
        self.classic_crease(level, e, &mut classic);
        self.with_tension(level, e, classic, mask);
    }
}

/// The other sharp neighbour of `v` along the crease through edge `e`, if the crease
/// continues through `v` (a crease vertex).
fn crease_neighbour(level: &Level, e: u32, v: u32) -> Option<u32> {
    if level.rule[v as usize] != Rule::Crease {
        return None;
    }
    let t = &level.topo;
    t.vertex_edges(v)
        .iter()
        .copied()
        .find(|&x| x != e && crease::is_sharp(level.edge_sharpness[x as usize]))
        .map(|x| t.other_vertex(x, v))
}

/// Ends ½ and the two apexes t = 1/8 of the edge of half-edge `h`.
fn butterfly_8_point(level: &Level, h: u32, mask: &mut Mask) {
    let t = &level.topo;
    let he = t.half_edge(h);
    let twin = he.twin;
    let (a, b) = (he.origin, t.dest(h));
    mask.extend([(a, 0.5), (b, 0.5)]);
    mask.push((t.dest(t.next(h)), 0.125));
    mask.push((t.dest(t.next(twin)), 0.125));
}

/// The four wings −1/16: across each of the other two edges of both triangles, the
/// vertex opposite (reflected where that edge is a boundary or sharp).
fn butterfly_8_point_wings(level: &Level, h: u32, h2: u32, mask: &mut Mask) {
    let t = &level.topo;
    for start in [h, h2] {
        for side in [t.next(start), t.prev(start)] {
            let he = t.half_edge(side);
            let (x, apex) = if side == t.next(start) {
                // side runs from the edge's far end to the apex.
                (he.origin, t.dest(side))
            } else {
                (t.dest(side), he.origin)
            };
            let y = t.half_edge(start).origin ^ t.dest(start) ^ x;
            let sharp = crease::is_sharp(level.edge_sharpness[he.edge as usize]);
            if he.twin == INVALID || sharp {
                mask.extend([(x, -1.0 / 16.0), (apex, -1.0 / 16.0), (y, 1.0 / 16.0)]);
            } else {
                mask.push((t.dest(t.next(he.twin)), -1.0 / 16.0));
            }
        }
    }
}

/// Zorin's rule at an end `v` of valence K ≠ 6, scaled by `share`.
fn extraordinary(level: &Level, v: u32, other: u32, share: f64, mask: &mut Mask) {
    let ring = ring_vertices(level, v);
    let k = ring.len();
    let first = ring
        .iter()
        .position(|&q| q == other)
        .expect("edge end in ring");
    mask.push((v, 0.75 * share));
    for j in 0..k {
        mask.push((ring[(first + j) % k], extraordinary_weight(k, j) * share));
    }
}

/// sⱼ of the modified butterfly's extraordinary rule.
pub fn extraordinary_weight(k: usize, j: usize) -> f64 {
    match k {
        3 => [5.0 / 12.0, -1.0 / 12.0, -1.0 / 12.0][j],
        4 => [3.0 / 8.0, 0.0, -1.0 / 8.0, 0.0][j],
        _ => {
            let x = 2.0 * PI * j as f64 / k as f64;
            (0.25 + x.cos() + 0.5 * (2.0 * x).cos()) / k as f64
        }
    }
}

impl Rules for Butterfly {
    fn split(&self) -> Split {
        Split::Triangles
    }

    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let mut classic = Mask::new();
        self.classic_smooth(level, e, &mut classic);
        self.with_tension(level, e, classic, mask);
    }

    fn smooth_vertex_point(&self, _level: &Level, v: u32, mask: &mut Mask) {
        mask.push((v, 1.0));
    }

    fn crease_vertex_point(&self, _level: &Level, v: u32, _pair: [usize; 2], mask: &mut Mask) {
        mask.push((v, 1.0));
    }

    fn smooth_limit(&self, _level: &Level, v: u32, mask: &mut Mask) {
        mask.push((v, 1.0));
    }

    fn crease_limit(&self, _level: &Level, v: u32, _pair: [usize; 2], mask: &mut Mask) {
        mask.push((v, 1.0));
    }

    fn smooth_tangents(&self, level: &Level, v: u32, t1: &mut Mask, t2: &mut Mask) {
        let ring = ring_vertices(level, v);
        let theta = 2.0 * PI / ring.len() as f64;
        for (i, &q) in ring.iter().enumerate() {
            t1.push((q, (i as f64 * theta).cos()));
            t2.push((q, (i as f64 * theta).sin()));
        }
    }

    /// From the vertex to the mean of the ring vertices strictly inside the span (the
    /// two crease neighbours' mean when the span is one triangle): an approximation.
    fn crease_cross_tangent(&self, level: &Level, v: u32, lead: usize, trail: usize, t: &mut Mask) {
        let ring = ring_vertices(level, v);
        let n = ring.len();
        let span = (trail + n - lead) % n;
        let span = if span == 0 { n } else { span };
        let inner: Vec<u32> = (1..span).map(|i| ring[(lead + i) % n]).collect();
        let pts = if inner.is_empty() {
            vec![ring[lead], ring[trail]]
        } else {
            inner
        };
        let w = 1.0 / pts.len() as f64;
        t.push((v, -1.0));
        t.extend(pts.into_iter().map(|q| (q, w)));
    }
}

/// One uniform butterfly step: the triangle split of [`Level::refine`] (topology and
/// sharpness decay) with edge points by the 4-point rule on sharp edges.
pub fn refine(
    level: &Level,
    tension: f64,
    method: CreaseMethod,
    source: &str,
) -> Result<(Level, Stencils)> {
    let rules = Butterfly::new(tension);
    let (child, _) = level.refine(&rules, method, source)?;
    let topo = &level.topo;
    let (nv, ne) = (topo.vertex_count(), topo.edge_count());
    let mut stencils = Stencils::with_capacity(nv + ne);
    for v in 0..nv as u32 {
        stencils.push(&[(v, 1.0)]);
    }
    let mut mask = Mask::with_capacity(16);
    for e in 0..ne as u32 {
        mask.clear();
        let s = level.edge_sharpness[e as usize];
        if !crease::is_sharp(s) {
            rules.smooth_edge_point(level, e, &mut mask);
        } else {
            let mut sharp = Mask::new();
            rules.crease_edge_point(level, e, &mut sharp);
            let child_is_crease = topo.edge_vertices(e).into_iter().all(|v| {
                let around = level.edge_sharpness_around(v);
                crease::is_sharp(crease::child_edge_sharpness(method, s, &around))
            });
            if child_is_crease {
                mask.extend(sharp);
            } else {
                let mut smooth = Mask::new();
                rules.smooth_edge_point(level, e, &mut smooth);
                mask.extend(blend(&sharp, &smooth, s as f64));
            }
        }
        stencils.push(&mask);
    }
    debug_assert_eq!(stencils.len(), child.topo.vertex_count());
    Ok((child, stencils))
}
