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
    ev_cube_corner,
    ev_cube_hole,
    ev_grid_none,
    ev_grid_edge_only,
    ev_grid_edge_and_corner,
    ev_mixed_polygons,
    ev_high_valence,
);

// Doo-Sabin and butterfly cases (pt_*_doo_sabin, pt_*_butterfly) have scene files but no
// references until those schemes are in limn; refs/README.md says how to add them.
pathtracer_cases!(
    pt_direct_catmull_clark,
    pt_direct_loop,
    pt_direct_bilinear,
    pt_gi_catmull_clark,
    pt_gi_loop,
    pt_gi_bilinear,
);
