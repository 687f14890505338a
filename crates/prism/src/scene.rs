//! The render scene: plain vectors of objects, meshes, materials, textures and
//! lights, plus the BVH over the objects. Built once, then shared read-only by
//! every render thread.

use crate::accel::Bvh;
use crate::accel::FaceSet;
use crate::camera::Camera;
use crate::light::{AreaLight, Emitter, Environment, Light, LightSet};
use crate::material::{Material, MaterialId, Phong};
use crate::math::{Bounds3, Color, OFFSET_SCALE, Ray, Transform, Vec2, Vec3, max_abs};
use crate::sampler::{Filter, FilterSampler, Pattern};
use crate::shape::{LocalHit, RawHit, Shape, TriangleMesh};
use crate::texture::Texture;

/// Which image an integrator computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// First hit only: local colour with shadows.
    Raycast,
    /// Recursive: `k1·local + k2·reflect + k3·refract`.
    #[default]
    Whitted,
    /// Physically based unidirectional path tracing with next-event
    /// estimation and multiple importance sampling.
    Path,
    /// A debugging view of the first hit.
    Debug(DebugView),
}

/// What the debug integrator shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DebugView {
    /// World-space shading normal mapped to `(n + 1) / 2`.
    Normal,
    /// Distance along the camera ray, in scene units (0 where nothing is hit).
    Depth,
    /// A distinct colour per object.
    ObjectId,
    /// The material's base colour, unlit.
    Albedo,
}

/// Render settings: one plain struct with defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Maximum number of ray segments in a path; the camera ray is segment 1.
    pub max_depth: u32,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Radiance of rays that leave the scene.
    pub background: Color,
    /// Ambient light, multiplied by each material's `ka·C`.
    pub ambient: Color,
    /// Secondary rays whose accumulated weight (largest channel) falls below
    /// this are not traced.
    pub threshold: f32,
    /// Seed of every random number.
    pub seed: u64,
    /// Sample positions in a pixel.
    pub pattern: Pattern,
    /// Pixel filter.
    pub filter: Filter,
    /// Path tracer: Russian roulette starts at this segment number (Mitsuba's
    /// `rr_depth`, default 5).
    pub rr_depth: u32,
    /// Path tracer: each path's contribution is clamped to this largest
    /// channel value (0 = off, the default; clamping biases the image).
    pub clamp: f32,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            spp: 4,
            max_depth: 8,
            integrator: IntegratorKind::Whitted,
            background: Vec3::ZERO,
            ambient: Vec3::ONE,
            threshold: 0.0,
            seed: 0,
            pattern: Pattern::Stratified,
            filter: Filter::Box,
            rr_depth: 5,
            clamp: 0.0,
        }
    }
}

/// A shape placed in the world with a material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// A name for messages and `prism explain`.
    pub name: String,
    /// Geometry in object space.
    pub shape: Shape,
    /// Object to world.
    pub transform: Transform,
    /// Its material.
    pub material: MaterialId,
}

/// A world-space hit, ready for shading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter.
    pub t: f32,
    /// Hit point, world space.
    pub p: Vec3,
    /// Unit geometric normal, world space, on the shape's outward/front side.
    pub n: Vec3,
    /// Unit shading normal, world space, on the same side as `n`.
    pub ns: Vec3,
    /// Texture coordinates.
    pub uv: Vec2,
    /// Hit point in object space (for solid textures).
    pub p_obj: Vec3,
    /// Index of the object in [`Scene::objects`].
    pub object: u32,
    /// Triangle index within a mesh, else 0.
    pub prim: u32,
    /// Absolute error bound of `p`: how far spawned rays are offset.
    pub err: f32,
}

/// Why a scene is not renderable.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// An object names a material that does not exist.
    #[error("object '{object}' uses material #{material}, but there are only {count}")]
    MissingMaterial {
        /// Object name.
        object: String,
        /// The id.
        material: u32,
        /// Materials in the scene.
        count: usize,
    },
    /// A material names a texture that does not exist.
    #[error("material #{material} uses texture #{texture}, but there are only {count}")]
    MissingTexture {
        /// Material index.
        material: usize,
        /// The id.
        texture: u32,
        /// Textures in the scene.
        count: usize,
    },
    /// An object names a mesh that does not exist.
    #[error("object '{object}' uses mesh #{mesh}, but there are only {count}")]
    MissingMesh {
        /// Object name.
        object: String,
        /// The id.
        mesh: u32,
        /// Meshes in the scene.
        count: usize,
    },
    /// A setting is out of its range.
    #[error("{0}")]
    BadSetting(String),
    /// An emissive object's shape cannot be an area light.
    #[error("object '{object}' cannot emit light: {source}")]
    BadEmitter {
        /// Object name.
        object: String,
        /// Why.
        source: crate::light::AreaLightError,
    },
}

/// Everything a render needs, validated.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Render settings.
    pub settings: Settings,
    /// The camera.
    pub camera: Camera,
    /// Placed shapes.
    pub objects: Vec<Object>,
    /// Triangle meshes referenced by objects.
    pub meshes: Vec<TriangleMesh>,
    /// Materials referenced by objects.
    pub materials: Vec<Material>,
    /// Textures referenced by materials.
    pub textures: Vec<Texture>,
    /// Lights.
    pub lights: Vec<Light>,
    /// Draws sample positions from the pixel filter.
    pub filter: FilterSampler,
    /// [`crate::sampler::grid_dims`] of the sample count.
    pub grid: (u32, u32),
    /// Every emitter (lights and emissive objects) for the path tracer.
    emitters: LightSet,
    /// What the recursive tracer renders for each material.
    whitted: Vec<Phong>,
    /// BVH over the objects in `in_bvh`.
    bvh: Bvh,
    in_bvh: Vec<u32>,
    /// Objects tested one by one: unbounded ones (planes), and all of them in
    /// scenes too small for a BVH to pay, except the quads and boxes among
    /// them, which `planar` tests eight faces at a time.
    linear: Vec<u32>,
    planar: FaceSet,
    bounds: Bounds3,
    aux: Vec<ObjectAux>,
    /// Per-face world normals of quads and boxes ([`ObjectAux::faces`]).
    face_normals: Vec<Vec3>,
}

/// Per-object facts derived once at build time for the hot loops.
#[derive(Clone, Copy, Debug)]
struct ObjectAux {
    /// [`Transform::max_stretch`], for error bounds.
    stretch: f32,
    /// The transform is the identity: skip taking rays to object space.
    identity: bool,
    /// The material blocks shadow rays.
    casts_shadow: bool,
    /// The material's texture is looked up by uv.
    needs_uv: bool,
    /// Quads and boxes: the first of their faces' world normals in
    /// [`Scene::face_normals`] (one per face, indexed by the hit's `prim`),
    /// or [`NO_FACES`].
    faces: u32,
}

/// [`ObjectAux::faces`] of a shape whose normal varies over it.
const NO_FACES: u32 = u32::MAX;

/// The world normals of a flat-faced shape's faces, as [`Scene::to_world`]
/// computes them from the normals the shape's own `surface` gives (so the
/// bits are the same): one for a quad, six for a box in the order of its face tags.
fn flat_face_normals(shape: &Shape, transform: &Transform) -> Option<Vec<Vec3>> {
    let local: Vec<Vec3> = match shape {
        Shape::Quad(q) => vec![q.unit_normal()],
        Shape::Cuboid(_) => (0..6).map(crate::shape::Cuboid::face_normal).collect(),
        _ => return None,
    };
    let world = |n: Vec3| if transform.is_identity() { n.normalize() } else { transform.normal(n).normalize() };
    Some(local.into_iter().map(world).collect())
}

/// Up to this many objects, testing each is cheaper than traversing a BVH
/// (measured: the 9-object Phong Cornell room renders 2.4× faster this way).
const LINEAR_OBJECTS: usize = 16;

/// Below this many quad and box faces, testing them one object at a time
/// beats a SIMD pass over a group of eight (scene W, one quad: 6 % more CPU
/// time in the group).
const PLANAR_MIN: usize = 4;

/// Largest image side Prism accepts.
pub const MAX_IMAGE_SIDE: u32 = 1 << 15;
/// Largest sample count per pixel Prism accepts.
pub const MAX_SPP: u32 = 1 << 20;
/// Largest path depth Prism accepts.
pub const MAX_DEPTH: u32 = 1024;

impl Scene {
    /// Checks references and settings and builds the acceleration structure.
    pub fn new(
        settings: Settings,
        camera: Camera,
        objects: Vec<Object>,
        meshes: Vec<TriangleMesh>,
        materials: Vec<Material>,
        textures: Vec<Texture>,
        lights: Vec<Light>,
    ) -> Result<Self, SceneError> {
        check_settings(&settings)?;
        for (i, m) in materials.iter().enumerate() {
            if let Some(t) = m.textures().into_iter().find(|t| t.0 as usize >= textures.len()) {
                return Err(SceneError::MissingTexture { material: i, texture: t.0, count: textures.len() });
            }
        }
        for o in &objects {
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
        }
        let objects: Vec<Object> = objects.into_iter().map(|o| bake(o, &materials, &textures)).collect();
        let world: Vec<Bounds3> = objects.iter().map(|o| o.transform.bounds(&o.shape.bounds(&meshes))).collect();
        let (mut in_bvh, mut linear) = (Vec::new(), Vec::new());
        for (i, b) in world.iter().enumerate() {
            if b.is_finite() { in_bvh.push(i as u32) } else { linear.push(i as u32) }
        }
        let bounds = in_bvh.iter().fold(Bounds3::EMPTY, |b, &i| b.union(world[i as usize]));
        if in_bvh.len() <= LINEAR_OBJECTS {
            linear.append(&mut in_bvh);
        }
        let faces: Vec<(u32, Vec<_>)> = linear
            .iter()
            .filter_map(|&i| {
                Some((i, crate::accel::planar_faces(&objects[i as usize].shape, &objects[i as usize].transform)?))
            })
            .collect();
        let mut planar = FaceSet::default();
        if faces.iter().map(|(_, f)| f.len()).sum::<usize>() >= PLANAR_MIN {
            for (i, f) in &faces {
                planar.push(*i, f, materials[objects[*i as usize].material.0 as usize].casts_shadow());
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
                faces: match flat_face_normals(&o.shape, &o.transform) {
                    Some(ns) => {
                        let first = face_normals.len() as u32;
                        face_normals.extend(ns);
                        first
                    }
                    None => NO_FACES,
                },
            })
            .collect();
        let emitters = build_emitters(&settings, &objects, &meshes, &materials, &lights, bounds)?;
        let constant = |t: crate::texture::TextureId| textures[t.0 as usize].eval(Vec2::ZERO, Vec3::ZERO);
        let whitted = materials.iter().map(|m| m.whitted(constant)).collect();
        let filter = FilterSampler::new(settings.filter);
        let grid = crate::sampler::grid_dims(settings.spp);
        Ok(Self {
            settings,
            camera,
            objects,
            meshes,
            materials,
            textures,
            lights,
            filter,
            grid,
            emitters,
            whitted,
            bvh,
            in_bvh,
            linear,
            planar,
            bounds,
            aux,
            face_normals,
        })
    }

    /// Every emitter, for the path tracer.
    #[inline]
    pub fn emitters(&self) -> &LightSet {
        &self.emitters
    }

    /// What the recursive tracer renders for material `id`.
    #[inline]
    pub fn whitted_material(&self, id: MaterialId) -> &Phong {
        &self.whitted[id.0 as usize]
    }

    /// Radiance seen along a ray that leaves the scene in unit direction `dir`:
    /// the environment light where there is one, else the background colour.
    #[inline]
    pub fn escaped(&self, dir: Vec3) -> Color {
        match self.emitters.environment() {
            Some(e) => e.eval(dir.normalize()),
            None => self.settings.background,
        }
    }

    /// The closest hit of a world-space ray in `(0, t_max)`.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mut best: Option<(u32, RawHit)> = self.planar.closest(ray, t_max);
        let mut t_max = best.map_or(t_max, |(_, h)| h.t);
        for &o in &self.linear {
            if let Some(h) = self.hit_object(o, ray, t_max) {
                t_max = h.t;
                best = Some((o, h));
            }
        }
        if !self.in_bvh.is_empty() {
            self.bvh.traverse(ray, t_max, |i, tm| {
                let o = self.in_bvh[i as usize];
                let h = self.hit_object(o, ray, tm)?;
                best = Some((o, h));
                Some(h.t)
            });
        }
        let (obj, raw) = best?;
        let aux = &self.aux[obj as usize];
        let shape = &self.objects[obj as usize].shape;
        if aux.faces == NO_FACES {
            let local = shape.surface(&self.meshes, &self.local_ray(obj, ray), &raw, aux.needs_uv);
            return Some(self.to_world(obj, &local));
        }
        // A flat face: its world normal is known, and an untransformed quad
        // needs only its point (no local ray, no normal to normalise).
        let n = self.face_normals[(aux.faces + raw.prim) as usize];
        let local = match (shape, aux.identity) {
            (Shape::Quad(q), true) => LocalHit { t: raw.t, p: q.point(raw.b), n, ns: n, uv: raw.b, prim: 0 },
            _ => shape.surface(&self.meshes, &self.local_ray(obj, ray), &raw, aux.needs_uv),
        };
        Some(self.place(obj, &local, n, n))
    }

    /// True when a shadow-casting surface lies on the ray in `(0, t_max)`.
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.planar.occluded(ray, t_max)
            || self.linear.iter().any(|&o| self.blocks(o, ray, t_max))
            || (!self.in_bvh.is_empty()
                && self.bvh.any(ray, t_max, |i| self.blocks(self.in_bvh[i as usize], ray, t_max)))
    }

    /// The top-level BVH over objects' world bounds (empty when the scene is
    /// small enough to test every object).
    pub fn object_bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// World bounds of everything with finite extent.
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    #[inline(always)]
    fn hit_object(&self, obj: u32, ray: &Ray, t_max: f32) -> Option<RawHit> {
        self.objects[obj as usize].shape.hit(&self.meshes, &self.local_ray(obj, ray), t_max)
    }

    #[inline(always)]
    fn blocks(&self, obj: u32, ray: &Ray, t_max: f32) -> bool {
        self.aux[obj as usize].casts_shadow
            && self.objects[obj as usize].shape.occluded(&self.meshes, &self.local_ray(obj, ray), t_max)
    }

    #[inline]
    fn local_ray(&self, obj: u32, ray: &Ray) -> Ray {
        if self.aux[obj as usize].identity { *ray } else { self.objects[obj as usize].transform.ray_to_object(ray) }
    }

    fn to_world(&self, obj: u32, h: &LocalHit) -> Hit {
        let (n, mut ns) = if self.aux[obj as usize].identity {
            (h.n.normalize(), h.ns.normalize())
        } else {
            let tr = &self.objects[obj as usize].transform;
            (tr.normal(h.n).normalize(), tr.normal(h.ns).normalize())
        };
        if ns.dot(n) < 0.0 {
            ns = -ns;
        }
        self.place(obj, h, n, ns)
    }

    /// The world-space hit of `h` with world normals `n` and `ns` (unit, on one side).
    #[inline(always)]
    fn place(&self, obj: u32, h: &LocalHit, n: Vec3, ns: Vec3) -> Hit {
        let aux = &self.aux[obj as usize];
        let p = if aux.identity { h.p } else { self.objects[obj as usize].transform.point(h.p) };
        let err = OFFSET_SCALE * max_abs(p).max(max_abs(h.p) * aux.stretch).max(f32::MIN_POSITIVE);
        Hit { t: h.t, p, n, ns, uv: h.uv, p_obj: h.p, object: obj, prim: h.prim, err }
    }
}

/// A quad or triangle under a transform that keeps its orientation is the
/// same shape in world space (an affine map keeps parallelograms, triangles
/// and their (u, v) parameters; the cross product of the mapped edges points
/// like the mapped normal when the determinant is positive): store it there,
/// so its rays need no transform. Objects whose material reads the
/// object-space point (solid textures) keep their transform.
fn bake(mut o: Object, materials: &[Material], textures: &[Texture]) -> Object {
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

/// Area lights for emissive objects, the scene's lights, and under the path
/// tracer the background as a constant environment when no environment light
/// is given.
fn build_emitters(
    settings: &Settings,
    objects: &[Object],
    meshes: &[TriangleMesh],
    materials: &[Material],
    lights: &[Light],
    bounds: Bounds3,
) -> Result<LightSet, SceneError> {
    let mut out = Vec::new();
    for (i, o) in objects.iter().enumerate() {
        if let Some(e) = materials[o.material.0 as usize].emission()
            && e.radiance.max_element() > 0.0
        {
            let a = AreaLight::new(i as u32, &o.shape, &o.transform, meshes, e.radiance, e.two_sided)
                .map_err(|source| SceneError::BadEmitter { object: o.name.clone(), source })?;
            out.push(Emitter::Area(a));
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
    if !has_env && settings.integrator == IntegratorKind::Path && settings.background.max_element() > 0.0 {
        out.push(Emitter::Environment(Environment::constant(settings.background)));
    }
    let radius = if bounds.is_empty() { 1.0 } else { 0.5 * bounds.extent().length() };
    Ok(LightSet::new(out, objects.len(), radius))
}

fn check_settings(s: &Settings) -> Result<(), SceneError> {
    let bad = |m: String| Err(SceneError::BadSetting(m));
    if s.width == 0 || s.height == 0 || s.width > MAX_IMAGE_SIDE || s.height > MAX_IMAGE_SIDE {
        return bad(format!("image size {}x{} must be between 1 and {MAX_IMAGE_SIDE} on each side", s.width, s.height));
    }
    if s.spp == 0 || s.spp > MAX_SPP {
        return bad(format!("samples per pixel {} must be between 1 and {MAX_SPP}", s.spp));
    }
    if s.max_depth == 0 || s.max_depth > MAX_DEPTH {
        return bad(format!("max depth {} must be between 1 and {MAX_DEPTH}", s.max_depth));
    }
    if !(s.threshold >= 0.0 && s.threshold.is_finite()) {
        return bad(format!("threshold {} must be a finite number >= 0", s.threshold));
    }
    if !(s.clamp >= 0.0) {
        return bad(format!("clamp {} must be a number >= 0 (0 turns clamping off)", s.clamp));
    }
    if s.rr_depth == 0 {
        return bad("rr_depth must be at least 1".into());
    }
    if let Filter::Gaussian { stddev } = s.filter
        && !(stddev > 0.0 && stddev <= 16.0)
    {
        return bad(format!("the Gaussian filter's stddev {stddev} must be in (0, 16] pixels"));
    }
    if !s.background.is_finite() || !s.ambient.is_finite() {
        return bad("background and ambient must be finite colours".into());
    }
    Ok(())
}
