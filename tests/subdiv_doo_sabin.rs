//! Doo–Sabin: against CGAL 5.5's `DooSabin_subdivision` (refs/cgal/data, made by
//! refs/cgal/generate.sh) on closed cages to 1e-6 of the bounding-box diagonal, and
//! against closed forms: the biquadratic B-spline on a regular grid, invariant face
//! centroids, Chaikin boundaries and creases, affine invariance, symmetry, planarity.
//!
//! CGAL is compared on closed cages only: at a boundary CGAL keeps the interior corner
//! mask and drops the boundary E- and V-faces (the surface shrinks away from the cage
//! boundary); limn follows Chaikin along the boundary (docs/creases-and-boundaries.md).

use glam::{DVec3, Vec3};
use limn::mesh::{BoundaryMode, Cage, Tags};
use limn::subdiv::crease::Rule;
use limn::subdiv::{Options, Scheme, SubdivSurface};

mod subdiv_support;
use subdiv_support::{assert_same_point_set, diagonal};

const CAGES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cages");

fn load(name: &str) -> (Cage, Tags) {
    Cage::from_obj(format!("{CAGES}/{name}.obj")).unwrap()
}

fn surface(cage: Cage, tags: &Tags) -> SubdivSurface {
    SubdivSurface::new(cage, tags, Options::new(Scheme::DooSabin)).unwrap()
}

struct Refined {
    positions: Vec<DVec3>,
    faces: Vec<Vec<usize>>,
}

fn parse_cgal(text: &str) -> Vec<Refined> {
    let mut lines = text.lines();
    let mut out = Vec::new();
    while let Some(header) = lines.next() {
        let w: Vec<&str> = header.split_whitespace().collect();
        let (nv, nf): (usize, usize) = (w[3].parse().unwrap(), w[5].parse().unwrap());
        let positions = (0..nv)
            .map(|_| {
                let c: Vec<f64> = lines
                    .next()
                    .unwrap()
                    .split_whitespace()
                    .map(|x| x.parse().unwrap())
                    .collect();
                DVec3::new(c[0], c[1], c[2])
            })
            .collect();
        let faces = (0..nf)
            .map(|_| {
                let c: Vec<usize> = lines
                    .next()
                    .unwrap()
                    .split_whitespace()
                    .map(|x| x.parse().unwrap())
                    .collect();
                c[1..].to_vec()
            })
            .collect();
        out.push(Refined { positions, faces });
    }
    out
}

fn centroids(positions: &[DVec3], faces: &[Vec<usize>]) -> Vec<DVec3> {
    faces
        .iter()
        .map(|f| f.iter().map(|&v| positions[v]).sum::<DVec3>() / f.len() as f64)
        .collect()
}

fn sorted_sizes(faces: &[Vec<usize>]) -> Vec<usize> {
    let mut s: Vec<usize> = faces.iter().map(|f| f.len()).collect();
    s.sort_unstable();
    s
}

fn limn_faces(level: &limn::subdiv::level::Level) -> Vec<Vec<usize>> {
    (0..level.topo.face_count())
        .map(|f| level.topo.face(f).iter().map(|&v| v as usize).collect())
        .collect()
}

#[test]
fn matches_cgal_on_closed_cages() {
    let names = [
        "cube",
        "tetrahedron",
        "icosahedron",
        "torus_quads",
        "torus_tris",
        "mixed_polygons",
        "high_valence",
    ];
    for name in names {
        let path = format!("{}/refs/cgal/data/{name}.txt", env!("CARGO_MANIFEST_DIR"));
        let refs = parse_cgal(&std::fs::read_to_string(path).unwrap());
        let (cage, tags) = load(name);
        let diag = diagonal(
            &cage
                .positions
                .iter()
                .map(|p| p.as_dvec3())
                .collect::<Vec<_>>(),
        );
        let s = surface(cage, &tags);
        for (i, r) in refs.iter().enumerate() {
            let level = i + 1;
            let (refined, positions) = s.refine(level);
            let what = format!("{name} level {level}");
            let faces = limn_faces(&refined);
            assert_eq!(faces.len(), r.faces.len(), "{what}: face count");
            assert_eq!(
                sorted_sizes(&faces),
                sorted_sizes(&r.faces),
                "{what}: face sizes"
            );
            assert_same_point_set(&positions, &r.positions, 1e-6 * diag, &what);
            // Connectivity: the face centroids agree as well.
            assert_same_point_set(
                &centroids(&positions, &faces),
                &centroids(&r.positions, &r.faces),
                1e-6 * diag,
                &format!("{what} face centroids"),
            );
        }
    }
}

#[test]
fn corner_weights_are_doo_sabin_and_cgal_quad_mask() {
    use limn::subdiv::doo_sabin::corner_weight;
    // Quads: 9/16, 3/16, 1/16, 3/16 (CGAL's special case is the general formula at n = 4).
    let quad: Vec<f64> = (0..4).map(|k| corner_weight(4, k)).collect();
    for (w, x) in quad.iter().zip([9.0, 3.0, 1.0, 3.0]) {
        assert!((w - x / 16.0).abs() < 1e-15);
    }
    for n in 3..12 {
        let sum: f64 = (0..n).map(|k| corner_weight(n, k)).sum();
        assert!((sum - 1.0).abs() < 1e-14, "n = {n}: weights sum to {sum}");
    }
}

#[test]
fn face_centroids_are_invariant_and_are_limit_points() {
    for name in ["mixed_polygons", "high_valence", "icosahedron"] {
        let (cage, tags) = load(name);
        let s = surface(cage, &tags);
        // Each cage vertex's limit point is the centroid of its level-1 V-face, and a
        // face with exactly that centroid survives at every deeper level.
        let (l3, p3) = s.refine(3);
        let deep = centroids(&p3, &limn_faces(&l3));
        for (v, limit) in s.limit_points().iter().enumerate() {
            let p = limit.unwrap().position;
            let d = deep
                .iter()
                .map(|c| (*c - p).length())
                .fold(f64::INFINITY, f64::min);
            assert!(
                d < 1e-12,
                "{name}: vertex {v} limit {p} is {d} from every level-3 centroid"
            );
        }
        // The F-faces come first: face f of level 1 has the centroid of cage face f.
        let (l1, p1) = s.refine(1);
        let base = s.base_level();
        for f in 0..base.topo.face_count() {
            let c0: DVec3 = base
                .topo
                .face(f)
                .iter()
                .map(|&v| s.base_positions()[v as usize])
                .sum::<DVec3>()
                / base.topo.face_size(f) as f64;
            let face = l1.topo.face(f);
            let c1 = face.iter().map(|&v| p1[v as usize]).sum::<DVec3>() / face.len() as f64;
            assert!((c0 - c1).length() < 1e-13, "{name}: face {f}");
        }
    }
}

/// A regular quad grid over a wavy height field (open; vertices away from the boundary
/// see only interior faces).
fn wavy_grid(n: usize) -> (Cage, Vec<DVec3>) {
    let mut positions = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f32, j as f32);
            let z = (0.7 * x).sin() * (0.4 * y + 0.3).cos() + 0.05 * x * y;
            positions.push([x + 0.1 * (0.5 * y).sin(), y, z]);
        }
    }
    let mut faces = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = (j * n + i) as u32;
            faces.push(vec![v, v + 1, v + 1 + n as u32, v + n as u32]);
        }
    }
    let cage = Cage::from_inline("wavy grid", &positions, &faces).unwrap();
    let p = cage.positions.iter().map(|p| p.as_dvec3()).collect();
    (cage, p)
}

#[test]
fn regular_grid_limit_is_the_biquadratic_bspline() {
    let n = 7;
    let (cage, p) = wavy_grid(n);
    let s = surface(cage, &Tags::default());
    let b = [0.125, 0.75, 0.125];
    let d = [-0.5, 0.0, 0.5];
    for j in 1..n - 1 {
        for i in 1..n - 1 {
            // The tensor quadratic B-spline at the centre of control point (i, j)'s span.
            let (mut pos, mut du, mut dv) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
            for (b_j, (wj, dj)) in b.iter().zip(d).enumerate() {
                for (b_i, (wi, di)) in b.iter().zip(d).enumerate() {
                    let q = p[(j + b_j - 1) * n + i + b_i - 1];
                    pos += wi * wj * q;
                    du += di * wj * q;
                    dv += wi * dj * q;
                }
            }
            let limit = s.limit_points()[j * n + i].unwrap();
            assert!((limit.position - pos).length() < 1e-12, "vertex ({i}, {j})");
            let normal = du.cross(dv).normalize();
            assert!(
                limit.normal.dot(normal) > 1.0 - 1e-12,
                "vertex ({i}, {j}): normal {} vs B-spline {normal}",
                limit.normal
            );
        }
    }
}

/// For each cage vertex, the angle between its limit normal and the tangent plane of
/// the refined surface around its limit point at `depth`: the level-`depth` face whose
/// centroid is the limit point has vertices whose limit points lie on the surface close
/// around it; their fan gives the plane (to O(size of that face)).
fn normal_errors(s: &SubdivSurface, depth: usize) -> Vec<f64> {
    let (level, p) = s.refine(depth);
    let deep = limn::subdiv::doo_sabin::limit_points(&level, &p);
    let centre = |f: usize| {
        let face = level.topo.face(f);
        face.iter().map(|&u| p[u as usize]).sum::<DVec3>() / face.len() as f64
    };
    s.limit_points()
        .iter()
        .map(|limit| {
            let limit = limit.unwrap();
            let f = (0..level.topo.face_count())
                .min_by(|&a, &b| {
                    let d = |f| (centre(f) - limit.position).length();
                    d(a).total_cmp(&d(b))
                })
                .unwrap();
            let ring: Vec<DVec3> = level
                .topo
                .face(f)
                .iter()
                .map(|&u| deep[u as usize].unwrap().position - limit.position)
                .collect();
            let estimate = (0..ring.len())
                .map(|i| ring[i].cross(ring[(i + 1) % ring.len()]))
                .sum::<DVec3>()
                .normalize();
            limit.normal.dot(estimate).clamp(-1.0, 1.0).acos()
        })
        .collect()
}

#[test]
fn limit_normals_match_a_deeply_refined_surface() {
    // Perturbed so that no normal is fixed by symmetry.
    let (mut cage, tags) = load("mixed_polygons");
    for (i, p) in cage.positions.iter_mut().enumerate() {
        *p += 0.15
            * Vec3::new(
                (i as f32).sin(),
                (1.7 * i as f32).cos(),
                (2.3 * i as f32).sin(),
            );
    }
    let s = surface(cage, &tags);
    // The estimate's error halves with every level (it is O(face size)), so the
    // estimates converge to the limit normals: measured 0.0082 rad at level 4 and
    // 0.0041 at level 5 for the worst vertex.
    let (e4, e5) = (normal_errors(&s, 4), normal_errors(&s, 5));
    for (v, (a, b)) in e4.iter().zip(&e5).enumerate() {
        assert!(
            *b < 0.006,
            "vertex {v}: normal off the refined surface by {b} rad"
        );
        assert!(
            *b < 0.6 * a + 1e-5,
            "vertex {v}: the estimate does not converge to the normal ({a} → {b})"
        );
    }
}

fn affine(p: DVec3) -> DVec3 {
    DVec3::new(
        2.0 * p.x + 0.3 * p.y - 1.0,
        0.5 * p.y + 0.2 * p.z + 4.0,
        -p.x + 0.7 * p.z + 0.1 * p.y,
    )
}

#[test]
fn refinement_and_limits_are_affine_invariant() {
    for name in [
        "mixed_polygons",
        "cube_crease_semi",
        "grid_wavy_edge_only",
        "cube_corner",
    ] {
        let (cage, tags) = load(name);
        let mut moved = cage.clone();
        for p in &mut moved.positions {
            *p = affine(p.as_dvec3()).as_vec3();
        }
        let (a, b) = (surface(cage, &tags), surface(moved, &tags));
        let (_, pa) = a.refine(2);
        let (_, pb) = b.refine(2);
        for (x, y) in pa.iter().zip(&pb) {
            assert!((affine(*x) - *y).length() < 1e-4, "{name}: {x} → {y}");
        }
        for (x, y) in a.limit_points().iter().zip(b.limit_points()) {
            let (x, y) = (x.unwrap().position, y.unwrap().position);
            assert!((affine(x) - y).length() < 1e-4, "{name}: limit {x} → {y}");
        }
    }
}

#[test]
fn symmetric_cages_give_symmetric_results() {
    // The cube is symmetric under every coordinate mirror, the creased cube under x ↦ −x.
    for (name, mirrors) in [
        ("cube", vec![0usize, 1, 2]),
        ("cube_crease_sharp", vec![0, 1]),
    ] {
        let (cage, tags) = load(name);
        let s = surface(cage, &tags);
        let (_, p) = s.refine(2);
        for axis in mirrors {
            let mirrored: Vec<DVec3> = p
                .iter()
                .map(|q| {
                    let mut m = *q;
                    m[axis] = -m[axis];
                    m
                })
                .collect();
            assert_same_point_set(&p, &mirrored, 1e-12, &format!("{name} mirror {axis}"));
        }
    }
}

#[test]
fn planar_cages_stay_planar() {
    // grid_tris flattened: triangles, valence-2 to 6 and boundaries.
    for name in ["grid_quads", "grid_tris"] {
        let (mut cage, tags) = load(name);
        for p in &mut cage.positions {
            p.z = 0.0;
        }
        let s = surface(cage, &tags);
        let mesh = s.uniform_limit_mesh(2);
        for (p, n) in mesh.positions.iter().zip(mesh.normals.as_ref().unwrap()) {
            assert!(p.z.abs() < 1e-6, "{name}: {p} left the plane");
            assert!(n.z.abs() > 1.0 - 1e-5, "{name}: normal {n}");
        }
    }
}

/// Boundary loop of a level (vertex ids in order) from its boundary edges.
fn boundary_positions(level: &limn::subdiv::level::Level, p: &[DVec3]) -> Vec<DVec3> {
    let t = &level.topo;
    (0..t.vertex_count() as u32)
        .filter(|&v| t.is_boundary_vertex(v))
        .map(|v| p[v as usize])
        .collect()
}

#[test]
fn edge_only_boundary_is_chaikin_of_the_boundary_polygon() {
    let (cage, tags) = load("grid_wavy");
    let mut options = Options::new(Scheme::DooSabin);
    options.boundary = Some(BoundaryMode::EdgeOnly);
    let s = SubdivSurface::new(cage, &tags, options).unwrap();
    let base = s.base_level();
    let p0 = s.base_positions();
    let mut chaikin = Vec::new();
    for e in 0..base.topo.edge_count() as u32 {
        if base.topo.is_boundary_edge(e) {
            let [a, b] = base.topo.edge_vertices(e).map(|v| p0[v as usize]);
            chaikin.push(0.75 * a + 0.25 * b);
            chaikin.push(0.25 * a + 0.75 * b);
        }
    }
    let (l1, p1) = s.refine(1);
    assert_same_point_set(&boundary_positions(&l1, &p1), &chaikin, 1e-12, "boundary");
}

#[test]
fn pinned_corners_end_the_boundary_as_clamped_quadratic_bsplines() {
    // Edge-and-corner (the default): valence-2 corners stay, and the boundary point of an
    // edge next to a corner is the edge's midpoint.
    let (cage, tags) = load("grid_quads");
    let s = surface(cage, &tags);
    let base = s.base_level();
    let p0 = s.base_positions();
    let mut expected = Vec::new();
    for e in 0..base.topo.edge_count() as u32 {
        if !base.topo.is_boundary_edge(e) {
            continue;
        }
        let [a, b] = base.topo.edge_vertices(e);
        for (v, w) in [(a, b), (b, a)] {
            let (pv, pw) = (p0[v as usize], p0[w as usize]);
            let point = if base.rule[v as usize] == Rule::Corner {
                pv
            } else if base.rule[w as usize] == Rule::Corner {
                0.5 * (pv + pw)
            } else {
                0.75 * pv + 0.25 * pw
            };
            if !expected
                .iter()
                .any(|q: &DVec3| (*q - point).length() < 1e-12)
            {
                expected.push(point);
            }
        }
    }
    let (l1, p1) = s.refine(1);
    assert_same_point_set(&boundary_positions(&l1, &p1), &expected, 1e-12, "boundary");
    for corner in [0usize, 4, 20, 24] {
        assert_eq!(s.limit_points()[corner].unwrap().position, p0[corner]);
    }
}

#[test]
fn sharp_crease_limit_is_the_quadratic_bspline_of_the_crease_polygon() {
    // The top loop (±1, ±1, 1) of the cube is infinitely sharp. The closed quadratic
    // B-spline of that square, on the arc around corner (1, 1) from (1, 0) to (0, 1):
    // x = 1 − t², y = 2t − t².
    let (cage, tags) = load("cube_crease_sharp");
    let s = surface(cage, &tags);
    let (level, limits) = s.limits_of_level(3);
    let mut on_crease = 0;
    for (v, l) in limits.iter().enumerate() {
        let l = l.unwrap();
        if level.rule[v] != Rule::Crease {
            continue;
        }
        on_crease += 1;
        let p = l.position;
        assert!(
            (p.z - 1.0).abs() < 1e-12,
            "crease point {p} left the plane z = 1"
        );
        let (x, y) = (p.x.abs(), p.y.abs());
        let t = 1.0 - (1.0 - y).max(0.0).sqrt();
        assert!(
            (x - (1.0 - t * t)).abs() < 1e-12,
            "crease point {p} is off the B-spline"
        );
    }
    assert_eq!(on_crease, 4 * 2usize.pow(3), "crease vertices at level 3");
}

#[test]
fn semi_sharp_creases_are_sharp_while_the_sharpness_lasts() {
    // Sharpness 2 follows the sharp rules for two levels (the second blends with weight
    // min(1, 1) = 1), then the surfaces part.
    let text = std::fs::read_to_string(format!("{CAGES}/cube_crease_sharp.obj")).unwrap();
    let dir = std::env::temp_dir().join("limn_ds_semi");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cube_s2.obj");
    std::fs::write(&path, text.replace("4 inf", "4 2")).unwrap();
    let (semi_cage, semi_tags) = Cage::from_obj(&path).unwrap();
    let (sharp_cage, sharp_tags) = load("cube_crease_sharp");
    let (semi, sharp) = (
        surface(semi_cage, &semi_tags),
        surface(sharp_cage, &sharp_tags),
    );
    let (_, a) = semi.refine(2);
    let (_, b) = sharp.refine(2);
    assert_same_point_set(&a, &b, 1e-12, "levels 1-2");
    let (_, a) = semi.refine(3);
    let (_, b) = sharp.refine(3);
    let moved = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| (**x - **y).length() > 1e-3)
        .count();
    assert!(moved > 0, "sharpness 2 must decay to smooth at level 3");
}

#[test]
fn uniform_limit_mesh_is_closed_and_on_the_limit_surface() {
    // Closed cages, with creases, corners and darts: every undirected edge used twice
    // (by position: vertices on sharp features have one copy per side, with its normal).
    for name in [
        "mixed_polygons",
        "cube_crease_sharp",
        "cube_corner",
        "cube_dart",
        "cube_crease_semi",
    ] {
        let (cage, tags) = load(name);
        let mesh = surface(cage, &tags).uniform_limit_mesh(2);
        let key = |i: u32| mesh.positions[i as usize].to_array().map(f32::to_bits);
        let mut edges = std::collections::HashMap::new();
        for t in &mesh.triangles {
            for i in 0..3 {
                let (a, b) = (key(t[i]), key(t[(i + 1) % 3]));
                *edges
                    .entry(if a < b { (a, b) } else { (b, a) })
                    .or_insert(0) += 1;
            }
        }
        assert!(
            edges.values().all(|&c| c == 2),
            "{name}: the limit mesh is not closed"
        );
    }
    // The flat top of the creased cube keeps the up normal right to its crease.
    let (cage, tags) = load("cube_crease_sharp");
    let mesh = surface(cage, &tags).uniform_limit_mesh(3);
    let normals = mesh.normals.as_ref().unwrap();
    let mut top = 0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        if (b - a).cross(c - a).normalize().z > 0.999 && a.z > 0.999 {
            top += 1;
            for &i in t {
                assert!(
                    normals[i as usize].z > 0.999,
                    "top normal {}",
                    normals[i as usize]
                );
            }
        }
    }
    assert!(top >= 32, "{top} top triangles");
    let (cage, tags) = load("mixed_polygons");
    let s = surface(cage, &tags);
    let mesh = s.uniform_limit_mesh(2);
    // Every vertex is a face centroid of the level-3 mesh (a limit point).
    let (l3, p3) = s.refine(3);
    let deep = centroids(&p3, &limn_faces(&l3));
    for p in &mesh.positions {
        let p = p.as_dvec3();
        let d = deep
            .iter()
            .map(|c| (*c - p).length())
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-5, "limit-mesh vertex {p} is not a limit point ({d})");
    }
    assert_eq!(mesh.params.as_ref().unwrap().len(), mesh.positions.len());
}

#[test]
fn every_cage_in_the_corpus_refines_to_a_finite_limit_mesh() {
    let mut names: Vec<String> = std::fs::read_dir(CAGES)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "obj").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    assert!(names.len() > 20);
    for name in names {
        let (cage, tags) = load(&name);
        let s = surface(cage, &tags);
        for level in 0..3 {
            let mesh = s.uniform_limit_mesh(level);
            assert!(
                !mesh.triangles.is_empty() || name.contains("none"),
                "{name}: empty at level {level}"
            );
            let normals = mesh.normals.as_ref().unwrap();
            for (p, n) in mesh.positions.iter().zip(normals) {
                assert!(p.is_finite(), "{name} level {level}: position {p}");
                assert!(
                    (n.length() - 1.0).abs() < 1e-4,
                    "{name} level {level}: normal {n} at {p}"
                );
            }
        }
    }
}

#[test]
fn primal_split_with_doo_sabin_rules_gives_the_child_face_centroids() {
    // `DooSabin` as `Rules` (face, edge and vertex points = F, E and V-face centroids)
    // through the primal quad split: the points are the centroids of the Doo–Sabin
    // child faces, all limit points.
    use limn::mesh::CreaseMethod;
    use limn::subdiv::doo_sabin::DooSabin;
    let (cage, tags) = load("mixed_polygons");
    let s = surface(cage, &tags);
    let (_, stencils) = s
        .base_level()
        .refine(&DooSabin, CreaseMethod::Uniform, "mixed_polygons")
        .unwrap();
    let primal = stencils.apply(s.base_positions());
    let (l1, p1) = s.refine(1);
    assert_same_point_set(
        &primal,
        &centroids(&p1, &limn_faces(&l1)),
        1e-12,
        "centroids",
    );
}

#[test]
fn fractional_sharpness_blends_chaikin_with_the_smooth_corner_points() {
    // Sharpness 0.5 decays to 0 at level 1: each crease point is ½ Chaikin's ¾v + ¼w and
    // ½ the mean of the two smooth Doo–Sabin corner points it replaces.
    use limn::subdiv::doo_sabin::corner_mask;
    let text = std::fs::read_to_string(format!("{CAGES}/cube_crease_sharp.obj")).unwrap();
    let dir = std::env::temp_dir().join("limn_ds_fractional");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cube_half.obj");
    std::fs::write(&path, text.replace("4 inf", "4 0.5")).unwrap();
    let (cage, tags) = Cage::from_obj(&path).unwrap();
    let s = surface(cage, &tags);
    let base = s.base_level();
    let t = &base.topo;
    let p0 = s.base_positions();
    let mut expected = Vec::new();
    for e in 0..t.edge_count() as u32 {
        if base.edge_sharpness[e as usize] == 0.0 {
            continue;
        }
        for v in t.edge_vertices(e) {
            let w = t.other_vertex(e, v);
            let chaikin = 0.75 * p0[v as usize] + 0.25 * p0[w as usize];
            let mut smooth = DVec3::ZERO;
            for h in t.edge_half_edges(e) {
                let h = if t.half_edge(h).origin == v {
                    h
                } else {
                    t.next(h)
                };
                let mut mask = Vec::new();
                corner_mask(t, h, &mut mask);
                smooth += 0.5
                    * mask
                        .iter()
                        .map(|&(u, wt)| wt * p0[u as usize])
                        .sum::<DVec3>();
            }
            expected.push(0.5 * chaikin + 0.5 * smooth);
        }
    }
    assert_eq!(expected.len(), 8);
    let (_, p1) = s.refine(1);
    for q in &expected {
        let d = p1
            .iter()
            .map(|p| (*p - *q).length())
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-12, "blended crease point {q} missing ({d})");
    }
}
