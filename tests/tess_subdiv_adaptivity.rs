//! Adaptivity on real subdivision surfaces (the cage corpus through `SubdivSurface`):
//! halving the dicing rate about quadruples the triangles of an object that fills the
//! view, and an object twice as far gets about a quarter of them (both ± 25 %).

use glam::Vec3;
use limn::geometry::Camera;
use limn::mesh::Cage;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::{tessellate, TessOptions};

fn surface(cage: &str, scheme: Scheme) -> SubdivSurface {
    let path = format!("{}/scenes/cages/{cage}.obj", env!("CARGO_MANIFEST_DIR"));
    let (cage, tags) = Cage::from_obj(path).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

/// Centre and radius of the cage's bounding sphere (the limit surface lies inside).
fn bounds(s: &SubdivSurface) -> (Vec3, f32) {
    let (lo, hi) = s.cage().bounds();
    ((lo + hi) * 0.5, (hi - lo).length() * 0.5)
}

/// 80×80 camera at `distance` bounding radii from the centre, along a generic direction.
fn camera(s: &SubdivSurface, distance: f32) -> Camera {
    let (c, r) = bounds(s);
    let dir = Vec3::new(0.3, -1.0, 0.45).normalize();
    Camera::look_at(c + dir * distance * r, c, Vec3::Z, 40.0, 80, 80)
}

fn triangles(s: &SubdivSurface, camera: Camera, dicing_rate: f32) -> usize {
    let opts = TessOptions {
        dicing_rate,
        max_level: 8,
        ..TessOptions::screen_space(camera)
    };
    tessellate(s, &opts).unwrap().stats.triangles
}

fn assert_ratio(what: &str, got: f64, expected: f64) {
    eprintln!("{what}: ratio {got:.3} (expected {expected})");
    assert!(
        (got / expected - 1.0).abs() <= 0.25,
        "{what}: ratio {got:.3}, expected {expected} ± 25%"
    );
}

/// Halving the dicing rate from each of `rates` (camera at 1.6 bounding radii, where the
/// object fills most of the 40° view) quadruples the triangles, ±25%.
fn assert_halving_quadruples(s: &SubdivSurface, what: &str, rates: &[f32]) {
    for &rate in rates {
        let coarse = triangles(s, camera(s, 1.6), rate);
        let fine = triangles(s, camera(s, 1.6), rate / 2.0);
        assert_ratio(
            &format!("{what}: dicing {rate} → {} ({coarse} → {fine})", rate / 2.0),
            fine as f64 / coarse as f64,
            4.0,
        );
    }
}

/// Twice as far (1.8 → 3.6 bounding radii, dicing rate 2) gives a quarter of the
/// triangles, ±25%.
fn assert_distance_quarters(s: &SubdivSurface, what: &str) {
    let near = triangles(s, camera(s, 1.8), 2.0);
    let far = triangles(s, camera(s, 3.6), 2.0);
    assert_ratio(
        &format!("{what}: distance ×2 ({near} → {far})"),
        far as f64 / near as f64,
        0.25,
    );
}

const CASES: [(&str, Scheme); 4] = [
    ("cube", Scheme::CatmullClark),
    ("torus_quads", Scheme::CatmullClark),
    ("icosahedron", Scheme::Loop),
    ("mixed_polygons", Scheme::Bilinear),
];

#[test]
fn halving_the_dicing_rate_quadruples_the_triangles() {
    for (cage, scheme) in CASES {
        let s = surface(cage, scheme);
        assert_halving_quadruples(&s, &format!("{cage} / {scheme}"), &[8.0, 4.0]);
    }
}

#[test]
fn twice_as_far_gives_a_quarter_of_the_triangles() {
    for (cage, scheme) in CASES {
        let s = surface(cage, scheme);
        assert_distance_quarters(&s, &format!("{cage} / {scheme}"));
    }
}

/// Doo–Sabin next to semi-sharp features tessellates its decayed cage (the level-K faces
/// as its patches, `SubdivSurface::into_exact`; icosahedron_creases' keeps a dart edge,
/// fan_disk_crease's a sharp edge from a dart to a boundary corner):
/// adaptive all the same once the dicing is finer than those faces (each is at least one
/// patch).
#[test]
fn halving_the_dicing_rate_quadruples_the_triangles_on_decayed_cages() {
    for cage in [
        "cube_crease_semi",
        "cube_corner",
        "icosahedron_chaikin",
        "icosahedron_creases",
        "fan_disk_crease",
    ] {
        let s = surface(cage, Scheme::DooSabin);
        assert!(!s.has_exact_evaluation(), "{cage}");
        let d = s
            .into_exact()
            .unwrap_or_else(|_| panic!("{cage}: no exact surface"));
        assert!(d.cage_level() > 0, "{cage}");
        let what = format!("{cage} / doo-sabin (level {})", d.cage_level());
        assert_halving_quadruples(&d, &what, &[2.0, 1.0]);
    }
}

/// Doo–Sabin on grid_wavy_edge_only and grid_tris_edge_only, whose corner faces are
/// one-face sectors next to other features (the chain node or the two crease sectors, and
/// the flat part at the corner): adaptive like any exact surface, by dicing rate and by
/// distance.
#[test]
fn doo_sabin_grid_corners_next_to_other_features_are_adaptive() {
    for cage in ["grid_wavy_edge_only", "grid_tris_edge_only"] {
        grid_corners_are_adaptive(cage);
    }
}

fn grid_corners_are_adaptive(cage: &str) {
    let s = surface(cage, Scheme::DooSabin);
    assert!(s.has_exact_evaluation());
    let what = format!("{cage} / doo-sabin");
    assert_halving_quadruples(&s, &what, &[8.0, 4.0]);
    assert_distance_quarters(&s, &what);
}

/// Doo–Sabin next to darts (cube_dart: exact on its own faces) is adaptive: the pair
/// nodes and dart halves follow the dicing like any patch.
#[test]
fn halving_the_dicing_rate_quadruples_the_triangles_next_to_darts() {
    let s = surface("cube_dart", Scheme::DooSabin);
    assert!(s.has_exact_evaluation());
    assert_halving_quadruples(&s, "cube_dart / doo-sabin", &[4.0, 2.0, 1.0]);
}

/// Doo–Sabin next to a sharp edge from an interior dart to a boundary corner between
/// quads (grid_wavy with `t crease 2/1/0 7 2 inf`, exact on its own faces) is adaptive:
/// the dart halves and the pair nodes of the quads' smooth corners follow the dicing like
/// any patch.
#[test]
fn halving_the_dicing_rate_quadruples_the_triangles_next_to_a_dart_to_corner_edge() {
    let path = format!("{}/scenes/cages/grid_wavy.obj", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap() + "t crease 2/1/0 7 2 inf\n";
    let (cage, tags) = limn::mesh::obj::parse_obj("grid_wavy", &text).unwrap();
    let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
    assert!(s.has_exact_evaluation());
    let what = "grid_wavy 7-2 / doo-sabin";
    assert_halving_quadruples(&s, what, &[8.0, 4.0, 2.0]);
    assert_distance_quarters(&s, what);
}
