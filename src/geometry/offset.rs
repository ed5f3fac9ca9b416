//! Floating-point error bounds on hit points and the ray-origin offset they decide
//! (Pharr, Jakob, Humphreys, pbrt-v4, sections 6.8.1–6.8.6). A spawned ray starts just
//! outside the box of points the true hit may lie in, on the side it leaves towards,
//! so it cannot re-hit its own surface; no epsilon is tuned per scene.

use glam::Vec3;

use super::Ray;

/// Half an ulp of 1: the unit roundoff of f32 arithmetic.
pub const MACHINE_EPSILON: f32 = f32::EPSILON * 0.5;

/// pbrt-v4's `ShadowEpsilon`: a shadow ray toward a point stops this fraction short of it
/// so the target's own surface (offset by its error bound) is never counted as a blocker.
pub const SHADOW_EPSILON: f32 = 0.0001;

/// The bound γₙ = nε/(1−nε) on the relative error of n rounded operations (Higham).
pub const fn gamma(n: i32) -> f32 {
    let ne = n as f32 * MACHINE_EPSILON;
    ne / (1.0 - ne)
}

/// The next representable f32 above `v` (+∞ stays, −0 and +0 go to the smallest positive).
pub fn next_float_up(v: f32) -> f32 {
    if v.is_infinite() && v > 0.0 {
        return v;
    }
    let v = if v == -0.0 { 0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v >= 0.0 { bits + 1 } else { bits - 1 };
    f32::from_bits(bits)
}

/// The next representable f32 below `v`.
pub fn next_float_down(v: f32) -> f32 {
    if v.is_infinite() && v < 0.0 {
        return v;
    }
    let v = if v == 0.0 { -0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v > 0.0 { bits - 1 } else { bits + 1 };
    f32::from_bits(bits)
}

/// A point on a surface with a conservative per-axis bound on its rounding error: the true
/// point lies in `p ± p_error`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBoundedPoint {
    pub p: Vec3,
    pub p_error: Vec3,
}

/// The hit point rebuilt from barycentrics, `p = b0 p0 + b1 p1 + b2 p2`, with pbrt-v4's
/// bound `γ₇ (|b0 p0| + |b1 p1| + |b2 p2|)` (eq. 6.29 onwards). Rebuilding from
/// barycentrics instead of `o + t d` keeps the error independent of the ray length.
pub fn triangle_hit_point(corners: [Vec3; 3], b: [f32; 3]) -> ErrorBoundedPoint {
    let [p0, p1, p2] = corners;
    let (q0, q1, q2) = (b[0] * p0, b[1] * p1, b[2] * p2);
    let p = q0 + q1 + q2;
    let abs_sum = q0.abs() + q1.abs() + q2.abs();
    ErrorBoundedPoint {
        p,
        p_error: gamma(7) * abs_sum,
    }
}

/// pbrt-v4's `OffsetRayOrigin`: push `p` along the geometric normal `n` by the projection of
/// its error box onto `n`, to the side `w` leaves towards, then round each coordinate one
/// more ulp away so the offset survives the final addition's own rounding.
/// `n` must be unit length (the bound is projected onto it); its orientation is free.
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    debug_assert!(
        (n.length_squared() - 1.0).abs() < 1e-3,
        "offset_ray_origin needs a unit normal, got {n:?}"
    );
    let d = n.abs().dot(p_error);
    let mut offset = d * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = next_float_up(po[i]);
        } else if offset[i] < 0.0 {
            po[i] = next_float_down(po[i]);
        }
    }
    po
}

/// A ray leaving a surface point in direction `dir`, unbounded (`n`: unit geometric normal).
pub fn spawn_ray(p: Vec3, p_error: Vec3, n: Vec3, dir: Vec3) -> Ray {
    Ray::new(offset_ray_origin(p, p_error, n, dir), dir)
}

/// A shadow ray from a surface point to a point `target` that is not on a surface (a point
/// light): `dir = target − origin`, so `t = 1` is the target, and `t_max = 1 − ShadowEpsilon`.
pub fn spawn_ray_to(p: Vec3, p_error: Vec3, n: Vec3, target: Vec3) -> Ray {
    let origin = offset_ray_origin(p, p_error, n, target - p);
    Ray {
        origin,
        dir: target - origin,
        t_max: 1.0 - SHADOW_EPSILON,
    }
}

/// A shadow ray between two surface points (an area-light sample, a visibility test):
/// both ends are offset off their own surfaces toward each other (pbrt-v4's
/// `SpawnRayTo(Interaction, Interaction)`), so neither surface occludes the segment.
pub fn spawn_ray_to_surface(
    from: ErrorBoundedPoint,
    n_from: Vec3,
    to: ErrorBoundedPoint,
    n_to: Vec3,
) -> Ray {
    let pf = offset_ray_origin(from.p, from.p_error, n_from, to.p - from.p);
    let pt = offset_ray_origin(to.p, to.p_error, n_to, pf - to.p);
    Ray {
        origin: pf,
        dir: pt - pf,
        t_max: 1.0 - SHADOW_EPSILON,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_float_steps_one_ulp() {
        assert_eq!(next_float_up(1.0), 1.0 + f32::EPSILON);
        assert_eq!(next_float_down(1.0), 1.0 - f32::EPSILON / 2.0);
        assert_eq!(next_float_up(-1.0), -(1.0 - f32::EPSILON / 2.0));
        assert_eq!(next_float_down(-1.0), -1.0 - f32::EPSILON);
        assert_eq!(next_float_up(0.0), f32::from_bits(1));
        assert_eq!(next_float_up(-0.0), f32::from_bits(1));
        assert_eq!(next_float_down(0.0), -f32::from_bits(1));
        assert_eq!(next_float_down(-0.0), -f32::from_bits(1));
        assert_eq!(next_float_up(f32::INFINITY), f32::INFINITY);
        assert_eq!(next_float_down(f32::NEG_INFINITY), f32::NEG_INFINITY);
        assert_eq!(next_float_up(f32::MAX), f32::INFINITY);
    }

    #[test]
    fn gamma_matches_definition() {
        let e = f32::EPSILON as f64 / 2.0;
        let g = 7.0 * e / (1.0 - 7.0 * e);
        assert!(((gamma(7) as f64) - g).abs() < 1e-12);
    }

    #[test]
    fn error_bound_contains_the_exact_point() {
        // Exact (f64) barycentric combination must lie inside p ± p_error.
        let corners = [
            Vec3::new(1000.1, -3.3, 0.7),
            Vec3::new(1000.9, -2.1, 0.2),
            Vec3::new(999.7, -2.9, 1.9),
        ];
        for k in 0..100 {
            let b1 = (k as f32 * 0.0371).fract() * 0.5;
            let b2 = (k as f32 * 0.0173).fract() * 0.5;
            let b = [1.0 - b1 - b2, b1, b2];
            let hp = triangle_hit_point(corners, b);
            for axis in 0..3 {
                let exact: f64 = b
                    .iter()
                    .zip(&corners)
                    .map(|(&bi, c)| bi as f64 * c[axis] as f64)
                    .sum();
                let diff = (exact - hp.p[axis] as f64).abs();
                assert!(diff <= hp.p_error[axis] as f64, "axis {axis}: {diff}");
            }
        }
    }

    #[test]
    fn offset_goes_to_the_side_of_w() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        let err = Vec3::splat(1e-6);
        let n = Vec3::Z;
        let up = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, 1.0));
        let down = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, -1.0));
        assert!(up.z > p.z + 1e-6 && down.z < p.z - 1e-6);
        assert_eq!((up.x, up.y), (p.x, p.y));
    }
}
