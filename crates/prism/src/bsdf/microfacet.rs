//! Microfacet normal distributions: GGX (Trowbridge–Reitz) and Beckmann,
//! isotropic or anisotropic, as Mitsuba 3's `MicrofacetDistribution`
//! (`include/mitsuba/render/microfacet.h`).
//!
//! Roughness is given as Mitsuba's `alpha` directly (no remapping): for
//! Beckmann it is the RMS slope of the microfacets, for GGX the matching
//! scale of its long-tailed slope distribution; 0 a perfect mirror and 1 very
//! rough. A user-facing "roughness" r in Disney's sense would be `alpha = r²`;
//! the scene format owns that choice. Every rough BSDF takes a [`Microfacet`].
//!
//! An anisotropic distribution has one roughness along the local x axis
//! (`alpha_u`, the shading frame's first tangent, which follows `dp/du`) and
//! another along y (`alpha_v`): the isotropic one stretched by `(alpha_u,
//! alpha_v)` instead of `(alpha, alpha)`, so
//! `D(m) = D₁(−m.x/(αu m.z), −m.y/(αv m.z))/(αu αv cos⁴θm)` in slope space and
//! `G1` with the projected roughness `√(αu² cos²φ + αv² sin²φ)`. An isotropic
//! [`Microfacet`] (`alpha_u == alpha_v`) computes exactly what it did before
//! anisotropy was added, bit for bit: where the two forms differ in rounding
//! the isotropic one keeps its own.
//!
//! Shadowing–masking is Smith's separable form `G = G1(wo)·G1(wi)`
//! (Mitsuba's default): exact for GGX, and for Beckmann Mitsuba's rational
//! fit of Smith's `G1` (under 0.35 % from the exact erf form, Walter et al.
//! 2007, eq. 27). Normals are sampled from the distribution of normals
//! visible from `wo`, with pdf `D_wo(m) = G1(wo)·max(0, wo·m)·D(m)/wo.z`:
//! - GGX by Heitz 2018, "Sampling the GGX Distribution of Visible Normals",
//!   JCGT 7(4), listing 1 (stretch `wo`, sample the projected hemisphere,
//!   unstretch). Mitsuba maps the square to the same density through slope
//!   space, so samples differ but not their distribution.
//! - Beckmann as Mitsuba does (Heitz & d'Eon 2014, with Jakob's "An Improved
//!   Visible Normal Sampling Routine for the Beckmann Distribution"): stretch
//!   `wo`, draw the slope along its azimuth by three Newton steps on the
//!   visible slope CDF in erf space, the other slope by `erfinv`, rotate and
//!   unstretch. `erf` and `erfinv` are our own `f32` fits (`bsdf/special.rs`).
//!
//! Mitsuba's `sample_visible = false` alternative, sampling `D(m)·cos θm`
//! itself, is [`Microfacet::sample_normal`]; Prism's BSDFs always sample
//! visible normals, Mitsuba's default.

use super::special::{erf, erfinv};
use crate::math::{Vec2, Vec3};
use crate::settings::{Named, named_text};
use std::f32::consts::{FRAC_1_PI, FRAC_2_SQRT_PI, PI, TAU};

/// The microfacet normal distribution of a rough surface (Mitsuba's
/// `distribution` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Distribution {
    /// GGX / Trowbridge–Reitz: long tails, a soft halo around highlights.
    /// Prism's default.
    #[default]
    Ggx,
    /// Beckmann: the slopes of a Gaussian random surface, a tighter
    /// highlight. Mitsuba's default.
    Beckmann,
}

impl Named for Distribution {
    const WHAT: &'static str = "microfacet distribution";
    const ALL: &'static [Self] = &[Distribution::Ggx, Distribution::Beckmann];
    fn name(self) -> &'static str {
        match self {
            Distribution::Ggx => "ggx",
            Distribution::Beckmann => "beckmann",
        }
    }
}
named_text!(Distribution);

/// A microfacet distribution: which one, and its roughness along each
/// tangent of the local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    /// GGX or Beckmann.
    pub distribution: Distribution,
    /// Roughness along the local x axis (Mitsuba's `alpha_u`; its `alpha`
    /// when isotropic), > 0.
    pub alpha_u: f32,
    /// Roughness along the local y axis (Mitsuba's `alpha_v`), > 0; equal to
    /// `alpha_u` for an isotropic distribution.
    pub alpha_v: f32,
}

/// `1/√π`.
const FRAC_1_SQRT_PI: f32 = 0.5 * FRAC_2_SQRT_PI;

impl Microfacet {
    /// The isotropic distribution with roughness `alpha`, clamped to ≥ 1e-4
    /// as in Mitsuba, so the density stays finite in f32.
    pub fn new(distribution: Distribution, alpha: f32) -> Self {
        let alpha = alpha.max(1e-4);
        Self { distribution, alpha_u: alpha, alpha_v: alpha }
    }

    /// The anisotropic distribution with roughness `alpha_u` along the local
    /// x axis and `alpha_v` along y, each clamped to ≥ 1e-4 (Mitsuba's
    /// `alpha_u`, `alpha_v`). Equal roughnesses give [`Microfacet::new`].
    pub fn anisotropic(distribution: Distribution, alpha_u: f32, alpha_v: f32) -> Self {
        Self { distribution, alpha_u: alpha_u.max(1e-4), alpha_v: alpha_v.max(1e-4) }
    }

    /// Whether the roughness is the same in every direction.
    #[inline]
    pub fn is_isotropic(&self) -> bool {
        self.alpha_u == self.alpha_v
    }

    /// The roughness of an isotropic distribution (`alpha_u` of an anisotropic one).
    #[inline]
    pub fn alpha(&self) -> f32 {
        self.alpha_u
    }

    /// GGX with roughness `alpha`.
    pub fn ggx(alpha: f32) -> Self {
        Self::new(Distribution::Ggx, alpha)
    }

    /// Beckmann with roughness `alpha`.
    pub fn beckmann(alpha: f32) -> Self {
        Self::new(Distribution::Beckmann, alpha)
    }

    /// Normal distribution `D(m)` for a unit half vector `m` (0 below the surface).
    /// Normalised so that `∫ D(m)·cos θm dm = 1`.
    pub fn d(&self, m: Vec3) -> f32 {
        let (au, av) = (self.alpha_u, self.alpha_v);
        let a2 = au * av;
        let c2 = m.z * m.z;
        match self.distribution {
            Distribution::Ggx if self.is_isotropic() => {
                if m.z <= 0.0 {
                    return 0.0;
                }
                let t = c2 * (a2 - 1.0) + 1.0;
                a2 * FRAC_1_PI / (t * t)
            }
            Distribution::Ggx => {
                // 1/(π αu αv (x²/αu² + y²/αv² + z²)²), Mitsuba's guard.
                let (x, y) = (m.x / au, m.y / av);
                let t = x * x + y * y + c2;
                let d = FRAC_1_PI / (a2 * t * t);
                if d * m.z > 1e-20 { d } else { 0.0 }
            }
            Distribution::Beckmann => {
                let (x, y) = (m.x / au, m.y / av);
                let d = (-(x * x + y * y) / c2).exp() / (PI * a2 * c2 * c2);
                // Mitsuba's guard: no density below the surface or so small
                // that later products lose it (also catches 0/0 at m.z = 0).
                if d * m.z > 1e-20 { d } else { 0.0 }
            }
        }
    }

    /// Smith's monodirectional masking `G1(v, m)`, 0 where `m` is
    /// back-facing with respect to `v` (its side of the surface must agree
    /// with `v`'s). GGX: `2/(1 + √(1 + α²tan²θv))`. Beckmann, with
    /// `a = 1/(α tan θv)`: 1 for `a ≥ 1.6`, else
    /// `(3.535a + 2.181a²)/(1 + 2.276a + 2.577a²)`. Anisotropic: α is the
    /// roughness projected on the azimuth of `v`, `α² tan²θv =
    /// ((αu v.x)² + (αv v.y)²)/v.z²`.
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let z2 = v.z * v.z;
        if !self.is_isotropic() {
            let (x, y) = (self.alpha_u * v.x, self.alpha_v * v.y);
            return self.g1_projected(x * x + y * y, z2);
        }
        let a2 = self.alpha_u * self.alpha_u;
        match self.distribution {
            Distribution::Ggx => {
                // 2|z| / (|z| + √(α²(1 − z²) + z²)): the tan² form without dividing by z.
                let z = v.z.abs();
                2.0 * z / (z + (a2 * (1.0 - z2).max(0.0) + z2).sqrt())
            }
            Distribution::Beckmann => {
                let xy = a2 * (v.x * v.x + v.y * v.y);
                if xy == 0.0 {
                    return 1.0;
                }
                let a = (z2 / xy).sqrt();
                if a >= 1.6 {
                    return 1.0;
                }
                (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
            }
        }
    }

    /// `G1` of an anisotropic distribution from `(αu v.x)² + (αv v.y)²` and
    /// `v.z²` (Mitsuba's `smith_g1`).
    fn g1_projected(&self, xy: f32, z2: f32) -> f32 {
        if xy == 0.0 {
            return 1.0;
        }
        match self.distribution {
            Distribution::Ggx => {
                let z = z2.sqrt();
                2.0 * z / (z + (xy + z2).sqrt())
            }
            Distribution::Beckmann => {
                let a = (z2 / xy).sqrt();
                if a >= 1.6 {
                    return 1.0;
                }
                (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
            }
        }
    }

    /// Separable shadowing–masking `G1(wo, m)·G1(wi, m)`.
    pub fn g(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.g1(wo, m) * self.g1(wi, m)
    }

    /// A normal visible from `wo` (which must have `wo.z > 0`), distributed by
    /// `D_wo` (the module docs say how each distribution draws it).
    pub fn sample_visible(&self, wo: Vec3, u: Vec2) -> Vec3 {
        match self.distribution {
            Distribution::Ggx => self.ggx_visible(wo, u),
            Distribution::Beckmann => self.sample_visible_slopes(wo, u),
        }
    }

    /// A normal visible from `wo`, by Mitsuba's own map of the square
    /// (`MicrofacetDistribution::sample`): stretch `wo`, draw the slopes of a
    /// normal visible from it on the α = 1 surface (`sample_visible_11`),
    /// rotate them to its azimuth, unstretch. The same density as
    /// [`Microfacet::sample_visible`], and for Beckmann the same map; for GGX
    /// the map differs from Heitz's, which is what quadratures over the square
    /// notice ([`RoughCoat`](super::RoughCoat) integrates over it as Mitsuba does).
    pub fn sample_visible_slopes(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let view = self.stretch(wo);
        let slope = match self.distribution {
            Distribution::Ggx => ggx_slopes(view.cos_theta, u),
            Distribution::Beckmann => beckmann_slopes(view.cos_theta, u),
        };
        view.normal(slope)
    }

    /// [`Microfacet::sample_visible_slopes`] at every node `(nodes[i],
    /// nodes[j])` of a tensor grid on the square, in the order `j·n + i`,
    /// with the same bits. Beckmann's two slopes each depend on one
    /// coordinate, so it draws each once per column and row: 256 slopes
    /// instead of 32 768 for a 128 × 128 grid.
    pub fn sample_visible_slopes_grid(&self, wo: Vec3, nodes: &[f32]) -> Vec<Vec3> {
        let view = self.stretch(wo);
        let mut out = Vec::with_capacity(nodes.len() * nodes.len());
        match self.distribution {
            Distribution::Ggx => {
                for &y in nodes {
                    out.extend(nodes.iter().map(|&x| view.normal(ggx_slopes(view.cos_theta, Vec2::new(x, y)))));
                }
            }
            Distribution::Beckmann => {
                let xs: Vec<f32> = nodes.iter().map(|&x| beckmann_slope_x(view.cos_theta, x)).collect();
                for &y in nodes {
                    let sy = beckmann_slope_y(y);
                    out.extend(xs.iter().map(|&sx| view.normal(Vec2::new(sx, sy))));
                }
            }
        }
        out
    }

    /// The stretched view of Mitsuba's sampler: `wo` scaled to the α = 1
    /// configuration, its polar cosine and azimuth.
    fn stretch(&self, wo: Vec3) -> Stretched {
        let (alpha_u, alpha_v) = (self.alpha_u, self.alpha_v);
        let v = Vec3::new(alpha_u * wo.x, alpha_v * wo.y, wo.z).normalize();
        let (sin_phi, cos_phi) = sincos_phi(v);
        Stretched { alpha_u, alpha_v, cos_theta: v.z, sin_phi, cos_phi }
    }

    /// Pdf of [`Microfacet::sample_visible`]: `G1(wo, m)·max(0, wo·m)·D(m)/wo.z`.
    pub fn pdf_visible(&self, wo: Vec3, m: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        self.g1(wo, m) * wo.dot(m).max(0.0) * self.d(m) / wo.z
    }

    /// A normal distributed by `D(m)·cos θm`, whatever the direction of view
    /// (Mitsuba's `sample_visible = false`): the azimuth uniform (anisotropic:
    /// `tan φ = (αv/αu) tan 2πu`, Mitsuba's map), the polar angle by
    /// inverting the distribution's radial CDF at the roughness of that azimuth.
    pub fn sample_normal(&self, u: Vec2) -> Vec3 {
        let (sin_phi, cos_phi, a2) = if self.is_isotropic() {
            let (s, c) = (TAU * u.y).sin_cos();
            (s, c, self.alpha_u * self.alpha_u)
        } else {
            let tmp = self.alpha_v / self.alpha_u * (TAU * u.y).tan();
            let cos_phi = (1.0 / (tmp * tmp + 1.0).sqrt()).copysign((u.y - 0.5).abs() - 0.25);
            let sin_phi = cos_phi * tmp;
            let (cu, sv) = (cos_phi / self.alpha_u, sin_phi / self.alpha_v);
            (sin_phi, cos_phi, 1.0 / (cu * cu + sv * sv))
        };
        let cos_theta = match self.distribution {
            Distribution::Ggx => 1.0 / (1.0 + a2 * u.x / (1.0 - u.x)).sqrt(),
            Distribution::Beckmann => 1.0 / (1.0 - a2 * (1.0 - u.x).ln()).sqrt(),
        };
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        Vec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta)
    }

    /// Pdf of [`Microfacet::sample_normal`]: `D(m)·cos θm`.
    pub fn pdf_normal(&self, m: Vec3) -> f32 {
        self.d(m) * m.z.max(0.0)
    }

    /// Heitz 2018, listing 1 (stretched by `alpha_u` along x, `alpha_v` along y).
    fn ggx_visible(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let (au, av) = (self.alpha_u, self.alpha_v);
        let vh = Vec3::new(au * wo.x, av * wo.y, wo.z).normalize();
        let len2 = vh.x * vh.x + vh.y * vh.y;
        let t1 = if len2 > 0.0 { Vec3::new(-vh.y, vh.x, 0.0) / len2.sqrt() } else { Vec3::X };
        let t2 = vh.cross(t1);
        let r = u.x.sqrt();
        let phi = TAU * u.y;
        let p1 = r * phi.cos();
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * (r * phi.sin());
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
        Vec3::new(au * nh.x, av * nh.y, nh.z.max(1e-6)).normalize()
    }
}

/// A direction of view stretched to α = 1 ([`Microfacet::stretch`]).
struct Stretched {
    alpha_u: f32,
    alpha_v: f32,
    cos_theta: f32,
    sin_phi: f32,
    cos_phi: f32,
}

impl Stretched {
    /// The normal of the slopes drawn for azimuth 0, rotated to the view's
    /// azimuth and unstretched.
    #[inline]
    fn normal(&self, slope: Vec2) -> Vec3 {
        let sx = (self.cos_phi * slope.x - self.sin_phi * slope.y) * self.alpha_u;
        let sy = (self.sin_phi * slope.x + self.cos_phi * slope.y) * self.alpha_v;
        Vec3::new(-sx, -sy, 1.0).normalize()
    }
}

/// Sine and cosine of the azimuth of `v`, (0, 1) for a direction along the
/// normal (Mitsuba's `Frame3f::sincos_phi`).
fn sincos_phi(v: Vec3) -> (f32, f32) {
    let s2 = v.x * v.x + v.y * v.y;
    // drjit's Epsilon<float> is 2⁻²⁴.
    if s2 <= 4.0 * 2f32.powi(-24) {
        return (0.0, 1.0);
    }
    let inv = 1.0 / s2.sqrt();
    ((v.y * inv).clamp(-1.0, 1.0), (v.x * inv).clamp(-1.0, 1.0))
}

/// Slopes of a normal visible from a direction at polar cosine `cos_theta`
/// and azimuth 0 on the α = 1 GGX surface (Mitsuba's `sample_visible_11`):
/// a point of the disk, squeezed towards the visible half, lifted to the
/// hemisphere and read as a slope (Heitz 2018 in slope space).
fn ggx_slopes(cos_theta: f32, u: Vec2) -> Vec2 {
    let p = crate::sampler::square_to_disk(u);
    let s = 0.5 * (1.0 + cos_theta);
    let y = (1.0 - p.x * p.x).max(0.0).sqrt() * (1.0 - s) + p.y * s;
    let z = (1.0 - p.x * p.x - y * y).max(0.0).sqrt();
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let norm = 1.0 / (sin_theta * y + cos_theta * z);
    Vec2::new((cos_theta * y - sin_theta * z) * norm, p.x * norm)
}

/// Slopes of a normal visible from a direction at polar cosine `cos_theta`
/// and azimuth 0 on the α = 1 Beckmann surface, whose slopes are
/// independent normals of variance ½ (Mitsuba's `sample_visible_11`). The
/// slope along the azimuth has the visible CDF
/// `C(x̃) ∝ 1 + x + tan θ/√π·exp(−erfinv(x)²)` in `x = erf(x̃)`, inverted by
/// Newton's method from the θ = 90° solution; the other slope is Gaussian.
pub(crate) fn beckmann_slopes(cos_theta: f32, u: Vec2) -> Vec2 {
    Vec2::new(beckmann_slope_x(cos_theta, u.x), beckmann_slope_y(u.y))
}

/// The slope along the azimuth of [`beckmann_slopes`], from `u ∈ [0, 1]`.
fn beckmann_slope_x(cos_theta: f32, u: f32) -> f32 {
    let tan_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt() / cos_theta;
    let cot_theta = 1.0 / tan_theta;
    // The search interval in erf space is (−1, maxval].
    let maxval = erf(cot_theta);
    let u = u.clamp(1e-6, 1.0 - 1e-6);
    let mut x = maxval - (maxval + 1.0) * erf((-u.ln()).sqrt());
    // The CDF's normalisation, applied to the target rather than the CDF.
    let target = u * (1.0 + maxval + FRAC_1_SQRT_PI * tan_theta * (-cot_theta * cot_theta).exp());
    for _ in 0..3 {
        let slope = erfinv(x);
        let value = 1.0 + x + FRAC_1_SQRT_PI * tan_theta * (-slope * slope).exp() - target;
        let derivative = 1.0 - slope * tan_theta;
        x -= value / derivative;
    }
    erfinv(x)
}

/// The slope across the azimuth of [`beckmann_slopes`]: a Gaussian of
/// variance ½, from `u ∈ [0, 1]`.
fn beckmann_slope_y(u: f32) -> f32 {
    erfinv(2.0 * u.clamp(1e-6, 1.0 - 1e-6) - 1.0)
}

/// The distribution of a rough BSDF's `alpha` and optional `alpha_v`
/// (`None`: isotropic).
#[inline]
pub(crate) fn microfacet(distribution: Distribution, alpha: f32, alpha_v: Option<f32>) -> Microfacet {
    match alpha_v {
        None => Microfacet::new(distribution, alpha),
        Some(v) => Microfacet::anisotropic(distribution, alpha, v),
    }
}
