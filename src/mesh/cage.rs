//! The polygon control cage: positions and polygons (compact offsets + indices).

use std::path::Path;

use glam::Vec3;

use crate::{Error, Result};

use super::tags::Tags;

/// A polygon control mesh. Faces are stored compactly: face `f` is
/// `indices[offsets[f]..offsets[f + 1]]`, in winding order (counter-clockwise seen from
/// outside); edge i of a face runs from its vertex i to vertex i+1.
#[derive(Clone, Debug, PartialEq)]
pub struct Cage {
    pub positions: Vec<Vec3>,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    /// The file (or scene key) the cage came from; every error names it.
    pub source: String,
}

impl Cage {
    /// Read a cage and its `t` tags from an OBJ file (see [`super::obj`]).
    pub fn from_obj(path: impl AsRef<Path>) -> Result<(Cage, Tags)> {
        super::obj::read_obj(path.as_ref())
    }

    /// Build a cage from inline data (a scene file). Checks indices and coordinates.
    pub fn from_inline(
        source: impl Into<String>,
        positions: &[[f32; 3]],
        faces: &[Vec<u32>],
    ) -> Result<Cage> {
        let source = source.into();
        let mut offsets = Vec::with_capacity(faces.len() + 1);
        let mut indices = Vec::new();
        offsets.push(0);
        for face in faces {
            indices.extend_from_slice(face);
            offsets.push(indices.len() as u32);
        }
        let cage = Cage {
            positions: positions.iter().map(|p| Vec3::from_array(*p)).collect(),
            offsets,
            indices,
            source,
        };
        cage.check()?;
        Ok(cage)
    }

    /// Build from already compact arrays (used by refinement and the OBJ reader).
    pub fn from_parts(
        source: impl Into<String>,
        positions: Vec<Vec3>,
        offsets: Vec<u32>,
        indices: Vec<u32>,
    ) -> Result<Cage> {
        let cage = Cage {
            positions,
            offsets,
            indices,
            source: source.into(),
        };
        cage.check()?;
        Ok(cage)
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn face_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The vertex ids of face `f` in winding order.
    pub fn face(&self, f: usize) -> &[u32] {
        &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize]
    }

    pub fn faces(&self) -> impl Iterator<Item = &[u32]> + '_ {
        (0..self.face_count()).map(move |f| self.face(f))
    }

    pub fn face_offsets(&self) -> &[u32] {
        &self.offsets
    }

    pub fn face_indices(&self) -> &[u32] {
        &self.indices
    }

    /// Axis-aligned bounds of the positions (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }

    /// Per-face checks that need no adjacency: face size, index range, repeated vertex,
    /// finite coordinates. Manifoldness and winding are checked by `Topology::new`.
    fn check(&self) -> Result<()> {
        if self.offsets.first() != Some(&0)
            || self.offsets.last().copied() != Some(self.indices.len() as u32)
            || self.offsets.windows(2).any(|w| w[0] > w[1])
        {
            return Err(Error::cage(&self.source, "faces", "malformed face offsets"));
        }
        for (v, p) in self.positions.iter().enumerate() {
            if !p.is_finite() {
                return Err(Error::cage(
                    &self.source,
                    format!("vertex {v}"),
                    format!("coordinate is not finite: ({}, {}, {})", p.x, p.y, p.z),
                ));
            }
        }
        let n = self.positions.len();
        for f in 0..self.face_count() {
            let face = self.face(f);
            if face.len() < 3 {
                return Err(Error::cage(
                    &self.source,
                    format!("face {f}"),
                    format!(
                        "degenerate face with {} vertices (need at least 3)",
                        face.len()
                    ),
                ));
            }
            for (i, &v) in face.iter().enumerate() {
                if v as usize >= n {
                    return Err(Error::cage(
                        &self.source,
                        format!("face {f}"),
                        format!("vertex index {v} out of range (cage has {n} vertices)"),
                    ));
                }
                if face[..i].contains(&v) {
                    return Err(Error::cage(
                        &self.source,
                        format!("face {f}"),
                        format!("vertex {v} appears twice"),
                    ));
                }
            }
        }
        Ok(())
    }
}
