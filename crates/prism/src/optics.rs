//! Optics of a smooth interface: mirror reflection, Snell refraction and the
//! exact dielectric Fresnel reflectance. Shared by the recursive tracer and
//! the BSDFs.

use crate::math::Vec3;

/// Mirror direction of `d` about the unit normal `n`.
#[inline]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - 2.0 * d.dot(n) * n
}

/// Refraction of unit `d` through unit normal `n` (facing against `d`) with
/// relative index `eta = n_from / n_to`; `None` on total internal reflection.
#[inline]
pub fn refract(d: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -d.dot(n);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some((eta * d + (eta * cos_i - cos_t) * n).normalize())
}

/// Exact unpolarised Fresnel reflectance of a dielectric interface for a ray
/// arriving at `cos_i` (> 0) from a medium of index `n_i` into `n_t`; 1 on
/// total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, n_i: f32, n_t: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let eta = n_i / n_t;
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    let rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresnel_at_normal_incidence() {
        let f = fresnel_dielectric(1.0, 1.0, 1.5);
        assert!((f - 0.04).abs() < 1e-6, "{f}");
        assert!((fresnel_dielectric(1.0, 1.5, 1.0) - 0.04).abs() < 1e-6);
    }

    #[test]
    fn fresnel_grazing_is_one_and_brewster_has_no_p_part() {
        assert!((fresnel_dielectric(0.0, 1.0, 1.5) - 1.0).abs() < 1e-6);
        // At Brewster's angle rp = 0, so F = rs²/2.
        let tb = 1.5f32.atan();
        let ct = (std::f32::consts::FRAC_PI_2 - tb).cos();
        let rs = (tb.cos() - 1.5 * ct) / (tb.cos() + 1.5 * ct);
        assert!((fresnel_dielectric(tb.cos(), 1.0, 1.5) - 0.5 * rs * rs).abs() < 1e-6);
    }

    #[test]
    fn snell_law_holds() {
        let n = Vec3::Y;
        let theta = 30f32.to_radians();
        let d = Vec3::new(theta.sin(), -theta.cos(), 0.0);
        let t = refract(d, n, 1.0 / 1.5).unwrap();
        let sin_t = t.x;
        assert!((theta.sin() - 1.5 * sin_t).abs() < 1e-6);
        assert!(t.y < 0.0);
        assert!((t.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn total_internal_reflection_beyond_critical_angle() {
        let crit = (1.0f32 / 1.5).asin();
        let n = Vec3::Y;
        let below = crit - 0.01;
        let above = crit + 0.01;
        assert!(refract(Vec3::new(below.sin(), -below.cos(), 0.0), n, 1.5).is_some());
        assert!(refract(Vec3::new(above.sin(), -above.cos(), 0.0), n, 1.5).is_none());
        assert_eq!(fresnel_dielectric(above.cos(), 1.5, 1.0), 1.0);
        assert!(fresnel_dielectric(below.cos(), 1.5, 1.0) < 1.0);
    }

    #[test]
    fn reflect_mirrors() {
        assert_eq!(reflect(Vec3::new(1.0, -1.0, 0.0), Vec3::Y), Vec3::new(1.0, 1.0, 0.0));
    }
}
