//! Embree 3 tutorial scenes: the XML that `viewer` and `pathtracer` read (`-i`), and the
//! command lines that give them limn's camera, image size and lights.
//!
//! Conventions measured on Embree 3.13 (see shared REFERENCES.md): the XML needs its
//! `<?xml …?>` header; `subdiv_mode` names are mapped from limn's boundary modes by
//! meaning; infinitely sharp creases are written `+inf` (Embree has no "≥ 10 is
//! infinite" rule); every geometry needs an OBJ material (Lambert, BRDF Kd/π).

use std::fmt::Write as _;

use glam::{DVec3, Vec3};

use super::{
    collect_lights, collect_objects, num, shell_quote, usage, vec3, ExportGeometry, ExportLight,
    ExportOptions, SubdivCage,
};
use crate::geometry::TriMesh;
use crate::scene::format::IntegratorKind;
use crate::scene::SceneFile;
use crate::subdiv::{crease, BoundaryMode};
use crate::Result;

/// An exported scene: the XML text and what the tools' command lines need.
#[derive(Clone, Debug)]
pub struct EmbreeExport {
    pub xml: String,
    /// `--vp … --vi … --vu … --fov … --size W H`.
    pub camera_args: Vec<String>,
    /// `--directionallight …`, `--pointlight …`, `--ambientlight …`.
    pub light_args: Vec<String>,
    pub spp: u32,
    /// Hit points per path: 1 for `direct`, `max_depth` for `path`.
    pub max_path_length: u32,
}

/// Embree's `subdiv_mode` for a limn boundary mode (by meaning, see REFERENCES.md).
pub fn subdiv_mode(boundary: BoundaryMode) -> &'static str {
    match boundary {
        BoundaryMode::None => "no_boundary",
        BoundaryMode::EdgeOnly => "smooth",
        BoundaryMode::EdgeAndCorner => "pin_corners",
    }
}

/// Export a scene for Embree's tutorials.
pub fn embree_export(file: &SceneFile, opts: &ExportOptions) -> Result<EmbreeExport> {
    let desc = &file.desc;
    if desc.camera.aperture_radius > 0.0 {
        return Err(usage(format!(
            "{}: Embree's tutorial camera is a pinhole; set camera.aperture_radius = 0",
            file.name
        )));
    }
    let objects = collect_objects(file, opts, true)?;
    let mut xml = String::from("<?xml version=\"1.0\"?>\n<scene>\n");
    for obj in &objects {
        let _ = writeln!(xml, "<!-- {} -->", obj.name.replace("--", "- -"));
        match &obj.geometry {
            ExportGeometry::Cage(cage) => write_subdivision_mesh(&mut xml, cage, obj.albedo),
            ExportGeometry::Triangles(mesh) => write_triangle_mesh(&mut xml, mesh, obj.albedo),
        }
    }
    xml.push_str("</scene>\n");

    let c = &desc.camera;
    let mut camera_args = Vec::new();
    for (flag, v) in [("--vp", c.position), ("--vi", c.look_at), ("--vu", c.up)] {
        camera_args.push(flag.to_string());
        camera_args.extend(v.iter().map(|&x| num(x)));
    }
    camera_args.extend([
        "--fov".into(),
        num(c.fov),
        "--size".into(),
        desc.film.width.to_string(),
        desc.film.height.to_string(),
    ]);
    let mut light_args = Vec::new();
    for light in collect_lights(file)? {
        let (flag, a, b) = match light {
            ExportLight::Directional {
                direction,
                irradiance,
            } => ("--directionallight", direction, irradiance),
            ExportLight::Point {
                position,
                intensity,
            } => ("--pointlight", position, intensity),
            ExportLight::Ambient { radiance } => ("--ambientlight", radiance, Vec3::NAN),
        };
        light_args.push(flag.to_string());
        light_args.extend(a.to_array().iter().map(|&x| num(x)));
        if !b.is_nan() {
            light_args.extend(b.to_array().iter().map(|&x| num(x)));
        }
    }
    let max_path_length = match desc.integrator.kind {
        IntegratorKind::Path => desc.integrator.max_depth,
        _ => 1,
    };
    Ok(EmbreeExport {
        xml,
        camera_args,
        light_args,
        spp: desc.film.spp,
        max_path_length,
    })
}

impl EmbreeExport {
    /// `viewer -i XML <camera> --shader SHADER -o OUT` (`eyelight`, `Ng`, …).
    pub fn viewer_command(&self, xml: &str, shader: &str, out: &str) -> Vec<String> {
        let mut cmd = vec!["viewer".to_string(), "-i".into(), xml.into()];
        cmd.extend(self.camera_args.iter().cloned());
        cmd.extend(["--shader".into(), shader.into(), "-o".into(), out.into()]);
        cmd
    }

    /// `pathtracer -i XML <camera> --spp N --max-path-length N <lights> -o OUT`.
    pub fn pathtracer_command(&self, xml: &str, out: &str) -> Vec<String> {
        let mut cmd = vec!["pathtracer".to_string(), "-i".into(), xml.into()];
        cmd.extend(self.camera_args.iter().cloned());
        cmd.extend([
            "--spp".into(),
            self.spp.to_string(),
            "--max-path-length".into(),
            self.max_path_length.to_string(),
        ]);
        cmd.extend(self.light_args.iter().cloned());
        cmd.extend(["-o".into(), out.into()]);
        cmd
    }

    /// The `.cmd` file written beside the XML: one shell command line per rendering,
    /// to be run from the XML's folder. `stem` names the outputs.
    pub fn command_file(&self, xml: &str, stem: &str) -> String {
        let line = |cmd: Vec<String>| {
            cmd.iter()
                .map(|a| shell_quote(a))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let mut s = String::new();
        s.push_str("# Embree 3 tutorial command lines for this scene (written by limn export).\n");
        s.push_str("# Run from this folder. Outputs are 8-bit linear, clamped, truncated.\n");
        s.push_str(&line(self.viewer_command(
            xml,
            "eyelight",
            &format!("{stem}.eyelight.ppm"),
        )));
        s.push('\n');
        s.push_str(&line(self.viewer_command(
            xml,
            "Ng",
            &format!("{stem}.Ng.ppm"),
        )));
        s.push('\n');
        s.push_str(&line(
            self.pathtracer_command(xml, &format!("{stem}.pathtracer.ppm")),
        ));
        s.push('\n');
        s
    }
}

fn write_material(xml: &mut String, albedo: [f32; 3]) {
    let _ = writeln!(
        xml,
        "  <material><code>\"OBJ\"</code><parameters><float3 name=\"Kd\">{}</float3></parameters></material>",
        vec3(Vec3::from(albedo))
    );
}

fn weight(s: f32) -> String {
    if crease::is_infinite(s) {
        "+inf".into()
    } else {
        num(s)
    }
}

fn dvec3(p: DVec3) -> String {
    vec3(p.as_vec3())
}

fn write_subdivision_mesh(xml: &mut String, cage: &SubdivCage, albedo: [f32; 3]) {
    xml.push_str("<SubdivisionMesh>\n  <positions>\n");
    for p in &cage.positions {
        let _ = writeln!(xml, "    {}", dvec3(*p));
    }
    let _ = writeln!(
        xml,
        "  </positions>\n  <position_indices subdiv_mode=\"{}\">",
        subdiv_mode(cage.boundary)
    );
    for f in &cage.faces {
        let ids: Vec<String> = f.iter().map(u32::to_string).collect();
        let _ = writeln!(xml, "    {}", ids.join(" "));
    }
    xml.push_str("  </position_indices>\n  <faces>\n");
    for chunk in cage.faces.chunks(32) {
        let n: Vec<String> = chunk.iter().map(|f| f.len().to_string()).collect();
        let _ = writeln!(xml, "    {}", n.join(" "));
    }
    xml.push_str("  </faces>\n");
    if !cage.holes.is_empty() {
        let h: Vec<String> = cage.holes.iter().map(u32::to_string).collect();
        let _ = writeln!(xml, "  <holes>\n    {}\n  </holes>", h.join(" "));
    }
    if !cage.edge_creases.is_empty() {
        xml.push_str("  <edge_creases>\n");
        for ([a, b], _) in &cage.edge_creases {
            let _ = writeln!(xml, "    {a} {b}");
        }
        xml.push_str("  </edge_creases>\n  <edge_crease_weights>\n");
        for (_, s) in &cage.edge_creases {
            let _ = writeln!(xml, "    {}", weight(*s));
        }
        xml.push_str("  </edge_crease_weights>\n");
    }
    if !cage.vertex_creases.is_empty() {
        xml.push_str("  <vertex_creases>\n");
        for (v, _) in &cage.vertex_creases {
            let _ = writeln!(xml, "    {v}");
        }
        xml.push_str("  </vertex_creases>\n  <vertex_crease_weights>\n");
        for (_, s) in &cage.vertex_creases {
            let _ = writeln!(xml, "    {}", weight(*s));
        }
        xml.push_str("  </vertex_crease_weights>\n");
    }
    write_material(xml, albedo);
    xml.push_str("</SubdivisionMesh>\n");
}

fn write_triangle_mesh(xml: &mut String, mesh: &TriMesh, albedo: [f32; 3]) {
    xml.push_str("<TriangleMesh>\n  <positions>\n");
    for p in &mesh.positions {
        let _ = writeln!(xml, "    {}", vec3(*p));
    }
    xml.push_str("  </positions>\n");
    if let Some(normals) = &mesh.normals {
        xml.push_str("  <normals>\n");
        for n in normals {
            let _ = writeln!(xml, "    {}", vec3(*n));
        }
        xml.push_str("  </normals>\n");
    }
    xml.push_str("  <triangles>\n");
    for [a, b, c] in &mesh.triangles {
        let _ = writeln!(xml, "    {a} {b} {c}");
    }
    xml.push_str("  </triangles>\n");
    write_material(xml, albedo);
    xml.push_str("</TriangleMesh>\n");
}
