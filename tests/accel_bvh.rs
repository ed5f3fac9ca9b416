//! The BVH against a brute-force loop over every triangle, and the edge cases obvhs's own
//! traversal gets wrong (−0.0 directions, hits nearer than 1e-4).

mod accel_support;

use accel_support::{brute_force, icosphere, tessellated_cube, triangle_soup, triangle_t, Rng};
use glam::Vec3;
use limn::accel::Bvh;
use limn::geometry::{Ray, TriMesh};

fn scene() -> Vec<TriMesh> {
    let mut rng = Rng::new(1);
    vec![
        icosphere(3, 1.0, Vec3::new(0.5, 0.0, 0.0)),
        tessellated_cube(5, 0.7, Vec3::new(-1.5, 0.5, 0.3)),
        triangle_soup(&mut rng, 3000, 3.0, 0.2, Vec3::ZERO),
        triangle_soup(&mut rng, 200, 0.5, 0.01, Vec3::new(0.0, 2.0, 0.0)),
        // A mesh with no triangles in the middle of the list: indices after it still map.
        TriMesh::default(),
        icosphere(1, 0.3, Vec3::new(0.0, -2.0, 1.0)),
    ]
}

/// Random rays; every eighth is axis-aligned with ±0.0 in the other components.
fn rays(rng: &mut Rng, n: usize) -> Vec<Ray> {
    (0..n)
        .map(|i| {
            let origin = rng.in_cube(4.0);
            let dir = if i % 8 == 0 {
                let mut d = Vec3::new(
                    if rng.next() < 0.5 { -0.0 } else { 0.0 },
                    if rng.next() < 0.5 { -0.0 } else { 0.0 },
                    if rng.next() < 0.5 { -0.0 } else { 0.0 },
                );
                d[i / 8 % 3] = if rng.next() < 0.5 { -1.0 } else { 1.0 };
                d
            } else {
                // Aim roughly at the scene so most rays hit something.
                (rng.in_cube(2.0) - origin) * rng.range(0.1, 3.0)
            };
            let t_max = if i % 3 == 0 {
                rng.range(0.0, 2.0)
            } else {
                f32::INFINITY
            };
            Ray { origin, dir, t_max }
        })
        .collect()
}

#[test]
fn bvh_matches_brute_force() {
    let meshes = scene();
    let bvh = Bvh::build(&meshes);
    check_against_brute_force(&meshes, &bvh);
}

#[test]
fn portable_traversal_matches_brute_force() {
    // On an AVX2 machine `bvh_matches_brute_force` runs the AVX2 copy; this runs the other.
    let meshes = scene();
    let mut bvh = Bvh::build(&meshes);
    bvh.force_portable_traversal();
    check_against_brute_force(&meshes, &bvh);
}

fn check_against_brute_force(meshes: &[TriMesh], bvh: &Bvh) {
    let meshes = meshes.to_vec();
    let total: usize = meshes.iter().map(|m| m.triangle_count()).sum();
    assert_eq!(bvh.triangle_count(), total);
    let mut rng = Rng::new(2);
    let mut hits = 0;
    for ray in rays(&mut rng, 4000) {
        let expected = brute_force(&meshes, &ray);
        let got = bvh.intersect(&ray);
        assert_eq!(bvh.occluded(&ray), expected.is_some(), "occluded, {ray:?}");
        match (got, expected) {
            (None, None) => {}
            (Some(h), Some((t, m, tri))) => {
                hits += 1;
                assert_eq!(h.t, t, "{ray:?}");
                if (h.mesh, h.triangle) != (m, tri) {
                    // A tie on a shared edge or vertex: the other triangle has the same t.
                    assert_eq!(triangle_t(&meshes, &ray, h.mesh, h.triangle), Some(t));
                }
                let sum: f32 = h.b.iter().sum();
                assert!((sum - 1.0).abs() < 1e-5 && h.b.iter().all(|&b| b >= 0.0));
                let [p0, p1, p2] = meshes[h.mesh as usize].corners(h.triangle as usize);
                let p = h.b[0] * p0 + h.b[1] * p1 + h.b[2] * p2;
                assert!((p - ray.at(h.t)).length() < 1e-4 * (1.0 + ray.dir.length() * h.t));
            }
            (got, expected) => panic!("bvh {got:?} vs brute force {expected:?} for {ray:?}"),
        }
    }
    assert!(
        hits > 2000,
        "only {hits} hits: the test rays are not exercising the scene"
    );
}

#[test]
fn negative_zero_direction_components_hit() {
    // obvhs's CwBvh traversal misses these rays.
    let meshes = vec![tessellated_cube(3, 1.0, Vec3::ZERO)];
    let bvh = Bvh::build(&meshes);
    for dir in [
        Vec3::new(-0.0, -0.0, 1.0),
        Vec3::new(-0.0, 0.0, -1.0),
        Vec3::new(1.0, -0.0, -0.0),
        Vec3::new(-0.0, -1.0, 0.0),
        Vec3::new(0.3, -0.0, 0.7),
    ] {
        for origin in [
            Vec3::ZERO,
            Vec3::new(0.1, -0.2, 0.3),
            Vec3::new(0.5, 0.5, 0.5),
        ] {
            let ray = Ray::new(origin, dir);
            let h = bvh.intersect(&ray).expect("ray with -0.0 component missed");
            let (t, _, _) = brute_force(&meshes, &ray).unwrap();
            assert_eq!(h.t, t);
            assert_eq!(triangle_t(&meshes, &ray, h.mesh, h.triangle), Some(t));
            assert!(bvh.occluded(&ray));
        }
    }
}

#[test]
fn hits_nearer_than_obvhs_tmin_floor_are_found() {
    // obvhs ignores tmin below 1e-4; we have no tmin at all.
    let meshes = vec![icosphere(2, 1.0, Vec3::ZERO)];
    let bvh = Bvh::build(&meshes);
    for gap in [1e-4f32, 1e-5, 1e-6] {
        let origin = Vec3::new(0.0, 0.0, -(1.0 - gap));
        let ray = Ray::new(origin, Vec3::new(0.0, 0.0, -1.0));
        let h = bvh.intersect(&ray).expect("near hit missed");
        assert!(h.t > 0.0 && h.t < 2.0 * gap, "t = {} for gap {gap}", h.t);
        let short = Ray {
            t_max: 2.0 * gap,
            ..ray
        };
        assert!(bvh.occluded(&short));
    }
}

#[test]
fn t_max_is_respected_and_open() {
    let meshes = vec![tessellated_cube(2, 1.0, Vec3::ZERO)];
    let bvh = Bvh::build(&meshes);
    let origin = Vec3::new(0.1, 0.2, 0.0);
    let full = bvh.intersect(&Ray::new(origin, Vec3::Z)).unwrap();
    assert_eq!(full.t, 1.0);
    for (t_max, hit) in [(1.0, false), (0.999, false), (1.0 + f32::EPSILON, true)] {
        let ray = Ray {
            origin,
            dir: Vec3::Z,
            t_max,
        };
        assert_eq!(bvh.intersect(&ray).is_some(), hit, "t_max {t_max}");
        assert_eq!(bvh.occluded(&ray), hit, "t_max {t_max}");
    }
}

#[test]
fn rays_parallel_to_faces_do_not_hit_them() {
    // A single quad in z = 0; rays in its plane and just above it, parallel to it.
    let quad = TriMesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        ..TriMesh::default()
    };
    let meshes = vec![quad];
    let bvh = Bvh::build(&meshes);
    for z in [0.0f32, -0.0, 1e-7, 0.5] {
        for dir in [
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 0.3, -0.0),
        ] {
            let ray = Ray::new(Vec3::new(-3.0 * dir.x, -3.0 * dir.y, z), dir);
            assert!(bvh.intersect(&ray).is_none(), "{ray:?}");
            assert!(!bvh.occluded(&ray));
        }
    }
    // A ray through the face still hits.
    assert!(bvh
        .intersect(&Ray::new(Vec3::new(0.2, 0.1, 1.0), -Vec3::Z))
        .is_some());
}

#[test]
fn empty_scenes_miss_everything() {
    let ray = Ray::new(Vec3::ZERO, Vec3::X);
    for meshes in [vec![], vec![TriMesh::default(), TriMesh::default()]] {
        let bvh = Bvh::build(&meshes);
        assert_eq!(bvh.triangle_count(), 0);
        assert!(bvh.intersect(&ray).is_none());
        assert!(!bvh.occluded(&ray));
    }
}

#[test]
fn single_triangle_scene() {
    let tri = TriMesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        triangles: vec![[0, 1, 2]],
        ..TriMesh::default()
    };
    let bvh = Bvh::build(&[tri]);
    let h = bvh
        .intersect(&Ray::new(Vec3::new(0.25, 0.25, 2.0), -Vec3::Z))
        .unwrap();
    assert_eq!((h.t, h.mesh, h.triangle), (2.0, 0, 0));
    assert_eq!(h.b, [0.5, 0.25, 0.25]);
    assert!(bvh
        .intersect(&Ray::new(Vec3::new(0.75, 0.75, 2.0), -Vec3::Z))
        .is_none());
}

#[test]
fn non_finite_rays_and_triangles_are_harmless() {
    let mut m = icosphere(1, 1.0, Vec3::ZERO);
    m.positions.push(Vec3::new(f32::NAN, 0.0, 0.0));
    let n = m.positions.len() as u32 - 1;
    m.triangles.push([0, 1, n]);
    let bvh = Bvh::build(&[m.clone()]);
    assert_eq!(bvh.triangle_count(), m.triangles.len() - 1);
    for ray in [
        Ray::new(Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 1.0)),
        Ray::new(Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::X),
        Ray::new(Vec3::ZERO, Vec3::ZERO),
        Ray {
            t_max: f32::NAN,
            ..Ray::new(Vec3::ZERO, Vec3::X)
        },
    ] {
        assert!(bvh.intersect(&ray).is_none(), "{ray:?}");
        assert!(!bvh.occluded(&ray), "{ray:?}");
    }
}

#[test]
fn many_meshes_report_their_own_indices() {
    // 50 small spheres on a line; a ray down the line from outside hits sphere 0 first.
    let meshes: Vec<TriMesh> = (0..50)
        .map(|i| icosphere(1, 0.4, Vec3::new(i as f32, 0.0, 0.0)))
        .collect();
    let bvh = Bvh::build(&meshes);
    for i in 0..50u32 {
        let ray = Ray::new(Vec3::new(i as f32, 0.0, 5.0), -Vec3::Z);
        let h = bvh.intersect(&ray).unwrap();
        assert_eq!(h.mesh, i);
        assert!((h.t - 4.6).abs() < 0.05);
    }
}
