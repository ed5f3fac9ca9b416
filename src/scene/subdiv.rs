//! `subdiv` objects: cage + tags from the scene file → subdivision surface → triangles.
//!
//! The cage is moved to world space before subdividing: subdivision is affine invariant,
//! so this is the same limit surface, and the tessellator measures edges through the
//! camera in the space it renders in.

use glam::Affine3A;

use super::format::{SubdivDesc, TessModeDesc, TessellationDesc};
use super::load::{KeySeg, SceneFile};
use crate::geometry::{Camera, TriMesh};
use crate::mesh::{Cage, Tags};
use crate::subdiv::{LoopWeights, Options, Scheme, SubdivSurface};
use crate::tess::{tessellate, TessOptions};
use crate::Result;

/// Tessellation settings of one object: its overrides over the scene defaults.
#[derive(Clone, Copy, Debug)]
pub struct ResolvedTessellation {
    pub mode: TessModeDesc,
    pub dicing_rate: f32,
    pub max_level: u32,
    pub offscreen: f32,
    pub level: u32,
}

pub fn resolve_tessellation(
    object: &TessellationDesc,
    scene: &TessellationDesc,
) -> ResolvedTessellation {
    ResolvedTessellation {
        mode: object.mode.or(scene.mode).unwrap_or(TessModeDesc::Adaptive),
        dicing_rate: object.dicing_rate.or(scene.dicing_rate).unwrap_or(1.0),
        max_level: object.max_level.or(scene.max_level).unwrap_or(6),
        offscreen: object.offscreen.or(scene.offscreen).unwrap_or(8.0),
        level: object.level.or(scene.level).unwrap_or(3),
    }
}

/// Build the subdivision surface of object `index`, in world space.
pub fn build_surface(
    file: &SceneFile,
    index: usize,
    desc: &SubdivDesc,
    world_from_object: &Affine3A,
) -> Result<SubdivSurface> {
    let key = |k: &str| {
        vec![
            KeySeg::Key("objects".into()),
            KeySeg::Index(index),
            KeySeg::Key(k.into()),
        ]
    };
    let (mut cage, mut tags) = match (&desc.file, &desc.positions, &desc.faces) {
        (Some(path), _, _) => Cage::from_obj(file.resolve(path))?,
        (None, Some(p), Some(f)) => (
            Cage::from_inline(format!("{} objects[{index}]", file.name), p, f)?,
            Tags::default(),
        ),
        _ => unreachable!("validated: file or inline cage"),
    };
    for (i, c) in desc.creases.iter().enumerate() {
        tags.add_crease(c.vertices.clone(), c.sharpness, format!("creases[{i}]"));
    }
    for (i, c) in desc.corners.iter().enumerate() {
        tags.add_corner(c.vertex, c.sharpness, format!("corners[{i}]"));
    }
    for (i, &h) in desc.holes.iter().enumerate() {
        tags.add_hole(h, format!("holes[{i}]"));
    }
    // Names were validated against the same lists these parsers accept.
    let parse_err = |k: &str, e: String| file.error_at(&key(k), e);
    let scheme: Scheme = desc.scheme.parse().map_err(|e| parse_err("scheme", e))?;
    let mut options = Options::new(scheme);
    if let Some(b) = &desc.boundary {
        options.boundary = Some(b.parse().map_err(|e| parse_err("boundary", e))?);
    }
    if let Some(c) = &desc.crease_method {
        options.crease_method = Some(c.parse().map_err(|e| parse_err("crease_method", e))?);
    }
    if let Some(w) = &desc.loop_weights {
        options.loop_weights = match w.as_str() {
            "warren" => LoopWeights::Warren,
            _ => LoopWeights::Loop,
        };
    }
    if let Some(t) = desc.tension {
        options.butterfly_tension = t;
    }
    for p in &mut cage.positions {
        *p = world_from_object.transform_point3(*p);
    }
    SubdivSurface::new(cage, &tags, options)
}

/// How a tessellation is measured: through the render camera (what `limn render` does),
/// or in object space without a camera (`limn tessellate --no-camera`).
#[derive(Clone, Debug)]
pub enum Dicing<'a> {
    Camera(&'a Camera),
    ObjectSpace {
        max_edge_length: Option<f32>,
        flatness: Option<f32>,
    },
}

/// A subdiv object's triangles on its limit surface, in world space.
pub struct ObjectTessellation {
    pub mesh: TriMesh,
    /// The level whose faces the parameters name (0: the cage's; K for a Doo-Sabin
    /// decayed cage, `SubdivSurface::cage_level`).
    pub face_level: usize,
    /// `Some(L)` where adaptive tessellation was asked for but the surface has no exact
    /// evaluation (Doo–Sabin next to features the evaluator does not cover,
    /// `SubdivSurface::into_exact`): the uniform limit mesh of level L stands in.
    pub uniform_fallback: Option<u32>,
}

/// Tessellate object `index` into world-space triangles on its limit surface.
pub fn tessellate_object(
    file: &SceneFile,
    index: usize,
    desc: &SubdivDesc,
    defaults: &TessellationDesc,
    world_from_object: &Affine3A,
    dicing: &Dicing,
) -> Result<ObjectTessellation> {
    let surface = build_surface(file, index, desc, world_from_object)?;
    let t = resolve_tessellation(&desc.tessellation, defaults);
    let (mut mesh, face_level, uniform_fallback) = match t.mode {
        TessModeDesc::Uniform => (surface.uniform_limit_mesh(t.level as usize), 0, None),
        // Exact evaluation on the cage, or on its decayed cage (Doo–Sabin next to
        // semi-sharp features: the level where they have decayed, taken as the cage;
        // then the mesh's `face` parameters name faces of that level).
        TessModeDesc::Adaptive => match surface.into_exact() {
            Ok(surface) => {
                let mut opts = match dicing {
                    Dicing::Camera(camera) => TessOptions::screen_space((*camera).clone()),
                    Dicing::ObjectSpace {
                        max_edge_length,
                        flatness,
                    } => TessOptions::object_space(*max_edge_length, *flatness),
                };
                opts.dicing_rate = t.dicing_rate;
                opts.max_level = t.max_level;
                opts.offscreen = t.offscreen;
                opts.validate()?;
                (
                    tessellate(&surface, &opts)?.mesh,
                    surface.cage_level(),
                    None,
                )
            }
            Err(surface) => {
                // No exact evaluation here yet (Doo–Sabin at darts other than an isolated
                // sharp edge; see `SubdivSurface::into_exact`): the uniform limit mesh
                // (exact limit points) at the level the dicing rate asks for.
                let level = uniform_level_for(&surface, dicing, &t);
                (surface.uniform_limit_mesh(level as usize), 0, Some(level))
            }
        },
    };
    // A mirroring transform turned the cage inside out: restore outward winding.
    if world_from_object.matrix3.determinant() < 0.0 {
        for tri in &mut mesh.triangles {
            tri.swap(1, 2);
        }
        if let Some(normals) = &mut mesh.normals {
            for n in normals.iter_mut() {
                *n = -*n;
            }
        }
    }
    Ok(ObjectTessellation {
        mesh,
        face_level,
        uniform_fallback,
    })
}

/// The uniform level whose edges meet the dicing rate: cage edges (on the limit surface)
/// measured as the tessellator measures them, each level halving them; capped by
/// `max_level` and by 6 (the whole cage is refined: 4^level faces).
fn uniform_level_for(surface: &SubdivSurface, dicing: &Dicing, t: &ResolvedTessellation) -> u32 {
    let topo = &surface.base_level().topo;
    let mut longest = 0.0f32;
    for e in 0..topo.edge_count() as u32 {
        let [a, b] = topo.edge_vertices(e);
        let (pa, pb) = (
            surface.vertex_limit_position(a),
            surface.vertex_limit_position(b),
        );
        if !(pa.is_finite() && pb.is_finite()) {
            continue;
        }
        let len = match dicing {
            Dicing::Camera(camera) => {
                let depth = camera.depth(0.5 * (pa + pb));
                let scale = if depth > 0.0 {
                    camera.pixels_per_unit(depth)
                } else {
                    0.0
                };
                (pa - pb).length() * scale / t.dicing_rate
            }
            Dicing::ObjectSpace {
                max_edge_length: Some(l),
                ..
            } => (pa - pb).length() / l,
            Dicing::ObjectSpace { .. } => 1.0,
        };
        longest = longest.max(len);
    }
    let level = if longest > 1.0 {
        longest.log2().ceil() as u32
    } else {
        0
    };
    level.min(t.max_level).min(6)
}
