//! The `limn render` command line: outputs, determinism across --threads, and errors in
//! scene files and arguments (message names file, line and key; exit code 2; no output
//! file left behind).

use std::path::{Path, PathBuf};

mod cli_support;
use cli_support::{limn, tmpdir};

const GOOD: &str = r#"
[camera]
position = [0, 1, 3]
look_at = [0, 0, 0]
[film]
width = 24
height = 16
spp = 4
aovs = ["albedo", "normal", "depth", "variance"]
[[lights]]
type = "environment"
radiance = 0.5
[[objects]]
type = "mesh"
positions = [[-1,0,-1],[1,0,-1],[1,0,1],[-1,0,1]]
faces = [[0,3,2,1]]
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn renders_exr_and_png_bit_identically_for_any_thread_count() {
    let dir = tmpdir("cli_render_ok");
    let scene = write(&dir, "s.toml", GOOD);
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        for ext in ["exr", "png"] {
            let out = dir.join(format!("o{threads}.{ext}"));
            let st = limn()
                .args([
                    "render",
                    scene.to_str().unwrap(),
                    "-o",
                    out.to_str().unwrap(),
                    "--quiet",
                    "--threads",
                    threads,
                ])
                .status()
                .unwrap();
            assert!(st.success());
            outputs.push((ext, std::fs::read(&out).unwrap()));
        }
    }
    assert_eq!(
        outputs[0].1, outputs[2].1,
        "EXR differs between 1 and 2 threads"
    );
    assert_eq!(
        outputs[1].1, outputs[3].1,
        "PNG differs between 1 and 2 threads"
    );
    // The EXR carries the AOV layers.
    let (_, layers) = limn::image::read_exr_layers(&dir.join("o1.exr")).unwrap();
    let names: Vec<&str> = layers.iter().map(|l| l.name.as_str()).collect();
    for n in ["albedo", "normal", "depth", "variance"] {
        assert!(names.contains(&n), "missing AOV {n} in {names:?}");
    }
}

#[test]
fn overrides_change_resolution() {
    let dir = tmpdir("cli_render_override");
    let scene = write(&dir, "s.toml", GOOD);
    let out = dir.join("o.pfm");
    let st = limn()
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--quiet",
            "--resolution",
            "10x7",
            "--spp",
            "1",
            "--seed",
            "3",
        ])
        .status()
        .unwrap();
    assert!(st.success());
    let img = limn::image::read_image(&out, None, true).unwrap();
    assert_eq!((img.width, img.height), (10, 7));
}

/// (name, scene text, expected fragments of the message)
const BAD_SCENES: &[(&str, &str, &[&str])] = &[
    ("syntax", "[camera\nposition = [0,0,1]\n", &["bad.toml:1:"]),
    ("unknown key", "[camera]\nposition = [0,0,1]\nfocal = 3\n", &["bad.toml:3:", "camera", "unknown field `focal`"]),
    ("wrong type", "[film]\nwidth = \"wide\"\n", &["bad.toml:2:", "film.width"]),
    ("zero spp", "[film]\nspp = 0\n", &["bad.toml:2:", "film.spp"]),
    ("nan", "[camera]\nposition = [nan, 0, 1]\n", &["bad.toml:2:", "camera.position", "finite"]),
    ("fov", "[camera]\nfov = 190\n", &["bad.toml:2:", "camera.fov"]),
    ("dicing camera", "[tessellation]\ndicing_camera = { position = [0, 0, 1], look_at = [0, 0, 1] }\n", &["bad.toml:2:", "tessellation.dicing_camera.look_at"]),
    ("bad light type", "[[lights]]\ntype = \"laser\"\n", &["bad.toml:", "lights[0]", "laser"]),
    ("unknown material", "[[objects]]\ntype = \"mesh\"\nmaterial = \"gold\"\npositions = [[0,0,0],[1,0,0],[0,1,0]]\nfaces = [[0,1,2]]\n", &["bad.toml:3:", "objects[0].material", "gold"]),
    ("no geometry", "[[objects]]\ntype = \"mesh\"\n", &["bad.toml:1:", "objects[0]", "file"]),
    ("bad index", "[[objects]]\ntype = \"mesh\"\npositions = [[0,0,0],[1,0,0],[0,1,0]]\nfaces = [[0,1,7]]\n", &["bad.toml:", "objects[0].faces", "vertex 7"]),
    ("albedo > 1", "[materials.m]\ncolor = 1.5\n", &["bad.toml:2:", "materials.m.color"]),
    ("both env", "[[lights]]\ntype = \"environment\"\nradiance = 1\nfile = \"sky.exr\"\n", &["bad.toml:4:", "lights[0].file"]),
    ("missing env file", "[[lights]]\ntype = \"environment\"\nfile = \"nope.exr\"\n", &["nope.exr"]),
    ("missing obj", "[[objects]]\ntype = \"mesh\"\nfile = \"nope.obj\"\n", &["nope.obj"]),
    ("bad scheme", "[[objects]]\ntype = \"subdiv\"\nscheme = \"sqrt3\"\npositions = [[0,0,0],[1,0,0],[0,1,0]]\nfaces = [[0,1,2]]\n", &["bad.toml:3:", "objects[0].scheme", "sqrt3"]),
    ("absurd sharpness", "[[objects]]\ntype = \"subdiv\"\npositions = [[0,0,0],[1,0,0],[0,1,0]]\nfaces = [[0,1,2]]\ncreases = [{ vertices = [0, 1], sharpness = -2 }]\n", &["bad.toml:5:", "objects[0].creases[0].sharpness"]),
    ("nan sharpness", "[[objects]]\ntype = \"subdiv\"\npositions = [[0,0,0],[1,0,0],[0,1,0]]\nfaces = [[0,1,2]]\ncorners = [{ vertex = 0, sharpness = nan }]\n", &["bad.toml:5:", "objects[0].corners[0].sharpness"]),
];

#[test]
fn malformed_scenes_fail_with_location_and_exit_code_2_and_write_nothing() {
    let dir = tmpdir("cli_render_bad");
    for (name, text, fragments) in BAD_SCENES {
        let scene = write(&dir, "bad.toml", text);
        let out = dir.join("out.png");
        let o = limn()
            .args([
                "render",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--quiet",
            ])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{name}: exit code, stderr: {stderr}"
        );
        for f in *fragments {
            assert!(stderr.contains(f), "{name}: message lacks `{f}`: {stderr}");
        }
        assert!(!stderr.contains("panicked"), "{name}: panic: {stderr}");
        assert!(!out.exists(), "{name}: output written despite the error");
    }
}

#[test]
fn bad_arguments_and_unwritable_output_exit_2() {
    let dir = tmpdir("cli_render_args");
    let scene = write(&dir, "s.toml", GOOD);
    let s = scene.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["render", s, "-o", "x.png", "--resolution", "0x5"],
            "resolution",
        ),
        (
            vec!["render", s, "-o", "x.png", "--resolution", "big"],
            "WIDTHxHEIGHT",
        ),
        (vec!["render", s, "-o", "x.tiff"], "unknown output format"),
        (vec!["render", s, "-o", "x.png", "--spp", "0"], "spp"),
        (
            vec!["render", s, "-o", "x.png", "--threads", "0"],
            "threads",
        ),
        (
            vec!["render", "/nonexistent/scene.toml", "-o", "x.png"],
            "/nonexistent/scene.toml",
        ),
        (
            vec!["render", s, "-o", "/nonexistent-dir/out.png", "--quiet"],
            "/nonexistent-dir/out.png",
        ),
    ];
    for (args, fragment) in cases {
        let o = limn().current_dir(&dir).args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(fragment),
            "{args:?}: message lacks `{fragment}`: {stderr}"
        );
    }
    // A read-only directory: the render succeeds but the write fails cleanly.
    let ro = dir.join("ro");
    std::fs::create_dir_all(&ro).unwrap();
    let mut perm = std::fs::metadata(&ro).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perm, 0o555);
    std::fs::set_permissions(&ro, perm).unwrap();
    let target = ro.join("out.exr");
    let o = limn()
        .args(["render", s, "-o", target.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    // root can write anywhere; only check when the directory really is read-only.
    if std::fs::write(ro.join("probe"), b"x").is_err() {
        assert_eq!(o.status.code(), Some(2));
        assert!(!target.exists());
        assert_eq!(
            std::fs::read_dir(&ro).unwrap().count(),
            0,
            "temp file left behind"
        );
    }
}
