//! A loaded scene's parameters, by name: the camera, every material's
//! numbers and colours, every light's, each object's transform and the
//! background, listed, read and set as Mitsuba 3's `traverse` does, then
//! applied to the built scene without building its meshes again.
//!
//! A parameter is a value of the scene description (`description.rs`).
//! Setting one writes it there and builds the part it belongs to again with
//! the build's own code (`build/`): a value the scene file could not hold
//! is refused with the build's own message, and what an edit applies is
//! what a fresh load of the scene file with that value written into it
//! builds. [`Params::apply`] hands the rebuilt parts to
//! [`prism::Scene::edit`], which makes every table that depends on them
//! again and keeps the meshes and their BVHs.

mod fields;
pub(crate) mod reload;

use crate::build::lights::MapOf;
use crate::build::materials::{self, Slots};
use crate::build::objects::{self, LightOrigin, Origin};
use crate::build::{self as b, mesh_files};
use crate::description::{
    CameraDesc, LightDesc, MaterialDesc, ObjectDesc, RenderDesc, ShapeDesc, TextureDesc, TransformOp, Val,
};
use crate::error::{At, Problem};
use crate::source::SourceMap;
use fields::Field;
use prism::light::Environment;
use prism::{Light, MaterialId, Scene, SceneEdit, Settings, Texture, Transform, Vec3};
use std::collections::BTreeSet;
use std::ops::Range;

/// What a parameter holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParamKind {
    /// One number.
    Float,
    /// A linear RGB colour; set as three numbers or one (a grey).
    Color,
    /// A point or direction, three numbers.
    Vector,
    /// A 4×4 object-to-world matrix, row by row; its last row is 0, 0, 0, 1.
    Matrix,
}

impl ParamKind {
    /// What a value of this kind is, for messages.
    pub fn expected(self) -> &'static str {
        match self {
            ParamKind::Float => "a number",
            ParamKind::Color => "a colour (3 numbers, or 1 for a grey)",
            ParamKind::Vector => "3 numbers",
            ParamKind::Matrix => "a 4x4 matrix",
        }
    }
}

/// A parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A number.
    Float(f32),
    /// Three numbers: a colour, point or direction.
    Vec3(Vec3),
    /// A 4×4 matrix, `rows[r][c]`.
    Matrix([[f32; 4]; 4]),
}

impl ParamValue {
    fn found(&self) -> &'static str {
        match self {
            ParamValue::Float(_) => "a number",
            ParamValue::Vec3(_) => "3 numbers",
            ParamValue::Matrix(_) => "a 4x4 matrix",
        }
    }
}

/// One parameter: its name, kind and current value (set values included).
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// `camera.eye`, `materials.red.color`, `lights.0.intensity`,
    /// `objects.dragon.transform`, `render.background`, ...
    pub name: String,
    /// What it holds.
    pub kind: ParamKind,
    /// Its value.
    pub value: ParamValue,
}

/// A refused parameter: which, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("parameter `{name}`: {reason}")]
pub struct ParamError {
    /// The parameter as named.
    pub name: String,
    /// What is wrong, worded for a person.
    pub reason: String,
    /// What kind of refusal.
    pub kind: ParamErrorKind,
}

/// Why a parameter was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParamErrorKind {
    /// The scene has no parameter of that name.
    Unknown,
    /// The value is of another kind than the parameter's.
    WrongType,
    /// The value is one the scene file could not hold (out of range, a
    /// zero direction, a singular matrix): the build's own check.
    Invalid,
    /// The renderer refused the edited scene, which is left as it was.
    Scene,
}

/// What the build made that an edit builds again: the render settings (a
/// camera's field of view depends on the image's shape), the ids of the
/// materials' own constants, where each object and file light came from.
#[derive(Clone, Debug)]
pub(crate) struct Made {
    pub settings: Settings,
    pub constants: Range<u32>,
    pub origins: Vec<Origin>,
    pub light_origins: Vec<LightOrigin>,
    /// The named textures a spot light projects, by index (the rest are
    /// not kept: only a spot's pattern reads a built texture).
    pub patterns: Vec<(usize, Texture)>,
}

/// The parts [`Params::apply`] builds again.
#[derive(Clone, Debug, Default)]
struct Dirty {
    render: bool,
    camera: bool,
    materials: bool,
    lights: BTreeSet<usize>,
    objects: BTreeSet<usize>,
    /// The parameters set, for a refusal of them all.
    names: Vec<String>,
}

/// The parameters of one loaded scene ([`crate::Loaded::params`]): list,
/// read and set them by name, then [`Params::apply`] them to the scene they
/// were loaded with.
#[derive(Clone, Debug)]
pub struct Params {
    made: Made,
    render: RenderDesc,
    camera: CameraDesc,
    textures: Vec<TextureDesc>,
    materials: Vec<MaterialDesc>,
    lights: Vec<LightDesc>,
    /// The description's objects, their geometry dropped (an edit never
    /// builds it), and each one's own transform as built.
    objects: Vec<(ObjectDesc, Transform)>,
    /// Each light's built texture list for spot patterns: `patterns` at their
    /// indices, black elsewhere.
    pattern_textures: Vec<Texture>,
    /// Each object's name in parameter names ([`Params::object_name`]).
    object_names: Vec<String>,
    dirty: Dirty,
    /// The description with its parameter values blanked
    /// (`reload::structure`): what an edited file must match to be applied
    /// as parameters.
    pub(crate) structure: String,
}

/// A parameter's place in the description.
enum Target {
    Render(&'static str),
    Camera(&'static str),
    Material(usize, &'static str),
    Light(usize, &'static str),
    Object(usize),
}

impl Params {
    /// The parameters of the scene built from `d`.
    pub(crate) fn new(d: &crate::description::SceneDesc, made: Made) -> Self {
        let objects = d
            .objects
            .iter()
            .map(|o| {
                let own = objects::transform(&o.transform, "").unwrap_or(Transform::IDENTITY);
                let none =
                    ShapeDesc::Sphere { center: Val::new(Vec3::ZERO, At::Nowhere), radius: Val::new(0.0, At::Nowhere) };
                (ObjectDesc { shape: none, ..o.clone() }, own)
            })
            .collect();
        let mut pattern_textures = vec![Texture::Constant(Vec3::ZERO); d.textures.len()];
        for (i, t) in &made.patterns {
            pattern_textures[*i] = t.clone();
        }
        let object_names = (0..d.objects.len()).map(|i| object_name(&d.objects, i)).collect();
        Self {
            object_names,
            made,
            render: d.render.clone(),
            camera: d.camera.clone(),
            textures: d.textures.clone(),
            materials: d.materials.clone(),
            lights: d.lights.clone(),
            objects,
            pattern_textures,
            dirty: Dirty::default(),
            structure: String::new(),
        }
    }

    /// Every parameter, in a fixed order: the background and ambient colours,
    /// the camera's, each material's (in written order), each light's, each
    /// object's transform.
    pub fn list(&self) -> Vec<Param> {
        let mut out = Vec::new();
        let mut put = |name: String, (kind, value): (ParamKind, ParamValue)| out.push(Param { name, kind, value });
        let mut r = self.render.clone();
        put("render.background".into(), Field::Color(&mut r.background).read());
        put("render.ambient".into(), Field::Color(&mut r.ambient).read());
        for (key, f) in fields::camera(&mut self.camera.clone()) {
            put(format!("camera.{key}"), f.read());
        }
        for m in &self.materials {
            for (key, f) in fields::material(&mut m.clone()) {
                put(format!("materials.{}.{key}", m.name), f.read());
            }
        }
        for (i, l) in self.lights.iter().enumerate() {
            for (key, f) in fields::light(&mut l.clone()) {
                put(format!("lights.{i}.{key}"), f.read());
            }
        }
        for i in 0..self.objects.len() {
            put(format!("objects.{}.transform", self.object_name(i)), (ParamKind::Matrix, self.matrix(i)));
        }
        out
    }

    /// The parameter `name` and its value.
    pub fn get(&self, name: &str) -> Result<Param, ParamError> {
        let target = self.resolve(name)?;
        let (kind, value) = match target {
            Target::Render(key) => {
                let mut r = self.render.clone();
                let v = if key == "background" { &mut r.background } else { &mut r.ambient };
                Field::Color(v).read()
            }
            Target::Camera(key) => read(fields::camera(&mut self.camera.clone()), key),
            Target::Material(i, key) => read(fields::material(&mut self.materials[i].clone()), key),
            Target::Light(i, key) => read(fields::light(&mut self.lights[i].clone()), key),
            Target::Object(i) => (ParamKind::Matrix, self.matrix(i)),
        };
        Ok(Param { name: name.to_owned(), kind, value })
    }

    /// Sets parameter `name` to `value`, checked as the build checks the
    /// value in a scene file; [`Params::apply`] puts it into the scene. A
    /// refused value changes nothing. Values that are checked against each
    /// other (a spot's inner and outer angle) are checked against the other's
    /// current value: set them in an order where each step is valid.
    pub fn set(&mut self, name: &str, value: ParamValue) -> Result<(), ParamError> {
        let target = self.resolve(name)?;
        let wrong = |expected: &str| ParamError {
            name: name.to_owned(),
            reason: format!("expected {expected}, found {}", value.found()),
            kind: ParamErrorKind::WrongType,
        };
        let invalid = |p: Problem| invalid(name, p);
        match target {
            Target::Render(key) => {
                let mut r = self.render.clone();
                Field::Color(if key == "background" { &mut r.background } else { &mut r.ambient })
                    .write(value)
                    .map_err(wrong)?;
                b::colour(&r.background, "background", "[render]").map_err(invalid)?;
                b::colour(&r.ambient, "ambient", "[render]").map_err(invalid)?;
                self.render = r;
                self.dirty.render = true;
            }
            Target::Camera(key) => {
                let mut c = self.camera.clone();
                write(fields::camera(&mut c), key, value).map_err(wrong)?;
                self.build_camera(&c).map_err(invalid)?;
                self.camera = c;
                self.dirty.camera = true;
            }
            Target::Material(i, key) => {
                let mut m = self.materials[i].clone();
                write(fields::material(&mut m), key, value).map_err(wrong)?;
                let old = std::mem::replace(&mut self.materials[i], m);
                if let Err(p) = self.build_materials() {
                    self.materials[i] = old;
                    return Err(invalid(p));
                }
                self.dirty.materials = true;
            }
            Target::Light(i, key) => {
                let mut l = self.lights[i].clone();
                write(fields::light(&mut l), key, value).map_err(wrong)?;
                // The map's image is not read again: a constant stands in for the check.
                let mut stand_in = |_: &Val<String>, _, scale, _| Ok(Environment::constant(scale));
                crate::build::lights::light(&l, &self.textures, &self.pattern_textures, &mut stand_in)
                    .map_err(invalid)?;
                self.lights[i] = l;
                self.dirty.lights.insert(i);
            }
            Target::Object(i) => {
                let ParamValue::Matrix(rows) = value else { return Err(wrong(ParamKind::Matrix.expected())) };
                // Written row-major, as a scene file's `matrix`.
                let mut flat = [0.0; 16];
                for (k, x) in rows.iter().flatten().enumerate() {
                    flat[k] = *x;
                }
                let ops = vec![Val::new(TransformOp::Matrix(Val::new(flat, At::Nowhere)), At::Nowhere)];
                let (o, _) = &self.objects[i];
                let ctx = format!("object `{}`", o.name);
                let own = objects::transform(&ops, &ctx).map_err(invalid)?;
                objects::placements(o, &own, &ctx).map_err(invalid)?;
                self.objects[i] = (ObjectDesc { transform: ops, ..o.clone() }, own);
                self.dirty.objects.insert(i);
            }
        }
        if !self.dirty.names.iter().any(|n| n == name) {
            self.dirty.names.push(name.to_owned());
        }
        Ok(())
    }

    /// Whether some parameter was set since the last [`Params::apply`].
    pub fn is_pending(&self) -> bool {
        let d = &self.dirty;
        d.render || d.camera || d.materials || !d.lights.is_empty() || !d.objects.is_empty()
    }

    /// Puts the values set into `scene` (the scene loaded with these
    /// parameters): the parts they belong to are built again and
    /// [`Scene::edit`] makes every table that depends on them, keeping the
    /// meshes' BVHs (an object's transform rebuilds only the BVH over the
    /// objects). On an error the scene is left as it was and the values
    /// stay set.
    pub fn apply(&mut self, scene: &mut Scene) -> Result<(), ParamError> {
        if !self.is_pending() {
            return Ok(());
        }
        let edit = self.edit(scene)?;
        scene.edit(edit).map_err(|e| ParamError {
            name: self.dirty.names.join("`, `"),
            reason: format!("the edited scene was refused: {e}"),
            kind: ParamErrorKind::Scene,
        })?;
        self.dirty = Dirty::default();
        Ok(())
    }

    /// The edit that puts the values set into `scene`.
    fn edit(&self, scene: &Scene) -> Result<SceneEdit, ParamError> {
        let mut e = SceneEdit::new();
        let d = &self.dirty;
        if d.render {
            e.background(self.render.background.v).ambient(self.render.ambient.v);
        }
        if d.camera {
            e.camera(self.build_camera(&self.camera).map_err(|p| invalid("camera", p))?);
        }
        if d.materials {
            let mut slots = Slots { next: self.made.constants.start, values: Vec::new() };
            let (built, _) = materials::described(&self.textures, &self.materials, &mut slots)
                .map_err(|p| invalid("materials", p))?;
            if slots.next != self.made.constants.end {
                return Err(mismatch("materials"));
            }
            for (i, m) in built.into_iter().enumerate() {
                if scene.materials().get(i) != Some(&m) {
                    e.material(MaterialId(i as u32), m);
                }
            }
            for (id, c) in slots.values {
                let t = Texture::Constant(c);
                if scene.textures().get(id.0 as usize) != Some(&t) {
                    e.texture(id, t);
                }
            }
        }
        for &i in &d.lights {
            let name = format!("lights.{i}");
            let mut rescaled = |_: &Val<String>, _, scale, _| match scene.lights().get(i) {
                Some(Light::Environment(env)) => Ok(env.rescaled(scale)),
                _ => {
                    Err(Problem::new(crate::ErrorKind::Conflict("not the scene's environment map".into()), At::Nowhere))
                }
            };
            let map: &mut MapOf<'_> = &mut rescaled;
            let l = crate::build::lights::light(&self.lights[i], &self.textures, &self.pattern_textures, map)
                .map_err(|p| invalid(&name, p))?;
            e.light(i, l);
        }
        for &i in &d.objects {
            let (o, own) = &self.objects[i];
            let name = format!("objects.{}.transform", self.object_name(i));
            let placements =
                objects::placements(o, own, &format!("object `{}`", o.name)).map_err(|p| invalid(&name, p))?;
            for (index, origin) in self.made.origins.iter().enumerate().filter(|(_, g)| g.object == i) {
                let p = *placements.get(origin.placement).ok_or_else(|| mismatch(&name))?;
                let t = match origin.part {
                    Some(part) => part.then(p),
                    None => p,
                };
                e.transform(index as u32, t, objects::flipped(o, own, origin.winding));
            }
            for (j, l) in self.made.light_origins.iter().enumerate().filter(|(_, l)| l.object == i) {
                let p = placements.get(l.placement).ok_or_else(|| mismatch(&name))?;
                let light = mesh_files::file_light(&l.light, p).ok_or_else(|| ParamError {
                    name: name.clone(),
                    reason: "the transform leaves a light of the object's file without a direction".into(),
                    kind: ParamErrorKind::Invalid,
                })?;
                e.light(self.lights.len() + j, light);
            }
        }
        Ok(e)
    }

    fn build_camera(&self, c: &CameraDesc) -> Result<prism::Camera, Problem> {
        b::camera(c, &self.made.settings, &SourceMap::default()).map(|(camera, _)| camera)
    }

    /// Checks the materials as the build does (their constants' ids are not needed).
    fn build_materials(&self) -> Result<(), Problem> {
        let mut slots = Slots { next: 0, values: Vec::new() };
        materials::described(&self.textures, &self.materials, &mut slots).map(|_| ())
    }

    fn object_name(&self, i: usize) -> &str {
        &self.object_names[i]
    }

    /// Object `i`'s own transform, row by row.
    fn matrix(&self, i: usize) -> ParamValue {
        let m = self.objects[i].1.m.transpose().to_cols_array_2d();
        ParamValue::Matrix(m)
    }

    /// Where parameter `name` is.
    fn resolve(&self, name: &str) -> Result<Target, ParamError> {
        self.target(name).ok_or_else(|| {
            let names = self.list();
            let hint = crate::hint::did_you_mean(name, names.iter().map(|p| p.name.as_str()));
            let reason = match hint {
                Some(h) => format!("the scene has no such parameter; {h}"),
                None => "the scene has no such parameter (`Params::list` names them all)".to_owned(),
            };
            ParamError { name: name.to_owned(), reason, kind: ParamErrorKind::Unknown }
        })
    }

    fn target(&self, name: &str) -> Option<Target> {
        let key = |fields: Vec<(&'static str, Field<'_>)>, want: &str| {
            fields.into_iter().map(|(k, _)| k).find(|k| *k == want)
        };
        if let Some(k) = name.strip_prefix("render.") {
            return ["background", "ambient"].into_iter().find(|x| *x == k).map(Target::Render);
        }
        if let Some(k) = name.strip_prefix("camera.") {
            return key(fields::camera(&mut self.camera.clone()), k).map(Target::Camera);
        }
        if let Some(rest) = name.strip_prefix("materials.") {
            let (m, k) = rest.rsplit_once('.')?;
            let i = self.materials.iter().position(|d| d.name == m)?;
            return key(fields::material(&mut self.materials[i].clone()), k).map(|k| Target::Material(i, k));
        }
        if let Some(rest) = name.strip_prefix("lights.") {
            let (l, k) = rest.split_once('.')?;
            let i: usize = l.parse().ok().filter(|&i| i < self.lights.len())?;
            return key(fields::light(&mut self.lights[i].clone()), k).map(|k| Target::Light(i, k));
        }
        let o = name.strip_prefix("objects.")?.strip_suffix(".transform")?;
        (0..self.objects.len()).find(|&i| self.object_name(i) == o).map(Target::Object)
    }
}

/// Object `i`'s name in parameter names: its own where no other object
/// has it, else its index.
fn object_name(objects: &[ObjectDesc], i: usize) -> String {
    let name = &objects[i].name;
    if objects.iter().filter(|o| o.name == *name).count() == 1 { name.clone() } else { i.to_string() }
}

/// Field `key` of `fields`, read.
fn read(fields: Vec<(&'static str, Field<'_>)>, key: &str) -> (ParamKind, ParamValue) {
    let f = fields.into_iter().find(|(k, _)| *k == key).map(|(_, f)| f);
    f.map_or((ParamKind::Float, ParamValue::Float(0.0)), |f| f.read())
}

/// Writes `value` to field `key` of `fields`, or says what it takes.
fn write(fields: Vec<(&'static str, Field<'_>)>, key: &str, value: ParamValue) -> Result<(), &'static str> {
    match fields.into_iter().find(|(k, _)| *k == key) {
        Some((_, f)) => f.write(value),
        None => Err("a parameter the scene has"),
    }
}

/// The build's refusal, as a parameter's.
fn invalid(name: &str, p: Problem) -> ParamError {
    let mut reason = p.kind.to_string();
    if let Some(h) = &p.hint {
        reason = format!("{reason} ({h})");
    }
    ParamError { name: name.to_owned(), reason, kind: ParamErrorKind::Invalid }
}

/// The parameters and the scene do not match (applied to another scene).
fn mismatch(name: &str) -> ParamError {
    ParamError {
        name: name.to_owned(),
        reason: "the scene is not the one these parameters were loaded with".into(),
        kind: ParamErrorKind::Scene,
    }
}
