//! The BVH and the watertight triangle test on meshes: against brute force,
//! instanced against flattened geometry, and no leaks through shared edges.

use prism::math::Ray;
use prism::shape::{MeshId, Shape, WatertightRay};
use prism::*;
use proptest::prelude::*;

fn brute(positions: &[Vec3], tris: &[[u32; 3]], ray: &Ray) -> Option<(f32, u32)> {
    let w = WatertightRay::new(ray);
    let mut best: Option<(f32, u32)> = None;
    for (i, t) in tris.iter().enumerate() {
        let [a, b, c] = t.map(|k| positions[k as usize]);
        if let Some((t, _, _)) = w.intersect(a, b, c, best.map_or(f32::INFINITY, |h| h.0)) {
            best = Some((t, i as u32));
        }
    }
    best
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (-4.0f32..4.0, -4.0f32..4.0, -4.0f32..4.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Closest hits and occlusion through the BVH equal a loop over every triangle.
    #[test]
    fn bvh_equals_brute_force(
        soup in prop::collection::vec((vec3(), vec3(), vec3()), 1..300),
        rays in prop::collection::vec((vec3(), vec3()), 64),
    ) {
        let positions: Vec<Vec3> = soup.iter().flat_map(|(a, b, c)| [*a, *a + (*b - *a) * 0.3, *a + (*c - *a) * 0.3]).collect();
        let tris: Vec<[u32; 3]> = (0..soup.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
        let mesh = TriangleMesh::new(positions.clone(), None, None, tris.clone()).unwrap();
        let bounds: Vec<_> = tris.iter().map(|t| {
            let [a, b, c] = t.map(|k| positions[k as usize]);
            prism::math::Bounds3::new(a, b).grow(c)
        }).collect();
        prop_assert!(mesh.bvh().validate(&bounds).is_ok());
        for (o, d) in rays {
            let Some(d) = d.try_normalize() else { continue };
            let ray = Ray::new(o * 1.5, d);
            let expect = brute(&positions, &tris, &ray);
            let got = mesh.hit(&ray, f32::INFINITY).map(|h| (h.t, h.prim));
            prop_assert_eq!(got.map(|h| h.0), expect.map(|h| h.0));
            prop_assert_eq!(mesh.occluded(&ray, f32::INFINITY), expect.is_some());
            if let Some((t, _)) = expect {
                prop_assert!(!mesh.occluded(&ray, t * 0.999));
            }
        }
    }
}

/// A closed UV sphere; every shared edge and vertex is aimed at exactly.
fn closed_sphere(n_theta: u32, n_phi: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = vec![Vec3::Y];
    for i in 1..n_theta {
        let th = std::f32::consts::PI * i as f32 / n_theta as f32;
        for j in 0..n_phi {
            let ph = 2.0 * std::f32::consts::PI * j as f32 / n_phi as f32;
            p.push(Vec3::new(th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()));
        }
    }
    p.push(-Vec3::Y);
    let ring = |i: u32, j: u32| 1 + (i - 1) * n_phi + j % n_phi;
    let last = p.len() as u32 - 1;
    let mut t = Vec::new();
    for j in 0..n_phi {
        t.push([0, ring(1, j + 1), ring(1, j)]);
        t.push([last, ring(n_theta - 1, j), ring(n_theta - 1, j + 1)]);
    }
    for i in 1..n_theta - 1 {
        for j in 0..n_phi {
            t.push([ring(i, j), ring(i, j + 1), ring(i + 1, j)]);
            t.push([ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)]);
        }
    }
    (p, t)
}

/// Rays from random points inside a closed mesh, aimed exactly at its
/// vertices and at points on its edges, must all hit it: a ray that escapes
/// leaked through the surface. A million rays.
#[test]
fn closed_mesh_leaks_no_ray_through_edges_or_vertices() {
    let (p, t) = closed_sphere(48, 96);
    let mesh = TriangleMesh::new(p.clone(), None, None, t.clone()).unwrap();
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    let (mut rays, mut leaks) = (0u64, 0u64);
    while rays < 1_000_000 {
        let tri = t[(rnd() * t.len() as f32) as usize % t.len()];
        let (a, b) = (p[tri[0] as usize], p[tri[1] as usize]);
        // A vertex, an edge midpoint, or a random point on the edge.
        let target = match rays % 3 {
            0 => a,
            1 => 0.5 * (a + b),
            _ => a.lerp(b, rnd()),
        };
        let origin = (Vec3::new(rnd(), rnd(), rnd()) * 2.0 - 1.0) * 0.5;
        let Some(dir) = (target - origin).try_normalize() else { continue };
        rays += 1;
        if mesh.hit(&Ray::new(origin, dir), f32::INFINITY).is_none() {
            leaks += 1;
        }
    }
    assert_eq!(leaks, 0, "{leaks} of {rays} rays leaked");
}

/// Many instances of one mesh render exactly like the same triangles
/// flattened into one world-space mesh.
#[test]
fn instances_equal_flattened_geometry() {
    let (p, t) = closed_sphere(10, 20);
    let cam = Camera::look_at(Vec3::new(0.0, 6.0, 14.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 50.0 })
        .unwrap();
    let settings = Settings {
        width: 64,
        height: 48,
        spp: 1,
        pattern: Pattern::Grid,
        integrator: IntegratorKind::Debug(DebugView::Depth),
        ..Settings::default()
    };
    let build = |objects: Vec<Object>, mesh: TriangleMesh| {
        let mut b = Scene::builder(cam);
        b.add_texture(Texture::Constant(Vec3::ONE));
        b.add_material(Material::Phong(Phong::default()));
        b.add_mesh(mesh);
        for o in objects {
            b.add_object(o);
        }
        b.build().unwrap()
    };
    let mut placements = Vec::new();
    for i in 0..60 {
        let (x, z) = ((i % 10) as f32 * 2.2 - 10.0, (i / 10) as f32 * 2.2 - 6.0);
        placements.push(
            Transform::scale(Vec3::new(0.8, 1.0 + 0.05 * i as f32, 0.8))
                .unwrap()
                .then(Transform::rotate(Vec3::new(1.0, 1.0, 0.0), 7.0 * i as f32).unwrap())
                .then(Transform::translate(Vec3::new(x, 0.0, z))),
        );
    }
    let mesh = TriangleMesh::new(p.clone(), None, None, t.clone()).unwrap();
    let instanced: Vec<Object> = placements
        .iter()
        .map(|tr| Object {
            name: "i".into(),
            shape: Shape::Mesh(MeshId(0)),
            transform: *tr,
            material: MaterialId(0),
            flip_normals: false,
        })
        .collect();
    let a = build(instanced, mesh);
    assert_eq!(a.meshes().len(), 1);
    let (mut fp, mut ft) = (Vec::new(), Vec::new());
    for tr in &placements {
        let base = fp.len() as u32;
        fp.extend(p.iter().map(|v| tr.point(*v)));
        ft.extend(t.iter().map(|tri| tri.map(|k| k + base)));
    }
    let flat = TriangleMesh::new(fp, None, None, ft).unwrap();
    let obj = Object {
        name: "f".into(),
        shape: Shape::Mesh(MeshId(0)),
        transform: Transform::IDENTITY,
        material: MaterialId(0),
        flip_normals: false,
    };
    let b = build(vec![obj], flat);
    let threads = Threads::new(2).unwrap();
    let (ia, _) = render(&a, &settings, &threads).unwrap();
    let (ib, _) = render(&b, &settings, &threads).unwrap();
    let (mut hits, mut differ) = (0, 0);
    for (x, y) in ia.pixels.iter().zip(&ib.pixels) {
        if x.x > 0.0 || y.x > 0.0 {
            hits += 1;
            // Depths agree to float precision; a silhouette pixel may differ.
            if (x.x - y.x).abs() > 1e-3 * x.x.max(y.x) {
                differ += 1;
            }
        }
    }
    assert!(hits > 500, "{hits}");
    assert!(differ <= hits / 200, "{differ} of {hits} pixels differ");
}
