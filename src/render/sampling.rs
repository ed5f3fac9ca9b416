//! Warping functions from [0, 1)^k to the domains integrators sample, each with its pdf,
//! plus the orthonormal [`Frame`] and the multiple-importance-sampling weights.
//!
//! Directions are in a local frame with the pole along +z unless stated otherwise;
//! densities are per unit solid angle (directions) or per unit area (points).

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

const INV_PI: f32 = 1.0 / PI;
const INV_2PI: f32 = 0.5 / PI;
const INV_4PI: f32 = 0.25 / PI;

/// Shirley–Chiu concentric map of the unit square to the unit disk.
pub fn concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, FRAC_PI_4 * (o.y / o.x))
    } else {
        (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y))
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// Cosine-weighted direction on the hemisphere around +z (Malley's method).
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = concentric_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Density of [`cosine_hemisphere`]: cos θ / π (zero below the horizon).
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) * INV_PI
}

/// Point on the unit circle at angle 2πu, with the sine/cosine pair of z's complement.
#[inline]
fn ring(z: f32, u: f32) -> Vec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (2.0 * PI * u).sin_cos();
    Vec3::new(r * c, r * s, z)
}

/// Uniform direction on the unit sphere (Archimedes: z uniform in [−1, 1]).
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    ring(1.0 - 2.0 * u.x, u.y)
}

/// Density of [`uniform_sphere`]: 1 / 4π.
pub fn uniform_sphere_pdf() -> f32 {
    INV_4PI
}

/// Uniform direction on the hemisphere z ≥ 0.
pub fn uniform_hemisphere(u: Vec2) -> Vec3 {
    ring(u.x, u.y)
}

/// Density of [`uniform_hemisphere`]: 1 / 2π.
pub fn uniform_hemisphere_pdf() -> f32 {
    INV_2PI
}

/// Uniform direction in the cone of half-angle θmax around +z; `cos_theta_max` in
/// [−1, 1] (−1 is the whole sphere). Used for spherical lights seen from outside.
pub fn uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let cos_theta = 1.0 - u.x * (1.0 - cos_theta_max);
    ring(cos_theta, u.y)
}

/// Density of [`uniform_cone`] inside the cone: 1 / (2π (1 − cos θmax)). Zero for a
/// degenerate cone, where only a delta distribution would do.
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    let solid_angle = 2.0 * PI * (1.0 - cos_theta_max);
    if solid_angle > 0.0 {
        1.0 / solid_angle
    } else {
        0.0
    }
}

/// Uniform barycentrics (b0, b1, b2) on a triangle, by Heitz's low-distortion
/// square-to-triangle map (E. Heitz, "A Low-Distortion Map Between Triangle and Square",
/// 2019), which keeps the stratification of `u` better than the √u map.
pub fn uniform_triangle(u: Vec2) -> [f32; 3] {
    let (b0, b1) = if u.x < u.y {
        let b0 = u.x / 2.0;
        (b0, u.y - b0)
    } else {
        let b1 = u.y / 2.0;
        (u.x - b1, b1)
    };
    [b0, b1, (1.0 - b0 - b1).max(0.0)]
}

/// Area of the triangle (p0, p1, p2).
pub fn triangle_area(p: [Vec3; 3]) -> f32 {
    0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
}

/// Density per unit area of [`uniform_triangle`] on a triangle: 1 / area.
pub fn uniform_triangle_pdf(area: f32) -> f32 {
    if area > 0.0 {
        1.0 / area
    } else {
        0.0
    }
}

/// Converts a density per unit area at a light point to one per unit solid angle at the
/// shading point: p_ω = p_A · d² / |cos θ_light|. Zero at grazing incidence.
pub fn pdf_area_to_solid_angle(pdf_area: f32, dist2: f32, cos_light: f32) -> f32 {
    let c = cos_light.abs();
    if c > 0.0 {
        pdf_area * dist2 / c
    } else {
        0.0
    }
}

/// Veach's power heuristic with β = 2: the MIS weight of `nf` samples from f against
/// `ng` samples from g.
pub fn power_heuristic(nf: f32, f_pdf: f32, ng: f32, g_pdf: f32) -> f32 {
    let f = nf * f_pdf;
    let g = ng * g_pdf;
    if f.is_infinite() {
        return 1.0;
    }
    let (f2, g2) = (f * f, g * g);
    if f2 + g2 > 0.0 {
        f2 / (f2 + g2)
    } else {
        0.0
    }
}

/// Solid angle subtended by the triangle with unit-vector corners a, b, c, by the
/// formula of A. van Oosterom and J. Strackee (IEEE Trans. Biomed. Eng. 30, 1983):
/// tan(Ω/2) = |a·(b×c)| / (1 + a·b + b·c + c·a), accurate also for small triangles.
pub fn spherical_triangle_area(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    let num = a.dot(b.cross(c)).abs();
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    (2.0 * num.atan2(den)).abs()
}

/// A direction drawn by [`sample_spherical_triangle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalTriangleSample {
    /// Unit direction from the reference point towards the triangle.
    pub direction: Vec3,
    /// Density per unit solid angle: 1 / Ω.
    pub pdf: f32,
    /// Barycentrics of the point where `direction` meets the triangle.
    pub barycentrics: [f32; 3],
}

/// Below this solid angle (sr) the spherical construction loses precision and
/// [`sample_spherical_triangle`] declines; callers then sample by area.
pub const MIN_SPHERICAL_TRIANGLE_AREA: f32 = 1e-4;

/// Uniform direction by solid angle towards the triangle `tri` as seen from `p`, by
/// J. Arvo, "Stratified Sampling of Spherical Triangles" (SIGGRAPH 1995): `u.x` picks
/// the sub-triangle of area u.x·Ω, `u.y` a point along its far arc. Returns `None` when
/// the triangle subtends less than [`MIN_SPHERICAL_TRIANGLE_AREA`] or `p` lies in its
/// plane.
pub fn sample_spherical_triangle(
    tri: [Vec3; 3],
    p: Vec3,
    u: Vec2,
) -> Option<SphericalTriangleSample> {
    let a = (tri[0] - p).try_normalize()?;
    let b = (tri[1] - p).try_normalize()?;
    let c = (tri[2] - p).try_normalize()?;
    let solid_angle = spherical_triangle_area(a, b, c);
    if solid_angle.is_nan() || solid_angle < MIN_SPHERICAL_TRIANGLE_AREA {
        return None;
    }
    // Interior angles from the normals of the great circles through each side.
    let n_ab = a.cross(b).try_normalize()?;
    let n_bc = b.cross(c).try_normalize()?;
    let n_ca = c.cross(a).try_normalize()?;
    let angle = |x: Vec3, y: Vec3| (-x.dot(y)).clamp(-1.0, 1.0).acos();
    let alpha = angle(n_ab, n_ca);
    let beta = angle(n_bc, n_ab);
    let gamma = angle(n_ca, n_bc);
    let area = alpha + beta + gamma - PI;

    // Sub-triangle A B C' of area u.x · area (Arvo, eqs. 4–7).
    let area_hat = u.x * area;
    let (s, t) = (area_hat - alpha).sin_cos();
    let (sin_alpha, cos_alpha) = alpha.sin_cos();
    let cos_c = a.dot(b);
    let uu = t - cos_alpha;
    let vv = s + sin_alpha * cos_c;
    let den = (vv * s + uu * t) * sin_alpha;
    let q = if den != 0.0 {
        (((vv * t - uu * s) * cos_alpha - vv) / den).clamp(-1.0, 1.0)
    } else {
        1.0
    };
    let c_hat = q * a + (1.0 - q * q).max(0.0).sqrt() * gram_schmidt(c, a);
    // Point on arc B C' at cos θ = 1 − u.y (1 − C'·B) from B.
    let z = 1.0 - u.y * (1.0 - c_hat.dot(b));
    let direction = (z * b + (1.0 - z * z).max(0.0).sqrt() * gram_schmidt(c_hat, b)).normalize();

    let barycentrics = ray_triangle_barycentrics(tri, p, direction)?;
    Some(SphericalTriangleSample {
        direction,
        pdf: 1.0 / solid_angle,
        barycentrics,
    })
}

/// Density of [`sample_spherical_triangle`] towards a direction that hits the triangle.
pub fn spherical_triangle_pdf(tri: [Vec3; 3], p: Vec3) -> f32 {
    match (
        (tri[0] - p).try_normalize(),
        (tri[1] - p).try_normalize(),
        (tri[2] - p).try_normalize(),
    ) {
        (Some(a), Some(b), Some(c)) => {
            let area = spherical_triangle_area(a, b, c);
            if area >= MIN_SPHERICAL_TRIANGLE_AREA {
                1.0 / area
            } else {
                0.0
            }
        }
        _ => 0.0,
    }
}

/// Unit component of `v` orthogonal to the unit vector `w`.
fn gram_schmidt(v: Vec3, w: Vec3) -> Vec3 {
    (v - v.dot(w) * w).normalize_or_zero()
}

/// Barycentrics where the ray p + t·d meets the plane of `tri` (Möller–Trumbore),
/// clamped onto the triangle against rounding.
fn ray_triangle_barycentrics(tri: [Vec3; 3], p: Vec3, d: Vec3) -> Option<[f32; 3]> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let pvec = d.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 {
        return None;
    }
    let s = p - tri[0];
    let b1 = s.dot(pvec) / det;
    let b2 = d.dot(s.cross(e1)) / det;
    let (b1, b2) = (b1.max(0.0), b2.max(0.0));
    let sum = b1 + b2;
    let (b1, b2) = if sum > 1.0 {
        (b1 / sum, b2 / sum)
    } else {
        (b1, b2)
    };
    Some([1.0 - b1 - b2, b1, b2])
}

/// Orthonormal basis (x, y, z) with a given z, for moving directions between world
/// space and the local shading frame where the normal is +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub x: Vec3,
    pub y: Vec3,
    pub z: Vec3,
}

impl Frame {
    /// Right-handed frame around the unit vector `n`, branch-free and continuous except
    /// across n.z = 0 (T. Duff et al., "Building an Orthonormal Basis, Revisited",
    /// JCGT 6(1), 2017, listing 3).
    pub fn from_z(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        Frame {
            x: Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            y: Vec3::new(b, sign + n.y * n.y * a, -n.y),
            z: n,
        }
    }

    /// Frame with normal `z` and tangent `x` projected to be orthogonal to it (e.g. the
    /// surface's ∂p/∂u for anisotropic BSDFs); falls back to [`Self::from_z`] when `x`
    /// is parallel to `z`. Both are unit vectors on return.
    pub fn from_xz(x: Vec3, z: Vec3) -> Self {
        match (x - x.dot(z) * z).try_normalize() {
            Some(x) => Frame {
                x,
                y: z.cross(x),
                z,
            },
            None => Frame::from_z(z),
        }
    }

    /// Components of world vector `v` in this frame.
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.x), v.dot(self.y), v.dot(self.z))
    }

    /// World vector with components `v` in this frame.
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.x * v.x + self.y * v.y + self.z * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize) -> impl Iterator<Item = Vec2> {
        (0..n * n).map(move |i| {
            Vec2::new(
                ((i % n) as f32 + 0.5) / n as f32,
                ((i / n) as f32 + 0.5) / n as f32,
            )
        })
    }

    #[test]
    fn warps_land_in_their_domains() {
        let cos_max = 0.6;
        for u in grid(64) {
            let s = uniform_sphere(u);
            assert!((s.length() - 1.0).abs() < 1e-5);
            let h = uniform_hemisphere(u);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let c = cosine_hemisphere(u);
            assert!((c.length() - 1.0).abs() < 1e-5 && c.z >= 0.0);
            let k = uniform_cone(u, cos_max);
            assert!((k.length() - 1.0).abs() < 1e-5 && k.z >= cos_max - 1e-6);
            let b = uniform_triangle(u);
            assert!(b.iter().all(|&x| (0.0..=1.0).contains(&x)));
            assert!((b.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn frame_is_orthonormal_and_round_trips() {
        let normals = [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
            Vec3::new(1e-4, 2e-4, -1.0).normalize(),
            Vec3::new(-0.7, 0.7, 1e-7).normalize(),
        ];
        for n in normals {
            let f = Frame::from_z(n);
            for (a, b) in [(f.x, f.y), (f.y, f.z), (f.z, f.x)] {
                assert!(a.dot(b).abs() < 1e-5, "{n}");
            }
            for v in [f.x, f.y, f.z] {
                assert!((v.length() - 1.0).abs() < 1e-5, "{n}");
            }
            assert!(
                (f.x.cross(f.y) - f.z).length() < 1e-5,
                "right-handed at {n}"
            );
            let v = Vec3::new(0.2, -1.3, 0.7);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-5);
            assert!((f.to_local(n) - Vec3::Z).length() < 1e-5);
        }
    }

    #[test]
    fn frame_from_tangent_keeps_its_direction() {
        let z = Vec3::new(0.0, 0.6, 0.8);
        let f = Frame::from_xz(Vec3::new(1.0, 0.3, 0.0), z);
        assert!(f.x.dot(z).abs() < 1e-6 && (f.x.length() - 1.0).abs() < 1e-6);
        assert!(f.x.dot(Vec3::new(1.0, 0.3, 0.0)) > 0.9);
        assert!((f.x.cross(f.y) - f.z).length() < 1e-6);
        assert_eq!(Frame::from_xz(2.0 * z, z), Frame::from_z(z));
    }

    #[test]
    fn power_heuristic_limits() {
        assert_eq!(power_heuristic(1.0, 1.0, 1.0, 1.0), 0.5);
        assert!((power_heuristic(1.0, 3.0, 1.0, 1.0) - 0.9).abs() < 1e-6);
        assert_eq!(power_heuristic(1.0, 0.0, 1.0, 0.0), 0.0);
        assert_eq!(power_heuristic(1.0, f32::INFINITY, 1.0, 2.0), 1.0);
        let w = power_heuristic(1.0, 0.7, 2.0, 0.4) + power_heuristic(2.0, 0.4, 1.0, 0.7);
        assert!((w - 1.0).abs() < 1e-6);
    }

    #[test]
    fn area_to_solid_angle_conversion() {
        assert_eq!(pdf_area_to_solid_angle(2.0, 9.0, 0.5), 36.0);
        assert_eq!(pdf_area_to_solid_angle(2.0, 9.0, -0.5), 36.0);
        assert_eq!(pdf_area_to_solid_angle(2.0, 9.0, 0.0), 0.0);
    }

    /// The octant triangle (X, Y, Z) covers 1/8 of the sphere: Ω = π/2; a tiny
    /// triangle's solid angle is its projected area / d².
    #[test]
    fn spherical_triangle_area_closed_forms() {
        let octant = spherical_triangle_area(Vec3::X, Vec3::Y, Vec3::Z);
        assert!((octant - FRAC_PI_2).abs() < 1e-6);
        let p = Vec3::new(0.0, 0.0, 10.0);
        let tri = [
            Vec3::ZERO,
            Vec3::new(0.01, 0.0, 0.0),
            Vec3::new(0.0, 0.01, 0.0),
        ];
        let [a, b, c] = tri.map(|v| (v - p).normalize());
        let expected = 0.5e-4 / 100.0;
        assert!((spherical_triangle_area(a, b, c) / expected - 1.0).abs() < 1e-3);
    }

    #[test]
    fn spherical_triangle_samples_hit_the_triangle() {
        let tri = [
            Vec3::new(-1.0, -0.5, 0.0),
            Vec3::new(1.5, -0.2, 0.3),
            Vec3::new(0.1, 1.2, -0.2),
        ];
        let p = Vec3::new(0.2, 0.1, 0.9);
        for u in grid(32) {
            let s = sample_spherical_triangle(tri, p, u).expect("large triangle");
            let x = tri[0] * s.barycentrics[0]
                + tri[1] * s.barycentrics[1]
                + tri[2] * s.barycentrics[2];
            let back = (x - p).normalize();
            assert!(
                back.dot(s.direction) > 1.0 - 1e-5,
                "{u}: {back} vs {}",
                s.direction
            );
            assert_eq!(s.pdf, spherical_triangle_pdf(tri, p));
        }
        // From a point on the line through an edge the triangle has no solid angle.
        assert!(sample_spherical_triangle(tri, 2.0 * tri[1] - tri[0], Vec2::splat(0.5)).is_none());
    }
}
