//! MTL material libraries (`mtllib`): `newmtl` blocks → [`ImportedMaterial`]
//! (the mapping is in the OBJ module's documentation).
//!
//! Repaired with one warning per kind (`--strict` refuses them): a `map_Kd`
//! texture file that does not exist (the material is used without it) and
//! an `Ni` of 0 or less, which is no index of refraction (1.5 is used).

use super::{for_lines, index, lossy, number, rest_of, tokens};
use crate::import::{ImportError, ImportedMaterial, Location, Tally};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One `newmtl` block as written.
#[derive(Default)]
struct Mtl {
    name: String,
    kd: Option<[f32; 3]>,
    ks: Option<[f32; 3]>,
    ke: Option<[f32; 3]>,
    ns: Option<f32>,
    ni: Option<f32>,
    /// Opacity: `d`, or `1 − Tr`.
    d: Option<f32>,
    illum: Option<i64>,
    map_kd: Option<PathBuf>,
}

impl Mtl {
    fn material(self) -> ImportedMaterial {
        let d = ImportedMaterial::default();
        let ks = self.ks.unwrap_or([0.0; 3]);
        let illum = self.illum.unwrap_or(2);
        let kt = 1.0 - self.d.unwrap_or(1.0);
        ImportedMaterial {
            name: self.name,
            base_color: self.kd.unwrap_or(d.base_color),
            base_texture: self.map_kd,
            kd: d.kd,
            ks: ks.iter().copied().fold(0.0, f32::max),
            exponent: self.ns.unwrap_or(d.exponent),
            kr: if matches!(illum, 3 | 5) { ks } else { [0.0; 3] },
            kt: [kt; 3],
            ior: self.ni.unwrap_or(d.ior),
            fresnel: kt > 0.0 && matches!(illum, 4 | 6 | 7),
            emission: self.ke.unwrap_or([0.0; 3]),
            ..d
        }
    }
}

/// Statements ignored without a warning: ambient (the scene gives ambient
/// light), the transmission filter and reflection sharpness.
const QUIET: &[&str] = &["Ka", "Tf", "sharpness"];

/// `map_Kd` options and how many values each takes (`-o`, `-s`, `-t` take 1 to 3).
const MAP_OPTIONS: &[(&str, usize)] = &[
    ("-blendu", 1),
    ("-blendv", 1),
    ("-bm", 1),
    ("-boost", 1),
    ("-cc", 1),
    ("-clamp", 1),
    ("-imfchan", 1),
    ("-mm", 2),
    ("-texres", 1),
    ("-o", 3),
    ("-s", 3),
    ("-t", 3),
];

/// A material library read.
pub(super) struct Library {
    pub materials: Vec<ImportedMaterial>,
    /// Things skipped, without the file name.
    pub warnings: Vec<String>,
    /// What was repaired ([`crate::import::ImportedScene::repairs`]).
    pub repairs: Vec<ImportError>,
}

/// Parses an MTL library; texture paths are relative to its folder.
pub(super) fn parse_mtl(bytes: &[u8], file: &Path) -> Result<Library, ImportError> {
    let dir = file.parent().unwrap_or(Path::new(""));
    let mut out: Vec<ImportedMaterial> = Vec::new();
    let mut cur: Option<Mtl> = None;
    let mut ignored: BTreeMap<String, usize> = BTreeMap::new();
    let mut missing = Tally::default();
    let mut first_missing = String::new();
    let mut bad_ior = Tally::default();
    for_lines(bytes, |n, line| {
        let fail = |message: String| ImportError { file: file.to_owned(), location: Location::Line(n), message };
        let mut words = tokens(line);
        let Some(key) = words.next() else {
            return Ok(());
        };
        let key = lossy(key);
        if key == "newmtl" {
            // An empty name is a name (Blender writes one for an unnamed material).
            let name = rest_of(line, b"newmtl");
            out.extend(cur.take().map(Mtl::material));
            cur = Some(Mtl { name, ..Default::default() });
            return Ok(());
        }
        if QUIET.contains(&key.as_str()) {
            return Ok(());
        }
        let Some(m) = cur.as_mut() else {
            return Err(fail(format!("`{key}` before any `newmtl`: each material starts with `newmtl NAME`")));
        };
        let args: Vec<&[u8]> = words.collect();
        let num = |tok: &[u8]| -> Result<f32, ImportError> {
            match number(tok) {
                Some(v) if v.is_finite() => Ok(v),
                Some(_) => Err(fail(format!("`{}` in `{key}` is not finite", lossy(tok)))),
                None => Err(fail(format!("`{}` in `{key}` is not a number", lossy(tok)))),
            }
        };
        let one = |lo: f32, hi: f32| -> Result<f32, ImportError> {
            let [tok] = args.as_slice() else {
                return Err(fail(format!("`{key}` takes one number, found {}", args.len())));
            };
            let v = num(tok)?;
            if !(lo..=hi).contains(&v) {
                return Err(fail(format!("`{key}` must be between {lo} and {hi}, found {v}")));
            }
            Ok(v)
        };
        let colour = || -> Result<[f32; 3], ImportError> {
            if let Some(first) = args.first()
                && (*first == b"spectral" || *first == b"xyz")
            {
                return Err(fail(format!("`{key} {}`: only RGB colours are supported", lossy(first))));
            }
            let c = match args.as_slice() {
                [g] => [num(g)?; 3],
                [r, g, b] => [num(r)?, num(g)?, num(b)?],
                _ => return Err(fail(format!("`{key}` takes 1 or 3 numbers (r g b), found {}", args.len()))),
            };
            if c.iter().any(|&v| v < 0.0) {
                return Err(fail(format!("`{key}` must not have a negative channel, found {c:?}")));
            }
            Ok(c)
        };
        match key.as_str() {
            "Kd" => m.kd = Some(colour()?),
            "Ks" => m.ks = Some(colour()?),
            "Ke" => m.ke = Some(colour()?),
            "Ns" => m.ns = Some(one(0.0, f32::MAX)?),
            "Ni" => {
                // Exporters write `Ni 0` for materials that refract nothing.
                match one(f32::MIN, f32::MAX)? {
                    v if v > 0.0 => m.ni = Some(v),
                    _ => bad_ior.add(n, Some(&m.name)),
                }
            }
            "d" => {
                // `d -halo 0.5` is an old variant: the number is what counts.
                let v = match args.as_slice() {
                    [h, tok] if *h == b"-halo" => num(tok)?,
                    _ => one(0.0, 1.0)?,
                };
                if !(0.0..=1.0).contains(&v) {
                    return Err(fail(format!("`d` must be between 0 and 1, found {v}")));
                }
                m.d = Some(v);
            }
            "Tr" => m.d = Some(1.0 - one(0.0, 1.0)?),
            "illum" => {
                let [tok] = args.as_slice() else {
                    return Err(fail("`illum` takes one integer from 0 to 10".into()));
                };
                match index(tok) {
                    Some(v @ 0..=10) => m.illum = Some(v),
                    _ => return Err(fail(format!("`illum` must be an integer from 0 to 10, found `{}`", lossy(tok)))),
                }
            }
            "map_Kd" => {
                let mut i = 0;
                while i < args.len() {
                    let a = lossy(args[i]);
                    let Some(&(_, n)) = MAP_OPTIONS.iter().find(|(o, _)| *o == a) else {
                        break;
                    };
                    i += 1;
                    let mut taken = 0;
                    while taken < n && i < args.len() && (n != 3 || taken == 0 || number(args[i]).is_some()) {
                        i += 1;
                        taken += 1;
                    }
                }
                let name: Vec<String> = args[i..].iter().map(|a| lossy(a)).collect();
                let name = name.join(" ");
                if name.is_empty() {
                    return Err(fail("`map_Kd` needs a texture file name".into()));
                }
                let mut path = dir.join(&name);
                if !path.is_file() && name.contains('\\') {
                    path = dir.join(name.replace('\\', "/"));
                }
                if path.is_file() {
                    m.map_kd = Some(path);
                } else {
                    if missing.count == 0 {
                        first_missing = format!("`{}` of material `{}`", dir.join(&name).display(), m.name);
                    }
                    missing.add(n, Some(&name));
                }
            }
            _ => *ignored.entry(key.clone()).or_insert(0) += 1,
        }
        Ok(())
    })?;
    out.extend(cur.take().map(Mtl::material));
    let warnings = if ignored.is_empty() {
        Vec::new()
    } else {
        let list: Vec<String> = ignored.iter().map(|(k, n)| format!("`{k}` ({n})")).collect();
        vec![format!("ignored MTL statements not used by Prism: {}", list.join(", "))]
    };
    let repairs = [
        missing.repair(file, |t| {
            let at = t.at();
            match t.count {
                1 => format!("texture file {first_missing} not found ({at}); the material is used without it"),
                n => format!(
                    "{n} texture files not found: {} ({at}; the first is {first_missing}); their materials are used \
                     without them",
                    t.listed()
                ),
            }
        }),
        bad_ior.repair(file, |t| {
            let which = match t.names.len() {
                1 => format!("material {} has", t.listed()),
                n => format!("{n} materials ({}) have", t.listed()),
            };
            format!("{which} an `Ni` of 0 or less, which is no index of refraction {}; 1.5 is used", t.first())
        }),
    ];
    Ok(Library { materials: out, warnings, repairs: repairs.into_iter().flatten().collect() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mtl_maps_to_phong_terms() {
        let src = b"newmtl glass\nKd 0.1 0.2 0.3\nKs 0.5 0.9 0.1\nNs 20\nd 0.25\nNi 1.33\nillum 7\n\
                    newmtl mirror\nKs 0.8\nillum 3\n";
        let lib = parse_mtl(src, Path::new("x.mtl")).unwrap();
        let m = lib.materials;
        assert!(lib.warnings.is_empty() && lib.repairs.is_empty());
        assert_eq!(m[0].base_color, [0.1, 0.2, 0.3]);
        assert_eq!((m[0].ks, m[0].exponent, m[0].ior, m[0].fresnel), (0.9, 20.0, 1.33, true));
        assert_eq!(m[0].kt, [0.75; 3]);
        assert_eq!(m[0].kr, [0.0; 3]);
        assert_eq!(m[1].kr, [0.8; 3]);
        assert_eq!(m[1].kt, [0.0; 3]);
    }
}
