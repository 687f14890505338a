//! The scene description: what a scene file says, before validation.
//!
//! Every input format produces these types; one build step
//! ([`crate::build`]) validates them and makes the render scene. Values keep
//! where they came from ([`Val`]) so the build step can point at the text at
//! fault. Enumerated strings are already resolved here; numbers, names and
//! geometry are checked by the build step.

use crate::error::At;
use prism::bsdf::Distribution;
use prism::material::BlendMode;
use prism::{Falloff, Filter, IntegratorKind, Pattern, Vec2, Vec3};

/// A value with where it came from.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Val<T> {
    pub v: T,
    pub at: At,
}

impl<T> Val<T> {
    pub fn new(v: T, at: At) -> Self {
        Self { v, at }
    }
}

/// A whole scene.
#[derive(Clone, Debug)]
pub(crate) struct SceneDesc {
    pub render: RenderDesc,
    pub camera: CameraDesc,
    pub textures: Vec<TextureDesc>,
    pub materials: Vec<MaterialDesc>,
    pub objects: Vec<ObjectDesc>,
    pub lights: Vec<LightDesc>,
}

/// `[render]`.
#[derive(Clone, Debug)]
pub(crate) struct RenderDesc {
    /// The `[render]` table, or nowhere when the file has none.
    pub at: At,
    pub width: Val<i64>,
    pub height: Val<i64>,
    pub spp: Val<i64>,
    pub max_depth: Val<i64>,
    pub integrator: Val<IntegratorKind>,
    pub background: Val<Vec3>,
    pub ambient: Val<Vec3>,
    pub threshold: Val<f32>,
    pub seed: Val<u64>,
    pub pattern: Pattern,
    pub filter: Filter,
    pub filter_stddev: Val<f32>,
    /// Splat samples over the pixels the filter reaches (Mitsuba's film).
    pub splat: Val<bool>,
    pub rr_depth: Val<i64>,
    pub clamp: Val<f32>,
    /// How the path tracer chooses the light it samples (a scene property:
    /// the light tables are built with the scene).
    pub light_selection: prism::LightSelection,
}

/// `[camera]`.
#[derive(Clone, Debug)]
pub(crate) struct CameraDesc {
    /// The `[camera]` header, where defaults are reported.
    pub at: At,
    pub eye: Val<Vec3>,
    pub look_at: Val<Vec3>,
    pub up: Val<Vec3>,
    pub projection: ProjectionDesc,
    pub aperture: Val<f32>,
    pub focus_distance: Option<Val<f32>>,
    /// The image's x axis runs along `up × forward` (pbrt's left-handed
    /// camera) instead of `forward × up`.
    pub mirror: bool,
    /// The image axis that `fov` (or the orthographic `height`) spans.
    pub fov_axis: FovAxis,
    /// A camera a model file places, which gives the eye, the view and the
    /// projection instead of the fields above (TOML `file` and `name`).
    pub file: Option<FileCameraDesc>,
}

/// A camera taken from a model file (a glTF node's `camera`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FileCameraDesc {
    /// The path as written, relative to the scene file.
    pub file: Val<String>,
    /// The camera's name or its node's; `None` for the first camera the file places.
    pub name: Option<Val<String>>,
}

/// The image axis a camera's field of view (or orthographic size) spans;
/// the build turns it into Prism's vertical one once the resolution is
/// known, so a `--width` or `--height` override keeps the file's meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FovAxis {
    /// The vertical one (Prism's default; Mitsuba's `y`).
    Vertical,
    /// The horizontal one (Mitsuba's `x`, its default).
    Horizontal,
    /// The diagonal (Mitsuba's `diagonal`, and its focal lengths).
    Diagonal,
    /// The shorter one (pbrt's `fov` and screen window; Mitsuba's
    /// `smaller`): vertical for a landscape image, horizontal for a portrait one.
    Shorter,
    /// The longer one (Mitsuba's `larger`).
    Longer,
}

impl FovAxis {
    /// Every axis with its TOML name.
    pub const NAMES: &'static [(&'static str, FovAxis)] = &[
        ("vertical", FovAxis::Vertical),
        ("horizontal", FovAxis::Horizontal),
        ("diagonal", FovAxis::Diagonal),
        ("shorter", FovAxis::Shorter),
        ("longer", FovAxis::Longer),
    ];

    /// The TOML name.
    pub fn name(self) -> &'static str {
        Self::NAMES.iter().find(|(_, a)| *a == self).map_or("vertical", |(n, _)| n)
    }

    /// The image's vertical extent over its extent along this axis, for a
    /// `width × height` image (1 when the axis is the vertical one).
    pub fn to_vertical(self, width: u32, height: u32) -> Option<f32> {
        let (w, h) = (width as f32, height as f32);
        match self {
            FovAxis::Vertical => None,
            FovAxis::Horizontal => Some(h / w),
            FovAxis::Diagonal => Some(h / (w * w + h * h).sqrt()),
            FovAxis::Shorter => (h > w).then_some(h / w),
            FovAxis::Longer => (w > h).then_some(h / w),
        }
    }
}

/// The camera's projection and its size parameter.
#[derive(Clone, Debug)]
pub(crate) enum ProjectionDesc {
    Perspective { fov: Val<f32> },
    Orthographic { height: Val<f32> },
}

/// A named texture.
#[derive(Clone, Debug)]
pub(crate) struct TextureDesc {
    pub name: String,
    /// The texture's table.
    pub at: At,
    pub kind: TextureKind,
}

/// What a texture is.
#[derive(Clone, Debug)]
pub(crate) enum TextureKind {
    Constant {
        color: Val<Vec3>,
    },
    Checker2d {
        even: Val<Vec3>,
        odd: Val<Vec3>,
        scale: Val<f32>,
    },
    Checker3d {
        even: Val<Vec3>,
        odd: Val<Vec3>,
        scale: Val<f32>,
    },
    /// `raw`: the file's 8-bit values as they are (`v/255`), not sRGB-decoded
    /// (Mitsuba's `raw`, for normal and bump maps).
    Image {
        file: Val<String>,
        scale: Val<Vec2>,
        tint: Val<Vec3>,
        raw: bool,
        sampler: SamplerDesc,
    },
    /// An image file's alpha channel, its 8-bit values as they are (`v/255`),
    /// times the first channel of `tint` (opaque where the file has no
    /// alpha): a material's `alpha_coverage`.
    ImageAlpha {
        file: Val<String>,
        scale: Val<Vec2>,
        tint: Val<Vec3>,
    },
    /// The hit mesh's attribute `attribute` (`vertex_color`, `face_color`…)
    /// times `scale`: Mitsuba's `mesh_attribute`.
    Attribute {
        attribute: Val<String>,
        scale: Val<f32>,
    },
}

/// How an image texture is sampled (its TOML keys `wrap`, `filter`,
/// `uv_set`, `offset`, `rotation`); the default is bilinear, repeating, on
/// the first uv set, untransformed.
#[derive(Clone, Debug, Default)]
pub(crate) struct SamplerDesc {
    /// Along u and along v.
    pub wrap: [prism::Wrap; 2],
    pub filter: ImageFilter,
    pub uv_set: Option<Val<i64>>,
    /// Added to the uv after the scale and the rotation.
    pub offset: Option<Val<Vec2>>,
    /// Degrees, counter-clockwise in uv (v up), after the scale.
    pub rotation: Option<Val<f32>>,
}

/// An image texture's filter, by its TOML name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum ImageFilter {
    /// The texel the point falls in.
    Nearest,
    /// The four texels around it, interpolated.
    #[default]
    Bilinear,
    /// Bilinear on the two levels of the mip pyramid the ray's footprint
    /// falls between, interpolated.
    Trilinear,
}

/// [`ImageFilter`]'s TOML names.
pub(crate) const IMAGE_FILTERS: &[(&str, ImageFilter)] =
    &[("nearest", ImageFilter::Nearest), ("bilinear", ImageFilter::Bilinear), ("trilinear", ImageFilter::Trilinear)];

/// [`prism::Wrap`]'s TOML names.
pub(crate) const WRAPS: &[(&str, prism::Wrap)] =
    &[("repeat", prism::Wrap::Repeat), ("mirror", prism::Wrap::Mirror), ("clamp", prism::Wrap::Clamp)];

/// A named Phong material.
#[derive(Clone, Debug)]
pub(crate) struct MaterialDesc {
    pub name: String,
    /// The material's table.
    pub at: At,
    pub base: BaseDesc,
    pub ka: Val<f32>,
    pub kd: Val<f32>,
    pub ks: Val<f32>,
    pub exponent: Val<f32>,
    pub blinn: bool,
    pub kr: Val<Vec3>,
    pub kt: Val<Vec3>,
    pub ior: Val<f32>,
    pub fresnel: bool,
    pub casts_shadow: bool,
    /// The physically based kind, when `type` is not `phong`.
    pub pbr: Option<PbrDesc>,
    pub emission: Option<Val<Vec3>>,
    pub emission_two_sided: bool,
    /// Mitsuba's `mask`: where the surface is (a value or texture in [0, 1]).
    pub opacity: Option<ParamDesc>,
    /// Mitsuba's `normalmap` or `bumpmap` around the material.
    pub perturb: Option<PerturbDesc>,
    /// glTF's alpha coverage (`Material::Alpha`) around all of it.
    pub alpha: Option<AlphaDesc>,
}

/// A material's alpha coverage: `alpha_coverage`, `alpha_mode`, `alpha_cutoff`.
#[derive(Clone, Debug)]
pub(crate) struct AlphaDesc {
    /// The coverage, from the value's or texture's first channel.
    pub coverage: ParamDesc,
    pub mode: Val<prism::material::AlphaMode>,
    /// Only with [`prism::material::AlphaMode::Mask`].
    pub cutoff: Option<Val<f32>>,
}

/// A tilt of the shading frame (`Material::NormalMap`, `Material::BumpMap`).
#[derive(Clone, Debug)]
pub(crate) enum PerturbDesc {
    /// Tangent-space normals, encoded `(n + 1)/2`.
    NormalMap(ParamDesc),
    /// A height field and its scale.
    BumpMap { height: ParamDesc, scale: Val<f32> },
}

impl MaterialDesc {
    /// A physically based material with the Phong stand-in's defaults (what
    /// the TOML reader gives a material that writes no Phong keys), no
    /// emission and no mask.
    pub fn physical(name: String, at: At, base: BaseDesc, ior: Val<f32>, pbr: PbrDesc) -> Self {
        let d = prism::Phong::default();
        let v = |x| Val::new(x, at.clone());
        Self {
            name,
            at: at.clone(),
            base,
            ka: v(d.ka),
            kd: v(d.kd),
            ks: v(d.ks),
            exponent: v(d.exponent),
            blinn: d.blinn,
            kr: Val::new(d.kr, at.clone()),
            kt: Val::new(d.kt, at.clone()),
            ior,
            fresnel: d.fresnel,
            casts_shadow: d.casts_shadow,
            pbr: Some(pbr),
            emission: None,
            emission_two_sided: false,
            opacity: None,
            perturb: None,
            alpha: None,
        }
    }
}

/// A material parameter: a value (a grey number or a colour) or a texture name.
#[derive(Clone, Debug)]
pub(crate) enum ParamDesc {
    Value(Val<Vec3>),
    Texture(Val<String>),
}

#[derive(Clone, Debug)]
pub(crate) enum PbrDesc {
    Diffuse {
        two_sided: bool,
    },
    Conductor {
        eta: ParamDesc,
        k: ParamDesc,
        specular: ParamDesc,
        alpha: ParamDesc,
        /// Roughness along the second tangent: anisotropic (`alpha` is then
        /// along the first).
        alpha_v: Option<ParamDesc>,
        distribution: Distribution,
        two_sided: bool,
    },
    Dielectric {
        ext_ior: Val<f32>,
        alpha: ParamDesc,
        alpha_v: Option<ParamDesc>,
        distribution: Distribution,
        reflectance: ParamDesc,
        transmittance: ParamDesc,
    },
    /// The roughness is one number: a rough coat is tabulated per material.
    Plastic {
        ext_ior: Val<f32>,
        alpha: Val<f32>,
        distribution: Distribution,
        specular: ParamDesc,
        nonlinear: bool,
        two_sided: bool,
    },
    /// pbrt-v4's layered coat (`coateddiffuse`, `coatedconductor`): the
    /// coat's index is the material's `ior`; a diffuse base's albedo is its
    /// base colour.
    Coated {
        /// The metal under the coat; `None` for a diffuse base.
        conductor: Option<Box<CoatedConductorDesc>>,
        /// The coat's GGX α.
        alpha: ParamDesc,
        thickness: ParamDesc,
        albedo: ParamDesc,
        /// Henyey–Greenstein asymmetry, in [−1, 1].
        g: ParamDesc,
        max_depth: Val<i64>,
        samples: Val<i64>,
        two_sided: bool,
    },
    /// Disney's principled BSDF; the base colour is the material's `base`.
    Principled(Box<PrincipledDesc>),
    /// Disney's thin-sheet principled BSDF; the base colour is the material's `base`.
    PrincipledThin(Box<PrincipledThinDesc>),
    /// A thin glass sheet; the sheet's index is the material's `ior`.
    ThinDielectric {
        ext_ior: Val<f32>,
        reflectance: ParamDesc,
        transmittance: ParamDesc,
    },
    /// Diffuse reflection and transmission; the reflectance is the
    /// material's `base`.
    DiffuseTransmission {
        transmittance: ParamDesc,
        scale: Val<f32>,
    },
    /// Two other materials, by name, mixed by `weight` (the second's share).
    Blend {
        materials: [Val<String>; 2],
        weight: ParamDesc,
        mode: BlendMode,
    },
    /// glTF 2.0's metallic-roughness material; the base colour is the
    /// material's `base`, its dielectric's index the material's `ior`, its
    /// emission factor the material's `emission`, its normal map the
    /// material's `normal_map` (read in glTF's convention).
    MetallicRoughness(Box<MetallicRoughnessDesc>),
}

/// The parameters of a metallic-roughness material beyond the shared ones.
#[derive(Clone, Debug)]
pub(crate) struct MetallicRoughnessDesc {
    /// Metalness, read from a texture's blue channel.
    pub metallic: ParamDesc,
    /// Perceptual roughness, read from a texture's green channel.
    pub roughness: ParamDesc,
    /// Thin-wall transmission, read from a texture's red channel.
    pub transmission: ParamDesc,
    /// Multiply the base colour by the mesh's vertex colours.
    pub vertex_color: bool,
    /// A texture multiplying the emission over the surface.
    pub emission_texture: Option<ParamDesc>,
    /// The normal map's X and Y scale.
    pub normal_scale: Val<f32>,
    /// The glTF material extensions (`KHR_materials_specular`, `_sheen`,
    /// `_clearcoat`): absent is the extension's default.
    pub layers: LayersDesc,
    /// `KHR_materials_unlit`: the base colour is emitted, nothing scattered.
    pub unlit: bool,
    /// `KHR_materials_volume` with a thickness: the transmission refracts
    /// into the closed volume the surface bounds, which absorbs.
    pub volume: Option<VolumeDesc>,
}

/// The absorbing volume inside a metallic-roughness surface.
#[derive(Clone, Debug)]
pub(crate) struct VolumeDesc {
    /// The colour white light turns after `attenuation_distance`.
    pub attenuation_color: Val<Vec3>,
    /// That distance; absent: the volume does not absorb.
    pub attenuation_distance: Option<Val<f32>>,
}

/// The extension parameters of a metallic-roughness material, each a
/// constant or a texture, absent where the material does not set it.
#[derive(Clone, Debug, Default)]
pub(crate) struct LayersDesc {
    pub specular: Option<ParamDesc>,
    pub specular_color: Option<ParamDesc>,
    pub sheen_color: Option<ParamDesc>,
    pub sheen_roughness: Option<ParamDesc>,
    pub clearcoat: Option<ParamDesc>,
    pub clearcoat_roughness: Option<ParamDesc>,
    pub clearcoat_normal_map: Option<ParamDesc>,
    pub clearcoat_normal_scale: Option<Val<f32>>,
}

/// The metal under a coat: its index against air, its GGX α.
#[derive(Clone, Debug)]
pub(crate) struct CoatedConductorDesc {
    pub eta: ParamDesc,
    pub k: ParamDesc,
    pub alpha: ParamDesc,
}

/// The parameters of a principled material (Mitsuba's names).
#[derive(Clone, Debug)]
pub(crate) struct PrincipledDesc {
    pub roughness: ParamDesc,
    pub anisotropic: ParamDesc,
    pub metallic: ParamDesc,
    pub spec_trans: ParamDesc,
    pub spec_tint: ParamDesc,
    pub sheen: ParamDesc,
    pub sheen_tint: ParamDesc,
    pub flatness: ParamDesc,
    pub clearcoat: ParamDesc,
    pub clearcoat_gloss: ParamDesc,
    /// Relative index of refraction: one number.
    pub eta: Val<f32>,
    pub diffuse_rate: Val<f32>,
    pub specular_rate: Val<f32>,
    pub clearcoat_rate: Val<f32>,
}

/// The parameters of a thin principled material (Mitsuba's names).
#[derive(Clone, Debug)]
pub(crate) struct PrincipledThinDesc {
    pub roughness: ParamDesc,
    pub anisotropic: ParamDesc,
    pub spec_trans: ParamDesc,
    pub eta: ParamDesc,
    pub spec_tint: ParamDesc,
    pub sheen: ParamDesc,
    pub sheen_tint: ParamDesc,
    pub flatness: ParamDesc,
    pub diff_trans: ParamDesc,
    pub specular_reflection_rate: Val<f32>,
    pub specular_transmission_rate: Val<f32>,
    pub diffuse_reflection_rate: Val<f32>,
    pub diffuse_transmission_rate: Val<f32>,
}

/// A material's base colour: its own constant or a named texture.
#[derive(Clone, Debug)]
pub(crate) enum BaseDesc {
    Color(Val<Vec3>),
    Texture(Val<String>),
}

/// A placed shape.
#[derive(Clone, Debug)]
pub(crate) struct ObjectDesc {
    /// The given name, or "<type> <index>".
    pub name: String,
    /// The object's table (its `[[objects]]` header).
    pub at: At,
    /// Required except for a mesh file, where it overrides the file's materials.
    pub material: Option<Val<String>>,
    pub transform: Vec<Val<TransformOp>>,
    /// `instances`: one placement per transform list, each applied after
    /// `transform`; absent means one placement by `transform` alone.
    pub instances: Option<Val<Vec<Placement>>>,
    pub shape: ShapeDesc,
    /// The surface faces the other way (`flip_normals`; Mitsuba's
    /// `flip_normals`, pbrt's `ReverseOrientation` where no exact rewrite
    /// of the shape does it).
    pub flip_normals: bool,
}

/// One element of `instances`: a transform list.
pub(crate) type Placement = Val<Vec<Val<TransformOp>>>;

/// One entry of a `transform` list.
#[derive(Clone, Debug)]
pub(crate) enum TransformOp {
    Translate(Val<Vec3>),
    Rotate { axis: Val<Vec3>, degrees: Val<f32> },
    Scale(Val<Vec3>),
    Matrix(Val<[f32; 16]>),
}

/// Geometry in object space.
#[derive(Clone, Debug)]
pub(crate) enum ShapeDesc {
    Sphere { center: Val<Vec3>, radius: Val<f32> },
    Plane { point: Val<Vec3>, normal: Val<Vec3> },
    Quad { origin: Val<Vec3>, edge_u: Val<Vec3>, edge_v: Val<Vec3> },
    Polygon { vertices: Val<Vec<Val<Vec3>>> },
    Box { min: Val<Vec3>, max: Val<Vec3> },
    Triangle { vertices: Val<Vec<Val<Vec3>>> },
    Disk { radius: Val<f32>, inner_radius: Val<f32> },
    Cylinder { radius: Val<f32>, z_min: Val<f32>, z_max: Val<f32> },
    Mesh(MeshDesc),
    MeshFile(MeshFileDesc),
}

/// An inline triangle mesh.
#[derive(Clone, Debug)]
pub(crate) struct MeshDesc {
    /// Dense arrays, each with the place of its whole list: a million
    /// triangles are read at the speed of their text only without a place
    /// per value. The one error that names a single value, an index out of
    /// range, finds its place in `index_at`.
    pub positions: Val<Vec<Vec3>>,
    pub indices: Val<Vec<[i64; 3]>>,
    /// Where each index is written, in the order of `indices` (three per triangle).
    pub index_at: IndexPlaces,
    pub normals: Option<Val<Vec<Vec3>>>,
    pub uvs: Option<Val<Vec<Vec2>>>,
    /// False drops the normals (flat shading).
    pub smooth: Val<bool>,
}

/// Where each index of a [`MeshDesc`] is written.
#[derive(Clone, Debug)]
pub(crate) enum IndexPlaces {
    /// One place per index.
    Each(Vec<At>),
    /// Byte ranges of one file, one per index (a pbrt number list).
    Ranges { file: crate::source::FileId, ranges: Vec<std::ops::Range<usize>> },
    /// All at one place (indices a front end made up).
    All(At),
}

impl IndexPlaces {
    /// The place of flat index `k` (triangle `k / 3`, corner `k % 3`).
    pub fn at(&self, k: usize) -> At {
        match self {
            IndexPlaces::Each(v) => v.get(k).cloned().unwrap_or(At::Nowhere),
            IndexPlaces::Ranges { file, ranges } => {
                ranges.get(k).map_or(At::Nowhere, |r| At::Src(crate::source::Span { file: *file, range: r.clone() }))
            }
            IndexPlaces::All(at) => at.clone(),
        }
    }

    /// Swaps the places of two flat indices (a rewound triangle).
    pub fn swap(&mut self, a: usize, b: usize) {
        match self {
            IndexPlaces::Each(v) => v.swap(a, b),
            IndexPlaces::Ranges { ranges, .. } => ranges.swap(a, b),
            IndexPlaces::All(_) => {}
        }
    }
}

/// A mesh read from an OBJ, PLY or glTF file.
#[derive(Clone, Debug)]
pub(crate) struct MeshFileDesc {
    /// The path as written, relative to the scene file.
    pub file: Val<String>,
    /// Use the file's vertex normals (true) or shade flat.
    pub smooth: Val<bool>,
    /// Only the file's mesh of this index (0-based, in file order; Mitsuba's
    /// `shape_index`), not all of them.
    pub part: Option<Val<i64>>,
    /// Read the file's texture coordinates as `(u, 1 − v)`: Mitsuba reads
    /// PLY and serialized uvs with v down the image, Prism with v up.
    pub flip_v: bool,
    /// A mesh shaded without vertex normals faces by its winding after the
    /// object's transform, so a mirroring transform turns it over (Mitsuba
    /// computes its normals in world space); Prism's own rule transforms the
    /// object-space normal, which keeps its side.
    pub world_winding: bool,
}

/// A light.
#[derive(Clone, Debug)]
pub(crate) struct LightDesc {
    /// "light 2 (spot)", for messages.
    pub ctx: String,
    pub color: Val<Vec3>,
    pub intensity: Val<f32>,
    pub kind: LightKind,
}

/// What a light is.
#[derive(Clone, Debug)]
pub(crate) enum LightKind {
    Point {
        position: Val<Vec3>,
        falloff: Falloff,
    },
    Directional {
        direction: Val<Vec3>,
    },
    Spot {
        position: Val<Vec3>,
        aim: Aim,
        inner: Val<f32>,
        outer: Val<f32>,
        edge: prism::SpotEdge,
        falloff: Falloff,
        /// A named texture the spot projects (`texture`), the image's top
        /// towards `up` (`texture_up`).
        pattern: Option<Box<PatternDesc>>,
    },
    /// An environment map (`file`) or, without one, a constant colour.
    Environment {
        file: Option<Val<String>>,
        transform: Vec<Val<TransformOp>>,
        /// How the image covers the sphere (`mapping`).
        mapping: prism::light::Mapping,
    },
}

/// The image a spot light projects, as a slide projector.
#[derive(Clone, Debug)]
pub(crate) struct PatternDesc {
    /// The name of a texture of `[textures]`.
    pub texture: Val<String>,
    /// Which way the image's top faces (made perpendicular to the axis).
    pub up: Val<Vec3>,
}

/// Where a spot light points.
#[derive(Clone, Debug)]
pub(crate) enum Aim {
    Direction(Val<Vec3>),
    LookAt(Val<Vec3>),
}
