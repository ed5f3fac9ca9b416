//! `limn subdiv`: limit points of a cage, or a uniformly refined cage as OBJ.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::mesh::{BoundaryMode, Cage, CreaseMethod};
use crate::subdiv::{LoopWeights, Options, Scheme, SubdivSurface};
use crate::{Error, Result};

#[derive(clap::Args, Debug, Clone)]
pub struct SubdivArgs {
    #[command(subcommand)]
    pub command: SubdivCommand,
}

/// Scheme options shared by the subcommands.
#[derive(clap::Args, Debug, Clone)]
pub struct SchemeArgs {
    /// The control cage (OBJ with optional OpenSubdiv `t` tags).
    pub cage: PathBuf,
    /// catmull-clark, loop, bilinear, doo-sabin, butterfly.
    #[arg(long, default_value = "catmull-clark")]
    pub scheme: Scheme,
    /// none, edge-only, edge-and-corner (default: the cage's tag, else edge-and-corner).
    #[arg(long)]
    pub boundary: Option<BoundaryMode>,
    /// uniform or chaikin (default: the cage's tag, else uniform).
    #[arg(long)]
    pub crease_method: Option<CreaseMethod>,
    /// Loop's smooth vertex weights: loop (Loop 1987, as OpenSubdiv) or warren.
    #[arg(long, default_value = "loop")]
    pub loop_weights: LoopWeights,
}

#[derive(clap::Subcommand, Debug, Clone)]
pub enum SubdivCommand {
    /// Print `x y z nx ny nz` (limit position, unit limit normal) per cage vertex, in
    /// cage order; `nan` where a vertex has no limit surface.
    Limit {
        #[command(flatten)]
        scheme: SchemeArgs,
        /// Write to this file instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Refine uniformly and write the refined cage as OBJ (hole faces left out).
    Refine {
        #[command(flatten)]
        scheme: SchemeArgs,
        /// Number of uniform refinement levels.
        #[arg(long)]
        levels: usize,
        /// Output OBJ.
        #[arg(short, long)]
        output: PathBuf,
        /// Move every vertex to its limit position and write limit normals.
        #[arg(long)]
        limit: bool,
    },
}

fn surface(args: &SchemeArgs) -> Result<SubdivSurface> {
    let (cage, tags) = Cage::from_obj(&args.cage)?;
    let options = Options {
        scheme: args.scheme,
        boundary: args.boundary,
        crease_method: args.crease_method,
        loop_weights: args.loop_weights,
        ..Options::default()
    };
    SubdivSurface::new(cage, &tags, options)
}

pub fn run(args: &SubdivArgs) -> Result<()> {
    match &args.command {
        SubdivCommand::Limit { scheme, output } => {
            let text = limit_text(&surface(scheme)?);
            match output {
                Some(path) => write_atomically(path, text.as_bytes()),
                None => std::io::stdout()
                    .write_all(text.as_bytes())
                    .map_err(|e| Error::io("<stdout>", e)),
            }
        }
        SubdivCommand::Refine {
            scheme,
            levels,
            output,
            limit,
        } => {
            let text = refined_obj(&surface(scheme)?, *levels, *limit);
            write_atomically(output, text.as_bytes())
        }
    }
}

/// One `x y z nx ny nz` line per cage vertex.
pub fn limit_text(surface: &SubdivSurface) -> String {
    let mut out = String::new();
    for limit in surface.limit_points() {
        match limit {
            Some(l) => {
                let (p, n) = (l.position, l.normal);
                writeln!(out, "{} {} {} {} {} {}", p.x, p.y, p.z, n.x, n.y, n.z).unwrap();
            }
            None => out.push_str("nan nan nan nan nan nan\n"),
        }
    }
    out
}

/// The refined mesh as OBJ; with `limit`, limit positions and normals.
pub fn refined_obj(surface: &SubdivSurface, levels: usize, limit: bool) -> String {
    let mut out = format!(
        "# limn subdiv refine: {} {} levels of {} ({} boundary, {} creasing){}\n",
        surface.scheme(),
        levels,
        surface.cage().source,
        surface.boundary(),
        surface.crease_method(),
        if limit {
            ", limit positions and normals"
        } else {
            ""
        }
    );
    let (level, positions) = surface.refine(levels);
    let limits = limit.then(|| surface.limits_of_level(levels).1);
    let topo = &level.topo;
    let mut remap = vec![0usize; topo.vertex_count()];
    let mut next = 1;
    for f in (0..topo.face_count()).filter(|&f| !level.hole[f]) {
        for &v in topo.face(f) {
            if remap[v as usize] == 0 {
                remap[v as usize] = next;
                next += 1;
                match &limits {
                    Some(l) => {
                        let l = l[v as usize].expect("vertex of a non-hole face has a limit");
                        let (p, n) = (l.position, l.normal);
                        writeln!(out, "v {} {} {}\nvn {} {} {}", p.x, p.y, p.z, n.x, n.y, n.z)
                            .unwrap();
                    }
                    None => {
                        let p = positions[v as usize];
                        writeln!(out, "v {} {} {}", p.x, p.y, p.z).unwrap();
                    }
                }
            }
        }
    }
    for f in (0..topo.face_count()).filter(|&f| !level.hole[f]) {
        out.push('f');
        for &v in topo.face(f) {
            let i = remap[v as usize];
            if limit {
                write!(out, " {i}//{i}").unwrap();
            } else {
                write!(out, " {i}").unwrap();
            }
        }
        out.push('\n');
    }
    out
}

/// Write via a temporary file in the same directory and rename, so readers never see a
/// half-written file.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| Error::io(dir, e))?;
    tmp.write_all(bytes).map_err(|e| Error::io(path, e))?;
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}
