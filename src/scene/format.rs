//! The scene file format (TOML), as serde structs. The doc comment on each field is the
//! documentation of its key; docs/scene-format.md is kept next to these structs (a test
//! checks that every key here is documented there). Unknown keys are errors.
//!
//! Units: lengths in scene units, angles in degrees, colours linear RGB, radiance in
//! W·sr⁻¹·m⁻², irradiance in W·m⁻², point-light intensity in W·sr⁻¹.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Deserialize;

/// A colour: either one number (grey) or `[r, g, b]`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum ColorDesc {
    Grey(f32),
    Rgb([f32; 3]),
}

impl ColorDesc {
    pub fn rgb(self) -> [f32; 3] {
        match self {
            ColorDesc::Grey(g) => [g; 3],
            ColorDesc::Rgb(c) => c,
        }
    }
}

/// A scale: one number (uniform) or `[sx, sy, sz]`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum ScaleDesc {
    Uniform(f32),
    PerAxis([f32; 3]),
}

/// The whole scene file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    /// The camera.
    #[serde(default)]
    pub camera: CameraDesc,
    /// Image size, sampling and output settings.
    #[serde(default)]
    pub film: FilmDesc,
    /// How light transport is computed.
    #[serde(default)]
    pub integrator: IntegratorDesc,
    /// Scene-wide tessellation defaults; every `subdiv` object may override them.
    #[serde(default)]
    pub tessellation: TessellationDesc,
    /// Named materials, `[materials.NAME]`. Objects refer to them by name.
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialDesc>,
    /// Lights, `[[lights]]`. Emissive materials are area lights in addition to these.
    #[serde(default)]
    pub lights: Vec<LightDesc>,
    /// Objects, `[[objects]]`.
    #[serde(default)]
    pub objects: Vec<ObjectDesc>,
}

/// `[camera]`: a right-handed perspective camera, optionally with a thin lens.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDesc {
    /// Eye position. Default `[0, 0, 5]`.
    #[serde(default = "default_camera_position")]
    pub position: [f32; 3],
    /// The point looked at. Default `[0, 0, 0]`.
    #[serde(default)]
    pub look_at: [f32; 3],
    /// The up direction. Default `[0, 1, 0]`.
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    /// Vertical field of view in degrees, in (0, 180). Default 40.
    #[serde(default = "default_fov")]
    pub fov: f32,
    /// Lens radius (half the aperture diameter) in scene units; 0 is a pinhole. Default 0.
    #[serde(default)]
    pub aperture_radius: f32,
    /// Distance to the plane in focus, along the view direction. Default: the distance
    /// from `position` to `look_at`.
    #[serde(default)]
    pub focus_distance: Option<f32>,
}

impl Default for CameraDesc {
    fn default() -> Self {
        CameraDesc {
            position: default_camera_position(),
            look_at: [0.0; 3],
            up: default_up(),
            fov: default_fov(),
            aperture_radius: 0.0,
            focus_distance: None,
        }
    }
}

fn default_camera_position() -> [f32; 3] {
    [0.0, 0.0, 5.0]
}
fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f32 {
    40.0
}

/// Tone mapping for PNG output (EXR is always linear, untouched).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TonemapDesc {
    /// Clamp to [0, 1] after exposure.
    #[default]
    Clamp,
    /// A filmic curve (ACES fit) after exposure.
    Filmic,
}

/// The sequence every pixel sample draws its random numbers from.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SamplerDesc {
    /// Owen-scrambled Sobol (low discrepancy).
    #[default]
    Sobol,
    /// Independent uniform numbers from a hash of (seed, pixel, sample, dimension).
    Independent,
}

/// Extra EXR layers.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum AovDesc {
    /// Reflectance of the first visible surface.
    Albedo,
    /// World-space shading normal of the first visible surface.
    Normal,
    /// Distance along the camera ray to the first visible surface (inf where none).
    Depth,
    /// Per-pixel variance of the pixel mean (for statistical image comparison).
    Variance,
}

/// `[film]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilmDesc {
    /// Image width in pixels. Default 640.
    #[serde(default = "default_width")]
    pub width: u32,
    /// Image height in pixels. Default 480.
    #[serde(default = "default_height")]
    pub height: u32,
    /// Samples per pixel. Default 64.
    #[serde(default = "default_spp")]
    pub spp: u32,
    /// Seed of every random number. Default 0.
    #[serde(default)]
    pub seed: u64,
    /// `sobol` (default) or `independent`.
    #[serde(default)]
    pub sampler: SamplerDesc,
    /// Exposure in stops applied to PNG output (EXR stays linear). Default 0.
    #[serde(default)]
    pub exposure: f32,
    /// `clamp` (default) or `filmic`, for PNG output.
    #[serde(default)]
    pub tonemap: TonemapDesc,
    /// PNG bits per channel: 8 (default) or 16.
    #[serde(default = "default_png_bits")]
    pub png_bit_depth: u8,
    /// Extra EXR layers: any of `albedo`, `normal`, `depth`, `variance`. Default none.
    #[serde(default)]
    pub aovs: Vec<AovDesc>,
}

impl Default for FilmDesc {
    fn default() -> Self {
        FilmDesc {
            width: default_width(),
            height: default_height(),
            spp: default_spp(),
            seed: 0,
            sampler: SamplerDesc::default(),
            exposure: 0.0,
            tonemap: TonemapDesc::default(),
            png_bit_depth: default_png_bits(),
            aovs: Vec::new(),
        }
    }
}

fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}
fn default_spp() -> u32 {
    64
}
fn default_png_bits() -> u8 {
    8
}

/// The light-transport algorithm.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Unidirectional path tracing with next-event estimation and MIS.
    #[default]
    Path,
    /// Direct lighting only (one bounce of NEE + MIS), plus emission seen directly.
    Direct,
    /// |cos| between the camera ray and the shading normal; noise-free at 1 spp.
    Eyelight,
    /// The shading normal mapped to colour, n·½ + ½.
    Normals,
    /// The reflectance of the first visible surface.
    Albedo,
}

/// Which normal `eyelight` uses.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum EyelightNormal {
    /// The interpolated shading normal (limit normal for subdivision surfaces).
    #[default]
    Shading,
    /// The flat triangle normal (what Embree's `viewer` shades with).
    Geometric,
}

/// `[integrator]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorDesc {
    /// `path` (default), `direct`, `eyelight`, `normals` or `albedo`.
    #[serde(default, rename = "type")]
    pub kind: IntegratorKind,
    /// Maximum number of scattering events on a path (`path`). Default 8.
    #[serde(default = "default_max_depth")]
    pub max_depth: u32,
    /// Depth from which Russian roulette may end paths (`path`). Default 3.
    #[serde(default = "default_rr_depth")]
    pub rr_depth: u32,
    /// Shoot every camera ray through the integer pixel corner (x, y) instead of
    /// jittering over the pixel: matches Embree's `viewer`. Default false.
    #[serde(default)]
    pub pixel_corner: bool,
    /// `eyelight` only: `shading` (default) or `geometric` normal.
    #[serde(default)]
    pub eyelight_normal: EyelightNormal,
}

impl Default for IntegratorDesc {
    fn default() -> Self {
        IntegratorDesc {
            kind: IntegratorKind::default(),
            max_depth: default_max_depth(),
            rr_depth: default_rr_depth(),
            pixel_corner: false,
            eyelight_normal: EyelightNormal::default(),
        }
    }
}

fn default_max_depth() -> u32 {
    8
}
fn default_rr_depth() -> u32 {
    3
}

/// `[tessellation]` defaults, and the per-object overrides of `subdiv` objects.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TessellationDesc {
    /// `adaptive` (default) or `uniform`.
    #[serde(default)]
    pub mode: Option<TessModeDesc>,
    /// Target edge length in pixels (adaptive mode). Default 1.
    #[serde(default)]
    pub dicing_rate: Option<f32>,
    /// Cap on the refinement depth: at most 2^max_level segments per cage edge. Default 6.
    #[serde(default)]
    pub max_level: Option<u32>,
    /// Dicing-rate multiplier for parts outside the view frustum. Default 8.
    #[serde(default)]
    pub offscreen: Option<f32>,
    /// Uniform mode: the refinement level. Default 3.
    #[serde(default)]
    pub level: Option<u32>,
}

/// How a subdivision surface becomes triangles.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum TessModeDesc {
    /// Per-edge rates from the screen-space dicing rate, exact limit evaluation.
    Adaptive,
    /// Refine the whole cage `level` times and push every vertex to the limit surface.
    Uniform,
}

/// `[materials.NAME]`: a material.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialDesc {
    /// `diffuse` (Lambert; the default).
    #[serde(default, rename = "type")]
    pub kind: MaterialKind,
    /// Reflectance in [0, 1] per channel. Default 0.8.
    #[serde(default = "default_albedo")]
    pub color: ColorDesc,
    /// Emitted radiance; non-zero makes every surface with this material an area light.
    /// Default 0.
    #[serde(default)]
    pub emission: Option<ColorDesc>,
}

fn default_albedo() -> ColorDesc {
    ColorDesc::Grey(0.8)
}

/// Reflection models.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum MaterialKind {
    /// Lambertian reflection, BRDF = color/π.
    #[default]
    Diffuse,
}

/// `[[lights]]`, told apart by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LightDesc {
    /// A light at infinity.
    Directional {
        /// Direction the light travels (from the light toward the scene).
        direction: [f32; 3],
        /// Irradiance on a surface facing the light, W·m⁻² per channel.
        irradiance: ColorDesc,
    },
    /// An isotropic point light.
    Point {
        /// Position.
        position: [f32; 3],
        /// Radiant intensity, W·sr⁻¹ per channel (irradiance I/d² at distance d).
        intensity: ColorDesc,
    },
    /// Light from every direction at infinity: uniform `radiance`, or a lat-long EXR
    /// `file` (importance-sampled) multiplied by `scale`.
    Environment {
        /// Uniform radiance (when no `file`).
        #[serde(default)]
        radiance: Option<ColorDesc>,
        /// Lat-long (equirectangular) EXR map, relative to the scene file.
        #[serde(default)]
        file: Option<PathBuf>,
        /// Multiplier on the map's radiance. Default 1.
        #[serde(default = "one")]
        scale: f32,
        /// Rotation of the map about +Y in degrees. Default 0.
        #[serde(default)]
        rotate: f32,
    },
}

fn one() -> f32 {
    1.0
}

/// Placement of an object: scale, then rotate (X, then Y, then Z, degrees), then
/// translate.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformDesc {
    /// Translation. Default `[0, 0, 0]`.
    #[serde(default)]
    pub translate: Option<[f32; 3]>,
    /// Rotation angles about X, Y, Z in degrees, applied in that order. Default none.
    #[serde(default)]
    pub rotate: Option<[f32; 3]>,
    /// Scale: one number or `[sx, sy, sz]`. Default 1.
    #[serde(default)]
    pub scale: Option<ScaleDesc>,
}

/// `[[objects]]`, told apart by `type`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum ObjectDesc {
    /// A polygon mesh rendered as is (polygons fanned into triangles).
    Mesh(MeshDesc),
    /// A subdivision surface over a control cage.
    Subdiv(Box<SubdivDesc>),
}

/// A `mesh` object.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshDesc {
    /// Name, for messages and `--object`. Default `object N`.
    #[serde(default)]
    pub name: Option<String>,
    /// Material name. Default: a grey diffuse material.
    #[serde(default)]
    pub material: Option<String>,
    /// OBJ file, relative to the scene file (or inline `positions` + `faces`).
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// Inline vertex positions.
    #[serde(default)]
    pub positions: Option<Vec<[f32; 3]>>,
    /// Inline faces: 0-based vertex indices, counter-clockwise seen from outside.
    #[serde(default)]
    pub faces: Option<Vec<Vec<u32>>>,
    /// Use the OBJ's vertex normals for shading when it has them. Default true.
    #[serde(default = "yes")]
    pub smooth: bool,
    /// Placement.
    #[serde(default)]
    pub transform: TransformDesc,
}

fn yes() -> bool {
    true
}

/// A crease: a chain of cage vertices (consecutive pairs must be cage edges) and its
/// sharpness (≥ 10 or `inf` is infinitely sharp; fractional values are semi-sharp).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreaseDesc {
    /// 0-based vertex chain, at least two vertices.
    pub vertices: Vec<u32>,
    /// Sharpness, ≥ 0.
    pub sharpness: f32,
}

/// A corner (vertex sharpness).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerDesc {
    /// 0-based vertex index.
    pub vertex: u32,
    /// Sharpness, ≥ 0 (`inf` for a sharp corner).
    pub sharpness: f32,
}

/// A `subdiv` object: a control cage, a scheme and its tags.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubdivDesc {
    /// Name, for messages and `--object`.
    #[serde(default)]
    pub name: Option<String>,
    /// Material name.
    #[serde(default)]
    pub material: Option<String>,
    /// Cage OBJ file (may carry OpenSubdiv `t` tags), relative to the scene file.
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// Inline cage vertex positions.
    #[serde(default)]
    pub positions: Option<Vec<[f32; 3]>>,
    /// Inline cage faces (0-based, counter-clockwise seen from outside).
    #[serde(default)]
    pub faces: Option<Vec<Vec<u32>>>,
    /// `catmull-clark` (default), `loop`, `doo-sabin`, `butterfly` or `bilinear`.
    #[serde(default = "default_scheme")]
    pub scheme: String,
    /// `edge-and-corner` (default), `edge-only` or `none`.
    #[serde(default)]
    pub boundary: Option<String>,
    /// `uniform` (default) or `chaikin`: how semi-sharp crease sharpness decays.
    #[serde(default)]
    pub crease_method: Option<String>,
    /// Edge creases, in addition to those in the cage file.
    #[serde(default)]
    pub creases: Vec<CreaseDesc>,
    /// Corners (vertex sharpness), in addition to those in the cage file.
    #[serde(default)]
    pub corners: Vec<CornerDesc>,
    /// Hole faces (0-based): not rendered, but they still shape their neighbours.
    #[serde(default)]
    pub holes: Vec<u32>,
    /// Butterfly tension t (far vertices t, wings −t/2). Default 1/8.
    #[serde(default)]
    pub tension: Option<f32>,
    /// Loop only: `loop` (Loop 1987, default; OpenSubdiv) or `warren` (β = 3/(8n);
    /// pbrt-v4, libigl).
    #[serde(default)]
    pub loop_weights: Option<String>,
    /// Tessellation overrides for this object.
    #[serde(default)]
    pub tessellation: TessellationDesc,
    /// Placement.
    #[serde(default)]
    pub transform: TransformDesc,
}

fn default_scheme() -> String {
    "catmull-clark".to_string()
}
