//! Exact evaluation against OpenSubdiv's Bfr (refs/osd/bfr, made by refs/osd/generate.sh)
//! at fixed (u, v) on every face, to 1e-6 of the bounding-box diagonal.

use glam::DVec3;
use limn::mesh::Cage;
use limn::subdiv::crease::Rule;
use limn::subdiv::{Options, SubdivSurface};
use limn::tess::LimitSurface;

fn check(file: &str) {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/refs/osd/bfr/{file}")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    let field = |key: &str| header[header.iter().position(|w| *w == key).unwrap() + 1];
    let (cage_name, _) = file.split_once("__").unwrap();
    let (cage, tags) = Cage::from_obj(format!("{root}/scenes/cages/{cage_name}.obj")).unwrap();
    let (lo, hi) = cage.bounds();
    let diag = (hi - lo).length() as f64;
    let options = Options {
        scheme: field("scheme").parse().unwrap(),
        boundary: Some(field("boundary").parse().unwrap()),
        crease_method: Some(field("crease-method").parse().unwrap()),
        ..Options::default()
    };
    let s = SubdivSurface::new(cage, &tags, options).unwrap();
    let count: usize = lines
        .next()
        .unwrap()
        .strip_prefix("eval ")
        .unwrap()
        .parse()
        .unwrap();
    let mut worst = 0.0f64;
    for _ in 0..count {
        let w: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let face: usize = w[0].parse().unwrap();
        let sub: i32 = w[1].parse().unwrap();
        let n: Vec<f64> = w[2..].iter().map(|x| x.parse().unwrap()).collect();
        let uv = [n[0] as f32, n[1] as f32];
        let sample = s.evaluate(face, (sub >= 0).then_some(sub as u32), uv);
        let expected = DVec3::new(n[2], n[3], n[4]);
        // Bfr's limit at a dart is its smooth-mask approximation (see subdiv_osd.rs).
        let verts = s.face_vertices(face);
        let corner_vertex = match (sub, uv) {
            (-1, [0.0, 0.0]) => Some(verts[0]),
            (-1, [1.0, 0.0]) => Some(verts[1]),
            (-1, [1.0, 1.0]) if verts.len() == 4 => Some(verts[2]),
            (-1, [0.0, 1.0]) => Some(verts[verts.len() - 1]),
            (i, [0.0, 0.0]) if i >= 0 => Some(verts[i as usize]),
            _ => None,
        };
        if corner_vertex
            .is_some_and(|v| s.limit_points()[v as usize].is_some_and(|l| l.rule == Rule::Dart))
        {
            continue;
        }
        let d = (sample.position.as_dvec3() - expected).length();
        worst = worst.max(d / diag);
        assert!(
            d <= 1e-6 * diag,
            "{file}: face {face} sub {sub} uv {uv:?}: {} vs {expected} ({:e} of the diagonal)",
            sample.position,
            d / diag
        );
        // At a face corner that is an extraordinary vertex the parametric derivatives are
        // 0 or unbounded (the characteristic map scales by λ ≠ ½ per level): both tools
        // return conventions there, so only the positions are compared.
        let corner = (uv[0] == 0.0 || uv[0] == 1.0) && (uv[1] == 0.0 || uv[1] == 1.0)
            || (sub < 0 && uv[0] + uv[1] == 1.0 && uv[0] * uv[1] == 0.0);
        if !n[5].is_nan() && !corner {
            let du = DVec3::new(n[5], n[6], n[7]);
            let dv = DVec3::new(n[8], n[9], n[10]);
            let scale = du.length().max(dv.length()).max(1e-3 * diag);
            assert!(
                (sample.du.as_dvec3() - du).length() <= 1e-4 * scale,
                "{file}: face {face} uv {uv:?}: du {} vs {du}",
                sample.du
            );
            assert!(
                (sample.dv.as_dvec3() - dv).length() <= 1e-4 * scale,
                "{file}: face {face} uv {uv:?}: dv {} vs {dv}",
                sample.dv
            );
        }
    }
    eprintln!("{file}: {count} samples, worst {worst:e} of the diagonal");
}

#[test]
fn every_bfr_reference_matches() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/refs/osd/bfr");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert!(files.len() >= 20);
    for f in files {
        check(&f);
    }
}
