//! The `limn tessellate` command line writes the exact tessellation `limn render` would
//! use (bit for bit, against `build_scene`), as binary or ASCII PLY, for the object named
//! by `--object`, in screen space or with `--no-camera`; and `limn render` reports each
//! object's triangles and tessellation time in its summary.

use std::path::Path;

use limn::geometry::TriMesh;
use limn::scene::{build_scene, BuildOptions, SceneFile};

mod cli_support;
mod tess_support;
use cli_support::{limn, tmpdir};

/// Two subdiv objects (a quad cube, and a prism over a pentagon, whose pentagons are
/// split into sub-faces) and a plain mesh.
const SCENE: &str = r#"
[camera]
position = [0.5, -4, 3]
look_at = [0, 0, 0]
[film]
width = 48
height = 36
spp = 1
[[lights]]
type = "environment"
radiance = 0.5
[[objects]]
type = "mesh"
name = "floor"
positions = [[-3,-3,-1.5],[3,-3,-1.5],[3,3,-1.5],[-3,3,-1.5]]
faces = [[0,1,2,3]]
[[objects]]
type = "subdiv"
name = "cube"
scheme = "catmull-clark"
positions = [[-1,-1,-1],[1,-1,-1],[1,1,-1],[-1,1,-1],[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]]
faces = [[0,3,2,1],[4,5,6,7],[0,1,5,4],[2,3,7,6],[1,2,6,5],[0,4,7,3]]
[[objects]]
type = "subdiv"
name = "house"
scheme = "catmull-clark"
positions = [[-1,-1,0],[1,-1,0],[1,1,0],[0,1.8,0],[-1,1,0],[-1,-1,-0.5],[1,-1,-0.5],[1,1,-0.5],[0,1.8,-0.5],[-1,1,-0.5]]
faces = [[0,1,2,3,4],[9,8,7,6,5],[0,5,6,1],[1,6,7,2],[2,7,8,3],[3,8,9,4],[4,9,5,0]]
"#;

struct Ply {
    ascii: bool,
    vertices: Vec<[f32; 6]>,
    params: Vec<(i32, i32, f32, f32)>,
    triangles: Vec<[u32; 3]>,
}

fn read_ply(bytes: &[u8]) -> Ply {
    let end = b"end_header\n";
    let at = bytes.windows(end.len()).position(|w| w == end).unwrap() + end.len();
    let header = std::str::from_utf8(&bytes[..at]).unwrap();
    let count = |element: &str| -> usize {
        header
            .lines()
            .find_map(|l| l.strip_prefix(&format!("element {element} ")))
            .unwrap()
            .parse()
            .unwrap()
    };
    let props: Vec<&str> = header
        .lines()
        .filter_map(|l| l.strip_prefix("property "))
        .collect();
    assert_eq!(props, tess_support::PLY_PROPERTIES);
    let (nv, nf) = (count("vertex"), count("face"));
    let ascii = header.contains("format ascii 1.0");
    let mut ply = Ply {
        ascii,
        vertices: Vec::new(),
        params: Vec::new(),
        triangles: Vec::new(),
    };
    let body = &bytes[at..];
    if ascii {
        let text = std::str::from_utf8(body).unwrap();
        let mut lines = text.lines();
        for _ in 0..nv {
            let w: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
            let f = |i: usize| w[i].parse::<f32>().unwrap();
            ply.vertices.push(std::array::from_fn(f));
            ply.params
                .push((w[6].parse().unwrap(), w[7].parse().unwrap(), f(8), f(9)));
        }
        for _ in 0..nf {
            let w: Vec<u32> = lines
                .next()
                .unwrap()
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(w[0], 3);
            ply.triangles.push([w[1], w[2], w[3]]);
        }
        assert!(lines.next().is_none(), "trailing data");
    } else {
        let word = |i: usize| <[u8; 4]>::try_from(&body[i..i + 4]).unwrap();
        let mut o = 0;
        for _ in 0..nv {
            ply.vertices
                .push(std::array::from_fn(|k| f32::from_le_bytes(word(o + 4 * k))));
            ply.params.push((
                i32::from_le_bytes(word(o + 24)),
                i32::from_le_bytes(word(o + 28)),
                f32::from_le_bytes(word(o + 32)),
                f32::from_le_bytes(word(o + 36)),
            ));
            o += 40;
        }
        for _ in 0..nf {
            assert_eq!(body[o], 3);
            ply.triangles.push(std::array::from_fn(|k| {
                u32::from_le_bytes(word(o + 1 + 4 * k))
            }));
            o += 13;
        }
        assert_eq!(o, body.len(), "trailing data");
    }
    ply
}

/// The PLY is `mesh`, bit for bit (ASCII: Rust's shortest round-trip float printing).
fn assert_same(what: &str, ply: &Ply, mesh: &TriMesh) {
    assert!(!mesh.triangles.is_empty(), "{what}: empty tessellation");
    assert_eq!(ply.vertices.len(), mesh.positions.len(), "{what}: vertices");
    assert_eq!(ply.triangles, mesh.triangles, "{what}: triangles");
    let normals = mesh.normals.as_ref().unwrap();
    let params = mesh.params.as_ref().unwrap();
    for (i, v) in ply.vertices.iter().enumerate() {
        let want = [mesh.positions[i].to_array(), normals[i].to_array()].concat();
        assert_eq!(
            v.map(f32::to_bits).to_vec(),
            want.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "{what}: vertex {i} (ascii {})",
            ply.ascii
        );
        let s = &params[i];
        let want = (
            s.face as i32,
            s.subface.map_or(-1, |x| x as i32),
            s.uv[0].to_bits(),
            s.uv[1].to_bits(),
        );
        let got = ply.params[i];
        assert_eq!(
            (got.0, got.1, got.2.to_bits(), got.3.to_bits()),
            want,
            "{what}: vertex {i} parameter"
        );
    }
}

/// The tessellation of `object` that `build_scene` (what `limn render` uses) makes.
fn built(scene: &Path, object: &str, object_space: Option<(Option<f32>, Option<f32>)>) -> TriMesh {
    let file = SceneFile::load(scene).unwrap();
    let opts = BuildOptions {
        object_space,
        ..BuildOptions::default()
    };
    let built = build_scene(&file, &opts).unwrap();
    let i = built.objects.iter().position(|o| o.name == object).unwrap();
    assert!(built.objects[i].is_subdiv);
    assert_eq!(built.objects[i].triangles, built.meshes[i].triangle_count());
    built.meshes[i].clone()
}

fn tessellate(args: &[&str]) -> std::process::Output {
    limn().arg("tessellate").args(args).output().unwrap()
}

/// `limn tessellate` that must succeed: its standard error (the summary).
fn tessellate_ok(args: &[&str]) -> String {
    let st = tessellate(args);
    let err = String::from_utf8_lossy(&st.stderr).into_owned();
    assert!(st.status.success(), "{args:?}: {err}");
    err
}

#[test]
fn tessellate_writes_what_render_uses() {
    let dir = tmpdir("tess_cli_exact");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let s = scene.to_str().unwrap();
    for object in ["cube", "house"] {
        let mesh = built(&scene, object, None);
        for ascii in [false, true] {
            let out = dir.join(format!("{object}{ascii}.ply"));
            let o = out.to_str().unwrap();
            let mut args = vec![s, "-o", o, "--object", object];
            if ascii {
                args.push("--ascii");
            }
            tessellate_ok(&args);
            let ply = read_ply(&std::fs::read(&out).unwrap());
            assert_eq!(ply.ascii, ascii);
            assert_same(&format!("{object} ascii {ascii}"), &ply, &mesh);
            let subfaces = ply.params.iter().filter(|p| p.1 >= 0).count();
            if object == "cube" {
                assert_eq!(subfaces, 0, "quads are not split: sub-face −1");
            } else {
                // The two pentagons are split into five sub-faces each.
                let split: std::collections::BTreeSet<(i32, i32)> = ply
                    .params
                    .iter()
                    .filter(|p| p.1 >= 0)
                    .map(|p| (p.0, p.1))
                    .collect();
                assert_eq!(split.len(), 10, "{split:?}");
                assert!(split.iter().all(|&(f, sub)| f <= 1 && sub < 5), "{split:?}");
            }
        }
    }
    // Object space: what build_scene makes without the camera.
    let out = dir.join("nc.ply");
    tessellate_ok(&[
        s,
        "-o",
        out.to_str().unwrap(),
        "--object",
        "cube",
        "--no-camera",
        "--max-edge-length",
        "0.2",
    ]);
    let ply = read_ply(&std::fs::read(&out).unwrap());
    let mesh = built(&scene, "cube", Some((Some(0.2), None)));
    assert_same("cube --no-camera", &ply, &mesh);
    assert_ne!(
        mesh.triangle_count(),
        built(&scene, "cube", None).triangle_count(),
        "the camera and object-space tessellations should differ"
    );
}

/// The PLY says which faces its `face` column names (`comment face_level K`): the cage's
/// own (0) for Catmull-Clark, and for a Doo-Sabin cube with a crease loop of sharpness 2.5
/// the faces of its decayed cage, level 3 (the loop's sharpness is gone after three
/// levels), whose count bounds the face ids: more of them than the cage has.
#[test]
fn tessellate_names_the_level_its_faces_are_on() {
    use limn::subdiv::{Options, Scheme, SubdivSurface};
    let dir = tmpdir("tess_cli_face_level");
    let scene = dir.join("s.toml");
    let doo_sabin = SCENE.replace(
        "name = \"cube\"\nscheme = \"catmull-clark\"",
        "name = \"cube\"\nscheme = \"doo-sabin\"\ncreases = [{ vertices = [4, 5, 6, 7, 4], sharpness = 2.5 }]",
    );
    assert_ne!(doo_sabin, SCENE);
    let level_3_faces = {
        let (cage, tags) = limn::mesh::obj::parse_obj(
            "cube",
            "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n\
             f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n\
             t crease 2/1/0 4 5 2.5\nt crease 2/1/0 5 6 2.5\nt crease 2/1/0 6 7 2.5\nt crease 2/1/0 7 4 2.5\n",
        )
        .unwrap();
        let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
        assert_eq!(s.semi_sharp_levels(), Some(3));
        s.refine(3).0.topo.face_count()
    };
    for (text, level) in [(SCENE.to_string(), 0), (doo_sabin, 3)] {
        std::fs::write(&scene, &text).unwrap();
        let out = dir.join(format!("l{level}.ply"));
        tessellate_ok(&[
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--object",
            "cube",
        ]);
        let bytes = std::fs::read(&out).unwrap();
        let header = String::from_utf8_lossy(&bytes[..200]).to_string();
        assert!(
            header.contains(&format!("\ncomment face_level {level}\n")),
            "{header}"
        );
        let ply = read_ply(&bytes);
        let faces = if level == 0 { 6 } else { level_3_faces };
        let top = ply.params.iter().map(|p| p.0).max().unwrap();
        assert!(top >= 0 && (top as usize) < faces, "face {top} of {faces}");
        if level > 0 {
            assert!(top >= 6, "level-3 faces, not the cage's six: {top}");
        }
    }
}

/// Where adaptive tessellation has no exact evaluation to work from (Doo-Sabin with a
/// sharp chain of two edges ending in darts, docs/tessellation.md "Not done") both
/// summaries say that the uniform limit mesh stood in, and at which level; they say
/// nothing of the kind for an exact surface (Catmull-Clark, or Doo-Sabin over a decayed
/// cage).
#[test]
fn summaries_say_when_the_uniform_limit_mesh_stands_in() {
    let dir = tmpdir("tess_cli_fallback");
    let scene = dir.join("s.toml");
    let with = |tags: &str| {
        SCENE.replace(
            "name = \"cube\"\nscheme = \"catmull-clark\"",
            &format!("name = \"cube\"\nscheme = \"doo-sabin\"\n{tags}"),
        )
    };
    let chain = with("creases = [{ vertices = [4, 5, 6], sharpness = inf }]");
    let decayed = with("creases = [{ vertices = [4, 5, 6, 7, 4], sharpness = 2.5 }]");
    for (text, falls_back) in [(SCENE.to_string(), false), (decayed, false), (chain, true)] {
        std::fs::write(&scene, &text).unwrap();
        let built =
            build_scene(&SceneFile::load(&scene).unwrap(), &BuildOptions::default()).unwrap();
        let cube = built.objects.iter().find(|o| o.name == "cube").unwrap();
        assert_eq!(cube.uniform_fallback.is_some(), falls_back, "{text}");
        let note = "uniform limit mesh, level";
        let out = dir.join("c.ply");
        let err = tessellate_ok(&[
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--object",
            "cube",
        ]);
        assert_eq!(err.contains(note), falls_back, "{err}");
        if let Some(level) = cube.uniform_fallback {
            assert!(err.contains(&format!("{note} {level}:")), "{err}");
        }
        let st = limn()
            .args([
                "render",
                scene.to_str().unwrap(),
                "-o",
                dir.join("c.exr").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&st.stderr);
        assert!(st.status.success(), "{err}");
        let line = err
            .lines()
            .find(|l| l.split_whitespace().take(2).eq(["object", "cube"]))
            .unwrap_or_else(|| panic!("no summary line for the cube: {err}"));
        assert_eq!(line.contains(note), falls_back, "{line}");
    }
}

#[test]
fn tessellate_needs_an_object_when_there_are_several() {
    let dir = tmpdir("tess_cli_errors");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.join("x.ply");
    let s = scene.to_str().unwrap();
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (vec![s, "-o", o], "--object"),
        (
            vec![s, "-o", o, "--no-camera", "--object", "cube"],
            "--max-edge-length",
        ),
    ] {
        let st = tessellate(&args);
        let err = String::from_utf8_lossy(&st.stderr);
        assert_eq!(st.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: output written");
    }
}

#[test]
fn render_summary_reports_triangles_and_tessellation_time_per_object() {
    let dir = tmpdir("tess_cli_render");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.join("o.exr");
    let st = limn()
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(st.status.success(), "{err}");
    let file = SceneFile::load(&scene).unwrap();
    let built = build_scene(&file, &BuildOptions::default()).unwrap();
    let total: usize = built.meshes.iter().map(|m| m.triangle_count()).sum();
    for o in &built.objects {
        let line = err
            .lines()
            .find(|l| l.split_whitespace().take(2).eq(["object", o.name.as_str()]))
            .unwrap_or_else(|| panic!("no summary line for {}: {err}", o.name));
        let words: Vec<&str> = line.split_whitespace().collect();
        let at = words.iter().position(|w| *w == "triangles").unwrap();
        assert_eq!(words[at - 1], o.triangles.to_string(), "{line}");
        assert!(o.triangles > 0, "{line}");
        let ms = words.iter().position(|w| *w == "ms").unwrap();
        assert_eq!(words.get(ms + 1), Some(&"tessellation"), "{line}");
        let t: f64 = words[ms - 1].parse().unwrap();
        assert!(t >= 0.0 && t.is_finite(), "{line}");
    }
    assert!(
        err.contains(&format!("  {total} triangles,")),
        "total {total}: {err}"
    );
}
