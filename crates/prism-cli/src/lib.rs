//! # prism-cli, the `prism` command
//!
//! The binary owns argument parsing, progress display, output files and exit
//! codes; it renders through `prism` and loads scenes through `prism-scene`,
//! and never does either job itself.
//!
//! Everything else lives in libraries that other front ends share: scenes
//! in `prism-scene`, rendering in `prism` (its `Session` runs every render),
//! images, checkpoints and comparisons in `prism-io`, benchmarks in
//! `prism-bench`. The library target exists so the commands are testable
//! without a process.
#![deny(missing_docs)]

pub mod args;
pub mod commands;
pub mod progress;
pub mod serve;
pub mod signals;
