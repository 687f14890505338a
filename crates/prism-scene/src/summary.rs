//! A short account of a loaded scene, for `prism check` and logs.

use prism::math::Bounds3;
use std::fmt;

/// Counts and settings of a loaded scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Placed objects.
    pub objects: usize,
    /// Triangles in triangle objects and the meshes of mesh and polygon
    /// objects, counted once per placement (instance).
    pub triangles: usize,
    /// Triangles stored: each mesh once however often it is placed.
    pub unique_triangles: usize,
    /// Mesh files the scene reads, in the order first referenced.
    pub mesh_files: Vec<MeshFileSummary>,
    /// Materials.
    pub materials: usize,
    /// Textures in the render scene: the named ones plus one constant per
    /// material that gives a `color`.
    pub textures: usize,
    /// Textures defined by name in the scene.
    pub named_textures: usize,
    /// Lights.
    pub lights: usize,
    /// Objects whose material emits (area lights of the path tracer).
    pub area_lights: usize,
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

/// One mesh file of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshFileSummary {
    /// The path as the scene first writes it.
    pub file: String,
    /// Triangles of the file's meshes (after dropping zero-area ones), once each.
    pub triangles: usize,
    /// Objects placed from the file (one per file mesh per placement).
    pub instances: usize,
    /// World bounds of those objects.
    pub bounds: Bounds3,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "image:    {}x{}, {} spp, max depth {}, integrator {}",
            self.width, self.height, self.spp, self.max_depth, self.integrator
        )?;
        let area = match self.area_lights {
            0 => String::new(),
            1 => ", 1 area light".to_string(),
            n => format!(", {n} area lights"),
        };
        if self.unique_triangles == self.triangles {
            writeln!(f, "objects:  {} ({} triangles), {} lights{area}", self.objects, self.triangles, self.lights)?;
        } else {
            writeln!(
                f,
                "objects:  {} ({} triangles placed, {} unique), {} lights{area}",
                self.objects, self.triangles, self.unique_triangles, self.lights
            )?;
        }
        writeln!(
            f,
            "looks:    {} materials, {} textures ({} named)",
            self.materials, self.textures, self.named_textures
        )?;
        for m in &self.mesh_files {
            let s = |n: usize| if n == 1 { "" } else { "s" };
            write!(
                f,
                "mesh:     {}: {} triangle{}, {} instance{}",
                m.file,
                m.triangles,
                s(m.triangles),
                m.instances,
                s(m.instances)
            )?;
            if m.bounds.is_empty() {
                writeln!(f)?;
            } else {
                writeln!(f, ", bounds {} to {}", m.bounds.min, m.bounds.max)?;
            }
        }
        if self.bounds.is_empty() {
            write!(f, "bounds:   none (no bounded objects)")
        } else {
            write!(f, "bounds:   {} to {}", self.bounds.min, self.bounds.max)
        }
    }
}
