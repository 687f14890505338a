//! Which values of the description a parameter names: each material kind's,
//! light kind's and the camera's numbers and colours, by their TOML keys
//! (`docs/scene-format.md`). Textured values, flags, enumerated choices and
//! counts are not parameters: changing them changes what the build makes,
//! not only its values.

use super::{ParamKind, ParamValue};
use crate::description::{
    Aim, BaseDesc, CameraDesc, LightDesc, LightKind, MaterialDesc, ParamDesc, PbrDesc, PerturbDesc, ProjectionDesc, Val,
};
use crate::error::At;
use prism::Vec3;

/// A value of the description that a parameter reads and writes.
pub(super) enum Field<'a> {
    /// A number.
    Float(&'a mut Val<f32>),
    /// A colour (a number is a grey).
    Color(&'a mut Val<Vec3>),
    /// A position or direction.
    Vector(&'a mut Val<Vec3>),
    /// A material parameter given as a value (a texture name is not a
    /// parameter); `grey`: one number by nature (a roughness), shown as
    /// one while its channels agree.
    Param(&'a mut Val<Vec3>, bool),
    /// An optional colour (a material's `emission`): black when absent.
    Optional(&'a mut Option<Val<Vec3>>),
    /// An optional number with a value when absent (the camera's
    /// `focus_distance`: the distance to `look_at`).
    OptionalFloat(&'a mut Option<Val<f32>>, f32),
}

impl Field<'_> {
    /// Its kind and value.
    pub(super) fn read(&self) -> (ParamKind, ParamValue) {
        match self {
            Field::Float(v) => (ParamKind::Float, ParamValue::Float(v.v)),
            Field::Color(v) => (ParamKind::Color, ParamValue::Vec3(v.v)),
            Field::Vector(v) => (ParamKind::Vector, ParamValue::Vec3(v.v)),
            Field::Param(v, true) if v.v.x == v.v.y && v.v.y == v.v.z => (ParamKind::Float, ParamValue::Float(v.v.x)),
            Field::Param(v, _) => (ParamKind::Color, ParamValue::Vec3(v.v)),
            Field::Optional(v) => (ParamKind::Color, ParamValue::Vec3(v.as_ref().map_or(Vec3::ZERO, |v| v.v))),
            Field::OptionalFloat(v, absent) => {
                (ParamKind::Float, ParamValue::Float(v.as_ref().map_or(*absent, |v| v.v)))
            }
        }
    }

    /// Writes `value`, or says what the field takes.
    pub(super) fn write(self, value: ParamValue) -> Result<(), &'static str> {
        let at = At::Nowhere;
        match (self, value) {
            (Field::Float(v), ParamValue::Float(x)) => *v = Val::new(x, at),
            (Field::Color(v) | Field::Param(v, _), ParamValue::Float(x)) => *v = Val::new(Vec3::splat(x), at),
            (Field::Color(v) | Field::Param(v, _) | Field::Vector(v), ParamValue::Vec3(x)) => *v = Val::new(x, at),
            // Black where there is none is none (as it reads): a blended
            // material may not emit, even black.
            (Field::Optional(v), ParamValue::Float(0.0)) if v.is_none() => {}
            (Field::Optional(v), ParamValue::Vec3(x)) if v.is_none() && x == Vec3::ZERO => {}
            (Field::Optional(v), ParamValue::Float(x)) => *v = Some(Val::new(Vec3::splat(x), at)),
            (Field::Optional(v), ParamValue::Vec3(x)) => *v = Some(Val::new(x, at)),
            (Field::OptionalFloat(v, _), ParamValue::Float(x)) => *v = Some(Val::new(x, at)),
            (f, _) => return Err(f.read().0.expected()),
        }
        Ok(())
    }
}

/// A material parameter given as a value, as a field.
fn param<'a>(out: &mut Vec<(&'static str, Field<'a>)>, key: &'static str, p: &'a mut ParamDesc, grey: bool) {
    if let ParamDesc::Value(v) = p {
        out.push((key, Field::Param(v, grey)));
    }
}

/// [`param`] of an optional one.
fn optional<'a>(out: &mut Vec<(&'static str, Field<'a>)>, key: &'static str, p: &'a mut Option<ParamDesc>, grey: bool) {
    if let Some(p) = p {
        param(out, key, p, grey);
    }
}

/// The parameters of material `m`, by key, in the order of its kind's keys.
pub(super) fn material(m: &mut MaterialDesc) -> Vec<(&'static str, Field<'_>)> {
    let mut f = Vec::new();
    let MaterialDesc { base, ka, kd, ks, exponent, kr, kt, ior, pbr, emission, opacity, perturb, alpha, .. } = m;
    // The kinds whose `color` is their base colour (the rest have none).
    let has_color = !matches!(
        pbr,
        Some(
            PbrDesc::Conductor { .. }
                | PbrDesc::Dielectric { .. }
                | PbrDesc::ThinDielectric { .. }
                | PbrDesc::Blend { .. }
                | PbrDesc::Coated { conductor: Some(_), .. }
        )
    );
    if let (BaseDesc::Color(c), true) = (base, has_color) {
        f.push(("color", Field::Color(c)));
    }
    let mut unlit = false;
    match pbr {
        None => {
            f.push(("ka", Field::Float(ka)));
            f.push(("kd", Field::Float(kd)));
            f.push(("ks", Field::Float(ks)));
            f.push(("exponent", Field::Float(exponent)));
            f.push(("kr", Field::Color(kr)));
            f.push(("kt", Field::Color(kt)));
            f.push(("ior", Field::Float(ior)));
        }
        Some(PbrDesc::Diffuse { .. }) => {}
        Some(PbrDesc::Conductor { eta, k, specular, alpha, alpha_v, .. }) => {
            param(&mut f, "eta", eta, false);
            param(&mut f, "k", k, false);
            param(&mut f, "specular", specular, false);
            param(&mut f, "alpha", alpha, true);
            optional(&mut f, "alpha_v", alpha_v, true);
        }
        Some(PbrDesc::Dielectric { ext_ior, alpha, alpha_v, reflectance, transmittance, .. }) => {
            f.push(("ior", Field::Float(ior)));
            f.push(("ext_ior", Field::Float(ext_ior)));
            param(&mut f, "alpha", alpha, true);
            optional(&mut f, "alpha_v", alpha_v, true);
            param(&mut f, "specular_reflectance", reflectance, false);
            param(&mut f, "specular_transmittance", transmittance, false);
        }
        Some(PbrDesc::Plastic { ext_ior, alpha, specular, .. }) => {
            param(&mut f, "specular", specular, false);
            f.push(("ior", Field::Float(ior)));
            f.push(("ext_ior", Field::Float(ext_ior)));
            f.push(("alpha", Field::Float(alpha)));
        }
        Some(PbrDesc::Coated { conductor, alpha, thickness, albedo, g, .. }) => {
            if let Some(c) = conductor {
                param(&mut f, "eta", &mut c.eta, false);
                param(&mut f, "k", &mut c.k, false);
                param(&mut f, "conductor_alpha", &mut c.alpha, true);
            }
            f.push(("ior", Field::Float(ior)));
            param(&mut f, "alpha", alpha, true);
            param(&mut f, "thickness", thickness, true);
            param(&mut f, "albedo", albedo, false);
            param(&mut f, "g", g, true);
        }
        Some(PbrDesc::Principled(p)) => {
            for (key, v) in [
                ("roughness", &mut p.roughness),
                ("anisotropic", &mut p.anisotropic),
                ("metallic", &mut p.metallic),
                ("spec_trans", &mut p.spec_trans),
                ("spec_tint", &mut p.spec_tint),
                ("sheen", &mut p.sheen),
                ("sheen_tint", &mut p.sheen_tint),
                ("flatness", &mut p.flatness),
                ("clearcoat", &mut p.clearcoat),
                ("clearcoat_gloss", &mut p.clearcoat_gloss),
            ] {
                param(&mut f, key, v, true);
            }
            f.push(("eta", Field::Float(&mut p.eta)));
            f.push(("diffuse_reflectance_sampling_rate", Field::Float(&mut p.diffuse_rate)));
            f.push(("main_specular_sampling_rate", Field::Float(&mut p.specular_rate)));
            f.push(("clearcoat_sampling_rate", Field::Float(&mut p.clearcoat_rate)));
        }
        Some(PbrDesc::PrincipledThin(p)) => {
            for (key, v) in [
                ("roughness", &mut p.roughness),
                ("anisotropic", &mut p.anisotropic),
                ("spec_trans", &mut p.spec_trans),
                ("eta", &mut p.eta),
                ("spec_tint", &mut p.spec_tint),
                ("sheen", &mut p.sheen),
                ("sheen_tint", &mut p.sheen_tint),
                ("flatness", &mut p.flatness),
                ("diff_trans", &mut p.diff_trans),
            ] {
                param(&mut f, key, v, true);
            }
            f.push(("specular_reflectance_sampling_rate", Field::Float(&mut p.specular_reflection_rate)));
            f.push(("specular_transmittance_sampling_rate", Field::Float(&mut p.specular_transmission_rate)));
            f.push(("diffuse_reflectance_sampling_rate", Field::Float(&mut p.diffuse_reflection_rate)));
            f.push(("diffuse_transmittance_sampling_rate", Field::Float(&mut p.diffuse_transmission_rate)));
        }
        Some(PbrDesc::ThinDielectric { ext_ior, reflectance, transmittance }) => {
            f.push(("ior", Field::Float(ior)));
            f.push(("ext_ior", Field::Float(ext_ior)));
            param(&mut f, "specular_reflectance", reflectance, false);
            param(&mut f, "specular_transmittance", transmittance, false);
        }
        Some(PbrDesc::DiffuseTransmission { transmittance, scale }) => {
            param(&mut f, "transmittance", transmittance, false);
            f.push(("scale", Field::Float(scale)));
        }
        Some(PbrDesc::Blend { weight, .. }) => param(&mut f, "weight", weight, true),
        Some(PbrDesc::MetallicRoughness(p)) => {
            param(&mut f, "metallic", &mut p.metallic, true);
            param(&mut f, "roughness", &mut p.roughness, true);
            param(&mut f, "transmission", &mut p.transmission, true);
            f.push(("ior", Field::Float(ior)));
            f.push(("normal_scale", Field::Float(&mut p.normal_scale)));
            let l = &mut p.layers;
            optional(&mut f, "specular", &mut l.specular, true);
            optional(&mut f, "specular_color", &mut l.specular_color, false);
            optional(&mut f, "sheen_color", &mut l.sheen_color, false);
            optional(&mut f, "sheen_roughness", &mut l.sheen_roughness, true);
            optional(&mut f, "clearcoat", &mut l.clearcoat, true);
            optional(&mut f, "clearcoat_roughness", &mut l.clearcoat_roughness, true);
            if let Some(s) = &mut l.clearcoat_normal_scale {
                f.push(("clearcoat_normal_scale", Field::Float(s)));
            }
            if let Some(v) = &mut p.volume {
                f.push(("attenuation_color", Field::Color(&mut v.attenuation_color)));
                if let Some(d) = &mut v.attenuation_distance {
                    f.push(("attenuation_distance", Field::Float(d)));
                }
            }
            unlit = p.unlit;
        }
    }
    // An unlit material emits its base colour: it takes no emission.
    if !unlit {
        f.push(("emission", Field::Optional(emission)));
    }
    if let Some(o) = opacity {
        param(&mut f, "opacity", o, true);
    }
    if let Some(PerturbDesc::BumpMap { scale, .. }) = perturb {
        f.push(("bump_scale", Field::Float(scale)));
    }
    if let Some(a) = alpha {
        param(&mut f, "alpha_coverage", &mut a.coverage, true);
        if let Some(c) = &mut a.cutoff {
            f.push(("alpha_cutoff", Field::Float(c)));
        }
    }
    f
}

/// The parameters of light `l`, by key.
pub(super) fn light(l: &mut LightDesc) -> Vec<(&'static str, Field<'_>)> {
    let mut f = vec![("color", Field::Color(&mut l.color)), ("intensity", Field::Float(&mut l.intensity))];
    match &mut l.kind {
        LightKind::Point { position, .. } => f.push(("position", Field::Vector(position))),
        LightKind::Directional { direction } => f.push(("direction", Field::Vector(direction))),
        LightKind::Spot { position, aim, inner, outer, .. } => {
            f.push(("position", Field::Vector(position)));
            match aim {
                Aim::Direction(d) => f.push(("direction", Field::Vector(d))),
                Aim::LookAt(p) => f.push(("look_at", Field::Vector(p))),
            }
            f.push(("inner_angle", Field::Float(inner)));
            f.push(("outer_angle", Field::Float(outer)));
        }
        LightKind::Environment { .. } => {}
    }
    f
}

/// The parameters of the camera, by key; none for a model file's camera,
/// whose view the file gives.
pub(super) fn camera(c: &mut CameraDesc) -> Vec<(&'static str, Field<'_>)> {
    if c.file.is_some() {
        return Vec::new();
    }
    let distance = (c.look_at.v - c.eye.v).length().max(f32::MIN_POSITIVE);
    let mut f = vec![
        ("eye", Field::Vector(&mut c.eye)),
        ("look_at", Field::Vector(&mut c.look_at)),
        ("up", Field::Vector(&mut c.up)),
    ];
    match &mut c.projection {
        ProjectionDesc::Perspective { fov } => f.push(("fov", Field::Float(fov))),
        ProjectionDesc::Orthographic { height } => f.push(("height", Field::Float(height))),
    }
    f.push(("aperture", Field::Float(&mut c.aperture)));
    f.push(("focus_distance", Field::OptionalFloat(&mut c.focus_distance, distance)));
    f
}
