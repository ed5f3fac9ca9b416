//! The PLY writer, read back with an independent minimal PLY parser.

use glam::Vec3;
use limn::geometry::{Camera, SurfaceParam, TriMesh};
use limn::tess::ply::write_ply;
use limn::tess::test_surfaces::{PolygonCage, SphereSurface};
use limn::tess::{tessellate, TessOptions};

mod tess_support;

/// Header lines and the byte offset where the body starts.
fn header(bytes: &[u8]) -> (Vec<String>, usize) {
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .expect("end_header")
        + 11;
    let text = std::str::from_utf8(&bytes[..end]).unwrap();
    (text.lines().map(str::to_owned).collect(), end)
}

struct Read {
    /// x y z nx ny nz (floats), face subface (ints), u v (floats) per vertex.
    floats: Vec<[f32; 8]>,
    ints: Vec<[i32; 2]>,
    triangles: Vec<[i32; 3]>,
}

fn count(lines: &[String], element: &str) -> usize {
    let prefix = format!("element {element} ");
    lines
        .iter()
        .find_map(|l| l.strip_prefix(&prefix))
        .unwrap()
        .parse()
        .unwrap()
}

fn read_binary(bytes: &[u8]) -> Read {
    let (lines, mut at) = header(bytes);
    assert_eq!(lines[1], "format binary_little_endian 1.0");
    let (nv, nf) = (count(&lines, "vertex"), count(&lines, "face"));
    let mut take4 = || {
        let b: [u8; 4] = bytes[at..at + 4].try_into().unwrap();
        at += 4;
        b
    };
    let mut r = Read {
        floats: vec![],
        ints: vec![],
        triangles: vec![],
    };
    for _ in 0..nv {
        let mut f = [0f32; 8];
        for x in f.iter_mut().take(6) {
            *x = f32::from_le_bytes(take4());
        }
        let ints = [i32::from_le_bytes(take4()), i32::from_le_bytes(take4())];
        f[6] = f32::from_le_bytes(take4());
        f[7] = f32::from_le_bytes(take4());
        r.floats.push(f);
        r.ints.push(ints);
    }
    for _ in 0..nf {
        assert_eq!(bytes[at], 3);
        at += 1;
        let mut take = || {
            let v = i32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
            at += 4;
            v
        };
        r.triangles.push([take(), take(), take()]);
    }
    assert_eq!(at, bytes.len(), "trailing bytes");
    r
}

fn read_ascii(bytes: &[u8]) -> Read {
    let (lines, at) = header(bytes);
    assert_eq!(lines[1], "format ascii 1.0");
    let (nv, nf) = (count(&lines, "vertex"), count(&lines, "face"));
    let body = std::str::from_utf8(&bytes[at..]).unwrap();
    let mut rows = body.lines();
    let mut r = Read {
        floats: vec![],
        ints: vec![],
        triangles: vec![],
    };
    for _ in 0..nv {
        let w: Vec<&str> = rows.next().unwrap().split(' ').collect();
        assert_eq!(w.len(), 10);
        let f = |i: usize| w[i].parse::<f32>().unwrap();
        r.floats
            .push([f(0), f(1), f(2), f(3), f(4), f(5), f(8), f(9)]);
        r.ints.push([w[6].parse().unwrap(), w[7].parse().unwrap()]);
    }
    for _ in 0..nf {
        let w: Vec<i32> = rows
            .next()
            .unwrap()
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(w[0], 3);
        r.triangles.push([w[1], w[2], w[3]]);
    }
    assert!(rows.next().is_none());
    r
}

fn mesh() -> TriMesh {
    let surface = SphereSurface {
        cage: PolygonCage::capped_prism(),
        radius: 1.0,
    };
    let camera = Camera::look_at(Vec3::new(0.0, -4.0, 1.0), Vec3::ZERO, Vec3::Z, 40.0, 32, 32);
    tessellate(&surface, &TessOptions::screen_space(camera))
        .unwrap()
        .mesh
}

fn compare(mesh: &TriMesh, r: &Read) {
    let normals = mesh.normals.as_ref().unwrap();
    let params: &[SurfaceParam] = mesh.params.as_ref().unwrap();
    assert_eq!(r.floats.len(), mesh.positions.len());
    let mut split = 0;
    for i in 0..mesh.positions.len() {
        let (p, n, s) = (mesh.positions[i], normals[i], params[i]);
        // Rust's float Display round-trips exactly, so ASCII compares bit for bit too.
        assert_eq!(
            r.floats[i],
            [p.x, p.y, p.z, n.x, n.y, n.z, s.uv[0], s.uv[1]]
        );
        assert_eq!(r.ints[i][0], s.face as i32);
        assert_eq!(r.ints[i][1], s.subface.map_or(-1, |x| x as i32));
        split += s.subface.is_some() as usize;
    }
    assert!(
        split > 0 && split < mesh.positions.len(),
        "both split and unsplit faces"
    );
    let tris: Vec<[i32; 3]> = mesh.triangles.iter().map(|t| t.map(|v| v as i32)).collect();
    assert_eq!(r.triangles, tris);
}

#[test]
fn binary_and_ascii_ply_round_trip() {
    let mesh = mesh();
    let dir = tempfile::tempdir().unwrap();
    for ascii in [false, true] {
        let path = dir.path().join(if ascii { "a.ply" } else { "b.ply" });
        write_ply(&path, &mesh, 0, ascii).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let (lines, _) = header(&bytes);
        let props: Vec<&str> = lines
            .iter()
            .filter_map(|l| l.strip_prefix("property "))
            .collect();
        assert_eq!(props, tess_support::PLY_PROPERTIES);
        let read = if ascii {
            read_ascii(&bytes)
        } else {
            read_binary(&bytes)
        };
        compare(&mesh, &read);
    }
    // Only the two finished files: the temporary file was renamed, not left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn unwritable_path_is_an_error_naming_it() {
    let path = std::path::Path::new("/nonexistent-dir-limn/x.ply");
    let err = write_ply(path, &mesh(), 0, false).unwrap_err();
    assert!(
        err.to_string().contains("/nonexistent-dir-limn/x.ply"),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
}
