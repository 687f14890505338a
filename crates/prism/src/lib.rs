//! # Prism, the renderer library
//!
//! Prism is a ray tracer. This crate owns everything between a validated
//! scene and an image, and nothing else: it never reads a file, parses a
//! scene format or touches a terminal (that is `prism-scene` and `prism-cli`).
//!
//! Data flows one way: a caller builds a [`Scene`] from plain vectors of
//! [`Object`]s, [`Material`]s, [`Texture`]s and [`Light`]s (referenced by ids,
//! not pointers), then [`render`] turns it into an [`Image`].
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
//! - [`render_film`] renders progressively into a [`Film`] of per-pixel `f64`
//!   sums for a sample range and a crop, in cancellable passes; films of
//!   disjoint parts [`Film::merge`] into exactly the film of one render
//!   ([`progressive`] explains why).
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
pub mod shape;
mod simd;
#[cfg(test)]
mod testing;
pub mod texture;

pub use camera::{Camera, CameraError, Projection};
pub use film::{Crop, Film, Finish, MergeError, Passes, render_film};
pub use image::{Image, ToneMap};
pub use light::{Falloff, Light};
pub use material::{Material, MaterialId, Phong};
pub use math::{Color, Transform, Vec2, Vec3};
pub use render::{RenderOptions, RenderStats, render};
pub use sampler::{Filter, Pattern};
pub use scene::{DebugView, IntegratorKind, Object, Scene, SceneError, Settings};
pub use shape::{MeshId, Shape, TriangleMesh};
pub use texture::{ImageTexture, Texture, TextureId};
