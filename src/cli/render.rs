//! `limn render`: scene file → path-traced EXR / PNG.

use std::path::PathBuf;
use std::time::Instant;

use crate::image::write_by_extension;
use crate::render::{render, RenderSettings, World};
use crate::scene::build::png_options;
use crate::scene::{build_scene, BuildOptions, SceneFile};
use crate::{Error, Result};

#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Scene file (TOML). Without one, the embedded showcase scene is rendered.
    pub scene: Option<PathBuf>,
    /// Output image: .exr (linear float, with AOV layers), .png (sRGB), .pfm or .ppm.
    #[arg(short, long, default_value = "out.png")]
    pub output: PathBuf,
    /// Samples per pixel (overrides film.spp).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seed of every random number (overrides film.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Image size WIDTHxHEIGHT (overrides film.width and film.height).
    #[arg(long, value_parser = parse_resolution)]
    pub resolution: Option<(u32, u32)>,
    /// No progress bar and no summary.
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn parse_resolution(s: &str) -> std::result::Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT"))?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("bad width in `{s}`"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("bad height in `{s}`"))?;
    crate::scene::load::validate_resolution(w, h)?;
    Ok((w, h))
}

pub fn run(args: &RenderArgs) -> Result<()> {
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = args.threads {
            if n == 0 {
                return Err(Error::Usage("--threads must be at least 1".into()));
            }
            b = b.num_threads(n);
        }
        b.build()
            .map_err(|e| Error::Internal(format!("thread pool: {e}")))?
    };
    pool.install(|| run_in_pool(args))
}

fn run_in_pool(args: &RenderArgs) -> Result<()> {
    if let Some(0) = args.spp {
        return Err(Error::Usage("--spp must be at least 1".into()));
    }
    check_output_extension(&args.output)?;
    let file = match &args.scene {
        Some(path) => SceneFile::load(path)?,
        None => SceneFile::showcase(),
    };
    let desc = &file.desc;
    let t0 = Instant::now();
    let scene = build_scene(
        &file,
        &BuildOptions {
            resolution: args.resolution,
            ..BuildOptions::default()
        },
    )?;
    let tess_time = t0.elapsed();
    let objects = scene.objects.clone();
    let world = World::new(scene.camera, scene.meshes, scene.materials, scene.lights);

    let mut settings = RenderSettings::from_scene(desc);
    settings.spp = args.spp.unwrap_or(settings.spp);
    settings.seed = args.seed.unwrap_or(settings.seed);
    settings.progress = !args.quiet;
    let out = render(&world, &settings);
    let png = png_options(&desc.film);
    write_by_extension(&args.output, &out.beauty, &out.aovs, &png)?;

    if !args.quiet {
        eprintln!("limn: {} → {}", file.name, args.output.display());
        for o in &objects {
            eprintln!(
                "  object {:<20} {:>10} triangles  {:>8.1} ms tessellation{}",
                o.name,
                o.triangles,
                o.tessellation_time.as_secs_f64() * 1e3,
                fallback_note(o.uniform_fallback)
            );
        }
        eprintln!(
            "  {} triangles, scene build {:.1} ms, BVH build {:.1} ms",
            world.triangle_count(),
            tess_time.as_secs_f64() * 1e3,
            world.bvh_build_time.as_secs_f64() * 1e3
        );
        eprintln!(
            "  {}x{} at {} spp: render {:.2} s, {:.1} Mrays/s ({} rays, {} threads)",
            world.camera.width,
            world.camera.height,
            settings.spp,
            out.render_time.as_secs_f64(),
            out.mrays_per_second(),
            out.rays,
            rayon::current_num_threads()
        );
    }
    Ok(())
}

/// Fail before rendering, not after, on an output format we cannot write.
/// What a summary line adds for an object tessellated from the uniform limit mesh
/// because its surface has no exact evaluation (`ObjectStats::uniform_fallback`).
pub(crate) fn fallback_note(uniform_fallback: Option<u32>) -> String {
    match uniform_fallback {
        Some(level) => format!(" (uniform limit mesh, level {level}: no exact evaluation here)"),
        None => String::new(),
    }
}

fn check_output_extension(path: &std::path::Path) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("exr" | "png" | "pfm" | "ppm") => Ok(()),
        _ => Err(Error::Usage(format!(
            "{}: unknown output format (use .exr, .png, .pfm or .ppm)",
            path.display()
        ))),
    }
}
