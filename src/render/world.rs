//! Everything the integrators read: camera, triangle meshes, BVH, materials, lights.

use std::time::{Duration, Instant};

use glam::Vec3;

use crate::accel::Bvh;
use crate::geometry::{Camera, TriMesh};
use crate::light::{Light, LightSet};
use crate::material::Material;

pub struct World {
    pub camera: Camera,
    pub meshes: Vec<TriMesh>,
    pub materials: Vec<Material>,
    pub lights: LightSet,
    pub bvh: Bvh,
    pub bvh_build_time: Duration,
}

impl World {
    /// Build the BVH and the light set. `lights` are the explicit lights; every triangle
    /// of a mesh with an emissive material becomes an area light.
    pub fn new(
        camera: Camera,
        meshes: Vec<TriMesh>,
        materials: Vec<Material>,
        mut lights: Vec<Light>,
    ) -> World {
        let start = Instant::now();
        let bvh = Bvh::build(&meshes);
        let bvh_build_time = start.elapsed();

        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for m in &meshes {
            for &p in &m.positions {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        let scene_radius = if lo.x <= hi.x {
            0.5 * (hi - lo).length()
        } else {
            1.0
        };

        let mut emissive_offset = Vec::with_capacity(meshes.len());
        for (mi, mesh) in meshes.iter().enumerate() {
            let material = &materials[mesh.material as usize];
            if !material.is_emissive() {
                emissive_offset.push(None);
                continue;
            }
            emissive_offset.push(Some(lights.len() as u32));
            for t in 0..mesh.triangles.len() {
                let corners = mesh.corners(t);
                let cross = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
                let area = 0.5 * cross.length();
                lights.push(Light::Triangle {
                    mesh: mi as u32,
                    triangle: t as u32,
                    corners,
                    normal: cross.normalize_or(Vec3::Z),
                    // A degenerate triangle emits nothing and is never chosen.
                    radiance: if area > 0.0 {
                        material.emission
                    } else {
                        Vec3::ZERO
                    },
                    area: area.max(f32::MIN_POSITIVE),
                });
            }
        }
        let lights = LightSet::new(lights, emissive_offset, scene_radius.max(1e-3));
        World {
            camera,
            meshes,
            materials,
            lights,
            bvh,
            bvh_build_time,
        }
    }

    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(TriMesh::triangle_count).sum()
    }
}
