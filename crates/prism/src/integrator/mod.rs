//! Integrators: the per-sample radiance computation.
//!
//! `raycast` and `whitted` share one recursive tracer ([`whitted::trace`]):
//! ray casting is the recursion with its children cut. `path` is the
//! physically based path tracer ([`path::radiance`]). `debug` shows a
//! property of the first hit. The recursive tracer can record the whole ray
//! tree of a sample for `prism explain`.

mod blend;
pub mod cone;
pub mod debug;
pub mod path;
pub mod surface;
pub mod tree;
pub mod whitted;

use crate::math::{Color, Ray};
use crate::sampler::Sampler;
use crate::scene::Scene;
use crate::settings::{IntegratorKind, Settings};
pub use tree::{RayKind, RayNode, ShadowRecord, Stop};

/// Rays traced, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays.
    pub primary: u64,
    /// Reflected and refracted rays.
    pub secondary: u64,
    /// Shadow rays.
    pub shadow: u64,
}

impl RayCounts {
    /// All rays.
    pub fn total(&self) -> u64 {
        self.primary + self.secondary + self.shadow
    }

    /// Adds another count.
    pub fn add(&mut self, o: &RayCounts) {
        self.primary += o.primary;
        self.secondary += o.secondary;
        self.shadow += o.shadow;
    }
}

/// Radiance along a camera ray with the settings' integrator; `sampler`
/// gives the sample's random numbers after the pixel (and lens) position.
#[inline]
pub fn radiance(scene: &Scene, settings: &Settings, ray: &Ray, sampler: &mut Sampler, counts: &mut RayCounts) -> Color {
    counts.primary += 1;
    match settings.integrator {
        IntegratorKind::Path => path::radiance(scene, settings, ray, sampler, counts),
        IntegratorKind::Raycast | IntegratorKind::Whitted => {
            whitted::trace(scene, ray, &whitted_path(scene, settings), counts, None)
        }
        IntegratorKind::Debug(view) => debug::radiance(scene, ray, view, settings.height, settings.spp),
    }
}

/// The recursive tracer's camera ray under `settings`: ray casting is the
/// recursion cut at depth 1.
fn whitted_path(scene: &Scene, settings: &Settings) -> whitted::Path {
    let max_depth = if settings.integrator == IntegratorKind::Raycast { 1 } else { settings.max_depth };
    let cone = cone::Cone::camera(&scene.camera, settings.height, settings.spp);
    whitted::Path { cone, ..whitted::Path::primary(max_depth, settings.threshold) }
}

/// The ray tree of one camera ray under the recursive tracer (whatever the
/// settings' integrator), with the colour it returns.
pub fn explain(scene: &Scene, settings: &Settings, ray: &Ray) -> RayNode {
    let mut counts = RayCounts::default();
    let mut node = RayNode::new(RayKind::Primary, 1, Color::ONE, *ray);
    node.radiance = whitted::trace(scene, ray, &whitted_path(scene, settings), &mut counts, Some(&mut node));
    node
}
