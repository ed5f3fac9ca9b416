//! Watertightness: rays aimed exactly at vertices and at points on edges of closed meshes
//! must hit, both from inside and from outside. A non-watertight test (obvhs's Möller–
//! Trumbore, for one) lets some of these through between the triangles sharing the edge.

mod accel_support;

use accel_support::{icosphere, tessellated_cube, Rng};
use glam::Vec3;
use limn::accel::Bvh;
use limn::geometry::{Ray, TriMesh};

/// Targets: every vertex and points along every edge (including points that are exactly
/// representable midpoints).
fn targets(mesh: &TriMesh) -> Vec<Vec3> {
    let mut out = mesh.positions.clone();
    for tri in &mesh.triangles {
        for k in 0..3 {
            let a = mesh.positions[tri[k] as usize];
            let b = mesh.positions[tri[(k + 1) % 3] as usize];
            for s in [0.5, 0.25, 0.1, 1.0 / 3.0] {
                out.push(a + (b - a) * s);
            }
        }
    }
    out
}

/// Counts rays that escape the closed `mesh`: from interior `origins` toward each target,
/// and from exterior points through each target toward the inside.
fn escapes(mesh: TriMesh, origins_inside: &[Vec3], outside_distance: f32) -> (usize, usize) {
    let center = mesh.positions.iter().copied().sum::<Vec3>() / mesh.positions.len() as f32;
    let targets = targets(&mesh);
    let bvh = Bvh::build(std::slice::from_ref(&mesh));
    let mut escaped = 0;
    let mut rays = 0;
    for &o in origins_inside {
        for &p in &targets {
            let ray = Ray::new(o, p - o);
            rays += 1;
            if bvh.intersect(&ray).is_none() || !bvh.occluded(&ray) {
                escaped += 1;
            }
        }
    }
    for &p in &targets {
        // From outside, along the radial line through the target (and a skewed one).
        for skew in [Vec3::ZERO, Vec3::new(0.31, -0.17, 0.07)] {
            let outward = ((p - center).normalize() + skew).normalize();
            let o = p + outward * outside_distance;
            let ray = Ray::new(o, p - o);
            rays += 1;
            if bvh.intersect(&ray).is_none() || !bvh.occluded(&ray) {
                escaped += 1;
            }
        }
    }
    (escaped, rays)
}

fn interior_origins(center: Vec3, spread: f32) -> Vec<Vec3> {
    let mut rng = Rng::new(7);
    let mut v = vec![center];
    v.extend((0..4).map(|_| center + rng.in_cube(spread)));
    v
}

#[test]
fn icosphere_has_no_gaps() {
    let c = Vec3::ZERO;
    let (escaped, rays) = escapes(icosphere(3, 1.0, c), &interior_origins(c, 0.5), 3.0);
    assert!(rays > 10_000);
    assert_eq!(escaped, 0, "{escaped} of {rays} rays escaped");
}

#[test]
fn icosphere_far_from_origin_has_no_gaps() {
    // At 1e4 the f32 grid is ~1e-3: rounding in the test is large relative to the mesh.
    let c = Vec3::new(1.0e4, -2.5e4, 7.0e3);
    let (escaped, rays) = escapes(icosphere(2, 3.0, c), &interior_origins(c, 1.5), 10.0);
    assert_eq!(escaped, 0, "{escaped} of {rays} rays escaped");
}

#[test]
fn cube_has_no_gaps_including_axis_aligned_rays() {
    let c = Vec3::new(0.25, -0.5, 0.125);
    let mesh = tessellated_cube(6, 1.0, c);
    let (escaped, rays) = escapes(mesh.clone(), &interior_origins(c, 0.6), 2.0);
    assert_eq!(escaped, 0, "{escaped} of {rays} rays escaped");
    // Axis-aligned rays from inside along seams of the tessellation: direction components
    // are exactly ±0 and rays run in the planes of edges.
    let bvh = Bvh::build(std::slice::from_ref(&mesh));
    let mut escaped = 0;
    for &p in &mesh.positions {
        for axis in 0..3 {
            for sign in [1.0f32, -1.0] {
                let mut o = p;
                o[axis] = c[axis];
                let mut d = Vec3::splat(-0.0);
                d[axis] = sign;
                let ray = Ray::new(o, d);
                if (p - o).length() > 0.0 && bvh.intersect(&ray).is_none() {
                    escaped += 1;
                }
            }
        }
    }
    assert_eq!(escaped, 0, "{escaped} axis-aligned rays escaped");
}

#[test]
fn cube_far_from_origin_has_no_gaps() {
    let c = Vec3::new(-3.0e4, 1.0e4, 5.0e4);
    let (escaped, rays) = escapes(tessellated_cube(4, 8.0, c), &interior_origins(c, 4.0), 20.0);
    assert_eq!(escaped, 0, "{escaped} of {rays} rays escaped");
}

#[test]
fn the_same_rays_leak_through_a_non_watertight_test() {
    // Sensitivity check: obvhs's Möller–Trumbore test lets some of these exact vertex/edge
    // rays through, so zero escapes above is a property of the watertight test.
    use obvhs::ray::Ray as ORay;
    use obvhs::triangle::Triangle;
    let c = Vec3::new(1.0e4, -2.5e4, 7.0e3);
    let mesh = icosphere(2, 3.0, c);
    let tris: Vec<Triangle> = (0..mesh.triangle_count())
        .map(|t| {
            let p = mesh.corners(t);
            Triangle {
                v0: p[0].into(),
                v1: p[1].into(),
                v2: p[2].into(),
            }
        })
        .collect();
    let mut leaks = 0;
    for o in interior_origins(c, 1.5) {
        for p in targets(&mesh) {
            let ray = ORay::new(o.into(), (p - o).into(), 0.0, f32::INFINITY);
            if tris.iter().all(|t| t.intersect(&ray) == f32::INFINITY) {
                leaks += 1;
            }
        }
    }
    assert!(
        leaks > 0,
        "Möller–Trumbore leaked no rays: the test rays are too easy"
    );
}
