//! Shared by the accel_* tests: deterministic meshes, random numbers and a brute-force
//! closest-hit oracle.
#![allow(dead_code)]

use glam::Vec3;
use limn::geometry::triangle::WatertightRay;
use limn::geometry::{Ray, TriMesh};

/// A deterministic PCG-style generator (no OS entropy).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }

    pub fn in_cube(&mut self, half: f32) -> Vec3 {
        Vec3::new(
            self.range(-half, half),
            self.range(-half, half),
            self.range(-half, half),
        )
    }

    pub fn unit_vector(&mut self) -> Vec3 {
        loop {
            let v = self.in_cube(1.0);
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}

fn mesh(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> TriMesh {
    TriMesh {
        positions,
        normals: None,
        params: None,
        triangles,
        material: 0,
    }
}

/// An icosahedron subdivided `levels` times and projected to a sphere: closed, shared
/// vertices, counter-clockwise seen from outside.
pub fn icosphere(levels: u32, radius: f32, center: Vec3) -> TriMesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut p: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::new();
        let mut midpoint = |a: u32, b: u32, p: &mut Vec<Vec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) * 0.5).normalize());
                (p.len() - 1) as u32
            })
        };
        for [a, b, c] in f {
            let ab = midpoint(a, b, &mut p);
            let bc = midpoint(b, c, &mut p);
            let ca = midpoint(c, a, &mut p);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    let positions = p.into_iter().map(|v| v * radius + center).collect();
    mesh(positions, f)
}

/// An axis-aligned cube of side `2 half` with every face split into `n × n` quads of two
/// triangles each, shared vertices along face seams: closed.
pub fn tessellated_cube(n: u32, half: f32, center: Vec3) -> TriMesh {
    let mut index = std::collections::HashMap::new();
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    // Integer lattice coordinates in [0, n] make shared seam vertices identical keys.
    let mut vertex = |k: [i64; 3], positions: &mut Vec<Vec3>| -> u32 {
        *index.entry(k).or_insert_with(|| {
            let f = |c: i64| (c as f32 / n as f32 * 2.0 - 1.0) * half;
            positions.push(Vec3::new(f(k[0]), f(k[1]), f(k[2])) + center);
            (positions.len() - 1) as u32
        })
    };
    let n = n as i64;
    for axis in 0..3 {
        for side in [0, n] {
            let (u_axis, v_axis) = ((axis + 1) % 3, (axis + 2) % 3);
            for i in 0..n {
                for j in 0..n {
                    let corner = |di: i64, dj: i64| {
                        let mut k = [0i64; 3];
                        k[axis] = side;
                        k[u_axis] = i + di;
                        k[v_axis] = j + dj;
                        k
                    };
                    let a = vertex(corner(0, 0), &mut positions);
                    let b = vertex(corner(1, 0), &mut positions);
                    let c = vertex(corner(1, 1), &mut positions);
                    let d = vertex(corner(0, 1), &mut positions);
                    if side == n {
                        triangles.extend([[a, b, c], [a, c, d]]);
                    } else {
                        triangles.extend([[a, c, b], [a, d, c]]);
                    }
                }
            }
        }
    }
    mesh(positions, triangles)
}

/// `count` random triangles with corners in a cube of half-size `half` around `center`,
/// each of size about `size`.
pub fn triangle_soup(rng: &mut Rng, count: usize, half: f32, size: f32, center: Vec3) -> TriMesh {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for i in 0..count {
        let c = rng.in_cube(half) + center;
        for _ in 0..3 {
            positions.push(c + rng.in_cube(size));
        }
        let b = 3 * i as u32;
        triangles.push([b, b + 1, b + 2]);
    }
    mesh(positions, triangles)
}

/// The closest hit over every triangle of every mesh with the same watertight test:
/// (t, mesh, triangle).
pub fn brute_force(meshes: &[TriMesh], ray: &Ray) -> Option<(f32, u32, u32)> {
    let wr = WatertightRay::new(ray);
    let mut best: Option<(f32, u32, u32)> = None;
    for (m, mesh) in meshes.iter().enumerate() {
        for t in 0..mesh.triangle_count() {
            let [p0, p1, p2] = mesh.corners(t);
            let t_max = best.map_or(ray.t_max, |b| b.0);
            if let Some(h) = wr.intersect(p0, p1, p2, t_max) {
                best = Some((h.t, m as u32, t as u32));
            }
        }
    }
    best
}

/// t of one specific triangle for this ray, if it is hit in (0, t_max).
pub fn triangle_t(meshes: &[TriMesh], ray: &Ray, mesh: u32, tri: u32) -> Option<f32> {
    let [p0, p1, p2] = meshes[mesh as usize].corners(tri as usize);
    WatertightRay::new(ray)
        .intersect(p0, p1, p2, ray.t_max)
        .map(|h| h.t)
}
