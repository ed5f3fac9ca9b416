//! Limit evaluation at (face, u, v) for the schemes with their own refinement (butterfly,
//! Doo–Sabin): against the exact limit points of `uniform_limit_mesh`, against closed
//! forms (biquadratic B-spline patches), against normals of a deeply refined mesh, and
//! watertightness of the adaptive tessellation.

use glam::{DVec3, Vec3};
use limn::geometry::{Camera, TriMesh};
use limn::mesh::{Cage, Tags};
use limn::subdiv::crease::Rule;
use limn::subdiv::{butterfly_eval, doo_sabin_eval, Options, Scheme, SubdivSurface};
use limn::tess::{check, tessellate, Domain, LimitSurface, TessOptions};

mod tess_support;
use tess_support::{edge_param, folded_triangles};

const CAGES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cages");

fn surface(name: &str, scheme: Scheme) -> SubdivSurface {
    let (cage, tags): (Cage, Tags) = Cage::from_obj(format!("{CAGES}/{name}.obj")).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

fn diagonal(points: &[Vec3]) -> f64 {
    let lo = points
        .iter()
        .fold(Vec3::splat(f32::INFINITY), |a, p| a.min(*p));
    let hi = points
        .iter()
        .fold(Vec3::splat(f32::NEG_INFINITY), |a, p| a.max(*p));
    (hi - lo).length() as f64
}

/// Every vertex of `mesh` (a uniform limit mesh: exact limit points with their
/// parameters) against `evaluate` at its parameter; the largest distance / diagonal.
fn worst_against_uniform(s: &SubdivSurface, mesh: &TriMesh) -> f64 {
    let diag = diagonal(&mesh.positions);
    let params = mesh.params.as_ref().unwrap();
    let mut worst = 0.0f64;
    for (p, param) in mesh.positions.iter().zip(params) {
        let e = s.evaluate(param.face as usize, param.subface, param.uv);
        assert!(e.position.is_finite() && e.normal.is_finite());
        worst = worst.max(e.position.as_dvec3().distance(p.as_dvec3()) / diag);
    }
    worst
}

/// The angle between two directions (atan2 stays accurate for tiny angles, acos does not).
fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

const BUTTERFLY_CAGES: [&str; 6] = [
    "icosahedron",
    "icosahedron_open",
    "icosahedron_creases",
    "icosahedron_chaikin",
    "tetrahedron",
    "grid_tris",
];

#[test]
fn butterfly_dyadic_points_are_the_uniform_limit_points() {
    for name in BUTTERFLY_CAGES {
        let s = surface(name, Scheme::Butterfly);
        // Level 4 on two cages only: each point costs a depth-10 local refinement path.
        let deepest = if name == "icosahedron" || name == "icosahedron_open" {
            4
        } else {
            3
        };
        for level in 1..=deepest {
            let worst = worst_against_uniform(&s, &s.uniform_limit_mesh(level));
            assert!(
                worst < 1e-6,
                "{name} level {level}: {worst:e} of the diagonal"
            );
        }
    }
}

/// The interpolant at depth D against depth D + 4, at non-dyadic points: the measured
/// error bound of docs/tessellation.md.
#[test]
fn butterfly_interpolation_error_at_the_default_depth() {
    for name in ["icosahedron", "icosahedron_creases", "grid_tris"] {
        let s = surface(name, Scheme::Butterfly);
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        let mut worst = 0.0f64;
        let mut worst_angle = 0.0f64;
        for face in 0..s.face_count() {
            for (u, v) in [(0.3137, 0.2211), (0.0713, 0.6123), (0.55, 0.123)] {
                let d = butterfly_eval::BUTTERFLY_DEPTH;
                let a = butterfly_eval::evaluate_at_depth(&s, face, [u, v], d);
                let b = butterfly_eval::evaluate_at_depth(&s, face, [u, v], d + 4);
                worst = worst.max(a.position.as_dvec3().distance(b.position.as_dvec3()) / diag);
                worst_angle = worst_angle.max(angle(a.normal.as_dvec3(), b.normal.as_dvec3()));
            }
        }
        eprintln!("{name}: depth error {worst:e} of diagonal, normal {worst_angle:e} rad");
        assert!(worst < 1e-6, "{name}: {worst:e}");
        assert!(worst_angle < 1e-2, "{name}: normal {worst_angle:e} rad");
    }
}

/// Normals against the normals of a level-3 uniform limit mesh (tangent masks) at its
/// vertices, which are dyadic points of every face.
#[test]
fn butterfly_normals_match_the_refined_mesh() {
    for name in ["icosahedron", "tetrahedron", "grid_tris"] {
        let s = surface(name, Scheme::Butterfly);
        let mesh = s.uniform_limit_mesh(3);
        let normals = mesh.normals.as_ref().unwrap();
        let params = mesh.params.as_ref().unwrap();
        let mut worst = 0.0f64;
        for (n, param) in normals.iter().zip(params) {
            let uv = param.uv;
            // Off the vertices a little (the tangent masks there are the reference).
            let inside = [uv[0] * 0.999 + 0.0003, uv[1] * 0.999 + 0.0003];
            let e = s.evaluate(param.face as usize, param.subface, inside);
            worst = worst.max(angle(e.normal.as_dvec3(), n.as_dvec3()));
        }
        eprintln!("{name}: normal angle {worst:e} rad");
        assert!(worst < 0.05, "{name}: {worst:e} rad");
    }
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(3.0, 4.0, 5.0), Vec3::ZERO, Vec3::Z, 40.0, 48, 36)
}

/// How well the two faces of every interior edge agree, at `samples + 1` points along it
/// (edge parameter k / samples from each side): positions (relative to the level-1
/// limit mesh's diagonal, and how many bit for bit) and, where `compare_normals(edge,
/// [origin of each side's half-edge], k)` says so, normals.
struct EdgeAgreement {
    points: usize,
    bit_identical: usize,
    worst: f64,
    worst_angle: f64,
}

fn edge_agreement(
    s: &SubdivSurface,
    samples: u32,
    compare_normals: impl Fn(u32, [u32; 2], u32) -> bool,
) -> EdgeAgreement {
    let t = &s.base_level().topo;
    let diag = diagonal(&s.uniform_limit_mesh(1).positions);
    let mut out = EdgeAgreement {
        points: 0,
        bit_identical: 0,
        worst: 0.0,
        worst_angle: 0.0,
    };
    for e in 0..t.edge_count() as u32 {
        let [h, h2] = t.edge_half_edges(e);
        if h2 == limn::mesh::INVALID {
            continue;
        }
        let [f, g] = [h, h2].map(|x| t.half_edge(x).face as usize);
        let (i, j) = (t.corner(h), t.corner(h2));
        let origins = [t.half_edge(h).origin, t.half_edge(h2).origin];
        for k in 0..=samples {
            let tf = k as f32 / samples as f32;
            let (sf, uf) = edge_param(s.domain(f), i, tf);
            let (sg, ug) = edge_param(s.domain(g), j, 1.0 - tf);
            let a = s.evaluate(f, sf, uf);
            let b = s.evaluate(g, sg, ug);
            let d = a.position.as_dvec3().distance(b.position.as_dvec3()) / diag;
            out.worst = out.worst.max(d);
            out.bit_identical += usize::from(a.position == b.position);
            if compare_normals(e, origins, k) {
                let turn = angle(a.normal.as_dvec3(), b.normal.as_dvec3());
                out.worst_angle = out.worst_angle.max(turn);
            }
            out.points += 1;
        }
    }
    out
}

/// The patches of a face: its sub-faces where it is split, else the face itself.
fn sub_faces(s: &SubdivSurface, face: usize) -> Vec<Option<u32>> {
    match s.domain(face) {
        Domain::SplitNgon(n) => (0..n).map(Some).collect(),
        _ => vec![None],
    }
}

/// Both faces of every interior cage edge of one of `faces` evaluate the same positions,
/// bit for bit, at 65 points along it: how many points were compared.
fn bit_identical_edge_points(name: &str, s: &SubdivSurface, faces: &[usize]) -> usize {
    let t = &s.base_level().topo;
    let mut points = 0;
    for e in 0..t.edge_count() as u32 {
        let [h, h2] = t.edge_half_edges(e);
        if h2 == limn::mesh::INVALID {
            continue;
        }
        let [f, g] = [h, h2].map(|x| t.half_edge(x).face as usize);
        if !faces.contains(&f) && !faces.contains(&g) {
            continue;
        }
        let (i, j) = (t.corner(h), t.corner(h2));
        for k in 0..=64 {
            let tf = k as f32 / 64.0;
            let (sf, uf) = edge_param(s.domain(f), i, tf);
            let (sg, ug) = edge_param(s.domain(g), j, 1.0 - tf);
            let (a, b) = (s.evaluate(f, sf, uf), s.evaluate(g, sg, ug));
            assert_eq!(a.position, b.position, "{name}: faces {f}, {g} at {tf}");
            points += 1;
        }
    }
    points
}

/// [`edge_agreement`] at 16 points per interior edge (tangent planes where `one_plane`
/// says so): more than 100 points, within 1e-6 of the diagonal and 1e-6 rad.
fn assert_faces_agree_along_edges(
    name: &str,
    s: &SubdivSurface,
    one_plane: impl Fn(u32, [u32; 2], u32) -> bool,
) {
    let EdgeAgreement {
        points,
        worst,
        worst_angle,
        ..
    } = edge_agreement(s, 16, one_plane);
    eprintln!(
        "{name}: {points} interior edge points, faces {worst:e} of the diagonal and \
         {worst_angle:e} rad apart"
    );
    assert!(points > 100, "{name}");
    assert!(worst < 1e-6, "{name}: {worst:e}");
    assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");
}

/// [`smooth_against_feature`] (jittered by 0.013) over every face: within 1e-7 of the
/// diagonal and 1e-6 rad.
fn assert_feature_nodes_match_the_smooth_evaluation(name: &str, s: &SubdivSurface, diag: f64) {
    let (mut worst_smooth, mut worst_smooth_angle, mut compared) = (0.0f64, 0.0f64, 0);
    for face in 0..s.face_count() {
        let (worst, worst_angle, n) = smooth_against_feature(name, s, face, 0.013, diag);
        worst_smooth = worst_smooth.max(worst);
        worst_smooth_angle = worst_smooth_angle.max(worst_angle);
        compared += n;
    }
    eprintln!(
        "{name}: {compared} samples against the smooth evaluation, {worst_smooth:e} of the \
         diagonal, normals {worst_smooth_angle:e} rad"
    );
    assert!(worst_smooth < 1e-7, "{name}: {worst_smooth:e}");
    assert!(
        worst_smooth_angle < 1e-6,
        "{name}: {worst_smooth_angle:e} rad"
    );
}

/// The feature evaluation of `face` against the smooth one on a 9² grid per patch (u
/// shifted by `jitter` on odd rows, off the node boundaries): the largest position
/// difference (of `diag`), the largest normal angle, and the sample count.
fn smooth_against_feature(
    name: &str,
    s: &SubdivSurface,
    face: usize,
    jitter: f32,
    diag: f64,
) -> (f64, f64, usize) {
    let (mut worst, mut worst_angle, mut compared) = (0.0f64, 0.0f64, 0);
    for sub in sub_faces(s, face) {
        for a in 0..=8 {
            for b in 0..=8 {
                let uv = [
                    (a as f32 / 8.0 + jitter * (b % 2) as f32).min(1.0),
                    b as f32 / 8.0,
                ];
                let smooth = s.evaluate(face, sub, uv);
                let feature = doo_sabin_eval::evaluate_next_to_features(s, face, sub, uv)
                    .unwrap_or_else(|| panic!("{name}: face {face} has no feature cover"));
                let d = smooth
                    .position
                    .as_dvec3()
                    .distance(feature.position.as_dvec3());
                worst = worst.max(d / diag);
                worst_angle =
                    worst_angle.max(angle(smooth.normal.as_dvec3(), feature.normal.as_dvec3()));
                compared += 1;
            }
        }
    }
    (worst, worst_angle, compared)
}

fn assert_watertight(name: &str, s: &SubdivSurface) {
    for dicing_rate in [2.0, 6.0] {
        let mut opts = TessOptions::screen_space(camera());
        opts.dicing_rate = dicing_rate;
        opts.max_level = 5;
        let t = tessellate(s, &opts).unwrap();
        let report = check::watertight(&t.mesh, &|_, _| false);
        assert!(
            report.is_watertight(),
            "{name} dicing {dicing_rate}: {report:?}"
        );
        assert_eq!(report.degenerate_triangles, 0, "{name}");
        assert!(t.mesh.positions.iter().all(|p| p.is_finite()), "{name}");
    }
}

/// [`assert_watertight`] for a cage that may be open: the only open edges of the
/// tessellation have both ends on the evaluated boundary (each cage boundary edge sampled
/// at 256 points; within 1e-4 of the diagonal of that polyline).
fn assert_watertight_open(name: &str, s: &SubdivSurface) {
    let t = &s.base_level().topo;
    let mut boundary = Vec::new();
    for face in 0..s.face_count() {
        let verts = s.face_vertices(face);
        let n = verts.len();
        for e in 0..n {
            let edge = t.find_edge(verts[e], verts[(e + 1) % n]).unwrap();
            if !t.is_boundary_edge(edge) {
                continue;
            }
            let polyline: Vec<Vec3> = (0..=256)
                .map(|k| {
                    let (sub, uv) = edge_param(s.domain(face), e, k as f32 / 256.0);
                    s.evaluate(face, sub, uv).position
                })
                .collect();
            boundary.push(polyline);
        }
    }
    let tol = 1e-4 * diagonal(&s.cage().positions) as f32;
    let on_boundary = |p: Vec3| {
        boundary.iter().flat_map(|c| c.windows(2)).any(|w| {
            let ab = w[1] - w[0];
            let t = ((p - w[0]).dot(ab) / ab.length_squared().max(1e-30)).clamp(0.0, 1.0);
            p.distance(w[0] + t * ab) < tol
        })
    };
    for dicing_rate in [2.0, 6.0] {
        let mut opts = TessOptions::screen_space(camera());
        opts.dicing_rate = dicing_rate;
        opts.max_level = 5;
        let tess = tessellate(s, &opts).unwrap();
        let report = check::watertight(&tess.mesh, &|a, b| on_boundary(a) && on_boundary(b));
        assert!(
            report.is_watertight(),
            "{name} dicing {dicing_rate}: {report:?}"
        );
        assert_eq!(report.degenerate_triangles, 0, "{name}");
        assert!(tess.mesh.positions.iter().all(|p| p.is_finite()), "{name}");
    }
}

#[test]
fn butterfly_tessellation_is_watertight() {
    for name in ["icosahedron", "icosahedron_creases", "tetrahedron"] {
        assert_watertight(name, &surface(name, Scheme::Butterfly));
    }
}

#[test]
fn butterfly_corners_are_the_cage_vertices() {
    let s = surface("icosahedron", Scheme::Butterfly);
    for face in 0..s.face_count() {
        assert_eq!(s.domain(face), Domain::Triangle);
        for (i, uv) in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]].into_iter().enumerate() {
            let e = s.evaluate(face, None, uv);
            let v = s.face_vertices(face)[i];
            assert_eq!(e.position, s.cage().positions[v as usize]);
            assert!(e.normal.is_finite());
        }
    }
}

const DOO_SABIN_CAGES: [&str; 4] = ["cube", "mixed_polygons", "high_valence", "torus_quads"];

/// Evaluate at every multiple of `quad_step` on whole quads and of twice that on n-gon
/// sub-faces (a sub-face spans half a quad).
fn grid_points(s: &SubdivSurface, quad_step: f32) -> Vec<(Vec3, Vec3)> {
    let mut out = Vec::new();
    for face in 0..s.face_count() {
        let step = if s.domain(face) == Domain::Quad {
            quad_step
        } else {
            2.0 * quad_step
        };
        let steps = (1.0 / step).round() as usize;
        let patches = sub_faces(s, face);
        for sub in patches {
            for a in 0..=steps {
                for b in 0..=steps {
                    let e = s.evaluate(face, sub, [a as f32 * step, b as f32 * step]);
                    assert!(
                        e.position.is_finite() && e.normal.is_finite(),
                        "face {face}"
                    );
                    out.push((e.position, e.normal));
                }
            }
        }
    }
    out
}

fn nearest(p: Vec3, set: &[Vec3]) -> f64 {
    set.iter()
        .map(|q| p.as_dvec3().distance(q.as_dvec3()))
        .fold(f64::INFINITY, f64::min)
}

/// Doo–Sabin face centroids are limit points; in this parameterization the centroids of
/// the level-L faces are exactly the points at multiples of 2^(1−L) of every sub-face.
#[test]
fn doo_sabin_refined_face_centroids_are_the_dyadic_points() {
    for name in DOO_SABIN_CAGES {
        let s = surface(name, Scheme::DooSabin);
        for level in 1..=3 {
            let (refined, positions) = s.refine(level);
            let centroids: Vec<Vec3> = (0..refined.topo.face_count())
                .map(|f| {
                    let face = refined.topo.face(f);
                    let sum: DVec3 = face.iter().map(|&v| positions[v as usize]).sum();
                    (sum / face.len() as f64).as_vec3()
                })
                .collect();
            let diag = diagonal(&centroids);
            // Whole quads have twice the sub-face's parameter range.
            let quad_step = 0.5f32.powi(level as i32);
            let mut evaluated = Vec::new();
            for face in 0..s.face_count() {
                let step = if s.domain(face) == Domain::Quad {
                    quad_step
                } else {
                    2.0 * quad_step
                };
                let single = SingleFace { s: &s, face };
                evaluated.extend(grid_points_of(&single, step));
            }
            let mut worst = 0.0f64;
            for p in &evaluated {
                worst = worst.max(nearest(*p, &centroids) / diag);
            }
            for c in &centroids {
                worst = worst.max(nearest(*c, &evaluated) / diag);
            }
            assert!(
                worst < 1e-6,
                "{name} level {level}: {worst:e} of the diagonal"
            );
        }
    }
}

struct SingleFace<'a> {
    s: &'a SubdivSurface,
    face: usize,
}

fn grid_points_of(f: &SingleFace, step: f32) -> Vec<Vec3> {
    let steps = (1.0 / step).round() as usize;
    let patches = sub_faces(f.s, f.face);
    let mut out = Vec::new();
    for sub in patches {
        for a in 0..=steps {
            for b in 0..=steps {
                let e =
                    f.s.evaluate(f.face, sub, [a as f32 * step, b as f32 * step]);
                assert!(e.position.is_finite() && e.normal.is_finite());
                out.push(e.position);
            }
        }
    }
    out
}

/// Level-1 limit points and their exact normals (V-face tangent masks) at the
/// parameters `doo_sabin::vertex_params` gives them (triangles, like every non-quad,
/// as split faces with one sub-face per corner).
#[test]
fn doo_sabin_level_one_limit_points_and_normals() {
    for name in DOO_SABIN_CAGES {
        let s = surface(name, Scheme::DooSabin);
        let (_, limits) = s.limits_of_level(1);
        let params =
            limn::subdiv::doo_sabin::vertex_params(s.base_level(), 1, s.crease_method(), name);
        let points: Vec<Vec3> = limits
            .iter()
            .map(|l| l.unwrap().position.as_vec3())
            .collect();
        let diag = diagonal(&points);
        let (mut worst, mut worst_angle) = (0.0f64, 0.0f64);
        for (limit, param) in limits.iter().zip(&params) {
            let limit = limit.unwrap();
            let e = s.evaluate(param.face as usize, param.subface, param.uv);
            worst = worst.max(e.position.as_dvec3().distance(limit.position) / diag);
            worst_angle = worst_angle.max(angle(e.normal.as_dvec3(), limit.normal));
        }
        eprintln!("{name}: {worst:e} of diagonal, normal {worst_angle:e} rad");
        assert!(worst < 1e-6, "{name}: {worst:e}");
        assert!(worst_angle < 1e-6, "{name}: normal {worst_angle:e} rad");
    }
}

/// Every vertex of the uniform limit mesh (level-L vertices at their limit points, fan
/// centres at face centroids) is `evaluate` at the parameter the mesh gives it, in
/// position and normal, at levels 1 to 3: on closed cages with quads, triangles, n-gons,
/// high valence, and a hole (holes refine like any face).
#[test]
fn doo_sabin_uniform_limit_mesh_vertices_are_evaluate_at_their_parameters() {
    for name in [
        "cube",
        "mixed_polygons",
        "high_valence",
        "torus_quads",
        "tetrahedron",
        "icosahedron",
        "torus_tris",
        "cube_hole",
    ] {
        let s = surface(name, Scheme::DooSabin);
        assert!(s.has_exact_evaluation(), "{name}");
        for level in 1..=3 {
            uniform_vertices_are_evaluate_at_their_parameters(name, &s, level);
        }
    }
}

/// Every vertex of `s`'s uniform limit mesh at `level` is `evaluate` at the parameter the
/// mesh gives it: position to 1e-6 of the diagonal, normal to 1e-5 rad.
fn uniform_vertices_are_evaluate_at_their_parameters(name: &str, s: &SubdivSurface, level: usize) {
    let mesh = s.uniform_limit_mesh(level);
    let diag = diagonal(&mesh.positions);
    let normals = mesh.normals.as_ref().unwrap();
    let params = mesh.params.as_ref().unwrap();
    let (mut worst, mut worst_angle) = (0.0f64, 0.0f64);
    for ((p, n), param) in mesh.positions.iter().zip(normals).zip(params) {
        let e = s.evaluate(param.face as usize, param.subface, param.uv);
        worst = worst.max(e.position.as_dvec3().distance(p.as_dvec3()) / diag);
        worst_angle = worst_angle.max(angle(e.normal.as_dvec3(), n.as_dvec3()));
    }
    eprintln!(
        "{name} level {level}: {} vertices, {worst:e} of diagonal, normal {worst_angle:e} rad",
        mesh.positions.len()
    );
    assert!(worst < 1e-6, "{name} level {level}: {worst:e}");
    assert!(
        worst_angle < 1e-5,
        "{name} level {level}: normal {worst_angle:e} rad"
    );
}

/// The two faces of every cage edge evaluate the same points along it (each in its own
/// parameterization, running the opposite way), with one tangent plane: the curve is
/// shared. Not always to the bit (the two sides sum the same control points in another
/// order; the tessellator evaluates a shared point once, so its output is crack-free by
/// construction): measured 8.4e-9 of the diagonal at most, 86 % of the points bit-identical.
#[test]
fn doo_sabin_neighbouring_faces_agree_along_shared_edges() {
    for name in [
        "cube",
        "mixed_polygons",
        "high_valence",
        "torus_quads",
        "tetrahedron",
        "torus_tris",
        "cube_hole",
    ] {
        let s = surface(name, Scheme::DooSabin);
        let t = &s.base_level().topo;
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        let (mut checked, mut bit_identical, mut worst, mut worst_angle) = (0, 0, 0.0f64, 0.0f64);
        for e in 0..t.edge_count() as u32 {
            let [h, h2] = t.edge_half_edges(e);
            let [f, g] = [h, h2].map(|x| t.half_edge(x).face as usize);
            if s.is_hole(f) || s.is_hole(g) {
                continue;
            }
            let (i, j) = (t.corner(h), t.corner(h2));
            for k in 0..=16 {
                let tf = k as f32 / 16.0;
                let (sf, uf) = edge_param(s.domain(f), i, tf);
                let (sg, ug) = edge_param(s.domain(g), j, 1.0 - tf);
                let a = s.evaluate(f, sf, uf);
                let b = s.evaluate(g, sg, ug);
                let d = a.position.as_dvec3().distance(b.position.as_dvec3()) / diag;
                worst = worst.max(d);
                bit_identical += usize::from(a.position == b.position);
                assert!(
                    d < 1e-6,
                    "{name}: edge {e} at t = {tf}: face {f} gives {}, face {g} gives {}",
                    a.position,
                    b.position
                );
                // Smooth surfaces: one tangent plane from both sides.
                let turn = angle(a.normal.as_dvec3(), b.normal.as_dvec3());
                worst_angle = worst_angle.max(turn);
                assert!(
                    turn < 1e-6,
                    "{name}: edge {e} at t = {tf}: normals {turn:e} rad apart"
                );
                checked += 1;
            }
        }
        eprintln!(
            "{name}: {checked} edge points, {bit_identical} bit-identical, worst {worst:e} of the \
             diagonal, normals {worst_angle:e} rad"
        );
        assert!(checked > 0, "{name}");
    }
}

/// Cages with infinitely sharp creases, boundaries and corner vertices on quads whose
/// evaluation is exact (docs/tessellation.md, "Doo-Sabin next to sharp features").
const DOO_SABIN_FEATURE_CAGES: [&str; 3] = ["grid_quads", "grid_wavy", "grid_wavy_none"];
// (fan_disk, whose triangles map to their nodes through the polygon chart, is checked by
// projection instead: node corners are not on the sub-faces' dyadic grid there.)

/// The limit points a level-L refinement knows exactly next to features — centroids of
/// faces whose corners are all smooth (invariant), midpoints of sharp edges whose ends
/// are not corner vertices (Chaikin keeps them), corner vertices — all lie on the
/// evaluated surface: each is within 1e-6 of the diagonal of an evaluated point of the
/// 2^-(L+1) grid of its face (node corners at depth L sit on it).
#[test]
fn doo_sabin_next_to_features_known_limit_points_are_evaluated_points() {
    for name in DOO_SABIN_FEATURE_CAGES {
        let s = surface(name, Scheme::DooSabin);
        assert!(s.has_exact_evaluation(), "{name}");
        for level in [2usize, 3] {
            let steps = 1usize << (level + 1);
            let mut evaluated = Vec::new();
            for face in (0..s.face_count()).filter(|&f| !s.is_hole(f)) {
                for a in 0..=steps {
                    for b in 0..=steps {
                        let uv = [a as f32 / steps as f32, b as f32 / steps as f32];
                        let e = s.evaluate(face, None, uv);
                        assert!(e.position.is_finite() && e.normal.is_finite(), "{name}");
                        assert!((e.normal.length() - 1.0).abs() < 1e-5, "{name}");
                        evaluated.push(e.position);
                    }
                }
            }
            let diag = diagonal(&evaluated);
            let (refined, positions) = s.refine(level);
            let t = &refined.topo;
            let corner = |v: u32| refined.rule[v as usize] == Rule::Corner;
            let mut known = Vec::new();
            for f in (0..t.face_count()).filter(|&f| !refined.hole[f]) {
                let face = t.face(f);
                let sharp = t
                    .face_edges(f)
                    .any(|e| refined.edge_sharpness[e as usize] > 0.0);
                if !sharp && !face.iter().any(|&v| corner(v)) {
                    let sum: DVec3 = face.iter().map(|&v| positions[v as usize]).sum();
                    known.push((sum / face.len() as f64).as_vec3());
                }
            }
            for e in 0..t.edge_count() as u32 {
                let live = t.edge_faces(e).any(|f| !refined.hole[f as usize]);
                let [a, b] = t.edge_vertices(e);
                if refined.edge_sharpness[e as usize] > 0.0 && live && !corner(a) && !corner(b) {
                    known.push(((positions[a as usize] + positions[b as usize]) * 0.5).as_vec3());
                }
            }
            for v in 0..t.vertex_count() as u32 {
                if corner(v) && refined.has_limit(v) {
                    known.push(positions[v as usize].as_vec3());
                }
            }
            let worst = known
                .iter()
                .map(|p| nearest(*p, &evaluated) / diag)
                .fold(0.0, f64::max);
            eprintln!(
                "{name} level {level}: {} known limit points, worst {worst:e} of the diagonal",
                known.len()
            );
            assert!(known.len() > 20, "{name}");
            assert!(worst < 1e-6, "{name} level {level}: {worst:e}");
        }
    }
}

/// The distance from `p` to the evaluated surface of `face`: from the nearest point of a
/// 16² grid of each patch, Gauss-Newton steps on the parameter (clamped to the patch).
fn distance_to_face(s: &SubdivSurface, face: usize, p: DVec3) -> f64 {
    let patches = sub_faces(s, face);
    let mut best = f64::INFINITY;
    for sub in patches {
        let mut start = ([0.0f32; 2], f64::INFINITY);
        for a in 0..=16 {
            for b in 0..=16 {
                let uv = [a as f32 / 16.0, b as f32 / 16.0];
                let d = s.evaluate(face, sub, uv).position.as_dvec3().distance(p);
                if d < start.1 {
                    start = (uv, d);
                }
            }
        }
        let mut uv = glam::DVec2::new(start.0[0] as f64, start.0[1] as f64);
        let mut d = start.1;
        for _ in 0..12 {
            let e = s.evaluate(face, sub, [uv.x as f32, uv.y as f32]);
            let r = e.position.as_dvec3() - p;
            d = d.min(r.length());
            let (du, dv) = (e.du.as_dvec3(), e.dv.as_dvec3());
            let jtj = glam::DMat2::from_cols(
                glam::DVec2::new(du.dot(du), du.dot(dv)),
                glam::DVec2::new(du.dot(dv), dv.dot(dv)),
            );
            if jtj.determinant().abs() < 1e-30 {
                break;
            }
            let step = jtj.inverse() * glam::DVec2::new(du.dot(r), dv.dot(r));
            uv = (uv - step).clamp(glam::DVec2::ZERO, glam::DVec2::ONE);
        }
        let e = s.evaluate(face, sub, [uv.x as f32, uv.y as f32]);
        best = best.min(d.min(e.position.as_dvec3().distance(p)));
    }
    best
}

/// On triangles next to a boundary (fan_disk: one node covers each triangle, through the
/// polygon chart) the limit points the level-2 refinement knows exactly (as in
/// `doo_sabin_next_to_features_known_limit_points_are_evaluated_points`) lie on the
/// evaluated surface: each within 1e-6 of the diagonal of its projection onto it.
#[test]
fn doo_sabin_next_to_features_on_triangles_known_limit_points_lie_on_the_surface() {
    let s = surface("fan_disk", Scheme::DooSabin);
    assert!(s.has_exact_evaluation());
    let diag = diagonal(&s.uniform_limit_mesh(2).positions);
    let (refined, positions) = s.refine(2);
    let t = &refined.topo;
    let mut known = Vec::new();
    for f in 0..t.face_count() {
        let face = t.face(f);
        if !t
            .face_edges(f)
            .any(|e| refined.edge_sharpness[e as usize] > 0.0)
        {
            let sum: DVec3 = face.iter().map(|&v| positions[v as usize]).sum();
            known.push(sum / face.len() as f64);
        }
    }
    for e in 0..t.edge_count() as u32 {
        if refined.edge_sharpness[e as usize] > 0.0 {
            let [a, b] = t.edge_vertices(e);
            known.push((positions[a as usize] + positions[b as usize]) * 0.5);
        }
    }
    let mut worst = 0.0f64;
    for p in &known {
        let d = (0..s.face_count())
            .map(|f| distance_to_face(&s, f, *p))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d / diag);
    }
    eprintln!(
        "fan_disk: {} known limit points, worst {worst:e} of the diagonal off the surface",
        known.len()
    );
    assert!(known.len() > 40);
    assert!(worst < 1e-6, "{worst:e}");
}

/// The icosahedron with an infinitely sharp loop of creases around vertex 0: every loop
/// vertex has a sector of two faces inside the loop and one of three outside (an
/// interior crease, both kinds of sector on one vertex).
const SHARP_LOOP: &str = "t crease 6/1/0 11 5 1 7 10 11 inf\n";

fn icosahedron_sharp_loop() -> SubdivSurface {
    let text = std::fs::read_to_string(format!("{CAGES}/icosahedron.obj")).unwrap() + SHARP_LOOP;
    let (cage, tags) = limn::mesh::obj::parse_obj("icosahedron_sharp_loop", &text).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// A wavy L-shaped grid of quads: its inner corner is a boundary vertex of three faces (a
/// crease sector in quads; the nodes next to it are convex quadrilaterals, not
/// rectangles).
const GRID_L: &str = "\
# L-shaped wavy quad grid: the inner corner is a boundary vertex of three faces
v -1.500000000 -1.500000000 -0.054739833
v -0.500000000 -1.500000000 -0.013545780
v 0.500000000 -1.500000000 0.047492872
v 1.500000000 -1.500000000 0.038954355
v -1.500000000 -0.500000000 -0.225063098
v -0.500000000 -0.500000000 -0.055693545
v 0.500000000 -0.500000000 0.195267182
v 1.500000000 -0.500000000 0.160161030
v -1.500000000 0.500000000 -0.225063098
v -0.500000000 0.500000000 -0.055693545
v 0.500000000 0.500000000 0.195267182
v 1.500000000 0.500000000 0.160161030
v -1.500000000 1.500000000 -0.054739833
v -0.500000000 1.500000000 -0.013545780
v 0.500000000 1.500000000 0.047492872
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 5 6 10 9
f 6 7 11 10
f 7 8 12 11
f 9 10 14 13
f 10 11 15 14
";

fn grid_l() -> SubdivSurface {
    let (cage, tags) = limn::mesh::obj::parse_obj("grid_l", GRID_L).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// Cages whose crease vertices have sectors of three or more faces: their crease points
/// are covered by crease-sector triangles, tiled by nodes of every level
/// (docs/tessellation.md, "Doo-Sabin next to sharp features").
fn sector_cages() -> Vec<(&'static str, SubdivSurface)> {
    vec![
        ("grid_tris", surface("grid_tris", Scheme::DooSabin)),
        (
            "icosahedron_open",
            surface("icosahedron_open", Scheme::DooSabin),
        ),
        ("icosahedron_sharp_loop", icosahedron_sharp_loop()),
        ("grid_l", grid_l()),
    ]
}

/// A cage of scenes/cages with `tags` (OBJ `t` lines) appended.
fn with_tags(name: &str, tags: &str) -> SubdivSurface {
    let text = std::fs::read_to_string(format!("{CAGES}/{name}.obj")).unwrap() + tags;
    let (cage, tags) = limn::mesh::obj::parse_obj(name, &text).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// Cages with a one-face sector face (every corner a crease vertex whose two sharp edges
/// are that face's): cube_crease_sharp's top (a quad), and mixed_polygons with an
/// infinitely sharp loop around its base (a pentagon, through the polygon chart); with the
/// flat face's index (docs/tessellation.md, "One-face sectors").
fn one_face_sector_cages() -> Vec<(&'static str, SubdivSurface, usize)> {
    vec![
        (
            "cube_crease_sharp",
            surface("cube_crease_sharp", Scheme::DooSabin),
            1,
        ),
        (
            "mixed_polygons_sharp_base",
            with_tags("mixed_polygons", "t crease 6/1/0 4 3 2 1 0 4 inf\n"),
            0,
        ),
    ]
}

/// A single convex pentagon in a tilted plane with an edge-only boundary: every corner is
/// a boundary vertex of one face, a one-face sector (an open cage).
const FLAT_PENTAGON: &str = "\
v 0 0 0
v 2 0 1
v 2.5 1.2 1.55
v 1 2 1
v -0.3 1 0.1
f 1 2 3 4 5
t interpolateboundary 1/0/0 2
";

fn flat_pentagon() -> SubdivSurface {
    let (cage, tags) = limn::mesh::obj::parse_obj("flat_pentagon", FLAT_PENTAGON).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// Cages with infinitely sharp corner vertices off creases (cone points): quads at a
/// vertex of valence 3, triangles at valence 5, a pentagon and two quads at valence 3
/// (docs/tessellation.md, "Doo-Sabin next to sharp features").
fn cone_cages() -> Vec<(&'static str, SubdivSurface, Vec<u32>)> {
    vec![
        (
            "cube_cone",
            with_tags("cube", "t corner 1/1/0 6 inf\n"),
            vec![6],
        ),
        (
            "icosahedron_cone",
            with_tags("icosahedron", "t corner 1/1/0 3 inf\n"),
            vec![3],
        ),
        (
            "mixed_polygons_cones",
            with_tags("mixed_polygons", "t corner 2/1/0 0 10 inf\n"),
            vec![0, 10],
        ),
    ]
}

/// The number of faces of the sector of `v` (between its sharp edges) that holds its
/// smooth edge `e`, if `v` has sharp edges.
fn sector_size(base: &limn::subdiv::level::Level, v: u32, e: u32) -> Option<usize> {
    let t = &base.topo;
    let edges = t.vertex_edges(v);
    let k = edges.len();
    let sharp = |i: usize| base.edge_sharpness[edges[i] as usize] > 0.0;
    let j = edges.iter().position(|&x| x == e)?;
    if t.is_boundary_vertex(v) {
        // Edges 0 and k − 1 are the boundary; face i lies between edges i and i + 1.
        let after = (j + 1..k).find(|&i| sharp(i))?;
        let before = (0..j).rev().find(|&i| sharp(i))?;
        return Some(after - before);
    }
    let after = (1..k).find(|&d| sharp((j + d) % k))?;
    let before = (1..k).find(|&d| sharp((j + k - d) % k))?;
    Some(after + before)
}

/// The limit points a level-`level` refinement knows exactly next to features: centroids
/// of non-hole faces without sharp edges or corner vertices (invariant; with the normal
/// of the face's cos/sin masks), midpoints of sharp edges whose ends are neither corner
/// vertices nor darts (Chaikin keeps them; at a dart the crease point is the mean of
/// the smooth corner points instead), corner vertices.
fn known_limit_points(s: &SubdivSurface, level: usize) -> (Vec<DVec3>, Vec<(DVec3, DVec3)>) {
    let (refined, positions) = s.refine(level);
    let t = &refined.topo;
    let corner = |v: u32| refined.rule[v as usize] == Rule::Corner;
    let kept = |v: u32| !matches!(refined.rule[v as usize], Rule::Corner | Rule::Dart);
    let mut points = Vec::new();
    let mut centroids = Vec::new();
    for f in (0..t.face_count()).filter(|&f| !refined.hole[f]) {
        let face = t.face(f);
        let sharp = t
            .face_edges(f)
            .any(|e| refined.edge_sharpness[e as usize] > 0.0);
        if !sharp && !face.iter().any(|&v| corner(v)) {
            let pts: Vec<DVec3> = face.iter().map(|&v| positions[v as usize]).collect();
            centroids.push(limn::subdiv::doo_sabin::face_limit(&pts));
        }
    }
    for e in 0..t.edge_count() as u32 {
        let live = t.edge_faces(e).any(|f| !refined.hole[f as usize]);
        let [a, b] = t.edge_vertices(e);
        if refined.edge_sharpness[e as usize] > 0.0 && live && kept(a) && kept(b) {
            points.push((positions[a as usize] + positions[b as usize]) * 0.5);
        }
    }
    for v in 0..t.vertex_count() as u32 {
        if corner(v) && refined.has_limit(v) {
            points.push(positions[v as usize]);
        }
    }
    points.extend(centroids.iter().map(|c| c.0));
    (points, centroids)
}

/// Asserts that the limit points the level-2 and level-3 refinements of `s` know exactly
/// lie on its evaluated surface (within `tolerance` of the diagonal of their projection
/// onto it) and that at face centroids the evaluated normal is the face's cos/sin-mask
/// normal (1e-6 rad).
fn known_points_lie_on_the_surface(name: &str, s: &SubdivSurface, tolerance: f64) {
    let diag = diagonal(&s.uniform_limit_mesh(2).positions);
    let projector = Projector::new(s);
    for level in [2, 3] {
        let (known, centroids) = known_limit_points(s, level);
        let mut worst = 0.0f64;
        for p in &known {
            worst = worst.max(projector.project(*p).0 / diag);
        }
        let mut worst_angle = 0.0f64;
        for (c, n) in &centroids {
            let (_, face, sub, uv) = projector.project(*c);
            let e = s.evaluate(face, sub, uv);
            worst_angle = worst_angle.max(angle(e.normal.as_dvec3(), *n));
        }
        eprintln!(
            "{name} level {level}: {} known limit points, worst {worst:e} of the diagonal \
             off the surface; normals at {} centroids {worst_angle:e} rad",
            known.len(),
            centroids.len()
        );
        assert!(known.len() > 40, "{name}");
        assert!(worst < tolerance, "{name} level {level}: {worst:e}");
        assert!(
            worst_angle < 1e-6,
            "{name} level {level}: {worst_angle:e} rad"
        );
    }
}

/// Projection onto the evaluated surface: from the nearest samples of a 16² grid of each
/// patch, Gauss-Newton steps on the parameter (clamped to the patch).
struct Projector<'a> {
    s: &'a SubdivSurface,
    samples: Vec<(usize, Option<u32>, glam::DVec2, DVec3)>,
}

impl<'a> Projector<'a> {
    fn new(s: &'a SubdivSurface) -> Self {
        let mut samples = Vec::new();
        for face in (0..s.face_count()).filter(|&f| !s.is_hole(f)) {
            let patches = sub_faces(s, face);
            for sub in patches {
                for a in 0..=16 {
                    for b in 0..=16 {
                        let uv = glam::DVec2::new(a as f64 / 16.0, b as f64 / 16.0);
                        let e = s.evaluate(face, sub, [uv.x as f32, uv.y as f32]);
                        samples.push((face, sub, uv, e.position.as_dvec3()));
                    }
                }
            }
        }
        Projector { s, samples }
    }

    /// The nearest evaluated point to `p`: (distance, face, sub-face, uv).
    fn project(&self, p: DVec3) -> (f64, usize, Option<u32>, [f32; 2]) {
        let mut starts: Vec<(f64, usize)> = self
            .samples
            .iter()
            .enumerate()
            .map(|(i, q)| (q.3.distance_squared(p), i))
            .collect();
        let nearest = 6.min(starts.len() - 1);
        starts.select_nth_unstable_by(nearest, |a, b| a.0.total_cmp(&b.0));
        let mut best = (f64::INFINITY, 0, None, [0.0f32; 2]);
        for &(_, i) in &starts[..nearest] {
            let (face, sub, start, _) = self.samples[i];
            let mut uv = start;
            for _ in 0..12 {
                let uvf = [uv.x as f32, uv.y as f32];
                let e = self.s.evaluate(face, sub, uvf);
                let r = e.position.as_dvec3() - p;
                if r.length() < best.0 {
                    best = (r.length(), face, sub, uvf);
                }
                let (du, dv) = (e.du.as_dvec3(), e.dv.as_dvec3());
                let jtj = glam::DMat2::from_cols(
                    glam::DVec2::new(du.dot(du), du.dot(dv)),
                    glam::DVec2::new(du.dot(dv), dv.dot(dv)),
                );
                if jtj.determinant().abs() < 1e-30 {
                    break;
                }
                let step = jtj.inverse() * glam::DVec2::new(du.dot(r), dv.dot(r));
                uv = (uv - step).clamp(glam::DVec2::ZERO, glam::DVec2::ONE);
            }
        }
        best
    }
}

/// Next to crease vertices of three or more faces, the limit points the level-2 and
/// level-3 refinements know exactly lie on the evaluated surface (each within 1e-6 of
/// the diagonal of its projection onto it), and at face centroids the evaluated normal
/// is that of the face's cos/sin masks (1e-6 rad).
#[test]
fn doo_sabin_crease_sectors_known_limit_points_lie_on_the_surface() {
    for (name, s) in sector_cages() {
        assert!(s.has_exact_evaluation(), "{name}");
        known_points_lie_on_the_surface(name, &s, 1e-6);
    }
}

/// The parameterization next to crease vertices of three or more faces: the points at
/// quarters of every cage edge whose ends are no corner vertices (as seen from each of
/// its faces) are limit points the level-2 refinement knows exactly — on a crease the
/// midpoints of the level-2 crease edges (the limit B-spline's knots), inside the
/// centroids of the E-faces between the sector faces.
#[test]
fn doo_sabin_crease_sectors_edge_quarters_are_known_limit_points() {
    for (name, s) in sector_cages() {
        let base = s.base_level();
        let t = &base.topo;
        let (known2, _) = known_limit_points(&s, 2);
        let (known3, _) = known_limit_points(&s, 3);
        let diag = diagonal(&s.uniform_limit_mesh(2).positions);
        // A crease vertex's sector of two faces puts its chord in the E-face of the edge
        // between them, whose anchor is the vertex: one level-1 node spans that edge, so
        // its quarters are level-3 points.
        let spans = |v: u32, e: u32| sector_size(base, v, e) == Some(2);
        let (mut worst, mut checked) = (0.0f64, 0);
        for face in (0..s.face_count()).filter(|&f| !s.is_hole(f)) {
            let verts = s.face_vertices(face);
            let n = verts.len();
            for e in 0..n {
                let (a, b) = (verts[e], verts[(e + 1) % n]);
                if base.rule[a as usize] == Rule::Corner || base.rule[b as usize] == Rule::Corner {
                    continue;
                }
                let edge = t.find_edge(a, b).unwrap();
                let sharp = base.edge_sharpness[edge as usize] > 0.0;
                let spanned = !sharp && (spans(a, edge) || spans(b, edge));
                let known = if spanned { &known3 } else { &known2 };
                for k in 0..=4 {
                    let (sub, uv) = edge_param(s.domain(face), e, k as f32 / 4.0);
                    let p = s.evaluate(face, sub, uv).position.as_dvec3();
                    let d = known
                        .iter()
                        .map(|q| q.distance(p))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d / diag);
                    checked += 1;
                }
            }
        }
        eprintln!("{name}: {checked} edge quarter points, worst {worst:e} of the diagonal");
        assert!(checked > 100, "{name}");
        assert!(worst < 1e-6, "{name}: {worst:e}");
    }
}

/// Next to crease vertices of three or more faces: the two faces of every interior cage
/// edge evaluate the same points along it, with one tangent plane unless the edge is a
/// crease; where the smooth
/// evaluation applies (sub-faces at corners whose cage star has no feature) the one for
/// features gives its surface (derivatives: `doo_sabin_eval`'s unit tests); the adaptive
/// tessellation is watertight.
#[test]
fn doo_sabin_crease_sectors_are_consistent() {
    for (name, s) in sector_cages() {
        let base = s.base_level();
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        // One tangent plane across smooth edges (a crease has two).
        let smooth = |e: u32, _: [u32; 2], _: u32| base.edge_sharpness[e as usize] == 0.0;
        assert_faces_agree_along_edges(name, &s, smooth);
        assert_feature_nodes_match_the_smooth_evaluation(name, &s, diag);
        assert_watertight_open(name, &s);
    }
}

/// At corner vertices off creases: the limit points the level-2 and level-3 refinements
/// know exactly (the corner vertices among them) lie on the evaluated surface, with the
/// faces' cos/sin-mask normals at centroids; every face evaluates its corner at a cone
/// point to the cage vertex.
#[test]
fn doo_sabin_cone_points_known_limit_points_lie_on_the_surface() {
    for (name, s, cones) in cone_cages() {
        assert!(s.has_exact_evaluation(), "{name}");
        known_points_lie_on_the_surface(name, &s, 1e-7);
        let mut at_cones = 0;
        for face in 0..s.face_count() {
            let verts = s.face_vertices(face);
            for (i, v) in verts.iter().enumerate() {
                if !cones.contains(v) {
                    continue;
                }
                let (sub, uv) = edge_param(s.domain(face), i, 0.0);
                let e = s.evaluate(face, sub, uv);
                let cage = s.cage().positions[*v as usize];
                assert!(
                    e.position.distance(cage) < 1e-6 && e.normal.is_finite(),
                    "{name}: face {face} at cone {v}: {:?} against {cage:?}",
                    e.position
                );
                at_cones += 1;
            }
        }
        assert!(at_cones >= 3, "{name}");
    }
}

/// At corner vertices off creases: the two faces of every cage edge evaluate the same
/// points along it, with one tangent plane except at the cone point; where the smooth
/// evaluation applies the one for features gives its surface; every point of a fine grid
/// over each face's chart lies in exactly one region of its cover; the adaptive
/// tessellation is watertight.
#[test]
fn doo_sabin_cone_points_are_consistent() {
    for (name, s, cones) in cone_cages() {
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        // The apex has no tangent plane: normals are compared everywhere else.
        let off_cone = |_: u32, [a0, b0]: [u32; 2], k: u32| {
            !((k == 0 && cones.contains(&a0)) || (k == 32 && cones.contains(&b0)))
        };
        let EdgeAgreement {
            points: edge_points,
            worst,
            worst_angle,
            ..
        } = edge_agreement(&s, 32, off_cone);
        eprintln!(
            "{name}: {edge_points} edge points, faces {worst:e} of the diagonal and \
             {worst_angle:e} rad apart"
        );
        assert!(edge_points > 100, "{name}");
        assert!(worst < 1e-7, "{name}: {worst:e}");
        assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");

        let (mut worst_smooth, mut compared) = (0.0f64, 0);
        for face in 0..s.face_count() {
            assert!(
                doo_sabin_eval::cover_tiles_face(&s, face, 101),
                "{name}: face {face} not tiled"
            );
            let (worst, _, n) = smooth_against_feature(name, &s, face, 0.0, diag);
            worst_smooth = worst_smooth.max(worst);
            compared += n;
        }
        eprintln!("{name}: {compared} samples against the smooth evaluation, {worst_smooth:e}");
        assert!(worst_smooth < 1e-7, "{name}: {worst_smooth:e}");
        assert_watertight(name, &s);
    }
}

/// On the icosahedron's sharp loop (an interior crease) the evaluated crease, seen from
/// both faces of every loop edge, lies on the closed quadratic B-spline of the loop
/// polygon; the adaptive tessellation is watertight.
#[test]
fn doo_sabin_interior_crease_loop_is_the_closed_quadratic_bspline() {
    let s = icosahedron_sharp_loop();
    assert!(s.has_exact_evaluation());
    let p0 = s.base_positions();
    let mut curve: Vec<DVec3> = [11, 5, 1, 7, 10, 11].iter().map(|&v| p0[v]).collect();
    for _ in 0..12 {
        curve = closed_chaikin(&curve);
    }
    let t = &s.base_level().topo;
    let diag = diagonal(&s.cage().positions);
    let (mut worst, mut samples) = (0.0f64, 0);
    for face in 0..s.face_count() {
        let verts = s.face_vertices(face);
        for e in 0..3 {
            let edge = t.find_edge(verts[e], verts[(e + 1) % 3]).unwrap();
            if s.base_level().edge_sharpness[edge as usize] == 0.0 {
                continue;
            }
            for k in 0..=16 {
                let (sub, uv) = edge_param(s.domain(face), e, k as f32 / 16.0);
                let p = s.evaluate(face, sub, uv).position.as_dvec3();
                let d = polyline_distance(p, &curve);
                worst = worst.max(d / diag);
                samples += 1;
            }
        }
    }
    eprintln!(
        "icosahedron_sharp_loop: {samples} crease points, worst {worst:e} of the diagonal off \
         the B-spline"
    );
    assert_eq!(samples, 10 * 17);
    assert!(worst < 1e-6, "{worst:e}");
    assert_watertight("icosahedron_sharp_loop", &s);
}

/// One step of Doo–Sabin's boundary rule on an open boundary chain between two corner
/// vertices: the corners stay, an edge next to a corner gets its midpoint at the other
/// end, every other edge Chaikin's ¾–¼ points.
fn clamped_chaikin(chain: &[DVec3]) -> Vec<DVec3> {
    let m = chain.len() - 1;
    let mut out = vec![chain[0]];
    for i in 0..m {
        let (a, b) = (chain[i], chain[i + 1]);
        if i > 0 {
            out.push(if i + 1 == m {
                0.5 * (a + b)
            } else {
                0.75 * a + 0.25 * b
            });
        }
        if i + 1 < m {
            out.push(if i == 0 {
                0.5 * (a + b)
            } else {
                0.25 * a + 0.75 * b
            });
        }
    }
    out.push(chain[m]);
    out
}

/// The limit boundary of an edge-and-corner cage is the clamped quadratic B-spline of
/// each boundary chain between corners (Chaikin's corner cutting with the corners kept),
/// of a boundary loop without corners its closed quadratic B-spline: points evaluated
/// along every boundary edge lie on it (the chain refined 12 times).
#[test]
fn doo_sabin_boundary_is_the_clamped_quadratic_bspline_of_the_boundary_polygon() {
    let cages = [
        "grid_quads",
        "grid_wavy",
        "fan_disk",
        "grid_tris",
        "icosahedron_open",
    ]
    .map(|name| (name, surface(name, Scheme::DooSabin)))
    .into_iter()
    .chain([("grid_l", grid_l())]);
    for (name, s) in cages {
        let base = s.base_level();
        let t = &base.topo;
        let p0 = s.base_positions();
        // Walk the boundary from a corner vertex, cutting it into chains at corners.
        let next_on_boundary = |v: u32, from: u32| -> u32 {
            t.vertex_edges(v)
                .iter()
                .filter(|&&e| t.is_boundary_edge(e))
                .map(|&e| t.other_vertex(e, v))
                .find(|&w| w != from)
                .unwrap()
        };
        let corner = (0..t.vertex_count() as u32).find(|&v| base.rule[v as usize] == Rule::Corner);
        let start = corner.unwrap_or_else(|| {
            (0..t.vertex_count() as u32)
                .find(|&v| t.is_boundary_vertex(v))
                .unwrap()
        });
        let mut chains: Vec<Vec<DVec3>> = vec![vec![p0[start as usize]]];
        let (mut prev, mut v) = (u32::MAX, start);
        loop {
            let w = next_on_boundary(v, prev);
            chains.last_mut().unwrap().push(p0[w as usize]);
            if w == start {
                break;
            }
            if base.rule[w as usize] == Rule::Corner {
                chains.push(vec![p0[w as usize]]);
            }
            (prev, v) = (v, w);
        }
        let curves: Vec<Vec<DVec3>> = chains
            .into_iter()
            .map(|mut c| {
                for _ in 0..12 {
                    c = if corner.is_some() {
                        clamped_chaikin(&c)
                    } else {
                        closed_chaikin(&c)
                    };
                }
                c
            })
            .collect();
        let diag = diagonal(&s.cage().positions);
        let mut worst = 0.0f64;
        let mut samples = 0;
        for face in 0..s.face_count() {
            let n = s.face_vertices(face).len();
            for e in 0..n {
                let [a, b] = [s.face_vertices(face)[e], s.face_vertices(face)[(e + 1) % n]];
                let edge = t.find_edge(a, b).unwrap();
                if !t.is_boundary_edge(edge) {
                    continue;
                }
                for k in 0..=16 {
                    let (sub, uv) = edge_param(s.domain(face), e, k as f32 / 16.0);
                    let p = s.evaluate(face, sub, uv).position.as_dvec3();
                    let d = curves
                        .iter()
                        .map(|c| polyline_distance(p, c))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d / diag);
                    samples += 1;
                }
            }
        }
        eprintln!(
            "{name}: {samples} boundary points, worst {worst:e} of the diagonal off the B-spline"
        );
        assert!(samples > 0 && worst < 1e-6, "{name}: {worst:e}");
    }
}

/// One step of Chaikin's corner cutting on a closed polygon.
fn closed_chaikin(closed: &[DVec3]) -> Vec<DVec3> {
    // The walk repeats the start at the end.
    let m = closed.len() - 1;
    let mut out = Vec::with_capacity(2 * m + 1);
    for i in 0..m {
        let (a, b) = (closed[i], closed[(i + 1) % m]);
        out.push(0.75 * a + 0.25 * b);
        out.push(0.25 * a + 0.75 * b);
    }
    out.push(out[0]);
    out
}

/// Distance from `p` to the polyline through `curve`.
fn polyline_distance(p: DVec3, curve: &[DVec3]) -> f64 {
    curve
        .windows(2)
        .map(|w| segment_distance(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    p.distance(a + t * ab)
}

/// Where both evaluations apply (every quad of a smooth cage; on an open grid the
/// quadrants at corners whose cage star has no boundary edge, `evaluate` taking the
/// feature path elsewhere) the one for features gives the smooth one's surface.
#[test]
fn doo_sabin_feature_evaluation_agrees_with_the_smooth_one() {
    for name in ["cube", "torus_quads", "grid_quads", "grid_wavy"] {
        let s = surface(name, Scheme::DooSabin);
        let diag = diagonal(&s.cage().positions);
        let (mut worst, mut worst_angle, mut compared) = (0.0f64, 0.0f64, 0);
        for face in 0..s.face_count() {
            for a in 0..=8 {
                for b in 0..=8 {
                    let uv = [
                        (a as f32 / 8.0 + 0.013 * (b % 2) as f32).min(1.0),
                        b as f32 / 8.0,
                    ];
                    let smooth = s.evaluate(face, None, uv);
                    let feature = doo_sabin_eval::evaluate_next_to_features(&s, face, None, uv)
                        .unwrap_or_else(|| panic!("{name}: face {face} has no feature nodes"));
                    worst = worst.max(
                        smooth
                            .position
                            .as_dvec3()
                            .distance(feature.position.as_dvec3())
                            / diag,
                    );
                    worst_angle =
                        worst_angle.max(angle(smooth.normal.as_dvec3(), feature.normal.as_dvec3()));
                    compared += 1;
                }
            }
        }
        eprintln!(
            "{name}: {compared} samples, {worst:e} of the diagonal, normals {worst_angle:e} rad"
        );
        assert!(worst < 1e-7, "{name}: {worst:e}");
        assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");
    }
}

/// Normals against those of a level-4 refined mesh: each level-4 face's centroid is a
/// limit point (a dyadic point of a sub-face) with the normal of the face's cos/sin
/// masks, matched by position.
#[test]
fn doo_sabin_normals_match_the_refined_mesh() {
    for name in ["cube", "mixed_polygons"] {
        let s = surface(name, Scheme::DooSabin);
        let (refined, positions) = s.refine(4);
        let reference: Vec<(Vec3, DVec3)> = (0..refined.topo.face_count())
            .map(|f| {
                let pts: Vec<DVec3> = refined
                    .topo
                    .face(f)
                    .iter()
                    .map(|&v| positions[v as usize])
                    .collect();
                let (c, n) = limn::subdiv::doo_sabin::face_limit(&pts);
                (c.as_vec3(), n)
            })
            .collect();
        let mut worst = 0.0f64;
        for (p, n) in grid_points(&s, 1.0 / 16.0) {
            let (_, rn) = reference
                .iter()
                .min_by(|a, b| a.0.distance(p).total_cmp(&b.0.distance(p)))
                .unwrap();
            worst = worst.max(angle(n.as_dvec3(), *rn));
        }
        eprintln!("{name}: normal angle {worst:e} rad");
        assert!(worst < 1e-6, "{name}: {worst:e} rad");
    }
}

/// On a regular closed grid (the quad torus: every vertex valence 4) Doo–Sabin is the
/// biquadratic B-spline of the cage: sub-face i of face f is the quadrant towards f of
/// the patch of vertex i, over the cage's 3×3 grid around vertex i.
#[test]
fn doo_sabin_regular_patches_are_biquadratic() {
    let s = surface("torus_quads", Scheme::DooSabin);
    let t = &s.base_level().topo;
    let p = |v: u32| s.cage().positions[v as usize].as_dvec3();
    let diag = diagonal(&s.cage().positions);
    let mut worst = 0.0f64;
    for face in 0..s.face_count() {
        let verts = s.cage().face(face);
        // Corner 0 of `face`: its 3×3 grid with the face in the (+u, +v) quadrant.
        let next = |i: usize| verts[(i + 1) % 4];
        let (c, a, diag_v, b) = (verts[0], next(0), next(1), next(2));
        // Across edge c→a and across edge b→c: the neighbouring faces' far vertices.
        let across = |x: u32, y: u32| -> [u32; 2] {
            let g = (0..t.face_count())
                .find(|&g| {
                    let f = s.cage().face(g);
                    (0..4).any(|i| f[i] == y && f[(i + 1) % 4] == x)
                })
                .unwrap();
            let f = s.cage().face(g);
            let i = (0..4).find(|&i| f[i] == y).unwrap();
            // f: y → x → far1 → far2 (far1 next to x, far2 next to y).
            [f[(i + 2) % 4], f[(i + 3) % 4]]
        };
        let [c_out_a, a_out] = across(c, a); // beyond edge c–a: next to c, next to a
        let [b_out, c_out_b] = across(b, c); // beyond edge b–c: next to b, next to c
        let [_, corner_out] = across(c, c_out_a); // diagonal beyond c
        let mut g = [[DVec3::ZERO; 3]; 3];
        // i along c→a, j along c→b; c at (1,1).
        g[1][1] = p(c);
        g[2][1] = p(a);
        g[1][2] = p(b);
        g[2][2] = p(diag_v);
        g[2][0] = p(a_out);
        g[1][0] = p(c_out_a);
        g[0][1] = p(c_out_b);
        g[0][2] = p(b_out);
        g[0][0] = p(corner_out);
        for (u, v) in [
            (0.1, 0.2),
            (0.37, 0.05),
            (0.49, 0.49),
            (0.25, 0.4),
            (0.0, 0.3),
        ] {
            // Quad quadrant 0 (u, v < ½) is sub-face 0 at (2u, 2v) = patch (½ + u, ½ + v).
            let e = s.evaluate(face, None, [u as f32, v as f32]);
            let (bu, _) = quadratic_basis(0.5 + u);
            let (bv, _) = quadratic_basis(0.5 + v);
            let mut expect = DVec3::ZERO;
            for i in 0..3 {
                for j in 0..3 {
                    expect += g[i][j] * (bu[i] * bv[j]);
                }
            }
            worst = worst.max(e.position.as_dvec3().distance(expect) / diag);
        }
    }
    assert!(worst < 1e-6, "{worst:e} of the diagonal");
}

fn quadratic_basis(t: f64) -> ([f64; 3], [f64; 3]) {
    let b = [0.5 * (1.0 - t).powi(2), 0.5 + t - t * t, 0.5 * t * t];
    (b, [t - 1.0, 1.0 - 2.0 * t, t])
}

#[test]
fn doo_sabin_tessellation_is_watertight() {
    for name in DOO_SABIN_CAGES {
        assert_watertight(name, &surface(name, Scheme::DooSabin));
    }
}

/// Eyelight image of a butterfly icosahedron: `level` uniform, or adaptive when `None`.
fn render_icosahedron(level: Option<u32>) -> limn::image::RgbImage {
    render_cage("icosahedron", "butterfly", [0.6, -5.5, 1.4], level)
}

/// The scene `render_cage_with` renders: `cage` (scenes/cages/) with `scheme`, seen from
/// `eye` by a 48² camera; uniform at `level`, else adaptive at dicing rate 1.
fn cage_scene(
    cage: &str,
    scheme: &str,
    eye: [f32; 3],
    level: Option<u32>,
    extra: &str,
) -> limn::scene::SceneFile {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes");
    cage_scene_in(std::path::Path::new(dir), cage, scheme, eye, level, extra)
}

/// [`cage_scene`] with the cage read from `dir`/cages/ instead of scenes/cages/.
fn cage_scene_in(
    dir: &std::path::Path,
    cage: &str,
    scheme: &str,
    eye: [f32; 3],
    level: Option<u32>,
    extra: &str,
) -> limn::scene::SceneFile {
    let tess = level.map_or("{ dicing_rate = 1.0 }".to_string(), |l| {
        format!("{{ mode = \"uniform\", level = {l} }}")
    });
    let scene = format!(
        r#"
[camera]
position = [{}, {}, {}]
look_at = [0, 0, 0]
fov = 40
[film]
width = 48
height = 48
[[objects]]
type = "subdiv"
file = "cages/{cage}.obj"
scheme = "{scheme}"
tessellation = {tess}
{extra}
"#,
        eye[0], eye[1], eye[2]
    );
    limn::scene::SceneFile::parse(&scene, &format!("{cage}.toml"), dir.into()).unwrap()
}

/// Eyelight image (48², 4 spp) of a cage of scenes/cages with `scheme`, from `eye`
/// towards the origin: `level` uniform, or adaptive when `None`.
fn render_cage(
    cage: &str,
    scheme: &str,
    eye: [f32; 3],
    level: Option<u32>,
) -> limn::image::RgbImage {
    render_cage_with(cage, scheme, eye, level, "")
}

/// [`render_cage`] with `extra` lines (such as scene creases) in the object's table.
fn render_cage_with(
    cage: &str,
    scheme: &str,
    eye: [f32; 3],
    level: Option<u32>,
    extra: &str,
) -> limn::image::RgbImage {
    render_scene(&cage_scene(cage, scheme, eye, level, extra))
}

/// The eyelight render of `file` (4 spp, Sobol, seed 7).
fn render_scene(file: &limn::scene::SceneFile) -> limn::image::RgbImage {
    use limn::render::sampler::SamplerKind;
    use limn::render::{render, IntegratorSettings, RenderSettings, World};
    use limn::scene::format::{EyelightNormal, IntegratorKind};
    use limn::scene::{build_scene, BuildOptions};
    let s = build_scene(file, &BuildOptions::default()).unwrap();
    let world = World::new(s.camera, s.meshes, s.materials, s.lights);
    let settings = RenderSettings {
        spp: 4,
        seed: 7,
        sampler: SamplerKind::Sobol,
        integrator: IntegratorSettings {
            kind: IntegratorKind::Eyelight,
            max_depth: 1,
            rr_depth: 1,
            eyelight_normal: EyelightNormal::Shading,
        },
        pixel_corner: false,
        aovs: vec![],
        progress: false,
    };
    render(&world, &settings).beauty
}

/// The Doo-Sabin surface of grid cage `cage` has exact evaluation, and its adaptive render
/// (eye over the grid) matches the uniform level-6 limit mesh, which level 1 does not.
fn doo_sabin_grid_renders_like_the_uniform_limit_mesh(cage: &str) {
    assert!(
        surface(cage, Scheme::DooSabin).has_exact_evaluation(),
        "{cage}"
    );
    let eye = [2.5, -6.0, 5.0];
    let render = |level| render_cage(cage, "doo-sabin", eye, level);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// A Doo-Sabin grid with a pinned-corner boundary now renders from the adaptive
/// tessellation (exact evaluation next to the boundary), like its uniform level-6 limit
/// mesh; a level-1 mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_grid_renders_like_the_uniform_limit_mesh() {
    doo_sabin_grid_renders_like_the_uniform_limit_mesh("grid_wavy");
}

/// A Doo-Sabin triangle grid, whose boundary vertices have three faces (crease sectors),
/// renders from the adaptive tessellation like its uniform level-6 limit mesh; a level-1
/// mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_triangle_grid_renders_like_the_uniform_limit_mesh() {
    doo_sabin_grid_renders_like_the_uniform_limit_mesh("grid_tris");
}

/// The Doo-Sabin icosahedron with an infinitely sharp loop (an interior crease with
/// sectors of two and three faces) renders from the adaptive tessellation like its uniform
/// level-6 limit mesh; a level-1 mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_sharp_loop_renders_like_the_uniform_limit_mesh() {
    // The scene's crease is `SHARP_LOOP`'s: the surface is exact, so rendered adaptively.
    assert!(icosahedron_sharp_loop().has_exact_evaluation());
    let creases = "creases = [{ vertices = [11, 5, 1, 7, 10, 11], sharpness = inf }]";
    let eye = [0.6, -5.5, 1.4];
    let render = |level| render_cage_with("icosahedron", "doo-sabin", eye, level, creases);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// The Doo-Sabin cube with an infinitely sharp corner off creases (a cone point) renders
/// from the adaptive tessellation like its uniform level-6 limit mesh away from the cone
/// point; a level-1 mesh, for scale, does not. Within a few pixels of the cone point the
/// uniform meshes are no reference: their faces there shrink by only 0.86 per level and
/// share one averaged normal at the point (docs/tessellation.md).
#[test]
fn adaptive_doo_sabin_cone_point_renders_like_the_uniform_limit_mesh() {
    assert!(with_tags("cube", "t corner 1/1/0 6 inf\n").has_exact_evaluation());
    let corners = "corners = [{ vertex = 6, sharpness = inf }]";
    let eye = [3.0, 4.0, 5.0];
    let render = |level| render_cage_with("cube", "doo-sabin", eye, level, corners);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    let full = limn::diff::metrics::compute(&reference, &adaptive, 0.05).rmse;
    let view = Camera::look_at(Vec3::from(eye), Vec3::ZERO, Vec3::Y, 40.0, 48, 48);
    let apex = view.project(Vec3::ONE).unwrap();
    // The uniform meshes' streaks reach about 6 pixels from the cone point at this size.
    let masked = |img: &limn::image::RgbImage| {
        let mut out = img.clone();
        for y in 0..img.height {
            for x in 0..img.width {
                let centre = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                if centre.distance(apex) < 6.0 {
                    out.set(x, y, [0.0; 3]);
                }
            }
        }
        out
    };
    eprintln!("whole image: rmse adaptive {full:e}; outside 6 pixels of the cone point:");
    assert_adaptive_matches_reference(&masked(&reference), &masked(&adaptive), &masked(&coarse));
}

/// The adaptive butterfly surface renders like the uniform level-6 limit mesh; a level-1
/// mesh, for scale, does not.
#[test]
fn adaptive_butterfly_renders_like_the_uniform_limit_mesh() {
    let reference = render_icosahedron(Some(6));
    // Measured 6.7e-4 (the primal path this replaced: 4.8e-2).
    assert_adaptive_matches_reference(
        &reference,
        &render_icosahedron(None),
        &render_icosahedron(Some(1)),
    );
}

/// The adaptive render is within RMSE 5e-3 of the uniform limit mesh's `reference`, and
/// the level-1 mesh's (`coarse`) is more than 4 times farther off, for scale.
fn assert_adaptive_matches_reference(
    reference: &limn::image::RgbImage,
    adaptive: &limn::image::RgbImage,
    coarse: &limn::image::RgbImage,
) {
    let adaptive = limn::diff::metrics::compute(reference, adaptive, 0.05);
    let coarse = limn::diff::metrics::compute(reference, coarse, 0.05);
    eprintln!(
        "rmse adaptive {:e}, level 1 {:e}",
        adaptive.rmse, coarse.rmse
    );
    assert!(adaptive.rmse < 5e-3, "adaptive rmse {:e}", adaptive.rmse);
    assert!(
        coarse.rmse > 4.0 * adaptive.rmse,
        "level 1 rmse {:e}",
        coarse.rmse
    );
}

/// One-face sectors: the limit points the level-2 and level-3 refinements know exactly
/// (on the flat face: midpoints of its sharp F-face edges, on its crease curve) lie on the
/// evaluated surface, with the cos/sin-mask normals at centroids.
#[test]
fn doo_sabin_one_face_sectors_known_limit_points_lie_on_the_surface() {
    for (name, s, _) in one_face_sector_cages() {
        assert!(s.has_exact_evaluation(), "{name}");
        known_points_lie_on_the_surface(name, &s, 1e-6);
    }
}

/// The points of a `steps`² grid over each patch of `face`: (sub-face, grid of samples).
fn face_grids(
    s: &SubdivSurface,
    face: usize,
    steps: usize,
) -> Vec<Vec<Vec<limn::tess::LimitSample>>> {
    let patches = sub_faces(s, face);
    patches
        .into_iter()
        .map(|sub| {
            (0..=steps)
                .map(|i| {
                    (0..=steps)
                        .map(|j| {
                            let uv = [i as f32 / steps as f32, j as f32 / steps as f32];
                            s.evaluate(face, sub, uv)
                        })
                        .collect()
                })
                .collect()
        })
        .collect()
}

/// A one-face sector face is the flat region inside the closed quadratic B-spline of its
/// polygon: its sides lie on that curve (the polygon refined 12 times by Chaikin), every
/// point lies in the polygon's plane with the plane's normal (oriented by the winding),
/// the map is one to one (every cell of a 64² grid over each patch is positively
/// oriented in the plane, including the cells at the chart's corners, where a [0,1]² fill
/// would degenerate; no angle of their triangles below 10°), and the evaluated region's
/// area is the curve's. Also on a lone tilted pentagon with an edge-only boundary, whose
/// tessellation must be watertight up to its boundary.
#[test]
fn doo_sabin_one_face_sector_is_the_flat_region_inside_its_crease_curve() {
    let open = ("flat_pentagon", flat_pentagon(), 0);
    for (name, s, face) in one_face_sector_cages().into_iter().chain([open]) {
        assert!(s.has_exact_evaluation(), "{name}");
        let p0 = s.base_positions();
        let polygon: Vec<DVec3> = s
            .face_vertices(face)
            .iter()
            .map(|&v| p0[v as usize])
            .collect();
        let n = polygon.len();
        let centre = polygon.iter().sum::<DVec3>() / n as f64;
        let normal = (0..n)
            .map(|k| (polygon[k] - centre).cross(polygon[(k + 1) % n] - centre))
            .sum::<DVec3>()
            .normalize();
        let mut curve: Vec<DVec3> = polygon.iter().copied().chain([polygon[0]]).collect();
        for _ in 0..12 {
            curve = closed_chaikin(&curve);
        }
        let curve_area = 0.5
            * curve
                .windows(2)
                .map(|w| (w[0] - centre).cross(w[1] - centre).dot(normal))
                .sum::<f64>();
        let diag = diagonal(&s.cage().positions);
        // The knots of the level-5 Chaikin polygon: its edge midpoints.
        let mut level5: Vec<DVec3> = polygon.iter().copied().chain([polygon[0]]).collect();
        for _ in 0..5 {
            level5 = closed_chaikin(&level5);
        }
        let knots: Vec<DVec3> = level5.windows(2).map(|w| (w[0] + w[1]) * 0.5).collect();
        // Sides on the crease curve, with the neighbours' parameter: t = k/32 along a cage
        // edge is a level-5 knot.
        let (mut worst_side, mut worst_knot) = (0.0f64, 0.0f64);
        for e in 0..n {
            for k in 0..=32 {
                let (sub, uv) = edge_param(s.domain(face), e, k as f32 / 32.0);
                let p = s.evaluate(face, sub, uv).position.as_dvec3();
                let d = polyline_distance(p, &curve);
                worst_side = worst_side.max(d / diag);
                let knot = knots
                    .iter()
                    .map(|q| q.distance(p))
                    .fold(f64::INFINITY, f64::min);
                worst_knot = worst_knot.max(knot / diag);
            }
        }
        // Plane, normal, orientation and area over the grid's cells.
        let (mut off_plane, mut worst_normal, mut area, mut cells, mut smallest) =
            (0.0f64, 0.0f64, 0.0f64, 0, f64::INFINITY);
        // The smallest angle of the triangles of the cells at a patch's corners.
        let mut sharpest = f64::INFINITY;
        for grid in face_grids(&s, face, 64) {
            for (i, row) in grid.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    let p = e.position.as_dvec3();
                    off_plane = off_plane.max((p - centre).dot(normal).abs() / diag);
                    worst_normal = worst_normal.max(angle(e.normal.as_dvec3(), normal));
                    if i == 64 || j == 64 {
                        continue;
                    }
                    let q = [
                        p,
                        grid[i + 1][j].position.as_dvec3(),
                        grid[i + 1][j + 1].position.as_dvec3(),
                        row[j + 1].position.as_dvec3(),
                    ];
                    // Split along the diagonal through the patch corner of the quadrant, as
                    // the tessellator's ring does at a patch corner.
                    let halves = if (i < 32) == (j < 32) {
                        [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
                    } else {
                        [(q[0], q[1], q[3]), (q[1], q[2], q[3])]
                    };
                    for (a, b, c) in halves {
                        let twice = (b - a).cross(c - a).dot(normal);
                        smallest = smallest.min(twice);
                        area += 0.5 * twice;
                        if (i == 0 || i == 63) && (j == 0 || j == 63) {
                            let corner = |a: DVec3, b: DVec3, c: DVec3| angle(b - a, c - a);
                            sharpest = sharpest
                                .min(corner(a, b, c))
                                .min(corner(b, c, a))
                                .min(corner(c, a, b));
                        }
                    }
                    cells += 1;
                }
            }
        }
        eprintln!(
            "{name}: face {face}: sides {worst_side:e} of the diagonal off the B-spline, \
             {worst_knot:e} off its level-5 knots; \
             {cells} cells, points {off_plane:e} off the plane, normals {worst_normal:e} rad \
             off; smallest doubled triangle area {smallest:e}, smallest angle at a patch \
             corner's cell {:.1}°; area {area} against the \
             curve's {curve_area} (chords: {:e} relative)",
            sharpest.to_degrees(),
            (curve_area - area) / curve_area
        );
        assert!(worst_side < 1e-7, "{name}: {worst_side:e}");
        assert!(worst_knot < 1e-7, "{name}: {worst_knot:e}");
        assert!(off_plane < 1e-7, "{name}: {off_plane:e}");
        assert!(worst_normal < 1e-6, "{name}: {worst_normal:e}");
        assert!(smallest > 0.0, "{name}: a folded or degenerate cell");
        // No slivers at the corners (a [0,1]² fill puts a 180° corner on the curve).
        assert!(sharpest > 10f64.to_radians(), "{name}: {sharpest:e} rad");
        // The grid's chords cut the curve's arcs: the area falls short by O(1/64²).
        assert!(
            area < curve_area && (curve_area - area) / curve_area < 1e-3,
            "{name}: {area} against {curve_area}"
        );
    }
    assert_watertight_open("flat_pentagon", &flat_pentagon());
}

/// One-face sectors: the two faces of every cage edge evaluate the same points along it,
/// with one tangent plane unless the edge is a crease; the adaptive tessellation is
/// watertight.
#[test]
fn doo_sabin_one_face_sectors_are_consistent() {
    for (name, s, _) in one_face_sector_cages() {
        let base = s.base_level();
        let smooth = |e: u32, _: [u32; 2], _: u32| base.edge_sharpness[e as usize] == 0.0;
        let EdgeAgreement {
            points: edge_points,
            bit_identical,
            worst,
            worst_angle,
        } = edge_agreement(&s, 16, smooth);
        eprintln!(
            "{name}: {edge_points} edge points ({bit_identical} bit-identical), faces {worst:e} \
             of the diagonal and {worst_angle:e} rad apart"
        );
        assert!(edge_points > 100, "{name}");
        assert!(worst < 1e-7, "{name}: {worst:e}");
        assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");
        assert_watertight(name, &s);
    }
}

/// One-face sectors next to other features (grid_wavy_edge_only: the four corner quads,
/// whose corner vertex is a boundary vertex of one face in edge-only mode; chart: the chain
/// node over the L-shaped part, a flat part at the corner, docs/tessellation.md): the
/// surface is exact, the limit points the level-2 and level-3 refinements know exactly lie
/// on it (cos/sin-mask normals at centroids), the two faces of every interior edge give
/// bit-identical points with one tangent plane, and the adaptive tessellation is watertight
/// up to the evaluated boundary.
#[test]
fn doo_sabin_one_face_sectors_next_to_other_features_are_consistent() {
    let name = "grid_wavy_edge_only";
    let s = surface(name, Scheme::DooSabin);
    assert!(s.has_exact_evaluation(), "{name}");
    known_points_lie_on_the_surface(name, &s, 1e-7);
    let EdgeAgreement {
        points,
        bit_identical,
        worst,
        worst_angle,
    } = edge_agreement(&s, 32, |_, _, _| true);
    eprintln!(
        "{name}: {points} interior edge points ({bit_identical} bit-identical), faces {worst:e} \
         of the diagonal and {worst_angle:e} rad apart"
    );
    assert!(points > 500, "{name}");
    assert!(worst < 1e-7, "{name}: {worst:e}");
    assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");
    // Along the corner quads' edges the faces agree to the bit (elsewhere to rounding,
    // as between other boundary faces: the tessellator evaluates each shared point once).
    let corner_points = bit_identical_edge_points(name, &s, &[0, 3, 12, 15]);
    eprintln!("{name}: {corner_points} points on the corner quads' edges, all bit-identical");
    assert_eq!(corner_points, 8 * 65);
    assert_watertight_open(name, &s);
}

/// The same on grid_tris_edge_only, whose two corner triangles are one-face sectors next
/// to crease sectors of three faces (the two sectors and the flat part at the corner).
#[test]
fn doo_sabin_one_face_sector_triangles_next_to_other_features_are_consistent() {
    let name = "grid_tris_edge_only";
    let s = surface(name, Scheme::DooSabin);
    assert!(s.has_exact_evaluation(), "{name}");
    known_points_lie_on_the_surface(name, &s, 1e-7);
    let smooth = |e: u32, _: [u32; 2], _: u32| s.base_level().edge_sharpness[e as usize] == 0.0;
    let EdgeAgreement {
        points,
        bit_identical,
        worst,
        worst_angle,
    } = edge_agreement(&s, 32, smooth);
    eprintln!(
        "{name}: {points} interior edge points ({bit_identical} bit-identical), faces {worst:e} \
         of the diagonal and {worst_angle:e} rad apart"
    );
    assert!(points > 500, "{name}");
    assert!(worst < 1e-7, "{name}: {worst:e}");
    assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");
    let corner_points = bit_identical_edge_points(name, &s, &[6, 25]);
    eprintln!("{name}: {corner_points} points on the corner triangles' edges, all bit-identical");
    assert_eq!(corner_points, 2 * 65);
    assert_watertight_open(name, &s);
}

/// Through the scene: grid_tris_edge_only is tessellated adaptively and renders like its
/// uniform level-6 limit mesh; a level-1 mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_edge_only_triangle_grid_renders_like_the_uniform_limit_mesh() {
    doo_sabin_grid_renders_like_the_uniform_limit_mesh("grid_tris_edge_only");
}

/// Through the scene (`limn render`'s path): grid_wavy_edge_only is tessellated
/// adaptively (exact evaluation) and renders like its uniform level-6 limit mesh; a
/// level-1 mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_edge_only_grid_renders_like_the_uniform_limit_mesh() {
    doo_sabin_grid_renders_like_the_uniform_limit_mesh("grid_wavy_edge_only");
}

/// The Doo-Sabin cube with a sharp top loop (a one-face sector on top) renders from the
/// adaptive tessellation like its uniform level-6 limit mesh; a level-1 mesh, for scale,
/// does not.
#[test]
fn adaptive_doo_sabin_one_face_sector_renders_like_the_uniform_limit_mesh() {
    assert!(surface("cube_crease_sharp", Scheme::DooSabin).has_exact_evaluation());
    let render = |level| render_cage("cube_crease_sharp", "doo-sabin", [3.0, 4.0, 5.0], level);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// A one-face sector whose polygon is not planar converges to a ruled region, for which
/// no filling convention is chosen: such a cage stays on the uniform limit mesh.
#[test]
fn doo_sabin_non_planar_one_face_sector_is_not_exact() {
    let text = std::fs::read_to_string(format!("{CAGES}/cube_crease_sharp.obj"))
        .unwrap()
        .replace("v 1 1 1", "v 1 1 1.3");
    let (cage, tags) = limn::mesh::obj::parse_obj("cube_crease_sharp_bent", &text).unwrap();
    let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
    assert!(!s.has_exact_evaluation());
    assert!(surface("cube_crease_sharp", Scheme::DooSabin).has_exact_evaluation());
}

/// mixed_polygons with an infinitely sharp loop around its base (a flat pentagon through
/// the polygon chart) renders from the adaptive tessellation like its uniform level-6
/// limit mesh; a level-1 mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_flat_pentagon_renders_like_the_uniform_limit_mesh() {
    assert!(with_tags("mixed_polygons", "t crease 6/1/0 4 3 2 1 0 4 inf\n").has_exact_evaluation());
    let creases = "creases = [{ vertices = [4, 3, 2, 1, 0, 4], sharpness = inf }]";
    let eye = [2.5, -3.0, -4.0];
    let render = |level| render_cage_with("mixed_polygons", "doo-sabin", eye, level, creases);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

// ---------------------------------------------------------------------------------------
// Doo-Sabin over the decayed cage (docs/tessellation.md, "Doo-Sabin over the decayed
// cage"): next to semi-sharp features the parameterization is that of the level-K
// refinement taken as the cage, K the levels after which no semi-sharp sharpness is left.

/// The corpus cages with semi-sharp tags, with their K.
const SEMI_SHARP_CAGES: [(&str, usize); 7] = [
    ("cube_crease_semi", 3),
    ("cube_crease_chaikin", 3),
    ("cube_crease_high", 7),
    ("cube_corner", 2),
    ("icosahedron_chaikin", 3),
    ("icosahedron_creases", 3),
    ("fan_disk_crease", 1),
];

/// Semi-sharp cages whose decayed cage is exact and has no dart (icosahedron_creases'
/// keeps one: its infinitely sharp edge 3–9 ends at a smooth vertex at both ends from
/// level 3 on; fan_disk_crease's spoke runs from a dart to a boundary corner; exact too,
/// tested with the darts below). Not exact: cube_crease_high,
/// whose level 7 has a 258-gon with a boundary edge (a face with one sharp edge is
/// anchored only up to quads: docs/tessellation.md).
const DECAYED_EXACT: [&str; 4] = [
    "cube_crease_semi",
    "cube_crease_chaikin",
    "cube_corner",
    "icosahedron_chaikin",
];

/// K is the first level without semi-sharp sharpness (uniform decay or Chaikin), and
/// the decayed cage is the same surface: its uniform limit mesh at level m is the
/// cage's at level K + m (vertex for vertex, the same triangles), m = 1, 2.
#[test]
fn doo_sabin_decayed_cage_is_the_level_k_surface() {
    for (name, k) in SEMI_SHARP_CAGES {
        let s = surface(name, Scheme::DooSabin);
        assert_eq!(s.semi_sharp_levels(), Some(k), "{name}");
        assert!(s.refine(k - 1).0.max_semi_sharpness() > 0.0, "{name}");
        assert_eq!(s.refine(k).0.max_semi_sharpness(), 0.0, "{name}");
        let d = s.decayed_cage().expect(name);
        assert_eq!(d.cage_level(), k, "{name}");
        assert_eq!(d.semi_sharp_levels(), Some(0), "{name}");
        assert_eq!(d.boundary(), s.boundary(), "{name}");
        assert_eq!(d.crease_method(), s.crease_method(), "{name}");
        for m in 1..=2 {
            let a = s.uniform_limit_mesh(k + m);
            let b = d.uniform_limit_mesh(m);
            assert_eq!(a.triangles, b.triangles, "{name} level {k} + {m}");
            let diag = diagonal(&a.positions);
            let worst = a
                .positions
                .iter()
                .zip(&b.positions)
                .map(|(p, q)| p.as_dvec3().distance(q.as_dvec3()) / diag)
                .fold(0.0, f64::max);
            eprintln!("{name}: level {k} + {m}: {worst:e} of the diagonal");
            assert!(worst <= 1e-12, "{name} level {k} + {m}: {worst:e}");
        }
    }
}

/// Exact evaluation: false on the semi-sharp cages, true on their decayed cages (but
/// cube_crease_high's), not at one level less (K − 1 still has semi-sharp tags; the
/// mutation that stops one level early); the cages whose features persist at every
/// level have nothing to decay and are exact on their own faces: cube_dart (*Darts*)
/// and the two edge-only grids (one-face sectors next to other features).
#[test]
fn doo_sabin_decayed_cages_have_exact_evaluation() {
    for (name, k) in SEMI_SHARP_CAGES {
        let s = surface(name, Scheme::DooSabin);
        assert!(!s.has_exact_evaluation(), "{name}");
        let exact = DECAYED_EXACT.contains(&name)
            || name == "icosahedron_creases"
            || name == "fan_disk_crease";
        assert_eq!(
            s.decayed_cage().unwrap().has_exact_evaluation(),
            exact,
            "{name}"
        );
        assert!(!s.refined_cage(k - 1).has_exact_evaluation(), "{name}");
        assert_eq!(s.into_exact().is_ok(), exact, "{name}");
    }
    let d = surface("icosahedron_creases", Scheme::DooSabin)
        .decayed_cage()
        .unwrap();
    assert!(d.base_level().rule.contains(&Rule::Dart));
    // grid_wavy_edge_only and grid_tris_edge_only (one-face sectors next to other
    // features: their corner faces) and cube_dart (*Darts*) are exact on the cages
    // themselves, with nothing to decay.
    for name in ["grid_wavy_edge_only", "grid_tris_edge_only", "cube_dart"] {
        let s = surface(name, Scheme::DooSabin);
        assert!(s.has_exact_evaluation(), "{name}");
        assert_eq!(s.semi_sharp_levels(), Some(0), "{name}");
        assert!(s.decayed_cage().is_none(), "{name}");
        assert!(s.into_exact().is_ok_and(|e| e.cage_level() == 0), "{name}");
    }
}

/// Why cube_crease_high stays on the uniform fallback even with its 258-gon evaluated
/// exactly (docs/tessellation.md, "A face with one sharp edge, anchored only up to
/// quads"): its Doo-Sabin limit surface folds on its own. The uniform limit mesh, whose
/// vertices are exact limit points with their limit normals, has no triangle facing
/// away from its corners' normals at level 6 but more at every finer level (80 at 8,
/// 271 at 9 when measured: at level 8, 34 in the 258-gon and one in each of 46 level-7
/// triangles, whose three vertex normals agree while the triangle faces away: the limit
/// map folds there; at level 9, in 168 level-7 faces), so no tessellation of it can pass
/// the wide sweep's fold check. The same meshes of cube_crease_semi (a closed cube with a
/// semi-sharp loop of sharpness up to 2.5) have none. If a rule change makes this fail,
/// the cage may be worth another look.
#[test]
fn doo_sabin_cube_crease_high_limit_surface_folds_on_its_own() {
    let folds = |name: &str, level: usize| {
        folded_triangles(&surface(name, Scheme::DooSabin).uniform_limit_mesh(level)).0
    };
    let (at6, at8, at9) = (
        folds("cube_crease_high", 6),
        folds("cube_crease_high", 8),
        folds("cube_crease_high", 9),
    );
    eprintln!("cube_crease_high: folded triangles at levels 6, 8, 9: {at6}, {at8}, {at9}");
    assert_eq!(at6, 0);
    assert!(at8 > 0 && at9 > at8, "{at8} {at9}");
    for level in [6, 8] {
        assert_eq!(folds("cube_crease_semi", level), 0, "level {level}");
    }
}

/// grid_wavy with the quad (3, 4, 9, 8) split at 3 into (3, 4, 9) and (3, 9, 8), with
/// and without the sharp edge 7-2 (docs/tessellation.md, "boundary vertex 9"): unlike
/// cube_crease_high its limit surface does not fold. The uniform limit mesh has no
/// triangle facing away from its corners' normals at levels 6 and 8 (0 of 82 562 and
/// 1 313 282 without the crease, 0 of 80 451 and 1 280 259 with it), and the limit
/// points the level-2 and level-3 refinements know exactly lie on the evaluated surface,
/// so the one folded triangle its sweep had (a ring triangle, now flipped:
/// `sweep_of_dart_to_corner_edges_between_quads_has_no_folds`) was the tessellation's.
#[test]
fn doo_sabin_grid_wavy_split_at_3_limit_surface_does_not_fold() {
    for tags in ["", "t crease 2/1/0 7 2 inf\n"] {
        let text = std::fs::read_to_string(format!("{CAGES}/grid_wavy.obj"))
            .unwrap()
            .replace("f 4 5 10 9\n", "f 4 5 10\nf 4 10 9\n")
            + tags;
        let (cage, t) = limn::mesh::obj::parse_obj("grid_wavy", &text).unwrap();
        let s = SubdivSurface::new(cage, &t, Options::new(Scheme::DooSabin)).unwrap();
        assert!(s.has_exact_evaluation(), "{tags:?}");
        for level in [6, 8] {
            let folded = folded_triangles(&s.uniform_limit_mesh(level)).0;
            assert_eq!(folded, 0, "{tags:?} level {level}");
        }
        known_points_lie_on_the_surface(&format!("grid_wavy split at 3 {tags:?}"), &s, 1e-7);
    }
}

/// Where grid_wavy_edge_only's Doo-Sabin limit folds on its own, and where it does not
/// (docs/tessellation.md, "Folds outside the sweeps' views"). Its uniform limit meshes
/// (every vertex an exact limit point with its limit normal) have no folded triangle at
/// level 6 but some at 7 and more at 8 (4 and 12 when measured), all in the corner faces
/// 0, 3, 12 and 15 within 1/32 of the face's centre in the mesh's own parameters: the
/// F-ward chain at each corner's F-face, whose nodes do not shrink but converge to a
/// fixed star, so that each level covers the same flat band once more and the rings
/// fold over each other ("One-face sectors next to other features"). Nowhere else. The
/// chart `evaluate` gives those faces replaces that part by the flat part (r < ½),
/// mapped radially, and it is one to one where the tessellation at (3, 4, 5) folded
/// nine triangles, the quadrant's diagonal from C to the E-anchors: the Jacobian is
/// positive on both sides and the two sides lie on either side of the line's image,
/// though the derivatives jump by up to 14.5× across it (a shear that folds a triangle
/// with corners on both sides whatever its size; the tessellation now triangulates
/// around it, `doo_sabin_edge_only_grid_seen_from_3_4_5_has_no_folds`).
#[test]
fn doo_sabin_grid_wavy_edge_only_folds_only_where_its_limit_does() {
    let s = surface("grid_wavy_edge_only", Scheme::DooSabin);
    assert!(s.has_exact_evaluation());
    // Each corner face and the chart corner of its one-face sector c₀.
    let corners: [(usize, [f32; 2]); 4] = [
        (0, [0.0, 0.0]),
        (3, [1.0, 0.0]),
        (12, [0.0, 1.0]),
        (15, [1.0, 1.0]),
    ];
    let mut counts = Vec::new();
    for level in [6, 7, 8] {
        let mesh = s.uniform_limit_mesh(level);
        let (normals, params) = (
            mesh.normals.as_ref().unwrap(),
            mesh.params.as_ref().unwrap(),
        );
        let mut folded = 0;
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|k| mesh.positions[k as usize]);
            let mean: Vec3 = t.iter().map(|&k| normals[k as usize]).sum();
            if (b - a).cross(c - a).dot(mean) >= 0.0 {
                continue;
            }
            folded += 1;
            let at = t.map(|k| params[k as usize]);
            assert!(
                at.iter()
                    .all(|p| corners.iter().any(|&(f, _)| f == p.face as usize)
                        && (p.uv[0] - 0.5).abs().max((p.uv[1] - 0.5).abs()) <= 1.0 / 32.0),
                "level {level}: a fold away from a corner face's F-face: {at:?}"
            );
        }
        counts.push(folded);
    }
    eprintln!("grid_wavy_edge_only: folded triangles at levels 6, 7, 8: {counts:?}");
    assert!(
        counts[0] == 0 && counts[1] > 0 && counts[2] > counts[1],
        "{counts:?}"
    );
    // The flat part's diagonal σx + σy = ½ (σ the chart offset from c₀), through C.
    let h = 1e-3f32;
    let mut shear = 0.0f32;
    for (face, corner) in corners {
        let sign = corner.map(|c| 1.0 - 2.0 * c);
        let uv = |sigma: [f32; 2]| {
            [
                corner[0] + sign[0] * sigma[0],
                corner[1] + sign[1] * sigma[1],
            ]
        };
        for i in 1..40 {
            let x = i as f32 / 80.0;
            if (x - 0.25).abs() < 0.02 {
                continue; // C, the cone's apex
            }
            let at = |dx: f32, dy: f32| s.evaluate(face, None, uv([x + dx, 0.5 - x + dy]));
            let (p, along) = (at(0.0, 0.0), at(h, -h));
            let (out, inside) = (at(h, h), at(-h, -h));
            let orient = |q: &limn::tess::LimitSample| {
                (along.position - p.position)
                    .cross(q.position - p.position)
                    .dot(p.normal)
            };
            let what = format!("face {face} at σ = ({x}, {})", 0.5 - x);
            assert!(
                orient(&out) * orient(&inside) < 0.0,
                "{what}: both sides on one side"
            );
            for q in [&out, &inside] {
                assert!(q.du.cross(q.dv).dot(q.normal) > 0.0, "{what}: {q:?}");
            }
            let size = |q: &limn::tess::LimitSample| q.du.length() + q.dv.length();
            shear = shear
                .max(size(&out) / size(&inside))
                .max(size(&inside) / size(&out));
        }
    }
    eprintln!(
        "grid_wavy_edge_only: derivatives across the flat part's diagonal: up to {shear:.1}x"
    );
}

/// On the decayed cages without features left (everything there decays), every vertex
/// of the uniform limit mesh at levels 1 and 2 is `evaluate` at the parameter the mesh
/// gives it, in position and normal. cube_corner keeps its infinitely sharp corner, a
/// cone point, whose faces `evaluate` reparameterizes radially (the uniform mesh's
/// dyadic parameters are not its own there): the limit points its refinements know
/// exactly lie on the evaluated surface instead, as on the cone cages above.
#[test]
fn doo_sabin_decayed_cages_are_evaluated_exactly() {
    for name in DECAYED_EXACT {
        let d = surface(name, Scheme::DooSabin).decayed_cage().unwrap();
        if name == "cube_corner" {
            assert!(d.base_level().rule.contains(&Rule::Corner), "{name}");
            known_points_lie_on_the_surface(name, &d, 1e-7);
            continue;
        }
        assert!(
            d.base_level().edge_sharpness.iter().all(|&s| s == 0.0)
                && d.base_level().vertex_sharpness.iter().all(|&s| s == 0.0),
            "{name}: features left"
        );
        for level in 1..=2 {
            uniform_vertices_are_evaluate_at_their_parameters(name, &d, level);
        }
    }
}

/// A decayed cage is not built beyond `MAX_DECAYED_FACES` faces: a cube edge of
/// sharpness 9 needs 9 levels (a closed cube's level 9 has 24·4⁸ + 2 faces), so that cage
/// keeps the uniform fallback, and `semi_sharp_levels` gives up there too (None; with
/// sharpness 3, three levels). fan_disk_crease, where the infinitely sharp spoke meets
/// the semi-sharp one at the centre, was capped too while a chord took the mean of its
/// sides with infinity counted as 10 (converging to 9, never decaying); with the mean
/// over the finite sides only (`crease::chord_sharpness`) it decays in one level.
#[test]
fn doo_sabin_decayed_cage_is_capped() {
    let s = with_tags("cube", "t crease 2/1/0 0 1 9\n");
    assert_eq!(s.semi_sharp_levels(), None);
    assert!(s.decayed_cage().is_none());
    assert!(s.into_exact().is_err());
    assert!(limn::subdiv::surface::MAX_DECAYED_FACES < 24 * 4usize.pow(8) + 2);
    assert_eq!(
        with_tags("cube", "t crease 2/1/0 0 1 3\n").semi_sharp_levels(),
        Some(3)
    );
    // fan_disk_crease: at the centre the infinitely sharp spoke meets the semi-sharp one
    // (0.8). The chord there takes the finite side's child sharpness (0), not the mean
    // with infinity (5, then 7, 8, ... -> 9, never decaying: no decayed cage before), so
    // one level decays everything and the spoke ends in a dart at the centre.
    let fan = surface("fan_disk_crease", Scheme::DooSabin);
    assert_eq!(fan.semi_sharp_levels(), Some(1));
    let decayed = fan
        .decayed_cage()
        .expect("fan_disk_crease has a decayed cage");
    assert_eq!(decayed.cage_level(), 1);
    assert_eq!(decayed.base_level().topo.face_count(), 14);
    for levels in 1..=4 {
        let (level, _) = fan.refine(levels);
        assert_eq!(level.max_semi_sharpness(), 0.0, "level {levels}");
        let infinite = level
            .edge_sharpness
            .iter()
            .filter(|&&s| s >= limn::mesh::tags::SHARPNESS_INFINITE)
            .count();
        let boundary = (0..level.topo.edge_count() as u32)
            .filter(|&e| level.topo.is_boundary_edge(e))
            .count();
        // The boundary and one child of the sharp spoke per level: no chord stays sharp.
        assert_eq!(infinite, boundary + 1, "level {levels}");
    }
}

/// Through the scene (`limn render`'s path, `scene::subdiv::tessellate_object`): the
/// adaptive Doo-Sabin tessellation of cube_crease_semi is that of its decayed cage (its
/// vertices name level-3 faces, beyond the cage's six) and renders like the uniform
/// level-6 limit mesh; a level-1 mesh, for scale, does not.
#[test]
fn adaptive_doo_sabin_semi_sharp_crease_renders_like_the_uniform_limit_mesh() {
    use limn::scene::{build_scene, BuildOptions};
    let eye = [3.0, 4.0, 5.0];
    let file = cage_scene("cube_crease_semi", "doo-sabin", eye, None, "");
    let built = build_scene(&file, &BuildOptions::default()).unwrap();
    let params = built.meshes[0].params.as_ref().unwrap();
    let last = params.iter().map(|p| p.face).max().unwrap();
    assert!((6..237).contains(&last), "face {last}");
    let render = |level| render_cage("cube_crease_semi", "doo-sabin", eye, level);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

// ---------------------------------------------------------------------------------------
// Darts (docs/tessellation.md, "Darts").

/// The dart cages as `into_exact` gives them: cube_dart itself (its darts have valence
/// 3), icosahedron_creases over its decayed cage (level 3, darts of valence ≥ 5).
fn dart_cages() -> Vec<(&'static str, SubdivSurface)> {
    ["cube_dart", "icosahedron_creases"]
        .into_iter()
        .map(|name| {
            let s = surface(name, Scheme::DooSabin)
                .into_exact()
                .unwrap_or_else(|_| panic!("{name}: no exact evaluation"));
            (name, s)
        })
        .collect()
}

/// The two faces of the one sharp edge of a refined level, each from the edge's end `d`
/// (`a` leading with the edge, `b` ending with it).
fn dart_pair(level: &limn::subdiv::level::Level, positions: &[DVec3]) -> (Vec<DVec3>, Vec<DVec3>) {
    let t = &level.topo;
    let sharp: Vec<u32> = (0..t.edge_count() as u32)
        .filter(|&e| level.edge_sharpness[e as usize] > 0.0)
        .collect();
    assert_eq!(sharp.len(), 1, "one sharp edge");
    let [h, h2] = t.edge_half_edges(sharp[0]);
    let d = t.half_edge(h).origin;
    let from = |h: u32, v: u32| -> Vec<DVec3> {
        let f = t.half_edge(h).face as usize;
        let verts = t.face(f);
        let k = verts.iter().position(|&x| x == v).unwrap();
        (0..verts.len())
            .map(|i| positions[verts[(k + i) % verts.len()] as usize])
            .collect()
    };
    (from(h, d), from(h2, d))
}

/// The smooth Doo–Sabin corner point of corner `t` of a polygon (weights (n + 5)/(4n)
/// and (3 + 2 cos(2πk/n))/(4n)).
fn smooth_corner(face: &[DVec3], t: usize) -> DVec3 {
    let n = face.len();
    (0..n)
        .map(|k| {
            let w = if k == 0 {
                (n as f64 + 5.0) / (4.0 * n as f64)
            } else {
                (3.0 + 2.0 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos())
                    / (4.0 * n as f64)
            };
            face[(t + k) % n] * w
        })
        .sum()
}

/// The pair's common limit, from its own refinement rule (smooth corner points, the two
/// ends the mean of a's and b's), iterated `levels` times; and its size then.
fn dart_pair_limit(a: Vec<DVec3>, b: Vec<DVec3>, levels: usize) -> (DVec3, f64) {
    pair_limit(a, b, levels, false)
}

/// The common limit of the two faces a = (d, e, …), b = (d, …, e) of a sharp edge from
/// the dart d, from their own refinement rule written out here: smooth corner points but
/// at d, the dart point (the mean of a's and b's), and at e the mean of a's and b's too
/// (another dart) or, at a chain's end (`chain_end`), Chaikin's ¾e + ¼d; iterated
/// `levels` times; and the pair's size then.
fn pair_limit(
    mut a: Vec<DVec3>,
    mut b: Vec<DVec3>,
    levels: usize,
    chain_end: bool,
) -> (DVec3, f64) {
    for _ in 0..levels {
        let nb = b.len();
        let mut ca: Vec<DVec3> = (0..a.len()).map(|t| smooth_corner(&a, t)).collect();
        let mut cb: Vec<DVec3> = (0..nb).map(|t| smooth_corner(&b, t)).collect();
        let dart = (ca[0] + cb[0]) * 0.5;
        let far = if chain_end {
            a[1] * 0.75 + a[0] * 0.25
        } else {
            (ca[1] + cb[nb - 1]) * 0.5
        };
        (ca[0], ca[1], cb[0], cb[nb - 1]) = (dart, far, dart, far);
        (a, b) = (ca, cb);
    }
    let c = a.iter().chain(&b).copied().sum::<DVec3>() / (a.len() + b.len()) as f64;
    let size = a
        .iter()
        .chain(&b)
        .map(|p| p.distance(c))
        .fold(0.0, f64::max);
    (c, size)
}

/// The dart cages are exact (cube_dart on its own faces, icosahedron_creases over its
/// decayed cage). The common limit of the two faces of the sharp edge (from
/// their own refinement rule, `dart_pair_limit`, started at levels 2, 3 and 4: the same
/// point, so it is what `refine` converges to) is where both faces evaluate the edge's
/// midpoint; and the limit points the level-3 (icosahedron_creases' decayed cage: level-2)
/// refinement knows exactly (centroids of faces without a sharp edge) lie on the
/// evaluated surface, with their cos/sin-mask normals.
#[test]
fn doo_sabin_darts_known_limit_points_lie_on_the_surface() {
    for (name, s) in dart_cages() {
        let expected_level = if name == "cube_dart" { 0 } else { 3 };
        assert_eq!(s.cage_level(), expected_level, "{name}");
        assert!(s.has_exact_evaluation(), "{name}");
        let diag = diagonal(&s.uniform_limit_mesh(2).positions);
        let limits: Vec<DVec3> = [2, 3, 4]
            .into_iter()
            .map(|level| {
                let (refined, positions) = s.refine(level);
                let (a, b) = dart_pair(&refined, &positions);
                let (p, size) = dart_pair_limit(a, b, 150);
                assert!(size < 1e-12 * diag, "{name}: {size:e}");
                p
            })
            .collect();
        let spread = limits
            .iter()
            .map(|p| p.distance(limits[0]))
            .fold(0.0, f64::max);
        assert!(spread < 1e-12 * diag, "{name}: {spread:e}");
        // The sharp edge of the exact surface's cage, seen from both its faces.
        let base = s.base_level();
        let t = &base.topo;
        let e = (0..t.edge_count() as u32)
            .find(|&e| base.edge_sharpness[e as usize] > 0.0)
            .unwrap();
        for h in t.edge_half_edges(e) {
            let f = t.half_edge(h).face as usize;
            let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.5);
            let p = s.evaluate(f, sub, uv);
            let d = p.position.as_dvec3().distance(limits[0]) / diag;
            eprintln!("{name}: face {f} at the sharp edge's midpoint: {d:e} of the diagonal from the dart limit");
            assert!(d < 1e-7, "{name} face {f}: {d:e}");
            assert!(p.normal.is_finite(), "{name}");
        }
        let projector = Projector::new(&s);
        // Level 3 of the cube, level 2 of the (larger) decayed icosahedron.
        let level = if name == "cube_dart" { 3 } else { 2 };
        let (refined, positions) = s.refine(level);
        let t = &refined.topo;
        let (mut worst, mut worst_angle, mut count) = (0.0f64, 0.0f64, 0);
        for f in 0..t.face_count() {
            if t.face_edges(f)
                .any(|e| refined.edge_sharpness[e as usize] > 0.0)
            {
                continue;
            }
            let pts: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
            let (c, n) = limn::subdiv::doo_sabin::face_limit(&pts);
            let (d, face, sub, uv) = projector.project(c);
            worst = worst.max(d / diag);
            let e = s.evaluate(face, sub, uv);
            worst_angle = worst_angle.max(angle(e.normal.as_dvec3(), n));
            count += 1;
        }
        eprintln!(
            "{name}: {count} level-{level} centroids, worst {worst:e} of the diagonal off the \
             surface, normals {worst_angle:e} rad"
        );
        assert!(count > 300, "{name}");
        assert!(worst < 1e-7, "{name}: {worst:e}");
        assert!(worst_angle < 1e-6, "{name}: {worst_angle:e} rad");
    }
}

/// [`assert_faces_agree_along_edges`] off the midpoints of sharp edges (a dart pair's
/// limit, which has no tangent plane) and
/// [`assert_feature_nodes_match_the_smooth_evaluation`]: the dart surfaces' consistency
/// checks but watertightness.
fn assert_dart_faces_agree(name: &str, s: &SubdivSurface, diag: f64) {
    let base = s.base_level();
    let off_the_limit =
        |e: u32, _: [u32; 2], k: u32| base.edge_sharpness[e as usize] == 0.0 || k != 8;
    assert_faces_agree_along_edges(name, s, off_the_limit);
    assert_feature_nodes_match_the_smooth_evaluation(name, s, diag);
}

/// Next to darts the two faces of every edge give the same points and, but at the dart
/// limit (the sharp edge's midpoint, which has no tangent plane), the same tangent
/// planes; the feature evaluation agrees with the smooth one where that applies; the
/// adaptive tessellations are watertight.
#[test]
fn doo_sabin_darts_are_consistent() {
    for (name, s) in dart_cages() {
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        assert_dart_faces_agree(name, &s, diag);
        assert_watertight(name, &s);
    }
}

/// Through the scene (`limn render`'s path): cube_dart's adaptive mesh (on its six faces)
/// and icosahedron_creases' (on its decayed cage's level-3 faces), seen towards their dart
/// edges, render like the uniform level-6 limit mesh, which level 1 does not.
#[test]
fn adaptive_doo_sabin_darts_render_like_the_uniform_limit_mesh() {
    use limn::scene::{build_scene, BuildOptions};
    for (cage, eye, faces) in [
        ("cube_dart", [1.5f32, 4.0, 4.5], 5..6u32),
        ("icosahedron_creases", [3.5, -3.5, 1.0], 20..702),
    ] {
        let file = cage_scene(cage, "doo-sabin", eye, None, "");
        let built = build_scene(&file, &BuildOptions::default()).unwrap();
        let params = built.meshes[0].params.as_ref().unwrap();
        let last = params.iter().map(|p| p.face).max().unwrap();
        assert!(faces.contains(&last), "{cage}: face {last}");
        let render = |level| render_cage(cage, "doo-sabin", eye, level);
        let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
        eprintln!("{cage}:");
        assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
    }
}

// ---------------------------------------------------------------------------------------
// A sharp chain ending in a dart (docs/tessellation.md, "A sharp chain ending in a dart"):
// torus_dart_chain (torus_quads with the chain 0-6-12), torus_quads with 0-1-2, and
// grid_quads (flat, with a boundary) with 11-12-13.

fn dart_chain_cages() -> Vec<(&'static str, SubdivSurface)> {
    vec![
        (
            "torus_dart_chain",
            surface("torus_dart_chain", Scheme::DooSabin),
        ),
        (
            "torus_quads 0-1-2",
            with_tags("torus_quads", "t crease 3/1/0 0 1 2 inf\n"),
        ),
        (
            "grid_quads 11-12-13",
            with_tags("grid_quads", "t crease 3/1/0 11 12 13 inf\n"),
        ),
    ]
}

/// A sharp chain ending in darts is exact (two and three edges).
#[test]
fn doo_sabin_dart_chain_is_exact() {
    assert!(surface("torus_dart_chain", Scheme::DooSabin).has_exact_evaluation());
    assert!(with_tags("torus_quads", "t crease 4/1/0 0 6 12 18 inf\n").has_exact_evaluation());
}

/// Through the scene (`limn render`'s path): torus_dart_chain, seen from two sides where
/// its chain ends' limits are in view, renders like the uniform level-6 limit mesh, which
/// level 1 does not. Measured (docs/tessellation.md, "A sharp chain ending in a dart"):
/// 2.8e-3 and 2.0e-3 RMSE (1.9e-2 and 1.0e-2 without the radial chart around the ends'
/// limits; the uniform levels 6, 7 and 8 agree there, so no pixel is masked).
#[test]
fn adaptive_doo_sabin_dart_chain_renders_like_the_uniform_limit_mesh() {
    use limn::scene::{build_scene, BuildOptions};
    let cage = "torus_dart_chain";
    for eye in [[4.5f32, 3.5, 3.0], [5.0, 1.0, 1.5]] {
        let file = cage_scene(cage, "doo-sabin", eye, None, "");
        let built = build_scene(&file, &BuildOptions::default()).unwrap();
        // Adaptive (the mesh names its cage faces), not the uniform fallback.
        assert!(built.meshes[0].params.is_some(), "{eye:?}");
        let render = |level| render_cage(cage, "doo-sabin", eye, level);
        let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
        eprintln!("{cage} from {eye:?}:");
        assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
    }
}

/// The chain end's limit from its own refinement rule (written out here: the two faces a,
/// b of the end edge from the dart d, a = (d, c, …), b = (d, …, c); smooth corner points
/// but the dart point, the mean of a's and b's at d, and Chaikin's ¾c + ¼d at c),
/// iterated `levels` times from the dart `d` of a refined level; and the pair's size.
fn dart_chain_end_limit(
    level: &limn::subdiv::level::Level,
    positions: &[DVec3],
    d: u32,
    levels: usize,
) -> (DVec3, f64) {
    let t = &level.topo;
    let e = *t
        .vertex_edges(d)
        .iter()
        .find(|&&e| level.edge_sharpness[e as usize] > 0.0)
        .unwrap();
    let from_d = |h: u32| -> Vec<DVec3> {
        let verts = t.face(t.half_edge(h).face as usize);
        let k = verts.iter().position(|&x| x == d).unwrap();
        (0..verts.len())
            .map(|i| positions[verts[(k + i) % verts.len()] as usize])
            .collect()
    };
    let [h, h2] = t.edge_half_edges(e);
    let (a, b) = if t.half_edge(h).origin == d {
        (from_d(h), from_d(h2))
    } else {
        (from_d(h2), from_d(h))
    };
    pair_limit(a, b, levels, true)
}

/// The chain cages (asked for) are exact on their own faces. Each chain end's limit (from the rule,
/// `dart_chain_end_limit`, started at levels 2, 3 and 4: one point, so it is what
/// `refine` converges to) is where both faces of the cage's end edge evaluate its
/// midpoint; the limit points the level-2 and level-3 refinements know exactly
/// (centroids of faces without a sharp edge, midpoints of sharp edges without a dart or
/// corner vertex, corner vertices) lie on the evaluated surface, with the cos/sin-mask
/// normals at centroids.
#[test]
fn doo_sabin_dart_chain_known_limit_points_lie_on_the_surface() {
    for (name, s) in dart_chain_cages() {
        assert!(s.has_exact_evaluation(), "{name}");
        let diag = diagonal(&s.uniform_limit_mesh(2).positions);
        let base = s.base_level();
        let t = &base.topo;
        let darts: Vec<u32> = (0..t.vertex_count() as u32)
            .filter(|&v| base.rule[v as usize] == Rule::Dart)
            .collect();
        assert_eq!(darts.len(), 2, "{name}");
        for &d in &darts {
            // The dart of a refined level nearest the cage's.
            let limits: Vec<DVec3> = [2, 3, 4]
                .into_iter()
                .map(|level| {
                    let (refined, positions) = s.refine(level);
                    let near = (0..refined.topo.vertex_count() as u32)
                        .filter(|&v| refined.rule[v as usize] == Rule::Dart)
                        .min_by(|&p, &q| {
                            let at = |v: u32| {
                                positions[v as usize].distance(s.base_positions()[d as usize])
                            };
                            at(p).total_cmp(&at(q))
                        })
                        .unwrap();
                    let (p, size) = dart_chain_end_limit(&refined, &positions, near, 200);
                    assert!(size < 1e-12 * diag, "{name}: {size:e}");
                    p
                })
                .collect();
            let spread = limits
                .iter()
                .map(|p| p.distance(limits[0]))
                .fold(0.0, f64::max);
            assert!(spread < 1e-12 * diag, "{name}: {spread:e}");
            let e = *t
                .vertex_edges(d)
                .iter()
                .find(|&&e| base.edge_sharpness[e as usize] > 0.0)
                .unwrap();
            // The normal there: the pair's, the same in both faces, and the limit of the
            // normals next to it (towards the midpoint of the face's next edge).
            let mut normals = Vec::new();
            for h in t.edge_half_edges(e) {
                let f = t.half_edge(h).face as usize;
                let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.5);
                let p = s.evaluate(f, sub, uv);
                let dist = p.position.as_dvec3().distance(limits[0]) / diag;
                let (_, inward) = edge_param(s.domain(f), t.corner(t.next(h)), 0.5);
                let (uv2, into) = (glam::Vec2::from(uv), glam::Vec2::from(inward));
                let turn = |step: f32| {
                    let near = s.evaluate(f, sub, (uv2 + (into - uv2) * step).to_array());
                    angle(p.normal.as_dvec3(), near.normal.as_dvec3())
                };
                let (far, near) = (turn(1e-2), turn(1e-3));
                eprintln!(
                    "{name}: dart {d}, face {f} at the end edge's midpoint: {dist:e} of the \
                     diagonal from the chain end's limit; the normals 1e-2 and 1e-3 of the \
                     way inside {far:.2e} and {near:.2e} rad from its"
                );
                assert!(dist < 1e-7, "{name} face {f}: {dist:e}");
                assert!(
                    near < 4e-3 && (near <= far / 10.0 || near < 1e-6),
                    "{name} face {f}: {far:e} {near:e} rad"
                );
                normals.push(p.normal);
            }
            assert_eq!(normals[0], normals[1], "{name}");
        }
        known_points_lie_on_the_surface(name, &s, 3e-8);
    }
}

/// Next to a sharp chain the two faces of every interior edge give the same points
/// (within f32 rounding, not all bit for bit: a node of an end face's smooth corner is
/// refined once before its plain quadrants are evaluated, its smooth neighbour's is not,
/// as next to two darts) and, off the sharp edges, the same tangent planes; the feature
/// evaluation agrees with the smooth one where that applies; the adaptive tessellations
/// are watertight (up to the grid's boundary).
#[test]
fn doo_sabin_dart_chain_is_consistent() {
    for (name, s) in dart_chain_cages() {
        let base = s.base_level();
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        if name.starts_with("grid") {
            assert_watertight_open(name, &s);
        } else {
            assert_watertight(name, &s);
        }
        let off_the_crease = |e: u32, _: [u32; 2], _: u32| base.edge_sharpness[e as usize] == 0.0;
        assert_faces_agree_along_edges(name, &s, off_the_crease);
        assert_feature_nodes_match_the_smooth_evaluation(name, &s, diag);
        let agreement = edge_agreement(&s, 64, |_, _, _| false);
        eprintln!(
            "{name}: {} interior edge points, {} bit for bit, worst {:e} of the diagonal",
            agreement.points, agreement.bit_identical, agreement.worst
        );
        // Within f32 rounding (a last-bit flip of a coordinate).
        assert!(agreement.worst < 1e-8, "{name}: {:e}", agreement.worst);
    }
}

// ---------------------------------------------------------------------------------------
// A dart whose sharp edge ends at a corner vertex (docs/tessellation.md, "Darts": a dart
// to a corner): fan_disk_crease over its decayed cage (level 1), whose centre spoke runs
// from a dart to a boundary corner.

/// fan_disk_crease as `into_exact` gives it: its decayed cage (level 1).
fn dart_to_corner_cage() -> SubdivSurface {
    let s = surface("fan_disk_crease", Scheme::DooSabin)
        .into_exact()
        .unwrap_or_else(|_| panic!("fan_disk_crease: no exact evaluation"));
    assert_eq!(s.cage_level(), 1);
    s
}

/// The faces of the decayed cage at the dart or the corner vertex.
fn dart_to_corner_faces(s: &SubdivSurface) -> Vec<usize> {
    let base = s.base_level();
    let t = &base.topo;
    (0..t.face_count())
        .filter(|&f| {
            t.face(f).iter().any(|&v| {
                matches!(base.rule[v as usize], Rule::Dart)
                    || t.face_edges(f)
                        .any(|e| base.edge_sharpness[e as usize] > 0.0 && !t.is_boundary_edge(e))
            })
        })
        .collect()
}

/// At the parameters `doo_sabin::level_params` gives them, the centroids of the level-1
/// faces without sharp edges or corner vertices (their limit points, with the cos/sin-mask
/// normals) are evaluated points. From level 2 on those parameters are means of the
/// parents' (an E-face's of its two faces', a V-face's of its vertex's faces'), which next
/// to the boundary and the dart is not the feature charts' convention (as on fan_disk);
/// there the nodes' dyadic points are the check (`dart_corner_dyadic_points_are_known_limit_points`
/// in doo_sabin_eval/darts.rs, to 1e-16). The limit points the level-2 and level-3
/// refinements know exactly lie on the surface.
#[test]
fn doo_sabin_dart_to_corner_known_limit_points_lie_on_the_surface() {
    let s = dart_to_corner_cage();
    assert!(s.has_exact_evaluation());
    let diag = diagonal(&s.uniform_limit_mesh(2).positions);
    let (refined, positions) = s.refine(1);
    let (_, face_params) = limn::subdiv::doo_sabin::level_params(
        s.base_level(),
        1,
        s.crease_method(),
        &s.cage().source,
    );
    let t = &refined.topo;
    let corner = |v: u32| refined.rule[v as usize] == Rule::Corner;
    let (mut worst, mut worst_angle, mut count) = (0.0f64, 0.0f64, 0);
    for (f, p) in face_params.iter().enumerate() {
        let sharp = t
            .face_edges(f)
            .any(|e| refined.edge_sharpness[e as usize] > 0.0);
        if sharp || t.face(f).iter().any(|&v| corner(v)) {
            continue;
        }
        let pts: Vec<DVec3> = t.face(f).iter().map(|&v| positions[v as usize]).collect();
        let (c, n) = limn::subdiv::doo_sabin::face_limit(&pts);
        let e = s.evaluate(p.face as usize, p.subface, p.uv);
        worst = worst.max(e.position.as_dvec3().distance(c) / diag);
        worst_angle = worst_angle.max(angle(e.normal.as_dvec3(), n));
        count += 1;
    }
    eprintln!(
        "fan_disk_crease level 1: {count} centroids at their parameters, {worst:e} of the \
         diagonal, normals {worst_angle:e} rad"
    );
    assert!(count > 10, "{count}");
    assert!(worst < 3e-8, "{worst:e}");
    assert!(worst_angle < 1e-6, "{worst_angle:e} rad");
    known_points_lie_on_the_surface("fan_disk_crease", &s, 3e-8);
}

/// Sharp edges from an interior dart to a boundary corner between quads: grid_quads and
/// grid_wavy from the interior vertex 7 to the boundary vertex 2 (a corner of three sharp
/// edges; on grid_wavy also with a dart of valence 5), grid_quads from 11 to 10
/// (docs/tessellation.md, "A dart to a corner between quads"). Each quad is covered by a half of the dart end's node and the node of its
/// smooth corner opposite the corner vertex, which refines the pair from its side.
fn dart_to_corner_quad_cages() -> Vec<(&'static str, SubdivSurface)> {
    vec![
        (
            "grid_quads 7-2",
            with_tags("grid_quads", "t crease 2/1/0 7 2 inf\n"),
        ),
        (
            "grid_wavy 7-2",
            with_tags("grid_wavy", "t crease 2/1/0 7 2 inf\n"),
        ),
        (
            "grid_quads 10-11",
            with_tags("grid_quads", "t crease 2/1/0 10 11 inf\n"),
        ),
        (
            "grid_wavy valence-5 7-2",
            grid_wavy_valence_five_dart_to_corner(),
        ),
        // The dart of valence 7 and 8: quads around it split into triangles at it.
        (
            "grid_wavy valence-7 7-2",
            grid_wavy_high_valence_dart_to_corner(7),
        ),
        (
            "grid_wavy valence-8 7-2",
            grid_wavy_high_valence_dart_to_corner(8),
        ),
        // The vertex 3 beside the corner with three faces (the quad (3, 4, 9, 8) split
        // at 3), and a triangle beside a quad (the quad (1, 2, 7, 6) split at 1, whose
        // vertex 1 then has three faces), and both split so (two triangles, the dart of
        // valence 6): the pair's crease sectors (`SectorPair`).
        ("grid_wavy sector 7-2", grid_wavy_split(GRID_WAVY_SECTOR)),
        ("grid_wavy mixed 7-2", grid_wavy_split(GRID_WAVY_MIXED)),
        (
            "grid_wavy triangles 7-2",
            grid_wavy_split(GRID_WAVY_TRIANGLES),
        ),
        // A T-junction of creases, the corner interior and the sharp edges beside the
        // spur interior: with the vertex 0 beside the corner of two faces (on the spur's
        // side), of three (a quad beside the spur split at 0, or the spur's face a
        // itself: a triangle beside a quad), and both vertices beside the corner of three.
        ("torus T 6-7", torus_t(&[])),
        ("torus T sector 6-7", torus_t(&[TORUS_T_SECTOR])),
        ("torus T mixed 6-7", torus_t(&[TORUS_T_MIXED])),
        (
            "torus T sectors 6-7",
            torus_t(&[TORUS_T_SECTOR, TORUS_T_SECTOR_B]),
        ),
    ]
}

/// The creases of a T-junction on torus_quads: its outer equator 0, 6, 12, …, 42 made
/// infinitely sharp (a closed loop) and the spur 6-7 from it, so that 6 is a corner
/// vertex of three sharp edges and 7 an interior dart of valence 4.
const TORUS_T_TAGS: &str = "t crease 9/1/0 0 6 12 18 24 30 36 42 0 inf\nt crease 2/1/0 6 7 inf\n";

/// The quad (42, 0, 1, 43) of torus_quads split into the triangles (42, 0, 43) and
/// (0, 1, 43): the crease vertex 0 beside the T-junction's corner then has three faces
/// between its sharp edges on the spur's side.
const TORUS_T_SECTOR: (&str, &str) = ("f 43 1 2 44\n", "f 43 1 44\nf 1 2 44\n");

/// The quad (12, 18, 19, 13) split into (12, 18, 19) and (12, 19, 13): the same at 12.
const TORUS_T_SECTOR_B: (&str, &str) = ("f 13 19 20 14\n", "f 13 19 20\nf 13 20 14\n");

/// The spur's face (0, 6, 7, 1) split into the triangles (0, 6, 7) and (0, 7, 1).
const TORUS_T_MIXED: (&str, &str) = ("f 1 7 8 2\n", "f 1 7 8\nf 1 8 2\n");

/// torus_quads' OBJ text with the face lines of each split replaced, and the T-junction's
/// creases ([`TORUS_T_TAGS`]).
fn torus_t_text(splits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(format!("{CAGES}/torus_quads.obj")).unwrap();
    for (quad, split) in splits {
        assert!(text.contains(quad));
        text = text.replace(quad, split);
    }
    text + TORUS_T_TAGS
}

/// The T-junction on torus_quads, split by [`torus_t_text`].
fn torus_t(splits: &[(&str, &str)]) -> SubdivSurface {
    let (cage, tags) = limn::mesh::obj::parse_obj("torus_t", &torus_t_text(splits)).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// grid_wavy with the sharp edge 7-2 and the quad (6, 7, 12, 11) split into three
/// triangles at 7 through two added vertices (−0.4, −0.4), (−0.7, −0.7), and (7, 8, 13, 12)
/// into two triangles at 7 (`valence` 7) or into three through (0.4, −0.4), (0.7, −0.7)
/// (`valence` 8); the added vertices' heights bilinear in the quad's corners. The lib's
/// `dart_survey::grid_dart_of_valence` builds the same cages.
fn grid_wavy_high_valence_dart_to_corner(valence: usize) -> SubdivSurface {
    let text = grid_wavy_high_valence_text(valence) + "t crease 2/1/0 7 2 inf\n";
    let (cage, tags) = limn::mesh::obj::parse_obj("grid_wavy_high_valence", &text).unwrap();
    let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
    assert_eq!(s.base_level().topo.vertex_ring(7).len(), valence);
    s
}

/// The OBJ text of [`grid_wavy_high_valence_dart_to_corner`]'s cage, without the crease.
fn grid_wavy_high_valence_text(valence: usize) -> String {
    let mut text = std::fs::read_to_string(format!("{CAGES}/grid_wavy.obj")).unwrap();
    let z: Vec<f64> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| l.split_whitespace().nth(2).unwrap().parse().unwrap())
        .collect();
    // Vertex (i, j) of the grid at (i − 2, j − 2), index 5j + i.
    let z_at = |x: f64, y: f64| {
        let (i, j) = ((x + 2.0).floor() as usize, (y + 2.0).floor() as usize);
        let (s, t) = (x + 2.0 - i as f64, y + 2.0 - j as f64);
        (1.0 - s) * (1.0 - t) * z[5 * j + i]
            + s * (1.0 - t) * z[5 * j + i + 1]
            + (1.0 - s) * t * z[5 * j + i + 5]
            + s * t * z[5 * j + i + 6]
    };
    let (right, added): (&str, &[(f64, f64)]) = match valence {
        7 => ("f 8 9 14\nf 8 14 13\n", &[(-0.4, -0.4), (-0.7, -0.7)]),
        8 => (
            "f 8 9 29\nf 8 29 28\nf 8 28 13\nf 9 14 29\nf 29 14 28\nf 28 14 13\n",
            &[(-0.4, -0.4), (-0.7, -0.7), (0.4, -0.4), (0.7, -0.7)],
        ),
        _ => panic!("valence {valence}"),
    };
    for (quad, split) in [
        (
            "f 7 8 13 12\n",
            "f 8 13 26\nf 8 26 27\nf 8 27 7\nf 13 12 26\nf 26 12 27\nf 27 12 7\n",
        ),
        ("f 8 9 14 13\n", right),
    ] {
        assert!(text.contains(quad));
        text = text.replace(quad, split);
    }
    let vertices: String = added
        .iter()
        .map(|&(x, y)| format!("v {x} {y} {}\n", z_at(x, y)))
        .collect();
    let at = text.find("\nf ").unwrap() + 1;
    text.insert_str(at, &vertices);
    text
}

/// grid_wavy with the quad (6, 7, 12, 11) split into the triangles (6, 7, 11) and
/// (7, 12, 11), so that the dart 7 of the sharp edge 7-2 has valence 5.
fn grid_wavy_valence_five_dart_to_corner() -> SubdivSurface {
    let s = grid_wavy_split(("f 7 8 13 12\n", "f 7 8 12\nf 8 13 12\n"));
    assert_eq!(s.base_level().topo.vertex_ring(7).len(), 5);
    s
}

/// The quad (3, 4, 9, 8) of grid_wavy split into the triangles (3, 4, 9) and (3, 9, 8).
const GRID_WAVY_SECTOR: (&str, &str) = ("f 4 5 10 9\n", "f 4 5 10\nf 4 10 9\n");

/// The quad (1, 2, 7, 6) of grid_wavy split into the triangles (1, 2, 7) and (1, 7, 6).
const GRID_WAVY_MIXED: (&str, &str) = ("f 2 3 8 7\n", "f 2 3 8\nf 2 8 7\n");

/// The quads (1, 2, 7, 6) and (2, 3, 8, 7) of grid_wavy, the faces of the sharp edge 7-2,
/// split into the triangles (1, 2, 7), (1, 7, 6) and (2, 3, 7), (3, 8, 7).
const GRID_WAVY_TRIANGLES: (&str, &str) = (
    "f 2 3 8 7\nf 3 4 9 8\n",
    "f 2 3 8\nf 2 8 7\nf 3 4 8\nf 4 9 8\n",
);

/// grid_wavy's OBJ text with the face lines `split.0` replaced by `split.1`.
fn grid_wavy_split_text(split: (&str, &str)) -> String {
    let text = std::fs::read_to_string(format!("{CAGES}/grid_wavy.obj")).unwrap();
    assert!(text.contains(split.0));
    text.replace(split.0, split.1)
}

/// grid_wavy split by [`grid_wavy_split_text`] with the sharp edge 7-2.
fn grid_wavy_split(split: (&str, &str)) -> SubdivSurface {
    let text = grid_wavy_split_text(split) + "t crease 2/1/0 7 2 inf\n";
    let (cage, tags) = limn::mesh::obj::parse_obj("grid_wavy_split", &text).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// The dart-to-corner edges between quads are exact on their cages (no decay), and the
/// limit points the level-2 and level-3 refinements know exactly lie on the surface.
#[test]
fn doo_sabin_dart_to_corner_between_quads_is_exact() {
    let s = with_tags("grid_quads", "t crease 2/1/0 7 2 inf\n");
    let base = s.base_level();
    assert_eq!(base.rule[7], Rule::Dart);
    assert_eq!(base.rule[2], Rule::Corner);
    for (name, s) in dart_to_corner_quad_cages() {
        assert!(s.has_exact_evaluation(), "{name}");
        let s = s.into_exact().unwrap_or_else(|_| panic!("{name}"));
        assert_eq!(s.cage_level(), 0, "{name}");
        known_points_lie_on_the_surface(name, &s, 3e-8);
    }
}

/// Which isolated dart edges are exact (README, docs/tessellation.md "Not done", Darts):
/// one with interior darts at both ends away from the boundary, on a flat grid and on a
/// torus (valence 4), is, and so is one running from the boundary to an interior dart
/// (the boundary vertex becomes a corner: a dart to a corner between quads), and so are
/// the end edges of a chain of two edges ending in darts, and so is one whose face has
/// the boundary edge opposite it ("A dart edge whose face touches the boundary"), and so
/// is a spur from an interior crease loop (a T-junction of creases: the corner vertex
/// interior), also where the crease vertex beside the corner has three faces on the
/// spur's side (until helper-47 refused: only boundary vertices beside the corner could).
#[test]
fn doo_sabin_which_dart_edges_are_exact() {
    for (name, tags, exact) in [
        ("grid_quads", "t crease 2/1/0 12 13 inf\n", true),
        ("torus_quads", "t crease 2/1/0 0 6 inf\n", true),
        ("grid_quads", "t crease 2/1/0 6 7 inf\n", true),
        ("grid_quads", "t crease 2/1/0 10 11 inf\n", true),
        ("torus_quads", "t crease 3/1/0 0 6 12 inf\n", true),
        ("torus_quads", TORUS_T_TAGS, true),
        // From the survey (`dart_survey_measured`, lib): two creases from the border whose
        // darts share a face, and one beside an interior dart edge, are exact;
        (
            "grid_quads",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 10 11 inf\n",
            true,
        ),
        (
            "grid_quads",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 12 13 inf\n",
            true,
        ),
        // refused: a crease from the border next to the grid corner (the vertex beside the
        // corner 1 is the corner vertex 0), two side by side (the vertex beside each
        // corner is the other's corner), an L-shaped crease from the border (the chain
        // end's face has a second sharp edge), part of a cube's loop (chain ends at darts
        // of valence 3), a dart edge across a two-face strip, two dart edges side by side.
        ("grid_quads", "t crease 2/1/0 1 6 inf\n", false),
        (
            "grid_quads",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 3 8 inf\n",
            false,
        ),
        ("grid_quads", "t crease 3/1/0 2 7 8 inf\n", false),
        ("cube", "t crease 3/1/0 4 5 6 inf\n", false),
        (
            "torus_quads",
            "t crease 2/1/0 0 6 inf\nt crease 2/1/0 1 7 inf\n",
            false,
        ),
    ] {
        let s = with_tags(name, tags);
        assert!(s.base_level().rule.contains(&Rule::Dart), "{name} {tags}");
        assert_eq!(s.has_exact_evaluation(), exact, "{name} {tags}");
        assert_eq!(s.into_exact().is_ok(), exact, "{name} {tags}");
    }
    // A dart to a corner between quads at valence 7 and 8 (measured exact: the
    // dyadic-points, regions-meet, derivatives and known-points tests).
    for valence in [7, 8] {
        let s = grid_wavy_high_valence_dart_to_corner(valence);
        assert_eq!(s.base_level().rule[7], Rule::Dart, "valence {valence}");
        assert!(s.has_exact_evaluation(), "valence {valence}");
        assert!(s.into_exact().is_ok(), "valence {valence}");
    }
    for (name, splits) in [
        ("torus T sector", &[TORUS_T_SECTOR][..]),
        ("torus T mixed", &[TORUS_T_MIXED]),
        ("torus T sectors", &[TORUS_T_SECTOR, TORUS_T_SECTOR_B]),
    ] {
        let s = torus_t(splits);
        assert_eq!(s.base_level().rule[6], Rule::Corner, "{name}");
        assert_eq!(s.base_level().rule[7], Rule::Dart, "{name}");
        assert!(s.has_exact_evaluation(), "{name}");
        assert!(s.into_exact().is_ok(), "{name}");
    }
}

/// Next to the dart-to-corner edge the two faces of every interior edge give the same
/// points (bit for bit on the faces at the dart and along the sharp edge) and, but at
/// the corner vertex, the same tangent planes (the sharp edge contracts onto the corner
/// vertex: no crease is left across it); the feature evaluation agrees with the smooth
/// one where that applies; the adaptive tessellations are watertight up to the boundary.
#[test]
fn doo_sabin_dart_to_corner_is_consistent() {
    let s = dart_to_corner_cage();
    let base = s.base_level();
    let t = &base.topo;
    let diag = diagonal(&s.uniform_limit_mesh(1).positions);
    let corner: Vec<u32> = (0..t.vertex_count() as u32)
        .filter(|&v| base.rule[v as usize] == Rule::Corner)
        .collect();
    assert_eq!(corner.len(), 1);
    let faces = dart_to_corner_faces(&s);
    let points = bit_identical_edge_points("fan_disk_crease", &s, &faces);
    eprintln!(
        "fan_disk_crease: {points} bit-identical points on the edges of {} faces at the dart",
        faces.len()
    );
    assert!(points > 300, "{points}");
    // Every face at the corner vertex evaluates its corner there to the vertex itself
    // (its faces contract onto it), with a finite normal.
    let p = s.base_positions()[corner[0] as usize].as_vec3();
    for &h in t.vertex_ring(corner[0]) {
        let f = t.half_edge(h).face as usize;
        let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.0);
        let e = s.evaluate(f, sub, uv);
        assert_eq!(e.position, p, "face {f}");
        assert!(e.normal.is_finite(), "face {f}");
    }
    let off_the_corner = |_: u32, ends: [u32; 2], k: u32| {
        !(ends[0] == corner[0] && k == 0 || ends[1] == corner[0] && k == 16)
    };
    assert_faces_agree_along_edges("fan_disk_crease", &s, off_the_corner);
    assert_feature_nodes_match_the_smooth_evaluation("fan_disk_crease", &s, diag);
    assert_watertight_open("fan_disk_crease", &s);
}

/// Through the scene (`limn render`'s path): fan_disk_crease's adaptive mesh names its
/// decayed cage's level-1 faces and renders like the uniform level-6 limit mesh, which
/// level 1 does not.
#[test]
fn adaptive_doo_sabin_dart_to_corner_renders_like_the_uniform_limit_mesh() {
    use limn::scene::{build_scene, BuildOptions};
    let (cage, eye) = ("fan_disk_crease", [1.5f32, -2.0, 2.5]);
    let file = cage_scene(cage, "doo-sabin", eye, None, "");
    let built = build_scene(&file, &BuildOptions::default()).unwrap();
    let params = built.meshes[0].params.as_ref().unwrap();
    let last = params.iter().map(|p| p.face).max().unwrap();
    assert!((7..14).contains(&last), "face {last}");
    let render = |level| render_cage(cage, "doo-sabin", eye, level);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// Next to the dart-to-corner edges between quads the two faces of every interior edge
/// give the same points (within rounding, not all bit for bit: next to the dart the
/// half of the dart end's node is refined once before its plain quadrants are
/// evaluated, the neighbouring face's node at the dart is not, as next to a chain end)
/// and, but at the corner vertex, the same tangent planes (the sharp edge contracts onto
/// the corner vertex: no crease is left across it); every face at the corner vertex
/// evaluates its corner there to the vertex itself; the feature evaluation agrees with
/// the smooth one where that applies; the adaptive tessellations are watertight up to
/// the boundary.
#[test]
fn doo_sabin_dart_to_corner_between_quads_is_consistent() {
    for (name, s) in dart_to_corner_quad_cages() {
        let base = s.base_level();
        let t = &base.topo;
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        let d = (0..t.vertex_count() as u32)
            .find(|&v| base.rule[v as usize] == Rule::Dart)
            .unwrap();
        let e = *t
            .vertex_edges(d)
            .iter()
            .find(|&&e| base.edge_sharpness[e as usize] > 0.0)
            .unwrap();
        let [p, q] = t.edge_vertices(e);
        let corner = if p == d { q } else { p };
        assert_eq!(base.rule[corner as usize], Rule::Corner, "{name}");
        assert_edges_agree_and_corner_is_the_vertex(name, &s, corner);
        // Tangent planes across every edge but the other sharp edges (the T-junction's
        // loop, a crease), off the corner.
        let off_the_corner = |x: u32, ends: [u32; 2], k: u32| {
            (x == e || base.edge_sharpness[x as usize] == 0.0)
                && !(ends[0] == corner && k == 0 || ends[1] == corner && k == 16)
        };
        assert_faces_agree_along_edges(name, &s, off_the_corner);
        assert_feature_nodes_match_the_smooth_evaluation(name, &s, diag);
        assert_watertight_open(name, &s);
    }
}

/// The two faces of every interior edge of `s` give the same points (to 1e-8 of the
/// diagonal), and every face at the corner vertex `corner` evaluates its corner there to
/// the vertex itself, with a finite normal.
fn assert_edges_agree_and_corner_is_the_vertex(name: &str, s: &SubdivSurface, corner: u32) {
    let t = &s.base_level().topo;
    let agreement = edge_agreement(s, 64, |_, _, _| false);
    eprintln!(
        "{name}: {} interior edge points, {} bit for bit, worst {:e} of the diagonal",
        agreement.points, agreement.bit_identical, agreement.worst
    );
    assert!(agreement.worst < 1e-8, "{name}: {:e}", agreement.worst);
    let at = s.base_positions()[corner as usize].as_vec3();
    for &h in t.vertex_ring(corner) {
        let f = t.half_edge(h).face as usize;
        let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.0);
        let e = s.evaluate(f, sub, uv);
        assert_eq!(e.position, at, "{name} face {f}");
        assert!(e.normal.is_finite(), "{name} face {f}");
    }
}

/// Two short creases meeting at an interior corner vertex (docs/tessellation.md, "Two
/// short creases meeting at an interior corner vertex"): grid_quads and grid_wavy with
/// 7-12 and 12-13, 12 a corner vertex.
const TWO_CREASES_AT_A_CORNER: &str =
    "t crease 2/1/0 7 12 inf\nt crease 2/1/0 12 13 inf\nt corner 1/1/0 12 inf\n";

/// The two creases at a corner vertex are exact on their cages (no decay); the limit
/// points the level-2 and level-3 refinements know exactly lie on the surface; the two
/// faces of every interior edge give the same points and, but at the corner vertex, the
/// same tangent planes, the two sharp edges included (both contract onto the corner
/// vertex: no crease is left across them); every face at the corner vertex evaluates its
/// corner there to the vertex itself, with a finite normal; the feature evaluation agrees
/// with the smooth one where that applies; the adaptive tessellations are watertight up
/// to the boundary.
///
/// Also with the fourth face at the corner vertex, (11, 12, 17, 16), split into two
/// triangles at 12 (the corner vertex of valence 5).
#[test]
fn doo_sabin_two_creases_at_a_corner_vertex_are_exact_and_consistent() {
    let split = |name: &str| {
        let text = std::fs::read_to_string(format!("{CAGES}/{name}.obj")).unwrap();
        assert!(text.contains("f 12 13 18 17\n"));
        let text =
            text.replace("f 12 13 18 17\n", "f 12 13 17\nf 13 18 17\n") + TWO_CREASES_AT_A_CORNER;
        let (cage, tags) = limn::mesh::obj::parse_obj(name, &text).unwrap();
        SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
    };
    let cages = [
        (
            "grid_quads",
            with_tags("grid_quads", TWO_CREASES_AT_A_CORNER),
        ),
        ("grid_wavy", with_tags("grid_wavy", TWO_CREASES_AT_A_CORNER)),
        ("grid_quads split at 12", split("grid_quads")),
        ("grid_wavy split at 12", split("grid_wavy")),
    ];
    for (name, s) in cages {
        assert!(s.has_exact_evaluation(), "{name}");
        let s = s.into_exact().unwrap_or_else(|_| panic!("{name}"));
        assert_eq!(s.cage_level(), 0, "{name}");
        known_points_lie_on_the_surface(name, &s, 3e-8);
        let base = s.base_level();
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        let corner = 12u32;
        assert_eq!(base.rule[corner as usize], Rule::Corner, "{name}");
        assert_edges_agree_and_corner_is_the_vertex(name, &s, corner);
        let off_the_corner = |_: u32, ends: [u32; 2], k: u32| {
            !(ends[0] == corner && k == 0 || ends[1] == corner && k == 16)
        };
        assert_faces_agree_along_edges(name, &s, off_the_corner);
        assert_feature_nodes_match_the_smooth_evaluation(name, &s, diag);
        assert_watertight_open(name, &s);
    }
}

/// Through the scene (`limn render`'s path, the creases and the corner scene keys):
/// grid_wavy with two short creases meeting at the interior corner vertex 12 renders
/// adaptively like the uniform level-6 limit mesh, which level 1 does not.
#[test]
fn adaptive_doo_sabin_two_creases_at_a_corner_vertex_render_like_the_uniform_limit_mesh() {
    let keys = "creases = [{ vertices = [7, 12], sharpness = inf }, \
                { vertices = [12, 13], sharpness = inf }]\n\
                corners = [{ vertex = 12, sharpness = inf }]";
    let eye = [1.5f32, -4.5, 3.0];
    let file = cage_scene("grid_wavy", "doo-sabin", eye, None, keys);
    let built = limn::scene::build_scene(&file, &limn::scene::BuildOptions::default()).unwrap();
    assert_eq!(built.objects[0].uniform_fallback, None);
    assert_eq!(built.objects[0].face_level, 0);
    let render = |level| render_cage_with("grid_wavy", "doo-sabin", eye, level, keys);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// Through the scene (`limn render`'s path, the crease a scene key): grid_wavy with the
/// sharp edge from the dart 7 to the corner 2 renders adaptively like the uniform
/// level-6 limit mesh, which level 1 does not.
#[test]
fn adaptive_doo_sabin_dart_to_corner_between_quads_renders_like_the_uniform_limit_mesh() {
    let creases = "creases = [{ vertices = [7, 2], sharpness = inf }]";
    let eye = [1.5f32, -4.5, 3.0];
    let file = cage_scene("grid_wavy", "doo-sabin", eye, None, creases);
    let built = limn::scene::build_scene(&file, &limn::scene::BuildOptions::default()).unwrap();
    assert_eq!(built.objects[0].uniform_fallback, None);
    assert_eq!(built.objects[0].face_level, 0);
    let render = |level| render_cage_with("grid_wavy", "doo-sabin", eye, level, creases);
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// Through the scene (`limn render`'s path, the crease a scene key): grid_wavy with the
/// sharp edge 7-2 and the vertex 3 beside the corner of three faces, with a triangle
/// beside a quad and with two triangles (the pair's crease sectors), render adaptively like the uniform level-6
/// limit mesh, which level 1 does not. The split cages are written to a temporary folder.
#[test]
fn adaptive_doo_sabin_dart_to_corner_sectors_render_like_the_uniform_limit_mesh() {
    let creases = "creases = [{ vertices = [7, 2], sharpness = inf }]";
    let eye = [1.5f32, -4.5, 3.0];
    for (cage, split) in [
        ("grid_wavy_sector", GRID_WAVY_SECTOR),
        ("grid_wavy_mixed", GRID_WAVY_MIXED),
        ("grid_wavy_triangles", GRID_WAVY_TRIANGLES),
    ] {
        assert_written_cage_renders_adaptively(cage, &grid_wavy_split_text(split), eye, creases);
    }
}

/// Through the scene (`limn render`'s path, the crease a scene key): grid_wavy with the
/// sharp edge 7-2 and the dart 7 of valence 7 and 8 (quads at it split into triangles
/// there) renders adaptively like the uniform level-6 limit mesh, which level 1 does not.
/// The cages are written to a temporary folder.
#[test]
fn adaptive_doo_sabin_dart_to_corner_of_high_valence_renders_like_the_uniform_limit_mesh() {
    let creases = "creases = [{ vertices = [7, 2], sharpness = inf }]";
    let eye = [1.5f32, -4.5, 3.0];
    for valence in [7, 8] {
        let cage = format!("grid_wavy_valence_{valence}");
        let text = grid_wavy_high_valence_text(valence);
        assert_written_cage_renders_adaptively(&cage, &text, eye, creases);
    }
}

/// The cage `text`, written as `cage` to a temporary folder, builds through the scene
/// (`limn render`'s path) with exact evaluation (no uniform fallback, no decayed cage)
/// and renders adaptively like its uniform level-6 limit mesh, which level 1 does not.
fn assert_written_cage_renders_adaptively(cage: &str, text: &str, eye: [f32; 3], creases: &str) {
    let dir = std::env::temp_dir().join(format!("limn-test-{cage}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("cages")).unwrap();
    std::fs::write(dir.join(format!("cages/{cage}.obj")), text).unwrap();
    let scene = |level| cage_scene_in(&dir, cage, "doo-sabin", eye, level, creases);
    let built = limn::scene::build_scene(&scene(None), &Default::default()).unwrap();
    assert_eq!(built.objects[0].uniform_fallback, None, "{cage}");
    assert_eq!(built.objects[0].face_level, 0, "{cage}");
    let render = |level| render_scene(&scene(level));
    let (reference, adaptive, coarse) = (render(Some(6)), render(None), render(Some(1)));
    eprint!("{cage}: ");
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A corner vertex inside a sharp loop (torus_quads' outer equator with `t corner` at 6;
/// and the T-junction's corner, where the spur's faces meet the loop's): every face at it
/// evaluates its corner there to the vertex, with a finite normal. The faces beside the
/// loop collapse onto the corner (their anchors along the crease are the vertex itself),
/// so their nodes' derivative along the crease vanishes at it: derivatives and normal
/// are taken 2⁻²¹ of the way towards the face's centre (`feature_sample`, as at a cone's
/// apex; a NaN normal until helper-47).
#[test]
fn doo_sabin_corner_in_a_sharp_loop_has_finite_normals() {
    let corner = with_tags(
        "torus_quads",
        "t crease 9/1/0 0 6 12 18 24 30 36 42 0 inf\nt corner 1/1/0 6 inf\n",
    );
    for (name, s) in [("torus corner 6", corner), ("torus T 6-7", torus_t(&[]))] {
        assert!(s.has_exact_evaluation(), "{name}");
        let t = &s.base_level().topo;
        let at = s.base_positions()[6].as_vec3();
        for &h in t.vertex_ring(6) {
            let f = t.half_edge(h).face as usize;
            let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.0);
            let e = s.evaluate(f, sub, uv);
            eprintln!("{name} face {f}: normal {:?}", e.normal);
            assert_eq!(e.position, at, "{name} face {f}");
            assert!(e.normal.is_finite(), "{name} face {f}");
            // The corner has no tangent plane (the normals along rays into it depend on
            // the ray): the normal there is the one just inside towards the face's
            // centre (1e-3 of the way). Not on the spur's faces, whose normals converge
            // slowly there (the dart pair's convention: 2⁻²¹ along the node's diagonal,
            // `dart_corner_normals`).
            let inside = uv.map(|c| c + (0.5 - c) * 1e-3);
            let towards = s.evaluate(f, sub, inside).normal;
            let turn = e.normal.angle_between(towards);
            eprintln!("  1e-3 towards the centre: {turn:.1e} rad apart");
            let spur = t.face(f).contains(&7) && s.base_level().rule[7] == Rule::Dart;
            assert!(spur || turn < 1e-6, "{name} face {f}: {turn}");
        }
    }
}

/// Through the scene (`limn render`'s path): the T-junction of creases on torus_quads
/// (the spur 6-7 from the sharp outer equator), with the vertex 0 beside the corner of
/// two faces and of three (a quad beside the spur split there, the pair's crease
/// sector), renders adaptively like the uniform level-6 limit mesh, which level 1 does
/// not. The cages (with their tags) are written to a temporary folder.
#[test]
fn adaptive_doo_sabin_crease_t_junction_renders_like_the_uniform_limit_mesh() {
    let eye = [4.0f32, 4.0, 2.5];
    for (cage, splits) in [
        ("torus_t", &[][..]),
        ("torus_t_sector", &[TORUS_T_SECTOR]),
        ("torus_t_mixed", &[TORUS_T_MIXED]),
    ] {
        assert_written_cage_renders_adaptively(cage, &torus_t_text(splits), eye, "");
    }
}

/// Next to a chain end's limit (run by hand: `cargo test --release --test
/// subdiv_ds_bfly_eval dart_chain_tessellation -- --ignored --nocapture`): the adaptive
/// tessellation (dicing 1, ¼, 1/16, 48² camera at (4.5, 3.5, 3)) has triangles whose
/// interpolated normal is far from the surface's at their centroid, far more than next
/// to an isolated dart edge on the same torus: the normal turns by ≈ 1 rad within a pixel
/// of the limit at dicing 1 (the crease fades out there). With the radial chart around
/// the limit the worst triangle improves with the dicing rate (0.49, 0.10, 0.06 rad, as
/// the dart edge's 0.05, 0.06, 0.08 from dicing ¼ on; without it 0.35–0.40 at every rate).
#[test]
#[ignore = "measurement"]
fn dart_chain_tessellation_normals_next_to_the_end() {
    for (name, s) in [
        (
            "chain 0-6-12",
            surface("torus_dart_chain", Scheme::DooSabin),
        ),
        (
            "dart edge 0-6",
            with_tags("torus_quads", "t crease 2/1/0 0 6 inf\n"),
        ),
    ] {
        assert!(s.has_exact_evaluation());
        for rate in [1.0, 0.25, 1.0 / 16.0] {
            let cam = Camera::look_at(Vec3::new(4.5, 3.5, 3.0), Vec3::ZERO, Vec3::Z, 40.0, 48, 48);
            let mut opts = TessOptions::screen_space(cam);
            opts.dicing_rate = rate;
            let t = tessellate(&s, &opts).unwrap();
            let m = &t.mesh;
            let normals = m.normals.as_ref().unwrap();
            let projector = Projector::new(&s);
            let mut worst = Vec::new();
            for tri in &m.triangles {
                let [a, b, c] = tri.map(|i| i as usize);
                let centre = ((m.positions[a] + m.positions[b] + m.positions[c]) / 3.0).as_dvec3();
                let n = (normals[a] + normals[b] + normals[c])
                    .normalize()
                    .as_dvec3();
                let (d, face, sub, uv) = projector.project(centre);
                let e = s.evaluate(face, sub, uv);
                worst.push((
                    angle(n, e.normal.as_dvec3()),
                    d,
                    face,
                    uv,
                    centre,
                    [a, b, c],
                ));
            }
            worst.sort_by(|a, b| b.0.total_cmp(&a.0));
            eprintln!("{name} dicing {rate}: {} triangles", m.triangles.len());
            for w in worst.iter().take(4) {
                eprintln!(
                "  normal {:.3} rad off, centroid {:.2e} off the surface, face {} uv {:?} at {:.3?}",
                w.0, w.1, w.2, w.3, w.4
            );
                if let Some(params) = m.params.as_ref() {
                    for &i in &w.5 {
                        let p = params[i];
                        let e = s.evaluate(p.face as usize, p.subface, p.uv);
                        eprintln!(
                            "     vertex face {} uv {:?} normal {:.3?} (eval {:.3?})",
                            p.face, p.uv, normals[i], e.normal
                        );
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// A dart edge whose face touches the boundary (docs/tessellation.md, "A dart edge whose
// face touches the boundary"): grid_quads and grid_wavy with `t crease 2/1/0 6 7 inf`,
// whose face (1, 2, 7, 6) has the boundary edge 1-2 opposite the dart edge.

const DART_AT_BOUNDARY: &str = "t crease 2/1/0 6 7 inf\n";

fn dart_at_boundary_cages() -> Vec<(&'static str, SubdivSurface)> {
    ["grid_quads", "grid_wavy"]
        .into_iter()
        .map(|name| (name, with_tags(name, DART_AT_BOUNDARY)))
        .collect()
}

/// The dart edge at the boundary is exact (it kept the uniform fallback until its
/// pinched face's chart fanned around the pinch).
#[test]
fn doo_sabin_dart_at_boundary_is_exact() {
    for name in ["grid_quads", "grid_wavy"] {
        assert!(
            with_tags(name, DART_AT_BOUNDARY).has_exact_evaluation(),
            "{name}"
        );
    }
}

/// The pair contracts onto the boundary edge 1-2's midpoint (the pair's own rule, written
/// out: `dart_boundary_pair_measured` in doo_sabin_eval/darts.rs; here that what `refine`
/// does converges there: the dart points' distance from it at levels 2, 4, 6, 8 by about
/// 0.927 per level), and both faces of the sharp edge evaluate its midpoint to that point,
/// as does the boundary face at the boundary edge's midpoint; the limit points the
/// level-2 and level-3 refinements know exactly lie on the evaluated surface.
#[test]
fn doo_sabin_dart_at_boundary_known_limit_points_lie_on_the_surface() {
    for (name, s) in dart_at_boundary_cages() {
        assert!(s.has_exact_evaluation(), "{name}");
        let p = s.base_positions();
        let limit = (p[1] + p[2]) * 0.5;
        let mut last: Option<f64> = None;
        for level in [2, 4, 6, 8] {
            let (refined, positions) = s.refine(level);
            let far = (0..refined.topo.vertex_count())
                .filter(|&v| refined.rule[v] == Rule::Dart)
                .map(|v| positions[v].distance(limit))
                .fold(0.0, f64::max);
            if let Some(prev) = last {
                let rate = (far / prev).sqrt();
                eprintln!("{name} level {level}: dart points {far:.3e} from the limit (×{rate:.4} per level)");
                assert!((0.90..0.95).contains(&rate), "{name}: {rate}");
            }
            last = Some(far);
        }
        let t = &s.base_level().topo;
        let e = t.find_edge(6, 7).unwrap();
        for h in t.edge_half_edges(e) {
            let f = t.half_edge(h).face as usize;
            let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.5);
            let got = s.evaluate(f, sub, uv);
            assert_eq!(got.position, limit.as_vec3(), "{name} face {f}");
            assert!(got.normal.is_finite(), "{name}");
        }
        let boundary = t.find_edge(1, 2).unwrap();
        let [h, _] = t.edge_half_edges(boundary);
        let f = t.half_edge(h).face as usize;
        let (sub, uv) = edge_param(s.domain(f), t.corner(h), 0.5);
        assert_eq!(s.evaluate(f, sub, uv).position, limit.as_vec3(), "{name}");
        known_points_lie_on_the_surface(name, &s, 3e-8);
    }
}

/// Next to the dart edge the two faces of every interior edge give the same points (to
/// rounding: the nodes of the pair's smooth corners reach a smooth star one level deeper
/// than their neighbours', so not every point is bit-identical, as next to other pair
/// nodes) and, but at the pair's limit (the sharp edge's midpoint), the same tangent
/// planes; the feature evaluation agrees with the smooth one where that applies; the
/// adaptive tessellations are watertight up to the boundary.
#[test]
fn doo_sabin_dart_at_boundary_is_consistent() {
    for (name, s) in dart_at_boundary_cages() {
        let base = s.base_level();
        let diag = diagonal(&s.uniform_limit_mesh(1).positions);
        let all = edge_agreement(&s, 64, |_, _, _| false);
        eprintln!(
            "{name}: {} interior edge points, {} bit for bit, worst {:e} of the diagonal",
            all.points, all.bit_identical, all.worst
        );
        assert!(all.worst < 1e-15, "{name}: {:e}", all.worst);
        // Along the sharp edge and the other edges of its two faces (dart halves, the
        // collapsed ones among them, and their neighbours), bit for bit.
        let t = &base.topo;
        let at_pair: Vec<usize> = [1, 5].to_vec();
        let mut identical = 0;
        for e in [[6, 7], [1, 6], [2, 7], [7, 12], [6, 11]] {
            let edge = t.find_edge(e[0], e[1]).unwrap();
            let [h, h2] = t.edge_half_edges(edge);
            let [f, g] = [h, h2].map(|x| t.half_edge(x).face as usize);
            assert!(at_pair.contains(&f) || at_pair.contains(&g));
            let (i, j) = (t.corner(h), t.corner(h2));
            // The halves span the half of each edge at the dart (the first 32 of 64); on
            // the sharp edge, where the two faces' dart halves meet, also points off the
            // dyadic ones (k/60: the rates a tessellation gives).
            let off_dyadic = (e == [6, 7]).then_some((0..=30).map(|k| k as f32 / 60.0));
            let dyadic = (0..=32).map(|k| k as f32 / 64.0);
            for tf in dyadic.chain(off_dyadic.into_iter().flatten()) {
                let (tf, ug) = if base.rule[t.half_edge(h).origin as usize] == Rule::Dart {
                    (tf, 1.0 - tf)
                } else {
                    (1.0 - tf, tf)
                };
                let (sf, uf) = edge_param(s.domain(f), i, tf);
                let (sg, vg) = edge_param(s.domain(g), j, ug);
                let (a, b) = (s.evaluate(f, sf, uf), s.evaluate(g, sg, vg));
                assert_eq!(a.position, b.position, "{name}: edge {e:?} at {tf}");
                identical += 1;
            }
        }
        eprintln!("{name}: {identical} points of the dart halves' edges bit for bit");
        assert_dart_faces_agree(name, &s, diag);
        assert_watertight_open(name, &s);
    }
}

/// The pinched face's chart is a fan from B (docs/tessellation.md, "A dart edge whose
/// face touches the boundary"): on flat grid_quads the angle around B of the image of a
/// chart column u = ½ + δ of face a = (1, 2, 7, 6) never falls from the boundary (v = 0)
/// to the dart edge (v = 1), in 512 steps, for every column a tessellation can put next
/// to the pinched mid-line (δ = 1/r, r even, the mid-line a grid line) but the cage edge
/// u = 1 itself, and down to δ = 2⁻¹⁶: so a triangle from B to two points of one column
/// faces the right way. The cage edge (δ = ½), shared with the face across, is the limit
/// curve it is: seen from B its angle falls by 0.018° within 0.05 of the dart. With the
/// affine chart of the collapsed halves (p = 1 − α in `pinch_depth`) every column fell
/// near the dart edge (by 0.014° at δ = 1/256, 0.26° at δ = ⅛), which is where the
/// sweep's tessellations folded. Prints the angle and distance from B along columns.
#[test]
fn doo_sabin_dart_at_boundary_chart_is_a_fan_from_the_pinch() {
    let s = with_tags("grid_quads", DART_AT_BOUNDARY);
    assert_eq!(s.face_vertices(1), &[1, 2, 7, 6]);
    let b = s.evaluate(1, None, [0.5, 0.3]).position;
    let at = |du: f32, v: f32| {
        let p = s.evaluate(1, None, [0.5 + du, v]).position - b;
        (p.length(), p.y.atan2(p.x).to_degrees())
    };
    // The largest fall of the angle along the column at δ = `du`.
    let fall = |du: f32| {
        let steps = 512;
        let (mut highest, mut worst) = (f32::NEG_INFINITY, 0.0f32);
        for j in 0..=steps {
            let a = at(du, j as f32 / steps as f32).1;
            worst = worst.max(highest - a);
            highest = highest.max(a);
        }
        worst
    };
    let mut columns: Vec<f32> = (2..=32).map(|r| 1.0 / (2 * r) as f32).collect();
    columns.extend((7..=16).map(|k| 0.5f32.powi(k)));
    for &du in &columns {
        assert_eq!(fall(du), 0.0, "δ = {du}");
    }
    for du in [1.0 / 4096.0, 1.0 / 256.0, 1.0 / 16.0, 1.0 / 8.0, 0.25, 0.5] {
        let line: Vec<String> = [0.0, 0.25, 0.5, 0.75, 0.875, 0.95, 1.0]
            .iter()
            .map(|&v| {
                let (r, a) = at(du, v);
                format!("v {v}: {r:.4} at {a:.2}°")
            })
            .collect();
        eprintln!("u = ½ + {du:.4}: {}", line.join(", "));
    }
    let edge = fall(0.5);
    let near_edge = (106..128)
        .map(|k| fall(k as f32 / 256.0))
        .fold(0.0f32, f32::max);
    eprintln!(
        "{} columns turn monotonically; the cage edge u = 1 falls by {edge:.3}°, columns \
         δ ∈ [0.414, 0.5) by at most {near_edge:.3}°",
        columns.len()
    );
    assert!(edge > 0.0 && edge < 0.02, "{edge}");
}

/// grid_wavy's adaptive mesh (dicing 1, the option on; scenes cannot ask for it, so the
/// meshes are put into the scene's world by hand) seen towards the dart edge renders like
/// the uniform level-6 limit mesh, which level 1 does not.
#[test]
fn adaptive_doo_sabin_dart_at_boundary_renders_like_the_uniform_limit_mesh() {
    use limn::render::sampler::SamplerKind;
    use limn::render::{render, IntegratorSettings, RenderSettings, World};
    use limn::scene::format::{EyelightNormal, IntegratorKind};
    use limn::scene::{build_scene, BuildOptions};
    let s = with_tags("grid_wavy", DART_AT_BOUNDARY);
    let eye = [-0.5f32, -5.0, 3.5];
    let file = cage_scene("grid_wavy", "doo-sabin", eye, Some(1), "");
    let render_mesh = |mut mesh: TriMesh| {
        let built = build_scene(&file, &BuildOptions::default()).unwrap();
        mesh.material = built.meshes[0].material;
        let world = World::new(built.camera, vec![mesh], built.materials, built.lights);
        let settings = RenderSettings {
            spp: 4,
            seed: 7,
            sampler: SamplerKind::Sobol,
            integrator: IntegratorSettings {
                kind: IntegratorKind::Eyelight,
                max_depth: 1,
                rr_depth: 1,
                eyelight_normal: EyelightNormal::Shading,
            },
            pixel_corner: false,
            aovs: vec![],
            progress: false,
        };
        render(&world, &settings).beauty
    };
    let camera = build_scene(&file, &BuildOptions::default()).unwrap().camera;
    let mut opts = TessOptions::screen_space(camera);
    opts.dicing_rate = 1.0;
    let adaptive = tessellate(&s, &opts).unwrap().mesh;
    let (reference, adaptive, coarse) = (
        render_mesh(s.uniform_limit_mesh(6)),
        render_mesh(adaptive),
        render_mesh(s.uniform_limit_mesh(1)),
    );
    assert_adaptive_matches_reference(&reference, &adaptive, &coarse);
}

/// cube_corner's decayed cage (Doo-Sabin), the faces at its infinitely sharp corner 6:
/// steps of `evaluate` along chart lines v = const and u = const, each against the step its
/// derivatives predict. Where the step is many times the prediction the chart's
/// derivatives change sharply within it: in face 1 at the line v = 15/16 near u = 7/8, ∂v
/// jumps from ≈ 1 to ≈ 36 and ∂u turns nearly antiparallel to it, a sheared band ≈ 0.01
/// wide (the derivatives match central differences on both sides; docs/tessellation.md,
/// "Folds outside the sweeps' views"): the tessellation's grid triangles across that band
/// fold. Every other face of the decayed cage: no step above 1.0× (50² grid). Measurement, not a check:
/// `cargo test --release --test subdiv_ds_bfly_eval cube_corner_chart_jumps -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn doo_sabin_cube_corner_chart_jumps_measured() {
    use limn::tess::LimitSurface;
    let d = surface("cube_corner", Scheme::DooSabin)
        .decayed_cage()
        .unwrap();
    let (level, t) = (d.base_level(), &d.base_level().topo);
    let n = 200;
    let h = 1.0 / n as f32;
    for f in 0..t.face_count() {
        if t.face_size(f) != 4
            || !t
                .face_half_edges(f)
                .any(|e| level.rule[t.half_edge(e).origin as usize] == Rule::Corner)
        {
            continue;
        }
        let (mut jumps, mut worst, mut at) = (0, 0.0f32, [0.0f32; 2]);
        for i in 0..=n {
            for j in 0..n {
                for axis in 0..2 {
                    let a = i as f32 * h;
                    let b = j as f32 * h;
                    let (p, q) = if axis == 0 {
                        ([b, a], [b + h, a])
                    } else {
                        ([a, b], [a, b + h])
                    };
                    let (s, s2) = (d.evaluate(f, None, p), d.evaluate(f, None, q));
                    let derivative = if axis == 0 {
                        s.du + s2.du
                    } else {
                        s.dv + s2.dv
                    };
                    let predicted = 0.5 * derivative.length() * h;
                    let ratio = s.position.distance(s2.position) / predicted.max(1e-6);
                    if ratio > 4.0 {
                        jumps += 1;
                    }
                    if ratio > worst {
                        (worst, at) = (ratio, p);
                    }
                }
            }
        }
        eprintln!("face {f}: {jumps} steps over 4x their prediction, worst {worst:.1}x at {at:?}");
    }
}

/// The crease one face from the boundary on grid_wavy (docs/tessellation.md, "The strip
/// between two sharp lines"): along the second row and the second column.
const CREASE_STRIPS: [(&str, &str); 2] = [
    ("grid_wavy_strip_row", "t crease 5/1/0 5 6 7 8 9 inf\n"),
    (
        "grid_wavy_strip_column",
        "t crease 5/1/0 1 6 11 16 21 inf\n",
    ),
];

/// The strip's cages: exact everywhere; the limit points the level-2 and level-3
/// refinements know lie on the surface; interior edges agree from both faces (tangent
/// planes across smooth edges); the adaptive tessellations are watertight up to the
/// boundary.
#[test]
fn doo_sabin_crease_strips_are_consistent() {
    for (name, tags) in CREASE_STRIPS {
        let s = with_tags("grid_wavy", tags);
        assert!(s.has_exact_evaluation(), "{name}");
        known_points_lie_on_the_surface(name, &s, 1e-7);
        let sharp = |e: u32| s.base_level().edge_sharpness[e as usize] > 0.0;
        assert_faces_agree_along_edges(name, &s, |e, _, _| !sharp(e));
        let strip: Vec<usize> = if name.ends_with("row") {
            vec![0, 1, 2, 3]
        } else {
            vec![0, 4, 8, 12]
        };
        let points = bit_identical_edge_points(name, &s, &strip);
        eprintln!("{name}: {points} points on the strip's interior edges bit-identical");
        assert_watertight_open(name, &s);
    }
}

/// The crease strips render adaptively (through the scene, no uniform fallback) like
/// their uniform level-6 limit mesh, which level 1 does not.
#[test]
fn adaptive_doo_sabin_crease_strip_renders_like_the_uniform_limit_mesh() {
    let text = std::fs::read_to_string(format!("{CAGES}/grid_wavy.obj")).unwrap();
    for (name, tags) in CREASE_STRIPS {
        assert_written_cage_renders_adaptively(name, &(text.clone() + tags), [2.5, -6.0, 5.0], "");
    }
}
