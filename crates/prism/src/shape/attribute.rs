//! Values a mesh carries per vertex or per triangle (Mitsuba's mesh
//! attributes: a PLY file's vertex and face colours, or any other
//! per-vertex or per-face property), read at a hit by
//! [`Texture::Attribute`](crate::Texture::Attribute).

use crate::math::{Color, Vec2};

/// What an attribute's values belong to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AttributeKind {
    /// One value per vertex, interpolated barycentrically over each triangle.
    Vertex,
    /// One value per triangle, constant over it.
    Face,
}

/// One named attribute of a mesh: `channels` numbers per vertex or per
/// triangle (in the order of the triangles the mesh was built from).
#[derive(Clone, Debug, PartialEq)]
pub struct MeshAttribute {
    /// Its name, Mitsuba's: `vertex_color`, `face_color`, `vertex_<prefix>`…
    pub name: String,
    /// Per vertex or per face.
    pub kind: AttributeKind,
    /// Numbers per entry: 1 (a grey value), 3 (a colour), 4 (an RGBA colour,
    /// read as its RGB: [`MeshAttribute::readable`]).
    pub channels: usize,
    /// `channels` numbers per entry, entry after entry.
    pub values: Vec<f32>,
}

/// Why an attribute was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AttributeError {
    /// The values are not one entry per vertex or per triangle.
    #[error("attribute `{name}` has {got} numbers, expected {channels} per {per} ({expected})")]
    Count {
        /// The attribute.
        name: String,
        /// Numbers given.
        got: usize,
        /// Numbers per entry.
        channels: usize,
        /// "vertex" or "triangle".
        per: &'static str,
        /// Numbers expected.
        expected: usize,
    },
    /// No channels at all.
    #[error("attribute `{0}` has no channels")]
    NoChannels(String),
    /// Two attributes of one name.
    #[error("the mesh has two attributes named `{0}`")]
    Duplicate(String),
    /// A NaN or infinite value.
    #[error("attribute `{name}` has a NaN or infinite value at entry {entry}")]
    NotFinite {
        /// The attribute.
        name: String,
        /// Which vertex or triangle.
        entry: usize,
    },
}

impl MeshAttribute {
    /// Checks the values against a mesh of `vertices` vertices and `triangles` triangles.
    pub(crate) fn check(&self, vertices: usize, triangles: usize) -> Result<(), AttributeError> {
        if self.channels == 0 {
            return Err(AttributeError::NoChannels(self.name.clone()));
        }
        let (per, entries) = match self.kind {
            AttributeKind::Vertex => ("vertex", vertices),
            AttributeKind::Face => ("triangle", triangles),
        };
        if self.values.len() != self.channels * entries {
            return Err(AttributeError::Count {
                name: self.name.clone(),
                got: self.values.len(),
                channels: self.channels,
                per,
                expected: self.channels * entries,
            });
        }
        if let Some(i) = self.values.iter().position(|v| !v.is_finite()) {
            return Err(AttributeError::NotFinite { name: self.name.clone(), entry: i / self.channels });
        }
        Ok(())
    }

    /// Whether a texture can read it as a colour: one channel (grey) or
    /// three, as Mitsuba's `mesh_attribute` evaluates them, or four (RGBA,
    /// alpha ignored: Mitsuba refuses them, but MeshLab, Blender and assimp
    /// show a PLY file's RGBA vertex colours as its RGB).
    pub fn readable(&self) -> bool {
        matches!(self.channels, 1 | 3 | 4)
    }

    /// Entry `i` as a colour (a single channel as grey).
    #[inline]
    fn entry(&self, i: usize) -> Color {
        let c = self.channels;
        let v = &self.values[c * i..c * i + c];
        match v {
            [r, g, b, ..] => Color::new(*r, *g, *b),
            [x, ..] => Color::splat(*x),
            [] => Color::ZERO,
        }
    }

    /// Entry `i`'s first two channels (a uv pair; zero where missing).
    #[inline]
    pub(crate) fn vec2(&self, i: usize) -> Vec2 {
        let c = self.channels;
        match &self.values[c * i..c * i + c] {
            [x, y, ..] => Vec2::new(*x, *y),
            [x] => Vec2::new(*x, 0.0),
            [] => Vec2::ZERO,
        }
    }

    /// The value on triangle `tri` (of the order the mesh was built from),
    /// whose vertices are `corners`, at barycentrics `b` (the weights of its
    /// second and third vertices): interpolated for a vertex attribute,
    /// the triangle's own for a face attribute.
    #[inline]
    pub fn eval(&self, tri: usize, corners: [u32; 3], b: Vec2) -> Color {
        match self.kind {
            AttributeKind::Face => self.entry(tri),
            AttributeKind::Vertex => {
                let [a, v1, v2] = corners.map(|i| self.entry(i as usize));
                (1.0 - b.x - b.y) * a + b.x * v1 + b.y * v2
            }
        }
    }
}
