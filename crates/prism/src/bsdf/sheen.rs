//! `KHR_materials_sheen`'s fibre lobe: the "Charlie" distribution of Conty
//! Estevez and Kulla 2017 ("Production Friendly Microfacet Sheen BRDF") with
//! their shadowing `Λ` (the extension's "Charlie" visibility, the one that
//! keeps the albedo scaling energy conserving), and the directional albedo
//! `E(μ, roughness)` that the albedo scaling reads.
//!
//! `E` is a table over `μ = n·v` and the sheen roughness (the extension's
//! lookup axes, μ in √μ steps), made on first use by quadrature of this
//! very lobe — not Enterprise PBR's printed table nor a fit — and read
//! bilinearly.

use crate::math::Vec3;
use std::f32::consts::PI;
use std::sync::OnceLock;

/// The smallest `α = sheenRoughness²`: `sin(θh)^(1/α)` stays finite in f32
/// and the lobe a narrow band at grazing angles.
const MIN_ALPHA: f32 = 1e-3;

/// Table nodes along `μ` and along the roughness.
const NODES: usize = 48;

/// `α` of a sheen roughness (clamped to [0, 1]).
#[inline]
pub(crate) fn alpha(roughness: f32) -> f32 {
    let r = roughness.clamp(0.0, 1.0);
    (r * r).max(MIN_ALPHA)
}

/// The Charlie distribution `(2 + 1/α)·sin(θh)^(1/α)/(2π)` of a unit `h`.
#[inline]
pub(crate) fn d(alpha: f32, h: Vec3) -> f32 {
    let sin2 = (h.x * h.x + h.y * h.y).max(0.0);
    let inv = 1.0 / alpha;
    (2.0 + inv) * sin2.powf(0.5 * inv) / (2.0 * PI)
}

/// Conty Estevez and Kulla's fit `L(x)` of the shadowing exponent,
/// interpolated between their α = 0 and α = 1 coefficients by `(1 − α)²`.
#[inline]
fn l(x: f32, alpha: f32) -> f32 {
    let t = (1.0 - alpha) * (1.0 - alpha);
    let mix = |a: f32, b: f32| a + (b - a) * t;
    let (a, b, c) = (mix(21.5473, 25.3245), mix(3.82987, 3.32435), mix(0.19823, 0.16801));
    let (dd, e) = (mix(-1.97760, -1.27393), mix(-4.32054, -4.85967));
    a / (1.0 + b * x.powf(c)) + dd * x + e
}

/// Their `Λ(cos θ)`: `exp(L(cos θ))` below 1/2, mirrored above so that it is
/// smooth at 1/2.
#[inline]
fn lambda(cos: f32, alpha: f32) -> f32 {
    let c = cos.abs();
    if c < 0.5 { l(c, alpha).exp() } else { (2.0 * l(0.5, alpha) - l(1.0 - c, alpha)).exp() }
}

/// `sheen_brdf = D·G/(4|n·l||n·v|)` with `G = 1/(1 + Λ(v) + Λ(l))`, for
/// `wo`, `wi` above the surface (0 otherwise). No colour, no cosine.
#[inline]
pub(crate) fn brdf(alpha: f32, wo: Vec3, wi: Vec3) -> f32 {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    let h = (wo + wi).normalize();
    let g = 1.0 / (1.0 + lambda(wo.z, alpha) + lambda(wi.z, alpha));
    d(alpha, h) * g / (4.0 * wo.z * wi.z)
}

/// `E(μ, r) = ∫ sheen_brdf·cos dωi` by the midpoint rule: θ in equal steps
/// (the lobe at low roughness is a band near the horizon, which steps in
/// cos θ would cross too coarsely), φ over half the circle (the lobe is
/// symmetric about the plane of `wo`).
fn albedo_quadrature(mu: f32, roughness: f32) -> f32 {
    const THETA: usize = 128;
    const PHI: usize = 64;
    let alpha = alpha(roughness);
    let mu = mu.clamp(1e-4, 1.0);
    let wo = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
    let (dt, dp) = (0.5 * PI / THETA as f32, PI / PHI as f32);
    let mut sum = 0.0f64;
    for i in 0..THETA {
        let theta = (i as f32 + 0.5) * dt;
        let (s, c) = theta.sin_cos();
        let mut ring = 0.0f64;
        for j in 0..PHI {
            let phi = (j as f32 + 0.5) * dp;
            let wi = Vec3::new(s * phi.cos(), s * phi.sin(), c);
            ring += f64::from(brdf(alpha, wo, wi) * c);
        }
        sum += ring * f64::from(s);
    }
    (2.0 * sum * f64::from(dt) * f64::from(dp)) as f32
}

/// The albedo table, `NODES × NODES` over √μ (rows: `E` is steepest at
/// grazing angles) and the roughness, both from 0 to 1.
fn table() -> &'static [f32] {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let node = |k: usize| k as f32 / (NODES - 1) as f32;
        let mu = |k: usize| node(k) * node(k);
        (0..NODES * NODES).map(|k| albedo_quadrature(mu(k / NODES), node(k % NODES)).clamp(0.0, 1.0)).collect()
    })
}

/// The sheen lobe's directional albedo `E(μ)` at roughness `roughness`,
/// bilinear in the table.
pub(crate) fn albedo(mu: f32, roughness: f32) -> f32 {
    let t = table();
    let scale = (NODES - 1) as f32;
    let (x, y) = (mu.abs().clamp(0.0, 1.0).sqrt() * scale, roughness.clamp(0.0, 1.0) * scale);
    let (i, j) = ((x as usize).min(NODES - 2), (y as usize).min(NODES - 2));
    let (fx, fy) = (x - i as f32, y - j as f32);
    let at = |a: usize, b: usize| t[a * NODES + b];
    let row = |a: usize| at(a, j) * (1.0 - fy) + at(a, j + 1) * fy;
    row(i) * (1.0 - fx) + row(i + 1) * fx
}

#[cfg(test)]
pub(crate) fn albedo_exact(mu: f32, roughness: f32) -> f32 {
    albedo_quadrature(mu, roughness)
}
