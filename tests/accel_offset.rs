//! Ray offsetting by floating-point error bounds (pbrt-v4): rays spawned from hit points
//! never re-hit their own triangle, and shadow rays do not self-occlude. Each test also
//! checks that the naive origin (the reconstructed hit point itself) does fail, so the
//! test is sensitive to what it claims.

mod accel_support;

use accel_support::{icosphere, Rng};
use glam::Vec3;
use limn::accel::{Bvh, Hit};
use limn::geometry::offset::{
    spawn_ray, spawn_ray_to, spawn_ray_to_surface, triangle_hit_point, ErrorBoundedPoint,
};
use limn::geometry::triangle::WatertightRay;
use limn::geometry::{Ray, TriMesh};

fn geometric_normal(c: [Vec3; 3]) -> Vec3 {
    (c[1] - c[0]).cross(c[2] - c[0]).normalize()
}

fn surface_point(meshes: &[TriMesh], h: &Hit) -> (ErrorBoundedPoint, Vec3) {
    let c = meshes[h.mesh as usize].corners(h.triangle as usize);
    (triangle_hit_point(c, h.b), geometric_normal(c))
}

#[test]
fn spawned_rays_never_rehit_their_triangle() {
    let mut rng = Rng::new(11);
    let mut naive_rehits = 0;
    let mut spawned = 0;
    for k in 0..600 {
        // Scales from 1e-3 to 1e3, positions up to 1e5 from the origin.
        let scale = 10f32.powf(rng.range(-3.0, 3.0));
        let center = rng.in_cube(1.0) * 10f32.powf(rng.range(0.0, 5.0));
        let c = [
            center + rng.in_cube(scale),
            center + rng.in_cube(scale),
            center + rng.in_cube(scale),
        ];
        let n = geometric_normal(c);
        if !n.is_finite() {
            continue;
        }
        // Hit the triangle from a random side to get t and barycentrics as a renderer would.
        let (b1, b2) = (rng.next(), rng.next());
        let (b1, b2) = if b1 + b2 > 1.0 {
            (1.0 - b1, 1.0 - b2)
        } else {
            (b1, b2)
        };
        let aim = c[0] + b1 * (c[1] - c[0]) + b2 * (c[2] - c[0]);
        let from = aim + rng.unit_vector() * scale * 3.0;
        let Some(h) = WatertightRay::new(&Ray::new(from, aim - from)).intersect(
            c[0],
            c[1],
            c[2],
            f32::INFINITY,
        ) else {
            continue;
        };
        let sp = triangle_hit_point(c, h.b);
        for j in 0..40 {
            // Half the directions graze the plane.
            let mut w = rng.unit_vector();
            if j % 2 == 0 {
                w = (w - n * n.dot(w) * 0.999).normalize();
            }
            let ray = spawn_ray(sp.p, sp.p_error, n, w);
            spawned += 1;
            let again = WatertightRay::new(&ray).intersect(c[0], c[1], c[2], f32::INFINITY);
            assert!(
                again.is_none(),
                "triangle {k}: spawned ray re-hit at {again:?}"
            );
            let naive = Ray::new(sp.p, w);
            if WatertightRay::new(&naive)
                .intersect(c[0], c[1], c[2], f32::INFINITY)
                .is_some()
            {
                naive_rehits += 1;
            }
        }
    }
    // Some aiming rays are rejected: a millimetre triangle 1e5 from the origin is below
    // f32 resolution there, and the triangle test's t error bound (pbrt-v4) refuses hits
    // it cannot tell from t = 0. Measured: 19 320 of 24 000 spawned.
    assert!(spawned > 15_000, "only {spawned} rays spawned");
    assert!(
        naive_rehits > 100,
        "naive origins re-hit only {naive_rehits} times"
    );
}

#[test]
fn shadow_rays_to_a_point_light_do_not_self_occlude() {
    // A convex polyhedron far from the origin: every point whose face looks at the light
    // sees it, so any occlusion is self-occlusion.
    for (center, radius) in [(Vec3::ZERO, 1.0), (Vec3::new(3.0e4, -1.0e4, 2.0e3), 5.0)] {
        let meshes = vec![icosphere(3, radius, center)];
        let bvh = Bvh::build(&meshes);
        let light = center + Vec3::new(0.3, 2.0, 0.5) * radius * 2.0;
        let mut rng = Rng::new(5);
        let (mut tested, mut naive_blocked) = (0, 0);
        for _ in 0..5000 {
            let o = center + rng.unit_vector() * radius * 4.0;
            let Some(h) = bvh.intersect(&Ray::new(o, center + rng.in_cube(radius) - o)) else {
                continue;
            };
            let (sp, n) = surface_point(&meshes, &h);
            let to_light = light - sp.p;
            if n.dot(to_light) <= 0.0 {
                continue;
            }
            tested += 1;
            let ray = spawn_ray_to(sp.p, sp.p_error, n, light);
            assert!(!bvh.occluded(&ray), "self-occluded at {:?}", sp.p);
            let naive = Ray {
                origin: sp.p,
                dir: to_light,
                t_max: 1.0,
            };
            naive_blocked += bvh.occluded(&naive) as usize;
        }
        assert!(tested > 1000);
        assert!(
            naive_blocked > 10,
            "naive shadow rays blocked {naive_blocked} times"
        );
    }
}

#[test]
fn rays_between_surface_points_do_not_hit_either_end() {
    // Chords of a convex closed mesh run through its inside: nothing may block them.
    let center = Vec3::new(-2.0e3, 5.0e2, 1.0e3);
    let meshes = vec![icosphere(3, 2.0, center)];
    let bvh = Bvh::build(&meshes);
    let mut rng = Rng::new(9);
    let mut points = Vec::new();
    while points.len() < 400 {
        let o = center + rng.unit_vector() * 10.0;
        if let Some(h) = bvh.intersect(&Ray::new(o, center + rng.in_cube(1.5) - o)) {
            points.push(surface_point(&meshes, &h));
        }
    }
    let mut naive_blocked = 0;
    for pair in points.chunks(2) {
        let [(a, na), (b, nb)] = [pair[0], pair[1]];
        let ray = spawn_ray_to_surface(a, na, b, nb);
        assert!(!bvh.occluded(&ray), "chord {:?} -> {:?} blocked", a.p, b.p);
        let naive = Ray {
            origin: a.p,
            dir: b.p - a.p,
            t_max: 1.0,
        };
        naive_blocked += bvh.occluded(&naive) as usize;
    }
    assert!(
        naive_blocked > 5,
        "naive chords blocked {naive_blocked} times"
    );
}
