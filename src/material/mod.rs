//! Materials: a BSDF plus emission. BSDFs work in the local shading frame (z = shading
//! normal); the interface (eval / sample / pdf with flags) is the one GGX conductors and
//! dielectrics will implement.

use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

use crate::render::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};

/// A sampled scattering direction.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Incident direction in the local frame (pointing away from the surface).
    pub wi: Vec3,
    /// BSDF value f(wo, wi).
    pub f: Vec3,
    /// Solid-angle pdf of `wi`.
    pub pdf: f32,
    /// A Dirac delta lobe (mirror, glass): no MIS with light sampling.
    pub is_delta: bool,
}

/// Reflection models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bsdf {
    /// Lambertian reflection, f = albedo / π.
    Diffuse { albedo: Vec3 },
}

impl Bsdf {
    /// f(wo, wi); both directions in the local frame, pointing away from the surface.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        match *self {
            Bsdf::Diffuse { albedo } => {
                if wo.z > 0.0 && wi.z > 0.0 {
                    albedo * FRAC_1_PI
                } else {
                    Vec3::ZERO
                }
            }
        }
    }

    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match *self {
            Bsdf::Diffuse { .. } => {
                if wo.z > 0.0 {
                    cosine_hemisphere_pdf(wi.z)
                } else {
                    0.0
                }
            }
        }
    }

    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        match *self {
            Bsdf::Diffuse { albedo } => {
                if wo.z <= 0.0 {
                    return None;
                }
                let wi = cosine_hemisphere(u);
                let pdf = cosine_hemisphere_pdf(wi.z);
                if pdf <= 0.0 {
                    return None;
                }
                Some(BsdfSample {
                    wi,
                    f: albedo * FRAC_1_PI,
                    pdf,
                    is_delta: false,
                })
            }
        }
    }

    /// Directional-hemispherical reflectance, for the albedo AOV and integrator.
    pub fn albedo(&self) -> Vec3 {
        match *self {
            Bsdf::Diffuse { albedo } => albedo,
        }
    }
}

/// A material: how a surface scatters and what it emits.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub bsdf: Bsdf,
    /// Emitted radiance (one-sided: from the front face, the side the winding's normal
    /// points to).
    pub emission: Vec3,
}

impl Material {
    pub fn diffuse(name: &str, albedo: Vec3) -> Material {
        Material {
            name: name.to_string(),
            bsdf: Bsdf::Diffuse { albedo },
            emission: Vec3::ZERO,
        }
    }

    pub fn is_emissive(&self) -> bool {
        self.emission.max_element() > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambert_reflects_albedo_over_pi_and_integrates_to_albedo() {
        let b = Bsdf::Diffuse {
            albedo: Vec3::splat(0.5),
        };
        let wo = Vec3::Z;
        // Monte Carlo estimate of ∫ f cos dω by cosine sampling: f cos / pdf = albedo exactly.
        for i in 0..64 {
            let u = Vec2::new(
                (i as f32 + 0.5) / 64.0,
                ((i * 37) % 64) as f32 / 64.0 + 0.001,
            );
            let s = b.sample(wo, u).unwrap();
            let est = s.f * s.wi.z / s.pdf;
            assert!((est - Vec3::splat(0.5)).abs().max_element() < 1e-5);
            assert!((b.pdf(wo, s.wi) - s.pdf).abs() < 1e-6);
        }
        assert_eq!(b.eval(wo, -Vec3::Z), Vec3::ZERO);
        assert!(b.sample(-Vec3::Z, Vec2::splat(0.5)).is_none());
    }
}
