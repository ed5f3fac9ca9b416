//! The `limn` command line: parse (clap), run a subcommand, map errors to exit codes
//! (2 for user errors, 1 for internal failures).

use clap::{Parser, Subcommand};

/// limn: a path tracer whose primitives are subdivision surfaces.
#[derive(Parser)]
#[command(name = "limn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (or the embedded showcase) to EXR / PNG.
    Render(limn::cli::render::RenderArgs),
    /// Write the tessellation `render` would use for a subdiv object, as PLY.
    Tessellate(limn::cli::tessellate::TessellateArgs),
    /// Subdivision of a control cage: limit points and normals, refined meshes.
    Subdiv(limn::cli::subdiv::SubdivArgs),
    /// A labelled contact sheet: one subdiv object at several levels, schemes or crease
    /// sharpnesses side by side.
    Figure(limn::cli::figure::FigureArgs),
    /// Compare two images (EXR, PNG, PFM, PPM); exit codes as OpenImageIO's idiff.
    Diff(limn::cli::diff::DiffArgs),
    /// Export a scene to Embree 3 tutorial XML or POV-Ray 3.7 SDL (reference renders).
    Export(limn::cli::export::ExportArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Render(args) => limn::cli::render::run(args).map(|()| 0),
        Command::Tessellate(args) => limn::cli::tessellate::run(args).map(|()| 0),
        Command::Subdiv(args) => limn::cli::subdiv::run(args).map(|()| 0),
        Command::Diff(args) => limn::cli::diff::run(args),
        Command::Figure(args) => limn::cli::figure::run(args).map(|()| 0),
        Command::Export(args) => limn::cli::export::run(args).map(|()| 0),
    };
    match result {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("limn: error: {e}");
            std::process::exit(e.exit_code());
        }
    }
}
