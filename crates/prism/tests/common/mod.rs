//! Small scene-building helpers shared by the library's integration tests.
#![allow(dead_code)]

use prism::shape::{Cuboid, Plane, Quad, Sphere};
use prism::*;

pub struct Builder {
    pub settings: Settings,
    pub camera: Camera,
    pub background: Color,
    pub ambient: Color,
    pub objects: Vec<Object>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    pub lights: Vec<Light>,
    pub meshes: Vec<TriangleMesh>,
}

impl Builder {
    pub fn new(width: u32, height: u32, camera: Camera) -> Self {
        let settings = Settings { width, height, spp: 1, pattern: Pattern::Grid, ..Settings::default() };
        Self {
            settings,
            camera,
            background: Color::ZERO,
            ambient: Color::ONE,
            objects: vec![],
            materials: vec![],
            textures: vec![],
            lights: vec![],
            meshes: vec![],
        }
    }

    pub fn material(&mut self, color: Color, m: Phong) -> MaterialId {
        self.textures.push(Texture::Constant(color));
        self.materials.push(Material::Phong(Phong { base: TextureId(self.textures.len() as u32 - 1), ..m }));
        MaterialId(self.materials.len() as u32 - 1)
    }

    pub fn object(&mut self, shape: Shape, transform: Transform, material: MaterialId) -> &mut Self {
        let name = format!("{} {}", shape.kind(), self.objects.len());
        self.objects.push(Object { name, shape, transform, material, flip_normals: false });
        self
    }

    pub fn build(self) -> TestScene {
        let mut b = Scene::builder(self.camera);
        b.background(self.background).ambient(self.ambient);
        for m in self.meshes {
            b.add_mesh(m);
        }
        for t in self.textures {
            b.add_texture(t);
        }
        for m in self.materials {
            b.add_material(m);
        }
        for o in self.objects {
            b.add_object(o);
        }
        for l in self.lights {
            b.add_light(l);
        }
        TestScene { scene: b.build().unwrap(), settings: self.settings }
    }
}

/// A built scene with the settings to render it with.
pub struct TestScene {
    pub scene: Scene,
    pub settings: Settings,
}

/// The camera of the small spheres-on-a-plane scenes: 5 units back, 1.5 up,
/// looking at (0, 0.5, 0) with a 45° field of view.
pub fn sphere_camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 1.5, 5.0), Vec3::new(0.0, 0.5, 0.0), Vec3::Y, Projection::Perspective { vfov: 45.0 })
        .unwrap()
}

pub fn diffuse(kd: f32) -> Phong {
    Phong { ka: 0.0, kd, ks: 0.0, ..Phong::default() }
}

pub fn mirror(kr: f32) -> Phong {
    Phong { ka: 0.0, kd: 0.0, ks: 0.0, kr: Vec3::splat(kr), ..Phong::default() }
}

pub fn sphere(center: Vec3, radius: f32) -> Shape {
    Shape::Sphere(Sphere { center, radius })
}

pub fn plane(point: Vec3, normal: Vec3) -> Shape {
    Shape::Plane(Plane { point, normal })
}

pub fn quad(origin: Vec3, edge_u: Vec3, edge_v: Vec3) -> Shape {
    Shape::Quad(Quad { origin, edge_u, edge_v })
}

pub fn cuboid(min: Vec3, max: Vec3) -> Shape {
    Shape::Cuboid(Cuboid { min, max })
}

pub fn render_image(s: &TestScene, threads: usize) -> Image {
    prism::render(&s.scene, &s.settings, &Threads::new(threads).unwrap()).unwrap().0
}
