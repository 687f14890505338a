//! pbrt-v4's stochastic layered BSDF (`LayeredBxDF` of `src/pbrt/bxdfs.h`;
//! *Physically Based Rendering*, 4th ed., §14.3): a dielectric coat over a
//! diffuse or conductor base, with a slab of homogeneous medium of unit
//! extinction between them (`thickness` optical depths, single-scattering
//! `albedo`, Henyey–Greenstein `g`). It is what pbrt's `coateddiffuse` and
//! `coatedconductor` materials render with.
//!
//! There is no closed form: [`Layered::eval`] estimates `f` by `samples`
//! random walks between the interfaces (each with next-event estimation
//! towards `wi` and multiple importance sampling), [`Layered::pdf`] estimates
//! the density by the first few scattering events mixed with a uniform one,
//! and [`Layered::sample`] follows one walk out and returns its weight, which
//! is an unbiased estimate of `f·cos/pdf` for the direction it leaves by.
//! The returned `pdf` is [`Layered::pdf`]'s estimate (what pbrt's path
//! tracer uses for multiple importance sampling when a sample's pdf is
//! "proportional").
//!
//! **Determinism.** The walks draw their random numbers from a PCG32 seeded,
//! as pbrt seeds them, by a hash of the directions (eval: `wo` then `wi`; pdf:
//! `wi` then `wo`; sample: `wo` then the sample's own `u_lobe, u`), mixed
//! with [`Layered::key`], a number the integrator draws from the pixel's
//! sample stream at each hit (where pbrt mixes in its global seed). So a
//! render is a function of (seed, pixel, sample index) as every other, the
//! same bits for any thread count, and repeated calls at one hit with the
//! same directions agree.
//!
//! Prism's conventions hold: [`Layered::eval`] includes `|cos θi|`, and the
//! BSDF is one-sided (black unless `wo.z > 0` and `wi.z > 0`; the material
//! makes it two-sided by flipping the normal, as pbrt's `twoSided` flips
//! both directions). The base never transmits, so only the walk's reflection
//! case of pbrt's code is here.

use super::BsdfSample;
use super::layer::{Coat, LayerBase, Lobes, Mode, Phase, Scatter, Trowbridge};
use crate::math::{Color, Vec2, Vec3};
use crate::sampler::{Pcg32, mix64};
use std::f32::consts::PI;

/// A dielectric coat over a base, with a scattering slab between them.
#[derive(Clone, Debug, PartialEq)]
pub struct Layered {
    /// The coat's index of refraction relative to the outside.
    pub eta: f32,
    /// The coat's GGX α (pbrt's Trowbridge–Reitz); below 10⁻³ smooth.
    pub alpha: f32,
    /// What is under the coat.
    pub base: LayerBase,
    /// Optical depth of the slab (its extinction is 1 per unit).
    pub thickness: f32,
    /// Single-scattering albedo of the slab; zero for a clear slab that
    /// only attenuates.
    pub albedo: Color,
    /// Henyey–Greenstein asymmetry of the slab, in [−1, 1].
    pub g: f32,
    /// Scattering events a walk may take before it is dropped.
    pub max_depth: u32,
    /// Walks averaged per evaluation of `f` and of the pdf.
    pub samples: u32,
    /// Mixed into every walk's seed: drawn per hit from the sample stream.
    pub key: u32,
}

/// pbrt's `PowerHeuristic(1, f, 1, g)`.
fn power(f: f32, g: f32) -> f32 {
    let (f2, g2) = (f * f, g * g);
    if f2.is_infinite() { 1.0 } else { f2 / (f2 + g2) }
}

/// Transmittance across a slab of optical depth `dz` along `w`.
fn tr(dz: f32, w: Vec3) -> f32 {
    if dz.abs() <= f32::MIN_POSITIVE { 1.0 } else { (-(dz / w.z).abs()).exp() }
}

/// A 64-bit hash of a few numbers' bits.
fn hash(values: &[f32]) -> u64 {
    values.iter().fold(0x243f_6a88_85a3_08d3, |h, v| mix64(h ^ u64::from(v.to_bits())))
}

/// The walk's random numbers: uniform in [0, 1).
struct Walk(Pcg32);

impl Walk {
    fn new(key: u32, a: &[f32], b: &[f32]) -> Self {
        Walk(Pcg32::new(mix64(u64::from(key)) ^ hash(a), hash(b)))
    }
    fn r(&mut self) -> f32 {
        self.0.next_f32()
    }
    fn r2(&mut self) -> Vec2 {
        let x = self.r();
        Vec2::new(x, self.r())
    }
}

fn dir(v: Vec3) -> [f32; 3] {
    [v.x, v.y, v.z]
}

impl Layered {
    fn coat(&self) -> Coat {
        Coat { eta: self.eta, rough: Trowbridge::new(self.alpha) }
    }

    fn clear(&self) -> bool {
        self.albedo.max_element() <= 0.0
    }

    fn depth(&self) -> f32 {
        self.thickness.max(f32::MIN_POSITIVE)
    }

    /// Whether every lobe is a delta: a smooth coat over a smooth metal
    /// through a clear slab.
    pub fn is_delta(&self) -> bool {
        self.coat().specular() && self.base.specular() && self.clear()
    }

    /// An estimate of `f(wo, wi)·cos θi` by [`Layered::samples`] walks.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        self.estimate(wo, wi, true)
    }

    /// pbrt's estimate of `f·cos`, with `mis`; without, next-event estimation
    /// alone. pbrt weighs each exit through a rough coat by the power
    /// heuristic over two strategies, but takes the second's pdf the wrong
    /// way round (`top.PDF(−w, wi)` where the first sampled `wi → −w`), so
    /// the weights sum past 1 and a rough coat's `f` comes out several per
    /// cent above what its walks sample (pbrt-v4 issue #187, still open).
    /// Prism renders as pbrt does; the tests use `mis = false`, which is
    /// unbiased, to check the walk itself.
    pub(crate) fn estimate(&self, wo: Vec3, wi: Vec3, mis: bool) -> Color {
        let power = |a: f32, b: f32| if mis { power(a, b) } else { 1.0 };
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Color::ZERO;
        }
        let (top, bottom, thickness) = (self.coat(), &self.base, self.depth());
        let phase = Phase { g: self.g };
        let n = self.samples.max(1);
        let exit_z = thickness;
        let mut f = Color::splat(n as f32 * top.f(wo, wi, Mode::Radiance));
        let mut rng = Walk::new(self.key, &dir(wo), &dir(wi));
        for _ in 0..n {
            let Some(wos) = top.sample(wo, rng.r(), rng.r2(), Mode::Radiance, Lobes::Transmission) else { continue };
            let Some(wis) = top.sample(wi, rng.r(), rng.r2(), Mode::Importance, Lobes::Transmission) else {
                continue;
            };
            let mut beta = wos.f * wos.wi.z.abs() / wos.pdf;
            let mut z = thickness;
            let mut w = wos.wi;
            for depth in 0..self.max_depth {
                if depth > 3 && beta.max_element() < 0.25 {
                    let q = (1.0 - beta.max_element()).max(0.0);
                    if rng.r() < q {
                        break;
                    }
                    beta /= 1.0 - q;
                }
                if self.clear() {
                    z = if z == thickness { 0.0 } else { thickness };
                    beta *= tr(thickness, w);
                } else {
                    let dz = -(1.0 - rng.r()).ln() * w.z.abs();
                    let zp = if w.z > 0.0 { z + dz } else { z - dz };
                    if zp == z {
                        continue;
                    }
                    if 0.0 < zp && zp < thickness {
                        // Scattering in the slab: next-event estimation out
                        // through the coat along the presampled `wis`.
                        let wt = if top.specular() { 1.0 } else { power(wis.pdf, phase.p(-w, -wis.wi)) };
                        f += beta * self.albedo * phase.p(-w, -wis.wi) * wt * tr(zp - exit_z, wis.wi) * wis.f / wis.pdf;
                        let (pw, pp) = phase.sample(-w, rng.r2());
                        if !(pp > 0.0) || pw.z == 0.0 {
                            continue;
                        }
                        beta *= self.albedo;
                        w = pw;
                        z = zp;
                        if mis && w.z > 0.0 && !top.specular() {
                            let f_exit = top.f(-w, wi, Mode::Radiance);
                            if f_exit > 0.0 {
                                let wt = power(pp, top.pdf(-w, wi, Lobes::Transmission));
                                f += beta * tr(zp - exit_z, pw) * f_exit * wt;
                            }
                        }
                        continue;
                    }
                    z = zp.clamp(0.0, thickness);
                }
                if z == exit_z {
                    // Reflection back down at the coat.
                    let Some(bs) = top.sample(-w, rng.r(), rng.r2(), Mode::Radiance, Lobes::Reflection) else { break };
                    beta *= bs.f * bs.wi.z.abs() / bs.pdf;
                    w = bs.wi;
                } else {
                    if !bottom.specular() {
                        let wt = if top.specular() { 1.0 } else { power(wis.pdf, bottom.pdf(-w, -wis.wi, Lobes::All)) };
                        f += beta * bottom.f(-w, -wis.wi) * wis.wi.z.abs() * wt * tr(thickness, wis.wi) * wis.f
                            / wis.pdf;
                    }
                    let Some(bs) = bottom.sample(-w, rng.r2(), Lobes::Reflection) else { break };
                    beta *= bs.f * bs.wi.z.abs() / bs.pdf;
                    w = bs.wi;
                    if mis && !top.specular() {
                        let f_exit = top.f(-w, wi, Mode::Radiance);
                        if f_exit > 0.0 {
                            let wt = if bottom.specular() {
                                1.0
                            } else {
                                power(bs.pdf, top.pdf(-w, wi, Lobes::Transmission))
                            };
                            f += beta * tr(thickness, bs.wi) * f_exit * wt;
                        }
                    }
                }
            }
        }
        f / n as f32 * wi.z
    }

    /// An estimate of the density of [`Layered::sample`], mixed 9 : 1 with
    /// the uniform density on the sphere (so it is never 0 where a walk can
    /// leave).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let (top, bottom) = (self.coat(), &self.base);
        let n = self.samples.max(1);
        let mut rng = Walk::new(self.key, &dir(wi), &dir(wo));
        let mut sum = n as f32 * top.pdf(wo, wi, Lobes::Reflection);
        let useful = |s: &Scatter| s.f.max_element() > 0.0 && s.pdf > 0.0;
        for _ in 0..n {
            let wos = top.sample(wo, rng.r(), rng.r2(), Mode::Radiance, Lobes::Transmission);
            let wis = top.sample(wi, rng.r(), rng.r2(), Mode::Importance, Lobes::Transmission);
            let (Some(wos), Some(wis)) = (wos.filter(useful), wis.filter(useful)) else { continue };
            if top.specular() {
                sum += bottom.pdf(-wos.wi, -wis.wi, Lobes::All);
                continue;
            }
            let Some(rs) = bottom.sample(-wos.wi, rng.r2(), Lobes::All).filter(useful) else { continue };
            if bottom.specular() {
                sum += top.pdf(-rs.wi, wi, Lobes::All);
            } else {
                let r_pdf = bottom.pdf(-wos.wi, -wis.wi, Lobes::All);
                sum += power(wis.pdf, r_pdf) * r_pdf;
                let t_pdf = top.pdf(-rs.wi, wi, Lobes::All);
                sum += power(rs.pdf, t_pdf) * t_pdf;
            }
        }
        0.1 / (4.0 * PI) + 0.9 * (sum / n as f32)
    }

    /// One walk from `wo` out of the layers: `u_lobe` and `u` choose the
    /// coat's first scattering, the rest come from the walk's own generator.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let (top, bottom, thickness) = (self.coat(), &self.base, self.depth());
        let bs = top.sample(wo, u_lobe, u, Mode::Radiance, Lobes::All)?;
        if !bs.transmission {
            let pdf = if bs.specular { bs.pdf } else { self.pdf(wo, bs.wi) };
            let weight = bs.f * bs.wi.z.abs() / bs.pdf;
            return Some(BsdfSample { wi: bs.wi, weight, pdf, delta: bs.specular, eta: 1.0 });
        }
        let phase = Phase { g: self.g };
        let mut w = bs.wi;
        let mut specular = bs.specular;
        let mut rng = Walk::new(self.key, &dir(wo), &[u_lobe, u.x, u.y]);
        let mut f = bs.f * bs.wi.z.abs();
        let mut pdf = bs.pdf;
        let mut z = thickness;
        for depth in 0..self.max_depth {
            let rr = f.max_element() / pdf;
            if depth > 3 && rr < 0.25 {
                let q = (1.0 - rr).max(0.0);
                if rng.r() < q {
                    return None;
                }
                pdf *= 1.0 - q;
            }
            if w.z == 0.0 {
                return None;
            }
            if self.clear() {
                z = if z == thickness { 0.0 } else { thickness };
                f *= tr(thickness, w);
            } else {
                let dz = -(1.0 - rng.r()).ln() * w.z.abs();
                let zp = if w.z > 0.0 { z + dz } else { z - dz };
                if zp == z {
                    return None;
                }
                if 0.0 < zp && zp < thickness {
                    let (pw, pp) = phase.sample(-w, rng.r2());
                    if !(pp > 0.0) || pw.z == 0.0 {
                        return None;
                    }
                    f *= self.albedo * pp;
                    pdf *= pp;
                    specular = false;
                    w = pw;
                    z = zp;
                    continue;
                }
                z = zp.clamp(0.0, thickness);
            }
            let s = if z == 0.0 {
                bottom.sample(-w, rng.r2(), Lobes::All)
            } else {
                let uc = rng.r();
                top.sample(-w, uc, rng.r2(), Mode::Radiance, Lobes::All)
            }?;
            f *= s.f;
            pdf *= s.pdf;
            specular &= s.specular;
            w = s.wi;
            if s.transmission {
                // Out through the coat: pbrt's `f` and `pdf` of the walk.
                if w.z <= 0.0 {
                    return None;
                }
                let weight = f * w.z / pdf;
                let pdf = if specular { pdf } else { self.pdf(wo, w) };
                return Some(BsdfSample { wi: w, weight, pdf, delta: specular, eta: 1.0 });
            }
            f *= s.wi.z.abs();
        }
        None
    }
}
