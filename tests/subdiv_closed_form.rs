//! Subdivision results that have closed forms or exact invariants.

use glam::{DVec3, Vec3};
use limn::mesh::{Cage, Tags, Topology};
use limn::subdiv::{LoopWeights, Options, Scheme, SubdivSurface};

fn load(name: &str) -> (Cage, Tags) {
    Cage::from_obj(format!(
        "{}/scenes/cages/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn surface(name: &str, scheme: Scheme) -> SubdivSurface {
    let (cage, tags) = load(name);
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

fn limit(s: &SubdivSurface, v: usize) -> DVec3 {
    s.limit_points()[v].unwrap().position
}

fn p(c: &Cage, v: u32) -> DVec3 {
    c.positions[v as usize].as_dvec3()
}

/// Edge neighbours and quad diagonals of `v`, straight from the cage's faces.
fn neighbours(c: &Cage, v: u32) -> (Vec<u32>, Vec<u32>) {
    let (mut edges, mut diagonals) = (Vec::new(), Vec::new());
    for face in c.faces() {
        if let Some(i) = face.iter().position(|&x| x == v) {
            let n = face.len();
            edges.push(face[(i + 1) % n]);
            if n == 4 {
                diagonals.push(face[(i + 2) % 4]);
            }
        }
    }
    (edges, diagonals)
}

#[test]
fn catmull_clark_limit_is_the_eigenvector_formula() {
    // (n² Q + 4 Σe + Σd) / (n (n + 5)); n = 4 is the bicubic B-spline's (16c + 4Σe + Σd)/36.
    for (name, vertices) in [
        ("torus_quads.obj", (0..48).collect::<Vec<u32>>()),
        ("cube.obj", (0..8).collect()),
        ("high_valence.obj", vec![0]),
    ] {
        let s = surface(name, Scheme::CatmullClark);
        let c = s.cage();
        for v in vertices {
            let (e, d) = neighbours(c, v);
            let n = e.len() as f64;
            let sum_e: DVec3 = e.iter().map(|&u| p(c, u)).sum();
            let sum_d: DVec3 = d.iter().map(|&u| p(c, u)).sum();
            let expected = (n * n * p(c, v) + 4.0 * sum_e + sum_d) / (n * (n + 5.0));
            assert!(
                (limit(&s, v as usize) - expected).length() < 1e-9,
                "{name} vertex {v}"
            );
        }
    }
}

#[test]
fn loop_limit_uses_loops_weights() {
    // Valence 6: c/2 + Σ/12. Any valence: (εQ + ΣQᵢ)/(ε + n), ε = 3n/(8β).
    for (name, weights) in [
        ("torus_tris.obj", LoopWeights::Loop),
        ("icosahedron.obj", LoopWeights::Loop),
        ("tetrahedron.obj", LoopWeights::Loop),
        ("icosahedron.obj", LoopWeights::Warren),
        ("tetrahedron.obj", LoopWeights::Warren),
    ] {
        let (cage, tags) = load(name);
        let options = Options {
            loop_weights: weights,
            ..Options::new(Scheme::Loop)
        };
        let s = SubdivSurface::new(cage.clone(), &tags, options).unwrap();
        for v in 0..cage.vertex_count() as u32 {
            let (e, _) = neighbours(&cage, v);
            let n = e.len() as f64;
            let beta = match weights {
                LoopWeights::Loop => {
                    let k = 3.0 + 2.0 * (2.0 * std::f64::consts::PI / n).cos();
                    5.0 / 8.0 - k * k / 64.0
                }
                LoopWeights::Warren if e.len() == 3 => 9.0 / 16.0,
                LoopWeights::Warren => 3.0 / 8.0,
            };
            let eps = 3.0 * n / (8.0 * beta);
            let sum: DVec3 = e.iter().map(|&u| p(&cage, u)).sum();
            let expected = (eps * p(&cage, v) + sum) / (eps + n);
            if e.len() == 6 {
                let regular = p(&cage, v) / 2.0 + sum / 12.0;
                assert!((expected - regular).length() < 1e-12);
            }
            assert!(
                (limit(&s, v as usize) - expected).length() < 1e-9,
                "{name} {weights:?} vertex {v}"
            );
        }
    }
    // The two weight choices agree at valence 6 and differ elsewhere.
    let loop_weights = surface("icosahedron.obj", Scheme::Loop);
    let (cage, tags) = load("icosahedron.obj");
    let warren = SubdivSurface::new(
        cage,
        &tags,
        Options {
            loop_weights: LoopWeights::Warren,
            ..Options::new(Scheme::Loop)
        },
    )
    .unwrap();
    assert!((limit(&loop_weights, 0) - limit(&warren, 0)).length() > 1e-3);
}

#[test]
fn infinitely_sharp_crease_limit_is_the_cubic_b_spline() {
    // Along an infinitely sharp crease chain the limit is (1/6, 4/6, 1/6) of the chain.
    let s = surface("cube_crease_sharp.obj", Scheme::CatmullClark);
    let c = s.cage();
    let chain = [4u32, 5, 6, 7];
    for k in 0..4 {
        let (a, v, b) = (chain[(k + 3) % 4], chain[k], chain[(k + 1) % 4]);
        let expected = (p(c, a) + 4.0 * p(c, v) + p(c, b)) / 6.0;
        assert!(
            (limit(&s, v as usize) - expected).length() < 1e-9,
            "vertex {v}"
        );
    }
}

#[test]
fn corners_stay_put() {
    let s = surface("cube_corner.obj", Scheme::CatmullClark);
    assert_eq!(limit(&s, 6), p(s.cage(), 6));
    for name in ["grid_wavy.obj", "grid_quads.obj"] {
        let s = surface(name, Scheme::CatmullClark);
        for v in [0usize, 4, 20, 24] {
            assert_eq!(limit(&s, v), p(s.cage(), v as u32), "{name} corner {v}");
        }
    }
    // Split along the 0–24 diagonal: only corners 4 and 20 touch a single triangle.
    let s = surface("grid_tris.obj", Scheme::Loop);
    for v in [4usize, 20] {
        assert_eq!(limit(&s, v), p(s.cage(), v as u32));
    }
    // Edge-only boundaries round the corners off.
    let s = surface("grid_wavy_edge_only.obj", Scheme::CatmullClark);
    assert!((limit(&s, 0) - p(s.cage(), 0)).length() > 1e-3);
}

#[test]
fn limits_are_affine_invariant() {
    let map = |q: Vec3| {
        Vec3::new(
            2.0 * q.x - 0.5 * q.y + 1.0,
            0.3 * q.x + 1.5 * q.y - 0.2 * q.z - 2.0,
            0.7 * q.z + 0.1 * q.x + 0.5,
        )
    };
    for (name, scheme) in [
        ("mixed_polygons.obj", Scheme::CatmullClark),
        ("cube_crease_semi.obj", Scheme::CatmullClark),
        ("cube_corner.obj", Scheme::CatmullClark),
        ("grid_wavy.obj", Scheme::CatmullClark),
        ("icosahedron_creases.obj", Scheme::Loop),
        ("fan_disk_crease.obj", Scheme::Loop),
        ("mixed_polygons.obj", Scheme::Bilinear),
    ] {
        let (cage, tags) = load(name);
        let a = SubdivSurface::new(cage.clone(), &tags, Options::new(scheme)).unwrap();
        let moved = Cage::from_parts(
            cage.source.clone(),
            cage.positions.iter().map(|&q| map(q)).collect(),
            cage.face_offsets().to_vec(),
            cage.face_indices().to_vec(),
        )
        .unwrap();
        let b = SubdivSurface::new(moved, &tags, Options::new(scheme)).unwrap();
        for v in 0..cage.vertex_count() {
            let expected = map(limit(&a, v).as_vec3()).as_dvec3();
            assert!(
                (limit(&b, v) - expected).length() < 1e-5,
                "{name} {scheme} vertex {v}"
            );
        }
    }
}

#[test]
fn symmetric_cages_give_symmetric_limits() {
    // Cube: every limit point is (±r, ±r, ±r) with the normal along it.
    let s = surface("cube.obj", Scheme::CatmullClark);
    let r = limit(&s, 0).x.abs();
    for l in s.limit_points().iter().flatten() {
        assert!((l.position.abs() - DVec3::splat(r)).length() < 1e-12);
        assert!((l.normal - l.position.normalize()).length() < 1e-12);
    }
    // Icosahedron under Loop: all limit points at one radius, normals radial.
    let s = surface("icosahedron.obj", Scheme::Loop);
    let r = limit(&s, 0).length();
    for l in s.limit_points().iter().flatten() {
        assert!((l.position.length() - r).abs() < 1e-6);
        assert!((l.normal - l.position.normalize()).length() < 1e-6);
    }
}

#[test]
fn planar_cages_stay_planar() {
    let planar_tris = {
        let (c, _) = load("grid_quads.obj");
        let mut faces = Vec::new();
        for f in c.faces() {
            faces.push(vec![f[0], f[1], f[2]]);
            faces.push(vec![f[0], f[2], f[3]]);
        }
        let positions: Vec<[f32; 3]> = c.positions.iter().map(|q| q.to_array()).collect();
        Cage::from_inline("planar triangles", &positions, &faces).unwrap()
    };
    let (quads, _) = load("grid_quads.obj");
    for (cage, scheme) in [
        (quads.clone(), Scheme::CatmullClark),
        (quads, Scheme::Bilinear),
        (planar_tris.clone(), Scheme::Loop),
        (planar_tris, Scheme::CatmullClark),
    ] {
        for boundary in ["edge-only", "edge-and-corner"] {
            let options = Options {
                boundary: Some(boundary.parse().unwrap()),
                ..Options::new(scheme)
            };
            let s = SubdivSurface::new(cage.clone(), &Tags::default(), options).unwrap();
            let mesh = s.uniform_limit_mesh(2);
            for (q, n) in mesh.positions.iter().zip(mesh.normals.as_ref().unwrap()) {
                assert!(q.z.abs() < 1e-6, "{scheme} {boundary}: {q}");
                assert!(
                    (*n - Vec3::Z).length() < 1e-5,
                    "{scheme} {boundary}: normal {n}"
                );
            }
        }
    }
}

#[test]
fn uniform_limit_mesh_counts_holes_and_winding() {
    let s = surface("cube.obj", Scheme::CatmullClark);
    let m = s.uniform_limit_mesh(2);
    assert_eq!(m.positions.len(), 98);
    assert_eq!(m.triangles.len(), 6 * 16 * 2);
    let s = surface("cube_hole.obj", Scheme::CatmullClark);
    assert_eq!(s.uniform_limit_mesh(2).triangles.len(), 5 * 16 * 2);
    for (name, scheme) in [
        ("cube.obj", Scheme::CatmullClark),
        ("torus_tris.obj", Scheme::Loop),
        ("mixed_polygons.obj", Scheme::CatmullClark),
        ("cube_crease_semi.obj", Scheme::CatmullClark),
    ] {
        let s = surface(name, scheme);
        let m = s.uniform_limit_mesh(3);
        let normals = m.normals.as_ref().unwrap();
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            let g = (b - a).cross(c - a).normalize();
            for &i in t {
                assert!(
                    normals[i as usize].dot(g) > 0.5,
                    "{name}: normal against winding"
                );
                assert!((normals[i as usize].length() - 1.0).abs() < 1e-5);
            }
        }
        // Every cage vertex's limit point is a vertex of the limit mesh.
        for l in s.limit_points().iter().flatten() {
            let q = l.position.as_vec3();
            assert!(
                m.positions.iter().any(|x| (*x - q).length() < 1e-6),
                "{name}"
            );
        }
    }
}

#[test]
fn loop_rejects_non_triangles_and_refined_topology_is_valid() {
    let (cage, tags) = load("cube.obj");
    let err = SubdivSurface::new(cage, &tags, Options::new(Scheme::Loop))
        .err()
        .unwrap();
    assert!(err.to_string().contains("face 0"), "{err}");
    assert_eq!(err.exit_code(), 2);
    let s = surface("mixed_polygons.obj", Scheme::CatmullClark);
    let (level, positions) = s.refine(2);
    assert_eq!(level.topo.vertex_count(), positions.len());
    let rebuilt = Topology::build(
        "check",
        level.topo.vertex_count(),
        level.topo.face_offsets().to_vec(),
        level.topo.face_indices().to_vec(),
    )
    .unwrap();
    assert_eq!(rebuilt.edge_count(), level.topo.edge_count());
}

#[test]
fn dart_limits_are_limits_of_refinement() {
    // The smooth limit mask applied after k uniform levels converges to the dart's limit
    // geometrically; limn's dart limit is that limit.
    use limn::subdiv::limit::limit_point;
    for (name, scheme, v) in [
        ("cube_dart.obj", Scheme::CatmullClark, 6u32),
        ("fan_disk_crease.obj", Scheme::Loop, 0),
        ("icosahedron_creases.obj", Scheme::Loop, 9),
    ] {
        let s = surface(name, scheme);
        let exact = limit(&s, v as usize);
        let errors: Vec<f64> = (0..5)
            .map(|k| {
                let (level, positions) = s.refine(k + s.stationary_level());
                let l = limit_point(&level, s.rules(), &positions, v).unwrap();
                (l.position - exact).length()
            })
            .collect();
        eprintln!("{name}: {errors:?}");
        for k in 1..errors.len() {
            assert!(errors[k] < 0.75 * errors[k - 1], "{name}: {errors:?}");
        }
        assert!(errors[4] < 0.2 * errors[0]);
    }
}
