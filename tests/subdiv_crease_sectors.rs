//! Limit normals at crease vertices against the surface itself: the normal that exact
//! evaluation gives at (t, t) from the corner of a face in a crease sector, for t = 2⁻¹²,
//! 2⁻¹⁶, 2⁻²⁰, extrapolated to t = 0 (Aitken's Δ² on each component), must meet the
//! vertex's limit normal from the cross-tangent mask. This fails for the closed-form
//! masks of Biermann–Levin–Zorin (Catmull-Clark, 3 quads) and Hoppe et al. (Loop, 4
//! triangles), which are eigenvectors of modified rules, not of the rules limn (and
//! OpenSubdiv) refine with.
//!
//! Only sector sizes where the standard rules give a tangent plane that the samples
//! approach at a useful rate are checked: for wider sectors a second eigenvalue ≥ ½
//! (Loop k ≥ 6) or a ratio of eigenvalues near 1 makes the convergence too slow to judge
//! in f32 parameters (docs/creases-and-boundaries.md).

use glam::DVec3;
use limn::mesh::{BoundaryMode, Cage, Tags};
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::LimitSurface;

/// A non-planar fan of `k` faces around vertex 0 on the boundary (quads for
/// Catmull-Clark, triangles for Loop), boundary mode edge-only so vertex 0 is a crease
/// vertex.
fn sector(scheme: Scheme, k: usize) -> SubdivSurface {
    let quads = scheme == Scheme::CatmullClark;
    let n = if quads { 2 * k + 1 } else { k + 1 };
    let mut positions = vec![[0.0f32; 3]];
    for i in 0..n {
        let a = std::f32::consts::PI * (0.1 + 0.7 * i as f32 / (n - 1) as f32);
        let r = if quads && i % 2 == 1 { 1.4 } else { 1.0 };
        let z = 0.3 * (3.0 * a).sin() + 0.2 * (i as f32 * 1.7).cos();
        positions.push([r * a.cos(), r * a.sin(), z]);
    }
    let faces: Vec<Vec<u32>> = (0..k as u32)
        .map(|i| {
            if quads {
                vec![0, 2 * i + 1, 2 * i + 2, 2 * i + 3]
            } else {
                vec![0, i + 1, i + 2]
            }
        })
        .collect();
    let cage = Cage::from_inline("sector", &positions, &faces).unwrap();
    let tags = Tags {
        boundary: Some(BoundaryMode::EdgeOnly),
        ..Tags::default()
    };
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

fn check(scheme: Scheme, k: usize, tolerance_degrees: f64) {
    let s = sector(scheme, k);
    let vertex = s.limit_points()[0].unwrap().normal;
    let face = k / 2;
    let sub = (scheme == Scheme::CatmullClark).then_some(0);
    let normal = |m: i32| {
        let t = 0.5f32.powi(m);
        s.evaluate(face, sub, [t, t]).normal.as_dvec3()
    };
    let (a, b, c) = (normal(12), normal(16), normal(20));
    let aitken = |a: f64, b: f64, c: f64| {
        let d = c - 2.0 * b + a;
        if d.abs() < 1e-12 {
            c
        } else {
            c - (c - b) * (c - b) / d
        }
    };
    let extrapolated = DVec3::new(
        aitken(a.x, b.x, c.x),
        aitken(a.y, b.y, c.y),
        aitken(a.z, b.z, c.z),
    )
    .normalize();
    let angle = extrapolated.angle_between(vertex).to_degrees();
    let far = c.angle_between(vertex).to_degrees();
    eprintln!("{scheme:?}, {k} faces: sample at 2^-20 {far:.5}°, extrapolated {angle:.5}°");
    assert!(
        angle < tolerance_degrees,
        "{scheme:?} crease sector of {k} faces: limit normal {angle}° from the surface's"
    );
}

#[test]
fn catmull_clark_sector_normals() {
    check(Scheme::CatmullClark, 2, 0.005);
    check(Scheme::CatmullClark, 3, 0.05);
}

#[test]
fn loop_sector_normals() {
    check(Scheme::Loop, 2, 0.005);
    check(Scheme::Loop, 3, 0.005);
    check(Scheme::Loop, 4, 0.005);
}
