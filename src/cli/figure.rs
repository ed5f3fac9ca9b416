//! `limn figure`: a contact sheet of one scene rendered with one subdiv object varied —
//! levels, schemes, crease sharpnesses, dicing rates — side by side with labels.

use std::path::PathBuf;

use crate::image::sheet::{compose, write_sheet, Tile};
use crate::render::{render, RenderSettings, World};
use crate::scene::build::{object_name, png_options};
use crate::scene::format::{ObjectDesc, SubdivDesc, TessModeDesc};
use crate::scene::{build_scene, BuildOptions, SceneFile};
use crate::{Error, Result};

#[derive(Debug, clap::Args)]
pub struct FigureArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Output PNG (8-bit sRGB, tone-mapped as the scene's film says).
    #[arg(short, long)]
    pub output: PathBuf,
    /// The subdiv object to vary (by name); default: the scene's only subdiv object.
    #[arg(long)]
    pub object: Option<String>,
    /// KEY=V1,V2,...: one picture per value. Keys: level (uniform tessellation level),
    /// dicing_rate, scheme, sharpness (every crease of the object in the scene file),
    /// boundary, crease_method, tension. Give --vary twice for a grid: the first varies
    /// across columns, the second down rows.
    #[arg(long, required = true)]
    pub vary: Vec<String>,
    /// Samples per pixel (overrides film.spp).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Size of each picture, WIDTHxHEIGHT (overrides film.width and film.height).
    #[arg(long, value_parser = crate::cli::render::parse_resolution)]
    pub resolution: Option<(u32, u32)>,
    /// Pictures per row (default: the number of values of the first --vary).
    #[arg(long)]
    pub columns: Option<u32>,
}

/// One `--vary` axis.
struct Axis {
    key: String,
    values: Vec<String>,
}

fn parse_axis(s: &str) -> Result<Axis> {
    let (key, values) = s
        .split_once('=')
        .ok_or_else(|| Error::Usage(format!("--vary `{s}`: expected KEY=V1,V2,...")))?;
    const KEYS: [&str; 7] = [
        "level",
        "dicing_rate",
        "scheme",
        "sharpness",
        "boundary",
        "crease_method",
        "tension",
    ];
    if !KEYS.contains(&key) {
        return Err(Error::Usage(format!(
            "--vary `{s}`: unknown key `{key}` (one of {})",
            KEYS.join(", ")
        )));
    }
    let values: Vec<String> = values
        .split(',')
        .map(|v| v.trim().to_string())
        .filter(|v| !v.is_empty())
        .collect();
    if values.is_empty() {
        return Err(Error::Usage(format!("--vary `{s}`: no values")));
    }
    Ok(Axis {
        key: key.to_string(),
        values,
    })
}

fn number(key: &str, value: &str) -> Result<f32> {
    value
        .parse::<f32>()
        .ok()
        .filter(|v| !v.is_nan())
        .ok_or_else(|| Error::Usage(format!("--vary {key}={value}: not a number")))
}

/// Apply `key = value` to the object.
fn apply(obj: &mut SubdivDesc, key: &str, value: &str) -> Result<()> {
    match key {
        "level" => {
            let level: u32 = value
                .parse()
                .map_err(|_| Error::Usage(format!("--vary level={value}: not a whole number")))?;
            obj.tessellation.mode = Some(TessModeDesc::Uniform);
            obj.tessellation.level = Some(level);
        }
        "dicing_rate" => {
            obj.tessellation.mode = Some(TessModeDesc::Adaptive);
            obj.tessellation.dicing_rate = Some(number(key, value)?);
        }
        "scheme" => obj.scheme = value.to_string(),
        "sharpness" => {
            if obj.creases.is_empty() {
                return Err(Error::Usage(
                    "--vary sharpness: the object has no `creases` in the scene file".into(),
                ));
            }
            let s = number(key, value)?;
            for c in &mut obj.creases {
                c.sharpness = s;
            }
        }
        "boundary" => obj.boundary = Some(value.to_string()),
        "crease_method" => obj.crease_method = Some(value.to_string()),
        "tension" => obj.tension = Some(number(key, value)?),
        _ => unreachable!("keys checked in parse_axis"),
    }
    Ok(())
}

pub fn run(args: &FigureArgs) -> Result<()> {
    if args.vary.len() > 2 {
        return Err(Error::Usage("--vary at most twice (columns, rows)".into()));
    }
    let axes: Vec<Axis> = args
        .vary
        .iter()
        .map(|s| parse_axis(s))
        .collect::<Result<_>>()?;
    let base = SceneFile::load(&args.scene)?;
    let subdivs: Vec<(usize, String)> = base
        .desc
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| matches!(o, ObjectDesc::Subdiv(_)))
        .map(|(i, o)| (i, object_name(o, i)))
        .collect();
    let index = match &args.object {
        Some(name) => subdivs.iter().find(|(_, n)| n == name).map(|(i, _)| *i),
        None if subdivs.len() == 1 => Some(subdivs[0].0),
        None => None,
    }
    .ok_or_else(|| {
        let names: Vec<&str> = subdivs.iter().map(|(_, n)| n.as_str()).collect();
        Error::Usage(format!(
            "{}: name the subdiv object to vary with --object (subdiv objects: {})",
            base.name,
            names.join(", ")
        ))
    })?;

    // Every combination, first axis fastest (across the columns).
    let mut combos: Vec<Vec<(usize, usize)>> = vec![vec![]];
    for (ai, axis) in axes.iter().enumerate() {
        let mut next = Vec::new();
        for vi in 0..axis.values.len() {
            for c in &combos {
                let mut c = c.clone();
                c.push((ai, vi));
                next.push(c);
            }
        }
        combos = next;
    }
    // combos is now ordered with the last axis slowest.
    let mut tiles = Vec::new();
    for combo in &combos {
        let mut file = base.clone();
        let mut label = Vec::new();
        if let ObjectDesc::Subdiv(obj) = &mut file.desc.objects[index] {
            for &(ai, vi) in combo {
                let (key, value) = (&axes[ai].key, &axes[ai].values[vi]);
                apply(obj, key, value)?;
                label.push(format!("{} {value}", key.replace('_', " ")));
            }
        }
        file.validate()
            .map_err(|e| Error::Usage(format!("variant `{}`: {e}", label.join(", "))))?;
        let scene = build_scene(
            &file,
            &BuildOptions {
                resolution: args.resolution,
                ..BuildOptions::default()
            },
        )?;
        let world = World::new(scene.camera, scene.meshes, scene.materials, scene.lights);
        let mut settings = RenderSettings::from_scene(&file.desc);
        settings.spp = args.spp.unwrap_or(settings.spp);
        settings.aovs.clear();
        let out = render(&world, &settings);
        eprintln!(
            "limn: figure `{}`: {} triangles, {:.2} s",
            label.join(", "),
            world.triangle_count(),
            out.render_time.as_secs_f64()
        );
        tiles.push(Tile {
            image: out.beauty,
            label,
        });
    }
    let columns = args.columns.unwrap_or(axes[0].values.len() as u32);
    let sheet = compose(&tiles, columns, &png_options(&base.desc.film));
    write_sheet(&args.output, &sheet)?;
    eprintln!("limn: {} pictures → {}", tiles.len(), args.output.display());
    Ok(())
}
