//! The render scene: plain vectors of objects, meshes, materials, textures and
//! lights, plus the BVH over the objects. Built once ([`SceneBuilder`]), then
//! shared read-only by every render thread and every render of it; the
//! settings of a render ([`crate::Settings`]) live apart.

mod builder;
mod edit;

use builder::CoatKey;
pub use builder::SceneBuilder;
pub use edit::{EditError, SceneEdit};

use crate::accel::{Bvh, FaceSet};
use crate::bsdf::RoughCoat;
use crate::camera::Camera;
use crate::light::{Light, LightSet};
use crate::material::{Alpha, Material, MaterialId, Phong, PlasticMaterial, ray_hash};
use crate::math::{Bounds3, Color, OFFSET_SCALE, Ray, Transform, Vec2, Vec3, max_abs, offset_origin};
use crate::shape::{LocalHit, RawHit, Shape, TriangleMesh};
use crate::texture::Texture;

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
    /// The surface faces the other way: its geometric and shading normals
    /// are negated (Mitsuba's `flip_normals`, pbrt's `ReverseOrientation`),
    /// which turns the side a one-sided material or emitter shows and the
    /// inside of a dielectric. Its shape, uvs and tangents stay as they are.
    pub flip_normals: bool,
}

/// A world-space hit, ready for shading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter.
    pub t: f32,
    /// Hit point, world space.
    pub p: Vec3,
    /// Unit geometric normal, world space, on the shape's outward/front side
    /// (the other side where the object has [`Object::flip_normals`]).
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
    /// Barycentrics of the hit in a mesh's triangle `prim` (the weights of
    /// its second and third vertices), for its vertex attributes; zero for
    /// other shapes.
    pub b: Vec2,
    /// Absolute error bound of `p`: how far spawned rays are offset.
    pub err: f32,
    /// `dp/du`, world space: the derivative of the point by the first
    /// texture coordinate, which the shading frame's first tangent follows.
    /// Computed only for objects whose material needs it
    /// ([`Material::needs_tangents`]), zero for the rest; where the shape
    /// has no uv derivatives (a mesh without uvs), Mitsuba's basis around
    /// `n`.
    pub dp_du: Vec3,
    /// `dp/dv`, world space, as `dp_du` (the basis's second vector where
    /// `dp_du` is the first).
    pub dp_dv: Vec3,
    /// The width, in world units along the surface, of the ray's footprint
    /// here (its cone's width over the cosine of incidence): set by the
    /// integrator, 0 where unknown (textures read their finest level).
    pub footprint: f32,
    /// Per uv set, uv units per world unit along the surface (one over the
    /// square root of `|dp/du × dp/dv|` of that set), computed only for
    /// objects whose material mipmaps a texture on that set; 0 elsewhere.
    pub uv_density: [f32; 2],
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
    /// An object's material reads a mesh attribute its shape does not have
    /// (or has with a channel count other than 1, 3 or 4).
    #[error(
        "object '{object}' reads mesh attribute `{attribute}`, which {}",
        match channels {
            Some(c) => format!("has {c} channels (a texture reads 1, 3 or 4)"),
            None => "its shape does not have".to_owned(),
        }
    )]
    MissingAttribute {
        /// Object name.
        object: String,
        /// The attribute.
        attribute: String,
        /// Its channels, where the mesh has it.
        channels: Option<usize>,
    },
    /// The background or ambient colour is not finite.
    #[error("the {what} colour {value} must be finite")]
    BadColour {
        /// "background" or "ambient".
        what: &'static str,
        /// The colour.
        value: Color,
    },
    /// An emissive object's shape cannot be an area light.
    #[error("object '{object}' cannot emit light: {source}")]
    BadEmitter {
        /// Object name.
        object: String,
        /// Why.
        source: crate::light::AreaLightError,
    },
}

/// Everything a render needs but its settings, validated and prepared: the
/// objects and the BVH over them, each mesh's own BVH, materials, textures,
/// lights and the light-sampling tables. Built once by [`SceneBuilder`],
/// then shared read-only by every render thread and every render of it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub(crate) camera: Camera,
    /// The objects as they were placed, before quads and triangles were
    /// moved into world space: what an edit ([`Scene::edit`]) places again.
    pub(crate) placed: Vec<Object>,
    pub(crate) objects: Vec<Object>,
    pub(crate) meshes: Vec<TriangleMesh>,
    pub(crate) materials: Vec<Material>,
    pub(crate) textures: Vec<Texture>,
    pub(crate) lights: Vec<Light>,
    /// Radiance of rays that leave the scene.
    pub(crate) background: Color,
    /// Ambient light of the recursive tracer, times each material's `ka·C`.
    pub(crate) ambient: Color,
    /// How the path tracer chooses an emitter, for the tables an edit remakes.
    pub(crate) light_selection: crate::light::LightSelection,
    /// Every emitter (lights and emissive objects) for the path tracer.
    pub(crate) emitters: LightSet,
    /// One of the lights is an environment (else the background is).
    pub(crate) environment_light: bool,
    /// What the recursive tracer renders for each material.
    pub(crate) whitted: Vec<Phong>,
    /// Each rough plastic's coat tables, by material (`None` for the rest).
    pub(crate) coats: Vec<Option<RoughCoat>>,
    /// The coat tables of the rough plastics inside blends, by what makes
    /// them ([`CoatKey`]).
    pub(crate) nested_coats: Vec<(CoatKey, RoughCoat)>,
    /// BVH over the objects in `in_bvh`.
    pub(crate) bvh: Bvh,
    pub(crate) in_bvh: Vec<u32>,
    /// Objects tested one by one: unbounded ones (planes), and all of them in
    /// scenes too small for a BVH to pay, except the quads and boxes among
    /// them, which `faces` tests eight faces at a time.
    pub(crate) linear: Vec<u32>,
    pub(crate) faces: FaceSet,
    pub(crate) bounds: Bounds3,
    pub(crate) aux: Vec<ObjectAux>,
    /// Per-face world normals of quads and boxes ([`ObjectAux::faces`]).
    pub(crate) face_normals: Vec<Vec3>,
    /// Each object's alpha coverage ([`Material::alpha`]), by object.
    pub(crate) alphas: Vec<Option<Alpha>>,
    /// Some object has coverage: rays test it where they meet surfaces.
    /// Without, [`Scene::intersect`] and [`Scene::occluded`] take the
    /// paths they took before coverage existed.
    pub(crate) any_alpha: bool,
    /// The objects with coverage among the face set's (whose lanes cast no
    /// shadow there: [`Scene::occluded`] tests them one by one).
    pub(crate) face_alphas: Vec<u32>,
}

/// The most surfaces without coverage a ray passes through; the next one it
/// meets stops it as if there (a bound on the work, far past any real
/// stack of cut-out leaves).
const MAX_PASSES: u32 = 256;

/// Per-object facts derived once at build time for the hot loops.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ObjectAux {
    /// [`Transform::max_stretch`], for error bounds.
    pub(crate) stretch: f32,
    /// The transform is the identity: skip taking rays to object space.
    pub(crate) identity: bool,
    /// The material blocks shadow rays.
    pub(crate) casts_shadow: bool,
    /// The material's texture is looked up by uv.
    pub(crate) needs_uv: bool,
    /// The material is shaded in a frame that follows `dp/du`
    /// ([`Material::needs_tangents`]).
    pub(crate) needs_tangents: bool,
    /// Bit `s` set: a texture of the material mipmaps on uv set `s`
    /// ([`Hit::uv_density`] is computed for it).
    pub(crate) footprint_sets: u8,
    /// [`Object::flip_normals`].
    pub(crate) flip: bool,
    /// Quads and boxes: the first of their faces' world normals in
    /// [`Scene::face_normals`] (one per face, indexed by the hit's `prim`),
    /// or [`NO_FACES`].
    pub(crate) faces: u32,
}

/// [`ObjectAux::faces`] of a shape whose normal varies over it.
pub(crate) const NO_FACES: u32 = u32::MAX;

impl Scene {
    /// A builder of a scene seen by `camera`.
    pub fn builder(camera: Camera) -> SceneBuilder {
        SceneBuilder::new(camera)
    }

    /// The camera.
    #[inline]
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Placed shapes, indexed by [`Hit::object`].
    #[inline]
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// Triangle meshes, indexed by [`MeshId`](crate::MeshId).
    #[inline]
    pub fn meshes(&self) -> &[TriangleMesh] {
        &self.meshes
    }

    /// Materials, indexed by [`MaterialId`].
    #[inline]
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// Textures, indexed by [`TextureId`](crate::TextureId).
    #[inline]
    pub fn textures(&self) -> &[Texture] {
        &self.textures
    }

    /// Point, directional, spot and environment lights.
    #[inline]
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// Radiance of rays that leave the scene where no environment light is
    /// given.
    #[inline]
    pub fn background(&self) -> Color {
        self.background
    }

    /// Ambient light of the recursive tracer.
    #[inline]
    pub fn ambient(&self) -> Color {
        self.ambient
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

    /// The coat tables of material `id` if it is a rough plastic.
    pub fn rough_coat(&self, id: MaterialId) -> Option<&RoughCoat> {
        self.coats.get(id.0 as usize)?.as_ref()
    }

    /// The coat tables of a rough plastic inside a blend.
    pub(crate) fn nested_coat(&self, p: &PlasticMaterial) -> Option<&RoughCoat> {
        let key = CoatKey::of(p);
        self.nested_coats.iter().find(|(k, _)| *k == key).map(|(_, c)| c)
    }

    /// Radiance seen along a ray that leaves the scene in unit direction `dir`:
    /// the environment light where there is one, else the background colour.
    #[inline]
    pub fn escaped(&self, dir: Vec3) -> Color {
        // Without an environment light the environment is the constant
        // background (an emitter for the path tracer): the same radiance,
        // without the lookup.
        if !self.environment_light {
            return self.background;
        }
        match self.emitters.environment() {
            Some(e) => e.eval(dir.normalize()),
            None => self.background,
        }
    }

    /// The closest hit of a world-space ray in `(0, t_max)` on a surface
    /// that is there: a ray passes straight through where an object's alpha
    /// coverage ([`Material::Alpha`]) leaves it absent; `t` of the hit is
    /// along the ray given.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let hit = self.closest(ray, t_max)?;
        if !self.any_alpha {
            return Some(hit);
        }
        self.through_absent(ray, t_max, hit)
    }

    /// The first hit from `hit` on (the closest hit of `ray`) that is there.
    #[inline(never)]
    fn through_absent(&self, ray: &Ray, t_max: f32, mut hit: Hit) -> Option<Hit> {
        let (mut r, mut t_max, mut travelled) = (*ray, t_max, 0.0);
        for _ in 0..MAX_PASSES {
            if self.is_there(&hit, &r) {
                break;
            }
            let (next, advanced) = past(&hit, &r);
            (r, t_max, travelled) = (next, t_max - advanced, travelled + advanced);
            if !(t_max > 0.0) {
                return None;
            }
            hit = self.closest(&r, t_max)?;
        }
        hit.t += travelled;
        Some(hit)
    }

    /// Whether the surface at `hit`, met by `ray`, is there by its object's
    /// coverage (a blend's random number is the hash of the ray).
    #[inline]
    fn is_there(&self, hit: &Hit, ray: &Ray) -> bool {
        let Some(alpha) = &self.alphas[hit.object as usize] else { return true };
        let mut a = self.texture_at(alpha.coverage, hit).x;
        if alpha.vertex_alpha {
            a *= self.vertex_alpha(hit);
        }
        alpha.present(a, || ray_hash(ray.origin, ray.dir))
    }

    /// The closest hit of a world-space ray in `(0, t_max)`, coverage not read.
    fn closest(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mut best: Option<(u32, RawHit)> = self.faces.closest(ray, t_max);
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
        Some(self.hit_of(obj, raw, ray))
    }

    /// The world-space hit of `ray` on object `obj` that its shape found (`raw`).
    #[inline]
    fn hit_of(&self, obj: u32, raw: RawHit, ray: &Ray) -> Hit {
        let aux = &self.aux[obj as usize];
        let shape = &self.objects[obj as usize].shape;
        if aux.faces == NO_FACES {
            let local = shape.surface(&self.meshes, &self.local_ray(obj, ray), &raw, aux.needs_uv);
            let mut hit = self.to_world(obj, &local);
            if aux.needs_tangents {
                self.add_tangents(&mut hit, shape.tangents(&self.meshes, &raw, &local));
            }
            if let Shape::Mesh(_) = shape {
                hit.b = raw.b;
            }
            if aux.footprint_sets != 0 {
                self.add_uv_density(&mut hit, shape, &raw, &local);
            }
            return hit;
        }
        // A flat face: its world normal is known, and an untransformed quad
        // needs only its point (no local ray, no normal to normalise).
        let n = self.face_normals[(aux.faces + raw.prim) as usize];
        let local = match (shape, aux.identity) {
            (Shape::Quad(q), true) => LocalHit { t: raw.t, p: q.point(raw.b), n, ns: n, uv: raw.b, prim: 0 },
            _ => shape.surface(&self.meshes, &self.local_ray(obj, ray), &raw, aux.needs_uv),
        };
        let mut hit = self.place(obj, &local, n, n);
        if aux.needs_tangents {
            self.add_tangents(&mut hit, shape.tangents(&self.meshes, &raw, &local));
        }
        if aux.footprint_sets != 0 {
            self.add_uv_density(&mut hit, shape, &raw, &local);
        }
        hit
    }

    /// Sets [`Hit::uv_density`] for the uv sets the object's textures
    /// mipmap: from the triangle's uvs on a mesh, from the shape's own
    /// `dp/du`, `dp/dv` elsewhere (which has only the first set).
    fn add_uv_density(&self, hit: &mut Hit, shape: &Shape, raw: &RawHit, local: &LocalHit) {
        let aux = &self.aux[hit.object as usize];
        for set in 0..2 {
            if aux.footprint_sets & (1 << set) == 0 {
                continue;
            }
            let d = match shape {
                Shape::Mesh(m) => self.meshes[m.0 as usize].uv_derivatives(raw, set),
                _ if set == 0 => shape.tangents(&self.meshes, raw, local),
                _ => None,
            };
            let Some((du, dv)) = d else { continue };
            let (du, dv) = if aux.identity {
                (du, dv)
            } else {
                let tr = &self.objects[hit.object as usize].transform;
                (tr.vector(du), tr.vector(dv))
            };
            let area = du.cross(dv).length();
            if area > 0.0 && area.is_finite() {
                hit.uv_density[set] = area.sqrt().recip();
            }
        }
    }

    /// Sets the hit's world `dp/du`, `dp/dv` from the object-space ones, or
    /// Mitsuba's fallback where there are none: `coordinate_system(n)` of
    /// the world geometric normal.
    fn add_tangents(&self, hit: &mut Hit, local: Option<(Vec3, Vec3)>) {
        let (du, dv) = match local {
            None => crate::math::basis(hit.n),
            Some((du, dv)) if self.aux[hit.object as usize].identity => (du, dv),
            Some((du, dv)) => {
                let tr = &self.objects[hit.object as usize].transform;
                (tr.vector(du), tr.vector(dv))
            }
        };
        (hit.dp_du, hit.dp_dv) = (du, dv);
    }

    /// True when a shadow-casting surface that is there (by its coverage)
    /// lies on the ray in `(0, t_max)`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        if self.any_alpha {
            return self.occluded_with_coverage(ray, t_max);
        }
        self.faces.occluded(ray, t_max)
            || self.linear.iter().any(|&o| self.blocks(o, ray, t_max))
            || (!self.in_bvh.is_empty()
                && self.bvh.any(ray, t_max, |i| self.blocks(self.in_bvh[i as usize], ray, t_max)))
    }

    /// [`Scene::occluded`] in a scene with coverage: any hit blocks the ray
    /// on an object without coverage (as without any); on one with
    /// coverage, its own hits in turn until one is there (so a leaf's
    /// shadow has the leaf's shape, and one cut-out leaf does not make
    /// every shadow ray of the scene a search for closest hits).
    #[inline(never)]
    fn occluded_with_coverage(&self, ray: &Ray, t_max: f32) -> bool {
        let blocks = |o: u32| {
            if self.alphas[o as usize].is_some() {
                self.blocks_where_there(o, ray, t_max)
            } else {
                self.blocks(o, ray, t_max)
            }
        };
        self.faces.occluded(ray, t_max)
            || self.face_alphas.iter().any(|&o| self.blocks_where_there(o, ray, t_max))
            || self.linear.iter().any(|&o| blocks(o))
            || (!self.in_bvh.is_empty() && self.bvh.any(ray, t_max, |i| blocks(self.in_bvh[i as usize])))
    }

    /// Whether object `o` (with coverage) casts a shadow on the ray in
    /// `(0, t_max)`: its hits in turn, each passed where it is absent.
    fn blocks_where_there(&self, o: u32, ray: &Ray, t_max: f32) -> bool {
        if !self.aux[o as usize].casts_shadow {
            return false;
        }
        let (mut r, mut t_max) = (*ray, t_max);
        for _ in 0..MAX_PASSES {
            let Some(raw) = self.hit_object(o, &r, t_max) else { return false };
            let hit = self.hit_of(o, raw, &r);
            if self.is_there(&hit, &r) {
                return true;
            }
            let (next, advanced) = past(&hit, &r);
            (r, t_max) = (next, t_max - advanced);
            if !(t_max > 0.0) {
                return false;
            }
        }
        true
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
        let aux = &self.aux[obj as usize];
        let (mut n, mut ns) = if aux.identity {
            (h.n.normalize(), h.ns.normalize())
        } else {
            let tr = &self.objects[obj as usize].transform;
            (tr.normal(h.n).normalize(), tr.normal(h.ns).normalize())
        };
        if aux.flip {
            n = -n;
        }
        if ns.dot(n) < 0.0 {
            ns = -ns;
        }
        self.place(obj, h, n, ns)
    }

    /// Texture `id` at `hit`: [`Texture::eval`] at its uv and object-space
    /// point, or the hit mesh's attribute for [`Texture::Attribute`].
    #[inline]
    pub fn texture_at(&self, id: crate::TextureId, hit: &Hit) -> Color {
        let t = &self.textures[id.0 as usize];
        if let Texture::Image { sampler, .. } = t {
            if sampler.uv_set == 0 && sampler.mip.is_none() {
                return t.eval(hit.uv, hit.p_obj);
            }
            let set = usize::from(sampler.uv_set.min(1));
            let uv = match (set, &self.objects[hit.object as usize].shape) {
                (1, Shape::Mesh(m)) => self.meshes[m.0 as usize].uv1(hit.prim, hit.b).unwrap_or(hit.uv),
                _ => hit.uv,
            };
            return t.eval_filtered(uv, hit.p_obj, hit.footprint * hit.uv_density[set]);
        }
        let Texture::Attribute { name, scale } = t else {
            return t.eval(hit.uv, hit.p_obj);
        };
        let value = match self.objects[hit.object as usize].shape {
            Shape::Mesh(m) => self.meshes[m.0 as usize].eval_attribute(name, hit.prim, hit.b),
            _ => None,
        };
        value.map_or(Color::ZERO, |v| v * *scale)
    }

    /// The vertex colour of the mesh at `hit`: its `vertex_color` attribute
    /// (glTF's `COLOR_0`), white off meshes and on meshes without one.
    #[inline]
    pub fn vertex_color(&self, hit: &Hit) -> Color {
        match self.objects[hit.object as usize].shape {
            Shape::Mesh(m) => {
                self.meshes[m.0 as usize].eval_attribute("vertex_color", hit.prim, hit.b).unwrap_or(Color::ONE)
            }
            _ => Color::ONE,
        }
    }

    /// The vertex alpha of the mesh at `hit`: its `vertex_alpha` attribute
    /// (glTF's `COLOR_0.a`), 1 off meshes and on meshes without one.
    #[inline]
    pub fn vertex_alpha(&self, hit: &Hit) -> f32 {
        match self.objects[hit.object as usize].shape {
            Shape::Mesh(m) => {
                self.meshes[m.0 as usize].eval_attribute("vertex_alpha", hit.prim, hit.b).map_or(1.0, |c| c.x)
            }
            _ => 1.0,
        }
    }

    /// The world-space hit of `h` with world normals `n` and `ns` (unit, on one side).
    #[inline(always)]
    fn place(&self, obj: u32, h: &LocalHit, n: Vec3, ns: Vec3) -> Hit {
        let aux = &self.aux[obj as usize];
        let p = if aux.identity { h.p } else { self.objects[obj as usize].transform.point(h.p) };
        let err = OFFSET_SCALE * max_abs(p).max(max_abs(h.p) * aux.stretch).max(f32::MIN_POSITIVE);
        Hit {
            t: h.t,
            p,
            n,
            ns,
            uv: h.uv,
            p_obj: h.p,
            object: obj,
            prim: h.prim,
            b: Vec2::ZERO,
            err,
            dp_du: Vec3::ZERO,
            dp_dv: Vec3::ZERO,
            footprint: 0.0,
            uv_density: [0.0; 2],
        }
    }
}

/// The ray `ray` goes on as from just past `hit` (its origin moved off the
/// surface to the far side, its direction kept), and how far along `ray`
/// that origin is.
#[inline]
fn past(hit: &Hit, ray: &Ray) -> (Ray, f32) {
    let origin = offset_origin(hit.p, hit.n, hit.err, ray.dir);
    let advanced = (origin - ray.origin).dot(ray.dir) / ray.dir.length_squared();
    (Ray::new(origin, ray.dir), advanced)
}
