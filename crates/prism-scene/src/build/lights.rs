//! Lights: intensity is `color × intensity`; directions are normalised.

use super::{colour, non_negative, out_of_range};
use crate::FileDigest;
use crate::description::{Aim, LightDesc, LightKind, PatternDesc, TextureDesc, Val};
use crate::error::{ErrorKind, Problem, Res};
use crate::source::SourceMap;
use prism::light::{Environment, Mapping};
use prism::texture::Texture;
use prism::{Light, SpotPattern, Vec3};

fn unit(v: &Val<Vec3>, what: String) -> Res<Vec3> {
    v.v.try_normalize().ok_or_else(|| Problem::new(ErrorKind::Geometry(what), v.at.clone()))
}

/// Builds a light; the image files it reads are added to `files`. A spot's
/// pattern names one of the scene's `textures` (`built` in the same order).
pub(super) fn build(
    l: &LightDesc,
    sources: &SourceMap,
    textures: &[TextureDesc],
    built: &[Texture],
    files: &mut Vec<FileDigest>,
) -> Res<Light> {
    let mut read_map = |file: &Val<String>, mapping: Mapping, intensity: Vec3, to_world| {
        let path = sources.dir_of(&file.at).join(&file.v);
        let (image, digest) = crate::texture_file::load_linear(&path).map_err(|reason| {
            Problem::new(ErrorKind::TextureImage { path: file.v.clone(), reason }, file.at.clone())
        })?;
        files.push(digest);
        match mapping {
            Mapping::Equirectangular => Ok(Environment::map(image, intensity, to_world)),
            Mapping::EqualArea => {
                let (w, h) = (image.width(), image.height());
                Environment::equal_area(image, intensity, to_world).ok_or_else(|| {
                    Problem::new(
                        ErrorKind::TextureImage {
                            path: file.v.clone(),
                            reason: format!("an equal-area map must be square, this one is {w}x{h}"),
                        },
                        file.at.clone(),
                    )
                })
            }
        }
    };
    light(l, textures, built, &mut read_map)
}

/// An environment map made from the image `file` (read by the build, taken
/// from the built scene by an edit) with its mapping, scale and rotation.
pub(crate) type MapOf<'a> = dyn FnMut(&Val<String>, Mapping, Vec3, prism::Transform) -> Res<Environment> + 'a;

/// [`build`], the environment map made by `map`.
pub(crate) fn light(l: &LightDesc, textures: &[TextureDesc], built: &[Texture], map: &mut MapOf<'_>) -> Res<Light> {
    let ctx = &l.ctx;
    let intensity = colour(&l.color, "color", ctx)? * non_negative(&l.intensity, "intensity", ctx)?;
    Ok(match &l.kind {
        LightKind::Environment { file, transform, mapping } => {
            let to_world = super::objects::transform(transform, ctx)?;
            let m = to_world.vector(Vec3::X).length()
                + to_world.vector(Vec3::Y).length()
                + to_world.vector(Vec3::Z).length();
            let ortho = to_world.vector(Vec3::X).dot(to_world.vector(Vec3::Y)).abs()
                + to_world.vector(Vec3::Y).dot(to_world.vector(Vec3::Z)).abs();
            if (m - 3.0).abs() > 1e-3 || ortho > 1e-3 {
                let at = transform.first().map_or(l.color.at.clone(), |t| t.at.clone());
                return Err(Problem::new(
                    ErrorKind::Transform(format!("the transform of {ctx} must be a rotation")),
                    at,
                )
                .hint("an environment is at infinity: only `rotate` entries turn it"));
            }
            match file {
                None => Light::Environment(Box::new(Environment::constant(intensity))),
                Some(file) => Light::Environment(Box::new(map(file, *mapping, intensity, to_world)?)),
            }
        }
        LightKind::Point { position, falloff } => Light::Point { position: position.v, intensity, falloff: *falloff },
        LightKind::Directional { direction } => {
            Light::Directional { direction: unit(direction, format!("the `direction` of {ctx} is zero"))?, intensity }
        }
        LightKind::Spot { position, aim, inner, outer, edge, falloff, pattern } => {
            let direction = match aim {
                Aim::Direction(d) => unit(d, format!("the `direction` of {ctx} is zero"))?,
                Aim::LookAt(p) => unit(
                    &Val::new(p.v - position.v, p.at.clone()),
                    format!("the `look_at` of {ctx} is its `position`"),
                )?,
            };
            if !(outer.v > 0.0 && outer.v <= 180.0) {
                return Err(out_of_range(
                    format!("`outer_angle` in {ctx} must be in (0, 180] degrees, found {}", outer.v),
                    &outer.at,
                ));
            }
            if !(inner.v >= 0.0 && inner.v <= outer.v) {
                return Err(out_of_range(
                    format!(
                        "`inner_angle` in {ctx} must be between 0 and `outer_angle` ({}), found {}",
                        outer.v, inner.v
                    ),
                    &inner.at,
                )
                .hint(
                    "both are half-angles from the axis: full light inside `inner_angle`, none beyond `outer_angle`",
                ));
            }
            Light::Spot {
                position: position.v,
                direction,
                intensity,
                cos_inner: inner.v.to_radians().cos(),
                cos_outer: outer.v.to_radians().cos(),
                edge: *edge,
                falloff: *falloff,
                pattern: match pattern {
                    Some(p) => Some(Box::new(spot_pattern(p, textures, built, direction, outer.v, ctx)?)),
                    None => None,
                },
            }
        }
    })
}

/// The texture a spot projects, its top towards the pattern's `up`.
fn spot_pattern(
    p: &PatternDesc,
    textures: &[TextureDesc],
    built: &[Texture],
    axis: Vec3,
    outer: f32,
    ctx: &str,
) -> Res<SpotPattern> {
    let Some(i) = textures.iter().position(|t| t.name == p.texture.v) else {
        let names = textures.iter().map(|t| t.name.as_str());
        return Err(Problem::new(
            ErrorKind::UnknownValue { what: "texture".into(), value: p.texture.v.clone() },
            p.texture.at.clone(),
        )
        .hint(
            crate::hint::did_you_mean(&p.texture.v, names.clone())
                .unwrap_or_else(|| format!("the `texture` of {ctx} names a texture of `[textures]`")),
        ));
    };
    if built[i].attribute().is_some() {
        return Err(Problem::new(
            ErrorKind::Conflict(format!(
                "{ctx} projects texture `{}`, a mesh attribute, which has no value off a mesh",
                p.texture.v
            )),
            p.texture.at.clone(),
        ));
    }
    if outer >= 90.0 {
        return Err(out_of_range(
            format!("a spot light that projects a texture needs an `outer_angle` under 90 degrees; {ctx} has {outer}"),
            &p.texture.at,
        ));
    }
    SpotPattern::new(built[i].clone(), axis, p.up.v, outer.to_radians()).ok_or_else(|| {
        Problem::new(
            ErrorKind::Geometry(format!("the `texture_up` of {ctx} is zero or along its axis")),
            p.up.at.clone(),
        )
    })
}
