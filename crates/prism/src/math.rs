//! Rays, bounding boxes, affine transforms and the self-intersection offset.
//!
//! Everything is `f32`; robustness against self-intersection comes from
//! re-projecting hit points onto the exact surface and offsetting spawned rays by
//! an error bound that scales with the magnitude of the hit point (see
//! [`offset_origin`]), so the same scene works at any scale.

pub use glam::{Affine2, Mat2, Mat3, Mat4, Vec2, Vec3A as Vec3, Vec4};

/// Linear RGB radiance or reflectance.
pub type Color = Vec3;

/// A ray `R(t) = origin + t·dir`. `dir` is not required to be unit length in
/// object space; world-space rays built by Prism always have unit `dir`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// The ray origin `C`.
    pub origin: Vec3,
    /// The ray direction `v`.
    pub dir: Vec3,
}

impl Ray {
    /// A ray from `origin` along `dir`.
    #[inline]
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }
}

/// An axis-aligned bounding box. The empty box has `min = +inf`, `max = -inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds3 {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Default for Bounds3 {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Bounds3 {
    /// The empty box, the identity of [`Bounds3::union`].
    pub const EMPTY: Self = Self { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    /// The box spanned by two corners (in any order).
    pub fn new(a: Vec3, b: Vec3) -> Self {
        Self { min: a.min(b), max: a.max(b) }
    }

    /// The smallest box containing `self` and `other`.
    #[inline]
    pub fn union(self, other: Self) -> Self {
        Self { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// The smallest box containing `self` and the point `p`.
    #[inline]
    pub fn grow(self, p: Vec3) -> Self {
        Self { min: self.min.min(p), max: self.max.max(p) }
    }

    /// True when the box contains no point.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// True when every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    /// The centre of the box.
    #[inline]
    pub fn centroid(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// `max - min`.
    #[inline]
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }

    /// Half the surface area (enough for SAH ratios); 0 for an empty box.
    #[inline]
    pub fn half_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        e.x * e.y + e.y * e.z + e.z * e.x
    }

    /// True when `other` lies inside `self` (boundaries included).
    pub fn contains(&self, other: &Self) -> bool {
        other.is_empty() || (self.min.cmple(other.min).all() && self.max.cmpge(other.max).all())
    }

    /// Slab test: the entry distance of the ray into the box, clipped to
    /// `[0, t_max]`, or `None`. `inv_dir` is `1 / ray.dir`.
    #[inline(always)]
    pub fn hit(&self, origin: Vec3, inv_dir: Vec3, t_max: f32) -> Option<f32> {
        let ta = (self.min - origin) * inv_dir;
        let tb = (self.max - origin) * inv_dir;
        // 0·∞ = NaN when the ray runs inside a slab's boundary plane: that axis
        // then does not constrain the interval (on either side of the box).
        let nan = ta.is_nan_mask() | tb.is_nan_mask();
        let lo = Vec3::select(nan, Vec3::NEG_INFINITY, ta.min(tb));
        let hi = Vec3::select(nan, Vec3::INFINITY, ta.max(tb));
        let t_near = lo.max_element().max(0.0);
        // Widen the far bound a little: a conservative test never loses a hit on
        // a face that coincides with the box (flat primitives, axis-aligned quads).
        let t_far = hi.min_element().min(t_max) * (1.0 + 4.0 * f32::EPSILON);
        (t_near <= t_far).then_some(t_near)
    }
}

/// An affine transform with its inverse, composed in the order it is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Object to world.
    pub m: Mat4,
    /// World to object.
    pub inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// Why a transform could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TransformError {
    /// The matrix has (numerically) zero determinant: it flattens space.
    #[error("the transform is singular (determinant 0): it cannot be inverted")]
    Singular,
    /// The matrix has a NaN or infinite entry.
    #[error("the transform has a NaN or infinite entry")]
    NotFinite,
    /// The last row is not (0, 0, 0, 1).
    #[error("the transform is not affine: its last row must be 0 0 0 1")]
    NotAffine,
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Self = Self { m: Mat4::IDENTITY, inv: Mat4::IDENTITY };

    /// A transform from an object-to-world matrix, checked for invertibility.
    pub fn from_matrix(m: Mat4) -> Result<Self, TransformError> {
        if !m.is_finite() {
            return Err(TransformError::NotFinite);
        }
        if m.row(3) != Vec4::new(0.0, 0.0, 0.0, 1.0) {
            return Err(TransformError::NotAffine);
        }
        // In f64: an f32 determinant overflows for large but perfectly
        // invertible scales (1e13³), and the test is relative to the scale.
        let lin = Mat3::from_mat4(m).as_dmat3();
        let det = lin.determinant();
        let scale = lin.to_cols_array().iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if det == 0.0 || det.abs() <= 1e-12 * scale * scale * scale {
            return Err(TransformError::Singular);
        }
        let inv = m.as_dmat4().inverse().as_mat4();
        if !inv.is_finite() {
            return Err(TransformError::Singular);
        }
        Ok(Self { m, inv })
    }

    /// Translation by `t`.
    pub fn translate(t: Vec3) -> Self {
        Self { m: Mat4::from_translation(t.into()), inv: Mat4::from_translation((-t).into()) }
    }

    /// Non-uniform scale; fails when a factor is zero.
    pub fn scale(s: Vec3) -> Result<Self, TransformError> {
        Self::from_matrix(Mat4::from_scale(s.into()))
    }

    /// Rotation by `degrees` about `axis` (right-hand rule); fails on a zero axis.
    pub fn rotate(axis: Vec3, degrees: f32) -> Result<Self, TransformError> {
        let a = axis.try_normalize().ok_or(TransformError::Singular)?;
        let m = Mat4::from_axis_angle(a.into(), degrees.to_radians());
        Ok(Self { m, inv: m.transpose() })
    }

    /// `self` applied first, then `next` (the order a scene file writes them).
    pub fn then(self, next: Self) -> Self {
        Self { m: next.m * self.m, inv: self.inv * next.inv }
    }

    /// True for the identity transform.
    pub fn is_identity(&self) -> bool {
        self.m == Mat4::IDENTITY
    }

    /// Maps a point from object to world space.
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m.transform_point3a(p)
    }

    /// Maps a direction from object to world space.
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3a(v)
    }

    /// Maps a direction from world back to object space.
    #[inline]
    pub fn inverse_vector(&self, v: Vec3) -> Vec3 {
        self.inv.transform_vector3a(v)
    }

    /// Maps a normal from object to world space by the inverse transpose (not normalised).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        // (M⁻¹)ᵀ·n, written with M⁻¹'s columns so no transpose is stored.
        let i = &self.inv;
        Vec3::new(Vec3::from_vec4(i.x_axis).dot(n), Vec3::from_vec4(i.y_axis).dot(n), Vec3::from_vec4(i.z_axis).dot(n))
    }

    /// Maps a world-space ray into object space (direction not renormalised, so
    /// `t` is the same parameter in both spaces).
    #[inline]
    pub fn ray_to_object(&self, r: &Ray) -> Ray {
        Ray { origin: self.inv.transform_point3a(r.origin), dir: self.inv.transform_vector3a(r.dir) }
    }

    /// The world-space box around an object-space box.
    pub fn bounds(&self, b: &Bounds3) -> Bounds3 {
        if b.is_empty() {
            return *b;
        }
        let mut out = Bounds3::EMPTY;
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            out = out.grow(self.point(c));
        }
        out
    }

    /// The largest absolute row sum of the linear part: bounds how much the
    /// transform can grow a vector's max-norm (used for error bounds).
    pub fn max_stretch(&self) -> f32 {
        let r = Mat3::from_mat4(self.m).transpose();
        [r.x_axis, r.y_axis, r.z_axis].iter().map(|v| v.abs().element_sum()).fold(0.0, f32::max)
    }
}

/// Relative size of the floating-point error bound used for spawned rays.
///
/// A hit point computed in `f32` (after re-projection onto the surface) is
/// accurate to a few ulps of its largest coordinate; 2⁻¹⁶ of that magnitude is
/// hundreds of ulps, enough margin for transforms, and still far below any
/// feature size a scene can sensibly have at that distance from the origin.
pub const OFFSET_SCALE: f32 = 1.0 / 65536.0;

/// Moves `p` off the surface with geometric normal `n` to the side `dir` points
/// into, by `err` (an absolute error bound of `p`). Rays spawned from the
/// returned point never hit the surface they leave, at any scene scale.
#[inline]
pub fn offset_origin(p: Vec3, n: Vec3, err: f32, dir: Vec3) -> Vec3 {
    let off = n * err;
    if n.dot(dir) >= 0.0 { p + off } else { p - off }
}

/// An orthonormal basis around a unit vector `n` (Duff et al. 2017).
pub fn basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// The largest absolute coordinate.
#[inline]
pub fn max_abs(v: Vec3) -> f32 {
    v.abs().max_element()
}

/// An orthonormal shading frame: `s`, `t` tangents and normal `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub s: Vec3,
    /// Second tangent.
    pub t: Vec3,
    /// Normal (the local z axis).
    pub n: Vec3,
}

impl Frame {
    /// A frame around the unit normal `n`, tangents from [`basis`].
    pub fn from_normal(n: Vec3) -> Self {
        let (s, t) = basis(n);
        Self { s, t, n }
    }

    /// World direction `v` in local coordinates.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    /// Local direction `v` in world coordinates.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Mat4, b: Mat4, tol: f32) -> bool {
        a.to_cols_array().iter().zip(b.to_cols_array().iter()).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn inverse_times_transform_is_identity() {
        let t = Transform::translate(Vec3::new(1.0, -2.0, 3.0))
            .then(Transform::rotate(Vec3::new(1.0, 1.0, 0.0), 37.0).unwrap())
            .then(Transform::scale(Vec3::new(2.0, 0.5, 3.0)).unwrap());
        assert!(close(t.m * t.inv, Mat4::IDENTITY, 1e-5));
        assert!(close(t.inv * t.m, Mat4::IDENTITY, 1e-5));
    }

    #[test]
    fn composition_follows_written_order() {
        // translate then rotate 90° about z: (1,0,0) -> (2,0,0) -> (0,2,0)
        let t = Transform::translate(Vec3::X).then(Transform::rotate(Vec3::Z, 90.0).unwrap());
        let p = t.point(Vec3::X);
        assert!((p - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-6, "{p}");
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform::scale(Vec3::new(4.0, 1.0, 0.25)).unwrap().then(Transform::rotate(Vec3::Y, 30.0).unwrap());
        // A tangent plane on the unit sphere at a generic point.
        let p = Vec3::new(1.0, 2.0, 2.0).normalize();
        let (t1, t2) = basis(p);
        let n = t.normal(p).normalize();
        assert!(n.dot(t.vector(t1)).abs() < 1e-5);
        assert!(n.dot(t.vector(t2)).abs() < 1e-5);
        // The naive transform of the normal is wrong here.
        assert!(t.vector(p).normalize().dot(t.vector(t1)).abs() > 0.1);
    }

    #[test]
    fn singular_and_non_finite_matrices_are_refused() {
        assert_eq!(Transform::scale(Vec3::new(1.0, 0.0, 1.0)), Err(TransformError::Singular));
        assert_eq!(
            Transform::from_matrix(Mat4::from_scale(glam::Vec3::splat(f32::NAN))),
            Err(TransformError::NotFinite)
        );
        assert_eq!(Transform::rotate(Vec3::ZERO, 10.0), Err(TransformError::Singular));
        // Large and small but invertible scales are fine.
        assert!(Transform::scale(Vec3::splat(1e13)).is_ok());
        assert!(Transform::scale(Vec3::splat(1e-9)).is_ok());
    }

    #[test]
    fn slab_test_hits_and_misses() {
        let b = Bounds3::new(Vec3::splat(-1.0), Vec3::splat(1.0));
        let d = Vec3::new(0.0, 0.0, 1.0);
        let inv = d.recip();
        assert_eq!(b.hit(Vec3::new(0.0, 0.0, -5.0), inv, f32::INFINITY), Some(4.0));
        assert_eq!(b.hit(Vec3::new(2.0, 0.0, -5.0), inv, f32::INFINITY), None);
        assert_eq!(b.hit(Vec3::new(0.0, 0.0, -5.0), inv, 3.0), None);
        assert_eq!(b.hit(Vec3::new(0.0, 0.0, 5.0), inv, f32::INFINITY), None);
        // Along a face of a flat box (0·inf in the slab test).
        let flat = Bounds3::new(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0));
        assert!(flat.hit(Vec3::new(0.5, 0.0, 1.0), (-d).recip(), f32::INFINITY).is_some());
        assert!(flat.hit(Vec3::new(0.5, 1.0, 1.0), (-d).recip(), f32::INFINITY).is_some());
        assert!(flat.hit(Vec3::new(1.5, 1.0, 1.0), (-d).recip(), f32::INFINITY).is_none());
        assert!(flat.hit(Vec3::new(-0.0, -0.0, 1.0), (-d).recip(), f32::INFINITY).is_some());
    }
}
