//! Command-line overrides of `[render]` settings.

use crate::description::{RenderDesc, Val};
use crate::error::{At, Res};
use crate::toml::reader;

/// Settings that replace the scene file's `[render]` values. Each is checked
/// like the value it replaces; errors name the flag (`--spp`), not a line.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Overrides {
    /// `--width`.
    pub width: Option<u32>,
    /// `--height`.
    pub height: Option<u32>,
    /// `--spp`.
    pub spp: Option<u32>,
    /// `--max-depth`.
    pub max_depth: Option<u32>,
    /// `--integrator`, by name ("whitted", "debug-normal", ...).
    pub integrator: Option<String>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--format`: read the scene as this format whatever its extension.
    pub format: Option<crate::Format>,
    /// `-D name=value`: Mitsuba `<default>` parameters, in the order given.
    pub defines: Vec<(String, String)>,
    /// `--lenient`: substitute the nearest supported thing for an unsupported
    /// feature or an unread parameter of a pbrt-v4 or Mitsuba scene, with one
    /// warning per kind, instead of refusing it.
    pub lenient: bool,
    /// `--strict`: refuse a mesh file that its importer would repair with
    /// a warning (an undefined OBJ material, a missing MTL or texture file,
    /// an unknown PLY header line), at the first such place.
    pub strict: bool,
    /// `--camera`: for a model file rendered alone, the camera of the file
    /// to render through (`file`: the first it places; else a camera's or
    /// its node's name) instead of one fitted to the model.
    pub camera: Option<String>,
}

impl Overrides {
    /// The overrides given, as `(flag name, value)`: `width`, `height`,
    /// `spp`, `max-depth`, `integrator`, `seed`, `format`, `define` (once per
    /// `-D`, as `name=value`), `lenient`, `strict` and `camera`.
    pub fn pairs(&self) -> Vec<(&'static str, String)> {
        let mut v = Vec::new();
        let mut put = |k, x: Option<String>| {
            if let Some(x) = x {
                v.push((k, x));
            }
        };
        put("width", self.width.map(|x| x.to_string()));
        put("height", self.height.map(|x| x.to_string()));
        put("spp", self.spp.map(|x| x.to_string()));
        put("max-depth", self.max_depth.map(|x| x.to_string()));
        put("integrator", self.integrator.clone());
        put("seed", self.seed.map(|x| x.to_string()));
        put("format", self.format.map(|f| f.name().to_string()));
        for (name, value) in &self.defines {
            put("define", Some(format!("{name}={value}")));
        }
        put("lenient", self.lenient.then(|| "true".to_string()));
        put("strict", self.strict.then(|| "true".to_string()));
        put("camera", self.camera.clone());
        v
    }

    /// The overrides that [`Overrides::pairs`] gave.
    pub fn from_pairs(pairs: &[(String, String)]) -> Result<Self, String> {
        let mut o = Overrides::default();
        for (k, v) in pairs {
            let bad = || format!("bad override `{k}` value `{v}`");
            let int = || v.parse::<u32>().map_err(|_| bad());
            match k.as_str() {
                "width" => o.width = Some(int()?),
                "height" => o.height = Some(int()?),
                "spp" => o.spp = Some(int()?),
                "max-depth" => o.max_depth = Some(int()?),
                "integrator" => o.integrator = Some(v.clone()),
                "seed" => o.seed = Some(v.parse().map_err(|_| bad())?),
                "format" => o.format = Some(v.parse().map_err(|_| bad())?),
                "define" => {
                    let (name, value) = v.split_once('=').ok_or_else(bad)?;
                    o.defines.push((name.to_owned(), value.to_owned()));
                }
                "lenient" => o.lenient = v == "true",
                "strict" => o.strict = v == "true",
                "camera" => o.camera = Some(v.clone()),
                _ => return Err(format!("unknown override `{k}`")),
            }
        }
        Ok(o)
    }
}

pub(crate) fn apply(r: &mut RenderDesc, o: &Overrides) -> Res<()> {
    let int = |v: u32, flag| Val::new(i64::from(v), At::Flag(flag));
    if let Some(v) = o.width {
        r.width = int(v, "--width");
    }
    if let Some(v) = o.height {
        r.height = int(v, "--height");
    }
    if let Some(v) = o.spp {
        r.spp = int(v, "--spp");
    }
    if let Some(v) = o.max_depth {
        r.max_depth = int(v, "--max-depth");
    }
    if let Some(v) = o.seed {
        r.seed = Val::new(v, At::Flag("--seed"));
    }
    if let Some(name) = &o.integrator {
        let at = At::Flag("--integrator");
        let k = reader::lookup_named(name).map_err(|p| crate::error::Problem { at: at.clone(), ..p })?;
        r.integrator = Val::new(k, at);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_round_trip() {
        let o = Overrides {
            width: Some(3),
            max_depth: Some(2),
            integrator: Some("path".into()),
            seed: Some(u64::MAX),
            format: Some(crate::Format::Mitsuba),
            defines: vec![("spp".into(), "64".into()), ("integrator".into(), "a=b".into())],
            lenient: true,
            strict: true,
            camera: Some("Camera.001".into()),
            ..Default::default()
        };
        let pairs: Vec<(String, String)> = o.pairs().into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        assert_eq!(pairs[1], ("max-depth".to_string(), "2".to_string()));
        assert_eq!(Overrides::from_pairs(&pairs), Ok(o));
        assert!(Overrides::from_pairs(&[("spp".into(), "-1".into())]).is_err());
        assert!(Overrides::from_pairs(&[("fov".into(), "1".into())]).is_err());
    }
}
