//! `limn subdiv limit` and `limn subdiv refine`.

use clap::Parser;
use limn::cli::subdiv::{run, SubdivArgs};
use limn::mesh::Cage;

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: SubdivArgs,
}

fn cage(name: &str) -> String {
    format!("{}/scenes/cages/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn limn(args: &[&str]) -> limn::Result<()> {
    let cli = Cli::try_parse_from(std::iter::once("subdiv").chain(args.iter().copied())).unwrap();
    run(&cli.args)
}

#[test]
fn limit_prints_one_line_per_cage_vertex() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("limit.txt");
    let out_s = out.to_str().unwrap();
    limn(&[
        "limit",
        &cage("cube.obj"),
        "--scheme",
        "catmull-clark",
        "-o",
        out_s,
    ])
    .unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split(' ').map(|w| w.parse().unwrap()).collect())
        .collect();
    assert_eq!(lines.len(), 8);
    for l in &lines {
        assert_eq!(l.len(), 6);
        // Cube (±1)³: limit points (9Q + 4Σe + Σd)/24 = (±½, ±½, ±½), radial normals.
        for k in 0..3 {
            assert!((l[k].abs() - 0.5).abs() < 1e-9);
            assert!((l[k + 3] - l[k].signum() / 3f64.sqrt()).abs() < 1e-9);
        }
    }
    // No boundary surface: boundary vertices print nan.
    limn(&[
        "limit",
        &cage("grid_wavy.obj"),
        "--boundary",
        "none",
        "-o",
        out_s,
    ])
    .unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let nan_lines = text.lines().filter(|l| l.starts_with("nan")).count();
    assert_eq!(nan_lines, 16);
}

#[test]
fn refine_writes_obj_with_limit_normals() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cube2.obj");
    let out_s = out.to_str().unwrap();
    limn(&[
        "refine",
        &cage("cube_hole.obj"),
        "--scheme",
        "catmull-clark",
        "--levels",
        "2",
        "-o",
        out_s,
        "--limit",
    ])
    .unwrap();
    let (refined, _) = Cage::from_obj(&out).unwrap();
    assert_eq!(refined.face_count(), 5 * 16);
    let text = std::fs::read_to_string(&out).unwrap();
    let v = text.lines().filter(|l| l.starts_with("v ")).count();
    let vn = text.lines().filter(|l| l.starts_with("vn ")).count();
    assert_eq!((v, vn), (refined.vertex_count(), refined.vertex_count()));
    limn(&[
        "refine",
        &cage("icosahedron.obj"),
        "--scheme",
        "loop",
        "--levels",
        "1",
        "-o",
        out_s,
    ])
    .unwrap();
    let (refined, _) = Cage::from_obj(&out).unwrap();
    assert_eq!((refined.vertex_count(), refined.face_count()), (42, 80));
}

#[test]
fn bad_input_is_a_user_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.obj");
    let err = limn(&[
        "refine",
        &cage("cube.obj"),
        "--scheme",
        "loop",
        "--levels",
        "1",
        "-o",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(!out.exists());
    assert!(Cli::try_parse_from(["subdiv", "limit", "x.obj", "--scheme", "sqrt3"]).is_err());
    assert!(
        Cli::try_parse_from(["subdiv", "limit", "x.obj", "--boundary", "pin_corners"]).is_err()
    );
}
