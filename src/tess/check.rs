//! Mesh checks for tessellations: watertightness after merging bit-identical
//! positions, T-junctions, winding consistency. Used by the tests and available to
//! `limn tessellate` for a self-check.

use std::collections::BTreeMap;

use glam::Vec3;

use crate::geometry::TriMesh;
use crate::tess::edges::DetHashMap;
use crate::tess::rates::point_segment_distance;

/// The outcome of [`watertight`].
#[derive(Clone, Debug, Default)]
pub struct WatertightReport {
    /// Distinct positions (vertex copies on creases merged).
    pub merged_vertices: usize,
    /// Edges between merged vertices.
    pub edges: usize,
    /// Edges used by one triangle and lying on the expected boundary.
    pub boundary_edges: usize,
    /// Edges used by one triangle but not on the expected boundary: cracks.
    pub open_edges: Vec<(Vec3, Vec3)>,
    /// Edges used by more than two triangles.
    pub overfull_edges: usize,
    /// Interior edges whose two triangles run the same way (inconsistent winding).
    pub flipped_edges: usize,
    /// Triangles with two corners at the same merged position.
    pub degenerate_triangles: usize,
}

impl WatertightReport {
    pub fn is_watertight(&self) -> bool {
        self.open_edges.is_empty() && self.overfull_edges == 0 && self.flipped_edges == 0
    }
}

/// Uses of one merged edge (min, max): min→max, max→min, and one original vertex pair.
struct EdgeUse {
    forward: u32,
    backward: u32,
    ends: (u32, u32),
}

/// Merged-vertex id of every vertex: vertices with bit-identical positions share one.
pub fn merge_positions(mesh: &TriMesh) -> (Vec<u32>, usize) {
    let mut ids: DetHashMap<[u32; 3], u32> = DetHashMap::default();
    let merged = mesh
        .positions
        .iter()
        .map(|p| {
            let next = ids.len() as u32;
            *ids.entry(p.to_array().map(f32::to_bits)).or_insert(next)
        })
        .collect();
    (merged, ids.len())
}

/// Checks that every edge (after merging bit-identical positions) has exactly two
/// oppositely wound triangles, except edges for which `on_boundary(a, b)` holds, which
/// may have one.
pub fn watertight(mesh: &TriMesh, on_boundary: &dyn Fn(Vec3, Vec3) -> bool) -> WatertightReport {
    let (merged, merged_vertices) = merge_positions(mesh);
    let mut uses: BTreeMap<(u32, u32), EdgeUse> = BTreeMap::new();
    let mut report = WatertightReport {
        merged_vertices,
        ..Default::default()
    };
    for t in &mesh.triangles {
        let m = t.map(|v| merged[v as usize]);
        if m[0] == m[1] || m[1] == m[2] || m[2] == m[0] {
            report.degenerate_triangles += 1;
            continue;
        }
        for k in 0..3 {
            let (a, b) = (m[k], m[(k + 1) % 3]);
            let e = uses.entry((a.min(b), a.max(b))).or_insert(EdgeUse {
                forward: 0,
                backward: 0,
                ends: (t[k], t[(k + 1) % 3]),
            });
            if a < b {
                e.forward += 1;
            } else {
                e.backward += 1;
            }
        }
    }
    report.edges = uses.len();
    for e in uses.values() {
        let (pa, pb) = (
            mesh.positions[e.ends.0 as usize],
            mesh.positions[e.ends.1 as usize],
        );
        match e.forward + e.backward {
            1 => {
                if on_boundary(pa, pb) {
                    report.boundary_edges += 1;
                } else {
                    report.open_edges.push((pa, pb));
                }
            }
            2 => {
                if e.forward != 1 {
                    report.flipped_edges += 1;
                }
            }
            _ => report.overfull_edges += 1,
        }
    }
    report
}

/// Vertices lying strictly inside a mesh edge (within `rel_tol` of its length) that are
/// not its end points: T-junctions. Meant for flat surfaces, where an edge's chord is
/// the surface curve. Brute force (every edge against every vertex in its bounding
/// box): meant for test-sized meshes.
pub fn t_junctions(mesh: &TriMesh, rel_tol: f32) -> usize {
    let (merged, _) = merge_positions(mesh);
    let mut edges: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(a, b)| {
            if merged[a as usize] < merged[b as usize] {
                (a, b)
            } else {
                (b, a)
            }
        })
        .collect();
    edges.sort_by_key(|&(a, b)| (merged[a as usize], merged[b as usize]));
    edges.dedup_by_key(|&mut (a, b)| (merged[a as usize], merged[b as usize]));
    let mut points: Vec<(u32, Vec3)> = merged
        .iter()
        .zip(&mesh.positions)
        .map(|(&m, &p)| (m, p))
        .collect();
    points.sort_by_key(|&(m, _)| m);
    points.dedup_by_key(|&mut (m, _)| m);
    let mut count = 0;
    for &(a, b) in &edges {
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let (ma, mb) = (merged[a as usize], merged[b as usize]);
        let len = pa.distance(pb);
        let lo = pa.min(pb) - Vec3::splat(rel_tol * len);
        let hi = pa.max(pb) + Vec3::splat(rel_tol * len);
        for &(m, p) in &points {
            if m == ma || m == mb || p.cmplt(lo).any() || p.cmpgt(hi).any() {
                continue;
            }
            let t = (p - pa).dot(pb - pa) / (len * len);
            if t > 1e-3 && t < 1.0 - 1e-3 && point_segment_distance(p, pa, pb) <= rel_tol * len {
                count += 1;
            }
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The square (0,0)–(2,1) split as one triangle below the diagonal and two above it
    /// meeting at the diagonal's midpoint: a T-junction and two open half-edges.
    fn t_junction_mesh() -> TriMesh {
        TriMesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(2.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(1.0, 0.5, 0.0),
            ],
            triangles: vec![[0, 1, 2], [0, 4, 3], [4, 2, 3]],
            ..Default::default()
        }
    }

    #[test]
    fn finds_a_t_junction_and_its_crack() {
        let mesh = t_junction_mesh();
        assert_eq!(t_junctions(&mesh, 1e-5), 1);
        let square = |p: Vec3, q: Vec3| {
            let on = |v: Vec3| v.x == 0.0 || v.x == 2.0 || v.y == 0.0 || v.y == 1.0;
            on(p) && on(q) && (p.x == q.x || p.y == q.y)
        };
        let r = watertight(&mesh, &square);
        assert_eq!(r.open_edges.len(), 3); // the diagonal and its two halves
        assert!(!r.is_watertight());
    }

    #[test]
    fn a_closed_tetrahedron_is_watertight_and_a_flipped_face_is_not() {
        let mut mesh = TriMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
            ..Default::default()
        };
        assert!(watertight(&mesh, &|_, _| false).is_watertight());
        mesh.triangles[3] = [0, 2, 3];
        let r = watertight(&mesh, &|_, _| false);
        assert_eq!(r.flipped_edges, 3);
        assert!(!r.is_watertight());
    }

    #[test]
    fn a_duplicated_triangle_makes_overfull_edges() {
        // Every edge of the repeated face has four uses (two each way): not a crack,
        // not flipped, but not a surface either.
        let mesh = TriMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2], [0, 3, 2]],
            ..Default::default()
        };
        let r = watertight(&mesh, &|_, _| false);
        assert!(r.open_edges.is_empty());
        assert_eq!(r.overfull_edges, 3);
        assert!(!r.is_watertight());
        // An edge of three triangles (a fin) is overfull too.
        let mut fin = mesh.clone();
        fin.positions.push(Vec3::new(1.0, 1.0, 1.0));
        fin.triangles[4] = [0, 3, 4];
        let r = watertight(&fin, &|_, _| true);
        assert_eq!(r.overfull_edges, 1);
        assert!(!r.is_watertight());
    }
}
