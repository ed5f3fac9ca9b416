//! Infinitely distant environment light: a constant radiance or a lat-long
//! (equirectangular) image of linear RGB radiance, importance-sampled by luminance.
//!
//! # Convention
//!
//! In the light's own frame +Y is up. A direction d = (x, y, z) and the image
//! coordinates (u, v) ∈ [0,1)², u to the right and v downwards from the top row, relate by
//!
//! ```text
//! θ = π v                 (polar angle from +Y: the top row is straight up)
//! φ = 2π u                (azimuth)
//! d = (−sin θ sin φ, cos θ, sin θ cos φ)
//! u = atan2(−x, z) / 2π   (wrapped to [0, 1)),   v = acos(y) / π
//! ```
//!
//! so the image centre (u = ½) is −Z, u = ¾ is +X and u = 0 is +Z: a viewer inside the
//! sphere looking down −Z with +Y up sees the middle of the panorama the right way round
//! (+X on the right). `world_from_light` rotates light directions to world directions.
//!
//! Lookups are nearest-texel, so the radiance is exactly the piecewise-constant function
//! the sampling distribution is built from: p(u,v) ∝ luminance(texel) · sin θ_texel, and
//! p(ω) = p(u,v) / (2π² sin θ). Within a texel L/p(ω) then varies only by sin θ/sin θ_texel.

use std::path::{Path, PathBuf};

use glam::{Quat, Vec2, Vec3};

use super::distribution::Distribution2D;
use crate::render::sampler::ONE_MINUS_EPSILON;
use crate::render::sampling::{uniform_sphere, uniform_sphere_pdf};
use crate::{Error, Result};

use std::f32::consts::PI;

/// Rec. 709 / sRGB luminance of linear RGB.
pub fn luminance(rgb: Vec3) -> f32 {
    0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z
}

/// Unit direction (light frame) of image coordinates `uv`; see the module docs.
pub fn equirect_direction(uv: Vec2) -> Vec3 {
    let (sin_theta, cos_theta) = (PI * uv.y).sin_cos();
    let (sin_phi, cos_phi) = (2.0 * PI * uv.x).sin_cos();
    Vec3::new(-sin_theta * sin_phi, cos_theta, sin_theta * cos_phi)
}

/// Image coordinates in [0,1)² of the unit direction `d` (light frame); see the module docs.
pub fn equirect_uv(d: Vec3) -> Vec2 {
    let mut u = (-d.x).atan2(d.z) / (2.0 * PI);
    if u < 0.0 {
        u += 1.0;
    }
    let v = d.y.clamp(-1.0, 1.0).acos() / PI;
    Vec2::new(u.min(ONE_MINUS_EPSILON), v.min(ONE_MINUS_EPSILON))
}

/// A direction drawn towards an environment light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentSample {
    /// Unit world direction towards the environment.
    pub direction: Vec3,
    /// Radiance arriving from `direction`.
    pub radiance: Vec3,
    /// Density per unit solid angle; 0 means "no sample" (only at the exact poles),
    /// and the caller must skip it.
    pub pdf: f32,
}

/// A lat-long environment map of linear RGB radiance.
#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    width: usize,
    height: usize,
    /// Row-major, row 0 at the top (v = 0, +Y), already multiplied by the scale.
    texels: Vec<Vec3>,
    world_from_light: Quat,
    light_from_world: Quat,
    distribution: Distribution2D,
}

impl EnvironmentMap {
    /// Loads the first RGB(A) layer of an OpenEXR file. A missing or unreadable file is
    /// `Error::Io`, an undecodable one or one with non-finite texels `Error::Image`, both
    /// naming `path`. Negative radiance (filter ringing) is clamped to zero.
    pub fn from_exr(path: &Path, scale: Vec3, world_from_light: Quat) -> Result<Self> {
        let image = exr::prelude::read_first_rgba_layer_from_file(
            path,
            |resolution, _channels| {
                (
                    resolution.width(),
                    vec![Vec3::ZERO; resolution.width() * resolution.height()],
                )
            },
            |(width, texels): &mut (usize, Vec<Vec3>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                texels[pos.y() * *width + pos.x()] = Vec3::new(r, g, b);
            },
        )
        .map_err(|e| match e {
            exr::error::Error::Io(io) => Error::io(path, io),
            other => Error::Image {
                path: path.to_path_buf(),
                message: format!("cannot read environment map: {other}"),
            },
        })?;
        let size = image.layer_data.size;
        let (_, texels) = image.layer_data.channel_data.pixels;
        Self::build(
            path,
            size.width(),
            size.height(),
            texels,
            scale,
            world_from_light,
        )
    }

    /// An environment map from texels in memory (row-major, row 0 at the top). Errors
    /// as for [`Self::from_exr`], with the path `<memory>`.
    pub fn from_texels(
        width: usize,
        height: usize,
        texels: Vec<Vec3>,
        scale: Vec3,
        world_from_light: Quat,
    ) -> Result<Self> {
        Self::build(
            &PathBuf::from("<memory>"),
            width,
            height,
            texels,
            scale,
            world_from_light,
        )
    }

    fn build(
        path: &Path,
        width: usize,
        height: usize,
        mut texels: Vec<Vec3>,
        scale: Vec3,
        world_from_light: Quat,
    ) -> Result<Self> {
        let image_error = |message: String| Error::Image {
            path: path.to_path_buf(),
            message,
        };
        if width == 0 || height == 0 || texels.len() != width * height {
            return Err(image_error(format!(
                "environment map of {width}×{height} texels has {} values",
                texels.len()
            )));
        }
        if !scale.is_finite() || scale.min_element() < 0.0 {
            return Err(image_error(format!(
                "environment scale {scale} must be finite and non-negative"
            )));
        }
        for (i, t) in texels.iter_mut().enumerate() {
            if !t.is_finite() {
                return Err(image_error(format!(
                    "texel ({}, {}) is not finite: {t}",
                    i % width,
                    i / width
                )));
            }
            *t = t.max(Vec3::ZERO) * scale;
        }
        let weights: Vec<f32> = texels
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                let theta = PI * ((i / width) as f32 + 0.5) / height as f32;
                luminance(t) * theta.sin()
            })
            .collect();
        let distribution = Distribution2D::new(&weights, width, height);
        let world_from_light = world_from_light.normalize();
        Ok(EnvironmentMap {
            width,
            height,
            texels,
            world_from_light,
            light_from_world: world_from_light.inverse(),
            distribution,
        })
    }

    pub fn resolution(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    pub fn world_from_light(&self) -> Quat {
        self.world_from_light
    }

    fn texel(&self, uv: Vec2) -> Vec3 {
        let i = ((uv.x * self.width as f32) as usize).min(self.width - 1);
        let j = ((uv.y * self.height as f32) as usize).min(self.height - 1);
        self.texels[j * self.width + i]
    }

    /// Radiance arriving from world direction `direction` (unit length).
    pub fn radiance(&self, direction: Vec3) -> Vec3 {
        self.texel(equirect_uv(self.light_from_world * direction))
    }

    /// Importance-samples a direction by luminance × sin θ.
    pub fn sample_li(&self, u: Vec2) -> EnvironmentSample {
        let s = self.distribution.sample_continuous(u);
        let sin_theta = (PI * s.point.y).sin();
        let light_dir = equirect_direction(s.point);
        let direction = self.world_from_light * light_dir;
        if sin_theta <= 0.0 || s.pdf <= 0.0 {
            return EnvironmentSample {
                direction,
                radiance: Vec3::ZERO,
                pdf: 0.0,
            };
        }
        EnvironmentSample {
            direction,
            radiance: self.texel(s.point),
            pdf: s.pdf / (2.0 * PI * PI * sin_theta),
        }
    }

    /// Density per unit solid angle with which [`Self::sample_li`] picks `direction`.
    pub fn pdf(&self, direction: Vec3) -> f32 {
        let uv = equirect_uv(self.light_from_world * direction);
        let sin_theta = (PI * uv.y).sin();
        if sin_theta <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
    }

    /// (1/4π) ∫ L dω, exact for the nearest-texel lookup: each texel covers
    /// (2π/width)(cos θ₀ − cos θ₁) steradians.
    pub fn mean_radiance(&self) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for j in 0..self.height {
            let cos0 = (PI * j as f32 / self.height as f32).cos();
            let cos1 = (PI * (j + 1) as f32 / self.height as f32).cos();
            let solid_angle = 2.0 * PI / self.width as f32 * (cos0 - cos1);
            let row: Vec3 = self.texels[j * self.width..(j + 1) * self.width]
                .iter()
                .copied()
                .sum();
            sum += row * solid_angle;
        }
        sum / (4.0 * PI)
    }
}

/// An environment light: what a ray that leaves the scene sees.
#[derive(Clone, Debug)]
pub enum Environment {
    /// The same radiance from every direction; sampled uniformly over the sphere.
    Uniform { radiance: Vec3 },
    /// An importance-sampled lat-long image.
    Map(Box<EnvironmentMap>),
}

impl Environment {
    pub fn radiance(&self, direction: Vec3) -> Vec3 {
        match self {
            Environment::Uniform { radiance } => *radiance,
            Environment::Map(map) => map.radiance(direction),
        }
    }

    pub fn sample_li(&self, u: Vec2) -> EnvironmentSample {
        match self {
            Environment::Uniform { radiance } => EnvironmentSample {
                direction: uniform_sphere(u),
                radiance: *radiance,
                pdf: uniform_sphere_pdf(),
            },
            Environment::Map(map) => map.sample_li(u),
        }
    }

    pub fn pdf(&self, direction: Vec3) -> f32 {
        match self {
            Environment::Uniform { .. } => uniform_sphere_pdf(),
            Environment::Map(map) => map.pdf(direction),
        }
    }

    /// (1/4π) ∫ L dω, e.g. to weigh the environment against other lights.
    pub fn mean_radiance(&self) -> Vec3 {
        match self {
            Environment::Uniform { radiance } => *radiance,
            Environment::Map(map) => map.mean_radiance(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convention_axes() {
        let cases = [
            (Vec2::new(0.5, 0.5), -Vec3::Z),
            (Vec2::new(0.75, 0.5), Vec3::X),
            (Vec2::new(0.25, 0.5), -Vec3::X),
            (Vec2::new(0.0, 0.5), Vec3::Z),
            (Vec2::new(0.3, 0.0), Vec3::Y),
            (Vec2::new(0.3, 1.0), -Vec3::Y),
        ];
        for (uv, d) in cases {
            assert!(
                (equirect_direction(uv) - d).length() < 1e-6,
                "{uv} → {}",
                equirect_direction(uv)
            );
        }
        for k in 0..200 {
            let uv = Vec2::new((k as f32 * 0.618_034).fract(), (k as f32 + 0.5) / 200.0);
            let back = equirect_uv(equirect_direction(uv));
            assert!((back - uv).length() < 1e-4, "{uv} → {back}");
        }
    }

    #[test]
    fn bad_texels_are_errors_naming_the_texel() {
        let mut texels = vec![Vec3::ONE; 8];
        texels[5] = Vec3::new(1.0, f32::NAN, 0.0);
        let err = EnvironmentMap::from_texels(4, 2, texels, Vec3::ONE, Quat::IDENTITY).unwrap_err();
        assert!(matches!(err, Error::Image { .. }));
        assert!(err.to_string().contains("texel (1, 1)"), "{err}");
        let err = EnvironmentMap::from_texels(4, 2, vec![Vec3::ONE; 7], Vec3::ONE, Quat::IDENTITY)
            .unwrap_err();
        assert!(err.to_string().contains("4×2"), "{err}");
    }

    #[test]
    fn mean_radiance_of_constant_map_is_the_constant() {
        let c = Vec3::new(0.5, 1.0, 2.0);
        let map = EnvironmentMap::from_texels(7, 5, vec![c; 35], Vec3::splat(2.0), Quat::IDENTITY)
            .unwrap();
        assert!((map.mean_radiance() - 2.0 * c).length() < 1e-5);
    }
}
