//! The exporters behind refs/: Embree 3 tutorial XML and command lines, POV-Ray 3.7 SDL.
//! (That the exported scenes render like limn is tests/refs_embree.rs and refs_pov.rs.)

use std::process::Command;

use limn::export::embree::subdiv_mode;
use limn::export::pov::horizontal_fov;
use limn::export::{embree_export, pov_export, ExportOptions};
use limn::scene::SceneFile;
use limn::subdiv::BoundaryMode;

fn scene(toml: &str) -> SceneFile {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/refs");
    SceneFile::parse(toml, "test.toml", dir).expect("scene parses")
}

const SHARP_CUBE: &str = r#"
[camera]
position = [3, 2, 4]
fov = 30
[film]
width = 64
height = 32
spp = 16
[integrator]
type = "path"
max_depth = 5
[materials.red]
color = [0.7, 0.2, 0.1]
[[lights]]
type = "directional"
direction = [0, -2, 0]
irradiance = [1, 2, 3]
[[lights]]
type = "environment"
radiance = 0.5
[[objects]]
type = "subdiv"
material = "red"
file = "../cages/cube_crease_sharp.obj"
"#;

/// The lines between `<tag ...>` and `</tag>` of the first such element.
fn element<'a>(xml: &'a str, tag: &str) -> Vec<&'a str> {
    let start = xml
        .find(&format!("<{tag}"))
        .unwrap_or_else(|| panic!("no <{tag}>"));
    let body = &xml[start..];
    let open_end = body.find('>').unwrap() + 1;
    let close = body.find(&format!("</{tag}>")).unwrap();
    body[open_end..close]
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn boundary_modes_map_to_embree_subdiv_modes_by_meaning() {
    assert_eq!(subdiv_mode(BoundaryMode::None), "no_boundary");
    assert_eq!(subdiv_mode(BoundaryMode::EdgeOnly), "smooth");
    assert_eq!(subdiv_mode(BoundaryMode::EdgeAndCorner), "pin_corners");
}

#[test]
fn catmull_clark_cage_becomes_a_subdivision_mesh_with_infinite_creases_and_material() {
    let e = embree_export(&scene(SHARP_CUBE), &ExportOptions::default()).unwrap();
    assert!(
        e.xml.starts_with("<?xml"),
        "Embree rejects XML without its header"
    );
    assert_eq!(element(&e.xml, "positions").len(), 8);
    assert_eq!(element(&e.xml, "position_indices").len(), 6);
    assert!(e.xml.contains("subdiv_mode=\"pin_corners\""));
    assert_eq!(element(&e.xml, "faces"), vec!["4 4 4 4 4 4"]);
    // The top loop 4-5-6-7-4: four edges, each infinitely sharp, written +inf.
    let creases = element(&e.xml, "edge_creases");
    assert_eq!(creases.len(), 4);
    for pair in &creases {
        let v: Vec<u32> = pair.split(' ').map(|s| s.parse().unwrap()).collect();
        assert!(v.iter().all(|&i| (4..8).contains(&i)), "{pair}");
    }
    assert_eq!(element(&e.xml, "edge_crease_weights"), vec!["+inf"; 4]);
    assert!(e.xml.contains("<float3 name=\"Kd\">0.7 0.2 0.1</float3>"));
    assert!(!e.xml.contains("<TriangleMesh>"));
}

#[test]
fn prerefined_cage_keeps_child_crease_sharpness() {
    let opts = ExportOptions { prerefine: 1 };
    let e = embree_export(&scene(SHARP_CUBE), &opts).unwrap();
    // One Catmull-Clark step: 6 quads → 24, 8 + 6 + 12 = 26 vertices.
    assert_eq!(element(&e.xml, "position_indices").len(), 24);
    assert_eq!(element(&e.xml, "positions").len(), 26);
    // Each of the 4 sharp edges splits into 2 sharp children.
    assert_eq!(element(&e.xml, "edge_crease_weights"), vec!["+inf"; 8]);
}

#[test]
fn semi_sharp_weights_decay_under_prerefinement() {
    let toml = SHARP_CUBE.replace("cube_crease_sharp.obj", "cube_corner.obj");
    let e0 = embree_export(&scene(&toml), &ExportOptions::default()).unwrap();
    let mut w0 = element(&e0.xml, "vertex_crease_weights");
    w0.sort();
    assert_eq!(w0, vec!["+inf", "1.5"]);
    let e1 = embree_export(&scene(&toml), &ExportOptions { prerefine: 1 }).unwrap();
    let mut w1 = element(&e1.xml, "vertex_crease_weights");
    w1.sort();
    assert_eq!(w1, vec!["+inf", "0.5"]);
}

#[test]
fn no_boundary_cages_go_out_unrefined_without_boundary_holes() {
    let toml = SHARP_CUBE
        .replace("cube_crease_sharp.obj", "grid_wavy.obj")
        .replace(
            "material = \"red\"",
            "material = \"red\"\nboundary = \"none\"",
        );
    let e = embree_export(&scene(&toml), &ExportOptions { prerefine: 2 }).unwrap();
    assert!(e.xml.contains("subdiv_mode=\"no_boundary\""));
    assert_eq!(element(&e.xml, "position_indices").len(), 16);
    assert!(
        !e.xml.contains("<holes>"),
        "no_boundary drops those faces itself"
    );
}

#[test]
fn other_schemes_export_limns_tessellation_as_triangles_with_normals() {
    let toml = SHARP_CUBE
        .replace("cube_crease_sharp.obj", "icosahedron.obj")
        .replace("material = \"red\"", "material = \"red\"\nscheme = \"loop\"\ntessellation = { mode = \"uniform\", level = 1 }");
    let e = embree_export(&scene(&toml), &ExportOptions::default()).unwrap();
    assert_eq!(element(&e.xml, "triangles").len(), 80);
    assert_eq!(element(&e.xml, "positions").len(), 42);
    assert_eq!(element(&e.xml, "normals").len(), 42);
    for n in element(&e.xml, "normals") {
        let v: Vec<f32> = n.split(' ').map(|s| s.parse().unwrap()).collect();
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5, "normal {n} has length {len}");
    }
}

#[test]
fn command_lines_carry_camera_size_spp_path_length_and_lights() {
    let e = embree_export(&scene(SHARP_CUBE), &ExportOptions::default()).unwrap();
    let pt = e.pathtracer_command("a.xml", "a.ppm").join(" ");
    assert_eq!(
        pt,
        "pathtracer -i a.xml --vp 3.0 2.0 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 30.0 --size 64 32 \
         --spp 16 --max-path-length 5 --directionallight 0 -1.0 0 1.0 2.0 3.0 \
         --ambientlight 0.5 0.5 0.5 -o a.ppm"
    );
    let v = e.viewer_command("a.xml", "eyelight", "e.ppm").join(" ");
    assert!(v.starts_with("viewer -i a.xml --vp 3.0 2.0 4.0"));
    assert!(v.ends_with("--shader eyelight -o e.ppm"));
    let direct = SHARP_CUBE.replace("type = \"path\"", "type = \"direct\"");
    let e = embree_export(&scene(&direct), &ExportOptions::default()).unwrap();
    assert_eq!(e.max_path_length, 1);
}

#[test]
fn pov_camera_is_right_handed_with_horizontal_angle_and_lights_lose_pi() {
    assert!((horizontal_fov(36.0, 1.0) - 36.0).abs() < 1e-4);
    let h = horizontal_fov(30.0, 2.0);
    let expected = 2.0 * ((15.0f32).to_radians().tan() * 2.0).atan().to_degrees();
    assert!((h - expected).abs() < 1e-4);
    let p = pov_export(&scene(SHARP_CUBE)).unwrap();
    assert!(p.sdl.contains("right -x*2.0"));
    assert!(p.sdl.contains(&format!("angle {h:?}")));
    assert!(p.sdl.contains("assumed_gamma 1.0"));
    assert!(p
        .sdl
        .contains("finish { ambient 0 emission 0 diffuse 1 brilliance 1 specular 0 phong 0 }"));
    let pi = std::f32::consts::PI;
    let colour = format!(
        "color rgb <{:?}, {:?}, {:?}> parallel",
        1.0 / pi,
        2.0 / pi,
        3.0 / pi
    );
    assert!(p.sdl.contains(&colour), "light colour E/π: {colour}");
    assert!(p.sdl.contains("mesh2 {") && p.sdl.contains("normal_vectors"));
    // The environment goes to a radiosity pass without lights.
    let env = p.environment_sdl.expect("environment pass");
    assert!(env.contains("background { rgb <0.5, 0.5, 0.5> }"));
    assert!(env.contains("radiosity"));
    assert!(!env.contains("light_source"));
}

#[test]
fn unexportable_scenes_are_errors_naming_the_key() {
    let emissive = SHARP_CUBE.replace("color = [0.7, 0.2, 0.1]", "color = 0.5\nemission = 2");
    let err = embree_export(&scene(&emissive), &ExportOptions::default()).unwrap_err();
    assert!(err.to_string().contains("emission"), "{err}");
    let point = SHARP_CUBE.replace(
        "type = \"directional\"\ndirection = [0, -2, 0]\nirradiance = [1, 2, 3]",
        "type = \"point\"\nposition = [0, 3, 0]\nintensity = 1",
    );
    assert!(embree_export(&scene(&point), &ExportOptions::default()).is_ok());
    let err = pov_export(&scene(&point)).unwrap_err();
    assert!(err.to_string().contains("point lights"), "{err}");
}

#[test]
fn cli_writes_xml_and_command_file_atomically_beside_it() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("refs_export_cli");
    std::fs::create_dir_all(&dir).unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = dir.join("cube.xml");
    let status = Command::new(env!("CARGO_BIN_EXE_limn"))
        .args(["export"])
        .arg(root.join("scenes/refs/ev_cube_sharp.toml"))
        .args(["--to", "embree", "--prerefine", "2", "-o"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let xml = std::fs::read_to_string(&out).unwrap();
    assert_eq!(element(&xml, "position_indices").len(), 96);
    let cmd = std::fs::read_to_string(dir.join("cube.cmd")).unwrap();
    assert!(cmd.contains("viewer -i cube.xml "));
    assert!(cmd.contains("--shader Ng -o cube.Ng.ppm"));
    assert!(cmd.contains("pathtracer -i cube.xml "));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left behind");

    let pov = dir.join("scene.pov");
    let status = Command::new(env!("CARGO_BIN_EXE_limn"))
        .args(["export"])
        .arg(root.join("scenes/refs/pt_direct_loop.toml"))
        .args(["--to", "pov", "-o"])
        .arg(&pov)
        .status()
        .unwrap();
    assert!(status.success());
    assert!(std::fs::read_to_string(&pov).unwrap().contains("mesh2"));
    assert!(dir.join("scene.env.pov").exists());

    let bad = Command::new(env!("CARGO_BIN_EXE_limn"))
        .args(["export"])
        .arg(root.join("scenes/refs/no_such_scene.toml"))
        .args(["--to", "pov", "-o"])
        .arg(dir.join("x.pov"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn mirrored_cages_keep_outward_winding() {
    let plain = embree_export(&scene(SHARP_CUBE), &ExportOptions::default()).unwrap();
    let mirrored_toml = SHARP_CUBE.replace(
        "file = \"../cages/cube_crease_sharp.obj\"",
        "file = \"../cages/cube_crease_sharp.obj\"\ntransform = { scale = [-1, 1, 1] }",
    );
    let mirrored = embree_export(&scene(&mirrored_toml), &ExportOptions::default()).unwrap();
    let faces = |xml: &str| -> Vec<Vec<u32>> {
        element(xml, "position_indices")
            .iter()
            .map(|l| l.split(' ').map(|s| s.parse().unwrap()).collect())
            .collect()
    };
    for (a, b) in faces(&plain.xml).iter().zip(faces(&mirrored.xml)) {
        let mut reversed = a.clone();
        reversed.reverse();
        assert_eq!(b, reversed, "a mirrored cage's faces are reversed");
    }
    let x = |xml: &str| -> Vec<f32> {
        element(xml, "positions")
            .iter()
            .map(|l| l.split(' ').next().unwrap().parse().unwrap())
            .collect()
    };
    for (a, b) in x(&plain.xml).iter().zip(x(&mirrored.xml)) {
        assert_eq!(b, -*a);
    }
}
