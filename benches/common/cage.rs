//! The benchmark cage shared by benches/subdiv.rs and benches/tess.rs (and, through the
//! OBJ they write, by the OpenSubdiv drivers in benches/osd/): a cube-sphere with a
//! sinusoidal radial displacement, 6·40² = 9600 quads, eight valence-3 extraordinary
//! vertices, a semi-sharp (2.0) crease around the equator and an infinitely sharp one
//! around a northern latitude. Procedural and deterministic: no downloaded data.

use std::collections::HashMap;
use std::fmt::Write;

/// A point of the integer lattice on the cube's surface.
type Lattice = (i32, i32, i32);

/// Quads along each side of each cube face.
pub const GRID: i32 = 40;

/// The cage as OBJ text with `t crease` tags (one tag per crease edge).
pub fn cube_sphere_obj() -> String {
    let g = GRID;
    let mut index: HashMap<(i32, i32, i32), u32> = HashMap::new();
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut vertex = |p: (i32, i32, i32)| -> u32 {
        *index.entry(p).or_insert_with(|| {
            let c = [p.0, p.1, p.2].map(|x| 2.0 * x as f64 / g as f64 - 1.0);
            let len = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            let d = c.map(|x| x / len);
            let r = 1.0 + 0.04 * (5.0 * d[0]).sin() * (4.0 * d[1]).cos() * (3.0 * d[2] + 1.0).sin();
            positions.push(d.map(|x| x * r));
            positions.len() as u32 - 1
        })
    };
    // Each cube face as (origin, step along a, step along b), wound outward.
    let faces: [(Lattice, Lattice, Lattice); 6] = [
        ((g, 0, 0), (0, 1, 0), (0, 0, 1)),
        ((0, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, g, 0), (0, 0, 1), (1, 0, 0)),
        ((0, 0, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, g), (1, 0, 0), (0, 1, 0)),
        ((0, 0, 0), (0, 1, 0), (1, 0, 0)),
    ];
    let mut quads = Vec::new();
    for (o, a, b) in faces {
        let at = |i: i32, j: i32| {
            (
                o.0 + i * a.0 + j * b.0,
                o.1 + i * a.1 + j * b.1,
                o.2 + i * a.2 + j * b.2,
            )
        };
        for j in 0..g {
            for i in 0..g {
                quads.push([
                    vertex(at(i, j)),
                    vertex(at(i + 1, j)),
                    vertex(at(i + 1, j + 1)),
                    vertex(at(i, j + 1)),
                ]);
            }
        }
    }
    // Crease edges: the lattice loops z = g/2 (semi-sharp) and z = 3g/4 (infinitely sharp).
    let mut creases = Vec::new();
    for q in &quads {
        for k in 0..4 {
            let (a, b) = (q[k], q[(k + 1) % 4]);
            if a > b {
                continue; // each interior edge once (both windings appear)
            }
            creases.push((a, b));
        }
    }
    let lattice: Vec<(i32, i32, i32)> = {
        let mut l = vec![(0, 0, 0); positions.len()];
        for (p, &i) in &index {
            l[i as usize] = *p;
        }
        l
    };
    let mut out = String::new();
    writeln!(
        out,
        "# limn benchmark cage: displaced cube-sphere, {} quads",
        quads.len()
    )
    .unwrap();
    for p in &positions {
        writeln!(out, "v {:.17} {:.17} {:.17}", p[0], p[1], p[2]).unwrap();
    }
    for q in &quads {
        writeln!(out, "f {} {} {} {}", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1).unwrap();
    }
    for (a, b) in creases {
        let (pa, pb) = (lattice[a as usize], lattice[b as usize]);
        if pa.2 != pb.2 {
            continue;
        }
        let sharpness = if pa.2 == g / 2 {
            2.0
        } else if pa.2 == 3 * g / 4 {
            10.0
        } else {
            continue;
        };
        writeln!(out, "t crease 2/1/0 {a} {b} {sharpness}").unwrap();
    }
    out
}
