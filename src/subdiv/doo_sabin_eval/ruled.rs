//! The one-face strip between two sharp lines (docs/tessellation.md, "A strip of faces
//! between the boundary and a crease"): a quad whose two opposite edges are sharp and
//! whose corners all lie on them has no smooth corner, so no node covers it. Under
//! refinement the strip stays one face wide, each line refines by the crease rule alone
//! (Chaikin, the midpoint next to a corner vertex) and the cross edges join points of the
//! same index on both lines: the limit is the ruled surface
//! P = (1 − w)·B(s) + w·C(s) between the two lines' limit curves, s along the sharp edges
//! in the uniform Chaikin parameter the crease's nodes on the other side use, w across.

use glam::{DVec2, DVec3};

use crate::subdiv::crease::Rule;
use crate::subdiv::surface::SubdivSurface;

use super::features::feature_cover_memo;
use super::smooth::smooth_cage_star;

/// One sharp side of a [`RuledFace`]: the limit curve over a cage edge, in the edge's
/// canonical direction (from its lower vertex id to its higher), as the quadratic
/// B-spline of the sharp chain through it, clamped at corner vertices.
#[derive(Clone, Debug)]
struct Side {
    /// The face's edge runs against the canonical direction.
    reversed: bool,
    /// The span controls, canonical direction: (M_a, q_a, q_b, M_b), M the midpoint of
    /// the chain's next edge, or the next vertex itself where that is a corner vertex.
    q: [DVec3; 4],
    pinned: [bool; 2],
    /// The knots at the edge's two ends (canonical: the same bits from every edge of the
    /// chain at that vertex).
    knot: [DVec3; 2],
    /// The face across the side and the index of the side in it, whose evaluation gives
    /// the curve (so that both faces of the edge give the same bits), where that face has
    /// its own cover.
    through: Option<(usize, usize)>,
}

fn bezier(a: DVec3, b: DVec3, c: DVec3, s: f64) -> (DVec3, DVec3) {
    let p = a * ((1.0 - s) * (1.0 - s)) + b * (2.0 * s * (1.0 - s)) + c * (s * s);
    let d = (b - a) * (2.0 * (1.0 - s)) + (c - b) * (2.0 * s);
    (p, d)
}

impl Side {
    /// The curve at canonical parameter `t` and its derivative d/dt.
    fn canonical(&self, t: f64) -> (DVec3, DVec3) {
        let [ma, qa, qb, mb] = self.q;
        let mid = (qa + qb) * 0.5;
        let (p, d) = match self.pinned {
            [true, true] => (qa * (1.0 - t) + qb * t, qb - qa),
            [true, false] => {
                let (p, d) = bezier(qa, qb, mb, 0.5 * t);
                (p, d * 0.5)
            }
            [false, true] => {
                let (p, d) = bezier(ma, qa, qb, 0.5 + 0.5 * t);
                (p, d * 0.5)
            }
            [false, false] if t <= 0.5 => bezier(ma, qa, mid, t + 0.5),
            [false, false] => bezier(mid, qb, mb, t - 0.5),
        };
        if t == 0.0 {
            (self.knot[0], d)
        } else if t == 1.0 {
            (self.knot[1], d)
        } else {
            (p, d)
        }
    }
}

/// A quad with two opposite sharp sides and no smooth corner ([`ruled_face`]).
#[derive(Clone, Debug)]
pub(super) struct RuledFace {
    /// 0: the sides are edges 0 and 2 (s = u, w = v); 1: edges 1 and 3 (s = v, w = u).
    axis: usize,
    /// Edge `axis` and edge `axis + 2`.
    sides: [Side; 2],
}

/// Whether `face` has the shape of a ruled strip face: a quad with one pair of opposite
/// sharp edges (its *sides*) whose other two edges are smooth or boundary edges between
/// two corner vertices, every corner a crease vertex of the side there or a corner vertex.
/// Returns the axis (0: edges 0 and 2).
fn ruled_shape(surface: &SubdivSurface, face: usize) -> Option<usize> {
    let base = surface.base_level();
    let t0 = &base.topo;
    if t0.face_size(face) != 4 {
        return None;
    }
    let verts = t0.face(face);
    let edges: Vec<u32> = t0.face_edges(face).collect();
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let pinned = |v: u32| base.rule[v as usize] == Rule::Corner;
    let fits = |axis: usize| {
        let sides = sharp(edges[axis]) && sharp(edges[axis + 2]);
        let cross_ok = [axis + 1, (axis + 3) % 4].into_iter().all(|k| {
            let e = edges[k];
            !sharp(e) || (t0.is_boundary_edge(e) && pinned(verts[k]) && pinned(verts[(k + 1) % 4]))
        });
        let corners_ok = verts
            .iter()
            .all(|&v| matches!(base.rule[v as usize], Rule::Crease | Rule::Corner));
        sides && cross_ok && corners_ok
    };
    match (fits(0), fits(1)) {
        (true, false) => Some(0),
        (false, true) => Some(1),
        _ => None,
    }
}

/// Whether every point of `face` has an exact evaluation (smooth corners or a cover).
fn face_is_exact(surface: &SubdivSurface, face: usize) -> bool {
    let n = surface.base_level().topo.face_size(face);
    (0..n).all(|i| smooth_cage_star(surface, face, i).is_some())
        || feature_cover_memo(surface, face).is_some()
}

/// The [`RuledFace`] of `face`, if it is one: its shape ([`ruled_shape`]), the face across
/// each interior cross edge of that shape too, each side's chain known at both ends (a
/// crease vertex's other sharp edge, or a corner vertex), and the face across each
/// interior side a quad that is exact (or itself of that shape).
pub(super) fn ruled_face(surface: &SubdivSurface, face: usize) -> Option<RuledFace> {
    let axis = ruled_shape(surface, face)?;
    let base = surface.base_level();
    let t0 = &base.topo;
    let pos = surface.base_positions();
    let verts = t0.face(face);
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let pinned = |v: u32| base.rule[v as usize] == Rule::Corner;
    // The chain's vertex after `v` away from `from` (v a crease vertex: two sharp edges).
    let next = |v: u32, from: u32| -> Option<u32> {
        let others: Vec<u32> = t0
            .vertex_edges(v)
            .iter()
            .filter(|&&e| sharp(e))
            .map(|&e| {
                let [a, b] = t0.edge_vertices(e);
                if a == v {
                    b
                } else {
                    a
                }
            })
            .collect();
        match *others.as_slice() {
            [x, y] if x == from => Some(y),
            [x, y] if y == from => Some(x),
            _ => None,
        }
    };
    // The span control between vertex v and its chain neighbour w: w itself where it is a
    // corner vertex, else the edge's midpoint.
    let control = |v: u32, w: u32| {
        if pinned(w) {
            pos[w as usize]
        } else {
            (pos[v as usize] + pos[w as usize]) * 0.5
        }
    };
    // The span control beside vertex v (away from `from`) and v's knot.
    let outer = |v: u32, from: u32| -> Option<DVec3> { Some(control(v, next(v, from)?)) };
    let knot = |v: u32, a: u32| -> Option<DVec3> {
        if pinned(v) {
            return Some(pos[v as usize]);
        }
        let b = next(v, a)?;
        // Both neighbours' controls in the order of their ids: the same bits from both
        // edges of the chain at v.
        let (lo, hi) = (a.min(b), a.max(b));
        Some(control(v, lo) * 0.25 + pos[v as usize] * 0.5 + control(v, hi) * 0.25)
    };
    // Across each interior cross edge another strip face: then the cross edge's E-face
    // joins a crease point (or a corner vertex) on each line, a strip face again. (Where
    // the face across is not one, e.g. a triangle with a corner off the lines, the strip
    // structure breaks at that edge and its limit is no ruling.)
    for k in [axis + 1, (axis + 3) % 4] {
        let e = t0.find_edge(verts[k], verts[(k + 1) % 4])?;
        if !t0.is_boundary_edge(e) {
            let h = t0.edge_faces(e).find(|&h| h as usize != face)? as usize;
            ruled_shape(surface, h)?;
        }
    }
    let mut sides = Vec::with_capacity(2);
    for k in [axis, axis + 2] {
        let (x, y) = (verts[k], verts[(k + 1) % 4]);
        let (a, b) = (x.min(y), x.max(y));
        let (pa, pb) = (pinned(a), pinned(b));
        let ma = if pa { pos[a as usize] } else { outer(a, b)? };
        let mb = if pb { pos[b as usize] } else { outer(b, a)? };
        let e = t0.find_edge(x, y)?;
        let through = if t0.is_boundary_edge(e) {
            None
        } else {
            let g = t0.edge_faces(e).find(|&g| g as usize != face)? as usize;
            if ruled_shape(surface, g).is_some() {
                None
            } else {
                if t0.face_size(g) != 4 || !face_is_exact(surface, g) {
                    return None;
                }
                let j = t0.face_edges(g).position(|h| h == e)?;
                Some((g, j))
            }
        };
        sides.push(Side {
            reversed: x > y,
            q: [ma, pos[a as usize], pos[b as usize], mb],
            pinned: [pa, pb],
            knot: [knot(a, b)?, knot(b, a)?],
            through,
        });
    }
    let second = sides.pop()?;
    let first = sides.pop()?;
    Some(RuledFace {
        axis,
        sides: [first, second],
    })
}

impl RuledFace {
    /// Side `i`'s curve at the face's own edge parameter `t` (from the edge's first
    /// vertex in the face) and d/dt.
    fn side(&self, surface: &SubdivSurface, i: usize, t: f64) -> Option<(DVec3, DVec3)> {
        let side = &self.sides[i];
        if let Some((g, j)) = side.through {
            // The edge runs the other way in g: its point at t, and d/dt = −d/d(t_g).
            let uv = match j {
                0 => DVec2::new(1.0 - t, 0.0),
                1 => DVec2::new(1.0, 1.0 - t),
                2 => DVec2::new(t, 1.0),
                _ => DVec2::new(0.0, t),
            };
            let (p, du, dv, _) = super::sample(surface, g, None, uv)?;
            let d = match j {
                0 => -du,
                1 => -dv,
                2 => du,
                _ => dv,
            };
            return Some((p, d));
        }
        if side.reversed {
            let (p, d) = side.canonical(1.0 - t);
            Some((p, -d))
        } else {
            Some(side.canonical(t))
        }
    }

    /// Position, ∂u, ∂v at (u, v).
    pub(super) fn at(&self, surface: &SubdivSurface, uv: DVec2) -> Option<(DVec3, DVec3, DVec3)> {
        if self.axis == 0 {
            // Edge 0 at t = u (v = 0), edge 2 at t = 1 − u (v = 1).
            let (b, db) = self.side(surface, 0, uv.x)?;
            let (c, dc) = self.side(surface, 1, 1.0 - uv.x)?;
            let v = uv.y;
            let p = b * (1.0 - v) + c * v;
            Some((p, db * (1.0 - v) - dc * v, c - b))
        } else {
            // Edge 1 at t = v (u = 1), edge 3 at t = 1 − v (u = 0).
            let (e, de) = self.side(surface, 0, uv.y)?;
            let (d, dd) = self.side(surface, 1, 1.0 - uv.y)?;
            let u = uv.x;
            let p = d * (1.0 - u) + e * u;
            Some((p, e - d, dd * -(1.0 - u) + de * u))
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::subdiv::surface::corpus_surface_tagged;
    use crate::subdiv::{Options, Scheme};

    /// A strip cage: its name, the surface, the boundary and crease polygons, the strip.
    type StripCage = (String, SubdivSurface, [Vec<u32>; 2], Vec<usize>);

    /// grid_quads and grid_wavy with an infinitely sharp crease one face from the
    /// boundary: along the second row (the strip is faces 0–3) or the second column
    /// (faces 0, 4, 8, 12); with the boundary polygon and the crease polygon (vertex ids).
    fn strip_cages() -> Vec<StripCage> {
        let mut out = Vec::new();
        for name in ["grid_quads", "grid_wavy"] {
            for (label, tags, lines, faces) in [
                (
                    "row",
                    "t crease 5/1/0 5 6 7 8 9 inf\n",
                    [vec![0, 1, 2, 3, 4], vec![5, 6, 7, 8, 9]],
                    vec![0, 1, 2, 3],
                ),
                (
                    "column",
                    "t crease 5/1/0 1 6 11 16 21 inf\n",
                    [vec![0, 5, 10, 15, 20], vec![1, 6, 11, 16, 21]],
                    vec![0, 4, 8, 12],
                ),
            ] {
                let s = corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin));
                out.push((format!("{name} {label}"), s, lines, faces));
            }
        }
        // grid_wavy's row strip with heights 1e-12 beside heights near 1 on the boundary
        // row (vertices 0–4): there a knot's three terms do not sum exactly in f64, so its
        // bits depend on the order of the sum. Each knot is shared by two strip faces
        // whose edges reach it from opposite sides; only a canonical order gives both the
        // same bits (a sum in chain order differs at vertex 3).
        let path = format!("{}/scenes/cages/grid_wavy.obj", env!("CARGO_MANIFEST_DIR"));
        let mut text = String::new();
        let heights = [
            "1.139426827430725",
            "0.0012415505480021238",
            "7.232107274157684e-12",
            "6.024951804822765e-12",
            "0.13921795785427094",
        ];
        let mut vertex = 0;
        for line in std::fs::read_to_string(path).unwrap().lines() {
            match line
                .strip_prefix("v ")
                .map(|r| r.split_whitespace().collect::<Vec<_>>())
            {
                Some(xyz) if vertex < heights.len() => {
                    text += &format!("v {} {} {}\n", xyz[0], xyz[1], heights[vertex]);
                    vertex += 1;
                }
                _ => text += &format!("{line}\n"),
            }
        }
        text += "t crease 5/1/0 5 6 7 8 9 inf\n";
        let (cage, tags) = crate::mesh::obj::parse_obj("grid_wavy_rounding", &text).unwrap();
        let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
        out.push((
            "grid_wavy row, rounding".into(),
            s,
            [vec![0, 1, 2, 3, 4], vec![5, 6, 7, 8, 9]],
            vec![0, 1, 2, 3],
        ));
        out
    }

    /// Chaikin with pinned ends (the crease rule along a chain between corner vertices:
    /// ¾–¼, the midpoint next to a corner vertex, corner vertices kept).
    pub(in crate::subdiv::doo_sabin_eval) fn chaikin(p: &[DVec3]) -> Vec<DVec3> {
        let n = p.len();
        let mut out = vec![p[0]];
        for i in 1..n - 1 {
            let toward = |w: usize| {
                if w == 0 || w == n - 1 {
                    (p[i] + p[w]) * 0.5
                } else {
                    p[i] * 0.75 + p[w] * 0.25
                }
            };
            out.extend([toward(i - 1), toward(i + 1)]);
        }
        out.push(p[n - 1]);
        out
    }

    /// Chart point of edge `k` of a quad at `t` (from vertex k).
    fn edge_uv(k: usize, t: f32) -> [f32; 2] {
        match k {
            0 => [t, 0.0],
            1 => [1.0, t],
            2 => [1.0 - t, 1.0],
            _ => [0.0, 1.0 - t],
        }
    }

    /// The face of `faces` holding the cage edge (a, b), the edge's index in it and
    /// whether it runs from a to b there.
    fn face_edge(s: &SubdivSurface, faces: &[usize], a: u32, b: u32) -> (usize, usize, bool) {
        let t0 = &s.base_level().topo;
        for &f in faces {
            let v = t0.face(f);
            for k in 0..4 {
                if (v[k], v[(k + 1) % 4]) == (a, b) {
                    return (f, k, true);
                }
                if (v[k], v[(k + 1) % 4]) == (b, a) {
                    return (f, k, false);
                }
            }
        }
        panic!("no face holds {a}-{b}");
    }

    fn diag(s: &SubdivSurface) -> f64 {
        crate::subdiv::surface::level_two_diagonal(s)
    }

    /// The strip faces are ruled faces, and the cages are exact everywhere.
    #[test]
    fn ruled_strip_faces_are_exact() {
        for (name, s, _, faces) in strip_cages() {
            for f in 0..s.base_level().topo.face_count() {
                let ruled = feature_cover_memo(&s, f)
                    .as_ref()
                    .is_some_and(|c| c.ruled.is_some());
                assert_eq!(ruled, faces.contains(&f), "{name} face {f}");
            }
            assert!(super::super::exact_everywhere(&s), "{name}");
        }
    }

    /// Known limit points at their parameters: along both lines, the midpoints of the
    /// edges of the level-L polygon (refined by the pinned Chaikin rule, which is what
    /// `refine` does there: `crease_strip_measured`), but the two end edges at the corner
    /// vertices, are the curves' knots at τ = k/2^L of the clamped B-spline's uniform
    /// parameter (τ = t/2 over a chain's end edges, τ = i − ½ + t over edge i between),
    /// evaluated in the strip face holding the edge, L = 1…6; and the corner vertices.
    #[test]
    fn ruled_strip_knots_are_the_refined_polygons_edge_midpoints() {
        for (name, s, lines, faces) in strip_cages() {
            let d = diag(&s);
            let pos = s.base_positions();
            let mut worst = 0.0f64;
            let mut count = 0;
            for line in &lines {
                let n = line.len() - 1;
                let mut poly: Vec<DVec3> = line.iter().map(|&v| pos[v as usize]).collect();
                for l in 1..=6 {
                    poly = chaikin(&poly);
                    for k in 1..poly.len() - 2 {
                        let m = (poly[k] + poly[k + 1]) * 0.5;
                        let tau = k as f64 / (1u64 << l) as f64;
                        // Edge i and t from τ.
                        let (i, t) = if tau <= 0.5 {
                            (0, 2.0 * tau)
                        } else if tau >= n as f64 - 1.5 {
                            (n - 1, 2.0 * (tau - (n as f64 - 1.5)))
                        } else {
                            let x = tau + 0.5;
                            let i = (x.floor() as usize).min(n - 2);
                            (i, x - i as f64)
                        };
                        let (f, k_edge, forward) = face_edge(&s, &faces, line[i], line[i + 1]);
                        let tf = if forward { t } else { 1.0 - t } as f32;
                        let e = super::super::evaluate(&s, f, None, edge_uv(k_edge, tf))
                            .expect("exact");
                        worst = worst.max(e.position.as_dvec3().distance(m) / d);
                        count += 1;
                    }
                }
                // The corner vertices at the lines' ends.
                for (&v, t) in [(&line[0], 0.0f32), (&line[n], 1.0)] {
                    let (a, b) = if t == 0.0 {
                        (line[0], line[1])
                    } else {
                        (line[n - 1], line[n])
                    };
                    let (f, k_edge, forward) = face_edge(&s, &faces, a, b);
                    let tf = if forward { t } else { 1.0 - t };
                    let e = super::super::evaluate(&s, f, None, edge_uv(k_edge, tf)).unwrap();
                    assert_eq!(e.position, pos[v as usize].as_vec3(), "{name} vertex {v}");
                }
            }
            eprintln!("{name}: {count} knots, worst {worst:e} of the diagonal");
            assert!(count > 300, "{name}");
            assert!(worst < 1e-8, "{name}: {worst:e}");
        }
    }

    /// The two faces of every interior edge of a strip face give the same positions bit
    /// for bit, in f32 and in f64, at 129 points (the sharp sides, whose other face is evaluated by its own
    /// nodes, and the cross edges between strip faces), and across the cross edges the same
    /// tangent plane.
    #[test]
    fn ruled_strip_edges_are_bit_identical_from_both_faces() {
        for (name, s, _, faces) in strip_cages() {
            let t0 = &s.base_level().topo;
            let (mut points, mut worst_angle) = (0, 0.0f64);
            for e in 0..t0.edge_count() as u32 {
                let [h, h2] = t0.edge_half_edges(e);
                if h2 == crate::mesh::INVALID {
                    continue;
                }
                let [f, g] = [h, h2].map(|x| t0.half_edge(x).face as usize);
                if !faces.contains(&f) && !faces.contains(&g) {
                    continue;
                }
                let (i, j) = (t0.corner(h), t0.corner(h2));
                let sharp = s.base_level().edge_sharpness[e as usize] > 0.0;
                // Dyadic points k/64 and points k/65 snapped to 2⁻²⁴ (exact 1 − t in f32;
                // not dyadic above depth 24, where node descents end between anchors).
                let snapped =
                    (1..65).map(|k| ((k as f64 / 65.0) * 16777216.0).round() / 16777216.0);
                for tf in (0..=64).map(|k| k as f64 / 64.0).chain(snapped) {
                    let tf = tf as f32;
                    let (uf, ug) = (edge_uv(i, tf), edge_uv(j, 1.0 - tf));
                    let a = super::super::evaluate(&s, f, None, uf).unwrap();
                    let b = super::super::evaluate(&s, g, None, ug).unwrap();
                    assert_eq!(a.position, b.position, "{name}: faces {f}, {g} at {tf}");
                    // And in double precision, before the rounding to f32.
                    let at = |face: usize, uv: [f32; 2]| {
                        let uv = DVec2::new(uv[0] as f64, uv[1] as f64);
                        super::super::sample(&s, face, None, uv).unwrap().0
                    };
                    assert_eq!(at(f, uf), at(g, ug), "{name}: faces {f}, {g} at {tf} (f64)");
                    if !sharp {
                        let (na, nb) = (a.normal.as_dvec3(), b.normal.as_dvec3());
                        let turn = na.cross(nb).length().atan2(na.dot(nb));
                        worst_angle = worst_angle.max(turn);
                    }
                    points += 1;
                }
            }
            eprintln!(
                "{name}: {points} edge points bit-identical, tangent planes across cross \
                 edges {worst_angle:e} rad apart"
            );
            assert!(points >= 7 * 129, "{name}");
            assert!(worst_angle < 1e-6, "{name}: {worst_angle:e}");
        }
    }

    /// ∂u, ∂v are the central differences (h = 1e-6, double precision) over a 19² grid
    /// of every strip face (off the knots at s = ½).
    #[test]
    fn ruled_strip_derivatives_are_the_finite_differences() {
        for (name, s, _, faces) in strip_cages() {
            let (mut worst, mut count) = (0.0f64, 0);
            let h = 1e-6;
            for &f in &faces {
                for a in 0..19 {
                    for b in 0..19 {
                        // Off the curves' knots (s = ½), where ∂² jumps and central
                        // differences are off by h/4 of the jump.
                        let uv = DVec2::new((a as f64 + 0.4137) / 19.0, (b as f64 + 0.5291) / 19.0);
                        let at = |x: DVec2| super::super::sample(&s, f, None, x).unwrap();
                        let (_, du, dv, _) = at(uv);
                        let fu = (at(uv + DVec2::X * h).0 - at(uv - DVec2::X * h).0) / (2.0 * h);
                        let fv = (at(uv + DVec2::Y * h).0 - at(uv - DVec2::Y * h).0) / (2.0 * h);
                        let scale = du.length().max(dv.length());
                        worst = worst.max((fu - du).length() / scale);
                        worst = worst.max((fv - dv).length() / scale);
                        count += 1;
                    }
                }
            }
            eprintln!("{name}: {count} points, derivatives {worst:e} of |∂| off");
            assert!(worst < 1e-6, "{name}: {worst:e}");
        }
    }

    /// The strip under `refine`, levels 1–6: the centroid of every strip face without a
    /// corner vertex (invariant: its F-face has the same centroid) is an evaluated point
    /// at w = ½ of the dyadic grid s = k/2^(L+1) (as sets: each centroid within 1e-12 of
    /// the diagonal of one), and the strip's vertices (on the two lines' Chaikin polygons)
    /// approach the evaluated sides by ¼ per level (printed; asserted below 4^−L·diagonal).
    #[test]
    fn ruled_strip_refined_centroids_are_the_dyadic_points() {
        for (name, s, _, faces) in strip_cages() {
            let d = diag(&s);
            let column = name.ends_with("column");
            // The evaluated points: the middle lines at dyadic s, and dense side samples.
            for l in 1..=6usize {
                let m = 1usize << (l + 1);
                let mut middle = Vec::new();
                let mut sides = Vec::new();
                for &f in &faces {
                    for k in 0..=m {
                        let x = k as f64 / m as f64;
                        let uv = if column {
                            DVec2::new(0.5, x)
                        } else {
                            DVec2::new(x, 0.5)
                        };
                        middle.push(super::super::sample(&s, f, None, uv).unwrap().0);
                    }
                    for k in 0..=1024 {
                        let x = k as f64 / 1024.0;
                        for w in [0.0, 1.0] {
                            let uv = if column {
                                DVec2::new(w, x)
                            } else {
                                DVec2::new(x, w)
                            };
                            let p = super::super::sample(&s, f, None, uv).unwrap().0;
                            sides.push((f, w, x, p));
                        }
                    }
                }
                let (level, positions) = s.refine(l);
                let t = &level.topo;
                let in_strip = |p: DVec3| {
                    if column {
                        p.x < -1.0 + 1e-9
                    } else {
                        p.y < -1.0 + 1e-9
                    }
                };
                // The distance to the sides: from the nearest sample, a ternary search on
                // the parameter within one sample spacing.
                let side_distance = |q: DVec3| {
                    let &(f, w, x, _) = sides
                        .iter()
                        .min_by(|a, b| a.3.distance(q).total_cmp(&b.3.distance(q)))
                        .unwrap();
                    let at = |x: f64| {
                        let uv = if column {
                            DVec2::new(w, x)
                        } else {
                            DVec2::new(x, w)
                        };
                        super::super::sample(&s, f, None, uv).unwrap().0.distance(q)
                    };
                    let (mut lo, mut hi) =
                        ((x - 1.0 / 1024.0).max(0.0), (x + 1.0 / 1024.0).min(1.0));
                    for _ in 0..60 {
                        let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                        if at(a) < at(b) {
                            hi = b;
                        } else {
                            lo = a;
                        }
                    }
                    at(0.5 * (lo + hi))
                };
                let nearest = |p: DVec3, set: &[DVec3]| {
                    set.iter()
                        .map(|q| q.distance(p))
                        .fold(f64::INFINITY, f64::min)
                };
                let (mut worst_c, mut count, mut worst_v) = (0.0f64, 0, 0.0f64);
                for f in 0..t.face_count() {
                    let vs = t.face(f);
                    let p: Vec<DVec3> = vs.iter().map(|&v| positions[v as usize]).collect();
                    if !p.iter().all(|&q| in_strip(q)) {
                        continue;
                    }
                    for &q in &p {
                        worst_v = worst_v.max(side_distance(q) / d);
                    }
                    if vs.iter().any(|&v| level.rule[v as usize] == Rule::Corner) {
                        continue;
                    }
                    let c = p.iter().copied().sum::<DVec3>() / p.len() as f64;
                    worst_c = worst_c.max(nearest(c, &middle) / d);
                    count += 1;
                }
                eprintln!(
                    "{name} level {l}: {count} centroids, worst {worst_c:e} of the diagonal; \
                     strip vertices up to {worst_v:e} from the sides"
                );
                assert!(count >= 3 * (1 << l) - 1, "{name} level {l}: {count}");
                assert!(worst_c < 1e-12, "{name} level {l}: {worst_c:e}");
                assert!(
                    worst_v < 0.25f64.powi(l as i32),
                    "{name} level {l}: {worst_v:e}"
                );
            }
        }
    }

    /// grid_wavy with the row crease `5 … 9` and strip face 1 split into two triangles at
    /// vertex 1: faces 0 (0, 1, 6, 5), 1 (1, 2, 7), 2 (1, 7, 6), 3 (2, 3, 8, 7), 4 (3, 4, 9, 8).
    fn split_strip() -> SubdivSurface {
        let path = format!("{}/scenes/cages/grid_wavy.obj", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.contains("f 2 3 8 7\n"));
        let split =
            text.replace("f 2 3 8 7\n", "f 2 3 8\nf 2 8 7\n") + "t crease 5/1/0 5 6 7 8 9 inf\n";
        let (cage, tags) = crate::mesh::obj::parse_obj("split", &split).unwrap();
        SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
    }

    /// What happens to strips this does not cover (docs/tessellation.md, "The strip
    /// between two sharp lines"): grid_wavy with the row crease `5 … 9` and strip face 1
    /// split into two triangles at vertex 1 (the triangle (1, 7, 6) has its corner 1's
    /// child off the lines: the strip structure breaks at the cross edge 1–6, and face 0
    /// is no ruled face), and with the crease semi-sharp (sharpness 2: the cage has no
    /// exact evaluation, the renderer evaluates its decayed cage, where the crease is
    /// smooth). Printed per face of the split cage: exact, ruled (asserted where it
    /// matters). Run with `cargo test
    /// --release --lib ruled_strip_variants -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn ruled_strip_variants_measured() {
        let s = split_strip();
        let t0 = &s.base_level().topo;
        let mut exact_faces = 0;
        for f in 0..t0.face_count() {
            let exact = super::super::evaluate(&s, f, Some(0), [0.3, 0.6]).is_some();
            let ruled = feature_cover_memo(&s, f)
                .as_ref()
                .is_some_and(|c| c.ruled.is_some());
            exact_faces += usize::from(exact);
            eprintln!(
                "split strip: face {f} {:?}: exact {exact}, ruled {ruled}",
                t0.face(f)
            );
        }
        // The same cage refined k levels and taken as a cage: still two faces refused at
        // every level, the F-faces of faces 0 and 3 (the same corners' rules and sharp
        // edges), which do not shrink across the strip (largest corner distance from the
        // centroid > ½) but only along it: face 0's towards the pinned cross edge at
        // x = −2, face 3's about its centroid at x = ½. So the refused part of the strip
        // converges to two rulings; everything else is exact after a few levels.
        for k in 1..=4 {
            let r = s.refined_cage(k);
            let (b, p) = (r.base_level(), r.base_positions());
            let refused: Vec<usize> = (0..b.topo.face_count())
                .filter(|&f| super::super::evaluate(&r, f, None, [0.3, 0.6]).is_none())
                .collect();
            assert_eq!(refused.len(), 2, "level {k}: {refused:?}");
            for (&f, x) in refused.iter().zip([-2.0 + 0.5f64.powi(k as i32 + 1), 0.5]) {
                let verts = b.topo.face(f);
                let c = verts.iter().map(|&v| p[v as usize]).sum::<DVec3>() / 4.0;
                let size = verts
                    .iter()
                    .map(|&v| (p[v as usize] - c).length())
                    .fold(0.0, f64::max);
                let sharp: Vec<bool> = b
                    .topo
                    .face_edges(f)
                    .map(|e| b.edge_sharpness[e as usize] > 0.0)
                    .collect();
                eprintln!(
                    "split strip, level {k}: face {f} refused, centroid {c:.4}, size {size:.4}, \
                     sharp edges {sharp:?}"
                );
                assert_eq!(verts.len(), 4);
                assert!((c.x - x).abs() < 1e-12 && (c.y + 1.5).abs() < 1e-12, "{c}");
                assert!(size > 0.5, "{size}");
            }
        }
        let everywhere = super::super::exact_everywhere(&s);
        // Faces 0 and 3 border the triangles across a cross edge: refused (the cage falls
        // back); face 4 is still a ruled face, the triangles are covered by crease sectors.
        assert!(!everywhere);
        for (f, exact) in [(0, false), (1, true), (2, true), (3, false), (4, true)] {
            assert_eq!(
                super::super::evaluate(&s, f, Some(0), [0.3, 0.6]).is_some(),
                exact
            );
        }
        eprintln!(
            "split strip: {exact_faces} of {} faces exact, exact everywhere {everywhere}",
            t0.face_count()
        );
        let semi = corpus_surface_tagged(
            "grid_wavy",
            "t crease 5/1/0 5 6 7 8 9 2\n",
            Options::new(Scheme::DooSabin),
        );
        let decayed = semi.decayed_cage().expect("the crease decays");
        eprintln!(
            "semi-sharp strip: exact on the cage {}, decayed after {:?} levels, exact on the \
             decayed cage {}",
            semi.has_exact_evaluation(),
            semi.semi_sharp_levels(),
            decayed.has_exact_evaluation()
        );
        assert!(!semi.has_exact_evaluation());
    }

    /// Eigenvalues of a square matrix by unshifted QR iteration (modified Gram–Schmidt),
    /// sorted from the largest, and the largest subdiagonal entry left (0 when the real
    /// Schur form is triangular: the spectrum is real and the diagonal is it).
    fn qr_eigenvalues(m: &[Vec<f64>]) -> (Vec<f64>, f64) {
        let n = m.len();
        let mut a = m.to_vec();
        for _ in 0..3000 {
            let mut q = vec![vec![0.0; n]; n];
            let mut r = vec![vec![0.0; n]; n];
            for j in 0..n {
                let mut v: Vec<f64> = (0..n).map(|i| a[i][j]).collect();
                for k in 0..j {
                    let d: f64 = (0..n).map(|i| q[i][k] * v[i]).sum();
                    r[k][j] = d;
                    for (i, x) in v.iter_mut().enumerate() {
                        *x -= d * q[i][k];
                    }
                }
                let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                r[j][j] = norm;
                for (i, x) in v.iter().enumerate() {
                    q[i][j] = if norm > 1e-300 { x / norm } else { 0.0 };
                }
            }
            a = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| (0..n).map(|k| r[i][k] * q[k][j]).sum())
                        .collect()
                })
                .collect();
        }
        let sub = (1..n).map(|i| a[i][i - 1].abs()).fold(0.0, f64::max);
        let mut d: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
        d.sort_by(|x, y| y.total_cmp(x));
        (d, sub)
    }

    /// What the split strip's refused faces converge to (docs/tessellation.md, "Not done",
    /// *A strip between two sharp lines that is not all quads of that shape*), under
    /// `refine`, levels 1–8:
    /// - the F-face of face 3 stays a quad with its corners on the two lines (y = −2, −1),
    ///   x ∈ ½ ± 2^−(L+1), centroid invariant: its ruling is x = ½ (u = ½ of face 3), the
    ///   segment between the midpoints of edges 2–3 and 7–8, the lines' limit points B(½),
    ///   C(½) (the F-face's corners are on the lines at every level, the control net there
    ///   converges to that segment); face 0's keeps the corner vertices 0 and 5 and ends at
    ///   x = −2 + 2^−L: its ruling is the cage's boundary edge 0–5, a segment;
    /// - the faces beside the rulings on the triangles' side are not strip faces: smooth
    ///   vertices (inside the strip) come to c·2^−L of each ruling (c → 1.5 at x = ½,
    ///   3.0 at x = −2; the F-face is 2^−L wide), so face 0 and face 3's half u < ½ are
    ///   no ruled surface; their limit points (centroids of smooth faces, midpoints of
    ///   the one sharp edge of the others) at level 8 are off the ruled surface between
    ///   the lines (the unsplit strip's, at the same x and y) by ≈ 0.010 × the distance
    ///   to the ruling in every dyadic band (printed down to 2^−8, asserted to 2^−6): the
    ///   bent side meets the ruling with another slope, a kink of the tangent plane
    ///   across x = ½ (not C¹; `split_strip_kink_measured`), while u > ½ of face 3 is
    ///   ruled (the strip faces' centroids on the ruled surface to 1e-12 of the diagonal);
    /// - the one-level map of the vertices within 4·2^−L of each ruling (closed: their
    ///   children within 4·2^−(L+1) read no other vertex) has the spectrum
    ///   1, 1, ½, ½, ¼ … , 3/16, 0 …: each line's Chaikin 1, ½, ¼ and, from the smooth
    ///   vertices, ¼ (twice at x = ½) and 3/16. Nothing between ½ and 1 but the lines: the
    ///   rulings are limits at rate ½, and the deviation decays like the ½ modes (the
    ///   lines' tangents), not faster: linear in the distance.
    ///
    /// Run with `cargo test --release --lib split_strip_rulings -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn split_strip_rulings_measured() {
        let s = split_strip();
        let d = diag(&s);
        let plain = corpus_surface_tagged(
            "grid_wavy",
            "t crease 5/1/0 5 6 7 8 9 inf\n",
            Options::new(Scheme::DooSabin),
        );
        let pos = s.base_positions();
        let ruling_mid = (pos[2] + pos[3] + pos[7] + pos[8]) * 0.25;
        // The lines' limit points at the ruling of face 3 are the edges' midpoints: the
        // unsplit strip's ruled face 2 at u = ½.
        let b = super::super::sample(&plain, 2, None, DVec2::new(0.5, 0.0))
            .unwrap()
            .0;
        let c = super::super::sample(&plain, 2, None, DVec2::new(0.5, 1.0))
            .unwrap()
            .0;
        eprintln!(
            "ruling of face 3: B(1/2) {:e}, C(1/2) {:e} from the edges' midpoints",
            b.distance((pos[2] + pos[3]) * 0.5),
            c.distance((pos[7] + pos[8]) * 0.5)
        );
        assert!(b.distance((pos[2] + pos[3]) * 0.5) < 1e-15);
        assert!(c.distance((pos[7] + pos[8]) * 0.5) < 1e-15);
        // The ruled surface between the lines at (x, y): x is the same on both lines at a
        // parameter (the grid's columns), y = −2 + w.
        let ruled = |x: f64, y: f64| -> DVec3 {
            let f = ((x + 2.0).floor() as usize).min(3);
            let (mut lo, mut hi) = (0.0, 1.0);
            let at = |u: f64| {
                super::super::sample(&plain, f, None, DVec2::new(u, y + 2.0))
                    .unwrap()
                    .0
            };
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if at(m).x < x {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            at(0.5 * (lo + hi))
        };
        let mut nearest_smooth = Vec::new();
        for l in 1..=8usize {
            let (level, p) = s.refine(l);
            let t = &level.topo;
            let h = 0.5f64.powi(l as i32);
            let (mut f3, mut f0) = (0, 0);
            for f in 0..t.face_count() {
                let q: Vec<DVec3> = t.face(f).iter().map(|&v| p[v as usize]).collect();
                let cen = q.iter().copied().sum::<DVec3>() / q.len() as f64;
                if !q.iter().all(|a| a.y < -1.0 + 1e-9) || q.len() != 4 {
                    continue;
                }
                let lines = q.iter().all(|a| a.y == -2.0 || a.y == -1.0);
                if (cen.x - 0.5).abs() < 1e-12 && lines {
                    // Face 3's F-face: its corners at x = ½ ± h/2 on the lines.
                    assert!(q
                        .iter()
                        .all(|a| ((a.x - 0.5).abs() - 0.5 * h).abs() < 1e-15));
                    assert!(cen.distance(ruling_mid) < 1e-15, "level {l}: {cen}");
                    f3 += 1;
                }
                if q.iter().any(|a| *a == pos[0]) && q.iter().any(|a| *a == pos[5]) {
                    assert!(lines);
                    assert!(
                        q.iter().all(|a| a.x == -2.0 || a.x == -2.0 + h),
                        "level {l}"
                    );
                    f0 += 1;
                }
            }
            assert_eq!((f3, f0), (1, 1), "level {l}");
            let smooth_within = |x0: f64, side: f64| {
                (0..t.vertex_count())
                    .filter(|&v| level.rule[v] == Rule::Smooth)
                    .map(|v| p[v])
                    .filter(|a| a.y < -1.0 && (a.x - x0) * side > 0.0)
                    .map(|a| (a.x - x0).abs())
                    .fold(f64::INFINITY, f64::min)
            };
            let right_of_half = smooth_within(0.5, 1.0);
            assert!(
                right_of_half > 0.5,
                "level {l}: a smooth vertex right of x = 1/2"
            );
            nearest_smooth.push([smooth_within(0.5, -1.0), smooth_within(-2.0, 1.0)]);
            eprintln!(
                "level {l}: F-faces of faces 3 and 0 {h:e} wide, on the lines; nearest smooth \
                 vertex to x = 1/2 (left) {:e}, to x = -2 {:e}, right of x = 1/2 {right_of_half:e}",
                nearest_smooth[l - 1][0],
                nearest_smooth[l - 1][1]
            );
            if l > 3 {
                let [now, before] = [nearest_smooth[l - 1], nearest_smooth[l - 2]];
                for (a, b) in now.into_iter().zip(before) {
                    assert!((a / b - 0.5).abs() < 0.02, "level {l}: {}", a / b);
                }
            }
            if l < 8 {
                continue;
            }
            // The limit points of the strip at level 8: centroids of faces without sharp
            // edge or corner vertex, the midpoint of the one sharp edge of the others.
            let mut limits = Vec::new();
            let mut strip_centroids = Vec::new();
            for f in 0..t.face_count() {
                let vs = t.face(f);
                let q: Vec<DVec3> = vs.iter().map(|&v| p[v as usize]).collect();
                if !q.iter().all(|a| a.y < -1.0 + 1e-9 && a.x < 1.0 + 1e-9) {
                    continue;
                }
                let n = vs.len();
                let edges: Vec<u32> = t.face_edges(f).collect();
                let sharp: Vec<usize> = (0..n)
                    .filter(|&k| {
                        level.edge_sharpness[edges[k] as usize] > 0.0
                            || t.is_boundary_edge(edges[k])
                    })
                    .collect();
                let pinned = vs.iter().any(|&v| level.rule[v as usize] == Rule::Corner);
                let cen = q.iter().copied().sum::<DVec3>() / n as f64;
                match (sharp.len(), pinned) {
                    (0, false) => limits.push(cen),
                    (1, false) => limits.push((q[sharp[0]] + q[(sharp[0] + 1) % n]) * 0.5),
                    (2, false) if cen.x > 0.5 + 1e-9 => strip_centroids.push(cen),
                    _ => {}
                }
            }
            let worst_ruled = strip_centroids
                .iter()
                .map(|q| q.distance(ruled(q.x, q.y)) / d)
                .fold(0.0, f64::max);
            eprintln!(
                "level 8: {} strip face centroids right of x = 1/2 (face 3's u > 1/2) \
                 on the ruled surface to {worst_ruled:e} of the diagonal",
                strip_centroids.len()
            );
            assert!(strip_centroids.len() > 100 && worst_ruled < 1e-12);
            for (x0, side, name) in [(0.5, -1.0, "face 3, u < 1/2"), (-2.0, 1.0, "face 0")] {
                for k in 1..=7 {
                    let (a, bb) = (0.5f64.powi(k + 1), 0.5f64.powi(k));
                    let (mut worst, mut slope, mut count) = (0.0f64, 0.0f64, 0);
                    for q in &limits {
                        let dist = (q.x - x0) * side;
                        if dist > a && dist <= bb {
                            let dz = q.distance(ruled(q.x, q.y));
                            worst = worst.max(dz);
                            slope = slope.max(dz / dist);
                            count += 1;
                        }
                    }
                    eprintln!(
                        "level 8, {name}: distance to the ruling in ({a}, {bb}]: {count} limit \
                         points, up to {worst:e} ({:e} of the diagonal) off the ruled surface, \
                         {slope:e} x the distance",
                        worst / d
                    );
                    // Down to 2^−6 (face 0's smooth faces start 3·2^−8 from x = −2).
                    if (2..=5).contains(&k) {
                        assert!(slope > 7e-3 && slope < 1.2e-2, "{name} {k}: {slope:e}");
                    }
                }
            }
        }
        // The one-level map of the vertices within 4·2^−L of each ruling, L = 5 (their
        // order: x scaled by 2^L, then y).
        let l = 5;
        let (level, p) = s.refine(l);
        let (_, stencils) =
            crate::subdiv::doo_sabin::refine(&level, s.crease_method(), "split").unwrap();
        let q = stencils.apply(&p);
        for (x0, want) in [
            (
                0.5,
                vec![1.0, 1.0, 0.5, 0.5, 0.25, 0.25, 0.25, 0.25, 0.1875],
            ),
            (-2.0, vec![1.0, 1.0, 0.5, 0.5, 0.25, 0.25, 0.1875]),
        ] {
            let window = |pos: &[DVec3], l: usize| {
                let scale = 2f64.powi(l as i32);
                let mut w: Vec<(usize, f64, f64)> = (0..pos.len())
                    .filter(|&v| pos[v].y < -1.0 + 1e-9 && (pos[v].x - x0).abs() * scale <= 4.0)
                    .map(|v| (v, ((pos[v].x - x0) * scale * 1e3).round(), pos[v].y))
                    .collect();
                w.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)));
                w.into_iter().map(|x| x.0).collect::<Vec<usize>>()
            };
            let (from, to) = (window(&p, l), window(&q, l + 1));
            assert_eq!(from.len(), to.len());
            let inside: std::collections::HashSet<usize> = from.iter().copied().collect();
            let outside: Vec<f64> = (0..p.len())
                .map(|v| if inside.contains(&v) { 0.0 } else { 1.0 })
                .collect();
            let leak = to
                .iter()
                .map(|&c| stencils.apply(&outside)[c].abs())
                .fold(0.0, f64::max);
            assert_eq!(leak, 0.0, "the window's children read only the window");
            let mut m = vec![vec![0.0; from.len()]; to.len()];
            for (j, &v) in from.iter().enumerate() {
                let mut e = vec![0.0f64; p.len()];
                e[v] = 1.0;
                let out = stencils.apply(&e);
                for (i, &c) in to.iter().enumerate() {
                    m[i][j] = out[c];
                }
            }
            let (eig, sub) = qr_eigenvalues(&m);
            eprintln!(
                "ruling x = {x0}: one-level map of {} vertices, eigenvalues {:?} (Schur \
                 subdiagonal {sub:e})",
                m.len(),
                eig.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>()
            );
            assert!(sub < 1e-12);
            for (i, &e) in eig.iter().enumerate() {
                let w = want.get(i).copied().unwrap_or(0.0);
                assert!(
                    (e - w).abs() < 1e-9,
                    "x = {x0}: eigenvalue {i} {e}, want {w}"
                );
            }
        }
    }

    /// The kink at face 3's ruling through the exact evaluation of the refined cages
    /// (levels 2–8, `SubdivSurface::refined_cage`): the refused F-face at x = ½ is 2^−k
    /// wide; the faces across its two cross edges are exact (on the left a bent face with
    /// a smooth corner, on the right a ruled face), and their normals where those edges
    /// cross y = −1.5 (w = ½) do not converge while the points close in (2^−k·1.02 apart):
    /// 6.6e-3, 7.3e-3, 8.9e-3, 9.9e-3, 1.05e-2 rad from level 4 to 8, towards ≈ 0.011. On
    /// the unsplit strip the same two normals converge, by ½ per level (6.3e-4 at level 8).
    /// Run with `cargo test --release --lib split_strip_kink -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    fn split_strip_kink_measured() {
        let plain = corpus_surface_tagged(
            "grid_wavy",
            "t crease 5/1/0 5 6 7 8 9 inf\n",
            Options::new(Scheme::DooSabin),
        );
        for (name, s) in [("split", split_strip()), ("unsplit", plain)] {
            let mut angles = Vec::new();
            for k in 2..=8 {
                let r = s.refined_cage(k);
                let (b, p) = (r.base_level(), r.base_positions());
                let t = &b.topo;
                let f = (0..t.face_count())
                    .find(|&f| {
                        let q: Vec<DVec3> = t.face(f).iter().map(|&v| p[v as usize]).collect();
                        let c = q.iter().copied().sum::<DVec3>() / q.len() as f64;
                        q.len() == 4 && (c.x - 0.5).abs() < 1e-12 && (c.y + 1.5).abs() < 1e-12
                    })
                    .unwrap();
                let mut sides = Vec::new();
                for e in t.face_edges(f) {
                    if b.edge_sharpness[e as usize] > 0.0 || t.is_boundary_edge(e) {
                        continue;
                    }
                    let g = t.edge_faces(e).find(|&g| g as usize != f).unwrap() as usize;
                    let j = t.face_edges(g).position(|h| h == e).unwrap();
                    // The point of the edge at y = −1.5 (w = ½; y is monotone along it).
                    let at = |t: f64| {
                        let uv = edge_uv(j, t as f32);
                        let uv = DVec2::new(uv[0] as f64, uv[1] as f64);
                        super::super::sample(&r, g, None, uv).unwrap()
                    };
                    let rising = at(1.0).0.y > at(0.0).0.y;
                    let (mut lo, mut hi) = (0.0, 1.0);
                    for _ in 0..24 {
                        let m = 0.5 * (lo + hi);
                        if (at(m).0.y < -1.5) == rising {
                            lo = m;
                        } else {
                            hi = m;
                        }
                    }
                    let (q, du, dv, _) = at(0.5 * (lo + hi));
                    sides.push((q, du.cross(dv).normalize()));
                }
                assert_eq!(sides.len(), 2);
                let (a, c) = (sides[0].1, sides[1].1);
                let angle = a.cross(c).length().atan2(a.dot(c));
                eprintln!(
                    "{name}, level {k}: the faces across the F-face's cross edges at y = -1.5: \
                     {:e} apart, normals {angle:e} rad apart",
                    sides[0].0.distance(sides[1].0)
                );
                angles.push(angle);
            }
            if name == "split" {
                // 6.6e-3, 7.3e-3, 8.9e-3, 9.9e-3, 1.05e-2 from level 4: towards ≈ 0.011.
                assert!(angles[2..].windows(2).all(|w| w[1] > w[0]), "{angles:?}");
                assert!(angles[6] > 1e-2 && angles[6] < 1.2e-2, "{angles:?}");
            } else {
                assert!(angles.windows(2).all(|w| (w[1] / w[0] - 0.5).abs() < 0.02));
                assert!(angles[6] < 1e-3, "{angles:?}");
            }
        }
    }
}
