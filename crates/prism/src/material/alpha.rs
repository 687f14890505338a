//! Alpha coverage (glTF's `alphaMode`): where a surface is there at all.
//! Unlike a mask's opacity ([`super::Material::Mask`], a BSDF lobe of the
//! path tracer), coverage is tested where rays meet the surface
//! ([`crate::Scene::intersect`], [`crate::Scene::occluded`]), as pbrt-v4
//! tests a shape's `alpha`: a ray that finds the surface absent goes on as
//! if nothing were there, for every integrator and for shadow rays alike,
//! and uses up no bounce.

use crate::math::Vec3;
use crate::texture::TextureId;

/// How coverage decides whether the surface is there (glTF's `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AlphaMode {
    /// Always there: coverage is ignored (glTF's `OPAQUE`).
    Opaque,
    /// There where coverage is at least the cutoff, absent elsewhere: a
    /// cut-out (glTF's `MASK`).
    Mask,
    /// There with probability equal to the coverage, so that the mean is
    /// the alpha blend of the surface over what lies behind (glTF's
    /// `BLEND`, as stochastic transparency; pbrt-v4's shape `alpha`).
    Blend,
}

impl AlphaMode {
    /// The name scene files write (`opaque`, `mask`, `blend`).
    pub fn name(self) -> &'static str {
        match self {
            AlphaMode::Opaque => "opaque",
            AlphaMode::Mask => "mask",
            AlphaMode::Blend => "blend",
        }
    }
}

/// A material's coverage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alpha {
    /// The coverage, from the texture's first channel (an image's alpha
    /// channel is made a texture of its own by whoever decodes it).
    pub coverage: TextureId,
    /// Multiply the coverage by the mesh's vertex alpha (its 1-channel
    /// attribute `vertex_alpha`, glTF's `COLOR_0.a`) where the mesh has one.
    pub vertex_alpha: bool,
    /// How coverage is read.
    pub mode: AlphaMode,
    /// [`AlphaMode::Mask`]'s threshold (glTF's `alphaCutoff`, 0.5 by default).
    pub cutoff: f32,
}

impl Alpha {
    /// Whether the surface of coverage `a` is there for a ray whose uniform
    /// random number is `u` (read only by [`AlphaMode::Blend`]).
    #[inline]
    pub fn present(&self, a: f32, u: impl FnOnce() -> f32) -> bool {
        match self.mode {
            AlphaMode::Opaque => true,
            AlphaMode::Mask => a >= self.cutoff,
            AlphaMode::Blend => a >= 1.0 || (a > 0.0 && u() < a),
        }
    }

    /// The expected presence of a surface of coverage `a`: 0 or 1 for a
    /// cut-out, `a` (in [0, 1]) for a blend; what a light sample on an
    /// emitter with coverage is weighted by.
    #[inline]
    pub fn expected(&self, a: f32) -> f32 {
        match self.mode {
            AlphaMode::Opaque => 1.0,
            AlphaMode::Mask => f32::from(u8::from(a >= self.cutoff)),
            AlphaMode::Blend => a.clamp(0.0, 1.0),
        }
    }
}

/// A uniform number in [0, 1) from a ray's origin and direction: the
/// random number of a stochastic coverage test (pbrt-v4 hashes the ray the
/// same way, `HashFloat(r.o, r.d)`), so that intersection needs no sampler
/// and stays a function of the ray (the same image for any thread count).
#[inline]
pub(crate) fn ray_hash(origin: Vec3, dir: Vec3) -> f32 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for x in [origin.x, origin.y, origin.z, dir.x, dir.y, dir.z] {
        h = mix(h ^ u64::from(x.to_bits()));
    }
    // The top 24 bits, so the value is exact in f32 and below 1.
    (h >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// SplitMix64's finaliser: every input bit reaches every output bit.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mask_is_there_from_the_cutoff_on() {
        let a = Alpha { coverage: TextureId(0), vertex_alpha: false, mode: AlphaMode::Mask, cutoff: 0.5 };
        assert!(a.present(0.5, || unreachable!()));
        assert!(!a.present(0.499_999, || unreachable!()));
        assert_eq!((a.expected(0.7), a.expected(0.2)), (1.0, 0.0));
        let opaque = Alpha { mode: AlphaMode::Opaque, ..a };
        assert!(opaque.present(0.0, || unreachable!()));
    }

    /// The hash of many rays is uniform: the fraction below `a` is `a` to
    /// within a few standard errors, for a stochastic blend's test.
    #[test]
    fn ray_hash_is_uniform() {
        let n = 20_000;
        let blend = Alpha { coverage: TextureId(0), vertex_alpha: false, mode: AlphaMode::Blend, cutoff: 0.5 };
        for a in [0.1f32, 0.5, 0.8] {
            let there = (0..n)
                .filter(|&i| {
                    let (x, y) = ((i % 200) as f32 * 0.01, (i / 200) as f32 * 0.01);
                    let dir = Vec3::new(x - 1.0, y - 0.5, -1.0).normalize();
                    blend.present(a, || ray_hash(Vec3::new(0.0, 0.0, 5.0), dir))
                })
                .count();
            let f = there as f32 / n as f32;
            let sigma = (a * (1.0 - a) / n as f32).sqrt();
            assert!((f - a).abs() < 4.0 * sigma, "{a}: {f}");
        }
        assert!((0..1000).all(|i| (0.0..1.0).contains(&ray_hash(Vec3::splat(i as f32), Vec3::X))));
    }
}
