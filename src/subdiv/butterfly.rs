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
//! Normals: at an extraordinary vertex whose neighbours are regular the new one-ring
//! depends on the old one-ring alone and the ring's Fourier mode 1 has eigenvalue ½ for
//! every K, so the cos/sin masks over the one-ring (Loop's) are its exact limit tangents.
//! At a regular vertex with a regular 4-ring the masks are the left eigenvectors for ½ of
//! the subdivision matrix on that 4-ring ([`RegularTangents`]). Elsewhere the one-ring
//! masks approximate the tangent plane.

use std::f64::consts::PI;

use std::sync::OnceLock;

use crate::mesh::{CreaseMethod, Topology, INVALID};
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
    /// Exact tangent masks at regular vertices, computed on first use.
    regular: OnceLock<RegularTangents>,
}

impl Butterfly {
    pub fn new(tension: f64) -> Self {
        Butterfly {
            tension,
            regular: OnceLock::new(),
        }
    }

    /// The exact regular tangent masks at this tension.
    pub fn regular_tangents(&self) -> &RegularTangents {
        self.regular
            .get_or_init(|| RegularTangents::new(self.tension))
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
        if let Some(at) = regular_neighbourhood(level, v) {
            let masks = self.regular_tangents();
            t1.extend(masks.t1.iter().map(|&(c, w)| (at[cell(c)], w)));
            t2.extend(masks.t2.iter().map(|&(c, w)| (at[cell(c)], w)));
            return;
        }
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

/// Axial hex-lattice directions, counter-clockwise (0°, 60°, … in the plane).
const HEX: [(i32, i32); 6] = [(1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)];

/// Hex distance of an axial coordinate from the origin.
fn hex_distance((q, r): (i32, i32)) -> i32 {
    (q.abs() + r.abs() + (q + r).abs()) / 2
}

/// Rings of the neighbourhood that carries a regular vertex's exact tangent masks: child
/// points within 4 rings depend only on parents within 4 rings (2 + 2·½ + … < 4).
const REGULAR_RADIUS: i32 = 4;

/// The exact limit tangent masks at a regular vertex (valence 6 with a regular, smooth
/// 4-ring): the left eigenvectors of the butterfly's subdivision matrix on that 4-ring
/// for eigenvalue ½, cos- and sin-symmetric, over axial lattice coordinates.
#[derive(Clone, Debug)]
pub struct RegularTangents {
    pub t1: Vec<((i32, i32), f64)>,
    pub t2: Vec<((i32, i32), f64)>,
}

impl RegularTangents {
    /// Power iteration on the subdivision matrix of the 4-ring, built by refining a
    /// larger regular patch once with these rules (at tension `tension`).
    pub fn new(tension: f64) -> RegularTangents {
        let patch = 2 * REGULAR_RADIUS;
        let mut coords = Vec::new();
        for q in -patch..=patch {
            for r in -patch..=patch {
                if hex_distance((q, r)) <= patch {
                    coords.push((q, r));
                }
            }
        }
        let index: std::collections::HashMap<(i32, i32), u32> = coords
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, i as u32))
            .collect();
        let (mut offsets, mut indices) = (vec![0u32], Vec::new());
        for &(q, r) in &coords {
            for tri in [
                [(q, r), (q + 1, r), (q, r + 1)],
                [(q + 1, r), (q + 1, r + 1), (q, r + 1)],
            ] {
                if let (Some(&a), Some(&b), Some(&c)) =
                    (index.get(&tri[0]), index.get(&tri[1]), index.get(&tri[2]))
                {
                    indices.extend([a, b, c]);
                    offsets.push(indices.len() as u32);
                }
            }
        }
        let topo = Topology::build("regular lattice", coords.len(), offsets, indices)
            .expect("the regular lattice is a manifold");
        let (ne, nf) = (topo.edge_count(), topo.face_count());
        let level = Level::new(
            topo,
            vec![0.0; ne],
            vec![0.0; coords.len()],
            vec![false; nf],
        );
        let (_, stencils) = refine(&level, tension, CreaseMethod::Uniform, "regular lattice")
            .expect("the regular lattice refines");
        // The 4-ring in a fixed order, and the matrix S (child row, parent column).
        let ring: Vec<(i32, i32)> = coords
            .iter()
            .copied()
            .filter(|&c| hex_distance(c) <= REGULAR_RADIUS)
            .collect();
        let slot: std::collections::HashMap<(i32, i32), usize> =
            ring.iter().enumerate().map(|(i, &c)| (c, i)).collect();
        let n = ring.len();
        let mut s = vec![vec![0.0f64; n]; n];
        let child_coord = |i: usize| -> (i32, i32) {
            if i < coords.len() {
                (2 * coords[i].0, 2 * coords[i].1)
            } else {
                let [a, b] = level.topo.edge_vertices((i - coords.len()) as u32);
                let (a, b) = (coords[a as usize], coords[b as usize]);
                (a.0 + b.0, a.1 + b.1)
            }
        };
        for i in 0..stencils.len() {
            let c = child_coord(i);
            let Some(&row) = slot.get(&c) else { continue };
            for (v, w) in stencils.mask(i) {
                let col = slot[&coords[v as usize]];
                s[row][col] += w;
            }
        }
        let centre = slot[&(0, 0)];
        let iterate = |start: &dyn Fn(usize) -> f64| -> Vec<((i32, i32), f64)> {
            let mut l: Vec<f64> = (0..n)
                .map(|i| {
                    let k = HEX.iter().position(|&d| d == ring[i]);
                    k.map_or(0.0, start)
                })
                .collect();
            for _ in 0..80 {
                let mut next = vec![0.0; n];
                for (row, &weight) in l.iter().enumerate() {
                    if weight != 0.0 {
                        for (col, x) in next.iter_mut().enumerate() {
                            *x += weight * s[row][col];
                        }
                    }
                }
                // Remove the λ = 1 part (left eigenvector e_centre, right eigenvector 1).
                let total: f64 = next.iter().sum();
                next[centre] -= total;
                let norm = next.iter().map(|x| x * x).sum::<f64>().sqrt();
                l = next.into_iter().map(|x| x / norm).collect();
            }
            ring.iter()
                .zip(l)
                .filter(|(_, w)| w.abs() > 1e-14)
                .map(|(&c, w)| (c, w))
                .collect()
        };
        let angle = |k: usize| std::f64::consts::PI / 3.0 * k as f64;
        RegularTangents {
            t1: iterate(&|k| angle(k).cos()),
            t2: iterate(&|k| angle(k).sin()),
        }
    }
}

/// Side of the axial-coordinate square that holds a 4-ring.
const SIDE: usize = 2 * REGULAR_RADIUS as usize + 1;

/// Index of an axial coordinate within 4 rings in a SIDE × SIDE table.
fn cell((q, r): (i32, i32)) -> usize {
    (q + REGULAR_RADIUS) as usize * SIDE + (r + REGULAR_RADIUS) as usize
}

/// The vertex at each axial coordinate of the 4-ring of `v` (a SIDE × SIDE table, see
/// [`cell`]), if that neighbourhood is regular and smooth: every vertex within 3 rings
/// interior, valence 6, no sharp edge. Coordinates may map to one vertex on small
/// periodic meshes: the masks still hold there (the mesh is a quotient of the lattice).
fn regular_neighbourhood(level: &Level, v: u32) -> Option<[u32; SIDE * SIDE]> {
    let t = &level.topo;
    let mut at = [INVALID; SIDE * SIDE];
    let mut done = [false; SIDE * SIDE];
    at[cell((0, 0))] = v;
    let first = *t.vertex_ring(v).first()?;
    let mut queue = Vec::with_capacity(40);
    queue.push(((0, 0), v, first, 0usize));
    let mut next = 0;
    while next < queue.len() {
        let (c, u, h0, d0) = queue[next];
        next += 1;
        if std::mem::replace(&mut done[cell(c)], true) {
            continue;
        }
        let ring = t.vertex_ring(u);
        if ring.len() != 6 || t.is_boundary_vertex(u) || level.rule[u as usize] != Rule::Smooth {
            return None;
        }
        let j = ring.iter().position(|&h| h == h0)?;
        for k in 0..6 {
            let h = ring[(j + k) % 6];
            let d = (d0 + k) % 6;
            let w = t.dest(h);
            let cw = (c.0 + HEX[d].0, c.1 + HEX[d].1);
            let slot = &mut at[cell(cw)];
            if *slot == INVALID {
                *slot = w;
            } else if *slot != w {
                return None;
            }
            if hex_distance(cw) < REGULAR_RADIUS && !done[cell(cw)] {
                let twin = t.half_edge(h).twin;
                if twin == INVALID {
                    return None;
                }
                queue.push((cw, w, twin, (d + 3) % 6));
            }
        }
    }
    Some(at)
}
