//! Exporters: a limn scene as an Embree 3 tutorial scene (XML plus the `viewer` /
//! `pathtracer` command lines) or as POV-Ray 3.7 SDL, so that independent renderers can
//! make the reference images limn is diffed against (refs/).
//!
//! Both exporters see the scene as [`ExportObject`]s in world space: Catmull-Clark
//! objects as their (optionally pre-refined) cage with sharpness and holes, everything
//! else as limn's own tessellation (positions, limit normals, triangles).

pub mod embree;
pub mod pov;

use glam::{DVec3, Vec3};

use crate::geometry::TriMesh;
use crate::scene::format::{LightDesc, ObjectDesc};
use crate::scene::{build_scene, BuildOptions, SceneFile};
use crate::subdiv::crease;
use crate::subdiv::Scheme;
use crate::{Error, Result};

pub use embree::{embree_export, EmbreeExport};
pub use pov::{pov_export, PovExport};

/// Export settings.
#[derive(Clone, Copy, Debug, Default)]
pub struct ExportOptions {
    /// Refine Catmull-Clark cages this many levels (limn's rules, child sharpness kept)
    /// before writing them as Embree subdivision meshes.
    pub prerefine: u32,
}

/// A Catmull-Clark cage in world space, ready to be written as a subdivision mesh.
#[derive(Clone, Debug)]
pub struct SubdivCage {
    pub positions: Vec<DVec3>,
    /// Polygons, counter-clockwise seen from outside.
    pub faces: Vec<Vec<u32>>,
    pub holes: Vec<u32>,
    /// Interior creased edges (boundary edges are left to the boundary mode).
    pub edge_creases: Vec<([u32; 2], f32)>,
    pub vertex_creases: Vec<(u32, f32)>,
    pub boundary: crate::subdiv::BoundaryMode,
}

/// Geometry of one scene object.
#[derive(Clone, Debug)]
pub enum ExportGeometry {
    Cage(SubdivCage),
    Triangles(TriMesh),
}

/// One scene object with its diffuse colour.
#[derive(Clone, Debug)]
pub struct ExportObject {
    pub name: String,
    pub albedo: [f32; 3],
    pub geometry: ExportGeometry,
}

/// Collect the scene's objects in world space. Catmull-Clark objects come out as cages
/// when `cages` is true (Embree), else every object is limn's tessellation (POV-Ray).
pub fn collect_objects(
    file: &SceneFile,
    opts: &ExportOptions,
    cages: bool,
) -> Result<Vec<ExportObject>> {
    let desc = &file.desc;
    for (name, m) in &desc.materials {
        if m.emission.is_some_and(|e| e.rgb() != [0.0; 3]) {
            return Err(file.error_at(
                &[
                    crate::scene::KeySeg::Key("materials".into()),
                    crate::scene::KeySeg::Key(name.clone()),
                    crate::scene::KeySeg::Key("emission".into()),
                ],
                "emissive materials cannot be exported (the reference tools get lights only)",
            ));
        }
    }
    let built = build_scene(file, &BuildOptions::default())?;
    let mut objects = Vec::with_capacity(desc.objects.len());
    for (i, (obj, mesh)) in desc.objects.iter().zip(built.meshes).enumerate() {
        let (name, material, transform) = match obj {
            ObjectDesc::Mesh(m) => (&m.name, &m.material, &m.transform),
            ObjectDesc::Subdiv(s) => (&s.name, &s.material, &s.transform),
        };
        let albedo = material
            .as_ref()
            .map_or([0.8; 3], |m| desc.materials[m].color.rgb());
        let name = name.clone().unwrap_or_else(|| format!("object {i}"));
        let geometry = match obj {
            ObjectDesc::Subdiv(s) if cages && s.scheme.parse() == Ok(Scheme::CatmullClark) => {
                let world_from_object = crate::scene::build::transform_matrix(transform);
                let surface = crate::scene::subdiv::build_surface(file, i, s, &world_from_object)?;
                // Embree's `no_boundary` also drops faces next to holes (it treats hole
                // edges as boundary), so a pre-refined cage, whose boundary faces are
                // holes, would lose a ring: such cages go out unrefined, measured exact.
                let levels = match surface.boundary() {
                    crate::subdiv::BoundaryMode::None => 0,
                    _ => opts.prerefine as usize,
                };
                let mut cage = refined_cage(&surface, levels);
                if world_from_object.matrix3.determinant() < 0.0 {
                    for f in &mut cage.faces {
                        f.reverse();
                    }
                }
                ExportGeometry::Cage(cage)
            }
            _ => ExportGeometry::Triangles(mesh),
        };
        objects.push(ExportObject {
            name,
            albedo,
            geometry,
        });
    }
    Ok(objects)
}

/// The cage refined `levels` times with limn's rules: child sharpness and holes carried
/// along, so the exported mesh has the same limit surface as the cage.
pub fn refined_cage(surface: &crate::subdiv::SubdivSurface, levels: usize) -> SubdivCage {
    let (level, positions) = surface.refine(levels);
    let topo = &level.topo;
    let faces = (0..topo.face_count())
        .map(|f| topo.face(f).to_vec())
        .collect();
    // Faces that are holes only because of the `none` boundary mode are left to Embree's
    // `no_boundary`, which drops them itself (and, given as holes, would drop a ring more).
    let boundary_hole = |f: u32| {
        surface.boundary() == crate::subdiv::BoundaryMode::None
            && topo
                .face(f as usize)
                .iter()
                .any(|&v| topo.is_boundary_vertex(v))
    };
    let holes = (0..topo.face_count() as u32)
        .filter(|&f| level.hole[f as usize] && !boundary_hole(f))
        .collect();
    let edge_creases = (0..topo.edge_count() as u32)
        .filter(|&e| {
            !topo.is_boundary_edge(e) && crease::is_sharp(level.edge_sharpness[e as usize])
        })
        .map(|e| (topo.edge_vertices(e), level.edge_sharpness[e as usize]))
        .collect();
    let vertex_creases = (0..topo.vertex_count() as u32)
        .filter(|&v| crease::is_sharp(level.vertex_sharpness[v as usize]))
        .map(|v| (v, level.vertex_sharpness[v as usize]))
        .collect();
    SubdivCage {
        positions,
        faces,
        holes,
        edge_creases,
        vertex_creases,
        boundary: surface.boundary(),
    }
}

/// A light as the reference tools take it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExportLight {
    /// Direction of travel (unit) and irradiance.
    Directional { direction: Vec3, irradiance: Vec3 },
    /// Position and intensity.
    Point { position: Vec3, intensity: Vec3 },
    /// Uniform radiance from every direction (also the background).
    Ambient { radiance: Vec3 },
}

/// The scene's lights; environment maps cannot be exported.
pub fn collect_lights(file: &SceneFile) -> Result<Vec<ExportLight>> {
    let mut out = Vec::new();
    for (i, l) in file.desc.lights.iter().enumerate() {
        out.push(match l {
            LightDesc::Directional {
                direction,
                irradiance,
            } => ExportLight::Directional {
                direction: Vec3::from(*direction).normalize(),
                irradiance: Vec3::from(irradiance.rgb()),
            },
            LightDesc::Point {
                position,
                intensity,
            } => ExportLight::Point {
                position: Vec3::from(*position),
                intensity: Vec3::from(intensity.rgb()),
            },
            LightDesc::Environment {
                radiance: Some(r),
                scale,
                ..
            } => ExportLight::Ambient {
                radiance: Vec3::from(r.rgb()) * *scale,
            },
            LightDesc::Environment { .. } => {
                return Err(file.error_at(
                    &[
                        crate::scene::KeySeg::Key("lights".into()),
                        crate::scene::KeySeg::Index(i),
                        crate::scene::KeySeg::Key("file".into()),
                    ],
                    "environment maps cannot be exported (only uniform radiance)",
                ))
            }
        });
    }
    Ok(out)
}

/// Shortest text that reads back as the same f32.
pub(crate) fn num(x: f32) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        // Debug is the shortest round-trip text, with an exponent for tiny values.
        format!("{x:?}")
    }
}

pub(crate) fn vec3(v: Vec3) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// Quote an argument for a POSIX shell when it needs it.
pub(crate) fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=+:,".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

pub(crate) fn usage(msg: impl Into<String>) -> Error {
    Error::Usage(msg.into())
}
