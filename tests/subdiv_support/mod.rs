//! Helpers shared by the subdivision comparison tests (Doo-Sabin vs CGAL, butterfly vs
//! OpenMesh): point sets compared without relying on vertex order.

use glam::DVec3;

/// Length of the bounding-box diagonal of `points`.
pub fn diagonal(points: &[DVec3]) -> f64 {
    let lo = points
        .iter()
        .fold(DVec3::splat(f64::INFINITY), |a, p| a.min(*p));
    let hi = points
        .iter()
        .fold(DVec3::splat(f64::NEG_INFINITY), |a, p| a.max(*p));
    (hi - lo).length()
}

/// Every point of `a` has a point of `b` within `tol` and vice versa (same counts).
pub fn assert_same_point_set(a: &[DVec3], b: &[DVec3], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: point counts");
    for (name, x, y) in [("limn", a, b), ("reference", b, a)] {
        for (i, p) in x.iter().enumerate() {
            let d = y
                .iter()
                .map(|q| (*p - *q).length())
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= tol,
                "{what}: {name} point {i} {p} is {d} from the other set"
            );
        }
    }
}
