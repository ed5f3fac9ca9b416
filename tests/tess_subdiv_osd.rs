//! limn's exact limit evaluation (`SubdivSurface` as a `LimitSurface`, what the
//! tessellator dices) against OpenSubdiv 3.5's Bfr (refs/osd/data/bfr, made by
//! refs/osd/generate_bfr.sh): positions to 1e-5 of the cage's bounding-box diagonal and
//! unit normals to 0.05° on a fixed (u, v) grid of every face and sub-face of the cage
//! corpus, for Catmull-Clark, Loop and bilinear. Faces where Bfr has no limit surface
//! (holes, boundary `none`) must be holes for limn too.
//!
//! The tessellation's own vertices are checked against the same references too: at
//! `max_level` 2 every rate is 4, so every vertex sits on Bfr's (u, v) grid.
//!
//! Run with `--nocapture` to see the largest errors per cage.

use glam::{DVec3, Vec3};
use limn::mesh::Cage;
use limn::subdiv::{Options, SubdivSurface};
use limn::tess::{tessellate, Domain, LimitSurface, TessOptions};
use rayon::prelude::*;

/// Position tolerance, relative to the cage's bounding-box diagonal.
const POSITION_TOLERANCE: f64 = 1e-5;
/// Normal tolerance in degrees.
const NORMAL_TOLERANCE_DEG: f64 = 0.05;

/// Samples where limn and Bfr disagree beyond the tolerances: (file, why, samples as
/// (face, sub-face or -1, u, v)). `why` starts with who is wrong as far as we could
/// establish (LIMN, BFR, UNRESOLVED). Each listed sample must still disagree, so the list
/// cannot go stale; every other sample meets the tolerances.
type Deviation = (
    &'static str,
    &'static str,
    &'static [(usize, i32, f32, f32)],
);
const KNOWN_DEVIATIONS: &[Deviation] = &[
    (
        "cube_corner__catmull-clark.txt",
        "UNRESOLVED: the one-sided normal of each face at the infinitely sharp 3-face corner (vertex 6, smooth edges): limn and Bfr differ by 0.11 degrees, and no one-sided normal exists to decide by: with the vertex pinned, the ring's rotation-invariant mode (eigenvalue 0.65, e' = e/2 + d/8, d' = e/2 + d/4 relative to the vertex) dominates its first Fourier mode (0.41 at valence 3), so the surface is a cusp tangent to one axis there and a face's normal turns about that axis with the direction of approach",
        &[(1, -1, 1.0, 1.0), (3, -1, 1.0, 1.0), (4, -1, 0.0, 1.0)],
    ),
    (
        "fan_disk_crease__catmull-clark.txt",
        "BFR: vertex 0 is a dart (crease 0-1 inf, crease 0-4 0.8 decays); Bfr applies the smooth masks at the dart after 10 levels (position 2.0e-5 of the diagonal, normal 0.32 degrees); limn refines 32 levels, and differences of its interior points converge towards limn",
        &[(0, 0, 0.0, 0.0), (1, 0, 0.0, 0.0), (2, 0, 0.0, 0.0), (3, 0, 0.0, 0.0), (4, 0, 0.0, 0.0), (5, 0, 0.0, 0.0), (6, 0, 0.0, 0.0)],
    ),
    (
        "icosahedron_creases__catmull-clark.txt",
        "BFR: vertex 3 (corner 2.2 plus crease 3-9 inf) becomes a dart, as in fan_disk_crease (position 7e-6 of the diagonal, normal up to 1.9 degrees)",
        &[(5, 2, 0.0, 0.0), (10, 0, 0.0, 0.0), (10, 1, 0.0, 0.0), (11, 0, 0.0, 0.0), (12, 0, 0.0, 0.0), (13, 0, 0.0, 0.0), (14, 0, 0.0, 0.0), (14, 2, 0.0, 0.0), (15, 1, 0.0, 0.0), (19, 0, 0.0, 0.0)],
    ),
    (
        "fan_disk_crease__loop.txt",
        "BFR: the dart at vertex 0, as for Catmull-Clark (normal 0.27 degrees)",
        &[(0, -1, 0.0, 0.0), (1, -1, 0.0, 0.0), (2, -1, 0.0, 0.0), (3, -1, 0.0, 0.0), (4, -1, 0.0, 0.0), (5, -1, 0.0, 0.0), (6, -1, 0.0, 0.0)],
    ),
    (
        "icosahedron_chaikin__loop.txt",
        "BFR: Loop with Chaikin creasing where creases 2.5 and 0.6 meet (vertex 1): Bfr disagrees with OpenSubdiv's own Far::PrimvarRefiner limit (refs/osd/data/icosahedron_chaikin__loop.txt vertex 1: Far (0.700462, 1.307298, 0.008104), Bfr (0.702703, 1.313164, 0.004479)) while limn equals Far; up to 1.5e-3 of the diagonal",
        &[(1, -1, 0.0, 0.25), (1, -1, 0.25, 0.25), (1, -1, 0.0, 0.5), (1, -1, 0.25, 0.5), (1, -1, 0.0, 0.75), (1, -1, 0.25, 0.75), (1, -1, 0.0, 1.0), (1, -1, 0.1875, 0.6875), (5, -1, 0.0, 0.0), (5, -1, 0.25, 0.0), (5, -1, 0.0, 0.25), (19, -1, 0.5, 0.25), (19, -1, 0.75, 0.25), (19, -1, 0.25, 0.5), (19, -1, 0.5, 0.5), (19, -1, 0.0, 0.75), (19, -1, 0.25, 0.75), (19, -1, 0.0, 1.0), (19, -1, 0.1875, 0.6875), (19, -1, 0.5625, 0.3125)],
    ),
    (
        "icosahedron_creases__loop.txt",
        "BFR: the dart at vertex 3 (normal 0.19 degrees)",
        &[(10, -1, 0.0, 0.0), (11, -1, 0.0, 0.0), (12, -1, 0.0, 0.0), (13, -1, 0.0, 0.0), (14, -1, 0.0, 0.0)],
    ),
    (
        "icosahedron_creases__loop__chaikin.txt",
        "BFR: the dart at vertex 3 (normal 0.19 degrees)",
        &[(10, -1, 0.0, 0.0), (11, -1, 0.0, 0.0), (12, -1, 0.0, 0.0), (13, -1, 0.0, 0.0), (14, -1, 0.0, 0.0)],
    ),
];

struct Sample {
    face: usize,
    subface: Option<u32>,
    uv: [f32; 2],
    position: DVec3,
    /// None where Bfr's Du × Dv vanishes.
    normal: Option<DVec3>,
}

struct Reference {
    scheme: String,
    boundary: String,
    method: String,
    faces: usize,
    /// Faces without a limit surface.
    no_surface: Vec<usize>,
    samples: Vec<Sample>,
}

fn parse(text: &str) -> Reference {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    let field = |key: &str| header[header.iter().position(|w| *w == key).unwrap() + 1].to_string();
    let faces: usize = lines
        .next()
        .unwrap()
        .strip_prefix("faces ")
        .unwrap()
        .parse()
        .unwrap();
    let mut reference = Reference {
        scheme: field("scheme"),
        boundary: field("boundary"),
        method: field("crease-method"),
        faces,
        no_surface: Vec::new(),
        samples: Vec::new(),
    };
    while let Some(line) = lines.next() {
        let w: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(w[0], "face", "{line}");
        let face: usize = w[1].parse().unwrap();
        if w[2] == "none" {
            reference.no_surface.push(face);
            continue;
        }
        let count: usize = w[2].parse().unwrap();
        for _ in 0..count {
            let w: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
            let x: Vec<f64> = w[1..].iter().map(|x| x.parse().unwrap()).collect();
            let subface: i32 = w[0].parse().unwrap();
            reference.samples.push(Sample {
                face,
                subface: (subface >= 0).then_some(subface as u32),
                // The grid values are exact in f32 (bfr_eval.cpp).
                uv: [x[0] as f32, x[1] as f32],
                position: DVec3::new(x[2], x[3], x[4]),
                normal: (!x[5].is_nan()).then(|| DVec3::new(x[5], x[6], x[7])),
            });
        }
    }
    reference
}

fn angle_deg(a: DVec3, b: DVec3) -> f64 {
    // atan2 of |a × b| and a · b is accurate at small angles, unlike acos.
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}

#[derive(Default)]
struct Worst {
    position: f64,
    position_at: String,
    normal_deg: f64,
    normal_at: String,
}

/// A reference file of refs/osd/data/bfr/, the surface it was made from (its cage with
/// the file's scheme, boundary mode and crease method) and the cage's bounding-box
/// diagonal.
fn load(file: &str) -> (Reference, SubdivSurface, f64) {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/refs/osd/data/bfr/{file}")).unwrap();
    let reference = parse(&text);
    let cage_name = file.split("__").next().unwrap();
    let (cage, tags) = Cage::from_obj(format!("{root}/scenes/cages/{cage_name}.obj")).unwrap();
    let (lo, hi) = cage.bounds();
    let diagonal = (hi - lo).length() as f64;
    let options = Options {
        scheme: reference.scheme.parse().unwrap(),
        boundary: Some(reference.boundary.parse().unwrap()),
        crease_method: Some(reference.method.parse().unwrap()),
        ..Options::default()
    };
    let surface = SubdivSurface::new(cage, &tags, options).unwrap();
    (reference, surface, diagonal)
}

fn check(file: &str) {
    let (reference, surface, diagonal) = load(file);
    assert_eq!(surface.face_count(), reference.faces, "{file}: face count");
    for f in 0..reference.faces {
        assert_eq!(
            surface.is_hole(f),
            reference.no_surface.contains(&f),
            "{file}: face {f}: limn hole {} but Bfr has {} surface",
            surface.is_hole(f),
            if reference.no_surface.contains(&f) {
                "no"
            } else {
                "a"
            }
        );
    }
    let results: Vec<(f64, Option<f64>, Vec3, Vec3)> = reference
        .samples
        .par_iter()
        .map(|s| {
            match (surface.domain(s.face), s.subface) {
                (Domain::SplitNgon(n), Some(i)) => assert!(i < n, "{file}: face {}", s.face),
                (Domain::Quad | Domain::Triangle, None) => {}
                (d, sub) => panic!("{file}: face {}: limn {d:?}, Bfr sub-face {sub:?}", s.face),
            }
            let ours = surface.evaluate(s.face, s.subface, s.uv);
            let d = (ours.position.as_dvec3() - s.position).length() / diagonal;
            let a = s.normal.map(|n| angle_deg(ours.normal.as_dvec3(), n));
            (d, a, ours.position, ours.normal)
        })
        .collect();
    let mut worst = Worst::default();
    let mut failures = Vec::new();
    let known_list: Vec<&(usize, i32, f32, f32)> = KNOWN_DEVIATIONS
        .iter()
        .filter(|k| k.0 == file)
        .flat_map(|k| k.2.iter())
        .collect();
    let mut known_seen = vec![false; known_list.len()];
    let mut normals = 0;
    for (s, &(d, a, p, n)) in reference.samples.iter().zip(&results) {
        let at = format!("face {} sub-face {:?} uv {:?}", s.face, s.subface, s.uv);
        let key = (s.face, s.subface.map_or(-1, |i| i as i32), s.uv[0], s.uv[1]);
        let known = known_list.iter().position(|&&k| k == key);
        let bad_position = d.is_nan() || d > POSITION_TOLERANCE;
        let bad_normal = a.is_some_and(|a| a.is_nan() || a > NORMAL_TOLERANCE_DEG);
        if let Some(k) = known {
            known_seen[k] = bad_position || bad_normal;
            continue;
        }
        if d > worst.position || d.is_nan() {
            worst.position = d;
            worst.position_at = at.clone();
        }
        if let Some(a) = a {
            normals += 1;
            if a > worst.normal_deg || a.is_nan() {
                worst.normal_deg = a;
                worst.normal_at = at.clone();
            }
        }
        if bad_position || bad_normal {
            failures.push(format!(
                "{at}: limn {p:?} n {n:?} vs Bfr {:?} n {:?} (position {d:.2e} of the diagonal, normal {a:?}°)",
                s.position, s.normal
            ));
        }
    }
    eprintln!(
        "{file}: {} samples ({normals} normals), max position error {:.2e} of the diagonal at {}, max normal error {:.2e}° at {}",
        reference.samples.len(),
        worst.position,
        worst.position_at,
        worst.normal_deg,
        worst.normal_at
    );
    assert!(!reference.samples.is_empty(), "{file}: no samples");
    assert!(normals > 0, "{file}: no normal compared");
    let stale: Vec<_> = known_list
        .iter()
        .zip(&known_seen)
        .filter(|(_, s)| !**s)
        .map(|(k, _)| *k)
        .collect();
    assert!(
        stale.is_empty(),
        "{file}: known deviations no longer deviate: {stale:?}"
    );
    assert!(
        failures.is_empty(),
        "{file}: {} of {} samples off:\n{}",
        failures.len(),
        reference.samples.len(),
        failures.join("\n")
    );
}

/// Every vertex of the uniform rate-4 tessellation (position, limit normal, at its own
/// face, sub-face and (u, v)) against Bfr's sample there: the same tolerances, the same
/// known deviations. Vertices off the grid (at most half; 31 % on high_valence) are skipped. Returns
/// (vertices compared, normals compared).
fn check_tessellation(file: &str) -> (usize, usize) {
    let (reference, surface, diagonal) = load(file);
    let opts = TessOptions {
        max_level: 2,
        ..TessOptions::object_space(Some(1e-3 * diagonal as f32), None)
    };
    let t = tessellate(&surface, &opts).unwrap();
    assert_eq!(t.stats.max_edge_rate, 4, "{file}");
    let mesh = t.mesh;
    assert!(!mesh.triangles.is_empty(), "{file}: empty tessellation");
    let key = |face: usize, subface: Option<u32>, uv: [f32; 2]| {
        (
            face,
            subface.map_or(-1, |i| i as i32),
            uv[0].to_bits(),
            uv[1].to_bits(),
        )
    };
    let samples: std::collections::HashMap<_, &Sample> = reference
        .samples
        .iter()
        .map(|s| (key(s.face, s.subface, s.uv), s))
        .collect();
    let known: Vec<_> = KNOWN_DEVIATIONS
        .iter()
        .filter(|k| k.0 == file)
        .flat_map(|k| k.2.iter())
        .map(|&(f, sub, u, v)| (f, sub, u.to_bits(), v.to_bits()))
        .collect();
    let normals = mesh.normals.as_ref().unwrap();
    let params = mesh.params.as_ref().unwrap();
    let (mut compared, mut normal_compared, mut off_grid) = (0, 0, 0);
    let mut failures = Vec::new();
    for (i, p) in params.iter().enumerate() {
        let k = key(p.face as usize, p.subface, p.uv);
        // Off the grid: the points between quarters on a quad's side shared with a
        // split n-gon (two sub-face sides of rate 4 each).
        let Some(s) = samples.get(&k) else {
            off_grid += 1;
            continue;
        };
        if known.contains(&k) {
            continue;
        }
        compared += 1;
        let d = (mesh.positions[i].as_dvec3() - s.position).length() / diagonal;
        let a = s.normal.map(|n| angle_deg(normals[i].as_dvec3(), n));
        normal_compared += usize::from(a.is_some());
        if d.is_nan()
            || d > POSITION_TOLERANCE
            || a.is_some_and(|a| a.is_nan() || a > NORMAL_TOLERANCE_DEG)
        {
            failures.push(format!(
                "vertex {i} at {p:?}: {:?} n {:?} vs Bfr {:?} n {:?} (position {d:.2e} of the diagonal, normal {a:?}°)",
                mesh.positions[i], normals[i], s.position, s.normal
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{file}: {} of {} tessellation vertices off:\n{}",
        failures.len(),
        mesh.positions.len(),
        failures.join("\n")
    );
    assert!(
        off_grid * 2 <= mesh.positions.len(),
        "{file}: {off_grid} of {} vertices off Bfr's grid",
        mesh.positions.len()
    );
    (compared, normal_compared)
}

#[test]
fn tessellation_vertices_match_bfr_on_every_reference() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/refs/osd/data/bfr");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert!(files.len() >= 40, "reference data missing");
    let results: Vec<(String, (usize, usize))> = files
        .par_iter()
        .map(|f| (f.clone(), check_tessellation(f)))
        .collect();
    for (f, (vertices, normals)) in &results {
        eprintln!("{f}: {vertices} tessellation vertices ({normals} normals) within tolerance");
        assert!(*vertices > 0 && *normals > 0, "{f}: nothing compared");
    }
}

macro_rules! bfr_tests {
    ($($name:ident => $file:literal,)*) => {
        $(#[test] fn $name() { check($file); })*

        #[test]
        fn every_bfr_reference_file_has_a_test() {
            let listed = [$($file),*];
            let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/refs/osd/data/bfr");
            let mut count = 0;
            for entry in std::fs::read_dir(dir).unwrap() {
                let name = entry.unwrap().file_name().into_string().unwrap();
                assert!(listed.contains(&name.as_str()), "{name} has no test");
                count += 1;
            }
            assert_eq!(count, listed.len(), "a listed file is missing");
        }
    };
}

bfr_tests! {
    cc_cube => "cube__catmull-clark.txt",
    cc_corner => "cube_corner__catmull-clark.txt",
    cc_crease_chaikin_tag => "cube_crease_chaikin__catmull-clark.txt",
    cc_crease_chaikin_tag_overridden => "cube_crease_chaikin__catmull-clark__uniform.txt",
    cc_crease_semi => "cube_crease_semi__catmull-clark.txt",
    cc_crease_semi_chaikin => "cube_crease_semi__catmull-clark__chaikin.txt",
    cc_crease_sharp => "cube_crease_sharp__catmull-clark.txt",
    cc_dart => "cube_dart__catmull-clark.txt",
    cc_hole => "cube_hole__catmull-clark.txt",
    cc_fan_disk => "fan_disk__catmull-clark.txt",
    cc_fan_disk_crease => "fan_disk_crease__catmull-clark.txt",
    cc_grid_quads => "grid_quads__catmull-clark.txt",
    cc_grid_tris => "grid_tris__catmull-clark.txt",
    cc_grid_edge_and_corner => "grid_wavy__catmull-clark.txt",
    cc_grid_edge_only => "grid_wavy__catmull-clark__edge-only.txt",
    cc_grid_none => "grid_wavy__catmull-clark__none.txt",
    cc_grid_edge_only_tag => "grid_wavy_edge_only__catmull-clark.txt",
    cc_grid_none_tag => "grid_wavy_none__catmull-clark.txt",
    cc_high_valence => "high_valence__catmull-clark.txt",
    cc_icosahedron => "icosahedron__catmull-clark.txt",
    cc_icosahedron_creases => "icosahedron_creases__catmull-clark.txt",
    cc_mixed_polygons => "mixed_polygons__catmull-clark.txt",
    cc_tetrahedron => "tetrahedron__catmull-clark.txt",
    cc_torus => "torus_quads__catmull-clark.txt",
    loop_fan_disk => "fan_disk__loop.txt",
    loop_fan_disk_crease => "fan_disk_crease__loop.txt",
    loop_grid_edge_and_corner => "grid_tris__loop.txt",
    loop_grid_edge_only => "grid_tris__loop__edge-only.txt",
    loop_grid_none => "grid_tris__loop__none.txt",
    loop_grid_edge_only_tag => "grid_tris_edge_only__loop.txt",
    loop_icosahedron => "icosahedron__loop.txt",
    loop_icosahedron_chaikin_tag => "icosahedron_chaikin__loop.txt",
    loop_icosahedron_chaikin_overridden => "icosahedron_chaikin__loop__uniform.txt",
    loop_icosahedron_creases => "icosahedron_creases__loop.txt",
    loop_icosahedron_creases_chaikin => "icosahedron_creases__loop__chaikin.txt",
    loop_tetrahedron => "tetrahedron__loop.txt",
    loop_torus => "torus_tris__loop.txt",
    bilinear_cube => "cube__bilinear.txt",
    bilinear_grid_tris => "grid_tris__bilinear.txt",
    bilinear_grid => "grid_wavy__bilinear.txt",
    bilinear_icosahedron => "icosahedron__bilinear.txt",
    bilinear_mixed_polygons => "mixed_polygons__bilinear.txt",
}
