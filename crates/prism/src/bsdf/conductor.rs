//! Metals (Mitsuba's `conductor` and `roughconductor`).

use super::microfacet::{Distribution, Microfacet, microfacet};
use super::{BsdfSample, reflect_about, reflect_local};
use crate::math::{Color, Vec2, Vec3};

/// A conductor: exact complex-IOR Fresnel per RGB channel, either a smooth
/// mirror (`alpha == 0`, a delta lobe) or GGX or Beckmann microfacets.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    /// Real part of the relative index of refraction, per channel.
    pub eta: Color,
    /// Imaginary part (extinction coefficient), per channel.
    pub k: Color,
    /// Factor on the reflection; 1 for physical realism.
    pub specular_tint: Color,
    /// Roughness as Mitsuba's `alpha` (along the local x axis, its
    /// `alpha_u`, when anisotropic); 0 for a smooth mirror.
    pub alpha: f32,
    /// Roughness along the local y axis (Mitsuba's `alpha_v`) of an
    /// anisotropic surface; `None` for an isotropic one (`alpha` both ways).
    pub alpha_v: Option<f32>,
    /// The microfacet distribution of a rough surface.
    pub distribution: Distribution,
}

impl Default for Conductor {
    /// Mitsuba's default material `none`: `eta = 0, k = 1`, for which the
    /// Fresnel term is exactly 1 (a perfect smooth mirror).
    fn default() -> Self {
        Self {
            eta: Color::ZERO,
            k: Color::ONE,
            specular_tint: Color::ONE,
            alpha: 0.0,
            alpha_v: None,
            distribution: Distribution::Ggx,
        }
    }
}

impl Conductor {
    /// Whether the surface is a smooth mirror (a single delta lobe).
    pub fn is_smooth(&self) -> bool {
        self.alpha <= 0.0 && self.alpha_v.is_none_or(|v| v <= 0.0)
    }

    fn microfacet(&self) -> Microfacet {
        microfacet(self.distribution, self.alpha, self.alpha_v)
    }

    fn fresnel(&self, cos_i: f32) -> Color {
        fresnel_conductor(cos_i, self.eta, self.k) * self.specular_tint
    }

    /// `D·G·F / (4 cos θo)` (includes `cos θi`); zero for the smooth mirror.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if self.is_smooth() || wo.z <= 0.0 || wi.z <= 0.0 {
            return Color::ZERO;
        }
        let m = (wo + wi).normalize();
        let mf = self.microfacet();
        let value = mf.d(m) * mf.g(wo, wi, m) / (4.0 * wo.z);
        self.fresnel(wo.dot(m)) * value
    }

    /// Visible-normal pdf mapped through the reflection Jacobian `1/(4 wo·m)`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.is_smooth() || wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let m = (wo + wi).normalize();
        let mf = self.microfacet();
        mf.g1(wo, m) * mf.d(m) / (4.0 * wo.z)
    }

    /// Mirror direction (smooth) or a reflection about a visible normal.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        if self.is_smooth() {
            let weight = self.fresnel(wo.z);
            return Some(BsdfSample { wi: reflect_local(wo), weight, pdf: 1.0, delta: true, eta: 1.0 });
        }
        let mf = self.microfacet();
        let m = mf.sample_visible(wo, u);
        let wi = reflect_about(wo, m);
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = mf.g1(wo, m) * mf.d(m) / (4.0 * wo.z);
        if !(pdf > 0.0) {
            return None;
        }
        // f·cos/pdf = F·G1(wo)G1(wi)/G1(wo) for visible-normal sampling.
        let weight = self.fresnel(wo.dot(m)) * mf.g1(wi, m);
        Some(BsdfSample { wi, weight, pdf, delta: false, eta: 1.0 })
    }
}

/// Unpolarised Fresnel reflectance of a conductor with complex relative index
/// `eta + i·k`, per channel, for light arriving at `cos_i ∈ [0, 1]` from the
/// outside (Moeller, "Optics" 1988; the form of Mitsuba's `fresnel_conductor`).
pub fn fresnel_conductor(cos_i: f32, eta: Color, k: Color) -> Color {
    let c = cos_i.clamp(0.0, 1.0);
    let channel = |eta: f32, k: f32| {
        let cos2 = c * c;
        let sin2 = 1.0 - cos2;
        let sin4 = sin2 * sin2;
        let t1 = eta * eta - k * k - sin2;
        // a² + b², where a + ib = √(η̂² − sin²θ) for the complex η̂.
        let a2b2 = (t1 * t1 + 4.0 * k * k * eta * eta).max(0.0).sqrt();
        let a = (0.5 * (a2b2 + t1)).max(0.0).sqrt();
        let t2 = a2b2 + cos2;
        let t3 = 2.0 * c * a;
        let rs = (t2 - t3) / (t2 + t3);
        let t4 = a2b2 * cos2 + sin4;
        let t5 = t3 * sin2;
        let rp = rs * (t4 - t5) / (t4 + t5);
        0.5 * (rs + rp)
    };
    Color::new(channel(eta.x, k.x), channel(eta.y, k.y), channel(eta.z, k.z))
}

/// Names accepted by [`metal`].
pub const METALS: &[&str] = &["Ag", "Al", "Au", "Cr", "Cu", "Fe", "Hg", "Ni", "Ti", "W"];

/// RGB complex index of refraction `(eta, k)` of a named metal (against air).
///
/// Sources: Ag, Al, Au, Cr, Cu, Hg, W and Ni are the RGB reductions of
/// Mitsuba's spectral `data/ior/*.spd` tables (Ni from its `Ni_palik` data)
/// as tabulated in Tungsten's `src/core/bsdfs/ComplexIorData.hpp`. Mitsuba 3
/// reduces the same spectra itself at load time, so these match it to the
/// precision of that reduction. Mitsuba's table has no RGB Fe or Ti entry in
/// that file: Fe is sampled at 650/550/450 nm from the Chaos Group table
/// ("Understanding metalness"), Ti is an approximate RGB preset (2.16, 1.97,
/// 1.81) + i(2.93, 2.62, 2.35) whose provenance is less certain.
pub fn metal(name: &str) -> Option<(Color, Color)> {
    let (eta, k) = match name {
        "Ag" => ([0.155_264_6, 0.116_723_3, 0.138_380_7], [4.828_343_3, 3.122_246, 2.146_950_4]),
        "Al" => ([1.657_46, 0.880_369, 0.521_228_7], [9.223_869, 6.269_523, 4.837_001]),
        "Au" => ([0.143_119, 0.374_957, 1.442_479], [3.983_160_4, 2.385_720_7, 1.603_215_3]),
        "Cr" => ([4.369_683, 2.916_702_5, 1.654_700_5], [5.206_434, 4.231_364_5, 3.754_946_7]),
        "Cu" => ([0.200_437_7, 0.924_033_4, 1.102_212], [3.912_948_5, 2.452_847_7, 2.142_188]),
        "Fe" => ([2.9114, 2.9497, 2.5845], [3.0893, 2.9318, 2.7670]),
        "Hg" => ([2.398_931_5, 1.440_025_5, 0.909_551_2], [6.327_627, 4.371_941_4, 3.421_79]),
        "Ni" => ([2.367_275_4, 1.663_358_3, 1.467_055_4], [4.498_833, 3.050_164_4, 2.345_427_4]),
        "Ti" => ([2.16, 1.97, 1.81], [2.93, 2.62, 2.35]),
        "W" => ([4.370_703, 3.300_297_2, 2.998_266_6], [3.500_677_9, 2.604_865_3, 2.273_193]),
        _ => return None,
    };
    Some((Color::from_array(eta), Color::from_array(k)))
}
