//! The perspective (optionally thin-lens) camera. Shared by the renderer, which
//! generates rays, and the tessellator, which projects edges to measure them in pixels.

use glam::{Vec2, Vec3};

use super::Ray;

/// A right-handed perspective camera. Raster space: x to the right, y down, pixel
/// (0, 0) is the top-left pixel and covers [0,1)²; the image is `width` × `height`.
#[derive(Clone, Debug)]
pub struct Camera {
    pub position: Vec3,
    /// Unit camera-frame axes in world space: right, up, and forward (view direction).
    pub right: Vec3,
    pub up: Vec3,
    pub forward: Vec3,
    /// Vertical field of view in degrees.
    pub vfov_degrees: f32,
    pub width: u32,
    pub height: u32,
    /// Lens radius (half the aperture diameter); 0 for a pinhole.
    pub lens_radius: f32,
    pub focus_distance: f32,
    /// tan(vfov / 2), cached.
    tan_half_vfov: f32,
}

impl Camera {
    pub fn look_at(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        vfov_degrees: f32,
        width: u32,
        height: u32,
    ) -> Camera {
        let forward = (look_at - position).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        Camera {
            position,
            right,
            up,
            forward,
            vfov_degrees,
            width,
            height,
            lens_radius: 0.0,
            focus_distance: (look_at - position).length(),
            tan_half_vfov: (vfov_degrees.to_radians() * 0.5).tan(),
        }
    }

    pub fn with_thin_lens(mut self, aperture_radius: f32, focus_distance: f32) -> Camera {
        self.lens_radius = aperture_radius;
        self.focus_distance = focus_distance;
        self
    }

    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// Direction (not normalized) through raster point `raster` (in pixels).
    fn raster_direction(&self, raster: Vec2) -> Vec3 {
        let ndc_x = 2.0 * raster.x / self.width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * raster.y / self.height as f32;
        let sx = ndc_x * self.tan_half_vfov * self.aspect();
        let sy = ndc_y * self.tan_half_vfov;
        self.forward + sx * self.right + sy * self.up
    }

    /// The primary ray through raster point `raster`; `lens` in [0,1)² picks the point on
    /// the lens (ignored for a pinhole).
    pub fn generate_ray(&self, raster: Vec2, lens: Vec2) -> Ray {
        let d = self.raster_direction(raster);
        if self.lens_radius <= 0.0 {
            return Ray::new(self.position, d.normalize());
        }
        // Point on the plane of focus (distance measured along the view axis).
        let focus = self.position + d * self.focus_distance;
        let disk = crate::render::sampling::concentric_disk(lens) * self.lens_radius;
        let origin = self.position + disk.x * self.right + disk.y * self.up;
        Ray::new(origin, (focus - origin).normalize())
    }

    /// Depth of `p` along the view axis (negative behind the camera).
    pub fn depth(&self, p: Vec3) -> f32 {
        (p - self.position).dot(self.forward)
    }

    /// Raster position of `p`, or `None` when `p` is not in front of the camera.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        let v = p - self.position;
        let z = v.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let sx = v.dot(self.right) / (z * self.tan_half_vfov * self.aspect());
        let sy = v.dot(self.up) / (z * self.tan_half_vfov);
        Some(Vec2::new(
            (sx + 1.0) * 0.5 * self.width as f32,
            (1.0 - sy) * 0.5 * self.height as f32,
        ))
    }

    /// Pixels covered by a world-space length 1 seen face-on at depth `depth`: the scale
    /// the dicing rate uses.
    pub fn pixels_per_unit(&self, depth: f32) -> f32 {
        0.5 * self.height as f32 / (self.tan_half_vfov * depth.max(1e-6))
    }

    /// Is `p` inside the view frustum, widened by `margin` (fraction of the image)?
    pub fn in_frustum(&self, p: Vec3, margin: f32) -> bool {
        match self.project(p) {
            None => false,
            Some(r) => {
                let mx = margin * self.width as f32;
                let my = margin * self.height as f32;
                r.x >= -mx
                    && r.x <= self.width as f32 + mx
                    && r.y >= -my
                    && r.y <= self.height as f32 + my
            }
        }
    }
}
