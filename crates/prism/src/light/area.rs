//! Area lights: an emissive object's surface, sampled uniformly by area
//! (triangles, quads, boxes, meshes) or by solid angle (spheres seen from
//! outside).

use super::distribution::Distribution1D;
use crate::math::{Color, Transform, Vec2, Vec3, basis};
use crate::sampler::{square_to_cone, square_to_sphere, square_to_triangle};
use crate::shape::{Quad, Shape, TriangleMesh};

/// The world-space surface of an area light.
#[derive(Clone, Debug, PartialEq)]
pub enum AreaShape {
    /// Triangles with their unit front-side normals, picked by area.
    Triangles {
        /// Vertices.
        tris: Vec<[Vec3; 3]>,
        /// Unit normals on the surface's front side (the side `Hit::n` points to).
        normals: Vec<Vec3>,
        /// Chooses a triangle in proportion to its area.
        pick: Distribution1D,
        /// Each triangle's vertex uvs, for a textured light.
        uvs: Option<Vec<[Vec2; 3]>>,
        /// Total area.
        area: f32,
    },
    /// A parallelogram `origin + u·edge_u + v·edge_v`, sampled by mapping the
    /// unit square onto it (no triangle to pick, no warp).
    Parallelogram {
        /// One corner.
        origin: Vec3,
        /// First edge.
        edge_u: Vec3,
        /// Second edge.
        edge_v: Vec3,
        /// Unit normal on the front side.
        normal: Vec3,
        /// Area.
        area: f32,
    },
    /// A disk or annulus `center + ρ·(cos φ·axis_x + sin φ·axis_y)`,
    /// `inner ≤ ρ ≤ 1`, sampled uniformly by area (an affine map scales a
    /// plane's areas evenly).
    Disk {
        /// Centre.
        center: Vec3,
        /// The world image of the object's x axis times the radius.
        axis_x: Vec3,
        /// The same of the y axis.
        axis_y: Vec3,
        /// Inner radius over the outer.
        inner: f32,
        /// Unit normal on the front side.
        normal: Vec3,
        /// Area.
        area: f32,
    },
    /// An open cylinder `base + cos φ·axis_x + sin φ·axis_y + h·axis_z`,
    /// `h ∈ [0, 1]`, with `axis_x`, `axis_y` perpendicular and of equal length
    /// (its transform is a similarity across the axis), sampled uniformly by
    /// area.
    Cylinder {
        /// The centre of the lower end.
        base: Vec3,
        /// The radius along the object's x axis.
        axis_x: Vec3,
        /// The radius along its y axis.
        axis_y: Vec3,
        /// From the lower end to the upper.
        axis_z: Vec3,
        /// Normals point away from the axis, as its hits' do (else towards
        /// it: a flipped object).
        outward: bool,
        /// Area.
        area: f32,
    },
    /// A sphere (its transform is a similarity).
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
        /// Normals point towards the centre (a flipped object).
        inward: bool,
    },
}

/// Why a shape cannot emit light.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AreaLightError {
    /// Infinite planes have no finite area.
    #[error("an infinite plane cannot be an area light (use a quad)")]
    Unbounded,
    /// A sphere under a non-uniform scale or shear (an ellipsoid).
    #[error("an emissive sphere must not be scaled non-uniformly (its transform must keep it a sphere)")]
    Ellipsoid,
    /// A cylinder whose cross-section a transform makes an ellipse.
    #[error(
        "an emissive cylinder must not be scaled non-uniformly across its axis (its cross-section must stay a circle)"
    )]
    EllipticCylinder,
    /// No area at all.
    #[error("the emissive shape has zero area")]
    ZeroArea,
    /// A textured emission on a shape whose sampled points have no uvs.
    #[error("a textured emission needs a mesh with uvs or a quad")]
    Untextured,
    /// An emitter's varying alpha coverage on a shape whose sampled points have no uvs.
    #[error("an emitter's varying alpha coverage needs a mesh with uvs or a quad")]
    Uncovered,
}

/// A sampled point on a light, as seen from a reference point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightPoint {
    /// The point.
    pub p: Vec3,
    /// Unit front-side normal there.
    pub n: Vec3,
    /// Density of the direction from the reference point, per steradian.
    pub pdf: f32,
    /// Unit direction from the reference point to `p`.
    pub wi: Vec3,
    /// Distance from the reference point to `p`.
    pub dist: f32,
    /// The surface's uv at `p` where a textured light needs it (a mesh's
    /// interpolated uvs, a parallelogram's own), else zero.
    pub uv: Vec2,
}

/// Point `p` (normal `n`) of a surface of area `area` chosen uniformly by
/// area, seen from `r`: its solid-angle density `d² / (|cos| · area)`; `None`
/// when the surface is seen edge-on or `p` is `r`.
#[inline]
fn by_area(p: Vec3, n: Vec3, r: Vec3, area: f32) -> Option<LightPoint> {
    let d = p - r;
    let dist2 = d.length_squared();
    let dist = dist2.sqrt();
    let cos = (n.dot(d) / dist).abs();
    if !(cos > 0.0 && dist2 > 0.0) {
        return None;
    }
    Some(LightPoint { p, n, pdf: dist2 / (cos * area), wi: d / dist, dist, uv: Vec2::ZERO })
}

/// Density of a direction chosen uniformly in a cone of half-angle `acos(cos_max)`.
#[inline]
fn cone_pdf(cos_max: f32) -> f32 {
    1.0 / (2.0 * std::f32::consts::PI * (1.0 - cos_max)).max(f32::MIN_POSITIVE)
}

/// An emissive surface.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// Index of the object in [`crate::Scene::objects`].
    pub object: u32,
    /// Where it is.
    pub shape: AreaShape,
    /// Emitted radiance.
    pub radiance: Color,
    /// Emits from both sides (else only towards its front normal).
    pub two_sided: bool,
    /// A texture that multiplies `radiance` over the surface, read by uv
    /// ([`AreaLight::textured`]).
    pub texture: Option<crate::texture::TextureId>,
    /// The texture's mean over the surface (white when untextured): what
    /// the light's power for its selection assumes.
    pub texture_mean: Color,
    /// The alpha coverage of its material ([`AreaLight::covered`]): a
    /// sampled point emits by its expected presence there.
    pub coverage: Option<crate::material::Alpha>,
}

impl AreaLight {
    /// The area light of `shape` placed by `tr`.
    pub fn new(
        object: u32,
        shape: &Shape,
        tr: &Transform,
        meshes: &[TriangleMesh],
        radiance: Color,
        two_sided: bool,
    ) -> Result<Self, AreaLightError> {
        let mut local: Vec<([Vec3; 3], Vec3)> = Vec::new();
        match shape {
            Shape::Plane(_) => return Err(AreaLightError::Unbounded),
            Shape::Sphere(s) => {
                let c = tr.point(s.center);
                let axes = [Vec3::X, Vec3::Y, Vec3::Z].map(|a| tr.vector(a * s.radius));
                let r = axes.map(|a| a.length());
                let ortho = axes[0].dot(axes[1]).abs() + axes[1].dot(axes[2]).abs() + axes[0].dot(axes[2]).abs();
                let scale = r[0].max(r[1]).max(r[2]);
                if (r[0] - r[1]).abs().max((r[1] - r[2]).abs()) > 1e-4 * scale || ortho > 1e-4 * scale * scale {
                    return Err(AreaLightError::Ellipsoid);
                }
                if !(scale > 0.0) {
                    return Err(AreaLightError::ZeroArea);
                }
                return Ok(Self {
                    object,
                    shape: AreaShape::Sphere { center: c, radius: (r[0] + r[1] + r[2]) / 3.0, inward: false },
                    radiance,
                    two_sided,
                    texture: None,
                    texture_mean: Color::ONE,
                    coverage: None,
                });
            }
            Shape::Quad(q) => {
                let Quad { origin, edge_u, edge_v } = q.transformed(tr);
                let area = edge_u.cross(edge_v).length();
                if !(area > 0.0 && area.is_finite()) {
                    return Err(AreaLightError::ZeroArea);
                }
                let normal = tr.normal(q.edge_u.cross(q.edge_v)).try_normalize().unwrap_or(Vec3::Z);
                return Ok(Self {
                    object,
                    shape: AreaShape::Parallelogram { origin, edge_u, edge_v, normal, area },
                    radiance,
                    two_sided,
                    texture: None,
                    texture_mean: Color::ONE,
                    coverage: None,
                });
            }
            Shape::Disk(d) => {
                let (axis_x, axis_y) = (tr.vector(Vec3::X * d.radius), tr.vector(Vec3::Y * d.radius));
                let inner = d.inner_radius / d.radius;
                let area = std::f32::consts::PI * (1.0 - inner * inner) * axis_x.cross(axis_y).length();
                if !(area > 0.0 && area.is_finite()) {
                    return Err(AreaLightError::ZeroArea);
                }
                let normal = tr.normal(Vec3::Z).try_normalize().unwrap_or(Vec3::Z);
                let center = tr.point(Vec3::ZERO);
                return Ok(Self {
                    object,
                    shape: AreaShape::Disk { center, axis_x, axis_y, inner, normal, area },
                    radiance,
                    two_sided,
                    texture: None,
                    texture_mean: Color::ONE,
                    coverage: None,
                });
            }
            Shape::Cylinder(c) => {
                let (axis_x, axis_y) = (tr.vector(Vec3::X * c.radius), tr.vector(Vec3::Y * c.radius));
                let axis_z = tr.vector(Vec3::Z * (c.z_max - c.z_min));
                let (rx, ry) = (axis_x.length(), axis_y.length());
                let scale = rx.max(ry);
                if (rx - ry).abs() > 1e-4 * scale
                    || axis_x.dot(axis_y).abs() > 1e-4 * scale * scale
                    || axis_x.dot(axis_z).abs() + axis_y.dot(axis_z).abs() > 1e-4 * scale * axis_z.length()
                {
                    return Err(AreaLightError::EllipticCylinder);
                }
                let area = std::f32::consts::TAU * 0.5 * (rx + ry) * axis_z.length();
                if !(area > 0.0 && area.is_finite()) {
                    return Err(AreaLightError::ZeroArea);
                }
                // A hit's normal is the transformed outward one, which a
                // mirroring transform keeps outward.
                let base = tr.point(Vec3::new(0.0, 0.0, c.z_min));
                return Ok(Self {
                    object,
                    shape: AreaShape::Cylinder { base, axis_x, axis_y, axis_z, outward: true, area },
                    radiance,
                    two_sided,
                    texture: None,
                    texture_mean: Color::ONE,
                    coverage: None,
                });
            }
            Shape::Triangle(t) => local.push((t.p, (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]))),
            Shape::Cuboid(b) => {
                let corner = |x: bool, y: bool, z: bool| {
                    Vec3::new(
                        if x { b.max.x } else { b.min.x },
                        if y { b.max.y } else { b.min.y },
                        if z { b.max.z } else { b.min.z },
                    )
                };
                for axis in 0..3 {
                    for hi in [false, true] {
                        let mut n = Vec3::ZERO;
                        n[axis] = if hi { 1.0 } else { -1.0 };
                        // The face's corners in order around it.
                        let at = |i: u32| {
                            let (s, t) = (i == 1 || i == 2, i >= 2);
                            match axis {
                                0 => corner(hi, s, t),
                                1 => corner(t, hi, s),
                                _ => corner(s, t, hi),
                            }
                        };
                        let [a, b2, c, d] = [0, 1, 2, 3].map(at);
                        local.push(([a, b2, c], n));
                        local.push(([a, c, d], n));
                    }
                }
            }
            Shape::Mesh(id) => {
                for t in meshes[id.0 as usize].triangles() {
                    local.push((t, (t[1] - t[0]).cross(t[2] - t[0])));
                }
            }
        }
        let mut tris = Vec::with_capacity(local.len());
        let mut normals = Vec::with_capacity(local.len());
        let mut areas = Vec::with_capacity(local.len());
        for (t, n) in local {
            let w = t.map(|p| tr.point(p));
            tris.push(w);
            normals.push(tr.normal(n).try_normalize().unwrap_or(Vec3::Z));
            areas.push(0.5 * (w[1] - w[0]).cross(w[2] - w[0]).length());
        }
        let area: f32 = areas.iter().map(|&a| a as f64).sum::<f64>() as f32;
        if !(area > 0.0 && area.is_finite()) {
            return Err(AreaLightError::ZeroArea);
        }
        Ok(Self {
            object,
            shape: AreaShape::Triangles { tris, normals, pick: Distribution1D::new(&areas), uvs: None, area },
            radiance,
            two_sided,
            texture: None,
            texture_mean: Color::ONE,
            coverage: None,
        })
    }

    /// The light with its radiance multiplied by `texture`, whose mean over
    /// the surface is `mean`: read at the uvs of a mesh's triangles (`uvs`,
    /// in the order of [`TriangleMesh::triangles`]) or of a parallelogram.
    /// Other shapes have no uvs a point sampled on them could be read at.
    pub fn textured(
        mut self,
        texture: crate::texture::TextureId,
        mean: Color,
        uvs: Option<Vec<[Vec2; 3]>>,
    ) -> Result<Self, AreaLightError> {
        match (&mut self.shape, uvs) {
            (AreaShape::Triangles { tris, uvs: slot, .. }, Some(uvs)) if uvs.len() == tris.len() => *slot = Some(uvs),
            (AreaShape::Parallelogram { .. }, _) => {}
            _ => return Err(AreaLightError::Untextured),
        }
        self.texture = Some(texture);
        self.texture_mean = mean;
        Ok(self)
    }

    /// The light with the alpha coverage `alpha` of its material: a light
    /// sample emits by the coverage's expected presence at its point (so a
    /// cut-out part emits nothing), read at the uvs of a mesh's triangles
    /// (`uvs`, as for [`AreaLight::textured`]) or of a parallelogram where
    /// the coverage `varies` (a constant is read anywhere). Its radiance
    /// stays the radiance where the surface is there: a ray that meets the
    /// surface has passed its coverage test. The selection power leaves
    /// coverage out.
    pub fn covered(
        mut self,
        alpha: crate::material::Alpha,
        varies: bool,
        uvs: Option<Vec<[Vec2; 3]>>,
    ) -> Result<Self, AreaLightError> {
        if varies {
            match (&mut self.shape, uvs) {
                (AreaShape::Triangles { uvs: Some(_), .. } | AreaShape::Parallelogram { .. }, _) => {}
                (AreaShape::Triangles { tris, uvs: slot, .. }, Some(uvs)) if uvs.len() == tris.len() => {
                    *slot = Some(uvs)
                }
                _ => return Err(AreaLightError::Uncovered),
            }
        }
        self.coverage = Some(alpha);
        Ok(self)
    }

    /// The same light with its front side the other way (an object with
    /// [`crate::Object::flip_normals`]): every normal negated.
    pub fn flipped(mut self) -> Self {
        match &mut self.shape {
            AreaShape::Triangles { normals, .. } => normals.iter_mut().for_each(|n| *n = -*n),
            AreaShape::Parallelogram { normal, .. } | AreaShape::Disk { normal, .. } => *normal = -*normal,
            AreaShape::Cylinder { outward, .. } => *outward = !*outward,
            AreaShape::Sphere { inward, .. } => *inward = !*inward,
        }
        self
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        match &self.shape {
            AreaShape::Triangles { area, .. }
            | AreaShape::Parallelogram { area, .. }
            | AreaShape::Disk { area, .. }
            | AreaShape::Cylinder { area, .. } => *area,
            AreaShape::Sphere { radius, .. } => 4.0 * std::f32::consts::PI * radius * radius,
        }
    }

    /// Emitted power's luminance-like weight: `π · area · max(L)` (twice for
    /// two-sided; a textured light's `L` times its texture's mean).
    pub fn power(&self) -> f32 {
        let radiance = (self.radiance * self.texture_mean).max_element();
        std::f32::consts::PI * self.area() * radiance * if self.two_sided { 2.0 } else { 1.0 }
    }

    /// Radiance leaving the light at a point with front normal `n` in direction
    /// `w` (unit, away from the light).
    #[inline]
    pub fn radiance_towards(&self, n: Vec3, w: Vec3) -> Color {
        if self.two_sided || n.dot(w) > 0.0 { self.radiance } else { Color::ZERO }
    }

    /// A point on the light for shading point `r`, with its solid-angle density.
    pub fn sample(&self, r: Vec3, u_pick: f32, u: Vec2) -> Option<LightPoint> {
        match &self.shape {
            AreaShape::Triangles { tris, normals, pick, uvs, area } => {
                let (i, _) = pick.sample_discrete(u_pick);
                let b = square_to_triangle(u);
                let [a, b1, c] = tris[i];
                let mut s = by_area(a + b.x * (b1 - a) + b.y * (c - a), normals[i], r, *area)?;
                if let Some(uvs) = uvs {
                    let [t0, t1, t2] = uvs[i];
                    s.uv = t0 + b.x * (t1 - t0) + b.y * (t2 - t0);
                }
                Some(s)
            }
            AreaShape::Parallelogram { origin, edge_u, edge_v, normal, area } => {
                let s = by_area(*origin + u.x * *edge_u + u.y * *edge_v, *normal, r, *area)?;
                Some(LightPoint { uv: u, ..s })
            }
            AreaShape::Disk { center, axis_x, axis_y, inner, normal, area } => {
                // Uniform by area over the annulus: ρ² uniform in [inner², 1].
                let rho = (inner * inner + u.x * (1.0 - inner * inner)).sqrt();
                let (sin, cos) = (std::f32::consts::TAU * u.y).sin_cos();
                by_area(*center + rho * (cos * *axis_x + sin * *axis_y), *normal, r, *area)
            }
            AreaShape::Cylinder { base, axis_x, axis_y, axis_z, outward, area } => {
                let (sin, cos) = (std::f32::consts::TAU * u.x).sin_cos();
                let radial = cos * *axis_x + sin * *axis_y;
                let n = radial.normalize();
                by_area(*base + radial + u.y * *axis_z, if *outward { n } else { -n }, r, *area)
            }
            &AreaShape::Sphere { center, radius, inward } => {
                let side = if inward { -1.0 } else { 1.0 };
                let d = center - r;
                let dist2 = d.length_squared();
                if dist2 <= radius * radius * 1.0001 {
                    // Inside (or on) the sphere: uniform by area.
                    let n = square_to_sphere(u);
                    return by_area(center + radius * n, side * n, r, self.area());
                }
                let dist = dist2.sqrt();
                let sin2_max = radius * radius / dist2;
                let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
                let z = d / dist;
                let (x, y) = basis(z);
                let l = square_to_cone(u, cos_max);
                let dir = (l.x * x + l.y * y + l.z * z).normalize();
                // The nearer intersection of the ray r + t·dir with the sphere.
                let b = dir.dot(d);
                let disc = (b * b - (dist2 - radius * radius)).max(0.0);
                let t = b - disc.sqrt();
                let p = r + t * dir;
                let n = side * (p - center).normalize();
                let w = p - r;
                let dist = w.length();
                Some(LightPoint { p, n, pdf: cone_pdf(cos_max), wi: w / dist, dist, uv: Vec2::ZERO })
            }
        }
    }

    /// Solid-angle density of [`AreaLight::sample`] producing point `p` (normal `n`) from `r`.
    pub fn pdf(&self, r: Vec3, p: Vec3, n: Vec3) -> f32 {
        match &self.shape {
            AreaShape::Triangles { area, .. }
            | AreaShape::Parallelogram { area, .. }
            | AreaShape::Disk { area, .. }
            | AreaShape::Cylinder { area, .. } => by_area(p, n, r, *area).map_or(0.0, |l| l.pdf),
            &AreaShape::Sphere { center, radius, .. } => {
                let dist2 = (center - r).length_squared();
                if dist2 <= radius * radius * 1.0001 {
                    return by_area(p, n, r, self.area()).map_or(0.0, |l| l.pdf);
                }
                cone_pdf((1.0 - radius * radius / dist2).max(0.0).sqrt())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Rng;
    use crate::shape::{Cuboid, Quad, Sphere};

    /// E[1/pdf] over samples = the solid angle the light subtends.
    fn solid_angle(l: &AreaLight, r: Vec3, n: usize) -> f64 {
        let mut rng = Rng::for_sample(4, 5, 6);
        let mut sum = 0.0;
        for _ in 0..n {
            if let Some(s) = l.sample(r, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32())) {
                sum += 1.0 / s.pdf as f64;
                let back = l.pdf(r, s.p, s.n);
                assert!((back - s.pdf).abs() <= 1e-3 * s.pdf, "{back} vs {}", s.pdf);
            }
        }
        sum / n as f64
    }

    #[test]
    fn sphere_sampling_covers_its_cone() {
        let s = Shape::Sphere(Sphere { center: Vec3::ZERO, radius: 1.0 });
        let l = AreaLight::new(0, &s, &Transform::translate(Vec3::new(0.0, 0.0, -4.0)), &[], Vec3::ONE, false).unwrap();
        let expect = 2.0 * std::f64::consts::PI * (1.0 - (1.0f64 - 1.0 / 16.0).sqrt());
        let got = solid_angle(&l, Vec3::ZERO, 20_000);
        assert!((got - expect).abs() < 1e-4, "{got} vs {expect}");
        let scaled = Transform::scale(Vec3::new(1.0, 2.0, 1.0)).unwrap();
        assert_eq!(AreaLight::new(0, &s, &scaled, &[], Vec3::ONE, false), Err(AreaLightError::Ellipsoid));
    }

    /// A textured light's samples carry the uv of the point they land on:
    /// the uv a ray to that point finds there (a mesh's in the order its
    /// triangles were given to the light, a quad's own).
    #[test]
    fn textured_samples_carry_the_uv_of_their_point() {
        let positions = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(0.0, 1.5, 0.0),
        ];
        let uvs = vec![Vec2::new(0.1, 0.2), Vec2::new(0.9, 0.1), Vec2::new(0.8, 0.7), Vec2::new(0.3, 0.95)];
        let mesh = TriangleMesh::new(positions, None, Some(uvs), vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        let meshes = [mesh];
        let shape = Shape::Mesh(crate::shape::MeshId(0));
        let tr = Transform::translate(Vec3::new(0.0, 0.0, -2.0));
        let light = AreaLight::new(0, &shape, &tr, &meshes, Vec3::ONE, true)
            .unwrap()
            .textured(crate::texture::TextureId(0), Vec3::splat(0.5), meshes[0].leaf_uvs())
            .unwrap();
        let quad = Shape::Quad(Quad { origin: Vec3::new(-1.0, -1.0, -3.0), edge_u: Vec3::X * 2.0, edge_v: Vec3::Y });
        let quad_light = AreaLight::new(1, &quad, &Transform::IDENTITY, &[], Vec3::ONE, true)
            .unwrap()
            .textured(crate::texture::TextureId(0), Vec3::ONE, None)
            .unwrap();
        let mut rng = Rng::for_sample(8, 0, 0);
        let r = Vec3::new(0.5, 0.5, 1.0);
        for _ in 0..500 {
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            let s = light.sample(r, rng.next_f32(), u).unwrap();
            let ray = crate::math::Ray::new(r - tr.point(Vec3::ZERO), s.wi);
            let hit = meshes[0].intersect(&ray, f32::INFINITY).expect("the sampled point is on the mesh");
            assert!((hit.uv - s.uv).abs().max_element() < 1e-4, "{} vs {}", hit.uv, s.uv);
            let q = quad_light.sample(r, rng.next_f32(), u).unwrap();
            let at = q.p - Vec3::new(-1.0, -1.0, -3.0);
            assert!((Vec2::new(at.x / 2.0, at.y) - q.uv).abs().max_element() < 1e-5, "{at} vs {}", q.uv);
        }
        assert_eq!(light.power(), 0.5 * std::f32::consts::PI * light.area() * 2.0);
        // A sphere's sampled points have no uvs: a textured sphere light is refused.
        let sphere = Shape::Sphere(Sphere { center: Vec3::ZERO, radius: 1.0 });
        let l = AreaLight::new(0, &sphere, &Transform::IDENTITY, &[], Vec3::ONE, false).unwrap();
        assert_eq!(l.textured(crate::texture::TextureId(0), Vec3::ONE, None), Err(AreaLightError::Untextured));
    }

    #[test]
    fn quad_solid_angle_matches_the_closed_form() {
        // A unit square at distance 1 centred on the axis subtends 4·asin(1/(2·sqrt(1.25)))².. use the
        // closed form for a rectangle: Ω = 4·atan(ab / (2d·sqrt(4d² + a² + b²))) with a = b = 1, d = 1.
        let q = Shape::Quad(Quad { origin: Vec3::new(-0.5, -0.5, -1.0), edge_u: Vec3::X, edge_v: Vec3::Y });
        let l = AreaLight::new(0, &q, &Transform::IDENTITY, &[], Vec3::ONE, false).unwrap();
        let expect = 4.0 * (1.0f64 / (2.0 * (6.0f64).sqrt())).atan();
        let got = solid_angle(&l, Vec3::ZERO, 200_000);
        assert!((got - expect).abs() < 3e-3 * expect, "{got} vs {expect}");
        // The front side faces +z (edge_u × edge_v): the origin sees its back.
        assert_eq!(l.radiance_towards(Vec3::Z, -Vec3::Z), Vec3::ZERO);
        assert_eq!(l.radiance_towards(Vec3::Z, Vec3::Z), Vec3::ONE);
    }

    #[test]
    fn mesh_lights_cover_every_triangle() {
        // 5 triangles of area 1 each (not a multiple of the mesh's packets of 4).
        let positions: Vec<Vec3> = (0..7).map(|i| Vec3::new(i as f32, (i % 2) as f32, 0.0)).collect();
        let tris: Vec<[u32; 3]> = (0..5).map(|i| [i, i + 1, i + 2]).collect();
        let mesh = TriangleMesh::new(positions, None, None, tris).unwrap();
        let l =
            AreaLight::new(0, &Shape::Mesh(crate::MeshId(0)), &Transform::IDENTITY, &[mesh], Vec3::ONE, false).unwrap();
        assert!((l.area() - 5.0).abs() < 1e-5, "{}", l.area());
    }

    #[test]
    fn box_area_and_outward_normals() {
        let b = Shape::Cuboid(Cuboid { min: Vec3::ZERO, max: Vec3::new(1.0, 2.0, 3.0) });
        let l = AreaLight::new(0, &b, &Transform::translate(Vec3::ONE), &[], Vec3::ONE, false).unwrap();
        assert!((l.area() - 22.0).abs() < 1e-4);
        let AreaShape::Triangles { tris, normals, .. } = &l.shape else { panic!("box is triangles") };
        let centre = Vec3::new(1.5, 2.0, 2.5);
        for (t, n) in tris.iter().zip(normals) {
            let c = (t[0] + t[1] + t[2]) / 3.0;
            assert!((c - centre).dot(*n) > 0.0, "inward normal {n} at {c}");
        }
    }

    #[test]
    fn disk_and_annulus_solid_angles_match_the_closed_form() {
        // A disk of radius R at height h on its axis subtends 2π(1 − h/√(h² + R²));
        // an annulus the difference of two.
        let cap = |h: f64, r: f64| 2.0 * std::f64::consts::PI * (1.0 - h / (h * h + r * r).sqrt());
        let tr = Transform::rotate(Vec3::X, 90.0).unwrap().then(Transform::translate(Vec3::new(0.0, -2.0, 0.0)));
        for (inner, expect) in [(0.0f32, cap(2.0, 1.5)), (0.5, cap(2.0, 1.5) - cap(2.0, 0.5))] {
            let d = Shape::Disk(crate::shape::Disk { radius: 1.5, inner_radius: inner });
            let l = AreaLight::new(0, &d, &tr, &[], Vec3::ONE, false).unwrap();
            let got = solid_angle(&l, Vec3::ZERO, 100_000);
            assert!((got - expect).abs() < 3e-3 * expect, "inner {inner}: {got} vs {expect}");
            let area = std::f64::consts::PI * (1.5f64 * 1.5 - f64::from(inner * inner));
            assert!((f64::from(l.area()) - area).abs() < 1e-4 * area);
        }
    }

    #[test]
    fn cylinder_lights_are_sampled_by_area() {
        let c = Shape::Cylinder(crate::shape::Cylinder { radius: 0.5, z_min: -1.0, z_max: 1.0 });
        let tr =
            Transform::scale(Vec3::new(2.0, 2.0, 3.0)).unwrap().then(Transform::translate(Vec3::new(4.0, 0.0, 0.0)));
        let l = AreaLight::new(0, &c, &tr, &[], Vec3::ONE, false).unwrap();
        // Radius 1, length 6.
        assert!((l.area() - 12.0 * std::f32::consts::PI).abs() < 1e-3, "{}", l.area());
        // A long tube seen from its side, near its middle: the solid angle
        // against a brute-force sum over a fine grid of the tube's surface.
        let r = Vec3::ZERO;
        let (nphi, nz) = (2000, 600);
        let mut expect = 0.0f64;
        for i in 0..nphi {
            for j in 0..nz {
                let phi = std::f64::consts::TAU * (i as f64 + 0.5) / nphi as f64;
                let z = -3.0 + 6.0 * (j as f64 + 0.5) / nz as f64;
                let p = [4.0 + phi.cos(), phi.sin(), z];
                let d2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
                let cos = -(phi.cos() * p[0] + phi.sin() * p[1]) / d2.sqrt();
                // Only the near half faces the point; the far half hides behind it.
                if cos > 0.0 {
                    expect += cos / d2 * (std::f64::consts::TAU / nphi as f64) * (6.0 / nz as f64);
                }
            }
        }
        // Sampling counts both halves (a one-sided cylinder's back is not
        // culled by the sampler): halve by testing the radiance direction.
        let mut rng = Rng::for_sample(9, 9, 9);
        let (n, mut sum) = (200_000, 0.0f64);
        for _ in 0..n {
            if let Some(s) = l.sample(r, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()))
                && l.radiance_towards(s.n, -s.wi) != Color::ZERO
            {
                sum += 1.0 / f64::from(s.pdf);
                assert!((l.pdf(r, s.p, s.n) - s.pdf).abs() <= 1e-3 * s.pdf);
            }
        }
        let got = sum / f64::from(n);
        assert!((got - expect).abs() < 5e-3 * expect, "{got} vs {expect}");
        let squashed = Transform::scale(Vec3::new(1.0, 2.0, 1.0)).unwrap();
        assert_eq!(AreaLight::new(0, &c, &squashed, &[], Vec3::ONE, false), Err(AreaLightError::EllipticCylinder));
    }
}
