//! `limn export`: a scene as Embree 3 tutorial XML (+ `viewer`/`pathtracer` command lines)
//! or POV-Ray 3.7 SDL, for rendering references with independent tools.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::export::{embree_export, pov_export, ExportOptions};
use crate::image::atomic::write_atomically;
use crate::scene::SceneFile;
use crate::{Error, Result};

/// Target formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// Embree 3 tutorial scene XML; OUT.cmd beside it gets the `viewer`/`pathtracer` lines.
    Embree,
    /// POV-Ray 3.7 SDL; with a uniform environment, OUT.env.pov is its radiosity pass.
    Pov,
}

#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Target renderer.
    #[arg(long = "to", value_enum)]
    pub to: ExportFormat,
    /// Output file (.xml for embree, .pov for pov).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Embree: refine Catmull-Clark cages N levels with limn's rules before writing them
    /// (Embree shades subdivision meshes flat at its own tessellation rates).
    #[arg(long, default_value_t = 0)]
    pub prerefine: u32,
}

fn write_text(path: &Path, text: &str) -> Result<()> {
    write_atomically(path, |w| {
        w.write_all(text.as_bytes()).map_err(|e| Error::io(path, e))
    })
}

/// `OUT.xml` → (`OUT`, `OUT.xml` file name) for naming sibling files.
fn stem_and_name(path: &Path) -> Result<(String, String)> {
    let name = path
        .file_name()
        .ok_or_else(|| Error::Usage(format!("{}: not a file path", path.display())))?
        .to_string_lossy()
        .into_owned();
    let stem = path
        .file_stem()
        .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
    Ok((stem, name))
}

pub fn run(args: &ExportArgs) -> Result<()> {
    if args.prerefine > 6 {
        return Err(Error::Usage(format!(
            "--prerefine {} is too deep (at most 6: every level multiplies faces by 4)",
            args.prerefine
        )));
    }
    let file = SceneFile::load(&args.scene)?;
    let (stem, name) = stem_and_name(&args.output)?;
    match args.to {
        ExportFormat::Embree => {
            let opts = ExportOptions {
                prerefine: args.prerefine,
            };
            let export = embree_export(&file, &opts)?;
            write_text(&args.output, &export.xml)?;
            let cmd_path = args.output.with_file_name(format!("{stem}.cmd"));
            write_text(&cmd_path, &export.command_file(&name, &stem))?;
        }
        ExportFormat::Pov => {
            if args.prerefine != 0 {
                return Err(Error::Usage(
                    "--prerefine applies to --to embree only (POV-Ray gets limn's tessellation)"
                        .into(),
                ));
            }
            let export = pov_export(&file)?;
            write_text(&args.output, &export.sdl)?;
            if let Some(env) = &export.environment_sdl {
                write_text(&args.output.with_file_name(format!("{stem}.env.pov")), env)?;
            }
        }
    }
    Ok(())
}
