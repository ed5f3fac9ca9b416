//! Triangle meshes: what every primitive becomes before the BVH sees it.

use glam::Vec3;

/// Where a tessellation vertex sits on its subdivision surface: the base (cage) face,
/// the sub-face for n-gons split per corner (`None` when the face is not split), and
/// the (u, v) parameter in the OpenSubdiv Bfr / Ptex convention.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceParam {
    pub face: u32,
    pub subface: Option<u32>,
    pub uv: [f32; 2],
}

/// An indexed triangle mesh in world space. `normals`, when present, are per-vertex
/// shading normals (for subdivision surfaces: unit limit normals). Triangles wind
/// counter-clockwise seen from the side the geometric normal points to.
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    pub positions: Vec<Vec3>,
    pub normals: Option<Vec<Vec3>>,
    pub params: Option<Vec<SurfaceParam>>,
    pub triangles: Vec<[u32; 3]>,
    /// Index into the scene's material list.
    pub material: u32,
}

impl TriMesh {
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The three corner positions of triangle `tri`.
    pub fn corners(&self, tri: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[tri];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }
}
