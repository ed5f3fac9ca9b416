//! The shading point of a ray hit: position with its error bound, geometric and shading
//! normals consistently oriented, and the offset origin for rays leaving it.

use glam::Vec3;

use crate::accel::Hit;
use crate::geometry::offset::{offset_ray_origin, triangle_hit_point, ErrorBoundedPoint};
use crate::geometry::{Ray, TriMesh};

/// A surface point seen by a ray.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceInteraction {
    pub point: ErrorBoundedPoint,
    /// Unit geometric normal, flipped to the side the ray came from.
    pub ng: Vec3,
    /// Unit shading normal, in the same hemisphere as `ng`.
    pub ns: Vec3,
    /// The ray hit the front face (the side the winding's normal points to).
    pub front_face: bool,
    /// Hanika's shading-point offset (Ray Tracing Gems II, ch. 4): the hit point lifted to
    /// the curved surface the vertex normals describe, so rays leaving a coarsely
    /// tessellated smooth surface do not show the shadow terminator.
    pub shading_origin: Vec3,
    pub material: u32,
    pub mesh: u32,
    pub triangle: u32,
}

impl SurfaceInteraction {
    pub fn new(meshes: &[TriMesh], hit: &Hit, ray: &Ray) -> SurfaceInteraction {
        let mesh = &meshes[hit.mesh as usize];
        let corners = mesh.corners(hit.triangle as usize);
        let point = triangle_hit_point(corners, hit.b);
        let n_raw = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
        let ng_front = n_raw.normalize_or(Vec3::Z);
        let front_face = ng_front.dot(ray.dir) < 0.0;
        let side = if front_face { 1.0 } else { -1.0 };
        let ng = side * ng_front;
        let (ns, shading_origin) = match &mesh.normals {
            Some(normals) => {
                let [a, b, c] = mesh.triangles[hit.triangle as usize];
                let vn = [
                    side * normals[a as usize],
                    side * normals[b as usize],
                    side * normals[c as usize],
                ];
                let n = (hit.b[0] * vn[0] + hit.b[1] * vn[1] + hit.b[2] * vn[2]).normalize_or(ng);
                // Keep the shading normal in the geometric hemisphere: a shading normal
                // facing away from the viewer would turn the surface black.
                let n = if n.dot(ng) <= 0.0 { ng } else { n };
                let mut lift = Vec3::ZERO;
                for i in 0..3 {
                    let below = (point.p - corners[i]).dot(vn[i]).min(0.0);
                    lift -= hit.b[i] * below * vn[i];
                }
                (n, point.p + lift)
            }
            None => (ng, point.p),
        };
        SurfaceInteraction {
            point,
            ng,
            ns,
            front_face,
            shading_origin,
            material: mesh.material,
            mesh: hit.mesh,
            triangle: hit.triangle,
        }
    }

    /// Origin for a ray leaving in direction `w`: off the surface by the error bound, from
    /// the lifted shading point when leaving on the lit side.
    pub fn spawn_origin(&self, w: Vec3) -> Vec3 {
        let base = if w.dot(self.ng) > 0.0 {
            self.shading_origin
        } else {
            self.point.p
        };
        offset_ray_origin(base, self.point.p_error, self.ng, w)
    }

    pub fn spawn_ray(&self, w: Vec3) -> Ray {
        Ray::new(self.spawn_origin(w), w)
    }

    /// The point rays leave from, as an error-bounded point (for shadow rays to surfaces).
    pub fn origin_point(&self, toward: Vec3) -> ErrorBoundedPoint {
        ErrorBoundedPoint {
            p: if toward.dot(self.ng) > 0.0 {
                self.shading_origin
            } else {
                self.point.p
            },
            p_error: self.point.p_error,
        }
    }
}
