//! `Object::flip_normals` and mesh attributes (`Texture::Attribute`):
//! every shape's hits and area-light samples turn over together, and a mesh
//! attribute reads the hit triangle's interpolated (or own) value.

mod common;

use common::*;
use prism::material::{DiffuseMaterial, Emission};
use prism::math::Ray;
use prism::shape::{Cylinder, Disk, Triangle};
use prism::*;

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 30.0 }).unwrap()
}

/// The shapes of the test, each with a transform (some of them mirroring).
fn shapes(meshes: &mut Vec<TriangleMesh>) -> Vec<(Shape, Transform)> {
    let tri = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.3), Vec3::new(0.0, 1.0, 0.0)];
    let mesh = TriangleMesh::new(
        vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.5),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        None,
        None,
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    meshes.push(mesh);
    let mirror = Transform::scale(Vec3::new(1.0, 1.0, -1.0)).unwrap();
    let across = Transform::scale(Vec3::new(-1.0, 1.0, 1.0)).unwrap();
    let turn = Transform::rotate(Vec3::X, 90.0).unwrap();
    vec![
        (sphere(Vec3::new(0.2, 0.0, 0.0), 1.0), Transform::IDENTITY),
        (sphere(Vec3::ZERO, 1.0), across),
        (quad(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0)), Transform::IDENTITY),
        (quad(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0)), mirror),
        (cuboid(Vec3::splat(-1.0), Vec3::ONE), Transform::IDENTITY),
        (Shape::Triangle(Triangle { p: tri }), Transform::IDENTITY),
        (Shape::Disk(Disk { radius: 1.0, inner_radius: 0.0 }), mirror),
        (Shape::Cylinder(Cylinder { radius: 1.0, z_min: -1.0, z_max: 1.0 }), turn),
        (Shape::Cylinder(Cylinder { radius: 1.0, z_min: -1.0, z_max: 1.0 }), turn.then(across)),
        (Shape::Mesh(MeshId(0)), across),
    ]
}

/// One emissive object of `shape` placed by `tr`, flipped or not.
fn scene_of(shape: &Shape, tr: Transform, flip: bool, meshes: &[TriangleMesh]) -> Scene {
    let mut b = Scene::builder(camera());
    for m in meshes {
        b.add_mesh(m.clone());
    }
    let grey = b.add_texture(Texture::Constant(Color::splat(0.5)));
    let emission = Some(Emission { radiance: Color::ONE, two_sided: false });
    let m = b.add_material(Material::Diffuse(DiffuseMaterial { reflectance: grey, two_sided: false, emission }));
    b.add_object(Object { name: "o".into(), shape: shape.clone(), transform: tr, material: m, flip_normals: flip });
    b.build().unwrap()
}

/// Flipping negates a hit's normals and nothing else, and every area-light
/// sample's normal is the normal a ray finds at that point: the light
/// emits to the side its hits face, flipped or not, under mirroring
/// transforms too.
#[test]
fn flipped_objects_turn_their_hits_and_their_light_samples_over() {
    let mut meshes = Vec::new();
    let cases = shapes(&mut meshes);
    for (shape, tr) in &cases {
        let (plain, flipped) = (scene_of(shape, *tr, false, &meshes), scene_of(shape, *tr, true, &meshes));
        let mut rng = prism::sampler::Rng::for_sample(1, 2, 3);
        let mut tested = 0;
        for _ in 0..64 {
            let from = 4.0 * Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, 1.0 + rng.next_f32());
            let (light, _) = plain.emitters().area_of(0).unwrap();
            let Some(s) = light.sample(from, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32())) else {
                continue;
            };
            let ray = Ray::new(from, s.wi);
            let (Some(a), Some(b)) = (plain.intersect(&ray, f32::INFINITY), flipped.intersect(&ray, f32::INFINITY))
            else {
                continue;
            };
            assert_eq!((a.p, a.uv, a.prim, a.dp_du), (b.p, b.uv, b.prim, b.dp_du), "{shape:?}");
            assert_eq!((a.n, a.ns), (-b.n, -b.ns), "{shape:?}");
            if (a.p - s.p).length() > 1e-3 {
                continue; // Something nearer on the way (the far side of the light).
            }
            assert!(a.n.dot(s.n) > 0.999, "{shape:?} {tr:?}: hit normal {} vs sampled {}", a.n, s.n);
            let (fl, _) = flipped.emitters().area_of(0).unwrap();
            let t = fl.sample(from, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
            if let Some(t) = t
                && let Some(h) = flipped.intersect(&Ray::new(from, t.wi), f32::INFINITY)
                && (h.p - t.p).length() < 1e-3
            {
                assert!(h.n.dot(t.n) > 0.999, "flipped {shape:?}: hit normal {} vs sampled {}", h.n, t.n);
            }
            tested += 1;
        }
        assert!(tested > 10, "{shape:?}: only {tested} samples seen directly");
    }
}

/// A one-sided emitting sphere seen from outside is lit; flipped, it lights
/// only its inside: dark from outside, lit from a camera within it.
#[test]
fn a_flipped_emitting_sphere_lights_only_its_inside() {
    let render = |eye: Vec3, flip: bool| {
        let cam = Camera::look_at(eye, eye + Vec3::Z, Vec3::Y, Projection::Perspective { vfov: 30.0 }).unwrap();
        let mut b = Scene::builder(cam);
        let black = b.add_texture(Texture::Constant(Color::ZERO));
        let emission = Some(Emission { radiance: Color::new(1.0, 0.5, 0.25), two_sided: false });
        let m = b.add_material(Material::Diffuse(DiffuseMaterial { reflectance: black, two_sided: false, emission }));
        b.add_object(Object {
            name: "ball".into(),
            shape: sphere(Vec3::new(0.0, 0.0, 5.0), 2.0),
            transform: Transform::IDENTITY,
            material: m,
            flip_normals: flip,
        });
        let scene = b.build().unwrap();
        let settings =
            Settings { width: 4, height: 4, spp: 4, integrator: IntegratorKind::Path, ..Settings::default() };
        let (img, _) = prism::render(&scene, &settings, &Threads::new(1).unwrap()).unwrap();
        img.pixels.iter().fold(Color::ZERO, |a, &c| a + c) / img.pixels.len() as f32
    };
    let outside = Vec3::ZERO;
    let inside = Vec3::new(0.0, 0.0, 4.5);
    assert_eq!(render(outside, false), Color::new(1.0, 0.5, 0.25));
    assert_eq!(render(outside, true), Color::ZERO);
    assert_eq!(render(inside, false), Color::ZERO);
    assert_eq!(render(inside, true), Color::new(1.0, 0.5, 0.25));
}

/// A mesh of two triangles with a vertex colour and a face value, in a
/// mesh small enough for the face set and in one large enough for its own
/// BVH: the texture reads the barycentric interpolation of the hit
/// triangle's vertex values, or its face's value, times `scale`.
#[test]
fn mesh_attributes_read_the_hit_triangles_values() {
    let colours = [Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.0, 1.0), Vec3::ONE];
    for copies in [1usize, 200] {
        // `copies` quads side by side along x, each its own two triangles.
        let (mut p, mut t, mut vc, mut fv) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for k in 0..copies {
            let x = 2.0 * k as f32;
            let base = p.len() as u32;
            p.extend([Vec3::new(x - 1.0, -1.0, 0.0), Vec3::new(x + 1.0, -1.0, 0.0), Vec3::new(x + 1.0, 1.0, 0.0)]);
            p.push(Vec3::new(x - 1.0, 1.0, 0.0));
            t.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
            vc.extend(colours.iter().flat_map(|c| c.to_array()));
            fv.extend([0.25 + k as f32, 0.75 + k as f32]);
        }
        let attributes = vec![
            MeshAttribute { name: "vertex_color".into(), kind: AttributeKind::Vertex, channels: 3, values: vc },
            MeshAttribute { name: "face_id".into(), kind: AttributeKind::Face, channels: 1, values: fv },
        ];
        let mesh = TriangleMesh::with_attributes(p, None, None, t, attributes).unwrap();
        let mut b = Scene::builder(camera());
        let id = b.add_mesh(mesh);
        let vertex = b.add_texture(Texture::Attribute { name: "vertex_color".into(), scale: 0.5 });
        let face = b.add_texture(Texture::Attribute { name: "face_id".into(), scale: 2.0 });
        let m = b.add_material(Material::Diffuse(DiffuseMaterial {
            reflectance: vertex,
            two_sided: false,
            emission: None,
        }));
        let n =
            b.add_material(Material::Diffuse(DiffuseMaterial { reflectance: face, two_sided: false, emission: None }));
        let place = |dz: f32| Transform::translate(Vec3::new(0.0, 0.0, dz));
        b.add_object(Object {
            name: "v".into(),
            shape: Shape::Mesh(id),
            transform: place(0.0),
            material: m,
            flip_normals: false,
        });
        b.add_object(Object {
            name: "f".into(),
            shape: Shape::Mesh(id),
            transform: place(-3.0),
            material: n,
            flip_normals: false,
        });
        let scene = b.build().unwrap();
        for k in [0, copies - 1] {
            let x = 2.0 * k as f32;
            for (px, py) in [(0.3f32, -0.6f32), (-0.2, 0.5), (0.9, 0.1), (-0.7, -0.1)] {
                let ray = Ray::new(Vec3::new(x + px, py, 4.0), -Vec3::Z);
                let hit = scene.intersect(&ray, f32::INFINITY).unwrap();
                // Corner weights by hand: (x, y) in [−1, 1]² of the quad.
                let (u, v) = ((px + 1.0) / 2.0, (py + 1.0) / 2.0);
                let (w, tri) = if v <= u { ([1.0 - u, u - v, v, 0.0], 0.25) } else { ([1.0 - v, 0.0, u, v - u], 0.75) };
                let want = colours.iter().zip(w).fold(Vec3::ZERO, |a, (c, w)| a + *c * w) * 0.5;
                let got = scene.texture_at(vertex, &hit);
                assert!((got - want).length() < 1e-5, "{copies} copies, ({px}, {py}): {got} vs {want}");
                let hit = scene.intersect(&Ray::new(Vec3::new(x + px, py, -6.0), Vec3::Z), f32::INFINITY).unwrap();
                assert_eq!(scene.texture_at(face, &hit), Vec3::splat(2.0 * (tri + k as f32)));
            }
        }
    }
}

/// A material that reads an attribute its object's shape lacks is refused
/// when the scene is built, naming the object and the attribute.
#[test]
fn a_missing_attribute_is_refused_at_build() {
    let build = |shape: Shape, mesh: Option<TriangleMesh>| {
        let mut b = Scene::builder(camera());
        if let Some(m) = mesh {
            b.add_mesh(m);
        }
        let t = b.add_texture(Texture::Attribute { name: "vertex_color".into(), scale: 1.0 });
        let m = b.add_material(Material::Diffuse(DiffuseMaterial { reflectance: t, two_sided: false, emission: None }));
        b.add_object(Object {
            name: "thing".into(),
            shape,
            transform: Transform::IDENTITY,
            material: m,
            flip_normals: false,
        });
        b.build().map(|_| ()).map_err(|e| e.to_string())
    };
    let e = build(sphere(Vec3::ZERO, 1.0), None).unwrap_err();
    assert!(e.contains("'thing'") && e.contains("`vertex_color`") && e.contains("does not have"), "{e}");
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
    // RGBA colours are read as their RGB; two channels are no colour.
    let rgba =
        MeshAttribute { name: "vertex_color".into(), kind: AttributeKind::Vertex, channels: 4, values: vec![0.5; 12] };
    let mesh = TriangleMesh::with_attributes(p.clone(), None, None, vec![[0, 1, 2]], vec![rgba]).unwrap();
    build(Shape::Mesh(MeshId(0)), Some(mesh)).unwrap();
    let two =
        MeshAttribute { name: "vertex_color".into(), kind: AttributeKind::Vertex, channels: 2, values: vec![0.5; 6] };
    let mesh = TriangleMesh::with_attributes(p.clone(), None, None, vec![[0, 1, 2]], vec![two]).unwrap();
    let e = build(Shape::Mesh(MeshId(0)), Some(mesh)).unwrap_err();
    assert!(e.contains("has 2 channels"), "{e}");
    let short =
        MeshAttribute { name: "vertex_color".into(), kind: AttributeKind::Vertex, channels: 3, values: vec![0.5; 8] };
    let e = TriangleMesh::with_attributes(p, None, None, vec![[0, 1, 2]], vec![short]).unwrap_err();
    assert_eq!(e.to_string(), "attribute `vertex_color` has 8 numbers, expected 3 per vertex (9)");
}
