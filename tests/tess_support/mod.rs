//! Helpers shared by the evaluation and tessellation tests: the cage corpus, points on
//! the sides of a face's parameter domain, folded triangles, and the PLY layout
//! `limn tessellate` writes.
#![allow(dead_code)]

use glam::Vec3;
use limn::geometry::TriMesh;
use limn::tess::Domain;

/// (u, v) on the domain side of cage edge `edge` (vertex i → i+1) at t ∈ [0, 1], as
/// (sub-face, uv).
pub fn edge_param(domain: Domain, edge: usize, t: f32) -> (Option<u32>, [f32; 2]) {
    match domain {
        Domain::Quad => (
            None,
            match edge {
                0 => [t, 0.0],
                1 => [1.0, t],
                2 => [1.0 - t, 1.0],
                _ => [0.0, 1.0 - t],
            },
        ),
        Domain::Triangle => (
            None,
            match edge {
                0 => [t, 0.0],
                1 => [1.0 - t, t],
                _ => [0.0, 1.0 - t],
            },
        ),
        Domain::SplitNgon(n) => {
            // First half on sub-face i's side (0,0)→(1,0); second on sub-face i+1's
            // side (0,1)→(0,0).
            if t <= 0.5 {
                (Some(edge as u32), [2.0 * t, 0.0])
            } else {
                (Some((edge as u32 + 1) % n), [0.0, 2.0 - 2.0 * t])
            }
        }
    }
}

/// Every cage of scenes/cages/, sorted.
pub fn cage_paths() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cages");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 20, "cage corpus missing");
    paths
}

/// Triangles that face away from the surface: the geometric normal (from the winding)
/// has a negative dot product with the sum of the limit normals of its corners. Where
/// the limit normal turns by less than 180° across a triangle the two agree in sign (a
/// triangle across a tight bend, such as a high-sharpness crease seen from afar, can be
/// nearly edge-on to each of its corners' normals, but not to their mean); a ring folded
/// over itself (its inner row beyond a coarse edge chord) is turned over: dot product
/// −1 on a flat face. Returns (count, first such).
pub fn folded_triangles(mesh: &TriMesh) -> (usize, Option<usize>) {
    let normals = mesh.normals.as_ref().expect("normals");
    let mut first = None;
    let mut count = 0;
    for (i, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|k| mesh.positions[k as usize]);
        let g = (b - a).cross(c - a);
        let mean: Vec3 = t.iter().map(|&k| normals[k as usize]).sum();
        if g.dot(mean) < 0.0 {
            count += 1;
            first.get_or_insert(i);
        }
    }
    (count, first)
}

/// The PLY properties `tess::ply::write_ply` (and so `limn tessellate`) writes, in order:
/// vertex position, limit normal, base face, sub-face, (u, v); then the triangles.
pub const PLY_PROPERTIES: [&str; 11] = [
    "float x",
    "float y",
    "float z",
    "float nx",
    "float ny",
    "float nz",
    "int face",
    "int subface",
    "float u",
    "float v",
    "list uchar int vertex_indices",
];
