//! From a validated scene description to what the renderer consumes: world-space
//! triangle meshes (subdivision objects tessellated), materials, lights and the camera.

use std::path::Path;
use std::time::{Duration, Instant};

use glam::{Affine3A, EulerRot, Quat, Vec3};

use super::format::*;
use super::load::{KeySeg, SceneFile};
use super::subdiv::Dicing;
use crate::geometry::{Camera, TriMesh};
use crate::light::envmap::EnvironmentMap;
use crate::light::{Environment, Light};
use crate::material::Material;
use crate::{Error, Result};

/// Command-line overrides of scene settings.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    pub resolution: Option<(u32, u32)>,
    /// Tessellate subdivision surfaces in object space with these tolerances instead of
    /// through the camera: (max edge length, flatness).
    pub object_space: Option<(Option<f32>, Option<f32>)>,
    /// Build only the object with this name.
    pub only_object: Option<String>,
}

impl BuildOptions {
    fn dicing<'a>(&self, camera: &'a Camera) -> Dicing<'a> {
        match self.object_space {
            None => Dicing::Camera(camera),
            Some((max_edge_length, flatness)) => Dicing::ObjectSpace {
                max_edge_length,
                flatness,
            },
        }
    }
}

/// Per-object numbers for the render summary.
#[derive(Clone, Debug)]
pub struct ObjectStats {
    pub name: String,
    /// A subdivision surface (else a plain mesh).
    pub is_subdiv: bool,
    pub triangles: usize,
    pub tessellation_time: Duration,
    /// The level whose faces the mesh's surface parameters name (0: the cage's; see
    /// `scene::subdiv::tessellate_object`).
    pub face_level: usize,
    /// `Some(L)`: no exact evaluation here, so the uniform limit mesh of level L instead of
    /// the adaptive tessellation (`scene::subdiv::ObjectTessellation`).
    pub uniform_fallback: Option<u32>,
}

/// A scene ready to render.
pub struct BuiltScene {
    pub camera: Camera,
    pub meshes: Vec<TriMesh>,
    pub materials: Vec<Material>,
    pub lights: Vec<Light>,
    pub objects: Vec<ObjectStats>,
}

/// The material objects get when they name none.
const DEFAULT_MATERIAL: &str = "<default grey>";

pub fn build_scene(file: &SceneFile, opts: &BuildOptions) -> Result<BuiltScene> {
    let desc = &file.desc;
    let camera = build_camera(&desc.camera, desc, opts);
    let dicing_camera = desc
        .tessellation
        .dicing_camera
        .as_ref()
        .map(|c| build_camera(c, desc, opts));

    // Materials: index 0 is the default grey; named ones follow in name order.
    let mut materials = vec![Material::diffuse(DEFAULT_MATERIAL, Vec3::splat(0.8))];
    let mut material_index = std::collections::BTreeMap::new();
    for (name, m) in &desc.materials {
        material_index.insert(name.clone(), materials.len() as u32);
        materials.push(Material {
            name: name.clone(),
            bsdf: match m.kind {
                MaterialKind::Diffuse => crate::material::Bsdf::Diffuse {
                    albedo: Vec3::from(m.color.rgb()),
                },
            },
            emission: m.emission.map_or(Vec3::ZERO, |e| Vec3::from(e.rgb())),
        });
    }

    let mut lights = Vec::new();
    for (i, l) in desc.lights.iter().enumerate() {
        lights.push(match l {
            LightDesc::Directional {
                direction,
                irradiance,
            } => Light::Directional {
                to_light: -Vec3::from(*direction).normalize(),
                irradiance: Vec3::from(irradiance.rgb()),
            },
            LightDesc::Point {
                position,
                intensity,
            } => Light::Point {
                position: Vec3::from(*position),
                intensity: Vec3::from(intensity.rgb()),
            },
            LightDesc::Environment {
                radiance,
                file: map,
                scale,
                rotate,
            } => match (radiance, map) {
                (Some(r), _) => Light::Environment(Environment::Uniform {
                    radiance: Vec3::from(r.rgb()) * *scale,
                }),
                (None, Some(path)) => {
                    let path = file.resolve(path);
                    let map = EnvironmentMap::from_exr(
                        &path,
                        Vec3::splat(*scale),
                        Quat::from_rotation_y(rotate.to_radians()),
                    )
                    .map_err(|e| match e {
                        Error::Io { .. } | Error::Image { .. } => e,
                        other => file.error_at(
                            &[
                                KeySeg::Key("lights".into()),
                                KeySeg::Index(i),
                                KeySeg::Key("file".into()),
                            ],
                            other.to_string(),
                        ),
                    })?;
                    Light::Environment(Environment::Map(Box::new(map)))
                }
                (None, None) => unreachable!("validated: environment has radiance or file"),
            },
        });
    }

    let mut meshes = Vec::new();
    let mut objects = Vec::new();
    for (i, obj) in desc.objects.iter().enumerate() {
        let start = Instant::now();
        let (material, transform) = match obj {
            ObjectDesc::Mesh(m) => (&m.material, &m.transform),
            ObjectDesc::Subdiv(s) => (&s.material, &s.transform),
        };
        let name = object_name(obj, i);
        if opts.only_object.as_ref().is_some_and(|only| *only != name) {
            continue;
        }
        let material = material.as_ref().map_or(0, |m| material_index[m]);
        let world_from_object = transform_matrix(transform);
        let (mut mesh, face_level, uniform_fallback) = match obj {
            ObjectDesc::Mesh(m) => (load_polygon_mesh(file, i, m)?, 0, None),
            ObjectDesc::Subdiv(s) => {
                let t = crate::scene::subdiv::tessellate_object(
                    file,
                    i,
                    s,
                    &desc.tessellation,
                    &world_from_object,
                    &opts.dicing(dicing_camera.as_ref().unwrap_or(&camera)),
                )?;
                (t.mesh, t.face_level, t.uniform_fallback)
            }
        };
        if matches!(obj, ObjectDesc::Mesh(_)) {
            transform_mesh(&mut mesh, &world_from_object);
        }
        mesh.material = material;
        objects.push(ObjectStats {
            name,
            is_subdiv: matches!(obj, ObjectDesc::Subdiv(_)),
            triangles: mesh.triangle_count(),
            tessellation_time: start.elapsed(),
            face_level,
            uniform_fallback,
        });
        meshes.push(mesh);
    }

    if let Some(only) = &opts.only_object {
        if objects.is_empty() {
            let names: Vec<String> = desc
                .objects
                .iter()
                .enumerate()
                .map(|(i, o)| object_name(o, i))
                .collect();
            return Err(Error::Usage(format!(
                "{}: no object named `{only}` (objects: {})",
                file.name,
                names.join(", ")
            )));
        }
    }
    Ok(BuiltScene {
        camera,
        meshes,
        materials,
        lights,
        objects,
    })
}

/// How the film's PNG settings map to the image writer's.
pub fn png_options(film: &FilmDesc) -> crate::image::PngOptions {
    crate::image::PngOptions {
        exposure: film.exposure,
        tonemap: match film.tonemap {
            TonemapDesc::Clamp => crate::image::Tonemap::Clamp,
            TonemapDesc::Filmic => crate::image::Tonemap::Filmic,
        },
        bit_depth: film.png_bit_depth,
    }
}

/// An object's name, or `object N` when it has none.
pub fn object_name(obj: &ObjectDesc, index: usize) -> String {
    let name = match obj {
        ObjectDesc::Mesh(m) => &m.name,
        ObjectDesc::Subdiv(s) => &s.name,
    };
    name.clone().unwrap_or_else(|| format!("object {index}"))
}

fn build_camera(c: &CameraDesc, desc: &SceneDesc, opts: &BuildOptions) -> Camera {
    let (w, h) = opts
        .resolution
        .unwrap_or((desc.film.width, desc.film.height));
    let cam = Camera::look_at(
        Vec3::from(c.position),
        Vec3::from(c.look_at),
        Vec3::from(c.up),
        c.fov,
        w,
        h,
    );
    let focus = c
        .focus_distance
        .unwrap_or_else(|| (Vec3::from(c.look_at) - Vec3::from(c.position)).length());
    cam.with_thin_lens(c.aperture_radius, focus)
}

/// world_from_object: scale, then rotate X, Y, Z, then translate.
pub fn transform_matrix(t: &TransformDesc) -> Affine3A {
    let scale = match t.scale {
        None => Vec3::ONE,
        Some(ScaleDesc::Uniform(s)) => Vec3::splat(s),
        Some(ScaleDesc::PerAxis(v)) => Vec3::from(v),
    };
    let rotation = t.rotate.map_or(Quat::IDENTITY, |r| {
        // Extrinsic X then Y then Z = intrinsic Z·Y·X composition.
        Quat::from_euler(
            EulerRot::ZYX,
            r[2].to_radians(),
            r[1].to_radians(),
            r[0].to_radians(),
        )
    });
    let translation = Vec3::from(t.translate.unwrap_or([0.0; 3]));
    Affine3A::from_scale_rotation_translation(scale, rotation, translation)
}

/// Apply world_from_object to positions and (by the inverse transpose) normals. A
/// mirroring transform flips the winding so faces keep pointing outward.
pub fn transform_mesh(mesh: &mut TriMesh, world_from_object: &Affine3A) {
    for p in &mut mesh.positions {
        *p = world_from_object.transform_point3(*p);
    }
    let normal_matrix = world_from_object.matrix3.inverse().transpose();
    if let Some(normals) = &mut mesh.normals {
        for n in normals.iter_mut() {
            *n = Vec3::from(normal_matrix * glam::Vec3A::from(*n)).normalize_or_zero();
        }
    }
    if world_from_object.matrix3.determinant() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
}

/// A `mesh` object: OBJ (via tobj) or inline polygons, fanned into triangles.
fn load_polygon_mesh(file: &SceneFile, index: usize, m: &MeshDesc) -> Result<TriMesh> {
    let obj_key = |key: &str| {
        vec![
            KeySeg::Key("objects".into()),
            KeySeg::Index(index),
            KeySeg::Key(key.into()),
        ]
    };
    let (positions, faces, normals) = match (&m.file, &m.positions, &m.faces) {
        (Some(path), _, _) => load_obj_polygons(&file.resolve(path))?,
        (None, Some(p), Some(f)) => (p.iter().map(|&v| Vec3::from(v)).collect(), f.clone(), None),
        _ => unreachable!("validated: file or inline geometry"),
    };
    let mut triangles = Vec::new();
    for (fi, face) in faces.iter().enumerate() {
        if face.len() < 3 {
            return Err(file.error_at(
                &obj_key("faces"),
                format!("face {fi} has fewer than 3 vertices"),
            ));
        }
        if let Some(&bad) = face.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(file.error_at(
                &obj_key("faces"),
                format!(
                    "face {fi} uses vertex {bad}, but there are only {} vertices",
                    positions.len()
                ),
            ));
        }
        for k in 1..face.len() - 1 {
            triangles.push([face[0], face[k], face[k + 1]]);
        }
    }
    Ok(TriMesh {
        positions,
        normals: if m.smooth { normals } else { None },
        params: None,
        triangles,
        material: 0,
    })
}

type Polygons = (Vec<Vec3>, Vec<Vec<u32>>, Option<Vec<Vec3>>);

/// Polygons and (if every vertex has one) normals of an OBJ file.
fn load_obj_polygons(path: &Path) -> Result<Polygons> {
    let opts = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) = tobj::load_obj(path, &opts).map_err(|e| match e {
        tobj::LoadError::OpenFileFailed => Error::io(
            path,
            std::io::Error::new(std::io::ErrorKind::NotFound, "cannot open OBJ file"),
        ),
        other => Error::cage(path.display().to_string(), "OBJ", other.to_string()),
    })?;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut faces = Vec::new();
    let mut all_normals = true;
    for model in &models {
        let mesh = &model.mesh;
        let base = positions.len() as u32;
        for (vi, p) in mesh.positions.chunks_exact(3).enumerate() {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(Error::cage(
                    path.display().to_string(),
                    format!("vertex {}", base as usize + vi),
                    "non-finite coordinate",
                ));
            }
            positions.push(Vec3::new(p[0], p[1], p[2]));
        }
        if mesh.normals.len() == mesh.positions.len() {
            normals.extend(
                mesh.normals
                    .chunks_exact(3)
                    .map(|n| Vec3::new(n[0], n[1], n[2]).normalize_or_zero()),
            );
        } else {
            all_normals = false;
        }
        let mut next = 0usize;
        let arities: Vec<u32> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.clone()
        };
        for n in arities {
            let face: Vec<u32> = mesh.indices[next..next + n as usize]
                .iter()
                .map(|&i| base + i)
                .collect();
            next += n as usize;
            faces.push(face);
        }
    }
    Ok((
        positions,
        faces,
        (all_normals && !normals.is_empty()).then_some(normals),
    ))
}
