//! The watertight ray–triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013.
//!
//! The ray is permuted so its dominant axis becomes z and sheared so it points along +z;
//! the triangle's corners are transformed the same way and the hit is decided by the signs
//! of three 2D edge functions. Two triangles sharing an edge evaluate that edge's function
//! on exactly the same numbers (with opposite sign), so a ray can never slip between them.

use glam::Vec3;

use super::offset::gamma;
use super::Ray;

/// The per-ray part of the watertight test: the axis permutation and shear constants
/// (section 3 of the paper). Computed once per ray, reused for every triangle it meets.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    pub origin: Vec3,
    /// Permutation: `kz` is the axis of largest |dir|, `kx`, `ky` the other two, swapped
    /// when `dir[kz] < 0` to keep the triangle winding (and so the edge-function signs).
    pub kx: usize,
    pub ky: usize,
    pub kz: usize,
    /// Shear constants: `sx = dir[kx]/dir[kz]`, `sy = dir[ky]/dir[kz]`, `sz = 1/dir[kz]`.
    pub sx: f32,
    pub sy: f32,
    pub sz: f32,
    /// Permutation and shear as three rows, so a corner's ray-space coordinates are dot
    /// products without data-dependent indexing: `x = v[kx] − sx v[kz]` is `v · shear_x`
    /// with `shear_x = e_kx − sx e_kz`, and the terms with a zero coefficient add exact
    /// zeros, so the result is bit-identical to the paper's formula.
    pub(crate) shear_x: Vec3,
    pub(crate) shear_y: Vec3,
    pub(crate) shear_z: Vec3,
}

/// `v · row`, summed in a fixed order (x, y, z) so the same corner always gives the same
/// bits whichever triangle it belongs to.
#[inline(always)]
fn apply(row: Vec3, v: Vec3) -> f32 {
    v.x * row.x + v.y * row.y + v.z * row.z
}

/// A ray–triangle hit: the ray parameter and the barycentric weights of the corners,
/// `p = b[0] p0 + b[1] p1 + b[2] p2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    pub t: f32,
    pub b: [f32; 3],
}

impl WatertightRay {
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let a = d.abs();
        // Largest |d| component; ties go to the lower axis so the choice is deterministic.
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let (sx, sy, sz) = (d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
        let mut shear_x = Vec3::ZERO;
        shear_x[kx] = 1.0;
        shear_x[kz] = -sx;
        let mut shear_y = Vec3::ZERO;
        shear_y[ky] = 1.0;
        shear_y[kz] = -sy;
        let mut shear_z = Vec3::ZERO;
        shear_z[kz] = sz;
        WatertightRay {
            origin: ray.origin,
            kx,
            ky,
            kz,
            sx,
            sy,
            sz,
            shear_x,
            shear_y,
            shear_z,
        }
    }

    /// The hit of this ray with triangle `(p0, p1, p2)` for `t` in `(0, t_max)`, both
    /// faces counted. `None` when the ray misses, is parallel to the plane, or the hit
    /// lies outside the interval.
    #[inline(always)]
    pub fn intersect(&self, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<TriangleHit> {
        // Corners relative to the origin, permuted and sheared into ray space (eq. 3).
        let a = p0 - self.origin;
        let b = p1 - self.origin;
        let c = p2 - self.origin;
        let (ax, ay) = (apply(self.shear_x, a), apply(self.shear_y, a));
        let (bx, by) = (apply(self.shear_x, b), apply(self.shear_y, b));
        let (cx, cy) = (apply(self.shear_x, c), apply(self.shear_y, c));

        // Scaled barycentrics: edge functions of the edges opposite p0, p1, p2.
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;

        // An edge function of exactly 0 may be a rounding artefact: the paper recomputes
        // all three in double precision so the decision on the shared edge is exact.
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let (ax, ay) = (ax as f64, ay as f64);
            let (bx, by) = (bx as f64, by as f64);
            let (cx, cy) = (cx as f64, cy as f64);
            u = (cx * by - cy * bx) as f32;
            v = (ax * cy - ay * cx) as f32;
            w = (bx * ay - by * ax) as f32;
        }

        // Both faces: all three edge functions must share a sign (zeros allowed).
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        // det == 0: the ray lies in the triangle's plane (or the triangle is degenerate).
        // Written so that NaN (a zero direction) also misses.
        if det == 0.0 || det.is_nan() {
            return None;
        }

        // Scaled hit distance, tested against the interval before the division.
        let (az, bz, cz) = (
            apply(self.shear_z, a),
            apply(self.shear_z, b),
            apply(self.shear_z, c),
        );
        let t_scaled = u * az + v * bz + w * cz;
        let det_sign_neg = det < 0.0;
        let (t_s, det_abs) = if det_sign_neg {
            (-t_scaled, -det)
        } else {
            (t_scaled, det)
        };
        // Written as a positive test so NaN rejects.
        let inside = t_s > 0.0 && t_s < t_max * det_abs;
        if !inside {
            return None;
        }

        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        let inside = t > 0.0 && t < t_max;
        if !inside {
            return None;
        }
        // A hit this close to the origin may be a rounding artefact of the origin lying on
        // the triangle's plane (a ray leaving a surface whose error bound is zero on one
        // axis, e.g. an axis-aligned floor): pbrt-v4's conservative bound on the error of
        // t (Pharr et al., 4th ed., sec. 6.8.7) rejects it.
        if t <= self.t_error_bound([ax, bx, cx], [ay, by, cy], [az, bz, cz], [u, v, w], inv_det) {
            return None;
        }
        Some(TriangleHit {
            t,
            b: [u * inv_det, v * inv_det, w * inv_det],
        })
    }
}

impl WatertightRay {
    /// δt of pbrt-v4: a bound on the rounding error of the computed hit distance, from the
    /// ray-space corner coordinates (z already scaled by `sz`), the edge functions and
    /// 1/det.
    #[inline(always)]
    pub(crate) fn t_error_bound(
        &self,
        xs: [f32; 3],
        ys: [f32; 3],
        zs: [f32; 3],
        e: [f32; 3],
        inv_det: f32,
    ) -> f32 {
        let max_abs = |a: [f32; 3]| a[0].abs().max(a[1].abs()).max(a[2].abs());
        let max_zt = max_abs(zs);
        let max_xt = max_abs(xs);
        let max_yt = max_abs(ys);
        let delta_z = gamma(3) * max_zt;
        let delta_x = gamma(5) * (max_xt + max_zt);
        let delta_y = gamma(5) * (max_yt + max_zt);
        let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let max_e = max_abs(e);
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs()
    }
}

/// Convenience for one-off tests: builds the per-ray constants and intersects once.
pub fn intersect_triangle(ray: &Ray, p0: Vec3, p1: Vec3, p2: Vec3) -> Option<TriangleHit> {
    WatertightRay::new(ray).intersect(p0, p1, p2, ray.t_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Returns t, barycentrics and |cos| of the angle between the ray and the normal, which
    /// sets how well-conditioned the f32 computation is.
    fn closed_form_hit(ray: &Ray, p: [Vec3; 3]) -> Option<(f64, [f64; 3], f64)> {
        // Independent: Cramer's rule in f64 on o + t d = p0 + b1 (p1-p0) + b2 (p2-p0).
        let f = |v: Vec3| [v.x as f64, v.y as f64, v.z as f64];
        let (o, d) = (f(ray.origin), f(ray.dir));
        let (p0, p1, p2) = (f(p[0]), f(p[1]), f(p[2]));
        let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let s = [o[0] - p0[0], o[1] - p0[1], o[2] - p0[2]];
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let pv = cross(d, e2);
        let det = dot(e1, pv);
        if det.abs() < 1e-300 {
            return None;
        }
        let b1 = dot(s, pv) / det;
        let q = cross(s, e1);
        let b2 = dot(d, q) / det;
        let t = dot(e2, q) / det;
        if b1 < 0.0 || b2 < 0.0 || b1 + b2 > 1.0 || t <= 0.0 || t >= ray.t_max as f64 {
            return None;
        }
        let n = cross(e1, e2);
        let cos = det.abs() / (dot(n, n).sqrt() * dot(d, d).sqrt());
        Some((t, [1.0 - b1 - b2, b1, b2], cos))
    }

    #[test]
    fn agrees_with_closed_form_on_random_rays() {
        // Deterministic LCG; every direction sign and dominant axis occurs.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let mut hits = 0;
        for _ in 0..20_000 {
            let p = [
                Vec3::new(rnd(), rnd(), rnd()),
                Vec3::new(rnd(), rnd(), rnd()),
                Vec3::new(rnd(), rnd(), rnd()),
            ];
            // Aim at a point of the plane near the triangle (barycentrics in [-0.3, 1.3]).
            let (u, v) = (rnd() * 0.8 + 0.5, rnd() * 0.8 + 0.5);
            let target = p[0] + u * (p[1] - p[0]) + v * (p[2] - p[0]);
            let origin = Vec3::new(rnd(), rnd(), rnd()) * 3.0;
            let ray = Ray {
                origin,
                dir: (target - origin) * (0.5 + 0.4 * rnd()),
                t_max: 2.0 + rnd(),
            };
            let ours = intersect_triangle(&ray, p[0], p[1], p[2]);
            let reference = closed_form_hit(&ray, p);
            match (ours, reference) {
                (Some(h), Some((t, b, cos))) => {
                    hits += 1;
                    // Rounding error grows as the ray grazes the plane.
                    let tol = 1e-5 / cos;
                    assert!((h.t as f64 - t).abs() <= tol * t.max(1.0), "{} vs {t}", h.t);
                    for i in 0..3 {
                        assert!((h.b[i] as f64 - b[i]).abs() < tol, "{:?} vs {b:?}", h.b);
                    }
                    let sum: f32 = h.b.iter().sum();
                    assert!((sum - 1.0).abs() < 1e-5);
                }
                (None, None) => {}
                (ours, reference) => {
                    // Disagreement is only acceptable within rounding of an edge or t limit.
                    let near_edge = |b: [f64; 3]| b.iter().any(|x| x.abs() < 1e-5);
                    match (ours, reference) {
                        (None, Some((t, b, _))) => assert!(
                            near_edge(b) || t < 1e-5 || (t - ray.t_max as f64).abs() < 1e-5,
                            "missed a clear hit t={t} b={b:?}"
                        ),
                        (Some(h), None) => assert!(
                            h.b.iter().any(|x| x.abs() < 1e-5),
                            "hit where reference misses: {h:?}"
                        ),
                        _ => unreachable!(),
                    }
                }
            }
        }
        assert!(hits > 1000, "too few hits to mean anything: {hits}");
    }

    #[test]
    fn shear_rows_are_bit_identical_to_the_paper_formula() {
        let mut state = 99u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        for _ in 0..10_000 {
            let ray = Ray::new(
                Vec3::new(rnd(), rnd(), rnd()),
                Vec3::new(rnd(), rnd(), rnd()),
            );
            let wr = WatertightRay::new(&ray);
            let v = Vec3::new(rnd(), rnd(), rnd()) * 100.0;
            let x = v[wr.kx] - wr.sx * v[wr.kz];
            let y = v[wr.ky] - wr.sy * v[wr.kz];
            let z = wr.sz * v[wr.kz];
            assert_eq!(apply(wr.shear_x, v), x);
            assert_eq!(apply(wr.shear_y, v), y);
            assert_eq!(apply(wr.shear_z, v), z);
        }
    }

    #[test]
    fn barycentrics_reconstruct_the_hit_point() {
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 3.0, 0.0),
        ];
        let ray = Ray::new(Vec3::new(0.5, 0.75, 5.0), Vec3::new(0.0, 0.0, -1.0));
        let h = intersect_triangle(&ray, p[0], p[1], p[2]).unwrap();
        assert!((h.t - 5.0).abs() < 1e-6);
        // p = 0.25 p1 + 0.25 p2 + 0.5 p0
        assert!((h.b[0] - 0.5).abs() < 1e-6);
        assert!((h.b[1] - 0.25).abs() < 1e-6);
        assert!((h.b[2] - 0.25).abs() < 1e-6);
        let q = h.b[0] * p[0] + h.b[1] * p[1] + h.b[2] * p[2];
        assert!((q - ray.at(h.t)).length() < 1e-6);
    }

    #[test]
    fn negative_zero_direction_components_hit() {
        let p = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        for dir in [
            Vec3::new(-0.0, -0.0, -1.0),
            Vec3::new(0.0, -0.0, -1.0),
            Vec3::new(-0.0, 0.0, -1.0),
        ] {
            let ray = Ray::new(Vec3::new(0.0, 0.0, 1.0), dir);
            let h = intersect_triangle(&ray, p[0], p[1], p[2]).expect("-0.0 ray missed");
            assert_eq!(h.t, 1.0);
        }
    }

    #[test]
    fn parallel_ray_and_zero_direction_miss() {
        let p = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        // In the plane, through the triangle: det == 0, a miss (no area seen).
        let in_plane = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X);
        assert!(intersect_triangle(&in_plane, p[0], p[1], p[2]).is_none());
        let above = Ray::new(Vec3::new(-5.0, 0.0, 0.1), Vec3::X);
        assert!(intersect_triangle(&above, p[0], p[1], p[2]).is_none());
        let zero = Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO);
        assert!(intersect_triangle(&zero, p[0], p[1], p[2]).is_none());
    }

    #[test]
    fn interval_is_open_at_both_ends() {
        let p = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let mut ray = Ray::new(Vec3::new(0.0, 0.0, 2.0), -Vec3::Z);
        ray.t_max = 2.0;
        assert!(intersect_triangle(&ray, p[0], p[1], p[2]).is_none());
        ray.t_max = 2.000_001;
        assert!(intersect_triangle(&ray, p[0], p[1], p[2]).is_some());
        // Origin on the triangle: t = 0 is excluded.
        let on = Ray::new(Vec3::ZERO, -Vec3::Z);
        assert!(intersect_triangle(&on, p[0], p[1], p[2]).is_none());
        // Behind the origin.
        let away = Ray::new(Vec3::new(0.0, 0.0, 2.0), Vec3::Z);
        assert!(intersect_triangle(&away, p[0], p[1], p[2]).is_none());
        // Very close (below obvhs's 1e-4 tmin floor) is still found.
        let close = Ray::new(Vec3::new(0.0, 0.0, 1e-6), -Vec3::Z);
        let h = intersect_triangle(&close, p[0], p[1], p[2]).unwrap();
        assert!((h.t - 1e-6).abs() < 1e-12);
    }
}
