//! Ray cones (Akenine-Möller et al., "Texture Level of Detail Strategies for
//! Real-Time Ray Tracing", Ray Tracing Gems, 2019): each path carries a cone
//! from the camera's pixel whose width at a hit is the footprint a
//! mipmapped texture is filtered over.
//!
//! The width grows linearly with distance by the spread angle. A specular
//! (delta) bounce keeps the spread (surfaces are taken as flat: curvature
//! is not tracked); a rough bounce widens it by the angle of the sampled
//! lobe, the cone whose solid angle is `1/pdf` (full angle `2/√(π·pdf)`),
//! so the textures seen through a diffuse bounce are read coarse, as their
//! indirect light blurs them anyway. A cone depends only on the path, so
//! renders stay bit-identical for any thread count.

use crate::camera::Camera;
use crate::math::Vec3;
use crate::scene::Hit;

/// A ray's cone: its width at the ray's origin and its spread angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cone {
    /// Width at the origin, world units.
    pub width: f32,
    /// Full spread angle, radians.
    pub spread: f32,
}

/// The cosine below which a footprint stops growing: at grazing incidence
/// the projected width would be unbounded.
const MIN_COS: f32 = 1e-3;

/// The widest spread a bounce gives (a hemisphere).
const MAX_SPREAD: f32 = std::f32::consts::PI;

impl Cone {
    /// The cone of a camera ray of an image `height` pixels tall.
    pub fn camera(camera: &Camera, height: u32) -> Self {
        let (width, spread) = camera.pixel_cone(height);
        Self { width, spread }
    }

    /// The width at distance `t` along the ray.
    #[inline]
    pub fn width_at(&self, t: f32) -> f32 {
        self.width + self.spread * t
    }

    /// Sets [`Hit::footprint`]: the width at the hit over the cosine
    /// between the ray `dir` (unit) and the surface normal.
    #[inline]
    pub fn mark(&self, hit: &mut Hit, dir: Vec3) {
        hit.footprint = self.width_at(hit.t) / dir.dot(hit.n).abs().max(MIN_COS);
    }

    /// The cone of the ray leaving `hit` after a bounce sampled with
    /// density `pdf` (solid angle), or a delta lobe.
    #[inline]
    pub fn bounce(&self, hit: &Hit, pdf: f32, delta: bool) -> Self {
        let widen = if delta || !(pdf > 0.0) { 0.0 } else { 2.0 / (std::f32::consts::PI * pdf).sqrt() };
        Self { width: self.width_at(hit.t), spread: (self.spread + widen).min(MAX_SPREAD) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Projection;

    /// A pinhole's cone spreads by the angle of one pixel at the centre:
    /// at distance d it is 2·d·tan(fov/2)/height wide there.
    #[test]
    fn camera_cone_is_a_pixel_wide_at_any_distance() {
        let c = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Perspective { vfov: 90.0 }).unwrap();
        let cone = Cone::camera(&c, 100);
        let d = 50.0;
        let pixel = 2.0 * d * 1.0 / 100.0;
        assert!((cone.width_at(d) - pixel).abs() < 1e-4 * pixel, "{} vs {pixel}", cone.width_at(d));
        let o = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Orthographic { height: 4.0 }).unwrap();
        let cone = Cone::camera(&o, 8);
        assert_eq!((cone.width_at(0.0), cone.width_at(100.0)), (0.5, 0.5));
    }
}
