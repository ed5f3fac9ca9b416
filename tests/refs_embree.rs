//! limn against Embree 3.13's own renders (refs/embree/, made by refs/generate.sh):
//! `viewer` eyelight and Ng of Catmull-Clark cages that Embree subdivided itself, and
//! converged `pathtracer` images (direct light with ambient; global illumination).
//! Limits and the values measured when they were set: refs/cases.toml.

mod refs_support;

macro_rules! viewer_cases {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            refs_support::viewer_case(stringify!($name));
        }
    )*};
}

macro_rules! pathtracer_cases {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            refs_support::pathtracer_case(stringify!($name));
        }
    )*};
}

viewer_cases!(
    ev_cube_sharp,
    ev_cube_semi,
    ev_cube_semi_adaptive,
    ev_cube_corner,
    ev_cube_hole,
    ev_grid_none,
    ev_grid_edge_only,
    ev_grid_edge_and_corner,
    ev_mixed_polygons,
    ev_high_valence,
);

pathtracer_cases!(
    pt_direct_catmull_clark,
    pt_direct_loop,
    pt_direct_bilinear,
    pt_direct_doo_sabin,
    pt_direct_butterfly,
    pt_gi_doo_sabin,
    pt_gi_butterfly,
    pt_gi_catmull_clark,
    pt_gi_loop,
    pt_gi_bilinear,
    pt_point_catmull_clark,
);

/// The harness itself: a reference of another boundary mode must fail its limits, and
/// the failure must leave limn's render and an error map where the message says.
#[test]
fn wrong_reference_fails_and_writes_the_render_and_error_map() {
    let c = refs_support::case("ev_grid_edge_only");
    let out = refs_support::render_case("ev_grid_edge_only", 1, false, Vec::new());
    let mut reference = refs_support::read_ref("embree/ev_grid_edge_and_corner.eyelight.ppm");
    for p in &mut reference.pixels {
        *p = [p[0] + p[1]; 3];
    }
    let limits = c.eyelight.expect("eyelight limits");
    let test = refs_support::truncate_8bit(&out.beauty);
    let err = std::panic::catch_unwind(|| {
        refs_support::check("harness_self_test", "eyelight", &reference, &test, &limits)
    })
    .expect_err("edge-and-corner reference must not pass edge-only limits");
    let msg = err.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(msg.contains("block"), "{msg}");
    for file in [
        "harness_self_test.eyelight.limn.pfm",
        "harness_self_test.eyelight.abs_error.png",
    ] {
        assert!(msg.contains(file), "{msg}");
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("refs")
            .join(file);
        assert!(path.exists(), "{} not written", path.display());
    }
}
