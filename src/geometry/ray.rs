//! Rays.

use glam::Vec3;

/// A ray `origin + t * dir` for `t` in `[0, t_max)`. Self-intersection is avoided by
/// offsetting the origin (see `offset_ray_origin`), never by a `t_min` epsilon.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
    pub t_max: f32,
}

impl Ray {
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Ray {
            origin,
            dir,
            t_max: f32::INFINITY,
        }
    }

    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }
}
