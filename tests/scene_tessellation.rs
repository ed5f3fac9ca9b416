//! How scene keys drive tessellation: modes, per-object overrides, the dicing camera.

use limn::scene::{build_scene, BuildOptions, SceneFile};

fn triangles(extra_scene: &str, extra_object: &str) -> usize {
    let toml = format!(
        r#"
[camera]
position = [0, 0, 12]
look_at = [0, 0, 0]
[film]
width = 64
height = 64
{extra_scene}
[[objects]]
type = "subdiv"
scheme = "catmull-clark"
positions = [[-1,-1,-1],[1,-1,-1],[1,1,-1],[-1,1,-1],[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]]
faces = [[0,3,2,1],[4,5,6,7],[0,1,5,4],[2,3,7,6],[1,2,6,5],[0,4,7,3]]
{extra_object}
"#
    );
    let file = SceneFile::parse(&toml, "t.toml", ".".into()).unwrap();
    build_scene(&file, &BuildOptions::default()).unwrap().meshes[0].triangle_count()
}

#[test]
fn uniform_level_gives_the_exact_face_count() {
    // 6 quads × 4^level sub-quads × 2 triangles.
    for level in 0..4u32 {
        let n = triangles(
            "",
            &format!("tessellation = {{ mode = \"uniform\", level = {level} }}"),
        );
        assert_eq!(n, 6 * 4usize.pow(level) * 2);
    }
}

#[test]
fn object_overrides_beat_scene_defaults() {
    let scene = "[tessellation]\nmode = \"uniform\"\nlevel = 1\n";
    assert_eq!(triangles(scene, ""), 6 * 4 * 2);
    assert_eq!(triangles(scene, "tessellation = { level = 2 }"), 6 * 16 * 2);
}

#[test]
fn a_close_dicing_camera_dices_finer_than_the_far_render_camera() {
    let far = triangles("", "");
    let close = triangles(
        "[tessellation]\ndicing_camera = { position = [0, 0, 4], look_at = [0, 0, 0] }\n",
        "",
    );
    // Three times closer: about nine times the triangles (rates scale with 1/distance
    // per edge direction).
    assert!(close > 4 * far, "close dicing camera {close} vs far {far}");
}

#[test]
fn finer_dicing_rate_gives_more_triangles() {
    let coarse = triangles("[tessellation]\ndicing_rate = 4\n", "");
    let fine = triangles("[tessellation]\ndicing_rate = 1\n", "");
    assert!(fine > 8 * coarse, "rate 1: {fine}, rate 4: {coarse}");
}
