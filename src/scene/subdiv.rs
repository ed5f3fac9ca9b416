//! `subdiv` objects: cage + tags from the scene file → subdivision surface → triangles.

use glam::Affine3A;

use super::format::{SubdivDesc, TessellationDesc};
use super::load::SceneFile;
use crate::geometry::{Camera, TriMesh};
use crate::{Error, Result};

pub fn tessellate_object(
    _file: &SceneFile,
    _index: usize,
    _desc: &SubdivDesc,
    _defaults: &TessellationDesc,
    _world_from_object: &Affine3A,
    _camera: &Camera,
) -> Result<TriMesh> {
    Err(Error::Internal(
        "subdivision objects are being integrated".into(),
    ))
}
