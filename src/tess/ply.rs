//! PLY output of a tessellation (`limn tessellate`): per vertex `x y z nx ny nz face
//! subface u v` (subface −1 where the face is not split), triangles as
//! `vertex_indices` (list uchar int). Binary little-endian by default, ASCII on request.
//! A `comment face_level K` line says which faces `face` names: those of the cage
//! refined K times (0: the cage's own; K > 0 for Doo-Sabin next to semi-sharp
//! features, whose parameters live on its decayed cage, docs/tessellation.md).
//! Written to a temporary file beside the target and renamed, so a reader never sees
//! half a file.

use std::io::{BufWriter, Write};
use std::path::Path;

use crate::geometry::TriMesh;
use crate::{Error, Result};

pub fn write_ply(path: &Path, mesh: &TriMesh, face_level: usize, ascii: bool) -> Result<()> {
    let io = |e: std::io::Error| Error::io(path, e);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    {
        let mut w = BufWriter::new(tmp.as_file_mut());
        write_to(&mut w, mesh, face_level, ascii).map_err(io)?;
        w.flush().map_err(io)?;
    }
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// Writes the PLY to any writer. Normals and surface parameters are written when the
/// mesh has them (tessellations always do); `face_level` as in the module notes.
pub fn write_to(
    w: &mut impl Write,
    mesh: &TriMesh,
    face_level: usize,
    ascii: bool,
) -> std::io::Result<()> {
    let n = mesh.positions.len();
    let normals = mesh.normals.as_ref().filter(|v| v.len() == n);
    let params = mesh.params.as_ref().filter(|v| v.len() == n);
    let format = if ascii {
        "ascii"
    } else {
        "binary_little_endian"
    };
    writeln!(w, "ply\nformat {format} 1.0\ncomment limn tessellation")?;
    writeln!(w, "comment face_level {face_level}")?;
    writeln!(w, "element vertex {n}")?;
    for p in ["x", "y", "z"] {
        writeln!(w, "property float {p}")?;
    }
    if normals.is_some() {
        for p in ["nx", "ny", "nz"] {
            writeln!(w, "property float {p}")?;
        }
    }
    if params.is_some() {
        writeln!(
            w,
            "property int face\nproperty int subface\nproperty float u\nproperty float v"
        )?;
    }
    writeln!(w, "element face {}", mesh.triangles.len())?;
    writeln!(w, "property list uchar int vertex_indices\nend_header")?;
    for i in 0..n {
        let p = mesh.positions[i];
        let normal = normals.map(|v| v[i]);
        let param = params.map(|v| v[i]);
        if ascii {
            write!(w, "{} {} {}", p.x, p.y, p.z)?;
            if let Some(nm) = normal {
                write!(w, " {} {} {}", nm.x, nm.y, nm.z)?;
            }
            if let Some(s) = param {
                let sub = s.subface.map_or(-1, |x| x as i64);
                write!(w, " {} {} {} {}", s.face, sub, s.uv[0], s.uv[1])?;
            }
            writeln!(w)?;
        } else {
            for c in p.to_array() {
                w.write_all(&c.to_le_bytes())?;
            }
            if let Some(nm) = normal {
                for c in nm.to_array() {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
            if let Some(s) = param {
                w.write_all(&(s.face as i32).to_le_bytes())?;
                w.write_all(&s.subface.map_or(-1, |x| x as i32).to_le_bytes())?;
                w.write_all(&s.uv[0].to_le_bytes())?;
                w.write_all(&s.uv[1].to_le_bytes())?;
            }
        }
    }
    for t in &mesh.triangles {
        if ascii {
            writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
        } else {
            w.write_all(&[3u8])?;
            for v in t {
                w.write_all(&(*v as i32).to_le_bytes())?;
            }
        }
    }
    Ok(())
}
