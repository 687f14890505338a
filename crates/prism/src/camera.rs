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
    lens_radius: f32,
    focus_distance: f32,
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
    /// A negative aperture, a non-positive focus distance, or a lens on an
    /// orthographic camera.
    #[error("the aperture radius must be >= 0 and the focus distance > 0 (and only perspective cameras have a lens)")]
    BadLens,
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
        Ok(Self { eye, forward, right, up, projection, half_h, lens_radius: 0.0, focus_distance: 1.0 })
    }

    /// The same camera with a thin lens of radius `aperture_radius` focused at
    /// `focus_distance` along the view direction (depth of field); radius 0
    /// is the pinhole.
    pub fn with_lens(mut self, aperture_radius: f32, focus_distance: f32) -> Result<Self, CameraError> {
        let ok = aperture_radius >= 0.0
            && aperture_radius.is_finite()
            && focus_distance > 0.0
            && focus_distance.is_finite()
            && (aperture_radius == 0.0 || matches!(self.projection, Projection::Perspective { .. }));
        if !ok {
            return Err(CameraError::BadLens);
        }
        self.lens_radius = aperture_radius;
        self.focus_distance = focus_distance;
        Ok(self)
    }

    /// The same camera with its image flipped left to right: the image's x
    /// axis runs along `up × forward` instead of `forward × up`. This is
    /// pbrt's left-handed camera space (a plain pbrt `LookAt` renders this
    /// way).
    pub fn mirrored(mut self) -> Self {
        self.right = -self.right;
        self
    }

    /// Whether rays need a lens sample ([`Camera::ray_lens`]).
    #[inline]
    pub fn has_lens(&self) -> bool {
        self.lens_radius > 0.0
    }

    /// Like [`Camera::ray`], through the point `lens ∈ [0, 1)²` (mapped to the
    /// aperture disk) of a thin lens: points at the focus distance stay sharp.
    #[inline]
    pub fn ray_lens(&self, fx: f32, fy: f32, width: u32, height: u32, lens: crate::math::Vec2) -> Ray {
        let pin = self.ray(fx, fy, width, height);
        if self.lens_radius == 0.0 {
            return pin;
        }
        // The pinhole ray meets the plane of focus at distance focus_distance along forward.
        let focus = self.eye + pin.dir * (self.focus_distance / pin.dir.dot(self.forward));
        let d = crate::sampler::square_to_disk(lens) * self.lens_radius;
        let origin = self.eye + d.x * self.right + d.y * self.up;
        Ray::new(origin, (focus - origin).normalize())
    }

    /// The ray cone of a pixel of an image `height` pixels tall (Akenine-Möller
    /// et al.'s ray cones, for a texture's footprint): its width at the
    /// eye and its spread angle in radians. A pinhole's cone starts at a
    /// point and spreads by one pixel's angle at the image's centre (its
    /// tangent, which differs from the angle by under 10⁻⁵ for a pixel of a
    /// hundred or more rows, and needs no `atan` per camera ray); an
    /// orthographic one is a pixel wide and does not spread. A lens is left
    /// out: its blur is not the pixel's.
    pub fn pixel_cone(&self, height: u32) -> (f32, f32) {
        let pixel = 2.0 * self.half_h / height.max(1) as f32;
        match self.projection {
            Projection::Perspective { .. } => (0.0, pixel),
            Projection::Orthographic { .. } => (pixel, 0.0),
        }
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
    fn thin_lens_keeps_the_focus_plane_sharp() {
        let c = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Perspective { vfov: 60.0 })
            .unwrap()
            .with_lens(0.5, 4.0)
            .unwrap();
        let pin = c.ray(30.0, 70.0, 100, 100);
        let target = pin.origin + pin.dir * (4.0 / pin.dir.dot(-Vec3::Z));
        let mut origins = Vec::new();
        for u in [(0.1, 0.2), (0.9, 0.5), (0.5, 0.95)] {
            let r = c.ray_lens(30.0, 70.0, 100, 100, crate::math::Vec2::new(u.0, u.1));
            let t = (target - r.origin).dot(r.dir);
            assert!((r.origin + t * r.dir - target).length() < 1e-4);
            assert!(r.origin.length() <= 0.5 + 1e-6);
            origins.push(r.origin);
        }
        assert_ne!(origins[0], origins[1]);
        assert_eq!(c.with_lens(-1.0, 1.0), Err(CameraError::BadLens));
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
