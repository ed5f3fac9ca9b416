//! Lights: directional, point, environment (uniform or lat-long map) and emissive
//! triangles (area lights), with the light-selection distribution integrators sample.

pub mod distribution;
pub mod envmap;

use glam::{Vec2, Vec3};
use std::f32::consts::PI;

use crate::geometry::offset::ErrorBoundedPoint;
use crate::render::sampling::uniform_triangle;
use distribution::Distribution1D;
pub use envmap::Environment;

/// One light.
#[derive(Clone, Debug)]
pub enum Light {
    /// Parallel light travelling along `-to_light`, irradiance `irradiance` on a surface
    /// facing it.
    Directional {
        to_light: Vec3,
        irradiance: Vec3,
    },
    /// Isotropic point light of intensity `intensity` (W/sr).
    Point {
        position: Vec3,
        intensity: Vec3,
    },
    Environment(Environment),
    /// One emissive triangle of scene mesh `mesh`, emitting `radiance` from its front
    /// face (the side `normal` points to).
    Triangle {
        mesh: u32,
        triangle: u32,
        corners: [Vec3; 3],
        normal: Vec3,
        area: f32,
        radiance: Vec3,
    },
}

/// A light sample as seen from a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point toward the light.
    pub wi: Vec3,
    /// Radiance (or, for delta lights, the irradiance-like term) arriving along `wi`.
    pub radiance: Vec3,
    /// Solid-angle pdf of `wi`; 1 for delta lights.
    pub pdf: f32,
    pub is_delta: bool,
    /// Where the shadow ray ends.
    pub target: ShadowTarget,
}

/// The far end of a shadow ray.
#[derive(Clone, Copy, Debug)]
pub enum ShadowTarget {
    /// Infinitely far along `wi`.
    Infinite,
    /// A point in space (point light).
    Point(Vec3),
    /// A point on a surface, with its error bound and geometric normal (area light).
    Surface(ErrorBoundedPoint, Vec3),
}

fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

impl Light {
    pub fn is_delta(&self) -> bool {
        matches!(self, Light::Directional { .. } | Light::Point { .. })
    }

    pub fn is_infinite(&self) -> bool {
        matches!(self, Light::Directional { .. } | Light::Environment(_))
    }

    /// Approximate emitted power (luminance), used only to choose lights in proportion.
    /// `scene_radius` bounds the scene (infinite lights' power depends on it).
    pub fn power(&self, scene_radius: f32) -> f32 {
        let r2 = scene_radius * scene_radius;
        match self {
            Light::Directional { irradiance, .. } => luminance(*irradiance) * PI * r2,
            Light::Point { intensity, .. } => 4.0 * PI * luminance(*intensity),
            Light::Environment(env) => 4.0 * PI * PI * r2 * luminance(env.mean_radiance()),
            Light::Triangle { area, radiance, .. } => PI * area * luminance(*radiance),
        }
    }

    /// Sample incident light at `p`.
    pub fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        match self {
            Light::Directional {
                to_light,
                irradiance,
            } => Some(LightSample {
                wi: *to_light,
                radiance: *irradiance,
                pdf: 1.0,
                is_delta: true,
                target: ShadowTarget::Infinite,
            }),
            Light::Point {
                position,
                intensity,
            } => {
                let d = *position - p;
                let dist2 = d.length_squared();
                if dist2 == 0.0 {
                    return None;
                }
                Some(LightSample {
                    wi: d / dist2.sqrt(),
                    radiance: *intensity / dist2,
                    pdf: 1.0,
                    is_delta: true,
                    target: ShadowTarget::Point(*position),
                })
            }
            Light::Environment(env) => {
                let es = env.sample_li(u);
                if es.pdf <= 0.0 {
                    return None;
                }
                Some(LightSample {
                    wi: es.direction,
                    radiance: es.radiance,
                    pdf: es.pdf,
                    is_delta: false,
                    target: ShadowTarget::Infinite,
                })
            }
            Light::Triangle {
                corners,
                normal,
                area,
                radiance,
                ..
            } => {
                let b = uniform_triangle(u);
                let q = crate::geometry::offset::triangle_hit_point(*corners, b);
                let d = q.p - p;
                let dist2 = d.length_squared();
                if dist2 == 0.0 {
                    return None;
                }
                let wi = d / dist2.sqrt();
                let cos_light = -wi.dot(*normal);
                if cos_light <= 0.0 {
                    return None;
                }
                Some(LightSample {
                    wi,
                    radiance: *radiance,
                    pdf: dist2 / (cos_light * area),
                    is_delta: false,
                    target: ShadowTarget::Surface(q, *normal),
                })
            }
        }
    }

    /// Solid-angle pdf with which `sample_li` at `p` would return direction `wi`; for a
    /// triangle light, `hit` is the point where the ray along `wi` meets it.
    pub fn pdf_li(&self, p: Vec3, wi: Vec3, hit: Option<Vec3>) -> f32 {
        match self {
            Light::Directional { .. } | Light::Point { .. } => 0.0,
            Light::Environment(env) => env.pdf(wi),
            Light::Triangle { normal, area, .. } => {
                let Some(q) = hit else { return 0.0 };
                let cos_light = -wi.dot(*normal);
                if cos_light <= 0.0 {
                    return 0.0;
                }
                (q - p).length_squared() / (cos_light * area)
            }
        }
    }
}

/// All lights of a scene and the distribution that picks one per shading point (in
/// proportion to power).
#[derive(Clone, Debug)]
pub struct LightSet {
    pub lights: Vec<Light>,
    selection: Option<Distribution1D>,
    /// Index of the environment light, if any.
    pub environment: Option<usize>,
    /// For scene mesh m, the light index of its triangle 0 when it is emissive.
    emissive_offset: Vec<Option<u32>>,
}

impl LightSet {
    /// `emissive_offset[m]`: the index in `lights` of mesh m's first triangle light, for
    /// meshes whose triangles are all lights (consecutive, in triangle order).
    pub fn new(lights: Vec<Light>, emissive_offset: Vec<Option<u32>>, scene_radius: f32) -> Self {
        let powers: Vec<f32> = lights.iter().map(|l| l.power(scene_radius)).collect();
        let selection = if lights.is_empty() || powers.iter().all(|&p| p <= 0.0) {
            None
        } else {
            Some(Distribution1D::new(&powers))
        };
        let environment = lights
            .iter()
            .position(|l| matches!(l, Light::Environment(_)));
        LightSet {
            lights,
            selection,
            environment,
            emissive_offset,
        }
    }

    /// Pick a light: (index, probability).
    pub fn choose(&self, u: f32) -> Option<(usize, f32)> {
        let dist = self.selection.as_ref()?;
        let s = dist.sample_discrete(u);
        (s.pmf > 0.0).then_some((s.index, s.pmf))
    }

    /// Probability that `choose` picks light `i`.
    pub fn pmf(&self, i: usize) -> f32 {
        self.selection.as_ref().map_or(0.0, |d| d.pmf(i))
    }

    /// The light index of an emissive triangle, if it is one.
    pub fn triangle_light(&self, mesh: u32, triangle: u32) -> Option<usize> {
        self.emissive_offset
            .get(mesh as usize)
            .copied()
            .flatten()
            .map(|o| (o + triangle) as usize)
    }
}
