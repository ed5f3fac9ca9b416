//! Rendering: sampler, integrators, film, and the parallel driver.
//!
//! Determinism: every random number comes from (seed, pixel, sample index, dimension),
//! each pixel sums its own samples in order, and tiles are assembled in raster order, so
//! threads and tile scheduling change speed, never pixels.

pub mod film;
pub mod integrator;
pub mod interaction;
pub mod sampler;
pub mod sampling;
pub mod world;

use std::time::{Duration, Instant};

use glam::Vec2;
use rayon::prelude::*;

use crate::image::{Aov, RgbImage};
use crate::scene::format::AovDesc;
use film::PixelStats;
use integrator::FirstHit;
pub use integrator::IntegratorSettings;
use sampler::{PixelSampler, SamplerKind};
pub use world::World;

/// Side of the square tiles work is split into.
const TILE: u32 = 16;

/// How to render.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub spp: u32,
    pub seed: u64,
    pub sampler: SamplerKind,
    pub integrator: IntegratorSettings,
    /// Shoot camera rays through integer pixel corners (Embree `viewer` convention).
    pub pixel_corner: bool,
    pub aovs: Vec<AovDesc>,
    /// Show a progress bar on stderr (only drawn when stderr is a terminal).
    pub progress: bool,
}

impl RenderSettings {
    /// The settings a scene file asks for (command-line overrides are applied on top).
    pub fn from_scene(desc: &crate::scene::SceneDesc) -> RenderSettings {
        use crate::scene::format::SamplerDesc;
        RenderSettings {
            spp: desc.film.spp,
            seed: desc.film.seed,
            sampler: match desc.film.sampler {
                SamplerDesc::Sobol => SamplerKind::Sobol,
                SamplerDesc::Independent => SamplerKind::Independent,
            },
            integrator: IntegratorSettings {
                kind: desc.integrator.kind,
                max_depth: desc.integrator.max_depth,
                rr_depth: desc.integrator.rr_depth,
                eyelight_normal: desc.integrator.eyelight_normal,
            },
            pixel_corner: desc.integrator.pixel_corner,
            aovs: desc.film.aovs.clone(),
            progress: true,
        }
    }
}

/// A finished render.
pub struct RenderOutput {
    pub beauty: RgbImage,
    pub aovs: Vec<Aov>,
    pub render_time: Duration,
    /// Rays traced: camera, bounce and shadow rays.
    pub rays: u64,
}

impl RenderOutput {
    pub fn mrays_per_second(&self) -> f64 {
        self.rays as f64 / self.render_time.as_secs_f64().max(1e-9) / 1e6
    }
}

/// Render `world` with the current rayon thread pool.
pub fn render(world: &World, settings: &RenderSettings) -> RenderOutput {
    let (width, height) = (world.camera.width, world.camera.height);
    let tiles_x = width.div_ceil(TILE);
    let tiles_y = height.div_ceil(TILE);
    let tile_count = (tiles_x * tiles_y) as u64;

    let bar = if settings.progress && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        let bar = indicatif::ProgressBar::new(tile_count);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {pos}/{len} tiles, {elapsed} elapsed, ETA {eta}",
            )
            .expect("valid progress template")
            .progress_chars("=> "),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };

    let start = Instant::now();
    let tiles: Vec<(Vec<PixelStats>, u64)> = (0..tiles_x * tiles_y)
        .into_par_iter()
        .map(|tile| {
            let (tx, ty) = (tile % tiles_x, tile / tiles_x);
            let x0 = tx * TILE;
            let y0 = ty * TILE;
            let x1 = (x0 + TILE).min(width);
            let y1 = (y0 + TILE).min(height);
            let mut stats = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
            let mut rays = 0u64;
            for y in y0..y1 {
                for x in x0..x1 {
                    stats.push(render_pixel(world, settings, x, y, &mut rays));
                }
            }
            bar.inc(1);
            (stats, rays)
        })
        .collect();
    let render_time = start.elapsed();
    bar.finish_and_clear();

    // Assemble tiles into raster order.
    let mut pixels = vec![PixelStats::default(); (width * height) as usize];
    let mut rays = 0;
    for (tile, (stats, tile_rays)) in tiles.into_iter().enumerate() {
        let tile = tile as u32;
        let (x0, y0) = ((tile % tiles_x) * TILE, (tile / tiles_x) * TILE);
        let tw = (x0 + TILE).min(width) - x0;
        for (i, s) in stats.into_iter().enumerate() {
            let (x, y) = (x0 + i as u32 % tw, y0 + i as u32 / tw);
            pixels[(y * width + x) as usize] = s;
        }
        rays += tile_rays;
    }
    let (beauty, aovs) = film::develop(width, height, &pixels, &settings.aovs);
    RenderOutput {
        beauty,
        aovs,
        render_time,
        rays,
    }
}

fn render_pixel(
    world: &World,
    settings: &RenderSettings,
    x: u32,
    y: u32,
    rays: &mut u64,
) -> PixelStats {
    let mut stats = PixelStats::default();
    for s in 0..settings.spp {
        let mut sampler = PixelSampler::new(settings.sampler, settings.seed, (x, y), s);
        let film = if settings.pixel_corner {
            Vec2::new(x as f32, y as f32)
        } else {
            Vec2::new(x as f32, y as f32) + sampler.get_pixel_2d()
        };
        let lens = sampler.get_2d();
        let ray = world.camera.generate_ray(film, lens);
        let mut first = FirstHit::default();
        let l = integrator::radiance(
            world,
            &settings.integrator,
            ray,
            &mut sampler,
            &mut first,
            rays,
        );
        stats.add(l, &first);
    }
    stats
}
