//! Exact evaluation at (face, u, v) against independent results: the limit points of
//! uniformly refined meshes (every refined vertex sits on the limit surface at a known
//! parameter), the cage's limit points at face corners, and finite differences.

use glam::Vec3;
use limn::mesh::Cage;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::{Domain, LimitSurface};

fn surface(name: &str, scheme: Scheme) -> SubdivSurface {
    let (cage, tags) = Cage::from_obj(format!(
        "{}/scenes/cages/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

fn diagonal(s: &SubdivSurface) -> f32 {
    let (lo, hi) = s.cage().bounds();
    (hi - lo).length()
}

const CASES: &[(&str, Scheme)] = &[
    ("cube.obj", Scheme::CatmullClark),
    ("torus_quads.obj", Scheme::CatmullClark),
    ("cube_crease_sharp.obj", Scheme::CatmullClark),
    ("cube_crease_semi.obj", Scheme::CatmullClark),
    ("cube_crease_chaikin.obj", Scheme::CatmullClark),
    ("cube_corner.obj", Scheme::CatmullClark),
    ("cube_dart.obj", Scheme::CatmullClark),
    ("cube_hole.obj", Scheme::CatmullClark),
    ("grid_wavy.obj", Scheme::CatmullClark),
    ("grid_wavy_edge_only.obj", Scheme::CatmullClark),
    ("mixed_polygons.obj", Scheme::CatmullClark),
    ("high_valence.obj", Scheme::CatmullClark),
    ("fan_disk_crease.obj", Scheme::CatmullClark),
    ("icosahedron.obj", Scheme::Loop),
    ("torus_tris.obj", Scheme::Loop),
    ("icosahedron_creases.obj", Scheme::Loop),
    ("icosahedron_chaikin.obj", Scheme::Loop),
    ("grid_tris.obj", Scheme::Loop),
    ("fan_disk_crease.obj", Scheme::Loop),
    ("mixed_polygons.obj", Scheme::Bilinear),
];

#[test]
fn evaluation_hits_the_refined_limit_points() {
    for &(name, scheme) in CASES {
        let s = surface(name, scheme);
        let tolerance = 2e-6 * diagonal(&s);
        let mesh = s.uniform_limit_mesh(2);
        let params = mesh.params.as_ref().unwrap();
        let normals = mesh.normals.as_ref().unwrap();
        let mut worst = 0.0f32;
        for (i, param) in params.iter().enumerate() {
            let sample = s.evaluate(param.face as usize, param.subface, param.uv);
            let d = (sample.position - mesh.positions[i]).length();
            worst = worst.max(d);
            assert!(
                d <= tolerance,
                "{name} {scheme}: vertex {i} at {param:?}: {} vs {} ({d:e})",
                sample.position,
                mesh.positions[i]
            );
            // Normals agree except where the limit normal is not unique (creases, corners).
            let dot = sample.normal.dot(normals[i]);
            assert!(dot > 0.0, "{name} {scheme}: vertex {i} normal flipped");
        }
        eprintln!(
            "{name} {scheme}: worst {worst:e} over {} points",
            params.len()
        );
    }
}

#[test]
fn smooth_normals_match_refined_limit_normals() {
    for &(name, scheme) in &[
        ("cube.obj", Scheme::CatmullClark),
        ("torus_quads.obj", Scheme::CatmullClark),
        ("high_valence.obj", Scheme::CatmullClark),
        ("icosahedron.obj", Scheme::Loop),
        ("torus_tris.obj", Scheme::Loop),
    ] {
        let s = surface(name, scheme);
        let mesh = s.uniform_limit_mesh(2);
        for (i, param) in mesh.params.as_ref().unwrap().iter().enumerate() {
            let sample = s.evaluate(param.face as usize, param.subface, param.uv);
            let expected = mesh.normals.as_ref().unwrap()[i];
            assert!(
                (sample.normal - expected).length() < 1e-4,
                "{name}: vertex {i} {param:?}: {} vs {expected}",
                sample.normal
            );
        }
    }
}

#[test]
fn face_corners_are_vertex_limit_points() {
    for &(name, scheme) in CASES {
        let s = surface(name, scheme);
        let tolerance = 1e-6 * diagonal(&s);
        for f in 0..s.face_count() {
            if s.is_hole(f) {
                continue;
            }
            let verts = s.face_vertices(f).to_vec();
            let corners: Vec<(Option<u32>, [f32; 2], u32)> = match s.domain(f) {
                Domain::Quad => vec![
                    (None, [0.0, 0.0], verts[0]),
                    (None, [1.0, 0.0], verts[1]),
                    (None, [1.0, 1.0], verts[2]),
                    (None, [0.0, 1.0], verts[3]),
                ],
                Domain::Triangle => vec![
                    (None, [0.0, 0.0], verts[0]),
                    (None, [1.0, 0.0], verts[1]),
                    (None, [0.0, 1.0], verts[2]),
                ],
                Domain::SplitNgon(n) => (0..n)
                    .map(|i| (Some(i), [0.0, 0.0], verts[i as usize]))
                    .collect(),
            };
            for (sub, uv, v) in corners {
                let sample = s.evaluate(f, sub, uv);
                let expected = s.vertex_limit_position(v);
                assert!(
                    (sample.position - expected).length() <= tolerance,
                    "{name} {scheme}: face {f} corner {v}"
                );
            }
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    for &(name, scheme) in &[
        ("cube.obj", Scheme::CatmullClark),
        ("mixed_polygons.obj", Scheme::CatmullClark),
        ("cube_crease_semi.obj", Scheme::CatmullClark),
        ("icosahedron.obj", Scheme::Loop),
        ("grid_wavy.obj", Scheme::CatmullClark),
    ] {
        let s = surface(name, scheme);
        for f in 0..s.face_count() {
            let sub = matches!(s.domain(f), Domain::SplitNgon(_)).then_some(0);
            let uv = [0.3f32, 0.2f32];
            let h = 1e-3f32;
            let c = s.evaluate(f, sub, uv);
            let pu = s.evaluate(f, sub, [uv[0] + h, uv[1]]).position;
            let mu = s.evaluate(f, sub, [uv[0] - h, uv[1]]).position;
            let pv = s.evaluate(f, sub, [uv[0], uv[1] + h]).position;
            let mv = s.evaluate(f, sub, [uv[0], uv[1] - h]).position;
            let fd_u = (pu - mu) / (2.0 * h);
            let fd_v = (pv - mv) / (2.0 * h);
            let scale = c.du.length().max(c.dv.length());
            assert!(
                (fd_u - c.du).length() < 2e-2 * scale,
                "{name} face {f}: du {} vs {fd_u}",
                c.du
            );
            assert!(
                (fd_v - c.dv).length() < 2e-2 * scale,
                "{name} face {f}: dv {} vs {fd_v}",
                c.dv
            );
            let n = c.du.cross(c.dv).normalize();
            assert!((n - c.normal).length() < 1e-3, "{name} face {f}");
            let _ = Vec3::ZERO;
        }
    }
}

#[test]
fn normals_at_sharp_crease_corners_are_one_sided() {
    // A face corner on an infinitely sharp crease takes the normal of its own side: the
    // same as just inside the face.
    let s = surface("cube_crease_sharp.obj", Scheme::CatmullClark);
    for f in 0..s.face_count() {
        for (corner, inside) in [
            ([0.0, 0.0], [1e-4, 1e-4]),
            ([1.0, 0.0], [1.0 - 1e-4, 1e-4]),
            ([1.0, 1.0], [1.0 - 1e-4, 1.0 - 1e-4]),
            ([0.0, 1.0], [1e-4, 1.0 - 1e-4]),
        ] {
            let at = s.evaluate(f, None, corner);
            let near = s.evaluate(f, None, inside);
            assert!(
                at.normal.dot(near.normal) > 0.99,
                "face {f} corner {corner:?}: {} vs {}",
                at.normal,
                near.normal
            );
        }
    }
}

/// A batch (`evaluate_many`, which reuses B-spline rows and replays the last adaptive
/// walk; `evaluate_positions`) gives the same bits as one evaluation at a time, in grid
/// order and in a scattered order, on every face (sub-face) of every case.
#[test]
fn batches_match_single_evaluations_bit_for_bit() {
    for &(name, scheme) in CASES {
        let s = surface(name, scheme);
        for face in 0..s.face_count() {
            if LimitSurface::is_hole(&s, face) {
                continue;
            }
            let (subfaces, triangle) = match LimitSurface::domain(&s, face) {
                Domain::Quad => (vec![None], false),
                Domain::Triangle => (vec![None], true),
                Domain::SplitNgon(n) => ((0..n).map(Some).collect(), false),
            };
            let n = 8;
            let mut uvs: Vec<[f32; 2]> = (0..=n)
                .flat_map(|j| (0..=n).map(move |i| [i as f32 / n as f32, j as f32 / n as f32]))
                .filter(|uv| !triangle || uv[0] + uv[1] <= 1.0)
                .collect();
            // The same parameters again, scattered (a different leaf each time).
            let scattered: Vec<[f32; 2]> =
                (0..uvs.len()).map(|k| uvs[(k * 7) % uvs.len()]).collect();
            uvs.extend(scattered);
            for sub in subfaces {
                let mut batch = Vec::new();
                LimitSurface::evaluate_many(&s, face, sub, &uvs, &mut batch);
                let mut positions = Vec::new();
                LimitSurface::evaluate_positions(&s, face, sub, &uvs, &mut positions);
                for ((uv, b), p) in uvs.iter().zip(&batch).zip(&positions) {
                    assert_eq!(
                        p.to_array(),
                        b.position.to_array(),
                        "{name} face {face} {sub:?} at {uv:?}"
                    );
                    let one = LimitSurface::evaluate(&s, face, sub, *uv);
                    let bits = |v: Vec3| v.to_array().map(f32::to_bits);
                    for (x, y) in [
                        (one.position, b.position),
                        (one.du, b.du),
                        (one.dv, b.dv),
                        (one.normal, b.normal),
                    ] {
                        assert_eq!(bits(x), bits(y), "{name} face {face} {sub:?} at {uv:?}");
                    }
                }
            }
        }
    }
}
