//! The same scene and seed give a bit-identical image for any thread count and rerun.

use limn::render::sampler::SamplerKind;
use limn::render::{render, IntegratorSettings, RenderSettings, World};
use limn::scene::format::{AovDesc, EyelightNormal, IntegratorKind};
use limn::scene::{build_scene, BuildOptions, SceneFile};

const SCENE: &str = r#"
[camera]
position = [1.5, 1.2, 2.5]
look_at = [0, 0.3, 0]
[film]
width = 37
height = 23
[materials.red]
color = [0.8, 0.2, 0.1]
[materials.lamp]
color = 0.1
emission = 4
[[lights]]
type = "directional"
direction = [-0.3, -1, -0.2]
irradiance = 2
[[lights]]
type = "point"
position = [1, 2, 1]
intensity = 3
[[lights]]
type = "environment"
radiance = 0.3
[[objects]]
type = "mesh"
positions = [[-3,0,-3],[3,0,-3],[3,0,3],[-3,0,3]]
faces = [[0,3,2,1]]
[[objects]]
type = "mesh"
material = "red"
positions = [[-0.5,0,-0.5],[0.5,0,-0.5],[0.5,1,-0.5],[-0.5,1,-0.5],[-0.5,0,0.5],[0.5,0,0.5],[0.5,1,0.5],[-0.5,1,0.5]]
faces = [[0,3,2,1],[4,5,6,7],[0,1,5,4],[2,3,7,6],[1,2,6,5],[0,4,7,3]]
[[objects]]
type = "mesh"
material = "lamp"
positions = [[-0.3,2,-0.3],[0.3,2,-0.3],[0.3,2,0.3],[-0.3,2,0.3]]
faces = [[0,1,2,3]]
"#;

fn render_bits(threads: usize, sampler: SamplerKind) -> Vec<u32> {
    let file = SceneFile::parse(SCENE, "det.toml", ".".into()).unwrap();
    let s = build_scene(&file, &BuildOptions::default()).unwrap();
    let world = World::new(s.camera, s.meshes, s.materials, s.lights);
    let settings = RenderSettings {
        spp: 8,
        seed: 42,
        sampler,
        integrator: IntegratorSettings {
            kind: IntegratorKind::Path,
            max_depth: 5,
            rr_depth: 2,
            eyelight_normal: EyelightNormal::Shading,
        },
        pixel_corner: false,
        aovs: vec![
            AovDesc::Albedo,
            AovDesc::Normal,
            AovDesc::Depth,
            AovDesc::Variance,
        ],
        progress: false,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let out = pool.install(|| render(&world, &settings));
    let mut bits: Vec<u32> = out
        .beauty
        .pixels
        .iter()
        .flatten()
        .map(|v| v.to_bits())
        .collect();
    for aov in &out.aovs {
        bits.extend(aov.data.iter().map(|v| v.to_bits()));
    }
    bits
}

#[test]
fn image_is_bit_identical_for_one_two_and_three_threads_and_reruns() {
    for sampler in [SamplerKind::Sobol, SamplerKind::Independent] {
        let one = render_bits(1, sampler);
        assert_eq!(one, render_bits(2, sampler), "1 vs 2 threads ({sampler:?})");
        assert_eq!(one, render_bits(3, sampler), "1 vs 3 threads ({sampler:?})");
        assert_eq!(one, render_bits(2, sampler), "rerun ({sampler:?})");
    }
}

#[test]
fn different_seeds_give_different_noise() {
    // Guards against a sampler that ignores the seed (which would make the test above
    // pass trivially for a constant image).
    let file = SceneFile::parse(SCENE, "det.toml", ".".into()).unwrap();
    let s = build_scene(&file, &BuildOptions::default()).unwrap();
    let world = World::new(s.camera, s.meshes, s.materials, s.lights);
    let mut settings = RenderSettings {
        spp: 2,
        seed: 1,
        sampler: SamplerKind::Sobol,
        integrator: IntegratorSettings {
            kind: IntegratorKind::Path,
            max_depth: 3,
            rr_depth: 10,
            eyelight_normal: EyelightNormal::Shading,
        },
        pixel_corner: false,
        aovs: vec![],
        progress: false,
    };
    let a = render(&world, &settings).beauty.pixels;
    settings.seed = 2;
    let b = render(&world, &settings).beauty.pixels;
    assert_ne!(a, b);
}
