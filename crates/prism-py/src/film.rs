//! The `Film` class: the exact sums of a render or a part of one, as
//! checkpoints hold them (prism-io's format), to merge, save and load.

use crate::errors;
use numpy::PyArray3;
use prism::{Crop, Settings, ToneMap};
use prism_io::checkpoint::{self, Checkpoint, Meta};
use prism_scene::{FileDigest, Overrides};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyRange};
use std::ops::Range;
use std::path::PathBuf;

/// The accumulated samples of a render, or of a part of one (a sample range,
/// a crop): each pixel's sums in double precision, as ``prism render``'s
/// checkpoints store them, so parts merge into the image one render gives,
/// bit for bit. ``Film.save`` writes the checkpoint format (``prism merge``
/// and ``prism render --resume`` read it; ``Film.load`` reads theirs).
#[pyclass(module = "prism", frozen)]
pub struct Film {
    film: prism::Film,
    meta: Meta,
    /// The scene file (absolute), or a text scene's name; a checkpoint
    /// records it relative to itself.
    scene: PathBuf,
}

impl Film {
    /// The film of a render of a scene with `settings` (less crop and
    /// samples), loaded with `overrides`.
    pub fn rendered(
        film: prism::Film,
        settings: &Settings,
        files: Vec<FileDigest>,
        overrides: Overrides,
        target: Range<u32>,
        scene: PathBuf,
    ) -> Self {
        let meta = Meta {
            scene: scene.clone(),
            files,
            settings: settings.identity().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            settings_hash: checkpoint::settings_hash(settings),
            overrides,
            target,
            // Timed passes, as `prism render` without `--pass-spp`.
            pass_spp: 0,
            tonemap: ToneMap::Clamp,
            exposure: 0.0,
        };
        Film { film, meta, scene }
    }
}

#[pymethods]
impl Film {
    /// The image: a float32 array (height, width, 3) of linear radiance,
    /// black outside the film's crop; the same bits as the CLI's image of
    /// these samples.
    fn image<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f32>>> {
        crate::images::film_array(py, &self.film)
    }

    /// Writes the film as a checkpoint file (conventionally ``OUT.ckpt``,
    /// the name ``prism render -o OUT`` gives its own), atomically. The
    /// scene is recorded relative to the checkpoint's folder.
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let meta = Meta { scene: checkpoint::relative_scene(&path, &self.scene), ..self.meta.clone() };
        py.detach(|| {
            errors::guard(|| {
                let bytes = checkpoint::encode(&meta, &self.film);
                prism_io::write_bytes_atomic(&path, &bytes).map_err(|e| errors::CheckpointError::new_err(e.to_string()))
            })
        })
    }

    /// Reads a checkpoint file (``Film.save``'s, or ``prism render``'s
    /// ``OUT.ckpt``).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Film> {
        let ck = py.detach(|| errors::guard(|| checkpoint::read(&path).map_err(|e| errors::io(&e))))?;
        let Checkpoint { meta, film } = ck;
        let scene = checkpoint::scene_path(&path, &meta);
        let scene = std::path::absolute(&scene).unwrap_or(scene);
        Ok(Film { film, meta, scene })
    }

    /// The film as bytes: the checkpoint format ``Film.save`` writes (the
    /// scene named as the film names it), to send where a file cannot go
    /// (a farm part's result, ``prism.farm``).
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = py.detach(|| errors::guard(|| Ok(checkpoint::encode(&self.meta, &self.film))))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// A film from ``Film.to_bytes``'s bytes (or a checkpoint file's).
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: Vec<u8>) -> PyResult<Film> {
        let ck = py.detach(|| {
            errors::guard(|| {
                checkpoint::decode(&data).map_err(|e| errors::CheckpointError::new_err(format!("not a film: {e}")))
            })
        })?;
        let Checkpoint { meta, film } = ck;
        let scene = meta.scene.clone();
        Ok(Film { film, meta, scene })
    }

    /// Merges films of one scene and settings, of disjoint sample ranges or
    /// crops, into one, as ``prism merge`` does: the result is bit for bit
    /// the film of one render of all their samples. Films of other scenes
    /// or settings, overlapping films and gaps raise ``MergeError``.
    #[staticmethod]
    fn merge(py: Python<'_>, films: Vec<PyRef<'_, Film>>) -> PyResult<Film> {
        let first = films.first().ok_or_else(|| errors::MergeError::new_err("no films to merge"))?;
        let metas: Vec<&Meta> = films.iter().map(|f| &f.meta).collect();
        checkpoint::same_render(&metas, |i| format!("film {i}")).map_err(errors::MergeError::new_err)?;
        let parts: Vec<&prism::Film> = films.iter().map(|f| &f.film).collect();
        let merged = py
            .detach(|| errors::guard(|| Ok(prism::Film::merge(&parts))))?
            .map_err(|e| errors::MergeError::new_err(format!("cannot merge: {e}")))?;
        let meta = Meta { target: merged.samples.clone(), ..first.meta.clone() };
        Ok(Film { film: merged, meta, scene: first.scene.clone() })
    }

    /// The whole image's width.
    #[getter]
    fn width(&self) -> u32 {
        self.film.width
    }

    /// The whole image's height.
    #[getter]
    fn height(&self) -> u32 {
        self.film.height
    }

    /// The pixels the film holds, (x0, y0, x1, y1), ends exclusive.
    #[getter]
    fn crop(&self) -> (u32, u32, u32, u32) {
        let c = self.film.crop;
        (c.x0, c.y0, c.x1, c.y1)
    }

    /// The sample indices every pixel of the crop holds, as a range.
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyRange>> {
        PyRange::new(py, self.film.samples.start as isize, self.film.samples.end as isize)
    }

    /// The samples per pixel of the whole render the film is of.
    #[getter]
    fn spp(&self) -> u32 {
        self.meta.spp()
    }

    /// Whether the film holds every sample of every pixel: the image is
    /// the finished render's.
    #[getter]
    fn complete(&self) -> bool {
        self.film.samples == (0..self.meta.spp()) && self.film.crop == Crop::full(self.film.width, self.film.height)
    }

    /// Samples left out for being NaN or infinite.
    #[getter]
    fn nonfinite(&self) -> u64 {
        self.film.nonfinite
    }

    fn __repr__(&self) -> String {
        let (c, s) = (self.film.crop, &self.film.samples);
        format!(
            "<prism.Film {}x{}, samples {}..{} of {}, crop ({}, {}, {}, {})>",
            self.film.width,
            self.film.height,
            s.start,
            s.end,
            self.meta.spp(),
            c.x0,
            c.y0,
            c.x1,
            c.y1
        )
    }
}

/// The image of checkpoint files merged as ``prism merge`` merges them
/// (the same checks, the same bits), reading each a band of rows at a time:
/// many parts of a large image take the memory of about two films.
#[pyfunction]
pub fn merge_files<'py>(py: Python<'py>, paths: Vec<PathBuf>) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let merged = py.detach(|| {
        errors::guard(|| {
            checkpoint::merge_files(&paths).map_err(|e| match e {
                prism_io::Error::Merge { why } => errors::MergeError::new_err(why),
                e => errors::io(&e),
            })
        })
    })?;
    crate::images::image_array(py, merged.image)
}
