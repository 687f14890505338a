//! Mitsuba textures → the description's named textures, each `<texture>`
//! element made once.

use super::bsdfs::Looks;
use super::plugin::Plugin;
use super::values;
use crate::description::{ImageFilter, SamplerDesc, TextureDesc, TextureKind, Val, WRAPS};
use crate::error::{ErrorKind, Problem, Res};
use prism::{Vec2, Vec3};

impl Looks {
    /// A `<texture>`, made once per element.
    pub(crate) fn texture(&mut self, t: Plugin) -> Res<String> {
        if let Some(name) = self.made_textures.get(&t.index) {
            return Ok(name.clone());
        }
        let name = match &t.node.id {
            Some(id) => id.clone(),
            None => format!("texture {} ({})", self.textures.len() + 1, t.kind()),
        };
        let (m, m_at) = t.transform("to_uv")?;
        let scale = uv_scale(&m)
            .ok_or_else(|| Problem::new(ErrorKind::Unsupported("a `to_uv` other than a scale".into()), m_at.clone()))?;
        let kind = match t.kind() {
            "bitmap" => {
                let file = t.string("filename")?.ok_or_else(|| self.needs(&t, "filename"))?;
                let file = super::file_path(t.cx, &file)?;
                let mut sampler = SamplerDesc::default();
                if let Some(f) = t.string("filter_type")? {
                    sampler.filter = match f.v.as_str() {
                        "nearest" => ImageFilter::Nearest,
                        "bilinear" => ImageFilter::Bilinear,
                        _ => return Err(unknown("bitmap filter_type", f, "`nearest` or `bilinear`")),
                    };
                }
                if let Some(w) = t.string("wrap_mode")? {
                    // Mitsuba's names are the TOML ones.
                    let mode = WRAPS.iter().find(|(n, _)| *n == w.v).map(|(_, m)| *m);
                    sampler.wrap =
                        [mode.ok_or_else(|| unknown("bitmap wrap_mode", w, "`repeat`, `mirror` or `clamp`"))?; 2];
                }
                if let Some(f) = t.string("format")?
                    && !matches!(f.v.as_str(), "variant" | "float32" | "float16")
                {
                    t.cx.unsupported(&format!("bitmap `format` `{}`", f.v), &f.at, "full precision")?;
                }
                let raw = t.boolean("raw", false)?;
                TextureKind::Image {
                    file,
                    scale: Val::new(scale, m_at),
                    tint: Val::new(Vec3::ONE, t.at()),
                    raw,
                    sampler,
                }
            }
            // The hit mesh's attribute, by Mitsuba's rule for its name.
            "mesh_attribute" => {
                let name = t.string("name")?.ok_or_else(|| self.needs(&t, "name"))?;
                if !name.v.contains("vertex_") && !name.v.contains("face_") {
                    return Err(Problem::new(
                        ErrorKind::UnknownValue { what: "mesh attribute".into(), value: name.v.clone() },
                        name.at,
                    )
                    .hint("Mitsuba's attribute names contain `vertex_` or `face_`: `vertex_color`, `face_color`…"));
                }
                if m != values::IDENTITY {
                    return Err(Problem::new(
                        ErrorKind::Conflict("a `mesh_attribute` has no uvs to transform (`to_uv`)".into()),
                        m_at,
                    ));
                }
                TextureKind::Attribute { attribute: name, scale: t.float("scale", 1.0)? }
            }
            // Its value as it is (Mitsuba's `rawconstant`: no colour conversion).
            "rawconstant" => TextureKind::Constant {
                color: match t.vector("value") {
                    Ok(Some(v)) => v,
                    Ok(None) => Val::new(Vec3::ONE, t.at()),
                    Err(_) => t.color("value", Vec3::ONE)?,
                },
            },
            "checkerboard" => TextureKind::Checker2d {
                even: t.color("color0", Vec3::splat(0.4))?,
                odd: t.color("color1", Vec3::splat(0.2))?,
                // Mitsuba's cells are half a unit of uv.
                scale: if scale.x == scale.y {
                    Val::new(2.0 * scale.x, m_at)
                } else {
                    return Err(Problem::new(
                        ErrorKind::Unsupported("a checkerboard scaled differently in u and v".into()),
                        m_at,
                    ));
                },
            },
            other => {
                t.cx.unsupported(&format!("texture `{other}`"), &t.at(), "a grey constant")?;
                for p in &t.node.props {
                    p.used.set(true);
                }
                TextureKind::Constant { color: Val::new(Vec3::splat(0.5), t.at()) }
            }
        };
        t.finish()?;
        self.textures.push(TextureDesc { name: name.clone(), at: t.at(), kind });
        self.made_textures.insert(t.index, name.clone());
        Ok(name)
    }
}

/// The (u, v) scale of a `to_uv` that is only a scale.
fn uv_scale(m: &values::Mat) -> Option<Vec2> {
    let off = [m[0][1], m[1][0], m[0][2], m[1][2], m[0][3], m[1][3]];
    (off.iter().all(|&x| x == 0.0)).then(|| Vec2::new(m[0][0] as f32, m[1][1] as f32))
}

/// An unknown value of an enumerated property.
fn unknown(what: &str, v: Val<String>, expected: &str) -> Problem {
    Problem::new(ErrorKind::UnknownValue { what: what.into(), value: v.v }, v.at).hint(format!("expected {expected}"))
}
