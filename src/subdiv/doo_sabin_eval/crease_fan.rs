//! A face with one sharp edge of any size (docs/tessellation.md, "A face with one sharp
//! edge, anchored only up to quads"): its exact descent towards the edge's midpoint, built
//! and measured by the tests below but not part of the evaluation (the tessellation of
//! the one corpus face it would cover folds for other reasons: see the docs).

use glam::{DMat2, DVec2, DVec3};

use super::features::{
    child_ring, eval_feature, f_face_corners, feature_corner, feature_face, CornerKind,
    FeatureFace, FeatureStar, Near,
};
use super::smooth::{corner_point, pick_quadrant, to_start};
use super::MAX_DEPTH;
use crate::subdiv::surface::SubdivSurface;

/// The fan's F-faces are followed until they are this fraction of their first size.
const FAN_CONVERGED: f64 = 1e-13;

/// The most levels a [`CreaseFan`] follows (λ(n) ≈ 1 − 1.5/n: about 5 000 at n = 258).
const MAX_FAN_LEVELS: usize = 200_000;

/// Node-parameter radius inside which a [`CreaseFan`] reparameterizes its nodes (the
/// lead's proposal; 0 keeps the node parameter, halving per level).
const FAN_RADIUS: f64 = 0.5;

/// The level of a [`CreaseFan`] below which derivatives are taken where they are asked.
const FAN_NORMAL_LEVEL: usize = 30;

/// A face with one sharp edge, on the boundary, of more than [`MAX_CREASE_FACE_SIZE`]
/// corners, covered by the level-1 nodes of its smooth corners (its crease corners have
/// no sector of three faces: their regions are the neighbouring nodes' E-face corners).
/// Its F-faces F_m contract onto the sharp edge's midpoint M only by λ(n) per level (the
/// spectral radius of the smooth corners' weights among themselves: 0.994 at n = 258),
/// while the node parameter halves, so each node is reparameterized radially about its
/// corner at M, as a cone point's chart: with u = (1 − s, 1 − t) and N = |u|, the node
/// radius is φ(N) = R·g(N/R) inside R = [`FAN_RADIUS`], g(x) = x^p·e^((p − 1)(1 − x)),
/// p = ln 2 / ln(1/λ) (C¹ at N = R, the identity outside: the face's outer edges keep
/// their parameter), so that level m of the descent towards M (node radius 2^−m) gets a
/// chart band about proportional to its size (λ^m). φ underflows f64 for p ≈ 118, so the
/// level and the point within it are carried apart: the node of level m is reached by m
/// steps of the ring around F_m (V-, E-faces: the same rule as [`feature_child`] towards
/// face 2), which reads only F_m's corner children at the node vertex and its two
/// neighbours; those follow from F_m's Fourier sums ([`corner_points_fourier`]: corner t
/// of F_(m+1) is x_t/4 + ¾·centroid + (cos θ_t·A + sin θ_t·B)/(2n)), tabled once per face
/// for every level, so a sample costs O(m), not O(m·n).
#[derive(Clone, Debug)]
struct CreaseFan {
    /// F_1 (the level-1 F-face) in the order of the first node's star.
    first: Vec<DVec3>,
    /// The index in `first` of the sharp edge (its crease corners: e and e + 1).
    edge: usize,
    /// Per level m = 1, 2, …: F_m's Fourier sums and crease corners.
    levels: Vec<FanLevel>,
    /// The sharp edge's midpoint: the limit point of every node's corner (1, 1).
    anchor: DVec3,
    /// λ(n) and p = ln 2 / ln(1/λ).
    rate: f64,
    power: f64,
    /// The node radius R inside which the chart is reparameterized (0: not at all).
    radius: f64,
}

/// The sums [`corner_points_fourier`] forms over an F-face (¾·centroid, A, B) and its
/// two crease corners.
#[derive(Clone, Copy, Debug)]
struct FanLevel {
    centre: DVec3,
    a: DVec3,
    b: DVec3,
    crease: [DVec3; 2],
}

/// A node of a [`CreaseFan`] after m steps towards M: its V-face and E-faces, and F_m's
/// corners at the node vertex, the next and the previous corner.
#[derive(Clone, Debug)]
struct FanState {
    v: FeatureFace,
    e_lead: FeatureFace,
    e_trail: FeatureFace,
    f: [DVec3; 3],
    m: usize,
}

/// The rate at which the F-faces of a face with one sharp edge (edge `e` of an n-gon)
/// collapse onto its midpoint: the spectral radius of the corner masks among the smooth
/// corners (power iteration in the Fourier form, O(n) per step).
fn crease_face_rate(n: usize, e: usize) -> f64 {
    let fixed = |t: usize| t == e || t == (e + 1) % n;
    let step = 2.0 * std::f64::consts::PI / n as f64;
    let angles: Vec<(f64, f64)> = (0..n).map(|j| (j as f64 * step).sin_cos()).collect();
    let mut x: Vec<f64> = (0..n).map(|t| if fixed(t) { 0.0 } else { 1.0 }).collect();
    let mut lambda = 0.0;
    for _ in 0..400 {
        let (mut sum, mut a, mut b) = (0.0, 0.0, 0.0);
        for (&v, &(sin, cos)) in x.iter().zip(&angles) {
            sum += v;
            a += v * cos;
            b += v * sin;
        }
        let y: Vec<f64> = (0..n)
            .map(|t| {
                let (sin, cos) = angles[t];
                if fixed(t) {
                    0.0
                } else {
                    x[t] * 0.25 + sum * (0.75 / n as f64) + (a * cos + b * sin) * (0.5 / n as f64)
                }
            })
            .collect();
        lambda = y.iter().copied().fold(0.0, f64::max);
        x = y.iter().map(|v| v / lambda).collect();
    }
    lambda
}

impl CreaseFan {
    /// The fan of a face whose nodes all refine towards one F-face `f1` with one sharp
    /// edge and no corner vertex, if its F-faces converge within [`MAX_FAN_LEVELS`].
    fn new(f1: &FeatureFace, radius: f64) -> Option<CreaseFan> {
        let n = f1.p.len();
        let sharp: Vec<usize> = (0..n).filter(|&i| f1.sharp[i]).collect();
        let &[edge] = sharp.as_slice() else {
            return None;
        };
        if f1.pinned.iter().any(|&p| p) {
            return None;
        }
        let rate = crease_face_rate(n, edge);
        let count = (FAN_CONVERGED.ln() / rate.ln()).ceil() as usize + 2;
        if !(rate > 0.5 && rate < 1.0) || count > MAX_FAN_LEVELS {
            return None;
        }
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let angles: Vec<(f64, f64)> = (0..n).map(|j| (j as f64 * step).sin_cos()).collect();
        let (c0, c1) = (edge, (edge + 1) % n);
        let mut levels = Vec::with_capacity(count + 1);
        let mut face = f1.p.clone();
        for _ in 0..=count {
            let (mut sum, mut a, mut b) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
            for (&x, &(sin, cos)) in face.iter().zip(&angles) {
                sum += x;
                a += x * cos;
                b += x * sin;
            }
            let level = FanLevel {
                centre: sum * (0.75 / n as f64),
                a,
                b,
                crease: [face[c0], face[c1]],
            };
            let scale = 0.5 / n as f64;
            let next: Vec<DVec3> = (0..n)
                .map(|t| {
                    if t == c0 {
                        face[c0] * 0.75 + face[c1] * 0.25
                    } else if t == c1 {
                        face[c1] * 0.75 + face[c0] * 0.25
                    } else {
                        let (sin, cos) = angles[t];
                        face[t] * 0.25 + level.centre + (level.a * cos + level.b * sin) * scale
                    }
                })
                .collect();
            levels.push(level);
            face = next;
        }
        Some(CreaseFan {
            anchor: (f1.p[c0] + f1.p[c1]) * 0.5,
            first: f1.p.clone(),
            edge,
            levels,
            rate,
            power: std::f64::consts::LN_2 / (1.0 / rate).ln(),
            radius,
        })
    }

    /// The deepest level a sample reaches (the table holds one more).
    fn depth(&self) -> usize {
        self.levels.len() - 2
    }

    /// The indices in F_1 of a node's vertex, next and previous corner, if the node's
    /// face 2 is F_1 from one of its corners.
    fn corners_of(&self, star: &FeatureStar) -> Option<[usize; 3]> {
        let n = self.first.len();
        let f = &star[2];
        if f.p.len() != n {
            return None;
        }
        let o = self.first.iter().position(|&q| q == f.p[0])?;
        (0..n)
            .all(|t| f.p[t] == self.first[(o + t) % n])
            .then_some([o, (o + 1) % n, (o + n - 1) % n])
    }

    /// The node `star` (a level-1 node of the face) as the fan's level-1 state.
    fn start(&self, star: &FeatureStar, idx: [usize; 3]) -> FanState {
        FanState {
            v: star[0].clone(),
            e_lead: star[1].clone(),
            e_trail: star[3].clone(),
            f: idx.map(|t| self.first[t]),
            m: 1,
        }
    }

    /// F_(m+1)'s corners at `idx` (the corner children of F_m's) with their kinds.
    fn children(&self, state: &FanState, idx: [usize; 3]) -> [(DVec3, CornerKind); 3] {
        let n = self.first.len();
        let (level, next) = (&self.levels[state.m - 1], &self.levels[state.m]);
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let scale = 0.5 / n as f64;
        std::array::from_fn(|q| {
            let t = idx[q];
            if t == self.edge {
                (next.crease[0], CornerKind::Crease)
            } else if t == (self.edge + 1) % n {
                (next.crease[1], CornerKind::Crease)
            } else {
                let (sin, cos) = (t as f64 * step).sin_cos();
                let x = state.f[q] * 0.25 + level.centre + (level.a * cos + level.b * sin) * scale;
                (x, CornerKind::Smooth)
            }
        })
    }

    /// The corner child `at` of face j of the state's star (face 2: F_m, from
    /// `children`); `x_last` stands for face k's previous one (its F-face's last corner).
    fn corner(
        state: &FanState,
        children: &[(DVec3, CornerKind); 3],
        j: usize,
        at: Near,
        k: usize,
        x_last: Option<(DVec3, CornerKind)>,
    ) -> Option<(DVec3, CornerKind)> {
        let f = match j {
            2 => {
                return Some(match at {
                    Near::At => children[0],
                    Near::Next => children[1],
                    Near::Prev => children[2],
                })
            }
            0 => &state.v,
            1 => &state.e_lead,
            _ => &state.e_trail,
        };
        match at {
            Near::At => Some((corner_point(&f.p, 0), CornerKind::Smooth)),
            Near::Next => feature_corner(f, 1),
            Near::Prev if j == k => x_last,
            Near::Prev => feature_corner(f, f.p.len() - 1),
        }
    }

    /// One step towards M: the node of level m + 1.
    fn advance(&self, state: &FanState, idx: [usize; 3]) -> Option<FanState> {
        let ch = self.children(state, idx);
        let [v, e_lead, e_trail] = child_ring(2, |j, at| Self::corner(state, &ch, j, at, 2, None))?;
        Some(FanState {
            v,
            e_lead,
            e_trail,
            f: ch.map(|c| c.0),
            m: state.m + 1,
        })
    }

    /// The child star of the state's node in quadrant k ≠ 2 (no F-face left in it).
    fn child(&self, state: &FanState, idx: [usize; 3], k: usize) -> Option<FeatureStar> {
        let ch = self.children(state, idx);
        let x = match k {
            0 => &state.v,
            1 => &state.e_lead,
            _ => &state.e_trail,
        };
        let (corners, sharp) = f_face_corners(x);
        let x_last = corners.last().copied();
        let [v, e_lead, e_trail] =
            child_ring(k, |j, at| Self::corner(state, &ch, j, at, k, x_last))?;
        Some(vec![v, e_lead, feature_face(&corners, &sharp), e_trail])
    }

    /// log₂ of the node radius φ(N) at chart radius N, and φ'/φ.
    fn log_radius(&self, radius: f64) -> (f64, f64) {
        if radius >= self.radius {
            return (radius.log2(), 1.0 / radius);
        }
        let (p, x) = (self.power, radius / self.radius);
        let ln_g = p * x.ln() + (p - 1.0) * (1.0 - x);
        (
            self.radius.log2() + ln_g / std::f64::consts::LN_2,
            (p / x - (p - 1.0)) / self.radius,
        )
    }

    /// The level of node point u (its band: node radius 2^−level) and the radius and
    /// φ'/φ there.
    fn level_of(&self, u: DVec2) -> (f64, f64, f64) {
        let radius = u.length();
        if radius == 0.0 {
            return (f64::INFINITY, f64::NEG_INFINITY, 0.0);
        }
        let (log_phi, dlog_phi) = self.log_radius(radius);
        (
            -(log_phi + (u.max_element() / radius).log2()),
            log_phi,
            dlog_phi,
        )
    }

    /// The point of the ray from M along `dir` at `level` (bisection on ln N).
    fn ray_at_level(&self, dir: DVec2, level: f64) -> DVec2 {
        let (mut lo, mut hi) = ((1e-300f64).ln(), 2f64.ln());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.level_of(dir * mid.exp()).0 > level {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        dir * hi.exp()
    }

    /// Position, ∂s, ∂t and exact normal on level-1 node `star` at its parameter `st`,
    /// reparameterized about its corner (1, 1).
    fn sample(
        &self,
        star: &FeatureStar,
        st: DVec2,
    ) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let idx = self.corners_of(star)?;
        let u = DVec2::ONE - st;
        let (level, _, _) = self.level_of(u);
        if level < FAN_NORMAL_LEVEL as f64 {
            return self.sample_in(star, idx, u);
        }
        // Deep in the fan: the ring is then 2^−level wide across the line its points
        // converge onto, below what positions resolve; derivatives and normal from the
        // same ray at FAN_NORMAL_LEVEL, the position exact (M beyond the table).
        let radius = u.length();
        let dir = if radius > 0.0 {
            u / radius
        } else {
            DVec2::splat(std::f64::consts::FRAC_1_SQRT_2)
        };
        let (_, ds, dt, normal) = self.sample_in(
            star,
            idx,
            self.ray_at_level(dir, FAN_NORMAL_LEVEL as f64 - 0.5),
        )?;
        let p = if level < self.depth() as f64 {
            self.sample_in(star, idx, u)?.0
        } else {
            self.anchor
        };
        Some((p, ds, dt, normal))
    }

    /// [`CreaseFan::sample`] at node point u = 1 − st off M.
    fn sample_in(
        &self,
        star: &FeatureStar,
        idx: [usize; 3],
        u: DVec2,
    ) -> Option<(DVec3, DVec3, DVec3, Option<DVec3>)> {
        let radius = u.length();
        let (level, log_phi, dlog_phi) = self.level_of(u);
        let mut m = level.floor() as usize;
        // w = 2^m·u·φ(N)/N: the point in level m's node (its largest coordinate in (½, 1]).
        let mut scale = (m as f64 + log_phi - radius.log2()).exp2();
        let mut w = u * scale;
        while w.max_element() <= 0.5 && m < self.depth() {
            m += 1;
            scale *= 2.0;
            w *= 2.0;
        }
        // d(w)/d(u) = scale·(I + u uᵀ·(φ'/φ − 1/N)/N); d(local)/d(st) is the same.
        let radial = (dlog_phi - 1.0 / radius) / radius;
        let dw = DMat2::from_cols(u * u.x, u * u.y) * radial + DMat2::IDENTITY;
        let dw = dw * scale;
        let mut state = self.start(star, idx);
        for _ in 0..m {
            state = self.advance(&state, idx)?;
        }
        let local = DVec2::ONE - w;
        let (k, child_uv, step) = pick_quadrant(local);
        debug_assert_ne!(k, 2);
        let child = self.child(&state, idx, k)?;
        let (p, pu, pv, normal) = eval_feature(&child, child_uv, MAX_DEPTH)?;
        let (ds, dt) = to_start(pu, pv, step * dw);
        Some((p, ds, dt, normal))
    }
}

#[cfg(test)]
mod large_crease_face_tests {
    //! [`CreaseFan`] on the 258-gon of cube_crease_high's decayed cage (face 0, its edge 0
    //! on the boundary; docs/tessellation.md, "A face with one sharp edge, anchored only
    //! up to quads").
    use super::*;
    use crate::subdiv::doo_sabin_eval::features::{feature_child, FaceLevelOne};
    use crate::subdiv::doo_sabin_eval::smooth::centroid;
    use crate::subdiv::Scheme;

    fn decayed() -> SubdivSurface {
        crate::subdiv::surface::corpus_surface("cube_crease_high", Scheme::DooSabin)
            .decayed_cage()
            .unwrap()
    }

    /// The level-1 nodes of the smooth corners of `face` (all of the 258-gon's but its two
    /// crease corners).
    fn nodes(s: &SubdivSurface, face: usize) -> Vec<FeatureStar> {
        let charts = FaceLevelOne::new(s, face);
        s.base_level()
            .topo
            .face_half_edges(face)
            .map(|h| charts.one.corner_child[h as usize])
            .filter(|&y| y != u32::MAX)
            .map(|y| charts.node(y).unwrap().0)
            .collect()
    }

    fn fan(nodes: &[FeatureStar], radius: f64) -> CreaseFan {
        CreaseFan::new(&nodes[0][2], radius).unwrap()
    }

    /// The node parameter whose fan image is the old (dyadic) parameter with u = 1 − st:
    /// the same direction, radius N with φ(N) = |u| (bisection on ln N).
    fn fan_param(fan: &CreaseFan, u: DVec2) -> DVec2 {
        let target = u.length().log2();
        let (mut lo, mut hi) = ((1e-300f64).ln(), 2f64.ln());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if fan.log_radius(mid.exp()).0 < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        DVec2::ONE - u / u.length() * (0.5 * (lo + hi)).exp()
    }

    fn diagonal(s: &SubdivSurface) -> f64 {
        let p = s.base_positions();
        let lo = p.iter().fold(DVec3::INFINITY, |a, q| a.min(*q));
        let hi = p.iter().fold(DVec3::NEG_INFINITY, |a, q| a.max(*q));
        (hi - lo).length()
    }

    /// Every V- and E-face without a sharp edge of the descent of every node towards M at
    /// levels 1–3 is a face of the decayed cage's refinement (vertex for vertex), and the
    /// fan evaluates its centroid, a limit point, at the node corner it anchors (with and
    /// without the radial reparameterization).
    #[test]
    fn crease_fan_anchors_are_limit_points_of_the_refinement() {
        let s = decayed();
        let nodes = nodes(&s, 0);
        assert_eq!(nodes.len(), 256);
        let fans = [fan(&nodes, FAN_RADIUS), fan(&nodes, 0.0)];
        let diag = diagonal(&s);
        let key = |c: DVec3| (c * 1e9).round().as_i64vec3().to_array();
        let (mut vertices, mut evaluated, mut checked) = (0.0f64, 0.0f64, 0);
        for level in 1..=3 {
            let (refined, positions) = s.refine(level);
            let t = &refined.topo;
            let mut faces = std::collections::HashMap::new();
            for f in 0..t.face_count() {
                if t.face_edges(f)
                    .any(|e| refined.edge_sharpness[e as usize] > 0.0)
                {
                    continue;
                }
                let p: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
                faces.insert(key(centroid(&p)), p);
            }
            for star in &nodes {
                let idx = fans[0].corners_of(star).unwrap();
                let mut state = fans[0].start(star, idx);
                for _ in 1..level {
                    state = fans[0].advance(&state, idx).unwrap();
                }
                let h = 2f64.powi(1 - level as i32);
                for (face, u) in [
                    (&state.v, DVec2::splat(h)),
                    (&state.e_lead, DVec2::new(0.0, h)),
                    (&state.e_trail, DVec2::new(h, 0.0)),
                ] {
                    if face.sharp.iter().any(|&x| x) {
                        continue;
                    }
                    let found = &faces[&key(centroid(&face.p))];
                    assert_eq!(found.len(), face.p.len());
                    for q in found {
                        let d = face
                            .p
                            .iter()
                            .map(|p| p.distance(*q))
                            .fold(f64::MAX, f64::min);
                        vertices = vertices.max(d / diag);
                    }
                    let known = centroid(found);
                    for fan in &fans {
                        let (p, _, _, _) = fan.sample(star, fan_param(fan, u)).unwrap();
                        evaluated = evaluated.max(p.distance(known) / diag);
                    }
                    checked += 1;
                }
            }
        }
        eprintln!(
            "{checked} anchors: vertices {vertices:e}, evaluated {evaluated:e} of the diagonal"
        );
        assert!(checked > 1500, "{checked}");
        assert!(
            vertices < 1e-14 && evaluated < 1e-14,
            "{vertices:e} {evaluated:e}"
        );
    }

    /// The fan's ring steps (F-face corners from the tabled Fourier sums) are
    /// [`feature_child`] towards face 2 on the whole star, 60 levels deep.
    #[test]
    fn crease_fan_ring_steps_are_feature_child() {
        let s = decayed();
        let nodes = nodes(&s, 0);
        let fan = fan(&nodes, FAN_RADIUS);
        let mut worst = 0.0f64;
        for star in nodes.iter().step_by(37).chain([&nodes[0], &nodes[255]]) {
            let idx = fan.corners_of(star).unwrap();
            let mut state = fan.start(star, idx);
            let mut full = star.clone();
            for _ in 0..45 {
                state = fan.advance(&state, idx).unwrap();
                full = feature_child(&full, 2).unwrap();
                for (a, b) in [
                    (&state.v, &full[0]),
                    (&state.e_lead, &full[1]),
                    (&state.e_trail, &full[3]),
                ] {
                    assert_eq!((&a.sharp, &a.pinned), (&b.sharp, &b.pinned));
                    for (p, q) in a.p.iter().zip(&b.p) {
                        worst = worst.max(p.distance(*q));
                    }
                }
                let f = &full[2].p;
                for (q, &t) in [0, 1, f.len() - 1].iter().enumerate() {
                    worst = worst.max(state.f[q].distance(f[t]));
                }
            }
        }
        eprintln!("ring steps against feature_child: {worst:e}");
        assert!(worst < 1e-14, "{worst:e}");
    }

    /// ∂s, ∂t are the central differences (h = 10⁻⁵ of the distance to M) at points of
    /// levels 0–17, with and without the radial reparameterization (whose chart is C¹ at
    /// N = R; without it, deeper points are too near the node corner for differences in
    /// f64).
    #[test]
    fn crease_fan_derivatives_are_the_finite_differences() {
        let s = decayed();
        let nodes = nodes(&s, 0);
        let mut worst = 0.0f64;
        for radius in [FAN_RADIUS, 0.0] {
            let fan = fan(&nodes, radius);
            for star in nodes.iter().step_by(51) {
                for (k, dir) in [(1.0, 0.3), (0.7, 1.0), (1.0, 1.0)].into_iter().enumerate() {
                    let dir = DVec2::new(dir.0, dir.1).normalize();
                    for level in [0.3, 1.7, 4.2, 9.6, 17.1] {
                        let st = DVec2::ONE - fan.ray_at_level(dir, level + 0.1 * k as f64);
                        let h = 1e-5 * (DVec2::ONE - st).length();
                        let (_, ds, dt, _) = fan.sample(star, st).unwrap();
                        let at = |d: DVec2| fan.sample(star, st + d).unwrap().0;
                        let fd_s = (at(DVec2::new(h, 0.0)) - at(DVec2::new(-h, 0.0))) / (2.0 * h);
                        let fd_t = (at(DVec2::new(0.0, h)) - at(DVec2::new(0.0, -h))) / (2.0 * h);
                        let scale = ds.length().max(dt.length());
                        worst = worst
                            .max((fd_s - ds).length() / scale)
                            .max((fd_t - dt).length() / scale);
                    }
                }
            }
        }
        eprintln!("derivatives against central differences: {worst:e} of |∂|");
        assert!(worst < 1e-4, "{worst:e}");
    }

    /// The measurements behind docs/tessellation.md ("A face with one sharp edge, anchored
    /// only up to quads"): λ, the table, and along the descent of a node the distance of
    /// F_m's corner to M, how far the ring's points are off the line from M through it
    /// (the ring collapses onto that line, ½ per level, while it shrinks by λ), the normal
    /// at the node's V-face anchor region and the cost of a sample.
    /// `cargo test --release --lib crease_fan_measurements -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn crease_fan_measurements() {
        let s = decayed();
        let nodes = nodes(&s, 0);
        let start = std::time::Instant::now();
        let fan = fan(&nodes, FAN_RADIUS);
        eprintln!(
            "n {}: λ {} p {:.2} levels to 1e-13 {} (table built in {:?})",
            fan.first.len(),
            fan.rate,
            fan.power,
            fan.depth(),
            start.elapsed()
        );
        let diag = diagonal(&s);
        for ni in [0usize, 64, 128, 192, 255] {
            let star = &nodes[ni];
            let idx = fan.corners_of(star).unwrap();
            let mut state = fan.start(star, idx);
            let mut m = 0;
            for d in [0usize, 1, 2, 5, 10, 20, 30, 40, 50, 100, 300] {
                while m < d {
                    state = fan.advance(&state, idx).unwrap();
                    m += 1;
                }
                let axis = (state.f[0] - fan.anchor).normalize();
                let off = |p: DVec3| {
                    let r = p - fan.anchor;
                    (r - axis * r.dot(axis)).length()
                };
                let ring = [&state.v, &state.e_lead, &state.e_trail];
                let width = ring
                    .iter()
                    .flat_map(|f| f.p.iter())
                    .map(|&p| off(p))
                    .fold(0.0, f64::max);
                let plain = FanState {
                    v: state.v.clone(),
                    e_lead: state.e_lead.clone(),
                    e_trail: state.e_trail.clone(),
                    f: state.f,
                    m: state.m,
                };
                let child = fan.child(&plain, idx, 0).unwrap();
                let (_, pu, pv, _) = eval_feature(&child, DVec2::splat(0.5), MAX_DEPTH).unwrap();
                let normal = pu.cross(pv).normalize();
                eprintln!(
                    "node {ni} level {d}: |F − M| {:.3e}, ring off the line {:.3e} of the diagonal, \
                     normal {:.3?}",
                    (state.f[0] - fan.anchor).length() / diag,
                    width / diag,
                    normal
                );
            }
        }
        for (radius, name) in [(FAN_RADIUS, "radial"), (0.0, "node parameter")] {
            let fan = self::fan(&nodes, radius);
            for level in [1.0, 10.0, 100.0, 1000.0] {
                let st = DVec2::ONE - fan.ray_at_level(DVec2::new(0.6, 0.8), level);
                let start = std::time::Instant::now();
                for star in &nodes {
                    std::hint::black_box(fan.sample(star, st));
                }
                eprintln!(
                    "{name}: level {level}: chart radius {:.3e}, {:.1} µs per sample",
                    (DVec2::ONE - st).length(),
                    start.elapsed().as_secs_f64() * 1e6 / nodes.len() as f64
                );
            }
        }
    }
}
