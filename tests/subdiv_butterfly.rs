//! Modified butterfly: against OpenMesh 9's `ModifiedButterflyT` (refs/openmesh/data, made
//! by refs/openmesh/generate.sh) to 1e-6 of the bounding-box diagonal on closed and open
//! triangle cages, and against closed forms: interpolation, cubic reproduction of the
//! regular 8-point and boundary 4-point rules, t = 0 midpoint splitting, affine
//! invariance, and limit normals against a deeply refined mesh.
//!
//! Deliberate difference: OpenMesh runs the 4-point rule around the whole boundary loop,
//! through valence-2 corners; limn does so in the edge-only boundary mode, which the open
//! cages are compared in. In the default edge-and-corner mode those corners end the
//! boundary curve (the missing point is reflected, 2a − b).

use glam::{DVec3, Vec3};
use limn::mesh::{BoundaryMode, Cage, Tags};
use limn::subdiv::{Options, Scheme, SubdivSurface};

mod subdiv_support;
use subdiv_support::{assert_same_point_set, diagonal};

const CAGES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cages");

fn load(name: &str) -> (Cage, Tags) {
    Cage::from_obj(format!("{CAGES}/{name}.obj")).unwrap()
}

fn butterfly(tension: f32, boundary: Option<BoundaryMode>) -> Options {
    let mut o = Options::new(Scheme::Butterfly);
    o.butterfly_tension = tension;
    o.boundary = boundary;
    o
}

fn parse_levels(text: &str) -> Vec<(Vec<DVec3>, usize)> {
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
        for _ in 0..nf {
            lines.next();
        }
        out.push((positions, nf));
    }
    out
}

#[test]
fn matches_openmesh_modified_butterfly() {
    for name in [
        "tetrahedron",
        "icosahedron",
        "torus_tris",
        "grid_tris",
        "fan_disk",
        "icosahedron_open",
    ] {
        let path = format!(
            "{}/refs/openmesh/data/{name}.txt",
            env!("CARGO_MANIFEST_DIR")
        );
        let refs = parse_levels(&std::fs::read_to_string(path).unwrap());
        let (cage, tags) = load(name);
        let diag = diagonal(
            &cage
                .positions
                .iter()
                .map(|p| p.as_dvec3())
                .collect::<Vec<_>>(),
        );
        let s = SubdivSurface::new(cage, &tags, butterfly(0.125, Some(BoundaryMode::EdgeOnly)))
            .unwrap();
        for (i, (positions, faces)) in refs.iter().enumerate() {
            let (level, ours) = s.refine(i + 1);
            let what = format!("{name} level {}", i + 1);
            assert_eq!(level.topo.face_count(), *faces, "{what}: faces");
            assert_same_point_set(&ours, positions, 1e-6 * diag, &what);
        }
    }
}

#[test]
fn extraordinary_weights_are_zorins() {
    use limn::subdiv::butterfly::extraordinary_weight as s;
    assert_eq!(
        [s(3, 0), s(3, 1), s(3, 2)],
        [5.0 / 12.0, -1.0 / 12.0, -1.0 / 12.0]
    );
    assert_eq!(
        [s(4, 0), s(4, 1), s(4, 2), s(4, 3)],
        [0.375, 0.0, -0.125, 0.0]
    );
    for k in 3..16 {
        // With the centre's ¾ the mask is affine; its ring Fourier mode 1 has weight ½.
        let sum: f64 = (0..k).map(|j| s(k, j)).sum();
        assert!((sum - 0.25).abs() < 1e-14, "K = {k}");
        let mode1: f64 = (0..k)
            .map(|j| s(k, j) * (2.0 * std::f64::consts::PI * j as f64 / k as f64).cos())
            .sum();
        assert!((mode1 - 0.5).abs() < 1e-14, "K = {k}: mode 1 = {mode1}");
    }
}

#[test]
fn cage_vertices_are_interpolated() {
    for name in [
        "icosahedron",
        "icosahedron_creases",
        "fan_disk",
        "grid_tris",
    ] {
        let (cage, tags) = load(name);
        let p0: Vec<DVec3> = cage.positions.iter().map(|p| p.as_dvec3()).collect();
        let s = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
        let (_, p) = s.refine(3);
        assert_eq!(
            &p[..p0.len()],
            &p0[..],
            "{name}: refined cage vertices moved"
        );
        for (v, l) in s.limit_points().iter().enumerate() {
            assert_eq!(l.unwrap().position, p0[v], "{name}: limit of vertex {v}");
        }
    }
}

#[test]
fn zero_tension_is_midpoint_subdivision() {
    let (cage, tags) = load("icosahedron_creases");
    let s = SubdivSurface::new(cage, &tags, butterfly(0.0, None)).unwrap();
    let (l1, p1) = s.refine(1);
    let base = s.base_level();
    let p0 = s.base_positions();
    let nv = base.topo.vertex_count();
    for e in 0..base.topo.edge_count() as u32 {
        let [a, b] = base.topo.edge_vertices(e);
        let mid = 0.5 * (p0[a as usize] + p0[b as usize]);
        assert!((p1[nv + e as usize] - mid).length() < 1e-12, "edge {e}");
    }
    assert_eq!(l1.topo.face_count(), 4 * base.topo.face_count());
}

#[test]
fn tension_scales_the_deviation_from_the_midpoint() {
    let (cage, tags) = load("icosahedron_open");
    let run = |t: f32| {
        let s = SubdivSurface::new(cage.clone(), &tags, butterfly(t, None)).unwrap();
        s.refine(1).1
    };
    let (mid, classic, half) = (run(0.0), run(0.125), run(0.0625));
    for i in 0..mid.len() {
        let expect = mid[i] + 0.5 * (classic[i] - mid[i]);
        assert!((half[i] - expect).length() < 1e-6, "vertex {i}");
    }
}

/// A regular triangulated grid (interior valence 6) over z = a cubic in (x, y).
fn cubic(x: f64, y: f64) -> f64 {
    0.05 * x * x * x - 0.1 * x * x * y + 0.07 * y * y * y + 0.2 * x * y - 0.3 * x + 0.1
}

fn cubic_grid(n: usize) -> Cage {
    let mut positions = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f64 - 3.0, j as f64 - 3.0);
            positions.push([x as f32, y as f32, cubic(x, y) as f32]);
        }
    }
    let mut faces = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = (j * n + i) as u32;
            let n = n as u32;
            faces.push(vec![v, v + 1, v + n + 1]);
            faces.push(vec![v, v + n + 1, v + n]);
        }
    }
    Cage::from_inline("cubic grid", &positions, &faces).unwrap()
}

#[test]
fn regular_rules_reproduce_cubics() {
    // The 8-point butterfly (w = 1/16) and the 4-point rule reproduce cubic polynomials:
    // an edge point whose whole stencil is regular lies on z = cubic(x, y) exactly.
    let n = 8;
    let cage = cubic_grid(n);
    let s = SubdivSurface::new(
        cage,
        &Tags::default(),
        butterfly(0.125, Some(BoundaryMode::EdgeOnly)),
    )
    .unwrap();
    let (_, p1) = s.refine(1);
    let base = s.base_level();
    let t = &base.topo;
    let p0 = s.base_positions();
    let nv = t.vertex_count();
    let (mut interior, mut boundary) = (0, 0);
    for e in 0..t.edge_count() as u32 {
        let [a, b] = t.edge_vertices(e);
        let stencil_regular = if t.is_boundary_edge(e) {
            // The 4-point stencil runs along one straight side of the grid.
            let (pa, pb) = (p0[a as usize], p0[b as usize]);
            let dir = pb - pa;
            let side_a = pa - dir;
            let side_b = pb + dir;
            let inside = |q: DVec3| (-3.0..=4.0).contains(&q.x) && (-3.0..=4.0).contains(&q.y);
            inside(side_a) && inside(side_b)
        } else {
            [a, b].iter().all(|&v| !t.is_boundary_vertex(v))
                && t.edge_half_edges(e).iter().all(|&h| {
                    let f = t.half_edge(h).face as usize;
                    t.face_edges(f).all(|x| !t.is_boundary_edge(x))
                })
        };
        if !stencil_regular {
            continue;
        }
        if t.is_boundary_edge(e) {
            boundary += 1;
        } else {
            interior += 1;
        }
        let q = p1[nv + e as usize];
        let err = (q.z - cubic(q.x, q.y)).abs();
        assert!(
            err < 1e-5,
            "edge {e} ({a}, {b}): point {q} is {err} off the cubic"
        );
    }
    assert!(
        interior > 50 && boundary > 8,
        "checked {interior} interior and {boundary} boundary edges"
    );
}

#[test]
fn sharp_crease_follows_the_four_point_curve() {
    // An infinitely sharp straight row across the cubic grid: its edge points lie on the
    // cubic (the 4-point rule along the crease reproduces cubics).
    let n = 8;
    let cage = cubic_grid(n);
    let mut tags = Tags::default();
    let row: Vec<u32> = (0..n as u32).map(|i| 3 * n as u32 + i).collect();
    tags.add_crease(row.clone(), f32::INFINITY, "test");
    let s =
        SubdivSurface::new(cage, &tags, butterfly(0.125, Some(BoundaryMode::EdgeOnly))).unwrap();
    let (_, p1) = s.refine(1);
    let t = &s.base_level().topo;
    let nv = t.vertex_count();
    for pair in row.windows(4) {
        let e = t.find_edge(pair[1], pair[2]).unwrap();
        let q = p1[nv + e as usize];
        assert!((q.z - cubic(q.x, q.y)).abs() < 1e-5, "crease edge {e}: {q}");
    }
}

#[test]
fn non_triangle_faces_are_an_error_naming_the_face() {
    let (cage, tags) = load("mixed_polygons");
    let err = SubdivSurface::new(cage, &tags, butterfly(0.125, None))
        .err()
        .expect("butterfly on polygons must fail")
        .to_string();
    assert!(err.contains("face ") && err.contains("triangles"), "{err}");
    assert!(err.contains("mixed_polygons"), "{err}");
}

#[test]
fn refinement_is_affine_invariant() {
    let map = |p: DVec3| {
        DVec3::new(
            2.0 * p.x + 0.3 * p.y - 1.0,
            0.5 * p.y + 0.2 * p.z + 4.0,
            -p.x + 0.7 * p.z,
        )
    };
    for name in ["icosahedron_open", "icosahedron_creases", "fan_disk"] {
        let (cage, tags) = load(name);
        let mut moved = cage.clone();
        for p in &mut moved.positions {
            *p = map(p.as_dvec3()).as_vec3();
        }
        let a = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
        let b = SubdivSurface::new(moved, &tags, butterfly(0.125, None)).unwrap();
        let (_, pa) = a.refine(2);
        let (_, pb) = b.refine(2);
        for (x, y) in pa.iter().zip(&pb) {
            assert!((map(*x) - *y).length() < 1e-4, "{name}: {x} → {y}");
        }
    }
}

/// Angle between each cage vertex's limit normal and the normal of its one-ring fan at
/// refinement level `depth` (the ring shrinks by ½ per level).
fn normal_errors(s: &SubdivSurface, depth: usize) -> Vec<f64> {
    let (level, p) = s.refine(depth);
    let t = &level.topo;
    s.limit_points()
        .iter()
        .enumerate()
        .map(|(v, l)| {
            let l = l.unwrap();
            let c = p[v];
            let estimate = t
                .vertex_ring(v as u32)
                .iter()
                .map(|&h| {
                    (p[t.dest(h) as usize] - c).cross(p[t.half_edge(t.prev(h)).origin as usize] - c)
                })
                .sum::<DVec3>()
                .normalize();
            l.normal.dot(estimate).clamp(-1.0, 1.0).acos()
        })
        .collect()
}

#[test]
fn limit_normals_match_a_deeply_refined_mesh() {
    // Extraordinary vertices (valence 5, perturbed icosahedron): the one-ring tangent
    // masks are exact, so the refined fan's normal converges to them (error halving).
    let (mut cage, tags) = load("icosahedron");
    for (i, p) in cage.positions.iter_mut().enumerate() {
        *p *= 1.0 + 0.15 * (1.3 * i as f32).sin();
        *p += 0.1 * Vec3::new((i as f32).cos(), (2.1 * i as f32).sin(), 0.0);
    }
    let s = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
    let (e4, e5) = (normal_errors(&s, 4), normal_errors(&s, 5));
    for (v, (a, b)) in e4.iter().zip(&e5).enumerate() {
        assert!(
            *b < 0.01,
            "vertex {v}: limit normal off the refined mesh by {b} rad"
        );
        assert!(
            *b < 0.65 * a + 1e-5,
            "vertex {v}: no convergence ({a} → {b})"
        );
    }
    // Regular vertices (perturbed torus, every vertex valence 6): the masks are the left
    // eigenvectors of the subdivision matrix on the 4-ring (the butterfly stencils reach
    // past the one-ring), so here too the refined fan converges to them. (The one-ring
    // cos/sin masks stall at 0.025 rad on this cage.)
    let (mut cage, tags) = load("torus_tris");
    for (i, p) in cage.positions.iter_mut().enumerate() {
        *p += 0.05
            * Vec3::new(
                (1.1 * i as f32).sin(),
                (0.7 * i as f32).cos(),
                (1.9 * i as f32).sin(),
            );
    }
    let s = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
    let (e4, e5) = (normal_errors(&s, 4), normal_errors(&s, 5));
    for (v, (a, b)) in e4.iter().zip(&e5).enumerate() {
        assert!(
            *b < 0.01,
            "regular vertex {v}: limit normal off the refined mesh by {b} rad"
        );
        assert!(
            *b < 0.65 * a + 1e-5,
            "regular vertex {v}: no convergence ({a} → {b})"
        );
    }
}

#[test]
fn regular_tangent_masks_are_left_eigenvectors_for_one_half() {
    // Applied to any positions of a regular patch, a tangent mask gives half as much after
    // one refinement (the vertex keeps its index, its 4-ring maps onto the child 4-ring).
    use limn::subdiv::butterfly::Butterfly;
    let (mut cage, tags) = load("torus_tris");
    for (i, p) in cage.positions.iter_mut().enumerate() {
        *p = Vec3::new(
            (1.3 * i as f32).sin(),
            (0.9 * i as f32).cos(),
            (2.7 * i as f32).sin(),
        );
    }
    for tension in [0.125f32, 0.0625] {
        let s = SubdivSurface::new(cage.clone(), &tags, butterfly(tension, None)).unwrap();
        let rules = Butterfly::new(tension as f64);
        let (l1, p1) = s.refine(1);
        let (l2, p2) = s.refine(2);
        let tangents = |level: &limn::subdiv::level::Level, p: &[DVec3]| {
            let (mut t1, mut t2) = (Vec::new(), Vec::new());
            limn::subdiv::Rules::smooth_tangents(&rules, level, 0, &mut t1, &mut t2);
            let apply = |m: &[(u32, f64)]| m.iter().map(|&(v, w)| w * p[v as usize]).sum::<DVec3>();
            (apply(&t1), apply(&t2), t1.len())
        };
        let (a1, a2, n) = tangents(&l1, &p1);
        let (b1, b2, _) = tangents(&l2, &p2);
        assert!(
            n > 7,
            "the regular masks reach past the one-ring ({n} entries)"
        );
        assert!(
            (b1 - 0.5 * a1).length() < 1e-9 * a1.length(),
            "t = {tension}: {a1} → {b1}"
        );
        assert!(
            (b2 - 0.5 * a2).length() < 1e-9 * a2.length(),
            "t = {tension}: {a2} → {b2}"
        );
    }
}

#[test]
fn uniform_limit_mesh_keeps_cage_vertices() {
    let (cage, tags) = load("icosahedron_open");
    let p0 = cage.positions.clone();
    let s = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
    let mesh = s.uniform_limit_mesh(2);
    for p in &p0 {
        assert!(
            mesh.positions.iter().any(|q| (*q - *p).length() < 1e-6),
            "{p} missing"
        );
    }
    for n in mesh.normals.as_ref().unwrap() {
        assert!((n.length() - 1.0).abs() < 1e-5);
    }
}

#[test]
fn every_triangle_cage_in_the_corpus_refines_to_a_finite_limit_mesh() {
    let mut names: Vec<String> = std::fs::read_dir(CAGES)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "obj").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    let mut checked = 0;
    for name in names {
        let (cage, tags) = load(&name);
        if cage.faces().any(|f| f.len() != 3) {
            continue;
        }
        checked += 1;
        let s = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
        for level in 0..3 {
            let mesh = s.uniform_limit_mesh(level);
            for (p, n) in mesh.positions.iter().zip(mesh.normals.as_ref().unwrap()) {
                assert!(p.is_finite(), "{name} level {level}: position {p}");
                assert!(
                    (n.length() - 1.0).abs() < 1e-4,
                    "{name} level {level}: normal {n} at {p}"
                );
            }
        }
    }
    assert!(checked >= 8, "{checked} triangle cages");
}

#[test]
fn boundary_curves_end_at_pinned_corners_by_reflection() {
    // Edge-and-corner (default): a valence-2 corner a ends the boundary curve; the point of
    // boundary edge (a, b) is the 4-point rule with a's missing neighbour reflected,
    // −1/16 (2a − b) + 9/16 a + 9/16 b − 1/16 c = 7/16 a + 10/16 b − 1/16 c.
    let (cage, tags) = load("grid_tris");
    let s = SubdivSurface::new(cage, &tags, butterfly(0.125, None)).unwrap();
    let base = s.base_level();
    let t = &base.topo;
    let p0 = s.base_positions();
    let (_, p1) = s.refine(1);
    let mut checked = 0;
    for a in 0..t.vertex_count() as u32 {
        if t.valence(a) != 2 {
            continue;
        }
        for &e in t.vertex_edges(a) {
            let b = t.other_vertex(e, a);
            let c = t
                .vertex_edges(b)
                .iter()
                .copied()
                .find(|&x| x != e && t.is_boundary_edge(x))
                .map(|x| t.other_vertex(x, b))
                .unwrap();
            let [pa, pb, pc] = [a, b, c].map(|v| p0[v as usize]);
            let expected = (7.0 * pa + 10.0 * pb - pc) / 16.0;
            let got = p1[t.vertex_count() + e as usize];
            assert!(
                (got - expected).length() < 1e-12,
                "edge ({a}, {b}): {got} vs {expected}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 4, "{checked} corner edges");
}
