//! Butterfly limit evaluation at (face, u, v). The scheme is interpolating and has no
//! closed-form patch, so the surface is evaluated by its own refinement: a local
//! neighbourhood of the face is refined [`BUTTERFLY_DEPTH`] times, each time keeping only
//! the child triangle that holds (u, v) with [`RINGS`] rings of faces around it. The
//! vertices of every level are exact limit points (they never move again), so the result
//! is exact at dyadic (u, v) of level ≤ [`BUTTERFLY_DEPTH`]; elsewhere it is the linear
//! interpolant over the level-D sub-triangle (error measured in docs/tessellation.md,
//! "Butterfly evaluation"). Derivatives and the normal are those of that sub-triangle.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use glam::{DVec2, DVec3};

use super::butterfly;
use super::butterfly_lattice;
use super::level::Level;
use super::surface::SubdivSurface;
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

/// A local neighbourhood: local face 0 is the triangle of interest.
pub(crate) struct LocalMesh {
    pub level: Level,
    pub positions: Vec<DVec3>,
    /// Face 0's neighbourhood on the lattice (butterfly_lattice), where it is one.
    lattice: Option<butterfly_lattice::Window>,
}

/// Extract faces `seed` of `level` (they become local faces 0..) and `rings` rings of
/// faces around them (ring k: every face sharing a vertex with ring k − 1), with their
/// sharpness, vertex sharpness and holes.
pub(crate) fn extract(level: &Level, positions: &[DVec3], seed: &[u32], rings: usize) -> LocalMesh {
    let (level, positions) = level.extract(positions, seed, rings);
    let lattice = butterfly_lattice::Window::new(&level, &positions);
    LocalMesh {
        level,
        positions,
        lattice,
    }
}

/// Cache key: surface, base face, depth and the child taken at each level (2 bits each).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Key {
    surface: u64,
    face: u32,
    depth: u8,
    path: u64,
}

/// Per-thread (no shared mutable state), bounded, cleared when full: the samples of one
/// face share the upper levels of their refinement paths. A node holds a ~100-face
/// level (≈ 20 kB), so only the shared upper levels are kept; deeper nodes are nearly
/// always unique to one sample.
const CACHE_LIMIT: usize = 2048;
const CACHED_DEPTH: u8 = 6;

thread_local! {
    static NODES: RefCell<HashMap<Key, Rc<LocalMesh>>> = RefCell::new(HashMap::new());
}

fn cached(key: Key, make: impl FnOnce() -> LocalMesh) -> Rc<LocalMesh> {
    if key.depth > CACHED_DEPTH {
        return Rc::new(make());
    }
    if let Some(node) = NODES.with(|c| c.borrow().get(&key).cloned()) {
        return node;
    }
    let node = Rc::new(make());
    NODES.with(|c| {
        let mut cache = c.borrow_mut();
        if cache.len() >= CACHE_LIMIT {
            cache.clear();
        }
        cache.insert(key, node.clone());
    });
    node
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
    let mut key = Key {
        surface: surface.id(),
        face: face as u32,
        depth: 0,
        path: 0,
    };
    let mut node = cached(key, || {
        extract(
            surface.base_level(),
            surface.base_positions(),
            &[face as u32],
            RINGS,
        )
    });
    // d(local uv)/d(base uv) = sign · 2^level.
    let mut scale = 1.0f64;
    let mut d = 0;
    // The lattice window once the neighbourhood is regular.
    let mut lattice: Option<Vec<DVec3>> = None;
    while d < depth {
        let window = node.lattice.as_ref().filter(|_| use_lattice);
        if let Some(w) = window.and_then(|w| w.regular()) {
            lattice = Some(w);
            break;
        }
        let (child, child_uv, sign) = pick_child(uv);
        let step = |uv: &mut DVec2, scale: &mut f64, d: &mut usize| {
            *uv = child_uv;
            *scale *= 2.0 * sign;
            *d += 1;
        };
        if let Some(w) = window.and_then(|w| w.child(child, tension)) {
            lattice = Some(w);
            step(&mut uv, &mut scale, &mut d);
            break;
        }
        let child_key = Key {
            depth: key.depth + 1,
            path: key.path | ((child as u64) << (2 * d)),
            ..key
        };
        let parent = node.clone();
        node = cached(child_key, || {
            let (level, stencils) =
                butterfly::refine(&parent.level, tension, method, "local patch")
                    .expect("the refinement of a valid level is valid");
            let positions = stencils.apply(&parent.positions);
            extract(&level, &positions, &[child as u32], RINGS)
        });
        key = child_key;
        step(&mut uv, &mut scale, &mut d);
    }
    let switched = lattice.as_ref().map(|_| d);
    let [p0, p1, p2] = match lattice {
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
            let corners = node.level.topo.face(0);
            [0, 1, 2].map(|i| node.positions[corners[i] as usize])
        }
    };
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
        let path = format!("{}/scenes/cages/{name}", env!("CARGO_MANIFEST_DIR"));
        let (cage, tags) = Cage::from_obj(path).unwrap();
        SubdivSurface::new(cage, &tags, Options::new(Scheme::Butterfly)).unwrap()
    }

    /// The lattice fast path computes the same points as refining local meshes.
    #[test]
    fn lattice_matches_local_refinement() {
        for name in [
            "icosahedron.obj",
            "grid_tris.obj",
            "torus_tris.obj",
            "icosahedron_creases.obj",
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
}
