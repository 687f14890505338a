//! The vertex and face properties beyond positions, normals, uvs and
//! indices, grouped into named attributes as Mitsuba 3.9.1's PLY loader
//! groups them (`src/shapes/ply.h`, `find_other_fields`), with its value
//! conversions (measured with Mitsuba 3.9.1 itself):
//!
//! - `r g b` (or `red green blue`), wherever they are in the element, make
//!   `vertex_color` / `face_color`, with `a` (`alpha`) a fourth channel;
//! - every other property named `PREFIX_C`, `C` one character, joins its
//!   neighbours of the same prefix whose characters run one of `x y z w`,
//!   `r g b a`, `0 1 2 3`, `1 2 3 4` from its start: 1 or 3 of them make
//!   `vertex_PREFIX` (`vertex_PREFIX_color` for `r g b`), other counts are
//!   skipped, as are names without a one-character suffix and a prefix seen
//!   before;
//! - `float` and `double` values are kept as they are, `uchar` values too
//!   (0 to 255: Mitsuba 3.9.1 neither scales nor decodes them, and warns
//!   that colours should be in [0, 1]); every other integer type is scaled
//!   by its largest value (`char` by 127, `ushort` by 65535, …) and decoded
//!   from sRGB (`x/12.92` up to 0.04045, negative values included).

use super::header::{Element, Kind, Scalar};

/// One attribute: its name and, per channel, the property it reads.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Layout {
    pub name: String,
    pub props: Vec<usize>,
}

const SEQUENCES: [[char; 4]; 4] =
    [['x', 'y', 'z', 'w'], ['r', 'g', 'b', 'a'], ['0', '1', '2', '3'], ['1', '2', '3', '4']];

/// A run of properties of one prefix being read.
struct Group {
    prefix: String,
    /// Which of [`SEQUENCES`] its suffixes follow.
    seq: usize,
    props: Vec<usize>,
    /// Its suffixes left the sequence: all of it is skipped.
    broken: bool,
}

/// Ends run `g`: an attribute of 1 or 3 channels, else its properties skipped.
fn flush(
    e: &Element,
    element: &str,
    g: Option<Group>,
    out: &mut Vec<Layout>,
    seen: &mut Vec<String>,
    skipped: &mut Vec<String>,
) {
    let Some(g) = g else { return };
    if !g.broken && matches!(g.props.len(), 1 | 3) {
        let suffix = if g.seq == 1 { "_color" } else { "" };
        out.push(Layout { name: format!("{element}_{}{suffix}", g.prefix), props: g.props });
    } else {
        skipped.extend(g.props.iter().map(|&i| e.props[i].name.clone()));
    }
    if !g.broken {
        seen.push(g.prefix);
    }
}

/// The attributes of element `e` (`element` is `"vertex"` or `"face"`),
/// skipping the properties in `taken`, and the names of the properties
/// that fit no attribute (for the warning).
pub(super) fn layouts(e: &Element, element: &str, taken: &[usize]) -> (Vec<Layout>, Vec<String>) {
    let scalar = |name: &str| e.props.iter().position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)));
    let mut out = Vec::new();
    let mut used: Vec<usize> = taken.to_vec();
    let colour = match (scalar("r"), scalar("g"), scalar("b")) {
        (Some(r), Some(g), Some(b)) => Some(([r, g, b], scalar("a"))),
        _ => match (scalar("red"), scalar("green"), scalar("blue")) {
            (Some(r), Some(g), Some(b)) => Some(([r, g, b], scalar("alpha"))),
            _ => None,
        },
    };
    if let Some((rgb, a)) = colour {
        let props: Vec<usize> = rgb.into_iter().chain(a).collect();
        used.extend(&props);
        out.push(Layout { name: format!("{element}_color"), props });
    }
    // Mitsuba reserves r, g, b and a once it has looked for a colour.
    used.extend(["r", "g", "b", "a"].iter().filter_map(|n| scalar(n)));
    let mut skipped = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    let mut group: Option<Group> = None;
    for (i, p) in e.props.iter().enumerate() {
        if used.contains(&i) {
            continue;
        }
        let split = p.name.rsplit_once('_').filter(|(_, c)| c.chars().count() == 1);
        let (Kind::Scalar(_), Some((prefix, c))) = (&p.kind, split) else {
            flush(e, element, group.take(), &mut out, &mut seen, &mut skipped);
            skipped.push(p.name.clone());
            continue;
        };
        let c = c.chars().next().expect("one character");
        if let Some(g) = &mut group
            && g.prefix == prefix
        {
            if g.broken || SEQUENCES[g.seq].get(g.props.len()) != Some(&c) {
                // A broken run: the prefix's properties are skipped from here on.
                g.broken = true;
                skipped.push(p.name.clone());
            } else {
                g.props.push(i);
            }
            continue;
        }
        flush(e, element, group.take(), &mut out, &mut seen, &mut skipped);
        match SEQUENCES.iter().position(|s| s[0] == c) {
            Some(seq) if !seen.iter().any(|s| s == prefix) => {
                group = Some(Group { prefix: prefix.to_owned(), seq, props: vec![i], broken: false });
            }
            _ => skipped.push(p.name.clone()),
        }
    }
    flush(e, element, group.take(), &mut out, &mut seen, &mut skipped);
    (out, skipped)
}

/// A value of type `t` read as `raw` (an integer type's value, or a float's)
/// as Mitsuba 3.9.1 stores it in an attribute.
pub(super) fn convert(t: Scalar, raw: f64) -> f32 {
    let max = match t {
        Scalar::F32 | Scalar::F64 | Scalar::U8 => return raw as f32,
        Scalar::I8 => 127.0,
        Scalar::I16 => 32767.0,
        Scalar::U16 => 65535.0,
        Scalar::I32 => 2_147_483_647.0,
        Scalar::U32 => 4_294_967_295.0,
    };
    let x = raw / max;
    (if x <= 0.04045 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) }) as f32
}

/// Whether `v` is a value of integer type `t`.
pub(super) fn in_range(t: Scalar, v: i64) -> bool {
    let (lo, hi): (i64, i64) = match t {
        Scalar::I8 => (i8::MIN.into(), i8::MAX.into()),
        Scalar::U8 => (0, u8::MAX.into()),
        Scalar::I16 => (i16::MIN.into(), i16::MAX.into()),
        Scalar::U16 => (0, u16::MAX.into()),
        Scalar::I32 => (i32::MIN.into(), i32::MAX.into()),
        Scalar::U32 => (0, u32::MAX.into()),
        Scalar::F32 | Scalar::F64 => return true,
    };
    (lo..=hi).contains(&v)
}

#[cfg(test)]
mod tests {
    use super::super::header::{Element, Kind, Property, Scalar};
    use super::*;

    fn element(names: &[&str]) -> Element {
        let props = names
            .iter()
            .map(|n| Property { name: (*n).to_owned(), kind: Kind::Scalar(Scalar::F32), line: 1 })
            .collect();
        Element { name: "vertex".into(), count: 1, props, line: 1 }
    }

    fn names(e: &Element, taken: &[usize]) -> (Vec<(String, Vec<usize>)>, Vec<String>) {
        let (l, s) = layouts(e, "vertex", taken);
        (l.into_iter().map(|l| (l.name, l.props)).collect(), s)
    }

    /// The groupings Mitsuba 3.9.1 made of the same headers (read back with
    /// `mi.traverse`): colours by name anywhere, `PREFIX_C` runs of 1 or 3,
    /// `r g b` runs named `_color`; runs of 2 or 4 and names without a
    /// one-letter suffix skipped.
    #[test]
    fn properties_group_as_mitsuba_groups_them() {
        let e = element(&["x", "y", "z", "red", "green", "blue", "quality_x"]);
        let (l, s) = names(&e, &[0, 1, 2]);
        assert_eq!(l, [("vertex_color".into(), vec![3, 4, 5]), ("vertex_quality".into(), vec![6])]);
        assert!(s.is_empty());
        let e = element(&[
            "x", "y", "z", "foo_0", "foo_1", "bar_r", "bar_g", "bar_b", "baz_1", "nocat", "q_x", "q_y", "q_z", "q_w",
        ]);
        let (l, s) = names(&e, &[0, 1, 2]);
        assert_eq!(
            l,
            [("vertex_bar_color".into(), vec![5, 6, 7]), ("vertex_baz".into(), vec![8])],
            "foo has 2, q has 4"
        );
        assert_eq!(s, ["foo_0", "foo_1", "nocat", "q_x", "q_y", "q_z", "q_w"]);
        let e = element(&["x", "y", "z", "r", "g", "b", "a"]);
        assert_eq!(names(&e, &[0, 1, 2]).0, [("vertex_color".into(), vec![3, 4, 5, 6])]);
        // A prefix broken off and started again is skipped the second time.
        let e = element(&["n_x", "n_y", "n_z", "m_x", "n_x2", "m_q"]);
        assert_eq!(names(&e, &[]).0, [("vertex_n".into(), vec![0, 1, 2]), ("vertex_m".into(), vec![3])]);
    }

    /// The values Mitsuba 3.9.1 stored for each type (`tests`' own
    /// measurement, `vertex_color` of a one-triangle PLY): `uchar` as it
    /// is, other integers scaled to [−1, 1] or [0, 1] and sRGB-decoded.
    #[test]
    fn values_convert_as_mitsuba_converts_them() {
        // Mitsuba's `pow` is Dr.Jit's approximation: within 1e-6 of the exact one.
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-6 * b.abs().max(1e-3);
        for (t, raw, mitsuba) in [
            (Scalar::U8, 200.0, 200.0),
            (Scalar::I8, -7.0, -0.004_266_107),
            (Scalar::I8, -100.0, -0.060_944_393),
            (Scalar::I16, -300.0, -0.000_708_634),
            (Scalar::U16, 40000.0, 0.330_774_04),
            (Scalar::U16, 30000.0, 0.177_014_83),
            (Scalar::I32, 17.0, 6.127_122e-10),
            (Scalar::U32, 3.0e9, 0.445_843_94),
            (Scalar::F32, 0.7, 0.7),
        ] {
            assert!(close(convert(t, raw), mitsuba), "{t:?} {raw}: {} vs {mitsuba}", convert(t, raw));
        }
        assert!(in_range(Scalar::U8, 255) && !in_range(Scalar::U8, 256) && !in_range(Scalar::I8, -129));
    }
}
