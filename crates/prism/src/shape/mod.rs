//! Geometric primitives, each in its own file, intersected in object space.
//!
//! [`Shape`] is a closed enum that forwards to the variants by `match`: no
//! allocation, no vtable. Every shape answers two queries on an object-space
//! ray (whose direction need not be unit length): the closest hit in
//! `(0, t_max)` and its bounds. Hit points are re-projected onto the exact
//! surface so the error of `p` is a few ulps of its magnitude.

mod attribute;
mod cuboid;
mod cylinder;
mod disk;
mod mesh;
mod mesh_leaf;
mod plane;
mod quad;
mod sphere;
mod triangle;

pub use attribute::{AttributeError, AttributeKind, MeshAttribute};
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use disk::Disk;
pub use mesh::{MeshError, MeshId, TriangleMesh};
pub use plane::Plane;
pub use quad::Quad;
pub(crate) use quad::duals as quad_duals;
pub use sphere::Sphere;
pub use triangle::{Triangle, WatertightRay, intersect_triangle};

use crate::math::{Bounds3, Ray, Vec2, Vec3};

/// A hit in object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalHit {
    /// Ray parameter (the same in object and world space).
    pub t: f32,
    /// Hit point on the surface, object space.
    pub p: Vec3,
    /// Geometric normal, object space, outward for closed shapes; not normalised.
    pub n: Vec3,
    /// Shading normal (interpolated vertex normal), object space; equals `n`
    /// where the shape has none.
    pub ns: Vec3,
    /// Surface parameterisation for textures.
    pub uv: Vec2,
    /// Index of the triangle within a mesh, 0 for other shapes.
    pub prim: u32,
}

/// What a traversal keeps of a candidate hit: enough to rebuild the surface
/// point later, once, for the closest hit only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RawHit {
    /// Ray parameter.
    pub t: f32,
    /// Triangle index in a mesh, or a shape's own tag (the face of a box).
    pub prim: u32,
    /// Barycentric or surface coordinates where the shape has them.
    pub b: Vec2,
}

/// The operations every primitive implements.
pub trait ShapeOps {
    /// The closest hit with `0 < t < t_max`: only its distance and what
    /// [`ShapeOps::surface`] needs.
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit>;
    /// The surface at a hit returned by [`ShapeOps::hit`] for the same ray;
    /// `uv` asks for texture coordinates where they are costly to compute.
    fn surface(&self, ray: &Ray, hit: &RawHit, uv: bool) -> LocalHit;
    /// Object-space bounds.
    fn bounds(&self) -> Bounds3;
    /// The closest hit with its surface.
    fn intersect(&self, ray: &Ray, t_max: f32) -> Option<LocalHit> {
        self.hit(ray, t_max).map(|h| self.surface(ray, &h, true))
    }
}

/// Every primitive Prism can render. Meshes are referenced by id so many
/// objects can share one.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
    /// A parallelogram.
    Quad(Quad),
    /// An axis-aligned box (in object space).
    Cuboid(Cuboid),
    /// A single triangle.
    Triangle(Triangle),
    /// A disk (or annulus) in z = 0.
    Disk(Disk),
    /// An open cylinder about the z axis.
    Cylinder(Cylinder),
    /// A triangle mesh stored in [`crate::Scene::meshes`].
    Mesh(MeshId),
}

impl Shape {
    /// The closest hit's distance; `meshes` resolves [`Shape::Mesh`].
    #[inline(always)]
    pub fn hit(&self, meshes: &[TriangleMesh], ray: &Ray, t_max: f32) -> Option<RawHit> {
        match self {
            Shape::Sphere(s) => s.hit(ray, t_max),
            Shape::Plane(s) => s.hit(ray, t_max),
            Shape::Quad(s) => s.hit(ray, t_max),
            Shape::Cuboid(s) => s.hit(ray, t_max),
            Shape::Triangle(s) => s.hit(ray, t_max),
            Shape::Disk(s) => s.hit(ray, t_max),
            Shape::Cylinder(s) => s.hit(ray, t_max),
            Shape::Mesh(id) => meshes[id.0 as usize].hit_leaf(ray, t_max),
        }
    }

    /// The surface at a hit from [`Shape::hit`].
    #[inline]
    pub fn surface(&self, meshes: &[TriangleMesh], ray: &Ray, hit: &RawHit, uv: bool) -> LocalHit {
        match self {
            Shape::Sphere(s) => s.surface(ray, hit, uv),
            Shape::Plane(s) => s.surface(ray, hit, uv),
            Shape::Quad(s) => s.surface(ray, hit, uv),
            Shape::Cuboid(s) => s.surface(ray, hit, uv),
            Shape::Triangle(s) => s.surface(ray, hit, uv),
            Shape::Disk(s) => s.surface(ray, hit, uv),
            Shape::Cylinder(s) => s.surface(ray, hit, uv),
            Shape::Mesh(id) => meshes[id.0 as usize].surface(hit),
        }
    }

    /// `dp/du` and `dp/dv` (object space) at `local`, the surface of `hit`:
    /// the derivatives of the point by the shape's own uv (a sphere's
    /// spherical coordinates, a quad's edges, a triangle's barycentrics, a
    /// mesh's vertex uvs). `None` where they are undefined (a mesh without
    /// uvs or with degenerate ones); zero at a sphere's poles.
    pub fn tangents(&self, meshes: &[TriangleMesh], hit: &RawHit, local: &LocalHit) -> Option<(Vec3, Vec3)> {
        match self {
            Shape::Sphere(s) => {
                // u = φ/2π with φ = atan2(z, x) about +y, v = 1 − θ/π.
                let d = local.p - s.center;
                let n = d / s.radius;
                let sin_theta = (n.x * n.x + n.z * n.z).sqrt();
                let dp_du = 2.0 * std::f32::consts::PI * Vec3::new(-d.z, 0.0, d.x);
                let dp_dv = if sin_theta > 0.0 {
                    let k = std::f32::consts::PI * s.radius;
                    // −π ∂p/∂θ.
                    Vec3::new(-k * n.y * n.x / sin_theta, k * sin_theta, -k * n.y * n.z / sin_theta)
                } else {
                    Vec3::ZERO
                };
                Some((dp_du, dp_dv))
            }
            Shape::Plane(p) => Some(crate::math::basis(p.normal)),
            Shape::Quad(q) => Some((q.edge_u, q.edge_v)),
            Shape::Cuboid(c) => {
                let size = c.max - c.min;
                Some(match hit.prim / 2 {
                    0 => (Vec3::new(0.0, 0.0, size.z), Vec3::new(0.0, size.y, 0.0)),
                    1 => (Vec3::new(size.x, 0.0, 0.0), Vec3::new(0.0, 0.0, size.z)),
                    _ => (Vec3::new(size.x, 0.0, 0.0), Vec3::new(0.0, size.y, 0.0)),
                })
            }
            Shape::Triangle(t) => Some((t.p[1] - t.p[0], t.p[2] - t.p[0])),
            // u = φ/2π about z; a disk's v = (r − ρ)/(r − r_inner), a cylinder's
            // v along z from z_min to z_max.
            Shape::Disk(d) => {
                let (x, y) = (local.p.x, local.p.y);
                let rho = (x * x + y * y).sqrt();
                let dp_du = std::f32::consts::TAU * Vec3::new(-y, x, 0.0);
                let radial = if rho > 0.0 { Vec3::new(x / rho, y / rho, 0.0) } else { Vec3::X };
                Some((dp_du, -(d.radius - d.inner_radius) * radial))
            }
            Shape::Cylinder(c) => Some((
                std::f32::consts::TAU * Vec3::new(-local.p.y, local.p.x, 0.0),
                Vec3::new(0.0, 0.0, c.z_max - c.z_min),
            )),
            Shape::Mesh(id) => meshes[id.0 as usize].tangents(hit),
        }
    }

    /// The closest hit with its surface.
    pub fn intersect(&self, meshes: &[TriangleMesh], ray: &Ray, t_max: f32) -> Option<LocalHit> {
        self.hit(meshes, ray, t_max).map(|h| self.surface(meshes, ray, &h, true))
    }

    /// True when the shape is hit in `(0, t_max)` (may stop at any hit).
    #[inline(always)]
    pub fn occluded(&self, meshes: &[TriangleMesh], ray: &Ray, t_max: f32) -> bool {
        match self {
            Shape::Mesh(id) => meshes[id.0 as usize].occluded(ray, t_max),
            _ => self.hit(meshes, ray, t_max).is_some(),
        }
    }

    /// Object-space bounds (infinite for planes).
    pub fn bounds(&self, meshes: &[TriangleMesh]) -> Bounds3 {
        match self {
            Shape::Sphere(s) => s.bounds(),
            Shape::Plane(s) => s.bounds(),
            Shape::Quad(s) => s.bounds(),
            Shape::Cuboid(s) => s.bounds(),
            Shape::Triangle(s) => s.bounds(),
            Shape::Disk(s) => s.bounds(),
            Shape::Cylinder(s) => s.bounds(),
            Shape::Mesh(id) => meshes[id.0 as usize].bounds(),
        }
    }

    /// A short name for messages and `prism explain`.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere(_) => "sphere",
            Shape::Plane(_) => "plane",
            Shape::Quad(_) => "quad",
            Shape::Cuboid(_) => "box",
            Shape::Triangle(_) => "triangle",
            Shape::Disk(_) => "disk",
            Shape::Cylinder(_) => "cylinder",
            Shape::Mesh(_) => "mesh",
        }
    }
}
