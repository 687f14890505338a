//! Editing a built scene: its camera, materials, textures, lights, object
//! transforms and background change in place, and every table made from
//! them (the world-space objects, the BVH over the objects or the face set,
//! the per-object facts, the emitters and their power-based selection, the
//! environment's sampling, the Whitted stand-ins, the coat tables) is made
//! again by the same code a build runs ([`super::builder`]'s `derive`), so
//! an edited scene is the scene a build of the edited parts gives, bit for
//! bit. The meshes and their BVHs are never touched: they are the expensive
//! part of a build (the dragon's 871k triangles) and no edit here changes
//! them. Coat tables whose (distribution, α, η) are unchanged are reused.

use super::builder::{CoatKey, Parts, derive};
use super::{Object, Scene, SceneError};
use crate::bsdf::RoughCoat;
use crate::camera::Camera;
use crate::light::Light;
use crate::material::{Material, MaterialId};
use crate::math::{Color, Transform};
use crate::texture::{Texture, TextureId};

/// Changes to a built scene, applied together by [`Scene::edit`]. Each
/// setter replaces one part by id; a part set twice keeps the last value.
#[derive(Clone, Debug, Default)]
pub struct SceneEdit {
    camera: Option<Camera>,
    materials: Vec<(MaterialId, Material)>,
    textures: Vec<(TextureId, Texture)>,
    lights: Vec<(usize, Light)>,
    objects: Vec<(u32, Transform, bool)>,
    background: Option<Color>,
    ambient: Option<Color>,
}

/// What an edit replaced, so that a refused edit is undone.
struct Before {
    camera: Camera,
    materials: Vec<(MaterialId, Material)>,
    textures: Vec<(TextureId, Texture)>,
    lights: Vec<(usize, Light)>,
    objects: Vec<(u32, Transform, bool)>,
    background: Color,
    ambient: Color,
}

/// Why an edit was refused; the scene is left as it was.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EditError {
    /// An edit names a part the scene does not have.
    #[error("the scene has no {what} #{index} (it has {count})")]
    NoSuchPart {
        /// "material", "texture", "light" or "object".
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many the scene has.
        count: usize,
    },
    /// The edited scene is not renderable (as [`SceneBuilder::build`](super::SceneBuilder::build) refuses it).
    #[error(transparent)]
    Scene(#[from] SceneError),
}

impl SceneEdit {
    /// No changes.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether there is nothing to apply.
    pub fn is_empty(&self) -> bool {
        self.camera.is_none()
            && self.materials.is_empty()
            && self.textures.is_empty()
            && self.lights.is_empty()
            && self.objects.is_empty()
            && self.background.is_none()
            && self.ambient.is_none()
    }

    /// Replaces the camera.
    pub fn camera(&mut self, camera: Camera) -> &mut Self {
        self.camera = Some(camera);
        self
    }

    /// Replaces material `id`.
    pub fn material(&mut self, id: MaterialId, material: Material) -> &mut Self {
        self.materials.push((id, material));
        self
    }

    /// Replaces texture `id` (a material's constant colour is one).
    pub fn texture(&mut self, id: TextureId, texture: Texture) -> &mut Self {
        self.textures.push((id, texture));
        self
    }

    /// Replaces light `index` of [`Scene::lights`].
    pub fn light(&mut self, index: usize, light: Light) -> &mut Self {
        self.lights.push((index, light));
        self
    }

    /// Places object `index` of [`Scene::objects`] by `transform` (object
    /// to world), its normals flipped or not ([`Object::flip_normals`]; a
    /// mirroring transform may turn a mesh over).
    pub fn transform(&mut self, index: u32, transform: Transform, flip_normals: bool) -> &mut Self {
        self.objects.push((index, transform, flip_normals));
        self
    }

    /// Replaces the background colour.
    pub fn background(&mut self, c: Color) -> &mut Self {
        self.background = Some(c);
        self
    }

    /// Replaces the ambient colour of the recursive tracer.
    pub fn ambient(&mut self, c: Color) -> &mut Self {
        self.ambient = Some(c);
        self
    }
}

impl Scene {
    /// Applies `edit`: the parts it names are replaced, then every table
    /// made from the parts is made again as [`SceneBuilder::build`](super::SceneBuilder::build)
    /// makes it, so the scene renders as a fresh build of the edited parts
    /// does. The meshes and their BVHs stay as they are (moving an object
    /// rebuilds the BVH over the objects only). A refused edit leaves the
    /// scene unchanged.
    pub fn edit(&mut self, edit: SceneEdit) -> Result<(), EditError> {
        if edit.is_empty() {
            return Ok(());
        }
        self.in_range(&edit)?;
        // Before the materials change: each table with the key it was made for.
        let made = self.made_coats();
        let before = self.replace(edit);
        let parts =
            Parts { objects: &self.placed, meshes: &self.meshes, materials: &self.materials, textures: &self.textures };
        match derive(parts, &self.lights, self.background, self.ambient, self.light_selection, &made) {
            Ok(d) => {
                self.objects = d.objects;
                self.emitters = d.emitters;
                self.environment_light = d.environment_light;
                self.whitted = d.whitted;
                self.coats = d.coats;
                self.nested_coats = d.nested_coats;
                self.bvh = d.bvh;
                self.in_bvh = d.in_bvh;
                self.linear = d.linear;
                self.faces = d.faces;
                self.bounds = d.bounds;
                self.aux = d.aux;
                self.face_normals = d.face_normals;
                self.alphas = d.alphas;
                self.any_alpha = d.any_alpha;
                self.face_alphas = d.face_alphas;
                Ok(())
            }
            Err(e) => {
                self.replace(before.into_edit());
                Err(e.into())
            }
        }
    }

    /// The objects as placed, before quads and triangles under a transform
    /// were moved into world space ([`Scene::objects`] holds them moved).
    pub fn placed_objects(&self) -> &[Object] {
        &self.placed
    }

    /// Refuses an edit of a part that does not exist, before anything changes.
    fn in_range(&self, e: &SceneEdit) -> Result<(), EditError> {
        let bad =
            |what, index: usize, count: usize| (index >= count).then_some(EditError::NoSuchPart { what, index, count });
        let problem = e
            .materials
            .iter()
            .find_map(|(id, _)| bad("material", id.0 as usize, self.materials.len()))
            .or_else(|| e.textures.iter().find_map(|(id, _)| bad("texture", id.0 as usize, self.textures.len())))
            .or_else(|| e.lights.iter().find_map(|(i, _)| bad("light", *i, self.lights.len())))
            .or_else(|| e.objects.iter().find_map(|(i, ..)| bad("object", *i as usize, self.placed.len())));
        problem.map_or(Ok(()), Err)
    }

    /// Puts the edit's parts in place; returns what they replaced.
    fn replace(&mut self, e: SceneEdit) -> Before {
        let mut before = Before {
            camera: self.camera,
            materials: Vec::new(),
            textures: Vec::new(),
            lights: Vec::new(),
            objects: Vec::new(),
            background: self.background,
            ambient: self.ambient,
        };
        if let Some(c) = e.camera {
            self.camera = c;
        }
        // Undone in reverse order, so a part set twice gets its first value back.
        for (id, m) in e.materials {
            let old = std::mem::replace(&mut self.materials[id.0 as usize], m);
            before.materials.insert(0, (id, old));
        }
        for (id, t) in e.textures {
            let old = std::mem::replace(&mut self.textures[id.0 as usize], t);
            before.textures.insert(0, (id, old));
        }
        for (i, l) in e.lights {
            let old = std::mem::replace(&mut self.lights[i], l);
            before.lights.insert(0, (i, old));
        }
        for (i, t, flip) in e.objects {
            let o = &mut self.placed[i as usize];
            before.objects.insert(0, (i, o.transform, o.flip_normals));
            (o.transform, o.flip_normals) = (t, flip);
        }
        self.background = e.background.unwrap_or(self.background);
        self.ambient = e.ambient.unwrap_or(self.ambient);
        before
    }

    /// Every coat table the scene holds, by what makes it, for an edit to reuse.
    fn made_coats(&self) -> Vec<(CoatKey, RoughCoat)> {
        let mut made: Vec<(CoatKey, RoughCoat)> = self.nested_coats.clone();
        for (m, c) in self.materials.iter().zip(&self.coats) {
            if let (Material::Plastic(p), Some(c)) = (m.unmasked(), c)
                && !made.iter().any(|(k, _)| *k == CoatKey::of(p))
            {
                made.push((CoatKey::of(p), c.clone()));
            }
        }
        made
    }
}

impl Before {
    fn into_edit(self) -> SceneEdit {
        SceneEdit {
            camera: Some(self.camera),
            materials: self.materials,
            textures: self.textures,
            lights: self.lights,
            objects: self.objects,
            background: Some(self.background),
            ambient: Some(self.ambient),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::Bvh;
    use crate::bsdf::Distribution;
    use crate::camera::Projection;
    use crate::material::{Emission, PlasticMaterial};
    use crate::math::Vec3;
    use crate::shape::{MeshId, Quad, Shape, TriangleMesh};
    use crate::{Falloff, IntegratorKind, Settings, Threads};

    /// What a test scene is made of: the edits below change these.
    #[derive(Clone)]
    struct Look {
        eye: Vec3,
        colour: Color,
        alpha: f32,
        intensity: f32,
        shift: Vec3,
    }

    const LOOK: Look = Look {
        eye: Vec3::new(0.0, 1.5, 6.0),
        colour: Color::new(0.7, 0.3, 0.2),
        alpha: 0.2,
        intensity: 20.0,
        shift: Vec3::ZERO,
    };

    fn camera(eye: Vec3) -> Camera {
        Camera::look_at(eye, Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 50.0 }).unwrap()
    }

    fn plastic(diffuse: TextureId, alpha: f32) -> Material {
        Material::Plastic(PlasticMaterial {
            diffuse,
            specular: TextureId(1),
            int_ior: 1.5,
            ext_ior: 1.0,
            alpha,
            distribution: Distribution::Ggx,
            nonlinear: false,
            two_sided: false,
            emission: None,
        })
    }

    fn point(intensity: f32) -> Light {
        Light::Point {
            position: Vec3::new(1.0, 4.0, 3.0),
            intensity: Color::splat(intensity),
            falloff: Falloff::InverseSquare,
        }
    }

    /// A bumpy grid of triangles (more than the face set takes).
    fn mesh() -> TriangleMesh {
        let n = 8;
        let mut p = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (x, z) = (i as f32 / n as f32 - 0.5, j as f32 / n as f32 - 0.5);
                p.push(Vec3::new(x, 0.2 * ((7.0 * x).sin() + (5.0 * z).cos()), z));
            }
        }
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let k = j * (n + 1) + i;
                t.push([k, k + n + 1, k + 1]);
                t.push([k + 1, k + n + 1, k + n + 2]);
            }
        }
        TriangleMesh::new(p, None, None, t).unwrap()
    }

    /// Where instance `k` of the mesh is placed, the first moved by `shift`.
    fn place(k: usize, shift: Vec3) -> Transform {
        let at = Vec3::new((k % 5) as f32 - 2.0, 0.5 * (k / 5) as f32, -(k as f32) * 0.3);
        let t = Transform::translate(at).then(Transform::rotate(Vec3::Y, 17.0 * k as f32).unwrap());
        if k == 0 { t.then(Transform::translate(shift)) } else { t }
    }

    /// A ground quad and 20 instances of one mesh (so the objects get a
    /// BVH), a rough plastic, a point light, a constant background.
    fn build(look: &Look) -> Scene {
        let mut b = Scene::builder(camera(look.eye));
        b.background(Color::splat(0.1));
        b.add_texture(Texture::Constant(look.colour));
        b.add_texture(Texture::Constant(Color::ONE));
        let m = b.add_material(plastic(TextureId(0), look.alpha));
        let mesh = b.add_mesh(mesh());
        let ground = Quad { origin: Vec3::new(-4.0, -0.5, 4.0), edge_u: Vec3::X * 8.0, edge_v: Vec3::Z * -8.0 };
        let object =
            |name: String, shape, transform| Object { name, shape, transform, material: m, flip_normals: false };
        b.add_object(object("ground".into(), Shape::Quad(ground), Transform::translate(Vec3::new(0.0, -0.1, 0.0))));
        for k in 0..20 {
            b.add_object(object(format!("m{k}"), Shape::Mesh(mesh), place(k, look.shift)));
        }
        b.add_light(point(look.intensity));
        b.build().unwrap()
    }

    fn render(scene: &Scene) -> Vec<[u32; 3]> {
        let settings = Settings {
            width: 24,
            height: 16,
            spp: 2,
            max_depth: 4,
            integrator: IntegratorKind::Path,
            ..Settings::default()
        };
        let (image, _) = crate::render(scene, &settings, &Threads::new(1).unwrap()).unwrap();
        image.pixels.iter().map(|c| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()]).collect()
    }

    /// The address of the mesh's triangle data and its BVH's nodes.
    fn mesh_storage(s: &Scene) -> (*const u8, *const u8) {
        let m = &s.meshes()[0];
        (m.bvh().nodes.as_ptr().cast(), m.bvh().prims.as_ptr().cast())
    }

    #[test]
    fn edits_render_as_a_fresh_build_of_the_edited_parts() {
        let edited = Look {
            eye: Vec3::new(1.0, 2.0, 5.5),
            colour: Color::new(0.1, 0.5, 0.8),
            alpha: 0.35,
            intensity: 7.0,
            shift: Vec3::new(0.3, 0.4, 0.0),
        };
        let mut scene = build(&LOOK);
        let before = render(&scene);
        let storage = mesh_storage(&scene);
        let mut e = SceneEdit::new();
        e.camera(camera(edited.eye));
        e.texture(TextureId(0), Texture::Constant(edited.colour));
        e.material(MaterialId(0), plastic(TextureId(0), edited.alpha));
        e.light(0, point(edited.intensity));
        e.transform(1, place(0, edited.shift), false);
        let (builds, prims) = Bvh::built_on_this_thread();
        scene.edit(e).unwrap();
        let (builds, prims) = (Bvh::built_on_this_thread().0 - builds, Bvh::built_on_this_thread().1 - prims);
        assert_eq!(builds, 1, "one BVH, the one over the objects");
        assert!(prims <= scene.objects().len() as u64, "built over {prims} primitives: only objects");
        assert_eq!(mesh_storage(&scene), storage, "the mesh and its BVH are the ones built first");
        let after = render(&scene);
        assert_ne!(after, before, "the edit shows");
        assert_eq!(after, render(&build(&edited)), "the same bits as a fresh build");
    }

    #[test]
    fn each_edit_alone_matches_a_fresh_build() {
        let looks = [
            Look { colour: Color::new(0.2, 0.9, 0.1), ..LOOK },
            Look { alpha: 0.05, ..LOOK },
            Look { intensity: 3.0, ..LOOK },
            Look { eye: Vec3::new(-1.0, 1.0, 5.0), ..LOOK },
            Look { shift: Vec3::new(-0.5, 0.0, 0.25), ..LOOK },
        ];
        for (i, look) in looks.iter().enumerate() {
            let mut scene = build(&LOOK);
            let mut e = SceneEdit::new();
            match i {
                0 => e.texture(TextureId(0), Texture::Constant(look.colour)),
                1 => e.material(MaterialId(0), plastic(TextureId(0), look.alpha)),
                2 => e.light(0, point(look.intensity)),
                3 => e.camera(camera(look.eye)),
                _ => e.transform(1, place(0, look.shift), false),
            };
            scene.edit(e).unwrap();
            assert_eq!(render(&scene), render(&build(look)), "edit {i}");
        }
    }

    #[test]
    fn unchanged_coats_are_reused_and_changed_ones_made_again() {
        let mut scene = build(&LOOK);
        let mut e = SceneEdit::new();
        e.texture(TextureId(0), Texture::Constant(Color::ONE));
        scene.edit(e).unwrap();
        assert_eq!(scene.coats, build(&LOOK).coats, "the same tables");
        let mut e = SceneEdit::new();
        e.material(MaterialId(0), plastic(TextureId(0), 0.5));
        scene.edit(e).unwrap();
        assert_eq!(scene.coats, build(&Look { alpha: 0.5, ..LOOK }).coats, "the tables of the new roughness");
    }

    #[test]
    fn a_refused_edit_leaves_the_scene_as_it_was() {
        let mut scene = build(&LOOK);
        let before = render(&scene);
        let mut e = SceneEdit::new();
        e.light(3, point(1.0));
        assert_eq!(scene.edit(e).unwrap_err(), EditError::NoSuchPart { what: "light", index: 3, count: 1 });
        // An emitting plane cannot be sampled as an area light: the build refuses it, and so does an edit.
        let mut e = SceneEdit::new();
        let mut glow = plastic(TextureId(0), 0.1);
        if let Material::Plastic(p) = &mut glow {
            p.emission = Some(Emission { radiance: Color::ONE, two_sided: false });
        }
        e.material(MaterialId(0), glow);
        e.camera(camera(Vec3::new(0.0, 3.0, 3.0)));
        e.transform(1, place(0, Vec3::X), false);
        let with_plane = {
            let mut s = scene.clone();
            s.placed[0].shape = Shape::Plane(crate::shape::Plane { point: Vec3::ZERO, normal: Vec3::Y });
            s
        };
        let mut s = with_plane.clone();
        assert!(matches!(s.edit(e), Err(EditError::Scene(SceneError::BadEmitter { .. }))));
        assert_eq!(s.camera, with_plane.camera);
        assert_eq!(s.materials, with_plane.materials);
        assert_eq!(s.placed, with_plane.placed);
        assert_eq!(render(&s), render(&with_plane), "the tables are the ones before the edit");
        assert_eq!(render(&scene), before);
    }

    #[test]
    fn a_mesh_object_becomes_its_meshs_instance_under_any_transform() {
        let mut scene = build(&LOOK);
        let mut e = SceneEdit::new();
        let mirror = Transform::scale(Vec3::new(-1.0, 1.0, 1.0)).unwrap();
        e.transform(0, mirror, true);
        scene.edit(e).unwrap();
        assert_eq!(scene.placed_objects()[0].transform, mirror);
        assert!(scene.objects()[0].flip_normals);
        assert!(matches!(scene.objects()[1].shape, Shape::Mesh(MeshId(0))));
    }
}
