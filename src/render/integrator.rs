//! Integrators: the estimate of radiance along one camera ray.
//!
//! `path` is unidirectional path tracing with next-event estimation and multiple
//! importance sampling (power heuristic, Veach 1997) for every light type, and Russian
//! roulette; `direct` is the same estimator stopped after one scattering event.

use glam::Vec3;

use super::interaction::SurfaceInteraction;
use super::sampler::PixelSampler;
use super::sampling::{power_heuristic, Frame};
use super::world::World;
use crate::geometry::offset::spawn_ray_to_surface;
use crate::geometry::Ray;
use crate::light::{LightSample, ShadowTarget};
use crate::scene::format::{EyelightNormal, IntegratorKind};

/// Integrator settings resolved from the scene.
#[derive(Clone, Copy, Debug)]
pub struct IntegratorSettings {
    pub kind: IntegratorKind,
    pub max_depth: u32,
    pub rr_depth: u32,
    pub eyelight_normal: EyelightNormal,
}

/// What the first visible surface looked like (for AOVs).
#[derive(Clone, Copy, Debug, Default)]
pub struct FirstHit {
    pub albedo: Vec3,
    pub normal: Vec3,
    /// Distance along the camera ray; infinite where nothing was hit.
    pub depth: f32,
}

/// Radiance along `ray`, plus the first-hit record and the number of rays traced.
pub fn radiance(
    world: &World,
    settings: &IntegratorSettings,
    ray: Ray,
    sampler: &mut PixelSampler,
    first: &mut FirstHit,
    rays: &mut u64,
) -> Vec3 {
    match settings.kind {
        IntegratorKind::Path => path(
            world,
            settings.max_depth,
            settings.rr_depth,
            ray,
            sampler,
            first,
            rays,
        ),
        IntegratorKind::Direct => path(world, 1, u32::MAX, ray, sampler, first, rays),
        IntegratorKind::Eyelight | IntegratorKind::Normals | IntegratorKind::Albedo => {
            *rays += 1;
            first.depth = f32::INFINITY;
            let Some(hit) = world.bvh.intersect(&ray) else {
                return Vec3::ZERO;
            };
            let si = SurfaceInteraction::new(&world.meshes, &hit, &ray);
            record_first_hit(world, &si, hit.t, first);
            match settings.kind {
                IntegratorKind::Eyelight => {
                    let n = match settings.eyelight_normal {
                        EyelightNormal::Shading => si.ns,
                        EyelightNormal::Geometric => si.ng,
                    };
                    Vec3::splat(ray.dir.normalize().dot(n).abs())
                }
                IntegratorKind::Normals => si.ns * 0.5 + Vec3::splat(0.5),
                _ => first.albedo,
            }
        }
    }
}

fn record_first_hit(world: &World, si: &SurfaceInteraction, t: f32, first: &mut FirstHit) {
    first.albedo = world.materials[si.material as usize].bsdf.albedo();
    first.normal = si.ns;
    first.depth = t;
}

fn path(
    world: &World,
    max_depth: u32,
    rr_depth: u32,
    mut ray: Ray,
    sampler: &mut PixelSampler,
    first: &mut FirstHit,
    rays: &mut u64,
) -> Vec3 {
    let mut radiance = Vec3::ZERO;
    let mut throughput = Vec3::ONE;
    // Solid-angle pdf of the BSDF sample that produced `ray` (None: camera ray or delta).
    let mut prev_bsdf_pdf: Option<f32> = None;
    let mut prev_point = ray.origin;
    first.depth = f32::INFINITY;
    let lights = &world.lights;

    for depth in 0.. {
        *rays += 1;
        let hit = world.bvh.intersect(&ray);
        let Some(hit) = hit else {
            if let Some(env_index) = lights.environment {
                let crate::light::Light::Environment(env) = &lights.lights[env_index] else {
                    unreachable!("environment index points at an environment light")
                };
                let le = env.radiance(ray.dir);
                let weight = match prev_bsdf_pdf {
                    None => 1.0,
                    Some(pdf) => {
                        let light_pdf = lights.pmf(env_index)
                            * lights.lights[env_index].pdf_li(prev_point, ray.dir, None);
                        power_heuristic(1.0, pdf, 1.0, light_pdf)
                    }
                };
                radiance += throughput * le * weight;
            }
            break;
        };
        let si = SurfaceInteraction::new(&world.meshes, &hit, &ray);
        if depth == 0 {
            record_first_hit(world, &si, hit.t, first);
        }
        let material = &world.materials[si.material as usize];

        // Emission seen by this ray (one-sided: front faces only).
        if material.is_emissive() && si.front_face {
            let weight = match (prev_bsdf_pdf, lights.triangle_light(hit.mesh, hit.triangle)) {
                (Some(pdf), Some(li)) => {
                    let p = si.point.p;
                    let light_pdf =
                        lights.pmf(li) * lights.lights[li].pdf_li(prev_point, ray.dir, Some(p));
                    power_heuristic(1.0, pdf, 1.0, light_pdf)
                }
                _ => 1.0,
            };
            radiance += throughput * material.emission * weight;
        }
        if depth >= max_depth {
            break;
        }

        let frame = Frame::from_z(si.ns);
        let wo_world = -ray.dir.normalize();
        let wo = frame.to_local(wo_world);
        let bsdf = &material.bsdf;

        // Next-event estimation.
        let u_light = sampler.get_1d();
        let u_light_2d = sampler.get_2d();
        if let Some((li, pmf)) = lights.choose(u_light) {
            let light = &lights.lights[li];
            if let Some(ls) = light.sample_li(si.shading_origin, u_light_2d) {
                let contribution = direct_light(world, &si, &frame, wo, bsdf, &ls, rays);
                if contribution != Vec3::ZERO {
                    let weight = if ls.is_delta {
                        1.0
                    } else {
                        let bsdf_pdf = bsdf.pdf(wo, frame.to_local(ls.wi));
                        power_heuristic(1.0, ls.pdf * pmf, 1.0, bsdf_pdf)
                    };
                    radiance += throughput * contribution * weight / (ls.pdf * pmf);
                }
            }
        }

        // BSDF sampling for the next bounce.
        let u_bsdf = sampler.get_2d();
        let Some(bs) = bsdf.sample(wo, u_bsdf) else {
            break;
        };
        let wi_world = frame.to_world(bs.wi);
        // Reflection must leave on the viewer's side of the true surface (no light leaks
        // through it when the shading normal disagrees with the geometry).
        if wi_world.dot(si.ng) <= 0.0 {
            break;
        }
        throughput *= bs.f * bs.wi.z.abs() / bs.pdf;
        prev_bsdf_pdf = if bs.is_delta { None } else { Some(bs.pdf) };
        prev_point = si.shading_origin;
        ray = si.spawn_ray(wi_world);

        if depth + 1 >= rr_depth {
            let q = throughput.max_element().min(0.95);
            let u_rr = sampler.get_1d();
            if u_rr >= q {
                break;
            }
            throughput /= q;
        }
        if throughput == Vec3::ZERO {
            break;
        }
    }
    radiance
}

/// f · Li · |cos| for one light sample, zero when occluded (not divided by the pdf).
fn direct_light(
    world: &World,
    si: &SurfaceInteraction,
    frame: &Frame,
    wo: Vec3,
    bsdf: &crate::material::Bsdf,
    ls: &LightSample,
    rays: &mut u64,
) -> Vec3 {
    if ls.wi.dot(si.ng) <= 0.0 {
        return Vec3::ZERO;
    }
    let wi = frame.to_local(ls.wi);
    let f = bsdf.eval(wo, wi) * wi.z.abs();
    if f == Vec3::ZERO || ls.radiance == Vec3::ZERO {
        return Vec3::ZERO;
    }
    let shadow = match ls.target {
        ShadowTarget::Infinite => si.spawn_ray(ls.wi),
        ShadowTarget::Point(p) => {
            let origin = si.spawn_origin(ls.wi);
            Ray {
                origin,
                dir: p - origin,
                t_max: 1.0 - crate::geometry::offset::SHADOW_EPSILON,
            }
        }
        ShadowTarget::Surface(q, nq) => spawn_ray_to_surface(si.origin_point(ls.wi), si.ng, q, nq),
    };
    *rays += 1;
    if world.bvh.occluded(&shadow) {
        return Vec3::ZERO;
    }
    f * ls.radiance
}
