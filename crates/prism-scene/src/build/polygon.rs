//! Convex planar polygons, checked and fan-triangulated.

use prism::Vec3;

/// Relative tolerance of the planarity test: every vertex must lie within
/// `PLANAR_TOLERANCE × size` of the polygon's plane, where size is the
/// diagonal of its bounding box.
pub(crate) const PLANAR_TOLERANCE: f32 = 1e-4;

/// Why a polygon was refused, and which vertex is at fault.
#[derive(Debug, PartialEq)]
pub(crate) struct PolygonError {
    pub message: String,
    pub vertex: Option<usize>,
}

fn fail(message: String, vertex: Option<usize>) -> PolygonError {
    PolygonError { message, vertex }
}

/// Triangles `(0, i, i + 1)` of a convex polygon given in order (either winding).
///
/// Refuses fewer than 3 vertices, repeated consecutive vertices, no area,
/// vertices off the plane (see [`PLANAR_TOLERANCE`]), reflex corners and
/// polygons that wind around more than once (a pentagram).
pub(crate) fn fan(v: &[Vec3]) -> Result<Vec<[u32; 3]>, PolygonError> {
    let n = v.len();
    if n < 3 {
        return Err(fail(format!("a polygon needs at least 3 vertices, found {n}"), None));
    }
    let (lo, hi) = v.iter().fold((v[0], v[0]), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let size = (hi - lo).length();
    for i in 0..n {
        let j = (i + 1) % n;
        if (v[j] - v[i]).length() <= 1e-6 * size {
            return Err(fail(format!("vertices {i} and {j} coincide"), Some(j)));
        }
    }
    // Newell's normal: robust for any planar polygon, its length twice the area.
    let newell: Vec3 = (0..n).map(|i| v[i].cross(v[(i + 1) % n])).sum();
    if newell.length() <= 1e-6 * size * size {
        return Err(fail("the polygon has no area: its vertices are collinear".into(), None));
    }
    let normal = newell.normalize();
    let centre = v.iter().copied().sum::<Vec3>() / n as f32;
    let off = v.iter().map(|p| (*p - centre).dot(normal).abs()).fold(0.0f32, f32::max);
    let tolerance = PLANAR_TOLERANCE * size;
    if off > tolerance {
        // No single vertex is to blame (a twisted quad is off at every corner),
        // so the whole list is.
        return Err(fail(
            format!(
                "the polygon is not planar: its vertices are up to {off:.2e} off a common \
                 plane (tolerance {tolerance:.2e})"
            ),
            None,
        ));
    }
    let mut turning = 0.0f32;
    for i in 0..n {
        let e1 = v[i] - v[(i + n - 1) % n];
        let e2 = v[(i + 1) % n] - v[i];
        let sin = e1.cross(e2).dot(normal);
        if sin < -1e-6 * e1.length() * e2.length() {
            return Err(fail(format!("the polygon is not convex at vertex {i}"), Some(i)));
        }
        turning += sin.atan2(e1.dot(e2));
    }
    if turning > 2.5 * std::f32::consts::PI {
        return Err(fail("the polygon winds around more than once (its edges cross)".into(), None));
    }
    Ok((1..n as u32 - 1).map(|i| [0, i, i + 1]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(p: &[[f32; 3]]) -> Vec<Vec3> {
        p.iter().map(|&a| Vec3::from_array(a)).collect()
    }

    #[test]
    fn square_and_hexagon_fan_out() {
        let sq = pts(&[[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.]]);
        assert_eq!(fan(&sq).unwrap(), vec![[0, 1, 2], [0, 2, 3]]);
        let mut cw = sq.clone();
        cw.reverse();
        assert_eq!(fan(&cw).unwrap().len(), 2);
        let hex: Vec<Vec3> = (0..6)
            .map(|i| {
                let a = i as f32 * std::f32::consts::PI / 3.0;
                Vec3::new(a.cos(), 0.0, a.sin())
            })
            .collect();
        assert_eq!(fan(&hex).unwrap().len(), 4);
    }

    #[test]
    fn bad_polygons_are_refused_with_the_vertex() {
        let lifted = pts(&[[0., 0., 0.], [1., 0., 0.], [1., 1., 0.2], [0., 1., 0.]]);
        let e = fan(&lifted).unwrap_err();
        assert!(e.message.contains("not planar"), "{}", e.message);
        let dart = pts(&[[0., 0., 0.], [2., 0., 0.], [1., 0.5, 0.], [2., 2., 0.], [0., 2., 0.]]);
        assert_eq!(fan(&dart).unwrap_err().vertex, Some(2));
        let line = pts(&[[0., 0., 0.], [1., 0., 0.], [2., 0., 0.]]);
        assert!(fan(&line).unwrap_err().message.contains("no area"));
        let dup = pts(&[[0., 0., 0.], [1., 0., 0.], [1., 0., 0.], [0., 1., 0.]]);
        assert_eq!(fan(&dup).unwrap_err().vertex, Some(2));
        assert!(fan(&pts(&[[0., 0., 0.], [1., 0., 0.]])).is_err());
        let star: Vec<Vec3> = (0..5)
            .map(|i| {
                let a = i as f32 * 4.0 * std::f32::consts::PI / 5.0;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        assert!(fan(&star).unwrap_err().message.contains("more than once"));
    }
}
