//! Every emitter of a scene, chosen for next-event estimation in proportion to
//! its power (or uniformly, as Mitsuba 3 chooses), with the densities multiple
//! importance sampling needs.

use super::distribution::Distribution1D;
use super::{AreaLight, AreaShape, Environment, Light};
use crate::math::{Color, Vec2, Vec3};
use crate::settings::{Named, named_text};
use std::f32::consts::PI;

/// One thing that emits light.
#[derive(Clone, Debug, PartialEq)]
pub enum Emitter {
    /// An emissive surface.
    Area(AreaLight),
    /// A point, spot or directional light (a delta distribution).
    Delta(Light),
    /// The environment.
    Environment(Environment),
}

/// How next-event estimation chooses the emitter it samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LightSelection {
    /// In proportion to each emitter's power (pbrt's `power` light sampler;
    /// Prism's default). A constant environment is not chosen: the BSDF's
    /// own samples find it with less noise than uniform directions would
    /// (cosine-weighted ones exactly, for a diffuse surface), so next-event
    /// estimation spends its one shadow ray on the other lights. pbrt-v4
    /// (its uniform `infinite` light gives no light samples) and Cycles (a
    /// constant world is not sampled as a light) do the same.
    #[default]
    Power,
    /// Every emitter that emits equally often (Mitsuba 3's choice): what a
    /// Mitsuba scene's variance is measured with.
    Uniform,
}

impl Named for LightSelection {
    const WHAT: &'static str = "light selection";
    const ALL: &'static [Self] = &[LightSelection::Power, LightSelection::Uniform];
    fn name(self) -> &'static str {
        match self {
            LightSelection::Power => "power",
            LightSelection::Uniform => "uniform",
        }
    }
}
named_text!(LightSelection);

/// Light arriving at a shading point from a sampled emitter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterSample {
    /// Unit direction from the shading point towards the light.
    pub wi: Vec3,
    /// Distance to the light point (infinite for lights at infinity).
    pub dist: f32,
    /// Radiance (area, environment) or intensity at the point (delta lights).
    pub radiance: Color,
    /// Density of the sample: the emitter's selection probability times the
    /// solid-angle density (just the selection probability for delta lights).
    pub pdf: f32,
    /// The light is a delta distribution (no MIS with BSDF sampling).
    pub delta: bool,
    /// A textured area light's texture and the uv of the point: `radiance`
    /// is to be multiplied by the texture there.
    pub texture: Option<(crate::texture::TextureId, Vec2)>,
    /// An area light's alpha coverage and the uv of the point: `radiance`
    /// is to be multiplied by its expected presence there.
    pub coverage: Option<(crate::material::Alpha, Vec2)>,
    /// The sampled point of an area light and its front normal, where a
    /// shadow ray must stop short of the light's own surface; `None` for
    /// other lights.
    pub surface: Option<(Vec3, Vec3)>,
}

/// The scene's emitters with their selection distribution.
#[derive(Clone, Debug, PartialEq)]
pub struct LightSet {
    emitters: Vec<Emitter>,
    select: Distribution1D,
    /// Emitter index of each object, `u32::MAX` where it does not emit.
    of_object: Vec<u32>,
    environment: Option<u32>,
    /// Whether next-event estimation samples the environment
    /// ([`LightSelection::Power`] leaves a constant one to BSDF sampling).
    environment_sampled: bool,
    /// [`LightSet::uses_pick`].
    uses_pick: bool,
}

impl LightSet {
    /// The set of `emitters`, chosen as `selection` says; `objects` is the
    /// scene's object count; `radius` bounds the scene (for the power of
    /// lights at infinity).
    pub fn new(emitters: Vec<Emitter>, objects: usize, radius: f32, selection: LightSelection) -> Self {
        let radius = if radius.is_finite() && radius > 0.0 { radius } else { 1.0 };
        let mut of_object = vec![u32::MAX; objects];
        let mut environment = None;
        let mut environment_sampled = true;
        let power: Vec<f32> = emitters
            .iter()
            .enumerate()
            .map(|(i, e)| match e {
                Emitter::Area(a) => {
                    of_object[a.object as usize] = i as u32;
                    a.power()
                }
                Emitter::Environment(env) => {
                    environment = Some(i as u32);
                    environment_sampled = !(selection == LightSelection::Power && env.is_constant());
                    if environment_sampled { environment_power(env, radius) } else { 0.0 }
                }
                Emitter::Delta(l) => delta_power(l, radius),
            })
            .map(|p| match selection {
                LightSelection::Power => p,
                LightSelection::Uniform if p > 0.0 => 1.0,
                LightSelection::Uniform => 0.0,
            })
            .collect();
        // One emitter is chosen whatever `u_pick` is; of area lights, only
        // triangles read the rest of it (to pick one).
        let uses_pick = emitters.len() > 1
            || emitters.iter().any(|e| matches!(e, Emitter::Area(a) if matches!(a.shape, AreaShape::Triangles { .. })));
        let select = Distribution1D::new(&power);
        Self { select, emitters, of_object, environment, environment_sampled, uses_pick }
    }

    /// Whether [`LightSet::sample`] reads its `u_pick`.
    #[inline]
    pub fn uses_pick(&self) -> bool {
        self.uses_pick
    }

    /// The emitters.
    pub fn emitters(&self) -> &[Emitter] {
        &self.emitters
    }

    /// True when nothing emits.
    pub fn is_empty(&self) -> bool {
        self.emitters.is_empty()
    }

    /// The area light on object `object`, if it emits.
    #[inline]
    pub fn area_of(&self, object: u32) -> Option<(&AreaLight, u32)> {
        let i = *self.of_object.get(object as usize)?;
        match self.emitters.get(i as usize) {
            Some(Emitter::Area(a)) => Some((a, i)),
            _ => None,
        }
    }

    /// The environment, if there is one.
    #[inline]
    pub fn environment(&self) -> Option<&Environment> {
        match self.emitters.get(self.environment? as usize) {
            Some(Emitter::Environment(e)) => Some(e),
            _ => None,
        }
    }

    /// Probability of choosing emitter `i`.
    #[inline]
    pub fn pmf(&self, i: u32) -> f32 {
        // Where nothing has power the distribution is uniform; an environment
        // left to BSDF sampling is still never chosen.
        if !self.environment_sampled && self.environment == Some(i) { 0.0 } else { self.select.pmf(i as usize) }
    }

    /// Density with which [`LightSet::sample`] from `r` reaches point `p`
    /// (normal `n`) of the area light on `object`.
    #[inline]
    pub fn pdf_area(&self, object: u32, r: Vec3, p: Vec3, n: Vec3) -> f32 {
        match self.area_of(object) {
            Some((a, i)) => self.pmf(i) * a.pdf(r, p, n),
            None => 0.0,
        }
    }

    /// Density with which [`LightSet::sample`] picks the environment in direction `dir`.
    #[inline]
    pub fn pdf_environment(&self, dir: Vec3) -> f32 {
        match (self.environment, self.environment()) {
            (Some(i), Some(e)) => self.pmf(i) * e.pdf(dir),
            _ => 0.0,
        }
    }

    /// An emitter chosen by power and a point or direction on it, for shading point `r`.
    pub fn sample(&self, r: Vec3, u_pick: f32, u: Vec2) -> Option<EmitterSample> {
        if self.emitters.is_empty() {
            return None;
        }
        let (i, u_rest) = self.select.sample_discrete(u_pick);
        let pick = self.pmf(i as u32);
        if !(pick > 0.0) {
            return None;
        }
        match &self.emitters[i] {
            Emitter::Area(a) => {
                let s = a.sample(r, u_rest, u)?;
                let radiance = a.radiance_towards(s.n, -s.wi);
                let texture = a.texture.map(|t| (t, s.uv));
                let coverage = a.coverage.map(|c| (c, s.uv));
                let surface = Some((s.p, s.n));
                Some(EmitterSample {
                    wi: s.wi,
                    dist: s.dist,
                    radiance,
                    pdf: pick * s.pdf,
                    delta: false,
                    surface,
                    texture,
                    coverage,
                })
            }
            Emitter::Environment(e) => {
                let (wi, radiance, pdf) = e.sample(u)?;
                let (surface, texture, coverage) = (None, None, None);
                Some(EmitterSample {
                    wi,
                    dist: f32::INFINITY,
                    radiance,
                    pdf: pick * pdf,
                    delta: false,
                    surface,
                    texture,
                    coverage,
                })
            }
            Emitter::Delta(l) => {
                let s = l.sample(r);
                let (delta, surface, texture, coverage) = (true, None, None, None);
                Some(EmitterSample {
                    wi: s.wi,
                    dist: s.dist,
                    radiance: s.intensity,
                    pdf: pick,
                    delta,
                    surface,
                    texture,
                    coverage,
                })
            }
        }
    }
}

/// Power (as a selection weight) of a point, spot or directional light.
fn delta_power(l: &Light, radius: f32) -> f32 {
    match l {
        Light::Point { intensity, .. } => 4.0 * PI * intensity.max_element(),
        Light::Spot { intensity, cos_inner, cos_outer, .. } => {
            2.0 * PI * (1.0 - 0.5 * (cos_inner + cos_outer)) * intensity.max_element()
        }
        Light::Directional { intensity, .. } => PI * radius * radius * intensity.max_element(),
        Light::Environment(e) => environment_power(e, radius),
    }
}

/// Power (as a selection weight) of an environment around a scene of radius
/// `radius`: the flux through the scene's disk, `π·R² · 4π · mean L`.
fn environment_power(e: &Environment, radius: f32) -> f32 {
    PI * radius * radius * 4.0 * PI * e.average().max_element()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::Falloff;
    use crate::math::Transform;
    use crate::shape::{Quad, Shape};

    #[test]
    fn lights_are_chosen_by_power_and_densities_agree() {
        let quad = Shape::Quad(Quad { origin: Vec3::new(-0.5, 1.0, -0.5), edge_u: Vec3::X, edge_v: Vec3::Z });
        let area = AreaLight::new(1, &quad, &Transform::IDENTITY, &[], Color::splat(4.0), false).unwrap();
        let point = Light::Point { position: Vec3::new(0.0, 3.0, 0.0), intensity: Color::ONE, falloff: Falloff::None };
        let set = LightSet::new(vec![Emitter::Delta(point), Emitter::Area(area)], 2, 1.0, LightSelection::Power);
        // Powers: 4π·1 and π·1·4: equal.
        assert!((set.pmf(0) - 0.5).abs() < 1e-6 && (set.pmf(1) - 0.5).abs() < 1e-6);
        assert!(set.area_of(0).is_none() && set.area_of(1).is_some());
        let r = Vec3::ZERO;
        let s = set.sample(r, 0.75, Vec2::new(0.3, 0.6)).unwrap();
        assert!(!s.delta && s.radiance == Color::splat(4.0));
        let p = r + s.wi * s.dist;
        assert!((set.pdf_area(1, r, p, -Vec3::Y) - s.pdf).abs() < 1e-4 * s.pdf);
        let d = set.sample(r, 0.25, Vec2::new(0.3, 0.6)).unwrap();
        assert!(d.delta && d.pdf == 0.5 && d.wi == Vec3::Y);
    }

    #[test]
    fn uniform_selection_chooses_every_emitter_that_emits_equally_often() {
        let at = |y: f32, i: f32| Light::Point {
            position: Vec3::new(0.0, y, 0.0),
            intensity: Color::splat(i),
            falloff: Falloff::None,
        };
        let lights = vec![Emitter::Delta(at(1.0, 9.0)), Emitter::Delta(at(2.0, 0.0)), Emitter::Delta(at(3.0, 1.0))];
        let power = LightSet::new(lights.clone(), 0, 1.0, LightSelection::Power);
        assert!((power.pmf(0) - 0.9).abs() < 1e-6 && power.pmf(1) == 0.0);
        let uniform = LightSet::new(lights, 0, 1.0, LightSelection::Uniform);
        assert_eq!([uniform.pmf(0), uniform.pmf(1), uniform.pmf(2)], [0.5, 0.0, 0.5]);
        assert_eq!("uniform".parse::<LightSelection>().unwrap(), LightSelection::Uniform);
    }

    /// By power, a constant environment is left to BSDF sampling, alone or
    /// beside other lights; uniform selection (Mitsuba's) samples it.
    #[test]
    fn a_constant_environment_is_not_light_sampled_by_power() {
        let sun = Light::Directional { direction: -Vec3::Y, intensity: Color::splat(2.0) };
        let sky = || Emitter::Environment(Environment::constant(Color::splat(0.5)));
        let both = LightSet::new(vec![sky(), Emitter::Delta(sun.clone())], 0, 1.0, LightSelection::Power);
        assert_eq!([both.pmf(0), both.pmf(1)], [0.0, 1.0]);
        assert_eq!(both.pdf_environment(Vec3::Y), 0.0);
        assert!(both.environment().is_some(), "still what escaping rays see");
        for u in [0.0, 0.3, 0.99] {
            assert!(both.sample(Vec3::ZERO, u, Vec2::new(0.5, 0.5)).is_some_and(|s| s.delta));
        }
        let alone = LightSet::new(vec![sky()], 0, 1.0, LightSelection::Power);
        assert_eq!((alone.pmf(0), alone.pdf_environment(Vec3::Y)), (0.0, 0.0));
        assert!(alone.sample(Vec3::ZERO, 0.5, Vec2::new(0.5, 0.5)).is_none());
        let mitsuba = LightSet::new(vec![sky(), Emitter::Delta(sun)], 0, 1.0, LightSelection::Uniform);
        assert_eq!([mitsuba.pmf(0), mitsuba.pmf(1)], [0.5, 0.5]);
        assert!(mitsuba.pdf_environment(Vec3::Y) > 0.0);
    }
}
