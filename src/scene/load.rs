//! Reading a scene file: TOML → [`SceneDesc`] with errors that name file, line, column
//! and key; then validation of values serde cannot check (finite numbers, references).

use std::path::{Path, PathBuf};

use super::format::*;
use crate::{Error, Result};

/// The default scene, embedded so `limn render` works with no file at all.
pub const SHOWCASE_TOML: &str = include_str!("../../scenes/showcase.toml");

/// A parsed and validated scene description, with the folder its paths resolve from.
#[derive(Clone, Debug)]
pub struct SceneFile {
    /// Shown in messages: the path, or `<embedded showcase>`.
    pub name: String,
    /// Relative paths in the scene resolve against this folder.
    pub base_dir: PathBuf,
    pub desc: SceneDesc,
    /// The TOML text, kept to locate keys in later error messages.
    source: String,
}

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq)]
pub enum KeySeg {
    Key(String),
    Index(usize),
}

impl SceneFile {
    /// Read and validate a scene file.
    pub fn load(path: &Path) -> Result<SceneFile> {
        let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let base_dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::parse(&source, &path.display().to_string(), base_dir)
    }

    /// The embedded showcase scene.
    pub fn showcase() -> SceneFile {
        Self::parse(SHOWCASE_TOML, "<embedded showcase>", PathBuf::from("."))
            .expect("the embedded showcase scene is valid")
    }

    /// Parse scene text. `name` is used in messages.
    pub fn parse(source: &str, name: &str, base_dir: PathBuf) -> Result<SceneFile> {
        let de = toml::Deserializer::new(source);
        let desc: SceneDesc = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = display_path(e.path());
            let inner = e.into_inner();
            let location = match inner.span() {
                Some(span) => format!("{name}:{}", line_col(source, span.start)),
                None => name.to_string(),
            };
            Error::Scene {
                location,
                key: if key.is_empty() {
                    "(top level)".into()
                } else {
                    key
                },
                message: inner.message().trim().to_string(),
            }
        })?;
        let file = SceneFile {
            name: name.to_string(),
            base_dir,
            desc,
            source: source.to_string(),
        };
        file.validate()?;
        Ok(file)
    }

    /// Resolve a path from the scene file against its folder.
    pub fn resolve(&self, path: &Path) -> PathBuf {
        if path.is_absolute() {
            path.to_path_buf()
        } else {
            self.base_dir.join(path)
        }
    }

    /// An error about the value at `path`, located at its line and column when found.
    pub fn error_at(&self, path: &[KeySeg], message: impl Into<String>) -> Error {
        let location = match locate(&self.source, path) {
            Some(offset) => format!("{}:{}", self.name, line_col(&self.source, offset)),
            None => self.name.clone(),
        };
        Error::Scene {
            location,
            key: key_path_string(path),
            message: message.into(),
        }
    }

    /// Check the values serde cannot (finite numbers, references, ranges). Run by
    /// [`SceneFile::parse`]; run it again after changing `desc` in code.
    pub fn validate(&self) -> Result<()> {
        let d = &self.desc;
        let k = |s: &str| KeySeg::Key(s.to_string());
        let check_vec = |path: &[KeySeg], v: &[f32]| -> Result<()> {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(self.error_at(path, "must be finite (no nan or inf)"))
            }
        };
        let check_color = |path: &[KeySeg], c: &ColorDesc| -> Result<()> {
            let rgb = c.rgb();
            if rgb.iter().all(|x| x.is_finite() && *x >= 0.0) {
                Ok(())
            } else {
                Err(self.error_at(path, "colour components must be finite and ≥ 0"))
            }
        };

        // Camera.
        let cam = &d.camera;
        check_vec(&[k("camera"), k("position")], &cam.position)?;
        check_vec(&[k("camera"), k("look_at")], &cam.look_at)?;
        check_vec(&[k("camera"), k("up")], &cam.up)?;
        let view = glam::Vec3::from(cam.look_at) - glam::Vec3::from(cam.position);
        if view.length_squared() == 0.0 {
            return Err(self.error_at(
                &[k("camera"), k("look_at")],
                "must differ from camera.position",
            ));
        }
        if view
            .normalize()
            .cross(glam::Vec3::from(cam.up))
            .length_squared()
            < 1e-12
        {
            return Err(self.error_at(
                &[k("camera"), k("up")],
                "must not be parallel to the view direction",
            ));
        }
        if !(cam.fov > 0.0 && cam.fov < 180.0) {
            return Err(self.error_at(&[k("camera"), k("fov")], "must be in (0, 180) degrees"));
        }
        if !(cam.aperture_radius.is_finite() && cam.aperture_radius >= 0.0) {
            return Err(self.error_at(&[k("camera"), k("aperture_radius")], "must be ≥ 0"));
        }
        if let Some(f) = cam.focus_distance {
            if !(f.is_finite() && f > 0.0) {
                return Err(self.error_at(&[k("camera"), k("focus_distance")], "must be > 0"));
            }
        }

        // Film.
        let film = &d.film;
        validate_resolution(film.width, film.height)
            .map_err(|m| self.error_at(&[k("film"), k("width")], m))?;
        if film.spp == 0 {
            return Err(self.error_at(&[k("film"), k("spp")], "must be at least 1"));
        }
        if !film.exposure.is_finite() {
            return Err(self.error_at(&[k("film"), k("exposure")], "must be finite"));
        }
        if film.png_bit_depth != 8 && film.png_bit_depth != 16 {
            return Err(self.error_at(&[k("film"), k("png_bit_depth")], "must be 8 or 16"));
        }

        // Tessellation defaults.
        self.validate_tessellation(&[k("tessellation")], &d.tessellation)?;

        // Materials.
        for (name, m) in &d.materials {
            let base = [k("materials"), k(name)];
            check_color(&[base[0].clone(), base[1].clone(), k("color")], &m.color)?;
            if m.color.rgb().iter().any(|&c| c > 1.0) {
                return Err(self.error_at(
                    &[base[0].clone(), base[1].clone(), k("color")],
                    "reflectance must be ≤ 1 (energy conservation)",
                ));
            }
            if let Some(e) = &m.emission {
                check_color(&[base[0].clone(), base[1].clone(), k("emission")], e)?;
            }
        }

        // Lights.
        for (i, light) in d.lights.iter().enumerate() {
            let at = |key: &str| [k("lights"), KeySeg::Index(i), k(key)];
            match light {
                LightDesc::Directional {
                    direction,
                    irradiance,
                } => {
                    check_vec(&at("direction"), direction)?;
                    if glam::Vec3::from(*direction).length_squared() == 0.0 {
                        return Err(self.error_at(&at("direction"), "must not be zero"));
                    }
                    check_color(&at("irradiance"), irradiance)?;
                }
                LightDesc::Point {
                    position,
                    intensity,
                } => {
                    check_vec(&at("position"), position)?;
                    check_color(&at("intensity"), intensity)?;
                }
                LightDesc::Environment {
                    radiance,
                    file,
                    scale,
                    rotate,
                } => {
                    match (radiance, file) {
                        (Some(_), Some(_)) => {
                            return Err(self.error_at(
                                &at("file"),
                                "give either `radiance` or `file`, not both",
                            ))
                        }
                        (None, None) => {
                            return Err(self.error_at(
                                &[k("lights"), KeySeg::Index(i)],
                                "an environment light needs `radiance` or `file`",
                            ))
                        }
                        _ => {}
                    }
                    if let Some(r) = radiance {
                        check_color(&at("radiance"), r)?;
                    }
                    if !(scale.is_finite() && *scale >= 0.0) {
                        return Err(self.error_at(&at("scale"), "must be finite and ≥ 0"));
                    }
                    check_vec(&at("rotate"), &[*rotate])?;
                }
            }
        }

        // Objects.
        for (i, obj) in d.objects.iter().enumerate() {
            let at = |key: &str| vec![k("objects"), KeySeg::Index(i), k(key)];
            let (material, file, positions, faces, transform) = match obj {
                ObjectDesc::Mesh(m) => (&m.material, &m.file, &m.positions, &m.faces, &m.transform),
                ObjectDesc::Subdiv(s) => {
                    (&s.material, &s.file, &s.positions, &s.faces, &s.transform)
                }
            };
            if let Some(name) = material {
                if !d.materials.contains_key(name) {
                    let known: Vec<&str> = d.materials.keys().map(String::as_str).collect();
                    return Err(self.error_at(
                        &at("material"),
                        format!(
                            "unknown material `{name}` (defined: {})",
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    ));
                }
            }
            match (file, positions, faces) {
                (Some(_), None, None) => {}
                (None, Some(p), Some(_)) => {
                    for (vi, v) in p.iter().enumerate() {
                        if !v.iter().all(|x| x.is_finite()) {
                            let mut path = at("positions");
                            path.push(KeySeg::Index(vi));
                            return Err(self.error_at(
                                &path,
                                format!("vertex {vi} has a non-finite coordinate"),
                            ));
                        }
                    }
                }
                (Some(_), _, _) => {
                    return Err(self.error_at(
                        &at("file"),
                        "give either `file` or inline `positions` + `faces`, not both",
                    ))
                }
                _ => {
                    return Err(self.error_at(
                        &[k("objects"), KeySeg::Index(i)],
                        "needs a `file`, or both `positions` and `faces`",
                    ))
                }
            }
            if let Some(t) = transform.translate {
                check_vec(
                    &[
                        k("objects"),
                        KeySeg::Index(i),
                        k("transform"),
                        k("translate"),
                    ],
                    &t,
                )?;
            }
            if let Some(r) = transform.rotate {
                check_vec(
                    &[k("objects"), KeySeg::Index(i), k("transform"), k("rotate")],
                    &r,
                )?;
            }
            if let Some(s) = transform.scale {
                let v = match s {
                    ScaleDesc::Uniform(s) => [s; 3],
                    ScaleDesc::PerAxis(v) => v,
                };
                if !v.iter().all(|x| x.is_finite() && *x != 0.0) {
                    return Err(self.error_at(
                        &[k("objects"), KeySeg::Index(i), k("transform"), k("scale")],
                        "must be finite and non-zero",
                    ));
                }
            }
            if let ObjectDesc::Subdiv(s) = obj {
                self.validate_subdiv(i, s)?;
            }
        }
        Ok(())
    }

    fn validate_tessellation(&self, base: &[KeySeg], t: &TessellationDesc) -> Result<()> {
        let at = |key: &str| {
            let mut p = base.to_vec();
            p.push(KeySeg::Key(key.to_string()));
            p
        };
        if let Some(r) = t.dicing_rate {
            if !(r.is_finite() && r > 0.0) {
                return Err(self.error_at(&at("dicing_rate"), "must be > 0 pixels"));
            }
        }
        if let Some(l) = t.max_level {
            if l > 12 {
                return Err(self.error_at(&at("max_level"), "must be ≤ 12"));
            }
        }
        if let Some(o) = t.offscreen {
            if !(o.is_finite() && o >= 1.0) {
                return Err(self.error_at(&at("offscreen"), "must be ≥ 1"));
            }
        }
        if let Some(l) = t.level {
            if l > 8 {
                return Err(self.error_at(
                    &at("level"),
                    "must be ≤ 8 (each level multiplies the face count by 4)",
                ));
            }
        }
        Ok(())
    }

    fn validate_subdiv(&self, i: usize, s: &SubdivDesc) -> Result<()> {
        let k = |s: &str| KeySeg::Key(s.to_string());
        let at = |key: &str| vec![k("objects"), KeySeg::Index(i), k(key)];
        const SCHEMES: [&str; 5] = [
            "catmull-clark",
            "loop",
            "doo-sabin",
            "butterfly",
            "bilinear",
        ];
        if !SCHEMES.contains(&s.scheme.as_str()) {
            return Err(self.error_at(
                &at("scheme"),
                format!(
                    "unknown scheme `{}` (one of {})",
                    s.scheme,
                    SCHEMES.join(", ")
                ),
            ));
        }
        const BOUNDARIES: [&str; 3] = ["none", "edge-only", "edge-and-corner"];
        if let Some(b) = &s.boundary {
            if !BOUNDARIES.contains(&b.as_str()) {
                return Err(self.error_at(
                    &at("boundary"),
                    format!(
                        "unknown boundary mode `{b}` (one of {})",
                        BOUNDARIES.join(", ")
                    ),
                ));
            }
        }
        if let Some(c) = &s.crease_method {
            if c != "uniform" && c != "chaikin" {
                return Err(self.error_at(
                    &at("crease_method"),
                    format!("unknown crease method `{c}` (uniform or chaikin)"),
                ));
            }
        }
        if let Some(w) = &s.loop_weights {
            if w != "loop" && w != "warren" {
                return Err(self.error_at(
                    &at("loop_weights"),
                    format!("unknown Loop weights `{w}` (loop or warren)"),
                ));
            }
        }
        if let Some(t) = s.tension {
            if !(t.is_finite() && (0.0..=0.25).contains(&t)) {
                return Err(self.error_at(&at("tension"), "must be in [0, 1/4]"));
            }
        }
        for (ci, c) in s.creases.iter().enumerate() {
            let mut path = at("creases");
            path.push(KeySeg::Index(ci));
            if c.vertices.len() < 2 {
                path.push(k("vertices"));
                return Err(self.error_at(&path, "a crease needs at least two vertices"));
            }
            if !valid_sharpness(c.sharpness) {
                path.push(k("sharpness"));
                return Err(self.error_at(
                    &path,
                    format!("sharpness {} must be ≥ 0 (or inf)", c.sharpness),
                ));
            }
        }
        for (ci, c) in s.corners.iter().enumerate() {
            if !valid_sharpness(c.sharpness) {
                let mut path = at("corners");
                path.push(KeySeg::Index(ci));
                path.push(k("sharpness"));
                return Err(self.error_at(
                    &path,
                    format!("sharpness {} must be ≥ 0 (or inf)", c.sharpness),
                ));
            }
        }
        self.validate_tessellation(&at("tessellation"), &s.tessellation)
    }
}

fn valid_sharpness(s: f32) -> bool {
    !s.is_nan() && s >= 0.0
}

/// Width and height must be positive and the image not absurdly large.
pub fn validate_resolution(width: u32, height: u32) -> std::result::Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("resolution {width}x{height} must be at least 1x1"));
    }
    if (width as u64) * (height as u64) > 1 << 28 {
        return Err(format!(
            "resolution {width}x{height} is larger than 2^28 pixels"
        ));
    }
    Ok(())
}

fn display_path(path: &serde_path_to_error::Path) -> String {
    let s = path.to_string();
    if s == "." {
        String::new()
    } else {
        s
    }
}

fn key_path_string(path: &[KeySeg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            KeySeg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            KeySeg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// `line:column` (1-based) of a byte offset.
fn line_col(source: &str, offset: usize) -> String {
    let offset = offset.min(source.len());
    let before = &source[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("{line}:{col}")
}

/// Byte offset of the value (or table) at `path` in the TOML text.
fn locate(source: &str, path: &[KeySeg]) -> Option<usize> {
    let doc = toml_edit::ImDocument::parse(source).ok()?;
    let mut item: &toml_edit::Item = doc.as_item();
    let mut last_span = None;
    for seg in path {
        let next = match seg {
            KeySeg::Key(key) => item.get(key.as_str()),
            KeySeg::Index(i) => item.get(*i),
        };
        match next {
            Some(n) => {
                item = n;
                if let Some(span) = item.span() {
                    last_span = Some(span);
                }
            }
            None => break,
        }
    }
    last_span.map(|s| s.start)
}
