//! `[textures.NAME]` and `[materials.NAME]`.

use crate::describe::{BaseDesc, MaterialDesc, TextureDesc, TextureKind};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::reader::{self, Table};
use prism::{Phong, Vec2, Vec3};

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Constant,
    Checker2d,
    Checker3d,
    Image,
}

const KINDS: &[(&str, Kind)] = &[
    ("constant", Kind::Constant),
    ("checker2d", Kind::Checker2d),
    ("checker3d", Kind::Checker3d),
    ("image", Kind::Image),
];

fn keys(k: Kind) -> &'static [&'static str] {
    match k {
        Kind::Constant => &["type", "color"],
        Kind::Checker2d | Kind::Checker3d => &["type", "even", "odd", "scale"],
        Kind::Image => &["type", "file", "scale", "tint"],
    }
}

pub(super) fn texture(name: &str, t: &Table) -> Res<TextureDesc> {
    if !t.has("type") {
        t.allow(&["type", "color", "even", "odd", "scale", "file", "tint"], |_| None)?;
    }
    let kind = t.req("type", |f| reader::choice(f, "texture type", KINDS))?.v;
    t.allow(keys(kind), |key| {
        let owner = KINDS.iter().find(|(_, k)| keys(*k).contains(&key))?;
        Some(format!(
            "`{key}` belongs to `{}` textures; this one takes {}",
            owner.0,
            crate::hint::list(keys(kind).iter().copied())
        ))
    })?;
    let checker = || -> Res<_> {
        Ok((t.req("even", reader::color)?, t.req("odd", reader::color)?, t.or("scale", 1.0, reader::number)?))
    };
    let kind = match kind {
        Kind::Constant => TextureKind::Constant { color: t.req("color", reader::color)? },
        Kind::Checker2d => {
            let (even, odd, scale) = checker()?;
            TextureKind::Checker2d { even, odd, scale }
        }
        Kind::Checker3d => {
            let (even, odd, scale) = checker()?;
            TextureKind::Checker3d { even, odd, scale }
        }
        Kind::Image => TextureKind::Image {
            file: t.req("file", reader::string)?,
            scale: t.or("scale", Vec2::ONE, reader::vec2)?,
            tint: t.or("tint", Vec3::ONE, reader::color)?,
        },
    };
    Ok(TextureDesc { name: name.to_owned(), kind })
}

pub(super) fn material(name: &str, t: &Table) -> Res<MaterialDesc> {
    t.allow(
        &["color", "texture", "ka", "kd", "ks", "exponent", "blinn", "kr", "kt", "ior", "fresnel", "casts_shadow"],
        |_| None,
    )?;
    let d = Phong::default();
    let base = match (t.opt("color", reader::color)?, t.opt("texture", reader::string)?) {
        (Some(_), Some(_)) => {
            let (c, x) = (t.key_span("color").unwrap(), t.key_span("texture").unwrap());
            return Err(Problem::new(
                ErrorKind::Conflict(format!("material `{name}` has both `color` and `texture`")),
                At::Src(if c.start > x.start { c } else { x }),
            )
            .hint("a material's base colour comes from one of them; remove the other"));
        }
        (Some(c), None) => BaseDesc::Color(c),
        (None, Some(x)) => BaseDesc::Texture(x),
        (None, None) => BaseDesc::Color(crate::describe::Val::new(Vec3::splat(0.8), t.at())),
    };
    let flag = |key: &str, default: bool| Ok(t.or(key, default, reader::boolean)?.v);
    Ok(MaterialDesc {
        name: name.to_owned(),
        at: t.at(),
        base,
        ka: t.or("ka", d.ka, reader::number)?,
        kd: t.or("kd", d.kd, reader::number)?,
        ks: t.or("ks", d.ks, reader::number)?,
        exponent: t.or("exponent", d.exponent, reader::number)?,
        blinn: flag("blinn", d.blinn)?,
        kr: t.or("kr", d.kr, reader::color)?,
        kt: t.or("kt", d.kt, reader::color)?,
        ior: t.or("ior", d.ior, reader::number)?,
        fresnel: flag("fresnel", d.fresnel)?,
        casts_shadow: flag("casts_shadow", d.casts_shadow)?,
    })
}
