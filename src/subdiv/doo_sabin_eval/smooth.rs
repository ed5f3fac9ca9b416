//! The smooth Doo–Sabin evaluation (docs/tessellation.md, "Doo-Sabin parameterization"):
//! a node is four polygons of positions, refined by the corner masks until its 3×3
//! control points are a regular grid, then evaluated as a biquadratic B-spline.

use std::cell::RefCell;
use std::rc::Rc;

use glam::{DMat2, DVec2, DVec3};

use super::{Star, MAX_DEPTH};
use crate::mesh::INVALID;
use crate::subdiv::crease::Rule;
use crate::subdiv::doo_sabin::{
    corner_points_fourier, face_limit, with_corner_weights, TABLED_SIZES,
};
use crate::subdiv::patch::bilinear;
use crate::subdiv::surface::SubdivSurface;

/// The smooth Doo–Sabin point of corner `t` of a polygon.
pub(super) fn corner_point(face: &[DVec3], t: usize) -> DVec3 {
    let n = face.len();
    if n == 4 {
        // 9/16, 3/16, 1/16, 3/16 (the general weights at n = 4, as exact binary fractions).
        let at = |k: usize| face[(t + k) & 3];
        return (at(0) * 9.0 + (at(1) + at(3)) * 3.0 + at(2)) * (1.0 / 16.0);
    }
    with_corner_weights(n, |w| {
        w.iter()
            .enumerate()
            .map(|(k, &w)| face[(t + k) % n] * w)
            .sum()
    })
}

/// [`corner_point`] of every corner of `face` (O(n) beyond the weight table).
pub(super) fn corner_points(face: &[DVec3]) -> Vec<DVec3> {
    if face.len() > TABLED_SIZES {
        return corner_points_fourier(face);
    }
    (0..face.len()).map(|t| corner_point(face, t)).collect()
}

/// The star of the child vertex spawned by corner 0 of face `k` of `star`, in node order
/// (V-face of the centre, E-face of the face's leading edge, its F-face, E-face of its
/// trailing edge).
pub(super) fn child_star(star: &Star, k: usize) -> Star {
    let m = star.len();
    let x = &star[k];
    let before = &star[(k + m - 1) % m]; // shares x's leading edge
    let after = &star[(k + 1) % m]; // shares x's trailing edge
    let c = corner_point(x, 0);
    let v_face = (0..m)
        .map(|j| corner_point(&star[(k + j) % m], 0))
        .collect();
    let e_lead = vec![
        c,
        corner_point(before, 0),
        corner_point(before, before.len() - 1),
        corner_point(x, 1),
    ];
    let f_face = corner_points(x);
    let e_trail = vec![
        c,
        corner_point(x, x.len() - 1),
        corner_point(after, 1),
        corner_point(after, 0),
    ];
    vec![v_face, e_lead, f_face, e_trail]
}

pub(super) const CORNERS: [DVec2; 4] = [
    DVec2::new(0.0, 0.0),
    DVec2::new(1.0, 0.0),
    DVec2::new(1.0, 1.0),
    DVec2::new(0.0, 1.0),
];

/// The quadrant of a node holding `uv`: child k has its (1,1) at the node's corner k,
/// (1,0) and (0,1) at the midpoints of the node sides towards corners k − 1 and k + 1,
/// (0,0) at the centre. Returns k, the child's parameter and d(child uv)/d(node uv).
pub(super) fn pick_quadrant(uv: DVec2) -> (usize, DVec2, DMat2) {
    let k = match (uv.x >= 0.5, uv.y >= 0.5) {
        (false, false) => 0,
        (true, false) => 1,
        (true, true) => 2,
        (false, true) => 3,
    };
    let centre = DVec2::splat(0.5);
    let a = (CORNERS[k] + CORNERS[(k + 3) % 4]) * 0.5 - centre;
    let b = (CORNERS[k] + CORNERS[(k + 1) % 4]) * 0.5 - centre;
    let inv = DMat2::from_cols(a, b).inverse();
    (k, inv * (uv - centre), inv)
}

/// The 3×3 control grid of a node whose four faces are quads, `grid[i][j]` with i along
/// u and j along v (see [`Star`] for the face layout).
fn regular_grid(star: &Star) -> Option<[[DVec3; 3]; 3]> {
    if star.iter().any(|f| f.len() != 4) {
        return None;
    }
    let mut g = [[DVec3::ZERO; 3]; 3];
    g[1][1] = star[0][0];
    // Face k: centre, then the vertices towards corner k − 1's side, corner k, and the
    // side towards corner k + 1.
    let cells = [
        [(0, 1), (0, 0), (1, 0)],
        [(1, 0), (2, 0), (2, 1)],
        [(2, 1), (2, 2), (1, 2)],
        [(1, 2), (0, 2), (0, 1)],
    ];
    for (face, cell) in star.iter().zip(cells) {
        for (t, (i, j)) in cell.into_iter().enumerate() {
            g[i][j] = face[t + 1];
        }
    }
    Some(g)
}

/// Uniform quadratic B-spline basis on [0, 1] and its derivative.
fn quadratic(t: f64) -> ([f64; 3], [f64; 3]) {
    (
        [0.5 * (1.0 - t) * (1.0 - t), 0.5 + t - t * t, 0.5 * t * t],
        [t - 1.0, 1.0 - 2.0 * t, t],
    )
}

/// The biquadratic B-spline patch over a 3×3 grid: position, ∂u, ∂v.
pub fn eval_biquadratic(grid: &[[DVec3; 3]; 3], uv: DVec2) -> (DVec3, DVec3, DVec3) {
    let (bu, du) = quadratic(uv.x);
    let (bv, dv) = quadratic(uv.y);
    let (mut p, mut pu, mut pv) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for i in 0..3 {
        for j in 0..3 {
            p += grid[i][j] * (bu[i] * bv[j]);
            pu += grid[i][j] * (du[i] * bv[j]);
            pv += grid[i][j] * (bu[i] * dv[j]);
        }
    }
    (p, pu, pv)
}

pub(super) fn centroid(face: &[DVec3]) -> DVec3 {
    face.iter().copied().sum::<DVec3>() / face.len() as f64
}

/// Position, local ∂u, ∂v, and the exact normal where one is known, on a node.
pub(super) fn eval_node(
    root: &Star,
    mut uv: DVec2,
    depth: usize,
) -> (DVec3, DVec3, DVec3, Option<DVec3>) {
    // d(node uv)/d(start uv).
    let mut jac = DMat2::IDENTITY;
    // The current node once below `root` (the root itself is borrowed, often from the
    // per-thread memo).
    let mut owned: Option<Star> = None;
    for d in depth..=MAX_DEPTH {
        let star = owned.as_ref().unwrap_or(root);
        if let Some(grid) = regular_grid(star) {
            let (p, pu, pv) = eval_biquadratic(&grid, uv);
            let (du, dv) = to_start(pu, pv, jac);
            return (p, du, dv, None);
        }
        if let Some(k) = CORNERS.iter().position(|c| (*c - uv).length() < 1e-12) {
            if star[k].len() != 4 {
                // An extraordinary point: the centroid and the face's tangent masks are
                // exact; derivatives by one-sided differences over 1/64 of the node.
                let (position, normal) = face_limit(&star[k]);
                let h = 1.0 / 64.0;
                let inward = DVec2::splat(0.5) - CORNERS[k];
                let (sx, sy) = (inward.x.signum(), inward.y.signum());
                let pu = eval_node(star, uv + DVec2::new(sx * h, 0.0), d).0;
                let pv = eval_node(star, uv + DVec2::new(0.0, sy * h), d).0;
                let (du, dv) =
                    to_start((pu - position) * (sx / h), (pv - position) * (sy / h), jac);
                return (position, du, dv, normal.is_finite().then_some(normal));
            }
        }
        if d == MAX_DEPTH {
            break;
        }
        let (k, child_uv, step) = pick_quadrant(uv);
        let child = child_star(star, k);
        owned = Some(child);
        uv = child_uv;
        jac = step * jac;
    }
    // Bilinear between the corner limit points (centroids) of a tiny node.
    let star = owned.as_ref().unwrap_or(root);
    let c: Vec<DVec3> = star.iter().map(|f| centroid(f)).collect();
    let s = bilinear([c[0], c[1], c[2], c[3]], uv);
    let (du, dv) = to_start(s.du, s.dv, jac);
    (s.position, du, dv, None)
}

/// [∂u ∂v]_start = [∂u ∂v]_node · jac.
pub(super) fn to_start(pu: DVec3, pv: DVec3, jac: DMat2) -> (DVec3, DVec3) {
    (
        pu * jac.x_axis.x + pv * jac.x_axis.y,
        pu * jac.y_axis.x + pv * jac.y_axis.y,
    )
}

/// The cage star of corner `corner` of `face`, starting with that face, if every face
/// in it is free of sharp edges and boundaries and every vertex of them is smooth enough
/// that Doo–Sabin's corner masks alone produce the level-1 vertices.
pub(super) fn smooth_cage_star(
    surface: &SubdivSurface,
    face: usize,
    corner: usize,
) -> Option<Star> {
    let level = surface.base_level();
    let t = &level.topo;
    let positions = surface.base_positions();
    let h0 = t.face_half_edges(face).start + corner as u32;
    debug_assert_eq!(t.corner(h0), corner);
    let mut star = Vec::new();
    let mut h = h0;
    loop {
        let f = t.half_edge(h).face as usize;
        for e in t.face_edges(f) {
            if level.edge_sharpness[e as usize] != 0.0 {
                return None;
            }
        }
        let verts = t.face(f);
        for &w in verts {
            if level.vertex_sharpness[w as usize] != 0.0 || level.rule[w as usize] == Rule::Corner {
                return None;
            }
        }
        let n = verts.len();
        let c = t.corner(h);
        star.push(
            (0..n)
                .map(|k| positions[verts[(c + k) % n] as usize])
                .collect(),
        );
        let twin = t.half_edge(t.prev(h)).twin;
        if twin == INVALID {
            return None;
        }
        h = twin;
        if h == h0 {
            break;
        }
        if star.len() > t.half_edge_count() {
            return None;
        }
    }
    Some(star)
}

/// The level-1 node of corner `corner` of `face` (`None` where its cage star is not
/// smooth), memoized per thread: a tessellation evaluates a patch's samples in a row.
pub(super) fn level_one_node(
    surface: &SubdivSurface,
    face: usize,
    corner: usize,
) -> Option<Rc<Star>> {
    type Memo = Option<((u64, usize, usize), Option<Rc<Star>>)>;
    thread_local! {
        static LAST: RefCell<Memo> = const { RefCell::new(None) };
    }
    let key = (surface.id(), face, corner);
    if let Some(node) = LAST.with(|l| {
        l.borrow()
            .as_ref()
            .filter(|(k, _)| *k == key)
            .map(|(_, n)| n.clone())
    }) {
        return node;
    }
    let node = smooth_cage_star(surface, face, corner).map(|star| Rc::new(child_star(&star, 0)));
    LAST.with(|l| *l.borrow_mut() = Some((key, node.clone())));
    node
}
