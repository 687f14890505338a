//! Integrators: the per-sample radiance computation.
//!
//! `raycast` and `whitted` share one recursive tracer ([`whitted::trace`]):
//! ray casting is the recursion with its children cut. `path` is the
//! physically based path tracer ([`path::radiance`]). `debug` shows a
//! property of the first hit. The recursive tracer can record the whole ray
//! tree of a sample for `prism explain`.

pub mod debug;
pub mod path;
pub mod surface;
pub mod tree;
pub mod whitted;

use crate::math::{Color, Ray};
use crate::sampler::Sampler;
use crate::scene::{IntegratorKind, Scene};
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

/// Radiance along a camera ray with the scene's integrator; `sampler` gives
/// the sample's random numbers after the pixel (and lens) position.
#[inline]
pub fn radiance(scene: &Scene, ray: &Ray, sampler: &mut Sampler, counts: &mut RayCounts) -> Color {
    counts.primary += 1;
    match scene.settings.integrator {
        IntegratorKind::Path => path::radiance(scene, ray, sampler, counts),
        IntegratorKind::Raycast => whitted::trace(scene, ray, &whitted::Path::primary(1), counts, None),
        IntegratorKind::Whitted => {
            whitted::trace(scene, ray, &whitted::Path::primary(scene.settings.max_depth), counts, None)
        }
        IntegratorKind::Debug(view) => debug::radiance(scene, ray, view),
    }
}

/// The ray tree of one camera ray, with the colour it returns.
pub fn explain(scene: &Scene, ray: &Ray) -> RayNode {
    let mut counts = RayCounts::default();
    let max_depth = match scene.settings.integrator {
        IntegratorKind::Raycast => 1,
        _ => scene.settings.max_depth,
    };
    let mut node = RayNode::new(RayKind::Primary, 1, Color::ONE, *ray);
    node.radiance = whitted::trace(scene, ray, &whitted::Path::primary(max_depth), &mut counts, Some(&mut node));
    node
}
