//! Look-at cameras generating primary rays `R(t) = C + t·v`.

use crate::math::{Ray, Vec3};

/// Projection of a camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Pinhole with a vertical field of view in degrees.
    Perspective {
        /// Vertical field of view, degrees, in (0, 180).
        vfov: f32,
    },
    /// Parallel rays; the image plane is `height` scene units tall.
    Orthographic {
        /// Height of the view in scene units.
        height: f32,
    },
}

/// A camera with an orthonormal look-at frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    projection: Projection,
    half_h: f32,
}

/// Why a camera could not be set up.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CameraError {
    /// `eye == look_at`.
    #[error("eye and look_at are the same point")]
    NoDirection,
    /// `up` is zero or parallel to the view direction.
    #[error("up is zero or parallel to the view direction")]
    BadUp,
    /// Field of view outside (0, 180) or a non-positive orthographic height.
    #[error("the field of view must be in (0, 180) degrees and an orthographic height positive")]
    BadFov,
}

impl Camera {
    /// A camera at `eye` looking at `look_at`, with `up` giving the vertical.
    ///
    /// The frame is `right = normalize(forward × up)`, `up' = right × forward`
    /// (right-handed, as in `scenes.md` of the benchmarks).
    pub fn look_at(eye: Vec3, look_at: Vec3, up: Vec3, projection: Projection) -> Result<Self, CameraError> {
        let forward = (look_at - eye).try_normalize().ok_or(CameraError::NoDirection)?;
        let right = forward.cross(up).try_normalize().ok_or(CameraError::BadUp)?;
        let up = right.cross(forward);
        let half_h = match projection {
            Projection::Perspective { vfov } if vfov > 0.0 && vfov < 180.0 => (vfov.to_radians() * 0.5).tan(),
            Projection::Orthographic { height } if height > 0.0 && height.is_finite() => 0.5 * height,
            _ => return Err(CameraError::BadFov),
        };
        Ok(Self { eye, forward, right, up, projection, half_h })
    }

    /// The eye point.
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The ray through film position `(fx, fy)` in pixels (x to the right from
    /// the left edge, y down from the top) of a `width × height` image.
    #[inline]
    pub fn ray(&self, fx: f32, fy: f32, width: u32, height: u32) -> Ray {
        let aspect = width as f32 / height as f32;
        let x = (fx / width as f32 - 0.5) * 2.0 * self.half_h * aspect;
        let y = (0.5 - fy / height as f32) * 2.0 * self.half_h;
        match self.projection {
            Projection::Perspective { .. } => {
                Ray::new(self.eye, (self.forward + x * self.right + y * self.up).normalize())
            }
            Projection::Orthographic { .. } => Ray::new(self.eye + x * self.right + y * self.up, self.forward),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_looks_forward_and_corners_span_the_fov() {
        let c = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Perspective { vfov: 90.0 }).unwrap();
        let r = c.ray(50.0, 50.0, 100, 100);
        assert!((r.dir - -Vec3::Z).length() < 1e-6);
        let top = c.ray(50.0, 0.0, 100, 100).dir;
        assert!((top - Vec3::new(0.0, 1.0, -1.0).normalize()).length() < 1e-6);
        let right = c.ray(100.0, 50.0, 100, 100).dir;
        assert!((right - Vec3::new(1.0, 0.0, -1.0).normalize()).length() < 1e-6);
    }

    #[test]
    fn orthographic_rays_are_parallel() {
        let c = Camera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y, Projection::Orthographic { height: 2.0 }).unwrap();
        let a = c.ray(0.0, 0.0, 10, 10);
        let b = c.ray(10.0, 10.0, 10, 10);
        assert_eq!(a.dir, b.dir);
        assert!((a.origin - Vec3::new(-1.0, 1.0, 1.0)).length() < 1e-6);
    }

    #[test]
    fn degenerate_cameras_are_refused() {
        let p = Projection::Perspective { vfov: 40.0 };
        assert_eq!(Camera::look_at(Vec3::ZERO, Vec3::ZERO, Vec3::Y, p), Err(CameraError::NoDirection));
        assert_eq!(Camera::look_at(Vec3::ZERO, Vec3::Y, Vec3::Y, p), Err(CameraError::BadUp));
        let bad = Projection::Perspective { vfov: 180.0 };
        assert_eq!(Camera::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y, bad), Err(CameraError::BadFov));
    }
}
