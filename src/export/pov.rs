//! POV-Ray 3.7 scene description: limn's tessellation as smooth `mesh2` triangles, the
//! camera, parallel lights, Lambert finishes.
//!
//! Conventions (REFERENCES.md): POV-Ray is left-handed, so `right -x*W/H` mirrors it into
//! limn's right-handed frame; `angle` is the horizontal full field of view; its diffuse
//! finish is pigment × light colour × cosθ with no 1/π, so a physical Lambert a/π·E·cosθ
//! becomes pigment a with light colour E/π. Point lights have no inverse-square falloff
//! and are refused. A uniform environment L is a second pass (no lights, `background rgb
//! L`, one radiosity bounce), whose linear image is added to the first.

use std::f32::consts::PI;
use std::fmt::Write as _;

use glam::Vec3;

use super::{collect_lights, collect_objects, num, usage, ExportGeometry, ExportLight};
use super::{ExportObject, ExportOptions};
use crate::geometry::TriMesh;
use crate::scene::SceneFile;
use crate::Result;

/// An exported scene.
#[derive(Clone, Debug)]
pub struct PovExport {
    /// The direct-lighting pass: objects, camera and parallel lights.
    pub sdl: String,
    /// The environment pass (uniform radiance by radiosity), when the scene has one.
    pub environment_sdl: Option<String>,
    pub width: u32,
    pub height: u32,
}

impl PovExport {
    /// The headless command line rendering `pov` (relative to the working folder) to a
    /// 16-bit linear PNG `out`.
    pub fn command(&self, pov: &str, out: &str) -> Vec<String> {
        [
            "povray".to_string(),
            "-D".into(),
            format!("+I{pov}"),
            format!("+W{}", self.width),
            format!("+H{}", self.height),
            format!("+O{out}"),
            "+FN16".into(),
            "File_Gamma=1.0".into(),
            "+A0.0".into(),
            "+AM2".into(),
            "+R3".into(),
            "-J".into(),
        ]
        .into()
    }
}

/// POV-Ray's horizontal full field of view (degrees) for a vertical one and an aspect.
pub fn horizontal_fov(vfov_degrees: f32, aspect: f32) -> f32 {
    2.0 * ((vfov_degrees.to_radians() * 0.5).tan() * aspect)
        .atan()
        .to_degrees()
}

fn pov_vec(v: Vec3) -> String {
    format!("<{}, {}, {}>", num(v.x), num(v.y), num(v.z))
}

/// Export a scene for POV-Ray 3.7.
pub fn pov_export(file: &SceneFile) -> Result<PovExport> {
    let desc = &file.desc;
    if desc.camera.aperture_radius > 0.0 {
        return Err(usage(format!(
            "{}: the exported POV-Ray camera is a pinhole; set camera.aperture_radius = 0",
            file.name
        )));
    }
    let objects = collect_objects(file, &ExportOptions::default(), false)?;
    let lights = collect_lights(file)?;
    let (w, h) = (desc.film.width, desc.film.height);
    let c = &desc.camera;
    let aspect = w as f32 / h as f32;

    let mut head = String::new();
    let _ = writeln!(
        head,
        "// POV-Ray 3.7 scene written by limn export from {}.\n// Render: povray -D +I<this file> +W{w} +H{h} +O<out>.png +FN16 File_Gamma=1.0 +A0.0 +AM2 +R3 -J",
        std::path::Path::new(&file.name)
            .file_name()
            .map_or(file.name.clone(), |n| n.to_string_lossy().into_owned())
    );
    head.push_str("#version 3.7;\n");
    let camera = format!(
        "camera {{\n  perspective\n  location {}\n  sky {}\n  up y\n  right -x*{}\n  angle {}\n  look_at {}\n}}\n",
        pov_vec(Vec3::from(c.position)),
        pov_vec(Vec3::from(c.up)),
        num(aspect),
        num(horizontal_fov(c.fov, aspect)),
        pov_vec(Vec3::from(c.look_at)),
    );
    let mut geometry = String::new();
    let mut radius = 1.0f32;
    for obj in &objects {
        if let ExportGeometry::Triangles(mesh) = &obj.geometry {
            for p in &mesh.positions {
                radius = radius.max((*p - Vec3::from(c.look_at)).length());
            }
            write_mesh(&mut geometry, obj, mesh);
        }
    }

    let mut sdl = head.clone();
    sdl.push_str("global_settings { assumed_gamma 1.0 }\nbackground { rgb 0 }\n");
    sdl.push_str(&camera);
    let mut environment = None;
    for light in &lights {
        match *light {
            ExportLight::Directional {
                direction,
                irradiance,
            } => {
                // Far enough up-light that every object is in front of the light's plane.
                let target = Vec3::from(c.look_at);
                let from = target - direction * (radius * 100.0);
                let _ = writeln!(
                    sdl,
                    "light_source {{ {} color rgb {} parallel point_at {} }}",
                    pov_vec(from),
                    pov_vec(irradiance / PI),
                    pov_vec(target)
                );
            }
            ExportLight::Point { .. } => {
                return Err(usage(format!(
                    "{}: POV-Ray point lights have no inverse-square falloff; use directional lights for a POV-Ray export",
                    file.name
                )))
            }
            ExportLight::Ambient { radiance } => {
                environment = Some(radiance);
            }
        }
    }
    sdl.push_str(&geometry);

    let environment_sdl = environment.map(|l| {
        let mut s = head;
        s.push_str("// Environment pass: uniform radiance by one radiosity bounce, no lights; add its\n// linear image to the direct pass. Render with +WT1: radiosity is deterministic only\n// single-threaded.\n");
        let _ = writeln!(
            s,
            "global_settings {{ assumed_gamma 1.0 radiosity {{ recursion_limit 1 brightness 1 count 400 error_bound 0.5 }} }}\nbackground {{ rgb {} }}",
            pov_vec(l)
        );
        s.push_str(&camera);
        s.push_str(&geometry);
        s
    });
    Ok(PovExport {
        sdl,
        environment_sdl,
        width: w,
        height: h,
    })
}

/// `name { N, item, item, … }` (no trailing comma).
fn write_list(out: &mut String, name: &str, items: impl ExactSizeIterator<Item = String>) {
    let _ = write!(out, "  {name} {{ {}", items.len());
    for item in items {
        let _ = write!(out, ",\n    {item}");
    }
    out.push_str("\n  }\n");
}

fn write_mesh(out: &mut String, obj: &ExportObject, mesh: &TriMesh) {
    let _ = writeln!(out, "// {}\nmesh2 {{", obj.name);
    write_list(
        out,
        "vertex_vectors",
        mesh.positions.iter().map(|p| pov_vec(*p)),
    );
    if let Some(normals) = &mesh.normals {
        write_list(out, "normal_vectors", normals.iter().map(|n| pov_vec(*n)));
    }
    write_list(
        out,
        "face_indices",
        mesh.triangles
            .iter()
            .map(|[a, b, c]| format!("<{a}, {b}, {c}>")),
    );
    let _ = writeln!(
        out,
        "  texture {{ pigment {{ rgb {} }} finish {{ ambient 0 emission 0 diffuse 1 brilliance 1 specular 0 phong 0 }} }}\n}}",
        pov_vec(Vec3::from(obj.albedo))
    );
}
