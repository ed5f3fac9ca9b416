//! Smooth surfaces render smooth, creases render sharp, on the real subdivision surfaces
//! (every cage of scenes/cages/, every scheme with exact evaluation): a fine
//! tessellation's vertex normals are close to the geometric normals of every triangle
//! they are a corner of (so a crease point carries the normal of the side it is drawn
//! on, not the other side's), and copies of one position (crease or corner duplicates)
//! exist only where their normals differ (elsewhere the vertex is shared, one index).
//!
//! tests/tess_subdiv_watertight.rs checks each vertex against the limit surface at its
//! own parameter; a crease point whose copies were merged into one vertex (one side's
//! normal, one side's parameter) passes that check, but not this one.

use std::collections::HashMap;

use glam::Vec3;
use limn::geometry::TriMesh;
use limn::mesh::Cage;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::{tessellate, LimitSurface, TessOptions};

mod tess_support;
use tess_support::cage_paths;

/// Two copies of one position must differ in normal by more than the tessellator's
/// smooth-normal threshold (0.05°, compared in f64).
const SAME_NORMAL_COS: f64 = 0.999_999_619_228;

/// Largest angle allowed between a vertex normal and the geometric normal of a triangle
/// it is a corner of, at the fine rate below. Measured: at most 10.6° on the corpus but
/// for high_valence (Doo-Sabin 37.7°, next to its valence-12 vertex) and
/// cube_crease_high (Catmull-Clark 55.1°: a semi-sharp crease of sharpness 6.5 rounds off
/// in a band narrower than the triangles). A crease point carrying the other side's
/// normal is off by the crease angle: about 90° on the sharp cube edges.
const MAX_CORNER_ANGLE_DEG: f32 = 65.0;

/// Radius (relative to the cage's bounding-box diagonal) around cage vertices' limit
/// points where triangles are not checked.
const SKIP_RADIUS: f32 = 0.05;

/// Largest angle (degrees) between a corner's vertex normal and its triangle's
/// geometric normal; returns it and where.
/// Triangles with a corner within `tol` of a cage vertex's limit point are skipped: at
/// an infinitely sharp corner of smooth edges (cube_corner) the surface is a cusp, whose
/// normals turn fast all around the corner (see KNOWN_DEVIATIONS in
/// tests/tess_subdiv_osd.rs). Returns the worst angle, where, and the triangles checked.
fn worst_corner_angle(mesh: &TriMesh, skip: &[Vec3], tol: f32) -> (f32, String, usize) {
    let normals = mesh.normals.as_ref().expect("normals");
    let mut worst = (0.0f32, String::new());
    let mut checked = 0;
    for (ti, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
        let g = (b - a).cross(c - a);
        if g.length() <= 1e-12 * (b - a).length().max((c - a).length()).powi(2) {
            continue; // zero-area (checked elsewhere)
        }
        if [a, b, c]
            .iter()
            .any(|p| skip.iter().any(|s| s.distance(*p) <= tol))
        {
            continue;
        }
        checked += 1;
        let g = g.normalize();
        for &v in t {
            let n = normals[v as usize];
            let angle = n.dot(g).clamp(-1.0, 1.0).acos().to_degrees();
            if angle > worst.0 {
                worst = (
                    angle,
                    format!(
                        "triangle {ti} corner {v} at {:?}: normal {n:?}, triangle {g:?}",
                        mesh.positions[v as usize]
                    ),
                );
            }
        }
    }
    (worst.0, worst.1, checked)
}

/// Copies of one position whose normals are the same (within the tessellator's own
/// threshold): they should be one shared vertex. Returns (copies, bad pairs).
fn duplicate_copies(mesh: &TriMesh) -> (usize, Vec<String>) {
    let normals = mesh.normals.as_ref().expect("normals");
    let mut groups: HashMap<[u32; 3], Vec<usize>> = HashMap::new();
    for (i, p) in mesh.positions.iter().enumerate() {
        groups
            .entry(p.to_array().map(f32::to_bits))
            .or_default()
            .push(i);
    }
    let mut copies = 0;
    let mut bad = Vec::new();
    for members in groups.values() {
        copies += members.len() - 1;
        for (k, &i) in members.iter().enumerate() {
            for &j in &members[k + 1..] {
                if normals[i].as_dvec3().dot(normals[j].as_dvec3()) >= SAME_NORMAL_COS {
                    bad.push(format!(
                        "vertices {i} and {j} at {:?}: normals {:?} and {:?}",
                        mesh.positions[i], normals[i], normals[j]
                    ));
                }
            }
        }
    }
    (copies, bad)
}

#[test]
fn creases_are_sharp_and_smooth_points_are_shared_on_every_cage() {
    let mut tessellations = 0;
    let mut with_copies = 0;
    let mut worst_overall = 0.0f32;
    for path in cage_paths() {
        let cage_name = path.file_stem().unwrap().to_string_lossy().to_string();
        for scheme in [
            Scheme::CatmullClark,
            Scheme::Loop,
            Scheme::Bilinear,
            Scheme::DooSabin,
        ] {
            let (cage, tags) = Cage::from_obj(&path).unwrap();
            let Ok(surface) = SubdivSurface::new(cage, &tags, Options::new(scheme)) else {
                continue;
            };
            if !surface.has_exact_evaluation() {
                continue;
            }
            let (lo, hi) = surface.cage().bounds();
            let opts = TessOptions {
                max_level: 6,
                ..TessOptions::object_space(Some((hi - lo).length() / 60.0), None)
            };
            let mesh = tessellate(&surface, &opts).unwrap().mesh;
            let name = format!("{cage_name} / {scheme}");
            assert!(!mesh.triangles.is_empty(), "{name}: no triangles");
            let cage_points: Vec<Vec3> = (0..surface.cage().vertex_count() as u32)
                .map(|v| LimitSurface::vertex_limit_position(&surface, v))
                .collect();
            let (angle, at, checked) =
                worst_corner_angle(&mesh, &cage_points, SKIP_RADIUS * (hi - lo).length());
            assert!(
                checked * 4 >= mesh.triangles.len(),
                "{name}: only {checked} of {} triangles checked",
                mesh.triangles.len()
            );
            assert!(
                angle <= MAX_CORNER_ANGLE_DEG,
                "{name}: a vertex normal is {angle:.1}° off its triangle: {at}"
            );
            worst_overall = worst_overall.max(angle);
            let (copies, bad) = duplicate_copies(&mesh);
            assert!(
                bad.is_empty(),
                "{name}: {} copies of one position with one normal (should be one vertex), e.g. {}",
                bad.len(),
                bad[0]
            );
            with_copies += usize::from(copies > 0);
            tessellations += 1;
            eprintln!("{name}: worst corner angle {angle:.1}°, {copies} copies");
        }
    }
    eprintln!("{tessellations} tessellations, worst corner angle {worst_overall:.1}°");
    // Catmull-Clark and bilinear on every cage at least; several with creases.
    assert!(tessellations >= 2 * cage_paths().len(), "{tessellations}");
    assert!(
        with_copies >= 5,
        "only {with_copies} tessellations have creases"
    );
}
