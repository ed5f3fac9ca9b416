//! Exact limit evaluation at (face, u, v), feature-adaptively: where the face is a
//! regular patch (Catmull-Clark: B-spline, also along infinitely sharp creases and
//! boundaries; Loop: box spline) evaluate it in closed form; otherwise refine a local
//! neighbourhood of the face one level, step into the child containing (u, v) and try
//! again (as OpenSubdiv's feature-adaptive Far/Bfr patches do). Only the point exactly at
//! an extraordinary vertex never becomes regular; there the vertex's limit mask is exact.

use glam::{DMat2, DVec2, DVec3};

use super::crease::{self, Rule};
use super::level::Level;
use super::limit::limit_point;
use super::patch::{eval_bspline, eval_loop, PatchSample, LOOP_DIRECTIONS, LOOP_LATTICE};
use super::rules::Split;
use super::surface::SubdivSurface;
use crate::mesh::tags::SHARPNESS_INFINITE;
use crate::mesh::Topology;
use crate::tess::LimitSample;

/// Refinement depth after which a sample is interpolated from the tiny face's corners
/// (its size is then 2⁻²⁴ of the base face: far below f32 precision).
const MAX_DEPTH: usize = 24;

/// A face with the one-ring of faces around its vertices: everything its limit surface
/// depends on. Local face 0 is the face of interest.
struct Local {
    level: Level,
    positions: Vec<DVec3>,
}

impl Local {
    /// Extract face `face` of `level` with every face touching one of its vertices.
    fn around(level: &Level, positions: &[DVec3], face: usize) -> Local {
        let topo = &level.topo;
        let mut faces = vec![face as u32];
        for &v in topo.face(face) {
            for f in topo.vertex_faces(v) {
                if !faces.contains(&f) {
                    faces.push(f);
                }
            }
        }
        let mut remap = std::collections::HashMap::new();
        let mut local_positions = Vec::new();
        let mut global = Vec::new();
        let mut offsets = vec![0u32];
        let mut indices = Vec::new();
        for &f in &faces {
            for &v in topo.face(f as usize) {
                let id = *remap.entry(v).or_insert_with(|| {
                    local_positions.push(positions[v as usize]);
                    global.push(v);
                    global.len() as u32 - 1
                });
                indices.push(id);
            }
            offsets.push(indices.len() as u32);
        }
        let local = Topology::build("local patch", global.len(), offsets, indices)
            .expect("a sub-mesh of a valid mesh is valid");
        let edge_sharpness = (0..local.edge_count() as u32)
            .map(|e| {
                let [a, b] = local.edge_vertices(e);
                let ge = topo
                    .find_edge(global[a as usize], global[b as usize])
                    .expect("edge exists globally");
                level.edge_sharpness[ge as usize]
            })
            .collect();
        let vertex_sharpness = global
            .iter()
            .map(|&v| level.vertex_sharpness[v as usize])
            .collect();
        let hole = faces.iter().map(|&f| level.hole[f as usize]).collect();
        Local {
            level: Level::new(local, edge_sharpness, vertex_sharpness, hole),
            positions: local_positions,
        }
    }
}

/// Levels of local refinement before the smooth limit mask is applied at a dart: the
/// smooth mask is not the dart's eigenvector, but its error shrinks with the neighbourhood
/// (by the subdominant eigenvalue, ≤ 0.6, per level), to < 1e-7 of the ring after 32.
const DART_DEPTH: usize = 32;

impl SubdivSurface {
    /// The limit point of vertex `v` of a level whose rules are stationary at `v`; exact
    /// also at darts, which are refined locally first (OpenSubdiv applies the smooth mask
    /// at the dart directly, which is not exact).
    pub fn exact_limit_point(
        &self,
        level: &Level,
        positions: &[DVec3],
        v: u32,
    ) -> Option<super::limit::LimitPoint> {
        if level.rule[v as usize] != Rule::Dart {
            return limit_point(level, self.rules(), positions, v);
        }
        let topo = &level.topo;
        let h = *topo
            .vertex_ring(v)
            .iter()
            .find(|&&h| !level.hole[topo.half_edge(h).face as usize])?;
        let face = topo.half_edge(h).face as usize;
        let mut corner = topo.corner(h);
        let mut local = Local::around(level, positions, face);
        for _ in 0..DART_DEPTH {
            local = self.refine_local(&local, corner);
            if self.rules().split() == Split::Quads {
                // The corner child of a quad split has the vertex at its corner 0.
                corner = 0;
            }
        }
        let local_v = local.level.topo.face(0)[corner];
        limit_point(&local.level, self.rules(), &local.positions, local_v)
    }

    /// Exact limit position, derivatives and unit normal on cage face `face` at `uv`
    /// (for split n-gons, on sub-face `subface`), in the OpenSubdiv Bfr parameterization.
    pub fn evaluate_limit(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> LimitSample {
        let uv = DVec2::new(uv[0] as f64, uv[1] as f64);
        let split = self.rules().split();
        let sample = if self.scheme() == super::Scheme::Bilinear {
            self.eval_bilinear(face, subface, uv)
        } else {
            let n = self.base_level().topo.face_size(face);
            let mut local = Local::around(self.base_level(), self.base_positions(), face);
            if split == Split::Quads && n != 4 {
                // Sub-face i of an n-gon is child quad i after one refinement.
                local = self.refine_local(&local, subface.unwrap_or(0) as usize);
            }
            self.eval_adaptive(local, uv)
        };
        to_limit_sample(sample)
    }

    fn refine_local(&self, local: &Local, child: usize) -> Local {
        let (level, stencils) = local
            .level
            .refine(self.rules(), self.crease_method(), "local patch")
            .expect("the refinement of a valid level is valid");
        let positions = stencils.apply(&local.positions);
        Local::around(&level, &positions, child)
    }

    fn eval_adaptive(&self, mut local: Local, mut uv: DVec2) -> (PatchSample, Option<DVec3>) {
        let split = self.rules().split();
        // d(base uv)/d(local uv) composed so far: [du dv]_base = [du dv]_local · jac.
        let mut jac = DMat2::IDENTITY;
        for depth in 0..=MAX_DEPTH {
            let patch = match split {
                Split::Quads => regular_bspline(&local).map(|g| eval_bspline(&g, uv)),
                Split::Triangles => regular_loop(&local).map(|p| eval_loop(&p, uv)),
            };
            if let Some(s) = patch {
                return (transform(s, jac), None);
            }
            let corners = local.level.topo.face_size(0);
            if let Some(c) = corner_at(uv, corners) {
                let v = local.level.topo.face(0)[c];
                let quads_ok = !self.rules().limit_needs_quads()
                    || local
                        .level
                        .topo
                        .vertex_faces(v)
                        .all(|f| local.level.topo.face_size(f as usize) == 4);
                if (stationary_at(&local.level, v) && quads_ok) || depth == MAX_DEPTH {
                    return self.eval_corner(&local, v, uv, c, jac, depth);
                }
            }
            if depth == MAX_DEPTH {
                return (transform(self.interpolate_corners(&local, uv), jac), None);
            }
            let (child, child_uv, step) = pick_child(split, uv);
            local = self.refine_local(&local, child);
            uv = child_uv;
            jac = step * jac;
        }
        unreachable!("the loop returns at MAX_DEPTH")
    }

    /// At an extraordinary (or feature) vertex: the limit mask gives the exact position
    /// and normal; derivatives by a one-sided difference a short step inside the face.
    fn eval_corner(
        &self,
        local: &Local,
        v: u32,
        uv: DVec2,
        corner: usize,
        jac: DMat2,
        depth: usize,
    ) -> (PatchSample, Option<DVec3>) {
        let limit = self.exact_limit_point(&local.level, &local.positions, v);
        let position = limit.map_or(local.positions[v as usize], |l| l.position);
        // The mask normal is the surface's only where it has one tangent plane at `v`: a
        // smooth vertex or a dart, a crease on the boundary, a corner of one face. On an
        // interior crease or a corner shared by several faces each face has its own
        // one-sided normal (the mask's is their average), so take it from this face's
        // derivatives (du × dv in `to_limit_sample`).
        let topo = &local.level.topo;
        let single_sheet = match local.level.rule[v as usize] {
            Rule::Smooth | Rule::Dart => true,
            Rule::Crease => topo.is_boundary_vertex(v),
            Rule::Corner => topo.vertex_ring(v).len() == 1,
        };
        let normal = limit
            .map(|l| l.normal)
            .filter(|n| n.is_finite() && single_sheet);
        if depth >= MAX_DEPTH {
            // No room left for differences: the tiny face's chords are this face's
            // (one-sided) derivatives.
            let chords = self.interpolate_corners(local, uv);
            let s = PatchSample { position, ..chords };
            return (transform(s, jac), normal);
        }
        let h = 1e-3;
        let (d1, d2) = corner_axes(local.level.topo.face_size(0), corner);
        let sample_at = |p: DVec2| {
            let local = Local {
                level: local.level.clone(),
                positions: local.positions.clone(),
            };
            self.eval_adaptive(local, p).0.position
        };
        // Second-order one-sided differences along two inward directions (the normal of
        // a face at a crease corner comes from them): [q1 q2] = [∂u ∂v]·[d1 d2].
        let one_sided = |d: DVec2| {
            (4.0 * sample_at(uv + d * h) - sample_at(uv + d * (2.0 * h)) - 3.0 * position)
                / (2.0 * h)
        };
        let q1 = one_sided(d1);
        let q2 = one_sided(d2);
        let inv = DMat2::from_cols(d1, d2).inverse();
        let du = q1 * inv.x_axis.x + q2 * inv.x_axis.y;
        let dv = q1 * inv.y_axis.x + q2 * inv.y_axis.y;
        let s = transform(PatchSample { position, du, dv }, jac);
        (s, normal)
    }

    /// Last resort at the depth limit: blend the corner limit points of a tiny face.
    fn interpolate_corners(&self, local: &Local, uv: DVec2) -> PatchSample {
        let face = local.level.topo.face(0);
        let p = |i: usize| {
            limit_point(&local.level, self.rules(), &local.positions, face[i])
                .map_or(local.positions[face[i] as usize], |l| l.position)
        };
        if face.len() == 3 {
            let (a, b, c) = (p(0), p(1), p(2));
            PatchSample {
                position: a + (b - a) * uv.x + (c - a) * uv.y,
                du: b - a,
                dv: c - a,
            }
        } else {
            bilinear([p(0), p(1), p(2), p(3)], uv)
        }
    }

    fn eval_bilinear(
        &self,
        face: usize,
        subface: Option<u32>,
        uv: DVec2,
    ) -> (PatchSample, Option<DVec3>) {
        let level = self.base_level();
        let pos = self.base_positions();
        let verts = level.topo.face(face);
        let n = verts.len();
        let p = |i: usize| pos[verts[i % n] as usize];
        let corners = if n == 4 {
            [p(0), p(1), p(2), p(3)]
        } else {
            let i = subface.unwrap_or(0) as usize;
            let centre = verts.iter().map(|&v| pos[v as usize]).sum::<DVec3>() / n as f64;
            [
                p(i),
                (p(i) + p(i + 1)) * 0.5,
                centre,
                (p(i + n - 1) + p(i)) * 0.5,
            ]
        };
        (bilinear(corners, uv), None)
    }
}

fn bilinear(c: [DVec3; 4], uv: DVec2) -> PatchSample {
    let (u, v) = (uv.x, uv.y);
    PatchSample {
        position: c[0] * (1.0 - u) * (1.0 - v)
            + c[1] * u * (1.0 - v)
            + c[2] * u * v
            + c[3] * (1.0 - u) * v,
        du: (c[1] - c[0]) * (1.0 - v) + (c[2] - c[3]) * v,
        dv: (c[3] - c[0]) * (1.0 - u) + (c[2] - c[1]) * u,
    }
}

fn to_limit_sample((s, normal): (PatchSample, Option<DVec3>)) -> LimitSample {
    let n = normal
        .or_else(|| s.du.cross(s.dv).try_normalize())
        .unwrap_or(DVec3::NAN);
    LimitSample {
        position: s.position.as_vec3(),
        du: s.du.as_vec3(),
        dv: s.dv.as_vec3(),
        normal: n.as_vec3(),
    }
}

/// Local-to-base derivatives: [du dv]_base = [du dv]_local · jac.
fn transform(s: PatchSample, jac: DMat2) -> PatchSample {
    PatchSample {
        position: s.position,
        du: s.du * jac.x_axis.x + s.dv * jac.x_axis.y,
        dv: s.du * jac.y_axis.x + s.dv * jac.y_axis.y,
    }
}

/// Which child of the current face holds `uv`, the child's parameter, and the Jacobian
/// d(child uv)/d(parent uv) (see `Level::child_faces` for the child layouts).
fn pick_child(split: Split, uv: DVec2) -> (usize, DVec2, DMat2) {
    let (u, v) = (uv.x, uv.y);
    let m = |a: f64, b: f64, c: f64, d: f64| DMat2::from_cols(DVec2::new(a, c), DVec2::new(b, d));
    match split {
        // Quad children at corners 0..3, local (0,0) at the corner, rotated.
        Split::Quads => match (u >= 0.5, v >= 0.5) {
            (false, false) => (0, DVec2::new(2.0 * u, 2.0 * v), m(2.0, 0.0, 0.0, 2.0)),
            (true, false) => (
                1,
                DVec2::new(2.0 * v, 2.0 - 2.0 * u),
                m(0.0, 2.0, -2.0, 0.0),
            ),
            (true, true) => (
                2,
                DVec2::new(2.0 - 2.0 * u, 2.0 - 2.0 * v),
                m(-2.0, 0.0, 0.0, -2.0),
            ),
            (false, true) => (
                3,
                DVec2::new(2.0 - 2.0 * v, 2.0 * u),
                m(0.0, -2.0, 2.0, 0.0),
            ),
        },
        Split::Triangles => {
            if u >= 0.5 {
                (1, DVec2::new(2.0 * u - 1.0, 2.0 * v), m(2.0, 0.0, 0.0, 2.0))
            } else if v >= 0.5 {
                (2, DVec2::new(2.0 * u, 2.0 * v - 1.0), m(2.0, 0.0, 0.0, 2.0))
            } else if u + v <= 0.5 {
                (0, DVec2::new(2.0 * u, 2.0 * v), m(2.0, 0.0, 0.0, 2.0))
            } else {
                (
                    3,
                    DVec2::new(1.0 - 2.0 * u, 1.0 - 2.0 * v),
                    m(-2.0, 0.0, 0.0, -2.0),
                )
            }
        }
    }
}

/// The face corner `uv` sits exactly on, if any.
fn corner_at(uv: DVec2, corners: usize) -> Option<usize> {
    let points: &[DVec2] = if corners == 3 {
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ]
    } else {
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ]
    };
    points.iter().position(|c| (*c - uv).length() < 1e-12)
}

/// Two independent parameter directions from a corner into the face.
fn corner_axes(corners: usize, corner: usize) -> (DVec2, DVec2) {
    let d = DVec2::new;
    match (corners, corner) {
        (3, 1) => (d(-1.0, 0.0), d(-1.0, 1.0)),
        (3, 2) => (d(0.0, -1.0), d(1.0, -1.0)),
        (4, 1) => (d(-1.0, 0.0), d(0.0, 1.0)),
        (4, 2) => (d(-1.0, 0.0), d(0.0, -1.0)),
        (4, 3) => (d(1.0, 0.0), d(0.0, -1.0)),
        _ => (d(1.0, 0.0), d(0.0, 1.0)),
    }
}

/// True when no semi-sharp feature at `v` is still decaying (its limit mask is exact).
fn stationary_at(level: &Level, v: u32) -> bool {
    !crease::is_semi_sharp(level.vertex_sharpness[v as usize])
        && level
            .topo
            .vertex_edges(v)
            .iter()
            .all(|&e| !crease::is_semi_sharp(level.edge_sharpness[e as usize]))
}

fn infinitely_sharp(s: f32) -> bool {
    s >= SHARPNESS_INFINITE
}

/// The 4×4 B-spline grid of local face 0 if it is a regular Catmull-Clark patch: every
/// corner smooth with valence 4, or on a straight infinitely sharp crease/boundary
/// running along the face, or a boundary corner; all incident faces quads.
fn regular_bspline(local: &Local) -> Option<[[DVec3; 4]; 4]> {
    let level = &local.level;
    let t = &level.topo;
    if t.face_size(0) != 4 {
        return None;
    }
    let face = t.face(0);
    let face_edges: Vec<u32> = t.face_edges(0).collect();
    // Which face sides (edge i from corner i to i+1) are sharp boundaries of the patch.
    let sharp_side: Vec<bool> = face_edges
        .iter()
        .map(|&e| infinitely_sharp(level.edge_sharpness[e as usize]))
        .collect();
    for (c, &v) in face.iter().enumerate() {
        let ring = t.vertex_ring(v);
        if t.vertex_faces(v).any(|f| t.face_size(f as usize) != 4) {
            return None;
        }
        let sharp: Vec<f32> = level.edge_sharpness_around(v);
        if sharp.iter().any(|&s| crease::is_semi_sharp(s))
            || crease::is_semi_sharp(level.vertex_sharpness[v as usize])
        {
            return None;
        }
        let (a_sharp, b_sharp) = (sharp_side[c], sharp_side[(c + 3) % 4]);
        let ok = match level.rule[v as usize] {
            Rule::Smooth => !t.is_boundary_vertex(v) && ring.len() == 4,
            Rule::Crease => {
                let [i, j] = crease::crease_pair(&sharp);
                let straight = if t.is_boundary_vertex(v) {
                    ring.len() == 2
                } else {
                    ring.len() == 4 && j - i == 2
                };
                // The crease must run along one side of this face at this corner.
                straight && (a_sharp ^ b_sharp)
            }
            Rule::Corner => {
                t.is_boundary_vertex(v)
                    && ring.len() == 1
                    && a_sharp
                    && b_sharp
                    && infinitely_sharp(level.vertex_sharpness[v as usize])
            }
            Rule::Dart => false,
        };
        if !ok {
            return None;
        }
    }
    // Gather: corner c at grid base with axes a (towards corner c+1) and b (towards c−1).
    let bases = [(1i32, 1i32), (2, 1), (2, 2), (1, 2)];
    let a_axis = [(1i32, 0i32), (0, 1), (-1, 0), (0, -1)];
    let b_axis = [(0i32, 1i32), (-1, 0), (0, -1), (1, 0)];
    let mut grid = [[DVec3::NAN; 4]; 4];
    let mut set = |i: i32, j: i32, p: DVec3| {
        if (0..4).contains(&i) && (0..4).contains(&j) {
            grid[i as usize][j as usize] = p;
        }
    };
    let pos = |v: u32| local.positions[v as usize];
    for (c, &v) in face.iter().enumerate() {
        let (bx, by) = bases[c];
        let (ax, ay) = a_axis[c];
        let (cx, cy) = b_axis[c];
        let at = |alpha: i32, beta: i32| (bx + alpha * ax + beta * cx, by + alpha * ay + beta * cy);
        let (i, j) = at(0, 0);
        set(i, j, pos(v));
        let ring = t.vertex_ring(v);
        let edges = t.vertex_edges(v);
        let k = ring
            .iter()
            .position(|&h| t.half_edge(h).face == 0)
            .expect("face 0 in its corner's ring") as i32;
        let boundary = t.is_boundary_vertex(v);
        let edge_end = |m: i32| -> Option<u32> {
            let n = edges.len() as i32;
            let idx = if boundary {
                k + m
            } else {
                (k + m).rem_euclid(n)
            };
            (0..n)
                .contains(&idx)
                .then(|| t.other_vertex(edges[idx as usize], v))
        };
        let diagonal = |m: i32| -> Option<u32> {
            let n = ring.len() as i32;
            let idx = if boundary {
                k + m
            } else {
                (k + m).rem_euclid(n)
            };
            (0..n).contains(&idx).then(|| {
                let h = ring[idx as usize];
                t.dest(t.next(h))
            })
        };
        // Points beyond a sharp side come from reflection, not from the mesh.
        let (beyond_a, beyond_b) = (sharp_side[(c + 3) % 4], sharp_side[c]);
        let mut put = |alpha: i32, beta: i32, v: Option<u32>| {
            if (alpha < 0 && beyond_a) || (beta < 0 && beyond_b) {
                return;
            }
            if let Some(v) = v {
                let (i, j) = at(alpha, beta);
                set(i, j, pos(v));
            }
        };
        put(-1, 1, diagonal(1));
        put(-1, 0, edge_end(2));
        put(-1, -1, diagonal(2));
        put(0, -1, edge_end(-1));
        put(1, -1, diagonal(-1));
    }
    // Phantom rows and columns across sharp sides: p₀ = 2p₁ − p₂ reproduces the crease rules.
    if sharp_side[0] {
        for row in &mut grid {
            row[0] = 2.0 * row[1] - row[2];
        }
    }
    if sharp_side[2] {
        for row in &mut grid {
            row[3] = 2.0 * row[2] - row[1];
        }
    }
    if sharp_side[3] {
        grid[0] = std::array::from_fn(|j| 2.0 * grid[1][j] - grid[2][j]);
    }
    if sharp_side[1] {
        grid[3] = std::array::from_fn(|j| 2.0 * grid[2][j] - grid[1][j]);
    }
    grid.iter().flatten().all(|p| p.is_finite()).then_some(grid)
}

/// The 12 box-spline points of local face 0 if it is a regular Loop patch (three smooth
/// valence-6 corners).
fn regular_loop(local: &Local) -> Option<[DVec3; 12]> {
    let level = &local.level;
    let t = &level.topo;
    let face = t.face(0);
    for &v in face {
        if level.rule[v as usize] != Rule::Smooth || t.is_boundary_vertex(v) || t.valence(v) != 6 {
            return None;
        }
        if level
            .edge_sharpness_around(v)
            .iter()
            .any(|&s| crease::is_sharp(s))
        {
            return None;
        }
    }
    let corner_lattice = [(0i32, 0i32), (1, 0), (0, 1)];
    // Direction index (in LOOP_DIRECTIONS) of each corner's edge along the face.
    let start = [0usize, 2, 4];
    let mut points = [DVec3::NAN; 12];
    for (c, &v) in face.iter().enumerate() {
        let ring = t.vertex_ring(v);
        let edges = t.vertex_edges(v);
        let k = ring.iter().position(|&h| t.half_edge(h).face == 0)?;
        let (cx, cy) = corner_lattice[c];
        points[lattice_index(cx, cy)?] = local.positions[v as usize];
        for m in 0..6 {
            let (dx, dy) = LOOP_DIRECTIONS[(start[c] + m) % 6];
            if let Some(idx) = lattice_index(cx + dx, cy + dy) {
                let u = t.other_vertex(edges[(k + m) % 6], v);
                points[idx] = local.positions[u as usize];
            }
        }
    }
    points.iter().all(|p| p.is_finite()).then_some(points)
}

fn lattice_index(a: i32, b: i32) -> Option<usize> {
    LOOP_LATTICE.iter().position(|&p| p == (a, b))
}
