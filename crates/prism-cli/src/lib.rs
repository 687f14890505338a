//! # prism-cli, the `prism` command
//!
//! The binary owns argument parsing, progress display, output files and exit
//! codes; it renders through `prism` and loads scenes through `prism-scene`,
//! and never does either job itself.
//!
//! The library target exists so tests elsewhere can reuse [`output`] (the
//! image writers and [`output::read_image`]) and the commands are testable
//! without a process.
#![deny(missing_docs)]

pub mod args;
pub mod bench;
pub mod checkpoint;
pub mod commands;
pub mod compare;
pub mod explain;
pub mod output;
