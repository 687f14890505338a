//! `mtllib` and `usemtl`: the material libraries an OBJ file reads, and the
//! material each `usemtl` name resolves to, with the repairs of libraries
//! that cannot be read and names that no library defines.

use super::mtl::parse_mtl;
use super::{Parser, rest_of};
use crate::FileDigest;
use crate::import::{ImportError, Tally, counted};
use std::path::Path;

impl Parser<'_> {
    pub(super) fn mtllib(&mut self, line: &[u8]) -> Result<(), ImportError> {
        let dir = self.file.parent().unwrap_or(Path::new(""));
        let whole = rest_of(line, b"mtllib");
        if whole.is_empty() {
            return Err(self.fail("`mtllib` needs a file name"));
        }
        // A name with spaces is one file when it exists as a whole; otherwise
        // the names are separated by spaces.
        let names: Vec<String> = if dir.join(&whole).is_file() {
            vec![whole]
        } else {
            whole.split_ascii_whitespace().map(str::to_owned).collect()
        };
        for name in names {
            let path = dir.join(&name);
            self.libraries += 1;
            let bytes = match std::fs::read(&path) {
                Ok(b) => b,
                Err(e) => {
                    if self.unread_libraries.count == 0 {
                        self.unread_reason = format!("`{}`: {}", path.display(), crate::error::io_reason(&e));
                    }
                    self.unread_libraries.add(self.line, Some(&name));
                    continue;
                }
            };
            let mtl = parse_mtl(&bytes, &path)?;
            self.files.push(FileDigest::of(&path, &bytes));
            for m in mtl.materials {
                if self.materials.iter().any(|o| o.name == m.name) {
                    self.redefined.add(self.line, Some(&m.name));
                } else {
                    self.materials.push(m);
                }
            }
            self.warnings.extend(mtl.warnings.into_iter().map(|w| format!("{}: {w}", path.display())));
            self.repairs.extend(mtl.repairs);
        }
        Ok(())
    }

    /// The index in `materials` of each `usemtl` name, `None` for one no
    /// library defines (a repair: those faces get the default material).
    pub(super) fn resolve_materials(&mut self) -> Vec<Option<usize>> {
        let mut undefined = Tally::default();
        let material_of = self
            .slots
            .iter()
            .map(|(name, line, faces)| {
                let found = self.materials.iter().position(|m| &m.name == name);
                if found.is_none() && *faces > 0 {
                    undefined.add(*line, Some(name));
                    undefined.count += faces - 1;
                }
                found
            })
            .collect();
        let why = if self.libraries == 0 {
            "the file reads no material library (`mtllib`)".to_owned()
        } else if self.materials.is_empty() && self.unread_libraries.count == self.libraries {
            "no material library could be read".to_owned()
        } else if self.materials.is_empty() {
            "its material libraries define no materials".to_owned()
        } else {
            let names: Vec<String> = self.materials.iter().take(8).map(|m| format!("`{}`", m.name)).collect();
            let more = if self.materials.len() > 8 { ", …" } else { "" };
            format!("its material libraries define {}{more}", names.join(", "))
        };
        let repairs = [
            self.unread_libraries.repair(self.file, |t| {
                let (what, them) = match t.names.len() {
                    1 => (format!("material library {}", t.listed()), "its materials"),
                    n => (format!("{n} material libraries, {}", t.listed()), "their materials"),
                };
                format!("cannot read {what} ({}; {}); {them} are undefined", t.at(), self.unread_reason)
            }),
            undefined.repair(self.file, |t| {
                let which = match t.names.len() {
                    1 => format!("undefined material {}", t.listed()),
                    n => format!("{n} undefined materials, {}", t.listed()),
                };
                format!(
                    "{} use {which} {}: {why}; the default material is used",
                    counted(t.count, "face", "faces"),
                    t.first()
                )
            }),
        ];
        self.repairs.extend(repairs.into_iter().flatten());
        material_of
    }
}
