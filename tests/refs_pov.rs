//! limn against POV-Ray 3.7 (refs/pov/, made by refs/generate.sh): the direct-light pass
//! of the same tessellations, smooth `mesh2` triangles, parallel lights. Checks the camera
//! mapping, the interpolated normals and the Lambert/light units.
//! Limits and the values measured when they were set: refs/cases.toml.

mod refs_support;

macro_rules! pov_cases {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            refs_support::pov_case(stringify!($name));
        }
    )*};
}

pov_cases!(
    pt_direct_catmull_clark,
    pt_direct_loop,
    pt_direct_bilinear,
    pt_direct_doo_sabin,
    pt_direct_butterfly,
);
