//! Limit evaluation at (face, u, v) for the schemes with their own refinement (butterfly,
//! Doo–Sabin): against the exact limit points of `uniform_limit_mesh`, against closed
//! forms (biquadratic B-spline patches), against normals of a deeply refined mesh, and
//! watertightness of the adaptive tessellation.

use glam::Vec3;
use limn::geometry::{Camera, TriMesh};
use limn::mesh::{Cage, Tags};
use limn::subdiv::{butterfly_eval, Options, Scheme, SubdivSurface};
use limn::tess::{check, tessellate, Domain, LimitSurface, TessOptions};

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
                let cos = a.normal.dot(b.normal).clamp(-1.0, 1.0) as f64;
                worst_angle = worst_angle.max(cos.acos());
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
            let cos = e.normal.dot(*n).clamp(-1.0, 1.0) as f64;
            worst = worst.max(cos.acos());
        }
        eprintln!("{name}: normal angle {worst:e} rad");
        assert!(worst < 0.05, "{name}: {worst:e} rad");
    }
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(3.0, 4.0, 5.0), Vec3::ZERO, Vec3::Z, 40.0, 48, 36)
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
