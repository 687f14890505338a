//! Prism's thin dielectric and blend against Mitsuba 3's own:
//! `data/mitsuba_blend.txt` holds what Mitsuba 3.9.1 (`scalar_rgb`)
//! returned for `thindielectric` and for `blendbsdf` over pairs of BSDFs
//! (rough, smooth and delta lobes, a `twosided` part seen from below, a
//! blend inside a blend) at random directions (`data/mitsuba_blend.py` wrote
//! it). Each configuration is built as a Prism material on a quad facing +z,
//! whose shading frame is the world's, and shaded as the path tracer shades
//! it ([`Surface`]).
//!
//! - `eval` and `pdf` agree to f32 rounding (10⁻⁴ relative).
//! - Mitsuba 3.9.1 returns the mixture's weight and pdf at the sampled
//!   direction, not the part's: at each of its non-delta samples the weight
//!   is Prism's `eval/pdf` there, and the pdf Prism's `pdf`.
//! - Every sample of Mitsuba's is drawn again from the same random numbers:
//!   the parts are Beckmann, smooth or diffuse, which Prism samples as
//!   Mitsuba does, so the direction, the weight and the pdf agree, delta or
//!   not. A few samples may cross to another branch where a random number
//!   sits on a boundary; a two-sided part seen from behind draws other
//!   directions (Prism mirrors its frame otherwise). Where the sampled part finds
//!   no direction (a rough glass's microfacet sample on the wrong side of
//!   the surface), Prism ends the path, while Mitsuba keeps the part's
//!   direction with the other part's value there (once in the data).

use prism::integrator::surface::Surface;
use prism::material::{
    BlendMaterial, BlendMode, ConductorMaterial, DielectricMaterial, DiffuseMaterial, PlasticMaterial,
    ThinDielectricMaterial,
};
use prism::math::Ray;
use prism::sampler::Sampler;
use prism::shape::Quad;
use prism::{Camera, Color, Material, Object, Pattern, Projection, Scene, Shape, Texture, Transform, Vec2, Vec3};

const DATA: &str = include_str!("data/mitsuba_blend.txt");

/// Makes the textures the materials read.
struct Textures(Vec<Texture>);

impl Textures {
    fn id(&mut self, c: Color) -> prism::TextureId {
        self.0.push(Texture::Constant(c));
        prism::TextureId(self.0.len() as u32 - 1)
    }
}

/// The configuration `name` of `mitsuba_blend.py`.
fn configuration(name: &str, t: &mut Textures) -> Material {
    let red = Color::new(0.7, 0.4, 0.2);
    let (gold_eta, gold_k) = prism::bsdf::metal("Au").unwrap();
    let diffuse = |two_sided, t: &mut Textures| {
        Material::Diffuse(DiffuseMaterial { reflectance: t.id(red), two_sided, emission: None })
    };
    let conductor = |alpha: f32, t: &mut Textures| {
        Material::Conductor(ConductorMaterial {
            eta: t.id(gold_eta),
            k: t.id(gold_k),
            specular: t.id(Color::ONE),
            alpha: t.id(Color::splat(alpha)),
            alpha_v: None,
            distribution: prism::bsdf::Distribution::Beckmann,
            two_sided: false,
            emission: None,
        })
    };
    let thin = |t: &mut Textures| {
        Material::ThinDielectric(ThinDielectricMaterial {
            int_ior: 1.7,
            ext_ior: 1.1,
            specular_reflectance: t.id(Color::new(0.9, 0.8, 0.7)),
            specular_transmittance: t.id(Color::new(0.5, 0.6, 0.4)),
            emission: None,
        })
    };
    let blend = |w: f32, a, b, t: &mut Textures| {
        Material::Blend(BlendMaterial {
            weight: t.id(Color::splat(w)),
            materials: Box::new([a, b]),
            mode: BlendMode::Mixture,
            emission: None,
        })
    };
    match name {
        "thin" => thin(t),
        "diffuse+roughgold" => {
            let (a, b) = (diffuse(false, t), conductor(0.3, t));
            blend(0.3, a, b, t)
        }
        "diffuse+gold" => {
            let (a, b) = (diffuse(false, t), conductor(0.0, t));
            blend(0.6, a, b, t)
        }
        "thin+diffuse" => {
            let (a, b) = (thin(t), diffuse(false, t));
            blend(0.4, a, b, t)
        }
        "twosided+roughglass" => {
            let glass = Material::Dielectric(DielectricMaterial {
                int_ior: 1.5,
                ext_ior: 1.0,
                alpha: t.id(Color::splat(0.2)),
                alpha_v: None,
                distribution: prism::bsdf::Distribution::Beckmann,
                specular_reflectance: t.id(Color::ONE),
                specular_transmittance: t.id(Color::ONE),
                emission: None,
            });
            let a = diffuse(true, t);
            blend(0.5, a, glass, t)
        }
        "plastic+blend" => {
            let plastic = Material::Plastic(PlasticMaterial {
                diffuse: t.id(red),
                specular: t.id(Color::ONE),
                int_ior: 1.49,
                ext_ior: 1.0,
                alpha: 0.0,
                distribution: prism::bsdf::Distribution::Ggx,
                nonlinear: false,
                two_sided: false,
                emission: None,
            });
            let (a, b) = (diffuse(false, t), conductor(0.3, t));
            let inner = blend(0.3, a, b, t);
            blend(0.7, plastic, inner, t)
        }
        other => panic!("unknown configuration {other}"),
    }
}

/// A scene of one 2 × 2 quad at z = 0 facing +z, of `material`.
fn scene(material: Material, textures: Vec<Texture>) -> Scene {
    let camera = Camera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 40.0 }).unwrap();
    let mut b = Scene::builder(camera);
    for t in textures {
        b.add_texture(t);
    }
    let m = b.add_material(material);
    let quad = Quad { origin: Vec3::new(-1.0, -1.0, 0.0), edge_u: Vec3::X * 2.0, edge_v: Vec3::Y * 2.0 };
    b.add_object(Object {
        name: "quad".into(),
        shape: Shape::Quad(quad),
        transform: Transform::IDENTITY,
        material: m,
        flip_normals: false,
    });
    b.build().unwrap()
}

/// The surface at the quad's centre seen from `wo`.
fn surface<'s>(scene: &'s Scene, wo: Vec3) -> Surface<'s> {
    let hit = scene.intersect(&Ray::new(wo, -wo), f32::INFINITY).expect("the ray hits the quad's centre");
    assert!(hit.p.length() < 1e-6 && hit.ns == Vec3::Z);
    let mut sampler = Sampler::new(Pattern::Independent, 0, 0, 0);
    Surface::new(scene, &hit, wo, &mut sampler)
}

/// Within `tol` relative, with an absolute floor far below any value here.
fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()) + 1e-7
}

#[test]
fn thin_dielectric_and_blends_match_mitsuba() {
    let mut scenes: Vec<(String, Scene)> = Vec::new();
    let (mut values, mut samples, mut delta_samples, mut lost, mut weights) = (0usize, 0usize, 0usize, 0usize, 0usize);
    let (mut counted, mut same) = (0usize, 0usize);
    let mut failures = Vec::new();
    for line in DATA.lines().filter(|l| !l.starts_with('#')) {
        let mut words = line.split(' ');
        let (tag, name) = (words.next().unwrap(), words.next().unwrap());
        let f: Vec<f32> = words.map(|w| w.parse::<f64>().unwrap() as f32).collect();
        if !scenes.iter().any(|(n, _)| n == name) {
            let mut t = Textures(Vec::new());
            let m = configuration(name, &mut t);
            scenes.push((name.to_owned(), scene(m, t.0)));
        }
        let scene = &scenes.iter().find(|(n, _)| n == name).unwrap().1;
        let wo = Vec3::new(f[0], f[1], f[2]);
        let s = surface(scene, wo);
        if tag == "E" {
            let wi = Vec3::new(f[3], f[4], f[5]);
            let ours = s.eval(wi).to_array().into_iter().chain([s.pdf(wi)]);
            for (a, b) in ours.zip(f[6..10].iter().copied()) {
                values += 1;
                if !close(a, b, 1e-4) {
                    failures.push(format!("{name}: eval/pdf at wo {wo}, wi {wi}: {a} vs Mitsuba's {b}"));
                }
            }
            continue;
        }
        let (u_lobe, u) = (f[3], Vec2::new(f[4], f[5]));
        let (wi, weight, pdf, delta) = (Vec3::new(f[6], f[7], f[8]), Color::new(f[9], f[10], f[11]), f[12], f[13]);
        if pdf == 0.0 || weight == Color::ZERO {
            // Mitsuba's part found nothing to sample (the back of a one-sided
            // part, a microfacet sample below the horizon): the path ends, as
            // Prism's does.
            if s.sample(u_lobe, u).is_some_and(|x| x.weight != Color::ZERO) {
                failures.push(format!("{name}: a sample at wo {wo}, u {u_lobe} {u}, where Mitsuba has none"));
            }
            continue;
        }
        samples += 1;
        delta_samples += usize::from(delta == 1.0);
        let Some(x) = s.sample(u_lobe, u) else {
            // The sampled part found no direction (a microfacet sample on
            // the wrong side), and Prism ends the path; Mitsuba keeps the
            // part's direction with the other part's value there.
            eprintln!("{name}: no sample at wo {wo}, u {u_lobe} {u}; Mitsuba's {wi}, weight {weight}");
            lost += 1;
            continue;
        };
        if delta == 0.0 {
            // Mitsuba's weight and pdf are the mixture's at its direction.
            weights += 1;
            let (f, p) = (s.eval(wi), s.pdf(wi));
            let ours = f / p;
            let ok =
                ours.to_array().iter().zip(weight.to_array()).all(|(&a, b)| close(a, b, 2e-3)) && close(p, pdf, 2e-3);
            if !ok {
                failures.push(format!("{name}: at Mitsuba's {wi} from {wo}: {ours}, {p} vs Mitsuba's {weight}, {pdf}"));
            }
        }
        // A two-sided part seen from behind mirrors its frame otherwise than
        // Mitsuba (the same lobe, other directions from the same numbers).
        if name.starts_with("twosided") && wo.z < 0.0 {
            continue;
        }
        counted += 1;
        if (x.wi - wi).length() > 1e-3 {
            eprintln!("{name}: at wo {wo}, u {u_lobe} {u}: {} vs Mitsuba's {wi}", x.wi);
            continue;
        }
        same += 1;
        let ok = x.weight.to_array().iter().zip(weight.to_array()).all(|(&a, b)| close(a, b, 2e-3))
            && close(x.pdf, pdf, 2e-3)
            && x.delta == (delta == 1.0);
        if !ok {
            failures.push(format!("{name}: sample at wo {wo}, u {u_lobe} {u}: {x:?} vs Mitsuba's {weight} {pdf}"));
        }
    }
    eprintln!(
        "{values} values; {samples} samples ({delta_samples} delta), {weights} weights at Mitsuba's directions; \
         {same} of {counted} in Mitsuba's direction"
    );
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
    assert!(values > 800 && samples > 400 && delta_samples > 100 && weights > 200, "too little data");
    assert!(same * 100 >= 97 * counted, "{same} of {counted} samples agree");
    assert!(lost * 100 <= samples, "{lost} of {samples} samples lost");
}
