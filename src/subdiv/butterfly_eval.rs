//! Butterfly limit evaluation at (face, u, v). The scheme is interpolating and has no
//! closed-form patch, so the surface is evaluated by its own refinement: a local
//! neighbourhood of the face is refined [`BUTTERFLY_DEPTH`] times, each time keeping only
//! the child triangle that holds (u, v) with [`RINGS`] rings of faces around it. The
//! vertices of every level are exact limit points (they never move again), so the result
//! is exact at dyadic (u, v) of level ≤ [`BUTTERFLY_DEPTH`]; elsewhere it is the linear
//! interpolant over the level-D sub-triangle (error measured in docs/tessellation.md,
//! "Butterfly evaluation"). Derivatives and the normal are those of that sub-triangle.
//!
//! What a refinement step does to a local mesh — the child's topology, sharpness and
//! rules, and the stencils from the parent's vertices to the child's — depends on the
//! local mesh's combinatorics alone, and few distinct ones occur (a regular patch, a
//! strip along a boundary or crease at a few distances, a star around an extraordinary
//! vertex at a few offsets, …). So local meshes are interned per thread as [`Shape`]s,
//! each step is a [`Transition`] computed once per (shape, child) by `butterfly::refine`
//! and `Level::extract`, and an evaluation only applies the transitions' stencils to
//! positions. Where the neighbourhood is a patch of the regular lattice the remaining
//! levels run on [`butterfly_lattice`] windows, which are smaller still.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use glam::{DVec2, DVec3};

use super::butterfly;
use super::butterfly_lattice;
use super::level::Level;
use super::surface::SubdivSurface;
use crate::mesh::CreaseMethod;
use crate::tess::LimitSample;

/// Refinement depth of an evaluation: sub-triangles are 2⁻¹⁰ of the base face. Measured
/// against depth 16 on the test cages: the linear interpolant is within 1.5e-7 – 1.5e-6
/// of the bounding-box diagonal (the worst next to valence-3 vertices), the sub-triangle
/// normal within 0.3e-3 – 2.7e-3 rad.
pub const BUTTERFLY_DEPTH: usize = 10;

/// Vertex rings kept around the current triangle. A child vertex's stencil (8-point or
/// Zorin's one-ring rule, the 4-point crease rule, Chaikin's sharpness decay) needs the
/// full stars of its edge's ends and one vertex beyond; three rings cover every child
/// vertex the next level keeps. (Two are not enough: the uniform-mesh comparison in
/// tests/subdiv_ds_bfly_eval.rs fails with them.)
pub const RINGS: usize = 3;

/// The combinatorics of a local mesh (local face 0 is the triangle of interest), with
/// what depends on them alone: its lattice placement and, filled on first use, its
/// transitions to each child.
struct Shape {
    level: Level,
    lattice: Option<butterfly_lattice::Window>,
    children: [Option<Rc<Transition>>; 4],
}

/// One refinement step of a shape towards one child: the child's shape (an index into
/// the same [`Arena`]) and, per child vertex, its stencil over the parent's vertices
/// (`offsets` into `taps`).
struct Transition {
    child: usize,
    offsets: Vec<u32>,
    taps: Vec<(u32, f64)>,
}

impl Transition {
    fn apply(&self, positions: &[DVec3]) -> Vec<DVec3> {
        self.offsets
            .windows(2)
            .map(|r| {
                self.taps[r[0] as usize..r[1] as usize]
                    .iter()
                    .fold(DVec3::ZERO, |acc, &(v, w)| acc + positions[v as usize] * w)
            })
            .collect()
    }
}

/// The interned shapes of one scheme configuration (tension, creasing method) on one
/// thread, and the root local mesh of each base face seen. Shapes refer to each other
/// by index (a regular shape is its own child), so the arena is dropped as a whole when
/// it grows past its limits, between evaluations.
#[derive(Default)]
struct Arena {
    shapes: Vec<Shape>,
    by_key: HashMap<Vec<u32>, usize>,
    roots: HashMap<(u64, u32), Root>,
}

/// A base face's local mesh: its shape and positions.
type Root = (usize, Rc<Vec<DVec3>>);

/// A shape holds a ~100-face level and up to four transitions, ≈ 40 kB.
const SHAPE_LIMIT: usize = 2048;
const ROOT_LIMIT: usize = 8192;

thread_local! {
    static ARENAS: RefCell<HashMap<(u64, CreaseMethod), Arena>> = RefCell::new(HashMap::new());
}

/// Everything that determines a local mesh's refinement: faces, edge and vertex
/// sharpness, holes (rules follow from these).
fn shape_key(level: &Level) -> Vec<u32> {
    let topo = &level.topo;
    let mut key = Vec::with_capacity(
        2 + topo.face_offsets().len() + topo.face_indices().len() + topo.edge_count(),
    );
    key.push(topo.vertex_count() as u32);
    key.push(topo.face_count() as u32);
    key.extend_from_slice(topo.face_offsets());
    key.extend_from_slice(topo.face_indices());
    key.extend(level.edge_sharpness.iter().map(|s| s.to_bits()));
    key.extend(level.vertex_sharpness.iter().map(|s| s.to_bits()));
    key.extend(level.hole.iter().map(|&h| u32::from(h)));
    key
}

/// Vertex ids carried through `Level::extract` as positions (exact below 2⁵³), to learn
/// which refined vertex each local vertex is.
fn ids(count: usize) -> Vec<DVec3> {
    (0..count).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect()
}

/// `level` renumbered so that equal neighbourhoods get equal numbers whatever the
/// numbering of the mesh they came from: faces breadth-first across edges from face 0
/// (its corner order kept, it carries (u, v)), each later face starting at the first
/// vertex of the edge it was reached through, vertices by first appearance. Returns the
/// renumbered level and, per new vertex, its old index. (`Level::extract` orders faces
/// by vertex fans, whose starting face depends on the global numbering.)
fn canonical(level: &Level) -> (Level, Vec<u32>) {
    let topo = &level.topo;
    let nf = topo.face_count();
    let mut start = vec![u32::MAX; nf];
    start[0] = topo.face_half_edges(0).start;
    let mut order = vec![0usize];
    let mut k = 0;
    while k < order.len() {
        let f = order[k];
        k += 1;
        let first = start[f];
        let n = topo.face_size(f) as u32;
        let range = topo.face_half_edges(f);
        for i in 0..n {
            let h = range.start + (first - range.start + i) % n;
            let twin = topo.half_edge(h).twin;
            if twin == crate::mesh::INVALID {
                continue;
            }
            let g = topo.half_edge(twin).face as usize;
            if start[g] == u32::MAX {
                start[g] = twin;
                order.push(g);
            }
        }
    }
    debug_assert_eq!(order.len(), nf, "a local mesh is edge-connected");
    let faces: Vec<(u32, usize)> = order
        .iter()
        .map(|&f| (f as u32, topo.corner(start[f])))
        .collect();
    level.sub_level(&faces)
}

impl Arena {
    fn intern(&mut self, level: Level) -> usize {
        let key = shape_key(&level);
        if let Some(&id) = self.by_key.get(&key) {
            return id;
        }
        let id = self.shapes.len();
        self.shapes.push(Shape {
            lattice: butterfly_lattice::Window::new(&level),
            level,
            children: [None, None, None, None],
        });
        self.by_key.insert(key, id);
        id
    }

    /// The step from shape `id` to its child `child` (computed once per shape and child).
    fn transition(
        &mut self,
        id: usize,
        child: usize,
        tension: f64,
        method: CreaseMethod,
    ) -> Rc<Transition> {
        if let Some(t) = &self.shapes[id].children[child] {
            return t.clone();
        }
        let (refined, stencils) =
            butterfly::refine(&self.shapes[id].level, tension, method, "local patch")
                .expect("the refinement of a valid level is valid");
        let (level, kept) =
            refined.extract(&ids(refined.topo.vertex_count()), &[child as u32], RINGS);
        let (level, old) = canonical(&level);
        let mut offsets = vec![0u32];
        let mut taps = Vec::new();
        for &k in &old {
            taps.extend(stencils.mask(kept[k as usize].x as usize));
            offsets.push(taps.len() as u32);
        }
        let t = Rc::new(Transition {
            child: self.intern(level),
            offsets,
            taps,
        });
        self.shapes[id].children[child] = Some(t.clone());
        t
    }

    /// The local mesh of base face `face`: its shape and positions.
    fn root(&mut self, surface: &SubdivSurface, face: usize) -> Root {
        let key = (surface.id(), face as u32);
        if let Some(root) = self.roots.get(&key) {
            return root.clone();
        }
        let (level, positions) =
            surface
                .base_level()
                .extract(surface.base_positions(), &[face as u32], RINGS);
        let (level, old) = canonical(&level);
        let positions = old.iter().map(|&v| positions[v as usize]).collect();
        let root = (self.intern(level), Rc::new(positions));
        self.roots.insert(key, root.clone());
        root
    }
}

/// The child triangle holding `uv` and its parameter there (children as in
/// `Level::child_faces`: corners 0, 1, 2, then the middle one, rotated by 180°). The
/// middle child flips the parameter, so it also returns the sign of d(child)/d(parent).
fn pick_child(uv: DVec2) -> (usize, DVec2, f64) {
    let (u, v) = (uv.x, uv.y);
    if u >= 0.5 {
        (1, DVec2::new(2.0 * u - 1.0, 2.0 * v), 1.0)
    } else if v >= 0.5 {
        (2, DVec2::new(2.0 * u, 2.0 * v - 1.0), 1.0)
    } else if u + v <= 0.5 {
        (0, DVec2::new(2.0 * u, 2.0 * v), 1.0)
    } else {
        (3, DVec2::new(1.0 - 2.0 * u, 1.0 - 2.0 * v), -1.0)
    }
}

/// The butterfly limit surface on triangle `face` at `uv` (see the module docs).
pub fn evaluate(surface: &SubdivSurface, face: usize, uv: [f32; 2]) -> LimitSample {
    evaluate_at_depth(surface, face, uv, BUTTERFLY_DEPTH)
}

/// [`evaluate`] with an explicit refinement depth (≤ 30), for measuring the error.
pub fn evaluate_at_depth(
    surface: &SubdivSurface,
    face: usize,
    uv: [f32; 2],
    depth: usize,
) -> LimitSample {
    evaluate_with(surface, face, uv, depth, true).0
}

/// [`evaluate_at_depth`], optionally without the lattice fast path; also returns the
/// level at which it switched to the lattice (`None`: it did not).
fn evaluate_with(
    surface: &SubdivSurface,
    face: usize,
    uv: [f32; 2],
    depth: usize,
    use_lattice: bool,
) -> (LimitSample, Option<usize>) {
    let depth = depth.min(30);
    // Clamp into the triangle: the tessellator's points lie in it up to rounding.
    let u = (uv[0] as f64).clamp(0.0, 1.0);
    let v = (uv[1] as f64).clamp(0.0, 1.0 - u);
    let mut uv = DVec2::new(u, v);
    let tension = surface.options().butterfly_tension as f64;
    let method = surface.crease_method();
    ARENAS.with(|arenas| {
        let mut arenas = arenas.borrow_mut();
        let arena = arenas.entry((tension.to_bits(), method)).or_default();
        if arena.shapes.len() >= SHAPE_LIMIT || arena.roots.len() >= ROOT_LIMIT {
            *arena = Arena::default();
        }
        let (mut shape, root_positions) = arena.root(surface, face);
        let mut positions: Option<Vec<DVec3>> = None;
        // d(local uv)/d(base uv) = sign · 2^level.
        let mut scale = 1.0f64;
        let mut d = 0;
        // The lattice window once the neighbourhood is regular.
        let mut lattice: Option<Vec<DVec3>> = None;
        while d < depth {
            let current = positions.as_deref().unwrap_or(&root_positions);
            let window = arena.shapes[shape].lattice.as_ref().filter(|_| use_lattice);
            if let Some(w) = window.and_then(|w| w.regular(current)) {
                lattice = Some(w);
                break;
            }
            let (child, child_uv, sign) = pick_child(uv);
            if let Some(w) = window.and_then(|w| w.child(child, tension, current)) {
                lattice = Some(w);
            } else {
                let step = arena.transition(shape, child, tension, method);
                positions = Some(step.apply(current));
                shape = step.child;
            }
            uv = child_uv;
            scale *= 2.0 * sign;
            d += 1;
            if lattice.is_some() {
                break;
            }
        }
        let switched = lattice.as_ref().map(|_| d);
        let corners = match lattice {
            // A regular neighbourhood: the remaining levels on the lattice window.
            Some(mut window) => {
                let mut next = vec![DVec3::ZERO; window.len()];
                for _ in d..depth {
                    let (child, child_uv, sign) = pick_child(uv);
                    butterfly_lattice::refine(&window, child, tension, &mut next);
                    std::mem::swap(&mut window, &mut next);
                    uv = child_uv;
                    scale *= 2.0 * sign;
                }
                butterfly_lattice::corner_indices().map(|k| window[k])
            }
            None => {
                let current = positions.as_deref().unwrap_or(&root_positions);
                let corners = arena.shapes[shape].level.topo.face(0);
                [0, 1, 2].map(|i| current[corners[i] as usize])
            }
        };
        sample(corners, uv, scale, switched)
    })
}

/// The linear interpolant over the final sub-triangle, its edge vectors scaled to base
/// parameter units as derivatives.
fn sample(
    [p0, p1, p2]: [DVec3; 3],
    uv: DVec2,
    scale: f64,
    switched: Option<usize>,
) -> (LimitSample, Option<usize>) {
    let (du, dv) = (p1 - p0, p2 - p0);
    let position = p0 + du * uv.x + dv * uv.y;
    let normal = du.cross(dv).try_normalize().unwrap_or(DVec3::NAN);
    (
        LimitSample {
            position: position.as_vec3(),
            du: (du * scale).as_vec3(),
            dv: (dv * scale).as_vec3(),
            normal: normal.as_vec3(),
        },
        switched,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Cage;
    use crate::subdiv::{Options, Scheme};

    fn surface(name: &str) -> SubdivSurface {
        crate::subdiv::surface::corpus_surface(name, Scheme::Butterfly)
    }

    /// The lattice fast path computes the same points as refining local meshes.
    #[test]
    fn lattice_matches_local_refinement() {
        for name in [
            "icosahedron",
            "grid_tris",
            "torus_tris",
            "icosahedron_creases",
        ] {
            let s = surface(name);
            let diagonal = {
                let (lo, hi) = s.cage().bounds();
                (hi - lo).length() as f64
            };
            let mut switched = 0;
            let mut total = 0;
            for face in 0..s.base_level().topo.face_count().min(12) {
                for (i, j) in [(1, 1), (3, 2), (7, 5), (10, 3), (2, 13), (5, 5)] {
                    let uv = [i as f32 / 17.0, j as f32 / 19.0];
                    let (fast, at) = evaluate_with(&s, face, uv, 8, true);
                    let (slow, none) = evaluate_with(&s, face, uv, 8, false);
                    assert!(none.is_none());
                    switched += usize::from(at.is_some());
                    total += 1;
                    let dp = (fast.position - slow.position).length() as f64 / diagonal;
                    assert!(dp < 1e-6, "{name} face {face} {uv:?}: {dp}");
                    let dn = fast.normal.angle_between(slow.normal);
                    assert!(dn < 1e-4, "{name} face {face} {uv:?}: normal {dn}");
                }
            }
            // The comparison is not vacuous: most samples take the fast path.
            assert!(2 * switched > total, "{name}: {switched} of {total}");
        }
    }

    /// The canonical form of a neighbourhood does not depend on how the cage numbers its
    /// vertices and faces or where each face's vertex list starts.
    #[test]
    fn canonical_form_ignores_the_cage_numbering() {
        let s = surface("torus_tris");
        let cage = s.cage();
        let (nv, nf) = (cage.vertex_count(), cage.face_offsets().len() - 1);
        // A scrambled copy: vertices reversed, faces in a strided order, each face's list
        // rotated by its index.
        let vertex_new = |v: u32| (nv as u32 - 1) - v;
        let order: Vec<usize> = (0..nf).map(|i| (i * 7) % nf).collect();
        assert_ne!(nf % 7, 0);
        let mut offsets = vec![0u32];
        let mut indices = Vec::new();
        for (new_f, &f) in order.iter().enumerate() {
            let face = &cage.face_indices()
                [cage.face_offsets()[f] as usize..cage.face_offsets()[f + 1] as usize];
            let n = face.len();
            indices.extend((0..n).map(|i| vertex_new(face[(i + new_f) % n])));
            offsets.push(indices.len() as u32);
        }
        let mut positions = vec![glam::Vec3::ZERO; nv];
        for v in 0..nv {
            positions[vertex_new(v as u32) as usize] = cage.positions[v];
        }
        let scrambled = Cage::from_parts("scrambled", positions, offsets, indices).unwrap();
        let t = SubdivSurface::new(
            scrambled,
            &Default::default(),
            Options::new(Scheme::Butterfly),
        )
        .unwrap();
        let (mut compared, mut raw_differs) = (0, 0);
        for (new_f, &f) in order.iter().enumerate() {
            // Face 0 keeps its corner order (it carries (u, v)), which the scrambling
            // rotated by new_f: compare the faces it left unrotated.
            if new_f % 3 != 0 {
                continue;
            }
            let (a, _) = s
                .base_level()
                .extract(s.base_positions(), &[f as u32], RINGS);
            let (b, _) = t
                .base_level()
                .extract(t.base_positions(), &[new_f as u32], RINGS);
            raw_differs += usize::from(shape_key(&a) != shape_key(&b));
            assert_eq!(
                shape_key(&canonical(&a).0),
                shape_key(&canonical(&b).0),
                "face {f}"
            );
            compared += 1;
        }
        // Not vacuous: faces were compared, and extraction alone numbers them differently.
        assert!(compared > 4 && raw_differs > 0, "{compared} {raw_differs}");
    }
}
