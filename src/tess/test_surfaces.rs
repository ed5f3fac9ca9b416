//! Surfaces with exact, closed-form evaluation, for testing and benchmarking the
//! tessellator without a subdivision scheme:
//!
//! * [`BilinearSurface`]: each face is the bilinear (quads, n-gon sub-faces) or linear
//!   (triangles) interpolation of its corners; split n-gons use the edge midpoints and
//!   the centroid, as bilinear subdivision does. Flat faces, creases at every edge
//!   between non-coplanar faces.
//! * [`SphereSurface`]: the bilinear surface of a cage around the origin projected
//!   radially onto a sphere. Smooth across edges (one normal per point), curved
//!   everywhere, with a closed-form distance to the surface for flatness tests.

use glam::Vec3;

use super::{Domain, LimitSample, LimitSurface};

/// A polygon cage: positions and faces (counter-clockwise seen from outside).
#[derive(Clone, Debug)]
pub struct PolygonCage {
    pub positions: Vec<Vec3>,
    pub faces: Vec<Vec<u32>>,
    pub holes: Vec<bool>,
}

impl PolygonCage {
    pub fn new(positions: Vec<Vec3>, faces: Vec<Vec<u32>>) -> PolygonCage {
        let holes = vec![false; faces.len()];
        PolygonCage {
            positions,
            faces,
            holes,
        }
    }

    /// The unit cube [−1, 1]³: six quads.
    pub fn cube() -> PolygonCage {
        let positions = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 != 0 { 1.0 } else { -1.0 },
                    if i & 2 != 0 { 1.0 } else { -1.0 },
                    if i & 4 != 0 { 1.0 } else { -1.0 },
                )
            })
            .collect();
        let faces = vec![
            vec![0, 2, 3, 1], // z = −1
            vec![4, 5, 7, 6], // z = +1
            vec![0, 1, 5, 4], // y = −1
            vec![2, 6, 7, 3], // y = +1
            vec![0, 4, 6, 2], // x = −1
            vec![1, 3, 7, 5], // x = +1
        ];
        PolygonCage::new(positions, faces)
    }

    /// A pentagonal prism around the origin whose top is a fan of five triangles to an
    /// apex: a pentagon (split n-gon), quads and triangles, all sharing edges.
    pub fn capped_prism() -> PolygonCage {
        let mut positions = Vec::new();
        for z in [-0.8f32, 0.6] {
            for k in 0..5 {
                let a = std::f32::consts::TAU * k as f32 / 5.0;
                positions.push(Vec3::new(a.cos(), a.sin(), z));
            }
        }
        positions.push(Vec3::new(0.0, 0.0, 1.2)); // apex, id 10
        let mut faces = vec![vec![4, 3, 2, 1, 0]]; // bottom pentagon, facing −z
        for k in 0..5u32 {
            let k1 = (k + 1) % 5;
            faces.push(vec![k, k1, k1 + 5, k + 5]);
        }
        for k in 0..5u32 {
            faces.push(vec![k + 5, (k + 1) % 5 + 5, 10]);
        }
        PolygonCage::new(positions, faces)
    }

    /// A pentagonal prism around the origin: two pentagons and five quads.
    pub fn pentagonal_prism() -> PolygonCage {
        let mut positions = Vec::new();
        for z in [-0.7f32, 0.7] {
            for k in 0..5 {
                let a = std::f32::consts::TAU * k as f32 / 5.0 + 0.3;
                positions.push(Vec3::new(a.cos(), a.sin(), z));
            }
        }
        let mut faces = vec![vec![4, 3, 2, 1, 0], vec![5, 6, 7, 8, 9]];
        for k in 0..5u32 {
            let k1 = (k + 1) % 5;
            faces.push(vec![k, k1, k1 + 5, k + 5]);
        }
        PolygonCage::new(positions, faces)
    }

    /// An open planar patch (z = 0) with a boundary: a hexagon (split n-gon) ringed by
    /// quads, two triangles, a pentagon and an outer triangle. Every face is strictly
    /// convex. `lift` bends it into a bowl (z = lift·(x² + y²)), which makes every
    /// interior edge a crease of the bilinear surface.
    pub fn planar_mixed(lift: f32) -> PolygonCage {
        let ring = |r: f32, deg: f32| {
            let a = deg.to_radians();
            Vec3::new(r * a.cos(), r * a.sin(), 0.0)
        };
        let mut positions: Vec<Vec3> = (0..6).map(|k| ring(1.0, 60.0 * k as f32)).collect(); // h0..h5
        positions.extend((0..6).map(|k| ring(2.0, 60.0 * k as f32))); // o0..o5 = 6..11
        positions.push(ring(2.3, 210.0)); // 12: pentagon tip beyond o3–o4
        positions.push(ring(2.5, 30.0)); // 13: outer triangle tip beyond o0–o1
        for p in &mut positions {
            p.z = lift * (p.x * p.x + p.y * p.y);
        }
        let (h, o) = (|k: u32| k % 6, |k: u32| 6 + k % 6);
        let faces = vec![
            (0..6).collect(),                 // hexagon
            vec![h(0), o(0), o(1), h(1)],     // quad
            vec![h(1), o(1), o(2)],           // triangle
            vec![h(1), o(2), h(2)],           // triangle (shares h1–h2 with the hexagon)
            vec![h(2), o(2), o(3), h(3)],     // quad
            vec![h(3), o(3), 12, o(4), h(4)], // pentagon
            vec![h(4), o(4), o(5), h(5)],     // quad
            vec![h(5), o(5), o(0), h(0)],     // quad
            vec![o(0), 13, o(1)],             // outer triangle
        ];
        PolygonCage::new(positions, faces)
    }

    pub fn with_hole(mut self, face: usize) -> PolygonCage {
        self.holes[face] = true;
        self
    }

    /// Cage edges with exactly one non-hole face (the surface's boundary), as position
    /// pairs.
    pub fn boundary_edges(&self) -> Vec<(Vec3, Vec3)> {
        let mut count = std::collections::BTreeMap::new();
        for (f, face) in self.faces.iter().enumerate() {
            if self.holes[f] {
                continue;
            }
            for i in 0..face.len() {
                let (a, b) = (face[i], face[(i + 1) % face.len()]);
                *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        count
            .into_iter()
            .filter(|&(_, c)| c == 1)
            .map(|((a, b), _)| (self.positions[a as usize], self.positions[b as usize]))
            .collect()
    }

    fn domain_of(&self, face: usize) -> Domain {
        match self.faces[face].len() {
            4 => Domain::Quad,
            3 => Domain::Triangle,
            n => Domain::SplitNgon(n as u32),
        }
    }

    /// Bilinear position and derivatives of (face, subface) at uv.
    fn bilinear(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> (Vec3, Vec3, Vec3) {
        let f = &self.faces[face];
        let p = |i: usize| self.positions[f[i % f.len()] as usize];
        let [u, v] = uv;
        let quad = |q: [Vec3; 4]| {
            let pos = (1.0 - u) * (1.0 - v) * q[0]
                + u * (1.0 - v) * q[1]
                + u * v * q[2]
                + (1.0 - u) * v * q[3];
            let du = (1.0 - v) * (q[1] - q[0]) + v * (q[2] - q[3]);
            let dv = (1.0 - u) * (q[3] - q[0]) + u * (q[2] - q[1]);
            (pos, du, dv)
        };
        match self.domain_of(face) {
            Domain::Quad => quad([p(0), p(1), p(2), p(3)]),
            Domain::Triangle => (
                p(0) + u * (p(1) - p(0)) + v * (p(2) - p(0)),
                p(1) - p(0),
                p(2) - p(0),
            ),
            Domain::SplitNgon(n) => {
                let n = n as usize;
                let i = subface.unwrap_or(0) as usize % n;
                let centre = (0..n).map(p).sum::<Vec3>() / n as f32;
                quad([
                    p(i),
                    0.5 * (p(i) + p(i + 1)),
                    centre,
                    0.5 * (p(i + n - 1) + p(i)),
                ])
            }
        }
    }

    /// Newell's normal of a face, Σ pᵢ × pᵢ₊₁ (robust for non-planar polygons).
    fn face_normal(&self, face: usize) -> Vec3 {
        let f = &self.faces[face];
        let mut n = Vec3::ZERO;
        for i in 0..f.len() {
            let a = self.positions[f[i] as usize];
            let b = self.positions[f[(i + 1) % f.len()] as usize];
            n += a.cross(b);
        }
        n.normalize_or(Vec3::Z)
    }
}

/// The bilinear surface of a cage (see the module docs).
pub struct BilinearSurface {
    pub cage: PolygonCage,
}

impl LimitSurface for BilinearSurface {
    fn face_count(&self) -> usize {
        self.cage.faces.len()
    }
    fn face_vertices(&self, face: usize) -> &[u32] {
        &self.cage.faces[face]
    }
    fn domain(&self, face: usize) -> Domain {
        self.cage.domain_of(face)
    }
    fn is_hole(&self, face: usize) -> bool {
        self.cage.holes[face]
    }
    fn vertex_limit_position(&self, vertex: u32) -> Vec3 {
        self.cage.positions[vertex as usize]
    }
    fn evaluate(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> LimitSample {
        let (position, du, dv) = self.cage.bilinear(face, subface, uv);
        // A collapsed corner has a zero cross product: fall back to the face's normal.
        let normal = du
            .cross(dv)
            .try_normalize()
            .unwrap_or_else(|| self.cage.face_normal(face));
        LimitSample {
            position,
            du,
            dv,
            normal,
        }
    }
}

/// The radial projection of a cage's bilinear surface onto the sphere of `radius`
/// around the origin (the cage must surround the origin).
pub struct SphereSurface {
    pub cage: PolygonCage,
    pub radius: f32,
}

impl SphereSurface {
    /// Distance from a point to the surface (valid near the sphere).
    pub fn distance(&self, p: Vec3) -> f32 {
        (p.length() - self.radius).abs()
    }
}

impl LimitSurface for SphereSurface {
    fn face_count(&self) -> usize {
        self.cage.faces.len()
    }
    fn face_vertices(&self, face: usize) -> &[u32] {
        &self.cage.faces[face]
    }
    fn domain(&self, face: usize) -> Domain {
        self.cage.domain_of(face)
    }
    fn is_hole(&self, face: usize) -> bool {
        self.cage.holes[face]
    }
    fn vertex_limit_position(&self, vertex: u32) -> Vec3 {
        self.cage.positions[vertex as usize].normalize() * self.radius
    }
    fn evaluate(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> LimitSample {
        let (q, du, dv) = self.cage.bilinear(face, subface, uv);
        let len = q.length();
        let normal = q / len;
        // d(r q/|q|) = r (I − n nᵀ) dq / |q|.
        let project = |d: Vec3| (d - normal * normal.dot(d)) * (self.radius / len);
        LimitSample {
            position: normal * self.radius,
            du: project(du),
            dv: project(dv),
            normal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let surfaces: Vec<Box<dyn LimitSurface>> = vec![
            Box::new(BilinearSurface {
                cage: PolygonCage::planar_mixed(0.2),
            }),
            Box::new(SphereSurface {
                cage: PolygonCage::capped_prism(),
                radius: 1.5,
            }),
        ];
        for s in &surfaces {
            for f in 0..s.face_count() {
                let subs: Vec<Option<u32>> = match s.domain(f) {
                    Domain::SplitNgon(n) => (0..n).map(Some).collect(),
                    _ => vec![None],
                };
                for sub in subs {
                    let uv = [0.3, 0.2];
                    let h = 1e-3;
                    let c = s.evaluate(f, sub, uv);
                    let du = (s.evaluate(f, sub, [uv[0] + h, uv[1]]).position
                        - s.evaluate(f, sub, [uv[0] - h, uv[1]]).position)
                        / (2.0 * h);
                    let dv = (s.evaluate(f, sub, [uv[0], uv[1] + h]).position
                        - s.evaluate(f, sub, [uv[0], uv[1] - h]).position)
                        / (2.0 * h);
                    assert!(
                        (du - c.du).length() < 1e-2,
                        "face {f} {sub:?}: du {du} vs {}",
                        c.du
                    );
                    assert!(
                        (dv - c.dv).length() < 1e-2,
                        "face {f} {sub:?}: dv {dv} vs {}",
                        c.dv
                    );
                    // Outward normals (counter-clockwise faces).
                    let expected = c.du.cross(c.dv).normalize();
                    assert!(
                        c.normal.dot(expected) > 0.999,
                        "face {f} {sub:?}: normal orientation"
                    );
                }
            }
        }
    }
}
