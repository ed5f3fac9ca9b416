//! Which darts in users' kinds of cages the evaluation still refuses, and why
//! (docs/tessellation.md, "Not done", *Darts*): test code.

use super::*;
use crate::subdiv::doo_sabin_eval::features::feature_cover_memo;
use crate::subdiv::doo_sabin_eval::smooth::smooth_cage_star;
use crate::subdiv::surface::SubdivSurface;
use crate::subdiv::{Options, Scheme};

/// A cage for the survey: corpus cage `base`'s OBJ text with face lines replaced
/// (`splits`, 1-based OBJ text), vertices added before the first face (`added`, each as
/// (x, y) in the plane of a grid, z interpolated bilinearly from the grid quad holding
/// it — exact on grid_quads, near the surface on grid_wavy), and `tags`.
pub(super) fn survey_cage(
    name: &str,
    base: &str,
    splits: &[(&str, &str)],
    added: &[(f64, f64)],
    tags: &str,
) -> SubdivSurface {
    let path = format!("{}/scenes/cages/{base}.obj", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(path).unwrap();
    for (from, to) in splits {
        assert!(text.contains(from), "{name}: {from}");
        text = text.replacen(from, to, 1);
    }
    if !added.is_empty() {
        let vertices: Vec<[f64; 3]> = text
            .lines()
            .filter_map(|l| l.strip_prefix("v "))
            .map(|l| {
                let c: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                [c[0], c[1], c[2]]
            })
            .collect();
        let z_at = |x: f64, y: f64| {
            // The 5×5 grids: vertex (i, j) at (i − 2, j − 2), index 5j + i.
            let (i, j) = ((x + 2.0).floor() as usize, (y + 2.0).floor() as usize);
            let (s, t) = (x + 2.0 - i as f64, y + 2.0 - j as f64);
            let z = |i: usize, j: usize| vertices[5 * j + i][2];
            (1.0 - s) * (1.0 - t) * z(i, j)
                + s * (1.0 - t) * z(i + 1, j)
                + (1.0 - s) * t * z(i, j + 1)
                + s * t * z(i + 1, j + 1)
        };
        let lines: String = added
            .iter()
            .map(|&(x, y)| format!("v {x} {y} {}\n", z_at(x, y)))
            .collect();
        let at = text.find("\nf ").unwrap() + 1;
        text.insert_str(at, &lines);
    }
    let (cage, tags) = crate::mesh::obj::parse_obj(name, &(text + tags)).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// A closed-fan disk: centre (0, 0, 0.2), `n` triangles to a wavy unit circle, default
/// boundary, with `tags`.
pub(super) fn fan_cage(n: usize, tags: &str) -> SubdivSurface {
    let mut text = String::from("v 0 0 0.2\n");
    for k in 0..n {
        let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        let z = 0.06 * ((3 * k) % 5) as f64 - 0.1;
        text += &format!("v {} {} {z}\n", a.cos(), a.sin());
    }
    for k in 0..n {
        text += &format!("f 1 {} {}\n", k + 2, (k + 1) % n + 2);
    }
    let (cage, tags) = crate::mesh::obj::parse_obj("fan", &(text + tags)).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

/// Face lines of an OBJ text and what replaces them.
type Split = (&'static str, &'static str);

/// grid quad (6, 7, 12, 11) (OBJ `f 7 8 13 12`) split into three triangles at 7 through
/// the added vertices 25 (−0.4, −0.4) and 26 (−0.7, −0.7).
pub(super) const SPLIT_LEFT_THREE: Split = (
    "f 7 8 13 12\n",
    "f 8 13 26\nf 8 26 27\nf 8 27 7\nf 13 12 26\nf 26 12 27\nf 27 12 7\n",
);

/// grid quad (7, 8, 13, 12) (OBJ `f 8 9 14 13`) split into two triangles at 7.
pub(super) const SPLIT_RIGHT_TWO: Split = ("f 8 9 14 13\n", "f 8 9 14\nf 8 14 13\n");

/// grid quad (7, 8, 13, 12) split into three triangles at 7 through the added vertices
/// 27 (0.4, −0.4) and 28 (0.7, −0.7) (after [`SPLIT_LEFT_THREE`]'s two).
pub(super) const SPLIT_RIGHT_THREE: Split = (
    "f 8 9 14 13\n",
    "f 8 9 29\nf 8 29 28\nf 8 28 13\nf 9 14 29\nf 29 14 28\nf 28 14 13\n",
);

/// The added vertices of [`SPLIT_LEFT_THREE`] and [`SPLIT_RIGHT_THREE`].
pub(super) const ADDED: [(f64, f64); 4] = [(-0.4, -0.4), (-0.7, -0.7), (0.4, -0.4), (0.7, -0.7)];

/// grid_quads or grid_wavy with the sharp edge 7-2 from the boundary to the dart 7 whose
/// valence is `valence` (4 … 8): the quads around 7 off the sharp edge split into
/// triangles at 7 ([`SPLIT_LEFT_THREE`], [`SPLIT_RIGHT_TWO`], [`SPLIT_RIGHT_THREE`]).
pub(super) fn grid_dart_of_valence(base: &str, valence: usize) -> SubdivSurface {
    let (splits, added): (Vec<Split>, &[(f64, f64)]) = match valence {
        4 => (vec![], &[]),
        5 => (vec![SPLIT_RIGHT_TWO], &[]),
        6 => (vec![SPLIT_LEFT_THREE], &ADDED[..2]),
        7 => (vec![SPLIT_LEFT_THREE, SPLIT_RIGHT_TWO], &ADDED[..2]),
        8 => (vec![SPLIT_LEFT_THREE, SPLIT_RIGHT_THREE], &ADDED[..]),
        _ => panic!("valence {valence}"),
    };
    let s = survey_cage(
        &format!("{base} valence {valence}"),
        base,
        &splits,
        added,
        "t crease 2/1/0 7 2 inf\n",
    );
    assert_eq!(s.base_level().topo.vertex_ring(7).len(), valence);
    s
}

/// A dart (vertex, valence) with why it is refused (`None`: taken).
type DartReport = (u32, usize, Option<&'static str>);

/// Each dart of `s` with why it is refused, and the faces without an exact evaluation.
pub(super) fn survey(s: &SubdivSurface) -> (Vec<DartReport>, Vec<usize>) {
    let base = s.base_level();
    let t = &base.topo;
    let darts = (0..t.vertex_count() as u32)
        .filter(|&v| base.rule[v as usize] == Rule::Dart)
        .map(|v| (v, t.vertex_ring(v).len(), dart_refusal(base, v)))
        .collect();
    let refused = (0..t.face_count())
        .filter(|&f| {
            !(base.hole[f]
                || (0..t.face_size(f)).all(|i| smooth_cage_star(s, f, i).is_some())
                || feature_cover_memo(s, f).is_some())
        })
        .collect();
    (darts, refused)
}

/// The strip of 4 × 2 quads of `dart_boundary_strip_measured` with `tags`.
pub(super) fn strip_cage(tags: &str) -> SubdivSurface {
    let mut text = String::new();
    for j in 0..3 {
        for i in 0..5 {
            let z = 0.1 * ((i * 7 + j * 3) % 5) as f64;
            text += &format!("v {i} {j} {z}\n");
        }
    }
    for j in 0..2 {
        for i in 0..4 {
            let v = |a: usize, b: usize| b * 5 + a + 1;
            text += &format!(
                "f {} {} {} {}\n",
                v(i, j),
                v(i + 1, j),
                v(i + 1, j + 1),
                v(i, j + 1)
            );
        }
    }
    let (cage, tags) = crate::mesh::obj::parse_obj("strip", &(text + tags)).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap()
}

const BESIDE: &str = "dart to corner: the vertex beside the corner not a crease vertex";
const FOURTH: &str = "dart to corner: a quad's fourth corner not smooth";
const LARGER: &str = "dart to corner: a face larger than a quad";
const NOT_AT_CORNER: &str = "dart to corner: a face with a sharp edge not at the corner";
const CHAIN_SHARP: &str = "chain end: a face with another sharp edge";
const CHAIN_THREE: &str = "chain end: dart of valence 3";
const DART_DART: &str = "dart to dart: a face with another sharp edge or a corner vertex";

/// The survey's cages: (what it is, the surface, why its darts are refused: none where
/// it is exact).
pub(super) fn survey_cages() -> Vec<(String, SubdivSurface, Vec<&'static str>)> {
    let tagged = |name: &str, tags: &str| {
        crate::subdiv::surface::corpus_surface_tagged(name, tags, Options::new(Scheme::DooSabin))
    };
    let mut cages = Vec::new();
    let grid_tags: [(&str, &str, &[&str]); 19] = [
        ("from the border", "t crease 2/1/0 2 7 inf\n", &[]),
        (
            "from the border next to the grid corner",
            "t crease 2/1/0 1 6 inf\n",
            &[BESIDE],
        ),
        (
            "from the border, two edges",
            "t crease 3/1/0 2 7 12 inf\n",
            &[],
        ),
        (
            "from the border to one face from the far border",
            "t crease 4/1/0 2 7 12 17 inf\n",
            &[],
        ),
        (
            "from the border next to the corner, two edges",
            "t crease 3/1/0 1 6 11 inf\n",
            &[CHAIN_SHARP],
        ),
        (
            "from the border, turning (L)",
            "t crease 3/1/0 2 7 8 inf\n",
            &[CHAIN_SHARP],
        ),
        ("interior L", "t crease 3/1/0 7 12 13 inf\n", &[CHAIN_SHARP]),
        (
            "two from the border, darts on one face",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 10 11 inf\n",
            &[],
        ),
        (
            "two from opposite borders, darts two edges apart",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 22 17 inf\n",
            &[],
        ),
        (
            "two from the border next to both corners",
            "t crease 2/1/0 1 6 inf\nt crease 2/1/0 3 8 inf\n",
            &[BESIDE],
        ),
        (
            "two from the border side by side",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 3 8 inf\n",
            &[BESIDE],
        ),
        (
            "from the border, another's dart at the quad's fourth corner",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 5 6 inf\n",
            &[BESIDE, FOURTH],
        ),
        (
            "from the border, an interior dart edge beside its dart",
            "t crease 2/1/0 2 7 inf\nt crease 2/1/0 12 13 inf\n",
            &[],
        ),
        (
            "from the border, one face from a crease across",
            "t crease 2/1/0 2 7 inf\nt crease 5/1/0 10 11 12 13 14 inf\n",
            &[],
        ),
        (
            "parallel to the border one face in, two edges",
            "t crease 3/1/0 6 7 8 inf\n",
            &[CHAIN_SHARP],
        ),
        (
            "a dart edge one face from the border",
            "t crease 2/1/0 6 7 inf\n",
            &[],
        ),
        (
            "a dart edge one face from the border at the corner",
            "t crease 2/1/0 6 11 inf\n",
            &[],
        ),
        ("interior dart edge", "t crease 2/1/0 12 13 inf\n", &[]),
        (
            "two short creases at a corner vertex",
            "t crease 2/1/0 7 12 inf\nt crease 2/1/0 12 13 inf\nt corner 1/1/0 12 inf\n",
            &[],
        ),
    ];
    for base in ["grid_quads", "grid_wavy"] {
        for (what, tags, why) in grid_tags {
            cages.push((format!("{base}: {what}"), tagged(base, tags), why.to_vec()));
        }
    }
    for (tags, why) in [
        ("t crease 2/1/0 2 7 inf\n", vec![]),
        ("t crease 2/1/0 1 6 inf\n", vec![NOT_AT_CORNER]),
    ] {
        cages.push((
            format!("grid_wavy_edge_only: {}", tags.trim()),
            tagged("grid_wavy_edge_only", tags),
            why,
        ));
    }
    for base in ["grid_quads", "grid_wavy"] {
        for valence in 5..=8 {
            cages.push((
                format!("{base}: from the border, dart of valence {valence}"),
                grid_dart_of_valence(base, valence),
                vec![],
            ));
        }
    }
    cages.push((
        "fan_disk: spoke 0-1, triangles, dart of valence 7".into(),
        tagged("fan_disk", "t crease 2/1/0 0 1 inf\n"),
        vec![],
    ));
    cages.push((
        "fan of 8: spoke 0-1, dart of valence 8".into(),
        fan_cage(8, "t crease 2/1/0 0 1 inf\n"),
        vec![],
    ));
    cages.push((
        "grid_wavy: from the border, a pentagon".into(),
        survey_cage(
            "pentagon",
            "grid_wavy",
            &[("f 2 3 8 7\n", "f 2 26 3 8 7\n")],
            &[(-0.5, -2.0)],
            "t crease 2/1/0 2 7 inf\n",
        ),
        vec![LARGER],
    ));
    cages.push((
        "strip 4 x 2: a dart edge across it".into(),
        strip_cage("t crease 2/1/0 6 7 inf\n"),
        vec![DART_DART],
    ));
    for (what, tags, why) in [
        ("cube_dart", "", vec![]),
        (
            "two edges of the top loop",
            "t crease 3/1/0 4 5 6 inf\n",
            vec![CHAIN_THREE],
        ),
        (
            "three edges of the top loop",
            "t crease 4/1/0 4 5 6 7 inf\n",
            vec![CHAIN_THREE],
        ),
    ] {
        let name = if tags.is_empty() { "cube_dart" } else { "cube" };
        cages.push((format!("{name}: {what}"), tagged(name, tags), why));
    }
    let torus_t = "t crease 9/1/0 0 6 12 18 24 30 36 42 0 inf\n";
    for (what, tags, why) in [
        ("dart edge", "t crease 2/1/0 0 6 inf\n".to_string(), vec![]),
        ("chain", "t crease 3/1/0 0 6 12 inf\n".to_string(), vec![]),
        (
            "two dart edges side by side",
            "t crease 2/1/0 0 6 inf\nt crease 2/1/0 1 7 inf\n".to_string(),
            vec![DART_DART],
        ),
        (
            "L",
            "t crease 3/1/0 0 6 7 inf\n".to_string(),
            vec![CHAIN_SHARP],
        ),
        ("T", format!("{torus_t}t crease 2/1/0 6 7 inf\n"), vec![]),
        (
            "two spurs side by side",
            format!("{torus_t}t crease 2/1/0 6 7 inf\nt crease 2/1/0 12 13 inf\n"),
            vec![BESIDE],
        ),
        (
            "two spurs a face apart",
            format!("{torus_t}t crease 2/1/0 6 7 inf\nt crease 2/1/0 18 19 inf\n"),
            vec![],
        ),
    ] {
        cages.push((
            format!("torus_quads: {what}"),
            tagged("torus_quads", &tags),
            why,
        ));
    }
    cages
}

/// The survey: each cage's darts are refused for the reasons listed with it (the first
/// check that refuses each dart, [`dart_refusal`]), and then faces next to features have
/// no exact evaluation (every face of the grids: all are next to the boundary); where no
/// dart is refused every face is exact, and every region of every feature cover sampled
/// at the dyadic points i/2^m of its node parameter (m = 1…3) is a limit point the
/// level-(2 + m) refinement knows exactly (a centroid, with its normal, a sharp-edge
/// midpoint, a corner vertex, or a pair's limit by the rule written out in
/// [`pair_limit`]). `--nocapture` prints the table (the darts, why each is refused, the
/// faces refused, the dyadic points' worst distances).
#[test]
#[ignore = "measurement"]
fn dart_survey_measured() {
    let (mut exact, mut refused_cages) = (0, 0);
    for (what, s, expected) in survey_cages() {
        let (darts, refused) = survey(&s);
        let faces = s.base_level().topo.face_count();
        eprintln!(
            "{what}: exact {}, {} of {faces} faces refused",
            s.has_exact_evaluation(),
            refused.len(),
        );
        let mut reasons = Vec::new();
        for (v, valence, why) in darts {
            eprintln!("  dart {v} (valence {valence}): {}", why.unwrap_or("taken"));
            reasons.extend(why);
        }
        reasons.sort_unstable();
        reasons.dedup();
        let mut expected = expected;
        expected.sort_unstable();
        assert_eq!(reasons, expected, "{what}");
        assert_eq!(s.has_exact_evaluation(), expected.is_empty(), "{what}");
        if !expected.is_empty() {
            refused_cages += 1;
            eprintln!("  refused faces {refused:?}");
            assert!(!refused.is_empty(), "{what}");
            continue;
        }
        exact += 1;
        assert!(refused.is_empty(), "{what}");
        let limits = pair_limits(&s);
        for m in 1..=3usize {
            let tally = super::dart_chain_tests::DyadicTally::of(&s, m, &limits, 0.0);
            eprintln!("  m = {m}: {tally}");
            assert!(tally.count > 50, "{what}: {}", tally.count);
            assert!(tally.worst_centroid < 1e-14, "{what} m = {m}: {tally}");
            assert!(tally.worst_limit < 1e-14, "{what} m = {m}: {tally}");
            // The fans' triangles evaluate their boundary edge's midpoint (a node's F-face
            // anchor) 1.2e-8 of the diagonal off, on the plain fan_disk too (no dart): the
            // node's chart sides meet at 180° there, and `FeatureNode::locate` inverts
            // the singular chart map only to √ε (docs/tessellation.md, "Not done", *Darts*).
            let other = if what.starts_with("fan") { 2e-8 } else { 1e-12 };
            assert!(tally.worst_other < other, "{what} m = {m}: {tally}");
            assert!(tally.worst_angle < 1e-10, "{what} m = {m}: {tally}");
        }
    }
    eprintln!("{exact} cages exact, {refused_cages} refused");
}

/// The common limit of the two faces of the sharp edge at dart `d` of `s` whose other end
/// is a dart or a crease vertex, by the pair's rule written out here: the F-faces, smooth
/// corner points but at d (the mean of both faces' corner points there) and at the far
/// end (the same mean at a dart, Chaikin's ¾–¼ crease point at a crease vertex), refined
/// until the pair is 1e-15 of its size. `None` where a face of the edge has another sharp
/// edge (the pair at the boundary contracts onto that edge's midpoint, which the
/// refinement knows) or the far end is a corner vertex (the pair contracts onto it).
fn pair_limit(s: &SubdivSurface, d: u32) -> Option<DVec3> {
    let base = s.base_level();
    let t = &base.topo;
    let positions = s.base_positions();
    let sharp = |e: u32| base.edge_sharpness[e as usize] > 0.0;
    let e = *t.vertex_edges(d).iter().find(|&&e| sharp(e))?;
    let [p, q] = t.edge_vertices(e);
    let c = if p == d { q } else { p };
    let far_dart = match base.rule[c as usize] {
        Rule::Dart => true,
        Rule::Crease => false,
        _ => return None,
    };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for f in t.edge_faces(e) {
        if t.face_edges(f as usize).filter(|&x| sharp(x)).count() != 1 {
            return None;
        }
        let vs = t.face(f as usize);
        let k = vs.iter().position(|&v| v == d)?;
        let pts: Vec<DVec3> = (0..vs.len())
            .map(|i| positions[vs[(k + i) % vs.len()] as usize])
            .collect();
        if vs[(k + 1) % vs.len()] == c {
            a = pts;
        } else {
            b = pts;
        }
    }
    let size = |a: &[DVec3], b: &[DVec3]| {
        let c = centroid(a);
        a.iter().chain(b).map(|x| x.distance(c)).fold(0.0, f64::max)
    };
    let start = size(&a, &b);
    while size(&a, &b) > start * 1e-15 {
        let nb = b.len();
        let (mut a2, mut b2) = (corner_points(&a), corner_points(&b));
        let dart = (a2[0] + b2[0]) * 0.5;
        let far = if far_dart {
            (a2[1] + b2[nb - 1]) * 0.5
        } else {
            a[1] * 0.75 + a[0] * 0.25
        };
        (a2[0], a2[1], b2[0], b2[nb - 1]) = (dart, far, dart, far);
        (a, b) = (a2, b2);
    }
    Some(centroid(&a))
}

/// The limits the dyadic points of `s`'s exact covers may reach besides centroids and
/// sharp-edge midpoints: each dart pair's limit ([`pair_limit`]) and the corner vertices.
fn pair_limits(s: &SubdivSurface) -> Vec<DVec3> {
    let base = s.base_level();
    let t = &base.topo;
    let mut limits: Vec<DVec3> = (0..t.vertex_count() as u32)
        .filter(|&v| base.rule[v as usize] == Rule::Dart)
        .filter_map(|d| pair_limit(s, d))
        .collect();
    limits.extend(
        (0..t.vertex_count() as u32)
            .filter(|&v| base.rule[v as usize] == Rule::Corner)
            .map(|v| s.base_positions()[v as usize]),
    );
    limits
}

/// Whether evaluating a refined cage instead (as `into_exact` does with the decayed cage
/// of semi-sharp creases) would rescue a refused cage: none of the survey's refused cages
/// is exact at levels 1–3 of its refinement taken as a cage (`refined_cage`), and the
/// faces refused grow about 2× per level (they lie along the sharp lines: once a dart is
/// refused every face next to a feature falls back). `--nocapture` prints the counts.
#[test]
#[ignore = "measurement"]
fn refined_cages_stay_refused_measured() {
    for (what, s, expected) in survey_cages() {
        if expected.is_empty() {
            continue;
        }
        let mut line = format!("{what}:");
        for k in 1..=3 {
            let r = s.refined_cage(k);
            let (_, refused) = survey(&r);
            line += &format!(
                " level {k}: {} of {} faces refused;",
                refused.len(),
                r.base_level().topo.face_count()
            );
            assert!(!r.has_exact_evaluation(), "{what} at level {k}");
            assert!(!refused.is_empty(), "{what} at level {k}");
        }
        eprintln!("{line}");
    }
}
