//! The pieces a [`Layered`](super::Layered) BSDF walks between, as pbrt-v4
//! defines them (`DielectricBxDF`, `DiffuseBxDF`, `ConductorBxDF`,
//! `HGPhaseFunction` of `src/pbrt/bxdfs.h`, `util/scattering.h`): unlike the
//! [`Bsdf`](super::Bsdf)s they return `f` without the cosine, can be asked
//! for reflection or transmission alone, know which way light travels (the
//! `1/η²` of radiance transport is only for radiance), and accept a
//! direction below the surface (the walk meets the coat from inside).
//!
//! Roughness is pbrt's Trowbridge–Reitz (GGX) α; its masking–shadowing is
//! pbrt's height-correlated Smith `G = 1/(1 + Λ(wo) + Λ(wi))`, not the
//! separable product Prism's other BSDFs use after Mitsuba. Below
//! `α = 10⁻³` an interface is smooth, as pbrt's `EffectivelySmooth`.

use super::microfacet::Microfacet;
use super::{cosine_hemisphere_pdf, fresnel_conductor, reflect_about, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use crate::optics::fresnel_dielectric;
use std::f32::consts::{FRAC_1_PI, PI, TAU};

/// pbrt's `EffectivelySmooth` threshold on α.
const SMOOTH_ALPHA: f32 = 1e-3;

/// Which lobes a sample or pdf may use (pbrt's `BxDFReflTransFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Lobes {
    Reflection,
    Transmission,
    All,
}

impl Lobes {
    fn reflection(self) -> bool {
        self != Lobes::Transmission
    }
    fn transmission(self) -> bool {
        self != Lobes::Reflection
    }
}

/// Which quantity travels along the walk (pbrt's `TransportMode`): the
/// transmitted value is divided by `η²` only for radiance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mode {
    Radiance,
    Importance,
}

impl std::ops::Not for Mode {
    type Output = Mode;
    fn not(self) -> Mode {
        match self {
            Mode::Radiance => Mode::Importance,
            Mode::Importance => Mode::Radiance,
        }
    }
}

/// A sampled direction (pbrt's `BSDFSample`): `f` without the cosine.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scatter {
    pub f: Color,
    pub wi: Vec3,
    pub pdf: f32,
    pub specular: bool,
    pub transmission: bool,
}

impl Scatter {
    /// Whether the sample carries anything (pbrt's `!bs || !bs->f || bs->pdf == 0 || bs->wi.z == 0`).
    fn useful(self) -> Option<Self> {
        (self.f.max_element() > 0.0 && self.pdf > 0.0 && self.wi.z != 0.0).then_some(self)
    }
}

/// Isotropic Trowbridge–Reitz as pbrt-v4 evaluates it: Prism's GGX `D` and
/// visible-normal sampler, pbrt's `Λ`, `G` and visible-normal pdf (which take
/// directions on either side).
/// It keeps its own α (clamped as pbrt and Prism clamp it) and asks
/// [`Microfacet`] only for `D` and visible normals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Trowbridge {
    mf: Microfacet,
    alpha: f32,
}

impl Trowbridge {
    /// `None` when `alpha` is effectively smooth.
    pub fn new(alpha: f32) -> Option<Self> {
        (alpha >= SMOOTH_ALPHA).then(|| Trowbridge { mf: Microfacet::ggx(alpha), alpha: alpha.max(1e-4) })
    }

    fn d(self, m: Vec3) -> f32 {
        if m.z * m.z * m.z * m.z < 1e-16 { 0.0 } else { self.mf.d(m) }
    }

    fn lambda(self, w: Vec3) -> f32 {
        let z2 = w.z * w.z;
        if z2 == 0.0 {
            return 0.0;
        }
        let a = self.alpha;
        let tan2 = (1.0 - z2).max(0.0) / z2;
        ((1.0 + a * a * tan2).sqrt() - 1.0) / 2.0
    }

    fn g1(self, w: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(w))
    }

    fn g(self, wo: Vec3, wi: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(wo) + self.lambda(wi))
    }

    /// Density of the normals visible from `w` (either side).
    fn pdf(self, w: Vec3, m: Vec3) -> f32 {
        self.g1(w) / w.z.abs() * self.d(m) * w.dot(m).abs()
    }

    /// A normal visible from `w`, on the upper side; from below, the normal
    /// visible from the mirrored direction (pbrt's `Sample_wm`).
    fn sample(self, w: Vec3, u: Vec2) -> Vec3 {
        self.mf.sample_visible(w * w.z.signum(), u)
    }
}

/// pbrt's `FrDielectric`: the reflectance for `cos_i` on either side of an
/// interface of relative index `eta`.
pub(crate) fn fr_dielectric(cos_i: f32, eta: f32) -> f32 {
    if cos_i >= 0.0 { fresnel_dielectric(cos_i, 1.0, eta) } else { fresnel_dielectric(-cos_i, eta, 1.0) }
}

/// pbrt's `Refract`: `wi` (pointing away) refracted about `n` on its side
/// of the interface; the direction and the relative index it crossed.
fn refract(wi: Vec3, n: Vec3, eta: f32) -> Option<(Vec3, f32)> {
    let (mut n, mut eta, mut cos_i) = (n, eta, n.dot(wi));
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some((-wi / eta + (cos_i / eta - cos_t) * n, eta))
}

/// The dielectric on top (pbrt's `DielectricBxDF`): relative index `eta`,
/// smooth (`rough == None`) or rough.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Coat {
    pub eta: f32,
    pub rough: Option<Trowbridge>,
}

impl Coat {
    /// pbrt's flags: specular by the roughness alone (an index of 1 with a
    /// rough interface is "glossy" there, though it scatters as a delta).
    pub fn specular(&self) -> bool {
        self.rough.is_none()
    }

    /// The microfacets, unless the interface scatters as a delta.
    fn facets(&self) -> Option<Trowbridge> {
        if self.eta == 1.0 { None } else { self.rough }
    }

    /// The half vector of a pair and the relative index of a transmission
    /// (1 for a reflection), `None` where pbrt's `f` and `PDF` give 0.
    fn half(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, bool, f32)> {
        let (co, ci) = (wo.z, wi.z);
        let reflect = co * ci > 0.0;
        let etap = if reflect {
            1.0
        } else if co > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let wm = wi * etap + wo;
        if ci == 0.0 || co == 0.0 || wm.length_squared() == 0.0 {
            return None;
        }
        let wm = wm.normalize();
        let wm = if wm.z < 0.0 { -wm } else { wm };
        if wm.dot(wi) * ci < 0.0 || wm.dot(wo) * co < 0.0 {
            return None;
        }
        Some((wm, reflect, etap))
    }

    pub fn f(&self, wo: Vec3, wi: Vec3, mode: Mode) -> f32 {
        let Some(mf) = self.facets() else { return 0.0 };
        let Some((wm, reflect, etap)) = self.half(wo, wi) else { return 0.0 };
        let fr = fr_dielectric(wo.dot(wm), self.eta);
        if reflect {
            return mf.d(wm) * mf.g(wo, wi) * fr / (4.0 * wi.z * wo.z).abs();
        }
        let (im, om) = (wi.dot(wm), wo.dot(wm));
        let denom = (im + om / etap) * (im + om / etap) * wi.z * wo.z;
        let ft = mf.d(wm) * (1.0 - fr) * mf.g(wo, wi) * (im * om / denom).abs();
        if mode == Mode::Radiance { ft / (etap * etap) } else { ft }
    }

    pub fn pdf(&self, wo: Vec3, wi: Vec3, lobes: Lobes) -> f32 {
        let Some(mf) = self.facets() else { return 0.0 };
        let Some((wm, reflect, etap)) = self.half(wo, wi) else { return 0.0 };
        let r = fr_dielectric(wo.dot(wm), self.eta);
        let pr = if lobes.reflection() { r } else { 0.0 };
        let pt = if lobes.transmission() { 1.0 - r } else { 0.0 };
        if pr == 0.0 && pt == 0.0 {
            return 0.0;
        }
        if reflect {
            mf.pdf(wo, wm) / (4.0 * wo.dot(wm).abs()) * pr / (pr + pt)
        } else {
            let d = wi.dot(wm) + wo.dot(wm) / etap;
            mf.pdf(wo, wm) * wi.dot(wm).abs() / (d * d) * pt / (pr + pt)
        }
    }

    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: Mode, lobes: Lobes) -> Option<Scatter> {
        let Some(mf) = self.facets() else {
            let r = fr_dielectric(wo.z, self.eta);
            let pr = if lobes.reflection() { r } else { 0.0 };
            let pt = if lobes.transmission() { 1.0 - r } else { 0.0 };
            if pr == 0.0 && pt == 0.0 {
                return None;
            }
            if uc < pr / (pr + pt) {
                let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                let f = Color::splat(r / wi.z.abs());
                return Scatter { f, wi, pdf: pr / (pr + pt), specular: true, transmission: false }.useful();
            }
            let (wi, etap) = refract(wo, Vec3::Z, self.eta)?;
            let mut ft = (1.0 - r) / wi.z.abs();
            if mode == Mode::Radiance {
                ft /= etap * etap;
            }
            return Scatter { f: Color::splat(ft), wi, pdf: pt / (pr + pt), specular: true, transmission: true }
                .useful();
        };
        let wm = mf.sample(wo, u);
        let r = fr_dielectric(wo.dot(wm), self.eta);
        let pr = if lobes.reflection() { r } else { 0.0 };
        let pt = if lobes.transmission() { 1.0 - r } else { 0.0 };
        if pr == 0.0 && pt == 0.0 {
            return None;
        }
        if uc < pr / (pr + pt) {
            let wi = reflect_about(wo, wm);
            if wo.z * wi.z <= 0.0 {
                return None;
            }
            let pdf = mf.pdf(wo, wm) / (4.0 * wo.dot(wm).abs()) * pr / (pr + pt);
            let f = mf.d(wm) * mf.g(wo, wi) * r / (4.0 * wi.z * wo.z);
            return Scatter { f: Color::splat(f), wi, pdf, specular: false, transmission: false }.useful();
        }
        let (wi, etap) = refract(wo, wm, self.eta)?;
        if wo.z * wi.z > 0.0 || wi.z == 0.0 {
            return None;
        }
        let (im, om) = (wi.dot(wm), wo.dot(wm));
        let denom = (im + om / etap) * (im + om / etap);
        let pdf = mf.pdf(wo, wm) * im.abs() / denom * pt / (pr + pt);
        let mut ft = (1.0 - r) * mf.d(wm) * mf.g(wo, wi) * (im * om / (wi.z * wo.z * denom)).abs();
        if mode == Mode::Radiance {
            ft /= etap * etap;
        }
        Scatter { f: Color::splat(ft), wi, pdf, specular: false, transmission: true }.useful()
    }
}

/// The base under the coat: pbrt's `DiffuseBxDF` or `ConductorBxDF`.
/// Neither transmits.
#[derive(Clone, Debug, PartialEq)]
pub enum LayerBase {
    /// Lambertian reflection of this albedo.
    Diffuse {
        /// Albedo per channel, in [0, 1].
        reflectance: Color,
    },
    /// A metal of complex index `eta + i·k` relative to the coat's medium
    /// (pbrt divides the metal's index by the coat's), smooth or GGX.
    Conductor {
        /// Real part of the index relative to the coat.
        eta: Color,
        /// Imaginary part relative to the coat.
        k: Color,
        /// GGX α as pbrt's Trowbridge–Reitz takes it; below 10⁻³ a mirror.
        alpha: f32,
    },
}

impl LayerBase {
    fn rough(&self) -> Option<Trowbridge> {
        match self {
            LayerBase::Diffuse { .. } => None,
            LayerBase::Conductor { alpha, .. } => Trowbridge::new(*alpha),
        }
    }

    /// Whether the base scatters as a delta (a smooth metal).
    pub fn specular(&self) -> bool {
        matches!(self, LayerBase::Conductor { .. }) && self.rough().is_none()
    }

    fn fresnel(&self, cos: f32) -> Color {
        match self {
            LayerBase::Conductor { eta, k, .. } => fresnel_conductor(cos, *eta, *k),
            LayerBase::Diffuse { reflectance } => *reflectance,
        }
    }

    pub(crate) fn f(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z * wi.z <= 0.0 {
            return Color::ZERO;
        }
        match self {
            LayerBase::Diffuse { reflectance } => *reflectance * FRAC_1_PI,
            LayerBase::Conductor { .. } => {
                let Some(mf) = self.rough() else { return Color::ZERO };
                let wm = wo + wi;
                if wm.length_squared() == 0.0 {
                    return Color::ZERO;
                }
                let wm = wm.normalize();
                let value = mf.d(wm) * mf.g(wo, wi) / (4.0 * wi.z.abs() * wo.z.abs());
                self.fresnel(wo.dot(wm).abs()) * value
            }
        }
    }

    pub(crate) fn pdf(&self, wo: Vec3, wi: Vec3, lobes: Lobes) -> f32 {
        if !lobes.reflection() || wo.z * wi.z <= 0.0 {
            return 0.0;
        }
        match self {
            LayerBase::Diffuse { .. } => cosine_hemisphere_pdf(Vec3::new(wi.x, wi.y, wi.z.abs())),
            LayerBase::Conductor { .. } => {
                let Some(mf) = self.rough() else { return 0.0 };
                let wm = wo + wi;
                if wm.length_squared() == 0.0 {
                    return 0.0;
                }
                let wm = wm.normalize();
                let wm = if wm.z < 0.0 { -wm } else { wm };
                mf.pdf(wo, wm) / (4.0 * wo.dot(wm).abs())
            }
        }
    }

    pub(crate) fn sample(&self, wo: Vec3, u: Vec2, lobes: Lobes) -> Option<Scatter> {
        if !lobes.reflection() || wo.z == 0.0 {
            return None;
        }
        let side = wo.z.signum();
        match self {
            LayerBase::Diffuse { reflectance } => {
                let mut wi = sample_cosine_hemisphere(u);
                wi.z *= side;
                let pdf = cosine_hemisphere_pdf(Vec3::new(wi.x, wi.y, wi.z.abs()));
                let f = *reflectance * FRAC_1_PI;
                Scatter { f, wi, pdf, specular: false, transmission: false }.useful()
            }
            LayerBase::Conductor { .. } => {
                let Some(mf) = self.rough() else {
                    let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                    let f = self.fresnel(wi.z.abs()) / wi.z.abs();
                    return Scatter { f, wi, pdf: 1.0, specular: true, transmission: false }.useful();
                };
                let wm = mf.sample(wo, u);
                let wi = reflect_about(wo, wm);
                if wo.z * wi.z <= 0.0 {
                    return None;
                }
                let pdf = mf.pdf(wo, wm) / (4.0 * wo.dot(wm).abs());
                let (co, ci) = (wo.z.abs(), wi.z.abs());
                let f = self.fresnel(wo.dot(wm).abs()) * (mf.d(wm) * mf.g(wo, wi) / (4.0 * ci * co));
                Scatter { f, wi, pdf, specular: false, transmission: false }.useful()
            }
        }
    }
}

/// The Henyey–Greenstein phase function of asymmetry `g` (pbrt's
/// `HGPhaseFunction`): both directions point away from the scattering point,
/// so forward scattering (`g > 0`) favours `wi = −wo`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Phase {
    pub g: f32,
}

fn henyey_greenstein(cos: f32, g: f32) -> f32 {
    let denom = 1.0 + g * g + 2.0 * g * cos;
    (1.0 - g * g) / (4.0 * PI * denom * denom.max(0.0).sqrt())
}

impl Phase {
    pub fn p(self, wo: Vec3, wi: Vec3) -> f32 {
        henyey_greenstein(wo.dot(wi), self.g)
    }

    /// A direction by the phase function, its value (equal to its pdf).
    pub fn sample(self, wo: Vec3, u: Vec2) -> (Vec3, f32) {
        // pbrt limits g where its inversion loses precision.
        let g = self.g.clamp(-0.99, 0.99);
        let cos = if g.abs() < 1e-3 {
            1.0 - 2.0 * u.x
        } else {
            let s = (1.0 - g * g) / (1.0 + g - 2.0 * g * u.x);
            -1.0 / (2.0 * g) * (1.0 + g * g - s * s)
        };
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let (sp, cp) = (TAU * u.y).sin_cos();
        let frame = crate::math::Frame::from_normal(wo);
        let wi = frame.to_world(Vec3::new(sin * cp, sin * sp, cos));
        (wi, henyey_greenstein(cos, g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::chi2::chi2_sampler;
    use crate::bsdf::tests::dir_deg;
    use crate::sampler::Rng;

    fn coats() -> Vec<Coat> {
        [(1.5, 0.3), (1.5, 0.05), (1.33, 0.7)]
            .into_iter()
            .map(|(eta, a)| Coat { eta, rough: Trowbridge::new(a) })
            .collect()
    }

    #[test]
    fn the_coat_samples_what_its_f_and_pdf_say() {
        let mut rng = Rng::for_sample(1, 0, 0);
        for coat in coats() {
            for deg in [10.0f32, 50.0, 80.0, 100.0, 150.0] {
                let wo = dir_deg(deg);
                for lobes in [Lobes::All, Lobes::Reflection, Lobes::Transmission] {
                    for mode in [Mode::Radiance, Mode::Importance] {
                        for _ in 0..2000 {
                            let (uc, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
                            let Some(s) = coat.sample(wo, uc, u, mode, lobes) else { continue };
                            let (f, pdf) = (coat.f(wo, s.wi, mode), coat.pdf(wo, s.wi, lobes));
                            let tol = |a: f32, b: f32| (a - b).abs() <= 1e-3 * a.abs().max(b.abs()) + 1e-6;
                            assert!(
                                tol(f, s.f.x) && tol(pdf, s.pdf),
                                "{deg}° {lobes:?} {mode:?}: {s:?} vs f {f} pdf {pdf}"
                            );
                            assert_eq!(s.transmission, wo.z * s.wi.z < 0.0);
                        }
                    }
                }
            }
        }
    }

    type Draw = Box<dyn Fn(Vec3, &mut Rng) -> Option<Vec3>>;
    type Density = Box<dyn Fn(Vec3, Vec3) -> f32>;

    /// χ² of each part's samples against the shape of its pdf, from above
    /// and from below (the walk meets the coat from inside).
    #[test]
    fn the_coat_and_base_sample_their_pdfs() {
        let mut cases: Vec<(String, Draw, Density)> = Vec::new();
        for coat in coats() {
            cases.push((
                format!("{coat:?}"),
                Box::new(move |wo, r: &mut Rng| {
                    coat.sample(wo, r.next_f32(), Vec2::new(r.next_f32(), r.next_f32()), Mode::Radiance, Lobes::All)
                        .map(|s| s.wi)
                }),
                Box::new(move |wo, wi| coat.pdf(wo, wi, Lobes::All)),
            ));
        }
        for base in [
            LayerBase::Diffuse { reflectance: Color::ONE },
            LayerBase::Conductor { eta: Color::ONE, k: Color::ONE, alpha: 0.4 },
        ] {
            let b2 = base.clone();
            cases.push((
                format!("{base:?}"),
                Box::new(move |wo, r: &mut Rng| {
                    base.sample(wo, Vec2::new(r.next_f32(), r.next_f32()), Lobes::All).map(|s| s.wi)
                }),
                Box::new(move |wo, wi| b2.pdf(wo, wi, Lobes::All)),
            ));
        }
        for (name, sample, pdf) in &cases {
            for deg in [20.0f32, 70.0, 130.0] {
                let wo = dir_deg(deg);
                let r = chi2_sampler(
                    |rng| loop {
                        if let Some(w) = sample(wo, rng) {
                            break w;
                        }
                    },
                    |wi| pdf(wo, wi),
                    200_000,
                    3,
                );
                assert!(r.p_value > 1e-4 && r.outside_support == 0, "{name} at {deg}°: {r:?}");
            }
        }
    }
}
