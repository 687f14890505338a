//! `[[lights]]`.

use super::reader::{self, Field, Table};
use crate::description::{Aim, LightDesc, LightKind, PatternDesc};
use crate::error::{ErrorKind, Problem, Res};
use crate::hint;
use prism::{Falloff, Vec3};

#[derive(Clone, Copy, PartialEq)]
enum Type {
    Point,
    Directional,
    Spot,
    Environment,
}

const TYPES: &[(&str, Type)] = &[
    ("point", Type::Point),
    ("directional", Type::Directional),
    ("spot", Type::Spot),
    ("environment", Type::Environment),
];

fn keys(t: Type) -> &'static [&'static str] {
    match t {
        Type::Point => &["type", "position", "color", "intensity", "falloff"],
        Type::Directional => &["type", "direction", "color", "intensity"],
        Type::Spot => &[
            "type",
            "position",
            "direction",
            "look_at",
            "color",
            "intensity",
            "inner_angle",
            "outer_angle",
            "edge",
            "falloff",
            "texture",
            "texture_up",
        ],
        Type::Environment => &["type", "file", "mapping", "color", "intensity", "transform"],
    }
}

fn falloff(t: &Table) -> Res<Falloff> {
    Ok(t.or("falloff", Falloff::None, |f| {
        reader::choice(f, "falloff", &[("none", Falloff::None), ("inverse_square", Falloff::InverseSquare)])
    })?
    .v)
}

pub(super) fn light(index: usize, f: &Field) -> Res<LightDesc> {
    let mut t = Table::of(f, format!("light {index}"))?;
    if !t.has("type") {
        t.allow(keys(Type::Spot), |_| None)?;
    }
    let ty = t.req("type", |f| reader::choice(f, "light type", TYPES))?.v;
    let name = TYPES.iter().find(|(_, v)| *v == ty).map_or("?", |(n, _)| n);
    t.ctx = format!("light {index} ({name})");
    t.allow(keys(ty), |key| {
        let owners: Vec<&str> = TYPES.iter().filter(|(_, o)| keys(*o).contains(&key)).map(|(n, _)| *n).collect();
        (!owners.is_empty()).then(|| {
            format!(
                "`{key}` is a key of {} lights; a {name} light takes {}",
                hint::list(owners),
                hint::list(keys(ty).iter().copied())
            )
        })
    })?;
    let kind = match ty {
        Type::Environment => LightKind::Environment {
            file: t.opt("file", reader::string)?,
            transform: match t.get("transform") {
                Some(f) => super::objects::transforms(&f, &t.ctx)?,
                None => Vec::new(),
            },
            mapping: t.or("mapping", prism::light::Mapping::Equirectangular, reader::named)?.v,
        },
        Type::Point => LightKind::Point { position: t.req("position", reader::vec3)?, falloff: falloff(&t)? },
        Type::Directional => LightKind::Directional { direction: t.req("direction", reader::vec3)? },
        Type::Spot => {
            let aim = match (t.opt("direction", reader::vec3)?, t.opt("look_at", reader::vec3)?) {
                (Some(d), None) => Aim::Direction(d),
                (None, Some(p)) => Aim::LookAt(p),
                (None, None) => {
                    return Err(t.missing("direction").hint("a spot light needs `direction` or `look_at`"));
                }
                (Some(d), Some(p)) => {
                    let second = match (&d.at, &p.at) {
                        (a, b) if a.start() > b.start() => "direction",
                        _ => "look_at",
                    };
                    return Err(Problem::new(
                        ErrorKind::Conflict(format!("{} has both `direction` and `look_at`", t.ctx)),
                        t.src(t.key_span(second).expect("present")),
                    )
                    .hint("give one of them"));
                }
            };
            LightKind::Spot {
                position: t.req("position", reader::vec3)?,
                aim,
                inner: t.or("inner_angle", 20.0, reader::number)?,
                outer: t.or("outer_angle", 30.0, reader::number)?,
                edge: t
                    .or("edge", prism::SpotEdge::Smoothstep, |f| {
                        reader::choice(
                            f,
                            "spot edge",
                            &[
                                ("smoothstep", prism::SpotEdge::Smoothstep),
                                ("linear_angle", prism::SpotEdge::LinearAngle),
                                ("squared_cosine", prism::SpotEdge::SquaredCosine),
                            ],
                        )
                    })?
                    .v,
                falloff: falloff(&t)?,
                pattern: match t.opt("texture", reader::string)? {
                    Some(texture) => {
                        Some(Box::new(PatternDesc { texture, up: t.or("texture_up", Vec3::Y, reader::vec3)? }))
                    }
                    None => None,
                },
            }
        }
    };
    Ok(LightDesc {
        color: t.or("color", Vec3::ONE, reader::color)?,
        intensity: t.or("intensity", 1.0, reader::number)?,
        ctx: t.ctx.clone(),
        kind,
    })
}
