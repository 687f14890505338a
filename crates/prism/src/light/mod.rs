//! Light sources: the point, spot and directional lights of the recursive ray
//! tracer, the environment, and (for the path tracer) area lights on
//! emissive surfaces with the [`LightSet`] that samples them all.

pub mod area;
pub mod distribution;
pub mod environment;
pub mod equal_area;
mod set;

pub use area::{AreaLight, AreaLightError, AreaShape};
pub use environment::{Environment, Mapping};
pub use set::{Emitter, EmitterSample, LightSelection, LightSet};

use crate::math::{Color, Vec2, Vec3};
use crate::texture::Texture;

/// How a point or spot light's intensity falls off with distance `d`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Falloff {
    /// Constant (the Whitted / POV-Ray convention).
    #[default]
    None,
    /// `1 / d²`.
    InverseSquare,
}

/// A light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// A point light.
    Point {
        /// Position.
        position: Vec3,
        /// Coloured intensity.
        intensity: Color,
        /// Distance fall-off.
        falloff: Falloff,
    },
    /// Light from a direction at infinity.
    Directional {
        /// Unit direction the light travels in.
        direction: Vec3,
        /// Coloured irradiance scale.
        intensity: Color,
    },
    /// A point light limited to a cone, with a soft edge.
    Spot {
        /// Position.
        position: Vec3,
        /// Unit axis the spot points along.
        direction: Vec3,
        /// Coloured intensity on the axis.
        intensity: Color,
        /// Cosine of the half-angle of full intensity.
        cos_inner: f32,
        /// Cosine of the half-angle beyond which there is no light.
        cos_outer: f32,
        /// How the light fades between the two angles.
        edge: SpotEdge,
        /// Distance fall-off.
        falloff: Falloff,
        /// An image the spot projects, as a slide projector does (Mitsuba's
        /// textured `spot`); `None` for a plain cone of light.
        pattern: Option<Box<SpotPattern>>,
    },
    /// Light from every direction at infinity (the path tracer's sky; the
    /// recursive tracer shows it where rays leave the scene).
    Environment(Box<Environment>),
}

/// The image a spot light projects: a texture over the square that holds the
/// cone's outer circle, seen from the light looking along its axis, with the
/// image's top towards `up` and its right towards `right`. A direction `d` of
/// the light's frame lands at `u = ½ + ½·(d·right)/((d·axis)·tan θ_outer)`
/// and `v = ½ + ½·(d·up)/((d·axis)·tan θ_outer)` (`v = 1` the image's top),
/// and the spot's intensity there is multiplied by the texture's colour.
#[derive(Clone, Debug, PartialEq)]
pub struct SpotPattern {
    /// The colour projected.
    pub texture: Texture,
    /// Unit direction, perpendicular to the axis, of the image's right.
    pub right: Vec3,
    /// Unit direction, perpendicular to the axis and `right`, of its top.
    pub up: Vec3,
    /// `tan` of the outer half-angle: the image's half-width at distance 1.
    pub tan_outer: f32,
}

impl SpotPattern {
    /// The pattern of a spot with unit `axis` and outer half-angle
    /// `outer` (radians): `up` is made perpendicular to the axis; `None`
    /// when it lies along it.
    pub fn new(texture: Texture, axis: Vec3, up: Vec3, outer: f32) -> Option<Self> {
        let up = (up - axis * up.dot(axis)).try_normalize()?;
        Some(Self { texture, right: axis.cross(up), up, tan_outer: outer.tan() })
    }

    /// The colour projected along unit direction `d` from the light (`axis`
    /// its axis); black behind the light.
    pub fn eval(&self, axis: Vec3, d: Vec3) -> Color {
        let z = d.dot(axis) * self.tan_outer;
        if !(z > 0.0) {
            return Color::ZERO;
        }
        let uv = Vec2::new(0.5 + 0.5 * d.dot(self.right) / z, 0.5 + 0.5 * d.dot(self.up) / z);
        self.texture.eval(uv, Vec3::ZERO)
    }
}

/// How a spot light fades from its inner to its outer angle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpotEdge {
    /// `smoothstep` of the cosine (pbrt-v4's spot; Prism's default).
    #[default]
    Smoothstep,
    /// Linear in the angle (Mitsuba 3's spot: `(cutoff − θ)/(cutoff − beam)`).
    LinearAngle,
    /// The square of the fade linear in the cosine, `x²` with
    /// `x = (cos θ − cos outer)/(cos inner − cos outer)`: glTF's
    /// `KHR_lights_punctual` spot.
    SquaredCosine,
}

/// What a light delivers at a point: unit direction towards the light,
/// distance (infinite for directional lights) and the incident intensity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit vector from the point towards the light.
    pub wi: Vec3,
    /// Distance to the light.
    pub dist: f32,
    /// Intensity arriving at the point (before shadowing).
    pub intensity: Color,
}

impl Light {
    /// Its type as scene files write it: `point`, `directional`, `spot` or
    /// `environment`.
    pub fn kind(&self) -> &'static str {
        match self {
            Light::Point { .. } => "point",
            Light::Directional { .. } => "directional",
            Light::Spot { .. } => "spot",
            Light::Environment(_) => "environment",
        }
    }

    /// Illumination of point `p`.
    pub fn sample(&self, p: Vec3) -> LightSample {
        match self {
            &Light::Point { position, intensity, falloff } => {
                let (wi, dist) = towards(p, position);
                LightSample { wi, dist, intensity: intensity * attenuation(falloff, dist) }
            }
            &Light::Directional { direction, intensity } => {
                LightSample { wi: -direction, dist: f32::INFINITY, intensity }
            }
            Light::Spot { position, direction, intensity, cos_inner, cos_outer, edge, falloff, pattern } => {
                let (position, direction, intensity) = (*position, *direction, *intensity);
                let (cos_inner, cos_outer, falloff) = (*cos_inner, *cos_outer, *falloff);
                let (wi, dist) = towards(p, position);
                let cos = (-wi).dot(direction);
                let cone = if cos >= cos_inner {
                    1.0
                } else if cos <= cos_outer {
                    0.0
                } else {
                    match edge {
                        SpotEdge::Smoothstep => {
                            let x = (cos - cos_outer) / (cos_inner - cos_outer);
                            x * x * (3.0 - 2.0 * x)
                        }
                        SpotEdge::LinearAngle => {
                            let (outer, inner) = (cos_outer.acos(), cos_inner.acos());
                            (outer - cos.clamp(-1.0, 1.0).acos()) / (outer - inner)
                        }
                        SpotEdge::SquaredCosine => {
                            let x = (cos - cos_outer) / (cos_inner - cos_outer);
                            x * x
                        }
                    }
                };
                let mut intensity = intensity * (cone * attenuation(falloff, dist));
                if let Some(pattern) = pattern
                    && cone > 0.0
                {
                    intensity *= pattern.eval(direction, -wi);
                }
                LightSample { wi, dist, intensity }
            }
            Light::Environment(_) => LightSample { wi: Vec3::Y, dist: f32::INFINITY, intensity: Color::ZERO },
        }
    }
}

fn towards(p: Vec3, light: Vec3) -> (Vec3, f32) {
    let d = light - p;
    let dist = d.length();
    (if dist > 0.0 { d / dist } else { Vec3::Y }, dist)
}

fn attenuation(f: Falloff, dist: f32) -> f32 {
    match f {
        Falloff::None => 1.0,
        Falloff::InverseSquare => 1.0 / (dist * dist).max(f32::MIN_POSITIVE),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_light_falloff() {
        let l =
            Light::Point { position: Vec3::new(0.0, 2.0, 0.0), intensity: Vec3::ONE, falloff: Falloff::InverseSquare };
        let s = l.sample(Vec3::ZERO);
        assert_eq!((s.wi, s.dist, s.intensity), (Vec3::Y, 2.0, Vec3::splat(0.25)));
    }

    #[test]
    fn mitsubas_spot_edge_is_linear_in_the_angle() {
        let l = Light::Spot {
            edge: SpotEdge::LinearAngle,
            position: Vec3::Y,
            direction: -Vec3::Y,
            intensity: Vec3::ONE,
            cos_inner: 15f32.to_radians().cos(),
            cos_outer: 20f32.to_radians().cos(),
            falloff: Falloff::None,
            pattern: None,
        };
        for (deg, want) in [(10.0f32, 1.0), (16.0, 0.8), (17.5, 0.5), (19.0, 0.2), (21.0, 0.0)] {
            let got = l.sample(Vec3::new(deg.to_radians().tan(), 0.0, 0.0)).intensity.x;
            assert!((got - want).abs() < 1e-3, "{deg}°: {got} vs {want}");
        }
    }

    #[test]
    fn gltfs_spot_edge_is_the_square_of_the_cosine_fade() {
        // KHR_lights_punctual: saturate((cos θ − cos outer)/(cos inner − cos outer))².
        let (inner, outer) = (0.2f32, 0.6f32);
        let l = Light::Spot {
            edge: SpotEdge::SquaredCosine,
            position: Vec3::Y,
            direction: -Vec3::Y,
            intensity: Vec3::ONE,
            cos_inner: inner.cos(),
            cos_outer: outer.cos(),
            falloff: Falloff::None,
            pattern: None,
        };
        for theta in [0.1f32, 0.25, 0.4, 0.55, 0.7] {
            let x = ((theta.cos() - outer.cos()) / (inner.cos() - outer.cos())).clamp(0.0, 1.0);
            let got = l.sample(Vec3::new(theta.tan(), 0.0, 0.0)).intensity.x;
            assert!((got - x * x).abs() < 1e-4, "θ {theta}: {got} vs {}", x * x);
        }
    }

    #[test]
    fn spot_cone_edges() {
        let l = Light::Spot {
            edge: SpotEdge::Smoothstep,
            position: Vec3::Y,
            direction: -Vec3::Y,
            intensity: Vec3::ONE,
            cos_inner: 20f32.to_radians().cos(),
            cos_outer: 30f32.to_radians().cos(),
            falloff: Falloff::None,
            pattern: None,
        };
        assert_eq!(l.sample(Vec3::ZERO).intensity, Vec3::ONE);
        assert_eq!(l.sample(Vec3::new(1.0, 0.0, 0.0)).intensity, Vec3::ZERO);
        let mid = l.sample(Vec3::new(25f32.to_radians().tan(), 0.0, 0.0)).intensity.x;
        assert!(mid > 0.0 && mid < 1.0);
    }

    #[test]
    fn a_spot_projects_its_pattern_as_a_slide_projector() {
        // A 2×2 image: top row red, green; bottom row blue, white.
        let image = crate::texture::ImageTexture::new(2, 2, vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE]);
        let texture = Texture::image(image, Color::ONE, Vec2::ONE, crate::ImageSampler::default());
        // Looking down -y from y = 1 with the image's top towards -z: its
        // right is axis × up = (-y) × (-z) = +x.
        let pattern = SpotPattern::new(texture, -Vec3::Y, -Vec3::Z, 45f32.to_radians());
        let l = Light::Spot {
            edge: SpotEdge::LinearAngle,
            position: Vec3::Y,
            direction: -Vec3::Y,
            intensity: Vec3::ONE,
            cos_inner: 45f32.to_radians().cos(),
            cos_outer: 45f32.to_radians().cos(),
            falloff: Falloff::None,
            pattern: pattern.map(Box::new),
        };
        // The floor at y = 0 within the cone: |x|, |z| < 1/√2. Texel centres
        // sit at u, v = ¼, ¾: x = ±½ tan 45° = ±0.5, and likewise z.
        let at = |x: f32, z: f32| l.sample(Vec3::new(x, 0.0, z)).intensity;
        let close = |a: Color, b: Color| (a - b).abs().max_element() < 1e-5;
        assert!(close(at(-0.5, -0.5), Vec3::X), "top left is red: {:?}", at(-0.5, -0.5));
        assert!(close(at(0.5, -0.5), Vec3::Y), "top right is green");
        assert!(close(at(-0.5, 0.5), Vec3::Z), "bottom left is blue");
        assert!(close(at(0.5, 0.5), Vec3::ONE), "bottom right is white");
        assert_eq!(at(1.1, 0.0), Color::ZERO, "outside the cone");
    }
}
