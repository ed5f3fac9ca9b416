//! `limn tessellate`: write the exact tessellation `limn render` would use, as PLY.

use std::path::PathBuf;

use crate::scene::{build_scene, BuildOptions, SceneFile};
use crate::tess::ply::write_ply;
use crate::{Error, Result};

#[derive(Debug, clap::Args)]
pub struct TessellateArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Output PLY: vertex properties x y z nx ny nz face subface u v (subface −1 where a
    /// face is not split), triangle faces. `face` is a cage face, but for Doo-Sabin next
    /// to semi-sharp features a face of the level where they have decayed (its decayed
    /// cage, docs/tessellation.md); the header's `comment face_level K` says which.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The subdivision object to write (by name). Needed when the scene has several.
    #[arg(long)]
    pub object: Option<String>,
    /// ASCII PLY instead of binary little-endian.
    #[arg(long)]
    pub ascii: bool,
    /// Tessellate in object space, without the camera: see --max-edge-length, --flatness.
    #[arg(long)]
    pub no_camera: bool,
    /// With --no-camera: longest triangle edge, in scene units.
    #[arg(long, requires = "no_camera")]
    pub max_edge_length: Option<f32>,
    /// With --no-camera: largest distance between a triangle and the limit surface.
    #[arg(long, requires = "no_camera")]
    pub flatness: Option<f32>,
}

pub fn run(args: &TessellateArgs) -> Result<()> {
    let file = SceneFile::load(&args.scene)?;
    let object_space = if args.no_camera {
        if args.max_edge_length.is_none() && args.flatness.is_none() {
            return Err(Error::Usage(
                "--no-camera needs --max-edge-length and/or --flatness".into(),
            ));
        }
        Some((args.max_edge_length, args.flatness))
    } else {
        None
    };
    let only_object = match &args.object {
        Some(name) => Some(name.clone()),
        None => {
            let subdivs: Vec<String> = file
                .desc
                .objects
                .iter()
                .enumerate()
                .filter(|(_, o)| matches!(o, crate::scene::format::ObjectDesc::Subdiv(_)))
                .map(|(i, o)| crate::scene::build::object_name(o, i))
                .collect();
            match subdivs.as_slice() {
                [one] => Some(one.clone()),
                [] => return Err(Error::Usage(format!("{}: no subdiv objects", file.name))),
                many => {
                    return Err(Error::Usage(format!(
                        "{}: several subdiv objects ({}); pick one with --object",
                        file.name,
                        many.join(", ")
                    )))
                }
            }
        }
    };
    let scene = build_scene(
        &file,
        &BuildOptions {
            resolution: None,
            object_space,
            only_object,
        },
    )?;
    let (mesh, stats) = (&scene.meshes[0], &scene.objects[0]);
    write_ply(&args.output, mesh, stats.face_level, args.ascii)?;
    let faces = match stats.face_level {
        0 => String::new(),
        k => format!(" (faces of level {k})"),
    };
    eprintln!(
        "limn: {} `{}`: {} triangles, {} vertices{faces} in {:.1} ms{} → {}",
        file.name,
        stats.name,
        mesh.triangle_count(),
        mesh.positions.len(),
        stats.tessellation_time.as_secs_f64() * 1e3,
        super::render::fallback_note(stats.uniform_fallback),
        args.output.display()
    );
    Ok(())
}
