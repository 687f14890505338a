//! Debug views of the first hit: normals, depth, object ids, albedo.

use crate::math::{Color, Ray, Vec3};
use crate::sampler::mix64;
use crate::scene::Scene;
use crate::settings::DebugView;

/// The debug colour of a camera ray of an image `height` pixels tall at
/// `spp` samples per pixel (the albedo reads mipmapped textures over the
/// footprint [`super::cone::Cone::camera`] gives).
pub fn radiance(scene: &Scene, ray: &Ray, view: DebugView, height: u32, spp: u32) -> Color {
    let Some(mut hit) = scene.intersect(ray, f32::INFINITY) else {
        return Color::ZERO;
    };
    match view {
        DebugView::Normal => (hit.ns + Vec3::ONE) * 0.5,
        DebugView::Depth => Vec3::splat(hit.t),
        DebugView::ObjectId => {
            let h = mix64(hit.object as u64 + 1);
            let c = |s: u32| 0.2 + 0.8 * ((h >> s) & 0xff) as f32 / 255.0;
            Vec3::new(c(0), c(8), c(16))
        }
        DebugView::Albedo => {
            super::cone::Cone::camera(&scene.camera, height, spp).mark(&mut hit, ray.dir);
            let m = scene.whitted_material(scene.objects[hit.object as usize].material);
            scene.texture_at(m.base, &hit)
        }
    }
}
