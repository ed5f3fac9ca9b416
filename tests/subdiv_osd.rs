//! limn's subdivision against OpenSubdiv 3.5 (refs/osd/data, made by refs/osd/generate.sh):
//! limit positions and normals at every cage vertex and uniformly refined meshes, to
//! 1e-6 of the cage's bounding-box diagonal.

use glam::DVec3;
use limn::mesh::Cage;
use limn::subdiv::crease::Rule;
use limn::subdiv::{Options, SubdivSurface};

struct Reference {
    scheme: String,
    boundary: String,
    method: String,
    refine_level: usize,
    /// position, normal, OpenSubdiv's rule name, boundary flag; None where OSD has no limit.
    limits: Vec<Option<(DVec3, DVec3, String, bool)>>,
    refined_positions: Vec<DVec3>,
    refined_faces: Vec<Vec<usize>>,
}

fn parse(text: &str) -> Reference {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    let field = |key: &str| header[header.iter().position(|w| *w == key).unwrap() + 1].to_string();
    let (scheme, boundary, method) = (field("scheme"), field("boundary"), field("crease-method"));
    let refine_level = field("refine-level").parse().unwrap();
    let count: usize = lines
        .next()
        .unwrap()
        .strip_prefix("limit ")
        .unwrap()
        .parse()
        .unwrap();
    let mut limits = Vec::new();
    for _ in 0..count {
        let w: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let n: Vec<f64> = w[..6].iter().map(|x| x.parse().unwrap()).collect();
        limits.push(if n[0].is_nan() {
            None
        } else {
            Some((
                DVec3::new(n[0], n[1], n[2]),
                DVec3::new(n[3], n[4], n[5]),
                w[6].to_string(),
                w[7] == "1",
            ))
        });
    }
    let w: Vec<usize> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let refined_positions = (0..w[0])
        .map(|_| {
            let p: Vec<f64> = lines
                .next()
                .unwrap()
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            DVec3::new(p[0], p[1], p[2])
        })
        .collect();
    let refined_faces = (0..w[1])
        .map(|_| {
            lines
                .next()
                .unwrap()
                .split_whitespace()
                .skip(1)
                .map(|x| x.parse().unwrap())
                .collect()
        })
        .collect();
    Reference {
        scheme,
        boundary,
        method,
        refine_level,
        limits,
        refined_positions,
        refined_faces,
    }
}

/// A face as a rotation-normalised vertex cycle (smallest id first, winding kept).
fn canonical(face: &[usize]) -> Vec<usize> {
    let k = (0..face.len()).min_by_key(|&i| face[i]).unwrap();
    (0..face.len())
        .map(|i| face[(k + i) % face.len()])
        .collect()
}

fn check(file: &str) -> usize {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/refs/osd/data/{file}")).unwrap();
    let reference = parse(&text);
    let cage_name = file.split("__").next().unwrap();
    let (cage, tags) = Cage::from_obj(format!("{root}/scenes/cages/{cage_name}.obj")).unwrap();
    let (lo, hi) = cage.bounds();
    let tolerance = 1e-6 * (hi - lo).length() as f64;
    let options = Options {
        scheme: reference.scheme.parse().unwrap(),
        boundary: Some(reference.boundary.parse().unwrap()),
        crease_method: Some(reference.method.parse().unwrap()),
        ..Options::default()
    };
    let surface = SubdivSurface::new(cage, &tags, options).unwrap();
    let limits = surface.limit_points();
    assert_eq!(limits.len(), reference.limits.len(), "{file}");
    let mut normals_checked = 0;
    for (v, (ours, theirs)) in limits.iter().zip(&reference.limits).enumerate() {
        match (ours, theirs) {
            (None, None) => {}
            (Some(ours), Some((position, normal, rule, boundary))) => {
                if rule == "dart" {
                    // OpenSubdiv's Limit applies the smooth mask at darts, which is not the
                    // dart's eigenvector (limn refines first: see subdiv_closed_form's
                    // dart_limits_are_limits_of_refinement).
                    assert_eq!(ours.rule, Rule::Dart, "{file}: vertex {v} rule");
                    continue;
                }
                let d = (ours.position - *position).length();
                assert!(
                    d <= tolerance,
                    "{file}: vertex {v} limit {:?} vs OSD {position:?} ({d:e})",
                    ours.position
                );
                let expected_rule = match ours.rule {
                    Rule::Smooth => "smooth",
                    Rule::Dart => "dart",
                    Rule::Crease => "crease",
                    Rule::Corner => "corner",
                };
                assert_eq!(expected_rule, rule, "{file}: vertex {v} rule");
                // OpenSubdiv's normal is one-sided at interior creases and uses only the
                // first face at corners; compare where the normal is unique.
                let faces = surface.base_level().topo.vertex_ring(v as u32).len();
                let unique = match ours.rule {
                    Rule::Smooth | Rule::Dart => true,
                    Rule::Crease => *boundary,
                    Rule::Corner => *boundary && faces == 1,
                };
                if unique && reference.scheme != "bilinear" {
                    let e = (ours.normal - *normal).length();
                    assert!(
                        e < 1e-5,
                        "{file}: vertex {v} normal {:?} vs OSD {normal:?}",
                        ours.normal
                    );
                    normals_checked += 1;
                }
            }
            _ => panic!("{file}: vertex {v}: limn {ours:?} vs OSD {theirs:?}"),
        }
    }

    // Refined mesh: match vertices by position (orders of edge points differ), then faces.
    let (level, positions) = surface.refine(reference.refine_level);
    let used = |faces: &mut dyn Iterator<Item = Vec<usize>>, n: usize| {
        let mut u = vec![false; n];
        for f in faces {
            for v in f {
                u[v] = true;
            }
        }
        u
    };
    let ours_faces: Vec<Vec<usize>> = (0..level.topo.face_count())
        .filter(|&f| !level.hole[f])
        .map(|f| level.topo.face(f).iter().map(|&v| v as usize).collect())
        .collect();
    let ours_used = used(&mut ours_faces.iter().cloned(), positions.len());
    let theirs_used = used(
        &mut reference.refined_faces.iter().cloned(),
        reference.refined_positions.len(),
    );
    let mut map = vec![usize::MAX; reference.refined_positions.len()];
    for (i, p) in reference.refined_positions.iter().enumerate() {
        if !theirs_used[i] {
            continue;
        }
        let (best, d) = positions
            .iter()
            .enumerate()
            .filter(|(j, _)| ours_used[*j])
            .map(|(j, q)| (j, (*q - *p).length()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d <= tolerance,
            "{file}: refined vertex {i} {p:?} has no match ({d:e})"
        );
        map[i] = best;
    }
    assert_eq!(
        ours_used.iter().filter(|&&u| u).count(),
        theirs_used.iter().filter(|&&u| u).count(),
        "{file}: refined vertex count"
    );
    let mut theirs: Vec<Vec<usize>> = reference
        .refined_faces
        .iter()
        .map(|f| canonical(&f.iter().map(|&v| map[v]).collect::<Vec<_>>()))
        .collect();
    let mut ours: Vec<Vec<usize>> = ours_faces.iter().map(|f| canonical(f)).collect();
    theirs.sort();
    ours.sort();
    assert_eq!(ours, theirs, "{file}: refined faces");
    if reference.scheme != "bilinear" {
        assert!(normals_checked > 0, "{file}: no normal compared");
    }
    normals_checked
}

macro_rules! osd_tests {
    ($($name:ident => $file:literal,)*) => {
        $(#[test] fn $name() { check($file); })*

        #[test]
        fn every_reference_file_has_a_test() {
            let listed = [$($file),*];
            let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/refs/osd/data");
            for entry in std::fs::read_dir(dir).unwrap() {
                let entry = entry.unwrap();
                if entry.file_type().unwrap().is_dir() {
                    continue; // data/bfr/: tests/tess_subdiv_osd.rs
                }
                let name = entry.file_name().into_string().unwrap();
                assert!(listed.contains(&name.as_str()), "{name} has no test");
            }
        }
    };
}

osd_tests! {
    cc_cube => "cube__catmull-clark.txt",
    cc_crease_sharp => "cube_crease_sharp__catmull-clark.txt",
    cc_crease_semi => "cube_crease_semi__catmull-clark.txt",
    cc_crease_semi_chaikin => "cube_crease_semi__catmull-clark__chaikin.txt",
    cc_crease_chaikin_tag => "cube_crease_chaikin__catmull-clark.txt",
    cc_crease_chaikin_tag_overridden => "cube_crease_chaikin__catmull-clark__uniform.txt",
    cc_corner => "cube_corner__catmull-clark.txt",
    cc_crease_high => "cube_crease_high__catmull-clark.txt",
    cc_dart => "cube_dart__catmull-clark.txt",
    cc_hole => "cube_hole__catmull-clark.txt",
    cc_torus => "torus_quads__catmull-clark.txt",
    cc_grid_edge_and_corner => "grid_wavy__catmull-clark.txt",
    cc_grid_edge_only => "grid_wavy__catmull-clark__edge-only.txt",
    cc_grid_edge_only_tag => "grid_wavy_edge_only__catmull-clark.txt",
    cc_grid_none_tag => "grid_wavy_none__catmull-clark.txt",
    cc_mixed_polygons => "mixed_polygons__catmull-clark.txt",
    cc_high_valence => "high_valence__catmull-clark.txt",
    cc_tetrahedron => "tetrahedron__catmull-clark.txt",
    cc_icosahedron => "icosahedron__catmull-clark.txt",
    cc_fan_disk => "fan_disk__catmull-clark.txt",
    cc_fan_disk_crease => "fan_disk_crease__catmull-clark.txt",
    loop_tetrahedron => "tetrahedron__loop.txt",
    loop_icosahedron => "icosahedron__loop.txt",
    loop_icosahedron_creases => "icosahedron_creases__loop.txt",
    loop_icosahedron_creases_chaikin => "icosahedron_creases__loop__chaikin.txt",
    loop_icosahedron_chaikin_tag => "icosahedron_chaikin__loop.txt",
    loop_icosahedron_chaikin_overridden => "icosahedron_chaikin__loop__uniform.txt",
    loop_icosahedron_chaikin_level4 => "icosahedron_chaikin__loop__chaikin.txt",
    cc_crease_chaikin_level4 => "cube_crease_chaikin__catmull-clark__chaikin.txt",
    loop_torus => "torus_tris__loop.txt",
    loop_grid_edge_and_corner => "grid_tris__loop.txt",
    loop_grid_edge_only_tag => "grid_tris_edge_only__loop.txt",
    loop_grid_none => "grid_tris__loop__none.txt",
    loop_fan_disk => "fan_disk__loop.txt",
    loop_fan_disk_crease => "fan_disk_crease__loop.txt",
    bilinear_cube => "cube__bilinear.txt",
    bilinear_mixed_polygons => "mixed_polygons__bilinear.txt",
    bilinear_grid => "grid_wavy__bilinear.txt",
    bilinear_grid_tris => "grid_tris__bilinear.txt",
}
