//! Two materials mixed by a weight: Mitsuba 3's `blendbsdf` and pbrt-v4's
//! `mix`, which mix alike in expectation but not in how they sample.

use super::{Emission, Material};
use crate::settings::{Named, named_text};
use crate::texture::TextureId;

/// How a [`BlendMaterial`] mixes its two materials.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BlendMode {
    /// Mitsuba 3's `blendbsdf`: one BSDF `(1 − w)·f₀ + w·f₁` whose `eval`
    /// and `pdf` mix the two (so next-event estimation and MIS see the
    /// mixture); a sample comes from one of them, chosen by its weight, and
    /// its weight and pdf are then those of the mixture at that direction
    /// (as Mitsuba 3.9.1 returns them).
    #[default]
    Mixture,
    /// pbrt-v4's `mix`: at each hit one of the two materials, the second
    /// with probability `w`, shades the hit alone (pbrt's `ChooseMaterial`).
    /// Prism draws the choice from the sample's random numbers (one
    /// dimension), where pbrt hashes the hit point and direction: the same
    /// expectation.
    Stochastic,
}

impl Named for BlendMode {
    const WHAT: &'static str = "blend mode";
    const ALL: &'static [Self] = &[BlendMode::Mixture, BlendMode::Stochastic];
    fn name(self) -> &'static str {
        match self {
            BlendMode::Mixture => "mixture",
            BlendMode::Stochastic => "stochastic",
        }
    }
}
named_text!(BlendMode);

/// Two materials in proportion `1 − w : w`.
#[derive(Clone, Debug, PartialEq)]
pub struct BlendMaterial {
    /// `w`, the share of the second material (a texture's first channel,
    /// clamped to [0, 1]).
    pub weight: TextureId,
    /// The first (`w = 0`) and the second (`w = 1`).
    pub materials: Box<[Material; 2]>,
    /// How they are mixed.
    pub mode: BlendMode,
    /// Light the surface emits (its own: not the emission of either part).
    pub emission: Option<Emission>,
}

impl BlendMaterial {
    /// The material the weight `w` (clamped) favours: the second from 0.5 on.
    pub fn favoured(&self, w: f32) -> &Material {
        &self.materials[usize::from(w >= 0.5)]
    }

    /// [`BlendMode::Stochastic`]'s choice at weight `w` for a uniform `u`
    /// in [0, 1), as pbrt-v4's `MixMaterial::ChooseMaterial`: the first at
    /// `w ≤ 0`, the second at `w ≥ 1`, else the first where `w < u`.
    #[inline]
    pub fn choose(&self, w: f32, u: f32) -> &Material {
        let second = if w <= 0.0 {
            false
        } else if w >= 1.0 {
            true
        } else {
            !(w < u)
        };
        &self.materials[usize::from(second)]
    }
}
