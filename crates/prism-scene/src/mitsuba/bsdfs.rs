//! Mitsuba BSDFs and textures → the description's materials and textures.
//!
//! Each `<bsdf>` becomes one material (a referenced BSDF is made once), each
//! `<texture>` one named texture (`textures.rs`). Defaults are Mitsuba 3's.

use super::plugin::Plugin;
use super::xml::Tag;
use crate::description::{
    BaseDesc, MaterialDesc, ParamDesc, PbrDesc, PerturbDesc, PrincipledDesc, PrincipledThinDesc, TextureDesc,
    TextureKind, Val,
};
use crate::error::{At, ErrorKind, Problem, Res};
use prism::Vec3;
use prism::bsdf::Distribution;
use std::collections::HashMap;

/// Mitsuba 3's table of named indices of refraction (`render/ior.h`).
pub(crate) const IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The materials and textures made so far.
#[derive(Default)]
pub(crate) struct Looks {
    pub textures: Vec<TextureDesc>,
    pub materials: Vec<MaterialDesc>,
    /// Whether the shape being read has Prism's uvs `(u, 1 − v)` of
    /// Mitsuba's (meshes and spheres: Prism's images have v up, Mitsuba's
    /// down, and the front end gives those shapes the uvs that show an image
    /// as Mitsuba does), so that a checkerboard must be flipped in v to
    /// stay where Mitsuba draws it. Rectangles have Mitsuba's uvs.
    pub uv_flipped: bool,
    /// (BSDF node, `uv_flipped`, seen from both sides) → its material's name.
    made: HashMap<(usize, bool, bool), String>,
    /// Texture node → its texture's name.
    pub(super) made_textures: HashMap<usize, String>,
}

/// A physically based material with the Phong stand-in's defaults.
fn physical(name: String, at: At, base: BaseDesc, ior: f32, pbr: PbrDesc) -> MaterialDesc {
    let ior = Val::new(ior, at.clone());
    MaterialDesc::physical(name, at, base, ior, pbr)
}

impl Looks {
    /// The material of a `<bsdf>`, made once per element.
    /// A BSDF on shapes of both kinds of uvs is made once for each.
    pub fn material(&mut self, b: Plugin) -> Res<String> {
        self.material_as(b, false)
    }

    /// [`Looks::material`], seen from both sides when `two_sided` (a part
    /// of a blend inside a `twosided`): a material of its own.
    fn material_as(&mut self, b: Plugin, two_sided: bool) -> Res<String> {
        let key = (b.index, self.uv_flipped, two_sided);
        if let Some(name) = self.made.get(&key) {
            return Ok(name.clone());
        }
        let mut name = match &b.node.id {
            Some(id) => id.clone(),
            None => format!("bsdf {} ({})", self.materials.len() + 1, b.kind()),
        };
        if two_sided {
            name.push_str(" (two-sided)");
        }
        if self.made.contains_key(&(b.index, !self.uv_flipped, two_sided)) {
            name.push_str(if self.uv_flipped { " (on uvs flipped in v)" } else { " (on Mitsuba's uvs)" });
        }
        let m = self.bsdf(b, name.clone(), two_sided)?;
        self.materials.push(m);
        self.made.insert(key, name.clone());
        Ok(name)
    }

    /// Mitsuba's BSDF of a shape that names none: diffuse 0.5, or black
    /// when the shape emits (Mitsuba's `Shape` makes an emitter's default
    /// BSDF reflect nothing).
    pub fn default_material(&mut self, at: At, emits: bool) -> String {
        let (name, albedo) = if emits {
            ("default black diffuse of an emitter (Mitsuba's)".to_owned(), 0.0)
        } else {
            ("default diffuse (Mitsuba's)".to_owned(), 0.5)
        };
        if !self.materials.iter().any(|m| m.name == name) {
            let base = BaseDesc::Color(Val::new(Vec3::splat(albedo), at.clone()));
            self.materials.push(physical(name.clone(), at, base, 1.5, PbrDesc::Diffuse { two_sided: false }));
        }
        name
    }

    fn bsdf(&mut self, b: Plugin, name: String, two_sided: bool) -> Res<MaterialDesc> {
        let at = b.at();
        let m = match b.kind() {
            "twosided" => {
                let inner = b.nested(Tag::Bsdf);
                let (_, inner) = match inner.len() {
                    1 => inner[0],
                    0 => return Err(self.needs(&b, "a nested `<bsdf>`")),
                    _ => {
                        b.cx.unsupported(
                            "`twosided` with a different BSDF on each side",
                            &inner[1].0.at,
                            "the front BSDF on both sides",
                        )?;
                        inner[0]
                    }
                };
                if matches!(inner.kind(), "dielectric" | "roughdielectric" | "thindielectric") {
                    return Err(Problem::new(
                        ErrorKind::Conflict("`twosided` cannot wrap a transmissive BSDF".into()),
                        inner.at(),
                    )
                    .hint("a dielectric is already seen from both sides"));
                }
                let m = self.bsdf(inner, name, true)?;
                b.finish()?;
                return Ok(m);
            }
            // No surface for the path tracer: rays pass straight through,
            // counted as a bounce of a delta lobe, and shadow rays are blocked,
            // as Mitsuba's `path` integrator treats it (its `volpath` would
            // let them through): a mask of opacity 0.
            "null" => {
                b.finish()?;
                let base = BaseDesc::Color(Val::new(Vec3::ZERO, at.clone()));
                let mut m = physical(name, at.clone(), base, 1.0, PbrDesc::Diffuse { two_sided: false });
                m.opacity = Some(ParamDesc::Value(Val::new(Vec3::ZERO, at)));
                return Ok(m);
            }
            "mask" => {
                let opacity = self.scalar(&b, "opacity", 0.5)?;
                let inner = b.nested(Tag::Bsdf);
                let Some(&(_, inner)) = inner.first() else { return Err(self.needs(&b, "a nested `<bsdf>`")) };
                let mut m = self.bsdf(inner, name, two_sided)?;
                if m.opacity.is_some() {
                    b.cx.note("a `mask` inside a `mask`: their opacities multiply".into());
                    let ParamDesc::Value(v) = &opacity else {
                        return Err(Problem::new(
                            ErrorKind::Unsupported("a textured `mask` around another `mask`".into()),
                            b.at(),
                        ));
                    };
                    if let Some(ParamDesc::Value(w)) = &m.opacity {
                        m.opacity = Some(ParamDesc::Value(Val::new(v.v * w.v, v.at.clone())));
                    } else {
                        return Err(Problem::new(
                            ErrorKind::Unsupported("a `mask` around a textured `mask`".into()),
                            b.at(),
                        ));
                    }
                } else {
                    m.opacity = Some(opacity);
                }
                b.finish()?;
                return Ok(m);
            }
            "normalmap" | "bumpmap" => {
                let perturb = if b.kind() == "normalmap" {
                    match b.named("normalmap") {
                        Some(_) => PerturbDesc::NormalMap(self.param(&b, "normalmap", 0.5)?),
                        None => return Err(self.needs(&b, "normalmap")),
                    }
                } else {
                    let Some(&(_, t)) = b.nested(Tag::Texture).first() else {
                        return Err(self.needs(&b, "a nested `<texture>` (the height field)"));
                    };
                    let height = ParamDesc::Texture(Val::new(self.texture(t)?, t.at()));
                    PerturbDesc::BumpMap { height, scale: b.float("scale", 1.0)? }
                };
                let inner = b.nested(Tag::Bsdf);
                let Some(&(_, inner)) = inner.first() else { return Err(self.needs(&b, "a nested `<bsdf>`")) };
                let mut m = self.bsdf(inner, name, two_sided)?;
                if m.perturb.is_some() || m.opacity.is_some() {
                    return Err(Problem::new(
                        ErrorKind::Unsupported(format!("a `{}` around a `normalmap`, `bumpmap` or `mask`", b.kind())),
                        b.at(),
                    )
                    .hint("Prism tilts a material's frame once, inside its mask"));
                }
                m.perturb = Some(perturb);
                b.finish()?;
                return Ok(m);
            }
            // Two BSDFs in proportion 1 − w : w, the nested ones in the order
            // written (Mitsuba orders them so, whatever their names), mixed
            // as Mitsuba's `blendbsdf` mixes them. Mitsuba requires `weight`
            // (its documented default of 0.5 is not applied) and clamps it
            // to [0, 1].
            "blendbsdf" => {
                if !b.has("weight") {
                    return Err(self.needs(&b, "weight").hint("Mitsuba 3 refuses a `blendbsdf` without it too"));
                }
                let weight = self.scalar(&b, "weight", 0.5)?;
                let nested = b.nested(Tag::Bsdf);
                if nested.len() != 2 {
                    let at = nested.get(2).map_or(b.at(), |(c, _)| c.at.clone());
                    return Err(Problem::new(
                        ErrorKind::Conflict(format!("`blendbsdf` has {} nested BSDFs", nested.len())),
                        at,
                    )
                    .hint("it blends two, as Mitsuba requires"));
                }
                let mut names = Vec::with_capacity(2);
                for &(child, part) in &nested {
                    if two_sided && matches!(part.kind(), "dielectric" | "roughdielectric" | "thindielectric") {
                        return Err(Problem::new(
                            ErrorKind::Conflict("`twosided` cannot wrap a transmissive BSDF".into()),
                            part.at(),
                        )
                        .hint("here inside a `blendbsdf`; a dielectric is already seen from both sides"));
                    }
                    names.push(Val::new(self.material_as(part, two_sided)?, child.at.clone()));
                }
                let materials: [Val<String>; 2] = names.try_into().expect("two nested BSDFs");
                let base = BaseDesc::Color(Val::new(Vec3::splat(0.8), at.clone()));
                let pbr = PbrDesc::Blend { materials, weight, mode: prism::material::BlendMode::Mixture };
                physical(name, at, base, 1.5, pbr)
            }
            "diffuse" => {
                let base = self.base(&b, "reflectance", 0.5)?;
                physical(name, at, base, 1.5, PbrDesc::Diffuse { two_sided })
            }
            "conductor" | "roughconductor" => {
                let (eta, k) = self.complex_ior(&b)?;
                let specular = self.param(&b, "specular_reflectance", 1.0)?;
                let (alpha, alpha_v, distribution) = self.roughness(&b, b.kind() == "roughconductor")?;
                let base = BaseDesc::Color(Val::new(Vec3::ONE, at.clone()));
                let pbr = PbrDesc::Conductor { eta, k, specular, alpha, alpha_v, distribution, two_sided };
                physical(name, at, base, 1.5, pbr)
            }
            "dielectric" | "roughdielectric" => {
                let int_ior = ior(&b, "int_ior", 1.5046)?;
                let ext_ior = ior(&b, "ext_ior", 1.000277)?;
                let reflectance = self.param(&b, "specular_reflectance", 1.0)?;
                let transmittance = self.param(&b, "specular_transmittance", 1.0)?;
                let (alpha, alpha_v, distribution) = self.roughness(&b, b.kind() == "roughdielectric")?;
                let base = BaseDesc::Color(Val::new(Vec3::ONE, at.clone()));
                let pbr = PbrDesc::Dielectric { ext_ior, alpha, alpha_v, distribution, reflectance, transmittance };
                physical(name, at, base, int_ior.v, pbr)
            }
            // A sheet: reflection by `2R/(1 + R)`, the rest straight through.
            "thindielectric" => {
                let int_ior = ior(&b, "int_ior", 1.5046)?;
                let ext_ior = ior(&b, "ext_ior", 1.000277)?;
                let reflectance = self.param(&b, "specular_reflectance", 1.0)?;
                let transmittance = self.param(&b, "specular_transmittance", 1.0)?;
                let base = BaseDesc::Color(Val::new(Vec3::ONE, at.clone()));
                physical(name, at, base, int_ior.v, PbrDesc::ThinDielectric { ext_ior, reflectance, transmittance })
            }
            "plastic" | "roughplastic" => {
                let base = self.base(&b, "diffuse_reflectance", 0.5)?;
                let int_ior = ior(&b, "int_ior", 1.49)?;
                let ext_ior = ior(&b, "ext_ior", 1.000277)?;
                let specular = self.param(&b, "specular_reflectance", 1.0)?;
                let nonlinear = b.boolean("nonlinear", false)?;
                let (alpha, alpha_v, distribution) = self.roughness(&b, b.kind() == "roughplastic")?;
                if alpha_v.is_some() {
                    return Err(Problem::new(
                        ErrorKind::Unsupported("anisotropic roughness on `roughplastic`".into()),
                        b.at(),
                    )
                    .hint("Mitsuba's `roughplastic` is isotropic too: it takes `alpha`"));
                }
                // The rough coat's tables are made per material: one number.
                let alpha = match alpha {
                    ParamDesc::Value(v) => Val::new(v.v.x, v.at),
                    ParamDesc::Texture(t) => {
                        return Err(Problem::new(
                            ErrorKind::Unsupported("a textured `alpha` on `roughplastic`".into()),
                            t.at,
                        )
                        .hint("Mitsuba refuses it too: its coat tables are per material"));
                    }
                };
                let pbr = PbrDesc::Plastic { ext_ior, alpha, distribution, specular, nonlinear, two_sided };
                physical(name, at, base, int_ior.v, pbr)
            }
            "principled" => {
                let base = self.base(&b, "base_color", 0.5)?;
                let spec_trans = self.scalar(&b, "spec_trans", 0.0)?;
                let transmits = spec_trans.constant() != Some(Vec3::ZERO);
                let eta = match (b.float_opt("eta")?, b.float_opt("specular")?) {
                    (Some(_), Some(s)) => {
                        return Err(Problem::new(
                            ErrorKind::Conflict("`principled` has both `eta` and `specular`".into()),
                            s.at,
                        )
                        .hint("`specular` is another spelling of `eta`; give one of them"));
                    }
                    // η = 1 cannot transmit: Mitsuba makes it 1.001.
                    (Some(e), None) => Val::new(if transmits && e.v == 1.0 { 1.001 } else { e.v }, e.at),
                    (None, specular) => {
                        let s = specular.unwrap_or_else(|| Val::new(0.5, at.clone()));
                        let v = if transmits && s.v == 0.0 { 1e-3 } else { s.v };
                        Val::new(prism::bsdf::specular_to_eta(v), s.at)
                    }
                };
                let rate = |name: &str| -> Res<Val<f32>> { b.float(name, 1.0) };
                let p = PrincipledDesc {
                    roughness: self.scalar(&b, "roughness", 0.5)?,
                    anisotropic: self.scalar(&b, "anisotropic", 0.0)?,
                    metallic: self.scalar(&b, "metallic", 0.0)?,
                    spec_trans,
                    spec_tint: self.scalar(&b, "spec_tint", 0.0)?,
                    sheen: self.scalar(&b, "sheen", 0.0)?,
                    sheen_tint: self.scalar(&b, "sheen_tint", 0.0)?,
                    flatness: self.scalar(&b, "flatness", 0.0)?,
                    clearcoat: self.scalar(&b, "clearcoat", 0.0)?,
                    clearcoat_gloss: self.scalar(&b, "clearcoat_gloss", 0.0)?,
                    eta,
                    diffuse_rate: rate("diffuse_reflectance_sampling_rate")?,
                    specular_rate: rate("main_specular_sampling_rate")?,
                    clearcoat_rate: rate("clearcoat_sampling_rate")?,
                };
                if two_sided {
                    // Mitsuba's `twosided` would show the front's lobes on the back.
                    b.cx.unsupported(
                        "`twosided` around `principled`",
                        &at,
                        "the principled BSDF's own back (its transmission lobes)",
                    )?;
                }
                let ior = p.eta.v;
                physical(name, at, base, ior, PbrDesc::Principled(Box::new(p)))
            }
            "principledthin" => {
                let base = self.base(&b, "base_color", 0.5)?;
                let rate = |name: &str| -> Res<Val<f32>> { b.float(name, 1.0) };
                let p = PrincipledThinDesc {
                    roughness: self.scalar(&b, "roughness", 0.5)?,
                    anisotropic: self.scalar(&b, "anisotropic", 0.0)?,
                    spec_trans: self.scalar(&b, "spec_trans", 0.0)?,
                    eta: self.scalar(&b, "eta", 1.5)?,
                    spec_tint: self.scalar(&b, "spec_tint", 0.0)?,
                    sheen: self.scalar(&b, "sheen", 0.0)?,
                    sheen_tint: self.scalar(&b, "sheen_tint", 0.0)?,
                    flatness: self.scalar(&b, "flatness", 0.0)?,
                    diff_trans: self.scalar(&b, "diff_trans", 0.0)?,
                    specular_reflection_rate: rate("specular_reflectance_sampling_rate")?,
                    specular_transmission_rate: rate("specular_transmittance_sampling_rate")?,
                    diffuse_reflection_rate: rate("diffuse_reflectance_sampling_rate")?,
                    diffuse_transmission_rate: rate("diffuse_transmittance_sampling_rate")?,
                };
                physical(name, at, base, 1.5, PbrDesc::PrincipledThin(Box::new(p)))
            }
            other => {
                let known = "diffuse, twosided, mask, normalmap, bumpmap, blendbsdf, conductor, roughconductor, \
                             dielectric, roughdielectric, thindielectric, plastic, roughplastic, principled, \
                             principledthin";
                b.cx.unsupported(&format!("BSDF `{other}`"), &b.at(), "a grey diffuse BSDF")?;
                let _ = known;
                // Lenient: the plugin's own properties are not read.
                for p in &b.node.props {
                    p.used.set(true);
                }
                for c in &b.node.children {
                    c.used.set(true);
                }
                let base = BaseDesc::Color(Val::new(Vec3::splat(0.5), at.clone()));
                physical(name, at, base, 1.5, PbrDesc::Diffuse { two_sided })
            }
        };
        b.finish()?;
        Ok(m)
    }

    pub(super) fn needs(&self, b: &Plugin, what: &str) -> Problem {
        Problem::new(ErrorKind::MissingKey { key: what.to_owned(), context: b.ctx() }, b.at())
    }

    /// `alpha` (or `alpha_u`), `alpha_v` where it differs, and the
    /// distribution of a rough BSDF (α 0 for a smooth one).
    fn roughness(&mut self, b: &Plugin, rough: bool) -> Res<(ParamDesc, Option<ParamDesc>, Distribution)> {
        if !rough {
            return Ok((ParamDesc::Value(Val::new(Vec3::ZERO, b.at())), None, Distribution::Ggx));
        }
        let distribution = match b.string("distribution")? {
            None => Distribution::Beckmann,
            Some(d) => match d.v.as_str() {
                "ggx" => Distribution::Ggx,
                "beckmann" => Distribution::Beckmann,
                other => {
                    return Err(Problem::new(
                        ErrorKind::UnknownValue { what: "microfacet distribution".into(), value: other.into() },
                        d.at,
                    )
                    .hint("Mitsuba's distributions are `beckmann` and `ggx`"));
                }
            },
        };
        if !b.boolean("sample_visible", true)? {
            b.cx.note("`sample_visible = false` sampled from the visible normals (the same image, less noise)".into());
        }
        let (u, v) = (b.has("alpha_u"), b.has("alpha_v"));
        if u || v {
            if b.has("alpha") {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("{} has both `alpha` and `alpha_u`/`alpha_v`", b.ctx())),
                    b.at(),
                ));
            }
            if !(u && v) {
                return Err(self
                    .needs(b, if u { "alpha_v" } else { "alpha_u" })
                    .hint("Mitsuba wants both `alpha_u` and `alpha_v`, or `alpha`"));
            }
            let au = self.scalar(b, "alpha_u", 0.1)?;
            let av = self.scalar(b, "alpha_v", 0.1)?;
            // Equal constants are isotropic: shaded around the normal alone.
            let isotropic = au.constant().is_some() && au.constant() == av.constant();
            return Ok((au, (!isotropic).then_some(av), distribution));
        }
        Ok((self.scalar(b, "alpha", 0.1)?, None, distribution))
    }

    /// A conductor's `eta` and `k`: named (`material`) or given.
    fn complex_ior(&mut self, b: &Plugin) -> Res<(ParamDesc, ParamDesc)> {
        let material = b.string("material")?;
        if b.has("eta") || b.has("k") {
            if let Some(m) = &material {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("{} has both `material` and `eta`/`k`", b.ctx())),
                    m.at.clone(),
                ));
            }
            return Ok((self.param(b, "eta", 0.0)?, self.param(b, "k", 1.0)?));
        }
        let (name, at) = match &material {
            Some(m) => (m.v.as_str(), m.at.clone()),
            None => ("none", b.at()),
        };
        let (eta, k) = if name == "none" {
            (Vec3::ZERO, Vec3::ONE)
        } else {
            let (eta, k) = super::metals::conductor(name).ok_or_else(|| {
                let names = super::metals::CONDUCTORS.iter().map(|(n, _, _)| *n).chain(["none"]);
                let p = Problem::new(
                    ErrorKind::UnknownValue { what: "conductor material".into(), value: name.into() },
                    at.clone(),
                );
                match crate::hint::did_you_mean(name, names.clone()) {
                    Some(h) => p.hint(h),
                    None => {
                        p.hint(format!("Mitsuba's materials are {}; or give `eta` and `k`", crate::hint::list(names)))
                    }
                }
            })?;
            (Vec3::from(eta), Vec3::from(k))
        };
        Ok((ParamDesc::Value(Val::new(eta, at.clone())), ParamDesc::Value(Val::new(k, at))))
    }

    /// A scalar parameter as Mitsuba reads it (`Texture::eval_1`): as
    /// [`Looks::param`], except that Mitsuba's `checkerboard` gives a scalar
    /// with its colours the other way round (its `eval_1` picks `color1`
    /// where its `eval` picks `color0`, in Mitsuba 3.9.1 and so in the
    /// references rendered with it).
    fn scalar(&mut self, b: &Plugin, name: &str, default: f32) -> Res<ParamDesc> {
        self.param_as(b, name, default, true)
    }

    /// The texture `name` made of `t` as a parameter reads it: a
    /// checkerboard with its colours exchanged where Mitsuba's would show
    /// the other colour there: read as a scalar (see [`Looks::scalar`]), or
    /// on uvs flipped in v (`uv_flipped`) with an even number `n` of cells
    /// per unit, since `⌊n(1 − v)⌋ = n − 1 − ⌊nv⌋` (an odd `n` keeps its
    /// colours; a fractional one cannot be flipped so).
    fn as_read(&mut self, t: &Plugin, name: String, scalar: bool) -> Res<String> {
        let Some(TextureDesc { at, kind: TextureKind::Checker2d { even, odd, scale }, .. }) =
            self.textures.iter().find(|x| x.name == name)
        else {
            return Ok(name);
        };
        let (n, mut swap) = (scale.v, scalar);
        if self.uv_flipped {
            if n.fract() != 0.0 {
                let at = scale.at.clone();
                t.cx.unsupported(
                    "a checkerboard of a fractional number of cells per unit of uv on a mesh or sphere",
                    &at,
                    "its cells flipped in v about another line",
                )?;
            } else if n % 2.0 == 0.0 {
                swap = !swap;
            }
        }
        if !swap {
            return Ok(name);
        }
        let swapped = format!("{name} (colours exchanged: as Mitsuba reads it here)");
        if !self.textures.iter().any(|x| x.name == swapped) {
            let kind = TextureKind::Checker2d { even: odd.clone(), odd: even.clone(), scale: scale.clone() };
            let desc = TextureDesc { name: swapped.clone(), at: at.clone(), kind };
            self.textures.push(desc);
        }
        Ok(swapped)
    }

    /// A parameter that may be a colour, a float or a nested texture.
    pub fn param(&mut self, b: &Plugin, name: &str, default: f32) -> Res<ParamDesc> {
        self.param_as(b, name, default, false)
    }

    /// [`Looks::param`] or [`Looks::scalar`].
    fn param_as(&mut self, b: &Plugin, name: &str, default: f32, scalar: bool) -> Res<ParamDesc> {
        if let Some((_, t)) = b.named(name) {
            if t.node.tag != Tag::Texture {
                return Err(Problem::new(
                    ErrorKind::WrongType {
                        key: name.into(),
                        context: b.ctx(),
                        expected: "a texture or a value".into(),
                        found: format!("`<{}>`", t.node.tag.name()),
                    },
                    t.at(),
                ));
            }
            let tex = self.texture(t)?;
            let tex = self.as_read(&t, tex, scalar)?;
            return Ok(ParamDesc::Texture(Val::new(tex, t.at())));
        }
        Ok(ParamDesc::Value(b.color(name, Vec3::splat(default))?))
    }

    fn base(&mut self, b: &Plugin, name: &str, default: f32) -> Res<BaseDesc> {
        Ok(match self.param(b, name, default)? {
            ParamDesc::Value(v) => BaseDesc::Color(v),
            ParamDesc::Texture(t) => BaseDesc::Texture(t),
        })
    }
}

/// An index of refraction: a number or one of Mitsuba's names.
fn ior(b: &Plugin, name: &str, default: f32) -> Res<Val<f32>> {
    if let Ok(Some(v)) = b.float_opt(name) {
        return Ok(v);
    }
    let Some(s) = b.string(name)? else { return Ok(Val::new(default, b.at())) };
    let key = s.v.to_ascii_lowercase();
    match IORS.iter().find(|(n, _)| *n == key) {
        Some(&(_, v)) => Ok(Val::new(v, s.at)),
        None => {
            Err(Problem::new(ErrorKind::UnknownValue { what: "index of refraction".into(), value: s.v.clone() }, s.at)
                .hint(crate::hint::did_you_mean(&key, IORS.iter().map(|(n, _)| *n)).unwrap_or_else(|| {
                    format!("Mitsuba's names are {}", crate::hint::list(IORS.iter().map(|(n, _)| *n)))
                })))
        }
    }
}

impl ParamDesc {
    /// The value, when it is one.
    fn constant(&self) -> Option<Vec3> {
        match self {
            ParamDesc::Value(v) => Some(v.v),
            ParamDesc::Texture(_) => None,
        }
    }
}
