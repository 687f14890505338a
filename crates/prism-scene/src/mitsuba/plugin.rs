//! Reading one plugin's properties, as Mitsuba's `Properties` is read: each
//! typed getter marks what it read, and [`Plugin::finish`] refuses whatever
//! the plugin did not read (Mitsuba: "unreferenced property"), or warns in
//! lenient mode.

use super::values::{self, Mat};
use super::xml::{Child, Node, Prop, Tag, Tree, Value};
use crate::description::Val;
use crate::error::{At, ErrorKind, Problem, Res};
use prism::Vec3;
use std::cell::RefCell;

/// What every plugin reader shares.
pub(crate) struct Ctx<'t> {
    pub tree: &'t Tree,
    pub lenient: bool,
    /// Warnings, one per kind (the first sentence of each is its kind).
    pub notes: RefCell<Vec<String>>,
    /// The folder of each source file, by `FileId`.
    pub dirs: Vec<std::path::PathBuf>,
}

impl Ctx<'_> {
    /// A feature Prism does not render: an error naming it, or in lenient
    /// mode one warning per `what` saying what was rendered instead.
    pub fn unsupported(&self, what: &str, at: &At, instead: &str) -> Res<()> {
        if !self.lenient {
            return Err(Problem::new(ErrorKind::Unsupported(what.to_owned()), at.clone())
                .hint(format!("`--lenient` renders {instead} instead")));
        }
        self.note(format!("unsupported: {what}; rendered {instead} instead"));
        Ok(())
    }

    /// A warning, once.
    pub fn note(&self, text: String) {
        let mut notes = self.notes.borrow_mut();
        if !notes.contains(&text) {
            notes.push(text);
        }
    }

    pub fn plugin(&self, node: usize) -> Plugin<'_> {
        Plugin { cx: self, node: &self.tree.nodes[node], index: node }
    }
}

/// One plugin being read.
#[derive(Clone, Copy)]
pub(crate) struct Plugin<'c> {
    pub cx: &'c Ctx<'c>,
    pub node: &'c Node,
    /// Its index in the tree.
    pub index: usize,
}

impl<'c> Plugin<'c> {
    pub fn kind(&self) -> &'c str {
        &self.node.kind
    }

    pub fn at(&self) -> At {
        self.node.at.clone()
    }

    /// "bsdf `roughplastic`" (with its id, if it has one), for messages.
    pub fn ctx(&self) -> String {
        match &self.node.id {
            Some(id) => format!("{} `{}` (id `{id}`)", self.node.tag.name(), self.node.kind),
            None => format!("{} `{}`", self.node.tag.name(), self.node.kind),
        }
    }

    fn get(&self, name: &str) -> Option<&'c Prop> {
        let p = self.node.props.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    pub fn has(&self, name: &str) -> bool {
        self.node.props.iter().any(|p| p.name == name)
            || self.node.children.iter().any(|c| c.name.as_deref() == Some(name))
    }

    fn wrong(&self, p: &Prop, expected: &str) -> Problem {
        Problem::new(
            ErrorKind::WrongType {
                key: p.name.clone(),
                context: self.ctx(),
                expected: expected.to_owned(),
                found: p.value.type_name().to_owned(),
            },
            p.at.clone(),
        )
    }

    /// A float (an integer is accepted, as Mitsuba accepts it).
    pub fn float(&self, name: &str, default: f64) -> Res<Val<f32>> {
        Ok(self.float_opt(name)?.unwrap_or_else(|| Val::new(default as f32, self.at())))
    }

    pub fn float_opt(&self, name: &str) -> Res<Option<Val<f32>>> {
        let Some(p) = self.get(name) else { return Ok(None) };
        match p.value {
            Value::Float(v) => Ok(Some(Val::new(v as f32, p.at.clone()))),
            Value::Integer(v) => Ok(Some(Val::new(v as f32, p.at.clone()))),
            _ => Err(self.wrong(p, "float")),
        }
    }

    pub fn int(&self, name: &str, default: i64) -> Res<Val<i64>> {
        let Some(p) = self.get(name) else { return Ok(Val::new(default, self.at())) };
        match p.value {
            Value::Integer(v) => Ok(Val::new(v, p.at.clone())),
            _ => Err(self.wrong(p, "integer")),
        }
    }

    pub fn boolean(&self, name: &str, default: bool) -> Res<bool> {
        let Some(p) = self.get(name) else { return Ok(default) };
        match p.value {
            Value::Boolean(v) => Ok(v),
            _ => Err(self.wrong(p, "boolean")),
        }
    }

    pub fn string(&self, name: &str) -> Res<Option<Val<String>>> {
        let Some(p) = self.get(name) else { return Ok(None) };
        match &p.value {
            Value::String(v) => Ok(Some(Val::new(v.clone(), p.at.clone()))),
            _ => Err(self.wrong(p, "string")),
        }
    }

    /// A colour: `rgb`, `spectrum` or a float (grey).
    pub fn color_opt(&self, name: &str) -> Res<Option<Val<Vec3>>> {
        let Some(p) = self.get(name) else { return Ok(None) };
        match p.value {
            Value::Color(c) => Ok(Some(Val::new(c, p.at.clone()))),
            Value::Float(v) => Ok(Some(Val::new(Vec3::splat(v as f32), p.at.clone()))),
            Value::Integer(v) => Ok(Some(Val::new(Vec3::splat(v as f32), p.at.clone()))),
            _ => Err(self.wrong(p, "rgb or spectrum")),
        }
    }

    pub fn color(&self, name: &str, default: Vec3) -> Res<Val<Vec3>> {
        Ok(self.color_opt(name)?.unwrap_or_else(|| Val::new(default, self.at())))
    }

    pub fn vector(&self, name: &str) -> Res<Option<Val<Vec3>>> {
        let Some(p) = self.get(name) else { return Ok(None) };
        match p.value {
            Value::Vector(v) => Ok(Some(Val::new(v, p.at.clone()))),
            _ => Err(self.wrong(p, "point or vector")),
        }
    }

    /// A `<transform name=…>`; identity when absent.
    pub fn transform(&self, name: &str) -> Res<(Mat, At)> {
        let Some(p) = self.get(name) else { return Ok((values::IDENTITY, self.at())) };
        match p.value {
            Value::Transform(m) => Ok((m, p.at.clone())),
            _ => Err(self.wrong(p, "transform")),
        }
    }

    /// The nested plugin (or reference) called `name`.
    pub fn named(&self, name: &str) -> Option<(&'c Child, Plugin<'c>)> {
        let c = self.node.children.iter().find(|c| c.name.as_deref() == Some(name))?;
        c.used.set(true);
        Some((c, self.cx.plugin(c.node)))
    }

    /// Every nested plugin (or reference) of kind `tag`, in order, that has
    /// no name or whose name is not one the plugin reads by name.
    pub fn nested(&self, tag: Tag) -> Vec<(&'c Child, Plugin<'c>)> {
        self.node
            .children
            .iter()
            .filter(|c| self.cx.tree.nodes[c.node].tag == tag && !c.used.get())
            .map(|c| {
                c.used.set(true);
                (c, self.cx.plugin(c.node))
            })
            .collect()
    }

    /// Refuses (or, leniently, warns about) every property and nested
    /// plugin this plugin did not read.
    pub fn finish(&self) -> Res<()> {
        for p in self.node.props.iter().filter(|p| !p.used.get()) {
            let what = format!("property `{}` of {}", p.name, self.ctx());
            if !self.cx.lenient {
                return Err(Problem::new(
                    ErrorKind::UnknownKey { key: p.name.clone(), context: self.ctx() },
                    p.at.clone(),
                )
                .hint(
                    "Mitsuba refuses a property its plugin does not read, and so does Prism; `--lenient` ignores it",
                ));
            }
            self.cx.note(format!("ignored {what}"));
        }
        for c in self.node.children.iter().filter(|c| !c.used.get()) {
            let child = self.cx.plugin(c.node);
            let what = match &c.name {
                Some(n) => format!("nested {} `{n}` of {}", child.node.tag.name(), self.ctx()),
                None => format!("nested {} in {}", child.ctx(), self.ctx()),
            };
            if !self.cx.lenient {
                return Err(Problem::new(
                    ErrorKind::Unsupported(format!("{what}: Prism does not read it")),
                    c.at.clone(),
                )
                .hint("`--lenient` ignores it"));
            }
            self.cx.note(format!("ignored {what}"));
        }
        Ok(())
    }
}
