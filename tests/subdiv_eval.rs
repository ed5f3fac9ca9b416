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

/// Feature-adaptive evaluation's closed form: on a regular region (every vertex of the
/// face's one ring interior and of valence 4) Catmull-Clark evaluation at (u, v) is the
/// bicubic uniform B-spline of the face's 4 × 4 control points, in position and both
/// partials (`patch::eval_bspline`, an independent tensor-product formula). A wavy
/// 6 × 6-vertex grid: its 3 × 3 inner faces are regular.
#[test]
fn regular_faces_are_the_bicubic_bspline_of_their_control_points() {
    use glam::{DVec2, DVec3};
    use limn::subdiv::patch::eval_bspline;
    const N: u32 = 6;
    let height = |i: u32, j: u32| ((i * 7 + j * 13) % 11) as f32 / 11.0 - 0.5;
    let positions: Vec<[f32; 3]> = (0..N)
        .flat_map(|j| (0..N).map(move |i| [i as f32, j as f32, height(i, j)]))
        .collect();
    let id = |i: u32, j: u32| j * N + i;
    let faces: Vec<Vec<u32>> = (0..N - 1)
        .flat_map(|j| {
            (0..N - 1).map(move |i| vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])
        })
        .collect();
    let cage = Cage::from_inline("wavy grid", &positions, &faces).unwrap();
    let s = SubdivSurface::new(
        cage,
        &Default::default(),
        Options::new(Scheme::CatmullClark),
    )
    .unwrap();
    let p = |i: u32, j: u32| Vec3::from_array(positions[id(i, j) as usize]).as_dvec3();
    let mut compared = 0;
    for j in 1..N - 2 {
        for i in 1..N - 2 {
            let face = (j * (N - 1) + i) as usize;
            let grid: [[DVec3; 4]; 4] = std::array::from_fn(|a| {
                std::array::from_fn(|b| p(i - 1 + a as u32, j - 1 + b as u32))
            });
            for (u, v) in [(0.0, 0.0), (0.5, 0.5), (0.25, 0.75), (1.0, 0.3), (0.9, 1.0)] {
                let e = s.evaluate_limit(face, None, [u, v]);
                let b = eval_bspline(&grid, DVec2::new(u as f64, v as f64));
                let close = |x: Vec3, y: DVec3| (x.as_dvec3() - y).length() < 1e-5;
                assert!(
                    close(e.position, b.position) && close(e.du, b.du) && close(e.dv, b.dv),
                    "face {face} at ({u}, {v}): {e:?} vs the B-spline {b:?}"
                );
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 9 * 5);
}
