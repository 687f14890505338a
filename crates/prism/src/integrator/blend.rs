//! Mitsuba 3's `blendbsdf` at a hit: two surfaces in proportion `1 − w : w`
//! ([`crate::material::BlendMode::Mixture`]).
//!
//! `eval` and `pdf` are the weighted sums of the two parts'. A sample comes
//! from one part, the second when `u_lobe ≤ w` (its `u_lobe` rescaled to
//! [0, 1]), as Mitsuba's `blendbsdf.cpp` chooses; Mitsuba 3.9.1 then returns
//! the mixture at that direction, and so does Prism: the pdf
//! `(1 − w)·p₀ + w·p₁` and the weight `((1 − w)·f₀ + w·f₁)/pdf`, where the
//! sampled part's `p` and `f` are its sample's own (for a delta lobe the
//! probability of the lobe, and the weight times it) and the other part's
//! are its `pdf` and `eval` there. (Checked against Mitsuba 3.9.1's
//! `scalar_rgb` `BSDF.sample` on every pair of diffuse, rough and smooth
//! conductor, thin and rough dielectric and rough plastic, to 4·10⁻⁷.)

use super::surface::Surface;
use crate::bsdf::BsdfSample;
use crate::math::{Color, Vec2, Vec3};

/// The two parts of a blend and the share of the second.
#[derive(Clone, Debug)]
pub(super) struct Blend<'s> {
    /// `w`, in [0, 1].
    pub weight: f32,
    pub parts: [Surface<'s>; 2],
    /// The direction the surface is seen from (world), where a mask around
    /// the blend lets rays through.
    pub wo: Vec3,
}

impl Blend<'_> {
    #[inline]
    fn shares(&self) -> [f32; 2] {
        [1.0 - self.weight, self.weight]
    }

    pub fn eval(&self, wi: Vec3) -> Color {
        let [a, b] = self.shares();
        self.parts[0].eval(wi) * a + self.parts[1].eval(wi) * b
    }

    pub fn pdf(&self, wi: Vec3) -> f32 {
        let [a, b] = self.shares();
        self.parts[0].pdf(wi) * a + self.parts[1].pdf(wi) * b
    }

    /// The part `u_lobe` chooses, and `u_lobe` rescaled for it (the weights
    /// 0 and 1 choose one part for every `u_lobe`).
    #[inline]
    fn choose(&self, u_lobe: f32) -> (usize, f32) {
        let w = self.weight;
        if w <= 0.0 {
            (0, u_lobe)
        } else if w >= 1.0 {
            (1, u_lobe)
        } else if u_lobe > w {
            (0, (u_lobe - w) / (1.0 - w))
        } else {
            (1, u_lobe / w)
        }
    }

    pub fn sample(&self, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let (i, u_part) = self.choose(u_lobe);
        let mut s = self.parts[i].sample(u_part, u)?;
        let shares = self.shares();
        let other = &self.parts[1 - i];
        let f = s.weight * (s.pdf * shares[i]) + other.eval(s.wi) * shares[1 - i];
        s.pdf = s.pdf * shares[i] + other.pdf(s.wi) * shares[1 - i];
        s.weight = f / s.pdf;
        Some(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::Distribution;
    use crate::bsdf::chi2::{Fit, chi2_of};
    use crate::camera::{Camera, Projection};
    use crate::material::{
        BlendMaterial, BlendMode, ConductorMaterial, DielectricMaterial, DiffuseMaterial, Material,
        ThinDielectricMaterial,
    };
    use crate::math::{Ray, Transform};
    use crate::sampler::{Pattern, Sampler};
    use crate::scene::{Object, Scene};
    use crate::shape::{Quad, Shape};
    use crate::texture::{Texture, TextureId};

    /// Builds materials over constant textures.
    #[derive(Default)]
    struct Parts(Vec<Texture>);

    impl Parts {
        fn t(&mut self, c: Color) -> TextureId {
            self.0.push(Texture::Constant(c));
            TextureId(self.0.len() as u32 - 1)
        }

        fn diffuse(&mut self, c: Color, two_sided: bool) -> Material {
            Material::Diffuse(DiffuseMaterial { reflectance: self.t(c), two_sided, emission: None })
        }

        fn metal(&mut self, alpha: f32) -> Material {
            let (eta, k) = crate::bsdf::metal("Cu").unwrap();
            Material::Conductor(ConductorMaterial {
                eta: self.t(eta),
                k: self.t(k),
                specular: self.t(Color::ONE),
                alpha: self.t(Color::splat(alpha)),
                alpha_v: None,
                distribution: Distribution::Ggx,
                two_sided: false,
                emission: None,
            })
        }

        fn glass(&mut self, alpha: f32) -> Material {
            Material::Dielectric(DielectricMaterial {
                int_ior: 1.5,
                ext_ior: 1.0,
                alpha: self.t(Color::splat(alpha)),
                alpha_v: None,
                distribution: Distribution::Ggx,
                specular_reflectance: self.t(Color::ONE),
                specular_transmittance: self.t(Color::ONE),
                emission: None,
            })
        }

        fn thin(&mut self) -> Material {
            Material::ThinDielectric(ThinDielectricMaterial {
                int_ior: 1.5,
                ext_ior: 1.0,
                specular_reflectance: self.t(Color::ONE),
                specular_transmittance: self.t(Color::ONE),
                emission: None,
            })
        }

        fn rough_plastic(&mut self) -> Material {
            Material::Plastic(crate::material::PlasticMaterial {
                diffuse: self.t(Color::new(0.6, 0.3, 0.1)),
                specular: self.t(Color::ONE),
                int_ior: 1.49,
                ext_ior: 1.0,
                alpha: 0.2,
                distribution: Distribution::Ggx,
                nonlinear: false,
                two_sided: false,
                emission: None,
            })
        }

        fn blend(&mut self, w: f32, a: Material, b: Material, mode: BlendMode) -> Material {
            let weight = self.t(Color::splat(w));
            Material::Blend(BlendMaterial { weight, materials: Box::new([a, b]), mode, emission: None })
        }
    }

    /// A quad at z = 0 facing +z, of `material`.
    fn scene(material: Material, parts: Parts) -> Scene {
        let camera = Camera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 40.0 }).unwrap();
        let mut b = Scene::builder(camera);
        parts.0.into_iter().for_each(|t| {
            b.add_texture(t);
        });
        let m = b.add_material(material);
        let quad = Quad { origin: Vec3::new(-1.0, -1.0, 0.0), edge_u: Vec3::X * 2.0, edge_v: Vec3::Y * 2.0 };
        b.add_object(Object {
            name: "q".into(),
            shape: Shape::Quad(quad),
            transform: Transform::IDENTITY,
            material: m,
            flip_normals: false,
        });
        b.build().unwrap()
    }

    fn surface<'s>(scene: &'s Scene, wo: Vec3, index: u32) -> Surface<'s> {
        let hit = scene.intersect(&Ray::new(wo, -wo), f32::INFINITY).unwrap();
        Surface::new(scene, &hit, wo, &mut Sampler::new(Pattern::Independent, 5, 0, index))
    }

    fn dir(deg: f32) -> Vec3 {
        let t = deg.to_radians();
        Vec3::new(t.sin() * 0.8, t.sin() * 0.6, t.cos())
    }

    /// χ² of a mixture's samples against its pdf, where the parts are
    /// glossy, diffuse, one-sided, two-sided seen from behind, delta
    /// (counted apart) or a blend themselves; every sample's weight is
    /// `eval/pdf` and its pdf `pdf` (Mitsuba 3.9.1's weight and pdf).
    #[test]
    fn chi2_of_mixtures() {
        let mut cases: Vec<(&str, Scene, Vec3)> = Vec::new();
        let mut p = Parts::default();
        let (a, b) = (p.diffuse(Color::new(0.7, 0.4, 0.2), false), p.metal(0.3));
        cases.push(("diffuse + rough copper", scene(p.blend(0.3, a, b, BlendMode::Mixture), p), dir(30.0)));
        for wo in [dir(40.0), -dir(60.0)] {
            let mut p = Parts::default();
            let (a, b) = (p.glass(0.4), p.diffuse(Color::splat(0.8), true));
            cases.push(("rough glass + two-sided diffuse", scene(p.blend(0.6, a, b, BlendMode::Mixture), p), wo));
        }
        let mut p = Parts::default();
        let (a, b) = (p.thin(), p.diffuse(Color::splat(0.5), false));
        cases.push(("thin dielectric + diffuse", scene(p.blend(0.5, a, b, BlendMode::Mixture), p), dir(50.0)));
        let mut p = Parts::default();
        let (a, b, c) = (p.metal(0.0), p.metal(0.5), p.diffuse(Color::splat(0.9), false));
        let inner = p.blend(0.5, b, c, BlendMode::Mixture);
        cases.push((
            "copper + (rough copper + diffuse)",
            scene(p.blend(0.25, a, inner, BlendMode::Mixture), p),
            dir(20.0),
        ));
        let per_case = 1.0 - 0.99f64.powf(1.0 / cases.len() as f64);
        let mut failures = Vec::new();
        for (i, (name, scene, wo)) in cases.iter().enumerate() {
            let s = surface(scene, *wo, 0);
            let r =
                chi2_of(|ul, u| s.sample(ul, u), |wi| s.eval(wi), |wi| s.pdf(wi), 300_000, 40 + i as u64, Fit::Exact);
            if r.p_value < per_case || r.weight_mismatches > 0 || r.outside_support > 0 {
                failures.push(format!("{name}: {r:?}"));
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// The weights 0 and 1 are the parts themselves: the same values, and
    /// the same samples (their weights to rounding).
    #[test]
    fn end_weights_are_the_parts() {
        for (w, part) in [(0.0, 0), (1.0, 1)] {
            let mut p = Parts::default();
            let (a, b) = (p.diffuse(Color::new(0.7, 0.4, 0.2), false), p.metal(0.3));
            let alone = scene([a.clone(), b.clone()][part].clone(), Parts(p.0.clone()));
            let mixed = scene(p.blend(w, a, b, BlendMode::Mixture), p);
            let wo = dir(35.0);
            let (s, t) = (surface(&mixed, wo, 0), surface(&alone, wo, 0));
            for k in 0..64 {
                let wi = dir(k as f32 * 1.3);
                assert_eq!((s.eval(wi), s.pdf(wi)), (t.eval(wi), t.pdf(wi)));
                let (ul, u) = (k as f32 / 64.0, Vec2::new(0.3, k as f32 / 70.0));
                match (s.sample(ul, u), t.sample(ul, u)) {
                    (Some(x), Some(y)) => {
                        assert_eq!((x.wi, x.pdf, x.delta), (y.wi, y.pdf, y.delta));
                        assert!((x.weight - y.weight).abs().max_element() <= 1e-6 * y.weight.max_element());
                    }
                    (x, y) => assert_eq!((x.is_none(), y.is_none()), (true, true)),
                }
            }
        }
    }

    /// A rough plastic inside a blend, mixed or chosen, is shaded with the
    /// coat tables the scene made for it, as the plastic on its own.
    #[test]
    fn rough_plastics_in_blends_find_their_coats() {
        let mut p = Parts::default();
        let alone = p.rough_plastic();
        let reference = scene(alone.clone(), Parts(p.0.clone()));
        let wo = dir(30.0);
        let r = surface(&reference, wo, 0);
        for mode in [BlendMode::Mixture, BlendMode::Stochastic] {
            let mut p = Parts(p.0.clone());
            let d = p.diffuse(Color::splat(0.5), false);
            let blended = scene(p.blend(1.0, d, alone.clone(), mode), p);
            assert!(blended.nested_coats.len() == 1, "the blend's plastic has its tables");
            let s = surface(&blended, wo, 0);
            for k in 0..40 {
                let wi = dir(k as f32 * 2.2);
                assert_eq!((s.eval(wi), s.pdf(wi)), (r.eval(wi), r.pdf(wi)), "{mode} at {wi}");
            }
        }
    }

    /// pbrt's mix: each hit is one material, the second with probability
    /// `w`, from the sample's own random numbers (the same sample index
    /// gives the same choice); on average the mixture.
    #[test]
    fn stochastic_blend_chooses_by_weight() {
        let (red, blue) = (Color::new(0.8, 0.1, 0.1), Color::new(0.1, 0.1, 0.8));
        let mut p = Parts::default();
        let (a, b) = (p.diffuse(red, false), p.diffuse(blue, false));
        let scene = scene(p.blend(0.3, a, b, BlendMode::Stochastic), p);
        let (wo, wi) = (dir(20.0), dir(45.0));
        let cos = wi.z * std::f32::consts::FRAC_1_PI;
        let n = 100_000;
        let (mut second, mut sum) = (0usize, Color::ZERO);
        for i in 0..n {
            let s = surface(&scene, wo, i);
            let f = s.eval(wi);
            assert!(f == red * cos || f == blue * cos, "one material or the other: {f}");
            assert_eq!(surface(&scene, wo, i).eval(wi), f, "the same sample chooses the same");
            second += usize::from(f == blue * cos);
            sum += f;
        }
        let share = second as f64 / f64::from(n);
        assert!((share - 0.3).abs() < 5.0 * (0.3f64 * 0.7 / f64::from(n)).sqrt(), "{share}");
        let mean = sum / n as f32;
        let mixture = (red * 0.7 + blue * 0.3) * cos;
        assert!((mean - mixture).abs().max_element() < 0.01 * mixture.max_element(), "{mean} vs {mixture}");
    }
}
