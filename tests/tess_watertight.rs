//! Crack-freeness of the tessellator on closed-form test surfaces: every interior edge
//! has exactly two oppositely wound triangles after merging bit-identical positions,
//! boundary edges lie only on the cage boundary or hole boundaries, flat surfaces have
//! no T-junctions, and every vertex is a limit-surface point with its own face's normal.

use glam::Vec3;
use limn::geometry::{Camera, TriMesh};
use limn::tess::check::{self, merge_positions};
use limn::tess::rates::point_segment_distance;
use limn::tess::test_surfaces::{BilinearSurface, PolygonCage, SphereSurface};
use limn::tess::{tessellate, LimitSurface, TessOptions, Tessellator};

struct Case {
    name: &'static str,
    surface: Box<dyn LimitSurface>,
    /// Is the mesh edge (a, b) allowed to be a boundary edge?
    on_boundary: Box<dyn Fn(Vec3, Vec3) -> bool>,
    flat: bool,
}

fn on_segments(segments: Vec<(Vec3, Vec3)>) -> Box<dyn Fn(Vec3, Vec3) -> bool> {
    Box::new(move |p, q| {
        segments.iter().any(|&(a, b)| {
            let tol = 1e-5 * (1.0 + a.distance(b));
            point_segment_distance(p, a, b) < tol && point_segment_distance(q, a, b) < tol
        })
    })
}

/// On the radial projection (onto a sphere) of one of the cage segments.
fn on_arcs(segments: Vec<(Vec3, Vec3)>) -> Box<dyn Fn(Vec3, Vec3) -> bool> {
    Box::new(move |p, q| {
        segments.iter().any(|&(a, b)| {
            let plane = a.cross(b).normalize();
            let inside = |x: Vec3| {
                x.dot(plane).abs() < 1e-5
                    && x.cross(b).dot(plane) >= -1e-5
                    && a.cross(x).dot(plane) >= -1e-5
            };
            inside(p) && inside(q)
        })
    })
}

fn cases() -> Vec<Case> {
    let closed = || -> Box<dyn Fn(Vec3, Vec3) -> bool> { Box::new(|_, _| false) };
    let mut v = Vec::new();
    for (name, cage) in [
        ("sphere cube", PolygonCage::cube()),
        ("sphere capped prism", PolygonCage::capped_prism()),
        ("sphere pentagonal prism", PolygonCage::pentagonal_prism()),
    ] {
        v.push(Case {
            name,
            surface: Box::new(SphereSurface { cage, radius: 1.0 }),
            on_boundary: closed(),
            flat: false,
        });
    }
    let holed = PolygonCage::capped_prism().with_hole(0);
    v.push(Case {
        name: "sphere capped prism with a hole",
        on_boundary: on_arcs(holed.boundary_edges()),
        surface: Box::new(SphereSurface {
            cage: holed,
            radius: 1.0,
        }),
        flat: false,
    });
    v.push(Case {
        name: "bilinear cube",
        surface: Box::new(BilinearSurface {
            cage: PolygonCage::cube(),
        }),
        on_boundary: closed(),
        flat: false,
    });
    for (name, cage, flat) in [
        ("planar mixed", PolygonCage::planar_mixed(0.0), true),
        (
            "planar mixed with a hole",
            PolygonCage::planar_mixed(0.0).with_hole(6),
            true,
        ),
        (
            "bowl mixed (creased)",
            PolygonCage::planar_mixed(0.3),
            false,
        ),
    ] {
        v.push(Case {
            name,
            on_boundary: on_segments(cage.boundary_edges()),
            surface: Box::new(BilinearSurface { cage }),
            flat,
        });
    }
    v
}

fn cameras() -> Vec<(&'static str, Camera)> {
    let (w, h) = (48, 36);
    vec![
        (
            "far",
            Camera::look_at(Vec3::new(3.0, 4.0, 5.0), Vec3::ZERO, Vec3::Z, 40.0, w, h),
        ),
        (
            "close to a face",
            Camera::look_at(Vec3::new(0.2, -0.1, 1.35), Vec3::ZERO, Vec3::Y, 60.0, w, h),
        ),
        (
            "half outside the frustum",
            Camera::look_at(
                Vec3::new(0.0, -5.0, 1.0),
                Vec3::new(1.6, 0.0, 0.0),
                Vec3::Z,
                30.0,
                w,
                h,
            ),
        ),
        (
            "behind the camera",
            Camera::look_at(
                Vec3::new(0.0, 0.0, 3.0),
                Vec3::new(0.0, 0.0, 6.0),
                Vec3::Y,
                40.0,
                w,
                h,
            ),
        ),
        (
            "inside",
            Camera::look_at(Vec3::new(0.1, 0.05, 0.1), Vec3::X, Vec3::Z, 70.0, w, h),
        ),
    ]
}

/// Every vertex: finite, unit normal equal to its own face's evaluation, position on
/// the limit surface at its parameter.
fn check_vertices(name: &str, surface: &dyn LimitSurface, mesh: &TriMesh) {
    let normals = mesh.normals.as_ref().expect("normals");
    let params = mesh.params.as_ref().expect("params");
    assert_eq!(normals.len(), mesh.positions.len());
    assert_eq!(params.len(), mesh.positions.len());
    for (i, ((p, n), s)) in mesh.positions.iter().zip(normals).zip(params).enumerate() {
        assert!(p.is_finite(), "{name}: vertex {i} not finite");
        let e = surface.evaluate(s.face as usize, s.subface, s.uv);
        assert_eq!(
            e.normal, *n,
            "{name}: vertex {i} normal is not its face's limit normal"
        );
        assert!(
            e.position.distance(*p) < 1e-5,
            "{name}: vertex {i} is off the surface"
        );
        assert!(
            (n.length() - 1.0).abs() < 1e-5,
            "{name}: vertex {i} normal not unit"
        );
    }
    for (i, t) in mesh.triangles.iter().enumerate() {
        assert!(t.iter().all(|&v| (v as usize) < mesh.positions.len()));
        // Counter-clockwise seen from the side the limit normals point to.
        let [a, b, c] = mesh.corners(i);
        let geometric = (b - a).cross(c - a);
        let shading: Vec3 = t.iter().map(|&v| normals[v as usize]).sum();
        if geometric.length() > 1e-9 {
            assert!(
                geometric.dot(shading) > 0.0,
                "{name}: triangle {i} wound against its normals"
            );
        }
    }
}

fn assert_watertight(case: &Case, label: &str, mesh: &TriMesh) {
    let report = check::watertight(mesh, &*case.on_boundary);
    let name = format!("{} / {label}", case.name);
    assert!(report.is_watertight(), "{name}: {report:?}");
    assert_eq!(report.degenerate_triangles, 0, "{name}");
    check_vertices(&name, &*case.surface, mesh);
    if case.flat {
        assert_eq!(check::t_junctions(mesh, 1e-5), 0, "{name}: T-junctions");
    }
}

#[test]
fn screen_space_tessellations_are_watertight() {
    for case in cases() {
        for (label, camera) in cameras() {
            for dicing_rate in [1.5, 4.0, 11.0] {
                let mut opts = TessOptions::screen_space(camera.clone());
                opts.dicing_rate = dicing_rate;
                opts.max_level = 6;
                let t = tessellate(&*case.surface, &opts).unwrap();
                assert!(t.stats.triangles > 0);
                assert_watertight(&case, &format!("{label}, dicing {dicing_rate}"), &t.mesh);
            }
        }
    }
}

#[test]
fn object_space_tessellations_are_watertight() {
    for case in cases() {
        for (max_edge_length, flatness) in [
            (Some(0.3), None),
            (None, Some(1e-3)),
            (Some(0.07), Some(1e-2)),
        ] {
            let opts = TessOptions::object_space(max_edge_length, flatness);
            let t = tessellate(&*case.surface, &opts).unwrap();
            assert_watertight(
                &case,
                &format!("object {max_edge_length:?} {flatness:?}"),
                &t.mesh,
            );
        }
    }
}

#[test]
fn smooth_surfaces_share_vertices_and_creases_duplicate_them() {
    let camera = cameras()[0].1.clone();
    let opts = TessOptions {
        dicing_rate: 3.0,
        ..TessOptions::screen_space(camera)
    };
    // Smooth: one vertex per position.
    let sphere = SphereSurface {
        cage: PolygonCage::capped_prism(),
        radius: 1.0,
    };
    let t = tessellate(&sphere, &opts).unwrap();
    let (_, merged) = merge_positions(&t.mesh);
    assert_eq!(merged, t.mesh.positions.len());
    assert_eq!(t.stats.crease_duplicates, 0);

    // Bilinear cube: a point on a cube edge has two vertices, a corner three, each
    // with its own face's normal and the same position bits.
    let cube = BilinearSurface {
        cage: PolygonCage::cube(),
    };
    let t = tessellate(&cube, &opts).unwrap();
    let mut groups = std::collections::BTreeMap::<[u32; 3], Vec<usize>>::new();
    for (i, p) in t.mesh.positions.iter().enumerate() {
        groups
            .entry(p.to_array().map(f32::to_bits))
            .or_default()
            .push(i);
    }
    let normals = t.mesh.normals.as_ref().unwrap();
    let mut duplicates = 0;
    for (bits, members) in &groups {
        let p = Vec3::from_array(bits.map(f32::from_bits));
        let on_faces = p
            .to_array()
            .iter()
            .filter(|c| (c.abs() - 1.0).abs() < 1e-5)
            .count();
        assert_eq!(
            members.len(),
            on_faces,
            "point {p}: {} copies",
            members.len()
        );
        let mut ns: Vec<[u32; 3]> = members
            .iter()
            .map(|&i| normals[i].to_array().map(f32::to_bits))
            .collect();
        ns.sort();
        ns.dedup();
        assert_eq!(
            ns.len(),
            members.len(),
            "point {p}: copies must differ in normal"
        );
        duplicates += members.len() - 1;
    }
    assert_eq!(duplicates, t.stats.crease_duplicates);
    assert!(duplicates > 0);
}

/// Every output bit of a mesh: positions, normals, surface parameters, triangles.
fn mesh_bits(m: &TriMesh) -> Vec<u32> {
    let mut v: Vec<u32> = m
        .positions
        .iter()
        .flat_map(|p| p.to_array())
        .map(f32::to_bits)
        .collect();
    v.extend(
        m.normals
            .as_ref()
            .unwrap()
            .iter()
            .flat_map(|p| p.to_array())
            .map(f32::to_bits),
    );
    for s in m.params.as_ref().unwrap() {
        v.extend([
            s.face,
            s.subface.unwrap_or(u32::MAX),
            s.uv[0].to_bits(),
            s.uv[1].to_bits(),
        ]);
    }
    v.extend(m.triangles.iter().flatten());
    v
}

#[test]
fn output_is_independent_of_thread_count() {
    // Every case: split n-gons and holes too (the skeleton is numbered in one pass on
    // one thread, points and curves apart on more).
    for case in &cases() {
        let opts = TessOptions {
            dicing_rate: 2.0,
            ..TessOptions::screen_space(cameras()[1].1.clone())
        };
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| tessellate(&*case.surface, &opts).unwrap().mesh)
        };
        let (a, b) = (run(1), run(3));
        assert_eq!(mesh_bits(&a), mesh_bits(&b), "{}", case.name);
    }
}

/// The cube [−1, 1]³ with each side cut into n × n quads (wound as
/// [`PolygonCage::cube`]'s sides), 6n² faces and 6n² + 2 vertices.
fn subdivided_cube(n: i32) -> PolygonCage {
    let corners = |i: u32| {
        let at = |bit: u32| if i & bit != 0 { n } else { 0 };
        [at(1), at(2), at(4)]
    };
    let mut ids = std::collections::HashMap::new();
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    for side in PolygonCage::cube().faces {
        let [c0, c1, _, c3] = [0, 1, 2, 3].map(|k| corners(side[k]));
        let step = |c: [i32; 3]| [0, 1, 2].map(|d| (c[d] - c0[d]) / n);
        let (du, dv) = (step(c1), step(c3));
        let mut vertex = |a: i32, b: i32| -> u32 {
            let p = [0, 1, 2].map(|d| c0[d] + a * du[d] + b * dv[d]);
            *ids.entry(p).or_insert_with(|| {
                let x = p.map(|c| -1.0 + 2.0 * c as f32 / n as f32);
                positions.push(Vec3::from_array(x));
                (positions.len() - 1) as u32
            })
        };
        for b in 0..n {
            for a in 0..n {
                let quad = [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)];
                faces.push(quad.map(|(a, b)| vertex(a, b)).to_vec());
            }
        }
    }
    PolygonCage::new(positions, faces)
}

#[test]
fn vertex_indices_across_chunks_join_their_own_neighbours() {
    // 1 176 faces and 1 178 shared points: more than one chunk of points where they are
    // clustered (1 024 a chunk) and 19 chunks of patches where curve points are (64 a
    // chunk), so the shared vertices' indices are numbered across chunks. The sphere
    // shares each point's vertex among its faces; the bilinear cube has a crease copy
    // on every cube edge.
    let cage = subdivided_cube(14);
    assert_eq!((cage.faces.len(), cage.positions.len()), (1176, 1178));
    let max_edge = 0.05;
    let opts = TessOptions::object_space(Some(max_edge), None);
    let surfaces: [(&str, Box<dyn LimitSurface>); 2] = [
        (
            "sphere of a subdivided cube",
            Box::new(SphereSurface {
                cage: cage.clone(),
                radius: 1.0,
            }),
        ),
        (
            "subdivided bilinear cube",
            Box::new(BilinearSurface { cage }),
        ),
    ];
    for (name, surface) in surfaces {
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| tessellate(&*surface, &opts).unwrap())
        };
        let (a, b) = (run(1), run(3));
        assert_eq!(
            mesh_bits(&a.mesh),
            mesh_bits(&b.mesh),
            "{name}: thread count"
        );
        let case = Case {
            name,
            surface,
            on_boundary: Box::new(|_, _| false),
            flat: false,
        };
        assert_watertight(&case, "object 0.05", &a.mesh);
        // A vertex index into another chunk's vertices joins a far point: every edge is
        // a short step on the surface (at most a cell's diagonal, a little stretched).
        let longest = (0..a.mesh.triangle_count())
            .flat_map(|t| {
                let [p, q, r] = a.mesh.corners(t);
                [p.distance(q), q.distance(r), r.distance(p)]
            })
            .fold(0.0f32, f32::max);
        assert!(longest < 2.0 * max_edge, "{name}: an edge {longest} long");
        if name.starts_with("sphere") {
            assert_eq!(a.stats.crease_duplicates, 0, "{name}");
        } else {
            assert!(a.stats.crease_duplicates > 0, "{name}");
        }
    }
}

#[test]
fn tessellating_into_a_used_mesh_gives_the_fresh_result() {
    // Finer, then coarser (buffers larger than needed), then finer again (too small).
    let mut mesh = TriMesh {
        material: 7,
        ..TriMesh::default()
    };
    for (case, dicing_rate) in [(1, 1.0), (0, 8.0), (2, 0.5)] {
        let case = &cases()[case];
        let opts = TessOptions {
            dicing_rate,
            ..TessOptions::screen_space(cameras()[1].1.clone())
        };
        let fresh = tessellate(&*case.surface, &opts).unwrap();
        let tessellator = Tessellator::new(&*case.surface).unwrap();
        let stats = tessellator.tessellate_into(&opts, &mut mesh).unwrap();
        assert_eq!(mesh_bits(&mesh), mesh_bits(&fresh.mesh), "{}", case.name);
        // Again with the same skeleton and buffers.
        tessellator.tessellate_into(&opts, &mut mesh).unwrap();
        assert_eq!(mesh_bits(&mesh), mesh_bits(&fresh.mesh), "{}", case.name);
        assert_eq!(stats.triangles, fresh.stats.triangles);
        assert_eq!(mesh.material, 7, "the material stays");
    }
}

#[test]
fn face_seen_edge_on_is_coarse_but_watertight() {
    // Two quads in the plane y = 0, the camera in that plane.
    let cage = PolygonCage::new(
        vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(-1.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 1.0),
        ],
        vec![vec![0, 3, 4, 1], vec![1, 4, 5, 2]],
    );
    let boundary = on_segments(cage.boundary_edges());
    let surface = BilinearSurface { cage };
    let edge_on = Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, Vec3::Y, 40.0, 64, 64);
    let face_on = Camera::look_at(Vec3::new(0.0, 4.0, 0.0), Vec3::ZERO, Vec3::Z, 40.0, 64, 64);
    let count = |camera: &Camera| {
        let t = tessellate(&surface, &TessOptions::screen_space(camera.clone())).unwrap();
        let r = check::watertight(&t.mesh, &*boundary);
        assert!(r.is_watertight(), "{r:?}");
        check_vertices("edge-on", &surface, &t.mesh);
        t.stats.triangles
    };
    // Edge-on, the depth direction is foreshortened (the middle edge, x = 0, projects
    // to a point), so that rate drops; the x direction keeps its length.
    let (e, f) = (count(&edge_on), count(&face_on));
    assert!(e * 2 < f, "edge-on {e} triangles vs face-on {f}");
}

#[test]
fn camera_on_the_surface_does_not_blow_up() {
    let surface = SphereSurface {
        cage: PolygonCage::cube(),
        radius: 1.0,
    };
    // The eye sits exactly on a cage corner's limit point, looking away and looking in.
    let corner = Vec3::ONE.normalize();
    for target in [corner * 2.0, Vec3::ZERO] {
        let camera = Camera::look_at(corner, target, Vec3::Z, 40.0, 32, 32);
        let opts = TessOptions {
            max_level: 5,
            ..TessOptions::screen_space(camera)
        };
        let t = tessellate(&surface, &opts).unwrap();
        assert!(t.stats.max_edge_rate <= 32);
        let r = check::watertight(&t.mesh, &|_, _| false);
        assert!(r.is_watertight(), "{r:?}");
        check_vertices("eye on surface", &surface, &t.mesh);
    }
}

/// The six points of a 2 × 1 strip of unit quads in z = 0: (0..=2, 0) then (0..=2, 1).
fn strip_points() -> Vec<Vec3> {
    (0..2)
        .flat_map(|y| (0..3).map(move |x| Vec3::new(x as f32, y as f32, 0.0)))
        .collect()
}

#[test]
fn zero_area_face_gets_minimal_rates_without_panic() {
    // A sliver quad (vertices 2, 6, 7, 5 with 6 = 2 and 7 = 5 in position) glued to a
    // normal strip: zero area, two zero-length edges.
    let mut points = strip_points();
    points.extend([Vec3::new(2.0, 0.0, 0.0), Vec3::new(2.0, 1.0, 0.0)]);
    let cage = PolygonCage::new(
        points,
        vec![vec![0, 1, 4, 3], vec![1, 2, 5, 4], vec![2, 6, 7, 5]],
    );
    let mut segments = cage.boundary_edges();
    segments.push((Vec3::new(2.0, 0.0, 0.0), Vec3::new(2.0, 1.0, 0.0)));
    let boundary = on_segments(segments);
    let surface = BilinearSurface { cage };
    let camera = Camera::look_at(
        Vec3::new(1.0, 0.5, 3.0),
        Vec3::new(1.0, 0.5, 0.0),
        Vec3::Y,
        40.0,
        64,
        64,
    );
    let t = tessellate(&surface, &TessOptions::screen_space(camera)).unwrap();
    check_vertices("sliver", &surface, &t.mesh);
    let r = check::watertight(&t.mesh, &*boundary);
    assert!(r.open_edges.is_empty() && r.overfull_edges == 0, "{r:?}");
    // The sliver's zero-length edges have rate 1: its only points on them are corners.
    let params = t.mesh.params.as_ref().unwrap();
    let on_zero_edges = params
        .iter()
        .filter(|s| {
            s.face == 2 && (s.uv[1] == 0.0 || s.uv[1] == 1.0) && s.uv[0] > 0.0 && s.uv[0] < 1.0
        })
        .count();
    assert_eq!(on_zero_edges, 0);
}

#[test]
fn very_unequal_edge_rates_stitch_without_t_junctions() {
    // A strip 8 × 0.125 between a square and a triangle: with segments ≤ 0.125 its long
    // edges get 64 segments and its short ends 1, and its neighbours' other edges too.
    let p = |x: f32, y: f32| Vec3::new(x, y, 0.0);
    let cage = PolygonCage::new(
        vec![
            p(0.0, 0.0),
            p(8.0, 0.0),
            p(8.0, 0.125),
            p(0.0, 0.125),
            p(0.0, 8.125),
            p(8.0, 8.125),
            p(4.0, -0.5),
        ],
        vec![vec![0, 1, 2, 3], vec![3, 2, 5, 4], vec![0, 6, 1]],
    );
    let boundary = on_segments(cage.boundary_edges());
    let surface = BilinearSurface { cage };
    for opts in [
        TessOptions::object_space(Some(0.125), None),
        TessOptions {
            max_level: 6,
            ..TessOptions::object_space(Some(0.125), None)
        },
    ] {
        let t = tessellate(&surface, &opts).unwrap();
        assert_eq!(t.stats.max_edge_rate, 64);
        let r = check::watertight(&t.mesh, &*boundary);
        assert!(r.is_watertight() && r.degenerate_triangles == 0, "{r:?}");
        assert_eq!(check::t_junctions(&t.mesh, 1e-5), 0);
        check_vertices("strip", &surface, &t.mesh);
        // The strip (face 0) has its 2·64 long-edge points and nothing inside (its
        // inner rate across is 1): 2·64 triangles.
        let params = t.mesh.params.as_ref().unwrap();
        let strip_interior = params
            .iter()
            .filter(|s| s.face == 0 && s.uv[1] > 0.0 && s.uv[1] < 1.0)
            .count();
        assert_eq!(strip_interior, 0);
    }
}

#[test]
fn repeated_vertex_ids_do_not_panic() {
    // A quad listing vertex 1 twice (a triangle in disguise) next to a normal quad.
    let p = |x: f32, y: f32| Vec3::new(x, y, 0.0);
    let cage = PolygonCage::new(
        vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            p(0.0, 1.0),
            p(2.0, 0.5),
        ],
        vec![vec![0, 1, 2, 3], vec![1, 4, 4, 2]],
    );
    let surface = BilinearSurface { cage };
    let camera = Camera::look_at(
        Vec3::new(1.0, 0.5, 3.0),
        Vec3::new(1.0, 0.5, 0.0),
        Vec3::Y,
        40.0,
        32,
        32,
    );
    let t = tessellate(&surface, &TessOptions::screen_space(camera)).unwrap();
    assert!(t.mesh.positions.iter().all(|p| p.is_finite()));
    assert!(t.stats.triangles > 0);
}

/// The vertex bound is the sum over all patches: two quads at rate 2^15 (32 769² ≈
/// 1.07·10⁹ vertices each, so neither alone reaches 2^31) are refused before anything
/// of their size is allocated, with the same error from `tessellate` and from a
/// `Tessellator`.
#[test]
fn output_past_the_vertex_limit_is_refused_by_its_sum() {
    let cage = PolygonCage::new(strip_points(), vec![vec![0, 1, 4, 3], vec![1, 2, 5, 4]]);
    let surface = BilinearSurface { cage };
    let mut opts = TessOptions::object_space(Some(1e-9), None);
    opts.max_level = 15;
    let refused = |result: limn::Result<usize>| match result {
        Err(limn::Error::Usage(message)) => {
            assert!(message.contains("limit 2^31"), "{message}");
            // (32 769)² per quad, both counted.
            assert!(message.contains("about 2147614722 vertices"), "{message}");
        }
        other => panic!("expected the vertex limit, got {:?}", other.map(|_| ())),
    };
    refused(tessellate(&surface, &opts).map(|t| t.stats.triangles));
    let tessellator = Tessellator::new(&surface).unwrap();
    let mut mesh = TriMesh::default();
    refused(
        tessellator
            .tessellate_into(&opts, &mut mesh)
            .map(|s| s.triangles),
    );
    assert!(
        mesh.positions.is_empty(),
        "a refused call leaves the mesh alone"
    );
}
