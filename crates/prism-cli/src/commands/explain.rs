//! `prism explain`: the ray tree of one pixel, printed for people learning
//! the recursive algorithm. Every ray shows why it exists, what it hit, its
//! shadow rays, its children and the colour it returns.

use crate::args::ExplainArgs;
use anyhow::{Result, bail};
use prism::image::srgb8;
use prism::integrator::{RayKind, RayNode, Stop, explain};
use prism::math::{Color, Vec3};
use prism::{IntegratorKind, Light, Named, Sampling, Scene, Settings};
use std::fmt::Write;

/// `prism explain`.
pub(super) fn run(a: &ExplainArgs) -> anyhow::Result<()> {
    let loaded = super::load(&a.scene, &a.overrides.to_overrides())?;
    let which = a.sample.map_or(Which::Centre, Which::Sample);
    let (x, y) = a.pixel;
    super::print(&explain_pixel(&loaded.scene, &loaded.settings, x, y, which)?)
}

/// Which camera ray of the pixel to follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// Through the pixel centre.
    Centre,
    /// Sample `n` of the render (its jittered position).
    Sample(u32),
}

/// The full explanation of pixel `(x, y)`.
pub fn explain_pixel(scene: &Scene, settings: &Settings, x: u32, y: u32, which: Which) -> Result<String> {
    let s = settings;
    if x >= s.width || y >= s.height {
        bail!(
            "pixel {x},{y} is outside the {}x{} image (x must be 0..={}, y 0..={})",
            s.width,
            s.height,
            s.width - 1,
            s.height - 1
        );
    }
    let mut out = String::new();
    let ray = match which {
        Which::Centre => {
            let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
            writeln!(
                out,
                "pixel {x},{y} of a {}x{} image, the ray through the pixel centre ({}, {})",
                s.width,
                s.height,
                num(fx),
                num(fy)
            )?;
            scene.camera().ray(fx, fy, s.width, s.height)
        }
        Which::Sample(n) => {
            if n >= s.spp {
                bail!("sample {n} does not exist: the scene takes {} samples per pixel (0..={})", s.spp, s.spp - 1);
            }
            writeln!(out, "pixel {x},{y} of a {}x{} image, sample {n} of {}", s.width, s.height, s.spp)?;
            Sampling::new(s).camera_ray(scene.camera(), x, y, n)
        }
    };
    let name = s.integrator.name();
    let depth = if s.integrator == IntegratorKind::Raycast { 1 } else { s.max_depth };
    writeln!(
        out,
        "integrator {name}, max depth {depth}, contribution threshold {}, background {}",
        num(s.threshold),
        vec(scene.background())
    )?;
    if matches!(s.integrator, IntegratorKind::Debug(_)) {
        writeln!(out, "note: the scene renders a debug view; the tree below is the Whitted tracer's")?;
    }
    if s.integrator == IntegratorKind::Path {
        writeln!(
            out,
            "note: the path tracer's samples are random walks; the tree below is the Whitted tracer's, \
             with each material's Whitted stand-in (docs/rendering.md); the last line is the path tracer's pixel"
        )?;
    }
    writeln!(out)?;

    let tree = explain(scene, s, &ray);
    node(&mut out, scene, &tree, None)?;

    let (rays, shadows) = (tree.traced(), shadow_rays(&tree));
    writeln!(out)?;
    writeln!(out, "{rays} ray{} and {shadows} shadow ray{} traced", plural(rays), plural(shadows))?;
    writeln!(out, "this ray returns linear {}, sRGB 8-bit {}", vec(tree.radiance), srgb(tree.radiance))?;
    let (mean, samples) = prism::render_pixel(scene, &Settings { crop: None, samples: None, ..s.clone() }, x, y)?;
    writeln!(
        out,
        "pixel {x},{y} renders as linear {}, sRGB 8-bit {} (mean of {samples} sample{})",
        vec(mean),
        srgb(mean),
        plural(samples as usize)
    )?;
    Ok(out)
}

fn shadow_rays(n: &RayNode) -> usize {
    n.shadows.len() + n.children.iter().map(shadow_rays).sum::<usize>()
}

fn node(out: &mut String, scene: &Scene, n: &RayNode, parent: Option<Color>) -> Result<()> {
    let pad = "    ".repeat(n.depth.saturating_sub(1) as usize);
    let kind = match n.kind {
        RayKind::Primary => "primary",
        RayKind::Reflected => "reflected",
        RayKind::Refracted => "refracted",
    };
    write!(out, "{pad}[{}] {kind} ray, weight {}", n.depth, vec(n.weight))?;
    if let Some(k) = parent.and_then(|p| ratio(n.weight, p)) {
        write!(out, ", k = {}", vec(k))?;
    }
    writeln!(out)?;
    let pad = format!("{pad}    ");
    writeln!(out, "{pad}origin {}, direction {}", vec(n.ray.origin), vec(n.ray.dir))?;
    if matches!(n.stop, Stop::Threshold | Stop::MaxDepth) {
        writeln!(out, "{pad}stop: {}", n.stop.describe())?;
        return Ok(());
    }
    let Some(hit) = &n.hit else {
        writeln!(out, "{pad}hits nothing")?;
        writeln!(out, "{pad}stop: {}", n.stop.describe())?;
        writeln!(out, "{pad}returns {}", vec(n.radiance))?;
        return Ok(());
    };
    let shape = scene.objects().get(hit.object as usize).map_or("object", |o| o.shape.kind());
    let name = if hit.name.is_empty() {
        format!("{shape} #{}", hit.object)
    } else {
        format!("\"{}\" ({shape} #{})", hit.name, hit.object)
    };
    writeln!(
        out,
        "{pad}hits {name}, material #{}, at t = {}, from {}",
        hit.material,
        num(hit.t),
        if hit.inside { "inside" } else { "outside" }
    )?;
    writeln!(out, "{pad}    point {}, normal {}", vec(hit.point), vec(hit.normal))?;
    let mut lit = Color::ZERO;
    for s in &n.shadows {
        let light = light_kind(scene.lights().get(s.light));
        let at = if s.dist.is_finite() {
            format!("{light} at distance {}", num(s.dist))
        } else {
            format!("{light} at infinity")
        };
        if s.visible {
            writeln!(
                out,
                "{pad}shadow ray to light {} ({at}): n·l = {}, visible, adds {}",
                s.light,
                num(s.cos),
                vec(s.contribution)
            )?;
        } else {
            writeln!(out, "{pad}shadow ray to light {} ({at}): n·l = {}, blocked, adds nothing", s.light, num(s.cos))?;
        }
        lit += s.contribution;
    }
    let unlit = scene.lights().len().saturating_sub(n.shadows.len());
    let shaded = match scene.materials().get(hit.material as usize) {
        Some(_) => {
            let m = scene.whitted_material(prism::MaterialId(hit.material));
            m.kd != 0.0 || m.ks != 0.0
        }
        None => true,
    };
    if !shaded && !scene.lights().is_empty() {
        writeln!(out, "{pad}no diffuse or specular term (kd = ks = 0): no shadow rays")?;
    } else if unlit > 0 {
        writeln!(out, "{pad}{unlit} light{} behind the surface or dark there: no shadow ray", plural(unlit))?;
    }
    writeln!(out, "{pad}local colour {} = ambient {} + lights {}", vec(n.local), vec(n.local - lit), vec(lit))?;
    writeln!(out, "{pad}stop: {}", n.stop.describe())?;
    for c in &n.children {
        node(out, scene, c, Some(n.weight))?;
        if let Some(k) = ratio(c.weight, n.weight) {
            let kind = match c.kind {
                RayKind::Reflected => "reflected",
                RayKind::Refracted => "refracted",
                RayKind::Primary => "primary",
            };
            writeln!(
                out,
                "{pad}{kind} adds k × its colour = {} × {} = {}",
                vec(k),
                vec(c.radiance),
                vec(k * c.radiance)
            )?;
        }
    }
    if n.children.is_empty() {
        writeln!(out, "{pad}returns {} (the local colour)", vec(n.radiance))?;
    } else {
        writeln!(out, "{pad}returns {} = local colour + what the secondary rays add", vec(n.radiance))?;
    }
    Ok(())
}

/// The branch weight `k` of a child, where the parent's accumulated weight
/// lets it be recovered (no zero channel).
fn ratio(child: Color, parent: Color) -> Option<Color> {
    (parent.min_element() > 0.0).then(|| child / parent)
}

fn light_kind(l: Option<&Light>) -> &'static str {
    l.map_or("light", Light::kind)
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// Three decimals, without a minus sign on a value that rounds to zero.
fn num(v: f32) -> String {
    let s = format!("{v:.3}");
    if s == "-0.000" { "0.000".into() } else { s }
}

fn vec(v: Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

fn srgb(c: Color) -> String {
    let [r, g, b] = c.to_array().map(srgb8);
    format!("({r}, {g}, {b})")
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism::shape::{Plane, Sphere};
    use prism::{Camera, Material, Object, Phong, Projection, Shape};
    use prism::{Falloff, Texture, Transform};

    /// A mirror sphere in front of a diffuse plane, one point light; the
    /// plane is left out with `ball_only`.
    fn scene_with(ball_only: bool) -> (Scene, Settings) {
        let settings = Settings { width: 20, height: 10, spp: 2, ..Settings::default() };
        let camera =
            Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 40.0 })
                .unwrap();
        let mut b = Scene::builder(camera);
        let grey = b.add_texture(Texture::Constant(Vec3::splat(0.5)));
        let diffuse = b.add_material(Material::Phong(Phong { base: grey, ..Phong::default() }));
        let mirror = b.add_material(Material::Phong(Phong {
            base: grey,
            kd: 0.0,
            ka: 0.0,
            kr: Vec3::splat(0.9),
            ..Phong::default()
        }));
        b.add_object(Object {
            name: "ball".into(),
            shape: Shape::Sphere(Sphere { center: Vec3::ZERO, radius: 1.0 }),
            transform: Transform::default(),
            material: mirror,
            flip_normals: false,
        });
        if !ball_only {
            b.add_object(Object {
                name: String::new(),
                shape: Shape::Plane(Plane { point: Vec3::ZERO, normal: -Vec3::Z }),
                // Behind the camera, where the mirror sends the centre ray.
                transform: Transform::translate(Vec3::new(0.0, 0.0, 8.0)),
                material: diffuse,
                flip_normals: false,
            });
        }
        b.add_light(Light::Point { position: Vec3::new(0.0, 0.0, 4.0), intensity: Vec3::ONE, falloff: Falloff::None });
        (b.build().unwrap(), settings)
    }

    fn scene() -> (Scene, Settings) {
        scene_with(false)
    }

    #[test]
    fn a_mirror_pixel_shows_its_reflected_child() {
        let (s, settings) = scene();
        let text = explain_pixel(&s, &settings, 10, 5, Which::Centre).unwrap();
        assert!(text.contains("[1] primary ray"), "{text}");
        assert!(text.contains("hits \"ball\" (sphere #0)"), "{text}");
        assert!(text.contains("    [2] reflected ray"), "{text}");
        assert!(text.contains("k = (0.900, 0.900, 0.900)"), "{text}");
        assert!(text.contains("kd = ks = 0"), "{text}");
        assert!(text.contains("hits plane #1"), "{text}");
        assert!(text.contains("shadow ray to light 0 (point"), "{text}");
        assert!(text.contains("sRGB 8-bit ("), "{text}");
        assert!(!text.contains("-0.000"), "{text}");
    }

    #[test]
    fn a_background_pixel_leaves_the_scene() {
        let (s, settings) = scene_with(true);
        let text = explain_pixel(&s, &settings, 0, 0, Which::Sample(1)).unwrap();
        assert!(text.contains("sample 1 of 2"), "{text}");
        assert!(text.contains("hits nothing"), "{text}");
        assert!(text.contains(Stop::LeftScene.describe()), "{text}");
    }

    #[test]
    fn out_of_range_pixels_and_samples_are_errors() {
        let (s, settings) = scene();
        let e = explain_pixel(&s, &settings, 20, 0, Which::Centre).unwrap_err();
        assert!(e.to_string().contains("outside the 20x10 image"), "{e}");
        let e = explain_pixel(&s, &settings, 0, 0, Which::Sample(2)).unwrap_err();
        assert!(e.to_string().contains("2 samples per pixel"), "{e}");
    }

    #[test]
    fn max_depth_cuts_the_tree() {
        let (s, mut settings) = scene();
        settings.max_depth = 1;
        let text = explain_pixel(&s, &settings, 10, 5, Which::Centre).unwrap();
        assert!(text.contains(Stop::MaxDepth.describe()), "{text}");
    }
}
