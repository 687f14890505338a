//! # prism-io: the files Prism writes and reads besides scenes
//!
//! - [`image_file`]: images by extension: PNG and PPM (8-bit sRGB, with an
//!   exposure and tone curve), EXR and PFM (linear 32-bit float), written
//!   atomically ([`atomic`]) and read back as linear RGB;
//! - [`checkpoint`]: a render's [`Film`](prism::Film) in full precision with
//!   what it needs to continue or merge: the scene's identity (every file it
//!   read, by content), the settings and the overrides;
//! - [`compare`]: how far one image is from another (RMSE, relative MSE,
//!   mean absolute difference, LDR- and HDR-FLIP), and [`compare::colour`],
//!   the colour spaces they and the golden tests use;
//! - [`hash`] (FNV-1a) and [`json`] (string literals), small formats the
//!   rest share.
//!
//! It never renders and never prints. Errors are [`Error`]s that name the
//! file and say what is wrong with it.
#![deny(missing_docs)]

pub mod atomic;
pub mod checkpoint;
pub mod compare;
pub mod hash;
pub mod image_file;
pub mod json;

pub use atomic::{remove_stale_temps, write_bytes_atomic};
pub use checkpoint::{Checkpoint, Meta};
pub use image_file::{Format, read_image, write_image, write_image_mapped};

use std::path::{Path, PathBuf};

/// A file that could not be written, read or used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An output could not be written.
    #[error("cannot write '{}': {why}", .path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// An image could not be read or decoded.
    #[error("cannot read image '{}': {why}", .path.display())]
    ReadImage {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A checkpoint could not be read.
    #[error("cannot read checkpoint '{}': {why}", .path.display())]
    ReadCheckpoint {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A checkpoint was read but cannot be used: damaged, of another
    /// version, inconsistent.
    #[error("cannot use checkpoint '{}': {why}", .path.display())]
    Checkpoint {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// Parts that cannot be merged: of other scenes or settings,
    /// overlapping, leaving a gap or unfinished; the message names them.
    #[error("{why}")]
    Merge {
        /// Which parts, and why.
        why: String,
    },
    /// Two images to compare differ in size.
    #[error(
        "cannot compare images of different sizes: '{}' is {}x{} but '{}' is {}x{}",
        .a.display(), .a_size.0, .a_size.1, .b.display(), .b_size.0, .b_size.1
    )]
    Sizes {
        /// The reference.
        a: PathBuf,
        /// Its size.
        a_size: (u32, u32),
        /// The test image.
        b: PathBuf,
        /// Its size.
        b_size: (u32, u32),
    },
}

impl Error {
    pub(crate) fn write(path: &Path, why: impl Into<String>) -> Self {
        Error::Write { path: path.to_owned(), why: why.into() }
    }
}

/// An I/O error's message without Rust's " (os error N)" suffix.
pub fn io_reason(err: &std::io::Error) -> String {
    let s = err.to_string();
    match s.find(" (os error ") {
        Some(i) => s[..i].to_owned(),
        None => s,
    }
}
