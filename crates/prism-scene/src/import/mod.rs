//! Mesh and scene importers: OBJ (+ MTL), PLY, glTF 2.0 and Mitsuba's
//! `.serialized` meshes.
//!
//! Each reader turns one file into an [`ImportedScene`] of plain data: meshes
//! in the file's own order (triangles fan-triangulated in file order, degenerate
//! ones kept so primitive ids match the file), materials, and instances that
//! place meshes with transforms. The build step then validates it like every
//! other input and turns it into `prism::Scene` objects. Readers never panic and
//! never allocate from an unchecked size field: every refusal is an
//! [`ImportError`] naming the file and where in it.

pub mod obj;
pub mod ply;
pub mod serialized;

pub use obj::{parse_obj, read_obj};
pub use ply::{parse_ply, read_ply};

use crate::FileDigest;
use std::fmt;
use std::path::{Path, PathBuf};

pub mod gltf;

/// One triangle mesh with a single material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// A name for messages (object/group/mesh name from the file, or the file stem).
    pub name: String,
    /// Vertex positions, f32 exactly as stored (ASCII numbers parsed with correct rounding).
    pub positions: Vec<[f32; 3]>,
    /// Optional per-vertex normals (same count as positions).
    pub normals: Option<Vec<[f32; 3]>>,
    /// Optional per-vertex texture coordinates (same count as positions), v up.
    pub uvs: Option<Vec<[f32; 2]>>,
    /// An optional second set of them (glTF `TEXCOORD_1`), v up, for
    /// textures whose sampler reads uv set 1.
    pub uvs1: Option<Vec<[f32; 2]>>,
    /// Optional per-vertex tangents with the bitangent's handedness in `w`
    /// (glTF `TANGENT`, or MikkTSpace's where a normal map needs them).
    pub tangents: Option<Vec<[f32; 4]>>,
    /// Triangles as indices into `positions`, in file order after fan triangulation.
    pub triangles: Vec<[u32; 3]>,
    /// Index into [`ImportedScene::materials`], if the file assigns one.
    pub material: Option<usize>,
    /// Per-vertex and per-face attributes (PLY colours and other
    /// properties, as Mitsuba names them), face values in the order of
    /// `triangles`.
    pub attributes: Vec<prism::MeshAttribute>,
}

/// An image a material reads: a file beside the mesh file, or bytes inside it.
#[derive(Clone, Debug, PartialEq)]
pub enum ImageRef {
    /// A file (resolved to a path relative to the current directory).
    File(PathBuf),
    /// Encoded bytes held inside the mesh file.
    Embedded(EmbeddedImage),
}

/// glTF's metallic-roughness parameters beyond the base colour (which stays
/// in [`ImportedMaterial::base_color`] and its texture): what Prism's
/// metallic-roughness material takes.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedPbr {
    /// `metallicFactor`.
    pub metallic: f32,
    /// `roughnessFactor`.
    pub roughness: f32,
    /// `metallicRoughnessTexture` (linear; B metallic, G roughness).
    pub metallic_roughness_texture: Option<ImageRef>,
    /// `emissiveTexture` (sRGB), times [`ImportedMaterial::emission`].
    pub emissive_texture: Option<ImageRef>,
    /// `normalTexture` (linear, tangent space).
    pub normal_texture: Option<ImageRef>,
    /// The normal texture's `scale`.
    pub normal_scale: f32,
    /// `KHR_materials_transmission`'s `transmissionFactor` (0 without it).
    pub transmission: f32,
    /// Its `transmissionTexture` (linear; R is the transmission).
    pub transmission_texture: Option<ImageRef>,
    /// `alphaMode`: how the base colour's alpha (`base_alpha` times the base
    /// colour texture's alpha channel, times `COLOR_0`'s alpha) is read.
    pub alpha_mode: prism::material::AlphaMode,
    /// `alphaCutoff` (0.5 unless given), read only with `MASK`.
    pub alpha_cutoff: f32,
    /// `baseColorFactor`'s alpha.
    pub base_alpha: f32,
    /// The material extensions layered over the model.
    pub layers: ImportedLayers,
}

/// glTF's material extensions beyond ior, transmission and emissive
/// strength; `None` where a material does not use one.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportedLayers {
    /// `KHR_materials_specular`.
    pub specular: Option<ImportedSpecular>,
    /// `KHR_materials_sheen`.
    pub sheen: Option<ImportedSheen>,
    /// `KHR_materials_clearcoat`.
    pub clearcoat: Option<ImportedClearcoat>,
    /// `KHR_materials_unlit`: the base colour is emitted, nothing scattered.
    pub unlit: bool,
    /// `KHR_materials_volume` with a thickness (`None`: a thin wall).
    pub volume: Option<ImportedVolume>,
}

/// `KHR_materials_volume`'s parameters, for a material whose
/// `thicknessFactor` is above 0 (the thickness itself, a rasteriser's
/// stand-in for the distance a ray tracer measures, is not kept).
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedVolume {
    /// `attenuationColor` (linear RGB in [0, 1]).
    pub attenuation_color: [f32; 3],
    /// `attenuationDistance` (> 0; infinite when absent).
    pub attenuation_distance: f32,
}

/// `KHR_materials_specular`'s parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedSpecular {
    /// `specularFactor`.
    pub factor: f32,
    /// `specularTexture` (linear; its **alpha** is the specular).
    pub texture: Option<ImageRef>,
    /// `specularColorFactor` (linear RGB, may exceed 1).
    pub color: [f32; 3],
    /// `specularColorTexture` (sRGB).
    pub color_texture: Option<ImageRef>,
}

/// `KHR_materials_sheen`'s parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedSheen {
    /// `sheenColorFactor` (linear RGB).
    pub color: [f32; 3],
    /// `sheenColorTexture` (sRGB).
    pub color_texture: Option<ImageRef>,
    /// `sheenRoughnessFactor`.
    pub roughness: f32,
    /// `sheenRoughnessTexture` (linear; its **alpha** is the roughness).
    pub roughness_texture: Option<ImageRef>,
}

/// `KHR_materials_clearcoat`'s parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedClearcoat {
    /// `clearcoatFactor`.
    pub factor: f32,
    /// `clearcoatTexture` (linear; R).
    pub texture: Option<ImageRef>,
    /// `clearcoatRoughnessFactor`.
    pub roughness: f32,
    /// `clearcoatRoughnessTexture` (linear; G).
    pub roughness_texture: Option<ImageRef>,
    /// `clearcoatNormalTexture` (linear, tangent space).
    pub normal_texture: Option<ImageRef>,
    /// Its `scale`.
    pub normal_scale: f32,
}

/// A material as a file describes it, before mapping to Prism's materials.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMaterial {
    /// Name in the file.
    pub name: String,
    /// Base (diffuse) colour, linear RGB.
    pub base_color: [f32; 3],
    /// Base colour texture file (resolved to a path relative to the current directory).
    pub base_texture: Option<PathBuf>,
    /// Base colour texture embedded in the file (a glTF data URI or buffer view),
    /// still encoded; at most one of this and `base_texture` is set.
    pub base_texture_data: Option<EmbeddedImage>,
    /// Diffuse weight.
    pub kd: f32,
    /// Specular weight.
    pub ks: f32,
    /// Specular exponent.
    pub exponent: f32,
    /// Mirror reflection weight.
    pub kr: [f32; 3],
    /// Transmission weight.
    pub kt: [f32; 3],
    /// Index of refraction.
    pub ior: f32,
    /// Split `kt` by dielectric Fresnel (Prism's `fresnel`).
    pub fresnel: bool,
    /// Emitted radiance (OBJ `Ke`, glTF `emissiveFactor`); zero for none.
    pub emission: [f32; 3],
    /// glTF's metallic-roughness model: the material is Prism's
    /// metallic-roughness material (its base colour, emission and `ior`
    /// taken from the fields above) rather than Phong with the weights above.
    pub pbr: Option<ImportedPbr>,
    /// How its textures are sampled (glTF's sampler, `texCoord` and
    /// `KHR_texture_transform`), by the glTF key of the texture info
    /// (`baseColorTexture`, `normalTexture`, …); a texture not listed takes
    /// the default sampler.
    pub samplers: Vec<(String, prism::ImageSampler)>,
}

impl ImportedMaterial {
    /// The sampler of the texture info `key` ([`ImportedMaterial::samplers`]).
    pub fn sampler(&self, key: &str) -> prism::ImageSampler {
        self.samplers.iter().find(|(k, _)| k == key).map_or_else(prism::ImageSampler::default, |(_, s)| *s)
    }
}

impl Default for ImportedMaterial {
    fn default() -> Self {
        Self {
            name: String::new(),
            base_color: [0.8; 3],
            base_texture: None,
            base_texture_data: None,
            kd: 0.9,
            ks: 0.0,
            exponent: 50.0,
            kr: [0.0; 3],
            kt: [0.0; 3],
            ior: 1.5,
            fresnel: false,
            emission: [0.0; 3],
            pbr: None,
            samplers: Vec::new(),
        }
    }
}

/// An encoded image held inside a mesh file rather than beside it.
#[derive(Clone, Debug, PartialEq)]
pub struct EmbeddedImage {
    /// Where it is, for messages (e.g. `images[2]`).
    pub name: String,
    /// The media type the file declares (`image/png` or `image/jpeg`).
    pub mime: String,
    /// The encoded bytes (decode with the `image` crate, format from content).
    pub bytes: Vec<u8>,
}

/// One placement of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// Index into [`ImportedScene::meshes`].
    pub mesh: usize,
    /// Object-to-file-space matrix, column-major (glam's `Mat4::from_cols_array`).
    pub matrix: [f32; 16],
    /// Node name, for messages and `prism explain`.
    pub name: String,
}

/// Everything one file holds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportedScene {
    /// Meshes, in file order.
    pub meshes: Vec<MeshData>,
    /// Materials referenced by meshes.
    pub materials: Vec<ImportedMaterial>,
    /// Placements; a file without a node hierarchy (OBJ, PLY) has one identity
    /// instance per mesh.
    pub instances: Vec<Instance>,
    /// Things skipped safely, each with a count (e.g. "12 degenerate triangles skipped").
    pub warnings: Vec<String>,
    /// What the file gets wrong and the reader repaired, one per kind with a
    /// count and the first place (a `usemtl` of an undefined material, a
    /// missing material library or texture, an unknown PLY header line): a
    /// warning, or with `--strict` ([`crate::Overrides::strict`]) a refusal at
    /// that place. [`ImportError::warning`] words it as a warning.
    pub repairs: Vec<ImportError>,
    /// The cameras the file places (glTF), in the order its nodes are visited.
    pub cameras: Vec<ImportedCamera>,
    /// The lights the file places (glTF `KHR_lights_punctual`), in the
    /// order its nodes are visited.
    pub lights: Vec<ImportedLight>,
    /// Every file the import read (the file itself first, then material
    /// libraries and external buffers), for the scene's identity.
    pub files: Vec<FileDigest>,
}

/// A camera a file places (a glTF node's `camera`).
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedCamera {
    /// The camera's `name` (empty when it has none).
    pub name: String,
    /// The name of the node that places it (`node3` when it has none).
    pub node: String,
    /// How it projects.
    pub projection: CameraProjection,
    /// Camera-to-file-space matrix, column-major: the camera looks down its
    /// −z axis, +y up.
    pub matrix: [f32; 16],
}

/// A light a file places (a glTF node's `KHR_lights_punctual` light), its
/// intensity already in Prism's units.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedLight {
    /// The light's `name` (empty when it has none).
    pub name: String,
    /// The name of the node that places it.
    pub node: String,
    /// Its kind and cone.
    pub kind: LightKind,
    /// Linear RGB `color × intensity / 683`: radiant intensity (W/sr) of a
    /// point or spot light from the file's candela, irradiance (W/m²) of a
    /// directional light from its lux (683 lm/W, as Blender's importer
    /// converts them; docs/mesh-import.md).
    pub intensity: [f32; 3],
    /// Light-to-file-space matrix, column-major: the light is at its
    /// origin and shines down its −z axis.
    pub matrix: [f32; 16],
}

/// A file light's kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Light from a point, the same in every direction.
    Point,
    /// A point light limited to a cone about −z, fading from `inner` to
    /// `outer` (half-angles, radians) as glTF's spot does.
    Spot {
        /// `innerConeAngle`.
        inner: f32,
        /// `outerConeAngle`.
        outer: f32,
    },
    /// Light from infinitely far along +z, travelling down −z.
    Directional,
}

/// A file camera's projection, in the file's terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraProjection {
    /// glTF `perspective`: the vertical field of view in radians, and the
    /// aspect ratio (width / height) the file asks for, if it does.
    Perspective {
        /// `yfov`, radians.
        yfov: f32,
        /// `aspectRatio`.
        aspect: Option<f32>,
    },
    /// glTF `orthographic`: half the width and half the height of the view.
    Orthographic {
        /// `xmag`.
        xmag: f32,
        /// `ymag`.
        ymag: f32,
    },
}

/// Where in a file an import error is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// Nowhere in particular (e.g. the file cannot be opened).
    File,
    /// A 1-based line (text formats), optionally with a 1-based column.
    Line(usize),
    /// A byte offset (binary formats).
    Byte(u64),
    /// A JSON path in a glTF document, e.g. `meshes[0].primitives[1].indices`.
    Json(String),
}

/// A refusal to import a file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError {
    /// The file, as the caller named it.
    pub file: PathBuf,
    /// Where in it.
    pub location: Location,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.display();
        match &self.location {
            Location::File => write!(f, "{file}: {}", self.message),
            Location::Line(l) => write!(f, "{file}:{l}: {}", self.message),
            Location::Byte(b) => write!(f, "{file}: at byte {b}: {}", self.message),
            Location::Json(p) => write!(f, "{file}: at {p}: {}", self.message),
        }
    }
}

impl std::error::Error for ImportError {}

impl ImportError {
    /// A repair ([`ImportedScene::repairs`]) as a warning: `FILE: MESSAGE`,
    /// the message naming its line.
    pub fn warning(&self) -> String {
        format!("{}: {}", self.file.display(), self.message)
    }
}

/// Counts one kind of repair ([`ImportedScene::repairs`]): how many times,
/// the first line and a name or two for the message.
#[derive(Clone, Debug, Default)]
pub(crate) struct Tally {
    /// Occurrences.
    pub count: usize,
    /// The first one's line.
    pub line: usize,
    /// The distinct names involved, in the order met.
    pub names: Vec<String>,
}

impl Tally {
    /// One more at `line`, about `name` (if any).
    pub fn add(&mut self, line: usize, name: Option<&str>) {
        if self.count == 0 {
            self.line = line;
        }
        self.count += 1;
        if let Some(n) = name
            && !self.names.iter().any(|m| m == n)
        {
            self.names.push(n.to_owned());
        }
    }

    /// `at line 3` or `first at line 3`.
    pub fn at(&self) -> String {
        if self.count == 1 { format!("at line {}", self.line) } else { format!("first at line {}", self.line) }
    }

    /// [`Tally::at`] in parentheses.
    pub fn first(&self) -> String {
        format!("({})", self.at())
    }

    /// The names, as [`listed`] gives them.
    pub fn listed(&self) -> String {
        listed(&self.names)
    }

    /// The repair, if there was any: `message` is given the tally.
    pub fn repair(&self, file: &Path, message: impl FnOnce(&Self) -> String) -> Option<ImportError> {
        (self.count > 0).then(|| ImportError {
            file: file.to_owned(),
            location: Location::Line(self.line),
            message: message(self),
        })
    }
}

/// Names as `` `a` ``, `` `a` and `b` ``, `` `a`, `b`, `c` and 3 more ``.
pub(crate) fn listed(names: &[String]) -> String {
    const SHOWN: usize = 3;
    let shown: Vec<String> = names.iter().take(SHOWN).map(|n| format!("`{n}`")).collect();
    match names.len() {
        0 => String::new(),
        1 => shown[0].clone(),
        n if n <= SHOWN => format!("{} and {}", shown[..n - 1].join(", "), shown[n - 1]),
        n => format!("{} and {} more", shown.join(", "), n - SHOWN),
    }
}

/// `n` of a thing: "1 face", "3 faces".
pub(crate) fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The identity matrix, column-major.
pub const IDENTITY: [f32; 16] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];

/// The mesh file kinds the scene format loads, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront `.obj` (with `.mtl` libraries).
    Obj,
    /// Stanford `.ply`.
    Ply,
    /// glTF 2.0, `.gltf` or `.glb`.
    Gltf,
    /// Mitsuba's zlib-compressed `.serialized` meshes.
    Serialized,
}

impl MeshFormat {
    /// The format of `path` by its extension (any case), if it is one.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Self::Obj),
            "ply" => Some(Self::Ply),
            "gltf" | "glb" => Some(Self::Gltf),
            "serialized" => Some(Self::Serialized),
            _ => None,
        }
    }
}

/// What a mesh file is read for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Layout {
    /// Rendering: one mesh per object or group and material (OBJ), vertices
    /// split where their attributes differ, the file's materials read.
    #[default]
    Render,
    /// Rendering with the scene's own material: the file's materials (OBJ
    /// `mtllib` and `usemtl`) are not read.
    Geometry,
    /// Benchmarks that must match other tracers: positions as stored and
    /// every face in file order, fan-triangulated, as one mesh with
    /// degenerate triangles kept, so a triangle's index is its primitive id
    /// in the ray-set contract; no normals, uvs or materials (OBJ and PLY only).
    FileOrder,
}

/// How [`read_mesh`] reads a file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// What the meshes are for.
    pub layout: Layout,
}

/// Reads an OBJ, PLY or glTF file (by its extension) as `options` ask.
pub fn read_mesh(path: &Path, options: &ReadOptions) -> Result<ImportedScene, ImportError> {
    let format = MeshFormat::of(path).ok_or_else(|| ImportError {
        file: path.to_owned(),
        location: Location::File,
        message: "expected a mesh file ending in .obj, .ply, .gltf, .glb or .serialized".into(),
    })?;
    read_as(path, format, options)
}

/// Reads `path` as a file of `format`, whatever its extension.
pub(crate) fn read_as(path: &Path, format: MeshFormat, options: &ReadOptions) -> Result<ImportedScene, ImportError> {
    let fail = |message: &str| ImportError { file: path.to_owned(), location: Location::File, message: message.into() };
    let bytes = read_bytes(path)?;
    let mut scene = match (format, options.layout) {
        (MeshFormat::Obj, layout) => obj::parse_as(&bytes, path, layout)?,
        (MeshFormat::Ply, Layout::FileOrder) => {
            let mut scene = parse_ply(&bytes, path)?;
            for m in &mut scene.meshes {
                m.normals = None;
                m.uvs = None;
                m.uvs1 = None;
                m.attributes.clear();
            }
            scene
        }
        (MeshFormat::Ply, _) => parse_ply(&bytes, path)?,
        (MeshFormat::Gltf, Layout::FileOrder) => return Err(fail("file-order reading takes .obj and .ply files")),
        (MeshFormat::Gltf, _) => gltf::parse_gltf(&bytes, path)?,
        (MeshFormat::Serialized, Layout::FileOrder) => {
            return Err(fail("file-order reading takes .obj and .ply files"));
        }
        (MeshFormat::Serialized, _) => serialized::parse_serialized(&bytes, path)?,
    };
    scene.files.insert(0, FileDigest::of(path, &bytes));
    Ok(scene)
}

/// The whole file, or an error naming it.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, ImportError> {
    std::fs::read(path).map_err(|e| ImportError {
        file: path.to_owned(),
        location: Location::File,
        message: format!("cannot read the file: {}", crate::error::io_reason(&e)),
    })
}

/// The file name without its extension, for mesh names.
pub(crate) fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(|| "mesh".to_owned(), |s| s.to_string_lossy().into_owned())
}
