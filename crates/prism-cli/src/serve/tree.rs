//! `prism explain`'s ray tree of a pixel as JSON for the page: the same
//! tree (`prism::integrator::explain`), each hit point also projected to the
//! image so the page can draw the rays over it.

use prism::integrator::{RayKind, RayNode, explain};
use prism::math::{Ray, Vec3};
use prism::{Camera, IntegratorKind, Named, Scene, Settings};
use prism_io::json;
use std::fmt::Write;

/// The tree of the ray through the centre of pixel `(x, y)`, as JSON.
pub fn tree_json(scene: &Scene, settings: &Settings, x: u32, y: u32) -> Result<String, String> {
    let s = settings;
    if x >= s.width || y >= s.height {
        return Err(format!("pixel {x},{y} is outside the {}x{} image", s.width, s.height));
    }
    let ray = scene.camera().ray(x as f32 + 0.5, y as f32 + 0.5, s.width, s.height);
    let tree = explain(scene, s, &ray);
    let project = Projector::new(scene.camera(), s.width, s.height);
    let mut out = String::new();
    let note = match s.integrator {
        IntegratorKind::Path => {
            "the path tracer's samples are random walks; this is the Whitted tracer's tree, with each material's Whitted stand-in"
        }
        IntegratorKind::Debug(_) => "the scene renders a debug view; this is the Whitted tracer's tree",
        _ => "",
    };
    let _ = write!(
        out,
        "{{\"pixel\":[{x},{y}],\"integrator\":{},\"max_depth\":{},\"note\":{},\"rays\":{},\"root\":",
        json::string(s.integrator.name()),
        s.max_depth,
        json::string(note),
        tree.traced()
    );
    node(&mut out, scene, &tree, &project);
    out.push('}');
    Ok(out)
}

fn node(out: &mut String, scene: &Scene, n: &RayNode, p: &Projector) {
    let kind = match n.kind {
        RayKind::Primary => "primary",
        RayKind::Reflected => "reflected",
        RayKind::Refracted => "refracted",
    };
    let _ = write!(
        out,
        "{{\"kind\":\"{kind}\",\"depth\":{},\"weight\":{},\"origin\":{},\"dir\":{},\"origin_px\":{},\"local\":{},\"radiance\":{},\"stop\":{},",
        n.depth,
        vec(n.weight),
        vec(n.ray.origin),
        vec(n.ray.dir),
        px(p.project(n.ray.origin)),
        vec(n.local),
        vec(n.radiance),
        json::string(n.stop.describe()),
    );
    match &n.hit {
        None => out.push_str("\"hit\":null,"),
        Some(h) => {
            let shape = scene.objects().get(h.object as usize).map_or("object", |o| o.shape.kind());
            let _ = write!(
                out,
                "\"hit\":{{\"object\":{},\"name\":{},\"shape\":{},\"material\":{},\"t\":{},\"point\":{},\"normal\":{},\"inside\":{},\"px\":{}}},",
                h.object,
                json::string(&h.name),
                json::string(shape),
                h.material,
                num(h.t),
                vec(h.point),
                vec(h.normal),
                h.inside,
                px(p.project(h.point)),
            );
        }
    }
    out.push_str("\"shadows\":[");
    for (i, s) in n.shadows.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let light = scene.lights().get(s.light).map_or("light", |l| l.kind());
        let _ = write!(
            out,
            "{{\"light\":{},\"kind\":{},\"dist\":{},\"cos\":{},\"visible\":{},\"contribution\":{},\"dir\":{}}}",
            s.light,
            json::string(light),
            if s.dist.is_finite() { num(s.dist) } else { "null".into() },
            num(s.cos),
            s.visible,
            vec(s.contribution),
            vec(s.ray.dir),
        );
    }
    out.push_str("],\"children\":[");
    for (i, c) in n.children.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        node(out, scene, c, p);
    }
    out.push_str("]}");
}

fn num(v: f32) -> String {
    json::number(f64::from(v))
}

fn vec(v: Vec3) -> String {
    format!("[{},{},{}]", num(v.x), num(v.y), num(v.z))
}

fn px(p: Option<(f32, f32)>) -> String {
    p.map_or("null".into(), |(x, y)| format!("[{},{}]", num(x), num(y)))
}

/// World points to image positions, from the camera's own rays: a pinhole's
/// rays, cut by the plane one unit along its centre ray, land on points
/// affine in the pixel position (an orthographic camera's origins are).
struct Projector {
    eye: Vec3,
    centre: Vec3,
    /// The centre ray's direction (a pinhole) or `None` (orthographic: origins).
    forward: Option<Vec3>,
    ex: Vec3,
    ey: Vec3,
    half: (f32, f32),
}

impl Projector {
    fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let half = (width as f32 / 2.0, height as f32 / 2.0);
        let at = |dx: f32, dy: f32| -> Ray { camera.ray(half.0 + dx, half.1 + dy, width, height) };
        let (c, r, d) = (at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0));
        let ortho = (r.dir - c.dir).length_squared() < 1e-12 && (r.origin - c.origin).length_squared() > 0.0;
        if ortho {
            Self {
                eye: c.origin,
                centre: c.origin,
                forward: None,
                ex: r.origin - c.origin,
                ey: d.origin - c.origin,
                half,
            }
        } else {
            let f = c.dir.normalize();
            let plane = |v: Vec3| v / v.dot(f);
            let centre = plane(c.dir);
            Self { eye: c.origin, centre, forward: Some(f), ex: plane(r.dir) - centre, ey: plane(d.dir) - centre, half }
        }
    }

    /// Where `p` shows in the image (pixels from the top-left corner), if
    /// it is in front of the camera.
    fn project(&self, p: Vec3) -> Option<(f32, f32)> {
        let q = match self.forward {
            Some(f) => {
                let q = p - self.eye;
                let depth = q.dot(f);
                if depth <= 1e-6 {
                    return None;
                }
                q / depth - self.centre
            }
            None => p - self.centre,
        };
        let (x, y) = (q.dot(self.ex) / self.ex.length_squared(), q.dot(self.ey) / self.ey.length_squared());
        (x.is_finite() && y.is_finite()).then_some((self.half.0 + x, self.half.1 + y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism::Projection;

    #[test]
    fn a_point_on_a_pixels_ray_projects_back_to_that_pixel() {
        for projection in [Projection::Perspective { vfov: 40.0 }, Projection::Orthographic { height: 3.0 }] {
            let camera = Camera::look_at(Vec3::new(1.0, 2.0, 5.0), Vec3::ZERO, Vec3::Y, projection).unwrap();
            let p = Projector::new(&camera, 64, 48);
            for (fx, fy) in [(0.5, 0.5), (10.25, 40.75), (63.5, 2.0)] {
                let ray = camera.ray(fx, fy, 64, 48);
                let (x, y) = p.project(ray.origin + ray.dir * 3.7).unwrap();
                assert!((x - fx).abs() < 1e-2 && (y - fy).abs() < 1e-2, "{projection:?}: ({fx}, {fy}) -> ({x}, {y})");
            }
        }
    }
}
