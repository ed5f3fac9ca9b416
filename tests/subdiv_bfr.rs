//! Exact evaluation against OpenSubdiv's Bfr (refs/osd/bfr, made by refs/osd/generate.sh)
//! at fixed (u, v) on every face, to 1e-6 of the bounding-box diagonal.

use glam::DVec3;
use limn::mesh::Cage;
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
        let d = (sample.position.as_dvec3() - expected).length();
        worst = worst.max(d / diag);
        assert!(
            d <= 1e-6 * diag,
            "{file}: face {face} sub {sub} uv {uv:?}: {} vs {expected} ({:e} of the diagonal)",
            sample.position,
            d / diag
        );
        if !n[5].is_nan() {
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
