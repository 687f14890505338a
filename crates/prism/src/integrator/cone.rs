//! Ray cones (Akenine-Möller et al., "Texture Level of Detail Strategies for
//! Real-Time Ray Tracing", Ray Tracing Gems, 2019): each path carries a cone
//! from the camera's pixel whose width at a hit is the footprint a
//! mipmapped texture is filtered over.
//!
//! The width grows linearly with distance by the spread angle. A specular
//! (delta) bounce keeps the spread (surfaces are taken as flat: curvature
//! is not tracked); a rough bounce widens it by the angle of the sampled
//! lobe, the cone whose solid angle is `1/pdf` (full angle `2/√(π·pdf)`),
//! so the textures seen through a diffuse bounce are read coarse, as their
//! indirect light blurs them anyway. A cone depends only on the path, so
//! renders stay bit-identical for any thread count.

use crate::camera::Camera;
use crate::math::Vec3;
use crate::scene::Hit;

/// A ray's cone: its width at the ray's origin and its spread angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cone {
    /// Width at the origin, world units.
    pub width: f32,
    /// Full spread angle, radians.
    pub spread: f32,
}

/// The cosine below which a footprint stops growing: at grazing incidence
/// the projected width would be unbounded.
const MIN_COS: f32 = 1e-3;

/// The widest spread a bounce gives (a hemisphere).
const MAX_SPREAD: f32 = std::f32::consts::PI;

impl Cone {
    /// The cone of a camera ray of an image `height` pixels tall, rendered
    /// with `spp` samples per pixel. The pixel's cone is narrowed by
    /// `max(1/√spp, 1/8)`, as pbrt-v4 scales its camera ray differentials:
    /// the samples of a pixel already average the texture over it, so at
    /// many samples a full pixel-wide filter would blur the image beyond
    /// what the pixel filter alone gives (Cycles, which does not mipmap,
    /// renders such textures sharp); at one sample the filter is the pixel.
    pub fn camera(camera: &Camera, height: u32, spp: u32) -> Self {
        let (width, spread) = camera.pixel_cone(height);
        let k = (1.0 / (spp.max(1) as f32).sqrt()).max(0.125);
        Self { width: width * k, spread: spread * k }
    }

    /// The width at distance `t` along the ray.
    #[inline]
    pub fn width_at(&self, t: f32) -> f32 {
        self.width + self.spread * t
    }

    /// Sets [`Hit::footprint`]: the width at the hit over the cosine
    /// between the ray `dir` (unit) and the surface normal.
    #[inline]
    pub fn mark(&self, hit: &mut Hit, dir: Vec3) {
        hit.footprint = self.width_at(hit.t) / dir.dot(hit.n).abs().max(MIN_COS);
    }

    /// The cone of the ray leaving `hit` after a bounce sampled with
    /// density `pdf` (solid angle), or a delta lobe.
    #[inline]
    pub fn bounce(&self, hit: &Hit, pdf: f32, delta: bool) -> Self {
        let widen = if delta || !(pdf > 0.0) { 0.0 } else { 2.0 / (std::f32::consts::PI * pdf).sqrt() };
        Self { width: self.width_at(hit.t), spread: (self.spread + widen).min(MAX_SPREAD) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Projection;

    /// A pinhole's cone spreads by the angle of one pixel at the centre:
    /// at distance d it is 2·d·tan(fov/2)/height wide there.
    #[test]
    fn camera_cone_is_a_pixel_wide_at_any_distance() {
        let c = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Perspective { vfov: 90.0 }).unwrap();
        let cone = Cone::camera(&c, 100, 1);
        let d = 50.0;
        let pixel = 2.0 * d * 1.0 / 100.0;
        assert!((cone.width_at(d) - pixel).abs() < 1e-6 * pixel, "{} vs {pixel}", cone.width_at(d));
        let o = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Orthographic { height: 4.0 }).unwrap();
        let cone = Cone::camera(&o, 8, 1);
        assert_eq!((cone.width_at(0.0), cone.width_at(100.0)), (0.5, 0.5));
        // 16 samples a pixel: a quarter of it; 1024: an eighth at most.
        assert_eq!(Cone::camera(&o, 8, 16).width_at(0.0), 0.125);
        assert_eq!(Cone::camera(&o, 8, 1024).width_at(0.0), 0.0625);
    }

    /// A delta bounce keeps the spread; a diffuse one (pdf 1/π at normal
    /// incidence) widens it by 2 radians, a glossy one (pdf 100/π) by 0.2;
    /// the width carries on from where the ray hit.
    #[test]
    fn rough_bounces_widen_the_cone() {
        let hit = Hit { t: 4.0, ..test_hit() };
        let c = Cone { width: 0.0, spread: 0.01 };
        assert_eq!(c.bounce(&hit, 1.0, true), Cone { width: 0.04, spread: 0.01 });
        let pi = std::f32::consts::PI;
        assert!((c.bounce(&hit, 1.0 / pi, false).spread - 2.01).abs() < 1e-5);
        assert!((c.bounce(&hit, 100.0 / pi, false).spread - 0.21).abs() < 1e-5);
        assert_eq!(c.bounce(&hit, 1e-9, false).spread, MAX_SPREAD);
        let mut h = hit;
        c.mark(&mut h, Vec3::new(0.0, -0.6, -0.8));
        assert!((h.footprint - 0.04 / 0.8).abs() < 1e-6, "over the cosine: {}", h.footprint);
    }

    fn test_hit() -> Hit {
        Hit {
            t: 1.0,
            p: Vec3::ZERO,
            n: Vec3::Z,
            ns: Vec3::Z,
            uv: crate::math::Vec2::ZERO,
            p_obj: Vec3::ZERO,
            object: 0,
            prim: 0,
            b: crate::math::Vec2::ZERO,
            err: 0.0,
            dp_du: Vec3::ZERO,
            dp_dv: Vec3::ZERO,
            footprint: 0.0,
            uv_density: [0.0; 2],
        }
    }

    /// A hit's uv density is uv per world length: a mesh quad 2 wide with
    /// uvs over [0, 1] scaled 3 times is 1/6 for its first set and, where
    /// its `uv1` attribute spans 4, 4/6 for the second; a texture on set 1
    /// reads the second set's uv there. Objects that mipmap nothing skip it.
    #[test]
    fn hits_carry_the_uv_density_of_the_sets_their_textures_mipmap() {
        use crate::math::{Ray, Transform, Vec2};
        use crate::shape::{AttributeKind, MeshAttribute, Quad, Shape, TriangleMesh};
        use crate::texture::{ImageSampler, ImageTexture, TexelFilter, Texture, UV1};
        use crate::{Material, Object, Phong, Scene};
        let camera = Camera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 40.0 }).unwrap();
        let mut b = Scene::builder(camera);
        let positions = vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let uvs = vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let uv1 = MeshAttribute {
            name: UV1.into(),
            kind: AttributeKind::Vertex,
            channels: 2,
            values: uvs.iter().flat_map(|u| [4.0 * u.x, 4.0 * u.y]).collect(),
        };
        let mesh =
            TriangleMesh::with_attributes(positions, None, Some(uvs), vec![[0, 1, 2], [0, 2, 3]], vec![uv1]).unwrap();
        let mesh = b.add_mesh(mesh);
        let image = ImageTexture::new(4, 1, (0..4).map(|x| Vec3::splat(x as f32)).collect());
        let nearest = ImageSampler {
            mag: TexelFilter::Nearest,
            mip: Some(TexelFilter::Linear),
            uv_set: 1,
            ..ImageSampler::default()
        };
        let tex = b.add_texture(Texture::image(image.clone(), Vec3::ONE, Vec2::ONE, nearest));
        let plain = b.add_texture(Texture::image(image, Vec3::ONE, Vec2::ONE, ImageSampler::default()));
        let m = b.add_material(Material::Phong(Phong { base: tex, ..Phong::default() }));
        let p = b.add_material(Material::Phong(Phong { base: plain, ..Phong::default() }));
        let place =
            |shape, transform, material| Object { name: "o".into(), shape, transform, material, flip_normals: false };
        b.add_object(place(Shape::Mesh(mesh), Transform::scale(Vec3::splat(3.0)).unwrap(), m));
        let quad = Quad { origin: Vec3::new(10.0, 0.0, 0.0), edge_u: Vec3::X, edge_v: Vec3::Y };
        b.add_object(place(Shape::Quad(quad), Transform::IDENTITY, p));
        let scene = b.build().unwrap();
        // At x = 0.3 (object x = 0.1): uv0 u = 0.55, uv1 u = 2.2 (texel 0 of the next tile: 0.2 · 4 = 0.8).
        let hit = scene.intersect(&Ray::new(Vec3::new(0.3, 0.0, 5.0), -Vec3::Z), f32::INFINITY).unwrap();
        assert!((hit.uv_density[1] - 4.0 / 6.0).abs() < 1e-6, "{:?}", hit.uv_density);
        assert_eq!(hit.uv_density[0], 0.0, "no texture mipmaps set 0");
        assert_eq!(scene.texture_at(tex, &hit), Vec3::ZERO);
        assert_eq!(scene.textures()[tex.0 as usize].eval(hit.uv, hit.p_obj), Vec3::splat(2.0), "set 0 reads texel 2");
        let hit = scene.intersect(&Ray::new(Vec3::new(10.5, 0.5, 5.0), -Vec3::Z), f32::INFINITY).unwrap();
        assert_eq!(hit.uv_density, [0.0; 2]);
    }
}
