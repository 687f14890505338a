//! Building a [`Scene`]: the parts are added one by one and refer to each
//! other by id; [`SceneBuilder::build`] checks every reference and prepares
//! what rendering needs (world-space shapes where a transform allows, the
//! BVH over the objects or the face set of a small scene, per-object facts
//! for the hot loops, the emitters, each material's Whitted stand-in and each
//! rough plastic's coat tables).

use super::{NO_FACES, Object, ObjectAux, Scene, SceneError};
use crate::accel::{Bvh, FaceSet};
use crate::bsdf::{Distribution, RoughCoat};
use crate::camera::Camera;
use crate::light::{AreaLight, Emitter, Environment, Light, LightSelection, LightSet};
use crate::material::{Material, MaterialId, PlasticMaterial};
use crate::math::{Bounds3, Color, Transform, Vec2, Vec3};
use crate::shape::{MeshId, Shape, TriangleMesh};
use crate::texture::{Texture, TextureId};

/// Collects the parts of a scene; [`SceneBuilder::build`] checks and
/// prepares them.
#[derive(Clone, Debug)]
pub struct SceneBuilder {
    camera: Camera,
    objects: Vec<Object>,
    meshes: Vec<TriangleMesh>,
    materials: Vec<Material>,
    textures: Vec<Texture>,
    lights: Vec<Light>,
    background: Color,
    ambient: Color,
    light_selection: LightSelection,
}

impl SceneBuilder {
    /// An empty scene seen by `camera`, with a black background and a white
    /// ambient light.
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            objects: Vec::new(),
            meshes: Vec::new(),
            materials: Vec::new(),
            textures: Vec::new(),
            lights: Vec::new(),
            background: Color::ZERO,
            ambient: Color::ONE,
            light_selection: LightSelection::Power,
        }
    }

    /// The radiance of rays that leave the scene, where no environment light
    /// is given (the path tracer samples it as a constant environment).
    pub fn background(&mut self, c: Color) -> &mut Self {
        self.background = c;
        self
    }

    /// How the path tracer chooses the emitter it samples at each vertex
    /// (by power unless told otherwise).
    pub fn light_selection(&mut self, s: LightSelection) -> &mut Self {
        self.light_selection = s;
        self
    }

    /// The ambient light of the recursive tracer, times each material's `ka·C`.
    pub fn ambient(&mut self, c: Color) -> &mut Self {
        self.ambient = c;
        self
    }

    /// Adds a mesh that objects may place by its id.
    pub fn add_mesh(&mut self, mesh: TriangleMesh) -> MeshId {
        self.meshes.push(mesh);
        MeshId(self.meshes.len() as u32 - 1)
    }

    /// Adds a texture that materials may read by its id.
    pub fn add_texture(&mut self, texture: Texture) -> TextureId {
        self.textures.push(texture);
        TextureId(self.textures.len() as u32 - 1)
    }

    /// Adds a material that objects may use by its id.
    pub fn add_material(&mut self, material: Material) -> MaterialId {
        self.materials.push(material);
        MaterialId(self.materials.len() as u32 - 1)
    }

    /// Places an object; returns its index in [`Scene::objects`].
    pub fn add_object(&mut self, object: Object) -> u32 {
        self.objects.push(object);
        self.objects.len() as u32 - 1
    }

    /// Adds a light.
    pub fn add_light(&mut self, light: Light) -> &mut Self {
        self.lights.push(light);
        self
    }

    /// Objects placed so far.
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// Meshes added so far.
    pub fn meshes(&self) -> &[TriangleMesh] {
        &self.meshes
    }

    /// Checks every reference and builds the acceleration structures and
    /// light tables.
    pub fn build(self) -> Result<Scene, SceneError> {
        let SceneBuilder { camera, objects, meshes, materials, textures, lights, background, ambient, light_selection } =
            self;
        let parts = Parts { objects: &objects, meshes: &meshes, materials: &materials, textures: &textures };
        let made = derive(parts, &lights, background, ambient, light_selection, &[])?;
        Ok(Scene {
            camera,
            placed: objects,
            objects: made.objects,
            meshes,
            materials,
            textures,
            lights,
            background,
            ambient,
            light_selection,
            emitters: made.emitters,
            environment_light: made.environment_light,
            whitted: made.whitted,
            coats: made.coats,
            nested_coats: made.nested_coats,
            bvh: made.bvh,
            in_bvh: made.in_bvh,
            linear: made.linear,
            faces: made.faces,
            bounds: made.bounds,
            aux: made.aux,
            face_normals: made.face_normals,
            alphas: made.alphas,
            any_alpha: made.any_alpha,
            face_alphas: made.face_alphas,
        })
    }
}

/// What the derived tables are made from, borrowed: a build and an edit
/// ([`Scene::edit`]) make them from the same parts the same way.
#[derive(Clone, Copy)]
pub(super) struct Parts<'a> {
    /// The objects as placed (before [`bake`]).
    pub objects: &'a [Object],
    pub meshes: &'a [TriangleMesh],
    pub materials: &'a [Material],
    pub textures: &'a [Texture],
}

/// Everything [`derive`] makes: the scene's tables beside its parts.
pub(super) struct Derived {
    pub objects: Vec<Object>,
    pub emitters: LightSet,
    pub environment_light: bool,
    pub whitted: Vec<crate::material::Phong>,
    pub coats: Vec<Option<RoughCoat>>,
    pub nested_coats: Vec<(CoatKey, RoughCoat)>,
    pub bvh: Bvh,
    pub in_bvh: Vec<u32>,
    pub linear: Vec<u32>,
    pub faces: FaceSet,
    pub bounds: Bounds3,
    pub aux: Vec<ObjectAux>,
    pub face_normals: Vec<Vec3>,
    pub alphas: Vec<Option<crate::material::Alpha>>,
    pub any_alpha: bool,
    pub face_alphas: Vec<u32>,
}

/// Refuses a reference to a part that does not exist (a material, texture,
/// mesh or mesh attribute) and a background or ambient colour that is not finite.
fn check(p: Parts<'_>, background: Color, ambient: Color) -> Result<(), SceneError> {
    let Parts { objects, meshes, materials, textures } = p;
    for (what, value) in [("background", background), ("ambient", ambient)] {
        if !value.is_finite() {
            return Err(SceneError::BadColour { what, value });
        }
    }
    for (i, m) in materials.iter().enumerate() {
        if let Some(t) = m.textures().into_iter().find(|t| t.0 as usize >= textures.len()) {
            return Err(SceneError::MissingTexture { material: i, texture: t.0, count: textures.len() });
        }
    }
    for o in objects {
        if o.material.0 as usize >= materials.len() {
            return Err(SceneError::MissingMaterial {
                object: o.name.clone(),
                material: o.material.0,
                count: materials.len(),
            });
        }
        if let Shape::Mesh(id) = o.shape
            && id.0 as usize >= meshes.len()
        {
            return Err(SceneError::MissingMesh { object: o.name.clone(), mesh: id.0, count: meshes.len() });
        }
        for t in materials[o.material.0 as usize].textures() {
            let Some(name) = textures[t.0 as usize].attribute() else { continue };
            let found = match o.shape {
                Shape::Mesh(id) => meshes[id.0 as usize].attribute(name),
                _ => None,
            };
            match found {
                Some(a) if a.readable() => {}
                _ => {
                    return Err(SceneError::MissingAttribute {
                        object: o.name.clone(),
                        attribute: name.to_owned(),
                        channels: found.map(|a| a.channels),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Checks the parts and makes every table a render reads from them: the
/// world-space objects, the BVH over the objects or the face set, the
/// per-object facts, the emitters, the Whitted stand-ins and the coat
/// tables (those in `made` reused, by what makes them). The meshes and
/// their BVHs are read, never rebuilt.
pub(super) fn derive(
    p: Parts<'_>,
    lights: &[Light],
    background: Color,
    ambient: Color,
    light_selection: LightSelection,
    made: &[(CoatKey, RoughCoat)],
) -> Result<Derived, SceneError> {
    check(p, background, ambient)?;
    let Parts { objects, meshes, materials, textures } = p;
    let objects: Vec<Object> = objects.iter().map(|o| bake(o.clone(), materials, textures)).collect();
    let world: Vec<Bounds3> = objects.iter().map(|o| o.transform.bounds(&o.shape.bounds(meshes))).collect();
    let (mut in_bvh, mut linear) = (Vec::new(), Vec::new());
    for (i, b) in world.iter().enumerate() {
        if b.is_finite() { in_bvh.push(i as u32) } else { linear.push(i as u32) }
    }
    let bounds = in_bvh.iter().fold(Bounds3::EMPTY, |b, &i| b.union(world[i as usize]));
    // Few objects, or objects that are all flat faces few enough for the
    // face set (a Cornell box of 18 quads, as pbrt files write it, or of
    // quads and small meshes, as Mitsuba's do).
    let faces_of = |i: u32| object_faces(&objects[i as usize], meshes);
    let all_faces: Option<usize> = in_bvh.iter().map(|&i| faces_of(i).map(|f| f.len())).sum();
    if in_bvh.len() <= LINEAR_OBJECTS || all_faces.is_some_and(|n| n <= PLANAR_MAX) {
        linear.append(&mut in_bvh);
    }
    let mut faces: Vec<(u32, Faces)> = linear.iter().filter_map(|&i| Some((i, faces_of(i)?))).collect();
    // Meshes' triangles only while the whole set stays small: a few
    // objects may hold more triangles than a pass over them should test.
    if faces.iter().map(|(_, f)| f.len()).sum::<usize>() > PLANAR_MAX {
        faces.retain(|(_, f)| matches!(f, Faces::Planar(_)));
    }
    let alphas: Vec<Option<crate::material::Alpha>> =
        objects.iter().map(|o| materials[o.material.0 as usize].alpha().copied()).collect();
    let any_alpha = alphas.iter().any(Option::is_some);
    let mut planar = FaceSet::default();
    let mut face_alphas = Vec::new();
    if faces.iter().map(|(_, f)| f.len()).sum::<usize>() >= PLANAR_MIN {
        for (i, f) in &faces {
            // An object with coverage casts its shadow where it is there:
            // `Scene::occluded` tests it apart from the set's any-hit pass.
            let shadow = materials[objects[*i as usize].material.0 as usize].casts_shadow();
            let shadow = if alphas[*i as usize].is_some() {
                face_alphas.push(*i);
                false
            } else {
                shadow
            };
            match f {
                Faces::Planar(f) => planar.push(*i, f, shadow),
                Faces::Triangles(t) => planar.push_triangles(*i, t, shadow),
            }
        }
        linear.retain(|i| !faces.iter().any(|(j, _)| j == i));
    }
    let bvh = Bvh::build(&in_bvh.iter().map(|&i| world[i as usize]).collect::<Vec<_>>());
    // In leaf order, so traversal's positions index it directly.
    let in_bvh: Vec<u32> = bvh.prims.iter().map(|&p| in_bvh[p as usize]).collect();
    let mut face_normals = Vec::new();
    let aux = objects
        .iter()
        .map(|o| ObjectAux {
            stretch: o.transform.max_stretch(),
            identity: o.transform.is_identity(),
            casts_shadow: materials[o.material.0 as usize].casts_shadow(),
            needs_uv: materials[o.material.0 as usize].textures().iter().any(|t| textures[t.0 as usize].uses_uv()),
            needs_tangents: materials[o.material.0 as usize].needs_tangents(),
            footprint_sets: materials[o.material.0 as usize]
                .textures()
                .iter()
                .filter_map(|t| textures[t.0 as usize].uv_use())
                .filter(|&(_, mip)| mip)
                .fold(0, |bits, (set, _)| bits | 1 << set),
            flip: o.flip_normals,
            faces: match flat_face_normals(&o.shape, &o.transform, o.flip_normals) {
                Some(ns) => {
                    let first = face_normals.len() as u32;
                    face_normals.extend(ns);
                    first
                }
                None => NO_FACES,
            },
        })
        .collect();
    let emitters = build_emitters(&objects, meshes, materials, textures, lights, background, bounds, light_selection)?;
    let environment_light = lights.iter().any(|l| matches!(l, Light::Environment(_)));
    let constant = |t: crate::texture::TextureId| textures[t.0 as usize].eval(Vec2::ZERO, Vec3::ZERO);
    let whitted = materials.iter().map(|m| m.whitted(constant)).collect();
    let (coats, nested_coats) = rough_coats(materials, made);
    Ok(Derived {
        objects,
        emitters,
        environment_light,
        whitted,
        coats,
        nested_coats,
        bvh,
        in_bvh,
        linear,
        faces: planar,
        bounds,
        aux,
        face_normals,
        alphas,
        any_alpha,
        face_alphas,
    })
}

/// What an object gives the face set: the parallelograms of a quad or box,
/// or the triangles of a mesh of at most [`PLANAR_MAX`] of them.
enum Faces {
    Planar(Vec<(crate::shape::Quad, u32)>),
    Triangles(Vec<(u32, [Vec3; 3])>),
}

impl Faces {
    fn len(&self) -> usize {
        match self {
            Faces::Planar(f) => f.len(),
            Faces::Triangles(t) => t.len(),
        }
    }
}

fn object_faces(o: &Object, meshes: &[TriangleMesh]) -> Option<Faces> {
    if let Some(f) = crate::accel::planar_faces(&o.shape, &o.transform) {
        return Some(Faces::Planar(f));
    }
    crate::accel::mesh_triangles(&o.shape, &o.transform, meshes, PLANAR_MAX).map(Faces::Triangles)
}

/// What a rough plastic's coat tables are made of: they are the same for
/// the same (distribution, α, η).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct CoatKey(Distribution, u32, u32);

impl CoatKey {
    pub(crate) fn of(p: &PlasticMaterial) -> Self {
        CoatKey(p.distribution, p.alpha.to_bits(), (p.int_ior / p.ext_ior).to_bits())
    }
}

/// Each rough plastic's coat tables (`None` for every other material), and
/// those of the rough plastics inside blends, made once per distinct
/// [`CoatKey`]: they take 10–25 ms each, and imported scenes repeat materials.
/// Tables in `before` (an edited scene's) are taken as they are.
fn rough_coats(
    materials: &[Material],
    before: &[(CoatKey, RoughCoat)],
) -> (Vec<Option<RoughCoat>>, Vec<(CoatKey, RoughCoat)>) {
    let mut made: Vec<(CoatKey, RoughCoat)> = Vec::new();
    let mut coat = |p: &PlasticMaterial| -> Option<RoughCoat> {
        let key = CoatKey::of(p);
        if let Some((_, coat)) = made.iter().find(|(k, _)| *k == key) {
            return Some(coat.clone());
        }
        if p.is_rough()
            && let Some((_, coat)) = before.iter().find(|(k, _)| *k == key)
        {
            made.push((key, coat.clone()));
            return Some(coat.clone());
        }
        let coat = p.rough_coat()?;
        made.push((key, coat.clone()));
        Some(coat)
    };
    let own = materials
        .iter()
        .map(|m| match m.unmasked() {
            Material::Plastic(p) if p.is_rough() => coat(p),
            _ => None,
        })
        .collect();
    let mut nested = Vec::new();
    for m in materials {
        let Material::Blend(b) = m.unmasked() else { continue };
        b.materials.iter().for_each(|inner| {
            inner.visit(&mut |x| {
                if let Material::Plastic(p) = x
                    && p.is_rough()
                    && !nested.iter().any(|(k, _)| *k == CoatKey::of(p))
                    && let Some(c) = coat(p)
                {
                    nested.push((CoatKey::of(p), c));
                }
            })
        });
    }
    (own, nested)
}

/// The world normals of a flat-faced shape's faces, as [`Scene::to_world`]
/// computes them from the normals the shape's own `surface` gives (so the
/// bits are the same), negated for a flipped object: one for a quad, six
/// for a box in the order of its face tags.
fn flat_face_normals(shape: &Shape, transform: &Transform, flip: bool) -> Option<Vec<Vec3>> {
    let local: Vec<Vec3> = match shape {
        Shape::Quad(q) => vec![q.unit_normal()],
        Shape::Cuboid(_) => (0..6).map(crate::shape::Cuboid::face_normal).collect(),
        _ => return None,
    };
    let world = |n: Vec3| if transform.is_identity() { n.normalize() } else { transform.normal(n).normalize() };
    Some(local.into_iter().map(|n| if flip { -world(n) } else { world(n) }).collect())
}

/// Up to this many objects, testing each is cheaper than traversing a BVH
/// (measured: the 9-object Phong Cornell room renders 2.4× faster this way).
const LINEAR_OBJECTS: usize = 16;

/// Scenes of parallelograms and small meshes alone, up to this many faces,
/// are tested as a face set (eight groups of eight) whatever their object
/// count: Bitterli's Cornell box as pbrt writes it (18 quads) renders 2×
/// faster than through a BVH of objects, and Mitsuba's `cbox.xml` (4 quads
/// and 5 meshes of 30 triangles) 2.4× faster than one object at a time.
const PLANAR_MAX: usize = 64;

/// Below this many quad and box faces, testing them one object at a time
/// beats a SIMD pass over a group of eight (scene W, one quad: 6 % more CPU
/// time in the group).
const PLANAR_MIN: usize = 4;

/// A quad or triangle under a transform that keeps its orientation is the
/// same shape in world space (an affine map keeps parallelograms, triangles
/// and their (u, v) parameters; the cross product of the mapped edges points
/// like the mapped normal when the determinant is positive): store it there,
/// so its rays need no transform. Objects whose material reads the
/// object-space point (solid textures) keep their transform.
pub(super) fn bake(mut o: Object, materials: &[Material], textures: &[Texture]) -> Object {
    let t = o.transform;
    if t.is_identity() {
        return o;
    }
    let det = t.vector(Vec3::X).dot(t.vector(Vec3::Y).cross(t.vector(Vec3::Z)));
    let solid = materials
        .get(o.material.0 as usize)
        .is_some_and(|m| m.textures().iter().any(|id| textures.get(id.0 as usize).is_some_and(|x| x.uses_point())));
    if !(det > 0.0) || solid {
        return o;
    }
    let baked = match &o.shape {
        Shape::Quad(q) => Shape::Quad(q.transformed(&t)),
        Shape::Triangle(tri) => Shape::Triangle(crate::shape::Triangle { p: tri.p.map(|p| t.point(p)) }),
        _ => return o,
    };
    o.shape = baked;
    o.transform = Transform::IDENTITY;
    o
}

/// Area lights for emissive objects (textured where the material's emission
/// is), the scene's lights, and the background as a constant environment
/// when no environment light is given.
#[allow(clippy::too_many_arguments)]
fn build_emitters(
    objects: &[Object],
    meshes: &[TriangleMesh],
    materials: &[Material],
    textures: &[Texture],
    lights: &[Light],
    background: Color,
    bounds: Bounds3,
    selection: LightSelection,
) -> Result<LightSet, SceneError> {
    let mut out = Vec::new();
    for (i, o) in objects.iter().enumerate() {
        let material = &materials[o.material.0 as usize];
        if let Some(e) = material.emission()
            && e.radiance.max_element() > 0.0
        {
            let bad = |source| SceneError::BadEmitter { object: o.name.clone(), source };
            let mut a =
                AreaLight::new(i as u32, &o.shape, &o.transform, meshes, e.radiance, e.two_sided).map_err(bad)?;
            match material.emission_texture().map(|t| (t, &textures[t.0 as usize])) {
                None => {}
                Some((_, Texture::Constant(c))) => a.radiance *= *c,
                // Known only at a hit, not at a sampled light point.
                Some((_, Texture::Attribute { .. })) => return Err(bad(crate::light::AreaLightError::Untextured)),
                Some((t, texture)) => {
                    let uvs = match o.shape {
                        Shape::Mesh(m) => meshes[m.0 as usize].leaf_uvs(),
                        _ => None,
                    };
                    a = a.textured(t, texture.mean(), uvs).map_err(bad)?;
                }
            }
            if let Some(alpha) = material.alpha() {
                let varies = match &textures[alpha.coverage.0 as usize] {
                    Texture::Constant(_) => false,
                    // Known only at a hit, not at a sampled light point.
                    Texture::Attribute { .. } => return Err(bad(crate::light::AreaLightError::Uncovered)),
                    _ => true,
                };
                let uvs = match o.shape {
                    Shape::Mesh(m) if varies => meshes[m.0 as usize].leaf_uvs(),
                    _ => None,
                };
                a = a.covered(*alpha, varies, uvs).map_err(bad)?;
            }
            out.push(Emitter::Area(if o.flip_normals { a.flipped() } else { a }));
        }
    }
    let mut has_env = false;
    for l in lights {
        out.push(match l {
            Light::Environment(e) => {
                has_env = true;
                Emitter::Environment((**e).clone())
            }
            other => Emitter::Delta(other.clone()),
        });
    }
    // Every integrator sees the same radiance along an escaped ray: the
    // recursive tracer reads it back as the background colour, the path
    // tracer also samples it as a light.
    if !has_env && background.max_element() > 0.0 {
        out.push(Emitter::Environment(Environment::constant(background)));
    }
    let radius = if bounds.is_empty() { 1.0 } else { 0.5 * bounds.extent().length() };
    Ok(LightSet::new(out, objects.len(), radius, selection))
}
