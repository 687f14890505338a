//! A short account of a loaded scene, for `prism info` and logs.

use prism::math::Bounds3;
use std::fmt;

/// Counts and settings of a loaded scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Placed objects.
    pub objects: usize,
    /// Triangles in triangle objects and the meshes of mesh and polygon objects.
    pub triangles: usize,
    /// Materials.
    pub materials: usize,
    /// Textures in the render scene: the named ones plus one constant per
    /// material that gives a `color`.
    pub textures: usize,
    /// Textures defined by name in the scene.
    pub named_textures: usize,
    /// Lights.
    pub lights: usize,
    /// World bounds of everything with finite extent (planes are left out).
    pub bounds: Bounds3,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Maximum path depth.
    pub max_depth: u32,
    /// The integrator's name as written in scene files.
    pub integrator: &'static str,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "image:    {}x{}, {} spp, max depth {}, integrator {}",
            self.width, self.height, self.spp, self.max_depth, self.integrator
        )?;
        writeln!(f, "objects:  {} ({} triangles), {} lights", self.objects, self.triangles, self.lights)?;
        writeln!(
            f,
            "looks:    {} materials, {} textures ({} named)",
            self.materials, self.textures, self.named_textures
        )?;
        if self.bounds.is_empty() {
            write!(f, "bounds:   none (no bounded objects)")
        } else {
            write!(f, "bounds:   {} to {}", self.bounds.min, self.bounds.max)
        }
    }
}
