//! A one-face sector next to other features (docs/tessellation.md, "One-face sectors next
//! to other features").

use glam::{DMat2, DVec2, DVec3};

use super::features::{
    chart_vertex, crease_child, crease_sector_ring, eval_feature, eval_sector, feature_child,
    feature_star_supported, is_rectangle, newell_normal, CreaseSector, FaceLevelOne, FeatureNode,
    FeatureStar,
};
use super::smooth::{to_start, CORNERS};
use super::MAX_DEPTH;
use crate::subdiv::crease::Rule;
use crate::subdiv::surface::SubdivSurface;

/// The chain levels L₀ of a [`ChainCorner`]: the chain node N_L is followed for
/// L < L₀, and the square of node distance 2^(1−L₀) at its F-corner is replaced by the
/// flat part, which is on the surface to N_{L₀}'s planarity (×¼ per level; measured in
/// `chain_tests`).
pub(super) const CHAIN_LEVELS: usize = 17;

/// A quad whose corner c₀ is a one-face sector (a crease vertex whose two sharp edges are
/// this face's) while its other corners are not, such as the corners of an open grid in
/// edge-only mode. The node of the opposite corner (the *chain node*) covers the face,
/// its F-corner at c₀, but its F-face (a sharp chain with one smooth corner) never
/// shrinks to a point and the node's patches repeat once per level towards it, so no
/// chart follows it to c₀. Parameter choice (documented, as the issue lets Doo-Sabin
/// choose): in node offsets σ = (1, 1) − (s, t) (σ = 0 at c₀), the L-shaped part
/// r = max(σ) ≥ ½ maps to the chain node at σ·ρ(r)/r, ρ = δ + (2r − 1)(1 − δ),
/// δ = 2^(1−L₀) (affine along each ∞-norm ring: the identity on the face's outer sides,
/// so shared edges are the node's own), through its memoized F-ward descendants N_L;
/// the square r < ½ is the *flat part*, mapped radially from the quadrant centre onto
/// the cone from C over its boundary: the boundary's quadratic B-spline from N_{L₀}'s
/// E-anchors through c₀'s knot (uniform in its parameter) and N_{L₀}'s two outer sides
/// (the chain node at σ = 2δ·(boundary point)). C is the midpoint of c₀'s knot and
/// N_{L₀}'s V-corner.
#[derive(Clone, Debug)]
pub(super) struct ChainCorner {
    /// The chain node and its chart rectangle, F-corner q[2] at c₀.
    node: FeatureNode,
    /// Children 0, 1, 3 of N_L for L = 1..L₀ − 1 (N_1 the chain node, N_{L+1} the child
    /// 2 of N_L).
    rings: Vec<[FeatureStar; 3]>,
    /// The boundary polygon along the node side s = 1 (σx = 0, towards the E_lead
    /// anchor) and t = 1 (σy = 0, towards E_trail): [c_far, c_next, c₀, c_other].
    lead: [DVec3; 4],
    trail: [DVec3; 4],
    /// The edge parameter of N_{L₀}'s E-anchors (½ + 2^(−L₀); 0 at c₀'s knot, 1 at
    /// the next vertex's).
    t_anchor: f64,
    delta: f64,
    centre: DVec3,
}

/// The child of a node in quadrant `k` ([`pick_quadrant`]): its parameter and
/// d(child uv)/d(node uv).
///
/// [`pick_quadrant`]: super::smooth::pick_quadrant
fn quadrant(k: usize, uv: DVec2) -> (DVec2, DMat2) {
    let centre = DVec2::splat(0.5);
    let a = (CORNERS[k] + CORNERS[(k + 3) % 4]) * 0.5 - centre;
    let b = (CORNERS[k] + CORNERS[(k + 1) % 4]) * 0.5 - centre;
    let inv = DMat2::from_cols(a, b).inverse();
    (inv * (uv - centre), inv)
}

/// The boundary's quadratic B-spline at edge parameter `t` from vertex p[2] (its knot at
/// t = 0) towards p[1] (the edge midpoint at t = ½), for the polygon [p1's far
/// neighbour, p1, p2, p2's other neighbour]; and d/dt.
fn boundary_spline(p: &[DVec3; 4], t: f64) -> (DVec3, DVec3) {
    let (a, b, c, s) = if t <= 0.5 {
        ((p[3] + p[2]) * 0.5, p[2], (p[2] + p[1]) * 0.5, t + 0.5)
    } else {
        ((p[2] + p[1]) * 0.5, p[1], (p[1] + p[0]) * 0.5, t - 0.5)
    };
    let pos = a * ((1.0 - s) * (1.0 - s)) + b * (2.0 * s * (1.0 - s)) + c * (s * s);
    let d = (b - a) * (2.0 * (1.0 - s)) + (c - b) * (2.0 * s);
    (pos, d)
}

/// The [`ChainCorner`] of `face` with `levels` chain levels, if it is one.
pub(super) fn chain_corner(
    surface: &SubdivSurface,
    face: usize,
    charts: &FaceLevelOne,
    levels: usize,
) -> Option<ChainCorner> {
    let base = surface.base_level();
    let t0 = &base.topo;
    if t0.face_size(face) != 4 || levels < 2 {
        return None;
    }
    let positions = surface.base_positions();
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let halves: Vec<u32> = t0.face_half_edges(face).collect();
    let one_face = |h: u32| {
        let v = t0.half_edge(h).origin;
        sharp(t0.half_edge(h).edge)
            && sharp(t0.half_edge(t0.prev(h)).edge)
            && base.rule[v as usize] == Rule::Crease
    };
    let sectors: Vec<usize> = (0..4).filter(|&i| one_face(halves[i])).collect();
    let &[i0] = sectors.as_slice() else {
        return None;
    };
    let y = charts.one.corner_child[halves[(i0 + 2) % 4] as usize];
    if y == u32::MAX {
        return None;
    }
    let (star, params) = charts.node(y)?;
    if params[2].is_some() {
        return None;
    }
    let q = [params[0]?, params[1]?, chart_vertex(4, i0), params[3]?];
    // The node covers the whole chart (its corners at the chart's).
    let mut corners = q.to_vec();
    corners.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    if !is_rectangle(&q) || corners != CORNERS_SORTED {
        return None;
    }
    let mut rings = Vec::with_capacity(levels - 1);
    let mut n_l = star.clone();
    for _ in 1..levels {
        let [a, b, c] = [0, 1, 3].map(|k| feature_child(&n_l, k));
        let (a, b, c) = (a?, b?, c?);
        if ![&a, &b, &c].iter().all(|s| feature_star_supported(s)) {
            return None;
        }
        rings.push([a, b, c]);
        n_l = feature_child(&n_l, 2)?;
    }
    // The boundary polygons: c₀, its neighbours along the two sharp edges, and theirs.
    let c0 = t0.half_edge(halves[i0]).origin;
    let vertex_at = |x: DVec2| (0..4).find(|&i| chart_vertex(4, i) == x);
    let (i_lead, i_trail) = (vertex_at(q[1])?, vertex_at(q[3])?);
    let v_of = |i: usize| t0.half_edge(halves[i]).origin;
    let (c_lead, c_trail) = (v_of(i_lead), v_of(i_trail));
    let far = |v: u32, from: u32| -> Option<u32> {
        let others: Vec<u32> = t0
            .vertex_edges(v)
            .iter()
            .filter(|&&e| sharp(e))
            .map(|&e| t0.other_vertex(e, v))
            .filter(|&w| w != from)
            .collect();
        (others.len() == 1).then(|| others[0])
    };
    let p = |v: u32| positions[v as usize];
    let lead = [p(far(c_lead, c0)?), p(c_lead), p(c0), p(c_trail)];
    let trail = [p(far(c_trail, c0)?), p(c_trail), p(c0), p(c_lead)];
    let delta = 0.5f64.powi(levels as i32 - 1);
    let mut chain = ChainCorner {
        node: FeatureNode { star, q },
        rings,
        lead,
        trail,
        t_anchor: 0.5 + 0.5f64.powi(levels as i32),
        delta,
        centre: DVec3::ZERO,
    };
    // N_{L₀}'s E-anchors are the boundary spline's points at t_anchor.
    let size = (lead[1] - lead[2])
        .length()
        .max((trail[1] - trail[2]).length());
    let (e_lead, e_trail) = (
        chain.ring(DVec2::new(0.0, delta))?.0,
        chain.ring(DVec2::new(delta, 0.0))?.0,
    );
    let on_spline = |polygon: &[DVec3; 4], e: DVec3| {
        boundary_spline(polygon, chain.t_anchor).0.distance(e) < 1e-9 * size
    };
    if !on_spline(&lead, e_lead) || !on_spline(&trail, e_trail) {
        return None;
    }
    let knot = boundary_spline(&lead, 0.0).0;
    chain.centre = (knot + chain.ring(DVec2::splat(delta))?.0) * 0.5;
    chain.flat_part_is_star_shaped(size).then_some(chain)
}

const CORNERS_SORTED: [DVec2; 4] = [
    DVec2::new(0.0, 0.0),
    DVec2::new(0.0, 1.0),
    DVec2::new(1.0, 0.0),
    DVec2::new(1.0, 1.0),
];

impl ChainCorner {
    /// The chain node at node offset `sp` (F-corner at 0; max(sp) ≥ δ): the child 0, 1 or
    /// 3 of the N_L whose ring holds it (on N_L's inner sides, child 1 or 3). Position and
    /// derivatives by sp.
    fn ring(&self, sp: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let rho = sp.max_element();
        let mut l = 1;
        while l < self.rings.len() && rho < 0.5f64.powi(l as i32) {
            l += 1;
        }
        let scale = 2f64.powi(l as i32 - 1);
        let local = DVec2::ONE - sp * scale;
        let k = match (local.x < 0.5, local.y < 0.5) {
            (true, true) => 0,
            (false, true) => 1,
            (true, false) => 3,
            (false, false) if local.x <= local.y => 3,
            (false, false) => 1,
        };
        let (child_st, step) = quadrant(k, local);
        // Children 0, 1, 3 are kept at 0, 1, 2.
        let star = &self.rings[l - 1][if k == 3 { 2 } else { k }];
        let (p, ps, pt, normal) = eval_feature(star, child_st, MAX_DEPTH - l)?;
        let (dx, dy) = to_start(ps, pt, step * -scale);
        Some((p, dx, dy, normal))
    }

    /// The flat part's boundary at quadrant point `sb` (σ in [0, ½]², on a side; `x_side`:
    /// on σx = 0 or ½, else on σy = 0 or ½): position and d/d(the side's coordinate).
    fn flat_boundary(&self, sb: DVec2, x_side: bool) -> Option<(DVec3, DVec3)> {
        let (main, tau) = if x_side { (sb.x, sb.y) } else { (sb.y, sb.x) };
        if main < 0.25 {
            let polygon = if x_side { &self.lead } else { &self.trail };
            let (p, d) = boundary_spline(polygon, 2.0 * tau * self.t_anchor);
            return Some((p, d * (2.0 * self.t_anchor)));
        }
        let sp = if x_side {
            DVec2::new(self.delta, 2.0 * self.delta * tau)
        } else {
            DVec2::new(2.0 * self.delta * tau, self.delta)
        };
        let (p, dx, dy, _) = self.ring(sp)?;
        let d = if x_side { dy } else { dx };
        Some((p, d * (2.0 * self.delta)))
    }

    /// The flat part at σ in [0, ½]²: C + ρ·(B − C), ρ the ∞-norm distance from the
    /// quadrant centre (1 on its sides), B the boundary point on the ray from the centre.
    /// Position and derivatives by σ.
    fn flat(&self, sigma: DVec2) -> Option<(DVec3, DVec3, DVec3)> {
        let c = DVec2::splat(0.25);
        let d = sigma - c;
        let m = d.abs().max_element();
        if m < 1e-9 {
            // The centre: a cone (no derivative); derivatives a hair inside one sector.
            let (_, dx, dy) = self.flat(c + DVec2::new(1e-6, 0.5e-6))?;
            return Some((self.centre, dx, dy));
        }
        let rho = 4.0 * m;
        let x_side = d.x.abs() >= d.y.abs();
        let sb = c + d / rho;
        let (b, db) = self.flat_boundary(sb, x_side)?;
        let p = self.centre + (b - self.centre) * rho;
        let (d_main, d_other) = if x_side { (d.x, d.y) } else { (d.y, d.x) };
        let s = d_main.signum();
        let p_main = (b - self.centre) * (4.0 * s) - db * (d_other * 4.0 * s / rho);
        let p_other = db;
        Some(if x_side {
            (p, p_main, p_other)
        } else {
            (p, p_other, p_main)
        })
    }

    /// The sample at node offset σ (chart rectangle's (s, t) = 1 − σ): the chain node
    /// through the ring map for max(σ) ≥ ½, else the flat part. Derivatives by σ.
    fn at(&self, sigma: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let r = sigma.max_element();
        if r < 0.5 {
            let (p, dx, dy) = self.flat(sigma)?;
            return Some((p, dx, dy, None));
        }
        let delta = self.delta;
        let rho = delta + (2.0 * r - 1.0) * (1.0 - delta);
        let g = rho / r;
        let dg = (2.0 * (1.0 - delta) * r - rho) / (r * r);
        let grad = if sigma.x >= sigma.y {
            DVec2::X
        } else {
            DVec2::Y
        };
        // d(σ')/dσ = g·I + σ ⊗ (g'·∇r).
        let jac = DMat2::from_diagonal(DVec2::splat(g))
            + DMat2::from_cols(sigma * (dg * grad.x), sigma * (dg * grad.y));
        let (p, dx, dy, normal) = self.ring(sigma * g)?;
        let (dx, dy) = to_start(dx, dy, jac);
        Some((p, dx, dy, normal))
    }

    /// The flat part is star-shaped from C: along its boundary (sampled, 64 points per
    /// side) the angle around C, in the plane of the boundary, increases monotonically
    /// once around; and the boundary is planar to 1e-6 of the face's size.
    fn flat_part_is_star_shaped(&self, size: f64) -> bool {
        let k = 64;
        let mut boundary = Vec::with_capacity(4 * k);
        // Counter-clockwise in σ: σy = 0 (x from 0 to ½), σx = ½, σy = ½ (back), σx = 0.
        for i in 0..k {
            let u = 0.5 * i as f64 / k as f64;
            let sides = [
                (DVec2::new(u, 0.0), false),
                (DVec2::new(0.5, u), true),
                (DVec2::new(0.5 - u, 0.5), false),
                (DVec2::new(0.0, 0.5 - u), true),
            ];
            for (side, (sb, x_side)) in sides.into_iter().enumerate() {
                let Some((p, _)) = self.flat_boundary(sb, x_side) else {
                    return false;
                };
                boundary.push((side, i, p));
            }
        }
        boundary.sort_by_key(|&(side, i, _)| (side, i));
        let points: Vec<DVec3> = boundary.into_iter().map(|(_, _, p)| p).collect();
        let Some(normal) = newell_normal(&points, self.centre).try_normalize() else {
            return false;
        };
        let planar = points
            .iter()
            .all(|p| (*p - self.centre).dot(normal).abs() <= 1e-6 * size);
        let n = points.len();
        let turns = (0..n).all(|i| {
            let (a, b) = (points[i] - self.centre, points[(i + 1) % n] - self.centre);
            a.cross(b).dot(normal) > 0.0
        });
        let total: f64 = (0..n)
            .map(|i| {
                let (a, b) = (points[i] - self.centre, points[(i + 1) % n] - self.centre);
                a.cross(b).dot(normal).atan2(a.dot(b))
            })
            .sum();
        planar && turns && (total - 2.0 * std::f64::consts::PI).abs() < 1e-6
    }

    /// The sample at chart point `x` and d(chart)/d(uv) = `chart_jac`.
    pub(super) fn sample(
        &self,
        x: DVec2,
        chart_jac: DMat2,
    ) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let st = self.node.locate(x)?;
        // A rectangle: d(st)/d(chart) is constant; dσ/d(uv) = −(d chart/d st)⁻¹ · chart_jac.
        let jac = -(self.node.jacobian(st).inverse() * chart_jac);
        let (p, ds, dt, normal) = self.at(DVec2::ONE - st)?;
        let (du, dv) = to_start(ds, dt, jac);
        Some((p, du, dv, normal))
    }
}

/// A triangle whose corner c₀ is a one-face sector while its other two corners are crease
/// corners with sectors of three faces (grid_tris_edge_only's corner triangles): the
/// quad's convention ([`ChainCorner`]) on the chart triangle. The F-face (a sharp chain
/// closed by one smooth edge, no anchor) gets c₀'s chart vertex, so the two crease sectors
/// at c₁ and c₂ tile the chart (split by the median from c₀) and their descents towards
/// the F-face shrink onto c₀ by ½ per level, as the chain node's F-ward descendants do.
/// With r = 1 − (c₀'s barycentric weight), the part r ≥ ½ maps to the sectors at
/// c₀ + (x − c₀)·ρ(r)/r (ρ as the quad's: the identity on the edge c₁c₂), through the
/// memoized m-node and side sector of each level of both descents; the sub-triangle
/// r < ½ at c₀ is the flat part, mapped radially from its centroid onto the cone from C
/// over its boundary: the boundary spline from c₀'s knot to the depth-L₀ crease anchors
/// (edge parameter t_anchor) and the depth-L₀ sectors' inner sides (the sectors at
/// c₀ + (x − c₀)·2δ). C is the midpoint of c₀'s knot and the image of the inner side's
/// midpoint.
#[derive(Clone, Debug)]
pub(super) struct ChainTriangle {
    c0: DVec2,
    /// ∇r in the chart (r = grad·(x − c₀)).
    grad: DVec2,
    /// Per half (the sector at c₁, the one at c₂): its root chart triangle and, for levels
    /// 1..L₀ − 1, the m-node and the side sector of the level's descent.
    halves: Vec<(CreaseSector, Vec<(FeatureNode, CreaseSector)>)>,
    /// The flat part's corners c₀, M₁ = (c₀ + c₁)/2, M₂ = (c₀ + c₂)/2.
    m: [DVec2; 3],
    /// Boundary polygons along c₀ → c₁ and c₀ → c₂ ([`boundary_spline`]).
    towards: [[DVec3; 4]; 2],
    t_anchor: f64,
    delta: f64,
    centre: DVec3,
}

/// The [`ChainTriangle`] of `face` with `levels` chain levels, if it is one.
pub(super) fn chain_triangle(
    surface: &SubdivSurface,
    face: usize,
    charts: &FaceLevelOne,
    levels: usize,
) -> Option<ChainTriangle> {
    let base = surface.base_level();
    let t0 = &base.topo;
    if t0.face_size(face) != 3 || levels < 2 {
        return None;
    }
    let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let halves_e: Vec<u32> = t0.face_half_edges(face).collect();
    let one_face = |h: u32| {
        let v = t0.half_edge(h).origin;
        sharp(t0.half_edge(h).edge)
            && sharp(t0.half_edge(t0.prev(h)).edge)
            && base.rule[v as usize] == Rule::Crease
    };
    let sectors: Vec<usize> = (0..3).filter(|&i| one_face(halves_e[i])).collect();
    let &[i0] = sectors.as_slice() else {
        return None;
    };
    let c0 = chart_vertex(3, i0);
    let mut halves = Vec::new();
    for (i, &h0) in halves_e.iter().enumerate() {
        if i == i0 {
            continue;
        }
        let c = crease_child(one, base, h0)?;
        let (f_face, h) = charts.f_face_at(c)?;
        let ring = crease_sector_ring(t1, l1, f_face, h)?;
        let mut faces = Vec::with_capacity(3);
        let mut tri = [DVec2::ZERO; 3];
        let mut chain_at = None;
        for (k, g) in ring.into_iter().enumerate() {
            let (ff, param) = charts.face_at(g, c);
            if param.is_none() {
                if chain_at.is_some() {
                    return None;
                }
                chain_at = Some(k);
            }
            tri[k] = param.unwrap_or(c0);
            faces.push(ff);
        }
        let chain_at = chain_at?;
        if chain_at == 1 {
            return None;
        }
        let mut sector = CreaseSector {
            faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
            tri,
            pair: None,
        };
        let root = sector.clone();
        let mut rings = Vec::with_capacity(levels - 1);
        for _ in 1..levels {
            let (node, at_a, at_b) = sector.children()?;
            let (down, other) = if chain_at == 0 {
                (at_a, at_b)
            } else {
                (at_b, at_a)
            };
            if !feature_star_supported(&node.star) || !other.supported(2) {
                return None;
            }
            rings.push((node, other));
            sector = down;
        }
        halves.push((root, rings));
    }
    let area: f64 = halves.iter().map(|(s, _)| s.area()).sum();
    let chart_area = 1.5 * (2.0 * std::f64::consts::PI / 3.0).sin();
    if halves.len() != 2 || (area - chart_area).abs() > 1e-9 {
        return None;
    }
    let (c1, c2) = (chart_vertex(3, (i0 + 1) % 3), chart_vertex(3, (i0 + 2) % 3));
    // r = 1 − λ₀, λ₀ = (c₁ − x) × (c₂ − x) / ((c₁ − c₀) × (c₂ − c₀)): ∇λ₀ = perp(c₂ − c₁)/D.
    let det = (c1 - c0).perp_dot(c2 - c0);
    let grad = -DVec2::new(c1.y - c2.y, c2.x - c1.x) / det;
    let v_of = |i: usize| t0.half_edge(halves_e[i]).origin;
    let (v0, v1, v2) = (v_of(i0), v_of((i0 + 1) % 3), v_of((i0 + 2) % 3));
    let far = |v: u32, from: u32| -> Option<u32> {
        let others: Vec<u32> = t0
            .vertex_edges(v)
            .iter()
            .filter(|&&e| sharp(e))
            .map(|&e| t0.other_vertex(e, v))
            .filter(|&w| w != from)
            .collect();
        (others.len() == 1).then(|| others[0])
    };
    let p = |v: u32| surface.base_positions()[v as usize];
    let towards = [
        [p(far(v1, v0)?), p(v1), p(v0), p(v2)],
        [p(far(v2, v0)?), p(v2), p(v0), p(v1)],
    ];
    let delta = 0.5f64.powi(levels as i32 - 1);
    let mut chain = ChainTriangle {
        c0,
        grad,
        halves,
        m: [c0, (c0 + c1) * 0.5, (c0 + c2) * 0.5],
        towards,
        t_anchor: 0.5 + 0.5f64.powi(levels as i32),
        delta,
        centre: DVec3::ZERO,
    };
    // The depth-L₀ crease anchors are the boundary spline's points at t_anchor.
    let size = (towards[0][1] - towards[0][2])
        .length()
        .max((towards[1][1] - towards[1][2]).length());
    for (k, c) in [c1, c2].into_iter().enumerate() {
        let e = chain.ring(c0 + (c - c0) * delta)?.0;
        if boundary_spline(&towards[k], chain.t_anchor).0.distance(e) >= 1e-9 * size {
            return None;
        }
    }
    let knot = boundary_spline(&towards[0], 0.0).0;
    let mid = (chain.m[1] + chain.m[2]) * 0.5;
    chain.centre = (knot + chain.ring(c0 + (mid - c0) * (2.0 * delta))?.0) * 0.5;
    chain.flat_part_is_star_shaped(size).then_some(chain)
}

impl ChainTriangle {
    fn r(&self, x: DVec2) -> f64 {
        self.grad.dot(x - self.c0)
    }

    /// The sectors at chart point `y` (r(y) ≥ δ): the m-node or side sector of the level
    /// of the half holding it. Position and derivatives by the chart.
    fn ring(&self, y: DVec2) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let rho = self.r(y);
        let (_, rings) = self
            .halves
            .iter()
            .max_by(|a, b| {
                let m = |s: &CreaseSector| s.barycentric(y).min_element();
                m(&a.0).total_cmp(&m(&b.0))
            })
            .expect("two halves");
        let mut l = 1;
        while l < rings.len() && rho < 0.5f64.powi(l as i32) {
            l += 1;
        }
        let (node, other) = &rings[l - 1];
        if let Some(st) = node.locate(y) {
            let jac = node.jacobian(st).inverse();
            let (p, ps, pt, normal) = eval_feature(&node.star, st, MAX_DEPTH)?;
            let (dx, dy) = to_start(ps, pt, jac);
            return Some((p, dx, dy, normal));
        }
        eval_sector(other, y)
    }

    /// The flat part's boundary on side `k` (c₀ → M₁, M₁ → M₂, M₂ → c₀) at t ∈ [0, 1]:
    /// position and d/dt.
    fn flat_boundary(&self, k: usize, t: f64) -> Option<(DVec3, DVec3)> {
        match k {
            0 => {
                let (p, d) = boundary_spline(&self.towards[0], t * self.t_anchor);
                Some((p, d * self.t_anchor))
            }
            1 => {
                let x = self.m[1] + (self.m[2] - self.m[1]) * t;
                let (p, dx, dy, _) = self.ring(self.c0 + (x - self.c0) * (2.0 * self.delta))?;
                let dir = (self.m[2] - self.m[1]) * (2.0 * self.delta);
                Some((p, dx * dir.x + dy * dir.y))
            }
            _ => {
                let (p, d) = boundary_spline(&self.towards[1], (1.0 - t) * self.t_anchor);
                Some((p, -d * self.t_anchor))
            }
        }
    }

    /// The flat part at chart point x (r(x) < ½): C + ρ·(B − C) in the sector (G, side k)
    /// holding x, G the sub-triangle's centroid, as [`FlatFace::at`]. Derivatives by the
    /// chart.
    ///
    /// [`FlatFace::at`]: super::features::FlatFace::at
    fn flat(&self, x: DVec2) -> Option<(DVec3, DVec3, DVec3)> {
        let g = (self.m[0] + self.m[1] + self.m[2]) / 3.0;
        let (k, m, inverse, ab) = (0..3)
            .map(|k| {
                let m = DMat2::from_cols(self.m[k] - g, self.m[(k + 1) % 3] - g);
                let inverse = m.inverse();
                (k, m, inverse, inverse * (x - g))
            })
            .max_by(|a, b| a.3.min_element().total_cmp(&b.3.min_element()))
            .expect("three sides");
        let ab = ab.max(DVec2::ZERO);
        let rho = ab.x + ab.y;
        if rho < 1e-9 {
            let (_, dx, dy) = self.flat(g + (m.x_axis + m.y_axis) * 0.5e-6)?;
            return Some((self.centre, dx, dy));
        }
        let t = ab.y / rho;
        let (b, db) = self.flat_boundary(k, t)?;
        let p = self.centre + (b - self.centre) * rho;
        let pa = (b - self.centre) - db * (ab.y / rho);
        let pb = (b - self.centre) + db * (ab.x / rho);
        let (px, py) = to_start(pa, pb, inverse);
        Some((p, px, py))
    }

    /// As [`ChainCorner::flat_part_is_star_shaped`], over the three sides.
    fn flat_part_is_star_shaped(&self, size: f64) -> bool {
        let k = 64;
        let mut points = Vec::with_capacity(3 * k);
        for side in 0..3 {
            for i in 0..k {
                let Some((p, _)) = self.flat_boundary(side, i as f64 / k as f64) else {
                    return false;
                };
                points.push(p);
            }
        }
        star_shaped(&points, self.centre, size)
    }

    /// The sample at chart point `x` (node chart) and d(chart)/d(uv) = `chart_jac`.
    pub(super) fn sample(
        &self,
        x: DVec2,
        chart_jac: DMat2,
    ) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let r = self.r(x);
        if r < 0.5 {
            let (p, px, py) = self.flat(x)?;
            let (du, dv) = to_start(px, py, chart_jac);
            return Some((p, du, dv, None));
        }
        let delta = self.delta;
        let rho = delta + (2.0 * r - 1.0) * (1.0 - delta);
        let g = rho / r;
        let dg = (2.0 * (1.0 - delta) * r - rho) / (r * r);
        let d = x - self.c0;
        // d(y)/dx = g·I + d ⊗ (g'·∇r).
        let jac = DMat2::from_diagonal(DVec2::splat(g))
            + DMat2::from_cols(d * (dg * self.grad.x), d * (dg * self.grad.y));
        let (p, px, py, normal) = self.ring(self.c0 + d * g)?;
        let (px, py) = to_start(px, py, jac);
        let (du, dv) = to_start(px, py, chart_jac);
        Some((p, du, dv, normal))
    }
}

/// Whether the closed polygon `points` (sampled boundary) is planar to 1e-6 of `size` and
/// star-shaped from `centre` (the angle around it increases monotonically, once around).
fn star_shaped(points: &[DVec3], centre: DVec3, size: f64) -> bool {
    let Some(normal) = newell_normal(points, centre).try_normalize() else {
        return false;
    };
    let planar = points
        .iter()
        .all(|p| (*p - centre).dot(normal).abs() <= 1e-6 * size);
    let n = points.len();
    let turn = |i: usize| {
        let (a, b) = (points[i] - centre, points[(i + 1) % n] - centre);
        (a.cross(b).dot(normal), a.dot(b))
    };
    let turns = (0..n).all(|i| turn(i).0 > 0.0);
    let total: f64 = (0..n).map(|i| turn(i).0.atan2(turn(i).1)).sum();
    planar && turns && (total - 2.0 * std::f64::consts::PI).abs() < 1e-6
}

/// The node of the corner opposite a one-face sector next to smooth faces
/// (`grid_wavy_edge_only`'s grid corners; docs/tessellation.md, "One-face sectors next
/// to other features"): its F-face
/// has a sharp chain and one smooth corner, and the node is refined towards it.
#[cfg(test)]
mod chain_tests {
    use super::*;
    use crate::subdiv::doo_sabin::FaceOrigin;
    use crate::subdiv::doo_sabin_eval::features::{
        f_face_corners, feature_anchor, feature_face, FeatureFace,
    };
    use crate::subdiv::doo_sabin_eval::smooth::{centroid, pick_quadrant};
    use crate::subdiv::level::Level;
    use crate::subdiv::Scheme;

    fn surface(name: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin)
    }

    /// The level-1 node of corner `corner` of `face` and its anchors' chart parameters.
    fn node_of(s: &SubdivSurface, face: usize, corner: usize) -> (FeatureStar, [Option<DVec2>; 4]) {
        let charts = FaceLevelOne::new(s, face);
        let h0 = s.base_level().topo.face_half_edges(face).start + corner as u32;
        let y = charts.one.corner_child[h0 as usize];
        charts.node(y).unwrap()
    }

    /// Levels 1..=levels of `s` with positions, and per level the F-face descended from
    /// cage face `face`.
    pub(super) fn f_face_chain(
        s: &SubdivSurface,
        face: usize,
        levels: usize,
    ) -> Vec<(Level, Vec<DVec3>, usize)> {
        let mut level = s.base_level().clone();
        let mut positions = s.base_positions().to_vec();
        let mut f = face;
        let mut out = Vec::new();
        for _ in 0..levels {
            let (child, stencils, origins) =
                crate::subdiv::doo_sabin::refine_traced(&level, s.crease_method(), "chain")
                    .unwrap();
            positions = stencils.apply(&positions);
            f = origins
                .iter()
                .position(|o| *o == FaceOrigin::Face(f as u32))
                .unwrap();
            level = child;
            out.push((level.clone(), positions.clone(), f));
        }
        out
    }

    /// Whether `face` is a face of `level` (as a cyclic sequence of positions, either
    /// start) to `tol`.
    fn is_face_of(level: &Level, positions: &[DVec3], face: &[DVec3], tol: f64) -> bool {
        let t = &level.topo;
        (0..t.face_count()).any(|g| {
            let verts = t.face(g);
            verts.len() == face.len()
                && (0..verts.len()).any(|k| {
                    (0..verts.len()).all(|i| {
                        positions[verts[(k + i) % verts.len()] as usize].distance(face[i]) < tol
                    })
                })
        })
    }

    /// Position on a chain node (node parameter `st`, F-corner at (1, 1)): refined
    /// towards the F-face while `st` lies in its quadrant, then the ordinary feature node
    /// holding it. `None` at the F-corner itself (no anchor).
    fn eval_chain(root: &FeatureStar, mut st: DVec2, max_chain: usize) -> Option<DVec3> {
        let mut star = root.clone();
        for level in 0..max_chain {
            let (k, child_st, _) = pick_quadrant(st);
            let child = feature_child(&star, k)?;
            if k != 2 {
                assert!(
                    feature_star_supported(&child),
                    "child {k} at chain level {level}"
                );
                return eval_feature(&child, child_st, MAX_DEPTH - level - 1).map(|r| r.0);
            }
            star = child;
            st = child_st;
        }
        None
    }

    /// The F-ward refinement of the chain node is `doo_sabin::refine`'s: at levels 1..9
    /// the node's four faces are faces of the refined cage (to 1e-12 of its size), the
    /// F-face the one descended from the cage face, with 2^L + 3 corners; its other
    /// three children are ordinary feature nodes (every face anchored).
    #[test]
    fn chain_node_refines_as_the_cage() {
        for (name, face, corner) in [("grid_wavy_edge_only", 0, 2)] {
            let s = surface(name);
            let (mut star, params) = node_of(&s, face, corner);
            assert!(params[0].is_some() && params[1].is_some() && params[3].is_some());
            assert!(params[2].is_none(), "{name}: the F-face has no anchor");
            let chain = f_face_chain(&s, face, 9);
            for (l, (level, positions, f)) in chain.iter().enumerate() {
                let f_face: Vec<DVec3> = level
                    .topo
                    .face(*f)
                    .iter()
                    .map(|&v| positions[v as usize])
                    .collect();
                assert_eq!(
                    star[2].p.len(),
                    (1 << (l + 1)) + 3,
                    "{name} level {}",
                    l + 1
                );
                assert_eq!(f_face.len(), star[2].p.len());
                for (k, g) in star.iter().enumerate() {
                    assert!(
                        is_face_of(level, positions, &g.p, 1e-12),
                        "{name} level {} face {k}",
                        l + 1
                    );
                }
                for k in [0, 1, 3] {
                    assert!(feature_star_supported(&feature_child(&star, k).unwrap()));
                }
                star = feature_child(&star, 2).unwrap();
            }
        }
    }

    /// The F-faces of one-face-sector faces next to smooth faces refine as
    /// `doo_sabin::refine`'s ([`f_face_corners`]): from level 1, the grid corners of
    /// grid_wavy_edge_only (a sharp chain and one smooth corner) and the corner triangles
    /// of grid_tris_edge_only (a sharp chain closed by one smooth edge) are the F-faces
    /// of the refined cage at levels 1..8, to 1e-12.
    #[test]
    fn sharp_chain_f_faces_refine_as_the_cage() {
        for (name, faces) in [
            ("grid_wavy_edge_only", vec![0, 3, 12, 15]),
            ("grid_tris_edge_only", vec![6, 25]),
        ] {
            let s = surface(name);
            let charts = FaceLevelOne::new(&s, 0);
            for face in faces {
                let chain = f_face_chain(&s, face, 8);
                let (level, _, g) = &chain[0];
                let first = level.topo.face(*g)[0];
                let (mut f, _) = charts.face_at(*g, first);
                assert!(
                    f.sharp.iter().filter(|&&x| x).count() >= 3,
                    "{name} face {face}"
                );
                for (l, (level, positions, g)) in chain.iter().enumerate() {
                    let refined: Vec<DVec3> = level
                        .topo
                        .face(*g)
                        .iter()
                        .map(|&v| positions[v as usize])
                        .collect();
                    let n = refined.len();
                    let same = f.p.len() == n
                        && (0..n)
                            .any(|k| (0..n).all(|i| f.p[i].distance(refined[(k + i) % n]) < 1e-12));
                    assert!(same, "{name} face {face} level {}", l + 1);
                    let (corners, sharp) = f_face_corners(&f);
                    f = feature_face(&corners, &sharp);
                }
            }
        }
    }

    /// The limit points a refined level knows exactly (the cage has no corner vertex):
    /// centroids of faces without sharp edges, midpoints of sharp edges.
    fn known_limit_points(level: &Level, positions: &[DVec3]) -> Vec<DVec3> {
        let t = &level.topo;
        let mut known = Vec::new();
        for f in 0..t.face_count() {
            if !t
                .face_edges(f)
                .any(|e| level.edge_sharpness[e as usize] > 0.0)
            {
                let p: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                known.push(centroid(&p));
            }
        }
        for e in 0..t.edge_count() as u32 {
            if level.edge_sharpness[e as usize] > 0.0 {
                let [a, b] = t.edge_vertices(e);
                known.push((positions[a as usize] + positions[b as usize]) * 0.5);
            }
        }
        known
    }

    /// Why the chain node alone covers no face ([`ChainCorner`] stops following it
    /// 2^(1−L₀) from its F-corner): towards its F-corner the surface does not
    /// converge. On the node's diagonal, the points at node distance 0.5625·2⁻ᵐ and
    /// 0.875·2⁻ᵐ (dyadic points, which are limit points the refinement knows exactly, as
    /// [`chain_node_dyadic_points_are_known_limit_points`] checks at levels 2..5) converge each by about ½ per
    /// level for m = 10..14, but to two points about 1.5e-3 apart.
    #[test]
    fn chain_node_does_not_converge_at_its_f_corner() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        let diagonal = |phase: f64| -> Vec<DVec3> {
            (10..=14)
                .map(|m| {
                    let st = DVec2::ONE - DVec2::ONE * (phase * 0.5f64.powi(m));
                    eval_chain(&root, st, 16).unwrap()
                })
                .collect()
        };
        let (near, far) = (diagonal(0.5625), diagonal(0.875));
        let step = |v: &[DVec3], k: usize| v[k].distance(v[k - 1]);
        for k in 2..near.len() {
            assert!(step(&near, k) < 0.6 * step(&near, k - 1));
            assert!(step(&far, k) < 0.6 * step(&far, k - 1));
        }
        let last = near.len() - 1;
        let apart = near[last].distance(far[last]);
        let moving = step(&near, last).max(step(&far, last));
        eprintln!(
            "diagonal at m = 14: at 0.5625 {:?}, at 0.875 {:?}, apart {apart:.3e}; last steps {:.3e}, {:.3e}",
            near[last],
            far[last],
            step(&near, last),
            step(&far, last)
        );
        assert!(apart > 20.0 * moving, "{apart:e} against {moving:e}");
    }

    /// Off its F-corner the chain node is exact: at levels 2..5 of grid_wavy_edge_only
    /// every point of its dyadic grid (node parameters i/2^(L−1), j/2^(L−1)) but the
    /// F-corner is a limit point the refinement knows exactly (centroid of a face with
    /// smooth corners, midpoint of a sharp edge).
    #[test]
    fn chain_node_dyadic_points_are_known_limit_points() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        let diag = 4.0 * 2f64.sqrt();
        let mut worst = 0.0f64;
        for (l, (level, positions, _)) in f_face_chain(&s, 0, 5).iter().enumerate().skip(1) {
            let known = known_limit_points(level, positions);
            let steps = 1 << l;
            for i in 0..=steps {
                for j in 0..=steps {
                    if i == steps && j == steps {
                        continue;
                    }
                    let st = DVec2::new(i as f64, j as f64) / steps as f64;
                    let p = eval_chain(&root, st, 12).unwrap();
                    let d = known
                        .iter()
                        .map(|k| k.distance(p))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d / diag);
                    assert!(d < 1e-10 * diag, "level {} at {st:?}: {d:e}", l + 1);
                }
            }
        }
        eprintln!("chain node dyadic points: worst {worst:e} of the diagonal");
    }

    /// Measurements for docs/tessellation.md ("Not done"): the chain's smooth corner X_L,
    /// the E-anchors, the F-face's flatness, and the surface along rays into the
    /// F-corner of the node parameter.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_node_measurements() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        let mut star = root.clone();
        for l in 1..=20 {
            let f = &star[2];
            let c = centroid(&f.p);
            let newell: DVec3 = (0..f.p.len())
                .map(|k| (f.p[k] - c).cross(f.p[(k + 1) % f.p.len()] - c))
                .sum();
            let nrm = newell.normalize();
            let flat =
                f.p.iter()
                    .map(|p| (*p - c).dot(nrm).abs())
                    .fold(0.0, f64::max);
            eprintln!(
                "L {l:2}: X {:?} E_lead {:?} E_trail {:?} flat {flat:.2e} V-anchor {:?}",
                f.p[0],
                feature_anchor(&star[1]).unwrap(),
                feature_anchor(&star[3]).unwrap(),
                feature_anchor(&star[0]).unwrap()
            );
            star = feature_child(&star, 2).unwrap();
        }
        // The V-face of X_L: its size (largest distance of a corner from its centroid).
        let mut star = root.clone();
        for l in 1..=16 {
            let v = &star[0];
            let c = centroid(&v.p);
            let size = v.p.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
            let e = &star[1];
            let ce = centroid(&e.p);
            let e_size = e.p.iter().map(|p| p.distance(ce)).fold(0.0, f64::max);
            eprintln!("L {l:2}: V-face size {size:.4e}, E_lead size {e_size:.4e}");
            star = feature_child(&star, 2).unwrap();
        }
        // At level 17: the plane of the F-face; every face of the node against it, and
        // the node's patch over its outer annulus (children 0, 1, 3) against it and
        // against the polyline m0–X–m3.
        let f = &star[2];
        let c = centroid(&f.p);
        let nrm = newell_normal(&f.p, c).normalize();
        for (k, g) in star.iter().enumerate() {
            let off =
                g.p.iter()
                    .map(|p| (*p - c).dot(nrm).abs())
                    .fold(0.0, f64::max);
            eprintln!(
                "L 17 face {k}: {} corners, off the F-plane {off:.3e}: {:?}",
                g.p.len(),
                if g.p.len() < 6 { g.p.clone() } else { vec![] }
            );
        }
        let x = f.p[0];
        let (m0, m3) = (f.p[f.p.len() - 1], f.p[1]);
        eprintln!("X {x:?} m0 {m0:?} m3 {m3:?}");
        let seg = |p: DVec3, a: DVec3, b: DVec3| {
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            p.distance(a + (b - a) * t)
        };
        let (mut lo, mut hi, mut plane) = (f64::INFINITY, 0.0f64, 0.0f64);
        for i in 0..=20 {
            for j in 0..=20 {
                let st = DVec2::new(i as f64, j as f64) / 20.0;
                if st.min_element() >= 0.5 {
                    continue;
                }
                let (p, ..) = {
                    let (k, child_st, _) = pick_quadrant(st);
                    let child = feature_child(&star, k).unwrap();
                    eval_feature(&child, child_st, 8).unwrap()
                };
                let d = seg(p, m0, x).min(seg(p, x, m3));
                lo = lo.min(d);
                hi = hi.max(d);
                plane = plane.max((p - c).dot(nrm).abs());
            }
        }
        eprintln!(
            "annulus at L 17: distance to m0-X-m3 {lo:.3e}..{hi:.3e}, off the F-plane {plane:.3e}"
        );
        // Along the diagonal at two fractions of each level: do the limits agree?
        for rho in [0.55f64, 0.7, 0.85, 1.0] {
            let mut p = DVec3::ZERO;
            for m in 1..=18 {
                p = eval_chain(&root, DVec2::ONE - DVec2::ONE * (rho * 0.5f64.powi(m)), 22)
                    .unwrap();
            }
            eprintln!("diagonal at rho {rho}: {p:?}");
        }
        // Along rays into the F-corner over one level's phase (chart distance
        // r·2⁻¹² for r in [½, 1)), at two depths: the spread of the points (the
        // oscillation), and how far one level deeper moves them.
        for theta in [0.1f64, 0.25, 0.5, 0.75, 0.9] {
            let dir = DVec2::from_angle(theta * std::f64::consts::FRAC_PI_2);
            let at = |r: f64| eval_chain(&root, DVec2::ONE - dir * r, 22).unwrap();
            let pts: Vec<DVec3> = (0..32)
                .map(|k| at((0.5 + k as f64 / 64.0) * 2f64.powi(-12)))
                .collect();
            let deeper: Vec<DVec3> = (0..32)
                .map(|k| at((0.5 + k as f64 / 64.0) * 2f64.powi(-13)))
                .collect();
            let spread = pts
                .iter()
                .flat_map(|a| pts.iter().map(move |b| a.distance(*b)))
                .fold(0.0, f64::max);
            let moved = pts
                .iter()
                .zip(&deeper)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
            eprintln!("ray theta {theta}: spread over a level {spread:.3e}, one level deeper moves {moved:.3e}");
        }
        for theta in [0.0f64, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0] {
            let dir = DVec2::from_angle(theta * std::f64::consts::FRAC_PI_2);
            let mut prev = DVec3::ZERO;
            for m in 1..=16 {
                let r = 0.7 * 0.5f64.powi(m);
                let p = eval_chain(&root, DVec2::ONE - dir * r, 20).unwrap();
                eprintln!(
                    "theta {theta} r {r:.3e}: {p:?} moved {:.3e}",
                    p.distance(prev)
                );
                prev = p;
            }
        }
    }

    /// Measurement for docs/tessellation.md ("Not done"): grid_tris_edge_only's corner
    /// triangle 6. Its F-face is a sharp chain closed by one smooth edge; the face across
    /// that edge, per level: its corners along the edge (0 and 1 at the edge's ends) and
    /// across it, and its centroid.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_triangle_measurements() {
        let s = surface("grid_tris_edge_only");
        for (l, (level, positions, f)) in f_face_chain(&s, 6, 9).iter().enumerate() {
            let t = &level.topo;
            let h = t
                .face_half_edges(*f)
                .find(|&h| level.edge_sharpness[t.half_edge(h).edge as usize] == 0.0)
                .unwrap();
            let (a, b) = (
                positions[t.half_edge(h).origin as usize],
                positions[t.half_edge(t.next(h)).origin as usize],
            );
            let across = t.half_edge(h).face;
            let twin = t.half_edge(h).twin;
            let g = t.half_edge(twin).face as usize;
            assert_ne!(g as u32, across);
            let corners: Vec<DVec3> = t.face(g).iter().map(|&v| positions[v as usize]).collect();
            let along: Vec<String> = corners
                .iter()
                .map(|p| {
                    let u = (*p - a).dot(b - a) / (b - a).length_squared();
                    let off = (*p - a - (b - a) * u).length();
                    format!("({u:.5}, {off:.2e})")
                })
                .collect();
            let c = centroid(&corners);
            let u = (c - a).dot(b - a) / (b - a).length_squared();
            eprintln!(
                "L {}: F-face {} corners, smooth edge {a:?}-{b:?}; across: {} corners {} centroid at {u:.5}",
                l + 1,
                t.face_size(*f),
                corners.len(),
                along.join(" ")
            );
        }
    }

    /// Measurement for docs/tessellation.md ("Not done"): do the node's deeper rings stay
    /// inside the region bounded by the boundary span and the outer sides of the node's
    /// F-ward descendant at depth `l0` (the square of node distance 2^(1−l0) from the
    /// F-corner)? In the F-face's plane, for l0 = 6..14: the points of deeper rings
    /// outside that region, and how far.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_node_deeper_rings_against_a_descendant() {
        let s = surface("grid_wavy_edge_only");
        let (root, _) = node_of(&s, 0, 2);
        for l0 in [6, 8, 10, 12, 14] {
            let delta = 2f64.powi(1 - l0);
            // The F-face plane at depth 16 and a basis in it.
            let mut star = root.clone();
            for _ in 0..16 {
                star = feature_child(&star, 2).unwrap();
            }
            let f = &star[2];
            let c = centroid(&f.p);
            let nrm = newell_normal(&f.p, c).normalize();
            let e1 = (f.p[1] - c).reject_from(nrm).normalize();
            let e2 = nrm.cross(e1);
            let flat = |p: DVec3| DVec2::new((p - c).dot(e1), (p - c).dot(e2));
            // The region's boundary: node side t = 1 − δ from s = 1 to 1 − δ, then s = 1 − δ
            // from t = 1 − δ to 1 (the two outer sides, through the descendant's V-corner),
            // then the boundary span back (the cage's boundary polygon at c0, as a Bézier).
            let mut poly = Vec::new();
            let k = 400;
            for i in 0..=k {
                let tau = delta * i as f64 / k as f64;
                poly.push(flat(
                    eval_chain(&root, DVec2::new(1.0 - tau, 1.0 - delta), 24).unwrap(),
                ));
            }
            for i in 1..=k {
                let tau = delta * i as f64 / k as f64;
                poly.push(flat(
                    eval_chain(&root, DVec2::new(1.0 - delta, 1.0 - delta + tau), 24).unwrap(),
                ));
            }
            let q = s.base_positions();
            let (m0, c0, m3) = ((q[0] + q[1]) * 0.5, q[0], (q[0] + q[5]) * 0.5);
            // The span from the end near the second side's last point back to the first.
            let (first, last) = (poly[0], poly[poly.len() - 1]);
            let ends = [flat(m0), flat(m3)];
            let span: Vec<DVec2> = (0..=k)
                .map(|i| {
                    let t = i as f64 / k as f64;
                    flat(m0 * ((1.0 - t) * (1.0 - t)) + c0 * (2.0 * t * (1.0 - t)) + m3 * (t * t))
                })
                .collect();
            let span: Vec<DVec2> = if (span[0] - last).length() < (span[k] - last).length() {
                span
            } else {
                span.into_iter().rev().collect()
            };
            eprintln!(
                "ends {ends:?}, sides from {first:?} to {last:?}, span from {:?}",
                span[0]
            );
            poly.extend(span);
            let inside = |x: DVec2| {
                let mut wind = false;
                for i in 0..poly.len() {
                    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                    if (a.y > x.y) != (b.y > x.y)
                        && x.x < a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y)
                    {
                        wind = !wind;
                    }
                }
                wind
            };
            let dist = |x: DVec2| {
                (0..poly.len())
                    .map(|i| {
                        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                        let t = ((x - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                        x.distance(a + (b - a) * t)
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let (mut outside, mut worst, mut count) = (0, 0.0f64, 0);
            let mut worst_at = (DVec2::ZERO, DVec2::ZERO);
            for ring in 1..=4 {
                for phase in 0..8 {
                    let d = delta * 0.5f64.powi(ring) * (1.0 + phase as f64 / 8.0);
                    for i in 0..=40 {
                        let tau = d * i as f64 / 40.0;
                        for st in [
                            DVec2::new(1.0 - tau, 1.0 - d),
                            DVec2::new(1.0 - d, 1.0 - tau),
                        ] {
                            let x = flat(eval_chain(&root, st, 24).unwrap());
                            count += 1;
                            if !inside(x) {
                                outside += 1;
                                if dist(x) > worst {
                                    worst = dist(x);
                                    worst_at = (st, x);
                                }
                            }
                        }
                    }
                }
            }
            eprintln!(
                "deeper rings below depth {l0}: {outside} of {count} points outside, up to {worst:.3e} (node {:?}, plane {:?})",
                worst_at.0, worst_at.1
            );
        }
    }

    /// Measurement for docs/tessellation.md ("Not done"): grid_tris_edge_only's corner
    /// triangle 6, whose other two corners are crease points with sectors of three faces,
    /// face a the F-face (a sharp chain). Refined towards that F-face, the sector's
    /// m-nodes per level: the size of each face of the node's star, and its anchors.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_sector_measurements() {
        let s = surface("grid_tris_edge_only");
        let face = 6;
        let charts = FaceLevelOne::new(&s, face);
        let base = s.base_level();
        let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
        for h0 in base.topo.face_half_edges(face) {
            let Some(c) = crease_child(one, base, h0) else {
                continue;
            };
            let (f_face, h) = charts.f_face_at(c).unwrap();
            let ring = crease_sector_ring(t1, l1, f_face, h).unwrap();
            let faces: Vec<FeatureFace> = ring.iter().map(|&g| charts.face_at(g, c).0).collect();
            let chain_at = faces
                .iter()
                .position(|f| f.sharp.iter().filter(|&&x| x).count() >= 3)
                .unwrap();
            eprintln!("corner {h0}: the F-face is face {chain_at} of the sector [a, m, b]");
            let mut sector = CreaseSector {
                faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
                tri: [DVec2::ZERO, DVec2::X, DVec2::Y],
                pair: None,
            };
            for l in 2..=16 {
                let (node, at_a, at_b) = sector.children().unwrap();
                let size = |f: &FeatureFace| {
                    let c = centroid(&f.p);
                    f.p.iter().map(|p| p.distance(c)).fold(0.0, f64::max)
                };
                let sizes: Vec<String> = node
                    .star
                    .iter()
                    .map(|f| format!("{:.4e}", size(f)))
                    .collect();
                let anchors: Vec<String> = node
                    .star
                    .iter()
                    .map(|f| {
                        feature_anchor(f).map_or("-".to_string(), |a| {
                            format!("{:.5} {:.5} {:.5}", a.x, a.y, a.z)
                        })
                    })
                    .collect();
                eprintln!("  L {l}: node face sizes {sizes:?}, anchors {anchors:?}");
                sector = if chain_at == 0 { at_a } else { at_b };
            }
        }
    }
}

#[cfg(test)]
mod chain_corner_tests {
    use super::*;
    use crate::subdiv::doo_sabin::face_limit;
    use crate::subdiv::doo_sabin_eval::features::feature_sample;
    use crate::subdiv::doo_sabin_eval::smooth::centroid;
    use crate::subdiv::Scheme;

    fn surface(name: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface(name, Scheme::DooSabin)
    }

    fn chain_of(s: &SubdivSurface, face: usize, levels: usize) -> ChainCorner {
        let charts = FaceLevelOne::new(s, face);
        chain_corner(s, face, &charts, levels).unwrap()
    }

    /// The plane the chain's F-faces converge to: the Newell plane of N_24's F-face
    /// (point, unit normal), and N_L's largest distance from it for each L.
    fn limit_plane(chain: &ChainCorner, levels: usize) -> ((DVec3, DVec3), Vec<f64>) {
        let mut stars = vec![chain.node.star.clone()];
        for _ in 1..levels {
            let next = feature_child(stars.last().unwrap(), 2).unwrap();
            stars.push(next);
        }
        let f = &stars.last().unwrap()[2];
        let c = centroid(&f.p);
        let n = newell_normal(&f.p, c).normalize();
        let off = stars
            .iter()
            .map(|star| {
                star.iter()
                    .flat_map(|g| g.p.iter())
                    .map(|p| (*p - c).dot(n).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        ((c, n), off)
    }

    /// The corner faces of grid_wavy_edge_only, whose corner vertex is a boundary vertex of
    /// one face.
    const CORNER_FACES: [usize; 4] = [0, 3, 12, 15];

    /// The chart point of node offset σ' (max(σ') ≥ δ): the inverse of the ring map.
    fn chart_of(chain: &ChainCorner, sp: DVec2) -> DVec2 {
        let rho = sp.max_element();
        let r = 0.5 + (rho - chain.delta) / (2.0 * (1.0 - chain.delta));
        chain.node.at(DVec2::ONE - sp * (r / rho))
    }

    /// The limit points level `level` knows exactly (the cage has no corner vertex):
    /// centroids of faces without sharp edges, with their cos/sin-mask normals, and
    /// midpoints of sharp edges (normal `None`).
    fn known_points(s: &SubdivSurface, level: usize) -> Vec<(DVec3, Option<DVec3>)> {
        let (refined, positions) = s.refine(level);
        let t = &refined.topo;
        let sharp = |e: u32| refined.edge_sharpness[e as usize] > 0.0;
        let mut known = Vec::new();
        for f in 0..t.face_count() {
            if !t.face_edges(f).any(sharp) {
                let p: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                let (c, n) = face_limit(&p);
                known.push((c, Some(n)));
            }
        }
        for e in (0..t.edge_count() as u32).filter(|&e| sharp(e)) {
            let [a, b] = t.edge_vertices(e);
            known.push(((positions[a as usize] + positions[b as usize]) * 0.5, None));
        }
        known
    }

    /// At the parameters the chart gives them, the limit points levels 2..5 know exactly
    /// are evaluated points of the corner faces: the chain node's dyadic points (node
    /// parameters i/2^(L−1), all in the L-shaped part, through the inverse ring map) and,
    /// on the flat part's boundary, the level-L knots of the boundary spline between c₀'s
    /// knot and the edge midpoints (t = k/2^L at τ = t/(2·t_anchor)); at centroids the
    /// normal is the face's cos/sin-mask normal.
    #[test]
    fn chain_corner_known_limit_points_at_their_parameters() {
        let s = surface("grid_wavy_edge_only");
        let diag = 4.0 * 2f64.sqrt();
        let (mut worst, mut worst_angle, mut checked) = (0.0f64, 0.0f64, 0);
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            for level in 2..=5 {
                let known = known_points(&s, level);
                let mut check = |x: DVec2| {
                    let (p, du, dv, normal) = feature_sample(&s, face, None, x).unwrap();
                    let (q, n) = known
                        .iter()
                        .min_by(|a, b| a.0.distance(p).total_cmp(&b.0.distance(p)))
                        .unwrap();
                    let d = q.distance(p) / diag;
                    assert!(d < 1e-10, "face {face} level {level} at {x:?}: {d:e}");
                    worst = worst.max(d);
                    if let Some(n) = n {
                        let e = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                        let a = e.angle_between(*n);
                        assert!(a < 1e-6, "face {face} level {level} at {x:?}: {a:e} rad");
                        worst_angle = worst_angle.max(a);
                    }
                    checked += 1;
                };
                let steps = 1 << (level - 1);
                for i in 0..=steps {
                    for j in 0..=steps {
                        let sp = DVec2::new(i as f64, j as f64) / steps as f64;
                        if sp.max_element() > 0.0 {
                            check(chart_of(&chain, sp));
                        }
                    }
                }
                for k in 0..=(1 << (level - 1)) {
                    let tau = k as f64 / (1 << level) as f64 / (2.0 * chain.t_anchor);
                    for sigma in [DVec2::new(0.0, tau), DVec2::new(tau, 0.0)] {
                        check(chain.node.at(DVec2::ONE - sigma));
                    }
                }
            }
        }
        eprintln!(
            "chain corners: {checked} known limit points at their parameters, worst {worst:e} \
             of the diagonal, normals {worst_angle:e} rad"
        );
        assert!(checked > 1000);
    }

    /// The flat part lies in the limit plane of the chain's F-faces (their Newell plane at
    /// L = 24) to N_{L₀}'s distance from it (the planarity the convention states), with
    /// its normal (du × dv) on the plane's side at every point of a 64² grid, and that
    /// grid's cells are positively oriented in the plane (the radial map is one to one).
    #[test]
    fn chain_corner_flat_part_is_flat_to_the_planarity_of_its_node() {
        let s = surface("grid_wavy_edge_only");
        let diag = 4.0 * 2f64.sqrt();
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            let ((c, n), off) = limit_plane(&chain, 24);
            let stated = off[CHAIN_LEVELS - 1];
            let steps = 64;
            let at = |i: usize, j: usize| {
                let sigma =
                    DVec2::new(i as f64 + 0.13, j as f64 + 0.29) / (2.0 * steps as f64 + 1.0);
                chain.flat(sigma).unwrap()
            };
            let (mut worst, mut smallest) = (0.0f64, f64::INFINITY);
            for i in 0..=steps {
                for j in 0..=steps {
                    let (p, dx, dy) = at(i, j);
                    worst = worst.max((p - c).dot(n).abs());
                    smallest = smallest.min(dx.cross(dy).normalize().dot(n));
                }
            }
            let mut turned = 0;
            for i in 0..steps {
                for j in 0..steps {
                    let [a, b, cc, d] =
                        [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)].map(|x| x.0);
                    let area = |p: DVec3, q: DVec3, r: DVec3| (q - p).cross(r - p).dot(n);
                    let split_ac = area(a, b, cc) > 0.0 && area(a, cc, d) > 0.0;
                    let split_bd = area(a, b, d) > 0.0 && area(b, cc, d) > 0.0;
                    turned += usize::from(!split_ac && !split_bd);
                }
            }
            eprintln!(
                "face {face}: flat part {worst:.3e} from the limit plane ({:.3e} of the \
                 diagonal; N_L0 {stated:.3e}), normals at least {smallest:.9} along the \
                 plane's, {turned} turned cells",
                worst / diag
            );
            assert!(worst <= stated, "face {face}: {worst:e} against {stated:e}");
            assert!(stated / diag < 1e-8, "face {face}: {stated:e}");
            assert!(smallest > 0.999, "face {face}: {smallest}");
            assert_eq!(turned, 0, "face {face}");
        }
    }

    /// Across the chart split r = ½ the two maps meet: the flat part's boundary there is
    /// the chain node at σ' = 2δ·σ (positions to 1e-12), and the one-sided tangent planes
    /// (1e-9 of the chart inside and outside) agree, with one orientation.
    #[test]
    fn chain_corner_normals_are_continuous_across_the_split() {
        let s = surface("grid_wavy_edge_only");
        let (mut worst, mut worst_angle) = (0.0f64, 0.0f64);
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            for k in 0..=64 {
                let tau = k as f64 / 128.0;
                for sigma in [DVec2::new(0.5, tau), DVec2::new(tau, 0.5)] {
                    let flat = chain.flat(sigma).unwrap().0;
                    let ring = chain.ring(sigma * (2.0 * chain.delta)).unwrap().0;
                    worst = worst.max(flat.distance(ring));
                    let (_, ai, bi, _) = chain.at(sigma * (1.0 - 1e-9)).unwrap();
                    let (_, ao, bo, _) = chain.at(sigma * (1.0 + 1e-9)).unwrap();
                    let a = ai.cross(bi).angle_between(ao.cross(bo));

                    worst_angle = worst_angle.max(a);
                }
            }
        }
        eprintln!("chart split: maps {worst:e} apart, one-sided normals {worst_angle:e} rad");
        assert!(worst < 1e-12, "{worst:e}");
        assert!(worst_angle < 1e-4, "{worst_angle:e} rad");
    }

    /// ∂u, ∂v of the corner faces are the central differences (h = 1e-6, double
    /// precision) to 1e-6 of |∂|, on a grid over the chart off the split and the kinks
    /// (the diagonal of the L-shaped part, the quadrant's diagonals) and outside the band
    /// of the turned-over rings (max(u, v) within 2^-8 of the split).
    #[test]
    fn chain_corner_derivatives_are_the_finite_differences() {
        let s = surface("grid_wavy_edge_only");
        let h = 1e-6;
        let (mut worst, mut checked) = (0.0f64, 0);
        for face in CORNER_FACES {
            let chain = chain_of(&s, face, CHAIN_LEVELS);
            for i in 0..24 {
                for j in 0..24 {
                    let x = DVec2::new(i as f64 + 0.37, j as f64 + 0.61) / 24.0;
                    let st = chain.node.locate(x).unwrap();
                    let sigma = DVec2::ONE - st;
                    let r = sigma.max_element();
                    let d = sigma - DVec2::splat(0.25);
                    let kink = if r < 0.5 {
                        (d.x.abs() - d.y.abs()).abs() < 1e-3 || r > 0.5 - 1e-3
                    } else {
                        (sigma.x - sigma.y).abs() < 1e-3 || r < 0.5 + 0.5f64.powi(8)
                    };
                    if kink {
                        continue;
                    }
                    let (_, du, dv, _) = feature_sample(&s, face, None, x).unwrap();
                    let p = |y: DVec2| feature_sample(&s, face, None, y).unwrap().0;
                    let fu = (p(x + DVec2::X * h) - p(x - DVec2::X * h)) / (2.0 * h);
                    let fv = (p(x + DVec2::Y * h) - p(x - DVec2::Y * h)) / (2.0 * h);
                    let e = (fu - du).length() / du.length() + (fv - dv).length() / dv.length();
                    worst = worst.max(e);
                    checked += 1;
                }
            }
        }
        eprintln!(
            "chain corners: {checked} points, derivatives {worst:e} of |∂| from the differences"
        );
        assert!(checked > 1500);
        assert!(worst < 1e-6, "{worst:e}");
    }

    /// Measurements for the choice of L₀ (docs/tessellation.md, "One-face sectors next
    /// to other features"): per L₀ the build time, N_{L₀}'s distance from the limit
    /// plane, the flat part's (33² grid) and the rings' orientation against that plane.
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_corner_levels_measurements() {
        let s = surface("grid_wavy_edge_only");
        let diag = 4.0 * 2f64.sqrt();
        let deep = chain_of(&s, 0, 17);
        let ((c, n), off) = limit_plane(&deep, 24);
        for (l, o) in off.iter().enumerate() {
            eprintln!(
                "N_{}: {o:.3e} from the limit plane ({:.3e} of the diagonal)",
                l + 1,
                o / diag
            );
        }
        for levels in 2..13 {
            let charts = FaceLevelOne::new(&s, 0);
            assert!(chain_corner(&s, 0, &charts, levels).is_none(), "{levels}");
        }
        for levels in [13, 14, 15, 17, 20] {
            let started = std::time::Instant::now();
            let chain = chain_of(&s, 0, levels);
            let built = started.elapsed();
            let mut flat_off = 0.0f64;
            let mut flat_turned = 0;
            for i in 0..=32 {
                for j in 0..=32 {
                    let sigma = DVec2::new(i as f64, j as f64) / 64.0 * 0.999;
                    let (p, dx, dy) = chain.flat(sigma).unwrap();
                    flat_off = flat_off.max((p - c).dot(n).abs());
                    if dx.cross(dy).dot(n) <= 0.0 {
                        flat_turned += 1;
                    }
                }
            }
            eprintln!(
                "L0 {levels}: built in {built:?}; flat part {flat_off:.3e} from the limit plane \
                 ({:.3e} of the diagonal), {flat_turned} of 1089 samples turned",
                flat_off / diag
            );
        }
        // The rings' orientation against the plane: per ring l, the smallest n·normal over
        // samples of the ring (negative: that ring's sheet is turned over there).
        let chain = chain_of(&s, 0, 20);
        for l in 1..20 {
            let mut plane = 0.0f64;
            let mut lowest = f64::INFINITY;
            let mut below = 0;
            let mut count = 0;
            for a in 0..16 {
                for b in 0..=32 {
                    let rho = 0.5f64.powi(l) * (1.0 + a as f64 / 16.0);
                    let tau = rho * b as f64 / 32.0;
                    for sp in [DVec2::new(rho, tau), DVec2::new(tau, rho)] {
                        let (p, dx, dy, _) = chain.ring(sp).unwrap();
                        plane = plane.max((p - c).dot(n).abs());
                        // σ' is the node offset: d/dσ' turns the orientation of (s, t) twice.
                        let d = dx.cross(dy).normalize().dot(n);
                        lowest = lowest.min(d);
                        below += usize::from(d < 0.0);
                        count += 1;
                    }
                }
            }
            eprintln!(
                "ring {l}: n·normal ≥ {lowest:.4}, {below} of {count} samples below 0; \
                 {plane:.3e} from the limit plane"
            );
        }
    }
}

#[cfg(test)]
mod chain_triangle_tests {
    use super::*;
    use crate::subdiv::doo_sabin::face_limit;
    use crate::subdiv::doo_sabin_eval::features::{
        cover_sample, feature_anchor, feature_cover_memo, FeatureCover,
    };
    use crate::subdiv::doo_sabin_eval::smooth::centroid;
    use crate::subdiv::Scheme;

    /// Feasibility of the quad's convention on grid_tris_edge_only's corner triangles
    /// (docs/tessellation.md, "Not done"): with the F-face's parameter at the one-face
    /// sector's chart vertex c₀, the two crease sectors at the triangle's other corners
    /// tile its chart, and along the descent towards the F-face (the sector side holding
    /// it) every level's m-node is an ordinary feature node and its other child sector is
    /// supported, while the chart triangle of the descent shrinks onto c₀ by ½ per level.
    #[test]
    fn chain_triangle_sectors_tile_the_chart_and_descend_onto_the_sector_corner() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let base = s.base_level();
        for face in [6, 25] {
            let charts = FaceLevelOne::new(&s, face);
            let (one, l1, t1) = (&charts.one, &charts.one.level, &charts.one.level.topo);
            let halves: Vec<u32> = base.topo.face_half_edges(face).collect();
            let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
            let i0 = (0..3)
                .find(|&i| {
                    let h = halves[i];
                    sharp(base.topo.half_edge(h).edge)
                        && sharp(base.topo.half_edge(base.topo.prev(h)).edge)
                })
                .unwrap();
            let c0 = chart_vertex(3, i0);
            let mut area = 0.0;
            let mut sectors = Vec::new();
            for &h0 in &halves {
                let Some(c) = crease_child(one, base, h0) else {
                    continue;
                };
                let (f_face, h) = charts.f_face_at(c).unwrap();
                let ring = crease_sector_ring(t1, l1, f_face, h).unwrap();
                let mut faces = Vec::new();
                let mut tri = [DVec2::ZERO; 3];
                let mut chain_at = None;
                for (k, g) in ring.into_iter().enumerate() {
                    let (ff, param) = charts.face_at(g, c);
                    if param.is_none() {
                        chain_at = Some(k);
                    }
                    tri[k] = param.unwrap_or(c0);
                    faces.push(ff);
                }
                let sector = CreaseSector {
                    faces: [faces[0].clone(), faces[1].clone(), faces[2].clone()],
                    tri,
                    pair: None,
                };
                area += sector.area();
                sectors.push((sector, chain_at.unwrap()));
            }
            let chart_area = 1.5 * (2.0 * std::f64::consts::PI / 3.0).sin();
            eprintln!(
                "face {face}: {} sectors, area {area} of {chart_area}",
                sectors.len()
            );
            assert_eq!(sectors.len(), 2);
            assert!((area - chart_area).abs() < 1e-12);
            let cover = FeatureCover {
                sectors: sectors.iter().map(|(s, _)| s.clone()).collect(),
                ..FeatureCover::default()
            };
            assert!(cover.tiles_chart_grid(3, 47), "face {face}");
            for (mut sector, chain_at) in sectors {
                for level in 1..=16 {
                    let (node, at_a, at_b) = sector.children().unwrap();
                    assert!(
                        feature_star_supported(&node.star),
                        "face {face} level {level}"
                    );
                    let (down, other) = if chain_at == 0 {
                        (at_a, at_b)
                    } else {
                        (at_b, at_a)
                    };
                    assert!(other.supported(2), "face {face} level {level}");
                    let size = down.tri.iter().map(|p| p.distance(c0)).fold(0.0, f64::max);
                    assert!(
                        (size - 0.5f64.powi(level) * 3f64.sqrt()).abs() < 1e-9,
                        "face {face} level {level}: {size}"
                    );
                    sector = down;
                }
            }
        }
    }
    fn chain_of(s: &SubdivSurface, face: usize) -> ChainTriangle {
        let charts = FaceLevelOne::new(s, face);
        chain_triangle(s, face, &charts, CHAIN_LEVELS).unwrap()
    }

    /// The chart point of sector point y (r(y) ≥ δ): the inverse of the ring map.
    fn chart_of(chain: &ChainTriangle, y: DVec2) -> DVec2 {
        let rho = chain.r(y);
        let r = 0.5 + (rho - chain.delta) / (2.0 * (1.0 - chain.delta));
        chain.c0 + (y - chain.c0) * (r / rho)
    }

    fn sample_at(s: &SubdivSurface, face: usize, x: DVec2) -> (DVec3, DVec3, DVec3, Option<DVec3>) {
        let cover = feature_cover_memo(s, face).as_ref().unwrap();
        cover_sample(cover, x, DMat2::IDENTITY).unwrap()
    }

    /// The plane the descent's F-faces converge to (the Newell plane of the depth-24
    /// F-face) and the depth-(L₀ − 1) sector's distance from it (its faces' corners: the
    /// flat part's inner side is that sector's m-node's side).
    fn limit_plane(chain: &ChainTriangle) -> ((DVec3, DVec3), f64) {
        let (root, _) = &chain.halves[0];
        let chain_at = (0..3)
            .find(|&k| feature_anchor(&root.faces[k]).is_none())
            .unwrap();
        let mut sector = root.clone();
        let mut at_l0 = None;
        for level in 1..24 {
            if level == CHAIN_LEVELS - 1 {
                at_l0 = Some(sector.clone());
            }
            let (_, a, b) = sector.children().unwrap();
            sector = if chain_at == 0 { a } else { b };
        }
        let f = &sector.faces[chain_at];
        let c = centroid(&f.p);
        let n = newell_normal(&f.p, c).normalize();
        let off = at_l0
            .unwrap()
            .faces
            .iter()
            .flat_map(|g| g.p.iter())
            .map(|p| (*p - c).dot(n).abs())
            .fold(0.0, f64::max);
        ((c, n), off)
    }

    /// At the parameters the chart gives them (through the inverse ring map), the corners
    /// of the m-nodes of the descents' first five levels are their faces' anchors, limit
    /// points the refinement knows exactly (centroids, with their cos/sin-mask normals, or
    /// sharp-edge midpoints); on the flat part's boundary the boundary spline's level-L
    /// knots between c₀'s knot and the edge midpoints (L = 2..5) are evaluated points.
    #[test]
    fn chain_triangle_known_limit_points_at_their_parameters() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let diag = 4.0 * 2f64.sqrt();
        let (mut worst, mut worst_angle, mut checked) = (0.0f64, 0.0f64, 0);
        for face in [6, 25] {
            let chain = chain_of(&s, face);
            for (_, rings) in &chain.halves {
                for (node, _) in &rings[..5] {
                    for (k, q) in node.q.iter().enumerate() {
                        let (p, du, dv, normal) = sample_at(&s, face, chart_of(&chain, *q));
                        let f = &node.star[k];
                        let anchor = feature_anchor(f).unwrap();
                        let d = p.distance(anchor) / diag;
                        assert!(d < 1e-10, "face {face} at {q:?}: {d:e}");
                        worst = worst.max(d);
                        if !f.sharp.iter().any(|&x| x) && f.p.len() >= 3 {
                            let (_, n) = face_limit(&f.p);
                            let e = normal.unwrap_or_else(|| du.cross(dv)).normalize();
                            let a = e.angle_between(n);
                            assert!(a < 1e-6, "face {face} at {q:?}: {a:e} rad");
                            worst_angle = worst_angle.max(a);
                        }
                        checked += 1;
                    }
                }
            }
            for level in 2..=5 {
                let (refined, positions) = s.refine(level);
                let t = &refined.topo;
                let known: Vec<DVec3> = (0..t.edge_count() as u32)
                    .filter(|&e| refined.edge_sharpness[e as usize] > 0.0)
                    .map(|e| {
                        let [a, b] = t.edge_vertices(e);
                        (positions[a as usize] + positions[b as usize]) * 0.5
                    })
                    .collect();
                for k in 0..=(1 << (level - 1)) {
                    let t_edge = k as f64 / (1 << level) as f64;
                    let side = t_edge / chain.t_anchor;
                    for x in [
                        chain.m[0] + (chain.m[1] - chain.m[0]) * side,
                        chain.m[0] + (chain.m[2] - chain.m[0]) * side,
                    ] {
                        let p = sample_at(&s, face, x).0;
                        let d = known
                            .iter()
                            .map(|q| q.distance(p))
                            .fold(f64::INFINITY, f64::min);
                        assert!(
                            d < 1e-12 * diag,
                            "face {face} level {level} at {x:?}: {d:e}"
                        );
                        worst = worst.max(d / diag);
                        checked += 1;
                    }
                }
            }
        }
        eprintln!(
            "chain triangles: {checked} known limit points at their parameters, worst {worst:e} \
             of the diagonal, normals {worst_angle:e} rad"
        );
        assert!(checked > 100);
    }

    /// The flat part (a barycentric grid over its sub-triangle) lies in the limit plane of
    /// the descent's F-faces to the depth-L₀ sector's distance from it, with its normal on
    /// the plane's side, and the grid's cells are positively oriented (one to one). Across
    /// the split r = ½ the flat part's boundary is the sectors at c₀ + (x − c₀)·2δ, and the
    /// one-sided tangent planes (1e-9 of the chart either side) agree.
    #[test]
    fn chain_triangle_flat_part_and_split() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let diag = 4.0 * 2f64.sqrt();
        for face in [6, 25] {
            let chain = chain_of(&s, face);
            let ((c, n), stated) = limit_plane(&chain);
            let steps = 64;
            let at = |i: usize, j: usize| {
                let (a, b) = (
                    (i as f64 + 0.13) / (steps as f64 + 1.0),
                    (j as f64 + 0.29) / (steps as f64 + 1.0),
                );
                let x = chain.m[0]
                    + (chain.m[1] - chain.m[0]) * a
                    + (chain.m[2] - chain.m[0]) * (b * (1.0 - a));
                chain.flat(x).unwrap()
            };
            let (mut worst, mut smallest, mut turned) = (0.0f64, f64::INFINITY, 0);
            for i in 0..=steps {
                for j in 0..=steps {
                    let (p, dx, dy) = at(i, j);
                    worst = worst.max((p - c).dot(n).abs());
                    smallest = smallest.min(dx.cross(dy).normalize().dot(n));
                }
            }
            for i in 0..steps {
                for j in 0..steps {
                    let [a, b, cc, d] =
                        [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)].map(|x| x.0);
                    let area = |p: DVec3, q: DVec3, r: DVec3| (q - p).cross(r - p).dot(n);
                    let split_ac = area(a, b, cc) > 0.0 && area(a, cc, d) > 0.0;
                    let split_bd = area(a, b, d) > 0.0 && area(b, cc, d) > 0.0;
                    turned += usize::from(!split_ac && !split_bd);
                }
            }
            let (mut apart, mut angle) = (0.0f64, 0.0f64);
            for k in 0..=64 {
                let x = chain.m[1] + (chain.m[2] - chain.m[1]) * (k as f64 / 64.0);
                let flat = chain.flat(x).unwrap().0;
                let ring = chain
                    .ring(chain.c0 + (x - chain.c0) * (2.0 * chain.delta))
                    .unwrap()
                    .0;
                apart = apart.max(flat.distance(ring));
                let inside = chain.c0 + (x - chain.c0) * (1.0 - 1e-9);
                let outside = chain.c0 + (x - chain.c0) * (1.0 + 1e-9);
                let (_, ai, bi, _) = sample_at(&s, face, inside);
                let (_, ao, bo, _) = sample_at(&s, face, outside);
                angle = angle.max(ai.cross(bi).angle_between(ao.cross(bo)));
            }
            eprintln!(
                "face {face}: flat part {worst:.3e} from the limit plane ({:.3e} of the diagonal; \
                 depth-L0 sector {stated:.3e}), normals at least {smallest:.9} along the plane's, \
                 {turned} turned cells; split: {apart:e} apart, one-sided normals {angle:e} rad",
                worst / diag
            );
            assert!(worst <= stated, "face {face}: {worst:e} against {stated:e}");
            assert!(stated / diag < 1e-8, "face {face}: {stated:e}");
            assert!(smallest > 0.999, "face {face}: {smallest}");
            assert_eq!(turned, 0, "face {face}");
            assert!(apart < 1e-12, "face {face}: {apart:e}");
            assert!(angle < 1e-4, "face {face}: {angle:e} rad");
        }
    }

    /// ∂x, ∂y (chart) of the corner triangles are the central differences (h = 1e-6) to
    /// 1e-5 of |∂| on a grid over the chart, off the split, the kinks (the median from c₀,
    /// the flat part's lines to its centroid) and the band of the turned-over levels.
    #[test]
    fn chain_triangle_derivatives_are_the_finite_differences() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let h = 1e-6;
        let (mut worst, mut checked) = (0.0f64, 0);
        for face in [6, 25] {
            let chain = chain_of(&s, face);
            let g = (chain.m[0] + chain.m[1] + chain.m[2]) / 3.0;
            let c1 = chain.m[1] * 2.0 - chain.c0;
            let c2 = chain.m[2] * 2.0 - chain.c0;
            let median = (c1 + c2) * 0.5 - chain.c0;
            let off_line =
                |x: DVec2, a: DVec2, d: DVec2| (x - a).perp_dot(d.normalize()).abs() > 1e-3;
            for i in 0..30 {
                for j in 0..30 {
                    let (a, b) = ((i as f64 + 0.37) / 30.0, (j as f64 + 0.61) / 30.0);
                    let x = chain.c0 + (c1 - chain.c0) * a + (c2 - chain.c0) * (b * (1.0 - a));
                    let r = chain.r(x);
                    let ok = if r < 0.5 {
                        r < 0.5 - 1e-3 && (0..3).all(|k| off_line(x, g, chain.m[k] - g))
                    } else {
                        r > 0.5 + 0.5f64.powi(8) && off_line(x, chain.c0, median) && r < 1.0 - 1e-3
                    };
                    if !ok {
                        continue;
                    }
                    let (_, dx, dy, _) = sample_at(&s, face, x);
                    let p = |y: DVec2| sample_at(&s, face, y).0;
                    let fx = (p(x + DVec2::X * h) - p(x - DVec2::X * h)) / (2.0 * h);
                    let fy = (p(x + DVec2::Y * h) - p(x - DVec2::Y * h)) / (2.0 * h);
                    let e = (fx - dx).length() / dx.length() + (fy - dy).length() / dy.length();
                    worst = worst.max(e);
                    checked += 1;
                }
            }
        }
        eprintln!(
            "chain triangles: {checked} points, derivatives {worst:e} of |∂| from the differences"
        );
        assert!(checked > 300);
        // The floor of the differences: positions are smooth to about 1e-12 here (the
        // error grows to 7e-5 at h = 1e-7), and the bend next to the split is steep.
        assert!(worst < 1e-5, "{worst:e}");
    }
}

#[cfg(test)]
mod chain_triangle_measurements {
    use super::*;
    use crate::subdiv::doo_sabin_eval::features::feature_anchor;
    use crate::subdiv::doo_sabin_eval::smooth::centroid;
    use crate::subdiv::Scheme;

    /// Measurements for docs/tessellation.md ("One-face sectors next to other features"):
    /// on grid_tris_edge_only's face 6, the descent's sectors' distance from the limit
    /// plane per level, the sign of the rings' normals against it, and the build time per
    /// L₀ (refused from 19 on).
    #[test]
    #[ignore = "a measurement: run with --ignored --nocapture"]
    fn chain_triangle_levels_measurements() {
        let s = crate::subdiv::surface::corpus_surface("grid_tris_edge_only", Scheme::DooSabin);
        let charts = FaceLevelOne::new(&s, 6);
        let chain = chain_triangle(&s, 6, &charts, 17).unwrap();
        let (root, _) = &chain.halves[0];
        let chain_at = (0..3)
            .find(|&k| feature_anchor(&root.faces[k]).is_none())
            .unwrap();
        let mut sector = root.clone();
        let mut offs = Vec::new();
        for _ in 1..24 {
            offs.push(
                sector
                    .faces
                    .iter()
                    .flat_map(|g| g.p.clone())
                    .collect::<Vec<_>>(),
            );
            let (_, a, b) = sector.children().unwrap();
            sector = if chain_at == 0 { a } else { b };
        }
        let f = &sector.faces[chain_at];
        let c = centroid(&f.p);
        let n = newell_normal(&f.p, c).normalize();
        for (l, pts) in offs.iter().enumerate() {
            let off = pts
                .iter()
                .map(|p| (*p - c).dot(n).abs())
                .fold(0.0, f64::max);
            eprintln!("sector {}: {off:.3e}", l + 1);
        }
        let c1 = chain.m[1] * 2.0 - chain.c0;
        let c2 = chain.m[2] * 2.0 - chain.c0;
        for l in 1..17 {
            let (mut below, mut count) = (0, 0);
            for a in 0..16 {
                for b in 0..=32 {
                    let rho = 0.5f64.powi(l) * (1.0 + a as f64 / 16.0);
                    let w = b as f64 / 32.0;
                    let y = chain.c0 + ((c1 - chain.c0) * (1.0 - w) + (c2 - chain.c0) * w) * rho;
                    let (_, dx, dy, _) = chain.ring(y).unwrap();
                    below += usize::from(dx.cross(dy).normalize().dot(n) < 0.0);
                    count += 1;
                }
            }
            eprintln!("ring {l}: {below} of {count} below 0");
        }
        for levels in [13, 15, 17, 18, 19, 20] {
            let t = std::time::Instant::now();
            let ok = chain_triangle(&s, 6, &charts, levels).is_some();
            eprintln!("L0 {levels}: {ok} built in {:?}", t.elapsed());
        }
    }
}

/// A sharp chain that turns inside a face and ends in darts (docs/tessellation.md,
/// "L-shaped chain ends"): grid_quads and grid_wavy with `t crease 3/1/0 7 12 13 inf`
/// (the corner face 6 = (7, 8, 13, 12): a one-face sector at 12, darts at 7 and 13, a
/// smooth corner at 8), and the cube with two or three edges of its top loop sharp. What
/// `SubdivSurface::refine` makes of the corner face, its darts' side faces and its smooth
/// corner, levels 1–8.
#[cfg(test)]
mod l_shape_measurements {
    use super::*;
    use crate::subdiv::doo_sabin_eval::features::{
        f_face_corners, feature_face, CornerKind, FeatureFace,
    };
    use crate::subdiv::doo_sabin_eval::smooth::{centroid, corner_point};
    use crate::subdiv::level::Level;
    use crate::subdiv::{Options, Scheme};

    /// The bounding-box diagonal of the cage's points: the scale of the distances here.
    fn cage_diagonal(s: &SubdivSurface) -> f64 {
        let p = s.base_positions();
        let (lo, hi) = p
            .iter()
            .fold((p[0], p[0]), |(lo, hi), q| (lo.min(*q), hi.max(*q)));
        lo.distance(hi)
    }

    fn with_tags(name: &str, tags: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin))
    }

    fn edge_between(level: &Level, f: usize, p: u32, q: u32) -> u32 {
        level
            .topo
            .face_edges(f)
            .find(|&e| {
                let [a, b] = level.topo.edge_vertices(e);
                (a, b) == (p, q) || (a, b) == (q, p)
            })
            .unwrap()
    }

    /// Face `f` of `level` as a feature face starting at its corner `start`.
    fn feature_of(level: &Level, positions: &[DVec3], f: usize, start: usize) -> FeatureFace {
        let vs = level.topo.face(f);
        let n = vs.len();
        let at = |i: usize| vs[(start + i) % n];
        FeatureFace {
            p: (0..n).map(|i| positions[at(i) as usize]).collect(),
            pinned: (0..n)
                .map(|i| level.rule[at(i) as usize] == Rule::Corner)
                .collect(),
            sharp: (0..n)
                .map(|i| {
                    let e = edge_between(level, f, at(i), at(i + 1));
                    level.edge_sharpness[e as usize] > 0.0
                })
                .collect(),
        }
    }

    /// The largest distance between two of `p`'s points (beyond 64 points, of every
    /// (n/64)-th point and the corners of the chain's ends).
    fn size(p: &[DVec3]) -> f64 {
        let some: Vec<DVec3> = if p.len() > 64 {
            let step = p.len() / 64;
            p.iter()
                .step_by(step)
                .chain(&p[p.len() - 4..])
                .copied()
                .collect()
        } else {
            p.to_vec()
        };
        some.iter()
            .flat_map(|a| some.iter().map(move |b| a.distance(*b)))
            .fold(0.0, f64::max)
    }

    fn off_plane(p: &[DVec3]) -> f64 {
        let c = centroid(p);
        let n = newell_normal(p, c).normalize();
        p.iter().map(|q| (*q - c).dot(n).abs()).fold(0.0, f64::max)
    }

    /// The faces of `level` holding vertex `v`, with `v`'s corner index in each.
    fn faces_at(level: &Level, v: u32) -> Vec<(usize, usize)> {
        let t = &level.topo;
        (0..t.face_count())
            .filter_map(|f| t.face(f).iter().position(|&w| w == v).map(|k| (f, k)))
            .collect()
    }

    /// Where each corner of `f` lands among its F-face's corners (`f_face_corners`): a
    /// one-face sector's corner adds one before it.
    fn child_index(f: &FeatureFace) -> Vec<usize> {
        let n = f.p.len();
        let mut index = Vec::with_capacity(n);
        let mut k = 0;
        for t in 0..n {
            let one_face = f.sharp[t] && f.sharp[(t + n - 1) % n] && !f.pinned[t];
            index.push(if one_face { k + 1 } else { k });
            k += if one_face { 2 } else { 1 };
        }
        index
    }

    /// The corner face's child predicted from the corner face `f` and the side faces at
    /// its dart corners (`sides[i]`: the side face at corner i starting at the dart):
    /// the feature rules (`f_face_corners`) but at a dart corner, whose child is the dart
    /// point, the mean of the corner face's and the side face's smooth corner points.
    fn predicted_child(f: &FeatureFace, sides: &[(usize, FeatureFace)]) -> FeatureFace {
        let (mut corners, sharp) = f_face_corners(f);
        let index = child_index(f);
        for (i, side) in sides {
            let dart = (corner_point(&f.p, *i) + corner_point(&side.p, 0)) * 0.5;
            corners[index[*i]] = (dart, CornerKind::Crease);
        }
        feature_face(&corners, &sharp)
    }

    fn same_cycle(a: &[DVec3], b: &[DVec3], tol: f64) -> bool {
        a.len() == b.len()
            && (0..a.len()).any(|k| (0..a.len()).all(|i| a[i].distance(b[(k + i) % b.len()]) < tol))
    }

    /// The corner face, its darts' indices and their side faces (each from the dart), one
    /// level on: the corner face by [`predicted_child`], each side face by the feature rules
    /// (the crease point ¾–¼ at the chain's next vertex) but at the dart, whose child is
    /// the same dart point.
    fn triple_child(
        f: &FeatureFace,
        sides: &[(usize, FeatureFace)],
    ) -> (FeatureFace, Vec<(usize, FeatureFace)>) {
        let child = predicted_child(f, sides);
        let index = child_index(f);
        let new_sides = sides
            .iter()
            .map(|(i, b)| {
                let (mut corners, sharp) = f_face_corners(b);
                let dart = (corner_point(&f.p, *i) + corner_point(&b.p, 0)) * 0.5;
                corners[0] = (dart, CornerKind::Crease);
                (index[*i], feature_face(&corners, &sharp))
            })
            .collect();
        (child, new_sides)
    }

    /// The side face at each dart corner of face `f` of `level` (the other face of the
    /// dart's sharp edge, from the dart), as `(corner of f, side face)`.
    fn sides_of(level: &Level, positions: &[DVec3], f: usize) -> Vec<(usize, FeatureFace)> {
        let t = &level.topo;
        let vs = t.face(f);
        (0..vs.len())
            .filter(|&i| level.rule[vs[i] as usize] == Rule::Dart)
            .map(|i| {
                let d = vs[i];
                let e = *t
                    .vertex_edges(d)
                    .iter()
                    .find(|&&e| level.edge_sharpness[e as usize] > 0.0)
                    .unwrap();
                let g = t.edge_faces(e).find(|&g| g as usize != f).unwrap() as usize;
                let k = t.face(g).iter().position(|&w| w == d).unwrap();
                (i, feature_of(level, positions, g, k))
            })
            .collect()
    }

    /// The largest eigenvalue of a non-negative 4 × 4 matrix (power iteration).
    fn perron_root(m: [[f64; 4]; 4]) -> f64 {
        let mut x = [1.0f64; 4];
        let mut root = 0.0;
        for _ in 0..2000 {
            let y: Vec<f64> = (0..4)
                .map(|i| (0..4).map(|j| m[i][j] * x[j]).sum())
                .collect();
            root = y.iter().sum::<f64>() / x.iter().sum::<f64>();
            let norm: f64 = y.iter().sum();
            x = [y[0] / norm, y[1] / norm, y[2] / norm, y[3] / norm];
        }
        root
    }

    /// The dart's local map once the corner face is large (docs/tessellation.md,
    /// "L-shaped chain ends"): (d, c, y₁, y₂) − G, the side face (d, c, y₁, y₂); the dart
    /// point ½(¼d + 9/16 d + 3/16 (c + y₂) + 1/16 y₁), the chain's next point ¾c + ¼d, the
    /// side face's smooth corner points.
    const L_DART_MAP: [[f64; 4]; 4] = [
        [13.0 / 32.0, 3.0 / 32.0, 1.0 / 32.0, 3.0 / 32.0],
        [0.25, 0.75, 0.0, 0.0],
        [1.0 / 16.0, 3.0 / 16.0, 9.0 / 16.0, 3.0 / 16.0],
        [3.0 / 16.0, 1.0 / 16.0, 3.0 / 16.0, 9.0 / 16.0],
    ];

    /// The same where the end face (d, q, p, c) has the boundary edge q–p opposite the
    /// end edge: its d row takes 9/16 d + 3/16 c + 3/32 y₁ + 1/32 y₂ (and 3/32 q + 1/32 p,
    /// which converge to the boundary edge's midpoint).
    const BOUNDARY_DART_MAP: [[f64; 4]; 4] = [
        [9.0 / 16.0, 3.0 / 16.0, 3.0 / 32.0, 1.0 / 32.0],
        [0.25, 0.75, 0.0, 0.0],
        [3.0 / 16.0, 1.0 / 16.0, 9.0 / 16.0, 3.0 / 16.0],
        [1.0 / 16.0, 3.0 / 16.0, 3.0 / 16.0, 9.0 / 16.0],
    ];

    #[test]
    fn l_shape_dart_maps_have_the_documented_rates() {
        let poly = |c: [f64; 5], x: f64| c.iter().fold(0.0, |acc, &k| acc * x + k);
        let l = perron_root(L_DART_MAP);
        assert!((l - 0.888042).abs() < 1e-6, "{l}");
        assert!(poly([1024.0, -2336.0, 1888.0, -636.0, 75.0], l).abs() < 1e-9);
        let b = perron_root(BOUNDARY_DART_MAP);
        assert!((b - 0.956154).abs() < 1e-6, "{b}");
        assert!(poly([1024.0, -2496.0, 2164.0, -789.0, 102.0], b).abs() < 1e-9);
    }

    /// Run with `cargo test --release --lib l_shape_measured -- --ignored --nocapture`.
    /// What it asserts is in docs/tessellation.md, "L-shaped chain ends".
    #[test]
    #[ignore = "measurement"]
    fn l_shape_measured() {
        for (name, tags, face, edges) in [
            ("grid_quads", "t crease 3/1/0 7 12 13 inf\n", 6usize, 2usize),
            ("grid_wavy", "t crease 3/1/0 7 12 13 inf\n", 6, 2),
            ("cube", "t crease 3/1/0 4 5 6 inf\n", 1, 2),
            ("cube", "t crease 4/1/0 4 5 6 7 inf\n", 1, 3),
        ] {
            let s = with_tags(name, tags);
            let diag = cage_diagonal(&s);
            eprintln!("{name} {}: corner face {face}", tags.trim());
            assert!(!s.has_exact_evaluation());
            // Levels 1–7 by `refine`: the corner face's F-faces, the faces at its darts
            // and at its smooth corner, and the closed recursion of the corner face with
            // its two side faces against them.
            let levels = 7;
            let chain = super::chain_tests::f_face_chain(&s, face, levels);
            let mut predicted: Option<FeatureFace> = None;
            let mut near = (Vec::new(), Vec::new());
            for (l, (level, positions, f)) in (1..=levels).zip(&chain) {
                let (level, positions, f) = (level, positions.as_slice(), *f);
                let t = &level.topo;
                let vs = t.face(f).to_vec();
                let n = vs.len();
                let ff = feature_of(level, positions, f, 0);
                let corners = if edges == 2 {
                    (1 << l) + 3
                } else {
                    (1 << (l + 1)) + 2
                };
                assert_eq!(n, corners, "level {l}");
                if let Some(p) = &predicted {
                    assert!(same_cycle(&p.p, &ff.p, 1e-12 * diag), "level {l}");
                }
                let sides = sides_of(level, positions, f);
                assert_eq!(sides.len(), 2);
                let largest = |v: u32| {
                    faces_at(level, v)
                        .iter()
                        .filter(|&&(g, _)| g != f)
                        .map(|&(g, _)| {
                            let p: Vec<DVec3> =
                                t.face(g).iter().map(|&w| positions[w as usize]).collect();
                            size(&p) / diag
                        })
                        .fold(0.0, f64::max)
                };
                let at_darts = largest(vs[sides[0].0]).max(largest(vs[sides[1].0]));
                let xs: Vec<usize> = (0..n)
                    .filter(|&i| !ff.sharp[i] && !ff.sharp[(i + n - 1) % n])
                    .collect();
                let at_x = xs.iter().map(|&i| largest(vs[i])).fold(0.0, f64::max);
                eprintln!(
                    "  L {l}: {n} corners, size {:.4}; largest face at the darts {at_darts:.4e}, at the smooth corner {at_x:.4e}",
                    size(&ff.p) / diag
                );
                near.0.push(at_darts);
                near.1.push(at_x);
                predicted = Some(predicted_child(&ff, &sides));
                if l == levels {
                    // Everything at the darts (and at the smooth corner, where there is
                    // one) shrinks, by about 0.87–0.89 per level at the end.
                    for v in [&near.0, &near.1] {
                        if v[levels - 1] > 0.0 {
                            let ratio = v[levels - 1] / v[levels - 2];
                            eprintln!("  shrink ratio at level {levels}: {ratio:.4}");
                            assert!((0.8..0.95).contains(&ratio), "{ratio}");
                        }
                    }
                }
            }
            let (level, positions, f) = chain.last().expect("levels ≥ 1");
            let (positions, f) = (positions.as_slice(), *f);
            // On by the closed recursion to level 20: the darts' approach to the
            // smooth corner (or, without one, to each other).
            let mut triple = (
                feature_of(level, positions, f, 0),
                sides_of(level, positions, f),
            );
            let mut gap = Vec::new();
            let mut last = None;
            for _ in levels + 1..=20 {
                triple = triple_child(&triple.0, &triple.1);
                let (fc, sides) = &triple;
                let n = fc.p.len();
                let x: Vec<DVec3> = (0..n)
                    .filter(|&i| !fc.sharp[i] && !fc.sharp[(i + n - 1) % n])
                    .map(|i| fc.p[i])
                    .collect();
                let (d0, d1) = (fc.p[sides[0].0], fc.p[sides[1].0]);
                gap.push(
                    match x.first() {
                        Some(&x) => d0.distance(x).max(d1.distance(x)),
                        None => d0.distance(d1),
                    } / diag,
                );
                last = Some((
                    d0,
                    d1,
                    x.first().copied(),
                    off_plane(&fc.p) / diag,
                    size(&fc.p) / diag,
                    size(&sides[0].1.p) / diag,
                ));
            }
            let (d0, d1, x, off, fsize, bsize) = last.unwrap();
            let ratio = gap[gap.len() - 1] / gap[gap.len() - 2];
            eprintln!(
                "  L 20: darts {d0:.6?} {d1:.6?}, smooth corner {x:.6?}; dart gap {:.4e} (ratio {ratio:.4}; levels 8–20 {:?}), side face {bsize:.3e}, corner face size {fsize:.4} off its plane {off:.3e}",
                gap[gap.len() - 1],
                gap
            );
            assert!((ratio - perron_root(L_DART_MAP)).abs() < 1e-3, "{ratio}");
            assert!(gap.windows(2).all(|w| w[1] < w[0]));
            if let Some(x) = x {
                // The loop's kink at the smooth corner: the angle between the two darts'
                // directions of approach.
                let kink = (x - d0).angle_between(d1 - x).to_degrees();
                eprintln!("  the darts' approach directions {kink:.2}° apart");
            }
            if name == "grid_quads" {
                assert_eq!(off, 0.0);
            } else {
                assert!(off > 1e-3, "{off}: the corner face's limit is not flat");
            }
        }
        // The uniform limit meshes of the planar grid: faces turned over, and where.
        let s = with_tags("grid_quads", "t crease 3/1/0 7 12 13 inf\n");
        for (l, count) in [(4, 0), (5, 4), (6, 8), (7, 26)] {
            let (level, positions) = s.refine(l);
            let t = &level.topo;
            let flipped: Vec<DVec3> = (0..t.face_count())
                .filter_map(|g| {
                    let p: Vec<DVec3> = t.face(g).iter().map(|&w| positions[w as usize]).collect();
                    let c = centroid(&p);
                    (newell_normal(&p, c).z < 0.0).then_some(c)
                })
                .collect();
            eprintln!(
                "grid_quads level {l}: {} of {} faces turned over, at {:.3?}",
                flipped.len(),
                t.face_count(),
                flipped
            );
            // All of them just beyond the crease, on the side faces' side, where the
            // darts' paths leave the crease lines (mirrored across the diagonal).
            assert_eq!(flipped.len(), count, "level {l}");
            assert!(flipped
                .iter()
                .all(|c| (c.x < 0.0 && (-0.5..-0.35).contains(&c.y))
                    || (c.y > 0.0 && (0.35..0.5).contains(&c.x))));
        }
    }

    /// The survey's other refusals of the kind (docs/tessellation.md, "L-shaped chain
    /// ends"): per cage, each face with a dart corner and two or more sharp edges (the
    /// boundary's among them), its triple against `refine` at levels 2–6, then on by the
    /// triple to level 16: how the darts' steps shrink. Run with `cargo test --release
    /// --lib l_shape_survey_measured -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn l_shape_survey_measured() {
        for (name, tags) in [
            ("grid_quads", "t crease 3/1/0 7 12 13 inf\n"),
            ("grid_wavy", "t crease 3/1/0 7 12 13 inf\n"),
            ("grid_quads", "t crease 3/1/0 2 7 8 inf\n"),
            ("grid_wavy", "t crease 3/1/0 2 7 8 inf\n"),
            ("torus_quads", "t crease 3/1/0 0 6 7 inf\n"),
            ("cube", "t crease 3/1/0 4 5 6 inf\n"),
            ("cube", "t crease 4/1/0 4 5 6 7 inf\n"),
            ("grid_quads", "t crease 3/1/0 1 6 11 inf\n"),
            ("grid_wavy", "t crease 3/1/0 1 6 11 inf\n"),
            ("grid_quads", "t crease 3/1/0 6 7 8 inf\n"),
            ("grid_wavy", "t crease 3/1/0 6 7 8 inf\n"),
        ] {
            let s = with_tags(name, tags);
            let diag = cage_diagonal(&s);
            let base = s.base_level();
            let t = &base.topo;
            let faces: Vec<usize> = (0..t.face_count())
                .filter(|&f| {
                    let sharp = t
                        .face_edges(f)
                        .filter(|&e| base.edge_sharpness[e as usize] > 0.0)
                        .count();
                    sharp >= 2
                        && t.face(f).iter().any(|&v| {
                            base.rule[v as usize] == Rule::Dart
                                && t.face_edges(f).any(|e| {
                                    base.edge_sharpness[e as usize] > 0.0
                                        && t.edge_vertices(e).contains(&v)
                                })
                        })
                })
                .collect();
            assert!(!faces.is_empty(), "{name} {tags}");
            for face in faces {
                let chain = super::chain_tests::f_face_chain(&s, face, 6);
                let mut predicted: Option<FeatureFace> = None;
                for (l, (level, positions, f)) in (1..=6).zip(&chain) {
                    let (positions, f) = (positions.as_slice(), *f);
                    let ff = feature_of(level, positions, f, 0);
                    if let Some(p) = &predicted {
                        assert!(
                            same_cycle(&p.p, &ff.p, 1e-12 * diag),
                            "{name} {tags} level {l}"
                        );
                    }
                    let sides = sides_of(level, positions, f);
                    predicted = Some(predicted_child(&ff, &sides));
                }
                let (level, positions, f) = chain.last().expect("six levels");
                let (positions, f) = (positions.as_slice(), *f);
                let corners6 = level.topo.face(f).len();
                let mut triple = (
                    feature_of(level, positions, f, 0),
                    sides_of(level, positions, f),
                );
                let mut prev: Vec<DVec3> = triple.1.iter().map(|(i, _)| triple.0.p[*i]).collect();
                let mut steps: Vec<Vec<f64>> = vec![Vec::new(); prev.len()];
                for _ in 7..=16 {
                    triple = triple_child(&triple.0, &triple.1);
                    for (j, (i, _)) in triple.1.iter().enumerate() {
                        let d = triple.0.p[*i];
                        steps[j].push(d.distance(prev[j]) / diag);
                        prev[j] = d;
                    }
                }
                let ratios: Vec<f64> = steps
                    .iter()
                    .map(|st| st[st.len() - 1] / st[st.len() - 2])
                    .collect();
                let total: Vec<f64> = steps.iter().map(|st| st.iter().sum()).collect();
                eprintln!(
                    "{name} {}: face {face} {:?}, {corners6} corners at level 6, {} corners at 16; darts' last steps {:.3?}, ratios {ratios:.4?}, moved over levels 7–16 {total:.3?}",
                    tags.trim(),
                    t.face(face),
                    triple.0.p.len(),
                    steps.iter().map(|st| st[st.len() - 1]).collect::<Vec<_>>()
                );
                // The L-shaped ones: the corner face grows (Chaikin at its one-face
                // corners) and its darts drift by ≈ 0.885 per level. The chain ends whose
                // face has the boundary edge opposite the end edge: a pair of quads whose
                // dart drifts by 0.9545 per level.
                let grows = corners6 > 4;
                assert_eq!(
                    grows,
                    !tags.contains(" 1 6 11 ") && !tags.contains(" 6 7 8 ")
                );
                let range = if grows { 0.875..0.895 } else { 0.954..0.955 };
                assert!(ratios.iter().all(|r| range.contains(r)), "{ratios:?}");
                if !grows {
                    // A pair of fixed size: on to level 300. Its dart reaches the
                    // midpoint of the end face's boundary edge (which Chaikin keeps) by
                    // the derived rate.
                    let (fc, sides) = &triple;
                    let i = sides[0].0;
                    let k = (0..4)
                        .find(|&k| fc.sharp[k] && k != i && (k + 1) % 4 != i)
                        .unwrap();
                    let mid = (fc.p[k] + fc.p[(k + 1) % 4]) * 0.5;
                    let mut gaps = Vec::new();
                    for _ in 17..=300 {
                        triple = triple_child(&triple.0, &triple.1);
                        gaps.push(triple.0.p[triple.1[0].0].distance(mid) / diag);
                    }
                    let ratio = gaps[gaps.len() - 1] / gaps[gaps.len() - 2];
                    eprintln!(
                        "  the dart at level 300: {:.3e} from the boundary edge's midpoint (ratio {ratio:.6})",
                        gaps[gaps.len() - 1]
                    );
                    assert!(gaps[gaps.len() - 1] < 1e-5);
                    assert!((ratio - perron_root(BOUNDARY_DART_MAP)).abs() < 1e-5);
                }
            }
        }
    }
}
