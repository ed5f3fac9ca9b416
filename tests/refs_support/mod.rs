//! Shared machinery of the reference-image tests (tests/refs_*.rs): render a case of
//! scenes/refs/ with limn in-process, convert it to the reference tool's conventions,
//! diff it with the library behind `limn diff`, and check the thresholds of
//! refs/cases.toml (each written beside the value measured when it was set).
//!
//! Conventions converted at comparison time (refs/README.md):
//! - Embree writes 8-bit linear, clamped and truncated: limn's float is mapped to
//!   ⌊255·clamp(v)⌋/255 before diffing.
//! - `viewer --shader eyelight` puts |d·n̂g| in green (front faces) or red (back faces):
//!   the reference is R + G, compared with limn's grey eyelight.
//! - `viewer --shader Ng` is |n̂g| per channel on a blue background: limn's normal AOV,
//!   per-channel absolute value, blue where no surface was hit.
//! - POV-Ray's direct pass has no environment light: limn renders without it.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::Vec2;
use limn::diff;
use limn::image::{read_image, write_pfm, write_png, PngOptions, RgbImage};
use limn::light::Light;
use limn::render::interaction::SurfaceInteraction;
use limn::render::sampler::SamplerKind;
use limn::render::{render, IntegratorSettings, RenderOutput, RenderSettings, World};
use limn::scene::format::AovDesc;
use limn::scene::{build_scene, BuildOptions, SceneFile};
use serde::Deserialize;

/// The limits of one comparison (any left out is not checked).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Mean absolute error over channel values (idiff's "mean error").
    pub mae: Option<f64>,
    /// Per-pixel threshold on the largest channel difference …
    pub pixel: Option<f64>,
    /// … exceeded by at most this share of pixels, in percent.
    pub pixel_percent: Option<f64>,
    /// Largest difference of BLOCK×BLOCK block means (noise and edge aliasing averaged).
    pub block: Option<f64>,
    /// Largest difference of the image mean, per channel.
    pub mean: Option<f64>,
    /// Eyelight only: share of pixels, in percent, where both hit a surface but disagree
    /// on its side (Embree: green front, red back; limn: the triangle's winding).
    pub side_percent: Option<f64>,
    /// The values measured when the limits were set, for the record.
    pub measured: Option<String>,
}

/// refs/cases.toml: per case, per comparison (`eyelight`, `ng`, `pathtracer`, `pov`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Samples per pixel limn renders with (default: 1 for viewer cases).
    pub spp: Option<u32>,
    #[serde(default)]
    pub eyelight: Option<Limits>,
    #[serde(default)]
    pub ng: Option<Limits>,
    #[serde(default)]
    pub pathtracer: Option<Limits>,
    #[serde(default)]
    pub pov: Option<Limits>,
    #[serde(default)]
    pub pov_full: Option<Limits>,
}

pub const BLOCK: u32 = 8;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn case(name: &str) -> Case {
    let path = root().join("refs/cases.toml");
    let text = std::fs::read_to_string(&path).expect("refs/cases.toml readable");
    let mut all: BTreeMap<String, Case> = toml::from_str(&text).expect("refs/cases.toml parses");
    all.remove(name)
        .unwrap_or_else(|| panic!("refs/cases.toml has no [{name}]"))
}

/// The scene file and limn's world of case `name`.
pub fn world_case(name: &str, drop_environment: bool) -> (SceneFile, World) {
    let path = root().join(format!("scenes/refs/{name}.toml"));
    let file = SceneFile::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let s = build_scene(&file, &BuildOptions::default()).expect("scene builds");
    let lights: Vec<Light> = s
        .lights
        .into_iter()
        .filter(|l| !(drop_environment && matches!(l, Light::Environment(_))))
        .collect();
    let world = World::new(s.camera, s.meshes, s.materials, lights);
    (file, world)
}

/// Which side of the surface the ray through each integer pixel corner (Embree
/// `viewer`'s ray) sees first: Some(true) front, Some(false) back, None nothing.
pub fn sides(world: &World) -> Vec<Option<bool>> {
    let cam = &world.camera;
    let mut out = Vec::with_capacity((cam.width * cam.height) as usize);
    for y in 0..cam.height {
        for x in 0..cam.width {
            let ray = cam.generate_ray(Vec2::new(x as f32, y as f32), Vec2::ZERO);
            out.push(
                world
                    .bvh
                    .intersect(&ray)
                    .map(|hit| SurfaceInteraction::new(&world.meshes, &hit, &ray).front_face),
            );
        }
    }
    out
}

/// Render case `name` with limn at the scene's settings, `spp` samples per pixel.
pub fn render_case(
    name: &str,
    spp: u32,
    drop_environment: bool,
    aovs: Vec<AovDesc>,
) -> RenderOutput {
    let (file, world) = world_case(name, drop_environment);
    let i = &file.desc.integrator;
    let settings = RenderSettings {
        spp,
        seed: file.desc.film.seed,
        sampler: SamplerKind::Sobol,
        integrator: IntegratorSettings {
            kind: i.kind,
            max_depth: i.max_depth,
            rr_depth: i.rr_depth,
            eyelight_normal: i.eyelight_normal,
        },
        pixel_corner: i.pixel_corner,
        aovs,
        progress: false,
    };
    render(&world, &settings)
}

/// Embree's 8-bit output: clamp to [0, 1], truncate to ⌊255·v⌋/255.
pub fn truncate_8bit(img: &RgbImage) -> RgbImage {
    let mut out = img.clone();
    for p in &mut out.pixels {
        *p = p.map(|v| (v.clamp(0.0, 1.0) * 255.0).floor() / 255.0);
    }
    out
}

pub fn read_ref(rel: &str) -> RgbImage {
    let path = root().join("refs").join(rel);
    read_image(&path, None, true).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Largest difference between BLOCK×BLOCK block means (edge blocks included).
pub fn block_error(a: &RgbImage, b: &RgbImage) -> f64 {
    let (w, h) = (a.width, a.height);
    let mut worst = 0.0f64;
    for by in (0..h).step_by(BLOCK as usize) {
        for bx in (0..w).step_by(BLOCK as usize) {
            let mut sum = [0.0f64; 3];
            let mut n = 0.0;
            for y in by..(by + BLOCK).min(h) {
                for x in bx..(bx + BLOCK).min(w) {
                    let (p, q) = (a.get(x, y), b.get(x, y));
                    for c in 0..3 {
                        sum[c] += p[c] as f64 - q[c] as f64;
                    }
                    n += 1.0;
                }
            }
            for s in sum {
                worst = worst.max((s / n).abs());
            }
        }
    }
    worst
}

pub fn mean_error(a: &RgbImage, b: &RgbImage) -> f64 {
    let n = a.pixels.len() as f64;
    (0..3)
        .map(|c| {
            let d: f64 = a
                .pixels
                .iter()
                .zip(&b.pixels)
                .map(|(p, q)| p[c] as f64 - q[c] as f64)
                .sum();
            (d / n).abs()
        })
        .fold(0.0, f64::max)
}

/// Diff `test` against `reference` and check `limits`; on failure write limn's image and
/// an absolute-error map (×4) under the test target folder and name them.
pub fn check(case: &str, what: &str, reference: &RgbImage, test: &RgbImage, limits: &Limits) {
    assert_eq!(
        (reference.width, reference.height),
        (test.width, test.height),
        "{case} {what}: size differs from the reference"
    );
    let pixel = limits.pixel.unwrap_or(0.05);
    let m = diff::compute(reference, test, pixel);
    let block = block_error(reference, test);
    let mean = mean_error(reference, test);
    let measured = format!(
        "mae {:.5}, {:.3} % of pixels over {pixel}, block {:.5}, mean {:.5}",
        m.mae, m.over_threshold_percent, block, mean
    );
    eprintln!("{case} {what}: {measured}");
    let mut failures = Vec::new();
    let mut over = |name: &str, value: f64, limit: Option<f64>| {
        if let Some(l) = limit {
            if value.is_nan() || value > l {
                failures.push(format!("{name} {value:.5} > {l}"));
            }
        }
    };
    over("mae", m.mae, limits.mae);
    over(
        "pixels over",
        m.over_threshold_percent,
        limits.pixel_percent,
    );
    over("block", block, limits.block);
    over("mean", mean, limits.mean);
    if failures.is_empty() {
        return;
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("refs");
    std::fs::create_dir_all(&dir).expect("create the output folder");
    let limn_path = dir.join(format!("{case}.{what}.limn.pfm"));
    let err_path = dir.join(format!("{case}.{what}.abs_error.png"));
    write_pfm(&limn_path, test).expect("write limn's render");
    let mut err = test.clone();
    for (e, (p, q)) in err
        .pixels
        .iter_mut()
        .zip(reference.pixels.iter().zip(&test.pixels))
    {
        *e = std::array::from_fn(|c| ((p[c] - q[c]).abs() * 4.0).min(1.0));
    }
    write_png(&err_path, &err, &PngOptions::default()).expect("write the error map");
    panic!(
        "{case} {what}: {} ({measured}); limn's render: {}, |error|×4: {}",
        failures.join(", "),
        limn_path.display(),
        err_path.display()
    );
}

/// Embree `viewer` eyelight and Ng references of a case.
pub fn viewer_case(name: &str) {
    let c = case(name);
    let out = render_case(name, c.spp.unwrap_or(1), false, vec![AovDesc::Normal]);
    if let Some(limits) = &c.eyelight {
        let r = read_ref(&format!("embree/{name}.eyelight.ppm"));
        let mut reference = r.clone();
        for p in &mut reference.pixels {
            let v = p[0] + p[1];
            *p = [v; 3];
        }
        check(
            name,
            "eyelight",
            &reference,
            &truncate_8bit(&out.beauty),
            limits,
        );
        let (_, world) = world_case(name, false);
        let (mut both, mut disagree) = (0usize, 0usize);
        for (side, p) in sides(&world).iter().zip(&r.pixels) {
            // A grazing hit truncates to black in both channels: no side to compare.
            let embree = match (p[0] > 0.0, p[1] > 0.0) {
                (false, true) => Some(true),
                (true, false) => Some(false),
                _ => None,
            };
            if let (Some(limn), Some(embree)) = (side, embree) {
                both += 1;
                disagree += usize::from(*limn != embree);
            }
        }
        let percent = 100.0 * disagree as f64 / both.max(1) as f64;
        eprintln!("{name} sides: {percent:.3} % of {both} pixels disagree");
        assert!(both > 0, "{name}: no pixel where both hit a surface");
        if let Some(l) = limits.side_percent {
            assert!(
                percent <= l,
                "{name}: {percent:.3} % of pixels see the other side than Embree (limit {l} %)"
            );
        }
    }
    if let Some(limits) = &c.ng {
        let reference = read_ref(&format!("embree/{name}.Ng.ppm"));
        let normal = out
            .aovs
            .iter()
            .find(|a| a.name == "normal")
            .expect("normal AOV")
            .to_rgb(out.beauty.width, out.beauty.height)
            .expect("normal AOV is RGB");
        let mut ng = normal.clone();
        for p in &mut ng.pixels {
            *p = if *p == [0.0; 3] {
                [0.0, 0.0, 1.0]
            } else {
                p.map(f32::abs)
            };
        }
        check(name, "ng", &reference, &truncate_8bit(&ng), limits);
    }
}

/// Embree `pathtracer` reference of a case.
pub fn pathtracer_case(name: &str) {
    let c = case(name);
    let limits = c.pathtracer.as_ref().expect("pathtracer limits");
    let out = render_case(name, c.spp.unwrap_or(64), false, Vec::new());
    let reference = read_ref(&format!("embree/{name}.pathtracer.ppm"));
    check(
        name,
        "pathtracer",
        &reference,
        &truncate_8bit(&out.beauty),
        limits,
    );
}

/// POV-Ray references of a case (16-bit linear PNGs): the direct pass against limn
/// without its environment light (`pov`), and direct + environment (radiosity) passes
/// against limn's full render (`pov_full`).
pub fn pov_case(name: &str) {
    let c = case(name);
    let limits = c.pov.as_ref().expect("pov limits");
    let spp = c.spp.unwrap_or(64);
    let direct = read_ref(&format!("pov/{name}.png"));
    let out = render_case(name, spp, true, Vec::new());
    check(name, "pov", &direct, &out.beauty, limits);
    if let Some(limits) = &c.pov_full {
        let env = read_ref(&format!("pov/{name}.env.png"));
        let mut full = direct.clone();
        for (p, q) in full.pixels.iter_mut().zip(&env.pixels) {
            *p = std::array::from_fn(|i| p[i] + q[i]);
        }
        let out = render_case(name, spp, false, Vec::new());
        check(name, "pov_full", &full, &out.beauty, limits);
    }
}
