//! Butterfly refinement in regular regions on the triangular lattice, without topology.
//!
//! Where every vertex within [`RADIUS`] − 1 rings of a triangle is smooth, interior and of
//! valence 6 and none of their edges is sharp, every butterfly stencil the next levels need is the
//! 8-point rule (ends ½, opposite vertices t, wings −t/2), and the neighbourhood is a
//! patch of the regular triangular lattice. Evaluation ([`super::butterfly_eval`]) then
//! refines a fixed window of lattice points around the triangle holding (u, v) by index
//! tables instead of refining a local mesh: the same arithmetic on the same points, a
//! few hundred multiply-adds per level instead of a `Level::refine` and a `Topology`
//! per level.
//!
//! Lattice coordinates (i, j) are axial: the triangle of interest T has corners (0, 0),
//! (1, 0), (0, 1) at its local vertices 0, 1, 2 (its parameter (u, v) is the lattice
//! point (u, v)); the six neighbours of a point are ±(1, 0), ±(0, 1), ±(1, −1), and the
//! graph distance is max(|Δi|, |Δj|, |Δi + Δj|). The window is every lattice point
//! within distance [`RADIUS`] of T's corners; refining it and re-centring on the child
//! triangle (children in `Level::child_faces` order: the corners, then the middle one
//! rotated by 180°) gives the child's window at the same radius, because a child point
//! at distance r from the child triangle only reads parent points within r/2 + 3/2 of T.

use std::sync::OnceLock;

use glam::DVec3;

use crate::mesh::INVALID;
use crate::subdiv::crease::Rule;
use crate::subdiv::level::Level;

/// Rings of lattice points kept around the triangle (the fixed point of r = r/2 + 3/2).
pub const RADIUS: i32 = 3;

/// The six neighbour offsets, counter-clockwise from (1, 0).
const NEIGHBOURS: [[i32; 2]; 6] = [[1, 0], [0, 1], [-1, 1], [-1, 0], [0, -1], [1, -1]];

fn distance(a: [i32; 2], b: [i32; 2]) -> i32 {
    let (di, dj) = (a[0] - b[0], a[1] - b[1]);
    di.abs().max(dj.abs()).max((di + dj).abs())
}

fn add(a: [i32; 2], b: [i32; 2]) -> [i32; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn sub(a: [i32; 2], b: [i32; 2]) -> [i32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// The lattice rotated by 60° counter-clockwise about the origin.
fn rotate(a: [i32; 2]) -> [i32; 2] {
    [-a[1], a[0] + a[1]]
}

/// How one child window point is computed from the parent window.
#[derive(Clone, Copy, Debug)]
enum Tap {
    /// A parent vertex, kept (the scheme interpolates).
    Vertex(u16),
    /// An edge point: the two ends, the two opposite vertices, the four wings.
    Edge {
        ends: [u16; 2],
        opposite: [u16; 2],
        wings: [u16; 4],
    },
}

struct Tables {
    points: Vec<[i32; 2]>,
    /// Window index of (i, j), offset by `OFFSET`, or `u16::MAX` outside the window.
    index: Vec<u16>,
    children: [Vec<Tap>; 4],
}

const OFFSET: i32 = RADIUS + 1;
const SIDE: i32 = 2 * RADIUS + 4;

impl Tables {
    fn lookup(&self, p: [i32; 2]) -> Option<u16> {
        let (i, j) = (p[0] + OFFSET, p[1] + OFFSET);
        if !(0..SIDE).contains(&i) || !(0..SIDE).contains(&j) {
            return None;
        }
        let k = self.index[(i * SIDE + j) as usize];
        (k != u16::MAX).then_some(k)
    }

    fn build() -> Tables {
        let corners = [[0, 0], [1, 0], [0, 1]];
        let mut points = Vec::new();
        let mut index = vec![u16::MAX; (SIDE * SIDE) as usize];
        for i in -OFFSET..SIDE - OFFSET {
            for j in -OFFSET..SIDE - OFFSET {
                let p = [i, j];
                if corners.iter().map(|&c| distance(p, c)).min() <= Some(RADIUS) {
                    index[((i + OFFSET) * SIDE + j + OFFSET) as usize] = points.len() as u16;
                    points.push(p);
                }
            }
        }
        let mut tables = Tables {
            points,
            index,
            children: Default::default(),
        };
        // Child c's triangle in the child lattice: origin + i·U + j·V.
        let frames: [([i32; 2], [i32; 2], [i32; 2]); 4] = [
            ([0, 0], [1, 0], [0, 1]),
            ([1, 0], [1, 0], [0, 1]),
            ([0, 1], [1, 0], [0, 1]),
            ([1, 1], [-1, 0], [0, -1]),
        ];
        for (c, &(origin, u, v)) in frames.iter().enumerate() {
            let taps = tables
                .points
                .iter()
                .map(|&p| {
                    let q = [
                        origin[0] + p[0] * u[0] + p[1] * v[0],
                        origin[1] + p[0] * u[1] + p[1] * v[1],
                    ];
                    tables.tap(q)
                })
                .collect();
            tables.children[c] = taps;
        }
        tables
    }

    /// The stencil of child-lattice point `q` in parent window indices.
    fn tap(&self, q: [i32; 2]) -> Tap {
        let at = |p: [i32; 2]| {
            self.lookup(p)
                .expect("a child window point reads only parent window points")
        };
        let d = match (q[0].rem_euclid(2), q[1].rem_euclid(2)) {
            (0, 0) => return Tap::Vertex(at([q[0] / 2, q[1] / 2])),
            (1, 0) => [1, 0],
            (0, 1) => [0, 1],
            _ => [-1, 1],
        };
        let a = [(q[0] - d[0]).div_euclid(2), (q[1] - d[1]).div_euclid(2)];
        let b = add(a, d);
        // The two common neighbours of a and b, and the wings beyond each triangle's
        // other two edges (the parallelogram points x + apex − y).
        let apexes: Vec<[i32; 2]> = NEIGHBOURS
            .iter()
            .map(|&n| add(a, n))
            .filter(|&x| distance(x, b) == 1)
            .collect();
        let [c0, c1] = [apexes[0], apexes[1]];
        let wing = |x: [i32; 2], apex: [i32; 2], y: [i32; 2]| at(sub(add(x, apex), y));
        Tap::Edge {
            ends: [at(a), at(b)],
            opposite: [at(c0), at(c1)],
            wings: [
                wing(a, c0, b),
                wing(b, c0, a),
                wing(a, c1, b),
                wing(b, c1, a),
            ],
        }
    }
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(Tables::build)
}

/// Number of points in a window.
pub fn window_len() -> usize {
    tables().points.len()
}

/// Window indices of T's corners (0, 0), (1, 0), (0, 1).
pub fn corner_indices() -> [usize; 3] {
    let t = tables();
    [[0, 0], [1, 0], [0, 1]].map(|p| t.lookup(p).expect("T is in its window") as usize)
}

/// Refine `window` once with tension `tension` and re-centre it on child `child`.
pub fn refine(window: &[DVec3], child: usize, tension: f64, out: &mut [DVec3]) {
    let wing = -0.5 * tension;
    for (o, tap) in out.iter_mut().zip(&tables().children[child]) {
        *o = match *tap {
            Tap::Vertex(k) => window[k as usize],
            Tap::Edge {
                ends,
                opposite,
                wings,
            } => {
                let p = |k: u16| window[k as usize];
                (p(ends[0]) + p(ends[1])) * 0.5
                    + (p(opposite[0]) + p(opposite[1])) * tension
                    + (p(wings[0]) + p(wings[1]) + p(wings[2]) + p(wings[3])) * wing
            }
        };
    }
}

/// Face 0's lattice window as far as a local mesh provides it: the local vertex at each
/// window point placed consistently on the lattice ([`INVALID`] where none is), and
/// which of them are regular (smooth, interior, valence 6, no sharp incident edge). It
/// depends on the local mesh's combinatorics only, not on positions.
pub struct Window {
    vertex: Vec<u32>,
    regular: Vec<bool>,
}

impl Window {
    /// Place local face 0 of `level` (which must hold at least [`RADIUS`] rings of faces
    /// around it, so that points within `RADIUS − 1` have their whole fan) and its
    /// neighbourhood on the lattice, T's corners at face 0's vertices 0, 1, 2. `None`
    /// where the neighbourhood is not a patch of the lattice (an extraordinary vertex
    /// whose fan closes inside the window, a non-triangle).
    pub fn new(level: &Level) -> Option<Window> {
        let topo = &level.topo;
        let t = tables();
        let n = t.points.len();
        let mut window = Window {
            vertex: vec![INVALID; n],
            regular: vec![false; n],
        };
        let mut coords: Vec<Option<[i32; 2]>> = vec![None; topo.vertex_count()];
        let mut assign =
            |v: u32, p: [i32; 2], coords: &mut Vec<Option<[i32; 2]>>| match coords[v as usize] {
                Some(q) => (q == p).then_some(()),
                None => {
                    coords[v as usize] = Some(p);
                    if let Some(k) = t.lookup(p) {
                        let k = k as usize;
                        window.vertex[k] = v;
                        window.regular[k] = level.rule[v as usize] == Rule::Smooth
                            && level.vertex_sharpness[v as usize] == 0.0
                            && !topo.is_boundary_vertex(v)
                            && topo.valence(v) == 6
                            && topo
                                .vertex_edges(v)
                                .iter()
                                .all(|&e| level.edge_sharpness[e as usize] == 0.0);
                    }
                    Some(())
                }
            };
        let corners = topo.face(0);
        if corners.len() != 3 {
            return None;
        }
        for (&v, p) in corners.iter().zip(T) {
            assign(v, p, &mut coords)?;
        }
        // Breadth-first over faces: across each half-edge x → y of a placed face, the
        // neighbour's third vertex is y + rotate(x − y).
        let mut queue = vec![0u32];
        let mut visited = vec![false; topo.face_count()];
        visited[0] = true;
        let mut k = 0;
        while k < queue.len() {
            let f = queue[k] as usize;
            k += 1;
            for h in topo.face_half_edges(f) {
                let he = topo.half_edge(h);
                if he.twin == INVALID {
                    continue;
                }
                let g = topo.half_edge(he.twin).face as usize;
                if visited[g] || topo.face_size(g) != 3 {
                    continue;
                }
                let (x, y) = (he.origin, topo.dest(h));
                let (px, py) = (coords[x as usize]?, coords[y as usize]?);
                // Only faces with a vertex inside the window's inner part matter.
                if !inner(px) && !inner(py) {
                    continue;
                }
                visited[g] = true;
                let apex = topo.dest(topo.next(he.twin));
                assign(apex, add(py, rotate(sub(px, py))), &mut coords)?;
                queue.push(g as u32);
            }
        }
        Some(window)
    }

    /// The whole window, if the neighbourhood is regular (every point known, every point
    /// within `RADIUS − 1` regular): the coming levels can all run on the lattice.
    pub fn regular(&self, positions: &[DVec3]) -> Option<Vec<DVec3>> {
        let t = tables();
        let ok = t
            .points
            .iter()
            .enumerate()
            .all(|(k, &p)| self.known(k) && (!inner(p) || self.regular[k]));
        ok.then(|| self.gather(positions))
    }

    fn known(&self, k: usize) -> bool {
        self.vertex[k] != INVALID
    }

    /// Window positions from the local mesh's (NaN where unknown; never read then).
    fn gather(&self, positions: &[DVec3]) -> Vec<DVec3> {
        self.vertex
            .iter()
            .map(|&v| positions.get(v as usize).copied().unwrap_or(DVec3::NAN))
            .collect()
    }

    /// The window of child `child` after one refinement, if every stencil it takes is
    /// the regular one and the child's inner points are regular (then its own next
    /// levels can run on the lattice): saves building the child's local mesh.
    pub fn child(&self, child: usize, tension: f64, positions: &[DVec3]) -> Option<Vec<DVec3>> {
        let t = tables();
        for (tap, &p) in t.children[child].iter().zip(&t.points) {
            let ok = match *tap {
                Tap::Vertex(k) => {
                    let k = k as usize;
                    self.known(k) && (!inner(p) || self.regular[k])
                }
                Tap::Edge {
                    ends,
                    opposite,
                    wings,
                } => {
                    ends.iter()
                        .all(|&k| self.known(k as usize) && self.regular[k as usize])
                        && opposite
                            .iter()
                            .chain(&wings)
                            .all(|&k| self.known(k as usize))
                }
            };
            if !ok {
                return None;
            }
        }
        let mut out = vec![DVec3::ZERO; t.points.len()];
        refine(&self.gather(positions), child, tension, &mut out);
        Some(out)
    }
}

/// T's corners.
const T: [[i32; 2]; 3] = [[0, 0], [1, 0], [0, 1]];

/// Within `RADIUS − 1` of T: points whose stencils the next level takes.
fn inner(p: [i32; 2]) -> bool {
    T.iter().map(|&c| distance(p, c)).min() < Some(RADIUS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_is_closed_under_refinement() {
        // Building the tables asserts that every child point reads parent window points.
        let t = tables();
        assert_eq!(t.points.len(), window_len());
        for taps in &t.children {
            assert_eq!(taps.len(), t.points.len());
        }
    }

    #[test]
    fn refinement_reproduces_linear_functions() {
        // The 8-point rule is exact on linear data, so refining lattice coordinates gives
        // the child lattice's coordinates in the parent frame.
        let t = tables();
        let window: Vec<DVec3> = t
            .points
            .iter()
            .map(|p| DVec3::new(p[0] as f64, p[1] as f64, 0.0))
            .collect();
        let frames = [
            ([0.0, 0.0], 1.0),
            ([0.5, 0.0], 1.0),
            ([0.0, 0.5], 1.0),
            ([0.5, 0.5], -1.0),
        ];
        for (child, (origin, sign)) in frames.into_iter().enumerate() {
            let mut out = vec![DVec3::ZERO; t.points.len()];
            refine(&window, child, 0.125, &mut out);
            for (p, o) in t.points.iter().zip(&out) {
                let expect = DVec3::new(
                    origin[0] + sign * 0.5 * p[0] as f64,
                    origin[1] + sign * 0.5 * p[1] as f64,
                    0.0,
                );
                assert!(
                    (*o - expect).length() < 1e-12,
                    "child {child} {p:?}: {o} vs {expect}"
                );
            }
        }
    }
}
