//! The recorded ray tree of one sample, for `prism explain`.

use crate::math::{Color, Ray, Vec3};

/// Why a ray is in the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RayKind {
    /// From the camera.
    Primary,
    /// Mirror reflection.
    Reflected,
    /// Refraction through a transparent surface.
    Refracted,
}

/// Why a branch of the tree ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The ray left the scene: it returns the background.
    LeftScene,
    /// It hit a diffuse surface (no reflection or refraction weight): no secondary ray.
    Diffuse,
    /// Its accumulated weight fell below the contribution threshold: not traced.
    Threshold,
    /// It would exceed the maximum depth: not traced, black.
    MaxDepth,
    /// Hit a surface with secondary rays, which are its children.
    Recursed,
}

impl Stop {
    /// A sentence for people learning the algorithm.
    pub fn describe(&self) -> &'static str {
        match self {
            Stop::LeftScene => "left the scene: background colour",
            Stop::Diffuse => "diffuse surface (k2 = k3 = 0): no secondary rays",
            Stop::Threshold => "weight below the contribution threshold: not traced",
            Stop::MaxDepth => "maximum depth reached: not traced, contributes black",
            Stop::Recursed => "secondary rays traced",
        }
    }
}

/// One shadow ray.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowRecord {
    /// Index of the light.
    pub light: usize,
    /// The shadow ray.
    pub ray: Ray,
    /// Distance to the light.
    pub dist: f32,
    /// `n·l` at the shading point.
    pub cos: f32,
    /// Whether it reached the light.
    pub visible: bool,
    /// What it added to the local colour.
    pub contribution: Color,
}

/// What a ray hit.
#[derive(Clone, Debug, PartialEq)]
pub struct HitRecord {
    /// Object index.
    pub object: u32,
    /// Object name.
    pub name: String,
    /// Material index.
    pub material: u32,
    /// Ray parameter.
    pub t: f32,
    /// World-space point.
    pub point: Vec3,
    /// Shading normal, turned to face the ray.
    pub normal: Vec3,
    /// Whether the ray arrived from the back (inside) of the surface.
    pub inside: bool,
}

/// One ray of the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct RayNode {
    /// Why it was spawned.
    pub kind: RayKind,
    /// Segment number: the camera ray is 1.
    pub depth: u32,
    /// Product of the weights from the camera to this ray.
    pub weight: Color,
    /// The ray.
    pub ray: Ray,
    /// What it hit.
    pub hit: Option<HitRecord>,
    /// Local (Phong) colour at the hit.
    pub local: Color,
    /// Shadow rays from the hit.
    pub shadows: Vec<ShadowRecord>,
    /// Reflected and refracted children.
    pub children: Vec<RayNode>,
    /// The colour this ray returns.
    pub radiance: Color,
    /// How this branch ended.
    pub stop: Stop,
}

impl RayNode {
    /// An empty node for a ray about to be traced.
    pub fn new(kind: RayKind, depth: u32, weight: Color, ray: Ray) -> Self {
        Self {
            kind,
            depth,
            weight,
            ray,
            hit: None,
            local: Color::ZERO,
            shadows: Vec::new(),
            children: Vec::new(),
            radiance: Color::ZERO,
            stop: Stop::LeftScene,
        }
    }

    /// Number of rays in the tree that were traced (not counting shadow rays).
    pub fn traced(&self) -> usize {
        let me = usize::from(!matches!(self.stop, Stop::Threshold | Stop::MaxDepth));
        me + self.children.iter().map(RayNode::traced).sum::<usize>()
    }
}
