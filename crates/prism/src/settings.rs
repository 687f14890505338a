//! Per-render settings: what may change from one render of a built
//! [`Scene`](crate::Scene) to the next (resolution, samples, seed, integrator,
//! sampling, the part of the image and of its samples), kept apart from the
//! scene so that one scene and its BVHs serve many renders.
//!
//! Every enumerated setting has one spelling, its [`Named::name`], which scene
//! files, the command line and checkpoints all use, and [`std::str::FromStr`]
//! parses it back.

use crate::film::{Crop, MAX_SPLAT};
use crate::sampler::{Filter, Pattern};
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Which image an integrator computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// First hit only: local colour with shadows.
    Raycast,
    /// Recursive: `k1·local + k2·reflect + k3·refract`.
    #[default]
    Whitted,
    /// Physically based unidirectional path tracing with next-event
    /// estimation and multiple importance sampling.
    Path,
    /// A debugging view of the first hit.
    Debug(DebugView),
}

/// What the debug integrator shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DebugView {
    /// World-space shading normal mapped to `(n + 1) / 2`.
    Normal,
    /// Distance along the camera ray, in scene units (0 where nothing is hit).
    Depth,
    /// A distinct colour per object.
    ObjectId,
    /// The material's base colour, unlit.
    Albedo,
}

/// A closed set of values with one written name each.
pub trait Named: Copy + PartialEq + 'static {
    /// What the values are, for messages ("integrator").
    const WHAT: &'static str;
    /// Every value, in the order they are listed to users.
    const ALL: &'static [Self];
    /// The value's name in scene files, flags and checkpoints.
    fn name(self) -> &'static str;
    /// Every name, in [`Named::ALL`]'s order.
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|v| v.name()).collect()
    }
    /// The value named `name`.
    fn from_name(name: &str) -> Result<Self, UnknownName> {
        Self::ALL.iter().copied().find(|v| v.name() == name).ok_or_else(|| UnknownName {
            what: Self::WHAT,
            name: name.to_owned(),
            known: Self::names(),
        })
    }
}

/// A name that is not one of a [`Named`] set's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{name}` (expected one of: {})", known.join(", "))]
pub struct UnknownName {
    /// What the set is ("integrator").
    pub what: &'static str,
    /// The name given.
    pub name: String,
    /// The names it could have been.
    pub known: Vec<&'static str>,
}

/// `Display` and `FromStr` by [`Named::name`].
macro_rules! named_text {
    ($t:ty) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::settings::Named::name(*self))
            }
        }

        impl std::str::FromStr for $t {
            type Err = $crate::settings::UnknownName;
            fn from_str(s: &str) -> Result<Self, $crate::settings::UnknownName> {
                <$t as $crate::settings::Named>::from_name(s)
            }
        }
    };
}
pub(crate) use named_text;

impl Named for IntegratorKind {
    const WHAT: &'static str = "integrator";
    const ALL: &'static [Self] = &[
        IntegratorKind::Raycast,
        IntegratorKind::Whitted,
        IntegratorKind::Path,
        IntegratorKind::Debug(DebugView::Normal),
        IntegratorKind::Debug(DebugView::Depth),
        IntegratorKind::Debug(DebugView::ObjectId),
        IntegratorKind::Debug(DebugView::Albedo),
    ];
    fn name(self) -> &'static str {
        match self {
            IntegratorKind::Raycast => "raycast",
            IntegratorKind::Whitted => "whitted",
            IntegratorKind::Path => "path",
            IntegratorKind::Debug(DebugView::Normal) => "debug-normal",
            IntegratorKind::Debug(DebugView::Depth) => "debug-depth",
            IntegratorKind::Debug(DebugView::ObjectId) => "debug-object",
            IntegratorKind::Debug(DebugView::Albedo) => "debug-albedo",
        }
    }
}
named_text!(IntegratorKind);

impl Named for Pattern {
    const WHAT: &'static str = "sampling pattern";
    const ALL: &'static [Self] = &[Pattern::Grid, Pattern::Stratified, Pattern::Independent, Pattern::Sobol];
    fn name(self) -> &'static str {
        match self {
            Pattern::Grid => "grid",
            Pattern::Stratified => "stratified",
            Pattern::Independent => "independent",
            Pattern::Sobol => "sobol",
        }
    }
}
named_text!(Pattern);

/// A filter's name leaves out its parameters: `gaussian` names every
/// Gaussian, and parses to Mitsuba's default ([`Filter::GAUSSIAN`]).
impl Named for Filter {
    const WHAT: &'static str = "filter";
    const ALL: &'static [Self] = &[Filter::Box, Filter::Tent, Filter::GAUSSIAN];
    fn name(self) -> &'static str {
        match self {
            Filter::Box => "box",
            Filter::Tent => "tent",
            Filter::Gaussian { .. } => "gaussian",
        }
    }
}

impl fmt::Display for Filter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Filter::Gaussian { stddev } => write!(f, "gaussian (stddev {stddev} px)"),
            other => f.write_str(other.name()),
        }
    }
}

impl FromStr for Filter {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, UnknownName> {
        Filter::from_name(s)
    }
}

/// Largest image side Prism accepts.
pub const MAX_IMAGE_SIDE: u32 = 1 << 15;
/// Largest sample count per pixel Prism accepts.
pub const MAX_SPP: u32 = 1 << 20;
/// Largest path depth Prism accepts.
pub const MAX_DEPTH: u32 = 1024;

/// The settings of one render: one plain struct with defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Maximum number of ray segments in a path; the camera ray is segment 1.
    pub max_depth: u32,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Recursive tracer: secondary rays whose accumulated weight (largest
    /// channel) falls below this are not traced.
    pub threshold: f32,
    /// Seed of every random number.
    pub seed: u64,
    /// Sample positions in a pixel.
    pub pattern: Pattern,
    /// Pixel filter.
    pub filter: Filter,
    /// Splat every sample over the pixels its filter reaches, each pixel the
    /// filter-weighted mean of the samples around it (Mitsuba 3's film),
    /// instead of importance sampling the filter (pbrt-v4's way, the
    /// default). Both converge to the same image; splatting is less noisy at
    /// equal samples, its pixels are correlated, a pixel at a crop's edge
    /// misses its neighbours outside, and its film keeps
    /// [`crate::film::channels`] sums a pixel.
    pub splat: bool,
    /// Path tracer: Russian roulette starts at this segment number (Mitsuba's
    /// `rr_depth`, default 5).
    pub rr_depth: u32,
    /// Path tracer: each path's contribution is clamped to this largest
    /// channel value (0 = off, the default; clamping biases the image).
    pub clamp: f32,
    /// Render only these pixels (a part of the image for a farm); `None` is
    /// the whole image.
    pub crop: Option<Crop>,
    /// Render only these sample indices of every pixel, `[a, b)` with
    /// `b ≤ spp` (a part for a farm); `None` is `0..spp`.
    pub samples: Option<Range<u32>>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            spp: 4,
            max_depth: 8,
            integrator: IntegratorKind::Whitted,
            threshold: 0.0,
            seed: 0,
            pattern: Pattern::Stratified,
            filter: Filter::Box,
            splat: false,
            rr_depth: 5,
            clamp: 0.0,
            crop: None,
            samples: None,
        }
    }
}

/// Settings that cannot be rendered.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SettingsError(pub String);

impl Settings {
    /// The pixels rendered: [`Settings::crop`] or the whole image.
    pub fn crop(&self) -> Crop {
        self.crop.unwrap_or(Crop::full(self.width, self.height))
    }

    /// The sample indices rendered: [`Settings::samples`] or `0..spp`.
    pub fn samples(&self) -> Range<u32> {
        self.samples.clone().unwrap_or(0..self.spp)
    }

    /// Whether the render is a part of the image or of its samples.
    pub fn is_part(&self) -> bool {
        self.crop() != Crop::full(self.width, self.height) || self.samples() != (0..self.spp)
    }

    /// How many pixels each way a sample adds to: 0 without splatting.
    pub fn splat_reach(&self) -> u32 {
        if self.splat { self.filter.splat_reach() } else { 0 }
    }

    /// Checks every setting's range.
    pub fn check(&self) -> Result<(), SettingsError> {
        let bad = |m: String| Err(SettingsError(m));
        let (w, h) = (self.width, self.height);
        if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
            return bad(format!("image size {w}x{h} must be between 1 and {MAX_IMAGE_SIDE} on each side"));
        }
        if self.spp == 0 || self.spp > MAX_SPP {
            return bad(format!("samples per pixel {} must be between 1 and {MAX_SPP}", self.spp));
        }
        if self.max_depth == 0 || self.max_depth > MAX_DEPTH {
            return bad(format!("max depth {} must be between 1 and {MAX_DEPTH}", self.max_depth));
        }
        if !(self.threshold >= 0.0 && self.threshold.is_finite()) {
            return bad(format!("threshold {} must be a finite number >= 0", self.threshold));
        }
        if !(self.clamp >= 0.0) {
            return bad(format!("clamp {} must be a number >= 0 (0 turns clamping off)", self.clamp));
        }
        if self.rr_depth == 0 {
            return bad("rr_depth must be at least 1".into());
        }
        if let Filter::Gaussian { stddev } = self.filter
            && !(stddev > 0.0 && stddev <= 16.0)
        {
            return bad(format!("the Gaussian filter's stddev {stddev} must be in (0, 16] pixels"));
        }
        if self.splat_reach() > MAX_SPLAT {
            return bad(format!(
                "the {} filter reaches {} pixels each way; a splatting film reaches at most {MAX_SPLAT}",
                self.filter.name(),
                self.filter.splat_reach()
            ));
        }
        if let Some(c) = self.crop
            && !c.is_valid_in(w, h)
        {
            return bad(format!("the crop {},{},{},{} does not fit the {w}x{h} image", c.x0, c.y0, c.x1, c.y1));
        }
        if let Some(r) = &self.samples {
            if r.start >= r.end {
                return bad(format!("the sample range {}..{} is empty", r.start, r.end));
            }
            if r.end > self.spp {
                return bad(format!(
                    "the sample range {}..{} goes past the {} samples per pixel of the render",
                    r.start, r.end, self.spp
                ));
            }
        }
        Ok(())
    }

    /// Every setting that decides a pixel's value, as `(name, value)` in a
    /// fixed order, in the one spelling of each: what a checkpoint records and
    /// hashes. The crop and sample range are left out (they say which part
    /// of one render a film holds, not how it is rendered).
    pub fn identity(&self) -> Vec<(&'static str, String)> {
        // No `..`: a new setting must be placed here, or said to be left out.
        let Settings {
            width,
            height,
            spp,
            max_depth,
            integrator,
            threshold,
            seed,
            pattern,
            filter,
            splat,
            rr_depth,
            clamp,
            crop: _,
            samples: _,
        } = self;
        let stddev = match filter {
            Filter::Gaussian { stddev } => stddev.to_string(),
            _ => "-".into(),
        };
        vec![
            ("width", width.to_string()),
            ("height", height.to_string()),
            ("spp", spp.to_string()),
            ("max-depth", max_depth.to_string()),
            ("integrator", integrator.name().into()),
            ("threshold", threshold.to_string()),
            ("seed", seed.to_string()),
            ("sampler", pattern.name().into()),
            ("filter", filter.name().into()),
            ("filter-stddev", stddev),
            ("splat", splat.to_string()),
            ("rr-depth", rr_depth.to_string()),
            ("clamp", clamp.to_string()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses_back_and_unknown_names_list_the_known() {
        for k in IntegratorKind::ALL {
            assert_eq!(k.name().parse::<IntegratorKind>(), Ok(*k));
        }
        for p in Pattern::ALL {
            assert_eq!(p.to_string().parse::<Pattern>(), Ok(*p));
        }
        assert_eq!("gaussian".parse::<Filter>(), Ok(Filter::GAUSSIAN));
        let e = "pathh".parse::<IntegratorKind>().unwrap_err();
        assert_eq!(e.known.len(), 7);
        assert!(e.to_string().starts_with("unknown integrator `pathh` (expected one of: raycast, whitted, path"));
    }

    #[test]
    fn identity_sees_every_setting_but_the_part() {
        let a = Settings::default();
        let changed = [
            Settings { seed: 1, ..a.clone() },
            Settings { clamp: 3.0, ..a.clone() },
            Settings { filter: Filter::Gaussian { stddev: 0.25 }, ..a.clone() },
            Settings { filter: Filter::GAUSSIAN, ..a.clone() },
            Settings { splat: true, ..a.clone() },
            Settings { integrator: IntegratorKind::Debug(DebugView::Depth), ..a.clone() },
        ];
        for c in &changed {
            assert_ne!(a.identity(), c.identity(), "{c:?}");
        }
        let part = Settings { crop: Some(Crop { x0: 0, y0: 0, x1: 2, y1: 2 }), samples: Some(1..3), ..a.clone() };
        assert_eq!(a.identity(), part.identity());
        assert!(part.is_part() && !a.is_part());
    }

    #[test]
    fn sample_ranges_past_spp_and_crops_outside_are_refused() {
        let s = Settings { width: 8, height: 4, spp: 4, ..Settings::default() };
        assert!(s.check().is_ok());
        let past = Settings { samples: Some(2..5), ..s.clone() };
        assert!(past.check().unwrap_err().0.contains("2..5 goes past the 4 samples per pixel"));
        let empty = Settings { samples: Some(3..3), ..s.clone() };
        assert!(empty.check().unwrap_err().0.contains("3..3 is empty"));
        let outside = Settings { crop: Some(Crop { x0: 0, y0: 0, x1: 9, y1: 4 }), ..s.clone() };
        assert!(outside.check().unwrap_err().0.contains("does not fit the 8x4 image"));
        assert!(Settings { spp: 0, ..s }.check().is_err());
    }
}
