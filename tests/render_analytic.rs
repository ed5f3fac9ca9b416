//! Renders whose answer is known in closed form. Each would fail if light transport,
//! light units, the BSDF's 1/π, MIS weights or Russian roulette were wrong.

use limn::render::sampler::SamplerKind;
use limn::render::{render, IntegratorSettings, RenderOutput, RenderSettings, World};
use limn::scene::format::{AovDesc, EyelightNormal, IntegratorKind};
use limn::scene::{build_scene, BuildOptions, SceneFile};

fn world_from(toml: &str) -> World {
    let file = SceneFile::parse(toml, "test.toml", ".".into()).expect("scene parses");
    let s = build_scene(&file, &BuildOptions::default()).expect("scene builds");
    World::new(s.camera, s.meshes, s.materials, s.lights)
}

fn settings(kind: IntegratorKind, spp: u32, max_depth: u32, rr_depth: u32) -> RenderSettings {
    RenderSettings {
        spp,
        seed: 7,
        sampler: SamplerKind::Sobol,
        integrator: IntegratorSettings {
            kind,
            max_depth,
            rr_depth,
            eyelight_normal: EyelightNormal::Shading,
        },
        pixel_corner: false,
        aovs: vec![AovDesc::Albedo, AovDesc::Variance],
        progress: false,
    }
}

/// Mean over pixels selected by `keep` and the standard error of that mean (from the
/// per-pixel variance AOV), channel 0.
fn mean_and_stderr(out: &RenderOutput, keep: impl Fn(usize) -> bool) -> (f64, f64, usize) {
    let var = out.aovs.iter().find(|a| a.name == "variance").unwrap();
    let (mut sum, mut var_sum, mut n) = (0.0f64, 0.0f64, 0usize);
    for (i, p) in out.beauty.pixels.iter().enumerate() {
        if keep(i) {
            sum += p[0] as f64;
            var_sum += var.data[3 * i] as f64;
            n += 1;
        }
    }
    assert!(n > 0, "no pixels selected");
    (sum / n as f64, (var_sum).sqrt() / n as f64, n)
}

const CUBE: &str = r#"
positions = [[-0.5,-0.5,-0.5],[0.5,-0.5,-0.5],[0.5,0.5,-0.5],[-0.5,0.5,-0.5],[-0.5,-0.5,0.5],[0.5,-0.5,0.5],[0.5,0.5,0.5],[-0.5,0.5,0.5]]
faces = [[0,3,2,1],[4,5,6,7],[0,1,5,4],[2,3,7,6],[1,2,6,5],[0,4,7,3]]
"#;

#[test]
fn convex_lambert_object_in_uniform_environment_renders_albedo_times_radiance() {
    let (rho, l) = (0.6, 0.75);
    let scene = format!(
        r#"
[camera]
position = [1.6, 1.3, 2.4]
look_at = [0, 0, 0]
fov = 35
[film]
width = 32
height = 32
[materials.grey]
color = {rho}
[[lights]]
type = "environment"
radiance = {l}
[[objects]]
type = "mesh"
material = "grey"
{CUBE}
"#
    );
    let world = world_from(&scene);
    let out = render(&world, &settings(IntegratorKind::Path, 64, 8, 100));
    let albedo = &out.aovs.iter().find(|a| a.name == "albedo").unwrap().data;
    // Pixels entirely on the object: every sample saw albedo rho.
    let on_object = |i: usize| (albedo[3 * i] - rho as f32).abs() < 1e-6;
    let (mean, stderr, n) = mean_and_stderr(&out, on_object);
    let expected = rho * l;
    assert!(n > 100, "too few object pixels: {n}");
    assert!(
        (mean - expected).abs() < 5.0 * stderr + 1e-4,
        "object radiance {mean} vs ρL = {expected} (stderr {stderr})"
    );
    // Background pixels see the environment exactly.
    for (i, p) in out.beauty.pixels.iter().enumerate() {
        if albedo[3 * i] == 0.0 {
            assert!(
                (p[0] - l as f32).abs() < 1e-6,
                "background pixel {i} = {p:?}"
            );
        }
    }
}

#[test]
fn plane_under_directional_light_renders_albedo_irradiance_cos_over_pi() {
    for &theta_deg in &[0.0f32, 30.0, 60.0, 80.0] {
        let (rho, e) = (0.5f32, 3.0f32);
        let t = theta_deg.to_radians();
        let scene = format!(
            r#"
[camera]
position = [0, 3, 0.001]
look_at = [0, 0, 0]
up = [0, 0, -1]
fov = 20
[film]
width = 16
height = 16
[integrator]
type = "direct"
[materials.m]
color = {rho}
[[lights]]
type = "directional"
direction = [{dx}, {dy}, 0]
irradiance = {e}
[[objects]]
type = "mesh"
material = "m"
positions = [[-5,0,-5],[5,0,-5],[5,0,5],[-5,0,5]]
faces = [[0,3,2,1]]
"#,
            dx = t.sin(),
            dy = -t.cos()
        );
        let world = world_from(&scene);
        let out = render(&world, &settings(IntegratorKind::Direct, 4, 1, 100));
        let expected = rho * e * t.cos() / std::f32::consts::PI;
        for p in &out.beauty.pixels {
            for c in p {
                assert!(
                    (c - expected).abs() <= 1e-5 * expected.max(1.0),
                    "θ = {theta_deg}°: pixel {c} vs ρE cosθ/π = {expected}"
                );
            }
        }
    }
}

/// Inside a closed box whose walls all emit Le and reflect with albedo ρ, every path
/// vertex sees Le: radiance is Le · Σ_{k=0}^{D} ρ^k for paths of at most D bounces.
fn closed_furnace(rho: f64, max_depth: u32, rr_depth: u32) {
    let le = 1.0f64;
    let scene = format!(
        r#"
[camera]
position = [0.1, -0.05, 0.2]
look_at = [1, 0.3, -0.7]
fov = 90
[film]
width = 24
height = 24
[materials.wall]
color = {rho}
emission = {le}
[[objects]]
type = "mesh"
material = "wall"
positions = [[-1,-1,-1],[1,-1,-1],[1,1,-1],[-1,1,-1],[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]]
faces = [[1,2,3,0],[7,6,5,4],[4,5,1,0],[6,7,3,2],[5,6,2,1],[3,7,4,0]]
"#
    );
    let world = world_from(&scene);
    let out = render(
        &world,
        &settings(IntegratorKind::Path, 32, max_depth, rr_depth),
    );
    let (mean, stderr, _) = mean_and_stderr(&out, |_| true);
    let expected: f64 = (0..=max_depth).map(|k| le * rho.powi(k as i32)).sum();
    assert!(
        (mean - expected).abs() < 5.0 * stderr + 1e-4,
        "furnace ρ={rho} D={max_depth} rr={rr_depth}: {mean} vs {expected} (stderr {stderr})"
    );
}

#[test]
fn closed_furnace_renders_geometric_series_of_emission() {
    closed_furnace(0.5, 6, 100);
}

#[test]
fn closed_furnace_is_unbiased_with_russian_roulette() {
    closed_furnace(0.8, 12, 2);
}

#[test]
fn eyelight_is_noise_free_and_matches_cosine() {
    // Looking straight down at a plane: |cos| = 1 at the centre pixel's ray.
    let scene = r#"
[camera]
position = [0, 2, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
fov = 30
[film]
width = 9
height = 9
[[objects]]
type = "mesh"
positions = [[-5,0,-5],[5,0,-5],[5,0,5],[-5,0,5]]
faces = [[0,3,2,1]]
"#;
    let world = world_from(scene);
    let mut s = settings(IntegratorKind::Eyelight, 1, 1, 1);
    s.pixel_corner = true;
    let out = render(&world, &s);
    for y in 0..9u32 {
        for x in 0..9u32 {
            let cam = &world.camera;
            let d = cam
                .generate_ray(glam::Vec2::new(x as f32, y as f32), glam::Vec2::ZERO)
                .dir;
            let expected = d.y.abs();
            let got = out.beauty.pixels[(y * 9 + x) as usize][1];
            assert!(
                (got - expected).abs() < 1e-6,
                "({x},{y}): {got} vs {expected}"
            );
        }
    }
}
