//! Rates follow the camera (screen-space dicing) or the tolerances (object space).

use glam::Vec3;
use limn::geometry::{Camera, TriMesh};
use limn::tess::test_surfaces::{PolygonCage, SphereSurface};
use limn::tess::{tessellate, DicingMode, LimitSurface, TessOptions};

fn sphere() -> SphereSurface {
    SphereSurface {
        cage: PolygonCage::cube(),
        radius: 1.0,
    }
}

/// 96×96 camera looking at the origin from `distance` along a generic direction.
fn camera(distance: f32) -> Camera {
    let dir = Vec3::new(0.3, -1.0, 0.45).normalize();
    Camera::look_at(dir * distance, Vec3::ZERO, Vec3::Z, 40.0, 96, 96)
}

fn triangles(surface: &dyn LimitSurface, opts: &TessOptions) -> usize {
    tessellate(surface, opts).unwrap().stats.triangles
}

fn screen(camera: Camera, dicing_rate: f32) -> TessOptions {
    TessOptions {
        dicing_rate,
        ..TessOptions::screen_space(camera)
    }
}

fn assert_ratio(what: &str, got: f64, expected: f64) {
    assert!(
        (got / expected - 1.0).abs() <= 0.25,
        "{what}: ratio {got:.3}, expected {expected} ± 25%"
    );
}

#[test]
fn halving_the_dicing_rate_quadruples_the_triangles() {
    // At distance 2.9 the unit sphere fills most of the 96×96 view.
    let s = sphere();
    for rate in [8.0, 4.0, 2.0] {
        let coarse = triangles(&s, &screen(camera(2.9), rate));
        let fine = triangles(&s, &screen(camera(2.9), rate / 2.0));
        assert_ratio(
            &format!("dicing {rate} → {}", rate / 2.0),
            fine as f64 / coarse as f64,
            4.0,
        );
    }
}

#[test]
fn twice_as_far_gives_a_quarter_of_the_triangles() {
    let s = sphere();
    for (near, rate) in [(3.0, 2.0), (4.0, 1.0)] {
        let n = triangles(&s, &screen(camera(near), rate));
        let f = triangles(&s, &screen(camera(2.0 * near), rate));
        assert_ratio(
            &format!("distance {near} → {}", 2.0 * near),
            f as f64 / n as f64,
            0.25,
        );
    }
}

#[test]
fn max_level_caps_every_edge() {
    let s = sphere();
    for max_level in [0, 1, 2, 3] {
        let opts = TessOptions {
            max_level,
            ..screen(camera(2.9), 0.25)
        };
        let t = tessellate(&s, &opts).unwrap();
        let cap = 1u32 << max_level;
        assert_eq!(t.stats.max_edge_rate, cap);
        // Every edge and interior at the cap: the uniform pattern, 2·cap² per quad.
        assert_eq!(t.stats.triangles, 6 * 2 * (cap * cap) as usize);
    }
}

#[test]
fn offscreen_parts_are_coarser() {
    let s = sphere();
    let eye = Vec3::new(0.0, -3.0, 0.0);
    let looking = Camera::look_at(eye, Vec3::ZERO, Vec3::Z, 40.0, 96, 96);
    let away = Camera::look_at(eye, eye * 2.0, Vec3::Z, 40.0, 96, 96);
    let aside = Camera::look_at(eye, eye + Vec3::X, Vec3::Z, 40.0, 96, 96);
    let on = triangles(&s, &screen(looking, 2.0));
    for (name, camera) in [("behind", away), ("beside", aside)] {
        let off = triangles(&s, &screen(camera.clone(), 2.0));
        // Offscreen factor 4: rates ÷ 4, triangles ÷ ~16.
        assert!(
            off * 8 < on,
            "{name}: {off} triangles offscreen vs {on} in view"
        );
        let no_factor = TessOptions {
            offscreen: 1.0,
            ..screen(camera, 2.0)
        };
        let full = triangles(&s, &no_factor);
        assert_ratio(
            &format!("{name}: offscreen 4 vs 1"),
            off as f64 / full as f64,
            1.0 / 16.0,
        );
    }
}

#[test]
fn faces_outside_the_view_are_coarser() {
    // The camera sees the +x side of the sphere; the −x face (cage face 4) is entirely
    // outside the frustum, the +x face (5) is in view at the same distance.
    let s = sphere();
    let camera = Camera::look_at(
        Vec3::new(0.0, -3.0, 0.0),
        Vec3::new(1.2, 0.0, 0.0),
        Vec3::Z,
        30.0,
        96,
        96,
    );
    let t = tessellate(&s, &screen(camera, 2.0)).unwrap();
    let mut per_face = [0usize; 6];
    for p in t.mesh.params.as_ref().unwrap() {
        per_face[p.face as usize] += 1;
    }
    assert!(
        per_face[4] * 4 < per_face[5],
        "vertices per face {per_face:?}"
    );
}

/// Largest distance between the triangles and the sphere, sampled at barycentric
/// points of every triangle (corners, edge midpoints, interior points).
fn max_deviation(s: &SphereSurface, mesh: &TriMesh) -> f32 {
    let bary = [
        [1.0 / 3.0, 1.0 / 3.0],
        [0.5, 0.0],
        [0.0, 0.5],
        [0.5, 0.5],
        [0.25, 0.25],
        [0.5, 0.25],
        [0.25, 0.5],
        [0.1, 0.1],
    ];
    (0..mesh.triangle_count())
        .flat_map(|t| {
            let [a, b, c] = mesh.corners(t);
            bary.iter()
                .map(move |&[u, v]| a + u * (b - a) + v * (c - a))
        })
        .map(|p| s.distance(p))
        .fold(0.0, f32::max)
}

#[test]
fn flatness_tolerance_is_met() {
    for cage in [
        PolygonCage::cube(),
        PolygonCage::capped_prism(),
        PolygonCage::pentagonal_prism(),
    ] {
        let s = SphereSurface { cage, radius: 1.3 };
        let mut previous = None;
        for tolerance in [3e-2f32, 1e-2, 3e-3, 1e-3] {
            let t = tessellate(&s, &TessOptions::object_space(None, Some(tolerance))).unwrap();
            let d = max_deviation(&s, &t.mesh);
            assert!(d <= tolerance, "tolerance {tolerance}: deviation {d}");
            // Not wildly over-refined either: within a factor 10 of the tolerance.
            assert!(
                d > tolerance / 10.0,
                "tolerance {tolerance}: deviation {d} needlessly small"
            );
            // Triangle counts grow like 1/tolerance (segments like 1/√tolerance).
            if let Some((prev_tol, prev_count)) = previous {
                let ratio = t.stats.triangles as f64 / prev_count as f64;
                let expected = (prev_tol / tolerance) as f64;
                assert!(
                    ratio > 0.5 * expected && ratio < 2.0 * expected,
                    "count ratio {ratio} vs {expected}"
                );
            }
            previous = Some((tolerance, t.stats.triangles));
        }
    }
}

#[test]
fn max_edge_length_is_met_along_the_curves() {
    let s = SphereSurface {
        cage: PolygonCage::capped_prism(),
        radius: 1.0,
    };
    for max_len in [0.4f32, 0.1, 0.03] {
        let t = tessellate(&s, &TessOptions::object_space(Some(max_len), None)).unwrap();
        let mesh = &t.mesh;
        // Grid and edge segments are ≤ max_len; a cell's diagonal and ring connectors
        // up to about √2 of it.
        let mut longest_short_side = 0.0f32;
        let mut longest = 0.0f32;
        for tri in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.corners(tri);
            let mut sides = [a.distance(b), b.distance(c), c.distance(a)];
            sides.sort_by(f32::total_cmp);
            longest_short_side = longest_short_side.max(sides[0]);
            longest = longest.max(sides[2]);
        }
        assert!(
            longest_short_side <= max_len,
            "{max_len}: short side {longest_short_side}"
        );
        assert!(
            longest <= 1.5 * max_len,
            "{max_len}: longest side {longest}"
        );
        assert!(
            longest > 0.5 * max_len,
            "{max_len}: needlessly fine ({longest})"
        );
    }
}

#[test]
fn invalid_options_are_errors() {
    let s = sphere();
    let bad = [
        screen(camera(3.0), 0.0),
        screen(camera(3.0), f32::NAN),
        TessOptions {
            offscreen: 0.5,
            ..screen(camera(3.0), 1.0)
        },
        TessOptions {
            max_level: 40,
            ..screen(camera(3.0), 1.0)
        },
        TessOptions::object_space(None, None),
        TessOptions::object_space(Some(-1.0), None),
        TessOptions {
            mode: DicingMode::ObjectSpace {
                max_edge_length: None,
                flatness: Some(0.0),
            },
            ..TessOptions::object_space(None, None)
        },
    ];
    for opts in bad {
        let err = tessellate(&s, &opts)
            .err()
            .expect("invalid options must be rejected");
        assert_eq!(err.exit_code(), 2, "{err}");
    }
}

#[test]
fn output_too_large_for_32_bit_indices_is_an_error_not_an_allocation() {
    // 6 faces at 2^16 segments per edge would be ~2.6·10¹⁰ vertices.
    let opts = TessOptions {
        max_level: 16,
        ..screen(camera(2.9), 1e-6)
    };
    let err = tessellate(&sphere(), &opts)
        .err()
        .expect("must be rejected");
    assert!(err.to_string().contains("max_level"), "{err}");
}
