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
}

/// Extract faces `seed` of `level` (they become local faces 0..) and `rings` rings of
/// faces around them (ring k: every face sharing a vertex with ring k − 1), with their
/// sharpness, vertex sharpness and holes.
pub(crate) fn extract(level: &Level, positions: &[DVec3], seed: &[u32], rings: usize) -> LocalMesh {
    let (level, positions) = level.extract(positions, seed, rings);
    LocalMesh { level, positions }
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
    for d in 0..depth {
        let (child, child_uv, sign) = pick_child(uv);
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
        uv = child_uv;
        scale *= 2.0 * sign;
    }
    let corners = node.level.topo.face(0);
    let [p0, p1, p2] = [0, 1, 2].map(|i| node.positions[corners[i] as usize]);
    let (du, dv) = (p1 - p0, p2 - p0);
    let position = p0 + du * uv.x + dv * uv.y;
    let normal = du.cross(dv).try_normalize().unwrap_or(DVec3::NAN);
    LimitSample {
        position: position.as_vec3(),
        du: (du * scale).as_vec3(),
        dv: (dv * scale).as_vec3(),
        normal: normal.as_vec3(),
    }
}
