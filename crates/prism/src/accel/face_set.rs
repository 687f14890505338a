//! The parallelograms and triangles of a small scene, tested eight at a time:
//! the accelerator of scenes too small for a BVH to pay (a BVH of boxes would
//! test the same faces after a node test).
//!
//! Quads and the six faces of boxes, under any affine transform, are
//! parallelograms in world space (an affine map keeps them, and keeps the ray
//! parameter `t`). A scene small enough to test each object puts those of its
//! objects here, in SoA groups of eight, and tests a group in one SIMD pass
//! (four lanes twice, or eight at once with AVX2) instead of one object at a
//! time. Each lane computes exactly what [`Quad`]'s test computes, in
//! the same order, so an untransformed quad gives the same bits either way;
//! a box's face gives the box's distance to within rounding and the face the
//! box's own test names, and the box's `surface` rebuilds the point on it.
//!
//! A small mesh's triangles join the set as half-parallelograms: the triangle
//! `p0 + u·(p1 − p0) + v·(p2 − p0)` with `u, v ≥ 0` and `u + v ≤ 1`, whose
//! `(u, v)` are the barycentrics the mesh's `surface` takes (an affine map
//! keeps them too). This plane test is not watertight, as the mesh's own test
//! is: a ray can pass between two triangles where rounding puts their shared
//! edge a few ulps apart. So only scenes of a few dozen faces use it (the
//! Cornell box as Mitsuba's files write it, whose walls are not quite
//! parallelograms), where that happens to about one ray in ten million.

use crate::math::{Ray, Transform, Vec2, Vec3};
use crate::shape::{Quad, RawHit, Shape, TriangleMesh};
use crate::simd::Lanes;
use glam::Vec4;

/// Lanes per group.
const LANES: usize = 8;

/// Eight parallelograms `o + u·eu + v·ev`, `u, v ∈ [0, 1]`, coordinate by
/// coordinate: the corner, `n = eu × ev`, and the vectors `du`, `dv` whose
/// dot products with `p − o` give `u` and `v` ([`crate::shape::quad_duals`]),
/// computed as the quad test computes them.
#[derive(Clone, Debug, PartialEq)]
#[repr(C, align(32))]
struct Group {
    o: [[f32; LANES]; 3],
    n: [[f32; LANES]; 3],
    du: [[f32; LANES]; 3],
    dv: [[f32; LANES]; 3],
    /// Object of each lane.
    object: [u32; LANES],
    /// The tag [`RawHit::prim`] carries for the object's `surface`: 0 for a
    /// quad, the face (`2·axis + at_max`) of a box.
    prim: [u32; LANES],
    /// Lanes in use (bit `l` for lane `l`).
    used: u32,
    /// Lanes that are triangles (`u + v ≤ 1`), not parallelograms.
    triangle: u32,
    /// Lanes whose object casts shadows.
    shadow: u32,
}

/// Parallelograms of several objects, for [`crate::Scene`]'s linear pass.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceSet {
    groups: Vec<Group>,
}

/// The world-space parallelograms of `shape` under `transform`, each with
/// its tag, or `None` for shapes that are not made of them.
pub(crate) fn faces(shape: &Shape, transform: &Transform) -> Option<Vec<(Quad, u32)>> {
    match shape {
        Shape::Quad(q) => Some(vec![(q.transformed(transform), 0)]),
        Shape::Cuboid(c) => {
            let size = c.max - c.min;
            let mut out = Vec::with_capacity(6);
            for axis in 0..3 {
                let (b, d) = ((axis + 1) % 3, (axis + 2) % 3);
                let (mut edge_u, mut edge_v) = (Vec3::ZERO, Vec3::ZERO);
                edge_u[b] = size[b];
                edge_v[d] = size[d];
                for at_max in [false, true] {
                    let mut origin = c.min;
                    if at_max {
                        origin[axis] = c.max[axis];
                    }
                    let face = Quad { origin, edge_u, edge_v };
                    out.push((face.transformed(transform), 2 * axis as u32 + at_max as u32));
                }
            }
            Some(out)
        }
        _ => None,
    }
}

/// The world-space triangles of a mesh object of at most `max` triangles,
/// each with its leaf position (see [`FaceSet::push_triangles`]); `None` for
/// other shapes and larger meshes.
pub(crate) fn mesh_triangles(
    shape: &Shape,
    transform: &Transform,
    meshes: &[TriangleMesh],
    max: usize,
) -> Option<Vec<(u32, [Vec3; 3])>> {
    let Shape::Mesh(id) = shape else { return None };
    let mesh = meshes.get(id.0 as usize)?;
    if mesh.triangle_count() > max {
        return None;
    }
    let world = |p: Vec3| if transform.is_identity() { p } else { transform.point(p) };
    Some(mesh.leaf_triangles().map(|(pos, v)| (pos, v.map(world))).collect())
}

impl FaceSet {
    /// Adds the parallelograms of object `object`.
    pub(crate) fn push(&mut self, object: u32, faces: &[(Quad, u32)], casts_shadow: bool) {
        for &(q, prim) in faces {
            self.push_face(object, q, prim, false, casts_shadow);
        }
    }

    /// Adds the triangles of mesh object `object`, each
    /// `[p0, p1, p2]` in world space with its position in the mesh's leaf
    /// order (what the mesh's `surface` takes).
    pub(crate) fn push_triangles(&mut self, object: u32, triangles: &[(u32, [Vec3; 3])], casts_shadow: bool) {
        for &(prim, [p0, p1, p2]) in triangles {
            self.push_face(object, Quad { origin: p0, edge_u: p1 - p0, edge_v: p2 - p0 }, prim, true, casts_shadow);
        }
    }

    fn push_face(&mut self, object: u32, face: Quad, prim: u32, triangle: bool, casts_shadow: bool) {
        let Quad { origin: o, edge_u: eu, edge_v: ev } = face;
        if self.groups.last().is_none_or(|g| g.used == (1 << LANES) - 1) {
            self.groups.push(Group {
                o: [[0.0; LANES]; 3],
                n: [[0.0; LANES]; 3],
                du: [[0.0; LANES]; 3],
                dv: [[0.0; LANES]; 3],
                object: [0; LANES],
                prim: [0; LANES],
                used: 0,
                triangle: 0,
                shadow: 0,
            });
        }
        let g = self.groups.last_mut().expect("a group with room");
        let l = g.used.trailing_ones() as usize;
        // As the quad test computes them.
        let n = eu.cross(ev);
        let [du, dv] = crate::shape::quad_duals(eu, ev, n);
        for (dst, v) in [(&mut g.o, o), (&mut g.n, n), (&mut g.du, du), (&mut g.dv, dv)] {
            for c in 0..3 {
                dst[c][l] = v[c];
            }
        }
        g.object[l] = object;
        g.prim[l] = prim;
        g.used |= 1 << l;
        g.triangle |= (triangle as u32) << l;
        g.shadow |= (casts_shadow as u32) << l;
    }

    /// True when there is nothing to test.
    pub fn is_empty(&self) -> bool {
        self.groups.is_empty()
    }

    /// The closest hit in `(0, t_max)`: its object and what the object's
    /// `surface` needs. Of equal distances the first lane added wins.
    /// Inlined, so that an empty set costs its caller one test, not a call.
    #[inline(always)]
    pub fn closest(&self, ray: &Ray, t_max: f32) -> Option<(u32, RawHit)> {
        if self.groups.is_empty() {
            return None;
        }
        #[cfg(target_arch = "x86_64")]
        if crate::accel::avx2() {
            // SAFETY: the CPU has AVX2 and FMA.
            #[allow(unsafe_code)]
            return unsafe { self.closest_avx2(ray, t_max) };
        }
        self.closest_with::<Vec4, 4>(ray, t_max)
    }

    /// Whether a lane whose object casts shadows is hit in `(0, t_max)`.
    #[inline(always)]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        if self.groups.is_empty() {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        if crate::accel::avx2() {
            // SAFETY: the CPU has AVX2 and FMA.
            #[allow(unsafe_code)]
            return unsafe { self.occluded_avx2(ray, t_max) };
        }
        self.occluded_with::<Vec4, 4>(ray, t_max)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn closest_avx2(&self, ray: &Ray, t_max: f32) -> Option<(u32, RawHit)> {
        self.closest_with::<crate::simd::F32x8, 8>(ray, t_max)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn occluded_avx2(&self, ray: &Ray, t_max: f32) -> bool {
        self.occluded_with::<crate::simd::F32x8, 8>(ray, t_max)
    }

    #[inline(always)]
    fn closest_with<L: Lanes<N>, const N: usize>(&self, ray: &Ray, t_max: f32) -> Option<(u32, RawHit)> {
        let mut best_t = t_max;
        let mut best = None;
        for g in &self.groups {
            for s in (0..LANES).step_by(N) {
                let used = (g.used >> s) & ((1 << N) - 1);
                let Some(h) = test::<L, N>(g, s, ray, best_t, used) else { continue };
                let (t, u, v) = (h.t.to_array(), h.u.to_array(), h.v.to_array());
                let mut m = h.mask;
                while m != 0 {
                    let l = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if t[l] < best_t {
                        best_t = t[l];
                        best =
                            Some((g.object[s + l], RawHit { t: t[l], prim: g.prim[s + l], b: Vec2::new(u[l], v[l]) }));
                    }
                }
            }
        }
        best
    }

    #[inline(always)]
    fn occluded_with<L: Lanes<N>, const N: usize>(&self, ray: &Ray, t_max: f32) -> bool {
        self.groups.iter().any(|g| {
            (0..LANES).step_by(N).any(|s| test::<L, N>(g, s, ray, t_max, (g.shadow >> s) & ((1 << N) - 1)).is_some())
        })
    }
}

/// What [`test`] found: the lanes hit and their `t, u, v`.
struct Lanehits<L> {
    mask: u32,
    t: L,
    u: L,
    v: L,
}

/// Lanes `s .. s + N` of `g` among `lanes` hit in `(0, t_max)`, or `None`.
#[inline(always)]
fn test<L: Lanes<N>, const N: usize>(g: &Group, s: usize, ray: &Ray, t_max: f32, lanes: u32) -> Option<Lanehits<L>> {
    if lanes == 0 {
        return None;
    }
    let ld = |a: &[[f32; LANES]; 3]| [L::load(&a[0][s..]), L::load(&a[1][s..]), L::load(&a[2][s..])];
    let (ro, rd) = (ray.origin, ray.dir);
    let [ox, oy, oz] = [ro.x, ro.y, ro.z].map(L::splat);
    let [dx, dy, dz] = [rd.x, rd.y, rd.z].map(L::splat);
    let [nx, ny, nz] = ld(&g.n);
    let [px, py, pz] = ld(&g.o);
    let zero = L::splat(0.0);
    let denom = nx * dx + ny * dy + nz * dz;
    let t = (nx * (px - ox) + ny * (py - oy) + nz * (pz - oz)) / denom;
    // A zero denominator gives an infinite or NaN `t`, which fails here.
    let ahead = L::bits(t.gt(zero) & t.lt(L::splat(t_max))) & lanes;
    if ahead == 0 {
        return None;
    }
    let (qx, qy, qz) = ((ox + dx * t) - px, (oy + dy * t) - py, (oz + dz * t) - pz);
    let [ux, uy, uz] = ld(&g.du);
    let [vx, vy, vz] = ld(&g.dv);
    // u = du · q, v = dv · q, as glam's dot products.
    let u = ux * qx + uy * qy + uz * qz;
    let v = vx * qx + vy * qy + vz * qz;
    let one = L::splat(1.0);
    let corner = L::bits(u.ge(zero) & v.ge(zero));
    let tri = (g.triangle >> s) & ((1 << N) - 1);
    let mut inside = 0;
    if tri != lanes {
        inside |= L::bits(u.le(one) & v.le(one)) & !tri;
    }
    if tri != 0 {
        inside |= L::bits((u + v).le(one)) & tri;
    }
    let mask = inside & corner & ahead;
    (mask != 0).then_some(Lanehits { mask, t, u, v })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Cuboid, Quad, ShapeOps};
    use crate::testing::Lcg;

    /// Twelve quads and three boxes (30 faces, four groups, the last one
    /// partly used), the boxes
    /// turned and stretched.
    fn objects(rng: &mut Lcg) -> Vec<(Shape, Transform)> {
        let mut out = Vec::new();
        for i in 0..15 {
            let c = rng.v() * 3.0;
            if i % 5 == 4 {
                let e = rng.v().abs() + Vec3::splat(0.2);
                let t = Transform::rotate(rng.v(), 40.0 * rng.signed())
                    .unwrap()
                    .then(Transform::scale(Vec3::new(1.0, 1.5, 0.7)).unwrap())
                    .then(Transform::translate(c));
                out.push((Shape::Cuboid(Cuboid { min: -e, max: e }), t));
            } else {
                let q = Quad { origin: c, edge_u: rng.v() * 2.0, edge_v: rng.v() * 2.0 };
                out.push((Shape::Quad(q), Transform::IDENTITY));
            }
        }
        out
    }

    fn scalar(objs: &[(Shape, Transform)], ray: &Ray, t_max: f32) -> Option<(u32, RawHit)> {
        let mut best = None;
        let mut t_max = t_max;
        for (i, (shape, tr)) in objs.iter().enumerate() {
            let local = if tr.is_identity() { *ray } else { tr.ray_to_object(ray) };
            let h = match shape {
                Shape::Quad(q) => q.hit(&local, t_max),
                Shape::Cuboid(c) => c.hit(&local, t_max),
                _ => unreachable!(),
            };
            if let Some(h) = h {
                t_max = h.t;
                best = Some((i as u32, h));
            }
        }
        best
    }

    fn check<L: Lanes<N>, const N: usize>() {
        let mut rng = Lcg(21);
        let objs = objects(&mut rng);
        let mut set = FaceSet::default();
        for (i, (shape, tr)) in objs.iter().enumerate() {
            // Every third object casts no shadow.
            set.push(i as u32, &faces(shape, tr).unwrap(), i % 3 != 0);
        }
        assert_eq!(set.groups.len(), 4);
        let (mut quads, mut boxes) = (0, 0);
        for i in 0..20_000 {
            let ray = Ray::new(rng.v() * 5.0, rng.v());
            let t_max = if i % 3 == 0 { 4.0 } else { f32::INFINITY };
            let want = scalar(&objs, &ray, t_max);
            let got = set.closest_with::<L, N>(&ray, t_max);
            match (want, got) {
                (None, None) => {}
                (Some((wo, wh)), Some((go, gh))) if matches!(objs[wo as usize].0, Shape::Quad(_)) => {
                    // Quads: the same bits.
                    assert_eq!((wo, wh.t.to_bits(), wh.b), (go, gh.t.to_bits(), gh.b), "ray {i}");
                    quads += 1;
                }
                (Some((wo, wh)), Some((go, gh))) => {
                    // Boxes: the same face, the point to rounding at the
                    // scene's scale (the world-space test and the object-space
                    // slab test round differently).
                    assert_eq!((wo, wh.prim), (go, gh.prim), "ray {i}");
                    let scale = 1.0 + ray.origin.abs().max_element() + ray.at(wh.t).abs().max_element();
                    let gap = (wh.t - gh.t).abs() * ray.dir.length();
                    assert!(gap <= 1e-5 * scale, "ray {i}: {} against {}", gh.t, wh.t);
                    boxes += 1;
                }
                (w, g) => panic!("ray {i}: the objects' own tests give {w:?}, the set {g:?}"),
            }
            let shadow = objs.iter().enumerate().filter(|(k, _)| k % 3 != 0).any(|(_, (shape, tr))| {
                let local = if tr.is_identity() { ray } else { tr.ray_to_object(&ray) };
                shape.hit(&[], &local, t_max).is_some()
            });
            assert_eq!(set.occluded_with::<L, N>(&ray, t_max), shadow, "ray {i}");
        }
        assert!(quads > 1000 && boxes > 500, "{quads} quad hits, {boxes} box hits");
    }

    #[test]
    fn four_lanes_match_the_objects_own_tests() {
        check::<Vec4, 4>();
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn eight_lanes_match_the_objects_own_tests() {
        if !crate::accel::avx2() {
            eprintln!("this CPU has no AVX2: nothing to compare");
            return;
        }
        check::<crate::simd::F32x8, 8>();
    }

    /// Two small meshes of random triangles, one of them turned and moved:
    /// the set's half-parallelogram test finds what the meshes' own
    /// watertight tests find, to rounding.
    fn check_triangles<L: Lanes<N>, const N: usize>() {
        let mut rng = Lcg(5);
        let mesh = |rng: &mut Lcg| {
            let p: Vec<Vec3> = (0..30).map(|_| rng.v() * 3.0).collect();
            let idx = (0..10).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect();
            TriangleMesh::new(p, None, None, idx).unwrap()
        };
        let meshes = vec![mesh(&mut rng), mesh(&mut rng)];
        let transforms = [
            Transform::IDENTITY,
            Transform::rotate(Vec3::new(1.0, 2.0, 0.5), 30.0).unwrap().then(Transform::translate(Vec3::X)),
        ];
        let mut set = FaceSet::default();
        for (i, t) in transforms.iter().enumerate() {
            let shape = Shape::Mesh(crate::shape::MeshId(i as u32));
            let tris = mesh_triangles(&shape, t, &meshes, 64).unwrap();
            set.push_triangles(i as u32, &tris, true);
        }
        assert!(mesh_triangles(&Shape::Mesh(crate::shape::MeshId(0)), &transforms[0], &meshes, 9).is_none());
        let mut hits = 0;
        for i in 0..20_000 {
            let ray = Ray::new(rng.v() * 5.0, rng.v());
            let want = (0..2)
                .filter_map(|m| {
                    let local = transforms[m].ray_to_object(&ray);
                    meshes[m].hit_leaf(&local, f32::INFINITY).map(|h| (m as u32, h))
                })
                .min_by(|a, b| a.1.t.total_cmp(&b.1.t));
            let got = set.closest_with::<L, N>(&ray, f32::INFINITY);
            match (want, got) {
                (None, None) => {}
                (Some((wm, wh)), Some((gm, gh))) => {
                    assert_eq!((wm, wh.prim), (gm, gh.prim), "ray {i}");
                    assert!((wh.t - gh.t).abs() <= 1e-4 * wh.t.max(1.0), "ray {i}: t {} vs {}", gh.t, wh.t);
                    assert!((wh.b - gh.b).abs().max_element() < 1e-4, "ray {i}: b {} vs {}", gh.b, wh.b);
                    hits += 1;
                }
                // A ray grazing an edge may be found by one test and not the other.
                (w, g) => {
                    let h = w.or(g).unwrap().1;
                    let edge = h.b.x.min(h.b.y).min(1.0 - h.b.x - h.b.y);
                    assert!(edge < 1e-4, "ray {i}: the meshes give {w:?}, the set {g:?}");
                }
            }
            assert_eq!(set.occluded_with::<L, N>(&ray, f32::INFINITY), got.is_some(), "ray {i}");
        }
        assert!(hits > 1000, "{hits} hits");
    }

    #[test]
    fn four_lanes_find_what_the_meshes_find() {
        check_triangles::<Vec4, 4>();
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn eight_lanes_find_what_the_meshes_find() {
        if !crate::accel::avx2() {
            eprintln!("this CPU has no AVX2: nothing to compare");
            return;
        }
        check_triangles::<crate::simd::F32x8, 8>();
    }
}
