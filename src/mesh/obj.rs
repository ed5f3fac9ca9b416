//! OBJ cages with OpenSubdiv / RenderMan `t` tags.
//!
//! We read `v` and `f` ourselves instead of through tobj: tobj re-indexes vertices in
//! order of first use and drops unused ones, but `t` tags and `limn subdiv limit` refer
//! to vertices by their position in the file. Everything else (`vt`, `vn`, `g`, `o`,
//! `s`, `usemtl`, `mtllib`, `l`, `p`) is accepted and ignored. Errors name file and line.
//!
//! Tags (0-based indices, `t name nints/nfloats/nstrings ints… floats… strings…`):
//! `t crease N/1/0 v0 … vN-1 s`, `t corner K/K/0 v… s…`, `t hole K/0/0 f…`,
//! `t interpolateboundary 1/0/0 n` (RenderMan: 0 none, 1 edge-and-corner, 2 edge-only),
//! `t creasemethod 0/0/1 uniform|chaikin`. OpenSubdiv's shape files also write
//! `t facevaryinginterpolateboundary` and `t smoothtriangles`; those do not change the
//! vertex limit surface here and are accepted and ignored.

use std::path::Path;

use glam::Vec3;

use super::cage::Cage;
use super::tags::{check_sharpness, BoundaryMode, Tags};
use crate::{Error, Result};

pub fn read_obj(path: &Path) -> Result<(Cage, Tags)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_obj(&path.display().to_string(), &text)
}

/// Parse OBJ text; `source` names it in errors.
pub fn parse_obj(source: &str, text: &str) -> Result<(Cage, Tags)> {
    let mut positions = Vec::new();
    let mut offsets = vec![0u32];
    let mut indices = Vec::new();
    let mut tags = Tags::default();
    let err = |line: usize, msg: String| Error::cage(source, format!("line {line}"), msg);

    for (number, raw) in text.lines().enumerate() {
        let line_no = number + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let mut p = [0.0f32; 3];
                for c in &mut p {
                    let w = words
                        .next()
                        .ok_or_else(|| err(line_no, "vertex needs 3 coordinates".into()))?;
                    *c = w
                        .parse()
                        .map_err(|_| err(line_no, format!("bad coordinate `{w}`")))?;
                    if !c.is_finite() {
                        return Err(err(line_no, format!("coordinate `{w}` is not finite")));
                    }
                }
                positions.push(Vec3::from_array(p));
            }
            "f" => {
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let i: i64 = first
                        .parse()
                        .map_err(|_| err(line_no, format!("bad vertex reference `{w}`")))?;
                    // OBJ is 1-based; negative indices count back from the last vertex.
                    let index = if i > 0 {
                        i - 1
                    } else if i < 0 {
                        positions.len() as i64 + i
                    } else {
                        return Err(err(line_no, "vertex index 0 (OBJ is 1-based)".into()));
                    };
                    if index < 0 || index >= positions.len() as i64 {
                        return Err(err(
                            line_no,
                            format!(
                                "vertex index {i} out of range ({} vertices so far)",
                                positions.len()
                            ),
                        ));
                    }
                    indices.push(index as u32);
                }
                offsets.push(indices.len() as u32);
                let f = offsets.len() - 2;
                let face = &indices[offsets[f] as usize..];
                if face.len() < 3 {
                    return Err(err(
                        line_no,
                        format!("face {f} has {} vertices (need at least 3)", face.len()),
                    ));
                }
            }
            "t" => parse_tag(line_no, &mut words, &mut tags).map_err(|m| err(line_no, m))?,
            _ => {}
        }
    }
    let cage = Cage::from_parts(source, positions, offsets, indices)?;
    Ok((cage, tags))
}

fn parse_tag<'a>(
    line: usize,
    words: &mut impl Iterator<Item = &'a str>,
    tags: &mut Tags,
) -> std::result::Result<(), String> {
    let name = words.next().ok_or("tag without a name")?;
    let counts = words
        .next()
        .ok_or_else(|| format!("tag `{name}` without counts"))?;
    let counts: Vec<usize> = counts
        .split('/')
        .map(|c| c.parse::<usize>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("bad tag counts `{counts}` (expected ints/floats/strings)"))?;
    let [ni, nf, ns] = counts[..] else {
        return Err(format!(
            "bad tag counts for `{name}` (expected ints/floats/strings)"
        ));
    };
    let rest: Vec<&str> = words.collect();
    if rest.len() != ni + nf + ns {
        return Err(format!(
            "tag `{name}` declares {ni}/{nf}/{ns} arguments but has {}",
            rest.len()
        ));
    }
    let ints = rest[..ni]
        .iter()
        .map(|w| {
            w.parse::<i64>()
                .map_err(|_| format!("bad integer `{w}` in tag `{name}`"))
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let floats = rest[ni..ni + nf]
        .iter()
        .map(|w| parse_sharpness(w).ok_or_else(|| format!("bad number `{w}` in tag `{name}`")))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let strings = &rest[ni + nf..];
    let index = |i: i64| -> std::result::Result<u32, String> {
        u32::try_from(i).map_err(|_| format!("negative index {i} in tag `{name}`"))
    };
    let origin = format!("line {line}");
    match name {
        "crease" => {
            if ni < 2 || nf == 0 {
                return Err("crease needs at least 2 vertices and a sharpness".into());
            }
            // RenderMan allows one sharpness per chain (or per edge); OpenSubdiv uses the
            // first for the whole chain when only one is given.
            let vertices = ints
                .iter()
                .map(|&i| index(i))
                .collect::<std::result::Result<Vec<_>, _>>()?;
            if nf == 1 {
                check_sharpness(floats[0])?;
                tags.add_crease(vertices, floats[0], origin);
            } else if nf == ni - 1 {
                for (k, s) in floats.iter().enumerate() {
                    check_sharpness(*s)?;
                    tags.add_crease(vertices[k..k + 2].to_vec(), *s, origin.clone());
                }
            } else {
                return Err(format!(
                    "crease with {ni} vertices needs 1 or {} sharpness values",
                    ni - 1
                ));
            }
        }
        "corner" => {
            if ni == 0 || (nf != 1 && nf != ni) {
                return Err("corner needs vertices and 1 or one-per-vertex sharpness".into());
            }
            for (k, &v) in ints.iter().enumerate() {
                let s = if nf == 1 { floats[0] } else { floats[k] };
                check_sharpness(s)?;
                tags.add_corner(index(v)?, s, origin.clone());
            }
        }
        "hole" => {
            for &f in &ints {
                tags.add_hole(index(f)?, origin.clone());
            }
        }
        "interpolateboundary" => {
            let &[n] = &ints[..] else {
                return Err("interpolateboundary needs one integer".into());
            };
            tags.boundary = Some(BoundaryMode::from_renderman(n).ok_or_else(|| {
                format!("interpolateboundary {n}: expected 0 (none), 1 (edge-and-corner) or 2 (edge-only)")
            })?);
        }
        "creasemethod" => {
            let &[method] = strings else {
                return Err("creasemethod needs one string".into());
            };
            // OpenSubdiv's shape files write `normal` for the uniform method.
            let method = if method == "normal" {
                "uniform"
            } else {
                method
            };
            tags.crease_method = Some(method.parse()?);
        }
        "facevaryinginterpolateboundary" | "smoothtriangles" => {}
        _ => return Err(format!("unknown tag `{name}`")),
    }
    Ok(())
}

/// A number, with `inf`/`infinity` accepted (infinitely sharp).
fn parse_sharpness(word: &str) -> Option<f32> {
    match word.to_ascii_lowercase().trim_start_matches('+') {
        "inf" | "infinity" => Some(f32::INFINITY),
        w => w.parse().ok(),
    }
}
