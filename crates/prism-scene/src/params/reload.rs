//! Edit and see: a scene file read again after an edit, told apart from the
//! scene its parameters were loaded with. Where only parameter values
//! differ, the new values are set on the old [`Params`] and applied to the
//! built scene (its meshes and BVHs kept); anything else needs a load.
//!
//! The two are compared by their **structure**: the description with every
//! parameter value blanked, written as TOML by the writer `prism convert`
//! uses (it writes every value explicitly, so equal texts are equal
//! descriptions; spans are not written).

use super::fields::{self, Field};
use super::{Param, ParamKind, ParamValue, Params};
use crate::description::SceneDesc;
use crate::source::SourceMap;
use prism::Vec3;
use std::path::Path;

/// The description `d` with its parameter values blanked, as text.
pub(crate) fn structure(d: &SceneDesc, sources: &SourceMap) -> String {
    let mut d = d.clone();
    let blank = |f: Field| {
        let zero = match f.read().0 {
            ParamKind::Float => ParamValue::Float(0.0),
            _ => ParamValue::Vec3(Vec3::ZERO),
        };
        // A field takes a value of the kind it reads.
        let _ = f.write(zero);
    };
    blank(Field::Color(&mut d.render.background));
    blank(Field::Color(&mut d.render.ambient));
    fields::camera(&mut d.camera).into_iter().for_each(|(_, f)| blank(f));
    for m in &mut d.materials {
        fields::material(m).into_iter().for_each(|(_, f)| blank(f));
    }
    for l in &mut d.lights {
        fields::light(l).into_iter().for_each(|(_, f)| blank(f));
    }
    for o in &mut d.objects {
        o.transform.clear();
    }
    crate::toml::write::write(&d, sources, Path::new(""), "")
}

impl Params {
    /// The parameters whose values differ in `d` (the scene file read
    /// again), or `None` where `d` differs from the scene these parameters
    /// describe in more than parameter values.
    pub(crate) fn changes(&self, d: &SceneDesc, sources: &SourceMap) -> Option<Vec<Param>> {
        if structure(d, sources) != self.structure {
            return None;
        }
        let new = Params::new(d, self.made.clone());
        let old = self.list();
        let changed: Vec<Param> = new.list().into_iter().filter(|p| !old.contains(p)).collect();
        // The same structure has the same names, in the same order.
        changed.iter().all(|p| old.iter().any(|o| o.name == p.name)).then_some(changed)
    }
}
