//! A scene description → Prism TOML (`prism convert`): the file that the
//! TOML front end reads back into the same description, so the converted
//! scene renders bit for bit as the original.
//!
//! Every number is written so that it reads back to the same `f32`: its
//! shortest decimal when that survives TOML's f64 and the cast to f32, else
//! the exact decimal of the f32. Every value is written, defaults included,
//! so the converted file does not depend on either format's defaults. Mesh
//! and image files are referenced by path (relative to the output file's
//! folder), never inlined.

use crate::description::{
    Aim, BaseDesc, CameraDesc, LightDesc, LightKind, MaterialDesc, ObjectDesc, ParamDesc, PbrDesc, PerturbDesc,
    ProjectionDesc, RenderDesc, SceneDesc, ShapeDesc, TextureDesc, TextureKind, TransformOp, Val,
};
use crate::source::SourceMap;
use prism::{Falloff, Named, Vec2, Vec3};
use std::fmt::Write;
use std::path::Path;

/// The TOML text of `d`; files it names are rewritten relative to `out_dir`.
pub(crate) fn write(d: &SceneDesc, sources: &SourceMap, out_dir: &Path, origin: &str) -> String {
    let w = Writer { sources, out_dir };
    let mut s = String::new();
    let _ = writeln!(s, "# Converted by `prism convert` from {origin}.");
    let _ = writeln!(s, "# Rendering this file gives the same image as rendering the original, bit for bit.\n");
    w.render(&mut s, &d.render);
    w.camera(&mut s, &d.camera);
    for t in &d.textures {
        w.texture(&mut s, t);
    }
    for m in &d.materials {
        w.material(&mut s, m);
    }
    for o in &d.objects {
        w.object(&mut s, o);
    }
    for l in &d.lights {
        w.light(&mut s, l);
    }
    s
}

struct Writer<'a> {
    sources: &'a SourceMap,
    out_dir: &'a Path,
}

/// A number that reads back to the same f32.
pub(crate) fn num(x: f32) -> String {
    let short = format!("{x:?}");
    let back = short.parse::<f64>().map(|v| v as f32);
    if back == Ok(x) { short } else { format!("{:?}", f64::from(x)) }
}

fn vec3(v: Vec3) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

fn vec2(v: Vec2) -> String {
    format!("[{}, {}]", num(v.x), num(v.y))
}

/// `s` as a TOML basic string, quoted and escaped (what `prism convert`
/// writes, and the farm's manifest).
pub fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn param(p: &ParamDesc) -> String {
    match p {
        ParamDesc::Value(v) => vec3(v.v),
        ParamDesc::Texture(t) => string(&t.v),
    }
}

impl Writer<'_> {
    /// A path written at `at`, relative to the output folder.
    fn path(&self, file: &Val<String>) -> String {
        let full = self.sources.dir_of(&file.at).join(&file.v);
        string(&crate::mitsuba::relative(self.out_dir, &full).to_string_lossy())
    }

    fn render(&self, s: &mut String, r: &RenderDesc) {
        let _ = writeln!(s, "[render]");
        let _ = writeln!(s, "width = {}", r.width.v);
        let _ = writeln!(s, "height = {}", r.height.v);
        let _ = writeln!(s, "spp = {}", r.spp.v);
        let _ = writeln!(s, "max_depth = {}", r.max_depth.v);
        let _ = writeln!(s, "integrator = {}", string(r.integrator.v.name()));
        let _ = writeln!(s, "background = {}", vec3(r.background.v));
        let _ = writeln!(s, "ambient = {}", vec3(r.ambient.v));
        let _ = writeln!(s, "threshold = {}", num(r.threshold.v));
        let _ = writeln!(s, "seed = {}", r.seed.v);
        let _ = writeln!(s, "sampling = {}", string(r.pattern.name()));
        let _ = writeln!(s, "filter = {}", string(r.filter.name()));
        let _ = writeln!(s, "filter_stddev = {}", num(r.filter_stddev.v));
        let _ = writeln!(s, "splat = {}", r.splat.v);
        let _ = writeln!(s, "light_selection = {}", string(r.light_selection.name()));
        let _ = writeln!(s, "rr_depth = {}", r.rr_depth.v);
        let _ = writeln!(s, "clamp = {}\n", num(r.clamp.v));
    }

    fn camera(&self, s: &mut String, c: &CameraDesc) {
        let _ = writeln!(s, "[camera]");
        if let Some(f) = &c.file {
            let _ = writeln!(s, "file = {}", self.path(&f.file));
            if let Some(n) = &f.name {
                let _ = writeln!(s, "name = {}", string(&n.v));
            }
            let _ = writeln!(s, "aperture = {}", num(c.aperture.v));
            if let Some(d) = &c.focus_distance {
                let _ = writeln!(s, "focus_distance = {}", num(d.v));
            }
            let _ = writeln!(s, "mirror = {}\n", c.mirror);
            return;
        }
        match &c.projection {
            ProjectionDesc::Perspective { fov } => {
                let _ = writeln!(s, "projection = \"perspective\"\nfov = {}", num(fov.v));
            }
            ProjectionDesc::Orthographic { height } => {
                let _ = writeln!(s, "projection = \"orthographic\"\nheight = {}", num(height.v));
            }
        }
        let _ = writeln!(s, "fov_axis = \"{}\"", c.fov_axis.name());
        let _ = writeln!(s, "eye = {}\nlook_at = {}\nup = {}", vec3(c.eye.v), vec3(c.look_at.v), vec3(c.up.v));
        let _ = writeln!(s, "aperture = {}", num(c.aperture.v));
        if let Some(f) = &c.focus_distance {
            let _ = writeln!(s, "focus_distance = {}", num(f.v));
        }
        let _ = writeln!(s, "mirror = {}\n", c.mirror);
    }

    fn texture(&self, s: &mut String, t: &TextureDesc) {
        let _ = writeln!(s, "[textures.{}]", string(&t.name));
        match &t.kind {
            TextureKind::Constant { color } => {
                let _ = writeln!(s, "type = \"constant\"\ncolor = {}", vec3(color.v));
            }
            TextureKind::Checker2d { even, odd, scale } | TextureKind::Checker3d { even, odd, scale } => {
                let ty = if matches!(t.kind, TextureKind::Checker2d { .. }) { "checker2d" } else { "checker3d" };
                let _ = writeln!(s, "type = \"{ty}\"\neven = {}\nodd = {}", vec3(even.v), vec3(odd.v));
                let _ = writeln!(s, "scale = {}", num(scale.v));
            }
            TextureKind::Image { file, scale, tint, raw, sampler } => {
                let _ = writeln!(s, "type = \"image\"\nfile = {}", self.path(file));
                let _ = writeln!(s, "scale = {}\ntint = {}", vec2(scale.v), vec3(tint.v));
                if *raw {
                    let _ = writeln!(s, "raw = true");
                }
                write_sampler(s, sampler);
            }
            TextureKind::ImageAlpha { file, scale, tint } => {
                let _ = writeln!(s, "type = \"image_alpha\"\nfile = {}", self.path(file));
                let _ = writeln!(s, "scale = {}\ntint = {}", vec2(scale.v), vec3(tint.v));
            }
            TextureKind::Attribute { attribute, scale } => {
                let _ = writeln!(s, "type = \"mesh_attribute\"\nattribute = {}", string(&attribute.v));
                let _ = writeln!(s, "scale = {}", num(scale.v));
            }
        }
        s.push('\n');
    }

    fn material(&self, s: &mut String, m: &MaterialDesc) {
        let _ = writeln!(s, "[materials.{}]", string(&m.name));
        let base = |s: &mut String| {
            let _ = match &m.base {
                BaseDesc::Color(c) => writeln!(s, "color = {}", vec3(c.v)),
                BaseDesc::Texture(t) => writeln!(s, "texture = {}", string(&t.v)),
            };
        };
        match &m.pbr {
            None => {
                let _ = writeln!(s, "type = \"phong\"");
                base(s);
                let _ = writeln!(
                    s,
                    "ka = {}\nkd = {}\nks = {}\nexponent = {}\nblinn = {}",
                    num(m.ka.v),
                    num(m.kd.v),
                    num(m.ks.v),
                    num(m.exponent.v),
                    m.blinn
                );
                let _ = writeln!(s, "kr = {}\nkt = {}\nior = {}", vec3(m.kr.v), vec3(m.kt.v), num(m.ior.v));
                let _ = writeln!(s, "fresnel = {}\ncasts_shadow = {}", m.fresnel, m.casts_shadow);
            }
            Some(PbrDesc::Diffuse { two_sided }) => {
                let _ = writeln!(s, "type = \"diffuse\"");
                base(s);
                let _ = writeln!(s, "two_sided = {two_sided}");
            }
            Some(PbrDesc::Conductor { eta, k, specular, alpha, alpha_v, distribution, two_sided }) => {
                let _ = writeln!(s, "type = \"conductor\"\neta = {}\nk = {}", param(eta), param(k));
                let _ = writeln!(s, "specular = {}\nalpha = {}", param(specular), param(alpha));
                if let Some(a) = alpha_v {
                    let _ = writeln!(s, "alpha_v = {}", param(a));
                }
                let _ = writeln!(s, "distribution = \"{}\"", distribution.name());
                let _ = writeln!(s, "two_sided = {two_sided}");
            }
            Some(PbrDesc::Dielectric { ext_ior, alpha, alpha_v, distribution, reflectance, transmittance }) => {
                let _ = writeln!(s, "type = \"dielectric\"\nior = {}\next_ior = {}", num(m.ior.v), num(ext_ior.v));
                let _ = writeln!(s, "alpha = {}\ndistribution = \"{}\"", param(alpha), distribution.name());
                if let Some(a) = alpha_v {
                    let _ = writeln!(s, "alpha_v = {}", param(a));
                }
                let _ = writeln!(s, "specular_reflectance = {}", param(reflectance));
                let _ = writeln!(s, "specular_transmittance = {}", param(transmittance));
            }
            Some(PbrDesc::Plastic { ext_ior, alpha, distribution, specular, nonlinear, two_sided }) => {
                let _ = writeln!(s, "type = \"plastic\"");
                base(s);
                let _ = writeln!(s, "ior = {}\next_ior = {}", num(m.ior.v), num(ext_ior.v));
                let _ = writeln!(s, "alpha = {}\ndistribution = \"{}\"", num(alpha.v), distribution.name());
                let _ = writeln!(s, "specular = {}\nnonlinear = {nonlinear}\ntwo_sided = {two_sided}", param(specular));
            }
            Some(PbrDesc::Coated { conductor, alpha, thickness, albedo, g, max_depth, samples, two_sided }) => {
                match conductor {
                    None => {
                        let _ = writeln!(s, "type = \"coated_diffuse\"");
                        base(s);
                    }
                    Some(c) => {
                        let _ =
                            writeln!(s, "type = \"coated_conductor\"\neta = {}\nk = {}", param(&c.eta), param(&c.k));
                        let _ = writeln!(s, "conductor_alpha = {}", param(&c.alpha));
                    }
                }
                let _ =
                    writeln!(s, "ior = {}\nalpha = {}\nthickness = {}", num(m.ior.v), param(alpha), param(thickness));
                let _ = writeln!(s, "albedo = {}\ng = {}", param(albedo), param(g));
                let _ = writeln!(s, "max_depth = {}\nsamples = {}\ntwo_sided = {two_sided}", max_depth.v, samples.v);
            }
            Some(PbrDesc::Principled(p)) => {
                let _ = writeln!(s, "type = \"principled\"");
                base(s);
                let params = [
                    ("roughness", &p.roughness),
                    ("anisotropic", &p.anisotropic),
                    ("metallic", &p.metallic),
                    ("spec_trans", &p.spec_trans),
                    ("spec_tint", &p.spec_tint),
                    ("sheen", &p.sheen),
                    ("sheen_tint", &p.sheen_tint),
                    ("flatness", &p.flatness),
                    ("clearcoat", &p.clearcoat),
                    ("clearcoat_gloss", &p.clearcoat_gloss),
                ];
                for (key, v) in params {
                    let _ = writeln!(s, "{key} = {}", param(v));
                }
                let _ = writeln!(s, "eta = {}", num(p.eta.v));
                let _ = writeln!(s, "diffuse_reflectance_sampling_rate = {}", num(p.diffuse_rate.v));
                let _ = writeln!(s, "main_specular_sampling_rate = {}", num(p.specular_rate.v));
                let _ = writeln!(s, "clearcoat_sampling_rate = {}", num(p.clearcoat_rate.v));
            }
            Some(PbrDesc::PrincipledThin(p)) => {
                let _ = writeln!(s, "type = \"principled_thin\"");
                base(s);
                let params = [
                    ("roughness", &p.roughness),
                    ("anisotropic", &p.anisotropic),
                    ("spec_trans", &p.spec_trans),
                    ("eta", &p.eta),
                    ("spec_tint", &p.spec_tint),
                    ("sheen", &p.sheen),
                    ("sheen_tint", &p.sheen_tint),
                    ("flatness", &p.flatness),
                    ("diff_trans", &p.diff_trans),
                ];
                for (key, v) in params {
                    let _ = writeln!(s, "{key} = {}", param(v));
                }
                let rates = [
                    ("specular_reflectance_sampling_rate", &p.specular_reflection_rate),
                    ("specular_transmittance_sampling_rate", &p.specular_transmission_rate),
                    ("diffuse_reflectance_sampling_rate", &p.diffuse_reflection_rate),
                    ("diffuse_transmittance_sampling_rate", &p.diffuse_transmission_rate),
                ];
                for (key, v) in rates {
                    let _ = writeln!(s, "{key} = {}", num(v.v));
                }
            }
            Some(PbrDesc::MetallicRoughness(p)) => {
                let _ = writeln!(s, "type = \"metallic_roughness\"");
                base(s);
                let _ = writeln!(s, "metallic = {}\nroughness = {}", param(&p.metallic), param(&p.roughness));
                let _ = writeln!(s, "transmission = {}", param(&p.transmission));
                let _ = writeln!(s, "ior = {}\nvertex_color = {}", num(m.ior.v), p.vertex_color);
                if let Some(e) = &p.emission_texture {
                    let _ = writeln!(s, "emission_texture = {}", param(e));
                }
                let _ = writeln!(s, "normal_scale = {}", num(p.normal_scale.v));
                let l = &p.layers;
                let layers = [
                    ("specular", &l.specular),
                    ("specular_color", &l.specular_color),
                    ("sheen_color", &l.sheen_color),
                    ("sheen_roughness", &l.sheen_roughness),
                    ("clearcoat", &l.clearcoat),
                    ("clearcoat_roughness", &l.clearcoat_roughness),
                    ("clearcoat_normal_map", &l.clearcoat_normal_map),
                ];
                for (key, v) in layers {
                    if let Some(v) = v {
                        let _ = writeln!(s, "{key} = {}", param(v));
                    }
                }
                if let Some(k) = &l.clearcoat_normal_scale {
                    let _ = writeln!(s, "clearcoat_normal_scale = {}", num(k.v));
                }
                if p.unlit {
                    let _ = writeln!(s, "unlit = true");
                }
                if let Some(v) = &p.volume {
                    let _ = writeln!(s, "volume = true\nattenuation_color = {}", vec3(v.attenuation_color.v));
                    if let Some(d) = &v.attenuation_distance {
                        let _ = writeln!(s, "attenuation_distance = {}", num(d.v));
                    }
                }
            }
            Some(PbrDesc::ThinDielectric { ext_ior, reflectance, transmittance }) => {
                let _ = writeln!(s, "type = \"thin_dielectric\"\nior = {}\next_ior = {}", num(m.ior.v), num(ext_ior.v));
                let _ = writeln!(s, "specular_reflectance = {}", param(reflectance));
                let _ = writeln!(s, "specular_transmittance = {}", param(transmittance));
            }
            Some(PbrDesc::DiffuseTransmission { transmittance, scale }) => {
                let _ = writeln!(s, "type = \"diffuse_transmission\"");
                base(s);
                let _ = writeln!(s, "transmittance = {}\nscale = {}", param(transmittance), num(scale.v));
            }
            Some(PbrDesc::Blend { materials, weight, mode }) => {
                let _ = writeln!(s, "type = \"blend\"");
                let _ = writeln!(s, "materials = [{}, {}]", string(&materials[0].v), string(&materials[1].v));
                let _ = writeln!(s, "weight = {}\nmode = {}", param(weight), string(mode.name()));
            }
        }
        if let Some(o) = &m.opacity {
            let _ = writeln!(s, "opacity = {}", param(o));
        }
        if let Some(a) = &m.alpha {
            let _ = writeln!(s, "alpha_coverage = {}\nalpha_mode = \"{}\"", param(&a.coverage), a.mode.v.name());
            if let Some(c) = &a.cutoff {
                let _ = writeln!(s, "alpha_cutoff = {}", num(c.v));
            }
        }
        match &m.perturb {
            Some(PerturbDesc::NormalMap(n)) => {
                let _ = writeln!(s, "normal_map = {}", param(n));
            }
            Some(PerturbDesc::BumpMap { height, scale }) => {
                let _ = writeln!(s, "bump_map = {}\nbump_scale = {}", param(height), num(scale.v));
            }
            None => {}
        }
        if let Some(e) = &m.emission {
            let _ = writeln!(s, "emission = {}\nemission_two_sided = {}", vec3(e.v), m.emission_two_sided);
        }
        s.push('\n');
    }

    fn object(&self, s: &mut String, o: &ObjectDesc) {
        let _ = writeln!(s, "[[objects]]\nname = {}", string(&o.name));
        let ty = match &o.shape {
            ShapeDesc::Sphere { .. } => "sphere",
            ShapeDesc::Plane { .. } => "plane",
            ShapeDesc::Quad { .. } => "quad",
            ShapeDesc::Polygon { .. } => "polygon",
            ShapeDesc::Box { .. } => "box",
            ShapeDesc::Triangle { .. } => "triangle",
            ShapeDesc::Disk { .. } => "disk",
            ShapeDesc::Cylinder { .. } => "cylinder",
            ShapeDesc::Mesh(_) | ShapeDesc::MeshFile(_) => "mesh",
        };
        let _ = writeln!(s, "type = \"{ty}\"");
        if let Some(m) = &o.material {
            let _ = writeln!(s, "material = {}", string(&m.v));
        }
        let points = |s: &mut String, key: &str, v: &Val<Vec<Val<Vec3>>>| {
            let items: Vec<String> = v.v.iter().map(|p| vec3(p.v)).collect();
            let _ = writeln!(s, "{key} = [{}]", items.join(", "));
        };
        match &o.shape {
            ShapeDesc::Sphere { center, radius } => {
                let _ = writeln!(s, "center = {}\nradius = {}", vec3(center.v), num(radius.v));
            }
            ShapeDesc::Plane { point, normal } => {
                let _ = writeln!(s, "point = {}\nnormal = {}", vec3(point.v), vec3(normal.v));
            }
            ShapeDesc::Disk { radius, inner_radius } => {
                let _ = writeln!(s, "radius = {}\ninner_radius = {}", num(radius.v), num(inner_radius.v));
            }
            ShapeDesc::Cylinder { radius, z_min, z_max } => {
                let _ = writeln!(s, "radius = {}\nz_min = {}\nz_max = {}", num(radius.v), num(z_min.v), num(z_max.v));
            }
            ShapeDesc::Quad { origin, edge_u, edge_v } => {
                let _ = writeln!(
                    s,
                    "origin = {}\nedge_u = {}\nedge_v = {}",
                    vec3(origin.v),
                    vec3(edge_u.v),
                    vec3(edge_v.v)
                );
            }
            ShapeDesc::Polygon { vertices } | ShapeDesc::Triangle { vertices } => points(s, "vertices", vertices),
            ShapeDesc::Box { min, max } => {
                let _ = writeln!(s, "min = {}\nmax = {}", vec3(min.v), vec3(max.v));
            }
            ShapeDesc::Mesh(m) => {
                let dense = |s: &mut String, key: &str, v: &[Vec3]| {
                    let items: Vec<String> = v.iter().map(|p| vec3(*p)).collect();
                    let _ = writeln!(s, "{key} = [{}]", items.join(", "));
                };
                dense(s, "positions", &m.positions.v);
                let tris: Vec<String> = m.indices.v.iter().map(|t| format!("[{}, {}, {}]", t[0], t[1], t[2])).collect();
                let _ = writeln!(s, "indices = [{}]", tris.join(", "));
                if let Some(n) = &m.normals {
                    dense(s, "normals", &n.v);
                }
                if let Some(uv) = &m.uvs {
                    let items: Vec<String> = uv.v.iter().map(|p| vec2(*p)).collect();
                    let _ = writeln!(s, "uvs = [{}]", items.join(", "));
                }
                let _ = writeln!(s, "smooth = {}", m.smooth.v);
            }
            ShapeDesc::MeshFile(f) => {
                let _ = writeln!(s, "file = {}\nsmooth = {}", self.path(&f.file), f.smooth.v);
                if let Some(p) = &f.part {
                    let _ = writeln!(s, "part = {}", p.v);
                }
                if f.flip_v {
                    let _ = writeln!(s, "flip_v = true");
                }
                if f.world_winding {
                    let _ = writeln!(s, "world_winding = true");
                }
            }
        }
        if o.flip_normals {
            let _ = writeln!(s, "flip_normals = true");
        }
        if !o.transform.is_empty() {
            let _ = writeln!(s, "transform = {}", transforms(&o.transform));
        }
        if let Some(inst) = &o.instances {
            let list: Vec<String> = inst.v.iter().map(|p| transforms(&p.v)).collect();
            let _ = writeln!(s, "instances = [\n  {},\n]", list.join(",\n  "));
        }
        s.push('\n');
    }

    fn light(&self, s: &mut String, l: &LightDesc) {
        let _ = writeln!(s, "[[lights]]");
        let falloff = |f: &Falloff| match f {
            Falloff::None => "none",
            Falloff::InverseSquare => "inverse_square",
        };
        match &l.kind {
            LightKind::Point { position, falloff: f } => {
                let _ = writeln!(s, "type = \"point\"\nposition = {}\nfalloff = \"{}\"", vec3(position.v), falloff(f));
            }
            LightKind::Directional { direction } => {
                let _ = writeln!(s, "type = \"directional\"\ndirection = {}", vec3(direction.v));
            }
            LightKind::Spot { position, aim, inner, outer, edge, falloff: f, pattern } => {
                let _ = writeln!(s, "type = \"spot\"\nposition = {}", vec3(position.v));
                let _ = match aim {
                    Aim::Direction(d) => writeln!(s, "direction = {}", vec3(d.v)),
                    Aim::LookAt(p) => writeln!(s, "look_at = {}", vec3(p.v)),
                };
                let _ = writeln!(s, "inner_angle = {}\nouter_angle = {}", num(inner.v), num(outer.v));
                let edge = match edge {
                    prism::SpotEdge::Smoothstep => "smoothstep",
                    prism::SpotEdge::LinearAngle => "linear_angle",
                    prism::SpotEdge::SquaredCosine => "squared_cosine",
                };
                let _ = writeln!(s, "edge = \"{edge}\"");
                let _ = writeln!(s, "falloff = \"{}\"", falloff(f));
                if let Some(p) = pattern {
                    let _ = writeln!(s, "texture = {}\ntexture_up = {}", string(&p.texture.v), vec3(p.up.v));
                }
            }
            LightKind::Environment { file, transform, mapping } => {
                let _ = writeln!(s, "type = \"environment\"");
                if let Some(f) = file {
                    let _ = writeln!(s, "file = {}\nmapping = {}", self.path(f), string(mapping.name()));
                }
                if !transform.is_empty() {
                    let _ = writeln!(s, "transform = {}", transforms(transform));
                }
            }
        }
        let _ = writeln!(s, "color = {}\nintensity = {}\n", vec3(l.color.v), num(l.intensity.v));
    }
}

fn transforms(ops: &[Val<TransformOp>]) -> String {
    let items: Vec<String> = ops
        .iter()
        .map(|op| match &op.v {
            TransformOp::Translate(t) => format!("{{ translate = {} }}", vec3(t.v)),
            TransformOp::Rotate { axis, degrees } => {
                format!("{{ rotate = {}, degrees = {} }}", vec3(axis.v), num(degrees.v))
            }
            TransformOp::Scale(v) => format!("{{ scale = {} }}", vec3(v.v)),
            TransformOp::Matrix(m) => {
                let v: Vec<String> = m.v.iter().map(|x| num(*x)).collect();
                format!("{{ matrix = [{}] }}", v.join(", "))
            }
        })
        .collect();
    format!("[{}]", items.join(", "))
}

/// An image texture's sampling keys, where they differ from the defaults.
fn write_sampler(s: &mut String, sm: &crate::description::SamplerDesc) {
    use crate::description::{IMAGE_FILTERS, WRAPS};
    let wrap = |w| WRAPS.iter().find(|(_, x)| *x == w).map_or("repeat", |(n, _)| n);
    match sm.wrap {
        [prism::Wrap::Repeat, prism::Wrap::Repeat] => {}
        [u, v] if u == v => {
            let _ = writeln!(s, "wrap = \"{}\"", wrap(u));
        }
        [u, v] => {
            let _ = writeln!(s, "wrap = [\"{}\", \"{}\"]", wrap(u), wrap(v));
        }
    }
    if sm.filter != crate::description::ImageFilter::Bilinear {
        let name = IMAGE_FILTERS.iter().find(|(_, f)| *f == sm.filter).map_or("bilinear", |(n, _)| n);
        let _ = writeln!(s, "filter = \"{name}\"");
    }
    if let Some(u) = &sm.uv_set {
        let _ = writeln!(s, "uv_set = {}", u.v);
    }
    if let Some(o) = &sm.offset {
        let _ = writeln!(s, "offset = {}", vec2(o.v));
    }
    if let Some(r) = &sm.rotation {
        let _ = writeln!(s, "rotation = {}", num(r.v));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_to_the_same_f32() {
        for x in [0.1f32, 1.0 / 3.0, 1e-38, 3.4e38, -0.0, 19.5, 16777217.0, 0.123_456_79] {
            let back = num(x).parse::<f64>().unwrap() as f32;
            assert_eq!(back.to_bits(), x.to_bits(), "{x} → {}", num(x));
        }
    }

    #[test]
    fn strings_are_escaped() {
        assert_eq!(string("a \"b\"\\\n"), "\"a \\\"b\\\"\\\\\\n\"");
    }
}
