//! Disney's principled materials as a scene describes them (Mitsuba's
//! `principled` and `principledthin`): every parameter a texture, scalars
//! read from its first channel. [`crate::bsdf::Principled`] and
//! [`crate::bsdf::PrincipledThin`] are what they become at a hit.

use super::Emission;
use crate::bsdf::{Principled, PrincipledRates, PrincipledThin, PrincipledThinRates};
use crate::math::Color;
use crate::texture::TextureId;

/// Disney's principled BSDF (Mitsuba's `principled`): diffuse with
/// retro-reflection, sheen and fake subsurface, anisotropic GGX reflection
/// and transmission, a GTR1 clearcoat. Seen from both sides (its inside
/// shows through `spec_trans`).
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledMaterial {
    /// Base colour.
    pub base_color: TextureId,
    /// Disney roughness (GGX α = roughness²).
    pub roughness: TextureId,
    /// Anisotropy along the surface's tangent (its dp/du).
    pub anisotropic: TextureId,
    /// Metalness.
    pub metallic: TextureId,
    /// Share of the dielectric that transmits.
    pub spec_trans: TextureId,
    /// Share of the dielectric reflection tinted by the base colour.
    pub spec_tint: TextureId,
    /// Sheen strength.
    pub sheen: TextureId,
    /// Share of the sheen tinted by the base colour.
    pub sheen_tint: TextureId,
    /// Blend of the diffuse towards the fake subsurface.
    pub flatness: TextureId,
    /// Clearcoat strength.
    pub clearcoat: TextureId,
    /// Clearcoat glossiness.
    pub clearcoat_gloss: TextureId,
    /// Relative index of refraction (interior over exterior); one number, as
    /// in Mitsuba.
    pub eta: f32,
    /// Sampling rates of the lobes.
    pub rates: PrincipledRates,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

impl PrincipledMaterial {
    /// The BSDF at a point whose textures `tex` reads.
    pub fn bsdf(&self, tex: impl Fn(TextureId) -> Color) -> Principled {
        let s = |id| tex(id).x;
        Principled {
            base_color: tex(self.base_color),
            roughness: s(self.roughness),
            anisotropic: s(self.anisotropic),
            metallic: s(self.metallic),
            spec_trans: s(self.spec_trans),
            eta: self.eta,
            spec_tint: s(self.spec_tint),
            sheen: s(self.sheen),
            sheen_tint: s(self.sheen_tint),
            flatness: s(self.flatness),
            clearcoat: s(self.clearcoat),
            clearcoat_gloss: s(self.clearcoat_gloss),
            rates: self.rates,
        }
    }

    /// Every texture the material reads.
    pub fn textures(&self) -> Vec<TextureId> {
        vec![
            self.base_color,
            self.roughness,
            self.anisotropic,
            self.metallic,
            self.spec_trans,
            self.spec_tint,
            self.sheen,
            self.sheen_tint,
            self.flatness,
            self.clearcoat,
            self.clearcoat_gloss,
        ]
    }
}

/// Disney's thin-sheet principled BSDF (Mitsuba's `principledthin`): the
/// same diffuse and sheen, a diffuse transmission, and a GGX reflection and
/// undeflected GGX transmission; the same from both sides.
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledThinMaterial {
    /// Base colour.
    pub base_color: TextureId,
    /// Disney roughness.
    pub roughness: TextureId,
    /// Anisotropy along the surface's tangent.
    pub anisotropic: TextureId,
    /// Share of the specular lobes.
    pub spec_trans: TextureId,
    /// Index of refraction of the sheet.
    pub eta: TextureId,
    /// Share of the specular reflection tinted by the base colour.
    pub spec_tint: TextureId,
    /// Sheen strength.
    pub sheen: TextureId,
    /// Share of the sheen tinted by the base colour.
    pub sheen_tint: TextureId,
    /// Blend of the diffuse towards the fake subsurface.
    pub flatness: TextureId,
    /// Diffuse transmission, from 0 (none) to 2 (only transmission).
    pub diff_trans: TextureId,
    /// Sampling rates of the lobes.
    pub rates: PrincipledThinRates,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

impl PrincipledThinMaterial {
    /// The BSDF at a point whose textures `tex` reads.
    pub fn bsdf(&self, tex: impl Fn(TextureId) -> Color) -> PrincipledThin {
        let s = |id| tex(id).x;
        PrincipledThin {
            base_color: tex(self.base_color),
            roughness: s(self.roughness),
            anisotropic: s(self.anisotropic),
            spec_trans: s(self.spec_trans),
            eta: s(self.eta),
            spec_tint: s(self.spec_tint),
            sheen: s(self.sheen),
            sheen_tint: s(self.sheen_tint),
            flatness: s(self.flatness),
            diff_trans: s(self.diff_trans),
            rates: self.rates,
        }
    }

    /// Every texture the material reads.
    pub fn textures(&self) -> Vec<TextureId> {
        vec![
            self.base_color,
            self.roughness,
            self.anisotropic,
            self.spec_trans,
            self.eta,
            self.spec_tint,
            self.sheen,
            self.sheen_tint,
            self.flatness,
            self.diff_trans,
        ]
    }
}
