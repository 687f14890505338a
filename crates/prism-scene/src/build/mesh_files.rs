//! Mesh files (OBJ, PLY, glTF): each is read once, built once per shading
//! mode, and shared by every object that places it, so a thousand placements
//! of a model cost one mesh's memory.
//!
//! Files are keyed by their canonical path. Zero-area triangles are dropped
//! here, with a warning, before the render mesh is built (the readers keep
//! them so raw primitive ids match the file). Imported materials become Phong
//! materials (`base_color` multiplies a base texture), or metallic-roughness
//! materials where the file describes one (glTF); meshes without one get a
//! shared default grey.

use super::materials::Looks;
use crate::FileDigest;
use crate::description::{MeshFileDesc, ObjectDesc, ShapeDesc};
use crate::error::{At, ErrorKind, Problem, Res, io_reason};
use crate::import::{
    self, ImageRef, ImportError, ImportedLayers, ImportedMaterial, ImportedScene, Layout, Location, MeshData,
    MeshFormat, ReadOptions,
};
use crate::source::SourceMap;
use crate::summary::MeshFileSummary;
use crate::texture_file;
use prism::material::{Alpha, AlphaMode, Emission, MetallicRoughnessLayers, MetallicRoughnessMaterial};
use prism::math::{Bounds3, Mat4};
use prism::texture::UV1;
use prism::{
    AttributeKind, ImageSampler, Material, MaterialId, MeshAttribute, MeshId, Phong, TexelFilter, Texture, TextureId,
    Transform, TriangleMesh, Vec2, Vec3, Vec4, Wrap,
};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// One mesh of a file, placed by one of the file's instances.
pub(super) struct Part {
    pub mesh: MeshId,
    /// Mesh to file space (a glTF node's world matrix; identity for OBJ/PLY).
    pub transform: Transform,
    pub material: MaterialId,
    /// The instance's or mesh's name in the file.
    pub name: String,
}

/// A mesh file read before the build (a model rendered alone is read for
/// its bounds first), as [`Layout::Render`] reads it without flipping uvs.
pub(crate) struct Preloaded {
    /// Its canonical path.
    pub path: PathBuf,
    pub scene: ImportedScene,
}

/// The mesh files of one scene.
pub(super) struct MeshFiles<'a> {
    sources: &'a SourceMap,
    entries: Vec<Entry>,
    /// (canonical path, uvs flipped) → entry.
    by_path: HashMap<(PathBuf, bool), usize>,
    /// Files some object places with the file's own materials.
    with_materials: HashSet<PathBuf>,
    textures: HashMap<(TextureKey, [u32; 3], SamplerKey), TextureId>,
    grey: Option<MaterialId>,
    /// The mesh attributes some texture reads: only these are kept.
    wanted: Vec<String>,
    preloaded: Option<Preloaded>,
    pub warnings: Vec<String>,
    /// What the importers repaired, with the object that read the file (also
    /// in `warnings`; `--strict` refuses the first).
    pub repairs: Vec<(ImportError, At)>,
    /// Every file read: the mesh files, their material libraries, buffers
    /// and textures.
    pub files: Vec<FileDigest>,
}

/// An image texture made once per (image, colour space, tint).
#[derive(Clone, PartialEq, Eq, Hash)]
enum TextureKey {
    /// A file; `raw` reads its values as they are (data, not colours),
    /// `alpha` its alpha channel alone.
    File { path: PathBuf, raw: bool, alpha: bool },
    /// An image inside mesh file `entry`, of material `material`'s `slot`.
    Embedded { entry: usize, material: usize, slot: Slot },
}

/// An [`ImageSampler`] as a hashable key (its transform by bits).
type SamplerKey = ([Wrap; 2], TexelFilter, TexelFilter, Option<TexelFilter>, u8, [u32; 6]);

fn sampler_key(s: &ImageSampler) -> SamplerKey {
    (s.wrap, s.mag, s.min, s.mip, s.uv_set, s.transform.to_cols_array().map(f32::to_bits))
}

/// Which of a material's images.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Slot {
    Base,
    MetallicRoughness,
    Emissive,
    Normal,
    Transmission,
    /// The base colour image's alpha channel: the material's coverage.
    Alpha,
    Specular,
    SpecularColor,
    SheenColor,
    SheenRoughness,
    Clearcoat,
    ClearcoatRoughness,
    ClearcoatNormal,
}

impl Slot {
    /// Read as data (`v/255`) rather than sRGB-decoded colour.
    fn raw(self) -> bool {
        matches!(
            self,
            Slot::MetallicRoughness
                | Slot::Normal
                | Slot::Transmission
                | Slot::Clearcoat
                | Slot::ClearcoatRoughness
                | Slot::ClearcoatNormal
        )
    }

    /// Read from the alpha channel alone (`a/255`, linear; an image without
    /// one is opaque: the tint alone).
    fn alpha(self) -> bool {
        matches!(self, Slot::Alpha | Slot::Specular | Slot::SheenRoughness)
    }

    /// The glTF key of its texture info, which names its sampler
    /// ([`ImportedMaterial::sampler`]).
    fn key(self) -> &'static str {
        match self {
            // The alpha is the base colour texture's fourth channel.
            Slot::Base | Slot::Alpha => "baseColorTexture",
            Slot::MetallicRoughness => "metallicRoughnessTexture",
            Slot::Emissive => "emissiveTexture",
            Slot::Normal => "normalTexture",
            Slot::Transmission => "transmissionTexture",
            Slot::Specular => "specularTexture",
            Slot::SpecularColor => "specularColorTexture",
            Slot::SheenColor => "sheenColorTexture",
            Slot::SheenRoughness => "sheenRoughnessTexture",
            Slot::Clearcoat => "clearcoatTexture",
            Slot::ClearcoatRoughness => "clearcoatRoughnessTexture",
            Slot::ClearcoatNormal => "clearcoatNormalTexture",
        }
    }

    fn name(self) -> &'static str {
        match self {
            Slot::Base => "base",
            Slot::MetallicRoughness => "metallic-roughness",
            Slot::Emissive => "emissive",
            Slot::Normal => "normal",
            Slot::Transmission => "transmission",
            Slot::Alpha => "base colour alpha",
            Slot::Specular => "specular",
            Slot::SpecularColor => "specular colour",
            Slot::SheenColor => "sheen colour",
            Slot::SheenRoughness => "sheen roughness",
            Slot::Clearcoat => "clearcoat",
            Slot::ClearcoatRoughness => "clearcoat roughness",
            Slot::ClearcoatNormal => "clearcoat normal",
        }
    }
}

struct Entry {
    written: String,
    path: PathBuf,
    scene: ImportedScene,
    /// Per shading mode (flat, smooth): the built mesh of each file mesh, or
    /// `None` when none of its triangles has area.
    built: [Option<Vec<Option<MeshId>>>; 2],
    materials: Vec<Option<MaterialId>>,
    triangles: usize,
    instances: usize,
    bounds: Bounds3,
}

/// "mesh `a`", "2 meshes (`a`, `b`)", or the first few of many.
fn meshes_named(names: &[&str]) -> String {
    const SHOWN: usize = 4;
    let list: Vec<String> = names.iter().take(SHOWN).map(|n| format!("`{n}`")).collect();
    match names.len() {
        1 => format!("mesh {}", list[0]),
        n if n <= SHOWN => format!("{n} meshes ({})", list.join(", ")),
        n => format!("{n} meshes ({}, ...)", list.join(", ")),
    }
}

fn fail(e: ImportError, at: &At) -> Problem {
    Problem::new(ErrorKind::Import(e), at.clone())
}

fn file_error(path: &Path, message: String) -> ImportError {
    ImportError { file: path.to_owned(), location: Location::File, message }
}

impl<'a> MeshFiles<'a> {
    /// Notes which files are placed with their own materials (an OBJ whose
    /// every placement overrides the material is read without its MTL files).
    /// `wanted` names the mesh attributes textures read.
    pub fn new(
        sources: &'a SourceMap,
        objects: &[ObjectDesc],
        wanted: Vec<String>,
        preloaded: Option<Preloaded>,
    ) -> Self {
        let mut with_materials = HashSet::new();
        for o in objects {
            if let (ShapeDesc::MeshFile(f), None) = (&o.shape, &o.material)
                && let Ok(p) = std::fs::canonicalize(sources.dir_of(&f.file.at).join(&f.file.v))
            {
                with_materials.insert(p);
            }
        }
        Self {
            sources,
            entries: Vec::new(),
            by_path: HashMap::new(),
            with_materials,
            textures: HashMap::new(),
            grey: None,
            wanted,
            preloaded,
            warnings: Vec::new(),
            repairs: Vec::new(),
            files: Vec::new(),
        }
    }

    /// Reads (once) and builds (once per shading mode) the file `f` names, and
    /// returns its entry and parts. `material` overrides the file's materials.
    pub fn load(
        &mut self,
        f: &MeshFileDesc,
        material: Option<MaterialId>,
        looks: &mut Looks,
        meshes: &mut Vec<TriangleMesh>,
    ) -> Res<(usize, Vec<Part>)> {
        let at = &f.file.at;
        let path = self.sources.dir_of(&f.file.at).join(&f.file.v);
        let Some(format) = MeshFormat::of(&path) else {
            return Err(fail(
                file_error(
                    &path,
                    "unknown mesh file type: Prism reads .obj, .ply, .gltf, .glb and .serialized files".into(),
                ),
                at,
            ));
        };
        let canonical = std::fs::canonicalize(&path).map_err(|e| {
            let p = fail(file_error(&path, format!("cannot read the file: {}", io_reason(&e))), at);
            if path.as_os_str() == f.file.v.as_str() {
                p
            } else {
                p.hint(format!("paths are relative to the scene file; this one is `{}`", path.display()))
            }
        })?;
        let key = (canonical, f.flip_v);
        let entry = match self.by_path.get(&key) {
            Some(&i) => i,
            None => {
                let own = format != MeshFormat::Obj || self.with_materials.contains(&key.0);
                let layout = if own { Layout::Render } else { Layout::Geometry };
                let ready = layout == Layout::Render && !f.flip_v;
                let mut scene = match self.preloaded.take_if(|p| ready && p.path == key.0) {
                    Some(p) => p.scene,
                    None => import::read_mesh(&path, &ReadOptions { layout }).map_err(|e| fail(e, at))?,
                };
                if f.flip_v {
                    for m in &mut scene.meshes {
                        for uv in m.uvs.iter_mut().flatten() {
                            uv[1] = 1.0 - uv[1];
                        }
                    }
                }
                self.files.extend(scene.files.iter().cloned());
                self.warnings.extend(scene.warnings.iter().map(|w| format!("{}: {w}", path.display())));
                self.warnings.extend(scene.repairs.iter().map(ImportError::warning));
                self.repairs.extend(scene.repairs.iter().map(|r| (r.clone(), at.clone())));
                let materials = vec![None; scene.materials.len()];
                self.entries.push(Entry {
                    written: f.file.v.clone(),
                    path: path.clone(),
                    scene,
                    built: [None, None],
                    materials,
                    triangles: 0,
                    instances: 0,
                    bounds: Bounds3::EMPTY,
                });
                self.by_path.insert(key, self.entries.len() - 1);
                self.entries.len() - 1
            }
        };
        let smooth = usize::from(f.smooth.v);
        if self.entries[entry].built[smooth].is_none() {
            self.build_meshes(entry, smooth == 1, meshes).map_err(|e| fail(e, at))?;
        }
        let count = self.entries[entry].scene.meshes.len();
        let only = match &f.part {
            Some(p) if p.v < 0 || p.v as u64 >= count as u64 => {
                return Err(Problem::new(
                    ErrorKind::OutOfRange(format!(
                        "`part` {} of `{}` is not one of its {count} meshes (0 to {})",
                        p.v,
                        f.file.v,
                        count.saturating_sub(1)
                    )),
                    p.at.clone(),
                ));
            }
            Some(p) => Some(p.v as usize),
            None => None,
        };
        let mut parts = Vec::with_capacity(self.entries[entry].scene.instances.len());
        for k in 0..self.entries[entry].scene.instances.len() {
            if only.is_some_and(|m| self.entries[entry].scene.instances[k].mesh != m) {
                continue;
            }
            let (id, transform, name, own) = {
                let e = &self.entries[entry];
                let inst = &e.scene.instances[k];
                let Some(&id) = e.built[smooth].as_ref().expect("built above").get(inst.mesh) else {
                    let msg = format!(
                        "instance `{}` names mesh {}, but the file has {}",
                        inst.name,
                        inst.mesh,
                        e.scene.meshes.len()
                    );
                    return Err(fail(file_error(&e.path, msg), at));
                };
                let Some(id) = id else { continue };
                let transform = Transform::from_matrix(Mat4::from_cols_array(&inst.matrix)).map_err(|err| {
                    fail(file_error(&e.path, format!("the transform of `{}` cannot be used: {err}", inst.name)), at)
                })?;
                let mesh = &e.scene.meshes[inst.mesh];
                let name = if inst.name.is_empty() { mesh.name.clone() } else { inst.name.clone() };
                (id, transform, name, mesh.material)
            };
            let material = match (material, own) {
                (Some(m), _) => m,
                (None, Some(i)) => self.material(entry, i, at, looks)?,
                (None, None) => self.grey(looks),
            };
            parts.push(Part { mesh: id, transform, material, name });
        }
        Ok((entry, parts))
    }

    /// The lights file `entry` places (glTF `KHR_lights_punctual`), each
    /// placed by `placement` (the object's transform) after its node's.
    pub fn lights(&self, entry: usize, placement: &Transform) -> Vec<(import::ImportedLight, prism::Light)> {
        let lights = self.entries[entry].scene.lights.iter();
        lights.filter_map(|l| Some((l.clone(), file_light(l, placement)?))).collect()
    }

    /// The names of the attributes of the meshes of `entry`, for messages.
    pub fn attribute_names(&self, entry: usize) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for m in &self.entries[entry].scene.meshes {
            for a in &m.attributes {
                if !names.contains(&a.name) {
                    names.push(a.name.clone());
                }
            }
        }
        names
    }

    /// Counts one placed object of `entry` with world bounds `b`.
    pub fn placed(&mut self, entry: usize, b: Bounds3) {
        let e = &mut self.entries[entry];
        e.instances += 1;
        e.bounds = e.bounds.union(b);
    }

    /// The files in first-referenced order, for the summary.
    pub fn summaries(&self) -> Vec<MeshFileSummary> {
        self.entries
            .iter()
            .map(|e| MeshFileSummary {
                file: e.written.clone(),
                triangles: e.triangles,
                instances: e.instances,
                bounds: e.bounds,
            })
            .collect()
    }

    fn build_meshes(&mut self, entry: usize, smooth: bool, meshes: &mut Vec<TriangleMesh>) -> Result<(), ImportError> {
        let first = self.entries[entry].built.iter().all(Option::is_none);
        let e = &mut self.entries[entry];
        let several = e.scene.meshes.len() > 1;
        let mut ids = Vec::with_capacity(e.scene.meshes.len());
        let mut triangles = 0;
        // One warning per kind per file, however many meshes it has: counts
        // and names, not a line per mesh.
        let (mut dropped_total, mut dropped_in) = (0, Vec::new());
        let mut skipped = Vec::new();
        for m in &e.scene.meshes {
            // A metallic-roughness material multiplies its base colour by the vertex colours.
            let material = m.material.and_then(|i| e.scene.materials.get(i));
            let colored = material.is_some_and(|x| x.pbr.is_some());
            // A texture on the second uv set reads it as the mesh attribute `uv1`.
            let uv1 = material.is_some_and(|x| x.samplers.iter().any(|(_, s)| s.uv_set == 1));
            let (mesh, dropped) = render_mesh(m, smooth, &self.wanted, colored, uv1, &e.path)?;
            if first && dropped > 0 && mesh.is_some() {
                dropped_total += dropped;
                dropped_in.push(m.name.as_str());
            }
            match mesh {
                Some(mesh) => {
                    triangles += mesh.triangle_count();
                    meshes.push(mesh);
                    ids.push(Some(MeshId(meshes.len() as u32 - 1)));
                }
                None => {
                    if first && several {
                        skipped.push(m.name.as_str());
                    }
                    ids.push(None);
                }
            }
        }
        let file = e.path.display();
        if dropped_total > 0 {
            let s = if dropped_total == 1 { "" } else { "s" };
            let which = if several { format!(" in {}", meshes_named(&dropped_in)) } else { String::new() };
            self.warnings.push(format!("{file}: dropped {dropped_total} zero-area triangle{s}{which}"));
        }
        if !skipped.is_empty() {
            let none = if skipped.len() == 1 { "none of its triangles has" } else { "none of their triangles has" };
            self.warnings.push(format!("{file}: skipped {}: {none} area", meshes_named(&skipped)));
        }
        if ids.iter().all(Option::is_none) {
            return Err(file_error(&e.path, "the file has no triangles with area: nothing to render".into()));
        }
        e.triangles = triangles;
        e.built[usize::from(smooth)] = Some(ids);
        Ok(())
    }

    fn grey(&mut self, looks: &mut Looks) -> MaterialId {
        *self.grey.get_or_insert_with(|| {
            looks.textures.push(Texture::Constant(Vec3::splat(0.8)));
            let base = TextureId(looks.textures.len() as u32 - 1);
            looks.materials.push(Material::Phong(Phong { base, ..Phong::default() }));
            MaterialId(looks.materials.len() as u32 - 1)
        })
    }

    /// Material `i` of `entry` as a Phong material, made on first use.
    fn material(&mut self, entry: usize, i: usize, at: &At, looks: &mut Looks) -> Res<MaterialId> {
        let e = &self.entries[entry];
        let Some(m) = e.scene.materials.get(i) else {
            let msg = format!("a mesh names material {i}, but the file has {}", e.scene.materials.len());
            return Err(fail(file_error(&e.path, msg), at));
        };
        if let Some(id) = e.materials[i] {
            return Ok(id);
        }
        check_material(m).map_err(|msg| fail(file_error(&e.path, format!("material `{}`: {msg}", m.name)), at))?;
        let tint = Vec3::from_array(m.base_color);
        let base_image = match (&m.base_texture, &m.base_texture_data) {
            (Some(p), _) => Some(ImageRef::File(p.clone())),
            (None, Some(d)) => Some(ImageRef::Embedded(d.clone())),
            (None, None) => None,
        };
        let base = self.texture(entry, i, Slot::Base, base_image.as_ref(), tint, at, looks)?;
        let m = &self.entries[entry].scene.materials[i];
        if let Some(pbr) = m.pbr.clone() {
            let emissive = Vec3::from_array(m.emission);
            let ior = m.ior;
            let mr = Vec3::new(1.0, pbr.roughness, pbr.metallic);
            let mr = self.texture(
                entry,
                i,
                Slot::MetallicRoughness,
                pbr.metallic_roughness_texture.as_ref(),
                mr,
                at,
                looks,
            )?;
            let emission_texture = match &pbr.emissive_texture {
                Some(img) if emissive.max_element() > 0.0 => {
                    Some(self.texture(entry, i, Slot::Emissive, Some(img), Vec3::ONE, at, looks)?)
                }
                _ => None,
            };
            let t = Vec3::splat(pbr.transmission);
            let transmission =
                self.texture(entry, i, Slot::Transmission, pbr.transmission_texture.as_ref(), t, at, looks)?;
            let normal_map = match &pbr.normal_texture {
                Some(img) => Some(self.texture(entry, i, Slot::Normal, Some(img), Vec3::ONE, at, looks)?),
                None => None,
            };
            let layers = self.layers(entry, i, &pbr.layers, at, looks)?;
            let (emission, emission_texture) = if layers.unlit {
                // KHR_materials_unlit: the base colour (factor × texture) is
                // the emission, the emissive factor ignored.
                (Some(Emission { radiance: Vec3::ONE, two_sided: true }), Some(base))
            } else {
                let e = (emissive.max_element() > 0.0).then_some(Emission { radiance: emissive, two_sided: true });
                (e, emission_texture)
            };
            let material = Material::MetallicRoughness(MetallicRoughnessMaterial {
                base_color: base,
                vertex_color: !layers.unlit,
                metallic: mr,
                roughness: mr,
                ior,
                transmission,
                emission,
                emission_texture,
                normal_map,
                normal_scale: pbr.normal_scale,
                layers,
            });
            // glTF's alpha: baseColorFactor.a × the base texture's alpha ×
            // COLOR_0.a, read where rays meet the surface.
            let material = match pbr.alpha_mode {
                AlphaMode::Opaque => material,
                mode => {
                    let a = Vec3::splat(pbr.base_alpha);
                    let coverage = self.texture(entry, i, Slot::Alpha, base_image.as_ref(), a, at, looks)?;
                    let alpha = Alpha { coverage, vertex_alpha: true, mode, cutoff: pbr.alpha_cutoff };
                    Material::Alpha { alpha, inner: Box::new(material) }
                }
            };
            looks.materials.push(material);
            let id = MaterialId(looks.materials.len() as u32 - 1);
            self.entries[entry].materials[i] = Some(id);
            return Ok(id);
        }
        looks.materials.push(Material::Phong(Phong {
            base,
            kd: m.kd,
            ks: m.ks,
            exponent: m.exponent,
            kr: Vec3::from_array(m.kr),
            kt: Vec3::from_array(m.kt),
            ior: m.ior,
            fresnel: m.fresnel,
            emission: m
                .emission
                .iter()
                .any(|&e| e > 0.0)
                .then(|| prism::material::Emission { radiance: Vec3::from_array(m.emission), two_sided: false }),
            ..Phong::default()
        }));
        let id = MaterialId(looks.materials.len() as u32 - 1);
        self.entries[entry].materials[i] = Some(id);
        Ok(id)
    }
}

impl MeshFiles<'_> {
    /// The textures of material `i`'s extension layers: each factor the tint
    /// of its texture, or a constant.
    fn layers(
        &mut self,
        entry: usize,
        i: usize,
        l: &ImportedLayers,
        at: &At,
        looks: &mut Looks,
    ) -> Res<MetallicRoughnessLayers> {
        let mut out = MetallicRoughnessLayers { unlit: l.unlit, ..MetallicRoughnessLayers::default() };
        if l.unlit {
            return Ok(out);
        }
        if let Some(s) = &l.specular {
            out.specular =
                Some(self.texture(entry, i, Slot::Specular, s.texture.as_ref(), Vec3::splat(s.factor), at, looks)?);
            let c = Vec3::from_array(s.color);
            out.specular_color =
                Some(self.texture(entry, i, Slot::SpecularColor, s.color_texture.as_ref(), c, at, looks)?);
        }
        if let Some(s) = l.sheen.as_ref().filter(|s| s.color.iter().any(|&c| c > 0.0)) {
            let c = Vec3::from_array(s.color);
            out.sheen_color = Some(self.texture(entry, i, Slot::SheenColor, s.color_texture.as_ref(), c, at, looks)?);
            let r = Vec3::splat(s.roughness);
            out.sheen_roughness =
                Some(self.texture(entry, i, Slot::SheenRoughness, s.roughness_texture.as_ref(), r, at, looks)?);
        }
        out.volume = l.volume.as_ref().map(|v| prism::material::Volume {
            attenuation_color: Vec3::from_array(v.attenuation_color),
            attenuation_distance: v.attenuation_distance,
        });
        if let Some(c) = l.clearcoat.as_ref().filter(|c| c.factor > 0.0) {
            out.clearcoat =
                Some(self.texture(entry, i, Slot::Clearcoat, c.texture.as_ref(), Vec3::splat(c.factor), at, looks)?);
            let r = Vec3::splat(c.roughness);
            out.clearcoat_roughness =
                Some(self.texture(entry, i, Slot::ClearcoatRoughness, c.roughness_texture.as_ref(), r, at, looks)?);
            if let Some(img) = &c.normal_texture {
                out.clearcoat_normal_map =
                    Some(self.texture(entry, i, Slot::ClearcoatNormal, Some(img), Vec3::ONE, at, looks)?);
                out.clearcoat_normal_scale = c.normal_scale;
            }
        }
        Ok(out)
    }

    /// The texture of material `i`'s image `image` in `slot` times `tint`
    /// (made once per image, colour space and tint), or the constant `tint`.
    #[allow(clippy::too_many_arguments)]
    fn texture(
        &mut self,
        entry: usize,
        i: usize,
        slot: Slot,
        image: Option<&ImageRef>,
        tint: Vec3,
        at: &At,
        looks: &mut Looks,
    ) -> Res<TextureId> {
        let Some(image) = image else {
            looks.textures.push(Texture::Constant(tint));
            return Ok(TextureId(looks.textures.len() as u32 - 1));
        };
        let e = &self.entries[entry];
        let bad = |reason: String, shown: String| {
            Problem::new(ErrorKind::TextureImage { path: shown, reason }, at.clone()).hint(format!(
                "the {} texture of material `{}` in `{}`",
                slot.name(),
                e.scene.materials[i].name,
                e.path.display()
            ))
        };
        let key = match image {
            ImageRef::File(path) => TextureKey::File { path: path.clone(), raw: slot.raw(), alpha: slot.alpha() },
            ImageRef::Embedded(_) => TextureKey::Embedded { entry, material: i, slot },
        };
        let sampler = e.scene.materials[i].sampler(slot.key());
        let key = (key, tint.to_array().map(f32::to_bits), sampler_key(&sampler));
        if let Some(&id) = self.textures.get(&key) {
            return Ok(id);
        }
        // An alpha slot's image without an alpha channel is opaque: the tint alone.
        let img = match image {
            ImageRef::File(p) => {
                let (img, digest) = match (slot.alpha(), slot.raw()) {
                    (true, _) => texture_file::load_alpha(p),
                    (false, true) => texture_file::load_raw(p).map(|(i, d)| (Some(i), d)),
                    (false, false) => texture_file::load(p).map(|(i, d)| (Some(i), d)),
                }
                .map_err(|r| bad(r, p.display().to_string()))?;
                self.files.push(digest);
                img
            }
            ImageRef::Embedded(data) => match (slot.alpha(), slot.raw()) {
                (true, _) => texture_file::decode_alpha(&data.bytes),
                (false, true) => texture_file::decode_raw(&data.bytes).map(Some),
                (false, false) => texture_file::decode(&data.bytes).map(Some),
            }
            .map_err(|r| bad(r, format!("{} ({})", e.path.display(), data.name)))?,
        };
        looks.textures.push(match img {
            Some(img) => Texture::image(img, tint, Vec2::ONE, sampler),
            None => Texture::Constant(tint),
        });
        let id = TextureId(looks.textures.len() as u32 - 1);
        self.textures.insert(key, id);
        Ok(id)
    }
}

/// A file's light as Prism's light, placed by `placement` after its
/// node's matrix; `None` when the placement squashes its direction to zero.
pub(crate) fn file_light(l: &import::ImportedLight, placement: &Transform) -> Option<prism::Light> {
    let m = placement.m * Mat4::from_cols_array(&l.matrix);
    let position = m.transform_point3a(Vec3::ZERO);
    let direction = m.transform_vector3a(Vec3::NEG_Z).try_normalize()?;
    let intensity = Vec3::from_array(l.intensity);
    let falloff = prism::Falloff::InverseSquare;
    Some(match l.kind {
        import::LightKind::Point => prism::Light::Point { position, intensity, falloff },
        import::LightKind::Directional => prism::Light::Directional { direction, intensity },
        import::LightKind::Spot { inner, outer } => prism::Light::Spot {
            position,
            direction,
            intensity,
            cos_inner: inner.cos(),
            cos_outer: outer.cos(),
            edge: prism::SpotEdge::SquaredCosine,
            falloff,
            pattern: None,
        },
    })
}

/// An imported material's values in the ranges Phong takes.
fn check_material(m: &ImportedMaterial) -> Result<(), String> {
    for (key, c) in [("base colour", m.base_color), ("kr", m.kr), ("kt", m.kt), ("emission", m.emission)] {
        if !c.iter().all(|v| v.is_finite() && *v >= 0.0) {
            return Err(format!("{key} {c:?} must be finite with no negative channel"));
        }
    }
    for (key, v) in [("kd", m.kd), ("ks", m.ks), ("exponent", m.exponent)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!("{key} must be a finite number >= 0, found {v}"));
        }
    }
    if !(m.ior.is_finite() && m.ior > 0.0) {
        return Err(format!("the index of refraction must be greater than 0, found {}", m.ior));
    }
    Ok(())
}

/// The render mesh of `m` without its zero-area triangles (and their face
/// attributes), with the attributes in `wanted` (and `vertex_color` and
/// `vertex_alpha` where `colored`, its second uv set as
/// [`prism::texture::UV1`] where `uv1`), and how many triangles were
/// dropped; `None` when no triangle is left.
fn render_mesh(
    m: &MeshData,
    smooth: bool,
    wanted: &[String],
    colored: bool,
    uv1: bool,
    path: &Path,
) -> Result<(Option<TriangleMesh>, usize), ImportError> {
    let bad = |msg: String| file_error(path, format!("mesh `{}`: {msg}", m.name));
    let positions: Vec<Vec3> = m.positions.iter().map(|&p| Vec3::from_array(p)).collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(bad(format!("vertex {i} has a NaN or infinite coordinate {}", positions[i])));
    }
    let n = positions.len();
    let check = |what: &str, got: Option<usize>| match got {
        Some(got) if got != n => Err(bad(format!("{got} {what} for {n} vertices: expected one per vertex"))),
        _ => Ok(()),
    };
    check("normals", m.normals.as_ref().map(Vec::len))?;
    check("uvs", m.uvs.as_ref().map(Vec::len))?;
    check("second-set uvs", m.uvs1.as_ref().map(Vec::len))?;
    check("tangents", m.tangents.as_ref().map(Vec::len))?;
    let mut kept = Vec::with_capacity(m.triangles.len());
    let mut kept_index = Vec::new();
    for (t, tri) in m.triangles.iter().enumerate() {
        if let Some(&i) = tri.iter().find(|&&i| i as usize >= n) {
            return Err(bad(format!("triangle {t} uses vertex {i}, but there are {n} vertices")));
        }
        let [a, b, c] = tri.map(|i| positions[i as usize]);
        if (b - a).cross(c - a) != Vec3::ZERO {
            kept.push(*tri);
            kept_index.push(t);
        }
    }
    let mut attributes: Vec<MeshAttribute> = m
        .attributes
        .iter()
        .filter(|a| wanted.contains(&a.name) || (colored && matches!(a.name.as_str(), "vertex_color" | "vertex_alpha")))
        .map(|a| match a.kind {
            AttributeKind::Vertex => a.clone(),
            // A face value per kept triangle (when the file's count fits;
            // the mesh refuses it otherwise).
            AttributeKind::Face if a.values.len() == a.channels * m.triangles.len() => {
                let c = a.channels;
                let values = kept_index.iter().flat_map(|&t| a.values[c * t..c * t + c].iter().copied()).collect();
                MeshAttribute { values, ..a.clone() }
            }
            AttributeKind::Face => a.clone(),
        })
        .collect();
    if let Some(uvs1) = m.uvs1.as_ref().filter(|_| uv1) {
        let values = uvs1.iter().flatten().copied().collect();
        attributes.push(MeshAttribute { name: UV1.to_owned(), kind: AttributeKind::Vertex, channels: 2, values });
    }
    let dropped = m.triangles.len() - kept.len();
    if kept.is_empty() {
        return Ok((None, dropped));
    }
    let normals =
        if smooth { m.normals.as_ref().map(|ns| ns.iter().map(|&v| Vec3::from_array(v)).collect()) } else { None };
    let uvs = m.uvs.as_ref().map(|uv| uv.iter().map(|&v| Vec2::from_array(v)).collect());
    let tangents = m.tangents.as_ref().map(|t| t.iter().map(|&v| Vec4::from_array(v)).collect());
    let mesh = TriangleMesh::with_tangents(positions, normals, uvs, kept, attributes, tangents)
        .map_err(|e| bad(e.to_string()))?;
    Ok((Some(mesh), dropped))
}
