//! # Prism, the renderer library
//!
//! Prism is a ray tracer. This crate owns everything between a validated
//! scene and an image, and nothing else: it never reads a file, parses a
//! scene format or touches a terminal (that is `prism-scene`, `prism-io` and
//! `prism-cli`).
//!
//! Data flows one way: a caller builds a [`Scene`] with a [`SceneBuilder`]
//! from objects, meshes, materials, textures and lights (referenced by ids,
//! not pointers); the [`Settings`] of a render (resolution, samples, seed,
//! integrator, crop, sample range) live apart, so one built scene and its
//! BVHs render many times. A [`Session`] renders a scene with its settings in
//! passes into a [`Film`] on a long-lived [`Threads`] pool (cancellable,
//! observable, resumable); [`render()`] is a session of one pass, and
//! [`Film::image`] the [`Image`] it gives.
//!
//! - Shapes ([`shape`]) are intersected in object space: the world ray is taken
//!   there by the inverse model matrix, the hit point and normal come back by
//!   the matrix and its inverse transpose, and shading happens in world space.
//! - Spawned rays leave surfaces by an offset proportional to the hit point's
//!   floating-point error bound ([`math::offset_origin`]), so scenes render the
//!   same at any scale.
//! - Closed, hot sets (shapes, materials, lights, textures) are enums.
//! - Every random number derives from (seed, pixel, sample index)
//!   ([`sampler::Rng`]): renders are bit-identical for any thread count.
//! - There is one render loop (the tiles of a pass, in [`render`](mod@render)): films of
//!   any pass split, crop or sample range hold per-pixel `f64` sums along a
//!   fixed tree of sample blocks, so films of disjoint parts
//!   [`Film::merge`] into exactly the film of one render ([`film`] explains
//!   why).
#![deny(missing_docs)]

pub mod accel;
pub mod bsdf;
pub mod camera;
pub mod film;
pub mod image;
pub mod integrator;
pub mod light;
pub mod material;
pub mod math;
pub mod optics;
pub mod render;
pub mod sampler;
pub mod scene;
pub mod session;
pub mod settings;
pub mod shape;
mod simd;
#[cfg(test)]
mod testing;
pub mod texture;

pub use camera::{Camera, CameraError, Projection};
pub use film::{Crop, Film, MergeError};
pub use image::{Image, ToneMap};
pub use light::{Falloff, Light, LightSelection, SpotEdge, SpotPattern};
pub use material::{Material, MaterialId, Phong};
pub use math::{Color, Transform, Vec2, Vec3, Vec4};
pub use render::{RenderError, RenderStats, Sampling, Threads, render, render_pixel};
pub use sampler::{Filter, Pattern};
pub use scene::{EditError, Object, Scene, SceneBuilder, SceneEdit, SceneError};
pub use session::{Finish, Flow, Observer, Outcome, PassReport, Passes, Progress, Session, SessionHandle};
pub use settings::{DebugView, IntegratorKind, Named, Settings, SettingsError, UnknownName};
pub use shape::{AttributeKind, MeshAttribute, MeshId, Shape, TriangleMesh};
pub use texture::{ImageSampler, ImageTexture, TexelFilter, Texture, TextureId, Wrap};
